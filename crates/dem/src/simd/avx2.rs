//! Four f64 lanes on x86-64 processors with AVX2 ([`super::Isa::Avx2`]).
//!
//! Every operation is the scalar one in each lane (no fused multiply-add). Compressed stores,
//! which AVX2 lacks, permute by a table of the 16 masks and store the whole vector.

use super::lanes::{Lanes, Real};
use std::arch::x86_64::*;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Four f64 lanes. Made only by [`Lanes`]'s unsafe constructors, whose contract is that the
/// processor has AVX2: so every safe operation on one runs where its instructions exist.
#[derive(Clone, Copy)]
pub(crate) struct F64x4(__m256d);

/// Four lane flags, all ones or all zeros per lane.
#[derive(Clone, Copy)]
pub(crate) struct M4(__m256d);

/// Set lanes of each 4-bit mask, in order.
const TABLE: [[u8; 4]; 16] = compress_table::<4, 16>();

/// For each mask, the 32-bit elements that bring its set f64 lanes to the front (lane l is
/// elements 2l and 2l + 1), for `_mm256_permutevar8x32_epi32`.
const PERM_PD: [[i32; 8]; 16] = {
    let mut t = [[0i32; 8]; 16];
    let mut m = 0;
    while m < 16 {
        let mut k = 0;
        while k < 4 {
            t[m][2 * k] = 2 * TABLE[m][k] as i32;
            t[m][2 * k + 1] = 2 * TABLE[m][k] as i32 + 1;
            k += 1;
        }
        m += 1;
    }
    t
};

/// For each mask, the 32-bit elements that bring its set lanes to the front, for
/// `_mm_permutevar_ps`.
const PERM_PS: [[i32; 4]; 16] = {
    let mut t = [[0i32; 4]; 16];
    let mut m = 0;
    while m < 16 {
        let mut k = 0;
        while k < 4 {
            t[m][k] = TABLE[m][k] as i32;
            k += 1;
        }
        m += 1;
    }
    t
};

macro_rules! binary {
    ($trait:ident, $f:ident, $op:ident) => {
        impl $trait for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, o: F64x4) -> F64x4 {
                // SAFETY: an F64x4 exists only where AVX2 runs (see the type).
                F64x4(unsafe { $op(self.0, o.0) })
            }
        }
    };
}
binary!(Add, add, _mm256_add_pd);
binary!(Sub, sub, _mm256_sub_pd);
binary!(Mul, mul, _mm256_mul_pd);
binary!(Div, div, _mm256_div_pd);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        // SAFETY: as for `binary!`. Flipping the sign bit is f64's negation, zeros and NaNs
        // included.
        F64x4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
    }
}

macro_rules! mask_op {
    ($trait:ident, $f:ident, $op:ident) => {
        impl $trait for M4 {
            type Output = M4;
            #[inline(always)]
            fn $f(self, o: M4) -> M4 {
                // SAFETY: an M4 exists only where AVX2 runs (made from F64x4 values).
                M4(unsafe { $op(self.0, o.0) })
            }
        }
    };
}
mask_op!(BitAnd, bitand, _mm256_and_pd);
mask_op!(BitOr, bitor, _mm256_or_pd);

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        // SAFETY: as for `mask_op!`.
        M4(unsafe { _mm256_xor_pd(self.0, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))) })
    }
}

impl Real for F64x4 {
    #[inline(always)]
    fn sqrt(self) -> F64x4 {
        // SAFETY: as for `binary!`.
        F64x4(unsafe { _mm256_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn abs(self) -> F64x4 {
        // SAFETY: as for `binary!`. Clearing the sign bit is f64's `abs`.
        F64x4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }
    #[inline(always)]
    fn cap_above(self, hi: F64x4) -> F64x4 {
        F64x4::select(self.gt(hi), hi, self)
    }
    #[inline(always)]
    fn cap_below(self, lo: F64x4) -> F64x4 {
        F64x4::select(self.lt(lo), lo, self)
    }
}

impl F64x4 {
    #[inline(always)]
    fn cmp<const P: i32>(self, o: F64x4) -> M4 {
        // SAFETY: as for `binary!`.
        M4(unsafe { _mm256_cmp_pd::<P>(self.0, o.0) })
    }
}

impl Lanes for F64x4 {
    const N: usize = 4;
    const RECORDS: bool = true;
    type Mask = M4;
    type Idx = [i32; 4];

    #[inline(always)]
    unsafe fn splat(x: f64) -> F64x4 {
        // SAFETY: the caller's contract (AVX2).
        F64x4(unsafe { _mm256_set1_pd(x) })
    }
    #[inline(always)]
    unsafe fn load(p: *const f64) -> F64x4 {
        // SAFETY: the caller's contract (AVX2, four reads).
        F64x4(unsafe { _mm256_loadu_pd(p) })
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        // SAFETY: the caller's contract (four writes).
        unsafe { _mm256_storeu_pd(p, self.0) }
    }
    #[inline(always)]
    unsafe fn load_idx(p: *const i32) -> [i32; 4] {
        // SAFETY: the caller's contract (four reads).
        unsafe { (p as *const [i32; 4]).read_unaligned() }
    }
    #[inline(always)]
    unsafe fn load_rows(p: *const u8, base: i32) -> [i32; 4] {
        // SAFETY: the caller's contract (four reads).
        unsafe { (p as *const [u8; 4]).read_unaligned() }.map(|r| base + r as i32)
    }
    #[inline(always)]
    unsafe fn iota(from: i32) -> [i32; 4] {
        [from, from + 1, from + 2, from + 3]
    }
    #[inline(always)]
    unsafe fn gather(base: *const f64, idx: [i32; 4]) -> F64x4 {
        // Four loads and two inserts: on AMD's Zen cores, where vgatherdpd issues one element
        // every few cycles, faster than the gather instruction.
        // SAFETY: the caller's contract (AVX2, indices in bounds).
        unsafe {
            let at = |k: usize| *base.offset(idx[k] as isize);
            F64x4(_mm256_setr_pd(at(0), at(1), at(2), at(3)))
        }
    }
    #[inline(always)]
    unsafe fn gather_pair(rec: *const [f64; 4], half: usize, idx: [i32; 4]) -> (F64x4, F64x4) {
        // Each lane's two values in one 16-byte load, two lanes to a register, then unpacked:
        // four loads and two shuffles for both, against eight loads and four inserts.
        // SAFETY: the caller's contract (AVX2, indices in bounds, half ≤ 1).
        unsafe {
            let at =
                |k: usize| _mm_loadu_pd((rec.offset(idx[k] as isize) as *const f64).add(2 * half));
            let a = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(at(0)), at(2));
            let b = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(at(1)), at(3));
            (
                F64x4(_mm256_unpacklo_pd(a, b)),
                F64x4(_mm256_unpackhi_pd(a, b)),
            )
        }
    }
    #[inline(always)]
    unsafe fn store_records(rec: *mut [f64; 4], [a, b, c, d]: [F64x4; 4]) {
        // The 4 × 4 transpose: pairs of lanes unpacked, then the halves exchanged.
        // SAFETY: the caller's contract (AVX2, four records writable).
        unsafe {
            let ab0 = _mm256_unpacklo_pd(a.0, b.0); // a0 b0 | a2 b2
            let ab1 = _mm256_unpackhi_pd(a.0, b.0); // a1 b1 | a3 b3
            let cd0 = _mm256_unpacklo_pd(c.0, d.0); // c0 d0 | c2 d2
            let cd1 = _mm256_unpackhi_pd(c.0, d.0); // c1 d1 | c3 d3
            let p = rec as *mut f64;
            _mm256_storeu_pd(p, _mm256_permute2f128_pd::<0x20>(ab0, cd0));
            _mm256_storeu_pd(p.add(4), _mm256_permute2f128_pd::<0x20>(ab1, cd1));
            _mm256_storeu_pd(p.add(8), _mm256_permute2f128_pd::<0x31>(ab0, cd0));
            _mm256_storeu_pd(p.add(12), _mm256_permute2f128_pd::<0x31>(ab1, cd1));
        }
    }
    #[inline(always)]
    unsafe fn load_flags(p: *const bool) -> M4 {
        // SAFETY: the caller's contract (AVX2, four bytes readable).
        unsafe {
            let bytes = _mm_cvtsi32_si128((p as *const i32).read_unaligned());
            let wide = _mm256_cvtepu8_epi64(bytes);
            M4(_mm256_castsi256_pd(_mm256_cmpgt_epi64(
                wide,
                _mm256_setzero_si256(),
            )))
        }
    }
    #[inline(always)]
    unsafe fn first(k: usize) -> M4 {
        let k = k.min(4) as i64;
        // SAFETY: the caller's contract (AVX2).
        unsafe {
            M4(_mm256_castsi256_pd(_mm256_cmpgt_epi64(
                _mm256_set1_epi64x(k),
                _mm256_set_epi64x(3, 2, 1, 0),
            )))
        }
    }
    #[inline(always)]
    fn lt(self, o: F64x4) -> M4 {
        self.cmp::<_CMP_LT_OQ>(o)
    }
    #[inline(always)]
    fn gt(self, o: F64x4) -> M4 {
        self.cmp::<_CMP_GT_OQ>(o)
    }
    #[inline(always)]
    fn le(self, o: F64x4) -> M4 {
        self.cmp::<_CMP_LE_OQ>(o)
    }
    #[inline(always)]
    fn ge(self, o: F64x4) -> M4 {
        self.cmp::<_CMP_GE_OQ>(o)
    }
    #[inline(always)]
    fn select(m: M4, yes: F64x4, no: F64x4) -> F64x4 {
        // SAFETY: as for `binary!`.
        F64x4(unsafe { _mm256_blendv_pd(no.0, yes.0, m.0) })
    }
    #[inline(always)]
    fn bits(m: M4) -> u32 {
        // SAFETY: as for `binary!`.
        unsafe { _mm256_movemask_pd(m.0) as u32 }
    }
    #[inline(always)]
    fn to_array(self, out: &mut [f64]) {
        let out = &mut out[..4];
        // SAFETY: four writes into `out`, checked just above.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    unsafe fn compress(self, m: M4, p: *mut f64) {
        let perm = &PERM_PD[F64x4::bits(m) as usize];
        // SAFETY: the caller's contract (AVX2, four writes); `perm` holds eight i32.
        unsafe {
            let perm = _mm256_loadu_si256(perm.as_ptr() as *const __m256i);
            let v = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(self.0), perm);
            _mm256_storeu_si256(p as *mut __m256i, v);
        }
    }
    #[inline(always)]
    unsafe fn compress_idx(idx: [i32; 4], m: M4, p: *mut i32) {
        let perm = &PERM_PS[F64x4::bits(m) as usize];
        // SAFETY: the caller's contract (AVX2, four writes); `perm` holds four i32.
        unsafe {
            let perm = _mm_loadu_si128(perm.as_ptr() as *const __m128i);
            let idx = _mm_loadu_si128(idx.as_ptr() as *const __m128i);
            let v = _mm_castps_si128(_mm_permutevar_ps(_mm_castsi128_ps(idx), perm));
            _mm_storeu_si128(p as *mut __m128i, v);
        }
    }
}

/// For each mask of `LANES` bits, the set lanes in order, then zeros.
const fn compress_table<const LANES: usize, const M: usize>() -> [[u8; LANES]; M] {
    let mut t = [[0u8; LANES]; M];
    let mut m = 0;
    while m < M {
        let (mut l, mut k) = (0, 0);
        while l < LANES {
            if m & (1 << l) != 0 {
                t[m][k] = l as u8;
                k += 1;
            }
            l += 1;
        }
        m += 1;
    }
    t
}
