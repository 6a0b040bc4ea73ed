//! The least-squares fit of Eq. 20 (Ī_t^ss = M̄/(1 + M̄)·(1 + e_eff)) used for `fits.csv`.

use study::sweep::fit::{fit_e_eff, share};

const MBARS: [f64; 9] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, f64::INFINITY];

/// A small deterministic generator of standard normal numbers (xorshift + Box–Muller).
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn next(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

#[test]
fn exact_eq20_data_give_e_eff_exactly_with_zero_residual() {
    for e in [0.0, 0.07, 0.2, 0.35, 0.8] {
        let data: Vec<(f64, f64)> = MBARS.iter().map(|&m| (m, share(m) * (1.0 + e))).collect();
        let f = fit_e_eff(&data).unwrap();
        assert_eq!(f.n, 9);
        assert!((f.e_eff - e).abs() < 1e-14, "e = {e}: fitted {}", f.e_eff);
        assert!(f.residual_rms < 1e-14 && f.residual_max < 1e-14);
        assert!(f.std_error < 1e-13);
    }
    // M̄ = ∞ is the fixed target: share 1.
    assert_eq!(share(f64::INFINITY), 1.0);
    assert!((share(1.0) - 0.5).abs() < 1e-15);
}

#[test]
fn noisy_data_recover_e_eff_within_the_reported_standard_error() {
    let mut rng = Normal(0x9e3779b97f4a7c15);
    let (e_true, sigma) = (0.22, 0.01);
    let trials = 2000;
    let (mut within1, mut within2, mut beyond3) = (0, 0, 0);
    let mut ratio_sum = 0.0;
    for _ in 0..trials {
        let data: Vec<(f64, f64)> = MBARS
            .iter()
            .map(|&m| (m, share(m) * (1.0 + e_true) + sigma * rng.next()))
            .collect();
        let f = fit_e_eff(&data).unwrap();
        let z = (f.e_eff - e_true).abs() / f.std_error;
        if z <= 1.0 {
            within1 += 1;
        }
        if z <= 2.0 {
            within2 += 1;
        }
        // The residual standard deviation estimates the noise.
        ratio_sum += f.residual_rms * (9.0f64 / 8.0).sqrt() / sigma;
        if z > 3.0 {
            beyond3 += 1;
        }
    }
    let (p1, p2) = (
        within1 as f64 / trials as f64,
        within2 as f64 / trials as f64,
    );
    // Student t with 8 degrees of freedom: 65% within 1 s.e., 92% within 2.
    assert!(
        (0.60..=0.70).contains(&p1),
        "{p1} within one standard error"
    );
    assert!(
        (0.89..=0.95).contains(&p2),
        "{p2} within two standard errors"
    );
    // 1.7% beyond three.
    assert!(
        beyond3 as f64 / trials as f64 <= 0.03,
        "{beyond3} beyond three standard errors"
    );
    let mean_ratio = ratio_sum / trials as f64;
    assert!((0.93..=1.02).contains(&mean_ratio), "s/σ = {mean_ratio}");
}

#[test]
fn one_run_gives_e_eff_without_an_error_and_bad_points_are_skipped() {
    let f = fit_e_eff(&[(4.0, 0.9)]).unwrap();
    assert!((f.e_eff - (0.9 / 0.8 - 1.0)).abs() < 1e-14);
    assert!(f.std_error.is_nan());
    let f = fit_e_eff(&[(4.0, f64::NAN), (1.0, 0.55), (-1.0, 3.0)]).unwrap();
    assert_eq!(f.n, 1);
    assert!((f.e_eff - 0.1).abs() < 1e-14);
    assert!(fit_e_eff(&[]).is_none());
}
