//! The pair pass over one chunk's rows with the contact law eight entries at a time (AVX-512F),
//! for x86-64 processors that have it ([`crate::simd::Token`]); the same bits as the scalar pass.
//!
//! The chunk's entries are taken in blocks of [`BLK`]. For each block:
//! 1. `screen` gathers both discs' positions eight entries at a time, computes dx, dy and r²
//!    as the scalar pass does, and compresses the touching entries (their positions, dx, dy
//!    and r²) in list order, with AVX-512's compressed stores; ξ is zeroed where an entry does
//!    not touch.
//! 2. `law` evaluates the contact law over the compressed entries only, eight at a time (all
//!    lanes touching but in the last vector; the Coulomb cap two selects), and leaves each
//!    one's force, torque share R·F_t and overlap in compressed order, its new ξ at its place.
//! 3. A scalar walk over the compressed entries adds them up as the scalar pass does: each
//!    disc's sum over its touching entries in list order, added to its share when the next
//!    row's entries begin, and the partners' shares in entry order. The entries that do not
//!    touch, which the scalar pass skips, are never looked at again.
//!
//! The law's operations are the scalar law's, one for one, in the same order (no fused
//! multiply-add, the same correctly rounded square root and division, selects where the scalar
//! code branches), so each entry's values are the same bits, and so are the sums: the results
//! do not depend on which pass ran, nor on the machine (`tests/pairs.rs` compares the two
//! passes over whole runs).
//!
//! Since only the touching entries reach the law and the walk, the pass pays on every chunk,
//! the spent column's barely touching lists included. Against the previous form (the law in
//! every lane, zeros added for the entries that do not touch, the scalar pass below a quarter
//! touching), 1 thread, 12,000 steps, 2 rounds: dense's pair stage 7.63/7.08 → 5.89/5.66 s,
//! b1's 4.69/4.11 → 4.52/3.75 s.

use super::{Kinematics, PairStat, Shares};
use crate::contact::ContactModel;
use crate::math::Vec2;
use crate::neighbor::{ListChunk, CHUNK};
use crate::simd::Token;
use std::arch::x86_64::*;

/// Entries per block (a multiple of the eight lanes): the block's buffers, 6 KiB, stay in L1.
const BLK: usize = 128;

/// The law's coefficients and the geometry, as the vector pass needs them.
#[derive(Clone, Copy)]
struct Consts {
    kn: f64,
    damp: f64,
    slip: f64,
    neg_ks: f64,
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
    /// ξ before the step in, after it out [m].
    xi: [f64; BLK],
    fx: [f64; BLK],
    fy: [f64; BLK],
    rft: [f64; BLK],
    overlap: [f64; BLK],
    /// The touching entries, compressed in list order: their positions in the block, and
    /// their dx, dy [m] and r² [m²]; then their force on the disc [N], R·F_t [N·m] and overlap
    /// [m]. Valid up to `contacts`.
    at: [i64; BLK],
    dx: [f64; BLK],
    dy: [f64; BLK],
    r2: [f64; BLK],
    /// Touching entries in the block, and their largest overlap [m] (0 if none).
    contacts: u32,
    max_overlap: f64,
}

impl Block {
    fn new() -> Self {
        Block {
            own: [0; BLK],
            nbr: [0; BLK],
            xi: [0.0; BLK],
            fx: [0.0; BLK],
            fy: [0.0; BLK],
            rft: [0.0; BLK],
            overlap: [0.0; BLK],
            at: [0; BLK],
            dx: [0.0; BLK],
            dy: [0.0; BLK],
            r2: [0.0; BLK],
            contacts: 0,
            max_overlap: 0.0,
        }
    }
}

/// The vector counterpart of [`super::chunk_pass`]: the same arguments and the same results, bit
/// for bit.
#[allow(clippy::too_many_arguments)]
pub(super) fn chunk_pass(
    _: Token,
    list: &mut ListChunk,
    base: usize,
    gbase: usize,
    n: usize,
    (x, y, vx, vy, omega): Kinematics,
    (fx, fy, tq, untouched): Shares,
    model: &ContactModel,
    (diameter, period, dt): (f64, Option<f64>, f64),
) -> PairStat {
    let radius = 0.5 * diameter;
    let mut st = PairStat::default();
    if base >= n {
        return st;
    }
    let c = Consts {
        kn: model.kn,
        damp: model.damp,
        slip: model.slip,
        neg_ks: -model.ks,
        dt,
        diameter,
        radius,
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
    let mut blk = Block::new();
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
        fill_row = load_block(&mut blk, list, base, lo, hi, fill_row, np);
        let kin = (x, y, vx, vy, omega);
        // SAFETY: the token proves this processor has AVX-512F, and `screen` and `law` read
        // the five slices only at the indices in `blk.own`/`blk.nbr`, which are below their
        // common length `np` (the discs' by the assert above, the partners' checked by
        // `load_block`).
        unsafe {
            screen(&mut blk, hi - lo, (x, y), &c);
            law(&mut blk, kin, &c);
        }
        let touching = blk.contacts as usize;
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
                let q = blk.at[k] as usize;
                st.at = (blk.own[q] as u32, blk.nbr[q] as u32);
            }
        }
        list.xi[lo..hi].copy_from_slice(&blk.xi[..hi - lo]);
        for k in 0..touching {
            let q = blk.at[k] as usize;
            let (i, j) = (blk.own[q] as usize, blk.nbr[q] as usize);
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
    st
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
fn load_block(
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
    let padded = m.next_multiple_of(8);
    blk.own[m..padded].fill(base as i32);
    blk.nbr[m..padded].fill(base as i32);
    blk.xi[m..padded].fill(0.0);
    row
}

/// The lanes of the vector at `v` that hold one of the first `m` entries (v < m).
#[inline(always)]
fn live(m: usize, v: usize) -> __mmask8 {
    if m - v >= 8 {
        0xff
    } else {
        (1u8 << (m - v)) - 1
    }
}

/// The touching test over the block's first `m` entries, eight lanes at a time: the touching
/// entries' positions, dx, dy and r² compressed in list order into `blk.at`, `blk.dx`,
/// `blk.dy`, `blk.r2` (padded with copies of the first entry to whole vectors), their number in
/// `blk.contacts`, and ξ set to 0 where an entry does not touch. dx, dy and r² as the scalar
/// pass computes them.
///
/// # Safety
/// The processor must have AVX-512F, and every index in `blk.own[..m]` and `blk.nbr[..m]`
/// (rounded up to whole vectors) must be below the length of both slices.
#[target_feature(enable = "avx512f")]
unsafe fn screen(blk: &mut Block, m: usize, (x, y): (&[f64], &[f64]), c: &Consts) {
    let d2 = _mm512_set1_pd(c.d2);
    let lanes = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
    let mut nt = 0usize;
    for v in (0..m).step_by(8) {
        let live = live(m, v);
        // SAFETY (loads and stores): v + 8 ≤ BLK, as BLK is a multiple of 8 and v < m ≤ BLK;
        // a compressed store writes at most as many values as entries so far, nt + 8 ≤ BLK.
        let ii = _mm256_loadu_si256(blk.own.as_ptr().add(v) as *const __m256i);
        let jj = _mm256_loadu_si256(blk.nbr.as_ptr().add(v) as *const __m256i);
        // SAFETY (gathers): every index is below the slices' length (the caller's contract).
        let xi = _mm512_i32gather_pd::<8>(ii, x.as_ptr());
        let yi = _mm512_i32gather_pd::<8>(ii, y.as_ptr());
        let xj = _mm512_i32gather_pd::<8>(jj, x.as_ptr());
        let yj = _mm512_i32gather_pd::<8>(jj, y.as_ptr());
        let mut dx = _mm512_sub_pd(xj, xi);
        if let Some(w) = c.period {
            // min_image: d − w above w/2, d + w below −w/2.
            let above = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(dx, _mm512_set1_pd(0.5 * w));
            let below = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(dx, _mm512_set1_pd(-0.5 * w));
            let wv = _mm512_set1_pd(w);
            dx = _mm512_mask_blend_pd(
                above,
                _mm512_mask_blend_pd(below, dx, _mm512_add_pd(dx, wv)),
                _mm512_sub_pd(dx, wv),
            );
        }
        let dy = _mm512_sub_pd(yj, yi);
        let r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
        let touch = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(r2, d2) & live;
        let q = _mm512_add_epi64(lanes, _mm512_set1_epi64(v as i64));
        _mm512_mask_compressstoreu_epi64(blk.at.as_mut_ptr().add(nt) as *mut _, touch, q);
        _mm512_mask_compressstoreu_pd(blk.dx.as_mut_ptr().add(nt) as *mut _, touch, dx);
        _mm512_mask_compressstoreu_pd(blk.dy.as_mut_ptr().add(nt) as *mut _, touch, dy);
        _mm512_mask_compressstoreu_pd(blk.r2.as_mut_ptr().add(nt) as *mut _, touch, r2);
        let old = _mm512_loadu_pd(blk.xi.as_ptr().add(v));
        _mm512_storeu_pd(blk.xi.as_mut_ptr().add(v), _mm512_maskz_mov_pd(touch, old));
        nt += touch.count_ones() as usize;
    }
    // Padding: the first entry (valid indices; its results are never read).
    let padded = nt.next_multiple_of(8);
    for k in nt..padded {
        blk.at[k] = 0;
        blk.dx[k] = 0.0;
        blk.dy[k] = 0.0;
        blk.r2[k] = c.d2;
    }
    blk.contacts = nt as u32;
}

/// The contact law over the touching entries `screen` compressed, eight lanes at a time: each
/// one's force, R·F_t and overlap into `blk.fx`, `blk.fy`, `blk.rft`, `blk.overlap` (in the
/// same compressed order) and its new ξ into `blk.xi` at its position, with the operations of
/// [`crate::contact::ContactModel::force`] and the scalar pass in their order; and the largest
/// overlap.
///
/// # Safety
/// The processor must have AVX-512F, `screen` must have run on the block, and every index in
/// `blk.own` and `blk.nbr` at the compressed positions must be below the length of each of the
/// five slices.
#[target_feature(enable = "avx512f")]
unsafe fn law(blk: &mut Block, (_, _, vx, vy, omega): Kinematics, c: &Consts) {
    let kn = _mm512_set1_pd(c.kn);
    let damp = _mm512_set1_pd(c.damp);
    let slip = _mm512_set1_pd(c.slip);
    let neg_ks = _mm512_set1_pd(c.neg_ks);
    let dt = _mm512_set1_pd(c.dt);
    let diameter = _mm512_set1_pd(c.diameter);
    let radius = _mm512_set1_pd(c.radius);
    let one = _mm512_set1_pd(1.0);
    let minus = _mm512_set1_pd(-1.0);
    let nt = blk.contacts as usize;
    let mut largest = _mm512_setzero_pd();
    for v in (0..nt).step_by(8) {
        let live = live(nt, v);
        // SAFETY (loads and stores): v + 8 ≤ BLK (padded by `screen`).
        let q = _mm512_loadu_si512(blk.at.as_ptr().add(v) as *const _);
        let dx = _mm512_loadu_pd(blk.dx.as_ptr().add(v));
        let dy = _mm512_loadu_pd(blk.dy.as_ptr().add(v));
        let r2 = _mm512_loadu_pd(blk.r2.as_ptr().add(v));
        // SAFETY (gathers): positions below BLK; indices below the slices' length (the
        // caller's contract).
        let ii = _mm512_i64gather_epi32::<4>(q, blk.own.as_ptr() as *const _);
        let jj = _mm512_i64gather_epi32::<4>(q, blk.nbr.as_ptr() as *const _);
        let r = _mm512_sqrt_pd(r2);
        let inv = _mm512_div_pd(one, r);
        let nx = _mm512_mul_pd(dx, inv);
        let ny = _mm512_mul_pd(dy, inv);
        let overlap = _mm512_sub_pd(diameter, r);
        let vxi = _mm512_i32gather_pd::<8>(ii, vx.as_ptr());
        let vyi = _mm512_i32gather_pd::<8>(ii, vy.as_ptr());
        let wi = _mm512_i32gather_pd::<8>(ii, omega.as_ptr());
        let vxj = _mm512_i32gather_pd::<8>(jj, vx.as_ptr());
        let vyj = _mm512_i32gather_pd::<8>(jj, vy.as_ptr());
        let wj = _mm512_i32gather_pd::<8>(jj, omega.as_ptr());
        let wx = _mm512_sub_pd(vxi, vxj);
        let wy = _mm512_sub_pd(vyi, vyj);
        let spin = _mm512_mul_pd(radius, _mm512_add_pd(wi, wj));
        // ContactModel::force: v_n = w·n, F_n = K_n δ + m_eff γ_n v_n, t = n⊥ = (−n_y, n_x).
        let vn = _mm512_add_pd(_mm512_mul_pd(wx, nx), _mm512_mul_pd(wy, ny));
        let f_n = _mm512_add_pd(_mm512_mul_pd(kn, overlap), _mm512_mul_pd(damp, vn));
        let tx = _mm512_mul_pd(minus, ny);
        let vt = _mm512_add_pd(
            _mm512_add_pd(_mm512_mul_pd(wx, tx), _mm512_mul_pd(wy, nx)),
            spin,
        );
        // spring_coulomb: ξ + v_t dt clamped to ±(μ/K_s)|F_n|, F_t = −K_s ξ.
        let old = _mm512_i64gather_pd::<8>(q, blk.xi.as_ptr());
        let mut s = _mm512_add_pd(old, _mm512_mul_pd(vt, dt));
        let bound = _mm512_mul_pd(slip, _mm512_abs_pd(f_n));
        s = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(s, bound), s, bound);
        let low = _mm512_mul_pd(minus, bound);
        s = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(s, low), s, low);
        let ft = _mm512_mul_pd(neg_ks, s);
        // F = t F_t − n F_n.
        let fcx = _mm512_sub_pd(_mm512_mul_pd(tx, ft), _mm512_mul_pd(nx, f_n));
        let fcy = _mm512_sub_pd(_mm512_mul_pd(nx, ft), _mm512_mul_pd(ny, f_n));
        // SAFETY (scatter): the live lanes' positions are distinct and below BLK.
        _mm512_mask_i64scatter_pd::<8>(blk.xi.as_mut_ptr(), live, q, s);
        _mm512_storeu_pd(blk.fx.as_mut_ptr().add(v), fcx);
        _mm512_storeu_pd(blk.fy.as_mut_ptr().add(v), fcy);
        _mm512_storeu_pd(blk.rft.as_mut_ptr().add(v), _mm512_mul_pd(radius, ft));
        let overlap = _mm512_maskz_mov_pd(live, overlap);
        largest = _mm512_max_pd(overlap, largest);
        _mm512_storeu_pd(blk.overlap.as_mut_ptr().add(v), overlap);
    }
    blk.max_overlap = _mm512_reduce_max_pd(largest);
}
