//! The sandwich structure (docs/physics.md §10) against the closed forms of its stage-II
//! response, and against conservation of momentum and energy.

use foam::sandwich::{Back, CoreSpec, Sandwich, SandwichSpec, StageTwo};

/// Faces of 10 kg/m² each over a 50 mm core of σ_c = 1 MPa; `density` and `modulus` of the
/// core as given, 50 elements.
fn spec(density: f64, modulus: f64, back: Back) -> SandwichSpec {
    SandwichSpec {
        front_areal_mass: 10.0,
        back_areal_mass: 10.0,
        back,
        core: CoreSpec {
            thickness: 0.05,
            density,
            crush_stress: 1.0e6,
            densification_strain: 0.8,
            modulus,
            elements: 50,
        },
    }
}

#[test]
fn an_impulsively_loaded_front_face_follows_the_stage_two_closed_forms() {
    // A near-massless (0.25% of the faces), near-rigid (σ_c/E = 1e-5) core: the classic
    // rigid–plastic, massless-core analysis applies.
    let s = spec(1.0, 1.0e11, Back::Free);
    let mut w = Sandwich::new(&s).unwrap();
    let v_f0 = 100.0;
    w.set_velocities(-v_f0, 0.0);
    let want = StageTwo::new(10.0, 10.0, v_f0, 1.0e6);
    // Run well past the end of stage II (the faces then move together).
    w.advance(2.0 * want.time, 0.0);
    let (_, vf) = w.front();
    let (_, vb) = w.back();
    eprintln!(
        "common velocity {vf:.4} / {vb:.4} against {:.4}; crush {:.6} against {:.6} m; dissipated {:.2} against {:.2} J/m²",
        -want.common_velocity,
        w.max_compression(),
        want.crush,
        w.dissipated(),
        want.dissipated
    );
    // Tolerance: the core's mass (0.25% of the faces') and elastic strain (1e-5 of the crush)
    // move the closed forms by well under 1%; the elastic ringing that remains after the
    // faces lock together is bounded by σ_c/(ρ_c c) ≈ 3 m/s in the core's nodes, not the
    // faces'.
    for v in [vf, vb] {
        assert!(
            (v + want.common_velocity).abs() <= 0.01 * want.common_velocity,
            "{v}"
        );
    }
    assert!((w.max_compression() / want.crush - 1.0).abs() <= 0.01);
    assert!((w.dissipated() / want.dissipated - 1.0).abs() <= 0.01);
    assert!(!w.densified());
}

#[test]
fn momentum_is_conserved_to_round_off_and_energy_balances() {
    for back in [Back::Free, Back::Supported] {
        let s = spec(100.0, 1.0e9, back);
        let mut w = Sandwich::new(&s).unwrap();
        let dt = 20.0 * w.stable_dt();
        let mut work = 0.0;
        for k in 0..400 {
            // A decaying pressure pulse on the front face [Pa].
            let p = 5.0e7 * (-(k as f64) / 60.0).exp();
            let (x0, _) = w.front();
            w.advance(dt, p);
            let (x1, _) = w.front();
            // Work of the pressure on the front face (p acts along −x2).
            work += p * (x0 - x1);
        }
        // The energies are those of the last stress evaluation, a substep before the positions
        // the work was summed to: the pulse has decayed to 5e7·e^(−400/60) Pa by then, so the
        // last substep's work, at most that times the front's displacement, is negligible.
        // Momentum: what the sand gave less what the support took.
        let balance = w.momentum() - (w.front_impulse() - w.support_impulse());
        assert!(
            balance.abs() <= 1e-12 * w.front_impulse(),
            "{back:?}: {balance:e}"
        );
        // Energy: central differences conserve a discrete energy close to this one; the
        // difference is O(Δt²) in the smooth response, 0.5% allowing for the ringing of the
        // mesh's highest modes that the plastic front excites. The support's plastic stops
        // take what `support_loss` counts.
        let energy = w.kinetic_energy() + w.elastic_energy() + w.dissipated() + w.support_loss();
        assert!(
            (energy / work - 1.0).abs() <= 0.005,
            "{back:?}: {energy} against {work}"
        );
        // The structure's own count of the work, at each substep, is the same sum.
        assert!(
            (w.work_in() / work - 1.0).abs() <= 0.005,
            "{back:?}: {} against {work}",
            w.work_in()
        );
        if back == Back::Supported {
            assert!(w.support_impulse() > 0.0);
        }
    }
}

#[test]
fn a_soft_core_densifies_and_goes_on_elastically() {
    let mut s = spec(100.0, 1.0e9, Back::Supported);
    s.core.crush_stress = 1.0e4;
    let mut w = Sandwich::new(&s).unwrap();
    w.set_velocities(-200.0, 0.0);
    w.advance(1.0e-3, 0.0);
    assert!(w.densified());
    // Densified: no element shorter than (1 − ε_D,c) of its length by more than elastic strain.
    assert!(
        w.max_compression() >= 0.8 * 0.05 * 0.99,
        "{}",
        w.max_compression()
    );
    assert!(w.max_compression() <= 0.05, "{}", w.max_compression());
}

#[test]
fn bad_values_name_their_key() {
    let good = spec(100.0, 1.0e9, Back::Free);
    type Edit = fn(&mut SandwichSpec);
    let cases: [(Edit, &str); 6] = [
        (|s| s.front_areal_mass = -1.0, "target.front_areal_mass"),
        (|s| s.back_areal_mass = 0.0, "target.back_areal_mass"),
        (
            |s| s.core.densification_strain = 1.0,
            "core.densification_strain",
        ),
        (|s| s.core.crush_stress = f64::NAN, "core.crush_stress"),
        (|s| s.core.elements = 0, "core.elements"),
        (|s| s.core.modulus = -5.0, "core.modulus"),
    ];
    for (bad, key) in cases {
        let mut s = good;
        bad(&mut s);
        let e = Sandwich::new(&s).unwrap_err().to_string();
        assert!(e.contains(key), "{key}: {e}");
    }
}
