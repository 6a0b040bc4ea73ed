//! Sweep figures (PNG via `viz`): a summary scalar against an axis, one curve per value of a
//! second axis, DEM runs as markers and foam runs as lines (foam-fe solid, foam-analytic
//! dashed), like the paper's Figs. 9, 14, 16, 17 and 19; or time-series columns of every run
//! (Figs. 5b, 13, 19a).
//!
//! A point whose x is infinite (M̄ = ∞, the fixed target) cannot sit on the axis; it is drawn
//! as a dotted horizontal asymptote across the plot, labelled "M̄ → ∞".

use super::file::{value_number, value_text, Axis, FigureSource, FigureSpec, Sweep};
use super::points::{point_label, Point};
use super::table::{Csv, Ordered};
use anyhow::{Context, Result};
use std::path::Path;
use viz::{Figure, LegendPosition, Marker, Series, Style};

/// Symbol of a quantity for axis labels and legends.
pub fn label(key: &str) -> String {
    let s = match key {
        "column.relative_density" => "ρ̄",
        "column.normalised_velocity" => "v̄0",
        "column.velocity" => "v0 [m/s]",
        "column.width" => "W/D",
        "column.height" => "H/D",
        "column.seed" => "seed",
        "column.sides" => "sides",
        "target.mass_ratio" | "mass_ratio" => "M̄",
        "target.kind" => "target",
        "particles.restitution" => "e",
        "particles.friction" => "μ",
        "side_walls.friction" => "μ_wall",
        "model.kind" => "model",
        "It_ss_over_I0" => "Ī_t^ss",
        "IR_ss_over_I0" => "Ī_R^ss",
        "Ib_ss_over_I0" => "Ī_b^ss",
        "t_hat_ss" => "t̂_ss",
        "p_bar_ss" => "p̄_ss",
        "p_bar_ss_eps_d" => "p̄_ss ε_D",
        "p_bar_ss_eq15" => "p̄_ss (Eq. 15)",
        "shock_width_over_D" => "w/D",
        "target_final_velocity_over_v0" => "v_t/v0",
        "eps_d" => "ε_D",
        "v_bar0" => "v̄0",
        "H_over_W" => "H/W",
        "t_bar" => "t̄",
        "t_hat" => "t̂",
        "p_bar" => "p̄",
        "It_over_I0" => "Ī_t",
        other => other,
    };
    s.to_string()
}

/// Name of a model in a legend.
pub fn model_label(m: &str) -> &str {
    match m {
        "dem" => "DEM",
        "foam-fe" => "foam FE",
        "foam-analytic" => "foam analytic",
        other => other,
    }
}

/// Series style of a model: DEM markers, foam FE solid lines, foam analytic dashed lines.
pub fn model_style(model: &str, k: usize) -> Style {
    match model {
        "foam-fe" => Style::Line { width_px: 2 },
        "foam-analytic" => Style::Dashed { width_px: 2 },
        _ => Style::Markers {
            shape: [
                Marker::Circle,
                Marker::Square,
                Marker::Triangle,
                Marker::Cross,
                Marker::Dot,
            ][k % 5],
            size_px: 5,
        },
    }
}

/// A point's value of a key: the axis value when the key is an axis, else the summary's.
pub fn lookup(axes: &[Axis], values: &[toml::Value], summary: &Ordered, key: &str) -> Option<f64> {
    if let Some(i) = axes.iter().position(|a| a.key == key) {
        return value_number(&values[i]);
    }
    summary.number(key)
}

fn model_of(axes: &[Axis], values: &[toml::Value], summary: &Ordered) -> String {
    if let Some(m) = summary.text("model") {
        return m.to_string();
    }
    axes.iter()
        .position(|a| a.key == "model.kind")
        .map(|i| value_text(&values[i]))
        .unwrap_or_else(|| "dem".into())
}

/// Whether x is shown as log10 by default: M̄ spanning a decade or more.
fn default_log(sweep: &Sweep, key: &str) -> bool {
    if key != "target.mass_ratio" {
        return false;
    }
    let Some(a) = sweep.axes.iter().find(|a| a.key == key) else {
        return false;
    };
    let v: Vec<f64> = a
        .values
        .iter()
        .filter_map(value_number)
        .filter(|x| x.is_finite() && *x > 0.0)
        .collect();
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
    hi >= 10.0 * lo
}

/// The figures of a sweep: the declared ones, or defaults (Ī_t^ss, t̂_ss, p̄_ss, w/D against
/// the `target.mass_ratio` axis or else the first numeric axis, one curve per value of the
/// first other axis).
pub fn figure_specs(sweep: &Sweep, results: &[Option<Ordered>]) -> Vec<FigureSpec> {
    if !sweep.figures.is_empty() {
        return sweep.figures.clone();
    }
    let numeric: Vec<&Axis> = sweep
        .axes
        .iter()
        .filter(|a| a.key != "model.kind" && a.values.iter().all(|v| value_number(v).is_some()))
        .collect();
    // M̄ is the paper's usual abscissa; otherwise the first numeric axis.
    let Some(x) = numeric
        .iter()
        .find(|a| a.key == "target.mass_ratio")
        .or(numeric.first())
    else {
        return vec![];
    };
    let curves = sweep
        .axes
        .iter()
        .find(|a| a.key != x.key && a.key != "model.kind")
        .map(|a| a.key.clone());
    let mut out = vec![];
    for y in [
        "It_ss_over_I0",
        "t_hat_ss",
        "p_bar_ss",
        "shock_width_over_D",
    ] {
        if results.iter().flatten().any(|r| r.number(y).is_some()) {
            out.push(FigureSpec {
                x: x.key.clone(),
                y: vec![y.into()],
                curves: curves.clone(),
                title: None,
                x_label: None,
                y_label: None,
                log_x: None,
                file: None,
                caption: None,
                source: FigureSource::Summary,
            });
        }
    }
    out
}

/// Default file name of a figure.
pub fn file_name(f: &FigureSpec) -> String {
    f.file.clone().unwrap_or_else(|| {
        let short = f.x.rsplit('.').next().unwrap_or(&f.x);
        format!("{}_vs_{short}.png", f.y.join("+"))
    })
}

/// Build the figure of a summary spec from the finished points.
pub fn summary_figure(
    sweep: &Sweep,
    points: &[Point],
    results: &[Option<Ordered>],
    f: &FigureSpec,
) -> Figure {
    let log_x = f.log_x.unwrap_or_else(|| default_log(sweep, &f.x));
    let xl = f.x_label.clone().unwrap_or_else(|| {
        if log_x {
            format!("log₁₀ {}", label(&f.x))
        } else {
            label(&f.x)
        }
    });
    let yl = f
        .y_label
        .clone()
        .unwrap_or_else(|| f.y.iter().map(|y| label(y)).collect::<Vec<_>>().join(", "));
    let title = f
        .title
        .clone()
        .unwrap_or_else(|| format!("{} against {}", yl, label(&f.x)));
    let mut fig = Figure::new(title, xl, yl);
    fig.caption = f.caption.clone();
    fig.legend = LegendPosition::LowerRight;
    let curve_axis = f.curves.as_ref().and_then(|c| sweep.axis_index(c));
    let models: Vec<String> = {
        let mut m: Vec<String> = vec![];
        for (p, r) in points.iter().zip(results) {
            if let Some(r) = r {
                let k = model_of(&sweep.axes, &p.values, r);
                if !m.contains(&k) {
                    m.push(k);
                }
            }
        }
        m
    };
    // (y index, curve value index, model) → finite points and the y of points at x = ∞.
    type Key = (usize, usize, String);
    type Group = (Key, Vec<(f64, f64)>, Vec<f64>);
    let mut groups: Vec<Group> = vec![];
    for (p, r) in points.iter().zip(results) {
        let Some(r) = r else { continue };
        let Some(x) = lookup(&sweep.axes, &p.values, r, &f.x) else {
            continue;
        };
        let ci = curve_axis
            .map(|i| {
                sweep.axes[i]
                    .values
                    .iter()
                    .position(|v| v == &p.values[i])
                    .unwrap_or(0)
            })
            .unwrap_or(0);
        let model = model_of(&sweep.axes, &p.values, r);
        for (yi, y) in f.y.iter().enumerate() {
            let Some(yv) = lookup(&sweep.axes, &p.values, r, y) else {
                continue;
            };
            let key = (yi, ci, model.clone());
            let g = match groups.iter_mut().position(|g| g.0 == key) {
                Some(k) => &mut groups[k],
                None => {
                    groups.push((key, vec![], vec![]));
                    groups.last_mut().expect("just pushed")
                }
            };
            if x.is_infinite() {
                g.2.push(yv);
            } else {
                let xx = if log_x { x.log10() } else { x };
                g.1.push((xx, yv));
            }
        }
    }
    let (mut xlo, mut xhi) = (f64::INFINITY, f64::NEG_INFINITY);
    for g in &groups {
        for &(x, _) in &g.1 {
            if x.is_finite() {
                xlo = xlo.min(x);
                xhi = xhi.max(x);
            }
        }
    }
    if xlo > xhi {
        (xlo, xhi) = (0.0, 1.0);
    }
    for ((yi, ci, model), mut pts, asym) in groups {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut parts = vec![];
        if f.y.len() > 1 {
            parts.push(label(&f.y[yi]));
        }
        if let Some(i) = curve_axis {
            parts.push(format!(
                "{} = {}",
                label(&sweep.axes[i].key),
                value_text(&sweep.axes[i].values[ci])
            ));
        }
        if models.len() > 1 || model != "dem" {
            parts.push(model_label(&model).to_string());
        }
        let lab = parts.join(", ");
        let colour = viz::plot::PALETTE[(if curve_axis.is_some() { ci } else { yi }) % 8];
        if !pts.is_empty() {
            fig.series.push(Series {
                label: lab.clone(),
                points: pts,
                style: model_style(&model, yi),
                colour: Some(colour),
            });
        }
        for y in asym {
            fig.series.push(Series {
                label: format!(
                    "{lab}{}{} → ∞",
                    if lab.is_empty() { "" } else { ", " },
                    label(&f.x)
                ),
                points: vec![(xlo, y), (xhi, y)],
                style: Style::Dashed { width_px: 1 },
                colour: Some(colour),
            });
        }
    }
    let (corner, room) = clear_corner(&fig.series);
    fig.legend = corner;
    if fig.y_range.is_none() {
        fig.y_range = room;
    }
    fig
}

/// Where the legend hides no data: the first corner (lower right, upper right, upper left,
/// lower left) with no data point in its quarter of the plot (30% of each axis); when every
/// corner holds one, the lower right with the y axis extended downwards to make room.
fn clear_corner(series: &[Series]) -> (LegendPosition, Option<(f64, f64)>) {
    let pts: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let range = |f: fn(&(f64, f64)) -> f64| {
        pts.iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
    };
    let ((x0, x1), (y0, y1)) = (range(|p| p.0), range(|p| p.1));
    let (xq, yq) = (0.3 * (x1 - x0), 0.3 * (y1 - y0));
    let count = |right: bool, upper: bool| {
        pts.iter()
            .filter(|p| {
                if right {
                    p.0 >= x1 - xq
                } else {
                    p.0 <= x0 + xq
                }
            })
            .filter(|p| {
                if upper {
                    p.1 >= y1 - yq
                } else {
                    p.1 <= y0 + yq
                }
            })
            .count()
    };
    let corners = [
        (LegendPosition::LowerRight, count(true, false)),
        (LegendPosition::UpperRight, count(true, true)),
        (LegendPosition::UpperLeft, count(false, true)),
        (LegendPosition::LowerLeft, count(false, false)),
    ];
    match corners.iter().find(|c| c.1 == 0) {
        Some(c) => (c.0, None),
        None if y1 > y0 => (
            LegendPosition::LowerRight,
            Some((y0 - 0.45 * (y1 - y0), y1 + 0.05 * (y1 - y0))),
        ),
        None => (LegendPosition::LowerRight, None),
    }
}

/// Build a time-series figure: columns `f.x` and `f.y` of every finished point's
/// `timeseries.csv`.
pub fn timeseries_figure(
    sweep: &Sweep,
    points: &[Point],
    results: &[Option<Ordered>],
    dir: &Path,
    f: &FigureSpec,
) -> Result<Figure> {
    let xl = f.x_label.clone().unwrap_or_else(|| label(&f.x));
    let yl = f
        .y_label
        .clone()
        .unwrap_or_else(|| f.y.iter().map(|y| label(y)).collect::<Vec<_>>().join(", "));
    let title = f
        .title
        .clone()
        .unwrap_or_else(|| format!("{} against {}", yl, xl));
    let mut fig = Figure::new(title, xl, yl);
    fig.caption = f.caption.clone();
    for (k, (p, r)) in points.iter().zip(results).enumerate() {
        let Some(r) = r else { continue };
        let path = super::exec::points_dir(dir)
            .join(&p.dir_name)
            .join("timeseries.csv");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let csv = Csv::parse(&text);
        let Some(xs) = csv.numbers(&f.x) else {
            continue;
        };
        let model = model_of(&sweep.axes, &p.values, r);
        for (yi, y) in f.y.iter().enumerate() {
            let Some(ys) = csv.numbers(y) else { continue };
            let mut lab = point_label(&sweep.axes, &p.values);
            if f.y.len() > 1 {
                lab = format!("{} {lab}", label(y));
            }
            fig.series.push(Series {
                label: lab,
                points: xs.iter().copied().zip(ys).collect(),
                style: match model.as_str() {
                    "foam-analytic" => Style::Dashed { width_px: 2 },
                    _ => Style::Line { width_px: 2 },
                },
                colour: Some(viz::plot::PALETTE[(k * f.y.len() + yi) % 8]),
            });
        }
    }
    Ok(fig)
}

/// Render every figure of a sweep into `dir/figures`; returns the files written.
pub fn write_figures(
    sweep: &Sweep,
    points: &[Point],
    results: &[Option<Ordered>],
    dir: &Path,
) -> Result<Vec<String>> {
    let specs = figure_specs(sweep, results);
    if specs.is_empty() {
        return Ok(vec![]);
    }
    let fd = dir.join("figures");
    std::fs::create_dir_all(&fd).with_context(|| format!("cannot create {}", fd.display()))?;
    let mut out = vec![];
    for f in &specs {
        let fig = match f.source {
            FigureSource::Summary => summary_figure(sweep, points, results, f),
            FigureSource::Timeseries => timeseries_figure(sweep, points, results, dir, f)?,
        };
        let png =
            viz::line_figure(&fig).map_err(|e| anyhow::anyhow!("figure {}: {e}", file_name(f)))?;
        let name = file_name(f);
        crate::output::write_atomic(&fd.join(&name), &png)?;
        out.push(format!("figures/{name}"));
    }
    Ok(out)
}
