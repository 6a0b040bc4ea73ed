//! The run driver: steps the engine, records the time series and the profiles, decides when the
//! run ends, and summarises it.
//!
//! `run.end = "steady"` stops a run once the target has had no contact for a quiet period
//! (the longer of 0.05 H/v0 and 50 D/v0) and the sand's x2 momentum changed by less than
//! 1e-4·I_0 over that period; at the latest at the end time.

use crate::error::CaseError;
use crate::profile::{shock_width, strip_profile, Profile};
use crate::series::{mean_p_bar, steady_momentum, Row};
use crate::setup::build_world;
use crate::spec::{Case, Height, TargetSpec};
use dem::{Pipeline, World};
use serde::Serialize;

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
    steps_per_output: u64,
    total_steps: u64,
    next_profile: usize,
    last_impulse: f64,
    area: f64,
    i0: Option<f64>,
    quiet_since: Option<(f64, f64)>,
    touched: bool,
    done: bool,
}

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
        pipe.prepare(&mut world)?;
        let dt = world.dt;
        let steps_per_output = ((case.output_interval / dt).round() as u64).max(1);
        let total_steps = (case.end_time / dt).round().max(1.0) as u64;
        let area = case.width * case.thickness;
        let i0 = match case.height {
            Height::Finite(_) => Some(world.mass * world.len() as f64 * case.v0 / area),
            Height::SemiInfinite => None,
        };
        let mut run = Run {
            case,
            world,
            pipe,
            rows: vec![],
            profiles: vec![],
            steps_per_output,
            total_steps,
            next_profile: 0,
            last_impulse: 0.0,
            area,
            i0,
            quiet_since: None,
            touched: false,
            done: false,
        };
        run.record_row(0.0);
        run.take_due_profiles();
        Ok(run)
    }

    /// Seconds per stage so far (zero without a stage clock).
    pub fn timers(&self) -> dem::StageTimers {
        self.pipe.timers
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

    /// Initial areal momentum I_0 = N m_p v0/(W b) [N·s/m²] (finite columns).
    pub fn i0(&self) -> Option<f64> {
        self.i0
    }

    /// Advance by at most `max_steps` steps (stopping at the end). Returns true when done.
    pub fn advance(&mut self, max_steps: u64) -> Result<bool, CaseError> {
        let mut k = 0;
        while k < max_steps && !self.done {
            self.pipe.step(&mut self.world)?;
            k += 1;
            let s = self.world.step;
            if self.world.target_contacts > 0 {
                self.touched = true;
            }
            if s.is_multiple_of(self.steps_per_output) || s == self.total_steps {
                let interval = (s - self.rows.last().map_or(0, |_| self.last_row_step())) as f64
                    * self.world.dt;
                self.record_row(interval);
                if self.case.end_steady && self.steady_reached() {
                    self.done = true;
                }
            }
            self.take_due_profiles();
            if s >= self.total_steps {
                self.done = true;
            }
        }
        Ok(self.done)
    }

    fn last_row_step(&self) -> u64 {
        let last = self.rows.last().map_or(0.0, |r| r.t);
        (last / self.world.dt).round() as u64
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
            target_contacts: w.target_contacts,
        });
    }

    fn take_due_profiles(&mut self) {
        let half = 0.5 * self.world.dt;
        while self.next_profile < self.case.profile_times.len()
            && self.world.time + half >= self.case.profile_times[self.next_profile]
        {
            let t_bar = self.world.time / self.case.t_bar_unit();
            self.profiles
                .push(strip_profile(&self.world, self.case.v0, t_bar));
            self.next_profile += 1;
        }
    }

    fn steady_reached(&mut self) -> bool {
        let Some(last) = self.rows.last().copied() else {
            return false;
        };
        if !self.touched {
            return false;
        }
        if last.target_contacts > 0 {
            self.quiet_since = None;
            return false;
        }
        let c = &self.case;
        let h = c.simulated_height();
        let quiet = (0.05 * h / c.v0).max(50.0 * c.t_bar_unit());
        let (t0, m0) = *self.quiet_since.get_or_insert((last.t, last.sand_momentum));
        let i0 = self.i0.unwrap_or(last.sand_momentum.abs().max(1e-300));
        if (last.sand_momentum - m0).abs() > 1e-4 * i0 {
            self.quiet_since = Some((last.t, last.sand_momentum));
            return false;
        }
        last.t - t0 >= quiet
    }

    /// Summarise the finished (or stopped) run. `wall_seconds` is measured by the caller.
    pub fn summary(&self, wall_seconds: f64) -> Summary {
        let c = &self.case;
        let w = &self.world;
        let d = c.diameter;
        let interval_t_bar = self.steps_per_output as f64 * w.dt / c.t_bar_unit();
        let p_bar_ss = mean_p_bar(&self.rows, interval_t_bar, c.file.run.steady_window_t_bar);
        let (mut it_ss, mut t_ss, mut t_hat_ss, mut ir_ss, mut ib_ss) =
            (None, None, None, None, None);
        if let (Some(i0), Height::Finite(h)) = (self.i0, c.height) {
            if let Some((iss, tss)) = steady_momentum(&self.rows, 0.01) {
                let ir = self.rows.last().map_or(0.0, |r| r.i_r) / i0;
                it_ss = Some(iss / i0);
                t_ss = Some(tss);
                t_hat_ss = Some(tss * c.v0 / h);
                ir_ss = Some(ir);
                ib_ss = Some(iss / i0 + ir - 1.0);
            }
        }
        let [a, b] = c.file.run.steady_window_t_bar;
        let widths: Vec<f64> = self
            .profiles
            .iter()
            .filter(|p| p.t_bar >= a && p.t_bar <= b)
            .filter_map(|p| shock_width(&p.strips))
            .collect();
        let shock = (!widths.is_empty()).then(|| widths.iter().sum::<f64>() / widths.len() as f64);
        let ms = c.areal_mass();
        let mt = match c.target {
            TargetSpec::Fixed => None,
            TargetSpec::Free { areal_mass } => Some(areal_mass),
        };
        let n = w.len();
        let steps = w.step;
        let eps_d = c.eps_d();
        let v_bar = c.v0 / c.file.velocity_scale();
        Summary {
            model: "dem".into(),
            n_particles: n,
            steps,
            dt: w.dt,
            end_t_bar: w.time / c.t_bar_unit(),
            wall_seconds,
            particle_steps_per_second: if wall_seconds > 0.0 {
                n as f64 * steps as f64 / wall_seconds
            } else {
                0.0
            },
            neighbor_rebuilds: w.neighbors.builds,
            p_bar_ss,
            p_bar_ss_eq15: foam::closed::normalised_steady_pressure(c.rel_density, v_bar, 0.9).ok(),
            eps_d,
            v_bar0: v_bar,
            It_ss_over_I0: it_ss,
            t_ss,
            t_hat_ss,
            IR_ss_over_I0: ir_ss,
            Ib_ss_over_I0: ib_ss,
            shock_width_over_D: shock,
            target_final_velocity_over_v0: -w.target.v / c.v0,
            mass_ratio: match (mt, ms) {
                (Some(mt), Some(ms)) => Some(mt / ms),
                _ => None,
            },
            Ms: ms,
            Mt: mt,
            I0: self.i0,
            H_over_D: match c.height {
                Height::Finite(h) => Some(h / d),
                Height::SemiInfinite => None,
            },
            simulated_height_over_D: c.simulated_height() / d,
            W_over_D: c.width / d,
        }
    }
}

/// What `summary.json` holds. Names follow the paper's symbols; `null` where not defined.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// "dem", "foam-fe" or "foam-analytic".
    pub model: String,
    /// Number of discs.
    pub n_particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Time step [s].
    pub dt: f64,
    /// t̄ at the end.
    pub end_t_bar: f64,
    /// Wall-clock seconds of the time stepping.
    pub wall_seconds: f64,
    /// Discs × steps / wall seconds.
    pub particle_steps_per_second: f64,
    /// Neighbour-list rebuilds.
    pub neighbor_rebuilds: u64,
    /// p̄_ss: mean p̄ over the steady window.
    pub p_bar_ss: Option<f64>,
    /// The foam prediction of p̄_ss (Eq. 15 with Eq. 16, ρ̄_max = 0.9).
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
    /// Steady shock width w/D (mean over the profiles in the steady window).
    pub shock_width_over_D: Option<f64>,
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
}
