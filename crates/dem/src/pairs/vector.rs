//! The pair pass over one chunk's rows with the contact law several entries at a time, written
//! once over a lane type ([`crate::simd`]) and instantiated for AVX2, AVX-512F and NEON; the
//! same bits as the scalar pass.
//!
//! The chunk's entries are taken in blocks of [`BLK`]. For each block:
//! 1. `screen` gathers both discs' positions a vector of entries at a time, computes dx, dy
//!    and r² as the scalar pass does, and compresses the touching entries (their positions in
//!    the block, discs, partners, dx, dy, r² and ξ) in list order; ξ is zeroed where an entry
//!    does not touch.
//! 2. `law` evaluates [`crate::contact::law`] over the compressed entries only (all lanes
//!    touching but in the last vector), and leaves each one's force, R·F_t, overlap and new ξ
//!    in compressed order.
//! 3. A scalar walk over the compressed entries adds them up as the scalar pass does: each
//!    disc's sum over its touching entries in list order, added to its share when the next
//!    row's entries begin, and the partners' shares in entry order; it puts each new ξ back at
//!    its entry. The entries that do not touch, which the scalar pass skips, are never looked
//!    at again.
//!
//! The geometry's operations are the scalar pass's, one for one, in the same order, and the law
//! is the scalar pass's own function, so each entry's values are the same bits, and so are the
//! sums: the results do not depend on which pass ran, nor on the machine (`tests/pairs.rs`
//! compares every kernel the machine runs with the scalar pass over whole runs).

use super::{Kinematics, PairStat, Shares};
use crate::contact::{law, Coeffs, ContactModel};
use crate::math::Vec2;
use crate::neighbor::{ListChunk, CHUNK};
use crate::simd::{Lanes, Real};
use std::cell::RefCell;

/// Entries per block (a multiple of every lane count): the block's buffers, about 10 KiB,
/// stay in L1.
const BLK: usize = 128;

/// The geometry, as the vector pass needs it.
#[derive(Clone, Copy)]
struct Geometry {
    dt: f64,
    diameter: f64,
    radius: f64,
    d2: f64,
    /// Period [m], or `None`.
    period: Option<f64>,
}

/// One block's entries in and the law's outcome out.
struct Block {
    /// Array index of each entry's disc and of its partner (padded to whole vectors with a
    /// valid index, the chunk's first disc).
    own: [i32; BLK],
    nbr: [i32; BLK],
    /// ξ before the step, +0 where the entry does not touch [m].
    xi: [f64; BLK],
    /// The touching entries, compressed in list order (valid up to `contacts`, then padded to
    /// a whole vector): their positions in the block, discs and partners, dx, dy [m], r² [m²]
    /// and ξ [m] in; their new ξ, force on the disc [N], R·F_t [N·m] and overlap [m] out.
    at: [i32; BLK],
    c_own: [i32; BLK],
    c_nbr: [i32; BLK],
    dx: [f64; BLK],
    dy: [f64; BLK],
    r2: [f64; BLK],
    c_xi: [f64; BLK],
    fx: [f64; BLK],
    fy: [f64; BLK],
    rft: [f64; BLK],
    overlap: [f64; BLK],
    /// Touching entries in the block, and their largest overlap [m] (0 if none).
    contacts: usize,
    max_overlap: f64,
}

thread_local! {
    /// Each thread's block, made once: zeroing its 14 KiB for every chunk cost about 3% of a
    /// dense run.
    static SCRATCH: RefCell<Option<Box<Block>>> = const { RefCell::new(None) };
}

impl Block {
    fn new() -> Self {
        Block {
            own: [0; BLK],
            nbr: [0; BLK],
            xi: [0.0; BLK],
            at: [0; BLK],
            c_own: [0; BLK],
            c_nbr: [0; BLK],
            dx: [0.0; BLK],
            dy: [0.0; BLK],
            r2: [0.0; BLK],
            c_xi: [0.0; BLK],
            fx: [0.0; BLK],
            fy: [0.0; BLK],
            rft: [0.0; BLK],
            overlap: [0.0; BLK],
            contacts: 0,
            max_overlap: 0.0,
        }
    }
}

/// The vector counterpart of [`super::chunk_pass`]: the same arguments and the same results, bit
/// for bit, over lane type `L`.
///
/// # Safety
/// The processor runs `L`'s instructions.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) unsafe fn chunk_pass<L: Lanes>(
    list: &mut ListChunk,
    base: usize,
    gbase: usize,
    n: usize,
    (x, y, vx, vy, omega): Kinematics,
    (fx, fy, tq, untouched): Shares,
    model: &ContactModel,
    (diameter, period, dt): (f64, Option<f64>, f64),
) -> PairStat {
    let mut st = PairStat::default();
    if base >= n {
        return st;
    }
    let g = Geometry {
        dt,
        diameter,
        radius: 0.5 * diameter,
        d2: diameter * diameter,
        period,
    };
    let np = x.len();
    let (y, vx, vy, omega) = (&y[..np], &vx[..np], &vy[..np], &omega[..np]);
    let len = fx.len();
    let (fy, tq, untouched) = (&mut fy[..len], &mut tq[..len], &mut untouched[..len]);
    let rows = CHUNK.min(n - base);
    // The gathers below read x[i] for i = base + k (k < rows) and x[j] for every listed j.
    assert!(base + rows <= np && np <= i32::MAX as usize);
    let (start, end) = (list.start[0] as usize, list.start[rows] as usize);
    SCRATCH.with_borrow_mut(|scratch| {
        let blk = scratch.get_or_insert_with(|| Box::new(Block::new()));
        // SAFETY: the caller's contract, and the block's contents are overwritten by each
        // block's `load_block` and `screen` before they are read.
        unsafe {
            blocks::<L>(
                blk,
                list,
                (base, gbase, np),
                (start, end),
                (x, y, vx, vy, omega),
                (fx, fy, tq, untouched),
                model,
                &g,
                &mut st,
            )
        };
    });
    st
}

/// The blocks of entries `start..end` of a chunk's list: screen, law and walk (see the module
/// docs), the outcome added to `st`.
///
/// # Safety
/// As [`chunk_pass`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
unsafe fn blocks<L: Lanes>(
    blk: &mut Block,
    list: &mut ListChunk,
    (base, gbase, np): (usize, usize, usize),
    (start, end): (usize, usize),
    (x, y, vx, vy, omega): Kinematics,
    (fx, fy, tq, untouched): Shares,
    model: &ContactModel,
    g: &Geometry,
    st: &mut PairStat,
) {
    // The row being summed (array index; none yet) and its sums so far: the disc's sum over its
    // touching entries in list order, added to its share once the next row's first touching
    // entry (or the end of the chunk) is reached, as the scalar pass adds it at the end of the
    // row (no other share reaches the disc in between: partners have higher indices). A row
    // with no touching entry adds +0 in the scalar pass, which changes no share (none is −0).
    let mut row = usize::MAX;
    let mut f = Vec2::ZERO;
    let mut t = 0.0;
    let mut fill_row = 0;
    let mut lo = start;
    while lo < end {
        let hi = (lo + BLK).min(end);
        fill_row = load_block::<L>(blk, list, base, lo, hi, fill_row, np);
        // SAFETY: the caller's contract (L's instructions), and `screen` and `law` read the
        // five slices only at the indices in `blk.own`/`blk.nbr`, which are below their common
        // length `np` (the discs' by the assert above, the partners' checked by `load_block`).
        unsafe {
            screen::<L>(blk, hi - lo, (x, y), g);
            law_pass::<L>(blk, (vx, vy, omega), model, g);
        }
        let touching = blk.contacts;
        st.contacts += touching as u64;
        // The first entry of the largest overlap, as the scalar pass's strict test in list
        // order finds it (the touching entries are in list order, and the running maximum
        // starts at 0).
        if blk.max_overlap > st.max_overlap {
            st.max_overlap = blk.max_overlap;
            if let Some(k) = blk.overlap[..touching]
                .iter()
                .position(|&o| o == blk.max_overlap)
            {
                st.at = (blk.c_own[k] as u32, blk.c_nbr[k] as u32);
            }
        }
        let xi = &mut list.xi[lo..hi];
        xi.copy_from_slice(&blk.xi[..hi - lo]);
        for k in 0..touching {
            xi[blk.at[k] as usize] = blk.c_xi[k];
            let (i, j) = (blk.c_own[k] as usize, blk.c_nbr[k] as usize);
            if i != row {
                if row != usize::MAX {
                    add_row((fx, fy, tq, untouched), row - gbase, f, t);
                }
                row = i;
                f = Vec2::ZERO;
                t = 0.0;
            }
            let (fcx, fcy, rft) = (blk.fx[k], blk.fy[k], blk.rft[k]);
            f += Vec2::new(fcx, fcy);
            t += rft;
            let jl = j - gbase;
            fx[jl] -= fcx;
            fy[jl] -= fcy;
            tq[jl] += rft;
            untouched[jl] = false;
        }
        lo = hi;
    }
    if row != usize::MAX {
        add_row((fx, fy, tq, untouched), row - gbase, f, t);
    }
}

/// A touching row's sums added to its disc's share `kl`, as the scalar pass adds them at the
/// end of the row.
#[inline(always)]
fn add_row((fx, fy, tq, untouched): Shares, kl: usize, f: Vec2, t: f64) {
    fx[kl] += f.x;
    fy[kl] += f.y;
    tq[kl] += t;
    untouched[kl] = false;
}

/// Fill the block with entries `lo..hi` (at most [`BLK`]): their discs (rows from `row`, the
/// row of entry `lo`, on), partners and ξ, the last vector padded. Panics, as the scalar pass's
/// indexing would, if a partner lies outside the `np` discs. Returns the row of entry `hi` (the
/// last row beginning at or before it).
#[inline(always)]
fn load_block<L: Lanes>(
    blk: &mut Block,
    list: &ListChunk,
    base: usize,
    lo: usize,
    hi: usize,
    row: usize,
    np: usize,
) -> usize {
    let m = hi - lo;
    // Row of each entry without a branch per entry: mark where each later row begins, then
    // count the marks (an empty row marks the same place as the next).
    let mut mark = [0i32; BLK];
    let mut k = row + 1;
    while k < list.start.len() && (list.start[k] as usize) < hi {
        mark[list.start[k] as usize - lo] += 1;
        k += 1;
    }
    let mut r = (base + row) as i32;
    for (o, &d) in blk.own[..m].iter_mut().zip(&mark[..m]) {
        r += d;
        *o = r;
    }
    // The row of entry hi: the last row that begins at or before it.
    while k < list.start.len() && list.start[k] as usize <= hi {
        k += 1;
    }
    let row = k - 1;
    let top = list.nbr[lo..hi].iter().copied().max().unwrap_or(0) as usize;
    assert!(top < np, "neighbour index {top} out of range ({np} discs)");
    for (d, &j) in blk.nbr[..m].iter_mut().zip(&list.nbr[lo..hi]) {
        *d = j as i32;
    }
    blk.xi[..m].copy_from_slice(&list.xi[lo..hi]);
    let padded = m.next_multiple_of(L::N);
    blk.own[m..padded].fill(base as i32);
    blk.nbr[m..padded].fill(base as i32);
    blk.xi[m..padded].fill(0.0);
    row
}

/// The touching test over the block's first `m` entries, a vector at a time: the touching
/// entries compressed in list order (see [`Block`]), padded with copies of the first entry to
/// a whole vector, their number in `blk.contacts`, and ξ set to +0 where an entry does not
/// touch. dx, dy and r² as the scalar pass computes them.
///
/// # Safety
/// The processor runs `L`'s instructions, and every index in `blk.own[..m]` and
/// `blk.nbr[..m]` (rounded up to whole vectors) is below the length of both slices.
#[inline(always)]
unsafe fn screen<L: Lanes>(blk: &mut Block, m: usize, (x, y): (&[f64], &[f64]), g: &Geometry) {
    // SAFETY: (every load, store and gather) v + N ≤ BLK, as BLK is a multiple of N and
    // v < m ≤ BLK; a compressed store writes at most N values at nt ≤ v; every index is below
    // the slices' length (the caller's contract).
    unsafe {
        let d2 = L::splat(g.d2);
        let zero = L::splat(0.0);
        let mut nt = 0usize;
        for v in (0..m).step_by(L::N) {
            let live = L::first(m - v);
            let ii = L::load_idx(blk.own.as_ptr().add(v));
            let jj = L::load_idx(blk.nbr.as_ptr().add(v));
            let xi = L::gather(x.as_ptr(), ii);
            let yi = L::gather(y.as_ptr(), ii);
            let xj = L::gather(x.as_ptr(), jj);
            let yj = L::gather(y.as_ptr(), jj);
            let mut dx = xj - xi;
            if let Some(w) = g.period {
                // min_image: d − w above w/2, d + w below −w/2.
                let wv = L::splat(w);
                let above = dx.gt(L::splat(0.5 * w));
                let below = dx.lt(L::splat(-0.5 * w));
                dx = L::select(above, dx - wv, L::select(below, dx + wv, dx));
            }
            let dy = yj - yi;
            let r2 = dx * dx + dy * dy;
            let touch = r2.lt(d2) & live;
            let old = L::load(blk.xi.as_ptr().add(v));
            L::select(touch, old, zero).store(blk.xi.as_mut_ptr().add(v));
            L::compress_idx(L::iota(v as i32), touch, blk.at.as_mut_ptr().add(nt));
            L::compress_idx(ii, touch, blk.c_own.as_mut_ptr().add(nt));
            L::compress_idx(jj, touch, blk.c_nbr.as_mut_ptr().add(nt));
            dx.compress(touch, blk.dx.as_mut_ptr().add(nt));
            dy.compress(touch, blk.dy.as_mut_ptr().add(nt));
            r2.compress(touch, blk.r2.as_mut_ptr().add(nt));
            old.compress(touch, blk.c_xi.as_mut_ptr().add(nt));
            nt += L::bits(touch).count_ones() as usize;
        }
        // Padding: the first entry (valid indices; its results are never read).
        let padded = nt.next_multiple_of(L::N);
        for k in nt..padded {
            blk.at[k] = 0;
            blk.c_own[k] = blk.own[0];
            blk.c_nbr[k] = blk.nbr[0];
            blk.dx[k] = 0.0;
            blk.dy[k] = 0.0;
            blk.r2[k] = g.d2;
            blk.c_xi[k] = 0.0;
        }
        blk.contacts = nt;
    }
}

/// The contact law over the touching entries `screen` compressed, a vector at a time: each
/// one's force, R·F_t, overlap and new ξ (in the same compressed order), with the scalar pass's
/// operations in their order, and the largest overlap.
///
/// # Safety
/// The processor runs `L`'s instructions, `screen` has run on the block, and every index in
/// `blk.c_own` and `blk.c_nbr` up to the padded count is below the length of the three slices.
#[inline(always)]
unsafe fn law_pass<L: Lanes>(
    blk: &mut Block,
    (vx, vy, omega): (&[f64], &[f64], &[f64]),
    model: &ContactModel,
    g: &Geometry,
) {
    // SAFETY: (every load, store and gather) v + N ≤ the padded count ≤ BLK; indices below the
    // slices' length (the caller's contract).
    unsafe {
        let c = model.coeffs();
        let c = Coeffs {
            kn: L::splat(c.kn),
            damp: L::splat(c.damp),
            ks: L::splat(c.ks),
            slip: L::splat(c.slip),
        };
        let dt = L::splat(g.dt);
        let diameter = L::splat(g.diameter);
        let radius = L::splat(g.radius);
        let one = L::splat(1.0);
        let zero = L::splat(0.0);
        let nt = blk.contacts;
        let mut largest = zero;
        for v in (0..nt).step_by(L::N) {
            let live = L::first(nt - v);
            let dx = L::load(blk.dx.as_ptr().add(v));
            let dy = L::load(blk.dy.as_ptr().add(v));
            let r2 = L::load(blk.r2.as_ptr().add(v));
            let ii = L::load_idx(blk.c_own.as_ptr().add(v));
            let jj = L::load_idx(blk.c_nbr.as_ptr().add(v));
            let r = r2.sqrt();
            let inv = one / r;
            let n = (dx * inv, dy * inv);
            let overlap = diameter - r;
            let w = (
                L::gather(vx.as_ptr(), ii) - L::gather(vx.as_ptr(), jj),
                L::gather(vy.as_ptr(), ii) - L::gather(vy.as_ptr(), jj),
            );
            let spin = radius * (L::gather(omega.as_ptr(), ii) + L::gather(omega.as_ptr(), jj));
            let mut xi = L::load(blk.c_xi.as_ptr().add(v));
            let f = law(&c, overlap, n, w, spin, dt, &mut xi);
            xi.store(blk.c_xi.as_mut_ptr().add(v));
            f.fx.store(blk.fx.as_mut_ptr().add(v));
            f.fy.store(blk.fy.as_mut_ptr().add(v));
            (radius * f.ft).store(blk.rft.as_mut_ptr().add(v));
            let overlap = L::select(live, overlap, zero);
            largest = largest.cap_below(overlap);
            overlap.store(blk.overlap.as_mut_ptr().add(v));
        }
        let mut lanes = [0.0; 8];
        largest.to_array(&mut lanes);
        blk.max_overlap = lanes[..L::N].iter().fold(0.0, |m: f64, &o| m.cap_below(o));
    }
}

/// The pass for each lane type, compiled with its instructions enabled.
pub(super) mod isa {
    use super::*;

    macro_rules! instance {
        ($name:ident, $lanes:ty, $feature:literal) => {
            /// [`super::chunk_pass`] over this lane type.
            ///
            /// # Safety
            /// The processor runs the instructions of the lane type.
            #[allow(clippy::too_many_arguments)]
            #[target_feature(enable = $feature)]
            pub(in crate::pairs) unsafe fn $name(
                list: &mut ListChunk,
                base: usize,
                gbase: usize,
                n: usize,
                kin: Kinematics,
                shares: Shares,
                model: &ContactModel,
                geo: (f64, Option<f64>, f64),
            ) -> PairStat {
                // SAFETY: the caller's contract.
                unsafe { chunk_pass::<$lanes>(list, base, gbase, n, kin, shares, model, geo) }
            }
        };
    }
    #[cfg(target_arch = "x86_64")]
    instance!(avx2, crate::simd::avx2::F64x4, "avx2");
    #[cfg(target_arch = "x86_64")]
    instance!(avx512, crate::simd::avx512::F64x8, "avx512f");
    #[cfg(target_arch = "aarch64")]
    instance!(neon, crate::simd::neon::F64x2, "neon");
}
