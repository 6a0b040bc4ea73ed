//! The figures of a run (`DIR/figures/*.png`) and of `sandslug compare`, drawn with
//! `viz::line_figure` in the paper's normalised quantities:
//!
//! * `pressure.png`: p̄ vs t̄ (Fig. 5b), with Eq. (15) for a fixed target and the foam curves;
//! * `impulse.png`: Ī_t vs t̂ (Fig. 13a), finite columns, with Eq. (22) for a free target;
//! * `target_velocity.png`: v_t/v₀ vs t̂, free targets;
//! * `profiles.png`: ⟨v₂⟩/v₀ vs x₂/D at the profile times (Fig. 7), DEM runs;
//! * `shock.png`: the steady window's profiles in the frame of the front, their average and
//!   the crossings that give the shock width (§3.3), DEM runs with a shock in the window.

use anyhow::Result;
use case::profile::Profile;
use case::series::Row;
use case::spec::{Case, Height, ModelKind, Sides, TargetSpec};
use viz::plot::Marker;
use viz::{Colormap, ColourBar, Figure, LegendPosition, Series, Style};

/// Width and height of every line figure [px].
pub const FIGURE_PX: (u32, u32) = (900, 600);

/// Most markers drawn per DEM series (longer records are binned).
const MAX_MARKERS: usize = 150;

/// One model's record to draw.
#[derive(Clone, Copy)]
pub struct Curve<'a> {
    /// The model (DEM is drawn with markers, foam FE as a line, foam closed forms dashed).
    pub model: ModelKind,
    /// Its rows.
    pub rows: &'a [Row],
}

/// A rendered figure.
pub struct FigureFile {
    /// Path relative to the run folder, e.g. `figures/pressure.png`.
    pub file: String,
    /// What it shows.
    pub caption: String,
    /// PNG bytes.
    pub png: Vec<u8>,
}

fn fmt_num(v: f64) -> String {
    // Times recorded at the first step at or after a requested time read as that time.
    if (v - v.round()).abs() <= 5e-3 * v.abs().max(1.0) && v.abs() < 1e7 {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    }
}

/// The caption every figure carries: W, H, ρ̄, v̄₀, sides, target and the scale.
pub fn caption(c: &Case) -> String {
    let d = c.diameter;
    let h = match c.height {
        Height::Finite(h) => format!("H = {} D", fmt_num(h / d)),
        Height::SemiInfinite => format!(
            "H semi-infinite ({} D simulated)",
            fmt_num((c.simulated_height() / d).round())
        ),
    };
    let sides = match c.sides {
        Sides::Walls => format!("side walls (μ = {})", c.file.side_walls.friction),
        Sides::Periodic => "periodic sides".into(),
        Sides::Open => "no side walls".into(),
    };
    let target = match c.target {
        TargetSpec::Fixed => "fixed target".to_string(),
        TargetSpec::Free { areal_mass } => format!(
            "free target M̄ = {}",
            fmt_num(areal_mass / c.areal_mass().unwrap_or(f64::NAN))
        ),
        TargetSpec::Sandwich(s) => format!(
            "sandwich target (m_f = {}, m_b = {} kg/m², core {} mm, σ_c = {} MPa, back {})",
            fmt_num(s.front_areal_mass),
            fmt_num(s.back_areal_mass),
            fmt_num(1e3 * s.core.thickness),
            fmt_num(1e-6 * s.core.crush_stress),
            match s.back {
                foam::sandwich::Back::Free => "free",
                foam::sandwich::Back::Supported => "supported",
            }
        ),
    };
    let w = c.width / d;
    let scale = if w >= 500.0 {
        "paper scale"
    } else {
        "quick scale (paper: W = 500 D)"
    };
    format!(
        "W = {} D, {h}, ρ̄ = {}, v̄₀ = {:.3}, {sides}, {target}; {scale}",
        fmt_num(w),
        c.rel_density,
        c.v0 / c.file.velocity_scale()
    )
}

fn label(m: ModelKind) -> &'static str {
    match m {
        ModelKind::Dem => "discrete (DEM)",
        ModelKind::FoamFe => "foam FE",
        ModelKind::FoamAnalytic => "foam analytic",
    }
}

fn series(m: ModelKind, label: String, points: Vec<(f64, f64)>) -> Series {
    match m {
        ModelKind::Dem => Series {
            style: Style::Markers {
                shape: Marker::Circle,
                size_px: 3,
            },
            ..Series::markers(label, points)
        }
        .with_colour([0, 0, 0]),
        ModelKind::FoamFe => Series::line(label, points).with_colour([0, 114, 178]),
        ModelKind::FoamAnalytic => Series::dashed(label, points).with_colour([213, 94, 0]),
    }
}

/// p̄ at the mid-point of each interval; DEM records longer than [`MAX_MARKERS`] are merged
/// into bins (impulse over the bin / its length, so the mean is kept exactly).
fn p_bar_points(c: &Case, curve: &Curve) -> Vec<(f64, f64)> {
    let rows = curve.rows;
    if rows.len() < 2 {
        return vec![];
    }
    let bin = if curve.model == ModelKind::Dem {
        (rows.len() - 1).div_ceil(MAX_MARKERS).max(1)
    } else {
        1
    };
    let norm = c.rel_density * c.density * c.v0 * c.v0;
    let tu = c.t_bar_unit();
    let mut pts = vec![];
    let mut k = 0;
    while k + 1 < rows.len() {
        let j = (k + bin).min(rows.len() - 1);
        let (a, b) = (rows[k], rows[j]);
        if b.t > a.t {
            let p = (b.it - a.it) / (b.t - a.t);
            pts.push((0.5 * (a.t + b.t) / tu, p / norm));
        }
        k = j;
    }
    pts
}

fn thinned(curve: &Curve, f: impl Fn(&Row) -> Option<(f64, f64)>) -> Vec<(f64, f64)> {
    let stride = if curve.model == ModelKind::Dem {
        curve.rows.len().div_ceil(MAX_MARKERS).max(1)
    } else {
        1
    };
    let n = curve.rows.len();
    curve
        .rows
        .iter()
        .enumerate()
        .filter(|(i, _)| i % stride == 0 || *i + 1 == n)
        .filter_map(|(_, r)| f(r))
        .collect()
}

fn new_figure(title: &str, x: &str, y: &str, c: &Case) -> Figure {
    let mut f = Figure::new(title, x, y);
    f.width_px = FIGURE_PX.0;
    f.height_px = FIGURE_PX.1;
    f.caption = Some(caption(c));
    f
}

/// Upper end of the p̄ axis: the record's peak after the first interval, at most three times
/// Eq. (15) (the FE model's viscous start is far higher), with a margin.
fn p_axis_max(c: &Case, curves: &[Curve], eq15: Option<f64>) -> f64 {
    let cap = 3.0 * eq15.unwrap_or(1.5).max(0.5);
    let mut top: f64 = eq15.unwrap_or(0.0);
    for cv in curves {
        for (_, p) in p_bar_points(c, cv).into_iter().skip(1) {
            if p.is_finite() {
                top = top.max(p.min(cap));
            }
        }
    }
    (1.15 * top).max(0.1)
}

/// p̄ vs t̄ (Fig. 5b) of the given records; Eq. (15) dashed for a fixed target.
pub fn pressure_figure(c: &Case, curves: &[Curve]) -> Result<FigureFile> {
    let mut f = new_figure(
        "Target pressure (cf. paper Fig. 5b)",
        "t̄ = t v₀/D  [–]",
        "p̄ = p/(ρ̄ ρₛ v₀²)  [–]",
        c,
    );
    let eq15 = case::run::eq15_p_bar(c);
    // The longest record (a run may end at steady state before the end time).
    let t_end = curves
        .iter()
        .filter_map(|cv| cv.rows.last().map(|r| r.t_bar))
        .fold(0.0, f64::max);
    let t_end = if t_end > 0.0 {
        t_end
    } else {
        c.end_time / c.t_bar_unit()
    };
    for cv in curves {
        if cv.model == ModelKind::FoamAnalytic && c.target == TargetSpec::Fixed {
            continue; // drawn as the Eq. (15) line below
        }
        f.series.push(series(
            cv.model,
            label(cv.model).into(),
            p_bar_points(c, cv),
        ));
    }
    if let (TargetSpec::Fixed, Some(p)) = (c.target, eq15) {
        f.series.push(series(
            ModelKind::FoamAnalytic,
            format!("foam analytic, Eq. 15: p̄ₛₛ = {p:.3}"),
            vec![(0.0, p), (t_end, p)],
        ));
    }
    f.x_range = Some((0.0, t_end));
    f.y_range = Some((0.0, p_axis_max(c, curves, eq15)));
    if c.target == TargetSpec::Fixed && c.height == Height::SemiInfinite {
        f.legend = LegendPosition::LowerRight;
    }
    Ok(FigureFile {
        file: "figures/pressure.png".into(),
        caption: "Normalised target pressure p̄ against normalised time t̄ (cf. Fig. 5b); \
                  pressures are averages over each output interval."
            .into(),
        png: viz::line_figure(&f)?,
    })
}

/// Ī_t vs t̂ (Fig. 13a), finite columns; Eq. (22) dashed for a free target.
pub fn impulse_figure(c: &Case, curves: &[Curve]) -> Result<Option<FigureFile>> {
    let (Height::Finite(_), Some(ms)) = (c.height, c.areal_mass()) else {
        return Ok(None);
    };
    let mut f = new_figure(
        "Momentum transferred to the target (cf. paper Fig. 13a)",
        "t̂ = t v₀/H  [–]",
        "Īₜ = Iₜ/I₀  [–]",
        c,
    );
    let t_end = curves
        .iter()
        .filter_map(|cv| cv.rows.last().and_then(|r| r.t_hat))
        .fold(0.0, f64::max);
    for cv in curves {
        let pts = thinned(cv, |r| Some((r.t_hat?, r.it_over_i0?)));
        f.series.push(series(cv.model, label(cv.model).into(), pts));
    }
    if let TargetSpec::Free { areal_mass } = c.target {
        let m = areal_mass / ms;
        if let Ok(i) = foam::closed::plastic_collision_impulse_ratio(m) {
            f.series.push(
                Series::dashed(
                    format!("Eq. 22: M̄/(1+M̄) = {i:.3}"),
                    vec![(0.0, i), (t_end, i)],
                )
                .with_colour([0, 158, 115]),
            );
        }
    }
    f.legend = LegendPosition::LowerRight;
    f.x_range = Some((0.0, t_end.max(1e-9)));
    Ok(Some(FigureFile {
        file: "figures/impulse.png".into(),
        caption: "Normalised momentum Ī_t transferred to the target against t̂ (cf. Fig. 13a)."
            .into(),
        png: viz::line_figure(&f)?,
    }))
}

/// v_t/v₀ vs t̂, free targets.
pub fn velocity_figure(c: &Case, curves: &[Curve]) -> Result<Option<FigureFile>> {
    if c.target == TargetSpec::Fixed || c.areal_mass().is_none() {
        return Ok(None);
    }
    let mut f = new_figure("Target velocity", "t̂ = t v₀/H  [–]", "vₜ/v₀  [–]", c);
    for cv in curves {
        let pts = thinned(cv, |r| Some((r.t_hat?, r.target_velocity / c.v0)));
        f.series.push(series(cv.model, label(cv.model).into(), pts));
    }
    f.legend = LegendPosition::LowerRight;
    Ok(Some(FigureFile {
        file: "figures/target_velocity.png".into(),
        caption: "Target velocity v_t (along the sand's motion) over v₀ against t̂.".into(),
        png: viz::line_figure(&f)?,
    }))
}

/// ⟨v₂⟩/v₀ vs x₂/D at the profile times (Fig. 7), coloured by t̄ (a colour bar, not a legend:
/// a run takes dozens of profiles).
pub fn profiles_figure(c: &Case, profiles: &[Profile]) -> Result<Option<FigureFile>> {
    if profiles.is_empty() {
        return Ok(None);
    }
    let mut f = new_figure(
        "Strip-averaged velocity (cf. paper Fig. 7)",
        "x₂/D  [–]",
        "⟨v₂⟩/v₀  [–]",
        c,
    );
    let t0 = profiles
        .iter()
        .map(|p| p.t_bar)
        .fold(f64::INFINITY, f64::min);
    let t1 = profiles
        .iter()
        .map(|p| p.t_bar)
        .fold(f64::NEG_INFINITY, f64::max);
    let bar = ColourBar {
        span: (0.0, 0.85),
        ..ColourBar::new("t̄", (t0, t1), Colormap::Viridis)
    };
    let mut lo: f64 = -1.1;
    let mut hi: f64 = 0.2;
    for p in profiles {
        let pts: Vec<(f64, f64)> = p
            .strips
            .iter()
            .map(|s| (s.x2_over_d, s.v2_over_v0))
            .collect();
        for &(_, v) in &pts {
            lo = lo.min(v - 0.05);
            hi = hi.max(v + 0.05);
        }
        f.series.push(Series {
            style: Style::Line { width_px: 1 },
            ..Series::line("", pts).with_colour(bar.rgb(p.t_bar))
        });
    }
    f.colour_bar = Some(bar);
    f.legend = LegendPosition::Hidden;
    f.y_range = Some((lo.max(-3.0), hi.min(3.0)));
    if c.height == Height::SemiInfinite {
        // As the snapshots: three heights of the final compacted zone plus 50 D; above it the
        // sand is undisturbed.
        let top = 3.0 * c.rel_density / 0.9 * c.v0 * c.end_time / c.diameter + 50.0;
        let lo = profiles
            .iter()
            .filter_map(|p| p.strips.first().map(|s| s.x2_over_d))
            .fold(0.0, f64::min);
        if top < c.simulated_height() / c.diameter {
            f.x_range = Some((lo.min(0.0), top));
        }
    }
    Ok(Some(FigureFile {
        file: "figures/profiles.png".into(),
        caption: "Mean v₂ of the discs in 0.5 D strips against the strip mid-point x₂, at the \
                  profile times (cf. Fig. 7), coloured by t̄."
            .into(),
        png: viz::line_figure(&f)?,
    }))
}

/// The shock in the frame of the front (docs/physics.md §5.3): the profiles of the steady
/// window shifted by their own front, their count-weighted average and its monotone fit, with
/// the −0.85 and −0.15 crossings that give w. `None` when the window has no complete shock.
pub fn shock_figure(c: &Case, profiles: &[Profile]) -> Result<Option<FigureFile>> {
    let window = c.file.run.steady_window_t_bar;
    let Some(est) = case::shock::steady_shock_width(profiles, window) else {
        return Ok(None);
    };
    let mut f = new_figure(
        "Shock in the frame of the front (paper §3.3)",
        "(x₂ − x_f)/D  [–]",
        "⟨v₂⟩/v₀  [–]",
        c,
    );
    let half = (2.0 * est.w_over_d).max(5.0);
    let (x0, x1) = (est.lower_over_d - half, est.upper_over_d + half);
    let grey = [195, 195, 195];
    let mut first = true;
    for p in profiles
        .iter()
        .filter(|p| p.t_bar >= window[0] && p.t_bar <= window[1])
    {
        let Some(xf) = case::shock::front(&p.strips) else {
            continue;
        };
        let pts: Vec<(f64, f64)> = p
            .strips
            .iter()
            .map(|s| (s.x2_over_d - xf, s.v2_over_v0))
            .collect();
        let label = if first {
            "single profiles, each shifted by its front x_f".to_string()
        } else {
            String::new()
        };
        first = false;
        f.series.push(Series {
            style: Style::Line { width_px: 1 },
            ..Series::line(label, pts).with_colour(grey)
        });
    }
    let (a, b) = (window[0], window[1].min(c.end_time / c.t_bar_unit()));
    let avg: Vec<(f64, f64)> = est
        .average
        .iter()
        .map(|s| (s.x2_over_d, s.v2_over_v0))
        .collect();
    f.series.push(
        Series {
            style: Style::Markers {
                shape: Marker::Dot,
                size_px: 3,
            },
            ..Series::markers(
                format!(
                    "average of {} profiles, {} ≤ t̄ ≤ {}",
                    est.profiles,
                    fmt_num(a),
                    fmt_num(b)
                ),
                avg,
            )
        }
        .with_colour([0, 0, 0]),
    );
    let fit: Vec<(f64, f64)> = est
        .fit
        .iter()
        .map(|s| (s.x2_over_d, s.v2_over_v0))
        .collect();
    f.series
        .push(Series::line("monotone fit", fit).with_colour([0, 114, 178]));
    for (k, lvl) in [case::shock::UPPER_LEVEL, case::shock::LOWER_LEVEL]
        .into_iter()
        .enumerate()
    {
        let label = if k == 0 {
            "⟨v₂⟩/v₀ = −0.85, −0.15"
        } else {
            ""
        };
        f.series
            .push(Series::dashed(label, vec![(x0, lvl), (x1, lvl)]).with_colour([120, 120, 120]));
    }
    let w_label = match est.se_over_d {
        Some(se) => format!("w = {:.2} ± {:.2} D", est.w_over_d, se),
        None => format!("w = {:.2} D", est.w_over_d),
    };
    for (k, x) in [est.lower_over_d, est.upper_over_d].into_iter().enumerate() {
        let label = if k == 0 {
            w_label.clone()
        } else {
            String::new()
        };
        f.series
            .push(Series::dashed(label, vec![(x, -1.2), (x, 0.3)]).with_colour([213, 94, 0]));
    }
    f.x_range = Some((x0, x1));
    f.y_range = Some((-1.3, 0.4));
    f.legend = LegendPosition::LowerLeft;
    Ok(Some(FigureFile {
        file: "figures/shock.png".into(),
        caption: "The shock of the steady window in the frame of the front: each profile shifted \
                  by its −0.5 crossing x_f, the count-weighted average, its monotone fit and the \
                  −0.85 and −0.15 crossings whose distance is w (docs/physics.md §5.3)."
            .into(),
        png: viz::line_figure(&f)?,
    }))
}

/// Every figure of a run: `main` is the run's own record, `others` the foam curves drawn
/// beside it.
pub fn run_figures(
    c: &Case,
    main: Curve,
    others: &[Curve],
    profiles: &[Profile],
) -> Result<Vec<FigureFile>> {
    let mut curves = vec![main];
    curves.extend_from_slice(others);
    let mut out = vec![pressure_figure(c, &curves)?];
    out.extend(impulse_figure(c, &curves)?);
    out.extend(velocity_figure(c, &curves)?);
    out.extend(profiles_figure(c, profiles)?);
    out.extend(shock_figure(c, profiles)?);
    out.extend(sandwich_figure(c, &curves[0])?);
    Ok(out)
}

/// A sandwich target's faces and core against t̂: both faces' velocities over v₀, the core's
/// compression over h_c and the impulse that reached the back face (or its support) over I₀.
pub fn sandwich_figure(c: &Case, main: &Curve) -> Result<Option<FigureFile>> {
    let (TargetSpec::Sandwich(s), Some(ms)) = (c.target, c.areal_mass()) else {
        return Ok(None);
    };
    let i0 = ms * c.v0;
    let mut f = new_figure(
        "Sandwich target: faces and core",
        "t̂ = t v₀/H  [–]",
        "[–]",
        c,
    );
    let pick = |g: &dyn Fn(&case::series::StructureRow) -> f64| {
        thinned(main, |r| Some((r.t_hat?, g(r.structure.as_ref()?))))
    };
    f.series.push(Series::line(
        "front face v/v₀",
        pick(&|x| x.front_velocity / c.v0),
    ));
    f.series.push(Series::line(
        "back face v/v₀",
        pick(&|x| x.back_velocity / c.v0),
    ));
    f.series.push(Series::line(
        "core compression / h_c",
        pick(&|x| x.core_compression / s.core.thickness),
    ));
    f.series.push(Series::dashed(
        match s.back {
            foam::sandwich::Back::Free => "back face momentum / I₀",
            foam::sandwich::Back::Supported => "impulse on the support / I₀",
        },
        pick(&|x| x.i_back / i0),
    ));
    f.legend = LegendPosition::UpperLeft;
    Ok(Some(FigureFile {
        file: "figures/sandwich.png".into(),
        caption: "Sandwich target against t̂: both faces' velocities over v₀, the core's compression over its thickness, and the momentum that reached the back face or its support over I₀.".into(),
        png: viz::line_figure(&f)?,
    }))
}

/// The figure of `sandslug compare`: p̄ vs t̄ for a fixed target (Fig. 5b), Ī_t vs t̂ for a
/// free one (Fig. 13a).
pub fn compare_figure(c: &Case, curves: &[Curve]) -> Result<FigureFile> {
    let mut f = match c.target {
        TargetSpec::Fixed => pressure_figure(c, curves)?,
        TargetSpec::Free { .. } | TargetSpec::Sandwich(_) => match impulse_figure(c, curves)? {
            Some(f) => f,
            None => pressure_figure(c, curves)?,
        },
    };
    f.file = "compare.png".into();
    Ok(f)
}
