//! `summary.json` read with its key order kept, and the aggregate tables `sweep.csv` and
//! `timings.csv`.
//!
//! `sweep.csv` holds only what a run determines: `index`, `point`, the axis values, then every
//! scalar of `summary.json` in the file's order (keys first seen in a later point are appended
//! in point order). The wall-clock keys (`wall_seconds`, `particle_steps_per_second`) differ
//! from one run of the same case to the next, so they go to `timings.csv` instead; that keeps
//! `sweep.csv` byte-identical between an uninterrupted sweep and a resumed one, and for any
//! `--jobs`.

use super::file::{value_text, Axis};
use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use std::fmt::Write as _;

/// Keys of `summary.json` that depend on the clock, not on the case.
pub const TIMING_KEYS: [&str; 2] = ["wall_seconds", "particle_steps_per_second"];

/// A JSON object with its key order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ordered(pub Vec<(String, serde_json::Value)>);

impl<'de> Deserialize<'de> for Ordered {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Ordered;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<Ordered, A::Error> {
                let mut v = vec![];
                while let Some((k, x)) = m.next_entry::<String, serde_json::Value>()? {
                    v.push((k, x));
                }
                Ok(Ordered(v))
            }
        }
        d.deserialize_map(V)
    }
}

impl Ordered {
    /// Parse JSON object text.
    pub fn parse(text: &str) -> Result<Ordered, serde_json::Error> {
        serde_json::from_str(text)
    }

    /// The value of a key.
    pub fn get(&self, key: &str) -> Option<&serde_json::Value> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    /// A numeric value.
    pub fn number(&self, key: &str) -> Option<f64> {
        self.get(key).and_then(serde_json::Value::as_f64)
    }

    /// A string value.
    pub fn text(&self, key: &str) -> Option<&str> {
        self.get(key).and_then(serde_json::Value::as_str)
    }
}

/// One CSV cell, quoted when it holds a comma, a quote or a line break.
pub fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A JSON scalar as a cell: null → empty, numbers as serde_json writes them (shortest
/// round-trip form), strings bare; arrays and objects as compact JSON.
pub fn json_cell(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => String::new(),
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The summary columns of `sweep.csv`: union of the keys over the results in point order,
/// wall-clock keys left out.
pub fn summary_columns<'a>(results: impl Iterator<Item = &'a Ordered>) -> Vec<String> {
    let mut cols: Vec<String> = vec![];
    for r in results {
        for (k, _) in &r.0 {
            if !TIMING_KEYS.contains(&k.as_str()) && !cols.contains(k) {
                cols.push(k.clone());
            }
        }
    }
    cols
}

/// A finished point as the tables see it.
pub struct TableRow<'a> {
    /// Point index.
    pub index: usize,
    /// Folder name.
    pub dir: &'a str,
    /// Axis values.
    pub values: &'a [toml::Value],
    /// Summary.
    pub summary: &'a Ordered,
}

/// `sweep.csv` text.
pub fn sweep_csv(axes: &[Axis], rows: &[TableRow]) -> String {
    let cols = summary_columns(rows.iter().map(|r| r.summary));
    let mut s = String::from("index,point");
    for a in axes {
        s.push(',');
        s.push_str(&csv_cell(&a.key));
    }
    for c in &cols {
        s.push(',');
        s.push_str(&csv_cell(c));
    }
    s.push('\n');
    for r in rows {
        let _ = write!(s, "{},{}", r.index, csv_cell(r.dir));
        for v in r.values {
            s.push(',');
            s.push_str(&csv_cell(&value_text(v)));
        }
        for c in &cols {
            s.push(',');
            s.push_str(&csv_cell(
                &r.summary.get(c).map(json_cell).unwrap_or_default(),
            ));
        }
        s.push('\n');
    }
    s
}

/// `timings.csv` text: wall-clock seconds of each finished point and whether this invocation
/// ran it.
pub fn timings_csv(rows: &[(TableRow, bool)]) -> String {
    let mut s = String::from("index,point,ran_now");
    for k in TIMING_KEYS {
        s.push(',');
        s.push_str(k);
    }
    s.push('\n');
    for (r, ran) in rows {
        let _ = write!(s, "{},{},{}", r.index, csv_cell(r.dir), ran);
        for k in TIMING_KEYS {
            s.push(',');
            s.push_str(&r.summary.get(k).map(json_cell).unwrap_or_default());
        }
        s.push('\n');
    }
    s
}

/// A parsed CSV file with a header (simple: quoted cells with commas are supported, line
/// breaks inside cells are not).
#[derive(Clone, Debug, Default)]
pub struct Csv {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

fn split_csv_line(line: &str) -> Vec<String> {
    let mut out = vec![];
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cur)),
            (c, _) => cur.push(c),
        }
    }
    out.push(cur);
    out
}

impl Csv {
    /// Parse CSV text.
    pub fn parse(text: &str) -> Csv {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines.next().map(split_csv_line).unwrap_or_default();
        let rows = lines.map(split_csv_line).collect();
        Csv { header, rows }
    }

    /// Index of a column.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// A numeric column (empty or unparsable cells are NaN).
    pub fn numbers(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.col(name)?;
        Some(
            self.rows
                .iter()
                .map(|r| {
                    r.get(k)
                        .and_then(|c| c.trim().parse::<f64>().ok())
                        .unwrap_or(f64::NAN)
                })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_order_is_kept_and_cells_are_quoted() {
        let o = Ordered::parse(r#"{"z": 1, "a": null, "m": "x,y", "wall_seconds": 3.5}"#).unwrap();
        let keys: Vec<&str> = o.0.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, ["z", "a", "m", "wall_seconds"]);
        assert_eq!(summary_columns([&o].into_iter()), ["z", "a", "m"]);
        assert_eq!(csv_cell("x,y"), "\"x,y\"");
        let c = Csv::parse("a,b\n1,\"x,y\"\n");
        assert_eq!(c.rows[0], ["1", "x,y"]);
    }
}
