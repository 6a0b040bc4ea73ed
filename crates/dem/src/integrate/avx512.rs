//! The first half step of one chunk ([`super::kick_drift`]) eight discs at a time (AVX-512F):
//! the same operations on every disc as the scalar loop, so the same positions and velocities
//! bit for bit, and the same displacement boxes, kept per lane and merged at the end with the
//! scalar loop's comparisons. (A box's bounds are minima and maxima, so their values do not
//! depend on the order the discs are taken in; only the sign of a zero bound may, which no test
//! on the boxes can tell.)

use super::{Frontier, Lanes};
use crate::simd::Token;
use std::arch::x86_64::*;

/// The chunk's slices, all of one length: x, y, v_x, v_y, ω (updated) and F_x, F_y, τ, the
/// reference positions and the frozen and mobile flags (read).
pub(super) struct Chunk<'a> {
    pub x: &'a mut [f64],
    pub y: &'a mut [f64],
    pub vx: &'a mut [f64],
    pub vy: &'a mut [f64],
    pub om: &'a mut [f64],
    pub fx: &'a [f64],
    pub fy: &'a [f64],
    pub tq: &'a [f64],
    pub xr: &'a [f64],
    pub yr: &'a [f64],
    pub fz: &'a [bool],
    pub mb: &'a [bool],
}

/// Kick and drift the chunk's discs in whole vectors of eight, from the first; returns how many
/// were done (the rest is left to the scalar loop) and the lanes' outcome merged into `acc`.
pub(super) fn kick_drift(
    _: Token,
    c: &mut Chunk,
    (hm, hi, dt): (f64, f64, f64),
    fr: &Frontier,
    acc: &mut Lanes,
) -> usize {
    let len = c.x.len();
    assert!([
        c.y.len(),
        c.vx.len(),
        c.vy.len(),
        c.om.len(),
        c.fx.len(),
        c.fy.len()
    ]
    .iter()
    .chain(&[c.tq.len(), c.xr.len(), c.yr.len(), c.fz.len(), c.mb.len()])
    .all(|&l| l == len));
    let done = len / 8 * 8;
    // SAFETY: the token proves this processor has AVX-512F, and every slice holds `len` ≥
    // `done` elements, the most `run` reads or writes.
    unsafe { run(c, done, (hm, hi, dt), fr, acc) };
    done
}

/// The lanes' loop over discs `0..done` (a multiple of 8).
///
/// # Safety
/// The processor must have AVX-512F, and every slice of `c` at least `done` elements.
#[target_feature(enable = "avx512f")]
unsafe fn run(
    c: &mut Chunk,
    done: usize,
    (hm, hi, dt): (f64, f64, f64),
    fr: &Frontier,
    acc: &mut Lanes,
) {
    let (hm, hi, dt) = (_mm512_set1_pd(hm), _mm512_set1_pd(hi), _mm512_set1_pd(dt));
    let (sx, sy) = (_mm512_set1_pd(fr.shift.0), _mm512_set1_pd(fr.shift.1));
    let (y_star, reach, tol2) = (
        _mm512_set1_pd(fr.y_star),
        _mm512_set1_pd(fr.reach),
        _mm512_set1_pd(fr.tol2),
    );
    let inf = _mm512_set1_pd(f64::INFINITY);
    let ninf = _mm512_set1_pd(f64::NEG_INFINITY);
    let zero = _mm512_setzero_pd();
    // The boxes per lane [x_lo, x_hi, y_lo, y_hi], as the scalar `widen` keeps them.
    let (mut a0, mut a1, mut a2, mut a3) = (inf, ninf, inf, ninf);
    let (mut q0, mut q1, mut q2, mut q3) = (inf, ninf, inf, ninf);
    let mut qd2 = zero;
    let (mut frontier, mut bad) = (0u8, 0u8);
    // lesser(a, c) = if c < a { c } else { a }; greater likewise (the scalar `widen`).
    let lesser =
        |a: __m512d, c: __m512d| _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(c, a), a, c);
    let greater =
        |a: __m512d, c: __m512d| _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(c, a), a, c);
    // Eight flags (bytes 0 or 1) as a mask.
    let flags = |f: *const bool| {
        let bytes = _mm_loadl_epi64(f as *const __m128i);
        let wide = _mm512_cvtepu8_epi64(bytes);
        _mm512_test_epi64_mask(wide, wide)
    };
    for k in (0..done).step_by(8) {
        // SAFETY (every load and store): k + 8 ≤ done ≤ each slice's length.
        let vx = _mm512_add_pd(
            _mm512_loadu_pd(c.vx.as_ptr().add(k)),
            _mm512_mul_pd(hm, _mm512_loadu_pd(c.fx.as_ptr().add(k))),
        );
        let vy = _mm512_add_pd(
            _mm512_loadu_pd(c.vy.as_ptr().add(k)),
            _mm512_mul_pd(hm, _mm512_loadu_pd(c.fy.as_ptr().add(k))),
        );
        let om = _mm512_add_pd(
            _mm512_loadu_pd(c.om.as_ptr().add(k)),
            _mm512_mul_pd(hi, _mm512_loadu_pd(c.tq.as_ptr().add(k))),
        );
        _mm512_storeu_pd(c.vx.as_mut_ptr().add(k), vx);
        _mm512_storeu_pd(c.vy.as_mut_ptr().add(k), vy);
        _mm512_storeu_pd(c.om.as_mut_ptr().add(k), om);
        let x = _mm512_add_pd(_mm512_loadu_pd(c.x.as_ptr().add(k)), _mm512_mul_pd(dt, vx));
        let y = _mm512_add_pd(_mm512_loadu_pd(c.y.as_ptr().add(k)), _mm512_mul_pd(dt, vy));
        _mm512_storeu_pd(c.x.as_mut_ptr().add(k), x);
        _mm512_storeu_pd(c.y.as_mut_ptr().add(k), y);
        let yr = _mm512_loadu_pd(c.yr.as_ptr().add(k));
        let dx = _mm512_sub_pd(x, _mm512_loadu_pd(c.xr.as_ptr().add(k)));
        let dy = _mm512_sub_pd(y, yr);
        let d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
        // d2 ≥ 0 or NaN: finite exactly when below +∞.
        bad |= !_mm512_cmp_pd_mask::<_CMP_LT_OQ>(d2, inf);
        let ex = _mm512_sub_pd(dx, sx);
        let ey = _mm512_sub_pd(dy, sy);
        let clearance = _mm512_sub_pd(_mm512_sub_pd(y_star, yr), reach);
        let e2 = _mm512_add_pd(_mm512_mul_pd(ex, ex), _mm512_mul_pd(ey, ey));
        let fz = flags(c.fz.as_ptr().add(k));
        let mb = flags(c.mb.as_ptr().add(k));
        let near = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(clearance, zero)
            | _mm512_cmp_pd_mask::<_CMP_GE_OQ>(e2, _mm512_mul_pd(clearance, clearance));
        frontier |= !fz & _mm512_cmp_pd_mask::<_CMP_GT_OQ>(e2, tol2) & near;
        // Frozen discs widen no box, mobile ones not the quiet box.
        a0 = lesser(a0, _mm512_mask_blend_pd(fz, dx, inf));
        a1 = greater(a1, _mm512_mask_blend_pd(fz, dx, ninf));
        a2 = lesser(a2, _mm512_mask_blend_pd(fz, dy, inf));
        a3 = greater(a3, _mm512_mask_blend_pd(fz, dy, ninf));
        let out = fz | mb;
        q0 = lesser(q0, _mm512_mask_blend_pd(out, dx, inf));
        q1 = greater(q1, _mm512_mask_blend_pd(out, dx, ninf));
        q2 = lesser(q2, _mm512_mask_blend_pd(out, dy, inf));
        q3 = greater(q3, _mm512_mask_blend_pd(out, dy, ninf));
        qd2 = greater(qd2, _mm512_mask_blend_pd(out, d2, zero));
    }
    let lanes = |v: __m512d| {
        let mut a = [0.0; 8];
        _mm512_storeu_pd(a.as_mut_ptr(), v);
        a
    };
    let (a0, a1, a2, a3) = (lanes(a0), lanes(a1), lanes(a2), lanes(a3));
    let (q0, q1, q2, q3) = (lanes(q0), lanes(q1), lanes(q2), lanes(q3));
    let qd2 = lanes(qd2);
    for l in 0..8 {
        acc.widen(
            [a0[l], a1[l], a2[l], a3[l]],
            [q0[l], q1[l], q2[l], q3[l]],
            qd2[l],
        );
    }
    acc.frontier |= frontier != 0;
    acc.bad |= bad != 0;
}
