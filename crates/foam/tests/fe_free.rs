//! FE foam model with a finite column: free targets (problem B), the plastic-collision limit
//! (Eqs. 22–23), mesh convergence and conservation.

mod common;

use approx::assert_relative_eq;
use foam::closed::plastic_collision_impulse_ratio;
use foam::{
    run_fe, run_ode, Column, FeConfig, FoamHistory, FoamMaterial, PlasticCollision, Target,
};

const V0: f64 = 500.0;
const M_S: f64 = 135.0;

fn reference(mass_ratio: f64) -> (FoamMaterial, f64, Target) {
    let mat = FoamMaterial::reference(0.2);
    let h = mat.height_for_areal_mass(M_S).unwrap();
    (
        mat,
        h,
        Target::free_with_mass_ratio(mass_ratio, M_S).unwrap(),
    )
}

fn run(mat: &FoamMaterial, h: f64, target: Target, cfg: &FeConfig, out: f64) -> FoamHistory {
    let cfg = FeConfig {
        stop_at_steady: true,
        ..*cfg
    };
    let hist = run_fe(
        mat,
        V0,
        Column::Finite { height: h },
        target,
        &cfg,
        10.0 * h / V0,
        out,
    )
    .unwrap();
    assert!(hist.reached_steady, "run did not reach steady state");
    hist
}

/// E × 1e4 and σ_pl → 1e-4 ρ̄ρ_s v0² (Eqs. 21–23 assume a rigid foam without strength
/// ahead of the shock; with the paper's σ_pl = ρ̄ρ_s v0²/100 the stiff foam ahead of the shock
/// is decelerated as a whole by σ_pl, which delays the shock by up to ~5% for M̄ = 0.5).
fn plastic_limit(mass_ratio: f64) {
    let (mat, h, target) = reference(mass_ratio);
    let cfg = FeConfig {
        elements: 200,
        modulus_scale: 1e4,
        plateau_fraction: 1e-4,
        ..FeConfig::default()
    };
    let out = 1e-6;
    let fe = run(&mat, h, target, &cfg, out);
    let i0 = fe.initial_momentum;
    // Eq. 22.
    let i_bar = fe.final_target_impulse() / i0;
    let eq22 = plastic_collision_impulse_ratio(mass_ratio).unwrap();
    assert!(
        (i_bar / eq22 - 1.0).abs() < 0.01,
        "M̄ = {mass_ratio}: Ī_t^ss = {i_bar}, Eq. 22 = {eq22}"
    );
    // Eq. 23: the ODE ends at Eq. 23's time (tests/ode.rs); here FE and ODE histories are
    // compared under the same steady-state-time rule (docs/physics.md §5: within 1% of the final I_t).
    let ode = run_ode(&mat, V0, h, target, out).unwrap().history;
    let t_fe = common::settle_time(&fe, 0.01) * V0 / h;
    let t_ode = common::settle_time(&ode, 0.01) * V0 / h;
    assert!(
        (t_fe / t_ode - 1.0).abs() < 0.01,
        "M̄ = {mass_ratio}: t̂_ss FE = {t_fe}, ODE = {t_ode}"
    );
    // The whole impulse history follows the analytic plastic collision within 1% of I_0.
    let pc = PlasticCollision::new(&mat, V0, h, target).unwrap();
    for k in 0..fe.len() {
        let exact = pc.state(fe.time[k]).target_impulse;
        let dev = (fe.target_impulse[k] - exact).abs() / i0;
        assert!(
            dev < 0.01,
            "M̄ = {mass_ratio}, t = {}: |ΔI_t|/I_0 = {dev}",
            fe.time[k]
        );
    }
    assert!(common::momentum_error(&fe) < 1e-12);
}

#[test]
fn plastic_limit_light_targets() {
    plastic_limit(0.5);
    plastic_limit(1.0);
}

#[test]
fn plastic_limit_medium_targets() {
    plastic_limit(2.0);
    plastic_limit(4.0);
}

#[test]
fn plastic_limit_heavy_targets() {
    plastic_limit(8.0);
    plastic_limit(16.0);
}

/// Doubling the element count changes Ī_t^ss by less than 0.5% (reference free target and
/// a fixed target with a finite column, which rebounds most).
#[test]
fn mesh_convergence_of_momentum_transfer() {
    for &(mass_ratio, fixed) in &[(1.0, false), (f64::NAN, true)] {
        let (mat, h, free) = reference(if fixed { 1.0 } else { mass_ratio });
        let target = if fixed { Target::Fixed } else { free };
        let i_bar = |n: usize| {
            let cfg = FeConfig {
                elements: n,
                ..FeConfig::default()
            };
            let hist = run(&mat, h, target, &cfg, 2e-6);
            hist.final_target_impulse() / hist.initial_momentum
        };
        let (coarse, fine) = (i_bar(400), i_bar(800));
        assert!(
            (fine / coarse - 1.0).abs() < 0.005,
            "fixed = {fixed}: Ī_t^ss = {coarse} (400), {fine} (800)"
        );
    }
}

#[test]
fn momentum_is_conserved_and_records_are_consistent() {
    let (mat, h, target) = reference(1.0);
    let m_t = M_S;
    let cfg = FeConfig {
        elements: 300,
        ..FeConfig::default()
    };
    let hist = run(&mat, h, target, &cfg, 1e-6);
    assert!(common::momentum_error(&hist) < 1e-12);
    for k in 0..hist.len() {
        // Free target: impulse received = M_t v_t.
        let p = m_t * hist.target_velocity[k];
        assert!((hist.target_impulse[k] - p).abs() < 1e-12 * hist.initial_momentum);
        assert!(hist.residual_momentum[k] >= 0.0 && hist.kinetic_energy[k] >= 0.0);
        assert_eq!(hist.inflow_impulse[k], 0.0);
    }
    // Pressure integrates exactly to the impulse record.
    let total: f64 = (1..hist.len())
        .map(|k| hist.pressure[k] * (hist.time[k] - hist.time[k - 1]))
        .sum();
    assert_relative_eq!(total, hist.final_target_impulse(), max_relative = 1e-12);
    assert!(hist.pressure.iter().all(|&p| p >= 0.0));
    // Initial row.
    assert_eq!(hist.time[0], 0.0);
    assert_relative_eq!(hist.foam_momentum[0], M_S * V0, max_relative = 1e-12);
    assert_relative_eq!(
        hist.kinetic_energy[0],
        0.5 * M_S * V0 * V0,
        max_relative = 1e-12
    );
    // Energy is not created: KE of foam + target never exceeds the initial KE.
    for k in 0..hist.len() {
        let ke_t = 0.5 * m_t * hist.target_velocity[k].powi(2);
        assert!(hist.kinetic_energy[k] + ke_t <= hist.kinetic_energy[0] * (1.0 + 1e-12));
    }
}

#[test]
fn semi_infinite_column_accounts_for_inflow() {
    let mat = FoamMaterial::reference(0.3);
    let cfg = FeConfig {
        elements: 300,
        ..FeConfig::default()
    };
    let hist = run_fe(
        &mat,
        V0,
        Column::SemiInfinite,
        Target::Fixed,
        &cfg,
        1e-4,
        1e-6,
    )
    .unwrap();
    assert!(!hist.reached_steady);
    assert!(common::momentum_error(&hist) < 1e-12);
    assert!(hist.inflow_impulse.last().unwrap().abs() > 0.0);
}
