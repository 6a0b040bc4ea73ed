//! Disjoint mutable parts of the step's arrays, handed out by index: the chunks of a loop over
//! the discs, the shares of a pair-pass group, the list chunks of a rebuild.
//!
//! [`super::run_homed`] gives each index to exactly one member of the team, which takes that
//! index's part of every array itself: no loop allocates, and no member reads cache lines the
//! leader has just written to hand it its parts (CHANGELOG.md, 2026-12-16, has the figures of
//! the two ways).

use std::marker::PhantomData;

/// Arrays split into parts `0..count()` that never overlap, whose part i may be taken by
/// whichever thread is given index i.
pub trait Parts: Sync {
    /// One part (a tuple of them for a tuple of arrays), borrowed for as long as the arrays.
    type Item;

    /// Number of parts.
    fn count(&self) -> usize;

    /// Part `i` (`i < count()`).
    ///
    /// # Safety
    /// Each index may be asked for once only (parts of different indices never overlap, and
    /// a part may live as long as the arrays' borrow, as `chunks_mut`'s do).
    unsafe fn part(&self, i: usize) -> Self::Item;
}

/// The runs `start + i·stride .. start + i·stride + len` (cut at the end) of a mutable slice,
/// for every i whose run begins inside it: fixed chunks (`start` 0, `stride` = `len`), or every
/// colour-th group of a pair pass.
pub struct Strided<'a, T> {
    ptr: *mut T,
    total: usize,
    start: usize,
    stride: usize,
    len: usize,
    _borrow: PhantomData<&'a mut [T]>,
}

// SAFETY: a shared `Strided` hands out mutable access only through `part`, whose contract is
// that no index is taken twice; the runs of different indices are disjoint because
// `stride >= len` (checked in `new`). So no element is reachable from two threads at once, and
// `T: Send` lets the element be used from a thread other than its owner's.
unsafe impl<T: Send> Sync for Strided<'_, T> {}

impl<'a, T> Strided<'a, T> {
    /// The runs of `slice` from `start` every `stride` elements, `len` long (`1 <= len <=
    /// stride`; panics otherwise: a caller's bug, never user input).
    pub fn new(slice: &'a mut [T], start: usize, stride: usize, len: usize) -> Self {
        assert!(
            len >= 1 && stride >= len,
            "runs of {len} every {stride} would overlap"
        );
        Strided {
            ptr: slice.as_mut_ptr(),
            total: slice.len(),
            start,
            stride,
            len,
            _borrow: PhantomData,
        }
    }

    /// `slice` in chunks of `len` (the last one shorter).
    pub fn chunks(slice: &'a mut [T], len: usize) -> Self {
        Self::new(slice, 0, len, len)
    }
}

impl<'a, T: Send> Parts for Strided<'a, T> {
    type Item = &'a mut [T];

    fn count(&self) -> usize {
        self.total.saturating_sub(self.start).div_ceil(self.stride)
    }

    unsafe fn part(&self, i: usize) -> &'a mut [T] {
        let lo = self.start + i * self.stride;
        assert!(lo < self.total, "part {i} of {}", self.count());
        let len = self.len.min(self.total - lo);
        // SAFETY: `lo + len <= total`, so the run lies inside the slice borrowed for 'a; the
        // caller takes part i once only, and other indices' runs are disjoint from it (see the
        // `Sync` impl).
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(lo), len) }
    }
}

/// Arrays that may be absent: `None` has every index (its count does not limit a tuple's) and
/// gives `None` for each.
impl<P: Parts> Parts for Option<P> {
    type Item = Option<P::Item>;

    fn count(&self) -> usize {
        self.as_ref().map_or(usize::MAX, P::count)
    }

    unsafe fn part(&self, i: usize) -> Option<P::Item> {
        // SAFETY: the caller's promise is passed on.
        self.as_ref().map(|p| unsafe { p.part(i) })
    }
}

/// The indices `0..n` with nothing to hand out, for the loops that only read (a search, a
/// minimum).
pub struct Indices(pub usize);

impl Parts for Indices {
    type Item = ();

    fn count(&self) -> usize {
        self.0
    }

    unsafe fn part(&self, _: usize) {}
}

/// Each element of a mutable slice as a part of its own.
pub struct Each<'a, T>(Strided<'a, T>);

impl<'a, T> Each<'a, T> {
    /// Part i is `&mut slice[i]`.
    pub fn new(slice: &'a mut [T]) -> Self {
        Each(Strided::chunks(slice, 1))
    }
}

impl<'a, T: Send> Parts for Each<'a, T> {
    type Item = &'a mut T;

    fn count(&self) -> usize {
        self.0.count()
    }

    unsafe fn part(&self, i: usize) -> &'a mut T {
        // SAFETY: the caller's promise is passed on.
        unsafe { &mut self.0.part(i)[0] }
    }
}

/// The runs `bounds[i]..bounds[i + 1]` of a mutable slice: runs of different lengths, such as
/// the candidates of a plane that lie in each chunk of discs.
pub struct Runs<'a, T> {
    ptr: *mut T,
    bounds: &'a [u32],
    _borrow: PhantomData<&'a mut [T]>,
}

// SAFETY: as for `Strided`: mutable access only through `part`, each index once, and the runs
// of different indices are disjoint because the bounds never decrease (checked in `new`).
unsafe impl<T: Send> Sync for Runs<'_, T> {}

impl<'a, T> Runs<'a, T> {
    /// The runs of `slice` between consecutive `bounds` (non-decreasing, the last at most
    /// `slice.len()`; panics otherwise: a caller's bug).
    pub fn new(slice: &'a mut [T], bounds: &'a [u32]) -> Self {
        assert!(
            bounds.windows(2).all(|w| w[0] <= w[1])
                && bounds.last().is_none_or(|&b| b as usize <= slice.len()),
            "run bounds must not decrease nor pass the end ({} elements)",
            slice.len()
        );
        Runs {
            ptr: slice.as_mut_ptr(),
            bounds,
            _borrow: PhantomData,
        }
    }
}

impl<'a, T: Send> Parts for Runs<'a, T> {
    type Item = &'a mut [T];

    fn count(&self) -> usize {
        self.bounds.len().saturating_sub(1)
    }

    unsafe fn part(&self, i: usize) -> &'a mut [T] {
        let (lo, hi) = (self.bounds[i] as usize, self.bounds[i + 1] as usize);
        // SAFETY: `lo <= hi <= len` (checked in `new`), so the run lies inside the slice
        // borrowed for 'a; the caller takes part i once only, and other runs are disjoint.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(lo), hi - lo) }
    }
}

/// Tuples of parts are parts: part i of each, as many as the shortest has.
macro_rules! tuple_parts {
    ($($name:ident $idx:tt),+) => {
        impl<$($name: Parts),+> Parts for ($($name,)+) {
            type Item = ($($name::Item,)+);

            fn count(&self) -> usize {
                let mut n = usize::MAX;
                $(n = n.min(self.$idx.count());)+
                n
            }

            unsafe fn part(&self, i: usize) -> Self::Item {
                // SAFETY: the caller's promise holds for each member of the tuple.
                unsafe { ($(self.$idx.part(i),)+) }
            }
        }
    };
}

tuple_parts!(A 0, B 1);
tuple_parts!(A 0, B 1, C 2);
tuple_parts!(A 0, B 1, C 2, D 3);
tuple_parts!(A 0, B 1, C 2, D 3, E 4);
tuple_parts!(A 0, B 1, C 2, D 3, E 4, F 5);

/// The team's parts for runs of `len` elements of each array, in a tuple:
/// `chunked!(len; a, b)` is `(Strided::chunks(a, len), Strided::chunks(b, len))`.
macro_rules! chunked {
    ($len:expr; $($a:expr),+ $(,)?) => {
        ($($crate::team::Strided::chunks($a, $len)),+)
    };
}
pub(crate) use chunked;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strided_runs_are_cut_at_the_end() {
        let mut v: Vec<u32> = (0..10).collect();
        let s = Strided::new(&mut v, 1, 4, 2);
        assert_eq!(s.count(), 3);
        // SAFETY: each index taken once.
        let runs: Vec<Vec<u32>> = (0..3).map(|i| unsafe { s.part(i) }.to_vec()).collect();
        assert_eq!(runs, vec![vec![1, 2], vec![5, 6], vec![9]]);
        let c = Strided::chunks(&mut v, 4);
        assert_eq!(c.count(), 3);
        // SAFETY: each index taken once.
        assert_eq!(unsafe { c.part(2) }, &[8, 9]);
        let mut empty: Vec<u32> = vec![];
        assert_eq!(Strided::chunks(&mut empty, 4).count(), 0);
        assert_eq!(Strided::new(&mut v, 12, 4, 2).count(), 0);
    }

    #[test]
    fn tuples_take_the_shortest() {
        let (mut a, mut b) = (vec![0u8; 10], vec![0u16; 3]);
        let t = (Strided::chunks(&mut a, 4), Each::new(&mut b));
        assert_eq!(t.count(), 3);
        // SAFETY: each index taken once.
        let (run, one) = unsafe { t.part(1) };
        assert_eq!(run.len(), 4);
        *one = 7;
        assert_eq!(b, vec![0, 7, 0]);
    }

    #[test]
    fn runs_follow_their_bounds() {
        let mut v: Vec<u32> = (0..6).collect();
        let bounds = [0, 2, 2, 5];
        let r = Runs::new(&mut v, &bounds);
        assert_eq!(r.count(), 3);
        // SAFETY: each index taken once.
        let runs: Vec<Vec<u32>> = (0..3).map(|i| unsafe { r.part(i) }.to_vec()).collect();
        assert_eq!(runs, vec![vec![0, 1], vec![], vec![2, 3, 4]]);
    }

    #[test]
    #[should_panic(expected = "must not decrease")]
    fn decreasing_bounds_are_refused() {
        let mut v = vec![0u8; 8];
        let _ = Runs::new(&mut v, &[0, 4, 3]);
    }

    #[test]
    #[should_panic(expected = "would overlap")]
    fn overlapping_runs_are_refused() {
        let mut v = vec![0u8; 8];
        let _ = Strided::new(&mut v, 0, 2, 3);
    }
}
