//! The sweep file and its expansion into points.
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
//! Grid points are numbered with the last axis varying fastest. Every point's case is parsed
//! and validated before anything runs, so a misspelled axis key or a value out of range is
//! an input error that leaves no output.
//!
//! One rule goes beyond `--set`: `target.mass_ratio = inf` is the fixed target (M̄ → ∞,
//! spec §4), so it sets `target.kind = "fixed"` and drops the mass; a finite mass ratio
//! sets `target.kind = "free"`.

use crate::config::{apply_set, parse_case, InputError, Loaded};
use case::spec::CaseFile;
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

/// One point of a sweep, validated.
pub struct Point {
    /// 0-based index.
    pub index: usize,
    /// The axis values of this point (same order as the axes).
    pub values: Vec<toml::Value>,
    /// Folder name under DIR/points: `<index>-<slug>`.
    pub dir_name: String,
    /// The validated case.
    pub loaded: Loaded,
    /// The resolved case as `case.toml` records it (compared on resume).
    pub resolved: toml::Table,
    /// A rough cost (discs × steps) for the ETA.
    pub cost: f64,
}

fn toml_err(origin: &str, e: impl std::fmt::Display) -> InputError {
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

impl Sweep {
    /// Read a sweep file.
    pub fn load(path: &Path, sets: &[String]) -> Result<Sweep, InputError> {
        let text = std::fs::read_to_string(path).map_err(|source| InputError::Read {
            path: path.to_path_buf(),
            source,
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

    /// Number of points.
    pub fn len(&self) -> usize {
        match self.mode {
            Mode::Grid => self.axes.iter().map(|a| a.values.len()).product(),
            Mode::Zip => self.axes.first().map_or(1, |a| a.values.len()),
        }
    }

    /// The axis values of every point, in point order.
    pub fn combinations(&self) -> Vec<Vec<toml::Value>> {
        let n = self.len();
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let mut vals = Vec::with_capacity(self.axes.len());
            match self.mode {
                Mode::Zip => {
                    for a in &self.axes {
                        vals.push(a.values[k].clone());
                    }
                }
                Mode::Grid => {
                    let mut rem = k;
                    let mut rev = vec![];
                    for a in self.axes.iter().rev() {
                        let m = a.values.len();
                        rev.push(a.values[rem % m].clone());
                        rem /= m;
                    }
                    rev.reverse();
                    vals = rev;
                }
            }
            out.push(vals);
        }
        out
    }

    /// Index of an axis by key.
    pub fn axis_index(&self, key: &str) -> Option<usize> {
        self.axes.iter().position(|a| a.key == key)
    }

    /// Expand and validate every point. Nothing runs; the first bad point is an error that
    /// names the point and the key.
    pub fn points(&self) -> Result<Vec<Point>, InputError> {
        let combos = self.combinations();
        let width = combos.len().saturating_sub(1).to_string().len().max(3);
        let mut points = Vec::with_capacity(combos.len());
        for (index, values) in combos.into_iter().enumerate() {
            let label = point_label(&self.axes, &values);
            let wrap = |e: InputError| InputError::Toml {
                path: self.origin.clone(),
                message: format!("sweep point {index} ({label}): {e}"),
            };
            let mut table = self.base.clone();
            for (a, v) in self.axes.iter().zip(&values) {
                apply_axis_value(&mut table, &a.key, v).map_err(wrap)?;
            }
            let text = toml::to_string(&table).map_err(|e| wrap(toml_err(&self.origin, e)))?;
            let file = parse_case(&text, &self.origin, &[]).map_err(wrap)?;
            let case = file.validate().map_err(|e| wrap(InputError::Case(e)))?;
            let resolved = resolved_table(&case.file).map_err(wrap)?;
            let cost = super::exec::estimated_cost(&case);
            let loaded = Loaded {
                case,
                base: self.base_dir.clone(),
            };
            crate::commands::preflight(&loaded).map_err(|e| match e.downcast::<InputError>() {
                Ok(ie) => wrap(ie),
                Err(other) => wrap(InputError::Set {
                    arg: "the point's case".into(),
                    message: format!("{other:#}"),
                }),
            })?;
            let slug = slug(&self.axes, &values);
            let dir_name = if slug.is_empty() {
                format!("{index:0width$}")
            } else {
                format!("{index:0width$}-{slug}")
            };
            points.push(Point {
                index,
                values,
                dir_name,
                loaded,
                resolved,
                cost,
            });
        }
        Ok(points)
    }
}

/// The resolved case as recorded in a point's `case.toml`.
pub fn resolved_table(file: &CaseFile) -> Result<toml::Table, InputError> {
    toml::Table::try_from(file).map_err(|e| toml_err("case", e))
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

fn short_key(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}

/// `relative_density=0.2, mass_ratio=4`.
pub fn point_label(axes: &[Axis], values: &[toml::Value]) -> String {
    axes.iter()
        .zip(values)
        .map(|(a, v)| format!("{}={}", short_key(&a.key), value_text(v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Folder-name slug of a point: `relative_density=0.2_mass_ratio=4`, characters outside
/// `[A-Za-z0-9._=+-]` replaced by `-`, at most 120 characters.
pub fn slug(axes: &[Axis], values: &[toml::Value]) -> String {
    let s: String = axes
        .iter()
        .zip(values)
        .map(|(a, v)| format!("{}={}", short_key(&a.key), value_text(v)))
        .collect::<Vec<_>>()
        .join("_")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._=+-".contains(c) {
                c
            } else {
                '-'
            }
        })
        .collect();
    s.chars().take(120).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(text: &str) -> Result<Sweep, InputError> {
        Sweep::parse(text, "test.toml", Path::new("."), &[])
    }

    #[test]
    fn grid_is_row_major_with_the_last_axis_fastest() {
        let s = sweep(
            "[axes]\n\"column.relative_density\" = [0.1, 0.2]\n\"target.mass_ratio\" = [1, 4, 16]\n",
        )
        .unwrap();
        assert_eq!(s.len(), 6);
        let c = s.combinations();
        let txt: Vec<String> = c
            .iter()
            .map(|v| v.iter().map(value_text).collect::<Vec<_>>().join(" "))
            .collect();
        assert_eq!(
            txt,
            ["0.1 1", "0.1 4", "0.1 16", "0.2 1", "0.2 4", "0.2 16"]
        );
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
