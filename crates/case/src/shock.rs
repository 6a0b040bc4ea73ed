//! The steady shock width w (paper §3.3; docs/physics.md §5.3), estimated from the strip
//! profiles of the steady window averaged in the frame of the front, with a standard error from
//! block averages.
//!
//! The paper defines w as the distance between the heights where the strip-averaged ⟨v2⟩/v0
//! crosses −0.85 and −0.15. One instantaneous profile of 0.5 D strips holds only a few discs
//! per strip at quick scale (3–6 at W = 50 D, ρ̄ = 0.2), and one disc rebounding ahead of the
//! shock lifts its strip above −0.85, so the width of a single profile
//! ([`crate::profile::shock_width`]) is biased by the noise, by an amount that depends on ρ̄W
//! and e. Here instead:
//!
//! 1. **Front.** Each profile's front x_f is where its monotone fit (below) crosses −0.5,
//!    interpolated linearly between strip mid-points. A profile without such a crossing (before
//!    impact, or all sand at rest) is left out.
//! 2. **Average in the frame of the front.** Each strip moves to ξ = x2 − x_f; strips are
//!    pooled into 0.5 D bins of ξ (each profile puts at most one strip in a bin), weighting each
//!    strip by its disc count: the bin's ⟨v2⟩/v0 is the mean over all the discs pooled, its
//!    position the count-weighted mean ξ of its strips (not the bin's mid-point, so the pooling
//!    moves no strip).
//! 3. **Crossings, once.** The averaged profile is replaced by its monotone fit: the
//!    count-weighted least-squares fit that does not increase with x2 (the sand is at rest,
//!    ⟨v2⟩ = 0, below the shock and arrives at −v0 above it), computed by pooling adjacent
//!    violators. The fit crosses each level once; the −0.85 and −0.15 crossings are
//!    interpolated linearly between its strip mid-points, and w is their distance. The fit is
//!    the noise rule: a strip lifted by rebounding discs ahead of the shock is pooled with the
//!    incoming strips around it and moves the −0.85 crossing only if the pooled mean itself
//!    rises above −0.85, i.e. if the sand there is slowed on average; noise inside the ramp is
//!    flattened into short plateaus instead of adding crossings. Nothing is smoothed, so a
//!    narrow shock is not widened.
//! 4. **Standard error.** The profiles of the window, in time order, are split into
//!    [`BLOCKS`] consecutive blocks (fewer, of at least two profiles each, when there are fewer
//!    than 2·[`BLOCKS`]); steps 1–3 on each block give w_b, and the standard error is the
//!    sample standard deviation of the w_b over sqrt(number of blocks). Consecutive blocks are
//!    long compared with the time the shock takes to renew its discs, so the w_b are close to
//!    independent. w itself is the estimate from all the profiles together.
//!
//! Lengths are in D (x2/D, ξ/D, w/D), velocities in v0 (⟨v2⟩/v0).

use crate::profile::{Profile, Strip, STRIP_D};

/// The level of ⟨v2⟩/v0 whose crossing is the front (step 1).
pub const FRONT_LEVEL: f64 = -0.5;
/// The upper (ahead of the shock) level of the width: sand slowed by 15 %.
pub const UPPER_LEVEL: f64 = -0.85;
/// The lower (behind the shock) level of the width: sand at 15 % of v0.
pub const LOWER_LEVEL: f64 = -0.15;
/// Blocks of the standard error (step 4).
pub const BLOCKS: usize = 5;

/// The steady shock width and what it was read from.
#[derive(Clone, Debug, PartialEq)]
pub struct ShockWidth {
    /// w/D: the −0.85 crossing minus the −0.15 crossing of the averaged profile.
    pub w_over_d: f64,
    /// Standard error of w/D from the block estimates; `None` with fewer than two blocks.
    pub se_over_d: Option<f64>,
    /// ξ/D of the −0.85 crossing, from the front.
    pub upper_over_d: f64,
    /// ξ/D of the −0.15 crossing, from the front.
    pub lower_over_d: f64,
    /// w/D of each block (those with a complete shock), in time order.
    pub block_w_over_d: Vec<f64>,
    /// Profiles averaged (those in the window with a front).
    pub profiles: usize,
    /// The averaged profile in the frame of the front: `x2_over_d` is ξ/D, `count` the discs
    /// pooled.
    pub average: Vec<Strip>,
    /// Its monotone fit, on the same points.
    pub fit: Vec<Strip>,
}

/// The count-weighted least-squares fit of ⟨v2⟩/v0 that does not increase with x2 (pool
/// adjacent violators), on the strips' own points. `strips` must be in increasing x2; strips
/// with no disc carry no weight and take the value of the block they fall in.
pub fn monotone_fit(strips: &[Strip]) -> Vec<Strip> {
    // Blocks of consecutive strips: (Σ count·v, Σ count, number of strips).
    let mut blocks: Vec<(f64, f64, usize)> = Vec::with_capacity(strips.len());
    for s in strips {
        let wgt = s.count as f64;
        blocks.push((wgt * s.v2_over_v0, wgt, 1));
        // Merge while the newest block's mean exceeds the one below it.
        while blocks.len() >= 2 {
            let (b, a) = (blocks[blocks.len() - 1], blocks[blocks.len() - 2]);
            let merge = a.1 == 0.0 || b.1 == 0.0 || b.0 / b.1 > a.0 / a.1;
            if !merge {
                break;
            }
            blocks.pop();
            let last = blocks.last_mut().expect("two blocks");
            *last = (a.0 + b.0, a.1 + b.1, a.2 + b.2);
        }
    }
    let mut out = Vec::with_capacity(strips.len());
    let mut k = 0;
    for (sum, wgt, len) in blocks {
        let mean = if wgt > 0.0 { sum / wgt } else { f64::NAN };
        for s in &strips[k..k + len] {
            out.push(Strip {
                v2_over_v0: mean,
                ..*s
            });
        }
        k += len;
    }
    out
}

/// x2/D where a non-increasing profile (a [`monotone_fit`]) falls to `level`, scanning up from
/// the bottom, interpolated linearly between the strip mid-points on either side. `None` when
/// the profile starts at or below `level` or never reaches it.
pub fn monotone_crossing(fit: &[Strip], level: f64) -> Option<f64> {
    let k = fit.iter().position(|s| s.v2_over_v0 <= level)?;
    if k == 0 {
        return None;
    }
    let (a, b) = (fit[k - 1], fit[k]);
    if a.v2_over_v0.is_nan() {
        return None;
    }
    let f = (level - a.v2_over_v0) / (b.v2_over_v0 - a.v2_over_v0);
    Some(a.x2_over_d + f * (b.x2_over_d - a.x2_over_d))
}

/// The front x_f/D of one profile: its monotone fit's −0.5 crossing (step 1).
pub fn front(strips: &[Strip]) -> Option<f64> {
    monotone_crossing(&monotone_fit(strips), FRONT_LEVEL)
}

/// The count-weighted average of profiles, each shifted by its own front (step 2), in 0.5 D
/// bins of ξ = x2 − x_f. Profiles without a front are left out; `None` when none has one.
pub fn front_frame_average<'a>(
    profiles: impl IntoIterator<Item = &'a [Strip]>,
) -> Option<Vec<Strip>> {
    // Bin index → (Σ count·v, Σ count·ξ, Σ count).
    let mut bins: std::collections::BTreeMap<i64, (f64, f64, u64)> = Default::default();
    let mut any = false;
    for strips in profiles {
        let Some(xf) = front(strips) else { continue };
        any = true;
        for s in strips.iter().filter(|s| s.count > 0) {
            let xi = s.x2_over_d - xf;
            let n = s.count as f64;
            let e = bins.entry((xi / STRIP_D).floor() as i64).or_default();
            e.0 += n * s.v2_over_v0;
            e.1 += n * xi;
            e.2 += s.count as u64;
        }
    }
    any.then(|| {
        bins.values()
            .map(|&(sv, sx, n)| Strip {
                x2_over_d: sx / n as f64,
                v2_over_v0: sv / n as f64,
                count: n.min(u32::MAX as u64) as u32,
            })
            .collect()
    })
}

/// (w, ξ of −0.85, ξ of −0.15, averaged profile, its fit) of a set of profiles (steps 1–3).
type Estimate = (f64, f64, f64, Vec<Strip>, Vec<Strip>);

fn estimate<'a>(profiles: impl IntoIterator<Item = &'a [Strip]>) -> Option<Estimate> {
    let average = front_frame_average(profiles)?;
    let fit = monotone_fit(&average);
    let upper = monotone_crossing(&fit, UPPER_LEVEL)?;
    let lower = monotone_crossing(&fit, LOWER_LEVEL)?;
    Some((upper - lower, upper, lower, average, fit))
}

/// w/D of a set of profiles averaged in the frame of the front (steps 1–3), without the
/// standard error; `None` when the averaged profile has no complete shock.
pub fn averaged_shock_width<'a>(profiles: impl IntoIterator<Item = &'a [Strip]>) -> Option<f64> {
    estimate(profiles).map(|e| e.0)
}

/// The steady shock width of the profiles whose t̄ lies in `window` = [a, b] (steps 1–4).
/// `None` when no profile in the window has a front or the average has no complete shock.
pub fn steady_shock_width(profiles: &[Profile], window: [f64; 2]) -> Option<ShockWidth> {
    let [a, b] = window;
    let mut inside: Vec<&Profile> = profiles
        .iter()
        .filter(|p| p.t_bar >= a && p.t_bar <= b && front(&p.strips).is_some())
        .collect();
    inside.sort_by(|p, q| p.t_bar.total_cmp(&q.t_bar));
    let n = inside.len();
    let (w, upper, lower, average, fit) = estimate(inside.iter().map(|p| p.strips.as_slice()))?;
    let nb = BLOCKS.min(n / 2);
    let block_w: Vec<f64> = (0..nb)
        .filter_map(|j| {
            let block = &inside[j * n / nb..(j + 1) * n / nb];
            averaged_shock_width(block.iter().map(|p| p.strips.as_slice()))
        })
        .collect();
    let se = (block_w.len() >= 2).then(|| {
        let m = block_w.len() as f64;
        let mean = block_w.iter().sum::<f64>() / m;
        let var = block_w.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (m - 1.0);
        (var / m).sqrt()
    });
    Some(ShockWidth {
        w_over_d: w,
        se_over_d: se,
        upper_over_d: upper,
        lower_over_d: lower,
        block_w_over_d: block_w,
        profiles: n,
        average,
        fit,
    })
}
