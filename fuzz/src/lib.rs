//! Bodies of sandslug's fuzz targets (`fuzz_targets/*.rs` call these).
//!
//! Every target turns the input into text the way the CLI sees a file (`read_to_string`; here
//! lossily, so that invalid bytes still reach the parser as U+FFFD), calls the parser and, on
//! success, the checks that follow it in the CLI. Besides "no panic" (libFuzzer also enforces
//! "no unbounded allocation" with `-malloc_limit_mb`/`-rss_limit_mb`), each target asserts what
//! the documentation promises:
//!
//! - `lammps_data`: discs are non-empty, finite, in file order, with distinct ids; the LAMMPS
//!   writer's output reads back bit for bit; `validate_column` agrees with a brute-force O(N²)
//!   check of bounds and overlaps (first disc in input order, its earliest partner).
//! - `csv_xy`: the same, with ids 1..N.
//! - `checkpoint`: `case::checkpoint::parse` of the input as read from disk and, with its CRC-32
//!   appended (so that mutations get past the checksum), `Run::restore` into a small run built
//!   from [`CHECKPOINT_CASE`] (not yet stepping the restored run: README, finding 4).
//! - `case_toml`: `sandslug`'s own `parse_case` (`study::config`, the library the binary loads
//!   cases with) with `--set` overrides, `CaseFile::validate`, the derived values `sandslug check` prints,
//!   and the resolved file (what `case.toml` records) serialises and validates again.
//!
//! The same inputs run in normal CI through `crates/case/tests/fuzz_corpus.rs` and
//! `crates/study/tests/fuzz_corpus.rs`, which read `fuzz/corpus/`.

use case::checkpoint::Parsed;
use case::packing::Lateral;
use case::spec::{Case, CaseFile};
use case::Run;
use case::{
    parse_csv_xy, parse_lammps_data, validate_column, write_lammps_data, CaseError, ImportedDisc,
};
use std::sync::OnceLock;

use study::config;

/// Disc diameters [m] each LAMMPS/CSV input is tried with: the default D (which the fixtures
/// use) and 1 m (so that small integers in the input are whole diameters).
pub const DIAMETERS: [f64; 2] = [2e-4, 1.0];
/// Column widths, in D, each parsed column is validated with (walls and periodic): the
/// minimum for walls, the minimum for periodic (one cell), two periodic cells, the fixtures'
/// 10 D, and the maximum.
pub const WIDTHS_D: [f64; 5] = [1.0, 2.0, 3.0, 10.0, 1e9];
/// Largest column checked against the brute-force O(N²) reference.
pub const BRUTE_FORCE_MAX: usize = 400;
/// A line holding only this starts the `--set` arguments of a `case_toml` input (one a line);
/// to TOML it is a comment.
pub const SET_MARKER: &str = "#%set";
/// At most this many `--set` arguments are taken from one input.
pub const MAX_SETS: usize = 16;

/// Split a `case_toml` input into the TOML text and its `--set` arguments.
pub fn split_sets(text: &str) -> (&str, Vec<String>) {
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        if line.trim_end_matches(['\n', '\r']) == SET_MARKER {
            let sets = text[offset + line.len()..]
                .lines()
                .take(MAX_SETS)
                .map(str::to_string)
                .collect();
            return (&text[..offset], sets);
        }
        offset += line.len();
    }
    (text, Vec::new())
}

/// `lammps_data` target.
pub fn lammps_data(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    for d in DIAMETERS {
        match parse_lammps_data(&text, d) {
            Ok(discs) => {
                check_parsed(&discs, &text);
                check_lammps_round_trip(&discs, d);
                check_columns(&discs, d);
            }
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
}

/// `csv_xy` target.
pub fn csv_xy(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    match parse_csv_xy(&text) {
        Ok(discs) => {
            check_parsed(&discs, &text);
            for (k, disc) in discs.iter().enumerate() {
                assert_eq!(disc.id, k as u64 + 1, "CSV ids are the data row numbers");
            }
            for d in DIAMETERS {
                check_columns(&discs, d);
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
}

/// `case_toml` target.
pub fn case_toml(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let (toml_text, sets) = split_sets(&text);
    match config::parse_case(toml_text, "fuzz.toml", &sets) {
        Ok(file) => check_case_file(&file),
        Err(e) => {
            let _ = e.to_string();
        }
    }
}

fn check_case_file(file: &CaseFile) {
    let case = match file.validate() {
        Ok(case) => case,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    if !runnable(&case) {
        return;
    }
    // What `sandslug run` writes as case.toml, for a case `sandslug check` passes, must be
    // written, and must read back as a valid case (a run's record can be run again).
    let resolved = toml::to_string(&case.file)
        .unwrap_or_else(|e| panic!("resolved case does not serialise: {e}\n{:?}", case.file));
    let again = config::parse_case(&resolved, "case.toml", &[])
        .unwrap_or_else(|e| panic!("resolved case.toml does not parse: {e}\n{resolved}"));
    if let Err(e) = again.validate() {
        panic!("resolved case.toml does not validate: {e}\n{resolved}");
    }
}

/// The derived values `sandslug check` computes (no allocation beyond the case); whether a
/// run could start: Δt finite, positive and within the stability limit, and every SI value
/// the engine is built from finite and positive (validation accepts keys whose products
/// overflow, e.g. W = 1e300 D of D = 1e300 m; the column generator or the engine refuses them).
pub fn runnable(c: &Case) -> bool {
    let f = &c.file;
    let models = [
        case::setup::pair_model(c),
        case::setup::wall_model(c, f.target.restitution, f.target.friction),
        case::setup::wall_model(c, f.side_walls.restitution, f.side_walls.friction),
    ];
    for m in models.iter().flatten() {
        let _ = m.collision_time();
        let _ = dem::world::stability_limit(m);
    }
    let _ = case::setup::max_overlap_fraction(c);
    let _ = case::setup::packing_lateral(c.sides);
    let _ = (c.areal_mass(), c.eps_d(), c.t_bar_unit());
    let (Ok(dt), Ok(pair)) = (case::setup::time_step(c), &models[0]) else {
        return false;
    };
    let vs = f.velocity_scale();
    dt.is_finite()
        && dt > 0.0
        && dt <= dem::world::stability_limit(pair)
        && [
            vs,
            c.v0 / vs,
            c.width,
            c.simulated_height(),
            c.end_time,
            c.output_interval,
            c.disc_mass(),
        ]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0)
}

/// What every successful parse promises.
fn check_parsed(discs: &[ImportedDisc], text: &str) {
    assert!(!discs.is_empty(), "a successful parse returns discs");
    let lines = text.lines().count();
    let mut prev = 0;
    for disc in discs {
        assert!(
            disc.pos.iter().all(|v| v.is_finite()),
            "{disc:?} not finite"
        );
        assert!(
            disc.line > prev && disc.line <= lines,
            "{disc:?}: lines out of order"
        );
        prev = disc.line;
    }
    let mut ids: Vec<u64> = discs.iter().map(|d| d.id).collect();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), discs.len(), "ids are distinct");
}

/// `write_lammps_data` output reads back to the same positions, bit for bit.
fn check_lammps_round_trip(discs: &[ImportedDisc], d: f64) {
    let positions: Vec<[f64; 2]> = discs.iter().map(|disc| disc.pos).collect();
    let text = write_lammps_data(&positions, d, 2700.0, [0.0, 1.0], [0.0, 1.0]);
    let back = parse_lammps_data(&text, d)
        .unwrap_or_else(|e| panic!("written LAMMPS data does not read back: {e}"));
    assert_eq!(back.len(), positions.len());
    for (a, b) in back.iter().zip(&positions) {
        assert_eq!(a.pos.map(f64::to_bits), b.map(f64::to_bits), "round trip");
    }
}

fn check_columns(discs: &[ImportedDisc], d: f64) {
    for w in WIDTHS_D {
        for lateral in [Lateral::Walls, Lateral::Periodic] {
            let got = validate_column(discs, d, w * d, lateral);
            if let Err(e) = &got {
                let _ = e.to_string();
            }
            if discs.len() <= BRUTE_FORCE_MAX {
                check_against_brute_force(discs, d, w * d, lateral, &got);
            }
        }
    }
}

/// What `validate_column` documents, the slow way.
fn check_against_brute_force(
    discs: &[ImportedDisc],
    d: f64,
    width: f64,
    lateral: Lateral,
    got: &Result<(), CaseError>,
) {
    let periodic = lateral == Lateral::Periodic;
    let min_width = if periodic { 2.0 } else { 1.0 };
    if !(width >= min_width * d && width <= case::initial::MAX_EXTENT_DIAMETERS * d) {
        assert!(
            matches!(got, Err(CaseError::InvalidParameter { .. })),
            "width {width} for D = {d}: {got:?}"
        );
        return;
    }
    let half = 0.5 * d;
    let y_max = case::initial::MAX_EXTENT_DIAMETERS * d;
    for disc in discs {
        let [x, y] = disc.pos;
        let inside = if periodic {
            (0.0..width).contains(&x)
        } else {
            (half..=width - half).contains(&x)
        };
        let bad = !inside || !(half..=y_max).contains(&y);
        if bad {
            let line = match got {
                Err(CaseError::OutsideColumn { line, .. })
                | Err(CaseError::BelowTarget { line, .. })
                | Err(CaseError::AboveLimit { line, .. }) => *line,
                other => panic!(
                    "disc on line {} at {:?} lies outside W = {width} ({lateral:?}, D = {d}); got {other:?}",
                    disc.line, disc.pos
                ),
            };
            assert_eq!(line, disc.line, "first disc out of bounds");
            return;
        }
    }
    let d_sq = d * d;
    for (i, a) in discs.iter().enumerate() {
        let partner = discs.iter().enumerate().find(|&(j, b)| {
            let mut dx = a.pos[0] - b.pos[0];
            if periodic {
                dx -= width * (dx / width).round();
            }
            let dy = a.pos[1] - b.pos[1];
            j != i && dx * dx + dy * dy < d_sq
        });
        if let Some((_, b)) = partner {
            let want = (a.line.min(b.line), a.line.max(b.line));
            match got {
                Err(CaseError::Overlap { line_a, line_b, .. }) => assert_eq!(
                    (*line_a, *line_b),
                    want,
                    "overlap reported (W = {width}, {lateral:?}, D = {d})"
                ),
                other => panic!(
                    "discs on lines {want:?} overlap (W = {width}, {lateral:?}, D = {d}); got {other:?}"
                ),
            }
            return;
        }
    }
    assert!(
        got.is_ok(),
        "valid column (W = {width}, {lateral:?}, D = {d}) rejected: {got:?}"
    );
}

/// The case every `checkpoint` input is restored into: a column of about 15 discs, with profile
/// and snapshot times so that the output cursors have somewhere to point. Its seeds in the
/// corpus are checkpoints of this run (`examples/checkpoint_seeds.rs`).
pub const CHECKPOINT_CASE: &str = "[column]\nwidth = 6\nheight = 6\nrelative_density = 0.3\n\
    [run]\nend_t_bar = 2\noutput_interval_t_bar = 0.25\nprofile_times_t_bar = [0.5, 2]\n\
    snapshot_times_t_bar = [1]\n";

/// A fresh run of [`CHECKPOINT_CASE`] (the case and positions are built once).
pub fn checkpoint_run() -> Run {
    static START: OnceLock<(Case, Vec<[f64; 2]>)> = OnceLock::new();
    let (case, positions) = START.get_or_init(|| {
        let file = config::parse_case(CHECKPOINT_CASE, "checkpoint.toml", &[])
            .unwrap_or_else(|e| panic!("{e}"));
        let case = file.validate().unwrap_or_else(|e| panic!("{e}"));
        let positions = case::setup::generate_positions(&case).unwrap_or_else(|e| panic!("{e}"));
        (case, positions)
    });
    Run::new(case.clone(), positions).unwrap_or_else(|e| panic!("{e}"))
}

/// The input with its CRC-32 appended, as `Run::checkpoint` frames it.
pub fn with_crc(data: &[u8]) -> Vec<u8> {
    let mut framed = data.to_vec();
    framed.extend_from_slice(&dem::codec::crc32(data).to_le_bytes());
    framed
}

/// `checkpoint` target.
pub fn checkpoint(data: &[u8]) {
    for bytes in [data.to_vec(), with_crc(data)] {
        match case::checkpoint::parse(&bytes) {
            Ok(parsed) => restore(&parsed),
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
}

fn restore(parsed: &Parsed) {
    let _ = (parsed.case_toml.len(), parsed.caller.len());
    let mut run = checkpoint_run();
    match run.restore(parsed) {
        Ok(()) => {
            // The CLI goes on running a restored run, but a restored state is not checked
            // beyond its sizes and indices, and stepping a hostile one makes the engine's
            // neighbour grid allocate without bound or overflow (fuzz/README.md, finding 4;
            // not fixed yet): the steps are left out until it is.
            let _ = run.summary(0.0);
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
}
