//! The first half step of one chunk ([`super::kick_drift`]) written once over a lane type
//! ([`crate::simd`]): the scalar kernel runs it over `f64`, one disc at a time, the vector
//! kernels over their lanes, and each lane does the scalar code's operations, so the positions
//! and velocities are the same bits whichever runs. The displacement boxes are kept per lane
//! and merged at the end with the same comparisons. (A box's bounds are minima and maxima, so
//! their values do not depend on the order the discs are taken in; only the sign of a zero
//! bound may, which no test on the boxes can tell.)

use super::{Frontier, Running};
use crate::simd::Lanes;

/// The chunk's slices, all of one length: x, y, v_x, v_y, ω (updated), F_x, F_y, τ, the
/// reference positions and the frozen and mobile flags (read), and where the pair pass reads
/// them, the records [x, y, v_x, v_y] (written, see [`crate::pairs::fill_records`]).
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
    pub rec: Option<&'a mut [[f64; 4]]>,
}

impl Chunk<'_> {
    /// Its length, after checking that every slice has it.
    pub fn len(&self) -> usize {
        let len = self.x.len();
        let lens = [
            self.y.len(),
            self.vx.len(),
            self.vy.len(),
            self.om.len(),
            self.fx.len(),
            self.fy.len(),
            self.tq.len(),
            self.xr.len(),
            self.yr.len(),
            self.fz.len(),
            self.mb.len(),
            self.rec.as_ref().map_or(len, |r| r.len()),
        ];
        assert!(
            lens.iter().all(|&l| l == len),
            "chunk slices of unequal length"
        );
        len
    }
}

/// Kick and drift discs `from..to` of the chunk in whole vectors of `L::N` lanes, merging the
/// lanes' outcome into `acc`.
///
/// # Safety
/// The processor runs `L`'s instructions, `to - from` is a multiple of `L::N`, and
/// `to ≤ c.len()`.
#[inline(always)]
pub(super) unsafe fn run<L: Lanes>(
    c: &mut Chunk,
    (from, to): (usize, usize),
    ((hm, hi, dt), twice): ((f64, f64, f64), bool),
    fr: &Frontier,
    acc: &mut Running,
) {
    // SAFETY: the caller's contract (L's instructions, and every slice holds at least `to`
    // elements, the most the loop reads or writes).
    unsafe {
        let (hm, hi, dt) = (L::splat(hm), L::splat(hi), L::splat(dt));
        let (sx, sy) = (L::splat(fr.shift.0), L::splat(fr.shift.1));
        let (y_star, reach, tol2) = (L::splat(fr.y_star), L::splat(fr.reach), L::splat(fr.tol2));
        let inf = L::splat(f64::INFINITY);
        let ninf = L::splat(f64::NEG_INFINITY);
        let zero = L::splat(0.0);
        // The boxes per lane [x_lo, x_hi, y_lo, y_hi], as `Running::widen` keeps them.
        let (mut a0, mut a1, mut a2, mut a3) = (inf, ninf, inf, ninf);
        let (mut q0, mut q1, mut q2, mut q3) = (inf, ninf, inf, ninf);
        let mut qd2 = zero;
        let (mut frontier, mut bad) = (0u32, 0u32);
        let mut k = from;
        while k < to {
            // v += ½Δt·F/m, ω += ½Δt·τ/I (first the last step's pending one, if `twice`),
            // then x += Δt·v.
            let (fx, fy, tq) = (
                L::load(c.fx.as_ptr().add(k)),
                L::load(c.fy.as_ptr().add(k)),
                L::load(c.tq.as_ptr().add(k)),
            );
            let mut vx = L::load(c.vx.as_ptr().add(k));
            let mut vy = L::load(c.vy.as_ptr().add(k));
            let mut om = L::load(c.om.as_ptr().add(k));
            if twice {
                vx = vx + hm * fx;
                vy = vy + hm * fy;
                om = om + hi * tq;
            }
            let vx = vx + hm * fx;
            let vy = vy + hm * fy;
            let om = om + hi * tq;
            vx.store(c.vx.as_mut_ptr().add(k));
            vy.store(c.vy.as_mut_ptr().add(k));
            om.store(c.om.as_mut_ptr().add(k));
            let x = L::load(c.x.as_ptr().add(k)) + dt * vx;
            let y = L::load(c.y.as_ptr().add(k)) + dt * vy;
            x.store(c.x.as_mut_ptr().add(k));
            y.store(c.y.as_mut_ptr().add(k));
            let yr = L::load(c.yr.as_ptr().add(k));
            let dx = x - L::load(c.xr.as_ptr().add(k));
            let dy = y - yr;
            let d2 = dx * dx + dy * dy;
            // d2 ≥ 0 or NaN: finite exactly when below +∞.
            bad |= L::bits(!d2.lt(inf));
            // Discs within D of the frontier are untouched and fly with the frozen ones: they
            // may not deviate beyond round-off. The others may stray up to their clearance.
            let (ex, ey) = (dx - sx, dy - sy);
            let clearance = (y_star - yr) - reach;
            let e2 = ex * ex + ey * ey;
            let fz = L::load_flags(c.fz.as_ptr().add(k));
            let mb = L::load_flags(c.mb.as_ptr().add(k));
            // A frozen disc has no list entry until the rebuild that unfreezes it, which
            // rewrites its record: vectors of frozen discs (the free flight) skip the stores.
            if let Some(rec) = &mut c.rec {
                if L::bits(fz) != (1 << L::N) - 1 {
                    L::store_records(rec.as_mut_ptr().add(k), [x, y, vx, vy]);
                }
            }
            let near = clearance.le(zero) | e2.ge(clearance * clearance);
            frontier |= L::bits(!fz & e2.gt(tol2) & near);
            // Without a branch per disc: frozen discs widen no box (±∞ instead of their
            // displacement), mobile ones not the quiet box.
            a0 = a0.cap_above(L::select(fz, inf, dx));
            a1 = a1.cap_below(L::select(fz, ninf, dx));
            a2 = a2.cap_above(L::select(fz, inf, dy));
            a3 = a3.cap_below(L::select(fz, ninf, dy));
            let out = fz | mb;
            q0 = q0.cap_above(L::select(out, inf, dx));
            q1 = q1.cap_below(L::select(out, ninf, dx));
            q2 = q2.cap_above(L::select(out, inf, dy));
            q3 = q3.cap_below(L::select(out, ninf, dy));
            qd2 = qd2.cap_below(L::select(out, zero, d2));
            k += L::N;
        }
        let lanes = |v: L| {
            let mut a = [0.0; 8];
            v.to_array(&mut a);
            a
        };
        let (a0, a1, a2, a3) = (lanes(a0), lanes(a1), lanes(a2), lanes(a3));
        let (q0, q1, q2, q3) = (lanes(q0), lanes(q1), lanes(q2), lanes(q3));
        let qd2 = lanes(qd2);
        for l in 0..L::N {
            acc.widen(
                [a0[l], a1[l], a2[l], a3[l]],
                [q0[l], q1[l], q2[l], q3[l]],
                qd2[l],
            );
        }
        acc.frontier |= frontier != 0;
        acc.bad |= bad != 0;
    }
}

/// The loop for each lane type, compiled with its instructions enabled.
pub(super) mod isa {
    use super::*;

    macro_rules! instance {
        ($name:ident, $lanes:ty, $feature:literal) => {
            /// [`super::run`] over this lane type.
            ///
            /// # Safety
            /// As [`super::run`].
            #[target_feature(enable = $feature)]
            pub(in crate::integrate) unsafe fn $name(
                c: &mut Chunk,
                range: (usize, usize),
                steps: ((f64, f64, f64), bool),
                fr: &Frontier,
                acc: &mut Running,
            ) {
                // SAFETY: the caller's contract.
                unsafe { run::<$lanes>(c, range, steps, fr, acc) }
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
