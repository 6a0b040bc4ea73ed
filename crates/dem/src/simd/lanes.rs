//! The two traits the passes are written over: [`Real`], the arithmetic of the contact law and
//! the drift, and `Lanes`, the loads, stores, gathers and masks of the vector passes; and their
//! one-lane instance, `f64`.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// A number or a vector of lanes with IEEE double arithmetic, lane by lane, each operation
/// correctly rounded as `f64`'s is (so a law written over `Real` gives `f64`'s bits in every
/// lane).
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `if self > hi { hi } else { self }`, lane by lane (a NaN `self` or `hi` keeps `self`).
    fn cap_above(self, hi: Self) -> Self;
    /// `if self < lo { lo } else { self }`, lane by lane (a NaN `self` or `lo` keeps `self`).
    fn cap_below(self, lo: Self) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn cap_above(self, hi: f64) -> f64 {
        if self > hi {
            hi
        } else {
            self
        }
    }
    #[inline(always)]
    fn cap_below(self, lo: f64) -> f64 {
        if self < lo {
            lo
        } else {
            self
        }
    }
}

/// A vector of [`Lanes::N`] f64 lanes with the memory operations of the vector passes.
///
/// A value of a vector lane type exists only where its instructions run: the constructors
/// (`splat`, `load`, `gather`) are `unsafe` with that contract, so the safe arithmetic on the
/// values cannot reach an instruction the processor lacks.
///
/// Pointers name `N` consecutive elements (`N` i32 indices for `load_idx`, `N` bools for
/// `load_flags`); the compressed stores may write all `N` elements at their destination.
pub(crate) trait Lanes: Real {
    /// Lanes per vector.
    const N: usize;
    /// Whether the vector pair pass reads kinematics from records of four values with
    /// [`Lanes::gather_pair`] rather than gathering each value (as
    /// [`crate::simd::Kernel::uses_records`] says of the kernel).
    const RECORDS: bool;
    /// One flag per lane.
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    /// One i32 index per lane.
    type Idx: Copy;

    /// Every lane `x`.
    ///
    /// # Safety
    /// The processor runs this lane type's instructions.
    unsafe fn splat(x: f64) -> Self;
    /// The `N` values at `p`.
    ///
    /// # Safety
    /// As [`Lanes::splat`], and `p` is valid for `N` reads.
    unsafe fn load(p: *const f64) -> Self;
    /// Store the lanes at `p`.
    ///
    /// # Safety
    /// `p` is valid for `N` writes.
    unsafe fn store(self, p: *mut f64);
    /// The `N` indices at `p`.
    ///
    /// # Safety
    /// As [`Lanes::splat`], and `p` is valid for `N` reads.
    unsafe fn load_idx(p: *const i32) -> Self::Idx;
    /// `base` plus each of the `N` bytes at `p`.
    ///
    /// # Safety
    /// As [`Lanes::splat`], and `p` is valid for `N` reads.
    unsafe fn load_rows(p: *const u8, base: i32) -> Self::Idx;
    /// The indices `from`, `from + 1`, … .
    ///
    /// # Safety
    /// As [`Lanes::splat`].
    unsafe fn iota(from: i32) -> Self::Idx;
    /// `base[idx[l]]` in lane l.
    ///
    /// # Safety
    /// As [`Lanes::splat`], and every index is in bounds of `base`'s allocation.
    unsafe fn gather(base: *const f64, idx: Self::Idx) -> Self;
    /// From records of four values, lane k's `rec[idx_k][2h]` and `rec[idx_k][2h + 1]` (h =
    /// `half`, 0 or 1), as two vectors: two of a disc's values in one load where the
    /// instruction set has no fast gather.
    ///
    /// # Safety
    /// As [`Lanes::splat`], every index is in bounds of `rec`'s allocation, 4 · index fits an
    /// `i32`, and `half` ≤ 1.
    unsafe fn gather_pair(rec: *const [f64; 4], half: usize, idx: Self::Idx) -> (Self, Self);
    /// Lane k of `v` stored as the record `rec[k]` = [v[0]_k, v[1]_k, v[2]_k, v[3]_k].
    ///
    /// # Safety
    /// As [`Lanes::splat`], and `rec` is valid for `N` records.
    unsafe fn store_records(rec: *mut [f64; 4], v: [Self; 4]);
    /// The `N` flags at `p` (each byte 0 or 1, as `bool` is), as a mask.
    ///
    /// # Safety
    /// As [`Lanes::splat`], and `p` is valid for `N` reads.
    unsafe fn load_flags(p: *const bool) -> Self::Mask;
    /// The first `k` lanes (all of them for `k ≥ N`).
    ///
    /// # Safety
    /// As [`Lanes::splat`].
    unsafe fn first(k: usize) -> Self::Mask;

    /// `self < o`, lane by lane (false where either is NaN).
    fn lt(self, o: Self) -> Self::Mask;
    /// `self > o`.
    fn gt(self, o: Self) -> Self::Mask;
    /// `self <= o`.
    fn le(self, o: Self) -> Self::Mask;
    /// `self >= o`.
    fn ge(self, o: Self) -> Self::Mask;
    /// `if m { yes } else { no }`, lane by lane.
    fn select(m: Self::Mask, yes: Self, no: Self) -> Self;
    /// The mask's lanes as bits, lane l at bit l.
    fn bits(m: Self::Mask) -> u32;
    /// The lanes in order.
    fn to_array(self, out: &mut [f64]);
    /// Store the lanes of `m`, in lane order, at `p` (up to `N` values may be written).
    ///
    /// # Safety
    /// `p` is valid for `N` writes.
    unsafe fn compress(self, m: Self::Mask, p: *mut f64);
    /// Store the indices of the lanes of `m`, in lane order, at `p` (up to `N` may be written).
    ///
    /// # Safety
    /// `p` is valid for `N` writes.
    unsafe fn compress_idx(idx: Self::Idx, m: Self::Mask, p: *mut i32);
}

impl Lanes for f64 {
    const N: usize = 1;
    const RECORDS: bool = false;
    type Mask = bool;
    type Idx = i32;

    #[inline(always)]
    unsafe fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    unsafe fn load(p: *const f64) -> f64 {
        // SAFETY: the caller's contract.
        unsafe { *p }
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        // SAFETY: the caller's contract.
        unsafe { *p = self }
    }
    #[inline(always)]
    unsafe fn load_idx(p: *const i32) -> i32 {
        // SAFETY: the caller's contract.
        unsafe { *p }
    }
    #[inline(always)]
    unsafe fn load_rows(p: *const u8, base: i32) -> i32 {
        // SAFETY: the caller's contract.
        base + unsafe { *p } as i32
    }
    #[inline(always)]
    unsafe fn iota(from: i32) -> i32 {
        from
    }
    #[inline(always)]
    unsafe fn gather(base: *const f64, idx: i32) -> f64 {
        // SAFETY: the caller's contract.
        unsafe { *base.offset(idx as isize) }
    }
    #[inline(always)]
    unsafe fn gather_pair(rec: *const [f64; 4], half: usize, idx: i32) -> (f64, f64) {
        // SAFETY: the caller's contract.
        let r = unsafe { &*rec.offset(idx as isize) };
        (r[2 * half], r[2 * half + 1])
    }
    #[inline(always)]
    unsafe fn store_records(rec: *mut [f64; 4], v: [f64; 4]) {
        // SAFETY: the caller's contract.
        unsafe { *rec = v }
    }
    #[inline(always)]
    unsafe fn load_flags(p: *const bool) -> bool {
        // SAFETY: the caller's contract.
        unsafe { *p }
    }
    #[inline(always)]
    unsafe fn first(k: usize) -> bool {
        k > 0
    }
    #[inline(always)]
    fn lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    fn gt(self, o: f64) -> bool {
        self > o
    }
    #[inline(always)]
    fn le(self, o: f64) -> bool {
        self <= o
    }
    #[inline(always)]
    fn ge(self, o: f64) -> bool {
        self >= o
    }
    #[inline(always)]
    fn select(m: bool, yes: f64, no: f64) -> f64 {
        if m {
            yes
        } else {
            no
        }
    }
    #[inline(always)]
    fn bits(m: bool) -> u32 {
        m as u32
    }
    #[inline(always)]
    fn to_array(self, out: &mut [f64]) {
        out[0] = self;
    }
    #[inline(always)]
    unsafe fn compress(self, m: bool, p: *mut f64) {
        // SAFETY: the caller's contract (one write).
        unsafe { *p = self };
        let _ = m;
    }
    #[inline(always)]
    unsafe fn compress_idx(idx: i32, m: bool, p: *mut i32) {
        // SAFETY: the caller's contract (one write).
        unsafe { *p = idx };
        let _ = m;
    }
}
