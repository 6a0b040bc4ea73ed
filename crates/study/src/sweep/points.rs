//! A sweep's points: the axes combined into points (grid or zip), each point's case built
//! from the base case and its axis values, validated, and named.
//!
//! Grid points are numbered with the last axis varying fastest. Every point's case is parsed
//! and validated before anything runs, so a misspelled axis key or a value out of range is
//! an input error that leaves no output.

use super::file::{apply_axis_value, toml_err, value_text, Axis, Mode, Sweep};
use crate::config::{parse_case, InputError, Loaded};
use case::spec::CaseFile;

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

impl Sweep {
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

    /// True for a sweep without points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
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
            crate::execute::preflight(&loaded).map_err(|e| match e.downcast::<InputError>() {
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

/// `short_key=value` of every axis of a point (the last part of each dotted key).
fn key_values(axes: &[Axis], values: &[toml::Value]) -> Vec<String> {
    axes.iter()
        .zip(values)
        .map(|(a, v)| {
            let key = a.key.rsplit('.').next().unwrap_or(&a.key);
            format!("{key}={}", value_text(v))
        })
        .collect()
}

/// `relative_density=0.2, mass_ratio=4`.
pub fn point_label(axes: &[Axis], values: &[toml::Value]) -> String {
    key_values(axes, values).join(", ")
}

/// Folder-name slug of a point: `relative_density=0.2_mass_ratio=4`, characters outside
/// `[A-Za-z0-9._=+-]` replaced by `-`, at most 120 characters.
pub fn slug(axes: &[Axis], values: &[toml::Value]) -> String {
    let s: String = key_values(axes, values)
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
    use std::path::Path;

    #[test]
    fn grid_is_row_major_with_the_last_axis_fastest() {
        let text =
            "[axes]\n\"column.relative_density\" = [0.1, 0.2]\n\"target.mass_ratio\" = [1, 4, 16]\n";
        let s = Sweep::parse(text, "test.toml", Path::new("."), &[]).unwrap();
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
}
