//! Problem C, columns of finite width on a fixed target: Fig. 19a (Ī_t against t̂ for three
//! aspect ratios and the constrained limit, P12) and Fig. 19b (Ī_t^ss against H/W for two
//! friction coefficients, P12).

use super::common::{asymptote, fig, line, markers, mean, near, one};
use crate::paper::claims::{g, pct, rel, spearman, Claim};
use crate::paper::data::{columns, xy, Rec, Select};
use crate::paper::{Ctx, FigOut};
use crate::sweep::Done;
use anyhow::Result;
use std::rc::Rc;
use viz::LegendPosition;

/// H/W of a run.
fn hw(r: &Rec) -> f64 {
    r.num("column.height") / r.num("column.width")
}

/// The unconstrained columns with particle friction μ.
fn c_runs(ctx: &mut Ctx, mu: f64) -> Result<Rc<Done>> {
    ctx.runs(&format!("C_open_mu{mu}"))
}

pub fn fig_19a(ctx: &mut Ctx) -> Result<FigOut> {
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
        )
        .because("the paper's \"≈ 1 (no bounce)\" with its 5% margin of agreement"),
        Claim::new(
            "P12",
            "constrained column (side walls)",
            format!("Ī_t^ss = {}", g(cons)),
            "≈ 1.2 for the fully constrained case",
            "within ±10% of 1.2",
            near(cons, 1.2, 0.1),
        )
        .because("the paper's ≈ 1.2, a one-decimal reading (±0.05, 4%), with its 5% margin of agreement"),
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
        )
        .because("a monotone trend read through noise: |ρ_s| ≥ 0.8 over 5 columns lets two of the four neighbouring pairs swap but not a reversed half"),
    ];
    Ok(FigOut::new(
        "Ī_t against t̂ for unconstrained columns of three aspect ratios and the constrained limit",
        caption,
        files,
        claims,
    ))
}

pub fn fig_19b(ctx: &mut Ctx) -> Result<FigOut> {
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
        mean(
            &pts.iter()
                .filter(|p| p.0 > x0 && p.0 < x1)
                .map(|p| p.1)
                .collect::<Vec<_>>(),
        )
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
        )
        .because("the paper gives a direction (the transition moves to smaller H/W) without a size: the order of the two means"),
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
        )
        .because("the paper's \"unaffected\" has no number; 5% is its margin of agreement between models and DEM"),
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
        )
        .because("the paper's own bound"),
    ];
    Ok(FigOut::new(
        "Ī_t^ss against H/W for two friction coefficients",
        caption,
        files,
        claims,
    ))
}
