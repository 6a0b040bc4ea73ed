//! LAMMPS text dumps (`dump custom … id type x y z vx vy vz radius`), readable
//! by OVITO and LAMMPS tools, plus a reader for the same format.
//!
//! Units are whatever the caller uses; sandslug writes SI (m, m/s). Numbers
//! are printed shortest-round-trip (`{}` or `{:e}` for very small/large
//! magnitudes), so writing then reading gives back bit-identical values.

use crate::VizError;

/// The simulation box of a dump frame.
#[derive(Debug, Clone, PartialEq)]
pub struct DumpBox {
    /// Lower corner (x, y, z), length units.
    pub lo: [f64; 3],
    /// Upper corner (x, y, z), length units.
    pub hi: [f64; 3],
    /// LAMMPS boundary flags, three two-letter words from `p f s m`, e.g.
    /// `"ff ff pp"` (walls in x₁, target/open in x₂, periodic thin z).
    pub boundary: String,
}

impl DumpBox {
    /// A 2D box: x and y ranges as given, z = ±`thickness`/2, flags `ff ff pp`.
    pub fn plane(x: (f64, f64), y: (f64, f64), thickness: f64) -> Self {
        DumpBox {
            lo: [x.0, y.0, -0.5 * thickness],
            hi: [x.1, y.1, 0.5 * thickness],
            boundary: "ff ff pp".to_string(),
        }
    }
}

/// Particle columns for [`dump_text`]; all slices have the same length.
#[derive(Debug, Clone, Copy)]
pub struct DumpParticles<'a> {
    /// Atom ids.
    pub ids: &'a [u64],
    /// x₁ positions.
    pub x: &'a [f64],
    /// x₂ positions.
    pub y: &'a [f64],
    /// v₁ velocities.
    pub vx: &'a [f64],
    /// v₂ velocities.
    pub vy: &'a [f64],
    /// Disc radius (D/2), the same for every atom.
    pub radius: f64,
}

/// One atom read back from a dump.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DumpAtom {
    /// Atom id.
    pub id: u64,
    /// Atom type (1 if the column is absent).
    pub kind: u32,
    /// Position x.
    pub x: f64,
    /// Position y.
    pub y: f64,
    /// Position z (0 if absent).
    pub z: f64,
    /// Velocity x (0 if absent).
    pub vx: f64,
    /// Velocity y (0 if absent).
    pub vy: f64,
    /// Velocity z (0 if absent).
    pub vz: f64,
    /// Radius (NaN if absent).
    pub radius: f64,
}

/// One frame (timestep) of a dump.
#[derive(Debug, Clone, PartialEq)]
pub struct DumpFrame {
    /// LAMMPS timestep number.
    pub timestep: u64,
    /// Box bounds and flags.
    pub bounds: DumpBox,
    /// The atoms, in file order.
    pub atoms: Vec<DumpAtom>,
}

/// Shortest text that parses back to exactly `v` (NaN → "NaN", ±inf → "inf").
fn num(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || !a.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn check_boundary(flags: &str) -> Result<(), VizError> {
    let words: Vec<&str> = flags.split_whitespace().collect();
    let ok = words.len() == 3
        && words
            .iter()
            .all(|w| w.len() == 2 && w.chars().all(|c| matches!(c, 'p' | 'f' | 's' | 'm')));
    if ok {
        Ok(())
    } else {
        Err(VizError::InvalidText {
            what: "boundary",
            value: flags.to_string(),
            reason: "expected three words of two letters from p, f, s, m, e.g. \"ff ff pp\"",
        })
    }
}

/// One frame of a LAMMPS text dump: `ITEM: TIMESTEP`, `ITEM: NUMBER OF
/// ATOMS`, `ITEM: BOX BOUNDS <flags>`, `ITEM: ATOMS id type x y z vx vy vz
/// radius` with type 1 and z = vz = 0. Concatenate frames for a multi-frame dump.
pub fn dump_text(timestep: u64, bounds: &DumpBox, p: &DumpParticles) -> Result<String, VizError> {
    let n = p.ids.len();
    for (what, len) in [
        ("x", p.x.len()),
        ("y", p.y.len()),
        ("vx", p.vx.len()),
        ("vy", p.vy.len()),
    ] {
        if len != n {
            return Err(VizError::LengthMismatch {
                what,
                expected: n,
                got: len,
            });
        }
    }
    check_boundary(&bounds.boundary)?;
    let flags = bounds
        .boundary
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    let mut out = String::with_capacity(128 + n * 96);
    out.push_str(&format!(
        "ITEM: TIMESTEP\n{timestep}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS {flags}\n"
    ));
    for k in 0..3 {
        out.push_str(&format!("{} {}\n", num(bounds.lo[k]), num(bounds.hi[k])));
    }
    out.push_str("ITEM: ATOMS id type x y z vx vy vz radius\n");
    let r = num(p.radius);
    for i in 0..n {
        out.push_str(&format!(
            "{} 1 {} {} 0 {} {} 0 {r}\n",
            p.ids[i],
            num(p.x[i]),
            num(p.y[i]),
            num(p.vx[i]),
            num(p.vy[i])
        ));
    }
    Ok(out)
}

/// A line cursor with 1-based numbering that skips blank lines.
struct Lines<'a> {
    lines: Vec<&'a str>,
    pos: usize,
}

impl<'a> Lines<'a> {
    fn peek(&mut self) -> Option<&'a str> {
        while self.pos < self.lines.len() && self.lines[self.pos].trim().is_empty() {
            self.pos += 1;
        }
        self.lines.get(self.pos).copied()
    }

    fn next(&mut self, what: &str) -> Result<&'a str, VizError> {
        let line = self.peek().ok_or_else(|| VizError::Parse {
            line: self.lines.len() + 1,
            message: format!("unexpected end of text, expected {what}"),
        })?;
        self.pos += 1;
        Ok(line)
    }

    /// 1-based number of the line last returned by `next`.
    fn number(&self) -> usize {
        self.pos
    }

    fn remaining(&self) -> usize {
        self.lines.len().saturating_sub(self.pos)
    }

    fn err(&self, message: impl Into<String>) -> VizError {
        VizError::Parse {
            line: self.number(),
            message: message.into(),
        }
    }
}

fn parse_num<T: std::str::FromStr>(l: &Lines, tok: &str, what: &str) -> Result<T, VizError> {
    tok.parse()
        .map_err(|_| l.err(format!("cannot read {what} from {:?}", truncate(tok))))
}

fn truncate(s: &str) -> String {
    s.chars().take(40).collect()
}

/// Column indices of the ATOMS header.
struct Columns {
    n: usize,
    id: usize,
    x: usize,
    y: usize,
    kind: Option<usize>,
    z: Option<usize>,
    vx: Option<usize>,
    vy: Option<usize>,
    vz: Option<usize>,
    radius: Option<usize>,
}

fn parse_columns(l: &Lines, header: &str) -> Result<Columns, VizError> {
    let names: Vec<&str> = header.split_whitespace().collect();
    let find = |name: &str| names.iter().position(|n| *n == name);
    let need =
        |name: &str| find(name).ok_or_else(|| l.err(format!("ATOMS header lacks column `{name}`")));
    Ok(Columns {
        n: names.len(),
        id: need("id")?,
        x: need("x")?,
        y: need("y")?,
        kind: find("type"),
        z: find("z"),
        vx: find("vx"),
        vy: find("vy"),
        vz: find("vz"),
        radius: find("radius"),
    })
}

fn parse_atom(l: &Lines, line: &str, c: &Columns) -> Result<DumpAtom, VizError> {
    let toks: Vec<&str> = line.split_whitespace().collect();
    if toks.len() != c.n {
        return Err(l.err(format!("expected {} values, found {}", c.n, toks.len())));
    }
    let f = |i: Option<usize>, default: f64, what: &str| -> Result<f64, VizError> {
        i.map_or(Ok(default), |i| parse_num(l, toks[i], what))
    };
    Ok(DumpAtom {
        id: parse_num(l, toks[c.id], "id")?,
        kind: c.kind.map_or(Ok(1), |i| parse_num(l, toks[i], "type"))?,
        x: parse_num(l, toks[c.x], "x")?,
        y: parse_num(l, toks[c.y], "y")?,
        z: f(c.z, 0.0, "z")?,
        vx: f(c.vx, 0.0, "vx")?,
        vy: f(c.vy, 0.0, "vy")?,
        vz: f(c.vz, 0.0, "vz")?,
        radius: f(c.radius, f64::NAN, "radius")?,
    })
}

/// Reads every frame of a LAMMPS text dump (orthogonal boxes only). Unknown
/// `ITEM:` sections (e.g. `UNITS`, `TIME`) are skipped; blank lines are
/// ignored. Never panics, and allocates no more than the text's size
/// justifies, whatever counts it claims.
pub fn parse_dump(text: &str) -> Result<Vec<DumpFrame>, VizError> {
    let mut l = Lines {
        lines: text.lines().collect(),
        pos: 0,
    };
    let mut frames = Vec::new();
    let (mut timestep, mut count, mut bounds) = (None, None, None);
    while let Some(line) = l.peek() {
        let item = line.trim();
        let Some(rest) = item.strip_prefix("ITEM:") else {
            l.next("ITEM")?;
            return Err(l.err(format!(
                "expected an `ITEM:` line, found {:?}",
                truncate(item)
            )));
        };
        l.next("ITEM")?;
        let rest = rest.trim();
        if rest == "TIMESTEP" {
            let v = l.next("timestep")?;
            timestep = Some(parse_num::<u64>(&l, v.trim(), "timestep")?);
        } else if rest == "NUMBER OF ATOMS" {
            let v = l.next("atom count")?;
            count = Some(parse_num::<u64>(&l, v.trim(), "atom count")?);
        } else if let Some(flags) = rest.strip_prefix("BOX BOUNDS") {
            let flags = flags.trim();
            if flags
                .split_whitespace()
                .any(|w| matches!(w, "xy" | "xz" | "yz" | "abc"))
            {
                return Err(l.err("triclinic boxes are not supported"));
            }
            let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
            for k in 0..3 {
                let v = l.next("box bounds")?;
                let t: Vec<&str> = v.split_whitespace().collect();
                if t.len() != 2 {
                    return Err(l.err(format!("expected `lo hi`, found {} values", t.len())));
                }
                lo[k] = parse_num(&l, t[0], "box lo")?;
                hi[k] = parse_num(&l, t[1], "box hi")?;
            }
            let boundary = if flags.is_empty() { "pp pp pp" } else { flags };
            bounds = Some(DumpBox {
                lo,
                hi,
                boundary: boundary.to_string(),
            });
        } else if let Some(header) = rest.strip_prefix("ATOMS") {
            let (Some(ts), Some(n), Some(b)) = (timestep.take(), count.take(), bounds.take())
            else {
                return Err(l.err("ATOMS before TIMESTEP, NUMBER OF ATOMS and BOX BOUNDS"));
            };
            let cols = parse_columns(&l, header)?;
            if n > l.remaining() as u64 {
                return Err(l.err(format!(
                    "{n} atoms declared but only {} lines follow",
                    l.remaining()
                )));
            }
            let mut atoms = Vec::with_capacity(n as usize);
            for _ in 0..n {
                let line = l.next("an atom line")?;
                if line.trim_start().starts_with("ITEM:") {
                    return Err(l.err(format!("{n} atoms declared, found {}", atoms.len())));
                }
                atoms.push(parse_atom(&l, line, &cols)?);
            }
            frames.push(DumpFrame {
                timestep: ts,
                bounds: b,
                atoms,
            });
        } else {
            // Unknown section: skip its value lines.
            while l
                .peek()
                .is_some_and(|s| !s.trim_start().starts_with("ITEM:"))
            {
                l.next("a value")?;
            }
        }
    }
    if timestep.is_some() || count.is_some() || bounds.is_some() {
        return Err(VizError::Parse {
            line: l.lines.len(),
            message: "incomplete last frame (no ATOMS section)".to_string(),
        });
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for v in [
            0.0,
            -0.0,
            1.0,
            0.1,
            1e-300,
            5e-324,
            1.7976931348623157e308,
            -3.25e-7,
            1e16,
            123456.789,
        ] {
            let back: f64 = num(v).parse().unwrap();
            assert_eq!(back.to_bits(), v.to_bits(), "{v}");
        }
        assert!(num(f64::NAN).parse::<f64>().unwrap().is_nan());
        assert_eq!(num(1e-300), "1e-300");
    }

    #[test]
    fn boundary_flags_validated() {
        assert!(check_boundary("ff ff pp").is_ok());
        assert!(check_boundary("ff ff").is_err());
        assert!(check_boundary("fx ff pp").is_err());
    }
}
