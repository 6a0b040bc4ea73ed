//! The steady shock-width estimator (`case::shock`, docs/physics.md §5.3) on synthetic profiles
//! of known width: 0.5 D strips holding a few discs each, per-disc scatter, a front that moves
//! from profile to profile and discs rebounding ahead of the shock — what a quick-scale run
//! (W = 50 D, ρ̄ = 0.2: 3–6 discs per strip) gives.

use case::profile::{shock_width as old_single_profile_width, Profile, Strip, STRIP_D};
use case::shock::{front, monotone_crossing, monotone_fit, steady_shock_width, BLOCKS};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// Profiles per synthetic run: the default number in a steady window (60 intervals).
const PROFILES: usize = 61;
/// Height of the synthetic column [D].
const COLUMN_D: f64 = 120.0;
/// Rebounding discs lie up to this far [D] above the −0.85 point of the shock.
const REBOUND_SPAN_D: f64 = 40.0;

#[derive(Clone, Copy, Debug)]
enum Shape {
    /// ⟨v2⟩/v0 falls linearly from 0 to −1 over w/0.7.
    Ramp,
    /// −(1 + tanh(ξ/l))/2 with w = 2 l atanh(0.7).
    Tanh,
}

impl Shape {
    /// The slowed fraction f = −⟨v2⟩/v0 at ξ = x2 − x_c (x_c: the −0.5 point) for width `w`:
    /// f = 0.15 at ξ = −w/2 and 0.85 at ξ = +w/2 for both shapes.
    fn fraction(self, xi: f64, w: f64) -> f64 {
        match self {
            Shape::Ramp => (0.5 + 0.7 * xi / w).clamp(0.0, 1.0),
            Shape::Tanh => 0.5 * (1.0 + (xi * 2.0 * 0.7f64.atanh() / w).tanh()),
        }
    }
}

fn normal(rng: &mut Pcg64) -> f64 {
    // Box–Muller.
    let u: f64 = 1.0 - rng.random::<f64>();
    let v: f64 = rng.random::<f64>();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// One profile of a shock of width `w` [D] with its −0.5 point at `xc` [D]: each strip holds
/// Binomial(9, ½) discs (mean 4.5) at uniform heights in it, each at the mean velocity of its
/// height plus a scatter of 0.05 v0 in the free stream and at rest, rising to 0.30 v0 in the
/// middle of the shock; `rebounds` strips ahead of the shock (between 0.5 D and
/// [`REBOUND_SPAN_D`] above the −0.85 point) get one more disc, rebounding at v2 ≈ +0.3 v0.
fn synthetic_profile(
    rng: &mut Pcg64,
    shape: Shape,
    w: f64,
    xc: f64,
    rebounds: usize,
    t_bar: f64,
) -> Profile {
    let n = (COLUMN_D / STRIP_D) as usize;
    let mut sum = vec![0.0; n];
    let mut cnt = vec![0u32; n];
    for k in 0..n {
        let discs = (0..9).filter(|_| rng.random::<f64>() < 0.5).count();
        for _ in 0..discs {
            let x = (k as f64 + rng.random::<f64>()) * STRIP_D;
            let f = shape.fraction(x - xc, w);
            let sigma = 0.05 + 0.25 * 4.0 * f * (1.0 - f);
            sum[k] += -f + sigma * normal(rng);
            cnt[k] += 1;
        }
    }
    let ahead = xc + 0.5 * w;
    for _ in 0..rebounds {
        let x: f64 = rng.random_range(ahead + 0.5..ahead + REBOUND_SPAN_D);
        let k = ((x / STRIP_D).floor() as usize).min(n - 1);
        sum[k] += 0.3 + 0.05 * normal(rng);
        cnt[k] += 1;
    }
    Profile {
        t_bar,
        strips: (0..n)
            .filter(|&k| cnt[k] > 0)
            .map(|k| Strip {
                x2_over_d: (k as f64 + 0.5) * STRIP_D,
                v2_over_v0: sum[k] / cnt[k] as f64,
                count: cnt[k],
            })
            .collect(),
    }
}

/// A synthetic steady window: [`PROFILES`] profiles at t̄ = 300, 305, …, 600, each with its
/// −0.5 point uniform in [40, 70] D and `rebounds` rebounding discs.
fn synthetic_window_with(shape: Shape, w: f64, seed: u64, rebounds: usize) -> Vec<Profile> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..PROFILES)
        .map(|j| {
            let xc = rng.random_range(40.0..70.0);
            synthetic_profile(&mut rng, shape, w, xc, rebounds, 300.0 + 5.0 * j as f64)
        })
        .collect()
}

/// [`synthetic_window_with`] three rebounding discs per profile.
fn synthetic_window(shape: Shape, w: f64, seed: u64) -> Vec<Profile> {
    synthetic_window_with(shape, w, seed, 3)
}

/// What the summary reported before: the mean of the single-profile widths in the window.
fn old_estimate(profiles: &[Profile]) -> f64 {
    let ws: Vec<f64> = profiles
        .iter()
        .filter_map(|p| old_single_profile_width(&p.strips))
        .collect();
    ws.iter().sum::<f64>() / ws.len() as f64
}

/// The tolerance on w [D]:
/// * half a strip, 0.25 D: the strips are 0.5 D apart, strips shifted by their front are pooled
///   into 0.5 D bins and the crossings interpolated linearly between mid-points. With the exact
///   fronts and 400 profiles this alone reads a 2 D tanh as 2.14 D;
/// * 5 % of w: each profile's front is located with a scatter of about 0.09 w (measured: sd
///   0.16 D at w = 1 D, 0.98 D at w = 10 D), which smooths the average (+0.06 D at 2 D, +0.23 D
///   at 10 D on a tanh); and the rebounding discs, three per profile over 40 D, really do lift
///   the mean ahead of the shock, by ≈ 0.011 in ⟨v2⟩/v0, moving the −0.85 crossing up by
///   1.6 % (ramp) to 2.5 % (tanh) of w;
/// * three standard errors, for the sampling noise of 61 profiles.
fn tolerance(w: f64, se: f64) -> f64 {
    0.5 * STRIP_D + 0.05 * w + 3.0 * se
}

const WIDTHS: [f64; 7] = [1.0, 1.5, 2.0, 3.0, 5.0, 7.5, 10.0];

#[test]
fn the_width_of_synthetic_shocks_is_recovered_and_the_old_estimator_misses_it() {
    // Measured (seed 7 + index):
    //   ramp  w = 1: new 1.05 ± 0.05, old 3.75; w = 2: 2.04 ± 0.06, old 5.07; w = 5: 4.98 ± 0.10,
    //   old 8.32; w = 10: 9.96 ± 0.16, old 11.87 (see the table printed with --nocapture).
    let mut old_misses = 0;
    for shape in [Shape::Ramp, Shape::Tanh] {
        for (i, &w) in WIDTHS.iter().enumerate() {
            let profs = synthetic_window(shape, w, 7 + i as u64);
            let est = steady_shock_width(&profs, [300.0, 600.0]).expect("a complete shock");
            let se = est.se_over_d.expect("five blocks");
            let old = old_estimate(&profs);
            let tol = tolerance(w, se);
            // Without rebounding discs: the per-disc scatter alone.
            let quiet = synthetic_window_with(shape, w, 7 + i as u64, 0);
            let new_quiet = steady_shock_width(&quiet, [300.0, 600.0]).unwrap().w_over_d;
            let old_quiet = old_estimate(&quiet);
            eprintln!(
                "{shape:?} w = {w:4.1} D: new {:.3} ± {:.3} D (−0.85 at ξ = {:+.2}, −0.15 at {:+.2}), \
                 old {old:.3} D, tolerance {tol:.3} D; no rebounds: new {new_quiet:.3} D, old {old_quiet:.3} D",
                est.w_over_d, se, est.upper_over_d, est.lower_over_d
            );
            assert!(
                (new_quiet - w).abs() <= tol,
                "{shape:?} w = {w} D, no rebounds: {new_quiet} D"
            );
            assert_eq!(est.profiles, PROFILES);
            assert_eq!(est.block_w_over_d.len(), BLOCKS);
            assert!(
                (est.w_over_d - w).abs() <= tol,
                "{shape:?} w = {w} D: estimated {} ± {se} D",
                est.w_over_d
            );
            // 61 profiles of ~4.5 discs per strip: a standard error of a few per cent of w.
            assert!(se > 0.0 && se < 0.1 + 0.05 * w, "se = {se}");
            // The crossings straddle the front, about w/2 on either side.
            assert!(est.upper_over_d > 0.0 && est.lower_over_d < 0.0);
            if (old - w).abs() > tol {
                old_misses += 1;
            }
        }
    }
    // The single-profile estimator takes the first strip above −0.85 below the undisturbed sand,
    // which is often a strip with a rebounding disc well ahead of the shock.
    assert!(
        old_misses >= WIDTHS.len(),
        "the old estimator missed only {old_misses} of {} widths",
        2 * WIDTHS.len()
    );
}

#[test]
fn the_standard_error_matches_the_scatter_between_independent_windows() {
    // 24 windows of a 3 D ramp with different seeds: the standard deviation of their widths and
    // the mean of their block standard errors agree within a factor of two (each standard error
    // rests on only five blocks, four degrees of freedom).
    let w = 3.0;
    let mut ws = vec![];
    let mut ses = vec![];
    for seed in 100..124 {
        let est = steady_shock_width(&synthetic_window(Shape::Ramp, w, seed), [300.0, 600.0])
            .expect("a complete shock");
        ws.push(est.w_over_d);
        ses.push(est.se_over_d.unwrap());
    }
    let m = ws.len() as f64;
    let mean = ws.iter().sum::<f64>() / m;
    let sd = (ws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (m - 1.0)).sqrt();
    let se = ses.iter().sum::<f64>() / m;
    eprintln!("w = {w} D over 24 windows: mean {mean:.3} D, sd {sd:.3} D, mean se {se:.3} D");
    assert!((mean - w).abs() < 0.1 * w, "mean {mean}");
    assert!(
        sd < 2.0 * se && se < 2.0 * sd,
        "sd {sd} D, mean standard error {se} D"
    );
}

#[test]
fn the_window_selects_the_profiles_and_blocks_follow_their_number() {
    let profs = synthetic_window(Shape::Ramp, 2.0, 3);
    // Profiles at t̄ = 300…600 every 5: [400, 420] holds five of them, two blocks of two.
    let est = steady_shock_width(&profs, [400.0, 420.0]).unwrap();
    assert_eq!(est.profiles, 5);
    assert_eq!(est.block_w_over_d.len(), 2);
    assert!(est.se_over_d.is_some());
    // One profile: a width, no standard error.
    let one = steady_shock_width(&profs, [400.0, 400.0]).unwrap();
    assert_eq!(one.profiles, 1);
    assert_eq!(one.se_over_d, None);
    // None in the window, or only profiles without a shock.
    assert_eq!(steady_shock_width(&profs, [700.0, 800.0]), None);
    let flat: Vec<Profile> = (0..10)
        .map(|j| Profile {
            t_bar: j as f64,
            strips: (0..100)
                .map(|k| Strip {
                    x2_over_d: (k as f64 + 0.5) * STRIP_D,
                    v2_over_v0: -1.0,
                    count: 4,
                })
                .collect(),
        })
        .collect();
    assert_eq!(steady_shock_width(&flat, [0.0, 10.0]), None);
}

#[test]
fn the_monotone_fit_pools_violators_with_their_weights() {
    let strip = |x: f64, v: f64, count: u32| Strip {
        x2_over_d: x,
        v2_over_v0: v,
        count,
    };
    // 0, −1 (3 discs), −0.4 (1 disc): the rise to −0.4 pools with the −1 below it, to
    // (−3 − 0.4)/4 = −0.85.
    let s = [
        strip(0.25, 0.0, 2),
        strip(0.75, -1.0, 3),
        strip(1.25, -0.4, 1),
    ];
    let fit = monotone_fit(&s);
    let v: Vec<f64> = fit.iter().map(|s| s.v2_over_v0).collect();
    assert_eq!(v, vec![0.0, -0.85, -0.85]);
    assert_eq!(fit[2].count, 1);
    // Crossings interpolate between mid-points: −0.5 between 0.25 (0) and 0.75 (−0.85).
    let x = monotone_crossing(&fit, -0.5).unwrap();
    assert!((x - (0.25 + 0.5 * 0.5 / 0.85)).abs() < 1e-12, "{x}");
    // A profile that starts below the level, or never reaches it, has no crossing.
    assert_eq!(monotone_crossing(&fit, 0.1), None);
    assert_eq!(monotone_crossing(&fit, -0.9), None);
    // An already non-increasing profile is its own fit.
    let m = [
        strip(0.25, 0.1, 1),
        strip(0.75, -0.2, 5),
        strip(1.25, -0.9, 2),
    ];
    assert_eq!(monotone_fit(&m), m.to_vec());
}

#[test]
fn a_lone_rebounding_disc_moves_neither_the_front_nor_the_width() {
    // A clean 3 D ramp centred at 30 D with five discs per strip, and the same with one disc at
    // +0.3 v0 added 6 D ahead of the shock: the strip reads (0.3 − 5)/6 = −0.78, above −0.85.
    let clean: Vec<Strip> = (0..120)
        .map(|k| {
            let x = (k as f64 + 0.5) * STRIP_D;
            Strip {
                x2_over_d: x,
                v2_over_v0: -Shape::Ramp.fraction(x - 30.0, 3.0),
                count: 5,
            }
        })
        .collect();
    let mut lifted = clean.clone();
    let k = ((30.0 + 1.5 + 6.0) / STRIP_D) as usize;
    lifted[k].v2_over_v0 = (0.3 - 5.0) / 6.0;
    lifted[k].count = 6;
    assert!((front(&clean).unwrap() - 30.0).abs() < 1e-9);
    assert_eq!(front(&lifted), front(&clean));
    let at = |p: &Vec<Strip>| {
        steady_shock_width(
            &[Profile {
                t_bar: 0.0,
                strips: p.clone(),
            }],
            [0.0, 1.0],
        )
        .unwrap()
        .w_over_d
    };
    assert!((at(&clean) - 3.0).abs() < 1e-9, "{}", at(&clean));
    assert!((at(&lifted) - 3.0).abs() < 1e-9, "{}", at(&lifted));
    // The single-profile estimator jumps to the lifted strip: 6 D too wide.
    let old = old_single_profile_width(&lifted).unwrap();
    assert!(old > 3.0 + 5.0, "old estimator: {old} D");
}
