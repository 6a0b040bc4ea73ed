//! Bad parameters give the documented error, with the parameter's name, value and range.

use foam::closed;
use foam::{run_fe, run_ode, Column, FeConfig, FoamError, FoamMaterial, Target};

fn fe(
    mat: &FoamMaterial,
    v0: f64,
    column: Column,
    target: Target,
    cfg: &FeConfig,
    end: f64,
    out: f64,
) -> FoamError {
    run_fe(mat, v0, column, target, cfg, end, out).expect_err("bad input must be rejected")
}

fn name_of(err: &FoamError) -> &'static str {
    match err {
        FoamError::InvalidParameter { name, .. }
        | FoamError::InvalidCount { name, .. }
        | FoamError::InvalidDerived { name, .. } => name,
        FoamError::DensityNotBelowMaximum { .. } => "material.rel_density",
        FoamError::WorkLimit { .. } => "work",
        FoamError::OutputLimit { .. } => "output",
        FoamError::CoreCollapsed { .. } => "core",
    }
}

#[test]
fn material_errors_name_the_field() {
    let good = FoamMaterial::reference(0.2);
    let col = Column::Finite { height: 0.1 };
    let cfg = FeConfig::default();
    let cases: Vec<(FoamMaterial, &str)> = vec![
        (
            FoamMaterial {
                rho_s: -1.0,
                ..good
            },
            "material.rho_s",
        ),
        (
            FoamMaterial {
                rel_density: 0.0,
                ..good
            },
            "material.rel_density",
        ),
        (
            FoamMaterial {
                rel_density: f64::NAN,
                ..good
            },
            "material.rel_density",
        ),
        (
            FoamMaterial {
                rho_max: 1.5,
                ..good
            },
            "material.rho_max",
        ),
        (FoamMaterial { kn: 0.0, ..good }, "material.kn"),
        (
            FoamMaterial {
                thickness: f64::INFINITY,
                ..good
            },
            "material.thickness",
        ),
        (
            FoamMaterial {
                diameter: -2e-4,
                ..good
            },
            "material.diameter",
        ),
    ];
    for (mat, name) in cases {
        let err = fe(&mat, 500.0, col, Target::Fixed, &cfg, 1e-4, 1e-6);
        assert_eq!(name_of(&err), name, "{err}");
        let msg = err.to_string();
        assert!(msg.contains(name) && msg.contains("must be"), "{msg}");
        assert!(run_ode(&mat, 500.0, 0.1, Target::Fixed, 1e-6).is_err());
    }
}

#[test]
fn density_at_or_above_maximum_is_rejected() {
    let mat = FoamMaterial {
        rel_density: 0.95,
        ..FoamMaterial::reference(0.2)
    };
    let err = run_ode(&mat, 500.0, 0.1, Target::Fixed, 1e-6).unwrap_err();
    assert_eq!(
        err,
        FoamError::DensityNotBelowMaximum {
            rel_density: 0.95,
            rho_max: 0.9
        }
    );
    assert!(err.to_string().contains("0.95") && err.to_string().contains("0.9"));
    assert!(matches!(
        closed::densification_strain(0.9, 0.9),
        Err(FoamError::DensityNotBelowMaximum { .. })
    ));
}

#[test]
fn run_arguments_are_validated() {
    let mat = FoamMaterial::reference(0.2);
    let col = Column::Finite { height: 0.1 };
    let cfg = FeConfig::default();
    let t = Target::Fixed;
    let err = fe(&mat, -500.0, col, t, &cfg, 1e-4, 1e-6);
    assert_eq!(
        err,
        FoamError::InvalidParameter {
            name: "v0",
            value: -500.0,
            allowed: "finite and > 0"
        }
    );
    assert_eq!(err.to_string(), "invalid v0 = -5e2: must be finite and > 0");
    let bad_h = Column::Finite { height: 0.0 };
    assert_eq!(
        name_of(&fe(&mat, 500.0, bad_h, t, &cfg, 1e-4, 1e-6)),
        "column.height"
    );
    let bad_t = Target::Free { areal_mass: -1.0 };
    assert_eq!(
        name_of(&fe(&mat, 500.0, col, bad_t, &cfg, 1e-4, 1e-6)),
        "target.areal_mass"
    );
    assert_eq!(
        name_of(&fe(&mat, 500.0, col, t, &cfg, 0.0, 1e-6)),
        "end_time"
    );
    assert_eq!(
        name_of(&fe(&mat, 500.0, col, t, &cfg, 1e-4, f64::NAN)),
        "output_interval"
    );
    assert_eq!(
        name_of(&run_ode(&mat, 500.0, 0.1, bad_t, 1e-6).unwrap_err()),
        "target.areal_mass"
    );
    assert_eq!(
        name_of(&run_ode(&mat, 500.0, 0.1, t, -1e-6).unwrap_err()),
        "output_interval"
    );
}

#[test]
fn fe_config_is_validated() {
    let mat = FoamMaterial::reference(0.2);
    let col = Column::Finite { height: 0.1 };
    let t = Target::Fixed;
    let base = FeConfig::default();
    let cases: Vec<(FeConfig, &str)> = vec![
        (
            FeConfig {
                elements: 1,
                ..base
            },
            "cfg.elements",
        ),
        (
            FeConfig {
                shock_width: Some(0.0),
                ..base
            },
            "cfg.shock_width",
        ),
        (
            FeConfig {
                modulus_scale: -1.0,
                ..base
            },
            "cfg.modulus_scale",
        ),
        (
            FeConfig {
                plateau_fraction: 1.0,
                ..base
            },
            "cfg.plateau_fraction",
        ),
        (
            FeConfig {
                courant: 1.5,
                ..base
            },
            "cfg.courant",
        ),
        (
            FeConfig {
                bulk_viscosity: -0.1,
                ..base
            },
            "cfg.bulk_viscosity",
        ),
        (
            FeConfig {
                steady_tolerance: 0.0,
                ..base
            },
            "cfg.steady_tolerance",
        ),
        (
            FeConfig {
                steady_hold: Some(-1.0),
                ..base
            },
            "cfg.steady_hold",
        ),
        (
            FeConfig {
                max_work: f64::NAN,
                ..base
            },
            "cfg.max_work",
        ),
    ];
    for (cfg, name) in cases {
        let err = fe(&mat, 500.0, col, t, &cfg, 1e-4, 1e-6);
        assert_eq!(name_of(&err), name, "{err}");
    }
    let err = fe(
        &mat,
        500.0,
        col,
        t,
        &FeConfig {
            elements: 1,
            ..base
        },
        1e-4,
        1e-6,
    );
    assert_eq!(
        err.to_string(),
        "invalid cfg.elements = 1: must be in [2, 10000000]"
    );
}

#[test]
fn oversized_runs_are_refused_before_allocating() {
    let mat = FoamMaterial::reference(0.2);
    let col = Column::Finite { height: 0.25 };
    let cfg = FeConfig {
        elements: 1_000_000,
        ..FeConfig::default()
    };
    let err = fe(&mat, 500.0, col, Target::Fixed, &cfg, 1.0, 1e-6);
    assert!(matches!(err, FoamError::WorkLimit { .. }), "{err}");
    let err = fe(
        &mat,
        500.0,
        col,
        Target::Fixed,
        &FeConfig::default(),
        1e3,
        1e-6,
    );
    assert!(matches!(err, FoamError::OutputLimit { .. }), "{err}");
}

#[test]
fn closed_forms_reject_bad_input() {
    assert!(closed::steady_pressure(540.0, 500.0, 0.0, 0.7).is_err());
    assert!(closed::steady_pressure(540.0, 500.0, 1e9, 1.0).is_err());
    assert!(closed::plastic_collision_impulse_ratio(0.0).is_err());
    assert!(closed::plastic_collision_time(0.7, -1.0).is_err());
    assert!(closed::single_particle_impulse_ratio(1.0, 1.5).is_err());
    assert!(closed::ViscousTransient::new(540.0, 500.0, -1.0, 0.7).is_err());
    assert!(closed::steady_pressure_with_plateau(540.0, 500.0, 1e9, 0.7, 1e30).is_err());
    assert!(closed::foam_modulus(7.3e6, 0.0).is_err());
    assert!(closed::normalised_velocity(500.0, 2700.0, 1e-3, -1.0).is_err());
    assert!(Target::free_with_mass_ratio(0.0, 135.0).is_err());
}
