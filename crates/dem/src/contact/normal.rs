//! Normal spring (Eq. 1): F = K_n·δ for an overlap δ > 0.

use crate::simd::Real;

/// Hookean normal force [N] for a stiffness `kn` [N/m] and an overlap `overlap` [m] > 0 (one
/// value or a vector of lanes).
#[inline(always)]
pub fn hooke<R: Real>(kn: R, overlap: R) -> R {
    kn * overlap
}
