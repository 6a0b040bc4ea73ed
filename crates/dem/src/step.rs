//! The time step, in order. [`Pipeline::step`] is the whole algorithm on one screen; the
//! pipeline owns only scratch buffers, the state is the [`World`] it borrows.

use crate::boundary::{PlaneChunk, PlaneFound, WallsForce};
use crate::error::DemError;
use crate::integrate;
use crate::neighbor::CHUNK;
use crate::pairs::{chunk_costs, fill_records, pair_forces, PairStat};
use crate::particles::{Columns, Particles};
use crate::simd::Kernel;
use crate::stale::list_stale;
pub use crate::stale::Stale;
use crate::team::{self, chunked, Cuts};
use crate::world::World;

/// Scratch buffers of the step; holds no simulation state.
#[derive(Clone, Debug, Default)]
pub struct Pipeline {
    pair_stats: Vec<PairStat>,
    /// Each active disc's [x, y, v_x, v_y] as the pair pass reads them, where the kernel does
    /// ([`Kernel::uses_records`]): written by the drift, and again after a rebuild.
    records: Vec<[f64; 4]>,
    /// Each thread's run of chunks in the step's loops (set at each force evaluation).
    cuts: Cuts,
    /// The passes of the pair forces and the drift (default [`Kernel::best`]; the same bits
    /// whichever run).
    pub kernel: Kernel,
    /// Work counters (rebuilds are also counted in the neighbour list).
    pub counters: Counters,
    /// Seconds spent per stage, when a clock was given with [`Pipeline::with_clock`].
    pub timers: StageTimers,
    clock: Option<fn() -> f64>,
}

/// Seconds spent in each stage of the step (zero unless a clock was given).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimers {
    /// Kicks and drift, and the plane forces (computed chunk by chunk with the second kick).
    pub integrate: f64,
    /// Neighbour rebuilds (binning, sorting, list build, wall candidates).
    pub neighbor: f64,
    /// Disc–disc forces.
    pub pairs: f64,
    /// The guards on the forces (and what the planes felt, recorded in the world).
    pub walls: f64,
}

/// What the pipeline did, for diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Steps taken by this pipeline.
    pub steps: u64,
    /// Neighbour rebuilds triggered by this pipeline.
    pub rebuilds: u64,
    /// Sum over steps of the discs integrated (not in the deferred tail).
    pub disc_steps: u64,
    /// Sum over steps of the neighbour-list entries (pairs, each listed once).
    pub entry_steps: u64,
    /// Sum over steps of the touching disc pairs.
    pub contact_steps: u64,
    /// Sum over steps of the discs mobile at the last rebuild.
    pub mobile_steps: u64,
    /// Sum over force evaluations of the colours of the pair pass (its parallel passes).
    pub colour_steps: u64,
    /// Rebuilds by what made the list stale, indexed by [`Stale`] (the first cause found).
    pub stale: [u64; Stale::COUNT],
}

impl Pipeline {
    /// A pipeline with empty scratch.
    pub fn new() -> Self {
        Self::default()
    }

    /// A pipeline that times its stages with `clock` (seconds from any fixed origin). The engine
    /// never reads the clock itself; the caller lends one.
    pub fn with_clock(clock: fn() -> f64) -> Self {
        Pipeline {
            clock: Some(clock),
            ..Self::default()
        }
    }

    /// Run `stage` and add its wall time to `timers` under `which` (nothing when no clock was
    /// given): the timing stays out of the stages themselves.
    #[inline]
    fn timed<R>(
        &mut self,
        which: fn(&mut StageTimers) -> &mut f64,
        stage: impl FnOnce(&mut Self) -> R,
    ) -> R {
        let Some(clock) = self.clock else {
            return stage(self);
        };
        let t0 = clock();
        let out = stage(self);
        *which(&mut self.timers) += clock() - t0;
        out
    }

    /// Build the neighbour list and evaluate the forces of the current state. Called by
    /// [`Pipeline::step`] on a world that has never been stepped.
    pub fn prepare(&mut self, w: &mut World) -> Result<(), DemError> {
        self.rebuild(w, None)?;
        self.timed(|t| &mut t.pairs, |p| p.pair_forces(w));
        let planes = self.timed(|t| &mut t.integrate, |p| p.plane_forces_and_kick(w, None));
        self.timed(
            |t| &mut t.walls,
            |p| {
                let worst = p.record(w, &planes);
                guards(w, &worst, &planes)
            },
        )
    }

    /// Advance the world by one time step Δt (velocity Verlet). One disc's velocity v goes
    /// through it as: v += ½Δt·F/m (the old forces) and x += Δt·v in stage 1; new forces F from
    /// its pairs (3) and the planes it touches (4), then v += ½Δt·F/m in the same pass as its
    /// plane forces (4).
    pub fn step(&mut self, w: &mut World) -> Result<(), DemError> {
        self.step_kicking(w, true)
    }

    /// As [`Pipeline::step`], but the discs' second half kick is left pending
    /// ([`World::kick_pending`]): the next step's drift gives it with its own first half kick,
    /// or [`World::sync`] does (the same bits either way, see `pending_kick.rs`), which saves a
    /// pass over the discs. Until then the velocities are the half step's: read the world only
    /// after [`World::sync`] ([`World::particles`] calls it). A step that fails gives the kick
    /// before it returns the error, as [`Pipeline::step`] would have.
    pub fn step_leaving_kick(&mut self, w: &mut World) -> Result<(), DemError> {
        self.step_kicking(w, false)
    }

    /// The step, ending with the discs' second half kick when `settle`.
    fn step_kicking(&mut self, w: &mut World, settle: bool) -> Result<(), DemError> {
        if w.neighbors.builds == 0 {
            self.prepare(w)?;
        }
        let kick = HalfKick::of(w);
        // 1. First half kick with the old forces (after the last step's second, if it was left
        //    pending) and the drift; the target likewise.
        let drift = self.timed(|t| &mut t.integrate, |p| p.kick_and_drift(w, kick))?;
        // 2. The neighbour lists (and the planes' candidate lists) rebuilt if they may be stale.
        self.timed(|t| &mut t.neighbor, |p| p.refresh_lists(w, &drift))?;
        // 3. Disc–disc forces.
        self.timed(|t| &mut t.pairs, |p| p.pair_forces(w));
        // 4. Plane forces, each chunk of discs then given its second half kick (a disc's plane
        //    forces are its own, so a chunk is kicked as soon as they are in).
        let planes = self.timed(
            |t| &mut t.integrate,
            |p| p.plane_forces_and_kick(w, settle.then_some(kick)),
        );
        w.book.kick_pending = !settle;
        // 5. What the forces came to recorded (target and side-wall forces, contacts, the
        //    largest overlap), and the overlap guard.
        self.timed(
            |t| &mut t.walls,
            |p| {
                let worst = p.record(w, &planes);
                guards(w, &worst, &planes)
            },
        )
        .inspect_err(|_| w.settle_kick())?;
        // 6. The target's second half kick, the clock and the counters.
        w.target.kick(kick.h);
        w.impulses.target -= kick.h * w.target.force;
        w.impulses.side -= kick.h * w.out.side_force;
        w.time = (w.step + 1) as f64 * w.params.dt;
        w.step += 1;
        self.count(w);
        Ok(())
    }

    /// Stage 1: v += ½Δt·F/m, ω += ½Δt·τ/I with the old forces, then x += Δt·v, for every
    /// disc before the deferred tail (the frozen free flight moves by its common shift); the
    /// target likewise, and the impulses by the first half of the step.
    fn kick_and_drift(
        &mut self,
        w: &mut World,
        kick: HalfKick,
    ) -> Result<integrate::DriftStat, DemError> {
        let dt = w.params.dt;
        w.book.free_shift += w.params.free_velocity * dt;
        let frontier = integrate::Frontier {
            y_star: w.book.frozen_above,
            shift: (w.book.free_shift.x, w.book.free_shift.y),
            reach: w.params.disc.diameter * (1.0 + 1e-9),
            tol2: (1e-11 * w.params.disc.diameter).powi(2),
        };
        // Discs from `active` on are the tail, when its drift is deferred (tail.rs).
        let active = w.active_end();
        let records = if self.kernel.uses_records() {
            self.records.resize(active, [0.0; 4]);
            Some(&mut self.records[..])
        } else {
            None
        };
        let drift = integrate::kick_drift(
            self.kernel,
            &mut w.particles,
            active,
            &self.cuts,
            (kick.m, kick.i, w.book.kick_pending),
            dt,
            frontier,
            records,
        );
        w.book.kick_pending = false;
        if active < w.particles.n_local {
            w.book.tail_lag += 1;
        }
        if let Some(i) = drift.non_finite {
            let p = &w.particles;
            return Err(DemError::NonFinite {
                step: w.step,
                id: p.id[i],
                x: p.x[i],
                y: p.y[i],
            });
        }
        w.impulses.target -= kick.h * w.target.force;
        w.impulses.side -= kick.h * w.out.side_force;
        w.target.kick(kick.h);
        w.target.drift(dt);
        Ok(drift)
    }

    /// Stage 2: rebuild the lists if a contact could be missing from them ([`list_stale`]).
    fn refresh_lists(
        &mut self,
        w: &mut World,
        drift: &integrate::DriftStat,
    ) -> Result<(), DemError> {
        let stale = if w.options.always_rebuild {
            Some(Stale::Always)
        } else {
            list_stale(w, drift)
        };
        if let Some(cause) = stale {
            self.counters.stale[cause as usize] += 1;
            self.rebuild(w, Some(cause))?;
        }
        Ok(())
    }

    /// The step's work counters.
    fn count(&mut self, w: &World) {
        let c = &mut self.counters;
        c.steps += 1;
        c.disc_steps += w.active_end() as u64;
        c.entry_steps += w.neighbors.entries() as u64;
        c.contact_steps += w.out.pair_contacts;
        c.mobile_steps += w.neighbors.mobile as u64;
    }

    /// Rebuild the lists, partially (only a band at the top of the store, see
    /// [`crate::neighbor::Span`]) when what went stale is the mobile discs' spread or the free
    /// flight's frontier: both concern only the discs at the top of the disturbed sand.
    fn rebuild(&mut self, w: &mut World, cause: Option<Stale>) -> Result<(), DemError> {
        let period = w.walls.lateral.period();
        let tail_before = w.book.tail;
        w.sync_tail();
        let skin_m = w.neighbors.mobile_skin(period);
        let (top, reference) = disturbed(w);
        w.book.frozen_above = if w.options.free_flight {
            top + w.params.disc.diameter + 2.0 * skin_m
        } else {
            f64::INFINITY
        };
        w.book.free_shift = crate::math::Vec2::ZERO;
        // The tail (tail.rs) is left out of every rebuild, re-sorts included, but for the discs
        // the frontier has reached.
        let sorts = w.neighbors.sorts_next();
        let limit = w.rebuild_limit(w.book.frozen_above);
        // Only after the tail is synced and the limit known: the discs leaving the tail are
        // reset too, so the span checks them against the kept rows.
        let span = match cause {
            Some(Stale::SpreadMobile | Stale::Frontier) => {
                w.neighbors.partial_span(&w.particles, limit, period)
            }
            _ => crate::neighbor::Span::FULL,
        };
        // The same classes with the shortcut on or off (bar the frozen discs, which touch
        // nothing), so that both sum the same contacts in the same order.
        let motion = crate::neighbor::Motion {
            reference,
            free: w.params.free_velocity,
            floor: w.target.y + w.params.disc.radius(),
        };
        w.neighbors.rebuild(
            &mut w.particles,
            period,
            w.book.frozen_above,
            limit,
            motion,
            span,
            &self.cuts,
            self.kernel,
        )?;
        w.settle_tail(limit, sorts);
        // The rebuild may have moved discs from the span's first row on (wrapped across a
        // period, re-sorted, the tail's drift replayed): their records again.
        let moved = if span.is_full() {
            0
        } else {
            span.rows_from.min(tail_before)
        };
        fill_records(
            self.kernel,
            &w.particles,
            (moved, w.active_end()),
            &mut self.records,
            &self.cuts,
        );
        check_escape(w)?;
        w.walls.rebuild(
            &w.particles,
            w.book.tail,
            &w.target,
            w.params.disc.radius(),
            (w.neighbors.skin, skin_m),
        );
        w.target.y_ref = w.target.y;
        self.counters.rebuilds += 1;
        Ok(())
    }

    /// Stage 3: the disc–disc forces (Eqs. 1–3) into each disc's F and τ, the team's cuts
    /// balanced first by each chunk's estimated cost.
    fn pair_forces(&mut self, w: &mut World) {
        let d = w.params.disc.diameter;
        let period = w.walls.lateral.period();
        let active = w.active_end();
        let costs = chunk_costs(self.kernel, &w.neighbors.chunks, &self.pair_stats, active);
        self.cuts.balance(costs, team::members());
        let colours = pair_forces(
            self.kernel,
            &mut w.particles,
            active,
            &mut w.neighbors.chunks,
            &w.params.pair,
            d,
            period,
            w.params.dt,
            &self.cuts,
            &mut self.pair_stats,
            &self.records,
        );
        self.counters.colour_steps += colours as u64;
    }

    /// Stage 4: the plane forces (target and side walls) added to each disc's F and τ, chunk by
    /// chunk of the step's cuts, each chunk then given its second half kick v += ½Δt·F/m,
    /// ω += ½Δt·τ/I when `kick` is given: one parallel loop instead of two, with each wall
    /// disc's data in the cache of the thread that integrates it. The target's and the side
    /// walls' forces are summed in list order (`walls.rs`).
    fn plane_forces_and_kick(&mut self, w: &mut World, kick: Option<HalfKick>) -> WallsForce {
        let active = w.active_end();
        let radius = w.params.disc.radius();
        let (pass, pushes) = w.walls.pass(active, &w.target, radius, w.params.dt);
        let p = &mut w.particles;
        let cover = pass.cover.min(p.n_local);
        let Columns {
            x,
            y,
            vx,
            vy,
            omega,
            fx,
            fy,
            tq,
            wall_xi,
            untouched,
            ..
        } = p.columns(cover);
        let (x, y) = (&*x, &*y);
        let parts = (
            chunked!(CHUNK; vx, vy, omega),
            chunked!(CHUNK; fx, fy, tq),
            chunked!(CHUNK; wall_xi),
            chunked!(CHUNK; untouched),
            pushes,
        );
        let found = team::run_homed_fold(
            parts,
            self.cuts.homes(pass.nchunks),
            PlaneFound::default,
            |found, c, ((vx, vy, om), (fx, fy, tq), wall_xi, untouched, (pt, pl, pr))| {
                let lo = c * CHUNK;
                let r = lo..lo + vx.len();
                let mut ch = PlaneChunk {
                    x: &x[r.clone()],
                    y: &y[r],
                    vx,
                    vy,
                    omega: om,
                    fx,
                    fy,
                    tq,
                    wall_xi,
                    untouched,
                };
                pass.chunk(c, &mut ch, [pt, pl, pr], found);
                if let Some(kick) = kick {
                    // Only the active discs (the planes' cover may reach further).
                    let k = active.saturating_sub(lo).min(vx.len());
                    integrate::kick_chunk(
                        (&mut vx[..k], &mut vy[..k], &mut om[..k]),
                        (&fx[..k], &fy[..k], &tq[..k]),
                        kick.m,
                        kick.i,
                    );
                }
            },
            PlaneFound::merge,
        );
        w.walls.finish(found)
    }

    /// Stage 5, first half: what the planes felt and the pairs' contacts recorded in the world;
    /// returns the pair with the largest overlap.
    fn record(&self, w: &mut World, wf: &WallsForce) -> PairStat {
        w.target.force = wf.target_fy;
        w.out.side_force = wf.side_fy;
        w.out.target_contacts = wf.target_contacts;
        let mut pairs = 0u64;
        let mut worst = PairStat::default();
        for s in &self.pair_stats {
            pairs += s.contacts;
            if s.max_overlap > worst.max_overlap {
                worst = *s;
            }
        }
        w.out.pair_contacts = pairs;
        w.out.peak_overlap = w
            .out
            .peak_overlap
            .max(worst.max_overlap)
            .max(wf.max_overlap.0);
        worst
    }
}

/// Half a time step's kick factors: ½Δt [s], ½Δt/m_p [s/kg], ½Δt/I_p [s/(kg·m²)].
#[derive(Clone, Copy, Debug)]
pub(crate) struct HalfKick {
    pub(crate) h: f64,
    pub(crate) m: f64,
    pub(crate) i: f64,
}

impl HalfKick {
    pub(crate) fn of(w: &World) -> Self {
        let h = 0.5 * w.params.dt;
        HalfKick {
            h,
            m: h / w.params.mass,
            i: h / w.params.inertia,
        }
    }
}

/// Stage 5, second half: the overlap guard on the last force evaluation (the largest pair
/// overlap `worst`, the largest plane overlap in `wf`).
fn guards(w: &World, worst: &PairStat, wf: &WallsForce) -> Result<(), DemError> {
    let d = w.params.disc.diameter;
    let limit = w.params.max_overlap_fraction * d;
    let p: &Particles = &w.particles;
    if worst.max_overlap > limit {
        let (i, j) = (worst.at.0 as usize, worst.at.1 as usize);
        return Err(DemError::Overlap {
            step: w.step,
            id: p.id[i],
            other: format!("disc {}", p.id[j]),
            overlap_over_d: worst.max_overlap / d,
            limit: w.params.max_overlap_fraction,
        });
    }
    if wf.max_overlap.0 > limit {
        let i = wf.max_overlap.1;
        return Err(DemError::Overlap {
            step: w.step,
            id: p.id[i],
            other: "a wall or the target".into(),
            overlap_over_d: wf.max_overlap.0 / d,
            limit: w.params.max_overlap_fraction,
        });
    }
    Ok(())
}

/// The disturbed sand (the discs that have touched something) at a rebuild, in one pass.
/// - The highest disturbed disc, or the target's contact plane [m]. Untouched discs more than D
///   and two mobile skins above it can be frozen, so that the frontier test in the drift (a disc
///   at rest at the top may fall behind the free flight by that much) triggers no earlier than
///   the mobile discs' spread test.
/// - The velocity mobile discs are told apart from [m/s]: the mean velocity of the disturbed sand
///   (at rest on a fixed target, moving with a free one, rebounding as a whole at the end), or
///   the target's while nothing is disturbed.
fn disturbed(w: &World) -> (f64, crate::math::Vec2) {
    let p = &w.particles;
    let mut top = w.target.y + w.params.disc.radius();
    let (mut sx, mut sy, mut k) = (0.0, 0.0, 0usize);
    // The tail is untouched: only discs before it can be disturbed. A plain sum in index order:
    // deterministic.
    for i in 0..w.book.tail.min(p.n_local) {
        if !p.untouched[i] {
            top = top.max(p.y[i]);
            sx += p.vx[i];
            sy += p.vy[i];
            k += 1;
        }
    }
    let reference = if k == 0 {
        crate::math::Vec2::new(0.0, w.target.v)
    } else {
        crate::math::Vec2::new(sx / k as f64, sy / k as f64)
    };
    (top, reference)
}

/// A disc that has gone through a plane it should be held back by.
///
/// The target and the side walls are half-spaces: a disc pressed into one until its centre is
/// past the surface (overlap above R, which a dense column at high v̄0 can reach with the linear
/// contact law) is still pushed back by it, and a disc listed near a plane has its overlap
/// checked by the overlap guard in the force pass. So a disc has escaped only once its centre is
/// farther past the surface than that guard allows (max_overlap_fraction·D − R): it then cannot
/// have been checked against the plane.
fn check_escape(w: &World) -> Result<(), DemError> {
    use crate::boundary::Lateral;
    let p = &w.particles;
    let margin =
        (w.params.max_overlap_fraction * w.params.disc.diameter - w.params.disc.radius()).max(0.0);
    let yt = w.target.y - margin;
    let width = match w.walls.lateral {
        Lateral::Walls { width } => Some(width),
        _ => None,
    };
    let through = |i: usize| {
        if p.y[i] < yt {
            Some("the target")
        } else if width.is_some_and(|wd| p.x[i] < -margin || p.x[i] > wd + margin) {
            Some("a side wall")
        } else {
            None
        }
    };
    // The tail is frozen, above the frontier and clear of the side walls. The first escaped
    // disc by index, by the team.
    let n = w.book.tail.min(p.n_local);
    let first = team::first_where(n, team::LIGHT, |i| through(i).is_some());
    match first.and_then(|i| through(i).map(|t| (i, t))) {
        Some((i, through)) => Err(DemError::Escaped {
            step: w.step,
            id: p.id[i],
            x: p.x[i],
            y: p.y[i],
            through,
        }),
        None => Ok(()),
    }
}
