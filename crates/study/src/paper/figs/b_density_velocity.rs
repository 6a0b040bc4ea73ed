//! Problem B on its other axes: Fig. 14b (Ī_t^ss against ρ̄ on a fixed target, P7, P13),
//! Figs. 17a, 17b (Ī_t^ss against v̄0, P10, P13) and the check of P11 (e, μ and D/b, no paper
//! figure; drawn beside Fig. 17a).

use super::common::{
    all_finite, asymptote, dev_claim, fig, line, list, markers, max_dev, mbar_label, mean, spread,
    Worst,
};
use crate::paper::claims::{g, pct, rel, slope, spearman, Claim};
use crate::paper::data::{name_at, xy, Rec, Select};
use crate::paper::{Ctx, FigOut};
use anyhow::Result;

pub fn fig_14b(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("B_fixed")?;
    let z = ctx.z.clone();
    let caption = z.b_caption();
    let short = z.short("B");
    let r = Rec::all(&d);
    let dem = it_ss_against(&r.model("dem"), "column.relative_density");
    let fe = it_ss_against(&r.model("foam-fe"), "column.relative_density");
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
    let dr = r.model("dem");
    let dev = max_dev(&fe, &dem, |x| name_at(&dr, "column.relative_density", x));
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
        )
        .because("a monotone trend read through noise: ρ_s ≥ 0.8 over 5 runs lets two of the four neighbouring pairs swap but not a reversed half"),
        Claim::new(
            "P7",
            format!("Ī_t^ss at ρ̄ = {}", last.0),
            g(last.1),
            "≈ 1.35 at ρ̄ = 0.5",
            "within ±5% of 1.35 (at ρ̄ = 0.5)",
            (last.1.is_finite() && last.0 == 0.5).then(|| rel(last.1, 1.35).abs() <= 0.05),
        )
        .because("the paper's ≈ 1.35, read off Fig. 14b, with its 5% margin of agreement between models and DEM"),
        dev_claim(
            "P13",
            "largest |Ī_t^ss foam FE/DEM − 1| over ρ̄",
            dev,
            "the foam model's predictions agree",
            5,
            "the paper's words for the foam analogue (within 5% of the discrete values, P2)",
        ),
    ];
    Ok(FigOut::new(
        "Ī_t^ss on a fixed target against ρ̄",
        caption,
        files,
        claims,
    ))
}

/// (x, Ī_t^ss) of runs, x the axis `key`, sorted by x.
fn it_ss_against(recs: &[Rec], key: &str) -> Vec<(f64, f64)> {
    xy(recs, |x| x.num(key), |x| x.num("It_ss_over_I0"))
}

pub fn fig_17(ctx: &mut Ctx, id: &str) -> Result<FigOut> {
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
    let mut fe_dev = Worst::default();
    for (i, &m) in z.b_v_mbar.iter().enumerate() {
        let rm = r.with("target.mass_ratio", m);
        let dem = it_ss_against(&rm.model("dem"), "column.normalised_velocity");
        let fe = it_ss_against(&rm.model("foam-fe"), "column.normalised_velocity");
        f.series
            .push(markers(format!("DEM, {}", mbar_label(m)), dem.clone(), i));
        f.series.push(line(
            format!("foam FE, {}", mbar_label(m)),
            fe.clone(),
            i,
            2,
        ));
        let dr = rm.model("dem");
        fe_dev = fe_dev.merge(max_dev(&fe, &dem, |x| {
            name_at(&dr, "column.normalised_velocity", x)
        }));
        spreads.push((m, spread(&dem.iter().map(|p| p.1).collect::<Vec<_>>()).2));
        let rise =
            dem.last().map_or(f64::NAN, |p| p.1) / dem.first().map_or(f64::NAN, |p| p.1) - 1.0;
        slopes.push((m, slope(&dem), rise));
    }
    let mut files = vec![ctx.png(id, &format!("fig{id}.png"), &f)?];
    let mut claims = vec![];
    if id == "17a" {
        // ρ̄ = 0.4's rise over v̄0 at the same M̄ (the same sweep), the yardstick of
        // "negligible".
        let dense = Rec::all(&d).with("column.relative_density", 0.4);
        let against: Vec<(f64, f64, f64)> = spreads
            .iter()
            .filter(|(m, _)| *m >= 8.0)
            .map(|&(m, s)| {
                let dem = it_ss_against(
                    &dense.with("target.mass_ratio", m).model("dem"),
                    "column.normalised_velocity",
                );
                let rise = dem.last().map_or(f64::NAN, |p| p.1)
                    / dem.first().map_or(f64::NAN, |p| p.1)
                    - 1.0;
                (m, s, rise)
            })
            .collect();
        claims.push(
            Claim::new(
                "P10",
                format!(
                    "M̄ ≥ 8: (max − min)/mean of Ī_t^ss over v̄0 = {:?} at ρ̄ = 0.1, against its rise over the same v̄0 at ρ̄ = 0.4 (DEM)",
                    z.b_v
                ),
                list(&against, |(m, s, r)| {
                    format!("{}: {} against {}", mbar_label(*m), pct(*s), pct(*r))
                }),
                "negligible dependence upon v̄0 (ρ̄ = 0.1); increases slightly with v̄0 (ρ̄ = 0.4)",
                "spread at ρ̄ = 0.1 below the rise at ρ̄ = 0.4, for every M̄ ≥ 8",
                (!against.is_empty())
                    .then(|| all_finite(against.iter().map(|p| p.2 - p.1), |d| d > 0.0))
                    .flatten(),
            )
            .because("the paper gives no number for \"negligible\"; it contrasts ρ̄ = 0.1 with ρ̄ = 0.4, so the one is measured against the other"),
        );
        let (c, png) = p11(ctx)?;
        claims.extend(c);
        files.push(png);
    } else {
        let big: Vec<&(f64, f64, f64)> = slopes.iter().filter(|s| s.0 >= 8.0).collect();
        claims.push(Claim::new(
            "P10",
            "ρ̄ = 0.4: least-squares slope of Ī_t^ss against v̄0 for M̄ ≥ 8 (DEM)",
            list(&big, |(m, s, rise)| {
                format!("{}: slope {}, rise {}", mbar_label(*m), g(*s), pct(*rise))
            }),
            "increases slightly with v̄0, especially for M̄ ≥ 8",
            "slope > 0 for every M̄ ≥ 8",
            (!big.is_empty()).then(|| big.iter().all(|s| s.1 > 0.0)),
        )
        .because("the paper gives a direction (\"increases slightly\") without a size: the sign of the least-squares slope"));
    }
    claims.push(dev_claim(
        "P13",
        format!("largest |Ī_t^ss foam FE/DEM − 1| at ρ̄ = {rho}"),
        fe_dev,
        "the foam model mimics the discrete calculations over v̄0",
        5,
        "the paper's words for the foam analogue (within 5% of the discrete values, P2)",
    ));
    Ok(FigOut::new(
        format!("Ī_t^ss against v̄0 for three M̄, ρ̄ = {rho}"),
        caption,
        files,
        claims,
    ))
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
    let reference = mean(&refs);
    let (_, _, scatter) = spread(&refs);
    let mut worst: f64 = 0.0;
    let mut parts = vec![];
    let mut bars = vec![];
    // D/b at fixed v̄0 is an exact similarity of the 2D model (every mass and every force
    // scale with b; `crates/case/tests/similarity.rs` proves the normalised series identical),
    // so its runs are drawn but not judged: a check that holds by construction measures nothing.
    let varies_b = |x: &Rec| {
        x.num("particles.restitution") == 0.8
            && x.num("particles.friction") == 0.7
            && x.num("particles.thickness") != 1e-3
    };
    for (k, x) in r.iter().filter(|x| !is_ref(x)).enumerate() {
        let dev = rel(x.num("It_ss_over_I0"), reference);
        bars.push((k as f64 + 1.0, x.num("It_ss_over_I0")));
        if varies_b(x) {
            continue;
        }
        worst = if dev.is_finite() {
            worst.max(dev.abs())
        } else {
            f64::NAN
        };
        let what = if x.num("particles.restitution") != 0.8 {
            format!("e = {}", x.num("particles.restitution"))
        } else if x.num("particles.friction") != 0.7 {
            format!("μ = {}", x.num("particles.friction"))
        } else {
            format!("D/b = {}", g(200e-6 / x.num("particles.thickness")))
        };
        parts.push(format!("{what}: {}", pct(dev)));
    }
    let tol = scatter.max(0.01);
    let mut f = fig(
        "P11: Ī_t^ss for varied e, μ, D/b (ρ̄ = 0.2, M̄ = 4)",
        "variant (1…5: see claims.md)",
        "Ī_t^ss",
        &short,
    );
    f.series.push(markers("variants", bars, 0));
    f.series.push(asymptote(
        "reference (mean of 3 seeds)",
        reference,
        0.5,
        5.5,
        1,
    ));
    let png = ctx.png("17a", "p11_properties.png", &f)?;
    Ok((
        vec![Claim::new(
            "P11",
            "Ī_t^ss at ρ̄ = 0.2, M̄ = 4 with e or μ changed, against the mean of three seeds of the reference case (v̄0 held at 0.304); D/b is not judged: at fixed v̄0 it is an exact similarity of the 2D model (crates/case/tests/similarity.rs)",
            format!("{}; seed scatter (max − min)/mean {}", parts.join("; "), pct(scatter)),
            "less than 1% effect",
            format!("every |change| ≤ max(1%, seed scatter) = {}", pct(tol)),
            (!parts.is_empty() && scatter.is_finite() && worst.is_finite())
                .then_some(worst <= tol),
        )
        .because("the paper's 1%, widened to the measured scatter of three seeds of the reference case where that is larger (a difference below the seed scatter cannot be seen)")],
        png,
    ))
}
