//! The particle store: structure of arrays in f64, one entry per disc, with stable ids.
//!
//! Array indices change whenever the store is re-sorted by cell at a neighbour rebuild; the
//! `id` of a disc never changes and is what contact history, outputs and checkpoints key on.
//! Entries `0..n_local` are owned discs; entries `n_local..len()` are reserved for ghost copies
//! (periodic images or, later, discs owned by another MPI rank). The engine currently keeps no
//! ghosts (`n_local == len()`): periodic sides use the minimum-image convention instead.

use crate::math::Vec2;
use crate::neighbor::CHUNK;
use crate::team::{self, Cuts, Strided};

/// Number of plane walls a disc can touch: the target, the left and the right side wall.
pub const N_WALLS: usize = 3;
/// Index of the target in [`Particles::wall_xi`].
pub const WALL_TARGET: usize = 0;
/// Index of the side wall at x1 = 0.
pub const WALL_LEFT: usize = 1;
/// Index of the side wall at x1 = W.
pub const WALL_RIGHT: usize = 2;

/// Disc properties shared by every particle (the paper's discs are identical).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    /// Diameter D [m].
    pub diameter: f64,
    /// Out-of-plane thickness b [m].
    pub thickness: f64,
    /// Solid density ρ_s [kg/m³].
    pub density: f64,
}

impl Disc {
    /// Mass m_p = ρ_s·(πD²/4)·b [kg].
    pub fn mass(&self) -> f64 {
        self.density * std::f64::consts::FRAC_PI_4 * self.diameter * self.diameter * self.thickness
    }
    /// Moment of inertia of a solid disc I_p = m_p D²/8 [kg·m²].
    pub fn inertia(&self) -> f64 {
        self.mass() * self.diameter * self.diameter / 8.0
    }
    /// Radius D/2 [m].
    pub fn radius(&self) -> f64 {
        0.5 * self.diameter
    }
}

/// Structure-of-arrays particle state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Particles {
    /// Stable ids, unique.
    pub id: Vec<u32>,
    /// x1 positions [m].
    pub x: Vec<f64>,
    /// x2 positions [m].
    pub y: Vec<f64>,
    /// x1 velocities [m/s].
    pub vx: Vec<f64>,
    /// x2 velocities [m/s].
    pub vy: Vec<f64>,
    /// Spins about ẑ [rad/s].
    pub omega: Vec<f64>,
    /// x1 forces of the current step [N].
    pub fx: Vec<f64>,
    /// x2 forces [N].
    pub fy: Vec<f64>,
    /// Torques about ẑ [N·m].
    pub tq: Vec<f64>,
    /// Tangential history of each disc's contact with each wall [m] (0 when not in contact).
    pub wall_xi: Vec<[f64; N_WALLS]>,
    /// True while a disc has never touched anything and still moves with the column's initial
    /// velocity (free flight).
    pub untouched: Vec<bool>,
    /// True when the disc is in free flight far enough from every disturbance that it cannot be
    /// reached before the next rebuild: it has no neighbour entries and is only drifted.
    pub frozen: Vec<bool>,
    /// True when the disc was mobile at the last rebuild (moving relative to the disturbed sand,
    /// or in the agitated band below its top; see [`crate::neighbor::NeighborList::rebuild`]):
    /// its pairs are listed with the longer skin.
    pub mobile: Vec<bool>,
    /// x1 positions at the last neighbour rebuild [m].
    pub x_ref: Vec<f64>,
    /// x2 positions at the last neighbour rebuild [m].
    pub y_ref: Vec<f64>,
    /// Number of owned discs; the rest are ghosts.
    pub n_local: usize,
}

/// The per-disc arrays of discs `0..n`, each borrowed on its own: the one view of the store the
/// step's passes take. A pass hands the arrays it writes to the team as chunked parts (the
/// crate's `chunked!`) and reads the others whole.
pub struct Columns<'a> {
    /// x1, x2 positions [m].
    pub x: &'a mut [f64],
    /// x2 positions [m].
    pub y: &'a mut [f64],
    /// x1 velocities [m/s].
    pub vx: &'a mut [f64],
    /// x2 velocities [m/s].
    pub vy: &'a mut [f64],
    /// Spins [rad/s].
    pub omega: &'a mut [f64],
    /// x1 forces [N].
    pub fx: &'a mut [f64],
    /// x2 forces [N].
    pub fy: &'a mut [f64],
    /// Torques [N·m].
    pub tq: &'a mut [f64],
    /// Wall contact histories [m].
    pub wall_xi: &'a mut [[f64; N_WALLS]],
    /// Free-flight flags.
    pub untouched: &'a mut [bool],
    /// Frozen flags.
    pub frozen: &'a [bool],
    /// Mobile flags.
    pub mobile: &'a [bool],
    /// Positions at the last rebuild [m].
    pub x_ref: &'a [f64],
    /// x2 positions at the last rebuild [m].
    pub y_ref: &'a [f64],
}

impl Particles {
    /// The arrays of discs `0..n` (at most the owned ones), each borrowed on its own.
    pub fn columns(&mut self, n: usize) -> Columns<'_> {
        let n = n.min(self.n_local);
        Columns {
            x: &mut self.x[..n],
            y: &mut self.y[..n],
            vx: &mut self.vx[..n],
            vy: &mut self.vy[..n],
            omega: &mut self.omega[..n],
            fx: &mut self.fx[..n],
            fy: &mut self.fy[..n],
            tq: &mut self.tq[..n],
            wall_xi: &mut self.wall_xi[..n],
            untouched: &mut self.untouched[..n],
            frozen: &self.frozen[..n],
            mobile: &self.mobile[..n],
            x_ref: &self.x_ref[..n],
            y_ref: &self.y_ref[..n],
        }
    }

    /// A store of owned discs at the given positions and velocities, ids 0..n, no spin.
    pub fn new(pos: &[Vec2], vel: &[Vec2]) -> Self {
        let n = pos.len();
        assert_eq!(n, vel.len(), "one velocity per position");
        Particles {
            id: (0..n as u32).collect(),
            x: pos.iter().map(|p| p.x).collect(),
            y: pos.iter().map(|p| p.y).collect(),
            vx: vel.iter().map(|v| v.x).collect(),
            vy: vel.iter().map(|v| v.y).collect(),
            omega: vec![0.0; n],
            fx: vec![0.0; n],
            fy: vec![0.0; n],
            tq: vec![0.0; n],
            wall_xi: vec![[0.0; N_WALLS]; n],
            untouched: vel.iter().map(|v| *v == vel[0]).collect(),
            frozen: vec![false; n],
            mobile: vec![false; n],
            x_ref: pos.iter().map(|p| p.x).collect(),
            y_ref: pos.iter().map(|p| p.y).collect(),
            n_local: n,
        }
    }

    /// Total number of entries (owned + ghosts).
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when the store holds no disc.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Position of entry `i` [m].
    pub fn pos(&self, i: usize) -> Vec2 {
        Vec2::new(self.x[i], self.y[i])
    }

    /// Velocity of entry `i` [m/s].
    pub fn vel(&self, i: usize) -> Vec2 {
        Vec2::new(self.vx[i], self.vy[i])
    }

    /// Reorder every per-disc array so that new entry `k` is old entry `perm[k]`, by the team
    /// of `cuts` (each array gathered into `scratch` and copied back, chunk by chunk).
    /// `scratch` is reused between calls so re-sorting allocates nothing once warm.
    /// A `perm` shorter than the store permutes its first `perm.len()` entries among themselves
    /// (it must map `0..perm.len()` onto itself) and leaves the rest in place.
    pub fn permute(&mut self, perm: &[u32], scratch: &mut PermuteScratch, cuts: &Cuts) {
        debug_assert!(perm.len() <= self.len());
        let homes = || cuts.homes(perm.len().div_ceil(CHUNK));
        let floats = |v: &mut [f64], tmp: &mut Vec<f64>| apply(v, perm, tmp, homes);
        let s = scratch;
        floats(&mut self.x, &mut s.f);
        floats(&mut self.y, &mut s.f);
        floats(&mut self.vx, &mut s.f);
        floats(&mut self.vy, &mut s.f);
        floats(&mut self.omega, &mut s.f);
        floats(&mut self.fx, &mut s.f);
        floats(&mut self.fy, &mut s.f);
        floats(&mut self.tq, &mut s.f);
        floats(&mut self.x_ref, &mut s.f);
        floats(&mut self.y_ref, &mut s.f);
        apply(&mut self.wall_xi, perm, &mut s.w, homes);
        apply(&mut self.id, perm, &mut s.u, homes);
        apply(&mut self.untouched, perm, &mut s.b, homes);
        apply(&mut self.frozen, perm, &mut s.b, homes);
        apply(&mut self.mobile, perm, &mut s.b, homes);
    }

    /// Index of the disc with stable id `id`, if present (linear search; for tests and tools).
    pub fn index_of(&self, id: u32) -> Option<usize> {
        self.id.iter().position(|&v| v == id)
    }
}

/// Reusable buffers for [`Particles::permute`].
#[derive(Clone, Debug, Default)]
pub struct PermuteScratch {
    f: Vec<f64>,
    w: Vec<[f64; N_WALLS]>,
    u: Vec<u32>,
    b: Vec<bool>,
}

/// `v[..perm.len()]` reordered so that new entry k is old entry `perm[k]`, through `tmp`, by the
/// team in chunks of [`CHUNK`] entries (`homes` the members' runs of chunks).
fn apply<T: Copy + Send + Sync, H: Iterator<Item = std::ops::Range<usize>>>(
    v: &mut [T],
    perm: &[u32],
    tmp: &mut Vec<T>,
    homes: impl Fn() -> H,
) {
    let Some(&fill) = v.first() else {
        return;
    };
    let len = perm.len();
    // Every entry is overwritten below: only a longer scratch needs its new entries filled.
    tmp.resize(len, fill);
    let from = &*v;
    team::run_homed(Strided::chunks(&mut tmp[..], CHUNK), homes(), |c, t| {
        for (d, &p) in t.iter_mut().zip(&perm[c * CHUNK..]) {
            *d = from[p as usize];
        }
    });
    let tmp = &tmp[..];
    team::run_homed(Strided::chunks(&mut v[..len], CHUNK), homes(), |c, d| {
        d.copy_from_slice(&tmp[c * CHUNK..c * CHUNK + d.len()]);
    });
}
