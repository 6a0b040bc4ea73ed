//! The pair pass over one chunk's rows with the contact law eight entries at a time (AVX-512F),
//! for x86-64 processors that have it ([`crate::simd::Token`]); the same bits as the scalar pass.
//!
//! The chunk's entries are taken in blocks of [`BLK`]. For each block, one vector pass gathers
//! both discs' kinematics of eight entries at a time, evaluates the law in every lane (the
//! touching test becomes a mask, and the Coulomb cap two selects) and leaves each entry's force,
//! torque share R·F_t and overlap in a small buffer, zero where the entry does not touch, with
//! its touching bit and its new history ξ. A scalar pass then walks the block's entries in list
//! order and adds them up as the scalar pass does (the disc's own sum over its row, the
//! partners' shares in entry order), but without a branch on the touching bit: it adds the zeros
//! too, which changes no sum, since none of the sums is ever −0 (each starts at +0, and a sum is
//! −0 only when both terms are). The law's operations are the scalar law's, one for one, in the
//! same order (no fused multiply-add, the same correctly rounded square root and division,
//! selects where the scalar code branches), so each entry's values are the same bits, and so
//! are the sums: the results do not depend on which pass ran, nor on the machine
//! (`tests/pairs.rs` compares the two passes over whole runs).
//!
//! The vector pass evaluates the law for every entry, so it pays only where enough of them
//! touch (`super::vector_pays`); the scalar pass takes the others. On b1's first 8,000 steps
//! (1 thread) the pair stage took 2.5–2.6 s with the scalar pass and 2.1 s with this one.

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
    /// Force on the disc [N], R·F_t (the torque on either disc) [N·m], overlap [m].
    fx: [f64; BLK],
    fy: [f64; BLK],
    rft: [f64; BLK],
    overlap: [f64; BLK],
    /// Touching bits, eight entries a byte.
    touch: [u8; BLK / 8],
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
            touch: [0; BLK / 8],
            contacts: 0,
            max_overlap: 0.0,
        }
    }

    #[inline(always)]
    fn touching(&self, q: usize) -> bool {
        (self.touch[q >> 3] >> (q & 7)) & 1 != 0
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
    let mut st = PairStat {
        vector: true,
        ..PairStat::default()
    };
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
    let end = list.start[rows] as usize;
    let mut blk = Block::new();
    // The block's entries are lo..hi; the owner fill's row cursor.
    let (mut lo, mut hi) = (list.start[0] as usize, list.start[0] as usize);
    let mut fill_row = 0;
    for k in 0..rows {
        let i = base + k;
        let kl = i - gbase;
        let mut f = Vec2::ZERO;
        let mut t = 0.0;
        let mut touching = false;
        let (a, b) = (list.start[k] as usize, list.start[k + 1] as usize);
        for e in a..b {
            if e == hi {
                lo = hi;
                hi = (lo + BLK).min(end);
                fill_row = load_block(&mut blk, list, base, lo, hi, fill_row, np);
                let kin = (x, y, vx, vy, omega);
                // SAFETY: the token proves this processor has AVX-512F, and `law` reads the
                // five slices only at the indices in `blk.own`/`blk.nbr`, which are below
                // their common length `np` (the discs' by the assert above, the partners'
                // checked by `load_block`).
                unsafe { law(&mut blk, hi - lo, kin, &c) };
                st.contacts += blk.contacts as u64;
                // The first entry of the largest overlap, as the scalar pass's strict test in
                // list order finds it (the entries that do not touch have overlap 0, and the
                // running maximum starts at 0).
                if blk.max_overlap > st.max_overlap {
                    st.max_overlap = blk.max_overlap;
                    if let Some(q) = blk.overlap[..hi - lo]
                        .iter()
                        .position(|&o| o == blk.max_overlap)
                    {
                        st.at = (blk.own[q] as u32, blk.nbr[q] as u32);
                    }
                }
                list.xi[lo..hi].copy_from_slice(&blk.xi[..hi - lo]);
            }
            // Without a branch on the touching bit: an entry that does not touch adds +0 (see
            // the module's doc).
            let q = e - lo;
            let touch = blk.touching(q);
            let j = list.nbr[e] as usize;
            let (fcx, fcy, rft) = (blk.fx[q], blk.fy[q], blk.rft[q]);
            f += Vec2::new(fcx, fcy);
            t += rft;
            let jl = j - gbase;
            fx[jl] -= fcx;
            fy[jl] -= fcy;
            tq[jl] += rft;
            untouched[jl] &= !touch;
            touching |= touch;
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

/// The contact law over the block's first `m` entries, eight lanes at a time: each entry's
/// force, R·F_t and overlap (all 0 when not touching), touching bit and new ξ (0 when not
/// touching), with the operations of [`crate::contact::ContactModel::force`] and the scalar
/// pass in their order; and the block's count of touching entries.
///
/// # Safety
/// The processor must have AVX-512F, and every index in `blk.own[..m]` and `blk.nbr[..m]`
/// (rounded up to whole vectors) must be below the length of each of the five slices.
#[target_feature(enable = "avx512f")]
unsafe fn law(blk: &mut Block, m: usize, (x, y, vx, vy, omega): Kinematics, c: &Consts) {
    let kn = _mm512_set1_pd(c.kn);
    let damp = _mm512_set1_pd(c.damp);
    let slip = _mm512_set1_pd(c.slip);
    let neg_ks = _mm512_set1_pd(c.neg_ks);
    let dt = _mm512_set1_pd(c.dt);
    let diameter = _mm512_set1_pd(c.diameter);
    let radius = _mm512_set1_pd(c.radius);
    let d2 = _mm512_set1_pd(c.d2);
    let one = _mm512_set1_pd(1.0);
    let minus = _mm512_set1_pd(-1.0);
    blk.contacts = 0;
    let mut largest = _mm512_setzero_pd();
    for v in (0..m).step_by(8) {
        let live: __mmask8 = if m - v >= 8 {
            0xff
        } else {
            (1u8 << (m - v)) - 1
        };
        // SAFETY (loads and stores): v + 8 ≤ BLK, as BLK is a multiple of 8 and v < m ≤ BLK.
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
        blk.touch[v >> 3] = touch;
        blk.contacts += touch.count_ones();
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
        let old = _mm512_loadu_pd(blk.xi.as_ptr().add(v));
        let mut s = _mm512_add_pd(old, _mm512_mul_pd(vt, dt));
        let bound = _mm512_mul_pd(slip, _mm512_abs_pd(f_n));
        s = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(s, bound), s, bound);
        let low = _mm512_mul_pd(minus, bound);
        s = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(s, low), s, low);
        let ft = _mm512_mul_pd(neg_ks, s);
        // F = t F_t − n F_n.
        let fcx = _mm512_sub_pd(_mm512_mul_pd(tx, ft), _mm512_mul_pd(nx, f_n));
        let fcy = _mm512_sub_pd(_mm512_mul_pd(nx, ft), _mm512_mul_pd(ny, f_n));
        _mm512_storeu_pd(blk.xi.as_mut_ptr().add(v), _mm512_maskz_mov_pd(touch, s));
        // Zero where not touching (the scalar sums add them without a branch).
        _mm512_storeu_pd(blk.fx.as_mut_ptr().add(v), _mm512_maskz_mov_pd(touch, fcx));
        _mm512_storeu_pd(blk.fy.as_mut_ptr().add(v), _mm512_maskz_mov_pd(touch, fcy));
        let rft = _mm512_mul_pd(radius, ft);
        _mm512_storeu_pd(blk.rft.as_mut_ptr().add(v), _mm512_maskz_mov_pd(touch, rft));
        let overlap = _mm512_maskz_mov_pd(touch, overlap);
        largest = _mm512_max_pd(overlap, largest);
        _mm512_storeu_pd(blk.overlap.as_mut_ptr().add(v), overlap);
    }
    blk.max_overlap = _mm512_reduce_max_pd(largest);
}
