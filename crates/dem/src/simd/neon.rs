//! Two f64 lanes on aarch64, where NEON (Advanced SIMD) is part of the base instruction set
//! ([`super::Isa::Neon`]). NEON has no gather and no compressed store: both are two scalar
//! moves.
//!
//! Every operation is the scalar one in each lane (no fused multiply-add).

use super::lanes::{Lanes, Real};
use std::arch::aarch64::*;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Two f64 lanes. Made only by [`Lanes`]'s unsafe constructors, whose contract is that the
/// processor has NEON: so every safe operation on one runs where its instructions exist.
#[derive(Clone, Copy)]
pub(crate) struct F64x2(float64x2_t);

/// Two lane flags, all ones or all zeros per lane.
#[derive(Clone, Copy)]
pub(crate) struct M2(uint64x2_t);

macro_rules! binary {
    ($trait:ident, $f:ident, $op:ident) => {
        impl $trait for F64x2 {
            type Output = F64x2;
            #[inline(always)]
            fn $f(self, o: F64x2) -> F64x2 {
                // SAFETY: an F64x2 exists only where NEON runs (see the type).
                F64x2(unsafe { $op(self.0, o.0) })
            }
        }
    };
}
binary!(Add, add, vaddq_f64);
binary!(Sub, sub, vsubq_f64);
binary!(Mul, mul, vmulq_f64);
binary!(Div, div, vdivq_f64);

impl Neg for F64x2 {
    type Output = F64x2;
    #[inline(always)]
    fn neg(self) -> F64x2 {
        // SAFETY: as for `binary!`. FNEG flips the sign bit, as f64's negation does.
        F64x2(unsafe { vnegq_f64(self.0) })
    }
}

impl BitAnd for M2 {
    type Output = M2;
    #[inline(always)]
    fn bitand(self, o: M2) -> M2 {
        // SAFETY: an M2 exists only where NEON runs (made from F64x2 values).
        M2(unsafe { vandq_u64(self.0, o.0) })
    }
}

impl BitOr for M2 {
    type Output = M2;
    #[inline(always)]
    fn bitor(self, o: M2) -> M2 {
        // SAFETY: as for `BitAnd`.
        M2(unsafe { vorrq_u64(self.0, o.0) })
    }
}

impl Not for M2 {
    type Output = M2;
    #[inline(always)]
    fn not(self) -> M2 {
        // SAFETY: as for `BitAnd`.
        M2(unsafe { veorq_u64(self.0, vdupq_n_u64(u64::MAX)) })
    }
}

impl Real for F64x2 {
    #[inline(always)]
    fn sqrt(self) -> F64x2 {
        // SAFETY: as for `binary!`.
        F64x2(unsafe { vsqrtq_f64(self.0) })
    }
    #[inline(always)]
    fn abs(self) -> F64x2 {
        // SAFETY: as for `binary!`. FABS clears the sign bit, as f64's `abs` does.
        F64x2(unsafe { vabsq_f64(self.0) })
    }
    #[inline(always)]
    fn cap_above(self, hi: F64x2) -> F64x2 {
        F64x2::select(self.gt(hi), hi, self)
    }
    #[inline(always)]
    fn cap_below(self, lo: F64x2) -> F64x2 {
        F64x2::select(self.lt(lo), lo, self)
    }
}

impl F64x2 {
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        let mut a = [0.0; 2];
        self.to_array(&mut a);
        a[l]
    }
}

impl Lanes for F64x2 {
    const N: usize = 2;
    const RECORDS: bool = true;
    type Mask = M2;
    type Idx = [i32; 2];

    #[inline(always)]
    unsafe fn splat(x: f64) -> F64x2 {
        // SAFETY: the caller's contract (NEON).
        F64x2(unsafe { vdupq_n_f64(x) })
    }
    #[inline(always)]
    unsafe fn load(p: *const f64) -> F64x2 {
        // SAFETY: the caller's contract (NEON, two reads).
        F64x2(unsafe { vld1q_f64(p) })
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        // SAFETY: the caller's contract (two writes).
        unsafe { vst1q_f64(p, self.0) }
    }
    #[inline(always)]
    unsafe fn load_idx(p: *const i32) -> [i32; 2] {
        // SAFETY: the caller's contract (two reads).
        unsafe { [*p, *p.add(1)] }
    }
    #[inline(always)]
    unsafe fn load_rows(p: *const u8, base: i32) -> [i32; 2] {
        // SAFETY: the caller's contract (two reads).
        unsafe { [base + *p as i32, base + *p.add(1) as i32] }
    }
    #[inline(always)]
    unsafe fn iota(from: i32) -> [i32; 2] {
        [from, from + 1]
    }
    #[inline(always)]
    unsafe fn gather(base: *const f64, idx: [i32; 2]) -> F64x2 {
        // SAFETY: the caller's contract (NEON, indices in bounds).
        unsafe {
            let pair = [*base.offset(idx[0] as isize), *base.offset(idx[1] as isize)];
            F64x2(vld1q_f64(pair.as_ptr()))
        }
    }
    #[inline(always)]
    unsafe fn gather_pair(rec: *const [f64; 4], half: usize, idx: [i32; 2]) -> (F64x2, F64x2) {
        // Each lane's two values in one load, then zipped.
        // SAFETY: the caller's contract (NEON, indices in bounds, half ≤ 1).
        unsafe {
            let at =
                |k: usize| vld1q_f64((rec.offset(idx[k] as isize) as *const f64).add(2 * half));
            let (a, b) = (at(0), at(1));
            (F64x2(vzip1q_f64(a, b)), F64x2(vzip2q_f64(a, b)))
        }
    }
    #[inline(always)]
    unsafe fn store_records(rec: *mut [f64; 4], [a, b, c, d]: [F64x2; 4]) {
        // SAFETY: the caller's contract (NEON, two records writable).
        unsafe {
            let p = rec as *mut f64;
            vst1q_f64(p, vzip1q_f64(a.0, b.0));
            vst1q_f64(p.add(2), vzip1q_f64(c.0, d.0));
            vst1q_f64(p.add(4), vzip2q_f64(a.0, b.0));
            vst1q_f64(p.add(6), vzip2q_f64(c.0, d.0));
        }
    }
    #[inline(always)]
    unsafe fn load_flags(p: *const bool) -> M2 {
        // SAFETY: the caller's contract (NEON, two bytes readable).
        unsafe {
            let flags = [
                0u64.wrapping_sub(*p as u64),
                0u64.wrapping_sub(*p.add(1) as u64),
            ];
            M2(vld1q_u64(flags.as_ptr()))
        }
    }
    #[inline(always)]
    unsafe fn first(k: usize) -> M2 {
        let flags = [
            if k > 0 { u64::MAX } else { 0 },
            if k > 1 { u64::MAX } else { 0 },
        ];
        // SAFETY: the caller's contract (NEON).
        M2(unsafe { vld1q_u64(flags.as_ptr()) })
    }
    #[inline(always)]
    fn lt(self, o: F64x2) -> M2 {
        // SAFETY: as for `binary!`.
        M2(unsafe { vcltq_f64(self.0, o.0) })
    }
    #[inline(always)]
    fn gt(self, o: F64x2) -> M2 {
        // SAFETY: as for `binary!`.
        M2(unsafe { vcgtq_f64(self.0, o.0) })
    }
    #[inline(always)]
    fn le(self, o: F64x2) -> M2 {
        // SAFETY: as for `binary!`.
        M2(unsafe { vcleq_f64(self.0, o.0) })
    }
    #[inline(always)]
    fn ge(self, o: F64x2) -> M2 {
        // SAFETY: as for `binary!`.
        M2(unsafe { vcgeq_f64(self.0, o.0) })
    }
    #[inline(always)]
    fn select(m: M2, yes: F64x2, no: F64x2) -> F64x2 {
        // SAFETY: as for `binary!`.
        F64x2(unsafe { vbslq_f64(m.0, yes.0, no.0) })
    }
    #[inline(always)]
    fn bits(m: M2) -> u32 {
        // SAFETY: as for `binary!`.
        unsafe {
            (vgetq_lane_u64::<0>(m.0) & 1) as u32 | ((vgetq_lane_u64::<1>(m.0) & 1) << 1) as u32
        }
    }
    #[inline(always)]
    fn to_array(self, out: &mut [f64]) {
        let out = &mut out[..2];
        // SAFETY: two writes into `out`, checked just above.
        unsafe { vst1q_f64(out.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    unsafe fn compress(self, m: M2, p: *mut f64) {
        let b = F64x2::bits(m);
        // SAFETY: the caller's contract (two writes).
        unsafe {
            *p = self.lane(if b & 1 != 0 { 0 } else { 1 });
            *p.add(1) = self.lane(1);
        }
    }
    #[inline(always)]
    unsafe fn compress_idx(idx: [i32; 2], m: M2, p: *mut i32) {
        let b = F64x2::bits(m);
        // SAFETY: the caller's contract (two writes).
        unsafe {
            *p = idx[if b & 1 != 0 { 0 } else { 1 }];
            *p.add(1) = idx[1];
        }
    }
}
