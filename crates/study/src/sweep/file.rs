//! The sweep file: its format, what it parses into, and the checks of its shape; the values of
//! its axes and how one is applied to a case. Its expansion into points is [`super::points`].
//!
//! ```toml
//! base = "case.toml"            # a case file, relative to this file; or an inline [case]
//! mode = "grid"                 # "grid" (every combination) or "zip" (equal-length lists)
//!
//! [axes]                        # dotted case keys → lists, applied like --set
//! "column.relative_density" = [0.1, 0.2, 0.4]
//! "target.mass_ratio" = [1, 4, 16, inf]
//!
//! [[figure]]                    # optional; defaults when absent
//! x = "target.mass_ratio"
//! y = "It_ss_over_I0"           # or a list of summary keys
//! curves = "column.relative_density"
//! ```
//!
//! One rule goes beyond `--set`: `target.mass_ratio = inf` is the fixed target (M̄ → ∞,
//! docs/physics.md §4), so it sets `target.kind = "fixed"` and drops the mass; a finite mass ratio
//! sets `target.kind = "free"`.

use crate::config::{apply_set, InputError};
use std::path::{Path, PathBuf};

/// How the axes combine into points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Cartesian product, last axis fastest.
    Grid,
    /// Element-wise: point k takes the k-th value of every axis.
    Zip,
}

/// One axis: a dotted case key and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// `table.key`, e.g. `column.relative_density`.
    pub key: String,
    /// The values, as TOML values.
    pub values: Vec<toml::Value>,
}

/// Where a figure's data come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FigureSource {
    /// One point per run: summary scalars (or axis values) against each other.
    Summary,
    /// One curve per run: two `timeseries.csv` columns against each other.
    Timeseries,
}

/// A `[[figure]]` of the sweep file.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureSpec {
    /// Horizontal quantity: an axis key or a summary (timeseries) column.
    pub x: String,
    /// Vertical quantities.
    pub y: Vec<String>,
    /// Axis whose values make separate curves (summary figures).
    pub curves: Option<String>,
    /// Title (default: "y against x").
    pub title: Option<String>,
    /// Axis labels (default: the quantity's symbol).
    pub x_label: Option<String>,
    /// Vertical axis label.
    pub y_label: Option<String>,
    /// Plot log10 of x (default: true for `target.mass_ratio` spanning a decade or more).
    pub log_x: Option<bool>,
    /// File name under DIR/figures (default from x and y).
    pub file: Option<String>,
    /// A line under the plot.
    pub caption: Option<String>,
    /// Data source.
    pub source: FigureSource,
}

/// A parsed sweep.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The base case as a TOML table (before the axes).
    pub base: toml::Table,
    /// Folder that relative paths of the base case (column.initial) are read from.
    pub base_dir: PathBuf,
    /// Where the base came from, for messages.
    pub origin: String,
    /// The axes in file order.
    pub axes: Vec<Axis>,
    /// Grid or zip.
    pub mode: Mode,
    /// Declared figures (defaults are added when empty).
    pub figures: Vec<FigureSpec>,
    /// Title of the sweep.
    pub title: Option<String>,
}

/// A TOML error of `origin` as an input error.
pub(super) fn toml_err(origin: &str, e: impl std::fmt::Display) -> InputError {
    InputError::Toml {
        path: origin.to_string(),
        message: e.to_string().trim().to_string(),
    }
}

fn sweep_err(origin: &str, message: impl Into<String>) -> InputError {
    InputError::Toml {
        path: origin.to_string(),
        message: message.into(),
    }
}

/// Flatten `[axes]` (either quoted dotted keys or nested tables) into `table.key` axes.
fn flatten_axes(
    origin: &str,
    prefix: &str,
    t: &toml::Table,
    out: &mut Vec<Axis>,
) -> Result<(), InputError> {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(sub) => flatten_axes(origin, &key, sub, out)?,
            toml::Value::Array(a) => {
                if a.is_empty() {
                    return Err(sweep_err(
                        origin,
                        format!("axis `{key}` has no values: give a non-empty list"),
                    ));
                }
                out.push(Axis {
                    key,
                    values: a.clone(),
                })
            }
            other => {
                return Err(sweep_err(
                    origin,
                    format!(
                        "axis `{key}` must be a list of values, e.g. [{other}], not a single {}",
                        other.type_str()
                    ),
                ))
            }
        }
    }
    Ok(())
}

fn get_str(origin: &str, t: &toml::Table, key: &str) -> Result<Option<String>, InputError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::String(s)) => Ok(Some(s.clone())),
        Some(v) => Err(sweep_err(
            origin,
            format!("`{key}` must be a string, not a {}", v.type_str()),
        )),
    }
}

fn parse_figure(origin: &str, i: usize, v: &toml::Value) -> Result<FigureSpec, InputError> {
    let toml::Value::Table(t) = v else {
        return Err(sweep_err(origin, "[[figure]] entries must be tables"));
    };
    let known = [
        "x", "y", "curves", "title", "x_label", "y_label", "log_x", "file", "caption", "source",
    ];
    if let Some(k) = t.keys().find(|k| !known.contains(&k.as_str())) {
        return Err(sweep_err(
            origin,
            format!(
                "figure {}: unknown key `{k}`, expected one of {}",
                i + 1,
                known.join(", ")
            ),
        ));
    }
    let x = get_str(origin, t, "x")?
        .ok_or_else(|| sweep_err(origin, format!("figure {}: `x` is missing", i + 1)))?;
    let y = match t.get("y") {
        Some(toml::Value::String(s)) => vec![s.clone()],
        Some(toml::Value::Array(a)) if !a.is_empty() => a
            .iter()
            .map(|v| {
                v.as_str().map(str::to_string).ok_or_else(|| {
                    sweep_err(origin, format!("figure {}: `y` must hold strings", i + 1))
                })
            })
            .collect::<Result<_, _>>()?,
        _ => {
            return Err(sweep_err(
                origin,
                format!(
                    "figure {}: `y` is missing (a summary key or a list of them)",
                    i + 1
                ),
            ))
        }
    };
    let log_x = match t.get("log_x") {
        None => None,
        Some(toml::Value::Boolean(b)) => Some(*b),
        Some(_) => {
            return Err(sweep_err(
                origin,
                format!("figure {}: `log_x` must be true or false", i + 1),
            ))
        }
    };
    let source = match get_str(origin, t, "source")?.as_deref() {
        None | Some("summary") => FigureSource::Summary,
        Some("timeseries") => FigureSource::Timeseries,
        Some(s) => {
            return Err(sweep_err(
                origin,
                format!(
                    "figure {}: source = \"{s}\" is not allowed: \"summary\" or \"timeseries\"",
                    i + 1
                ),
            ))
        }
    };
    Ok(FigureSpec {
        x,
        y,
        curves: get_str(origin, t, "curves")?,
        title: get_str(origin, t, "title")?,
        x_label: get_str(origin, t, "x_label")?,
        y_label: get_str(origin, t, "y_label")?,
        log_x,
        file: get_str(origin, t, "file")?,
        caption: get_str(origin, t, "caption")?,
        source,
    })
}

/// The sweeps `sandslug sweep NAME` runs without a file: the example sweep files, built into
/// the program (name, text).
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "mass-ratio",
        include_str!("../../../../examples/sweeps/mass-ratio.toml"),
    ),
    (
        "sandwich-core-strength",
        include_str!("../../../../examples/sweeps/sandwich-core-strength.toml"),
    ),
];

impl Sweep {
    /// Read a sweep file, or take the built-in sweep of that name ([`BUILTIN`]) when no such
    /// file exists.
    pub fn load(path: &Path, sets: &[String]) -> Result<Sweep, InputError> {
        if !path.exists() {
            if let Some((name, text)) = BUILTIN.iter().find(|(n, _)| Path::new(n) == path) {
                let origin = format!("built-in sweep {name}");
                return Sweep::parse(text, &origin, Path::new("."), sets);
            }
        }
        let text = std::fs::read_to_string(path).map_err(|source| InputError::ReadSweep {
            path: path.to_path_buf(),
            source,
            builtin: BUILTIN
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Sweep::parse(&text, &path.display().to_string(), &dir, sets)
    }

    /// Parse sweep-file text; `dir` is the folder relative paths are resolved against, `sets`
    /// are `--set` overrides of the base case.
    pub fn parse(
        text: &str,
        origin: &str,
        dir: &Path,
        sets: &[String],
    ) -> Result<Sweep, InputError> {
        let top: toml::Table = text.parse().map_err(|e| toml_err(origin, e))?;
        let known = ["base", "case", "axes", "mode", "figure", "title"];
        if let Some(k) = top.keys().find(|k| !known.contains(&k.as_str())) {
            return Err(sweep_err(
                origin,
                format!(
                    "unknown key `{k}` in the sweep file, expected one of {}",
                    known.join(", ")
                ),
            ));
        }
        let (mut base, base_dir, base_origin) =
            match (get_str(origin, &top, "base")?, top.get("case")) {
                (Some(_), Some(_)) => {
                    return Err(sweep_err(
                        origin,
                        "give either `base = \"case.toml\"` or an inline [case] table, not both",
                    ))
                }
                (Some(rel), None) => {
                    let p = dir.join(&rel);
                    let t = std::fs::read_to_string(&p).map_err(|source| InputError::Read {
                        path: p.clone(),
                        source,
                    })?;
                    let table: toml::Table = t
                        .parse()
                        .map_err(|e| toml_err(&p.display().to_string(), e))?;
                    let d = p.parent().map(Path::to_path_buf).unwrap_or_default();
                    (table, d, p.display().to_string())
                }
                (None, Some(toml::Value::Table(t))) => {
                    (t.clone(), dir.to_path_buf(), origin.to_string())
                }
                (None, Some(_)) => return Err(sweep_err(origin, "`case` must be a table")),
                (None, None) => (toml::Table::new(), dir.to_path_buf(), origin.to_string()),
            };
        for s in sets {
            apply_set(&mut base, s)?;
        }
        let mode = match get_str(origin, &top, "mode")?.as_deref() {
            None | Some("grid") => Mode::Grid,
            Some("zip") => Mode::Zip,
            Some(m) => {
                return Err(sweep_err(
                    origin,
                    format!("mode = \"{m}\" is not allowed: \"grid\" or \"zip\""),
                ))
            }
        };
        let mut axes = vec![];
        match top.get("axes") {
            None => {}
            Some(toml::Value::Table(t)) => flatten_axes(origin, "", t, &mut axes)?,
            Some(_) => {
                return Err(sweep_err(
                    origin,
                    "[axes] must be a table of key = [values]",
                ))
            }
        }
        let figures = match top.get("figure") {
            None => vec![],
            Some(toml::Value::Array(a)) => a
                .iter()
                .enumerate()
                .map(|(i, v)| parse_figure(origin, i, v))
                .collect::<Result<_, _>>()?,
            Some(_) => return Err(sweep_err(origin, "use [[figure]] tables for figures")),
        };
        let sweep = Sweep {
            base,
            base_dir,
            origin: base_origin,
            axes,
            mode,
            figures,
            title: get_str(origin, &top, "title")?,
        };
        sweep.check_shape(origin)?;
        Ok(sweep)
    }

    fn check_shape(&self, origin: &str) -> Result<(), InputError> {
        for a in &self.axes {
            let parts: Vec<&str> = a.key.split('.').collect();
            if parts.len() != 2 || parts.iter().any(|p| p.is_empty()) {
                return Err(sweep_err(
                    origin,
                    format!(
                        "axis `{}`: the key must be table.key, e.g. column.relative_density",
                        a.key
                    ),
                ));
            }
        }
        if self.mode == Mode::Zip {
            if let Some(first) = self.axes.first() {
                for a in &self.axes[1..] {
                    if a.values.len() != first.values.len() {
                        return Err(sweep_err(
                            origin,
                            format!(
                                "mode = \"zip\" needs lists of equal length: `{}` has {}, `{}` has {}",
                                first.key,
                                first.values.len(),
                                a.key,
                                a.values.len()
                            ),
                        ));
                    }
                }
            }
        }
        let n = self.len();
        if n > 100_000 {
            return Err(sweep_err(
                origin,
                format!("the sweep has {n} points, more than the limit of 100000"),
            ));
        }
        for f in &self.figures {
            if let Some(c) = &f.curves {
                if !self.axes.iter().any(|a| &a.key == c) {
                    return Err(sweep_err(
                        origin,
                        format!("figure: curves = \"{c}\" is not an axis of this sweep"),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Apply one axis value to a case table (like `--set key=value`, plus the M̄ = ∞ rule).
pub fn apply_axis_value(
    table: &mut toml::Table,
    key: &str,
    v: &toml::Value,
) -> Result<(), InputError> {
    if key == "target.mass_ratio" {
        let m = match v {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        };
        if let Some(m) = m {
            let target = table
                .entry("target")
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            if let toml::Value::Table(t) = target {
                t.remove("areal_mass");
                if m == f64::INFINITY {
                    t.remove("mass_ratio");
                    t.insert("kind".into(), toml::Value::String("fixed".into()));
                    return Ok(());
                }
                t.insert("kind".into(), toml::Value::String("free".into()));
            }
        }
    }
    apply_set(table, &format!("{key}={}", value_literal(v)))
}

/// A TOML literal for a value (what `--set` would be given).
pub fn value_literal(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) if f.is_infinite() => {
            if *f > 0.0 {
                "inf".into()
            } else {
                "-inf".into()
            }
        }
        toml::Value::Float(f) if f.is_nan() => "nan".into(),
        other => other.to_string(),
    }
}

/// A value as a CSV cell / label: strings bare, numbers as TOML writes them.
pub fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => value_literal(other),
    }
}

/// A value as a number, when it is one (`inf` included).
pub fn value_number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(text: &str) -> Result<Sweep, InputError> {
        Sweep::parse(text, "test.toml", Path::new("."), &[])
    }

    #[test]
    fn nested_axes_flatten_in_file_order() {
        let s = sweep("[axes.target]\nmass_ratio = [1, 2]\n[axes.column]\nwidth = [30]\n").unwrap();
        let keys: Vec<&str> = s.axes.iter().map(|a| a.key.as_str()).collect();
        assert_eq!(keys, ["target.mass_ratio", "column.width"]);
    }

    #[test]
    fn mass_ratio_inf_is_the_fixed_target() {
        let mut t = toml::Table::new();
        apply_axis_value(&mut t, "target.mass_ratio", &toml::Value::Float(4.0)).unwrap();
        assert_eq!(t["target"]["kind"].as_str(), Some("free"));
        apply_axis_value(
            &mut t,
            "target.mass_ratio",
            &toml::Value::Float(f64::INFINITY),
        )
        .unwrap();
        assert_eq!(t["target"]["kind"].as_str(), Some("fixed"));
        assert!(t["target"].get("mass_ratio").is_none());
    }
}
