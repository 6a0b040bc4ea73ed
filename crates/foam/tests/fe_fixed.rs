//! FE foam model on a fixed target with a semi-infinite column (problem A): steady
//! pressure (Eq. 15) and the initial viscous transient (Eqs. A11–A15).

mod common;

use foam::closed::{steady_pressure, steady_pressure_with_plateau, ViscousTransient};
use foam::{fe_setup, run_fe, Column, FeConfig, FoamMaterial, Target};

/// Mean FE pressure over 200 ≤ t̄ ≤ 400 against Eq. 15 (1%) and against the jump
/// conditions of the FE model itself, which include σ_pl (0.3%).
fn check_steady(rel_density: f64, v_bar: f64) {
    let mat = FoamMaterial::reference(rel_density);
    let v0 = mat.velocity_from_normalised(v_bar).unwrap();
    let t_unit = mat.diameter / v0; // t̄ = 1
    let end = 400.0 * t_unit;
    let out = end / 400.0;
    let cfg = FeConfig {
        elements: 400,
        ..FeConfig::default()
    };
    let setup = fe_setup(
        &mat,
        v0,
        Column::SemiInfinite,
        Target::Fixed,
        &cfg,
        end,
        out,
    )
    .unwrap();
    let hist = run_fe(
        &mat,
        v0,
        Column::SemiInfinite,
        Target::Fixed,
        &cfg,
        end,
        out,
    )
    .unwrap();
    let p = hist.mean_pressure(200.0 * t_unit, 400.0 * t_unit).unwrap();
    let rho = mat.density();
    let p15 = steady_pressure(rho, v0, setup.modulus, setup.eps_d).unwrap();
    let p_model =
        steady_pressure_with_plateau(rho, v0, setup.modulus, setup.eps_d, setup.plateau).unwrap();
    let dev15 = p / p15 - 1.0;
    let dev_model = p / p_model - 1.0;
    assert!(
        dev15.abs() < 0.01,
        "rho_bar {rel_density}, v_bar {v_bar}: FE p/p_Eq15 - 1 = {dev15:.5}"
    );
    assert!(
        dev_model.abs() < 0.003,
        "rho_bar {rel_density}, v_bar {v_bar}: FE p/p_model - 1 = {dev_model:.5}"
    );
    assert!(common::momentum_error(&hist) < 1e-12);
}

#[test]
fn steady_pressure_low_density() {
    check_steady(0.1, 0.1);
    check_steady(0.1, 0.6);
}

#[test]
fn steady_pressure_reference_density() {
    check_steady(0.2, 0.304);
    check_steady(0.3, 0.3);
}

#[test]
fn steady_pressure_high_density() {
    check_steady(0.5, 0.1);
    check_steady(0.5, 0.6);
}

/// Stiff foam (E × 100), 20 elements per shock width: the wall pressure decays as t^−1/2
/// (Eq. A11) and reaches Eq. A15 at t_c of Eq. A14.
#[test]
fn initial_transient_eqs_a11_to_a15() {
    let mat = FoamMaterial::reference(0.2);
    let v0 = 500.0;
    let probe = FeConfig {
        elements: 100,
        modulus_scale: 100.0,
        ..FeConfig::default()
    };
    let rho = mat.density();
    let eps_d = mat.densification_strain().unwrap();
    let base = fe_setup(
        &mat,
        v0,
        Column::SemiInfinite,
        Target::Fixed,
        &probe,
        1.0,
        1.0,
    )
    .unwrap();
    let tr = ViscousTransient::new(rho, v0, base.viscosity, eps_d).unwrap();
    let tc = tr.end_time();
    let (end, out) = (1.5 * tc, tc / 100.0);
    let len = fe_setup(
        &mat,
        v0,
        Column::SemiInfinite,
        Target::Fixed,
        &probe,
        end,
        out,
    )
    .unwrap()
    .column_length;
    let cfg = FeConfig {
        elements: (len / (base.shock_width / 20.0)).ceil() as usize,
        ..probe
    };
    let hist = run_fe(
        &mat,
        v0,
        Column::SemiInfinite,
        Target::Fixed,
        &cfg,
        end,
        out,
    )
    .unwrap();
    // Interval averages of the FE pressure against interval averages of Eq. A11.
    let ratio = |k: usize| {
        let (a, b) = (hist.time[k - 1], hist.time[k]);
        hist.pressure[k] / ((tr.impulse(b) - tr.impulse(a)) / (b - a))
    };
    for k in [10, 20, 40, 60, 80, 100] {
        let r = ratio(k);
        assert!(
            (r - 1.0).abs() < 0.05,
            "t/t_c = {}: p/p_A11 = {r}",
            hist.time[k] / tc
        );
    }
    // Slope of log p against log t between 0.2 t_c and 0.8 t_c.
    let (k1, k2) = (20, 80);
    let slope = (hist.pressure[k2] / hist.pressure[k1]).ln()
        / ((hist.time[k2] + hist.time[k2 - 1]) / (hist.time[k1] + hist.time[k1 - 1])).ln();
    assert!((slope + 0.5).abs() < 0.025, "d ln p / d ln t = {slope}");
    // At t_c (row 100 ends at t_c): Eq. A15.
    let r15 = hist.pressure[100] / tr.end_pressure();
    assert!((r15 - 1.0).abs() < 0.05, "p(t_c)/p_A15 = {r15}");
}
