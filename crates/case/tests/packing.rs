//! Column packing generator: geometry, non-overlap, uniformity, randomness, determinism, errors.

use case::packing::{
    disc_count, generate_column, generate_column_with_stats, lattice_order, Lateral, PackingSpec,
    Relaxation, CONTACT_GAP,
};
use case::CaseError;

fn spec(width: f64, height: f64, rel_density: f64, seed: u64, lateral: Lateral) -> PackingSpec {
    PackingSpec {
        width,
        height,
        rel_density,
        seed,
        lateral,
    }
}

/// Pairs closer than `reach` (minimum image in x when `period` is given), found with a cell
/// list of unit cells written independently of the generator's.
fn close_pairs(pos: &[[f64; 2]], reach: f64, period: Option<f64>) -> Vec<(usize, usize, f64)> {
    use std::collections::HashMap;
    let key = |p: [f64; 2]| (p[0].floor() as i64, p[1].floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, &p) in pos.iter().enumerate() {
        grid.entry(key(p)).or_default().push(i);
    }
    let ncx = period.map(|w| w.ceil() as i64);
    let mut out = Vec::new();
    for (i, &p) in pos.iter().enumerate() {
        let (cx, cy) = key(p);
        for ox in -1..=1 {
            for oy in -1..=1 {
                let mut col = cx + ox;
                if let Some(n) = ncx {
                    col = col.rem_euclid(n);
                }
                let Some(list) = grid.get(&(col, cy + oy)) else {
                    continue;
                };
                for &j in list {
                    if j <= i {
                        continue;
                    }
                    let mut dx = p[0] - pos[j][0];
                    if let Some(w) = period {
                        dx -= w * (dx / w).round();
                    }
                    let r = dx.hypot(p[1] - pos[j][1]);
                    if r <= reach {
                        out.push((i, j, r));
                    }
                }
            }
        }
    }
    out.sort_by_key(|a| (a.0, a.1));
    out.dedup_by(|a, b| a.0 == b.0 && a.1 == b.1);
    out
}

/// Everything `generate_column` guarantees about one packing.
fn check_packing(s: &PackingSpec, pos: &[[f64; 2]]) {
    assert_eq!(pos.len(), disc_count(s).unwrap());
    let (x_lo, x_hi) = match s.lateral {
        Lateral::Walls => (0.5, s.width - 0.5),
        Lateral::Periodic => (0.0, s.width),
    };
    for p in pos {
        match s.lateral {
            Lateral::Walls => assert!(p[0] >= x_lo && p[0] <= x_hi, "x = {} outside", p[0]),
            Lateral::Periodic => assert!(p[0] >= x_lo && p[0] < x_hi, "x = {} outside", p[0]),
        }
        assert!(
            p[1] >= 0.5 && p[1] <= s.height - 0.5,
            "y = {} outside",
            p[1]
        );
    }
    let lowest = pos.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    assert_eq!(lowest, 0.5, "the lowest disc must touch the target plane");
    for w in pos.windows(2) {
        assert!(
            (w[0][1], w[0][0]) <= (w[1][1], w[1][0]),
            "not sorted by (y, x)"
        );
    }
    let period = (s.lateral == Lateral::Periodic).then_some(s.width);
    let touching = close_pairs(pos, 1.0 + CONTACT_GAP, period);
    assert!(
        touching.is_empty(),
        "touching pairs: {:?}",
        &touching[..touching.len().min(5)]
    );
}

/// Area of a disc of diameter 1 centred at height 0 that lies below height h.
fn area_below(h: f64) -> f64 {
    let r = 0.5;
    let h = h.clamp(-r, r);
    r * r * (std::f64::consts::FRAC_PI_2 + (h / r).asin()) + h * (r * r - h * h).sqrt()
}

/// Area fraction of discs in each band [k·band, (k+1)·band) of a column of width `width`.
fn band_fractions(pos: &[[f64; 2]], width: f64, height: f64, band: f64) -> Vec<f64> {
    let bands = (height / band).round() as usize;
    let mut area = vec![0.0; bands];
    for p in pos {
        let k0 = (((p[1] - 0.5) / band).floor().max(0.0) as usize).min(bands - 1);
        let k1 = (((p[1] + 0.5) / band).floor() as usize).min(bands - 1);
        for (k, a) in area.iter_mut().enumerate().take(k1 + 1).skip(k0) {
            let (lo, hi) = (k as f64 * band, (k + 1) as f64 * band);
            *a += area_below(hi - p[1]) - area_below(lo - p[1]);
        }
    }
    area.iter().map(|a| a / (width * band)).collect()
}

/// Every 20 D band of a 1000 D column holds area fraction ρ̄ within 2%. The two end bands
/// are compared with what a perfectly uniform packing gives there: centres lie at least D/2
/// from the target and from the top, so the 0.5 D next to each end is only partly covered and
/// an end band holds (20 − 0.5)/20 of the interior fraction (2.5% less); in turn the interior
/// holds ρ̄·H/(H − 1), as N = ρ̄·W·H/(π/4) discs are spread over a height H − 1 of centres.
#[test]
fn tall_column_is_uniform_in_every_20_d_band() {
    for lateral in [Lateral::Walls, Lateral::Periodic] {
        let s = spec(100.0, 1000.0, 0.5, 7, lateral);
        let pos = generate_column(&s).unwrap();
        check_packing(&s, &pos);
        let fractions = band_fractions(&pos, s.width, s.height, 20.0);
        assert_eq!(fractions.len(), 50);
        let interior = s.rel_density * s.height / (s.height - 1.0);
        for (k, f) in fractions.iter().enumerate() {
            let expected = if k == 0 || k == 49 {
                interior * 19.5 / 20.0
            } else {
                s.rel_density
            };
            assert!(
                (f / expected - 1.0).abs() <= 0.02,
                "{lateral:?}: band {k} has area fraction {f}, more than 2% from {expected}"
            );
        }
    }
}

#[test]
fn lattice_memory_is_gone() {
    for (rel_density, relaxation) in [(0.5, Relaxation::EventChain), (0.2, Relaxation::Metropolis)]
    {
        let s = spec(100.0, 1000.0, rel_density, 3, Lateral::Walls);
        let (pos, st) = generate_column_with_stats(&s).unwrap();
        assert_eq!(st.relaxation, relaxation);
        assert!(
            st.order_initial > 0.95,
            "start lattice order {}",
            st.order_initial
        );
        let order = lattice_order(&pos, st.lattice_dx, st.lattice_dy);
        assert!((order - st.order_final).abs() < 1e-9);
        assert!(
            order <= st.order_limit && st.order_limit < 0.03,
            "lattice order {order} above the limit {}",
            st.order_limit
        );
        assert!(
            st.rms_displacement > 0.5 * st.lattice_spacing,
            "rms displacement {} vs spacing {}",
            st.rms_displacement,
            st.lattice_spacing
        );
        // Bond orientation (a measure the generator does not use), over neighbours within
        // 1.2 lattice spacings: the start lattice has |<psi_6>| near 1; a packing that forgot
        // it has |<psi_6>| of order 1/sqrt(N).
        let psi6 = global_psi6(&pos, 1.2 * st.lattice_spacing);
        assert!(psi6 < 0.03, "rho {rel_density}: global psi_6 = {psi6}");
    }
}

/// |mean over discs of (1/n) Σ_neighbours exp(6iθ)| with neighbours closer than `reach`.
fn global_psi6(pos: &[[f64; 2]], reach: f64) -> f64 {
    let mut sum = vec![(0.0, 0.0, 0u32); pos.len()];
    for (i, j, _) in close_pairs(pos, reach, None) {
        let theta = (pos[j][1] - pos[i][1]).atan2(pos[j][0] - pos[i][0]);
        let (s, c) = (6.0 * theta).sin_cos();
        // exp(6i(θ + π)) = exp(6iθ): the same for both ends.
        for k in [i, j] {
            sum[k].0 += c;
            sum[k].1 += s;
            sum[k].2 += 1;
        }
    }
    let (mut re, mut im) = (0.0, 0.0);
    for &(c, s, n) in &sum {
        if n > 0 {
            re += c / n as f64;
            im += s / n as f64;
        }
    }
    re.hypot(im) / pos.len() as f64
}

#[test]
fn discs_have_close_neighbours_like_a_liquid_not_a_lattice() {
    // The start lattice at rho = 0.5 has no pair closer than 1.34 D; a hard-disc liquid at
    // this density has a neighbour within 1.1 D for most discs.
    let s = spec(60.0, 200.0, 0.5, 11, Lateral::Walls);
    let (pos, st) = generate_column_with_stats(&s).unwrap();
    assert!(st.lattice_spacing > 1.3);
    let mut has_close = vec![false; pos.len()];
    for (i, j, _) in close_pairs(&pos, 1.1, None) {
        has_close[i] = true;
        has_close[j] = true;
    }
    let fraction = has_close.iter().filter(|&&c| c).count() as f64 / pos.len() as f64;
    assert!(
        fraction > 0.4,
        "only {fraction} of the discs have a neighbour within 1.1 D"
    );
}

#[test]
fn same_seed_same_packing_other_seed_other_packing() {
    for lateral in [Lateral::Walls, Lateral::Periodic] {
        let a = generate_column(&spec(20.0, 40.0, 0.45, 5, lateral)).unwrap();
        let b = generate_column(&spec(20.0, 40.0, 0.45, 5, lateral)).unwrap();
        let c = generate_column(&spec(20.0, 40.0, 0.45, 6, lateral)).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.len(), c.len());
        let same = a.iter().zip(&c).filter(|(p, q)| p == q).count();
        assert!(same <= 1, "{same} identical positions for different seeds");
    }
}

#[test]
fn periodic_column_uses_the_minimum_image() {
    let s = spec(30.0, 100.0, 0.5, 2, Lateral::Periodic);
    let pos = generate_column(&s).unwrap();
    check_packing(&s, &pos);
    // Discs near both edges exist (nothing keeps them from x = 0 or x = W).
    assert!(pos.iter().any(|p| p[0] < 0.3) && pos.iter().any(|p| p[0] > s.width - 0.3));
}

#[test]
fn densities_up_to_0_55_and_narrow_or_low_columns() {
    let cases = [
        spec(60.0, 100.0, 0.55, 1, Lateral::Walls),
        spec(40.0, 40.0, 0.55, 1, Lateral::Periodic),
        spec(50.0, 80.0, 0.05, 1, Lateral::Walls),
        // Regions too narrow or too low to be made periodic while relaxing.
        spec(2.0, 200.0, 0.3, 1, Lateral::Walls),
        spec(1.0, 50.0, 0.2, 1, Lateral::Walls),
        spec(2.2, 100.0, 0.3, 1, Lateral::Periodic),
        spec(100.0, 3.0, 0.4, 1, Lateral::Walls),
        spec(100.0, 1.0, 0.3, 1, Lateral::Walls),
    ];
    for s in cases {
        let pos = generate_column(&s).unwrap_or_else(|e| panic!("{s:?}: {e}"));
        check_packing(&s, &pos);
    }
}

#[test]
fn bad_specs_are_rejected_with_what_to_change() {
    let message = |s: PackingSpec| generate_column(&s).unwrap_err().to_string();
    let m = message(spec(100.0, 100.0, 0.56, 1, Lateral::Walls));
    assert!(
        m.contains("rel_density = 0.56") && m.contains("(0, 0.55]"),
        "{m}"
    );
    for bad in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let e = generate_column(&spec(100.0, 100.0, bad, 1, Lateral::Walls)).unwrap_err();
        assert!(
            matches!(
                e,
                CaseError::InvalidParameter {
                    name: "rel_density",
                    ..
                }
            ),
            "{e}"
        );
    }
    let m = message(spec(0.5, 100.0, 0.3, 1, Lateral::Walls));
    assert!(
        m.contains("width = 0.5") && m.contains("between 1 and"),
        "{m}"
    );
    let m = message(spec(1.5, 100.0, 0.3, 1, Lateral::Periodic));
    assert!(
        m.contains("width = 1.5") && m.contains("between 2 and"),
        "{m}"
    );
    let m = message(spec(10.0, 0.9, 0.3, 1, Lateral::Walls));
    assert!(m.contains("height = 0.9"), "{m}");
    let m = message(spec(10.0, f64::NAN, 0.3, 1, Lateral::Walls));
    assert!(m.contains("height = NaN"), "{m}");
    let m = message(spec(1.0, 1.0, 0.1, 1, Lateral::Walls));
    assert!(m.contains("0 discs") && m.contains("increase"), "{m}");
    let m = message(spec(1e6, 1e6, 0.5, 1, Lateral::Walls));
    assert!(m.contains("more than the limit"), "{m}");
    // Three discs with centres in a 1 D square cannot all be more than 1 D apart.
    let e = generate_column(&spec(2.0, 2.0, 0.55, 1, Lateral::Walls)).unwrap_err();
    assert!(
        matches!(e, CaseError::PackingInfeasible { count: 3, .. }),
        "{e}"
    );
    assert!(e
        .to_string()
        .contains("lower rel_density or enlarge the column"));
}
