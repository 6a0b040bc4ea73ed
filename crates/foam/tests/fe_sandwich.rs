//! The FE foam column striking a sandwich (docs/physics.md §10): momentum passes exactly
//! between the foam and the structure, the structure's energy balances, and a rigid core gives
//! back the free rigid target of the whole mass.

use foam::sandwich::{Back, CoreSpec, Sandwich, SandwichSpec};
use foam::{run_fe, run_fe_sandwich, Column, FeConfig, FoamHistory, FoamMaterial, Target};

const V0: f64 = 500.0;
/// M_s [kg/m²]: the quick scale's problem-B column (H = 100 D at ρ̄ = 0.2).
const M_S: f64 = 10.8;

/// Faces of 4 kg/m² over a 10 mm core of 100 kg/m³ (1 kg/m²), ε_D,c = 0.8.
fn spec(crush_stress: f64, modulus: f64, back: Back) -> SandwichSpec {
    SandwichSpec {
        front_areal_mass: 4.0,
        back_areal_mass: 4.0,
        back,
        core: CoreSpec {
            thickness: 0.01,
            density: 100.0,
            crush_stress,
            densification_strain: 0.8,
            modulus,
            elements: 50,
        },
    }
}

/// One row's view of the structure.
#[derive(Clone, Copy, Debug)]
struct Seen {
    momentum: f64,
    support: f64,
    work: f64,
    held: f64,
}

fn seen(s: &Sandwich) -> Seen {
    Seen {
        momentum: s.momentum(),
        support: s.support_impulse(),
        work: s.work_in(),
        held: s.dissipated() + s.kinetic_energy() + s.elastic_energy() + s.support_loss(),
    }
}

/// The reference foam (ρ̄ = 0.2) as a column of M_s, its height H, and the FE settings and
/// times of every run here: 200 elements, to 6H/v0, rows every 0.02H/v0.
fn column() -> (FoamMaterial, f64, FeConfig, f64, f64) {
    let mat = FoamMaterial::reference(0.2);
    let h = mat.height_for_areal_mass(M_S).unwrap();
    let cfg = FeConfig {
        elements: 200,
        ..FeConfig::default()
    };
    (mat, h, cfg, 6.0 * h / V0, 0.02 * h / V0)
}

fn strike(spec: &SandwichSpec) -> (FoamHistory, Sandwich, Vec<Seen>) {
    let (mat, h, cfg, end, out) = column();
    let mut rows = vec![];
    let (hist, s) = run_fe_sandwich(
        &mat,
        V0,
        Column::Finite { height: h },
        spec,
        &cfg,
        end,
        out,
        |_, s| rows.push(seen(s)),
    )
    .unwrap();
    assert_eq!(rows.len(), hist.len());
    (hist, s, rows)
}

#[test]
fn momentum_passes_exactly_between_the_foam_and_the_structure() {
    for back in [Back::Free, Back::Supported] {
        let (hist, _, rows) = strike(&spec(2.0e7, 1.0e10, back));
        let i0 = hist.initial_momentum;
        for (k, r) in rows.iter().enumerate() {
            // Foam + structure + what the support took: I_0 at every row, to round-off (the
            // same impulse J leaves the foam and enters the front face in every step).
            let total = hist.foam_momentum[k] + r.momentum + r.support;
            assert!(
                (total - i0).abs() <= 1e-9 * i0,
                "{back:?} row {k}: {total} against {i0}"
            );
            // The front face's impulse is the foam's contact impulse.
            assert!((hist.target_impulse[k] - (r.momentum + r.support)).abs() <= 1e-9 * i0);
        }
        if back == Back::Supported {
            assert!(rows.last().unwrap().support > 0.0);
        }
    }
}

#[test]
fn the_structure_holds_the_work_done_on_it_and_the_foam_loses_more() {
    for back in [Back::Free, Back::Supported] {
        let (hist, _, rows) = strike(&spec(2.0e7, 1.0e10, back));
        let last = rows.last().unwrap();
        // Central differences conserve a discrete energy close to this one: the difference is
        // O(Δt²) in the smooth response; 0.5% allows for the ringing of the mesh's highest
        // modes that the plastic front excites (as for the structure alone, tests/sandwich.rs).
        assert!(
            (last.held / last.work - 1.0).abs() <= 0.005,
            "{back:?}: held {} against work {}",
            last.held,
            last.work
        );
        // The foam's kinetic energy pays for that work and for its own plastic and viscous
        // losses and elastic energy, all ≥ 0.
        let ke_lost = hist.kinetic_energy[0] - hist.kinetic_energy[hist.len() - 1];
        assert!(ke_lost >= last.work, "{back:?}: {ke_lost} < {}", last.work);
    }
}

#[test]
fn a_rigid_core_gives_the_free_rigid_target_of_the_whole_mass() {
    // σ_c ≫ any pressure of the run (p ≈ 1.2 ρ̄ρ_s v0² ≈ 1.6e8 Pa) and E_c ≫ p: the core
    // neither crushes nor strains noticeably, so the structure is one rigid body.
    let s = spec(1.0e12, 1.0e13, Back::Free);
    let (hist, structure, _) = strike(&s);
    let (mat, h, cfg, end, out) = column();
    let rigid = run_fe(
        &mat,
        V0,
        Column::Finite { height: h },
        Target::Free {
            areal_mass: s.areal_mass(),
        },
        &cfg,
        end,
        out,
    )
    .unwrap();
    let (a, b) = (hist.final_target_impulse(), rigid.final_target_impulse());
    // 1%, as for the DEM's rigid-core test: the only differences are the core's elastic
    // ringing, of energy ~ p²h_c/E_c (1e-8 of the impact's), and the contact seeing the front
    // face's node alone in each step.
    assert!((a / b - 1.0).abs() <= 0.01, "{a} against {b}");
    assert!(structure.max_compression() <= 1e-3 * s.core.thickness);
}

#[test]
fn a_core_too_soft_for_the_pressure_collapses_with_an_error() {
    // E_c(1 − ε_D,c) = 2e7 Pa, far below the sand's ≈ 1.6e8 Pa: the densified core's linear
    // law lets an element's length reach zero, and the run stops saying so.
    let (mat, h, cfg, end, out) = column();
    let e = run_fe_sandwich(
        &mat,
        V0,
        Column::Finite { height: h },
        &spec(1.0e6, 1.0e8, Back::Supported),
        &cfg,
        end,
        out,
        |_, _| {},
    )
    .unwrap_err();
    assert!(matches!(e, foam::FoamError::CoreCollapsed { .. }), "{e}");
    assert!(e.to_string().contains("core.modulus"), "{e}");
}
