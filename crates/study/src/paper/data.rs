//! Building the paper's sweeps in code and reading their results back.

use crate::sweep::figure::lookup;
use crate::sweep::file::{apply_axis_value, value_number, value_text, Axis, Mode, Sweep};
use crate::sweep::points::Point;
use crate::sweep::table::{Csv, Ordered};
use crate::sweep::Done;
use anyhow::{Context, Result};
use std::path::PathBuf;

/// A TOML number.
pub fn f(x: f64) -> toml::Value {
    toml::Value::Float(x)
}

/// A TOML string.
pub fn s(x: &str) -> toml::Value {
    toml::Value::String(x.to_string())
}

/// A list of TOML numbers.
pub fn fs(xs: &[f64]) -> Vec<toml::Value> {
    xs.iter().map(|&x| f(x)).collect()
}

/// A list of TOML strings.
pub fn ss(xs: &[&str]) -> Vec<toml::Value> {
    xs.iter().map(|x| s(x)).collect()
}

/// A case table from `(dotted key, value)` pairs, applied like axis values.
pub fn table(pairs: &[(&str, toml::Value)]) -> toml::Table {
    let mut t = toml::Table::new();
    for (k, v) in pairs {
        // Keys are literals of this module: a failure is a programming error caught by the
        // tests, but report it rather than panic.
        if let Err(e) = apply_axis_value(&mut t, k, v) {
            eprintln!("internal: bad paper case key {k}: {e}");
        }
    }
    t
}

/// A sweep built in code.
pub fn sweep(
    title: &str,
    base: toml::Table,
    mode: Mode,
    axes: Vec<(&str, Vec<toml::Value>)>,
) -> Sweep {
    Sweep {
        base,
        base_dir: PathBuf::new(),
        origin: format!("built-in sweep \"{title}\""),
        axes: axes
            .into_iter()
            .map(|(k, v)| Axis {
                key: k.to_string(),
                values: v,
            })
            .collect(),
        mode,
        figures: vec![],
        title: Some(title.to_string()),
    }
}

/// One finished run of a sweep.
#[derive(Clone, Copy)]
pub struct Rec<'a> {
    /// The point.
    pub p: &'a Point,
    /// Its summary.
    pub s: &'a Ordered,
    /// The sweep's axes.
    pub axes: &'a [Axis],
    /// The sweep.
    pub done: &'a Done,
}

impl<'a> Rec<'a> {
    /// Every finished run of a sweep.
    pub fn all(done: &'a Done) -> Vec<Rec<'a>> {
        done.finished()
            .map(|(p, s)| Rec {
                p,
                s,
                axes: &done.sweep.axes,
                done,
            })
            .collect()
    }

    /// A number: the axis value or the summary's.
    pub fn get(&self, key: &str) -> Option<f64> {
        lookup(self.axes, &self.p.values, self.s, key)
    }

    /// A number, NaN when absent.
    pub fn num(&self, key: &str) -> f64 {
        self.get(key).unwrap_or(f64::NAN)
    }

    /// The run's name in the claims tables: `<sweep>/<point folder>` (under `runs/`).
    pub fn name(&self) -> String {
        let sweep = self
            .done
            .dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        format!("{sweep}/{}", self.p.dir_name)
    }

    /// The model ("dem", "foam-fe", "foam-analytic").
    pub fn model(&self) -> String {
        if let Some(m) = self.s.text("model") {
            return m.to_string();
        }
        self.axes
            .iter()
            .position(|a| a.key == "model.kind")
            .map(|i| value_text(&self.p.values[i]))
            .unwrap_or_else(|| "dem".into())
    }

    /// True when the axis `key` has value `v` (numbers compared to 1e-9 relative).
    pub fn is(&self, key: &str, v: f64) -> bool {
        let Some(i) = self.axes.iter().position(|a| a.key == key) else {
            return false;
        };
        match value_number(&self.p.values[i]) {
            Some(x) if x.is_infinite() || v.is_infinite() => x == v,
            Some(x) => (x - v).abs() <= 1e-9 * v.abs().max(1e-300),
            None => false,
        }
    }

    /// The run's `timeseries.csv`.
    pub fn timeseries(&self) -> Result<Csv> {
        let path = self.done.point_dir(self.p).join("timeseries.csv");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        Ok(Csv::parse(&text))
    }

    /// The run's `profiles.csv`.
    pub fn profiles(&self) -> Result<Csv> {
        let path = self.done.point_dir(self.p).join("profiles.csv");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        Ok(Csv::parse(&text))
    }
}

/// Filter helpers over a list of runs.
pub trait Select<'a> {
    /// Runs of one model.
    fn model(&self, m: &str) -> Vec<Rec<'a>>;
    /// Runs whose axis `key` has value `v`.
    fn with(&self, key: &str, v: f64) -> Vec<Rec<'a>>;
}

impl<'a> Select<'a> for Vec<Rec<'a>> {
    fn model(&self, m: &str) -> Vec<Rec<'a>> {
        self.iter().filter(|r| r.model() == m).copied().collect()
    }
    fn with(&self, key: &str, v: f64) -> Vec<Rec<'a>> {
        self.iter().filter(|r| r.is(key, v)).copied().collect()
    }
}

/// The name ([`Rec::name`]) of the first run whose axis `key` has value `x` ([`Rec::is`]);
/// empty when none has.
pub fn name_at(recs: &[Rec], key: &str, x: f64) -> String {
    recs.iter()
        .find(|r| r.is(key, x))
        .map(Rec::name)
        .unwrap_or_default()
}

/// (x, y) pairs of runs sorted by x, skipping non-finite ones.
pub fn xy(recs: &[Rec], x: impl Fn(&Rec) -> f64, y: impl Fn(&Rec) -> f64) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = recs
        .iter()
        .map(|r| (x(r), y(r)))
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// Two columns of a CSV as (x, y) pairs (non-finite pairs dropped).
pub fn columns(csv: &Csv, x: &str, y: &str) -> Vec<(f64, f64)> {
    match (csv.numbers(x), csv.numbers(y)) {
        (Some(a), Some(b)) => a
            .into_iter()
            .zip(b)
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .collect(),
        _ => vec![],
    }
}

/// Mean of y over x in (a, b].
pub fn window_mean(pts: &[(f64, f64)], a: f64, b: f64) -> Option<f64> {
    let v: Vec<f64> = pts
        .iter()
        .filter(|(x, _)| *x > a && *x <= b)
        .map(|p| p.1)
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}
