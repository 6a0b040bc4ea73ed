//! The run driver: steps the engine, records the time series, the profiles and the particle
//! snapshots, decides when the run ends, and summarises it.
//!
//! `run.end = "steady"` stops a run once the target impulse I_t and the sand's x2 momentum have
//! both changed by less than 1e-4·I_0 over a quiet period (the longer of 0.05 H/v0 and
//! 50 D/v0), whether or not sand still touches the target (sand riding on a free target,
//! M̄ = 1, is steady too); at the latest at the end time. See [`SteadyDetector`].

use crate::error::CaseError;
use crate::profile::{strip_profile, Profile};
use crate::series::{mean_p_bar, steady_momentum, Row};
use crate::setup::build_world;
use crate::spec::{Case, Height, ModelKind, TargetSpec};
use dem::{Pipeline, World};
use serde::Serialize;

/// The `run.end = "steady"` test on a stream of output rows (DEM and foam models alike).
#[derive(Clone, Debug)]
pub struct SteadyDetector {
    quiet: f64,
    tol: Option<f64>,
    anchor: Option<(f64, f64, f64)>,
}

impl SteadyDetector {
    /// Relative tolerance on I_t and the sand momentum, in units of I_0.
    pub const TOLERANCE: f64 = 1e-4;

    /// The quiet period of a case: the longer of 0.05 H/v0 and 50 D/v0 [s] (H the simulated
    /// height).
    pub fn quiet_period(case: &Case) -> f64 {
        (0.05 * case.simulated_height() / case.v0).max(50.0 * case.t_bar_unit())
    }

    /// A detector with tolerance 1e-4·`i0`; with `None` (semi-infinite column) the tolerance
    /// is taken from the sand momentum of the first row.
    pub fn new(case: &Case, i0: Option<f64>) -> Self {
        SteadyDetector {
            quiet: Self::quiet_period(case),
            tol: i0.map(|i| Self::TOLERANCE * i.abs()),
            anchor: None,
        }
    }

    /// Feed the next row; true once I_t and the sand momentum have both stayed within the
    /// tolerance of their values at the start of a quiet period for the whole period. Rows
    /// before the target has received any impulse never count.
    pub fn update(&mut self, row: &Row) -> bool {
        let tol = *self
            .tol
            .get_or_insert(Self::TOLERANCE * row.sand_momentum.abs().max(1e-300));
        if row.it == 0.0 {
            self.anchor = None;
            return false;
        }
        let Some((t0, it0, m0)) = self.anchor else {
            self.anchor = Some((row.t, row.it, row.sand_momentum));
            return false;
        };
        if (row.it - it0).abs() > tol || (row.sand_momentum - m0).abs() > tol {
            self.anchor = Some((row.t, row.it, row.sand_momentum));
            return false;
        }
        row.t - t0 >= self.quiet * (1.0 - 1e-12)
    }
}

/// The particles at one time, copied out of the engine in id order.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleSnapshot {
    /// Time since first impact t [s].
    pub t: f64,
    /// t̄ = t v0/D.
    pub t_bar: f64,
    /// Engine step.
    pub step: u64,
    /// Stable disc ids (ascending).
    pub id: Vec<u64>,
    /// x1 [m].
    pub x: Vec<f64>,
    /// x2 [m].
    pub y: Vec<f64>,
    /// v1 [m/s].
    pub vx: Vec<f64>,
    /// v2 [m/s].
    pub vy: Vec<f64>,
    /// Spin about x3 [rad/s].
    pub omega: Vec<f64>,
    /// Target surface x2 = x_t [m].
    pub target_y: f64,
}

impl ParticleSnapshot {
    /// Copy the owned discs of `w` in id order.
    pub fn of_world(w: &mut World, v0: f64) -> Self {
        let (t, step, target_y) = (w.time, w.step, w.target.y);
        let t_bar = t * v0 / w.params().disc.diameter;
        let p = w.particles();
        let n = p.n_local;
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&i| p.id[i]);
        let pick = |a: &[f64]| order.iter().map(|&i| a[i]).collect::<Vec<f64>>();
        ParticleSnapshot {
            t,
            t_bar,
            step,
            id: order.iter().map(|&i| p.id[i] as u64).collect(),
            x: pick(&p.x),
            y: pick(&p.y),
            vx: pick(&p.vx),
            vy: pick(&p.vy),
            omega: pick(&p.omega),
            target_y,
        }
    }

    /// Number of discs.
    pub fn len(&self) -> usize {
        self.id.len()
    }

    /// True without discs.
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }
}

/// A run in progress.
pub struct Run {
    /// The validated case.
    pub case: Case,
    /// The engine state.
    pub world: World,
    pipe: Pipeline,
    /// Recorded rows.
    pub rows: Vec<Row>,
    /// Recorded profiles.
    pub profiles: Vec<Profile>,
    /// Snapshots taken and not yet taken away by the caller (`std::mem::take` them after each
    /// [`Run::advance`] to keep memory bounded).
    pub snapshots: Vec<ParticleSnapshot>,
    steps_per_output: u64,
    total_steps: u64,
    next_profile: usize,
    next_snapshot: usize,
    last_impulse: f64,
    area: f64,
    i0: Option<f64>,
    steady: SteadyDetector,
    done: bool,
    initial_energy: f64,
    /// A sandwich target's structure, stepped beside the engine (its front face is the
    /// engine's driven target plane); `None` for a rigid target.
    pub(crate) structure: Option<foam::sandwich::Sandwich>,
    /// The target plane's position at t = 0 [m] (the structure's front face starts there).
    target_y0: f64,
}

/// The output cursors and accumulators of a run, for checkpoints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cursors {
    /// Index of the next profile time.
    pub next_profile: usize,
    /// Index of the next snapshot time.
    pub next_snapshot: usize,
    /// Areal target impulse at the last row [N·s/m²].
    pub last_impulse: f64,
    /// Mechanical energy at t = 0 [J] (the energy guard's reference).
    pub initial_energy: f64,
    /// The run has ended.
    pub done: bool,
    /// The steady detector's anchor (t, I_t, sand momentum).
    pub steady_anchor: Option<(f64, f64, f64)>,
    /// The steady detector's tolerance.
    pub steady_tol: Option<f64>,
}

/// A run whose mechanical energy grows beyond this factor of its initial value has gone unstable
/// (with e ≤ 1 and rigid planes the energy can only fall, up to Velocity Verlet's O(Δt²)
/// fluctuation of about 1e-3).
pub const ENERGY_GROWTH_LIMIT: f64 = 1.05;

impl Run {
    /// Build the world for `positions` [m] and evaluate the initial forces.
    pub fn new(case: Case, positions: &[[f64; 2]]) -> Result<Run, CaseError> {
        Self::with_pipeline(case, positions, Pipeline::new())
    }

    /// As [`Run::new`] with a given pipeline (e.g. one with a stage clock).
    pub fn with_pipeline(
        case: Case,
        positions: &[[f64; 2]],
        mut pipe: Pipeline,
    ) -> Result<Run, CaseError> {
        let mut world = build_world(&case, positions)?;
        // The free stream at the top of the column is drifted lazily; every observation below
        // syncs it first (exact: see dem's tail.rs).
        world.options.defer_tail = true;
        pipe.prepare(&mut world)?;
        let dt = world.params().dt;
        let steps_per_output = ((case.output_interval / dt).round() as u64).max(1);
        let total_steps = (case.end_time / dt).round().max(1.0) as u64;
        let area = case.width * case.thickness;
        let i0 = match case.height {
            Height::Finite(_) => Some(world.params().mass * world.len() as f64 * case.v0 / area),
            Height::SemiInfinite => None,
        };
        let steady = SteadyDetector::new(&case, i0);
        let structure = match &case.target {
            TargetSpec::Sandwich(s) => {
                Some(foam::sandwich::Sandwich::new(s).map_err(CaseError::Sandwich)?)
            }
            _ => None,
        };
        let target_y0 = world.target.y;
        let mut run = Run {
            case,
            world,
            pipe,
            rows: vec![],
            profiles: vec![],
            snapshots: vec![],
            steps_per_output,
            total_steps,
            next_profile: 0,
            next_snapshot: 0,
            last_impulse: 0.0,
            area,
            i0,
            steady,
            done: false,
            initial_energy: 0.0,
            structure,
            target_y0,
        };
        run.initial_energy = run.world.mechanical_energy();
        run.record_row(0.0);
        run.take_due_profiles();
        run.take_due_snapshots();
        Ok(run)
    }

    /// Work counters of the pipeline so far (steps, rebuilds, disc-, entry- and contact-steps).
    pub fn counters(&self) -> dem::Counters {
        self.pipe.counters
    }

    /// The passes the pipeline uses (`scalar`, or `avx512`: the vector drift, and the vector
    /// pair pass for the chunks where enough entries touch).
    pub fn kernel(&self) -> dem::Kernel {
        self.pipe.kernel
    }

    /// Seconds spent per stage of the step, when the pipeline has a clock.
    pub fn timers(&self) -> dem::StageTimers {
        self.pipe.timers
    }

    /// End the run at simulated time `t` [s] instead of the case's end (never before the step
    /// it is at), e.g. to time a stretch of a run restored from a checkpoint. Changes no result
    /// of the steps taken.
    pub fn set_end_time(&mut self, t: f64) {
        let dt = self.world.params().dt;
        self.case.end_time = t;
        self.total_steps = ((t / dt).round().max(1.0) as u64).max(self.world.step);
        self.done = self.world.step >= self.total_steps;
    }

    /// Zero the pipeline's stage timers and work counters (its own; the world's rebuild
    /// counters stay), so that they cover only what follows.
    pub fn reset_meters(&mut self) {
        self.pipe.timers = dem::StageTimers::default();
        self.pipe.counters = dem::Counters::default();
    }

    /// Total number of steps to the end time.
    pub fn total_steps(&self) -> u64 {
        self.total_steps
    }

    /// Steps between output rows.
    pub fn steps_per_output(&self) -> u64 {
        self.steps_per_output
    }

    /// True once the run has reached its end.
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// A sandwich target's structure (None for a rigid target).
    pub fn structure(&self) -> Option<&foam::sandwich::Sandwich> {
        self.structure.as_ref()
    }

    /// Initial areal momentum I_0 = N m_p v0/(W b) [N·s/m²] (finite columns).
    pub fn i0(&self) -> Option<f64> {
        self.i0
    }

    /// Advance by at most `max_steps` steps (stopping at the end). Returns true when done.
    pub fn advance(&mut self, max_steps: u64) -> Result<bool, CaseError> {
        dem::on_pool(|| self.advance_here(max_steps))
    }

    fn advance_here(&mut self, max_steps: u64) -> Result<bool, CaseError> {
        let mut k = 0;
        while k < max_steps && !self.done {
            // The second half kick is given by the next step's drift, or by `sync` where the
            // world is read in between (the same bits).
            self.pipe.step_leaving_kick(&mut self.world)?;
            if let Err(e) = self.step_structure() {
                self.world.sync();
                return Err(e);
            }
            k += 1;
            let s = self.world.step;
            if s.is_multiple_of(self.steps_per_output) || s == self.total_steps {
                self.world.sync();
                let interval = (s - self.rows.last().map_or(0, |_| self.last_row_step())) as f64
                    * self.world.params().dt;
                self.record_row(interval);
                self.energy_guard()?;
                let last = self.rows[self.rows.len() - 1];
                if self.steady.update(&last) && self.case.end_steady {
                    self.done = true;
                }
            }
            self.take_due_profiles();
            self.take_due_snapshots();
            if s >= self.total_steps {
                self.done = true;
            }
        }
        // Callers read the world between calls (frames, checkpoints, summaries).
        self.world.sync();
        Ok(self.done)
    }

    /// A sandwich's structure over the step just taken, under the sand's force on its front
    /// face in that step (the same force the sand's momentum lost, so momentum passes exactly);
    /// the engine's target plane then moves with the front face for the next step.
    fn step_structure(&mut self) -> Result<(), CaseError> {
        let Some(s) = &mut self.structure else {
            return Ok(());
        };
        let w = &mut self.world;
        // The sand's x2 force on the plane is negative when it pushes along −x2.
        let pressure = -w.target.force / self.area;
        s.advance(w.params().dt, pressure);
        let (x, v) = s.front();
        w.target.y = self.target_y0 + x;
        w.target.v = v;
        if let Some(e) = s.collapsed() {
            return Err(CaseError::CoreCollapsed {
                step: w.step,
                element: e,
                pressure,
                limit: s.spec().core.modulus * (1.0 - s.spec().core.densification_strain),
            });
        }
        Ok(())
    }

    /// The energy guard, run at every output row: the closed system's mechanical energy must
    /// not grow.
    fn energy_guard(&self) -> Result<(), CaseError> {
        let e = self.world.mechanical_energy();
        if self.initial_energy > 0.0 && e > ENERGY_GROWTH_LIMIT * self.initial_energy {
            return Err(CaseError::EnergyGrowth {
                step: self.world.step,
                growth: e / self.initial_energy - 1.0,
            });
        }
        Ok(())
    }

    /// The output cursors and accumulators (for checkpoints).
    pub fn cursors(&self) -> Cursors {
        Cursors {
            next_profile: self.next_profile,
            next_snapshot: self.next_snapshot,
            last_impulse: self.last_impulse,
            initial_energy: self.initial_energy,
            done: self.done,
            steady_anchor: self.steady.anchor,
            steady_tol: self.steady.tol,
        }
    }

    /// Install restored rows, profiles and cursors (the world is restored separately).
    pub(crate) fn set_restored(&mut self, rows: Vec<Row>, profiles: Vec<Profile>, c: Cursors) {
        self.rows = rows;
        self.profiles = profiles;
        self.snapshots.clear();
        self.next_profile = c.next_profile;
        self.next_snapshot = c.next_snapshot;
        self.last_impulse = c.last_impulse;
        self.initial_energy = c.initial_energy;
        self.done = c.done;
        self.steady.anchor = c.steady_anchor;
        self.steady.tol = c.steady_tol;
    }

    fn last_row_step(&self) -> u64 {
        let last = self.rows.last().map_or(0.0, |r| r.t);
        (last / self.world.params().dt).round() as u64
    }

    fn record_row(&mut self, interval: f64) {
        let w = &self.world;
        let c = &self.case;
        let it = w.impulses.target / self.area;
        let p = if interval > 0.0 {
            (it - self.last_impulse) / interval
        } else {
            0.0
        };
        self.last_impulse = it;
        let norm_p = c.rel_density * c.density * c.v0 * c.v0;
        let t_hat = match c.height {
            Height::Finite(h) => Some(w.time * c.v0 / h),
            Height::SemiInfinite => None,
        };
        self.rows.push(Row {
            t: w.time,
            t_bar: w.time / c.t_bar_unit(),
            t_hat,
            p,
            p_bar: p / norm_p,
            it,
            it_over_i0: self.i0.map(|i0| it / i0),
            ke: w.kinetic_energy(),
            ke_rot: w.rotational_energy(),
            target_velocity: -w.target.v + 0.0,
            target_position: w.target.y,
            i_r: -w.momentum_towards_target() / self.area,
            sand_momentum: -w.momentum().y / self.area,
            target_contacts: w.out.target_contacts,
            structure: self.structure.as_ref().map(crate::sandwich::row),
        });
    }

    fn take_due_profiles(&mut self) {
        let half = 0.5 * self.world.params().dt;
        while self.next_profile < self.case.profile_times.len()
            && self.world.time + half >= self.case.profile_times[self.next_profile]
        {
            self.world.sync();
            let t_bar = self.world.time / self.case.t_bar_unit();
            self.profiles
                .push(strip_profile(&mut self.world, self.case.v0, t_bar));
            self.next_profile += 1;
        }
    }

    fn take_due_snapshots(&mut self) {
        let half = 0.5 * self.world.params().dt;
        while self.next_snapshot < self.case.snapshot_times.len()
            && self.world.time + half >= self.case.snapshot_times[self.next_snapshot]
        {
            self.world.sync();
            // Several requested times inside one step give one snapshot.
            if self
                .snapshots
                .last()
                .is_none_or(|s| s.step != self.world.step)
            {
                self.snapshots
                    .push(ParticleSnapshot::of_world(&mut self.world, self.case.v0));
            }
            self.next_snapshot += 1;
        }
    }

    /// Summarise the finished (or stopped) run. `wall_seconds` is measured by the caller.
    pub fn summary(&self, wall_seconds: f64) -> Summary {
        let w = &self.world;
        let info = RunInfo {
            model: ModelKind::Dem,
            n_particles: w.len(),
            steps: w.step,
            dt: w.params().dt,
            wall_seconds,
            neighbor_rebuilds: Some(w.neighbors.builds),
            peak_overlap_over_d: Some(w.out.peak_overlap / w.params().disc.diameter),
            i0: self.i0,
            interval_t_bar: self.steps_per_output as f64 * w.params().dt / self.case.t_bar_unit(),
        };
        let mut s = summarise(&self.case, &self.rows, &self.profiles, &info);
        if let (Some(st), Some(i0)) = (&self.structure, self.i0) {
            let ke0 = self.initial_energy / self.area;
            s.sandwich = Some(crate::sandwich::summary(st, i0, ke0, self.case.v0));
        }
        s
    }
}

/// What a model reports about a run besides its rows and profiles (see [`summarise`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RunInfo {
    /// The model.
    pub model: ModelKind,
    /// Discs (DEM), elements (foam FE) or 0 (foam closed forms).
    pub n_particles: usize,
    /// Time steps taken (0 for a closed form).
    pub steps: u64,
    /// Time step [s] (the largest one for an adaptive ODE, the output interval for a closed form).
    pub dt: f64,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
    /// Neighbour-list rebuilds (DEM only).
    pub neighbor_rebuilds: Option<u64>,
    /// Largest contact overlap over D seen in the run (DEM only).
    pub peak_overlap_over_d: Option<f64>,
    /// I_0 [N·s/m²] (finite columns).
    pub i0: Option<f64>,
    /// The nominal output interval in t̄ (selects the rows inside the steady window).
    pub interval_t_bar: f64,
}

/// Eq. (15)'s p̄_ss for a case: E from Eq. (16) times `foam.modulus_scale`, ε_D with
/// `foam.rho_max` (with the defaults: `foam::closed::normalised_steady_pressure`).
pub fn eq15_p_bar(c: &Case) -> Option<f64> {
    let rho_m = c.rel_density * c.density;
    let e = foam::closed::foam_modulus(c.kn, c.thickness).ok()? * c.file.foam.modulus_scale;
    let p = foam::closed::steady_pressure(rho_m, c.v0, e, c.eps_d()).ok()?;
    Some(p / (rho_m * c.v0 * c.v0))
}

/// The analysis of a run's rows and profiles into `summary.json`, shared by every model: p̄_ss
/// over the steady window, the finite-column steady state (Ī_t^ss, t_ss, Ī_R^ss, Ī_b^ss) and
/// the shock width.
pub fn summarise(c: &Case, rows: &[Row], profiles: &[Profile], info: &RunInfo) -> Summary {
    let d = c.diameter;
    let p_bar_ss = mean_p_bar(rows, info.interval_t_bar, c.file.run.steady_window_t_bar);
    let (mut it_ss, mut t_ss, mut t_hat_ss, mut ir_ss, mut ib_ss) = (None, None, None, None, None);
    if let (Some(i0), Height::Finite(h)) = (info.i0, c.height) {
        if let Some((iss, tss)) = steady_momentum(rows, 0.01) {
            let ir = rows.last().map_or(0.0, |r| r.i_r) / i0;
            it_ss = Some(iss / i0);
            t_ss = Some(tss);
            t_hat_ss = Some(tss * c.v0 / h);
            ir_ss = Some(ir);
            ib_ss = Some(iss / i0 + ir - 1.0);
        }
    }
    let shock = crate::shock::steady_shock_width(profiles, c.file.run.steady_window_t_bar);
    let ms = c.areal_mass();
    let mt = match c.target {
        TargetSpec::Fixed => None,
        TargetSpec::Free { areal_mass } => Some(areal_mass),
        // The structure's whole areal mass: M̄ of the rigid target it tends to.
        TargetSpec::Sandwich(s) => Some(s.areal_mass()),
    };
    let last = rows.last();
    let n = info.n_particles;
    let steps = info.steps;
    let wall_seconds = info.wall_seconds;
    Summary {
        model: info.model.name().into(),
        n_particles: n,
        steps,
        dt: info.dt,
        end_t_bar: last.map_or(0.0, |r| r.t_bar),
        wall_seconds,
        particle_steps_per_second: (info.model == ModelKind::Dem).then(|| {
            if wall_seconds > 0.0 {
                n as f64 * steps as f64 / wall_seconds
            } else {
                0.0
            }
        }),
        neighbor_rebuilds: info.neighbor_rebuilds,
        max_overlap_over_D: info.peak_overlap_over_d,
        p_bar_ss,
        p_bar_ss_eq15: eq15_p_bar(c),
        eps_d: c.eps_d(),
        v_bar0: c.v0 / c.file.velocity_scale(),
        It_ss_over_I0: it_ss,
        t_ss,
        t_hat_ss,
        IR_ss_over_I0: ir_ss,
        Ib_ss_over_I0: ib_ss,
        shock_width_over_D: shock.as_ref().map(|s| s.w_over_d),
        shock_width_se_over_D: shock.and_then(|s| s.se_over_d),
        target_final_velocity_over_v0: last.map_or(0.0, |r| r.target_velocity) / c.v0,
        mass_ratio: match (mt, ms) {
            (Some(mt), Some(ms)) => Some(mt / ms),
            _ => None,
        },
        Ms: ms,
        Mt: mt,
        I0: info.i0,
        H_over_D: match c.height {
            Height::Finite(h) => Some(h / d),
            Height::SemiInfinite => None,
        },
        simulated_height_over_D: c.simulated_height() / d,
        W_over_D: c.width / d,
        sandwich: None,
    }
}

/// What `summary.json` holds. Names follow the paper's symbols; `null` where not defined.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// "dem", "foam-fe" or "foam-analytic".
    pub model: String,
    /// Number of discs (DEM), of elements (foam FE), 0 (foam closed forms).
    pub n_particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Time step [s].
    pub dt: f64,
    /// t̄ at the end.
    pub end_t_bar: f64,
    /// Wall-clock seconds of the time stepping.
    pub wall_seconds: f64,
    /// Discs × steps / wall seconds (DEM only).
    pub particle_steps_per_second: Option<f64>,
    /// Neighbour-list rebuilds (DEM only).
    pub neighbor_rebuilds: Option<u64>,
    /// Largest contact overlap (disc–disc or disc–plane) over D in the run (DEM only): the
    /// linear contact law is a fair model of sand only while this stays well below 1/2.
    pub max_overlap_over_D: Option<f64>,
    /// p̄_ss: mean p̄ over the steady window.
    pub p_bar_ss: Option<f64>,
    /// The foam prediction of p̄_ss (Eq. 15 with Eq. 16 × `foam.modulus_scale`, ε_D with
    /// `foam.rho_max`).
    pub p_bar_ss_eq15: Option<f64>,
    /// ε_D (Eq. 12).
    pub eps_d: f64,
    /// v̄0 (Eq. 11).
    pub v_bar0: f64,
    /// Ī_t^ss (finite column).
    pub It_ss_over_I0: Option<f64>,
    /// t_ss [s].
    pub t_ss: Option<f64>,
    /// t̂_ss.
    pub t_hat_ss: Option<f64>,
    /// Ī_R^ss: sand still moving towards the target at the end, over I_0.
    pub IR_ss_over_I0: Option<f64>,
    /// Ī_b^ss = Ī_t^ss + Ī_R^ss − 1: bounced-back sand.
    pub Ib_ss_over_I0: Option<f64>,
    /// Steady shock width w/D: the −0.85 to −0.15 distance of the profiles of the steady window
    /// averaged in the frame of the front ([`crate::shock`]; DEM only).
    pub shock_width_over_D: Option<f64>,
    /// Standard error of `shock_width_over_D` from block averages over the window.
    pub shock_width_se_over_D: Option<f64>,
    /// Final target velocity along the sand's motion over v0.
    pub target_final_velocity_over_v0: f64,
    /// M̄ = M_t/M_s.
    pub mass_ratio: Option<f64>,
    /// M_s [kg/m²].
    pub Ms: Option<f64>,
    /// M_t [kg/m²].
    pub Mt: Option<f64>,
    /// I_0 [N·s/m²].
    pub I0: Option<f64>,
    /// H/D.
    pub H_over_D: Option<f64>,
    /// Height of the simulated column over D.
    pub simulated_height_over_D: f64,
    /// W/D.
    pub W_over_D: f64,
    /// A sandwich target's keys (docs/physics.md §10); absent for a rigid target.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub sandwich: Option<crate::sandwich::SandwichSummary>,
}
