//! Disc–disc forces over the half neighbour list, parallel over fixed chunks of discs.
//!
//! Each pair is evaluated once, by the chunk of its lower index, which adds the force to its own
//! disc and subtracts it from the partner (the kernel is exactly antisymmetric, see
//! [`ContactModel::force`], so this is the force the partner would compute). A chunk's partners
//! lie in the chunk itself or at most `reach` chunks ahead ([`crate::neighbor::ListChunk::reach`]).
//! The chunks are taken in writer units of G consecutive chunks (G = 1 unless the reach is long,
//! see `colouring`), and the units are coloured u mod (1 + ⌈B/G⌉), B the farthest any unit's
//! entries reach past its last chunk: the units of one colour write disjoint slices (their own
//! and the ones they reach) and run in parallel; the colours run one after another. Every force
//! is thus summed in an order fixed by the list alone (the contributions of lower units in
//! colour order, then the disc's own unit in index order), the same bits on any number of
//! threads.
//!
//! With a vector kernel ([`crate::simd::Kernel`]: AVX2, AVX-512F, NEON) the rows of every chunk
//! go through the vector pass (`vector.rs`), which screens a vector of entries at a time,
//! evaluates the law on the touching ones only and gives the same bits.
//!
//! The chunks of each colour are shared among the threads by [`crate::team::run_homed`]: each
//! thread takes the groups whose writer unit lies in its run of the step's cuts first.

mod vector;

use crate::contact::ContactModel;
use crate::math::Vec2;
use crate::neighbor::{min_image, ListChunk, CHUNK};
use crate::particles::{Columns, Particles};
use crate::simd::{Isa, Kernel};
use crate::team::{self, Cuts, Parts, Strided};

/// Per-chunk outcome of the pair pass.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairStat {
    /// Largest pair overlap [m].
    pub max_overlap: f64,
    /// Disc with that overlap and its partner (array indices).
    pub at: (u32, u32),
    /// Number of touching pairs.
    pub contacts: u64,
}

/// Overwrite the force and torque of discs `0..n` with the sum of their pair contacts (discs
/// from `n` on, a deferred tail, have no entries and keep their zero forces).
/// `stats` receives one entry per chunk (resized as needed; no allocation once warm). Returns
/// the number of colours (parallel passes) used. `kernel` picks the pass over each chunk's
/// rows (the same bits either way). `records` holds discs `0..n`'s [x, y, v_x, v_y] where the
/// kernel reads them ([`fill_records`]; otherwise it is not read).
#[allow(clippy::too_many_arguments)]
pub fn pair_forces(
    kernel: Kernel,
    p: &mut Particles,
    n: usize,
    lists: &mut [ListChunk],
    model: &ContactModel,
    diameter: f64,
    period: Option<f64>,
    dt: f64,
    cuts: &Cuts,
    stats: &mut Vec<PairStat>,
    records: &[[f64; 4]],
) -> usize {
    let n = n.min(p.n_local);
    let nchunks = n.div_ceil(CHUNK).min(lists.len());
    // Kept from the previous pass: each chunk's touching count weighs its cost (`chunk_costs`).
    stats.resize(nchunks, PairStat::default());
    let (unit, colours) = colouring(&lists[..nchunks]);
    // Discs per writer unit and per group (a unit and the units its entries reach).
    let unit_len = unit * CHUNK;
    let span = colours * unit_len;
    let nunits = nchunks.div_ceil(unit);
    let Columns {
        x,
        y,
        vx,
        vy,
        omega,
        fx,
        fy,
        tq,
        untouched,
        ..
    } = p.columns(n);
    let (x, y, vx, vy, omega) = (&*x, &*y, &*vx, &*vy, &*omega);
    // The records the vector pass reads where the kernel uses them (checked there).
    let rec = if kernel.uses_records() { records } else { &[] };
    for colour in 0..colours.min(nunits) {
        // Group g holds unit u = colour + g·colours (the writer) and the units it reaches: its
        // shares are discs lo + g·span .. lo + (g + 1)·span, lo the unit's first disc.
        let lo = colour * unit_len;
        let ngroups = (nunits - colour)
            .div_ceil(colours)
            .min((n - lo).div_ceil(span));
        // Each member's home: the groups whose writer unit begins in its run of chunks (a
        // contiguous run of groups; see `team::run_homed`).
        // The first group whose writer unit, colour + g·colours, begins at or after the run's
        // first chunk.
        let first = |t: usize| {
            let u0 = cuts.chunks(t, nchunks).start.div_ceil(unit);
            u0.saturating_sub(colour).div_ceil(colours).min(ngroups)
        };
        let homes = (0..cuts.members()).map(|t| {
            let g0 = if t == 0 { 0 } else { first(t) };
            let g1 = if t + 1 == cuts.members() {
                ngroups
            } else {
                first(t + 1)
            };
            g0..g1.max(g0)
        });
        // Group g: its writer unit's lists and stats, and its shares.
        let from = (colour * unit).min(nchunks);
        let stride = colours * unit;
        let parts = (
            Strided::new(&mut lists[..nchunks], from, stride, unit),
            Strided::new(&mut stats[..nchunks], from, stride, unit),
            Strided::new(&mut *fx, lo, span, span),
            Strided::new(&mut *fy, lo, span, span),
            Strided::new(&mut *tq, lo, span, span),
            Strided::new(&mut *untouched, lo, span, span),
        );
        debug_assert_eq!(parts.count(), ngroups);
        team::run_homed(parts, homes, |g, (lists, stats, fx, fy, tq, untouched)| {
            let gbase = lo + g * span;
            if colour == 0 {
                // No unit has written to this group yet, and none of a later colour will
                // before this unit's turn: clear it.
                fx.fill(0.0);
                fy.fill(0.0);
                tq.fill(0.0);
            }
            for (u, (list, stat)) in lists.iter_mut().zip(stats.iter_mut()).enumerate() {
                let base = gbase + u * CHUNK;
                let kin = (x, y, vx, vy, omega, rec);
                let shares = (&mut fx[..], &mut fy[..], &mut tq[..], &mut untouched[..]);
                let geo = (diameter, period, dt);
                let args = (list, base, gbase, n, kin, shares, model, geo);
                *stat = chunk_pass_with(kernel, args);
            }
        });
    }
    colours.min(nunits)
}

/// Write each disc's [x, y, v_x, v_y] of discs `from..n` into `records` (resized to `n`), by
/// the team, where `kernel`'s pair pass reads them ([`Kernel::uses_records`]); else leave
/// `records` empty. The drift writes them every step ([`crate::integrate::kick_drift`]); this
/// is for the first step and after a rebuild, which may move discs from `from` on.
pub fn fill_records(
    kernel: Kernel,
    p: &Particles,
    (from, n): (usize, usize),
    records: &mut Vec<[f64; 4]>,
    cuts: &Cuts,
) {
    if !kernel.uses_records() {
        records.clear();
        return;
    }
    let n = n.min(p.n_local);
    records.resize(n, [0.0; 4]);
    let first = from.min(n) / CHUNK;
    let (x, y, vx, vy) = (&p.x[..n], &p.y[..n], &p.vx[..n], &p.vy[..n]);
    team::run_homed(
        Strided::chunks(&mut records[..], CHUNK),
        cuts.homes(n.div_ceil(CHUNK)),
        |c, rec| {
            if c < first {
                return;
            }
            let lo = c * CHUNK;
            for (k, r) in rec.iter_mut().enumerate() {
                let i = lo + k;
                *r = [x[i], y[i], vx[i], vy[i]];
            }
        },
    );
}

/// An estimate of what each of the first `nchunks` chunks costs per step [ns]: the two
/// integration passes over its discs and its pair pass, by its entries and the touching count
/// of the previous pass. Only where the team's cuts fall depends on it, never a result.
pub fn chunk_costs<'a>(
    kernel: Kernel,
    lists: &'a [ListChunk],
    stats: &'a [PairStat],
    n: usize,
) -> impl Iterator<Item = f64> + Clone + 'a {
    let nchunks = n.div_ceil(CHUNK).min(lists.len());
    let vector = kernel.isa() != Isa::Scalar;
    lists[..nchunks].iter().enumerate().map(move |(c, list)| {
        let discs = (n - c * CHUNK).min(CHUNK) as f64;
        let entries = list.nbr.len();
        let touching = stats.get(c).map_or(0, |s| s.contacts);
        // ns per disc (the two integration passes), per entry and per touching entry of the
        // pair passes, roughly as the lattice bench and b1's stage timers give them.
        let pairs = if vector {
            1.5 * entries as f64 + 5.0 * touching as f64
        } else {
            1.5 * entries as f64 + 8.0 * touching as f64
        };
        5.0 * discs + pairs
    })
}

/// Chunks per writer unit and the number of colours. A unit of G chunks whose entries reach at
/// most B chunks past its last needs 1 + ⌈B/G⌉ colours; G = max(1, ⌊R/2⌋) for the largest
/// reach R keeps that near 3 on a wide column (R ≈ 11 on paper-a: 4 colours instead of 12, so
/// 3× fewer parallel passes and the rows of neighbouring chunks in one thread's run), and
/// G = 1, one chunk per unit as before, on a narrow one.
fn colouring(lists: &[ListChunk]) -> (usize, usize) {
    let reach = lists.iter().map(|l| l.reach as usize).max().unwrap_or(0);
    let unit = (reach / 2).max(1);
    let beyond = lists
        .iter()
        .enumerate()
        .map(|(c, l)| (c + l.reach as usize).saturating_sub((c / unit) * unit + unit - 1))
        .max()
        .unwrap_or(0);
    (unit, 1 + beyond.div_ceil(unit))
}

/// The arguments of a chunk's pass.
type ChunkArgs<'a, 'b> = (
    &'a mut ListChunk,
    usize,
    usize,
    usize,
    Kinematics<'b>,
    Shares<'b>,
    &'a ContactModel,
    (f64, Option<f64>, f64),
);

/// One chunk's pass with `kernel`'s instructions.
#[inline(always)]
fn chunk_pass_with(
    kernel: Kernel,
    (list, base, gbase, n, kin, shares, model, geo): ChunkArgs,
) -> PairStat {
    // A `Kernel` of an instruction set exists only where the processor runs it
    // (`Kernel::new` checks), which is the vector passes' one requirement.
    match kernel.isa() {
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => {
            // SAFETY: the kernel proves AVX2 (above).
            unsafe { vector::isa::avx2(list, base, gbase, n, kin, shares, model, geo) }
        }
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => {
            // SAFETY: the kernel proves AVX-512F (above).
            unsafe { vector::isa::avx512(list, base, gbase, n, kin, shares, model, geo) }
        }
        #[cfg(target_arch = "aarch64")]
        Isa::Neon => {
            // SAFETY: the kernel proves NEON (above).
            unsafe { vector::isa::neon(list, base, gbase, n, kin, shares, model, geo) }
        }
        _ => chunk_pass(list, base, gbase, n, kin, shares, model, geo),
    }
}

/// x, y, v_x, v_y, ω of every disc.
type Kinematics<'a> = (
    &'a [f64],
    &'a [f64],
    &'a [f64],
    &'a [f64],
    &'a [f64],
    &'a [[f64; 4]],
);
/// A group's slices of F_x, F_y, τ and the untouched flags.
type Shares<'a> = (&'a mut [f64], &'a mut [f64], &'a mut [f64], &'a mut [bool]);

/// The pair pass over one chunk's rows: discs `base..base + CHUNK` (below `n`), whose partners'
/// shares go to the group's slices, which start at disc `gbase`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn chunk_pass(
    list: &mut ListChunk,
    base: usize,
    gbase: usize,
    n: usize,
    (x, y, vx, vy, omega, _): Kinematics,
    (fx, fy, tq, untouched): Shares,
    model: &ContactModel,
    (diameter, period, dt): (f64, Option<f64>, f64),
) -> PairStat {
    let radius = 0.5 * diameter;
    let d2 = diameter * diameter;
    let mut st = PairStat::default();
    if base >= n {
        return st;
    }
    // All of one length, so that one bounds check on a partner's index serves the five loads,
    // and likewise for the four slices the partner's share goes to.
    let np = x.len();
    let (y, vx, vy, omega) = (&y[..np], &vx[..np], &vy[..np], &omega[..np]);
    let len = fx.len();
    let (fy, tq, untouched) = (&mut fy[..len], &mut tq[..len], &mut untouched[..len]);
    for k in 0..CHUNK.min(n - base) {
        let i = base + k;
        let kl = i - gbase;
        let (xi, yi) = (x[i], y[i]);
        let vi = Vec2::new(vx[i], vy[i]);
        let wi = omega[i];
        let mut f = Vec2::ZERO;
        let mut t = 0.0;
        let mut touching = false;
        let (a, b) = (list.start[k] as usize, list.start[k + 1] as usize);
        for e in a..b {
            let j = list.nbr[e] as usize;
            let mut dx = x[j] - xi;
            if let Some(w) = period {
                dx = min_image(dx, w);
            }
            let dy = y[j] - yi;
            let r2 = dx * dx + dy * dy;
            if r2 >= d2 {
                // Only a contact that just ended has history to discard; skip the store for the
                // many entries that are already +0 (a −0 is stored over, as the vector pass does).
                if list.xi[e].to_bits() != 0 {
                    list.xi[e] = 0.0;
                }
                continue;
            }
            let r = r2.sqrt();
            let inv = 1.0 / r;
            let nrm = Vec2::new(dx * inv, dy * inv);
            let overlap = diameter - r;
            let w = vi - Vec2::new(vx[j], vy[j]);
            let spin = radius * (wi + omega[j]);
            let (fc, ft) = model.force(overlap, nrm, w, spin, dt, &mut list.xi[e]);
            f += fc;
            t += radius * ft;
            // j > i lies in this group (the reach), so below gbase + span.
            let jl = j - gbase;
            fx[jl] -= fc.x;
            fy[jl] -= fc.y;
            tq[jl] += radius * ft;
            untouched[jl] = false;
            st.contacts += 1;
            touching = true;
            if overlap > st.max_overlap {
                st.max_overlap = overlap;
                st.at = (i as u32, j as u32);
            }
        }
        fx[kl] += f.x;
        fy[kl] += f.y;
        tq[kl] += t;
        if touching {
            untouched[kl] = false;
        }
    }
    st
}
