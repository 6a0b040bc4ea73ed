//! Problem B over the mass ratio (sweep `B_M`): Fig. 13 (Ī_t and p̄ against t̂, P5, P13),
//! Fig. 14a (Ī_t^ss against M̄ with the fit of Eq. 20, P6, P13), Fig. 15 (Ī_t^ss and Ī_R^ss,
//! P8) and Fig. 16 (t̂_ss against M̄ with Eq. 23, P9, P13).

use super::common::{
    all_finite, asymptote, dashed, dev_claim, fig, lg_mbar_curve, lg_mbar_range, line, list, lm,
    markers, mbar_label, mean, near, once, one, Worst, INF,
};
use crate::paper::claims::{all, g, spearman, Claim};
use crate::paper::data::{columns, window_mean, xy, Rec, Select};
use crate::paper::{Ctx, FigOut, Scale, Sizes};
use crate::sweep::fit::{fit_e_eff, share};
use anyhow::Result;
use viz::{Figure, LegendPosition};

/// The mass ratios of Fig. 13: 1, the largest finite one up to 16, and ∞.
fn fig13_mbars(z: &Sizes) -> Vec<f64> {
    let big = z
        .b_mbar
        .iter()
        .copied()
        .filter(|m| m.is_finite() && *m <= 16.0)
        .fold(1.0, f64::max);
    vec![1.0, big, INF]
}

pub fn fig_13(ctx: &mut Ctx) -> Result<FigOut> {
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
    let mut fe_dev = Worst::default();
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
        let fe = rm.model("foam-fe").first().copied();
        if let Some(fe) = fe {
            fa.series.push(dashed(
                format!("foam FE, {}", mbar_label(m)),
                columns(&fe.timeseries()?, "t_hat", "It_over_I0"),
                i,
            ));
        }
        fe_dev.add(
            fe.map(|fe| fe.num("It_ss_over_I0")),
            dem.num("It_ss_over_I0"),
            dem.name(),
        );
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
        near(vt1, 0.5, 0.1),
    )
    .because("the paper's \"approximately\": Eq. 20 at M̄ = 1 gives v_t/v0 = (1 + e_eff)/2, 0.5 for a plastic collision; 10% admits e_eff up to 0.1, the low end of the paper's 0–0.35"));
    let by_mbar = |(m, x): &(f64, f64)| format!("{}: {}", mbar_label(*m), g(*x));
    claims.push(Claim::new(
        "P5",
        "p̄ at t̂ → 0: mean over 0 < t̂ ≤ 0.05 (DEM)",
        list(&p0s, by_mbar),
        "p̄ ≈ 1.5 at t̂ = 0 for all three M̄",
        "each within ±20% of 1.5",
        all(&p0s
            .iter()
            .map(|(_, p)| near(*p, 1.5, 0.2))
            .collect::<Vec<_>>()),
    )
    .because("the paper reads ≈ 1.5 off the start of Fig. 13's histories, where p̄ is an impact transient (Fig. 5b's inset swings by tens of per cent): 20%, four times the 5% the paper uses for steady values"));
    let fixed = ratios.last().map_or(f64::NAN, |r| r.1);
    claims.push(Claim::new(
        "P5",
        "fixed target: mean p̄ over 0.3 < t̂ ≤ 0.6 over mean over 0 < t̂ ≤ 0.15 (DEM)",
        g(fixed).to_string(),
        "remains approximately constant",
        "ratio within ±15% of 1",
        fixed.is_finite().then(|| (fixed - 1.0).abs() <= 0.15),
    )
    .because("no number in the paper: two short windows of a noisy history are compared, so three times the 5% the paper uses for steady pressures"));
    let free: Vec<Option<bool>> = ratios[..ratios.len() - 1]
        .iter()
        .map(|(_, q)| (q.is_finite() && fixed.is_finite()).then_some(*q < fixed))
        .collect();
    let light = ratios.first().map_or(f64::NAN, |r| r.1);
    claims.push(Claim::new(
        "P5",
        "free targets: the same ratio (DEM)",
        list(&ratios, by_mbar),
        "decreases with t̂ (soft catch)",
        "below the fixed target's for every free M̄, and < 0.85 for M̄ = 1",
        all(&[all(&free), light.is_finite().then_some(light < 0.85)]),
    )
    .because("a direction (p̄ falls with t̂) measured against the fixed target; for M̄ = 1 the fall must leave the fixed target's ±15% band"));
    claims.push(dev_claim(
        "P13",
        "largest |Ī_t^ss foam FE/DEM − 1| over the mass ratios",
        fe_dev,
        "excellent agreement (Fig. 13a)",
        5,
        "the paper's words for the foam analogue (within 5% of the discrete values, P2)",
    ));
    Ok(FigOut::new(
        "Ī_t and p̄ against t̂ for three mass ratios",
        caption,
        files,
        claims,
    ))
}

pub fn fig_14a(ctx: &mut Ctx) -> Result<FigOut> {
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
    let (x0, x1) = lg_mbar_range(&z);
    let mut claims = vec![];
    let mut fits = vec![];
    let mut steps = vec![];
    let mut big_means = vec![];
    let mut fe_dev = Worst::default();
    for (i, &rho) in z.b_rho.iter().enumerate() {
        let r = all_r.with("column.relative_density", rho);
        let dem = r.model("dem");
        let fe = r.model("foam-fe");
        dem_fe_against_lm(&mut f, i, rho, &dem, &fe, "It_ss_over_I0");
        let data: Vec<(f64, f64)> = dem
            .iter()
            .map(|x| (x.num("target.mass_ratio"), x.num("It_ss_over_I0")))
            .collect();
        if let Some(fit) = fit_e_eff(&data) {
            let curve = lg_mbar_curve(x0, x1, |m| Some(share(m) * (1.0 + fit.e_eff)));
            f.series
                .push(dashed(once(i, "Eq. 20 fit (dashed)"), curve, i));
            fits.push((rho, fit));
        }
        if let Some(fx) = dem.with("target.mass_ratio", INF).first() {
            f.series.push(asymptote(
                once(i, "DEM, M̄ → ∞ (dotted)"),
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
        big_means.push((rho, mean(&big)));
        for dm in &dem {
            let m = dm.num("target.mass_ratio");
            let model = fe.iter().find(|x| x.num("target.mass_ratio") == m);
            fe_dev.add(
                model.map(|x| x.num("It_ss_over_I0")),
                dm.num("It_ss_over_I0"),
                dm.name(),
            );
        }
    }
    let files = vec![ctx.png("14a", "fig14a.png", &f)?];
    let by_rho = |(r, s): &(f64, f64)| format!("ρ̄ = {r}: {}", g(*s));
    claims.push(Claim::new(
        "P6",
        "rise with M̄: smallest change of Ī_t^ss between neighbouring M̄ (DEM, M̄ → ∞ last)",
        list(&steps, by_rho),
        "Ī_t^ss increases with increasing M̄",
        "≥ −0.01 (no drop beyond noise) for every ρ̄",
        all_finite(steps.iter().map(|p| p.1), |s| s >= -0.01),
    )
    .because("1% of I_0 is the band that defines the steady state (docs/physics.md §5.4): a smaller change of Ī_t^ss between neighbours is not resolved"));
    claims.push(
        Claim::new(
            "P6",
            "rise with ρ̄: mean Ī_t^ss over M̄ ≥ 4 (DEM)",
            list(&big_means, by_rho),
            "Ī_t^ss increases with increasing ρ̄",
            "increasing in ρ̄",
            Some(big_means.windows(2).all(|w| w[1].1 > w[0].1)),
        )
        .because("the paper gives a direction without a size: the sign"),
    );
    claims.push(Claim::new(
        "P6",
        "least-squares fit of Eq. 20 to the DEM Ī_t^ss(M̄) per ρ̄ (also in runs/B_M/fits.csv)",
        list(&fits, |(r, fit)| {
            format!("ρ̄ = {r}: {} ± {}", g(fit.e_eff), g(fit.std_error))
        }),
        "e_eff between 0 and 0.35 depending on ρ̄",
        "every e_eff in [−0.03, 0.38] and rising with ρ̄",
        (!fits.is_empty()).then(|| {
            fits.iter().all(|(_, f)| (-0.03..=0.38).contains(&f.e_eff))
                && fits.windows(2).all(|w| w[1].1.e_eff > w[0].1.e_eff)
        }),
    )
    .because("the paper's 0–0.35, widened by 0.03 on each side: Ī_t^ss → 1 + e_eff as M̄ → ∞ (Eq. 20), so 0.03 is 3% of I_0, three times the 1% band of the steady state"));
    claims.push(dev_claim(
        "P13",
        "largest |Ī_t^ss foam FE/DEM − 1| over ρ̄ and M̄",
        fe_dev,
        "the foam model mimics the discrete calculations with remarkable accuracy",
        5,
        "the paper's words for the foam analogue (within 5% of the discrete values, P2)",
    ));
    Ok(FigOut::new(
        "Ī_t^ss against M̄ for three ρ̄, with the fit of Eq. 20",
        caption,
        files,
        claims,
    ))
}

pub fn fig_15(ctx: &mut Ctx) -> Result<FigOut> {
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
    let big_m = if z.scale == Scale::Tiny { 4.0 } else { 16.0 };
    let large: Vec<Rec> = r
        .iter()
        .filter(|x| x.num("target.mass_ratio") >= big_m)
        .copied()
        .collect();
    let ib = list(&small, |x| {
        format!(
            "{}: {}",
            mbar_label(x.num("target.mass_ratio")),
            g(x.num("Ib_ss_over_I0"))
        )
    });
    let ir_it = list(&large, |x| {
        format!(
            "{}: Ī_R = {}, Ī_t = {}",
            mbar_label(x.num("target.mass_ratio")),
            g(x.num("IR_ss_over_I0")),
            g(x.num("It_ss_over_I0"))
        )
    });
    let claims = vec![
        Claim::new(
            "P8",
            "small M̄ (≤ 1): bounced-back momentum Ī_b^ss = Ī_t^ss + Ī_R^ss − 1 (DEM)",
            ib,
            "I_t + I_R ≈ I_0: no bounce-back",
            "|Ī_b^ss| ≤ 0.03 for each",
            (!small.is_empty()).then(|| small.iter().all(|x| x.num("Ib_ss_over_I0").abs() <= 0.03)),
        )
        .because("no number in the paper (\"≈\"): 3% of I_0, three times the 1% band within which I_t^ss itself is defined (docs/physics.md §5.4)"),
        Claim::new(
            "P8",
            format!("large M̄ (≥ {big_m}, and ∞): Ī_R^ss and Ī_t^ss (DEM)"),
            ir_it,
            "I_R ≈ 0 and I_t > I_0",
            "Ī_R^ss ≤ 0.03 and Ī_t^ss > 1 for each",
            (!large.is_empty()).then(|| {
                large
                    .iter()
                    .all(|x| x.num("IR_ss_over_I0") <= 0.03 && x.num("It_ss_over_I0") > 1.0)
            }),
        )
        .because("the same 3% of I_0 for \"I_R ≈ 0\"; I_t > I_0 is the paper's own inequality"),
    ];
    Ok(FigOut::new(
        "Ī_t^ss and Ī_R^ss against M̄",
        caption,
        files,
        claims,
    ))
}

pub fn fig_16(ctx: &mut Ctx) -> Result<FigOut> {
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
    let (x0, x1) = lg_mbar_range(&z);
    // (Eq. 23, DEM) for the trend; DEM against the foam FE, which has the finite modulus.
    let mut trend = vec![];
    let mut eq23_missing = 0;
    let mut dev_fe = Worst::default();
    for (i, &rho) in z.b_rho.iter().enumerate() {
        let r = all_r.with("column.relative_density", rho);
        let dem = r.model("dem");
        let fe = r.model("foam-fe");
        dem_fe_against_lm(&mut f, i, rho, &dem, &fe, "t_hat_ss");
        let eps = dem.first().map_or(f64::NAN, |x| x.num("eps_d"));
        let curve = lg_mbar_curve(x0, x1, |m| {
            foam::closed::plastic_collision_time(eps, m).ok()
        });
        f.series.push(dashed(once(i, "Eq. 23 (dashed)"), curve, i));
        for dm in &dem {
            let m = dm.num("target.mass_ratio");
            let e = dm.num("eps_d");
            let eq23 = if m.is_infinite() {
                Ok(e)
            } else {
                foam::closed::plastic_collision_time(e, m)
            };
            let t_dem = dm.num("t_hat_ss");
            match eq23 {
                Ok(t) if t_dem.is_finite() => trend.push((t, t_dem)),
                _ => eq23_missing += 1,
            }
            let o = fe.iter().find(|x| x.num("target.mass_ratio") == m);
            dev_fe.add(o.map(|o| o.num("t_hat_ss")), t_dem, dm.name());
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
        dev_claim(
            "P9",
            "largest |t̂_ss foam FE/DEM − 1| (the foam FE has the sand's finite modulus; also P13: the foam FE reproduces t̂_ss)",
            dev_fe,
            "t̂_ss as predicted by Eq. 23 is largely consistent with the discrete predictions",
            15,
            "the paper gives no number (\"largely consistent\"); 15% is this project's reading of \"largely\", fixed before the runs were judged",
        ),
        Claim::new(
            "P9",
            format!(
                "trend: Spearman of DEM t̂_ss against Eq. 23 (each run's ε_D; ε_D for M̄ → ∞) over {} runs",
                trend.len()
            ),
            g(spearman(&trend)),
            "t̂_ss as predicted by Eq. 23 is largely consistent with the discrete predictions",
            "ρ_s ≥ 0.8",
            (eq23_missing == 0 && trend.len() >= 3).then(|| spearman(&trend) >= 0.8),
        )
        .because("Eq. 23 is the E → ∞ limit: a finite modulus delays the steady state by about √(ρ_m v0²/E), 10–40% over ρ̄ = 0.1–0.4, so Eq. 23 is held to the trend only; 0.8 asks for a clearly monotone relation"),
        Claim::new(
            "P9",
            "ρ̄ dependence: mass ratios at which t̂_ss falls with ρ̄ (DEM), as ε_D(ρ̄) does",
            format!("{ordered} of {total}"),
            "the effect of ρ̄ arises through ε_D",
            "all",
            (total > 0).then_some(ordered == total),
        )
        .because("the paper gives a direction (through ε_D, t̂_ss falls as ρ̄ rises) without a size: the order at each M̄"),
    ];
    Ok(FigOut::new(
        "t̂_ss against M̄ for three ρ̄ (DEM, foam FE, Eq. 23)",
        caption,
        files,
        claims,
    ))
}

/// DEM markers and a foam FE line of the summary value `key` against log₁₀ M̄, for the runs
/// at one density (curve `i`).
fn dem_fe_against_lm(f: &mut Figure, i: usize, rho: f64, dem: &[Rec], fe: &[Rec], key: &str) {
    f.series.push(markers(
        format!("DEM, ρ̄ = {rho}"),
        xy(dem, lm, |x| x.num(key)),
        i,
    ));
    f.series.push(line(
        once(i, "foam FE (solid)"),
        xy(fe, lm, |x| x.num(key)),
        i,
        2,
    ));
}
