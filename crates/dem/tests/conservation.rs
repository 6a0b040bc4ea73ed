//! Conservation laws of the engine: energy (e = 1, μ = 0), linear and angular momentum.

mod common;
use common::*;
use dem::*;

fn total_energy(w: &World) -> f64 {
    w.kinetic_energy() + w.rotational_energy() + w.elastic_energy()
}

/// Velocity Verlet's conserved quantity for linear springs: the energy less (Δt²/8)Σ|F|²/m
/// (exact for a fixed set of linear contacts; see Hairer, Lubich & Wanner, "Geometric numerical
/// integration", modified energy of Störmer–Verlet).
fn discrete_energy(w: &World) -> f64 {
    let p = w.synced_particles().expect("positions current");
    let f2: f64 = (0..p.n_local)
        .map(|i| p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i])
        .sum();
    total_energy(w) - w.params().dt * w.params().dt / 8.0 * f2 / w.params().mass
}

#[test]
fn elastic_frictionless_box_conserves_energy() {
    // A dense random box (area fraction ≈ 0.45, walls on three sides), e = 1, μ = 0.
    // Velocity Verlet's energy error comes from the kinks of the contact force at onset and
    // release: each collision leaves an O((ω_0Δt)²) fraction of its energy as a random error
    // (1.7e-3 overall at Δt = t_c/10, 4.4e-5 at t_c/40 over 10⁴ t_c: `cargo run --release -p
    // sandslug-dem --example energy_scan`). At Δt = t_c/400 the energy at contact-free instants
    // (pure kinetic energy) stays within 1e-6 over 10⁵ steps; in contact the modified energy
    // (less Δt²/8·Σ|F|²/m) stays within 1e-5.
    let (wd, h) = (20.0 * D, 20.0 * D);
    let (pos, vel) = random_box(230, wd, h, 2.0, 7);
    let mut s = spec(pos, vel, 1.0, 0.0, Lateral::Walls { width: wd });
    s.dt /= 40.0;
    let mut w = World::new(s).unwrap();
    let mut pipe = Pipeline::new();
    pipe.prepare(&mut w).unwrap();
    let e0 = discrete_energy(&w);
    let (mut worst_free, mut worst_any): (f64, f64) = (0.0, 0.0);
    let (mut contacts, mut free_samples) = (0u64, 0);
    for k in 0..100_000 {
        pipe.step(&mut w).unwrap();
        contacts += w.out.pair_contacts;
        if k % 50 == 0 {
            let err = (discrete_energy(&w) / e0 - 1.0).abs();
            worst_any = worst_any.max(err);
            if w.out.pair_contacts == 0 && w.out.target_contacts == 0 && w.elastic_energy() == 0.0 {
                worst_free = worst_free.max(err);
                free_samples += 1;
            }
        }
    }
    assert!(
        contacts > 10_000,
        "the box must actually collide: {contacts} contact-steps"
    );
    assert!(free_samples > 100, "{free_samples} contact-free samples");
    assert!(
        worst_free < 1e-6,
        "relative energy error at contact-free instants {worst_free:e}"
    );
    assert!(
        worst_any < 1e-5,
        "relative modified-energy error {worst_any:e}"
    );
}

#[test]
fn closed_system_conserves_linear_and_angular_momentum() {
    // No planes within reach: a cloud of discs colliding with each other only.
    for mu in [0.0, 0.7] {
        let (pos, vel) = random_box(200, 20.0 * D, 20.0 * D, 5.0, 3);
        let pos: Vec<Vec2> = pos
            .into_iter()
            .map(|p| p + Vec2::new(0.0, 100.0 * D))
            .collect();
        let mut w = World::new(spec(pos, vel, 0.8, mu, Lateral::Open)).unwrap();
        let mut pipe = Pipeline::new();
        let p0 = w.momentum();
        let l0 = w.angular_momentum();
        let scale = w.params().mass * 5.0 * 200.0;
        let mut contacts = 0;
        for _ in 0..20_000 {
            pipe.step(&mut w).unwrap();
            contacts += w.out.pair_contacts;
        }
        assert!(contacts > 1000);
        let p1 = w.momentum();
        assert!(
            (p1 - p0).norm() < 1e-12 * scale,
            "μ = {mu}: Δp = {:?}",
            p1 - p0
        );
        if mu == 0.0 {
            // Central forces: angular momentum to round-off.
            let lscale = scale * 120.0 * D;
            assert!((w.angular_momentum() - l0).abs() < 1e-12 * lscale);
        }
    }
}

#[test]
fn frictional_angular_momentum_error_is_bounded_by_the_overlap() {
    // The paper's (and LAMMPS's) torque uses the radius R as lever arm, not r/2, so each frictional
    // contact creates angular momentum at the rate δ·F_t. It stays a small fraction of the scale.
    let (pos, vel) = random_box(200, 20.0 * D, 20.0 * D, 5.0, 3);
    let pos: Vec<Vec2> = pos
        .into_iter()
        .map(|p| p + Vec2::new(0.0, 100.0 * D))
        .collect();
    let mut w = World::new(spec(pos, vel, 0.8, 0.7, Lateral::Open)).unwrap();
    let mut pipe = Pipeline::new();
    let l0 = w.angular_momentum();
    for _ in 0..20_000 {
        pipe.step(&mut w).unwrap();
    }
    let lscale = w.params().mass * 5.0 * 200.0 * 10.0 * D;
    assert!((w.angular_momentum() - l0).abs() < 1e-3 * lscale);
}
