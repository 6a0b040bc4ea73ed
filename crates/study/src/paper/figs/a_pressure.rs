//! Problem A, the pressure on the target: Fig. 5b (p̄ against t̄ on a fixed target, P1, P2,
//! P13) and Figs. 9a, 9b (p̄_ss ε_D against ρ̄, e and μ, P2, P3).

use super::common::{
    all_finite, dashed, dev_claim, fig, first_columns, line, list, markers, max_dev, mean, near,
    one, spread, Worst, INF,
};
use crate::paper::claims::{g, pct, rel, slope, Claim};
use crate::paper::data::{columns, name_at, window_mean, xy, Rec, Select};
use crate::paper::{Ctx, FigOut};
use anyhow::Result;
use viz::LegendPosition;

pub fn fig_5b(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("A_5b")?;
    let z = ctx.z.clone();
    let r = Rec::all(&d);
    let caption = z.a_caption(z.a5_end, z.a5_window);
    let short = z.short("A5");
    let dem = one(&r.model("dem"), "DEM")?;
    let fe = r.model("foam-fe");
    let an = r.model("foam-analytic");
    let ts_dem = columns(&dem.timeseries()?, "t_bar", "p_bar");
    let ts_fe = first_columns(&fe, "t_bar", "p_bar")?;
    let ts_an = first_columns(&an, "t_bar", "p_bar")?;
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
            near(p_ss, 1.2, 0.10),
        )
        .because("the paper reads ≈ 1.2 off Fig. 5b to one decimal (±0.05, 4%), and DEM follows Eq. 15 within 5% by its own account: the two margins together"),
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
        )
        .because("the paper gives a direction only (p̄ decreases), so the sign is the check"),
        Claim::new(
            "P1",
            "steady: mean p̄ over the two halves of the window",
            format!("{} and {} ({})", g(h1), g(h2), pct(rel(h2, h1))),
            "steady for t̄ ≥ 2000",
            "halves within ±5%",
            near(h2, h1, 0.05),
        )
        .because("the paper's \"steady\" has no number; 5% is the margin within which it calls DEM, foam FE and Eq. 15 equal, so a drift of that size would be a trend it would have seen"),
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
        )
        .because("the paper's \"peak\" has no height; a peak must stand clear of the steady value by more than the 5% within which the paper calls pressures equal, and 20% asks for four times that"),
        Claim::new(
            "P13",
            "foam FE steady pressure against Eq. 15 (foam analytic run)",
            format!("{} vs {} ({})", g(fe_ss), g(an_ss), pct(rel(fe_ss, an_ss))),
            "the steady pressure of Eq. 15",
            "within ±5%",
            near(fe_ss, an_ss, 0.05),
        )
        .because("the paper's words: the foam FE's steady pressure agrees with Eq. 15 and both lie within 5% of the discrete values"),
        Claim::new(
            "P2",
            "foam FE steady pressure against DEM",
            format!("{} vs {} ({})", g(fe_ss), g(p_ss), pct(rel(fe_ss, p_ss))),
            "excellent agreement",
            "within ±5%",
            near(fe_ss, p_ss, 0.05),
        )
        .because("the paper's words: foam analytic and FE within 5% of the discrete values"),
    ];
    Ok(FigOut::new(
        "p̄ against t̄ on a fixed target (DEM, foam FE, Eq. 15)",
        caption,
        files,
        claims,
    ))
}

/// p̄_ss ε_D of a run.
fn pe(r: &Rec) -> f64 {
    r.num("p_bar_ss") * r.num("eps_d")
}

pub fn fig_9a(ctx: &mut Ctx) -> Result<FigOut> {
    let d = ctx.runs("A_rho")?;
    let z = ctx.z.clone();
    let caption = z.a_caption(z.a_end, z.a_window);
    let short = z.short("A");
    let all_r = Rec::all(&d);
    let mut f = fig("Fig. 9a: p̄_ss ε_D against ρ̄", "ρ̄", "p̄_ss ε_D", &short);
    let mut claims = vec![];
    let mut means = vec![];
    let (mut dev_fe, mut dev_an) = (Worst::default(), Worst::default());
    let mut range = (INF, -INF);
    let mut slopes = vec![];
    for (i, &v) in z.a_v_pair.iter().enumerate() {
        let r = all_r.with("column.normalised_velocity", v);
        let rho = |x: &Rec| x.num("column.relative_density");
        let dem = xy(&r.model("dem"), rho, pe);
        let fe = xy(&r.model("foam-fe"), rho, pe);
        let an = xy(&r.model("foam-analytic"), rho, pe);
        f.series
            .push(markers(format!("DEM, v̄0 = {v}"), dem.clone(), i));
        f.series
            .push(line(format!("foam FE, v̄0 = {v}"), fe.clone(), i, 2));
        f.series
            .push(dashed(format!("foam analytic, v̄0 = {v}"), an.clone(), i));
        for &(_, y) in &dem {
            range = (range.0.min(y), range.1.max(y));
        }
        let dr = r.model("dem");
        let at = |x: f64| name_at(&dr, "column.relative_density", x);
        dev_fe = dev_fe.merge(max_dev(&fe, &dem, at));
        dev_an = dev_an.merge(max_dev(&an, &dem, at));
        slopes.push((v, slope(&dem)));
        means.push(mean(&dem.iter().map(|p| p.1).collect::<Vec<_>>()));
    }
    f.y_range = Some((0.6, 1.2));
    let files = vec![ctx.png("9a", "fig9a.png", &f)?];
    // "≈ 1" is the paper's shorthand, not a tolerance: Eq. 15 itself gives 0.76–0.87 over the
    // figure's range, so each DEM run is judged against Eq. 15 (the foam analytic check below).
    let _ = range;
    claims.push(Claim::new(
        "P2",
        "slope of p̄_ss ε_D against ρ̄ (least squares, DEM)",
        list(&slopes, |(v, s)| format!("v̄0 = {v}: {}", g(*s))),
        "decreases slightly with ρ̄",
        "slope < 0 at both v̄0",
        all_finite(slopes.iter().map(|p| p.1), |s| s < 0.0),
    )
    .because("the paper gives a direction (\"decreases slightly\") without a size: the sign of the least-squares slope"));
    claims.push(
        Claim::new(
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
        )
        .because("the paper gives a direction without a size: the sign"),
    );
    claims.push(dev_claim(
        "P2",
        "largest |Eq. 15 (foam analytic)/DEM − 1| over the runs, run by run",
        dev_an,
        "within 5%",
        5,
        "the paper's words: DEM follows Eq. 15 within 5% (at its reference point its own values, ≈ 1.2 against 1.257, are 4.75% apart, so seed scatter has little room)",
    ));
    claims.push(dev_claim(
        "P2",
        "largest |foam FE/DEM − 1| over the runs",
        dev_fe,
        "within 5%",
        5,
        "the paper's words (foam analytic and FE within 5% of the discrete values)",
    ));
    Ok(FigOut::new(
        "p̄_ss ε_D against ρ̄ for two v̄0 (DEM, foam FE, Eq. 15)",
        caption,
        files,
        claims,
    ))
}

pub fn fig_9b(ctx: &mut Ctx) -> Result<FigOut> {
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
        claims.push(spread_claim(
            format!("effect of e on p̄_ss ε_D at v̄0 = {v}: (max − min)/mean over e = {e0}…{e1}"),
            spread(&dem.iter().map(|p| p.1).collect::<Vec<_>>()),
            "e has a negligible effect",
        ));
    }
    f.y_range = Some((0.6, 1.2));
    let mu = xy(&Rec::all(&dm), |x| x.num("particles.friction"), pe);
    claims.push(spread_claim(
        format!(
            "effect of μ on p̄_ss ε_D at v̄0 = 0.304: (max − min)/mean over μ = {:?}",
            z.a_mu
        ),
        spread(&mu.iter().map(|p| p.1).collect::<Vec<_>>()),
        "similarly negligible (not shown)",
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
    Ok(FigOut::new(
        "p̄_ss ε_D against e for two v̄0, and against μ",
        caption,
        files,
        claims,
    ))
}

/// P3: a property changes p̄_ss ε_D by at most 5% ((max − min)/mean, from [`spread`]).
fn spread_claim(check: String, (mn, mx, s): (f64, f64, f64), paper: &str) -> Claim {
    Claim::new(
        "P3",
        check,
        format!("{} ({} to {})", pct(s), g(mn), g(mx)),
        paper,
        "≤ 5%",
        s.is_finite().then_some(s <= 0.05),
    )
    .because("the paper's \"negligible\" has no number; 5% is the margin within which it calls the foam models and DEM equal, so an effect below it could not be seen in its figures")
}
