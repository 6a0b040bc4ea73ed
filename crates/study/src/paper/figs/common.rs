//! What the figures share: the series of the conventions (see [`super`]), the figure frame,
//! and small helpers over runs, numbers and checks.

use crate::paper::claims::{all, g, pct, rel, Claim};
use crate::paper::data::{columns, Rec};
use crate::paper::Sizes;
use crate::sweep::figure::model_style;
use anyhow::{bail, Result};
use viz::plot::PALETTE;
use viz::{Figure, LegendPosition, Series, Style};

pub const INF: f64 = f64::INFINITY;

fn colour(i: usize) -> [u8; 3] {
    PALETTE[i % PALETTE.len()]
}

/// DEM runs: markers, one shape and colour per value of the curve parameter.
pub fn markers(label: impl Into<String>, pts: Vec<(f64, f64)>, i: usize) -> Series {
    Series {
        label: label.into(),
        points: pts,
        style: model_style("dem", i),
        colour: Some(colour(i)),
    }
}

/// A solid line (foam FE runs; time histories).
pub fn line(label: impl Into<String>, pts: Vec<(f64, f64)>, i: usize, width: u32) -> Series {
    Series {
        label: label.into(),
        points: pts,
        style: Style::Line { width_px: width },
        colour: Some(colour(i)),
    }
}

/// A dashed line (foam analytic runs, closed forms and fits).
pub fn dashed(label: impl Into<String>, pts: Vec<(f64, f64)>, i: usize) -> Series {
    Series {
        label: label.into(),
        points: pts,
        style: Style::Dashed { width_px: 2 },
        colour: Some(colour(i)),
    }
}

/// Dotted horizontal line at y across [x0, x1].
pub fn asymptote(label: impl Into<String>, y: f64, x0: f64, x1: f64, i: usize) -> Series {
    Series {
        label: label.into(),
        points: vec![(x0, y), (x1, y)],
        style: Style::Dashed { width_px: 1 },
        colour: Some(colour(i)),
    }
}

/// A legend label shown once, on the first curve's series.
pub fn once(i: usize, label: &str) -> &str {
    if i == 0 {
        label
    } else {
        ""
    }
}

/// An empty figure, 1000 px wide, with its one-line caption.
pub fn fig(title: &str, x: &str, y: &str, caption: &str) -> Figure {
    let mut f = Figure::new(title, x, y);
    f.width_px = 1000;
    f.caption = Some(caption.to_string());
    f.legend = LegendPosition::LowerRight;
    f
}

/// The mass ratio of a run as plotted (log₁₀; NaN for ∞).
pub fn lm(r: &Rec) -> f64 {
    let m = r.num("target.mass_ratio");
    if m.is_finite() {
        m.log10()
    } else {
        f64::NAN
    }
}

/// The plotted range of log₁₀ M̄: the smallest and largest finite mass ratio of `B_M`.
pub fn lg_mbar_range(z: &Sizes) -> (f64, f64) {
    let finite: Vec<f64> = z.b_mbar.iter().copied().filter(|m| m.is_finite()).collect();
    (finite[0].log10(), finite.last().unwrap_or(&1.0).log10())
}

/// A closed form y(M̄) against log₁₀ M̄ at 61 points evenly spaced over [x0, x1]; the points
/// where `y` gives None are left out.
pub fn lg_mbar_curve(x0: f64, x1: f64, y: impl Fn(f64) -> Option<f64>) -> Vec<(f64, f64)> {
    (0..=60)
        .filter_map(|k| {
            let lx = x0 + (x1 - x0) * k as f64 / 60.0;
            Some((lx, y(10f64.powf(lx))?))
        })
        .collect()
}

/// "M̄ = 4", "M̄ → ∞".
pub fn mbar_label(m: f64) -> String {
    if m.is_infinite() {
        "M̄ → ∞".into()
    } else if m.fract() == 0.0 {
        format!("M̄ = {m:.0}")
    } else {
        format!("M̄ = {}", g(m))
    }
}

/// The first run of a list, or an error naming what is missing.
pub fn one<'a>(v: &[Rec<'a>], what: &str) -> Result<Rec<'a>> {
    match v.first() {
        Some(r) => Ok(*r),
        None => bail!("no finished run for {what}"),
    }
}

/// Two `timeseries.csv` columns of the first run of a list (none when the list is empty).
pub fn first_columns(v: &[Rec], x: &str, y: &str) -> Result<Vec<(f64, f64)>> {
    match v.first() {
        Some(r) => Ok(columns(&r.timeseries()?, x, y)),
        None => Ok(vec![]),
    }
}

/// Mean of the values (0 when there are none).
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Smallest and largest value, and (largest − smallest)/mean.
pub fn spread(v: &[f64]) -> (f64, f64, f64) {
    let (mn, mx) = v
        .iter()
        .fold((INF, -INF), |(a, b), &y| (a.min(y), b.max(y)));
    (mn, mx, (mx - mn) / mean(v))
}

/// The largest |model/DEM − 1| over pairs of values, not evaluated as soon as one pair lacks
/// its model value or holds a non-finite one, or while there is no pair at all: a missing run
/// can never shrink the deviation it would have set.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Worst {
    dev: f64,
    pairs: usize,
    missing: usize,
    /// The DEM run of the largest deviation (`<sweep>/<point folder>`), when named.
    at: String,
}

impl Worst {
    /// One pair: the model's value (None when the model has no point there) and DEM's.
    /// `at` names the DEM run (`<sweep>/<point folder>`).
    pub fn add(&mut self, model: Option<f64>, dem: f64, at: String) {
        match model {
            Some(m) if m.is_finite() && dem.is_finite() => {
                let d = rel(m, dem).abs();
                if self.pairs == 0 || d > self.dev {
                    self.dev = d;
                    self.at = at;
                }
                self.pairs += 1;
            }
            _ => self.missing += 1,
        }
    }

    /// Both sets of pairs.
    pub fn merge(self, o: Worst) -> Worst {
        let (dev, at) = if o.pairs > 0 && (self.pairs == 0 || o.dev > self.dev) {
            (o.dev, o.at)
        } else {
            (self.dev, self.at)
        };
        Worst {
            dev,
            pairs: self.pairs + o.pairs,
            missing: self.missing + o.missing,
            at,
        }
    }

    /// The DEM run of the largest deviation (empty when unnamed or not evaluated).
    pub fn at(&self) -> &str {
        if self.value().is_some() {
            &self.at
        } else {
            ""
        }
    }

    /// The largest deviation, if every pair had both values and there was one.
    pub fn value(&self) -> Option<f64> {
        (self.missing == 0 && self.pairs > 0).then_some(self.dev)
    }

    /// What the runs gave, for the table: the deviation, or why there is none.
    pub fn measured(&self) -> String {
        match self.value() {
            Some(d) => pct(d),
            None if self.pairs + self.missing == 0 => "— (no pair of runs)".into(),
            None => format!(
                "— ({} of {} pairs lack a finite value)",
                self.missing,
                self.pairs + self.missing
            ),
        }
    }
}

/// [`Worst`] of a model's points against the DEM points at the same x: a DEM point without a
/// model point at its x counts as missing. `at(x)` names the DEM run at x.
pub fn max_dev(model: &[(f64, f64)], dem: &[(f64, f64)], at: impl Fn(f64) -> String) -> Worst {
    let mut w = Worst::default();
    for (x, y) in dem {
        let q = model.iter().find(|q| (q.0 - x).abs() < 1e-9).map(|q| q.1);
        w.add(q, *y, at(*x));
    }
    w
}

/// |a/b − 1| ≤ tol; None unless both are finite.
pub fn near(a: f64, b: f64, tol: f64) -> Option<bool> {
    (a.is_finite() && b.is_finite()).then(|| rel(a, b).abs() <= tol)
}

/// Every value passes `test`; None if one is not finite.
pub fn all_finite(v: impl IntoIterator<Item = f64>, test: impl Fn(f64) -> bool) -> Option<bool> {
    all(&v
        .into_iter()
        .map(|x| x.is_finite().then(|| test(x)))
        .collect::<Vec<_>>())
}

/// The items, each formatted by `f`, joined with "; ".
pub fn list<T>(items: &[T], f: impl Fn(&T) -> String) -> String {
    items.iter().map(f).collect::<Vec<_>>().join("; ")
}

/// A check that the largest relative deviation is at most `percent` % (not evaluated when
/// [`Worst::value`] is None), with the reason for that tolerance.
pub fn dev_claim(
    id: &'static str,
    check: impl Into<String>,
    dev: Worst,
    paper: &str,
    percent: u32,
    reason: &str,
) -> Claim {
    Claim::new(
        id,
        check,
        dev.measured(),
        paper,
        format!("≤ {percent}%"),
        dev.value().map(|d| d <= f64::from(percent) / 100.0),
    )
    .because(reason)
    .by(dev.at())
}
