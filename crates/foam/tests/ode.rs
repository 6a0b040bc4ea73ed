//! The plastic-collision ODE (Eqs. 21a–c) against its analytic solution and Eqs. 22–23.

use approx::assert_relative_eq;
use foam::closed::{plastic_collision_impulse_ratio, plastic_collision_time};
use foam::{run_ode, FoamMaterial, PlasticCollision, Target};

const V0: f64 = 500.0;
const M_S: f64 = 135.0;

fn case(rel_density: f64, mass_ratio: f64) -> (FoamMaterial, f64, Target) {
    let mat = FoamMaterial::reference(rel_density);
    let h = mat.height_for_areal_mass(M_S).unwrap();
    (
        mat,
        h,
        Target::free_with_mass_ratio(mass_ratio, M_S).unwrap(),
    )
}

#[test]
fn ode_reproduces_eqs_22_and_23() {
    for &rb in &[0.1, 0.2, 0.4] {
        for &m in &[0.5, 1.0, 2.0, 4.0, 8.0, 16.0] {
            let (mat, h, target) = case(rb, m);
            let out = run_ode(&mat, V0, h, target, 2e-6).unwrap();
            let hist = &out.history;
            assert!(hist.reached_steady);
            let i_bar = hist.final_target_impulse() / hist.initial_momentum;
            let t_hat = hist.end_time * V0 / h;
            let eq22 = plastic_collision_impulse_ratio(m).unwrap();
            let eq23 = plastic_collision_time(mat.densification_strain().unwrap(), m).unwrap();
            assert_relative_eq!(i_bar, eq22, max_relative = 1e-6);
            assert_relative_eq!(t_hat, eq23, max_relative = 1e-6);
            assert_relative_eq!(*out.shock_position.last().unwrap(), h, max_relative = 1e-12);
        }
    }
}

#[test]
fn ode_matches_analytic_solution_at_every_row() {
    for &m in &[0.05, 1.0, 16.0] {
        let (mat, h, target) = case(0.2, m);
        let pc = PlasticCollision::new(&mat, V0, h, target).unwrap();
        let out = run_ode(&mat, V0, h, target, 1e-5).unwrap();
        let hist = &out.history;
        let i0 = hist.initial_momentum;
        let sigma0 = mat.density() * V0 * V0 / mat.densification_strain().unwrap();
        for k in 0..hist.len() {
            let exact = pc.state(hist.time[k].min(pc.end_time()));
            assert!((hist.target_velocity[k] - exact.target_velocity).abs() < 1e-9 * V0);
            assert!((out.shock_position[k] - exact.shock_position).abs() < 1e-9 * h);
            assert!((hist.target_impulse[k] - exact.target_impulse).abs() < 1e-9 * i0);
            assert!(
                (out.shock_stress[k] - exact.shock_stress).abs() < 1e-9 * sigma0,
                "M̄ {m} row {k}/{}: {} vs {}",
                hist.len(),
                out.shock_stress[k],
                exact.shock_stress
            );
            // Momentum: foam + target = I_0 (Eq. 21 first integral).
            assert!((hist.foam_momentum[k] + hist.target_impulse[k] - i0).abs() < 1e-9 * i0);
        }
        // The interval-averaged pressure integrates exactly to the impulse record.
        let total: f64 = (1..hist.len())
            .map(|k| hist.pressure[k] * (hist.time[k] - hist.time[k - 1]))
            .sum();
        assert_relative_eq!(total, hist.final_target_impulse(), max_relative = 1e-12);
        assert_relative_eq!(pc.end_time(), hist.end_time, max_relative = 1e-9);
    }
}

#[test]
fn ode_fixed_target_is_the_rigid_steady_state() {
    let mat = FoamMaterial::reference(0.3);
    let h = 0.1;
    let out = run_ode(&mat, V0, h, Target::Fixed, 1e-5).unwrap();
    let hist = &out.history;
    let ed = mat.densification_strain().unwrap();
    let sigma = mat.density() * V0 * V0 / ed; // Eq. 15 with E → ∞
    for k in 1..hist.len() {
        assert_relative_eq!(hist.pressure[k], sigma, max_relative = 1e-9);
        assert_eq!(hist.target_velocity[k], 0.0);
    }
    assert_relative_eq!(hist.end_time, ed * h / V0, max_relative = 1e-9);
    assert_relative_eq!(
        hist.final_target_impulse(),
        hist.initial_momentum,
        max_relative = 1e-9
    );
}

#[test]
fn ode_extreme_mass_ratios_terminate_accurately() {
    for &m in &[1e-6, 1e6] {
        let (mat, h, target) = case(0.2, m);
        let pc = PlasticCollision::new(&mat, V0, h, target).unwrap();
        let out = run_ode(&mat, V0, h, target, pc.end_time() / 100.0).unwrap();
        let hist = &out.history;
        assert!(hist.steps < 100_000, "{} steps", hist.steps);
        let i_bar = hist.final_target_impulse() / hist.initial_momentum;
        assert_relative_eq!(
            i_bar,
            plastic_collision_impulse_ratio(m).unwrap(),
            max_relative = 1e-6
        );
        let eq23 = plastic_collision_time(mat.densification_strain().unwrap(), m).unwrap();
        assert_relative_eq!(hist.end_time * V0 / h, eq23, max_relative = 1e-6);
    }
}
