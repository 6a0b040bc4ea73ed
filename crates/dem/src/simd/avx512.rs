//! Eight f64 lanes on x86-64 processors with AVX-512F ([`super::Isa::Avx512`]), with the
//! instruction set's own mask registers and compressed stores.
//!
//! Every operation is the scalar one in each lane (no fused multiply-add).

use super::lanes::{Lanes, Real};
use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Eight f64 lanes. Made only by [`Lanes`]'s unsafe constructors, whose contract is that the
/// processor has AVX-512F: so every safe operation on one runs where its instructions exist.
#[derive(Clone, Copy)]
pub(crate) struct F64x8(__m512d);

macro_rules! binary {
    ($trait:ident, $f:ident, $op:ident) => {
        impl $trait for F64x8 {
            type Output = F64x8;
            #[inline(always)]
            fn $f(self, o: F64x8) -> F64x8 {
                // SAFETY: an F64x8 exists only where AVX-512F runs (see the type).
                F64x8(unsafe { $op(self.0, o.0) })
            }
        }
    };
}
binary!(Add, add, _mm512_add_pd);
binary!(Sub, sub, _mm512_sub_pd);
binary!(Mul, mul, _mm512_mul_pd);
binary!(Div, div, _mm512_div_pd);

impl Neg for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn neg(self) -> F64x8 {
        // SAFETY: as for `binary!`. Flipping the sign bit is f64's negation, zeros and NaNs
        // included.
        unsafe {
            let sign = _mm512_set1_epi64(i64::MIN);
            F64x8(_mm512_castsi512_pd(_mm512_xor_si512(
                _mm512_castpd_si512(self.0),
                sign,
            )))
        }
    }
}

impl Real for F64x8 {
    #[inline(always)]
    fn sqrt(self) -> F64x8 {
        // SAFETY: as for `binary!`.
        F64x8(unsafe { _mm512_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn abs(self) -> F64x8 {
        // SAFETY: as for `binary!`. Clearing the sign bit is f64's `abs`.
        F64x8(unsafe { _mm512_abs_pd(self.0) })
    }
    #[inline(always)]
    fn cap_above(self, hi: F64x8) -> F64x8 {
        F64x8::select(self.gt(hi), hi, self)
    }
    #[inline(always)]
    fn cap_below(self, lo: F64x8) -> F64x8 {
        F64x8::select(self.lt(lo), lo, self)
    }
}

impl Lanes for F64x8 {
    const N: usize = 8;
    const RECORDS: bool = false;
    type Mask = u8;
    type Idx = __m256i;

    #[inline(always)]
    unsafe fn splat(x: f64) -> F64x8 {
        // SAFETY: the caller's contract (AVX-512F).
        F64x8(unsafe { _mm512_set1_pd(x) })
    }
    #[inline(always)]
    unsafe fn load(p: *const f64) -> F64x8 {
        // SAFETY: the caller's contract (AVX-512F, eight reads).
        F64x8(unsafe { _mm512_loadu_pd(p) })
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        // SAFETY: the caller's contract (eight writes).
        unsafe { _mm512_storeu_pd(p, self.0) }
    }
    #[inline(always)]
    unsafe fn load_idx(p: *const i32) -> __m256i {
        // SAFETY: the caller's contract (eight reads).
        unsafe { _mm256_loadu_si256(p as *const __m256i) }
    }
    #[inline(always)]
    unsafe fn load_rows(p: *const u8, base: i32) -> __m256i {
        // SAFETY: the caller's contract (AVX-512F implies AVX2; eight reads).
        unsafe {
            let bytes = _mm_loadl_epi64(p as *const __m128i);
            _mm256_add_epi32(_mm256_cvtepu8_epi32(bytes), _mm256_set1_epi32(base))
        }
    }
    #[inline(always)]
    unsafe fn iota(from: i32) -> __m256i {
        // SAFETY: the caller's contract (AVX-512F implies AVX2).
        unsafe {
            _mm256_add_epi32(
                _mm256_set1_epi32(from),
                _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
            )
        }
    }
    #[inline(always)]
    unsafe fn gather(base: *const f64, idx: __m256i) -> F64x8 {
        // SAFETY: the caller's contract (AVX-512F, indices in bounds).
        F64x8(unsafe { _mm512_i32gather_pd::<8>(idx, base) })
    }
    #[inline(always)]
    unsafe fn gather_pair(rec: *const [f64; 4], half: usize, idx: __m256i) -> (F64x8, F64x8) {
        // Two gathers at 4 · index + 2h and one past it.
        // SAFETY: the caller's contract (AVX-512F implies AVX2; indices in bounds, 4 · index
        // fits an i32, half ≤ 1).
        unsafe {
            let at = _mm256_add_epi32(
                _mm256_slli_epi32::<2>(idx),
                _mm256_set1_epi32(2 * half as i32),
            );
            let base = rec as *const f64;
            (
                F64x8(_mm512_i32gather_pd::<8>(at, base)),
                F64x8(_mm512_i32gather_pd::<8>(at, base.add(1))),
            )
        }
    }
    #[inline(always)]
    unsafe fn store_records(rec: *mut [f64; 4], v: [F64x8; 4]) {
        // Not on the AVX-512 passes' path (they gather from the per-disc arrays); lane by lane.
        let mut lanes = [[0.0; 8]; 4];
        for (l, v) in lanes.iter_mut().zip(v) {
            v.to_array(l);
        }
        let [a, b, c, d] = lanes;
        for (k, (((a, b), c), d)) in a.into_iter().zip(b).zip(c).zip(d).enumerate() {
            // SAFETY: the caller's contract (eight records writable).
            unsafe { *rec.add(k) = [a, b, c, d] };
        }
    }
    #[inline(always)]
    unsafe fn load_flags(p: *const bool) -> u8 {
        // SAFETY: the caller's contract (AVX-512F, eight bytes readable).
        unsafe {
            let bytes = _mm_loadl_epi64(p as *const __m128i);
            let wide = _mm512_cvtepu8_epi64(bytes);
            _mm512_test_epi64_mask(wide, wide)
        }
    }
    #[inline(always)]
    unsafe fn first(k: usize) -> u8 {
        if k >= 8 {
            0xff
        } else {
            (1u8 << k) - 1
        }
    }
    #[inline(always)]
    fn lt(self, o: F64x8) -> u8 {
        // SAFETY: as for `binary!`.
        unsafe { _mm512_cmp_pd_mask::<_CMP_LT_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn gt(self, o: F64x8) -> u8 {
        // SAFETY: as for `binary!`.
        unsafe { _mm512_cmp_pd_mask::<_CMP_GT_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn le(self, o: F64x8) -> u8 {
        // SAFETY: as for `binary!`.
        unsafe { _mm512_cmp_pd_mask::<_CMP_LE_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn ge(self, o: F64x8) -> u8 {
        // SAFETY: as for `binary!`.
        unsafe { _mm512_cmp_pd_mask::<_CMP_GE_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn select(m: u8, yes: F64x8, no: F64x8) -> F64x8 {
        // SAFETY: as for `binary!`.
        F64x8(unsafe { _mm512_mask_blend_pd(m, no.0, yes.0) })
    }
    #[inline(always)]
    fn bits(m: u8) -> u32 {
        m as u32
    }
    #[inline(always)]
    fn to_array(self, out: &mut [f64]) {
        let out = &mut out[..8];
        // SAFETY: eight writes into `out`, checked just above.
        unsafe { _mm512_storeu_pd(out.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    unsafe fn compress(self, m: u8, p: *mut f64) {
        // SAFETY: the caller's contract (at most eight writes).
        unsafe { _mm512_mask_compressstoreu_pd(p as *mut _, m, self.0) }
    }
    #[inline(always)]
    unsafe fn compress_idx(idx: __m256i, m: u8, p: *mut i32) {
        // SAFETY: the caller's contract (at most eight writes: the mask's bits 8–15 are clear,
        // so the upper half of the widened vector is never stored).
        unsafe {
            _mm512_mask_compressstoreu_epi32(p as *mut _, m as u16, _mm512_castsi256_si512(idx))
        }
    }
}
