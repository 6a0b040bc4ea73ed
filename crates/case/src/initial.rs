//! Initial disc positions from text: LAMMPS data files and `x,y` CSV, plus a LAMMPS data
//! writer and a check that positions form a valid column.
//!
//! All lengths are in metres. The parsers take the text (the caller reads the file), keep the
//! 1-based line of every disc for error messages, never panic and allocate only in proportion
//! to the text.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::hash::{BuildHasherDefault, Hasher};

use crate::error::{quote, CaseError};
use crate::packing::Lateral;

/// Relative tolerance on the diameter of every disc in a LAMMPS data file.
pub const DIAMETER_REL_TOL: f64 = 1e-6;
/// Highest centre y (and widest column) [`validate_column`] accepts, in diameters.
pub const MAX_EXTENT_DIAMETERS: f64 = 1e9;

/// One disc read from a file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImportedDisc {
    /// Centre (x, y), m.
    pub pos: [f64; 2],
    /// 1-based line of the text that gave this disc.
    pub line: usize,
    /// Atom id of a LAMMPS data file; for CSV, the 1-based number of the data row.
    pub id: u64,
}

const ATOM_FIELDS: &str =
    "7 (id type diameter density x y z) or 10 (the same and image flags ix iy iz)";

/// LAMMPS section keywords (first word of the section line); `... Coeffs` lines are sections too.
const SECTIONS: [&str; 11] = [
    "Atoms",
    "Velocities",
    "Masses",
    "Ellipsoids",
    "Lines",
    "Triangles",
    "Bodies",
    "Bonds",
    "Angles",
    "Dihedrals",
    "Impropers",
];

fn check_diameter(diameter: f64) -> Result<(), CaseError> {
    if diameter.is_finite() && diameter > 0.0 {
        Ok(())
    } else {
        Err(CaseError::InvalidParameter {
            name: "diameter",
            value: diameter,
            allowed: "give the disc diameter D in metres, finite and > 0".into(),
        })
    }
}

fn number(tok: &str, line: usize, field: &'static str) -> Result<f64, CaseError> {
    let v: f64 = tok.parse().map_err(|_| CaseError::BadNumber {
        line,
        field,
        value: quote(tok),
        kind: "a number",
    })?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CaseError::NonFinite {
            line,
            field,
            value: quote(tok),
        })
    }
}

fn positive_integer(tok: &str, line: usize, field: &'static str) -> Result<u64, CaseError> {
    match tok.parse::<u64>() {
        Ok(v) if v > 0 => Ok(v),
        _ => Err(CaseError::BadNumber {
            line,
            field,
            value: quote(tok),
            kind: "a positive integer",
        }),
    }
}

/// Where the parser is in a LAMMPS data file.
#[derive(Clone, Copy, PartialEq)]
enum Part {
    Header,
    Atoms,
    Skipped,
}

/// Read the `Atoms # sphere` section of a LAMMPS data file (SI units).
///
/// Atom lines are `id type diameter density x y z`, optionally followed by the image flags
/// `ix iy iz`, which must be 0. Every diameter must equal `diameter` (m) within a relative
/// [`DIAMETER_REL_TOL`]; densities are read but ignored, as is z. As in LAMMPS, the first line
/// is the title and everything after `#` is a comment; the header must give `N atoms` and the
/// section must hold exactly N atom lines with distinct ids. Other sections (`Velocities`,
/// `Masses`, `... Coeffs`, ...) are skipped. Discs come back in file order.
pub fn parse_lammps_data(text: &str, diameter: f64) -> Result<Vec<ImportedDisc>, CaseError> {
    check_diameter(diameter)?;
    let mut part = Part::Header;
    let mut declared: Option<(u64, usize)> = None;
    let mut atoms_line: Option<usize> = None;
    let mut discs = Vec::new();
    // Anything besides the title line.
    let mut any_content = false;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let (content, comment) = raw.split_once('#').unwrap_or((raw, ""));
        if index == 0 {
            continue; // the title line
        }
        let mut tokens = content.split_whitespace();
        let Some(first) = tokens.next() else { continue };
        any_content = true;
        let starts_alpha = first.starts_with(|c: char| c.is_ascii_alphabetic());
        let is_section = SECTIONS.contains(&first) || content.trim_end().ends_with("Coeffs");
        if is_section {
            part = Part::Skipped;
            if first == "Atoms" {
                if let Some(first_line) = atoms_line {
                    return Err(CaseError::DuplicateAtomsSection { line, first_line });
                }
                let style = comment.split_whitespace().next().unwrap_or("sphere");
                if style != "sphere" {
                    return Err(CaseError::UnsupportedAtomStyle {
                        line,
                        style: quote(style),
                    });
                }
                atoms_line = Some(line);
                part = Part::Atoms;
            }
            continue;
        }
        match part {
            Part::Header if starts_alpha => {
                return Err(CaseError::UnknownKeyword {
                    line,
                    text: quote(content.trim()),
                });
            }
            Part::Header => {
                let (second, third) = (tokens.next(), tokens.next());
                if second == Some("atoms") && third.is_none() {
                    if let Some((_, first_line)) = declared {
                        return Err(CaseError::DuplicateHeader {
                            line,
                            first_line,
                            keyword: "atoms",
                        });
                    }
                    let count = first.parse::<u64>().map_err(|_| CaseError::BadNumber {
                        line,
                        field: "atom count",
                        value: quote(first),
                        kind: "a non-negative integer",
                    })?;
                    declared = Some((count, line));
                }
            }
            Part::Atoms => discs.push(atom_line(content, line, diameter)?),
            Part::Skipped => {}
        }
    }
    if !any_content {
        return Err(CaseError::EmptyInput {
            format: "LAMMPS data",
        });
    }
    if atoms_line.is_none() {
        return Err(CaseError::MissingAtomsSection);
    }
    let Some((count, header_line)) = declared else {
        return Err(CaseError::MissingAtomCount);
    };
    if count != discs.len() as u64 {
        return Err(CaseError::AtomCountMismatch {
            header_line,
            declared: count,
            found: discs.len(),
        });
    }
    if discs.is_empty() {
        return Err(CaseError::EmptyInput {
            format: "LAMMPS data",
        });
    }
    check_unique_ids(&discs)?;
    Ok(discs)
}

/// One `id type diameter density x y z [ix iy iz]` line.
fn atom_line(content: &str, line: usize, diameter: f64) -> Result<ImportedDisc, CaseError> {
    let mut fields = [""; 10];
    let mut found = 0;
    for tok in content.split_whitespace() {
        if found < fields.len() {
            fields[found] = tok;
        }
        found += 1;
    }
    if found != 7 && found != 10 {
        return Err(CaseError::ColumnCount {
            line,
            found,
            expected: ATOM_FIELDS,
        });
    }
    let id = positive_integer(fields[0], line, "atom id")?;
    positive_integer(fields[1], line, "atom type")?;
    let d = number(fields[2], line, "diameter")?;
    number(fields[3], line, "density")?;
    let x = number(fields[4], line, "x")?;
    let y = number(fields[5], line, "y")?;
    number(fields[6], line, "z")?;
    if found == 10 {
        let names = ["image flag ix", "image flag iy", "image flag iz"];
        for (tok, name) in fields[7..].iter().zip(names) {
            match tok.parse::<i64>() {
                Ok(0) => {}
                Ok(_) => {
                    return Err(CaseError::NonZeroImageFlags {
                        line,
                        found: quote(&fields[7..].join(" ")),
                    })
                }
                Err(_) => {
                    return Err(CaseError::BadNumber {
                        line,
                        field: name,
                        value: quote(tok),
                        kind: "an integer",
                    })
                }
            }
        }
    }
    if (d - diameter).abs() > DIAMETER_REL_TOL * diameter {
        return Err(CaseError::WrongDiameter {
            line,
            found: d,
            expected: diameter,
        });
    }
    Ok(ImportedDisc {
        pos: [x, y],
        line,
        id,
    })
}

fn check_unique_ids(discs: &[ImportedDisc]) -> Result<(), CaseError> {
    let mut by_id: Vec<(u64, usize)> = discs.iter().map(|d| (d.id, d.line)).collect();
    by_id.sort_unstable();
    // Report the repeat that comes first in the file.
    let repeat = by_id
        .windows(2)
        .filter(|w| w[0].0 == w[1].0)
        .min_by_key(|w| w[1].1);
    match repeat {
        Some(w) => Err(CaseError::DuplicateId {
            line: w[1].1,
            first_line: w[0].1,
            id: w[0].0,
        }),
        None => Ok(()),
    }
}

/// Read a CSV of disc centres in metres: the header `x,y`, then one `x,y` line per disc.
///
/// Blank lines are skipped, spaces around fields are allowed, a UTF-8 byte-order mark is
/// ignored. Discs come back in file order; `id` is the data row number.
pub fn parse_csv_xy(text: &str) -> Result<Vec<ImportedDisc>, CaseError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((header_line, header)) = lines.next() else {
        return Err(CaseError::EmptyInput { format: "CSV" });
    };
    let names: Vec<&str> = header.split(',').take(3).map(str::trim).collect();
    if names != ["x", "y"] {
        return Err(CaseError::CsvHeader {
            line: header_line,
            found: quote(header.trim()),
        });
    }
    let mut discs = Vec::new();
    for (line, l) in lines {
        let mut fields = l.split(',');
        let (Some(xs), Some(ys), None) = (fields.next(), fields.next(), fields.next()) else {
            return Err(CaseError::ColumnCount {
                line,
                found: l.split(',').count(),
                expected: "2 (x,y)",
            });
        };
        let x = number(xs.trim(), line, "x")?;
        let y = number(ys.trim(), line, "y")?;
        discs.push(ImportedDisc {
            pos: [x, y],
            line,
            id: discs.len() as u64 + 1,
        });
    }
    if discs.is_empty() {
        return Err(CaseError::EmptyInput { format: "CSV" });
    }
    Ok(discs)
}

/// Write a LAMMPS data file (atom_style sphere, SI units) in the usual layout of a column
/// generator's output: title `column`, `N atoms`, `1 atom types`, the box (`x_bounds`,
/// `y_bounds` in m; z from −D/2 to D/2, ±1e-4 m for D = 200 µm), `Atoms # sphere`, then
/// `id 1 diameter density x y 0` with ids 1..N.
///
/// Numbers are written in the shortest form that reads back to the same f64 (Rust's `{:e}`,
/// as exact as C's `%.17g`), so [`parse_lammps_data`] returns the positions bit for bit.
/// `diameter` in m, `density` in kg/m³ (LAMMPS reads it per volume of a sphere).
pub fn write_lammps_data(
    positions_m: &[[f64; 2]],
    diameter: f64,
    density: f64,
    x_bounds: [f64; 2],
    y_bounds: [f64; 2],
) -> String {
    let mut s = String::with_capacity(96 + 64 * positions_m.len());
    let half = 0.5 * diameter;
    // Writing to a String cannot fail.
    let _ = write!(
        s,
        "column\n\n{} atoms\n1 atom types\n\n{:e} {:e} xlo xhi\n{:e} {:e} ylo yhi\n\
         {:e} {:e} zlo zhi\n\nAtoms # sphere\n\n",
        positions_m.len(),
        x_bounds[0],
        x_bounds[1],
        y_bounds[0],
        y_bounds[1],
        -half,
        half
    );
    for (i, p) in positions_m.iter().enumerate() {
        let _ = writeln!(
            s,
            "{} 1 {:e} {:e} {:e} {:e} 0",
            i + 1,
            diameter,
            density,
            p[0],
            p[1]
        );
    }
    s
}

/// Check that imported discs form a valid column of width `width` (m) for discs of diameter
/// `diameter` (m): every centre in x ∈ [D/2, W − D/2] with walls or x ∈ [0, W) when periodic,
/// y ≥ D/2 (no disc cuts the target plane y = 0) and y ≤ 1e9 D, and no two centres closer than
/// D (minimum image when periodic). Errors name the lines of the offending discs; of several
/// problems, the one on the earliest line is reported. Runs in O(N) with a cell list.
pub fn validate_column(
    discs: &[ImportedDisc],
    diameter: f64,
    width: f64,
    lateral: Lateral,
) -> Result<(), CaseError> {
    check_diameter(diameter)?;
    let periodic = lateral == Lateral::Periodic;
    let min_width = if periodic { 2.0 } else { 1.0 };
    if !(width.is_finite()
        && width >= min_width * diameter
        && width <= MAX_EXTENT_DIAMETERS * diameter)
    {
        return Err(CaseError::InvalidParameter {
            name: "width",
            value: width,
            allowed: format!(
                "give the column width in metres, between {} and {} m",
                min_width * diameter,
                MAX_EXTENT_DIAMETERS * diameter
            ),
        });
    }
    let half = 0.5 * diameter;
    let (x_lo, x_hi) = if periodic {
        (0.0, width)
    } else {
        (half, width - half)
    };
    let y_max = MAX_EXTENT_DIAMETERS * diameter;
    for d in discs {
        let [x, y] = d.pos;
        let inside = if periodic {
            x >= x_lo && x < x_hi
        } else {
            x >= x_lo && x <= x_hi
        };
        if !inside {
            let upper = if periodic { "<" } else { "<=" };
            return Err(CaseError::OutsideColumn {
                line: d.line,
                x,
                allowed: format!("{x_lo} m <= x {upper} {x_hi} m"),
            });
        }
        if y.is_nan() || y < half {
            return Err(CaseError::BelowTarget {
                line: d.line,
                y,
                min: half,
            });
        }
        if y > y_max {
            return Err(CaseError::AboveLimit {
                line: d.line,
                y,
                max: y_max,
            });
        }
    }
    find_overlap(discs, diameter, width, periodic)
}

/// splitmix64 finaliser: a fast, well-mixed hash for the packed cell keys.
#[derive(Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn finish(&self) -> u64 {
        let mut z = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = self.0.rotate_left(8) ^ u64::from(b);
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = v;
    }
}

/// The first disc (in input order) that overlaps another, with its earliest partner.
/// Positions are already checked to lie in the column (so cell indices fit in 32 bits).
fn find_overlap(
    discs: &[ImportedDisc],
    diameter: f64,
    width: f64,
    periodic: bool,
) -> Result<(), CaseError> {
    // Cells a little wider than D, so that rounding in the cell index cannot split a pair
    // closer than D by two cells.
    let side = diameter * (1.0 + 1e-6);
    let x_lo = if periodic { 0.0 } else { 0.5 * diameter };
    let ncx = if periodic {
        ((width / side).floor() as u64).max(1)
    } else {
        (((width - diameter) / side).ceil() as u64).max(1)
    };
    let side_x = if periodic { width / ncx as f64 } else { side };
    let cell = |p: [f64; 2]| -> (u64, u64) {
        let cx = (((p[0] - x_lo) / side_x).max(0.0) as u64).min(ncx - 1);
        let cy = ((p[1] - 0.5 * diameter) / side).max(0.0) as u64;
        (cx, cy)
    };
    let key = |cx: u64, cy: u64| (cy << 32) | cx;
    let mut order: Vec<(u64, usize)> = discs
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let (cx, cy) = cell(d.pos);
            (key(cx, cy), i)
        })
        .collect();
    order.sort_unstable();
    let mut ranges: HashMap<u64, (usize, usize), BuildHasherDefault<CellHasher>> =
        HashMap::default();
    let mut start = 0;
    while start < order.len() {
        let k = order[start].0;
        let end = start + order[start..].iter().take_while(|e| e.0 == k).count();
        ranges.insert(k, (start, end));
        start = end;
    }
    let d_sq = diameter * diameter;
    for (i, a) in discs.iter().enumerate() {
        let (cx, cy) = cell(a.pos);
        let (cols, ncols) = match (periodic, ncx) {
            (true, 1) => ([0, 0, 0], 1),
            (true, 2) => ([0, 1, 0], 2),
            (true, _) => ([(cx + ncx - 1) % ncx, cx, (cx + 1) % ncx], 3),
            (false, _) => {
                let lo = cx.saturating_sub(1);
                (
                    [lo, lo + 1, lo + 2],
                    ((cx + 1).min(ncx - 1) - lo + 1) as usize,
                )
            }
        };
        let mut partner: Option<(usize, f64)> = None;
        for row in cy.saturating_sub(1)..=cy + 1 {
            for &col in &cols[..ncols] {
                let Some(&(s, e)) = ranges.get(&key(col, row)) else {
                    continue;
                };
                for &(_, j) in &order[s..e] {
                    if j == i {
                        continue;
                    }
                    let b = &discs[j];
                    let mut dx = a.pos[0] - b.pos[0];
                    if periodic {
                        dx -= width * (dx / width).round();
                    }
                    let dy = a.pos[1] - b.pos[1];
                    let r_sq = dx * dx + dy * dy;
                    let earlier = match partner {
                        Some((line, _)) => b.line < line,
                        None => true,
                    };
                    if r_sq < d_sq && earlier {
                        partner = Some((b.line, r_sq.sqrt()));
                    }
                }
            }
        }
        if let Some((line_b, distance)) = partner {
            return Err(CaseError::Overlap {
                line_a: a.line.min(line_b),
                line_b: a.line.max(line_b),
                distance,
                diameter,
            });
        }
    }
    Ok(())
}
