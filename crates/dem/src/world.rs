//! All the state of a simulation in one place: discs, contact history (inside the neighbour
//! list), boundaries, time and the momentum accumulators. [`crate::step::Pipeline`] borrows it to
//! advance it.

use crate::boundary::{Lateral, Target, TargetKind, Walls};
use crate::contact::{ContactModel, ContactSpec};
use crate::error::DemError;
use crate::math::Vec2;
use crate::neighbor::{NeighborList, CHUNK};
use crate::particles::{Disc, Particles};

/// Restitution and friction of one contact type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// Coefficient of restitution e, in (0, 1].
    pub restitution: f64,
    /// Coulomb friction coefficient μ ≥ 0.
    pub friction: f64,
}

/// Everything needed to build a [`World`].
#[derive(Clone, Debug, PartialEq)]
pub struct WorldSpec {
    /// The (identical) discs.
    pub disc: Disc,
    /// Normal contact stiffness K_n [N/m] (every contact type).
    pub kn: f64,
    /// Tangential stiffness K_s [N/m] (every contact type).
    pub ks: f64,
    /// Disc–disc restitution and friction.
    pub pair: Surface,
    /// Disc–target restitution and friction.
    pub target: Surface,
    /// Disc–side-wall restitution and friction.
    pub side: Surface,
    /// Lateral boundary.
    pub lateral: Lateral,
    /// Fixed or free target, at x2 = 0 initially.
    pub target_kind: TargetKind,
    /// Time step Δt [s].
    pub dt: f64,
    /// Neighbour skin of pairs of quiet discs [m].
    pub skin: f64,
    /// Neighbour skin of pairs with a mobile disc [m] (from `skin` to D + 2·skin; see
    /// [`crate::neighbor`]).
    pub skin_mobile: f64,
    /// Initial positions [m].
    pub positions: Vec<Vec2>,
    /// Initial velocities [m/s].
    pub velocities: Vec<Vec2>,
    /// A disc overlapping anything by more than this fraction of D stops the run.
    pub max_overlap_fraction: f64,
}

/// Momentum given to the boundaries since t = 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Impulses {
    /// Impulse of the sand on the target along −x2 (the sand's direction of motion) [N·s].
    pub target: f64,
    /// Impulse of the sand on the side walls along −x2 (friction) [N·s].
    pub side: f64,
}

/// The physical parameters of a world, fixed when it is built ([`World::params`]).
#[derive(Clone, Debug)]
pub struct Params {
    /// Disc properties.
    pub disc: Disc,
    /// Disc mass m_p [kg].
    pub mass: f64,
    /// Disc moment of inertia I_p [kg·m²].
    pub inertia: f64,
    /// Disc–disc contact model (m_eff = m_p/2).
    pub pair: ContactModel,
    /// Time step Δt [s].
    pub dt: f64,
    /// Overlap limit over D: a larger overlap stops the step.
    pub max_overlap_fraction: f64,
    /// Velocity of the column's undisturbed sand (the first disc's initial velocity) [m/s].
    pub free_velocity: Vec2,
}

/// How a world is stepped. None of them changes a result (see each); they trade cost.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Use the free-flight shortcut (freeze undisturbed discs; default on). Off gives the plain
    /// path, for comparison.
    pub free_flight: bool,
    /// Rebuild the neighbour list at every step (diagnostics: makes two runs that differ only in
    /// what the lists leave out comparable bit for bit). Default off.
    pub always_rebuild: bool,
    /// Defer the drift of the frozen tail of the store (see `tail.rs`): exact, and much cheaper
    /// for long free-flight columns. Default off. [`World::particles`] syncs the tail before it
    /// hands out the discs.
    pub defer_tail: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            free_flight: true,
            always_rebuild: false,
            defer_tail: false,
        }
    }
}

/// What the forces of the last step came to, and the largest overlap so far.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepOutputs {
    /// x2 force of the sand on the side walls in the current step [N].
    pub side_force: f64,
    /// Discs touching the target in the current step.
    pub target_contacts: u32,
    /// Touching disc pairs in the current step.
    pub pair_contacts: u64,
    /// Largest overlap of any contact (disc–disc or disc–plane) so far [m].
    pub peak_overlap: f64,
}

/// The bookkeeping between rebuilds and steps: the free flight, the deferred tail and a pending
/// half kick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ListBook {
    /// Displacement of the free flight since the last rebuild [m].
    pub(crate) free_shift: Vec2,
    /// Untouched discs above this height were frozen at the last rebuild [m] (+∞: none).
    pub(crate) frozen_above: f64,
    /// Start of the tail (`n_local`: none), see `tail.rs`.
    pub(crate) tail: usize,
    /// Steps the tail has missed.
    pub(crate) tail_lag: u64,
    /// The last step's second half kick is still to be given (`pending_kick.rs`).
    pub(crate) kick_pending: bool,
}

/// The whole simulation: its parameters, its state (the discs, the boundaries, the contact
/// history inside the neighbour list, time and the momentum given to the boundaries), the
/// outputs of the last step and the lists' private bookkeeping.
#[derive(Clone, Debug)]
pub struct World {
    /// Physical parameters (read through [`World::params`]).
    pub(crate) params: Params,
    /// How the world is stepped.
    pub options: Options,
    /// Discs (read through [`World::particles`], which never hands out stale positions).
    pub(crate) particles: Particles,
    /// Target and side walls (m_eff = m_p).
    pub walls: Walls,
    /// The target plane.
    pub target: Target,
    /// Neighbour list with the pair contact history.
    pub neighbors: NeighborList,
    /// Accumulated impulses.
    pub impulses: Impulses,
    /// Time since first impact [s].
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// What the last step's forces came to.
    pub out: StepOutputs,
    /// The lists' bookkeeping.
    pub(crate) book: ListBook,
}

impl World {
    /// Validate the specification, build the models and the neighbour list, and evaluate the
    /// initial forces.
    pub fn new(spec: WorldSpec) -> Result<Self, DemError> {
        let d = spec.disc;
        for (name, v) in [
            ("diameter", d.diameter),
            ("thickness", d.thickness),
            ("density", d.density),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(DemError::BadParameter {
                    name,
                    value: v,
                    allowed: "a positive number",
                });
            }
        }
        if spec.positions.len() != spec.velocities.len() {
            return Err(DemError::Setup(
                "one velocity per position is needed".into(),
            ));
        }
        if spec.positions.len() >= u32::MAX as usize {
            return Err(DemError::Setup("more than 2^32 − 1 discs".into()));
        }
        let mass = d.mass();
        let mk = |s: Surface, m_eff: f64| {
            ContactModel::new(ContactSpec {
                kn: spec.kn,
                ks: spec.ks,
                restitution: s.restitution,
                friction: s.friction,
                m_eff,
            })
        };
        let pair = mk(spec.pair, 0.5 * mass)?;
        let target_model = mk(spec.target, mass)?;
        let side_model = mk(spec.side, mass)?;
        let limit = stability_limit(&pair);
        if !(spec.dt.is_finite() && spec.dt > 0.0) || spec.dt > limit {
            return Err(DemError::UnstableTimeStep { dt: spec.dt, limit });
        }
        match spec.lateral {
            Lateral::Walls { width } | Lateral::Periodic { width }
                if !(width.is_finite() && width > d.diameter) =>
            {
                return Err(DemError::BadParameter {
                    name: "column width",
                    value: width,
                    allowed: "more than one diameter",
                });
            }
            _ => {}
        }
        if let TargetKind::Free { mass: mt } = spec.target_kind {
            if !(mt.is_finite() && mt > 0.0) {
                return Err(DemError::BadParameter {
                    name: "target mass",
                    value: mt,
                    allowed: "a positive number of kg",
                });
            }
        }
        let mut particles = Particles::new(&spec.positions, &spec.velocities);
        let neighbors = NeighborList::new(d.diameter, spec.skin, spec.skin_mobile)?;
        let walls = Walls::new(target_model, side_model, spec.lateral);
        let mut w = World {
            params: Params {
                disc: d,
                mass,
                inertia: d.inertia(),
                pair,
                dt: spec.dt,
                max_overlap_fraction: spec.max_overlap_fraction,
                free_velocity: spec.velocities.first().copied().unwrap_or_default(),
            },
            options: Options::default(),
            walls,
            target: Target::new(spec.target_kind, 0.0),
            neighbors,
            impulses: Impulses::default(),
            time: 0.0,
            step: 0,
            out: StepOutputs::default(),
            book: ListBook {
                free_shift: Vec2::ZERO,
                frozen_above: f64::INFINITY,
                tail: spec.positions.len(),
                tail_lag: 0,
                kick_pending: false,
            },
            particles: Particles::default(),
        };
        std::mem::swap(&mut w.particles, &mut particles);
        Ok(w)
    }

    /// The physical parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The discs, every position current: the deferred tail (`tail.rs`) is brought up to date
    /// first (exact; nothing to do when it is).
    pub fn particles(&mut self) -> &Particles {
        self.sync();
        &self.particles
    }

    /// The discs for changing them (positions current, as [`World::particles`]).
    pub fn particles_mut(&mut self) -> &mut Particles {
        self.sync();
        &mut self.particles
    }

    /// The discs (positions current), the neighbour list and the parameters, borrowed apart: for
    /// driving the engine's passes one at a time (tests, the kernels' benchmarks).
    pub fn split_mut(&mut self) -> (&mut Particles, &mut NeighborList, &Params) {
        self.sync();
        (&mut self.particles, &mut self.neighbors, &self.params)
    }

    /// The discs through a shared reference: `None` while the deferred tail's positions lag
    /// or a half kick is pending (take [`World::particles`] or call [`World::sync`] first).
    pub fn synced_particles(&self) -> Option<&Particles> {
        (self.book.tail_lag == 0 && !self.book.kick_pending).then_some(&self.particles)
    }

    /// Number of owned discs.
    pub fn len(&self) -> usize {
        self.particles.n_local
    }

    /// True when there are no discs.
    pub fn is_empty(&self) -> bool {
        self.particles.n_local == 0
    }

    /// Translational kinetic energy of the discs [J], summed over fixed chunks in order.
    pub fn kinetic_energy(&self) -> f64 {
        debug_assert!(
            !self.book.kick_pending,
            "velocities read with a half kick pending"
        );
        let p = &self.particles;
        0.5 * self.params.mass * chunked_sum(p.n_local, |i| p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i])
    }

    /// Rotational kinetic energy of the discs [J].
    pub fn rotational_energy(&self) -> f64 {
        debug_assert!(
            !self.book.kick_pending,
            "velocities read with a half kick pending"
        );
        let p = &self.particles;
        0.5 * self.params.inertia * chunked_sum(p.n_local, |i| p.omega[i] * p.omega[i])
    }

    /// Linear momentum of the discs [kg·m/s].
    pub fn momentum(&self) -> Vec2 {
        debug_assert!(
            !self.book.kick_pending,
            "velocities read with a half kick pending"
        );
        let p = &self.particles;
        Vec2::new(
            self.params.mass * chunked_sum(p.n_local, |i| p.vx[i]),
            self.params.mass * chunked_sum(p.n_local, |i| p.vy[i]),
        )
    }

    /// x2 momentum of the discs moving towards the target (v2 < 0) [kg·m/s] (≤ 0).
    pub fn momentum_towards_target(&self) -> f64 {
        debug_assert!(
            !self.book.kick_pending,
            "velocities read with a half kick pending"
        );
        let p = &self.particles;
        self.params.mass * chunked_sum(p.n_local, |i| p.vy[i].min(0.0))
    }

    /// Angular momentum about the origin, orbital plus spin [kg·m²/s].
    pub fn angular_momentum(&self) -> f64 {
        debug_assert!(
            !self.book.kick_pending,
            "velocities read with a half kick pending"
        );
        let p = &self.particles;
        let orbital =
            self.params.mass * chunked_sum(p.n_local, |i| p.x[i] * p.vy[i] - p.y[i] * p.vx[i]);
        orbital + self.params.inertia * chunked_sum(p.n_local, |i| p.omega[i])
    }

    /// Bytes of heap held by the state (particles, lists, scratch).
    pub fn heap_bytes(&self) -> usize {
        let p = &self.particles;
        let f = p.x.capacity()
            + p.y.capacity()
            + p.vx.capacity()
            + p.vy.capacity()
            + p.omega.capacity()
            + p.fx.capacity()
            + p.fy.capacity()
            + p.tq.capacity()
            + p.x_ref.capacity()
            + p.y_ref.capacity();
        f * 8 + p.id.capacity() * 4 + p.wall_xi.capacity() * 24 + self.neighbors.heap_bytes()
    }
}

/// Largest admissible time step [s]: 1/ω_0 of the disc–disc spring (t_c/π for e → 1). A single
/// spring is stable up to ω_0Δt = 2 under velocity Verlet; the highest mode of a packing is about
/// twice the pair frequency, hence the margin.
pub fn stability_limit(pair: &ContactModel) -> f64 {
    1.0 / pair.omega0()
}

/// Σ f(i) over 0..n, summed within fixed chunks and then over chunks in order, so the result
/// does not depend on the number of threads.
pub fn chunked_sum(n: usize, f: impl Fn(usize) -> f64 + Sync) -> f64 {
    use rayon::prelude::*;
    let nchunks = n.div_ceil(CHUNK);
    let parts: Vec<f64> = (0..nchunks)
        .into_par_iter()
        .map(|c| {
            let mut s = 0.0;
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                s += f(i);
            }
            s
        })
        .collect();
    parts.iter().sum()
}

impl World {
    /// Mechanical energy of the closed system [J]: the discs' kinetic and rotational energy, the
    /// energy stored in the contact springs, and a free target's kinetic energy. With e ≤ 1 and
    /// fixed planes it can only fall (up to the integrator's O(Δt²) error); growth means the run
    /// has gone unstable.
    pub fn mechanical_energy(&self) -> f64 {
        let target = match self.target.kind {
            // A driven plane's energy is its owner's to count.
            TargetKind::Fixed | TargetKind::Driven => 0.0,
            TargetKind::Free { mass } => 0.5 * mass * self.target.v * self.target.v,
        };
        self.kinetic_energy() + self.rotational_energy() + self.elastic_energy() + target
    }

    /// Elastic energy stored in the contact springs [J]: ½K_nδ² + ½K_sξ² over touching pairs and
    /// disc–plane contacts.
    pub fn elastic_energy(&self) -> f64 {
        use crate::boundary::Lateral;
        let p = &self.particles;
        let d = self.params.disc.diameter;
        let r = 0.5 * d;
        let period = self.walls.lateral.period();
        let (kn, ks) = (self.params.pair.kn, self.params.pair.ks);
        let mut e = 0.0;
        for (c, list) in self.neighbors.chunks.iter().enumerate() {
            for k in 0..list.start.len().saturating_sub(1) {
                let i = c * CHUNK + k;
                for en in list.start[k] as usize..list.start[k + 1] as usize {
                    let j = list.nbr[en] as usize;
                    let mut dx = p.x[j] - p.x[i];
                    if let Some(w) = period {
                        dx = crate::neighbor::min_image(dx, w);
                    }
                    let dy = p.y[j] - p.y[i];
                    let rr = (dx * dx + dy * dy).sqrt();
                    if rr < d {
                        // Each pair is listed once.
                        e += 0.5 * kn * (d - rr) * (d - rr) + 0.5 * ks * list.xi[en] * list.xi[en];
                    }
                }
            }
        }
        let (tk, sk) = (self.walls.target_model.kn, self.walls.side_model.kn);
        for i in 0..p.n_local {
            let ov = r - (p.y[i] - self.target.y);
            if ov > 0.0 {
                e += 0.5 * tk * ov * ov;
            }
            if let Lateral::Walls { width } = self.walls.lateral {
                for ov in [r - p.x[i], r - (width - p.x[i])] {
                    if ov > 0.0 {
                        e += 0.5 * sk * ov * ov;
                    }
                }
            }
            for xi in p.wall_xi[i] {
                e += 0.5 * self.walls.side_model.ks * xi * xi;
            }
        }
        e
    }
}
