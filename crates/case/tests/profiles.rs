//! Strip velocity profiles ⟨v2⟩(x2) and the shock width (docs/physics.md §5, paper §3.3).

use case::profile::{shock_width, strip_profile, Strip, STRIP_D};
use case::setup::{build_world, generate_positions};
use case::spec::HeightFile;
use case::{Case, CaseFile, Run};

/// A finite column at rest relative to its own motion (all discs at −v0 ê2).
fn column(velocity: Option<f64>) -> Case {
    let mut f = CaseFile::default();
    f.column.relative_density = 0.2;
    f.column.width = 50.0;
    f.column.height = Some(HeightFile::Diameters(100.0));
    match velocity {
        Some(v) => f.column.velocity = Some(v),
        None => f.column.normalised_velocity = Some(0.304),
    }
    f.run.end_t_bar = 10.0;
    f.run.profile_times_t_bar = vec![0.0, 10.0];
    f.validate().unwrap()
}

#[test]
fn a_uniform_column_before_impact_reads_minus_one_in_every_strip() {
    // v0 = 500 m/s and the paper's v̄0 = 0.304 (v0 = 0.304·sqrt(K_n/(ρ_s b)), not a round number).
    for v in [Some(500.0), None] {
        let c = column(v);
        let pos = generate_positions(&c).unwrap();
        let n = pos.len();
        let r = Run::new(c, &pos).unwrap();
        // The profile due at t̄ = 0 is taken before the first step.
        let prof = &r.profiles[0];
        assert_eq!(prof.t_bar, 0.0);
        let (h, d) = (STRIP_D, r.case.diameter);
        let k_of = |y: f64| (y / d / h).floor() as usize;
        let k_lo = pos.iter().map(|p| k_of(p[1])).min().unwrap();
        let k_hi = pos.iter().map(|p| k_of(p[1])).max().unwrap();
        // The lowest centre sits at x2 = 0.5 D, so the strip [0, 0.5 D) is empty; above it
        // ρ̄ = 0.2 across 50 D puts ~6 discs in a strip and none is empty: the strips run without
        // a gap up to the top disc, at the mid-points (k + ½)·0.5 D.
        assert_eq!(k_lo, 1);
        assert_eq!(prof.strips.len(), k_hi - k_lo + 1);
        let mut count = 0;
        for (s, k) in prof.strips.iter().zip(k_lo..) {
            assert_eq!(s.v2_over_v0, -1.0, "strip {k} at {} D", s.x2_over_d);
            assert!((s.x2_over_d - (k as f64 + 0.5) * h).abs() < 1e-12);
            assert!(s.count > 0);
            count += s.count as usize;
        }
        assert_eq!(count, n, "every disc is in exactly one strip");
        assert_eq!(shock_width(&prof.strips), None, "no shock before impact");
    }
}

/// ⟨v2⟩/v0 of a shock of width parameter `l` centred at `x0` (in D): −1 far above (incoming
/// sand), 0 below (sand at rest on the target).
fn tanh_shock(x: f64, x0: f64, l: f64) -> f64 {
    -0.5 * (1.0 + ((x - x0) / l).tanh())
}

/// The −0.85…−0.15 width of [`tanh_shock`]: 2·l·atanh(0.7).
fn tanh_width(l: f64) -> f64 {
    2.0 * l * 0.7f64.atanh()
}

#[test]
fn the_shock_width_of_a_tanh_profile_is_recovered_within_one_strip() {
    for l in [0.25, 0.5, 1.0, 2.0, 5.0, 10.0] {
        for x0 in [20.0, 33.37, 41.9] {
            let strips: Vec<Strip> = (0..200)
                .map(|k| {
                    let x = (k as f64 + 0.5) * STRIP_D;
                    Strip {
                        x2_over_d: x,
                        v2_over_v0: tanh_shock(x, x0, l),
                        count: 5,
                    }
                })
                .collect();
            let w = shock_width(&strips).unwrap();
            let exact = tanh_width(l);
            assert!(
                (w - exact).abs() <= STRIP_D,
                "L = {l} D, x0 = {x0} D: w = {w} D, exact {exact} D"
            );
            // Linear interpolation between mid-points: exact to a fraction of a strip once the
            // shock spans a few strips.
            if l >= 2.0 {
                assert!(
                    (w / exact - 1.0).abs() < 0.01,
                    "L = {l}: w = {w}, exact {exact}"
                );
            }
        }
    }
}

#[test]
fn a_shock_painted_on_a_column_is_recovered_through_strip_profile() {
    // The discs of a random column get the tanh velocity of their own height; binning them into
    // strips and reading the width back gives 2·L·atanh(0.7) within one strip.
    let c = column(Some(500.0));
    let pos = generate_positions(&c).unwrap();
    let mut w = build_world(&c, &pos).unwrap();
    let d = c.diameter;
    for (l, x0) in [(1.0, 37.3), (3.0, 50.0), (6.0, 61.1)] {
        let p = w.particles_mut();
        for i in 0..p.n_local {
            p.vy[i] = c.v0 * tanh_shock(p.y[i] / d, x0, l);
        }
        let prof = strip_profile(&mut w, c.v0, 0.0);
        let width = shock_width(&prof.strips).unwrap();
        assert!(
            (width - tanh_width(l)).abs() <= STRIP_D,
            "L = {l} D: w = {width} D, exact {} D",
            tanh_width(l)
        );
    }
}

#[test]
fn profiles_without_a_complete_shock_have_no_width() {
    let strip = |k: usize, v: f64| Strip {
        x2_over_d: (k as f64 + 0.5) * STRIP_D,
        v2_over_v0: v,
        count: 1,
    };
    // All incoming, all at rest, empty, and a profile that never reaches −0.85.
    let all_moving: Vec<Strip> = (0..50).map(|k| strip(k, -1.0)).collect();
    let all_rest: Vec<Strip> = (0..50).map(|k| strip(k, 0.0)).collect();
    let weak: Vec<Strip> = (0..50)
        .map(|k| strip(k, 0.5 * tanh_shock(k as f64 * STRIP_D, 10.0, 1.0)))
        .collect();
    for s in [&all_moving, &all_rest, &vec![], &weak] {
        assert_eq!(shock_width(s), None);
    }
}

/// Steady shock width w/D of problem A at quick scale (W = 30 D, frictionless walls, t̄ ≤ 200,
/// the 11 profiles in 100 ≤ t̄ ≤ 200 averaged in the front's frame) with restitution `e` for
/// every contact.
fn steady_shock_width(e: f64) -> f64 {
    let mut f = CaseFile::default();
    f.column.relative_density = 0.2;
    f.column.normalised_velocity = Some(0.304);
    f.column.width = 30.0;
    f.side_walls.friction = 0.0;
    f.particles.restitution = e;
    f.side_walls.restitution = e;
    f.target.restitution = e;
    f.run.end_t_bar = 200.0;
    f.run.steady_window_t_bar = [100.0, 200.0];
    f.run.profile_times_t_bar = (1..=20).map(|k| 10.0 * k as f64).collect();
    let c = f.validate().unwrap();
    let pos = generate_positions(&c).unwrap();
    let mut r = Run::new(c, &pos).unwrap();
    while !r.advance(100_000).unwrap() {}
    let s = r.summary(0.0);
    let w = s.shock_width_over_D.unwrap();
    eprintln!(
        "problem A, e = {e}, W = 30 D, {} discs: steady w = {w:.2} ± {:.2} D, p̄_ss(100–200) = {:.3}",
        s.n_particles,
        s.shock_width_se_over_D.unwrap(),
        s.p_bar_ss.unwrap()
    );
    w
}

#[test]
fn the_steady_shock_narrows_as_the_collisions_become_more_plastic() {
    // P4 (Figs. 7, 8a): w falls with e, to about 1 D for e ≤ 0.5, and is at most about 10 D.
    // Measured at this scale, the 11 profiles averaged in the front's frame: 1.63 ± 0.16 D for
    // e = 0.5, 4.45 ± 0.45 D for e = 0.99 (the mean of the single-profile widths, reported
    // before, gave 1.96 D and 3.82 D). e = 0.99 at v̄0 = 0.304 also
    // checks that the run's overlap guard leaves room for the 0.42 D its disc pairs reach.
    let (plastic, elastic) = (steady_shock_width(0.5), steady_shock_width(0.99));
    assert!(plastic > 0.5 && plastic < 3.0, "e = 0.5: w = {plastic} D");
    assert!(
        elastic > 1.5 * plastic,
        "e = 0.99: w = {elastic} D, e = 0.5: {plastic} D"
    );
    assert!(elastic < 10.0, "e = 0.99: w = {elastic} D");
}

#[test]
fn default_profile_times_cover_the_steady_window_every_few_t_bar() {
    use case::spec::default_profile_times;
    // The demo: four before the window, then every 5 t̄ from 300 to 600 (60 intervals).
    let t = default_profile_times(600.0, [300.0, 600.0]);
    assert_eq!(&t[..5], &[60.0, 120.0, 180.0, 240.0, 300.0]);
    assert_eq!(t.len(), 4 + 61);
    assert!(t[4..].windows(2).all(|p| (p[1] - p[0] - 5.0).abs() < 1e-9));
    assert_eq!(*t.last().unwrap(), 600.0);
    // The paper's window 2000–4000: 60 intervals of 33.3 t̄, the end exactly.
    let t = default_profile_times(4000.0, [2000.0, 4000.0]);
    assert_eq!(t.len(), 65);
    assert!((t[5] - 2033.333333).abs() < 1e-5, "{}", t[5]);
    assert_eq!(*t.last().unwrap(), 4000.0);
    // A window cut by the end of the run, and a short one: never closer than 5 t̄.
    let t = default_profile_times(450.0, [300.0, 600.0]);
    assert_eq!(t.len(), 4 + 31);
    assert_eq!(*t.last().unwrap(), 450.0);
    assert_eq!(
        &default_profile_times(200.0, [100.0, 112.0])[4..],
        &[100.0, 106.0, 112.0]
    );
    // A window from t̄ = 0 has nothing before it.
    assert_eq!(default_profile_times(100.0, [0.0, 100.0])[0], 0.0);
    // A run that ends before its window: k/10 of the end, as before.
    let t = default_profile_times(150.0, [2000.0, 4000.0]);
    assert_eq!(t, (1..=10).map(|k| 15.0 * k as f64).collect::<Vec<_>>());
    // And through validation: an empty `profile_times_t_bar` is resolved to them.
    let mut f = CaseFile::default();
    f.run.end_t_bar = 600.0;
    f.run.steady_window_t_bar = [300.0, 600.0];
    let c = f.validate().unwrap();
    assert_eq!(c.profile_times.len(), 65);
    assert_eq!(c.file.run.profile_times_t_bar[4], 300.0);
}
