//! The foam analogue run from a case file (`model.kind = "foam-fe"` or `"foam-analytic"`),
//! giving the same rows ([`Row`]) and summary ([`summarise`]) as a DEM run.
//!
//! * `foam-fe`: the 1D finite element model of Appendix A ([`foam::run_fe`]): a semi-infinite
//!   column for `column.height = "semi-infinite"`, else a column of height H; fixed or free
//!   target as in the case; `foam.elements` elements, viscosity from `foam.shock_width_D`
//!   (Eq. A6), modulus Eq. (16) × `foam.modulus_scale`; a sandwich target is struck as the
//!   structure of `foam::sandwich` ([`foam::run_fe_sandwich`]), its rows carrying the
//!   structure's columns and its summary the sandwich keys.
//! * `foam-analytic`: for a fixed target the steady pressure of Eq. (15) from t = 0 (I_t = p t);
//!   for a finite column it acts until the shock reaches the top, t = ε_L H/v0 with
//!   ε_L = ε_D + p/E (Eq. 14), when I_t = I_0, and is zero after. For a free target the
//!   plastic-collision ODE (Eqs. 21a–c, [`foam::run_ode`]) until the shock reaches the top; the
//!   column then moves on with the target, so later rows hold that state.
//!
//! Row conventions as for DEM runs: areal quantities per unit target area; `ke` is the kinetic
//! energy of a slab W·b of foam [J] (the foam's areal energy × W b); `ke_rot` is 0;
//! `target_position` integrates the target velocity (trapezoidal rule between rows);
//! `target_contacts` is 1 when the foam pushed on the target during the interval, else 0.
//! `run.end = "steady"` uses the same criterion as DEM runs ([`SteadyDetector`]).

use crate::error::CaseError;
use crate::run::{summarise, RunInfo, SteadyDetector, Summary};
use crate::series::Row;
use crate::spec::{Case, Height, ModelKind, TargetSpec};
use foam::{Column, FeConfig, FeSetup, FoamHistory, FoamMaterial, Target};
use std::time::Instant;

/// The foam material of a case (ρ_s, ρ̄, `foam.rho_max`, K_n, b, D).
pub fn material(c: &Case) -> FoamMaterial {
    FoamMaterial {
        rho_s: c.density,
        rel_density: c.rel_density,
        rho_max: c.file.foam.rho_max,
        kn: c.kn,
        thickness: c.thickness,
        diameter: c.diameter,
    }
}

/// The foam model's rigid target; a sandwich counts as a free target of its whole areal mass
/// (what the FE set-up is validated and sized by; [`run_foam`] strikes the sandwich itself).
pub fn target(c: &Case) -> Target {
    match c.target {
        TargetSpec::Fixed => Target::Fixed,
        TargetSpec::Free { areal_mass } => Target::Free { areal_mass },
        TargetSpec::Sandwich(s) => Target::Free {
            areal_mass: s.areal_mass(),
        },
    }
}

/// No closed form covers a sandwich target (validation refuses the case; this says so to any
/// other caller).
fn no_sandwich() -> CaseError {
    CaseError::Conflict {
        keys: "target.kind = \"sandwich\" with model.kind = \"foam-analytic\"",
        hint: "no closed form covers a sandwich target: use model.kind = \"foam-fe\" or \"dem\"",
    }
}

/// The foam model's column.
pub fn column(c: &Case) -> Column {
    match c.height {
        Height::Finite(h) => Column::Finite { height: h },
        Height::SemiInfinite => Column::SemiInfinite,
    }
}

/// FE settings of a case with `elements` elements (`foam.elements` when `None`).
pub fn fe_config(c: &Case, elements: Option<usize>) -> FeConfig {
    let f = &c.file.foam;
    FeConfig {
        elements: elements.unwrap_or(f.elements),
        shock_width: Some(f.shock_width_d * c.diameter),
        modulus_scale: f.modulus_scale,
        // The FE model's own test on I_t is the run.end = "steady" criterion here: foam +
        // target momentum is conserved exactly in a finite column, so a steady I_t means a
        // steady foam momentum too.
        stop_at_steady: c.end_steady,
        steady_tolerance: SteadyDetector::TOLERANCE,
        steady_hold: Some(SteadyDetector::quiet_period(c)),
        ..FeConfig::default()
    }
}

/// Validate the FE set-up of a case without running it (element-steps within the limit,
/// etc.); the constants it would use.
pub fn fe_check(c: &Case, elements: Option<usize>) -> Result<FeSetup, CaseError> {
    Ok(foam::fe_setup(
        &material(c),
        c.v0,
        column(c),
        target(c),
        &fe_config(c, elements),
        c.end_time,
        c.output_interval,
    )?)
}

/// Element-steps an FE run of the case would take (a cost estimate).
pub fn fe_work(c: &Case, elements: Option<usize>) -> Result<f64, CaseError> {
    let s = fe_check(c, elements)?;
    Ok(s.steps_per_output as f64 * s.outputs as f64 * fe_config(c, elements).elements as f64)
}

/// A finished foam run.
#[derive(Clone, Debug)]
pub struct FoamRun {
    /// The model run.
    pub model: ModelKind,
    /// Rows, as a DEM run records them.
    pub rows: Vec<Row>,
    /// What `summarise` needs besides the rows.
    pub info: RunInfo,
    /// A sandwich target's structure at the end (foam FE only).
    pub structure: Option<foam::sandwich::Sandwich>,
}

impl FoamRun {
    /// The summary, computed as for DEM runs (no profiles: `shock_width_over_D` is null); a
    /// sandwich's keys against the column's I_0 and kinetic energy ½M_s v0².
    pub fn summary(&self, c: &Case) -> Summary {
        let mut s = summarise(c, &self.rows, &[], &self.info);
        if let (Some(st), Some(i0)) = (&self.structure, self.info.i0) {
            let ke0 = 0.5 * i0 * c.v0;
            s.sandwich = Some(crate::sandwich::summary(st, i0, ke0, c.v0));
        }
        s
    }
}

/// I_0 = M_s v0 of a finite column.
fn i0(c: &Case) -> Option<f64> {
    c.areal_mass().map(|ms| ms * c.v0)
}

/// Run a foam model on a case (`model` must be `FoamFe` or `FoamAnalytic`); `elements`
/// overrides `foam.elements` for the FE model.
pub fn run_foam(c: &Case, model: ModelKind, elements: Option<usize>) -> Result<FoamRun, CaseError> {
    let start = Instant::now();
    let mat = material(c);
    let mut structure = None;
    let (rows, n, steps, dt) = match model {
        ModelKind::Dem => {
            return Err(CaseError::Conflict {
                keys: "model.kind = \"dem\"",
                hint: "run_foam runs the foam models only (foam-fe, foam-analytic)",
            })
        }
        ModelKind::FoamFe => {
            let (rows, s, n, steps, dt) = fe_rows(c, &mat, elements)?;
            structure = s;
            (rows, n, steps, dt)
        }
        ModelKind::FoamAnalytic => match c.target {
            TargetSpec::Fixed => (fixed_analytic(c)?, 0, 0, c.output_interval),
            TargetSpec::Free { .. } => {
                let (rows, steps, dt) = free_analytic(c, &mat)?;
                (rows, 0, steps, dt)
            }
            TargetSpec::Sandwich(_) => return Err(no_sandwich()),
        },
    };
    let rows = if c.end_steady {
        cut_at_steady(c, rows)
    } else {
        rows
    };
    Ok(FoamRun {
        model,
        rows,
        info: RunInfo {
            model,
            n_particles: n,
            steps,
            dt,
            wall_seconds: start.elapsed().as_secs_f64(),
            neighbor_rebuilds: None,
            peak_overlap_over_d: None,
            i0: i0(c),
            interval_t_bar: c.output_interval / c.t_bar_unit(),
        },
        structure,
    })
}

/// The FE model's rows (with the structure's columns for a sandwich), the structure at the end,
/// and the elements, steps and Δt of the run.
#[allow(clippy::type_complexity)]
fn fe_rows(
    c: &Case,
    mat: &FoamMaterial,
    elements: Option<usize>,
) -> Result<(Vec<Row>, Option<foam::sandwich::Sandwich>, usize, u64, f64), CaseError> {
    let cfg = fe_config(c, elements);
    let mut structure = None;
    let (h, structure_rows) = if let TargetSpec::Sandwich(spec) = &c.target {
        let mut srows = vec![];
        let (h, s) = foam::run_fe_sandwich(
            mat,
            c.v0,
            column(c),
            spec,
            &cfg,
            c.end_time,
            c.output_interval,
            |_, s| srows.push(crate::sandwich::row(s)),
        )
        .map_err(|e| match e {
            foam::FoamError::CoreCollapsed { .. } => CaseError::Sandwich(e),
            e => CaseError::Foam(e),
        })?;
        structure = Some(s);
        (h, Some(srows))
    } else {
        let h = foam::run_fe(
            mat,
            c.v0,
            column(c),
            target(c),
            &cfg,
            c.end_time,
            c.output_interval,
        )?;
        (h, None)
    };
    let mut rows = rows_from_history(c, &h);
    if let Some(srows) = structure_rows {
        for (r, s) in rows.iter_mut().zip(srows) {
            r.structure = Some(s);
        }
    }
    // The FE model runs to the first output time at or after the end.
    rows.retain(|r| r.t <= c.end_time * (1.0 + 1e-9));
    Ok((rows, structure, cfg.elements, h.steps, h.dt))
}

/// Keep rows up to the first one at which the steady criterion holds.
fn cut_at_steady(c: &Case, mut rows: Vec<Row>) -> Vec<Row> {
    let mut det = SteadyDetector::new(c, i0(c));
    if let Some(k) = rows.iter().position(|r| det.update(r)) {
        rows.truncate(k + 1);
    }
    rows
}

/// A row from the foam state at time `t` (areal quantities, downward positive).
#[allow(clippy::too_many_arguments)]
fn row(
    c: &Case,
    t: f64,
    p: f64,
    it: f64,
    v_t: f64,
    x_t: f64,
    foam_momentum: f64,
    residual: f64,
    ke_areal: f64,
) -> Row {
    let norm = c.rel_density * c.density * c.v0 * c.v0;
    Row {
        t,
        t_bar: t / c.t_bar_unit(),
        t_hat: match c.height {
            Height::Finite(h) => Some(t * c.v0 / h),
            Height::SemiInfinite => None,
        },
        p,
        p_bar: p / norm,
        it,
        it_over_i0: i0(c).map(|i| it / i),
        ke: ke_areal * c.width * c.thickness,
        ke_rot: 0.0,
        target_velocity: v_t,
        target_position: x_t,
        i_r: residual,
        sand_momentum: foam_momentum,
        target_contacts: u32::from(p > 0.0),
        structure: None,
    }
}

/// Convert a foam history (ODE or FE) into rows.
pub fn rows_from_history(c: &Case, h: &FoamHistory) -> Vec<Row> {
    let mut x_t = 0.0;
    (0..h.len())
        .map(|k| {
            if k > 0 {
                x_t -= 0.5
                    * (h.target_velocity[k - 1] + h.target_velocity[k])
                    * (h.time[k] - h.time[k - 1]);
            }
            row(
                c,
                h.time[k],
                h.pressure[k],
                h.target_impulse[k],
                h.target_velocity[k],
                x_t,
                h.foam_momentum[k],
                h.residual_momentum[k],
                h.kinetic_energy[k],
            )
        })
        .collect()
}

/// Output times 0, Δ, 2Δ, … and the end time (as a DEM run records them).
fn output_times(c: &Case) -> Vec<f64> {
    let k_end = (c.end_time / c.output_interval * (1.0 - 1e-12))
        .ceil()
        .max(1.0) as u64;
    (0..=k_end)
        .map(|k| (k as f64 * c.output_interval).min(c.end_time))
        .collect()
}

/// Fixed target, foam closed form: Eq. (15) pressure until the shock reaches the top.
fn fixed_analytic(c: &Case) -> Result<Vec<Row>, CaseError> {
    let rho = c.rel_density * c.density;
    let e = foam::closed::foam_modulus(c.kn, c.thickness)? * c.file.foam.modulus_scale;
    let eps_d = c.eps_d();
    let p = foam::closed::steady_pressure(rho, c.v0, e, eps_d)?;
    let eps_l = foam::closed::lockup_strain(p, e, eps_d)?;
    // Semi-infinite: the bookkeeping column is the DEM's simulated one.
    let len = c.simulated_height();
    let i_full = rho * len * c.v0;
    let times = output_times(c);
    if times.len() as u64 > foam::ode::MAX_ROWS {
        return Err(foam::FoamError::OutputLimit {
            samples: times.len() as u64,
            limit: foam::ode::MAX_ROWS,
        }
        .into());
    }
    let mut rows: Vec<Row> = Vec::with_capacity(times.len());
    for &t in &times {
        let it = (p * t).min(i_full);
        // Lagrangian shock position: the foam below it is at rest.
        let s = (c.v0 * t / eps_l).min(len);
        let moving = rho * (len - s);
        let prev = rows.last().map(|r| (r.t, r.it));
        let pr = match prev {
            Some((t0, i0)) if t > t0 => (it - i0) / (t - t0),
            _ => 0.0,
        };
        rows.push(row(
            c,
            t,
            pr,
            it,
            0.0,
            0.0,
            i_full - it,
            moving * c.v0,
            0.5 * moving * c.v0 * c.v0,
        ));
    }
    Ok(rows)
}

/// Free target: the plastic-collision ODE, then the column moving on with the target.
fn free_analytic(c: &Case, mat: &FoamMaterial) -> Result<(Vec<Row>, u64, f64), CaseError> {
    let Height::Finite(h) = c.height else {
        unreachable!("a validated free target has a finite column")
    };
    let tgt = target(c);
    let ode = foam::run_ode(mat, c.v0, h, tgt, c.output_interval)?;
    let hist = &ode.history;
    let mut rows = rows_from_history(c, hist);
    let end = c.end_time;
    rows.retain(|r| r.t <= end * (1.0 + 1e-9));
    let last_t = rows.last().map_or(0.0, |r| r.t);
    if hist.end_time > end * (1.0 + 1e-9) && last_t < end * (1.0 - 1e-9) {
        // The end falls between two ODE rows: the analytic solution of the same model.
        let pc = foam::PlasticCollision::new(mat, c.v0, h, tgt)?;
        let st = pc.state(end);
        let rho = c.rel_density * c.density;
        let s = st.shock_position;
        let prev = rows[rows.len() - 1];
        let i0 = pc.initial_momentum();
        let ke = 0.5 * rho * (h - s) * c.v0 * c.v0 + 0.5 * rho * s * st.target_velocity.powi(2);
        rows.push(row(
            c,
            end,
            (st.target_impulse - prev.it) / (end - prev.t),
            st.target_impulse,
            st.target_velocity,
            prev.target_position
                - 0.5 * (prev.target_velocity + st.target_velocity) * (end - prev.t),
            i0 - st.target_impulse,
            rho * (h - s) * c.v0,
            ke,
        ));
    } else if hist.end_time < end {
        // After the shock reaches the top the column moves on with the target: constant state.
        let fin = rows[rows.len() - 1];
        for t in output_times(c) {
            if t <= fin.t {
                continue;
            }
            let prev = rows[rows.len() - 1];
            rows.push(Row {
                t,
                t_bar: t / c.t_bar_unit(),
                t_hat: Some(t * c.v0 / h),
                p: 0.0,
                p_bar: 0.0,
                target_contacts: 0,
                target_position: prev.target_position - fin.target_velocity * (t - prev.t),
                ..fin
            });
        }
    }
    Ok((rows, hist.steps, hist.dt))
}
