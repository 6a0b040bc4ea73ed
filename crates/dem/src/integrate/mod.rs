//! Velocity Verlet for translation and spin (the paper's Newmark-β with β = ½): a half kick and a
//! drift before the force evaluation, a half kick after it.
//!
//! The first half step is written once over a lane type (`vector.rs`): the scalar kernel runs
//! it one disc at a time, a vector kernel ([`crate::simd::Kernel`]) a vector of discs at a time
//! and the remainder one at a time, with the same bits.

mod vector;

use crate::neighbor::CHUNK;
use crate::particles::{Columns, Particles};
use crate::simd::{Isa, Kernel};
use crate::team::{self, chunked, Cuts};
use vector::Chunk;

/// Per-chunk outcome of the first half step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriftStat {
    /// Bounding box of the non-frozen discs' displacements since the last rebuild
    /// [dx_min, dx_max, dy_min, dy_max] [m] (empty: +∞, −∞, +∞, −∞).
    pub disp_box: [f64; 4],
    /// The same box over the quiet discs only (neither frozen nor mobile) [m].
    pub quiet_box: [f64; 4],
    /// The largest squared displacement of a quiet disc [m²] (0 when none).
    pub quiet_d2: f64,
    /// Index of the first disc with a non-finite position or velocity, if any.
    pub non_finite: Option<usize>,
    /// A non-frozen disc has strayed from free flight far enough to reach a frozen one.
    pub frontier: bool,
}

const EMPTY_BOX: [f64; 4] = [
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

impl Default for DriftStat {
    fn default() -> Self {
        DriftStat {
            disp_box: EMPTY_BOX,
            quiet_box: EMPTY_BOX,
            quiet_d2: 0.0,
            non_finite: None,
            frontier: false,
        }
    }
}

impl DriftStat {
    /// True when some non-frozen disc was seen.
    pub fn any(&self) -> bool {
        self.disp_box[0] <= self.disp_box[1]
    }

    /// True when some quiet disc was seen.
    pub fn any_quiet(&self) -> bool {
        self.quiet_box[0] <= self.quiet_box[1]
    }

    /// Largest |d_i − d_j| over all pairs of non-frozen discs is at most this [m]: the diagonal
    /// of the displacement box (a Galilean shift of the whole set costs nothing).
    pub fn spread(&self) -> f64 {
        diagonal(&self.disp_box)
    }

    /// The same bound over pairs of quiet discs [m]: the smaller of the box's diagonal and
    /// twice the largest displacement (|d_i − d_j| ≤ |d_i| + |d_j|; the tighter of the two when
    /// a few discs of a still bed move in different directions).
    pub fn spread_quiet(&self) -> f64 {
        diagonal(&self.quiet_box).min(2.0 * self.quiet_d2.sqrt())
    }
}

fn diagonal(b: &[f64; 4]) -> f64 {
    if b[0] > b[1] {
        return 0.0;
    }
    let [a, b, c, d] = *b;
    ((b - a) * (b - a) + (d - c) * (d - c)).sqrt()
}

/// Box `b` widened to hold `d` = [x_lo, x_hi, y_lo, y_hi], by plain comparisons (no branch, no
/// NaN handling).
#[inline(always)]
fn widen(b: [f64; 4], d: [f64; 4]) -> [f64; 4] {
    let lesser = |a: f64, c: f64| if c < a { c } else { a };
    let greater = |a: f64, c: f64| if c > a { c } else { a };
    [
        lesser(b[0], d[0]),
        greater(b[1], d[1]),
        lesser(b[2], d[2]),
        greater(b[3], d[3]),
    ]
}

/// The running outcome of a chunk's first half step: the two boxes, the largest quiet squared
/// displacement, and whether a disc crossed the frontier or went non-finite.
pub(crate) struct Running {
    all: [f64; 4],
    quiet: [f64; 4],
    quiet_d2: f64,
    frontier: bool,
    bad: bool,
}

impl Running {
    /// Nothing seen yet.
    const EMPTY: Running = Running {
        all: EMPTY_BOX,
        quiet: EMPTY_BOX,
        quiet_d2: 0.0,
        frontier: false,
        bad: false,
    };

    /// Widen the boxes to hold `all` and `quiet`, and the largest quiet squared displacement
    /// to `q2` (plain comparisons, as for each disc).
    #[inline(always)]
    fn widen(&mut self, all: [f64; 4], quiet: [f64; 4], q2: f64) {
        self.all = widen(self.all, all);
        self.quiet = widen(self.quiet, quiet);
        self.quiet_d2 = if q2 > self.quiet_d2 {
            q2
        } else {
            self.quiet_d2
        };
    }
}

fn union(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0].min(b[0]),
        a[1].max(b[1]),
        a[2].min(b[2]),
        a[3].max(b[3]),
    ]
}

/// The free-flight frontier: discs above `y_star` [m] are frozen and have moved by exactly
/// `shift` [m] since the last rebuild. A non-frozen disc i can reach a frozen one only once
/// |d_i − shift| ≥ y_star − y_ref_i − D.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frontier {
    /// Height above which untouched discs were frozen at the rebuild [m].
    pub y_star: f64,
    /// Displacement of the free flight since the rebuild [m].
    pub shift: (f64, f64),
    /// Disc diameter plus a round-off margin [m].
    pub reach: f64,
    /// Squared round-off tolerance on the deviation from free flight [m²] ((1e-11 D)², far below
    /// the generator's 1e-9 D gap between discs).
    pub tol2: f64,
}

/// v += ½Δt·F/m, ω += ½Δt·τ/I (twice when `pending`: the last step's second half kick, left
/// pending, then this step's first, from the same forces), then x += Δt·v, for discs `0..n`
/// (the rest is the deferred tail, see `tail.rs`). Returns the largest squared displacement since the
/// last rebuild among the non-frozen discs, whether one of them crossed the [`Frontier`], and the
/// first non-finite disc, if any. Deterministic (max, or and first index do not depend on the
/// order of reduction). `kernel` picks the scalar loop or the vector one (the same bits).
/// `records`, when given (at least `n` long), receives each disc's [x, y, v_x, v_y] after the
/// drift, for the pair pass ([`crate::pairs::fill_records`]).
#[allow(clippy::too_many_arguments)]
pub fn kick_drift(
    kernel: Kernel,
    p: &mut Particles,
    n: usize,
    cuts: &Cuts,
    (half_dt_m, half_dt_i, pending): (f64, f64, bool),
    dt: f64,
    fr: Frontier,
    records: Option<&mut [[f64; 4]]>,
) -> DriftStat {
    let Columns {
        x,
        y,
        vx,
        vy,
        omega,
        fx,
        fy,
        tq,
        x_ref,
        y_ref,
        frozen,
        mobile,
        ..
    } = p.columns(n);
    let nchunks = x.len().div_ceil(CHUNK);
    let records = records.map(|r| crate::team::Strided::chunks(&mut r[..x.len()], CHUNK));
    let parts = (chunked!(CHUNK; x, y, vx, vy, omega), records);
    let homes = cuts.homes(nchunks);
    let (fx, fy, tq) = (&*fx, &*fy, &*tq);
    /// One chunk's five position and velocity arrays.
    type Kin<'a> = (
        &'a mut [f64],
        &'a mut [f64],
        &'a mut [f64],
        &'a mut [f64],
        &'a mut [f64],
    );
    let chunk = |total: &mut DriftStat, c: usize, ((x, y, vx, vy, om), rec): (Kin, _)| {
        let lo = c * CHUNK;
        let len = x.len();
        let mut c = vector::Chunk {
            x,
            y,
            vx,
            vy,
            om,
            fx: &fx[lo..lo + len],
            fy: &fy[lo..lo + len],
            tq: &tq[lo..lo + len],
            xr: &x_ref[lo..lo + len],
            yr: &y_ref[lo..lo + len],
            fz: &frozen[lo..lo + len],
            mb: &mobile[lo..lo + len],
            rec,
        };
        let len = c.len();
        let mut acc = Running::EMPTY;
        let steps = (half_dt_m, half_dt_i, dt);
        drift_chunk(kernel, &mut c, (steps, pending), &fr, &mut acc);
        let Chunk { x, xr, y, yr, .. } = c;
        let non_finite = if acc.bad {
            (0..len)
                .find(|&k| {
                    let (dx, dy) = (x[k] - xr[k], y[k] - yr[k]);
                    !(dx * dx + dy * dy).is_finite()
                })
                .map(|k| lo + k)
        } else {
            None
        };
        *total = merge(
            *total,
            DriftStat {
                disp_box: acc.all,
                quiet_box: acc.quiet,
                quiet_d2: acc.quiet_d2,
                non_finite,
                frontier: acc.frontier,
            },
        );
    };
    team::run_homed_fold(parts, homes, DriftStat::default, chunk, merge)
}

/// Kick and drift one chunk's discs with `kernel`: the vector loop over the whole vectors, the
/// scalar one over the rest.
#[inline(always)]
fn drift_chunk(
    kernel: Kernel,
    c: &mut Chunk,
    steps: ((f64, f64, f64), bool),
    fr: &Frontier,
    acc: &mut Running,
) {
    let len = c.len();
    let whole = |lanes: usize| len / lanes * lanes;
    // A `Kernel` of an instruction set exists only where the processor runs it
    // (`Kernel::new` checks); each range is whole vectors within `len`.
    let from = match kernel.isa() {
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => {
            // SAFETY: the kernel proves AVX2; the range as above.
            unsafe { vector::isa::avx2(c, (0, whole(4)), steps, fr, acc) };
            whole(4)
        }
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => {
            // SAFETY: the kernel proves AVX-512F; the range as above.
            unsafe { vector::isa::avx512(c, (0, whole(8)), steps, fr, acc) };
            whole(8)
        }
        #[cfg(target_arch = "aarch64")]
        Isa::Neon => {
            // SAFETY: the kernel proves NEON; the range as above.
            unsafe { vector::isa::neon(c, (0, whole(2)), steps, fr, acc) };
            whole(2)
        }
        _ => 0,
    };
    // SAFETY: f64's lanes need no instruction beyond the base set; the range lies within `len`.
    unsafe { vector::run::<f64>(c, (from, len), steps, fr, acc) };
}

/// The outcome of two runs of discs together (min, max, or and first index: the same whatever
/// the order).
fn merge(a: DriftStat, b: DriftStat) -> DriftStat {
    DriftStat {
        disp_box: union(a.disp_box, b.disp_box),
        quiet_box: union(a.quiet_box, b.quiet_box),
        quiet_d2: a.quiet_d2.max(b.quiet_d2),
        frontier: a.frontier || b.frontier,
        non_finite: match (a.non_finite, b.non_finite) {
            (Some(i), Some(j)) => Some(i.min(j)),
            (i, j) => i.or(j),
        },
    }
}

/// Second half kick: v += ½Δt·F/m, ω += ½Δt·τ/I, for discs `0..n`, each member of the team
/// its discs of `cuts`.
pub fn kick(p: &mut Particles, n: usize, cuts: &Cuts, half_dt_m: f64, half_dt_i: f64) {
    let Columns {
        vx,
        vy,
        omega,
        fx,
        fy,
        tq,
        ..
    } = p.columns(n);
    let nchunks = vx.len().div_ceil(CHUNK);
    let parts = chunked!(CHUNK; vx, vy, omega);
    let (fx, fy, tq) = (&*fx, &*fy, &*tq);
    team::run_homed(parts, cuts.homes(nchunks), |c, (vx, vy, om)| {
        let (lo, len) = (c * CHUNK, vx.len());
        kick_chunk(
            (vx, vy, om),
            (&fx[lo..lo + len], &fy[lo..lo + len], &tq[lo..lo + len]),
            half_dt_m,
            half_dt_i,
        );
    });
}

/// The second half kick of one run of discs: v += ½Δt·F/m, ω += ½Δt·τ/I, for the discs of
/// `v` = (v1, v2, ω) [m/s, rad/s] from `f` = (F1, F2, τ) [N, N·m] (the runs at least as long).
pub fn kick_chunk(
    v: (&mut [f64], &mut [f64], &mut [f64]),
    f: (&[f64], &[f64], &[f64]),
    half_dt_m: f64,
    half_dt_i: f64,
) {
    let (vx, vy, om) = v;
    // Every slice of one length: no bounds check in the loop, which vectorises.
    let len = vx.len();
    let (vy, om) = (&mut vy[..len], &mut om[..len]);
    let (fx, fy, tq) = (&f.0[..len], &f.1[..len], &f.2[..len]);
    for k in 0..len {
        vx[k] += half_dt_m * fx[k];
        vy[k] += half_dt_m * fy[k];
        om[k] += half_dt_i * tq[k];
    }
}
