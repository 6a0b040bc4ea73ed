//! Initial-state importers: LAMMPS data and CSV parsing, validation, LAMMPS round trip.

use case::initial::{
    parse_csv_xy, parse_lammps_data, validate_column, write_lammps_data, ImportedDisc,
};
use case::packing::{generate_column, Lateral, PackingSpec};
use case::CaseError;

const D: f64 = 2e-4;

/// A file in the layout of a column generator's output (`%g` diameter, `%.9g` positions),
/// with a comment, a `Velocities` section and a `Masses` section around the atoms.
const GOOD: &str = "column\n\
\n\
3 atoms\n\
1 atom types\n\
\n\
0 0.02 xlo xhi\n\
-0.0004 0.201 ylo yhi\n\
-1e-4 1e-4 zlo zhi\n\
\n\
Masses\n\
\n\
1 8.4823e-08\n\
\n\
Atoms # sphere\n\
\n\
1 1 0.0002 1000 0.000150000000 0.0001 0  # lowest disc\n\
2 1 0.0002 1000 0.00045 0.00012 0\n\
7 1 0.0002 1000 0.0003 0.00040 0\n\
\n\
Velocities\n\
\n\
1 0 -500 0 0 0 0\n\
2 0 -500 0 0 0 0\n\
7 0 -500 0 0 0 0\n";

fn lammps_err(text: &str) -> String {
    parse_lammps_data(text, D).unwrap_err().to_string()
}

/// GOOD with its atom lines (lines 16 to 18) replaced.
fn with_atoms(lines: &[&str]) -> String {
    let mut out: Vec<String> = GOOD.lines().map(str::to_owned).collect();
    out.splice(15..18, lines.iter().map(|l| l.to_string()));
    let n = lines.len();
    out[2] = format!("{n} atoms");
    out.join("\n")
}

#[test]
fn reads_a_gen_column_style_file() {
    let discs = parse_lammps_data(GOOD, D).unwrap();
    let expected = [
        ([1.5e-4, 1e-4], 16, 1),
        ([4.5e-4, 1.2e-4], 17, 2),
        ([3e-4, 4e-4], 18, 7),
    ];
    assert_eq!(discs.len(), 3);
    for (d, (pos, line, id)) in discs.iter().zip(expected) {
        assert_eq!((d.pos, d.line, d.id), (pos, line, id));
    }
    validate_column(&discs, D, 0.02, Lateral::Walls).unwrap();
    // CRLF line ends, image flags (zero) and a diameter within the 1e-6 tolerance.
    let crlf = with_atoms(&["1 1 0.0002000001 1000 1.5e-4 1e-4 0 0 0 0"]).replace('\n', "\r\n");
    let discs = parse_lammps_data(&crlf, D).unwrap();
    assert_eq!(discs[0].pos, [1.5e-4, 1e-4]);
}

#[test]
fn lammps_structure_errors() {
    for empty in ["", "\n\n  \n", "title only\n", "title\n\n# a comment\n"] {
        let e = parse_lammps_data(empty, D).unwrap_err();
        assert!(matches!(e, CaseError::EmptyInput { .. }), "{empty:?}: {e}");
    }
    assert_eq!(
        lammps_err(""),
        "the LAMMPS data input is empty: give a file with at least one disc"
    );
    let no_atoms = GOOD.replace("Atoms # sphere", "Ellipsoids");
    assert!(lammps_err(&no_atoms).contains("has no `Atoms` section"));
    let no_count = GOOD.replace("3 atoms\n", "");
    assert!(lammps_err(&no_count).contains("no `N atoms` line"));
    let m = lammps_err(&GOOD.replace("3 atoms", "4 atoms"));
    assert_eq!(
        m,
        "the header (line 3) declares 4 atoms but the `Atoms` section has 3 atom lines: make \
         them agree"
    );
    // A huge declared count is compared, never allocated.
    let m = lammps_err(&GOOD.replace("3 atoms", "18446744073709551615 atoms"));
    assert!(m.contains("declares 18446744073709551615 atoms"), "{m}");
    let m = lammps_err(&GOOD.replace("3 atoms", "99999999999999999999 atoms"));
    assert!(
        m.contains("line 3: atom count `99999999999999999999`"),
        "{m}"
    );
    let m = lammps_err(&GOOD.replace("Atoms # sphere", "Atoms # atomic"));
    assert!(
        m.starts_with("line 14: `Atoms # atomic` is not supported"),
        "{m}"
    );
    let m = lammps_err(&GOOD.replace("Velocities\n", "Velocities\n\nAtoms # sphere\n"));
    assert!(
        m.contains("a second `Atoms` section (the first starts on line 14)"),
        "{m}"
    );
    let m = lammps_err(&GOOD.replace("1 atom types", "1 atom types\natoms"));
    assert!(
        m.starts_with("line 5: `atoms` is not a LAMMPS data header line"),
        "{m}"
    );
    let m = lammps_err(&GOOD.replace("1 atom types", "1 atom types\n2 atoms"));
    assert!(
        m.contains("line 5: `atoms` is given again (first on line 3)"),
        "{m}"
    );
}

#[test]
fn lammps_atom_line_errors() {
    let cases = [
        (
            "1 1 0.0002 1000 0.00015 0.0001",
            "line 16: 6 fields, expected 7 (id type diameter density x y z) or 10",
        ),
        (
            "1 1 0.0002 1000 0.00015 0.0001 0 0",
            "line 16: 8 fields, expected 7",
        ),
        (
            "1 1 0.0002 1000 abc 0.0001 0",
            "line 16: x `abc` is not a number: write a number",
        ),
        (
            "1 1 0.0002 1000 0.00015 nan 0",
            "line 16: y `nan` is not finite: give a finite number",
        ),
        (
            "1 1 0.0002 1000 inf 0.0001 0",
            "line 16: x `inf` is not finite",
        ),
        (
            "1 1 0.0002 1000 1e999 0.0001 0",
            "line 16: x `1e999` is not finite",
        ),
        (
            "0 1 0.0002 1000 0.00015 0.0001 0",
            "line 16: atom id `0` is not a positive integer",
        ),
        (
            "1.5 1 0.0002 1000 0.00015 0.0001 0",
            "line 16: atom id `1.5` is not a positive integer",
        ),
        (
            "1 x 0.0002 1000 0.00015 0.0001 0",
            "line 16: atom type `x` is not a positive integer",
        ),
        (
            "1 1 0.0002 1000 0.00015 0.0001 0 0 1 0",
            "line 16: image flags must be 0 (found 0 1 0)",
        ),
        (
            "1 1 0.0002 1000 0.00015 0.0001 0 0 a 0",
            "line 16: image flag iy `a` is not an integer",
        ),
        (
            "1 1 0.00021 1000 0.00015 0.0001 0",
            "line 16: diameter 0.00021 m differs from the case diameter D = 0.0002 m",
        ),
    ];
    for (line, expected) in cases {
        let m = lammps_err(&with_atoms(&[line]));
        assert!(
            m.starts_with(expected),
            "{line}: got `{m}`, expected `{expected}...`"
        );
    }
    let m = lammps_err(&with_atoms(&[
        "5 1 0.0002 1000 0.00015 0.0001 0",
        "6 1 0.0002 1000 0.00045 0.0001 0",
        "5 1 0.0002 1000 0.00075 0.0001 0",
    ]));
    assert_eq!(
        m,
        "line 18: atom id 5 is used again (first on line 16): ids must be unique"
    );
    // A long bad field is quoted cut short.
    let long = "9".repeat(500) + "x";
    let m = lammps_err(&with_atoms(&[&format!("1 1 0.0002 1000 {long} 0.0001 0")]));
    assert!(m.len() < 200, "{m}");
    let bad = parse_lammps_data(GOOD, 0.0).unwrap_err();
    assert!(matches!(
        bad,
        CaseError::InvalidParameter {
            name: "diameter",
            ..
        }
    ));
}

#[test]
fn csv_good_and_bad() {
    let discs = parse_csv_xy("\u{feff}x, y\n0.001,0.0001\n\n 0.0013 , 2e-4 \r\n").unwrap();
    assert_eq!(discs.len(), 2);
    assert_eq!(
        (discs[1].pos, discs[1].line, discs[1].id),
        ([0.0013, 2e-4], 4, 2)
    );
    let err = |t: &str| parse_csv_xy(t).unwrap_err().to_string();
    assert_eq!(
        err(""),
        "the CSV input is empty: give a file with at least one disc"
    );
    assert!(err("x,y\n\n").contains("CSV input is empty"));
    assert_eq!(
        err("y,x\n1,2\n"),
        "line 1: expected the CSV header `x,y`, found `y,x`: make the first line `x,y`"
    );
    assert_eq!(err("x,y\n1,2,3\n"), "line 2: 3 fields, expected 2 (x,y)");
    assert_eq!(err("x,y\n1\n"), "line 2: 1 fields, expected 2 (x,y)");
    assert!(err("x,y\n1,2\n1,zz\n").starts_with("line 3: y `zz` is not a number"));
    assert!(err("x,y\n-inf,2\n").starts_with("line 2: x `-inf` is not finite"));
}

fn disc(x: f64, y: f64, line: usize) -> ImportedDisc {
    ImportedDisc {
        pos: [x, y],
        line,
        id: line as u64,
    }
}

#[test]
fn validation_names_the_offending_lines() {
    let w = 10.0 * D;
    let ok = [disc(0.5 * D, 0.5 * D, 2), disc(1.5 * D, 0.5 * D, 3)];
    // Exactly touching (distance D) is not an overlap; touching the wall and target is fine.
    validate_column(&ok, D, w, Lateral::Walls).unwrap();
    let m = validate_column(&[disc(0.4 * D, D, 7)], D, w, Lateral::Walls)
        .unwrap_err()
        .to_string();
    assert!(m.starts_with("line 7: disc centre x = 0.00008 m is outside the column, allowed 0.0001 m <= x <= 0.0019 m"), "{m}");
    let m = validate_column(&[disc(9.6 * D, D, 8)], D, w, Lateral::Walls)
        .unwrap_err()
        .to_string();
    assert!(m.starts_with("line 8: disc centre x"), "{m}");
    let m = validate_column(&[disc(w, D, 9)], D, w, Lateral::Periodic)
        .unwrap_err()
        .to_string();
    assert!(m.contains("allowed 0 m <= x < 0.002 m"), "{m}");
    validate_column(&[disc(0.0, D, 9)], D, w, Lateral::Periodic).unwrap();
    let m = validate_column(&[disc(D, 0.49 * D, 4)], D, w, Lateral::Walls)
        .unwrap_err()
        .to_string();
    assert!(
        m.starts_with("line 4: disc centre y = 0.000098 m is below 0.0001 m"),
        "{m}"
    );
    let m = validate_column(&[disc(D, 1e6, 4)], D, w, Lateral::Walls)
        .unwrap_err()
        .to_string();
    assert!(
        m.starts_with("line 4: disc centre y = 1000000 m is above the limit of 200000 m"),
        "{m}"
    );

    let overlapping = [
        disc(D, D, 3),
        disc(5.0 * D, D, 4),
        disc(5.5 * D, 1.5 * D, 5),
        disc(1.9 * D, D, 6),
    ];
    let e = validate_column(&overlapping, D, w, Lateral::Walls).unwrap_err();
    assert!(
        matches!(
            e,
            CaseError::Overlap {
                line_a: 3,
                line_b: 6,
                ..
            }
        ),
        "{e}"
    );
    assert!(e
        .to_string()
        .starts_with("lines 3 and 6: discs overlap, centre distance 0.00018"));
    // Across the periodic seam, but not between walls.
    let seam = [disc(0.2 * D, D, 2), disc(w - 0.3 * D, D, 3)];
    let e = validate_column(&seam, D, w, Lateral::Periodic).unwrap_err();
    assert!(
        matches!(
            e,
            CaseError::Overlap {
                line_a: 2,
                line_b: 3,
                ..
            }
        ),
        "{e}"
    );
    let walls = [disc(0.5 * D, D, 2), disc(w - 0.5 * D, D, 3)];
    validate_column(&walls, D, w, Lateral::Walls).unwrap();
    let e = validate_column(&ok, D, 0.5 * D, Lateral::Walls).unwrap_err();
    assert!(
        matches!(e, CaseError::InvalidParameter { name: "width", .. }),
        "{e}"
    );
}

#[test]
fn generated_column_round_trips_through_lammps_data_exactly() {
    for lateral in [Lateral::Walls, Lateral::Periodic] {
        let spec = PackingSpec {
            width: 40.0,
            height: 120.0,
            rel_density: 0.45,
            seed: 9,
            lateral,
        };
        let metres: Vec<[f64; 2]> = generate_column(&spec)
            .unwrap()
            .iter()
            .map(|p| [p[0] * D, p[1] * D])
            .collect();
        let (w, h) = (spec.width * D, spec.height * D);
        let text = write_lammps_data(&metres, D, 2700.0, [0.0, w], [-2.0 * D, h + 5.0 * D]);
        assert!(text.starts_with(&format!(
            "column\n\n{} atoms\n1 atom types\n\n0e0 8e-3 xlo xhi\n-4e-4 2.5e-2 ylo yhi\n\
             -1e-4 1e-4 zlo zhi\n\nAtoms # sphere\n\n1 1 2e-4 2.7e3 ",
            metres.len()
        )));
        let discs = parse_lammps_data(&text, D).unwrap();
        assert_eq!(discs.len(), metres.len());
        for (k, (d, p)) in discs.iter().zip(&metres).enumerate() {
            assert_eq!(d.pos, *p, "disc {k}: not bit-identical");
            assert_eq!((d.id, d.line), (k as u64 + 1, k + 12));
        }
        validate_column(&discs, D, w, lateral).unwrap();
    }
}

/// A tiny deterministic generator for the mutation test (no dependency needed).
struct XorShift(u64);
impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

#[test]
fn mutated_inputs_never_panic() {
    let pieces: [&[u8]; 12] = [
        b"\n",
        b" ",
        b"#",
        b"Atoms",
        b"atoms",
        b"nan",
        b"-",
        b"1e308",
        b"\xff",
        b"\r",
        b",",
        b"99999999999999999999",
    ];
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    for round in 0..3000 {
        let base: &[u8] = if round % 3 == 0 {
            b"x,y\n0.001,0.001\n0.0013,0.0001\n"
        } else {
            GOOD.as_bytes()
        };
        let mut bytes = base.to_vec();
        for _ in 0..1 + rng.next() % 4 {
            let at = (rng.next() as usize) % (bytes.len() + 1);
            match rng.next() % 3 {
                0 if at < bytes.len() => {
                    bytes.remove(at);
                }
                1 => {
                    let piece = pieces[(rng.next() as usize) % pieces.len()];
                    bytes.splice(at..at, piece.iter().copied());
                }
                _ if at < bytes.len() => bytes[at] = (rng.next() % 256) as u8,
                _ => {}
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        for discs in [parse_lammps_data(&text, D), parse_csv_xy(&text)]
            .into_iter()
            .flatten()
        {
            for lateral in [Lateral::Walls, Lateral::Periodic] {
                let _ = validate_column(&discs, D, 0.02, lateral);
            }
        }
    }
}
