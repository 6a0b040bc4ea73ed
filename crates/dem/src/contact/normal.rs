//! Normal spring (Eq. 1): F = K_n·δ for an overlap δ > 0.

/// Hookean normal force [N] for a stiffness `kn` [N/m] and an overlap `overlap` [m] > 0.
#[inline(always)]
pub fn hooke(kn: f64, overlap: f64) -> f64 {
    kn * overlap
}
