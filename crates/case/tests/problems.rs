//! The problems of docs/physics.md §4 at quick scale (docs/physics.md §8), against what the paper reports (docs/physics.md §7) and
//! against conservation of momentum.
//!
//! Problem B: ρ̄ = 0.2, v̄0 = 0.304, W = 50 D, H = 100 D (1273 discs), frictionless side walls
//! (docs/physics.md §4: the walls then take no x2 momentum), run to steady state or t̂ = 3. Problem C:
//! ρ̄ = 0.4, W = H = 60 D (1833 discs). Each run takes about a second (2 cores).

use case::setup::generate_positions;
use case::spec::{EndFile, HeightFile, Sides, TargetKindFile};
use case::{Case, CaseFile, Run, Summary};
use std::time::Instant;

/// A finite column at v̄0 = 0.304 with a free target of mass ratio `mbar` (fixed for `None`),
/// ending at steady state, at the latest at t̂ = 3.
fn column(w: f64, h: f64, rho: f64, mbar: Option<f64>, sides: Sides, wall_mu: f64) -> CaseFile {
    let mut f = CaseFile::default();
    f.column.relative_density = rho;
    f.column.normalised_velocity = Some(0.304);
    f.column.width = w;
    f.column.height = Some(HeightFile::Diameters(h));
    f.column.sides = sides;
    f.side_walls.friction = wall_mu;
    if let Some(m) = mbar {
        f.target.kind = TargetKindFile::Free;
        f.target.mass_ratio = Some(m);
    }
    f.run.end = EndFile::Steady;
    f.run.end_t_hat = Some(3.0);
    f.run.output_interval_t_bar = 2.0;
    f
}

/// Problem B at quick scale (module docs).
fn problem_b(mbar: Option<f64>) -> Case {
    column(50.0, 100.0, 0.2, mbar, Sides::Walls, 0.0)
        .validate()
        .unwrap()
}

/// Run to the end from `positions` [m] (the generated column when `None`).
fn run(c: Case, positions: Option<Vec<[f64; 2]>>) -> (Run, Summary) {
    let pos = positions.unwrap_or_else(|| generate_positions(&c).unwrap());
    let t = Instant::now();
    let mut r = Run::new(c, &pos).unwrap();
    while !r.advance(100_000).unwrap() {}
    let s = r.summary(t.elapsed().as_secs_f64());
    (r, s)
}

fn describe(label: &str, r: &Run, s: &Summary) {
    let t_hat_end = r.rows.last().and_then(|row| row.t_hat).unwrap_or(f64::NAN);
    eprintln!(
        "{label}: N = {}, {} steps to t̂ = {t_hat_end:.2} in {:.2} s; Ī_t^ss = {:.4}, t̂_ss = {:.3}, \
         v_t/v0 = {:.4}, Ī_R^ss = {:.4}, Ī_b^ss = {:.4}",
        s.n_particles,
        s.steps,
        s.wall_seconds,
        s.It_ss_over_I0.unwrap(),
        s.t_hat_ss.unwrap(),
        s.target_final_velocity_over_v0,
        s.IR_ss_over_I0.unwrap(),
        s.Ib_ss_over_I0.unwrap()
    );
}

#[test]
fn problem_b_light_target_ends_near_half_v0_and_momentum_rises_with_mass_ratio() {
    let mut it = vec![];
    let mut plastic = vec![];
    for mbar in [Some(1.0), Some(4.0), Some(16.0), None] {
        let (r, s) = run(problem_b(mbar), None);
        describe(&format!("problem B, M̄ = {mbar:?}"), &r, &s);
        let iss = s.It_ss_over_I0.unwrap();
        let (ir, ib) = (s.IR_ss_over_I0.unwrap(), s.Ib_ss_over_I0.unwrap());
        if let Some(m) = mbar {
            // The target's final momentum is the impulse it received (docs/physics.md §5).
            let mt = s.Mt.unwrap();
            let vt = iss * s.I0.unwrap() / mt;
            assert!((vt / (s.target_final_velocity_over_v0 * r.case.v0) - 1.0).abs() < 1e-9);
            // Momentum conservation bounds a finished impact from below by the plastic
            // collision, Eq. 22: sand behind the target cannot move towards it faster than it,
            // so I_0 ≤ I_t + I_R ≤ (M_t + M_s)v_t. (1% for M_s = N m_p/(W b) ≠ ρ̄ρ_sH.)
            let eq22 = m / (1.0 + m);
            assert!(iss > 0.99 * eq22, "M̄ = {m}: Ī_t^ss = {iss} < Eq. 22 {eq22}");
            // Below Eq. 20 with the particles' e = 0.8 (P6: e_eff < e).
            assert!(iss < eq22 * 1.8, "M̄ = {m}: Ī_t^ss = {iss}");
            plastic.push((eq22, iss));
        }
        if mbar == Some(1.0) {
            // P5: the target ends near 0.5 v0 (within 10%).
            let v = s.target_final_velocity_over_v0;
            assert!((v / 0.5 - 1.0).abs() < 0.1, "M̄ = 1: v_t/v0 = {v}");
            // P8: a light target gets no bounce-back, I_t + I_R ≈ I_0.
            assert!(ib.abs() < 0.02, "M̄ = 1: Ī_b^ss = {ib}");
        }
        if mbar == Some(16.0) || mbar.is_none() {
            // P8: a heavy target: I_R ≈ 0 and I_t > I_0.
            assert!(
                ir < 0.02 && iss > 1.0,
                "M̄ = {mbar:?}: Ī_R = {ir}, Ī_t = {iss}"
            );
        }
        it.push(iss);
    }
    // P6: Ī_t^ss rises with M̄, towards the fixed target's value.
    assert!(
        it.windows(2).all(|p| p[1] > p[0] + 0.02),
        "Ī_t^ss for M̄ = 1, 4, 16, ∞: {it:?}"
    );
    // P6: Eq. 20 fits with 0 ≤ e_eff ≤ 0.35 (least squares in e_eff over M̄ = 1, 4, 16).
    let (num, den) = plastic
        .iter()
        .fold((0.0, 0.0), |(n, d), &(a, i)| (n + a * (i - a), d + a * a));
    let e_eff = num / den;
    eprintln!("Eq. 20 fit over M̄ = 1, 4, 16: e_eff = {e_eff:.4}");
    assert!((0.0..=0.35).contains(&e_eff), "e_eff = {e_eff}");
}

/// Vertical chains of discs at spacing `sx` across and `sy` along, with the column's ρ̄ and H:
/// every contact is exactly along x2 (dx = 0 in floating point), so the motion is one-
/// dimensional and not chaotic.
fn chains(c: &Case, sx: f64) -> Vec<[f64; 2]> {
    let d = c.diameter;
    let h = match c.height {
        case::spec::Height::Finite(h) => h,
        _ => unreachable!(),
    };
    let sy = std::f64::consts::FRAC_PI_4 / (c.rel_density * sx);
    let (nx, ny) = (
        (c.width / (sx * d)).round() as usize,
        (h / (sy * d)).round() as usize,
    );
    let mut pos = vec![];
    for j in 0..ny {
        for i in 0..nx {
            pos.push([(i as f64 + 0.5) * sx * d, (0.5 + j as f64 * sy) * d]);
        }
    }
    pos
}

/// Largest |ΔĪ_t| between two runs over the output rows with t̂ ≤ `upto`.
fn max_diff(a: &Run, b: &Run, upto: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for (x, y) in a.rows.iter().zip(&b.rows) {
        assert_eq!(x.t, y.t);
        if x.t_hat.unwrap() <= upto {
            worst = worst.max((x.it_over_i0.unwrap() - y.it_over_i0.unwrap()).abs());
        }
    }
    worst
}

#[test]
fn a_free_target_of_huge_mass_reproduces_the_fixed_target() {
    // Ordered column: the motion is deterministic and 1D, and M̄ = 1e6 differs from a fixed
    // target by the target's speed, ~1e-6 v0. Within 0.5% of I_0 at every output time.
    let (free, fixed) = (problem_b(Some(1e6)), problem_b(None));
    let pos = chains(&free, 2.0);
    let (a, sa) = run(free, Some(pos.clone()));
    let (b, sb) = run(fixed, Some(pos));
    let d = max_diff(&a, &b, f64::INFINITY);
    eprintln!(
        "chains, {} discs: Ī_t^ss = {:.6} (M̄ = 1e6) vs {:.6} (fixed), max |ΔĪ_t(t)| = {d:.2e}",
        sa.n_particles,
        sa.It_ss_over_I0.unwrap(),
        sb.It_ss_over_I0.unwrap()
    );
    assert!(sb.It_ss_over_I0.unwrap() > 1.0, "the chains must bounce");
    assert!(d < 5e-3);
    // The random column. The 1e-6 perturbation grows by ~100× per 0.06 t̂ (measured: 3e-9 of I_0
    // at t̂ = 0.06, 2e-7 at 0.12, 3e-5 at 0.18), so the runs agree closely only through the
    // first part of the transient; after t̂ ≈ 0.3 the discs' trajectories are decorrelated and
    // Ī_t(t) differs by the fluctuation of a 50 D wide column: up to 1.0% of I_0 here (1.0–1.3%
    // for three geometries tried), largest where Ī_t(t) is steepest, and the final Ī_t^ss by
    // 0.03% here (0.03–0.9% for the three). The bounds below are those, with a margin.
    let (a, sa) = run(problem_b(Some(1e6)), None);
    let (b, sb) = run(problem_b(None), None);
    describe("problem B, M̄ = 1e6", &a, &sa);
    let (early, all) = (max_diff(&a, &b, 0.15), max_diff(&a, &b, f64::INFINITY));
    let dss = sa.It_ss_over_I0.unwrap() / sb.It_ss_over_I0.unwrap() - 1.0;
    eprintln!(
        "random column: max |ΔĪ_t| = {early:.2e} for t̂ ≤ 0.15, {all:.2e} overall; Ī_t^ss differs \
         by {:+.3}%",
        dss * 100.0
    );
    assert!(early < 1e-5);
    assert!(all < 0.02);
    assert!(dss.abs() < 0.01);
}

#[test]
fn sand_and_target_momentum_is_conserved_to_round_off_in_problem_b() {
    // Along −x2: sand + target + side walls = I_0 at every step. Frictionless walls take no x2
    // momentum at all; frictional ones take `impulses.side`.
    for (mbar, mu) in [(1.0, 0.0), (4.0, 0.0), (4.0, 0.7)] {
        let mut f = column(50.0, 100.0, 0.2, Some(mbar), Sides::Walls, mu);
        f.run.end_t_hat = Some(1.5);
        let c = f.validate().unwrap();
        let pos = generate_positions(&c).unwrap();
        let mut r = Run::new(c, &pos).unwrap();
        let p0 = -r.world.momentum().y;
        let (mut worst, mut worst_record): (f64, f64) = (0.0, 0.0);
        loop {
            let done = r.advance(10).unwrap();
            let w = &r.world;
            let sand = -w.momentum().y;
            let target = -w.target.momentum();
            if mu == 0.0 {
                assert_eq!(w.impulses.side, 0.0);
            }
            worst = worst.max((sand + target + w.impulses.side - p0).abs());
            // The impulse record is the target's momentum.
            worst_record = worst_record.max((w.impulses.target - target).abs());
            if done {
                break;
            }
        }
        let w = &r.world;
        eprintln!(
            "M̄ = {mbar}, μ_wall = {mu}: {} steps, max |ΔP|/I_0 = {:.1e}, impulse record \
             {:.1e}; side walls took {:.4} I_0, target {:.4} I_0",
            w.step,
            worst / p0,
            worst_record / p0,
            w.impulses.side / p0,
            w.impulses.target / p0
        );
        assert!(worst < 1e-12 * p0, "M̄ = {mbar}, μ = {mu}: {worst:e}");
        assert!(worst_record < 1e-12 * p0);
        assert!(
            w.impulses.target > 0.5 * p0,
            "the impact must have happened"
        );
        if mu > 0.0 {
            assert!(
                w.impulses.side > 1e-3 * p0,
                "frictional walls must take momentum"
            );
        }
        // The rows report the same balance per unit area.
        let row = r.rows.last().unwrap();
        let i0 = r.i0().unwrap();
        let side = w.impulses.side / (r.case.width * r.case.thickness);
        assert!((row.sand_momentum + row.it + side - i0).abs() < 1e-12 * i0);
    }
}

#[test]
fn open_sides_let_the_sand_spread_and_transfer_less_than_walls() {
    // Problem C, H/W = 1, ρ̄ = 0.4 (P12: between no bounce, ≈ 1, and the constrained value).
    let mut it = vec![];
    for (sides, mu) in [(Sides::Open, 0.7), (Sides::Walls, 0.7), (Sides::Walls, 0.0)] {
        let c = column(60.0, 60.0, 0.4, None, sides, mu).validate().unwrap();
        let width = c.width;
        let (r, s) = run(c, None);
        describe(
            &format!("W = H = 60 D, ρ̄ = 0.4, {sides:?}, μ_wall = {mu}"),
            &r,
            &s,
        );
        let p = r.world.synced_particles().expect("positions current");
        let xs = &p.x[..p.n_local];
        let (lo, hi) = xs
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        let outside = xs.iter().filter(|&&x| x < 0.0 || x > width).count();
        eprintln!(
            "  x1 range [{:.1}, {:.1}] D, {outside} discs outside [0, W]",
            lo / r.case.diameter,
            hi / r.case.diameter
        );
        if sides == Sides::Open {
            assert!(outside > 0, "no disc left the original width");
        } else {
            assert_eq!(outside, 0);
        }
        it.push(s.It_ss_over_I0.unwrap());
    }
    let (open, walls, smooth) = (it[0], it[1], it[2]);
    assert!(
        open > 0.9 && open < walls && open < smooth,
        "Ī_t^ss open {open}, walls {walls}, frictionless walls {smooth}"
    );
}
