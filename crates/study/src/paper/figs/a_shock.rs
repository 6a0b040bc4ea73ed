//! Problem A, the shock in the column: Fig. 7 (strip profiles ⟨v2⟩(x2) at three times, P4)
//! and Figs. 8a–c (the steady shock width against e, ρ̄ and v̄0, P4).

use super::common::{asymptote, fig, line, markers, one, INF};
use crate::paper::claims::{g, spearman, Claim};
use crate::paper::data::{name_at, xy, Rec, Select};
use crate::paper::{Ctx, FigOut};
use anyhow::{bail, Result};
use case::profile::Strip;
use case::shock::averaged_shock_width;
use viz::LegendPosition;

/// Profiles of a run: (t̄, strips) nearest to each requested time.
fn profiles_at(r: &Rec, times: &[f64]) -> Result<Vec<(f64, Vec<Strip>)>> {
    let all = all_profiles(r)?;
    Ok(times
        .iter()
        .filter_map(|&tt| {
            all.iter()
                .min_by(|a, b| (a.0 - tt).abs().total_cmp(&(b.0 - tt).abs()))
                .cloned()
        })
        .collect())
}

/// Every profile of a run, (t̄, strips), in time order.
fn all_profiles(r: &Rec) -> Result<Vec<(f64, Vec<Strip>)>> {
    let csv = r.profiles()?;
    let (Some(t), Some(x), Some(v), Some(c)) = (
        csv.numbers("t_bar"),
        csv.numbers("x2_over_D"),
        csv.numbers("v2_over_v0"),
        csv.numbers("count"),
    ) else {
        bail!("profiles.csv lacks its columns");
    };
    let mut all: Vec<(f64, Vec<Strip>)> = vec![];
    for k in 0..t.len() {
        let strip = Strip {
            x2_over_d: x[k],
            v2_over_v0: v[k],
            count: c[k] as u32,
        };
        match all.last_mut() {
            Some(last) if last.0 == t[k] => last.1.push(strip),
            _ => all.push((t[k], vec![strip])),
        }
    }
    Ok(all)
}

pub fn fig_7(ctx: &mut Ctx) -> Result<FigOut> {
    let z = ctx.z.clone();
    let d = ctx.runs(&z.shock_sweep("e"))?;
    let caption = z.a_caption(z.w_end, z.w_window);
    let short = z.short("Aw");
    let r = Rec::all(&d).with("column.normalised_velocity", 0.304);
    let e_lo = z
        .a_e
        .iter()
        .copied()
        .filter(|&e| e <= 0.5)
        .fold(f64::NAN, f64::max);
    let hi = one(&r.with("particles.restitution", 0.99), "e = 0.99")?;
    let lo = one(&r.with("particles.restitution", e_lo), "e ≤ 0.5")?;
    let mut files = vec![];
    let mut widths = vec![];
    for (name, rec, e) in [("fig7a.png", hi, 0.99), ("fig7b.png", lo, e_lo)] {
        let sub = if e == 0.99 { "a" } else { "b" };
        let mut f = fig(
            &format!("Fig. 7{sub}: ⟨v2⟩/v0 against x2/D, e = {e}"),
            "x2/D",
            "⟨v2⟩/v0",
            &short,
        );
        f.legend = LegendPosition::LowerRight;
        let profs = profiles_at(&rec, &z.fig7_times)?;
        // Show up to 1.5× the highest position where the sand has been slowed (⟨v2⟩/v0 > −0.85).
        let mut front: f64 = 0.0;
        for (i, (t, strips)) in profs.iter().enumerate() {
            let pts: Vec<(f64, f64)> = strips.iter().map(|s| (s.x2_over_d, s.v2_over_v0)).collect();
            front = front.max(
                pts.iter()
                    .filter(|p| p.1 > -0.85)
                    .map(|p| p.0)
                    .fold(0.0, f64::max),
            );
            f.series.push(line(format!("t̄ = {}", g(*t)), pts, i, 2));
        }
        // The width of each half of the steady window, each from its profiles averaged in the
        // front's frame (docs/physics.md §5.3): single profiles hold 3–6 discs per strip at
        // W = 50 D, too few to read a width off one.
        let [a, b] = z.w_window;
        let mid = 0.5 * (a + b);
        let all = all_profiles(&rec)?;
        let ws: Vec<f64> = [(a, mid), (mid, b)]
            .iter()
            .map(|&(lo, hi)| {
                averaged_shock_width(
                    all.iter()
                        .filter(|(t, _)| *t >= lo && (*t < hi || hi == b))
                        .map(|(_, s)| s.as_slice()),
                )
                .unwrap_or(f64::NAN)
            })
            .collect();
        widths.push((e, rec.num("shock_width_over_D"), ws));
        let xm = (front * 1.5).max(10.0);
        f.x_range = Some((0.0, xm));
        for (lvl, k) in [(-0.85, 6), (-0.15, 7)] {
            f.series
                .push(asymptote(format!("⟨v2⟩/v0 = {lvl}"), lvl, 0.0, xm, k));
        }
        files.push(ctx.png("7", name, &f)?);
    }
    let (w_hi, w_lo) = (widths[0].1, widths[1].1);
    // Larger over smaller of the two halves' widths (NaN when one has none).
    let spread = |ws: &[f64]| {
        if ws.iter().all(|w| w.is_finite() && *w > 0.0) {
            let (mn, mx) = ws
                .iter()
                .fold((INF, 0.0f64), |(a, b), &w| (a.min(w), b.max(w)));
            mx / mn
        } else {
            f64::NAN
        }
    };
    let s_hi = spread(&widths[0].2);
    let s_lo = spread(&widths[1].2);
    let claims = vec![
        Claim::new(
            "P4",
            format!("steady shock width, e = 0.99 against e = {e_lo}"),
            format!("w = {} D vs {} D", g(w_hi), g(w_lo)),
            "w is greater for e = 0.99 than for e = 0.5",
            "w(0.99) > w(0.5)",
            (w_hi.is_finite() && w_lo.is_finite()).then_some(w_hi > w_lo),
        )
        .because("the paper compares two widths, a direction without a size"),
        Claim::new(
            "P4",
            format!("shock width at e = {e_lo}"),
            format!("{} D", g(w_lo)),
            "on the order of a particle diameter for e ≤ 0.5",
            "w ≤ 2 D",
            w_lo.is_finite().then_some(w_lo <= 2.0),
        )
        .because("the paper's \"on the order of a particle diameter\", doubled: the profiles' strips are 0.5 D wide and the −0.85/−0.15 crossings are read between strips"),
        Claim::new(
            "P4",
            "the shock keeps a steady width: larger/smaller of the widths of the window's two halves (each from its profiles averaged in the front's frame)",
            format!("e = 0.99: {}, e = {e_lo}: {}", g(s_hi), g(s_lo)),
            "the width remains approximately constant",
            "ratio ≤ 1.5 for both",
            (s_hi.is_finite() && s_lo.is_finite()).then_some(s_hi <= 1.5 && s_lo <= 1.5),
        )
        .because("the paper's \"approximately constant\": a drift of the width by half between the halves would be a growing shock, not a steady one"),
    ];
    Ok(FigOut::new(
        "strip profiles ⟨v2⟩(x2) at three times, e = 0.99 and e = 0.5",
        format!("{caption}; profiles at t̄ = {:?}", z.fig7_times),
        files,
        claims,
    ))
}

pub fn fig_8(ctx: &mut Ctx, id: &str) -> Result<FigOut> {
    let (axis, key, xl, title, trend) = match id {
        "8a" => ("e", "particles.restitution", "e", "w/D against e", 1.0),
        "8b" => ("rho", "column.relative_density", "ρ̄", "w/D against ρ̄", -1.0),
        _ => (
            "v",
            "column.normalised_velocity",
            "v̄0",
            "w/D against v̄0",
            -1.0,
        ),
    };
    let z = ctx.z.clone();
    let d = ctx.runs(&z.shock_sweep(axis))?;
    let caption = z.a_caption(z.w_end, z.w_window);
    let short = z.short("Aw");
    let mut r = Rec::all(&d).model("dem");
    if id != "8c" {
        r = r.with("column.normalised_velocity", 0.304);
    }
    let pts = xy(&r, |x| x.num(key), |x| x.num("shock_width_over_D"));
    let mut f = fig(&format!("Fig. {id}: {title}"), xl, "w/D", &short);
    f.series.push(markers("DEM", pts.clone(), 0));
    f.y_range = Some((0.0, pts.iter().map(|p| p.1).fold(2.0, f64::max) * 1.15));
    let files = vec![ctx.png(id, &format!("fig{id}.png"), &f)?];
    let rho = spearman(&pts);
    // A run without a width leaves the largest unknown (not the largest of the others).
    // xy leaves out a run without a finite width; such a run leaves the maxima unknown.
    let complete = pts.len() == r.len();
    let (wmax, wmax_at) = if complete {
        largest(&pts, |_| true)
    } else {
        (f64::NAN, f64::NAN)
    };
    let wmax_run = name_at(&r, key, wmax_at);
    let direction = if trend > 0.0 {
        "decreases as e decreases"
    } else {
        "decreases as it increases"
    };
    let mut claims = vec![
        Claim::new(
            "P4",
            format!(
                "trend of w with {xl}: Spearman rank correlation over {} runs",
                pts.len()
            ),
            format!(
                "{} (w from {} to {} D)",
                g(rho),
                g(pts.first().map_or(f64::NAN, |p| p.1)),
                g(pts.last().map_or(f64::NAN, |p| p.1))
            ),
            format!("w {direction}"),
            if trend > 0.0 {
                "ρ_s ≥ 0.8"
            } else {
                "ρ_s ≤ −0.8"
            },
            rho.is_finite().then_some(rho * trend >= 0.8),
        )
        .because("a monotone trend read through noise: |ρ_s| ≥ 0.8 lets neighbouring runs swap (two of four pairs at 5 runs, three of five at 6) but not a reversed half; the widths' standard errors, about 0.1 D, are comparable with the steps between neighbours"),
        Claim::new(
            "P4",
            "largest shock width",
            format!("{} D", g(wmax)),
            "at most ≈ 10 D",
            "≤ 12 D",
            wmax.is_finite().then_some(wmax <= 12.0),
        )
        .by(wmax_run)
        .because("the paper's \"at most ≈ 10 D\", with 20% for its \"≈\" (the estimator's standard error is about 0.1 D)"),
    ];
    if id == "8a" {
        let (m, m_at) = if complete {
            largest(&pts, |e| e <= 0.5)
        } else {
            (f64::NAN, f64::NAN)
        };
        claims.push(
            Claim::new(
                "P4",
                "largest w for e ≤ 0.5",
                format!("{} D", g(m)),
                "≈ 1 D for e ≤ 0.5",
                "≤ 2 D",
                m.is_finite().then_some(m <= 2.0),
            )
            .because("the paper's \"≈ 1 D\", doubled: the profiles' strips are 0.5 D wide and the −0.85/−0.15 crossings are read between strips")
            .by(name_at(&r, key, m_at)),
        );
    }
    Ok(FigOut::new(
        format!("steady shock width, {title}"),
        caption,
        files,
        claims,
    ))
}

/// The largest w over the points whose x passes `keep`, and its x: (NaN, NaN) when there is
/// none or one of them is not finite (a run without a width leaves the largest unknown, not
/// the largest of the others).
fn largest(pts: &[(f64, f64)], keep: impl Fn(f64) -> bool) -> (f64, f64) {
    let mut best = (f64::NAN, f64::NAN);
    for &(x, w) in pts.iter().filter(|p| keep(p.0)) {
        if !w.is_finite() {
            return (f64::NAN, f64::NAN);
        }
        if best.0.is_nan() || w > best.0 {
            best = (w, x);
        }
    }
    best
}
