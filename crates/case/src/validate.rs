//! [`CaseFile::validate`]: one check per case section, in a fixed order (the first failing
//! check is the error reported), then the checks that span sections.
//!
//! Order: `[particles]` (D, b, ρ_s, K_n, K_s/K_n); the contact laws of `[particles]`,
//! `[side_walls]` and `[target]` (every e, then every μ); `[column]`; `[target]` (kind and
//! mass); `[run]`; `[foam]`; the resolved values are recorded; `[model]` (a DEM run needs a
//! finite disc mass and a countable number of steps).

use crate::error::CaseError;
use crate::spec::{
    BackFile, Case, CaseFile, ColumnFile, EndFile, FoamFile, Height, HeightFile, ModelKind,
    ParticlesFile, RunFile, Sides, TargetFile, TargetKindFile, TargetSpec,
};

fn bad(name: &'static str, value: f64, allowed: &str) -> CaseError {
    CaseError::InvalidParameter {
        name,
        value,
        allowed: allowed.to_string(),
    }
}

fn positive(name: &'static str, v: f64) -> Result<f64, CaseError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(bad(name, v, "must be a positive number"))
    }
}

/// What `[particles]` resolves to (SI units).
struct Particles {
    /// D [m].
    d: f64,
    /// b [m].
    b: f64,
    /// ρ_s [kg/m³].
    rho_s: f64,
    /// K_n [N/m].
    kn: f64,
}

/// What `[column]` resolves to.
struct Column {
    /// ρ̄.
    rel: f64,
    /// v0 [m/s].
    v0: f64,
    /// W/D.
    width_d: f64,
    /// H.
    height: Height,
    /// M_s = ρ̄ρ_sH [kg/m²] of a finite column.
    ms: Option<f64>,
}

/// What `[run]` resolves to.
struct RunTimes {
    /// End time [s].
    end_time: f64,
    /// End time in t̄.
    end_t_bar: f64,
    /// Output interval [s].
    output_interval: f64,
    /// Profile times in t̄ as recorded (defaults filled in).
    profile_t_bar: Vec<f64>,
    /// Snapshot times in t̄ as recorded (sorted, repeats dropped).
    snap_t_bar: Vec<f64>,
}

impl CaseFile {
    /// Validate every key and resolve derived values (SI units). Fills in the resolved file so
    /// that both `velocity` and `normalised_velocity`, and `height` and `areal_mass` (finite
    /// columns), are recorded.
    pub fn validate(&self) -> Result<Case, CaseError> {
        let mut f = self.clone();
        let p = validate_particles(&f.particles)?;
        validate_contact_laws(&f)?;
        let col = validate_column(&f.column, f.velocity_scale(), &p, f.target.kind)?;
        let target = validate_target(&mut f.target, col.ms, f.column.sides)?;
        let target = sandwich(&f, target)?;
        let t_unit = p.d / col.v0;
        let run = validate_run(&f.run, p.d, col.v0, col.height)?;
        validate_foam(&f.foam, col.rel)?;
        record_resolved(&mut f, &col, &run, p.d);
        let case = Case {
            diameter: p.d,
            thickness: p.b,
            density: p.rho_s,
            kn: p.kn,
            ks: p.kn * f.particles.stiffness_ratio,
            rel_density: col.rel,
            v0: col.v0,
            width: col.width_d * p.d,
            height: col.height,
            sides: f.column.sides,
            target,
            end_time: run.end_time,
            end_steady: f.run.end == EndFile::Steady,
            output_interval: run.output_interval,
            profile_times: run.profile_t_bar.iter().map(|t| t * t_unit).collect(),
            snapshot_times: run.snap_t_bar.iter().map(|t| t * t_unit).collect(),
            model: f.model.kind,
            file: f,
        };
        validate_model(&case, t_unit)?;
        Ok(case)
    }
}

/// `[particles]`: D, b, ρ_s and K_n positive, K_s/K_n zero or positive.
fn validate_particles(p: &ParticlesFile) -> Result<Particles, CaseError> {
    let d = positive("particles.diameter", p.diameter)?;
    let b = positive("particles.thickness", p.thickness)?;
    let rho_s = positive("particles.density", p.density)?;
    let kn = positive("particles.stiffness", p.stiffness)?;
    if !(p.stiffness_ratio.is_finite() && p.stiffness_ratio >= 0.0) {
        return Err(bad(
            "particles.stiffness_ratio",
            p.stiffness_ratio,
            "must be zero or positive (K_s/K_n, default 2/7)",
        ));
    }
    Ok(Particles { d, b, rho_s, kn })
}

/// The contact laws of `[particles]`, `[side_walls]` and `[target]` (a cross-section check):
/// every restitution in (0, 1], then every friction coefficient zero or positive.
fn validate_contact_laws(f: &CaseFile) -> Result<(), CaseError> {
    for (name, e) in [
        ("particles.restitution", f.particles.restitution),
        ("side_walls.restitution", f.side_walls.restitution),
        ("target.restitution", f.target.restitution),
    ] {
        if !(e > 0.0 && e <= 1.0) {
            return Err(bad(name, e, "must be in (0, 1]"));
        }
    }
    for (name, mu) in [
        ("particles.friction", f.particles.friction),
        ("side_walls.friction", f.side_walls.friction),
        ("target.friction", f.target.friction),
    ] {
        if !(mu.is_finite() && mu >= 0.0) {
            return Err(bad(name, mu, "must be zero or positive"));
        }
    }
    Ok(())
}

/// `[column]`: ρ̄, v0 (from `velocity` or `normalised_velocity`, Eq. 11, with the velocity
/// scale `vs`), W and H (from `height` or `areal_mass`; the default depends on the target).
fn validate_column(
    c: &ColumnFile,
    vs: f64,
    p: &Particles,
    target: TargetKindFile,
) -> Result<Column, CaseError> {
    let rel = c.relative_density;
    if !(rel > 0.0 && rel <= 0.55) {
        return Err(bad(
            "column.relative_density",
            rel,
            "must be in (0, 0.55] (non-touching random packings exist up to about 0.55)",
        ));
    }
    let v0 = column_velocity(c, vs)?;
    let width_d = c.width;
    if !(width_d.is_finite() && width_d >= 2.0) {
        return Err(bad(
            "column.width",
            width_d,
            "must be at least 2 (diameters)",
        ));
    }
    let height = column_height(c, p, target)?;
    let ms = match height {
        Height::Finite(h) => Some(rel * p.rho_s * h),
        Height::SemiInfinite => None,
    };
    Ok(Column {
        rel,
        v0,
        width_d,
        height,
        ms,
    })
}

/// v0 [m/s] from `column.velocity` or `column.normalised_velocity` (500 m/s by default).
fn column_velocity(c: &ColumnFile, vs: f64) -> Result<f64, CaseError> {
    Ok(match (c.velocity, c.normalised_velocity) {
        // A resolved case.toml records both; accept them when they agree.
        (Some(v), Some(nv)) if (v - nv * vs).abs() <= 1e-9 * v.abs() => {
            positive("column.velocity", v)?
        }
        (Some(_), Some(_)) => {
            return Err(CaseError::Conflict {
                keys: "column.velocity and column.normalised_velocity",
                hint: "give only one of them",
            })
        }
        (Some(v), None) => positive("column.velocity", v)?,
        (None, Some(nv)) => positive("column.normalised_velocity", nv)? * vs,
        (None, None) => 500.0,
    })
}

/// H from `column.height` or `column.areal_mass`; without either, semi-infinite for a fixed
/// target and the paper's problem B column (M_s = 135 kg/m²) for a free one.
fn column_height(
    c: &ColumnFile,
    p: &Particles,
    target: TargetKindFile,
) -> Result<Height, CaseError> {
    let (d, rel, rho_s) = (p.d, c.relative_density, p.rho_s);
    let height = match (&c.height, c.areal_mass) {
        (Some(_), Some(_)) => {
            return Err(CaseError::Conflict {
                keys: "column.height and column.areal_mass",
                hint: "give only one of them",
            })
        }
        (Some(HeightFile::Diameters(h)), None) => {
            if !(h.is_finite() && *h >= 1.0) {
                return Err(bad(
                    "column.height",
                    *h,
                    "must be at least 1 (diameters) or \"semi-infinite\"",
                ));
            }
            Height::Finite(h * d)
        }
        (Some(HeightFile::Word(w)), None) if w == "semi-infinite" => Height::SemiInfinite,
        (Some(HeightFile::Word(w)), None) => {
            return Err(CaseError::BadWord {
                key: "column.height",
                value: crate::error::quote(w),
                allowed: "a number of diameters or \"semi-infinite\"",
            })
        }
        (None, Some(ms)) => Height::Finite(positive("column.areal_mass", ms)? / (rel * rho_s)),
        (None, None) => match target {
            TargetKindFile::Fixed => Height::SemiInfinite,
            // The paper's problem B column: M_s = 135 kg/m².
            TargetKindFile::Free | TargetKindFile::Sandwich => {
                Height::Finite(135.0 / (rel * rho_s))
            }
        },
    };
    // case.toml records H in D: a height from an areal mass must also be finite and >= 1 D.
    if let Height::Finite(h) = height {
        if !(h.is_finite() && h >= d) {
            return Err(bad(
                c.areal_mass
                    .map_or("column.height", |_| "column.areal_mass"),
                c.areal_mass.unwrap_or(h / d),
                &format!(
                    "gives H = {} D: the column must be finite and at least 1 D high \
                     (M_s >= {} kg/m²)",
                    h / d,
                    rel * rho_s * d
                ),
            ));
        }
    }
    Ok(height)
}

/// `[target]`: a fixed target has no mass; a free one needs a finite, walled or periodic
/// column and one of `mass_ratio` (M̄ = M_t/M_s, Eq. 19b) and `areal_mass` (M_t), both of
/// which are recorded.
fn validate_target(
    t: &mut TargetFile,
    ms: Option<f64>,
    sides: Sides,
) -> Result<TargetSpec, CaseError> {
    let sandwich_keys =
        t.front_areal_mass.is_some() || t.back_areal_mass.is_some() || t.back.is_some();
    if t.kind != TargetKindFile::Sandwich && sandwich_keys {
        return Err(CaseError::Conflict {
            keys: "target.front_areal_mass/back_areal_mass/back without target.kind = \"sandwich\"",
            hint: "set target.kind = \"sandwich\" or remove the sandwich keys",
        });
    }
    match t.kind {
        TargetKindFile::Sandwich => {
            if t.mass_ratio.is_some() || t.areal_mass.is_some() {
                return Err(CaseError::Conflict {
                    keys: "target.mass_ratio/target.areal_mass with target.kind = \"sandwich\"",
                    hint: "give the faces' masses as target.front_areal_mass and target.back_areal_mass",
                });
            }
            if ms.is_none() {
                return Err(CaseError::Conflict { keys: "target.kind = \"sandwich\" and column.height = \"semi-infinite\"", hint: "a sandwich target needs a finite column: set column.height (in D) or column.areal_mass" });
            }
            if sides == Sides::Open {
                return Err(CaseError::Conflict {
                    keys: "target.kind = \"sandwich\" and column.sides = \"open\"",
                    hint: "a sandwich spans the column's width: use side walls or periodic sides",
                });
            }
            // The structure itself is checked with [core], in `sandwich`.
            Ok(TargetSpec::Fixed)
        }
        TargetKindFile::Fixed => {
            if t.mass_ratio.is_some() || t.areal_mass.is_some() {
                return Err(CaseError::Conflict {
                    keys: "target.mass_ratio/target.areal_mass with target.kind = \"fixed\"",
                    hint: "set target.kind = \"free\" or remove the mass",
                });
            }
            Ok(TargetSpec::Fixed)
        }
        TargetKindFile::Free => {
            let Some(ms) = ms else {
                return Err(CaseError::Conflict { keys: "target.kind = \"free\" and column.height = \"semi-infinite\"", hint: "a free target needs a finite column: set column.height (in D) or column.areal_mass" });
            };
            if sides == Sides::Open {
                return Err(CaseError::Conflict {
                    keys: "target.kind = \"free\" and column.sides = \"open\"",
                    hint: "an unconstrained column hits a fixed half-space target",
                });
            }
            let mt = target_mass(t, ms)?;
            t.mass_ratio = Some(mt / ms);
            t.areal_mass = Some(mt);
            Ok(TargetSpec::Free { areal_mass: mt })
        }
    }
}

/// A sandwich target from `[target]` and `[core]` (`target` as `validate_target` left it), or
/// the error naming what is missing or misplaced. The foam models take no sandwich yet.
fn sandwich(f: &CaseFile, target: TargetSpec) -> Result<TargetSpec, CaseError> {
    let t = &f.target;
    if t.kind != TargetKindFile::Sandwich {
        if f.core.is_some() {
            return Err(CaseError::Conflict {
                keys: "[core] without target.kind = \"sandwich\"",
                hint: "set target.kind = \"sandwich\" or remove the [core] section",
            });
        }
        return Ok(target);
    }
    let Some(core) = &f.core else {
        return Err(CaseError::Conflict {
            keys: "target.kind = \"sandwich\" without [core]",
            hint: "add a [core] section (thickness, density, crush_stress, densification_strain, modulus, elements)",
        });
    };
    if f.model.kind == ModelKind::FoamAnalytic {
        return Err(CaseError::Conflict {
            keys: "target.kind = \"sandwich\" with model.kind = \"foam-analytic\"",
            hint:
                "no closed form covers a sandwich target: use model.kind = \"foam-fe\" or \"dem\"",
        });
    }
    let need = |v: Option<f64>, key: &'static str| {
        v.ok_or(CaseError::Conflict {
            keys: key,
            hint: "a sandwich needs both faces' areal masses [kg/m²]",
        })
    };
    let spec = foam::sandwich::SandwichSpec {
        front_areal_mass: need(
            t.front_areal_mass,
            "target.kind = \"sandwich\" without target.front_areal_mass",
        )?,
        back_areal_mass: need(
            t.back_areal_mass,
            "target.kind = \"sandwich\" without target.back_areal_mass",
        )?,
        back: match t.back.unwrap_or(BackFile::Free) {
            BackFile::Free => foam::sandwich::Back::Free,
            BackFile::Supported => foam::sandwich::Back::Supported,
        },
        core: foam::sandwich::CoreSpec {
            thickness: core.thickness,
            density: core.density,
            crush_stress: core.crush_stress,
            densification_strain: core.densification_strain,
            modulus: core.modulus,
            elements: core.elements,
        },
    };
    spec.validate().map_err(CaseError::Sandwich)?;
    Ok(TargetSpec::Sandwich(spec))
}

/// M_t [kg/m²] of a free target over a column of areal mass `ms`.
fn target_mass(t: &TargetFile, ms: f64) -> Result<f64, CaseError> {
    Ok(match (t.mass_ratio, t.areal_mass) {
        // A resolved case.toml records both; accept them when they agree.
        (Some(r), Some(a)) if (r * ms - a).abs() <= 1e-9 * a.abs() => {
            positive("target.areal_mass", a)?
        }
        (Some(_), Some(_)) => {
            return Err(CaseError::Conflict {
                keys: "target.mass_ratio and target.areal_mass",
                hint: "give only one of them",
            })
        }
        (Some(r), None) => positive("target.mass_ratio", r)? * ms,
        (None, Some(a)) => positive("target.areal_mass", a)?,
        (None, None) => {
            return Err(CaseError::Conflict {
                keys: "target.kind = \"free\" without a mass",
                hint: "set target.mass_ratio (M_t/M_s) or target.areal_mass [kg/m²]",
            })
        }
    })
}

/// `[run]`: the end (t̄ = t v0/D, Eq. 10b, or t̂ = t v0/H, Eq. 19a), the step and output
/// settings, the neighbour-list tuning, and the profile and snapshot times.
fn validate_run(r: &RunFile, d: f64, v0: f64, height: Height) -> Result<RunTimes, CaseError> {
    let t_unit = d / v0;
    let end_time = match (r.end_t_hat, height) {
        (Some(th), Height::Finite(h)) => positive("run.end_t_hat", th)? * h / v0,
        (Some(th), Height::SemiInfinite) => {
            return Err(bad(
                "run.end_t_hat",
                th,
                "needs a finite column.height (t̂ = t v0/H); use run.end_t_bar",
            ))
        }
        (None, _) => positive("run.end_t_bar", r.end_t_bar)? * t_unit,
    };
    if !(r.dt_fraction.is_finite() && r.dt_fraction > 0.0) {
        return Err(bad(
            "run.dt_fraction",
            r.dt_fraction,
            "must be positive (Δt = dt_fraction × t_c; default 0.1)",
        ));
    }
    let output_interval = positive("run.output_interval_t_bar", r.output_interval_t_bar)? * t_unit;
    let [a, bw] = r.steady_window_t_bar;
    if !(a.is_finite() && bw.is_finite() && a >= 0.0 && bw > a) {
        return Err(bad(
            "run.steady_window_t_bar",
            a,
            "must be [a, b] with 0 ≤ a < b",
        ));
    }
    validate_run_tuning(r)?;
    let end_t_bar = end_time / t_unit;
    Ok(RunTimes {
        end_time,
        end_t_bar,
        output_interval,
        profile_t_bar: profile_times(r, end_t_bar)?,
        snap_t_bar: snapshot_times(r, end_t_bar)?,
    })
}

/// `[run]`'s neighbour-list and checkpoint settings.
fn validate_run_tuning(r: &RunFile) -> Result<(), CaseError> {
    if !(r.skin.is_finite() && r.skin > 0.0 && r.skin <= 2.0) {
        return Err(bad("run.skin", r.skin, "must be in (0, 2] diameters"));
    }
    if !(r.skin_mobile >= r.skin && r.skin_mobile <= 1.0 + 2.0 * r.skin) {
        return Err(bad(
            "run.skin_mobile",
            r.skin_mobile,
            "must be from run.skin to 1 + 2 × run.skin diameters",
        ));
    }
    if !(r.mobile_speed.is_finite() && r.mobile_speed >= 0.0) {
        return Err(bad(
            "run.mobile_speed",
            r.mobile_speed,
            "must be zero or a positive fraction of the free stream's speed",
        ));
    }
    if !(r.mobile_depth.is_finite() && r.mobile_depth >= 0.0) {
        return Err(bad(
            "run.mobile_depth",
            r.mobile_depth,
            "must be zero or a positive number of diameters",
        ));
    }
    if let Some(ce) = r.checkpoint_every_t_bar {
        if !(ce.is_finite() && ce > 0.0) {
            return Err(bad(
                "run.checkpoint_every_t_bar",
                ce,
                "must be a positive t̄ interval",
            ));
        }
    }
    Ok(())
}

/// `run.profile_times_t_bar` in t̄, recorded as given; empty: the default times of
/// [`crate::spec::default_profile_times`] (every few t̄ across the steady window).
fn profile_times(r: &RunFile, end_t_bar: f64) -> Result<Vec<f64>, CaseError> {
    let mut profile_t_bar = vec![];
    for &tp in &r.profile_times_t_bar {
        if !(tp.is_finite() && tp >= 0.0 && tp <= end_t_bar * (1.0 + 1e-12)) {
            return Err(bad(
                "run.profile_times_t_bar",
                tp,
                &format!("each time must lie in [0, {end_t_bar}] (the run's end in t̄)"),
            ));
        }
        profile_t_bar.push(tp);
    }
    if profile_t_bar.is_empty() {
        profile_t_bar = crate::spec::default_profile_times(end_t_bar, r.steady_window_t_bar);
    }
    Ok(profile_t_bar)
}

/// `run.snapshot_times_t_bar` in t̄ as given (sorted, repeats dropped), so case.toml records
/// them unchanged.
fn snapshot_times(r: &RunFile, end_t_bar: f64) -> Result<Vec<f64>, CaseError> {
    let mut snap_t_bar = vec![];
    for &ts in &r.snapshot_times_t_bar {
        if !(ts.is_finite() && ts >= 0.0 && ts <= end_t_bar * (1.0 + 1e-12)) {
            return Err(bad(
                "run.snapshot_times_t_bar",
                ts,
                &format!("each time must lie in [0, {end_t_bar}] (the run's end in t̄)"),
            ));
        }
        snap_t_bar.push(ts);
    }
    snap_t_bar.sort_by(f64::total_cmp);
    snap_t_bar.dedup();
    Ok(snap_t_bar)
}

/// `[foam]`: ρ̄_max in (ρ̄, 1] (Eq. 12), w/D and the modulus factor positive, the element count
/// within the FE solver's range.
fn validate_foam(fm: &FoamFile, rel: f64) -> Result<(), CaseError> {
    if !(fm.rho_max.is_finite() && fm.rho_max > rel && fm.rho_max <= 1.0) {
        return Err(bad(
            "foam.rho_max",
            fm.rho_max,
            &format!("must be in (column.relative_density = {rel}, 1] (Eq. 12; default 0.9)"),
        ));
    }
    positive("foam.shock_width_D", fm.shock_width_d)?;
    if !(2..=foam::fe::MAX_ELEMENTS).contains(&fm.elements) {
        return Err(bad(
            "foam.elements",
            fm.elements as f64,
            &format!("must be an integer in [2, {}]", foam::fe::MAX_ELEMENTS),
        ));
    }
    positive("foam.modulus_scale", fm.modulus_scale)?;
    Ok(())
}

/// Record the resolved values in the file: v0 and v̄0, H in D (or "semi-infinite"), the end
/// in t̄ (and t̂ for a finite column), the profile and snapshot times.
fn record_resolved(f: &mut CaseFile, col: &Column, run: &RunTimes, d: f64) {
    let vs = f.velocity_scale();
    f.column.velocity = Some(col.v0);
    f.column.normalised_velocity = Some(col.v0 / vs);
    match col.height {
        Height::Finite(h) => {
            f.column.height = Some(HeightFile::Diameters(h / d));
            f.column.areal_mass = None;
        }
        Height::SemiInfinite => f.column.height = Some(HeightFile::Word("semi-infinite".into())),
    }
    f.run.end_t_bar = run.end_t_bar;
    if let Height::Finite(h) = col.height {
        f.run.end_t_hat = Some(run.end_time * col.v0 / h);
    }
    f.run.profile_times_t_bar = run.profile_t_bar.clone();
    f.run.snapshot_times_t_bar = run.snap_t_bar.clone();
}

/// `[model]`: a DEM run must span at least one time step, and a countable number of them
/// (products of individually valid values, a huge density or a tiny stiffness, can still give
/// a Δt longer than the whole run or beyond any step count). A cross-section check of
/// `[particles]` and `[run]`.
fn validate_model(case: &Case, t_unit: f64) -> Result<(), CaseError> {
    if case.model != ModelKind::Dem {
        return Ok(());
    }
    let m = case.disc_mass();
    if !(m.is_finite() && m > 0.0) {
        return Err(bad(
            "particles.density",
            case.density,
            &format!(
                "with particles.diameter = {:e} m and particles.thickness = {:e} m gives \
                 a disc mass of {m:e} kg; use values whose product is a finite mass",
                case.diameter, case.thickness
            ),
        ));
    }
    let dt = crate::setup::time_step(case)?;
    let steps = case.end_time / dt;
    if !(dt.is_finite() && dt > 0.0 && (0.5..=1e15).contains(&steps)) {
        return Err(bad(
            "run.end_t_bar",
            case.end_time / t_unit,
            &format!(
                "gives {steps:.3e} time steps of Δt = {dt:.3e} s (Δt = run.dt_fraction × \
                 t_c from the particle stiffness, density, diameter and thickness): a \
                 run needs between 1 and 1e15 steps; check those values and the run's end"
            ),
        ));
    }
    Ok(())
}
