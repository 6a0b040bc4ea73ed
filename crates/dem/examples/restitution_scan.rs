//! Measured restitution of a head-on disc–disc collision against the set value, for several
//! time steps (Δt = t_c × fraction): shows the integrator's O(Δt) damping error.
use dem::*;
fn main() {
    let d = 2e-4;
    let disc = Disc {
        diameter: d,
        thickness: 1e-3,
        density: 2700.0,
    };
    for e in [0.5, 0.8, 0.99] {
        for frac in [0.1, 0.05, 0.02, 0.01] {
            let s = Surface {
                restitution: e,
                friction: 0.0,
            };
            let pair = ContactModel::new(ContactSpec {
                kn: 7.3e6,
                ks: 0.0,
                restitution: e,
                friction: 0.0,
                m_eff: disc.mass() / 2.0,
            })
            .unwrap();
            let spec = WorldSpec {
                disc,
                kn: 7.3e6,
                ks: 7.3e6 * 2.0 / 7.0,
                pair: s,
                target: s,
                side: s,
                lateral: Lateral::Open,
                target_kind: TargetKind::Fixed,
                dt: pair.collision_time() * frac,
                skin: 0.4 * d,
                skin_mobile: 1.2 * d,
                positions: vec![Vec2::new(0.0, 10.0 * d), Vec2::new(d + 1e-9, 10.0 * d)],
                velocities: vec![Vec2::new(5.0, 0.0), Vec2::new(-5.0, 0.0)],
                max_overlap_fraction: 0.2,
            };
            let mut w = World::new(spec).unwrap();
            let mut p = Pipeline::new();
            for _ in 0..(3.0 / frac) as usize {
                p.step(&mut w).unwrap();
            }
            let q = &w.particles_mut();
            let em = (q.vx[q.index_of(1).unwrap()] - q.vx[q.index_of(0).unwrap()]) / 10.0;
            println!(
                "e {e} dt/tc {frac}: measured {em:.5} ({:+.3}%)",
                (em / e - 1.0) * 100.0
            );
        }
    }
}
