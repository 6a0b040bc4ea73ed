//! Strip velocity profiles ⟨v2⟩(x2) and the width of one profile's shock (docs/physics.md §5.3,
//! paper §3.3). The steady shock width of a run is estimated by [`crate::shock`].

use dem::World;

/// Strip height in D.
pub const STRIP_D: f64 = 0.5;

/// One strip of a profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Strip {
    /// Strip mid-point x2/D.
    pub x2_over_d: f64,
    /// Mean v2 of the discs whose centre is in the strip, over v0.
    pub v2_over_v0: f64,
    /// Number of discs in the strip.
    pub count: u32,
}

/// A profile at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// t̄ of the profile.
    pub t_bar: f64,
    /// Strips from the target upwards; empty strips are left out.
    pub strips: Vec<Strip>,
}

/// Strips of 0.5 D from x2 = 0 (the target's initial plane) to the highest disc.
pub fn strip_profile(w: &mut World, v0: f64, t_bar: f64) -> Profile {
    let (d, base) = (w.params().disc.diameter, w.target.y.min(0.0));
    let p = w.particles();
    let h = STRIP_D * d;
    let top = p.y[..p.n_local].iter().fold(base, |a, &b| a.max(b));
    let n = (((top - base) / h).floor() as usize + 1).min(10_000_000);
    let mut sum = vec![0.0; n];
    let mut cnt = vec![0u32; n];
    for i in 0..p.n_local {
        let k = ((p.y[i] - base) / h).floor();
        if k >= 0.0 && (k as usize) < n {
            // Normalised per disc, so a strip of discs all at −v0 reads −1 exactly.
            sum[k as usize] += p.vy[i] / v0;
            cnt[k as usize] += 1;
        }
    }
    let strips = (0..n)
        .filter(|&k| cnt[k] > 0)
        .map(|k| Strip {
            x2_over_d: (base + (k as f64 + 0.5) * h) / d,
            v2_over_v0: sum[k] / cnt[k] as f64,
            count: cnt[k],
        })
        .collect();
    Profile { t_bar, strips }
}

/// Shock width w/D of one instantaneous profile: the distance between the positions where
/// ⟨v2⟩/v0 crosses −0.85 and −0.15, each the first crossing scanning down from the undisturbed
/// sand at the top (linear interpolation between strip mid-points). `None` when the profile has
/// no complete shock.
///
/// With a few discs per strip this is biased: one disc rebounding ahead of the shock lifts its
/// strip above −0.85 and moves the crossing up to it. The steady width of a run comes from
/// [`crate::shock::steady_shock_width`] instead; this one serves as a reading of single
/// profiles and as the reference the estimator's tests compare with.
pub fn shock_width(strips: &[Strip]) -> Option<f64> {
    let hi = crossing(strips, -0.85)?;
    let lo = crossing(strips, -0.15)?;
    (hi >= lo).then_some(hi - lo)
}

/// Highest x2/D below which ⟨v2⟩/v0 first rises above `level`, scanning down from the top.
fn crossing(strips: &[Strip], level: f64) -> Option<f64> {
    let top = strips.iter().rposition(|s| s.v2_over_v0 < level)?;
    for k in (0..top).rev() {
        let (a, b) = (strips[k + 1], strips[k]);
        if b.v2_over_v0 >= level {
            let f = (level - a.v2_over_v0) / (b.v2_over_v0 - a.v2_over_v0);
            return Some(a.x2_over_d + f * (b.x2_over_d - a.x2_over_d));
        }
    }
    None
}
