//! Energy drift of an elastic frictionless random box against the time step.
#[path = "../tests/common/mod.rs"]
mod common;
use dem::*;
use rand::{RngExt, SeedableRng};
fn main() {
    let d = common::D;
    let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
    let (wd, h) = (20.0 * d, 20.0 * d);
    let mut pos: Vec<Vec2> = vec![];
    while pos.len() < 230 {
        let p = Vec2::new(
            rng.random_range(0.6 * d..wd - 0.6 * d),
            rng.random_range(0.6 * d..h - 0.6 * d),
        );
        if pos.iter().all(|q| (*q - p).norm2() > 1.0001 * d * d) {
            pos.push(p);
        }
    }
    let vel: Vec<Vec2> = (0..230)
        .map(|_| Vec2::new(rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0)))
        .collect();
    for frac in [0.01, 0.005] {
        let mut spec = common::spec(
            pos.clone(),
            vel.clone(),
            1.0,
            0.0,
            Lateral::Walls { width: wd },
        );
        spec.dt = common::collision_time(1.0) * frac;
        let mut w = World::new(spec).unwrap();
        let mut p = Pipeline::new();
        p.prepare(&mut w).unwrap();
        let en = |w: &World| {
            let q = w.synced_particles().expect("positions current");
            let f2: f64 = (0..q.n_local)
                .map(|i| q.fx[i] * q.fx[i] + q.fy[i] * q.fy[i])
                .sum();
            (
                w.kinetic_energy() + w.rotational_energy() + w.elastic_energy(),
                w.params().dt * w.params().dt / 8.0 * f2 / w.params().mass,
            )
        };
        let (e0, c0) = en(&w);
        let steps = 100_000usize;
        let mut worst = (0.0f64, 0.0f64);
        for k in 0..steps {
            p.step(&mut w).unwrap();
            if k % 50 == 0 {
                let (e, c) = en(&w);
                if k % 10000 == 0 {
                    println!(
                        "{k} {:.3e} nc {}",
                        (e - c) / (e0 - c0) - 1.0,
                        w.out.pair_contacts
                    );
                }
                worst.0 = worst.0.max(((e - c) / (e0 - c0) - 1.0).abs());
                worst.1 = worst.1.max((e / e0 - 1.0).abs());
            }
        }
        println!(
            "dt/tc {frac}: shadow err {:.3e}  plain err {:.3e}  final {:.3e}",
            worst.0,
            worst.1,
            (en(&w).0 / e0 - 1.0)
        );
    }
}
