//! The pair pass over one chunk's rows with the contact law several entries at a time, written
//! once over a lane type ([`crate::simd`]) and instantiated for AVX2, AVX-512F and NEON; the
//! same bits as the scalar pass.
//!
//! The chunk's entries are taken in blocks of [`BLK`]. For each block:
//! 1. `screen` reads the entries' rows ([`ListChunk::row`]), partners and ξ from the list a
//!    vector at a time, gathers both discs' positions, computes dx, dy and r² as the scalar
//!    pass does, and compresses the touching entries (their positions in the block, discs,
//!    partners, dx, dy, r² and ξ) in list order; ξ is zeroed in the list where an entry does
//!    not touch.
//! 2. `law` evaluates [`crate::contact::law`] over the compressed entries only (all lanes
//!    touching but in the last vector), and leaves each one's force, R·F_t, overlap and new ξ
//!    in compressed order.
//! 3. A scalar walk over the compressed entries adds them up as the scalar pass does: each
//!    disc's sum over its touching entries in list order (kept in the block by row, and added
//!    to its share once the chunk's entries are done), and the partners' shares in entry
//!    order; it puts each new ξ back at its entry. The walk has no branch on the entries. The
//!    entries that do not touch, which the scalar pass skips, are never looked at again.
//!
//! The geometry's operations are the scalar pass's, one for one, in the same order, and the law
//! is the scalar pass's own function, so each entry's values are the same bits, and so are the
//! sums: the results do not depend on which pass ran, nor on the machine (`tests/pairs.rs`
//! compares every kernel the machine runs with the scalar pass over whole runs).

use super::{Kinematics, PairStat, Shares};
use crate::contact::{law, Coeffs, ContactModel};
use crate::neighbor::{min_image_lanes, ListChunk, CHUNK};
use crate::simd::{Lanes, Real};
use std::cell::RefCell;

/// Entries per block (a multiple of every lane count): the block's buffers, about 10 KiB,
/// stay in L1.
const BLK: usize = 128;

/// x and y of every disc, and their records where the lane type reads those
/// ([`Lanes::RECORDS`]; else empty).
type Positions<'a> = (&'a [f64], &'a [f64], &'a [[f64; 4]]);

/// v_x, v_y and ω of every disc, and the records as in [`Positions`].
type Velocities<'a> = (&'a [f64], &'a [f64], &'a [f64], &'a [[f64; 4]]);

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

/// One block's touching entries and the law's outcome.
struct Block {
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
    /// Each of the chunk's rows: its sums over its touching entries so far (F_x, F_y [N],
    /// τ [N·m]) and whether it has one; cleared as a chunk's pass begins.
    sum_x: [f64; CHUNK],
    sum_y: [f64; CHUNK],
    sum_t: [f64; CHUNK],
    has: [bool; CHUNK],
}

thread_local! {
    /// Each thread's block, made once: zeroing its 10 KiB for every chunk cost about 3% of a
    /// dense run.
    static SCRATCH: RefCell<Option<Box<Block>>> = const { RefCell::new(None) };
}

impl Block {
    fn new() -> Self {
        Block {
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
            sum_x: [0.0; CHUNK],
            sum_y: [0.0; CHUNK],
            sum_t: [0.0; CHUNK],
            has: [false; CHUNK],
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
    (x, y, vx, vy, omega, rec): Kinematics,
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
    // Records are read only where L uses them, and then must cover every disc.
    let rec = if L::RECORDS { &rec[..np] } else { &rec[..0] };
    let len = fx.len();
    let (fy, tq, untouched) = (&mut fy[..len], &mut tq[..len], &mut untouched[..len]);
    let rows = CHUNK.min(n - base);
    let (start, end) = (list.start[0] as usize, list.start[rows] as usize);
    // The gathers below read x[base + row] and x[j] for every entry's row and partner j: check
    // both once per chunk (panicking, as the scalar pass's indexing would). A row is one of the
    // chunk's `rows` discs, so base + row < n ≤ np, and its share lies in the group.
    let top = list.nbr[start..end].iter().copied().max().unwrap_or(0) as usize;
    assert!(
        top < np && np <= i32::MAX as usize / 4,
        "neighbour index {top} out of range ({np} discs)"
    );
    let last = list.row[start..end].iter().copied().max().unwrap_or(0) as usize;
    assert!(
        last < rows,
        "row {last} of the chunk at {base} beyond its {rows} discs"
    );
    debug_assert!(list.row[start..end]
        .iter()
        .enumerate()
        .all(
            |(e, &k)| (list.start[k as usize]..list.start[k as usize + 1])
                .contains(&((start + e) as u32))
        ));
    SCRATCH.with_borrow_mut(|scratch| {
        let blk = scratch.get_or_insert_with(|| Box::new(Block::new()));
        // SAFETY: the caller's contract, the indices checked above, and the block's contents
        // are overwritten by each block's `screen` before they are read.
        unsafe {
            blocks::<L>(
                blk,
                list,
                (base, gbase, rows),
                (start, end),
                (x, y, vx, vy, omega, rec),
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
/// As [`chunk_pass`], and every partner and row of entries `start..end` indexes a disc of the
/// five slices (as `chunk_pass` checks).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
unsafe fn blocks<L: Lanes>(
    blk: &mut Block,
    list: &mut ListChunk,
    (base, gbase, rows): (usize, usize, usize),
    (start, end): (usize, usize),
    (x, y, vx, vy, omega, rec): Kinematics,
    (fx, fy, tq, untouched): Shares,
    model: &ContactModel,
    g: &Geometry,
    st: &mut PairStat,
) {
    // Each row's sums over its touching entries, in list order from +0, in the block's `sum_*`,
    // added to the disc's share once the chunk's entries are done, as
    // the scalar pass adds them at the end of the row. Deferring the add changes no bit: the
    // share of a chunk's own disc receives nothing after the disc's own row (partners have
    // higher indices, and no other chunk writes it during this chunk's pass). The scalar pass
    // also adds a row with no touching entry, +0, which changes no share (none is −0).
    blk.sum_x[..rows].fill(0.0);
    blk.sum_y[..rows].fill(0.0);
    blk.sum_t[..rows].fill(0.0);
    blk.has[..rows].fill(false);
    let mut lo = start;
    while lo < end {
        let hi = (lo + BLK).min(end);
        // SAFETY: the caller's contract (L's instructions, and the indices `screen` and `law`
        // gather at: the entries' rows and partners, and their compressed copies).
        unsafe {
            screen::<L>(blk, list, base, (lo, hi), (x, y, rec), g);
            law_pass::<L>(blk, (vx, vy, omega, rec), model, g);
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
        walk(
            blk,
            &mut list.xi[lo..hi],
            (base, gbase),
            (fx, fy, tq, untouched),
        );
        lo = hi;
    }
    // Each row's sums added to its share.
    let b = &mut *blk;
    let own = base - gbase..base - gbase + rows;
    let sums = b.sum_x[..rows]
        .iter_mut()
        .zip(&mut b.sum_y[..rows])
        .zip(&mut b.sum_t[..rows])
        .zip(&mut b.has[..rows]);
    let shares = fx[own.clone()]
        .iter_mut()
        .zip(&mut fy[own.clone()])
        .zip(&mut tq[own.clone()])
        .zip(&mut untouched[own]);
    for ((((sx, sy), st), has), (((fx, fy), tq), u)) in sums.zip(shares) {
        *fx += *sx;
        *fy += *sy;
        *tq += *st;
        *u &= !*has;
    }
}

/// The scalar walk over a block's touching entries (see the module docs): each new ξ put back
/// at its entry of `xi` (the block's part of the list), each force added to its row's sums
/// and taken from its partner's share, in entry order. No branch on the entries: a row's sums
/// live in the block, indexed by the row.
#[inline(always)]
fn walk(blk: &mut Block, xi: &mut [f64], (base, gbase): (usize, usize), shares: Shares) {
    let (fx, fy, tq, untouched) = shares;
    let touching = blk.contacts;
    let Block {
        at,
        c_own,
        c_nbr,
        c_xi,
        fx: bfx,
        fy: bfy,
        rft: brft,
        sum_x,
        sum_y,
        sum_t,
        has,
        ..
    } = blk;
    let entries = at[..touching]
        .iter()
        .zip(&c_own[..touching])
        .zip(&c_nbr[..touching])
        .zip(&c_xi[..touching])
        .zip(
            bfx[..touching]
                .iter()
                .zip(&bfy[..touching])
                .zip(&brft[..touching]),
        );
    for ((((&e, &i), &j), &new_xi), ((&fcx, &fcy), &rft)) in entries {
        xi[e as usize] = new_xi;
        // i − base < rows ≤ CHUNK (checked by `chunk_pass`); the mask only spares the bounds
        // check.
        let r = (i as usize - base) & (CHUNK - 1);
        sum_x[r] += fcx;
        sum_y[r] += fcy;
        sum_t[r] += rft;
        has[r] = true;
        let jl = j as usize - gbase;
        fx[jl] -= fcx;
        fy[jl] -= fcy;
        tq[jl] += rft;
        untouched[jl] = false;
    }
}

/// The touching test over entries `lo..hi` (at most [`BLK`]) of the chunk at disc `base`, a
/// vector at a time, read from the list in place (the last, partial vector from a copy padded
/// with the chunk's first disc): the touching entries compressed in list order (see
/// [`Block`]), padded with copies of the chunk's first disc to a whole vector, their number in
/// `blk.contacts`, and ξ set to +0 in the list where an entry does not touch. dx, dy and r²
/// as the scalar pass computes them.
///
/// # Safety
/// The processor runs `L`'s instructions, and `base` and `base` plus every row, and every
/// partner, of entries `lo..hi` are below the length of both slices.
#[inline(always)]
unsafe fn screen<L: Lanes>(
    blk: &mut Block,
    list: &mut ListChunk,
    base: usize,
    (lo, hi): (usize, usize),
    pos: Positions,
    g: &Geometry,
) {
    let m = hi - lo;
    let whole = m - m % L::N;
    let (rows, nbr, xi) = (&list.row[lo..hi], &list.nbr[lo..hi], &mut list.xi[lo..hi]);
    // SAFETY: each vector's reads and writes at v lie in entries v..v + N of the three slices
    // (v + N ≤ whole ≤ m), or in the staged copies of N values; the compressed stores write at
    // most N values at nt ≤ v < BLK, within the block's arrays (BLK is a multiple of N); the
    // gathers' indices are below the slices' length (the caller's contract, the staged padding
    // is `base`); a u32 partner below the slices' length is a non-negative i32.
    unsafe {
        let all = L::first(L::N);
        let mut nt = 0usize;
        for v in (0..whole).step_by(L::N) {
            let ii = L::load_rows(rows.as_ptr().add(v), base as i32);
            let jj = L::load_idx(nbr.as_ptr().add(v) as *const i32);
            let old = L::load(xi.as_ptr().add(v));
            let kept = screen_vector::<L>(blk, &mut nt, v, (ii, jj, old, all), pos, g);
            kept.store(xi.as_mut_ptr().add(v));
        }
        if whole < m {
            let rest = m - whole;
            let (mut r, mut j, mut o) = ([0u8; 8], [base as i32; 8], [0.0f64; 8]);
            r[..rest].copy_from_slice(&rows[whole..]);
            for (d, &s) in j.iter_mut().zip(&nbr[whole..]) {
                *d = s as i32;
            }
            o[..rest].copy_from_slice(&xi[whole..]);
            let ii = L::load_rows(r.as_ptr(), base as i32);
            let jj = L::load_idx(j.as_ptr());
            let old = L::load(o.as_ptr());
            let live = L::first(rest);
            let kept = screen_vector::<L>(blk, &mut nt, whole, (ii, jj, old, live), pos, g);
            kept.store(o.as_mut_ptr());
            xi[whole..].copy_from_slice(&o[..rest]);
        }
        // Padding: the chunk's first disc with itself (valid indices; its results are never
        // read).
        let padded = nt.next_multiple_of(L::N);
        for k in nt..padded {
            blk.at[k] = 0;
            blk.c_own[k] = base as i32;
            blk.c_nbr[k] = base as i32;
            blk.dx[k] = 0.0;
            blk.dy[k] = 0.0;
            blk.r2[k] = g.d2;
            blk.c_xi[k] = 0.0;
        }
        blk.contacts = nt;
    }
}

/// The touching test of one vector of entries at block position `v`: discs `ii`, partners
/// `jj`, ξ `old`, lanes `live`. Compresses the touching ones into the block at `nt` (advanced
/// past them) and returns ξ with +0 where an entry does not touch.
///
/// # Safety
/// The processor runs `L`'s instructions, the indices are below the length of both slices,
/// and `nt` + N ≤ [`BLK`].
#[inline(always)]
unsafe fn screen_vector<L: Lanes>(
    blk: &mut Block,
    nt: &mut usize,
    v: usize,
    (ii, jj, old, live): (L::Idx, L::Idx, L, L::Mask),
    (x, y, rec): Positions,
    g: &Geometry,
) -> L {
    // SAFETY: the caller's contract.
    unsafe {
        let ((xi, yi), (xj, yj)) = both_discs::<L>((x, y), (rec, 0), (ii, jj));
        let mut dx = xj - xi;
        if let Some(w) = g.period {
            dx = min_image_lanes(dx, w);
        }
        let dy = yj - yi;
        let r2 = dx * dx + dy * dy;
        let touch = r2.lt(L::splat(g.d2)) & live;
        let at = *nt;
        L::compress_idx(L::iota(v as i32), touch, blk.at.as_mut_ptr().add(at));
        L::compress_idx(ii, touch, blk.c_own.as_mut_ptr().add(at));
        L::compress_idx(jj, touch, blk.c_nbr.as_mut_ptr().add(at));
        dx.compress(touch, blk.dx.as_mut_ptr().add(at));
        dy.compress(touch, blk.dy.as_mut_ptr().add(at));
        r2.compress(touch, blk.r2.as_mut_ptr().add(at));
        old.compress(touch, blk.c_xi.as_mut_ptr().add(at));
        *nt += L::bits(touch).count_ones() as usize;
        L::select(touch, old, L::splat(0.0))
    }
}

/// Two of both discs' values for a vector of entries, (a, b) of the discs `ii` and of the
/// partners `jj`: from half `half` of the records ([x, y] or [v_x, v_y]) where L reads them
/// ([`Lanes::RECORDS`]), else from the arrays `a` and `b`. The same values either way.
///
/// # Safety
/// The processor runs `L`'s instructions, and every index is below the length of `a`, `b` and
/// (where L reads them) the records.
#[inline(always)]
unsafe fn both_discs<L: Lanes>(
    (a, b): (&[f64], &[f64]),
    (rec, half): (&[[f64; 4]], usize),
    (ii, jj): (L::Idx, L::Idx),
) -> ((L, L), (L, L)) {
    // SAFETY: the caller's contract.
    unsafe {
        if L::RECORDS {
            let rec = rec.as_ptr();
            (L::gather_pair(rec, half, ii), L::gather_pair(rec, half, jj))
        } else {
            let (a, b) = (a.as_ptr(), b.as_ptr());
            (
                (L::gather(a, ii), L::gather(b, ii)),
                (L::gather(a, jj), L::gather(b, jj)),
            )
        }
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
    (vx, vy, omega, rec): Velocities,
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
            let ((vxi, vyi), (vxj, vyj)) = both_discs::<L>((vx, vy), (rec, 1), (ii, jj));
            let w = (vxi - vxj, vyi - vyj);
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
