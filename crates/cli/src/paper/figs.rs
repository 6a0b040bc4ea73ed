//! The figures: which runs, how they are drawn, and the checks of the claims they bear on.
//!
//! Conventions: DEM runs are markers (or thin lines for time histories), foam FE runs solid
//! lines, foam analytic runs (Eq. 15, the plastic-collision ODE, Eqs. 22–23) dashed lines; one
//! colour per value of the curve parameter. M̄ is plotted as log₁₀ M̄ and M̄ → ∞ (the fixed
//! target) as a dotted asymptote. Tolerances are stated with every check.

use super::claims::{all, g, pct, rel, slope, spearman, Claim};
use super::data::{columns, window_mean, xy, Rec, Select};
use super::{Ctx, FigOut};
use crate::sweep::fit::{fit_e_eff, share};
use anyhow::{bail, Result};
use case::profile::{shock_width, Strip};
use viz::plot::PALETTE;
use viz::{Figure, LegendPosition, Marker, Series, Style};

const INF: f64 = f64::INFINITY;

fn colour(i: usize) -> [u8; 3] {
    PALETTE[i % PALETTE.len()]
}

fn markers(label: impl Into<String>, pts: Vec<(f64, f64)>, i: usize) -> Series {
    Series {
        label: label.into(),
        points: pts,
        style: Style::Markers {
            shape: [
                Marker::Circle,
                Marker::Square,
                Marker::Triangle,
                Marker::Cross,
                Marker::Dot,
            ][i % 5],
            size_px: 5,
        },
        colour: Some(colour(i)),
    }
}

fn line(label: impl Into<String>, pts: Vec<(f64, f64)>, i: usize, width: u32) -> Series {
    Series {
        label: label.into(),
        points: pts,
        style: Style::Line { width_px: width },
        colour: Some(colour(i)),
    }
}

fn dashed(label: impl Into<String>, pts: Vec<(f64, f64)>, i: usize) -> Series {
    Series {
        label: label.into(),
        points: pts,
        style: Style::Dashed { width_px: 2 },
        colour: Some(colour(i)),
    }
}

fn fig(title: &str, x: &str, y: &str, caption: &str) -> Figure {
    let mut f = Figure::new(title, x, y);
    f.width_px = 1000;
    f.caption = Some(caption.to_string());
    f.legend = LegendPosition::LowerRight;
    f
}

fn lg(m: f64) -> f64 {
    m.log10()
}

/// The mass ratio of a run as plotted (log₁₀; NaN for ∞).
fn lm(r: &Rec) -> f64 {
    let m = r.num("target.mass_ratio");
    if m.is_finite() {
        m.log10()
    } else {
        f64::NAN
    }
}

fn mbar_label(m: f64) -> String {
    if m.is_infinite() {
        "M̄ → ∞".into()
    } else if m.fract() == 0.0 {
        format!("M̄ = {m:.0}")
    } else {
        format!("M̄ = {}", g(m))
    }
}

fn one<'a>(v: &[Rec<'a>], what: &str) -> Result<Rec<'a>> {
    match v.first() {
        Some(r) => Ok(*r),
        None => bail!("no finished run for {what}"),
    }
}

/// Dotted horizontal line at y across [x0, x1].
fn asymptote(label: impl Into<String>, y: f64, x0: f64, x1: f64, i: usize) -> Series {
    Series {
        label: label.into(),
        points: vec![(x0, y), (x1, y)],
        style: Style::Dashed { width_px: 1 },
        colour: Some(colour(i)),
    }
}

/// The built-in sweeps a figure uses (what `figure` asks `Ctx::runs` for).
pub fn sweeps_of(id: &str, z: &super::Sizes) -> Vec<String> {
    let v: Vec<&str> = match id {
        "5b" => vec!["A_5b"],
        "7" | "8a" => vec!["A_e"],
        "8b" | "9a" => vec!["A_rho"],
        "8c" => vec!["A_v"],
        "9b" => vec!["A_e", "A_mu", "A_rho"],
        "13" | "14a" | "15" | "16" => vec!["B_M"],
        "14b" => vec!["B_fixed"],
        "17a" => vec!["B_v", "B_props"],
        "17b" => vec!["B_v"],
        "19a" => return vec![format!("C_open_mu{}", z.c_mu[0]), "C_walls".into()],
        "19b" => {
            let mut r: Vec<String> = z.c_mu.iter().map(|m| format!("C_open_mu{m}")).collect();
            r.push("C_walls".into());
            return r;
        }
        _ => vec![],
    };
    v.into_iter().map(str::to_string).collect()
}

/// Dispatch.
pub fn figure(ctx: &mut Ctx, id: &str) -> Result<FigOut> {
    match id {
        "5b" => fig_5b(ctx),
        "7" => fig_7(ctx),
        "8a" => fig_8(ctx, "8a"),
        "8b" => fig_8(ctx, "8b"),
        "8c" => fig_8(ctx, "8c"),
        "9a" => fig_9a(ctx),
        "9b" => fig_9b(ctx),
        "13" => fig_13(ctx),
        "14a" => fig_14a(ctx),
        "14b" => fig_14b(ctx),
        "15" => fig_15(ctx),
        "16" => fig_16(ctx),
        "17a" => fig_17(ctx, "17a"),
        "17b" => fig_17(ctx, "17b"),
        "19a" => fig_19a(ctx),
        "19b" => fig_19b(ctx),
        _ => bail!("no figure {id}"),
    }
}

fn fig_5b(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("A_5b")?;
    let z = ctx.z.clone();
    let r = Rec::all(&d);
    let caption = z.a_caption(z.a5_end, z.a5_window);
    let short = z.short("A5");
    let dem = one(&r.model("dem"), "DEM")?;
    let fe = r.model("foam-fe");
    let an = r.model("foam-analytic");
    let ts_dem = columns(&dem.timeseries()?, "t_bar", "p_bar");
    let ts_fe = match fe.first() {
        Some(x) => columns(&x.timeseries()?, "t_bar", "p_bar"),
        None => vec![],
    };
    let ts_an = match an.first() {
        Some(x) => columns(&x.timeseries()?, "t_bar", "p_bar"),
        None => vec![],
    };
    let mut f = fig(
        "Fig. 5b: p̄ against t̄, ρ̄ = 0.2, v̄0 = 0.304, fixed target",
        "t̄",
        "p̄",
        &short,
    );
    f.legend = LegendPosition::UpperRight;
    f.series.push(line("DEM", ts_dem.clone(), 0, 1));
    f.series.push(line("foam FE", ts_fe.clone(), 2, 2));
    f.series
        .push(dashed("foam analytic (Eq. 15)", ts_an.clone(), 1));
    f.y_range = Some((0.0, 3.0));
    let mut files = vec![ctx.png("5b", "fig5b.png", &f)?];
    let mut inset = f.clone();
    inset.title = "Fig. 5b inset: the initial transient".into();
    inset.x_range = Some((0.0, 0.1 * z.a5_end));
    inset.y_range = None;
    files.push(ctx.png("5b", "fig5b_inset.png", &inset)?);

    let p_ss = dem.num("p_bar_ss");
    let [a, b] = z.a5_window;
    let early = window_mean(&ts_dem, 0.0, 0.1 * z.a5_end).unwrap_or(f64::NAN);
    let h1 = window_mean(&ts_dem, a, 0.5 * (a + b)).unwrap_or(f64::NAN);
    let h2 = window_mean(&ts_dem, 0.5 * (a + b), b).unwrap_or(f64::NAN);
    let fe_ss = fe.first().map_or(f64::NAN, |x| x.num("p_bar_ss"));
    let an_ss = an.first().map_or(f64::NAN, |x| x.num("p_bar_ss"));
    let fe_peak = ts_fe
        .iter()
        .filter(|p| p.0 <= 0.1 * z.a5_end)
        .fold(f64::NAN, |m, p| m.max(p.1));
    let fin = |x: f64| x.is_finite();
    let claims = vec![
        Claim::new(
            "P1",
            format!("steady DEM pressure p̄_ss (mean over {a} ≤ t̄ ≤ {b})"),
            g(p_ss),
            "≈ 1.2",
            "within ±10% of 1.2",
            fin(p_ss).then(|| rel(p_ss, 1.2).abs() <= 0.10),
        ),
        Claim::new(
            "P1",
            format!(
                "initial transient: mean p̄ over 0 < t̄ ≤ {} above p̄_ss",
                g(0.1 * z.a5_end)
            ),
            format!("{} vs p̄_ss {}", g(early), g(p_ss)),
            "p̄ decreases through an initial transient",
            "early mean > p̄_ss",
            (fin(early) && fin(p_ss)).then_some(early > p_ss),
        ),
        Claim::new(
            "P1",
            "steady: mean p̄ over the two halves of the window",
            format!("{} and {} ({})", g(h1), g(h2), pct(rel(h2, h1))),
            "steady for t̄ ≥ 2000",
            "halves within ±5%",
            (fin(h1) && fin(h2)).then(|| rel(h2, h1).abs() <= 0.05),
        ),
        Claim::new(
            "P13",
            format!(
                "foam FE: initial peak (max p̄ over t̄ ≤ {}) above its p̄_ss",
                g(0.1 * z.a5_end)
            ),
            format!("peak {} vs p̄_ss {}", g(fe_peak), g(fe_ss)),
            "an initial peak followed by a transient",
            "peak ≥ 1.2 × p̄_ss",
            (fin(fe_peak) && fin(fe_ss)).then_some(fe_peak >= 1.2 * fe_ss),
        ),
        Claim::new(
            "P13",
            "foam FE steady pressure against Eq. 15 (foam analytic run)",
            format!("{} vs {} ({})", g(fe_ss), g(an_ss), pct(rel(fe_ss, an_ss))),
            "the steady pressure of Eq. 15",
            "within ±5%",
            (fin(fe_ss) && fin(an_ss)).then(|| rel(fe_ss, an_ss).abs() <= 0.05),
        ),
        Claim::new(
            "P2",
            "foam FE steady pressure against DEM",
            format!("{} vs {} ({})", g(fe_ss), g(p_ss), pct(rel(fe_ss, p_ss))),
            "excellent agreement",
            "within ±5%",
            (fin(fe_ss) && fin(p_ss)).then(|| rel(fe_ss, p_ss).abs() <= 0.05),
        ),
    ];
    Ok(FigOut {
        title: "p̄ against t̄ on a fixed target (DEM, foam FE, Eq. 15)".into(),
        caption,
        files,
        claims,
        runs: vec!["A_5b".into()],
    })
}

/// Profiles of a run: (t̄, strips) nearest to each requested time.
fn profiles_at(r: &Rec, times: &[f64]) -> Result<Vec<(f64, Vec<Strip>)>> {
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
    Ok(times
        .iter()
        .filter_map(|&tt| {
            all.iter()
                .min_by(|a, b| (a.0 - tt).abs().total_cmp(&(b.0 - tt).abs()))
                .cloned()
        })
        .collect())
}

fn fig_7(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("A_e")?;
    let z = ctx.z.clone();
    let caption = z.a_caption(z.a_end, z.a_window);
    let short = z.short("A");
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
        let all_t: Vec<f64> = z
            .a_profiles
            .iter()
            .copied()
            .filter(|&t| t >= z.a_window[0] && t <= z.a_window[1])
            .collect();
        let ws: Vec<f64> = profiles_at(&rec, &all_t)?
            .iter()
            .filter_map(|(_, s)| shock_width(s))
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
    let spread = |ws: &[f64]| {
        let (mn, mx) = ws
            .iter()
            .fold((INF, 0.0f64), |(a, b), &w| (a.min(w), b.max(w)));
        mx / mn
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
        ),
        Claim::new(
            "P4",
            format!("shock width at e = {e_lo}"),
            format!("{} D", g(w_lo)),
            "on the order of a particle diameter for e ≤ 0.5",
            "w ≤ 2 D",
            w_lo.is_finite().then_some(w_lo <= 2.0),
        ),
        Claim::new(
            "P4",
            "the shock keeps a steady width: largest/smallest width over the profiles in the window",
            format!("e = 0.99: {}, e = {e_lo}: {}", g(s_hi), g(s_lo)),
            "the width remains approximately constant",
            "ratio ≤ 1.5 for both",
            (s_hi.is_finite() && s_lo.is_finite()).then_some(s_hi <= 1.5 && s_lo <= 1.5),
        ),
    ];
    Ok(FigOut {
        title: "strip profiles ⟨v2⟩(x2) at three times, e = 0.99 and e = 0.5".into(),
        caption: format!("{caption}; profiles at t̄ = {:?}", z.fig7_times),
        files,
        claims,
        runs: vec!["A_e".into()],
    })
}

fn fig_8(ctx: &mut Ctx, id: &str) -> Result<FigOut> {
    let (sweep, key, xl, title, trend) = match id {
        "8a" => ("A_e", "particles.restitution", "e", "w/D against e", 1.0),
        "8b" => (
            "A_rho",
            "column.relative_density",
            "ρ̄",
            "w/D against ρ̄",
            -1.0,
        ),
        _ => (
            "A_v",
            "column.normalised_velocity",
            "v̄0",
            "w/D against v̄0",
            -1.0,
        ),
    };
    let d = ctx.runs(sweep)?;
    let z = ctx.z.clone();
    let caption = z.a_caption(z.a_end, z.a_window);
    let short = z.short("A");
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
    let wmax = pts.iter().map(|p| p.1).fold(f64::NAN, f64::max);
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
        ),
        Claim::new(
            "P4",
            "largest shock width",
            format!("{} D", g(wmax)),
            "at most ≈ 10 D",
            "≤ 12 D",
            wmax.is_finite().then_some(wmax <= 12.0),
        ),
    ];
    if id == "8a" {
        let lo: Vec<f64> = pts.iter().filter(|p| p.0 <= 0.5).map(|p| p.1).collect();
        let m = lo.iter().copied().fold(f64::NAN, f64::max);
        claims.push(Claim::new(
            "P4",
            "largest w for e ≤ 0.5",
            format!("{} D", g(m)),
            "≈ 1 D for e ≤ 0.5",
            "≤ 2 D",
            m.is_finite().then_some(m <= 2.0),
        ));
    }
    Ok(FigOut {
        title: format!("steady shock width, {title}"),
        caption,
        files,
        claims,
        runs: vec![sweep.into()],
    })
}

fn pe(r: &Rec) -> f64 {
    r.num("p_bar_ss") * r.num("eps_d")
}

fn fig_9a(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("A_rho")?;
    let z = ctx.z.clone();
    let caption = z.a_caption(z.a_end, z.a_window);
    let short = z.short("A");
    let all_r = Rec::all(&d);
    let mut f = fig("Fig. 9a: p̄_ss ε_D against ρ̄", "ρ̄", "p̄_ss ε_D", &short);
    let mut claims = vec![];
    let mut means = vec![];
    let (mut dev_fe, mut dev_an): (f64, f64) = (0.0, 0.0);
    let mut range = (INF, -INF);
    let mut slopes = vec![];
    for (i, &v) in z.a_v_pair.iter().enumerate() {
        let r = all_r.with("column.normalised_velocity", v);
        let dem = xy(&r.model("dem"), |x| x.num("column.relative_density"), pe);
        let fe = xy(
            &r.model("foam-fe"),
            |x| x.num("column.relative_density"),
            pe,
        );
        let an = xy(
            &r.model("foam-analytic"),
            |x| x.num("column.relative_density"),
            pe,
        );
        f.series
            .push(markers(format!("DEM, v̄0 = {v}"), dem.clone(), i));
        f.series
            .push(line(format!("foam FE, v̄0 = {v}"), fe.clone(), i, 2));
        f.series
            .push(dashed(format!("foam analytic, v̄0 = {v}"), an.clone(), i));
        for &(rho, y) in &dem {
            range = (range.0.min(y), range.1.max(y));
            for (set, dev) in [(&fe, &mut dev_fe), (&an, &mut dev_an)] {
                if let Some(q) = set.iter().find(|q| (q.0 - rho).abs() < 1e-9) {
                    *dev = dev.max(rel(q.1, y).abs());
                }
            }
        }
        slopes.push((v, slope(&dem)));
        means.push(dem.iter().map(|p| p.1).sum::<f64>() / dem.len().max(1) as f64);
    }
    f.y_range = Some((0.6, 1.2));
    let files = vec![ctx.png("9a", "fig9a.png", &f)?];
    claims.push(Claim::new(
        "P2",
        "p̄_ss ε_D of every DEM run",
        format!("{} to {}", g(range.0), g(range.1)),
        "≈ 1",
        "every value within ±10% of 1",
        range
            .0
            .is_finite()
            .then(|| (range.0 - 1.0).abs() <= 0.1 && (range.1 - 1.0).abs() <= 0.1),
    ));
    let sl: Vec<String> = slopes
        .iter()
        .map(|(v, s)| format!("v̄0 = {v}: {}", g(*s)))
        .collect();
    claims.push(Claim::new(
        "P2",
        "slope of p̄_ss ε_D against ρ̄ (least squares, DEM)",
        sl.join("; "),
        "decreases slightly with ρ̄",
        "slope < 0 at both v̄0",
        all(&slopes
            .iter()
            .map(|(_, s)| s.is_finite().then_some(*s < 0.0))
            .collect::<Vec<_>>()),
    ));
    claims.push(Claim::new(
        "P2",
        "mean p̄_ss ε_D over ρ̄ at the two v̄0 (DEM)",
        format!(
            "v̄0 = {}: {}, v̄0 = {}: {}",
            z.a_v_pair[0],
            g(means[0]),
            z.a_v_pair[1],
            g(means[1])
        ),
        "decreases slightly with v̄0",
        "lower at the higher v̄0",
        (means[0].is_finite() && means[1].is_finite()).then(|| means[1] < means[0]),
    ));
    claims.push(Claim::new(
        "P2",
        "largest |foam analytic/DEM − 1| over the runs",
        pct(dev_an),
        "within 5%",
        "≤ 5%",
        Some(dev_an <= 0.05),
    ));
    claims.push(Claim::new(
        "P2",
        "largest |foam FE/DEM − 1| over the runs",
        pct(dev_fe),
        "within 5%",
        "≤ 5%",
        Some(dev_fe <= 0.05),
    ));
    Ok(FigOut {
        title: "p̄_ss ε_D against ρ̄ for two v̄0 (DEM, foam FE, Eq. 15)".into(),
        caption,
        files,
        claims,
        runs: vec!["A_rho".into()],
    })
}

fn fig_9b(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("A_e")?;
    let dm = ctx.runs("A_mu")?;
    let dr = ctx.runs("A_rho")?;
    let z = ctx.z.clone();
    let caption = z.a_caption(z.a_end, z.a_window);
    let short = z.short("A");
    let r = Rec::all(&d);
    let rr = Rec::all(&dr).with("column.relative_density", 0.2);
    let mut f = fig("Fig. 9b: p̄_ss ε_D against e", "e", "p̄_ss ε_D", &short);
    let mut claims = vec![];
    let (e0, e1) = (
        z.a_e.first().copied().unwrap_or(0.0),
        z.a_e.last().copied().unwrap_or(1.0),
    );
    for (i, &v) in z.a_v_pair.iter().enumerate() {
        let dem = xy(
            &r.with("column.normalised_velocity", v),
            |x| x.num("particles.restitution"),
            pe,
        );
        f.series
            .push(markers(format!("DEM, v̄0 = {v}"), dem.clone(), i));
        let rv = rr.with("column.normalised_velocity", v);
        if let Some(fe) = rv.model("foam-fe").first() {
            f.series.push(line(
                format!("foam FE, v̄0 = {v}"),
                vec![(e0, pe(fe)), (e1, pe(fe))],
                i,
                2,
            ));
        }
        if let Some(an) = rv.model("foam-analytic").first() {
            f.series.push(dashed(
                format!("foam analytic, v̄0 = {v}"),
                vec![(e0, pe(an)), (e1, pe(an))],
                i,
            ));
        }
        let ys: Vec<f64> = dem.iter().map(|p| p.1).collect();
        let (mn, mx) = ys
            .iter()
            .fold((INF, -INF), |(a, b), &y| (a.min(y), b.max(y)));
        let mean = ys.iter().sum::<f64>() / ys.len().max(1) as f64;
        let spread = (mx - mn) / mean;
        claims.push(Claim::new(
            "P3",
            format!("effect of e on p̄_ss ε_D at v̄0 = {v}: (max − min)/mean over e = {e0}…{e1}"),
            format!("{} ({} to {})", pct(spread), g(mn), g(mx)),
            "e has a negligible effect",
            "≤ 5%",
            spread.is_finite().then_some(spread <= 0.05),
        ));
    }
    f.y_range = Some((0.6, 1.2));
    let mu = xy(&Rec::all(&dm), |x| x.num("particles.friction"), pe);
    let ys: Vec<f64> = mu.iter().map(|p| p.1).collect();
    let (mn, mx) = ys
        .iter()
        .fold((INF, -INF), |(a, b), &y| (a.min(y), b.max(y)));
    let spread = (mx - mn) / (ys.iter().sum::<f64>() / ys.len().max(1) as f64);
    claims.push(Claim::new(
        "P3",
        format!(
            "effect of μ on p̄_ss ε_D at v̄0 = 0.304: (max − min)/mean over μ = {:?}",
            z.a_mu
        ),
        format!("{} ({} to {})", pct(spread), g(mn), g(mx)),
        "similarly negligible (not shown)",
        "≤ 5%",
        spread.is_finite().then_some(spread <= 0.05),
    ));
    let mut files = vec![ctx.png("9b", "fig9b.png", &f)?];
    let mut fm = fig(
        "p̄_ss ε_D against μ (P3, not a paper figure)",
        "μ",
        "p̄_ss ε_D",
        &short,
    );
    fm.series.push(markers("DEM, v̄0 = 0.304", mu, 0));
    fm.y_range = Some((0.6, 1.2));
    files.push(ctx.png("9b", "fig9b_mu.png", &fm)?);
    Ok(FigOut {
        title: "p̄_ss ε_D against e for two v̄0, and against μ".into(),
        caption,
        files,
        claims,
        runs: vec!["A_e".into(), "A_mu".into(), "A_rho".into()],
    })
}

/// The mass ratios of Fig. 13: 1, the largest finite one up to 16, and ∞.
fn fig13_mbars(z: &super::Sizes) -> Vec<f64> {
    let big = z
        .b_mbar
        .iter()
        .copied()
        .filter(|m| m.is_finite() && *m <= 16.0)
        .fold(1.0, f64::max);
    vec![1.0, big, INF]
}

fn fig_13(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("B_M")?;
    let z = ctx.z.clone();
    let caption = z.b_caption();
    let short = z.short("B");
    let r = Rec::all(&d).with("column.relative_density", 0.2);
    let ms = fig13_mbars(&z);
    let mut fa = fig(
        "Fig. 13a: Ī_t against t̂, ρ̄ = 0.2, v̄0 = 0.304",
        "t̂",
        "Ī_t",
        &short,
    );
    let mut fb = fig(
        "Fig. 13b: p̄ against t̂, ρ̄ = 0.2, v̄0 = 0.304",
        "t̂",
        "p̄",
        &short,
    );
    fb.legend = LegendPosition::UpperRight;
    let mut claims = vec![];
    let mut ratios = vec![];
    let mut p0s = vec![];
    let mut fe_dev: f64 = 0.0;
    let mut fe_n = 0;
    let mut vt1 = f64::NAN;
    for (i, &m) in ms.iter().enumerate() {
        let rm = r.with("target.mass_ratio", m);
        let dem = one(&rm.model("dem"), &format!("DEM {}", mbar_label(m)))?;
        let ts = dem.timeseries()?;
        fa.series.push(line(
            format!("DEM, {}", mbar_label(m)),
            columns(&ts, "t_hat", "It_over_I0"),
            i,
            2,
        ));
        let p = columns(&ts, "t_hat", "p_bar");
        fb.series
            .push(line(format!("DEM, {}", mbar_label(m)), p.clone(), i, 1));
        if let Some(fe) = rm.model("foam-fe").first() {
            fa.series.push(dashed(
                format!("foam FE, {}", mbar_label(m)),
                columns(&fe.timeseries()?, "t_hat", "It_over_I0"),
                i,
            ));
            fe_dev = fe_dev.max(rel(fe.num("It_ss_over_I0"), dem.num("It_ss_over_I0")).abs());
            fe_n += 1;
        }
        let p0 = window_mean(&p, 0.0, 0.05).unwrap_or(f64::NAN);
        let early = window_mean(&p, 0.0, 0.15).unwrap_or(f64::NAN);
        let late = window_mean(&p, 0.3, 0.6).unwrap_or(f64::NAN);
        p0s.push((m, p0));
        ratios.push((m, late / early));
        if m == 1.0 {
            vt1 = dem.num("target_final_velocity_over_v0");
        }
    }
    fb.x_range = Some((0.0, 1.5));
    fa.x_range = Some((0.0, 2.5));
    let files = vec![
        ctx.png("13", "fig13a.png", &fa)?,
        ctx.png("13", "fig13b.png", &fb)?,
    ];
    claims.push(Claim::new(
        "P5",
        "final target velocity for M̄ = 1 (DEM)",
        format!("v_t/v0 = {}", g(vt1)),
        "approximately 0.5 v0",
        "within ±10% of 0.5",
        vt1.is_finite().then(|| rel(vt1, 0.5).abs() <= 0.1),
    ));
    let p0t: Vec<String> = p0s
        .iter()
        .map(|(m, p)| format!("{}: {}", mbar_label(*m), g(*p)))
        .collect();
    claims.push(Claim::new(
        "P5",
        "p̄ at t̂ → 0: mean over 0 < t̂ ≤ 0.05 (DEM)",
        p0t.join("; "),
        "p̄ ≈ 1.5 at t̂ = 0 for all three M̄",
        "each within ±20% of 1.5",
        all(&p0s
            .iter()
            .map(|(_, p)| p.is_finite().then(|| rel(*p, 1.5).abs() <= 0.2))
            .collect::<Vec<_>>()),
    ));
    let rt: Vec<String> = ratios
        .iter()
        .map(|(m, q)| format!("{}: {}", mbar_label(*m), g(*q)))
        .collect();
    let fixed = ratios.last().map_or(f64::NAN, |r| r.1);
    claims.push(Claim::new(
        "P5",
        "fixed target: mean p̄ over 0.3 < t̂ ≤ 0.6 over mean over 0 < t̂ ≤ 0.15 (DEM)",
        g(fixed).to_string(),
        "remains approximately constant",
        "ratio within ±15% of 1",
        fixed.is_finite().then(|| (fixed - 1.0).abs() <= 0.15),
    ));
    let free: Vec<Option<bool>> = ratios[..ratios.len() - 1]
        .iter()
        .map(|(_, q)| (q.is_finite() && fixed.is_finite()).then_some(*q < fixed))
        .collect();
    let light = ratios.first().map_or(f64::NAN, |r| r.1);
    claims.push(Claim::new(
        "P5",
        "free targets: the same ratio (DEM)",
        rt.join("; "),
        "decreases with t̂ (soft catch)",
        "below the fixed target's for every free M̄, and < 0.85 for M̄ = 1",
        all(&[all(&free), light.is_finite().then_some(light < 0.85)]),
    ));
    claims.push(Claim::new(
        "P13",
        format!("largest |Ī_t^ss foam FE/DEM − 1| over the {fe_n} mass ratios"),
        pct(fe_dev),
        "excellent agreement (Fig. 13a)",
        "≤ 5%",
        (fe_n > 0).then_some(fe_dev <= 0.05),
    ));
    Ok(FigOut {
        title: "Ī_t and p̄ against t̂ for three mass ratios".into(),
        caption,
        files,
        claims,
        runs: vec!["B_M".into()],
    })
}

fn fig_14a(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("B_M")?;
    let z = ctx.z.clone();
    let caption = z.b_caption();
    let short = z.short("B");
    let all_r = Rec::all(&d);
    let mut f = fig(
        "Fig. 14a: Ī_t^ss against M̄, v̄0 = 0.304",
        "log₁₀ M̄",
        "Ī_t^ss",
        &short,
    );
    let finite: Vec<f64> = z.b_mbar.iter().copied().filter(|m| m.is_finite()).collect();
    let (x0, x1) = (lg(finite[0]), lg(*finite.last().unwrap_or(&1.0)));
    let mut claims = vec![];
    let mut fits = vec![];
    let mut steps = vec![];
    let mut big_means = vec![];
    let mut fe_dev: f64 = 0.0;
    for (i, &rho) in z.b_rho.iter().enumerate() {
        let r = all_r.with("column.relative_density", rho);
        let dem = r.model("dem");
        f.series.push(markers(
            format!("DEM, ρ̄ = {rho}"),
            xy(&dem, lm, |x| x.num("It_ss_over_I0")),
            i,
        ));
        f.series.push(line(
            if i == 0 { "foam FE (solid)" } else { "" },
            xy(&r.model("foam-fe"), lm, |x| x.num("It_ss_over_I0")),
            i,
            2,
        ));
        let data: Vec<(f64, f64)> = dem
            .iter()
            .map(|x| (x.num("target.mass_ratio"), x.num("It_ss_over_I0")))
            .collect();
        if let Some(fit) = fit_e_eff(&data) {
            let curve: Vec<(f64, f64)> = (0..=60)
                .map(|k| {
                    let lx = x0 + (x1 - x0) * k as f64 / 60.0;
                    (lx, share(10f64.powf(lx)) * (1.0 + fit.e_eff))
                })
                .collect();
            f.series.push(dashed(
                if i == 0 { "Eq. 20 fit (dashed)" } else { "" },
                curve,
                i,
            ));
            fits.push((rho, fit));
        }
        if let Some(fx) = dem.with("target.mass_ratio", INF).first() {
            f.series.push(asymptote(
                if i == 0 {
                    "DEM, M̄ → ∞ (dotted)"
                } else {
                    ""
                },
                fx.num("It_ss_over_I0"),
                x0,
                x1,
                i,
            ));
        }
        let mut sorted = data.clone();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
        let min_step = sorted
            .windows(2)
            .map(|w| w[1].1 - w[0].1)
            .fold(INF, f64::min);
        steps.push((rho, min_step));
        let big: Vec<f64> = sorted.iter().filter(|p| p.0 >= 4.0).map(|p| p.1).collect();
        big_means.push((rho, big.iter().sum::<f64>() / big.len().max(1) as f64));
        for fe in r.model("foam-fe") {
            if let Some(dm) = dem
                .iter()
                .find(|x| x.num("target.mass_ratio") == fe.num("target.mass_ratio"))
            {
                fe_dev = fe_dev.max(rel(fe.num("It_ss_over_I0"), dm.num("It_ss_over_I0")).abs());
            }
        }
    }
    let files = vec![ctx.png("14a", "fig14a.png", &f)?];
    let st: Vec<String> = steps
        .iter()
        .map(|(r, s)| format!("ρ̄ = {r}: {}", g(*s)))
        .collect();
    claims.push(Claim::new(
        "P6",
        "rise with M̄: smallest change of Ī_t^ss between neighbouring M̄ (DEM, M̄ → ∞ last)",
        st.join("; "),
        "Ī_t^ss increases with increasing M̄",
        "≥ −0.01 (no drop beyond noise) for every ρ̄",
        all(&steps
            .iter()
            .map(|(_, s)| s.is_finite().then(|| *s >= -0.01))
            .collect::<Vec<_>>()),
    ));
    let bm: Vec<String> = big_means
        .iter()
        .map(|(r, s)| format!("ρ̄ = {r}: {}", g(*s)))
        .collect();
    claims.push(Claim::new(
        "P6",
        "rise with ρ̄: mean Ī_t^ss over M̄ ≥ 4 (DEM)",
        bm.join("; "),
        "Ī_t^ss increases with increasing ρ̄",
        "increasing in ρ̄",
        Some(big_means.windows(2).all(|w| w[1].1 > w[0].1)),
    ));
    let ft: Vec<String> = fits
        .iter()
        .map(|(r, fit)| format!("ρ̄ = {r}: {} ± {}", g(fit.e_eff), g(fit.std_error)))
        .collect();
    claims.push(Claim::new(
        "P6",
        "least-squares fit of Eq. 20 to the DEM Ī_t^ss(M̄) per ρ̄ (also in runs/B_M/fits.csv)",
        ft.join("; "),
        "e_eff between 0 and 0.35 depending on ρ̄",
        "every e_eff in [−0.03, 0.38] and rising with ρ̄",
        (!fits.is_empty()).then(|| {
            fits.iter().all(|(_, f)| (-0.03..=0.38).contains(&f.e_eff))
                && fits.windows(2).all(|w| w[1].1.e_eff > w[0].1.e_eff)
        }),
    ));
    claims.push(Claim::new(
        "P13",
        "largest |Ī_t^ss foam FE/DEM − 1| over ρ̄ and M̄",
        pct(fe_dev),
        "the foam model mimics the discrete calculations with remarkable accuracy",
        "≤ 5%",
        Some(fe_dev <= 0.05),
    ));
    Ok(FigOut {
        title: "Ī_t^ss against M̄ for three ρ̄, with the fit of Eq. 20".into(),
        caption,
        files,
        claims,
        runs: vec!["B_M".into()],
    })
}

fn fig_14b(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("B_fixed")?;
    let z = ctx.z.clone();
    let caption = z.b_caption();
    let short = z.short("B");
    let r = Rec::all(&d);
    let dem = xy(
        &r.model("dem"),
        |x| x.num("column.relative_density"),
        |x| x.num("It_ss_over_I0"),
    );
    let fe = xy(
        &r.model("foam-fe"),
        |x| x.num("column.relative_density"),
        |x| x.num("It_ss_over_I0"),
    );
    let mut f = fig(
        "Fig. 14b: Ī_t^ss on a fixed target against ρ̄",
        "ρ̄",
        "Ī_t^ss",
        &short,
    );
    f.series.push(markers("DEM", dem.clone(), 0));
    f.series.push(line("foam FE", fe.clone(), 2, 2));
    let files = vec![ctx.png("14b", "fig14b.png", &f)?];
    let rho = spearman(&dem);
    let last = dem.last().copied().unwrap_or((f64::NAN, f64::NAN));
    let mut dev: f64 = 0.0;
    for (x, y) in &dem {
        if let Some(q) = fe.iter().find(|q| (q.0 - x).abs() < 1e-9) {
            dev = dev.max(rel(q.1, *y).abs());
        }
    }
    let claims = vec![
        Claim::new(
            "P7",
            format!(
                "trend of Ī_t^ss with ρ̄: Spearman over {} runs (DEM)",
                dem.len()
            ),
            format!(
                "{} ({} to {})",
                g(rho),
                g(dem.first().map_or(f64::NAN, |p| p.1)),
                g(last.1)
            ),
            "Ī_t^ss rises with ρ̄",
            "ρ_s ≥ 0.8",
            rho.is_finite().then_some(rho >= 0.8),
        ),
        Claim::new(
            "P7",
            format!("Ī_t^ss at ρ̄ = {}", last.0),
            g(last.1),
            "≈ 1.35 at ρ̄ = 0.5",
            "within ±5% of 1.35 (at ρ̄ = 0.5)",
            (last.1.is_finite() && last.0 == 0.5).then(|| rel(last.1, 1.35).abs() <= 0.05),
        ),
        Claim::new(
            "P13",
            "largest |Ī_t^ss foam FE/DEM − 1| over ρ̄",
            pct(dev),
            "the foam model's predictions agree",
            "≤ 5%",
            (!fe.is_empty()).then_some(dev <= 0.05),
        ),
    ];
    Ok(FigOut {
        title: "Ī_t^ss on a fixed target against ρ̄".into(),
        caption,
        files,
        claims,
        runs: vec!["B_fixed".into()],
    })
}

fn fig_15(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("B_M")?;
    let z = ctx.z.clone();
    let caption = z.b_caption();
    let short = z.short("B");
    let r = Rec::all(&d)
        .with("column.relative_density", 0.2)
        .model("dem");
    let it = xy(&r, lm, |x| x.num("It_ss_over_I0"));
    let ir = xy(&r, lm, |x| x.num("IR_ss_over_I0"));
    let mut f = fig(
        "Fig. 15: Ī_t^ss and Ī_R^ss against M̄, ρ̄ = 0.2, v̄0 = 0.304",
        "log₁₀ M̄",
        "Ī_t^ss, Ī_R^ss",
        &short,
    );
    f.legend = LegendPosition::UpperLeft;
    f.series.push(markers("Ī_t^ss (DEM)", it.clone(), 0));
    f.series.push(markers("Ī_R^ss (DEM)", ir.clone(), 1));
    let (x0, x1) = (
        it.first().map_or(0.0, |p| p.0),
        it.last().map_or(1.0, |p| p.0),
    );
    let fixed = r.with("target.mass_ratio", INF);
    if let Some(fx) = fixed.first() {
        f.series.push(asymptote(
            "Ī_t^ss, M̄ → ∞ (DEM)",
            fx.num("It_ss_over_I0"),
            x0,
            x1,
            0,
        ));
    }
    f.y_range = Some((0.0, 1.5));
    let files = vec![ctx.png("15", "fig15.png", &f)?];
    let small: Vec<Rec> = r
        .iter()
        .filter(|x| x.num("target.mass_ratio") <= 1.0)
        .copied()
        .collect();
    let big_m = if z.scale == super::Scale::Tiny {
        4.0
    } else {
        16.0
    };
    let large: Vec<Rec> = r
        .iter()
        .filter(|x| x.num("target.mass_ratio") >= big_m)
        .copied()
        .collect();
    let ib: Vec<String> = small
        .iter()
        .map(|x| {
            format!(
                "{}: {}",
                mbar_label(x.num("target.mass_ratio")),
                g(x.num("Ib_ss_over_I0"))
            )
        })
        .collect();
    let lg_: Vec<String> = large
        .iter()
        .map(|x| {
            format!(
                "{}: Ī_R = {}, Ī_t = {}",
                mbar_label(x.num("target.mass_ratio")),
                g(x.num("IR_ss_over_I0")),
                g(x.num("It_ss_over_I0"))
            )
        })
        .collect();
    let claims = vec![
        Claim::new(
            "P8",
            "small M̄ (≤ 1): bounced-back momentum Ī_b^ss = Ī_t^ss + Ī_R^ss − 1 (DEM)",
            ib.join("; "),
            "I_t + I_R ≈ I_0: no bounce-back",
            "|Ī_b^ss| ≤ 0.03 for each",
            (!small.is_empty()).then(|| small.iter().all(|x| x.num("Ib_ss_over_I0").abs() <= 0.03)),
        ),
        Claim::new(
            "P8",
            format!("large M̄ (≥ {big_m}, and ∞): Ī_R^ss and Ī_t^ss (DEM)"),
            lg_.join("; "),
            "I_R ≈ 0 and I_t > I_0",
            "Ī_R^ss ≤ 0.03 and Ī_t^ss > 1 for each",
            (!large.is_empty()).then(|| {
                large
                    .iter()
                    .all(|x| x.num("IR_ss_over_I0") <= 0.03 && x.num("It_ss_over_I0") > 1.0)
            }),
        ),
    ];
    Ok(FigOut {
        title: "Ī_t^ss and Ī_R^ss against M̄".into(),
        caption,
        files,
        claims,
        runs: vec!["B_M".into()],
    })
}

fn fig_16(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("B_M")?;
    let z = ctx.z.clone();
    let caption = z.b_caption();
    let short = z.short("B");
    let all_r = Rec::all(&d);
    let mut f = fig(
        "Fig. 16: t̂_ss against M̄, v̄0 = 0.304",
        "log₁₀ M̄",
        "t̂_ss",
        &short,
    );
    f.legend = LegendPosition::UpperRight;
    let finite: Vec<f64> = z.b_mbar.iter().copied().filter(|m| m.is_finite()).collect();
    let (x0, x1) = (lg(finite[0]), lg(*finite.last().unwrap_or(&1.0)));
    let mut dev_an: f64 = 0.0;
    let mut dev_fe: f64 = 0.0;
    let mut n_an = 0;
    for (i, &rho) in z.b_rho.iter().enumerate() {
        let r = all_r.with("column.relative_density", rho);
        let dem = r.model("dem");
        let fe = r.model("foam-fe");
        f.series.push(markers(
            format!("DEM, ρ̄ = {rho}"),
            xy(&dem, lm, |x| x.num("t_hat_ss")),
            i,
        ));
        f.series.push(line(
            if i == 0 { "foam FE (solid)" } else { "" },
            xy(&fe, lm, |x| x.num("t_hat_ss")),
            i,
            2,
        ));
        let eps = dem.first().map_or(f64::NAN, |x| x.num("eps_d"));
        let curve: Vec<(f64, f64)> = (0..=60)
            .filter_map(|k| {
                let lx = x0 + (x1 - x0) * k as f64 / 60.0;
                Some((
                    lx,
                    foam::closed::plastic_collision_time(eps, 10f64.powf(lx)).ok()?,
                ))
            })
            .collect();
        f.series.push(dashed(
            if i == 0 { "Eq. 23 (dashed)" } else { "" },
            curve,
            i,
        ));
        for dm in &dem {
            let m = dm.num("target.mass_ratio");
            let e = dm.num("eps_d");
            let eq23 = if m.is_infinite() {
                Ok(e)
            } else {
                foam::closed::plastic_collision_time(e, m)
            };
            if let Ok(t) = eq23 {
                dev_an = dev_an.max(rel(dm.num("t_hat_ss"), t).abs());
                n_an += 1;
            }
            if let Some(o) = fe.iter().find(|x| x.num("target.mass_ratio") == m) {
                dev_fe = dev_fe.max(rel(dm.num("t_hat_ss"), o.num("t_hat_ss")).abs());
            }
        }
    }
    let files = vec![ctx.png("16", "fig16.png", &f)?];
    // ρ̄ ordering at each M̄.
    let dem_all = all_r.model("dem");
    let mut ordered = 0;
    let mut total = 0;
    for &m in &z.b_mbar {
        let mut v: Vec<(f64, f64)> = dem_all
            .with("target.mass_ratio", m)
            .iter()
            .map(|x| (x.num("column.relative_density"), x.num("t_hat_ss")))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        if v.len() >= 2 {
            total += 1;
            if v.windows(2).all(|w| w[1].1 < w[0].1) {
                ordered += 1;
            }
        }
    }
    let claims = vec![
        Claim::new(
            "P9",
            format!("largest |t̂_ss DEM/Eq. 23 − 1| over {n_an} runs (Eq. 23 with each run's ε_D; ε_D for M̄ → ∞)"),
            pct(dev_an),
            "t̂_ss as predicted by Eq. 23 is largely consistent with the discrete predictions",
            "≤ 15%",
            (n_an > 0).then_some(dev_an <= 0.15),
        ),
        Claim::new(
            "P9",
            "ρ̄ dependence: mass ratios at which t̂_ss falls with ρ̄ (DEM), as ε_D(ρ̄) does",
            format!("{ordered} of {total}"),
            "the effect of ρ̄ arises through ε_D",
            "all",
            (total > 0).then_some(ordered == total),
        ),
        Claim::new(
            "P13",
            "largest |t̂_ss DEM/foam FE − 1|",
            pct(dev_fe),
            "foam FE predictions are included and agree",
            "≤ 15%",
            Some(dev_fe <= 0.15),
        ),
    ];
    Ok(FigOut {
        title: "t̂_ss against M̄ for three ρ̄ (DEM, foam FE, Eq. 23)".into(),
        caption,
        files,
        claims,
        runs: vec!["B_M".into()],
    })
}

fn fig_17(ctx: &mut Ctx, id: &str) -> Result<FigOut> {
    let d = ctx.runs("B_v")?;
    let z = ctx.z.clone();
    let caption = z.b_caption();
    let short = z.short("B");
    let rho = if id == "17a" { 0.1 } else { 0.4 };
    let r = Rec::all(&d).with("column.relative_density", rho);
    let mut f = fig(
        &format!("Fig. {id}: Ī_t^ss against v̄0, ρ̄ = {rho}"),
        "v̄0",
        "Ī_t^ss",
        &short,
    );
    let mut spreads = vec![];
    let mut slopes = vec![];
    let mut fe_dev: f64 = 0.0;
    for (i, &m) in z.b_v_mbar.iter().enumerate() {
        let rm = r.with("target.mass_ratio", m);
        let dem = xy(
            &rm.model("dem"),
            |x| x.num("column.normalised_velocity"),
            |x| x.num("It_ss_over_I0"),
        );
        let fe = xy(
            &rm.model("foam-fe"),
            |x| x.num("column.normalised_velocity"),
            |x| x.num("It_ss_over_I0"),
        );
        f.series
            .push(markers(format!("DEM, {}", mbar_label(m)), dem.clone(), i));
        f.series.push(line(
            format!("foam FE, {}", mbar_label(m)),
            fe.clone(),
            i,
            2,
        ));
        for (x, y) in &dem {
            if let Some(q) = fe.iter().find(|q| (q.0 - x).abs() < 1e-9) {
                fe_dev = fe_dev.max(rel(q.1, *y).abs());
            }
        }
        let ys: Vec<f64> = dem.iter().map(|p| p.1).collect();
        let (mn, mx) = ys
            .iter()
            .fold((INF, -INF), |(a, b), &y| (a.min(y), b.max(y)));
        spreads.push((
            m,
            (mx - mn) / (ys.iter().sum::<f64>() / ys.len().max(1) as f64),
        ));
        let rise =
            dem.last().map_or(f64::NAN, |p| p.1) / dem.first().map_or(f64::NAN, |p| p.1) - 1.0;
        slopes.push((m, slope(&dem), rise));
    }
    let mut files = vec![ctx.png(id, &format!("fig{id}.png"), &f)?];
    let mut claims = vec![];
    if id == "17a" {
        let t: Vec<String> = spreads
            .iter()
            .map(|(m, s)| format!("{}: {}", mbar_label(*m), pct(*s)))
            .collect();
        claims.push(Claim::new(
            "P10",
            format!(
                "ρ̄ = 0.1: (max − min)/mean of Ī_t^ss over v̄0 = {:?} (DEM)",
                z.b_v
            ),
            t.join("; "),
            "negligible dependence upon v̄0",
            "≤ 3% for every M̄",
            all(&spreads
                .iter()
                .map(|(_, s)| s.is_finite().then_some(*s <= 0.03))
                .collect::<Vec<_>>()),
        ));
        let (c, png) = p11(ctx)?;
        claims.extend(c);
        files.push(png);
    } else {
        let big: Vec<&(f64, f64, f64)> = slopes.iter().filter(|s| s.0 >= 8.0).collect();
        let t: Vec<String> = big
            .iter()
            .map(|(m, s, rise)| format!("{}: slope {}, rise {}", mbar_label(*m), g(*s), pct(*rise)))
            .collect();
        claims.push(Claim::new(
            "P10",
            "ρ̄ = 0.4: least-squares slope of Ī_t^ss against v̄0 for M̄ ≥ 8 (DEM)",
            t.join("; "),
            "increases slightly with v̄0, especially for M̄ ≥ 8",
            "slope > 0 for every M̄ ≥ 8",
            (!big.is_empty()).then(|| big.iter().all(|s| s.1 > 0.0)),
        ));
    }
    claims.push(Claim::new(
        "P13",
        format!("largest |Ī_t^ss foam FE/DEM − 1| at ρ̄ = {rho}"),
        pct(fe_dev),
        "the foam model mimics the discrete calculations over v̄0",
        "≤ 5%",
        Some(fe_dev <= 0.05),
    ));
    let mut runs = vec!["B_v".to_string()];
    if id == "17a" {
        runs.push("B_props".into());
    }
    Ok(FigOut {
        title: format!("Ī_t^ss against v̄0 for three M̄, ρ̄ = {rho}"),
        caption,
        files,
        claims,
        runs,
    })
}

/// P11 (§4.3, not a figure): e, μ and D/b at ρ̄ = 0.2, M̄ = 4, beside three seeds of the
/// reference case.
fn p11(ctx: &mut Ctx) -> Result<(Vec<Claim>, String)> {
    let d = ctx.runs("B_props")?;
    let r = Rec::all(&d);
    let short = ctx.z.short("B");
    let is_ref = |x: &Rec| {
        x.num("particles.restitution") == 0.8
            && x.num("particles.friction") == 0.7
            && x.num("particles.thickness") == 1e-3
    };
    let refs: Vec<f64> = r
        .iter()
        .filter(|x| is_ref(x))
        .map(|x| x.num("It_ss_over_I0"))
        .collect();
    let mean = refs.iter().sum::<f64>() / refs.len().max(1) as f64;
    let (mn, mx) = refs
        .iter()
        .fold((INF, -INF), |(a, b), &y| (a.min(y), b.max(y)));
    let scatter = (mx - mn) / mean;
    let mut worst: f64 = 0.0;
    let mut parts = vec![];
    let mut bars = vec![];
    for (k, x) in r.iter().filter(|x| !is_ref(x)).enumerate() {
        let dev = rel(x.num("It_ss_over_I0"), mean);
        worst = worst.max(dev.abs());
        let what = if x.num("particles.restitution") != 0.8 {
            format!("e = {}", x.num("particles.restitution"))
        } else if x.num("particles.friction") != 0.7 {
            format!("μ = {}", x.num("particles.friction"))
        } else {
            format!("D/b = {}", g(200e-6 / x.num("particles.thickness")))
        };
        parts.push(format!("{what}: {}", pct(dev)));
        bars.push((k as f64 + 1.0, x.num("It_ss_over_I0")));
    }
    let tol = scatter.max(0.01);
    let mut f = fig(
        "P11: Ī_t^ss for varied e, μ, D/b (ρ̄ = 0.2, M̄ = 4)",
        "variant (1…5: see claims.md)",
        "Ī_t^ss",
        &short,
    );
    f.series.push(markers("variants", bars, 0));
    f.series
        .push(asymptote("reference (mean of 3 seeds)", mean, 0.5, 5.5, 1));
    let png = ctx.png("17a", "p11_properties.png", &f)?;
    Ok((
        vec![Claim::new(
            "P11",
            "Ī_t^ss at ρ̄ = 0.2, M̄ = 4 with e, μ or D/b changed, against the mean of three seeds of the reference case (v̄0 held at 0.304)",
            format!("{}; seed scatter (max − min)/mean {}", parts.join("; "), pct(scatter)),
            "less than 1% effect",
            format!("every |change| ≤ max(1%, seed scatter) = {}", pct(tol)),
            (!parts.is_empty() && scatter.is_finite()).then_some(worst <= tol),
        )],
        png,
    ))
}

fn hw(r: &Rec) -> f64 {
    r.num("column.height") / r.num("column.width")
}

fn c_runs(ctx: &mut Ctx, mu: f64) -> Result<std::rc::Rc<crate::sweep::Done>> {
    ctx.runs(&format!("C_open_mu{mu}"))
}

fn fig_19a(ctx: &mut Ctx) -> Result<FigOut> {
    let z = ctx.z.clone();
    let mu = z.c_mu[0];
    let d = c_runs(ctx, mu)?;
    let dw = ctx.runs("C_walls")?;
    let caption = z.c_caption();
    let short = z.short("C");
    let r = Rec::all(&d);
    let walls = Rec::all(&dw).with("particles.friction", mu);
    let wl = one(&walls, "the constrained column")?;
    let mut f = fig(
        "Fig. 19a: Ī_t against t̂, ρ̄ = 0.4, v̄0 = 0.304, fixed target",
        "t̂",
        "Ī_t",
        &short,
    );
    f.series.push(line(
        "constrained (H/W → 0)",
        columns(&wl.timeseries()?, "t_hat", "It_over_I0"),
        0,
        2,
    ));
    let n = z.c_hw.len();
    let show: Vec<f64> = if n >= 3 {
        vec![z.c_hw[0], z.c_hw[n / 2], z.c_hw[n - 1]]
    } else {
        z.c_hw.clone()
    };
    let pts = xy(&r, hw, |x| x.num("It_ss_over_I0"));
    for (i, &q) in show.iter().enumerate() {
        if let Some(x) = r.iter().find(|x| (hw(x) / q - 1.0).abs() < 0.01) {
            f.series.push(line(
                format!("H/W = {}", g(q)),
                columns(&x.timeseries()?, "t_hat", "It_over_I0"),
                i + 1,
                2,
            ));
        }
    }
    let files = vec![ctx.png("19a", "fig19a.png", &f)?];
    let tall = pts.last().copied().unwrap_or((f64::NAN, f64::NAN));
    let cons = wl.num("It_ss_over_I0");
    let rho = spearman(&pts);
    let claims = vec![
        Claim::new(
            "P12",
            format!("tallest unconstrained column, H/W = {}", g(tall.0)),
            format!("Ī_t^ss = {}", g(tall.1)),
            "H/W = 4: Ī_t^ss ≈ 1 (no bounce)",
            "within ±5% of 1 (at H/W = 4)",
            (tall.1.is_finite() && (tall.0 - 4.0).abs() < 0.05)
                .then(|| (tall.1 - 1.0).abs() <= 0.05),
        ),
        Claim::new(
            "P12",
            "constrained column (side walls)",
            format!("Ī_t^ss = {}", g(cons)),
            "≈ 1.2 for the fully constrained case",
            "within ±10% of 1.2",
            cons.is_finite().then(|| rel(cons, 1.2).abs() <= 0.1),
        ),
        Claim::new(
            "P12",
            format!(
                "trend of Ī_t^ss with H/W (μ = {mu}): Spearman over {} columns",
                pts.len()
            ),
            g(rho),
            "the transmitted momentum increases with decreasing H/W",
            "ρ_s ≤ −0.8",
            rho.is_finite().then(|| rho <= -0.8),
        ),
    ];
    Ok(FigOut {
        title: "Ī_t against t̂ for unconstrained columns of three aspect ratios and the constrained limit".into(),
        caption,
        files,
        claims,
        runs: vec![format!("C_open_mu{mu}"), "C_walls".into()],
    })
}

fn fig_19b(ctx: &mut Ctx) -> Result<FigOut> {
    let z = ctx.z.clone();
    let caption = z.c_caption();
    let short = z.short("C");
    let dw = ctx.runs("C_walls")?;
    let walls = Rec::all(&dw);
    let mut f = fig(
        "Fig. 19b: Ī_t^ss against H/W, ρ̄ = 0.4, v̄0 = 0.304",
        "H/W",
        "Ī_t^ss",
        &short,
    );
    f.legend = LegendPosition::UpperRight;
    let mut curves = vec![];
    let (x0, x1) = (
        z.c_hw.first().copied().unwrap_or(0.0),
        z.c_hw.last().copied().unwrap_or(1.0),
    );
    let mut cons = vec![];
    for (i, &mu) in z.c_mu.iter().enumerate() {
        let d = c_runs(ctx, mu)?;
        let pts = xy(&Rec::all(&d), hw, |x| x.num("It_ss_over_I0"));
        f.series
            .push(markers(format!("unconstrained, μ = {mu}"), pts.clone(), i));
        f.series.push(line("", pts.clone(), i, 1));
        if let Some(w) = walls.with("particles.friction", mu).first() {
            let c = w.num("It_ss_over_I0");
            f.series
                .push(asymptote(format!("constrained, μ = {mu}"), c, x0, x1, i));
            cons.push(c);
        }
        curves.push((mu, pts));
    }
    let files = vec![ctx.png("19b", "fig19b.png", &f)?];
    let mid = |pts: &[(f64, f64)]| {
        let m: Vec<f64> = pts
            .iter()
            .filter(|p| p.0 > x0 && p.0 < x1)
            .map(|p| p.1)
            .collect();
        m.iter().sum::<f64>() / m.len().max(1) as f64
    };
    let (hi_mu, lo_mu) = (&curves[0], &curves[1]);
    let (m_hi, m_lo) = (mid(&hi_mu.1), mid(&lo_mu.1));
    let tall = |pts: &[(f64, f64)]| pts.last().map_or(f64::NAN, |p| p.1);
    let (t_hi, t_lo) = (tall(&hi_mu.1), tall(&lo_mu.1));
    let c_hi = cons.first().copied().unwrap_or(f64::NAN);
    let c_lo = cons.get(1).copied().unwrap_or(f64::NAN);
    let diff = c_hi / t_hi - 1.0;
    let claims = vec![
        Claim::new(
            "P12",
            format!(
                "mean Ī_t^ss over the intermediate H/W ({x0} < H/W < {x1}) for μ = {} and μ = {}",
                hi_mu.0, lo_mu.0
            ),
            format!("{} vs {}", g(m_hi), g(m_lo)),
            "the H/W of the transition to the constrained behaviour decreases with decreasing μ",
            "lower for the lower μ",
            (m_hi.is_finite() && m_lo.is_finite()).then_some(m_lo < m_hi),
        ),
        Claim::new(
            "P12",
            "asymptotes: Ī_t^ss at the largest H/W and of the constrained column, for the two μ",
            format!(
                "H/W = {x1}: {} vs {}; constrained: {} vs {}",
                g(t_hi),
                g(t_lo),
                g(c_hi),
                g(c_lo)
            ),
            "the two asymptotes are unaffected by μ",
            "each pair within ±5%",
            (t_hi.is_finite() && c_hi.is_finite() && c_lo.is_finite())
                .then(|| rel(t_lo, t_hi).abs() <= 0.05 && rel(c_lo, c_hi).abs() <= 0.05),
        ),
        Claim::new(
            "P12",
            format!(
                "constrained over unconstrained (H/W = {x1}) Ī_t^ss, μ = {}",
                hi_mu.0
            ),
            pct(diff),
            "constrained and unconstrained differ by ≤ 30%",
            "≤ 30%",
            diff.is_finite().then_some(diff <= 0.30),
        ),
    ];
    let mut runs: Vec<String> = z.c_mu.iter().map(|m| format!("C_open_mu{m}")).collect();
    runs.push("C_walls".into());
    Ok(FigOut {
        title: "Ī_t^ss against H/W for two friction coefficients".into(),
        caption,
        files,
        claims,
        runs,
    })
}
