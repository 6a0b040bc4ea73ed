//! The fuzz corpora (`fuzz/corpus/`, see fuzz/README.md) replayed in normal CI, without a
//! fuzzer: every file goes through the same calls as the fuzz targets `lammps_data`, `csv_xy`
//! and `case_toml` (the last through `toml::from_str::<CaseFile>` + `CaseFile::validate`, the
//! CLI's path less the `--set` overrides, which crates/study/tests/fuzz_corpus.rs replays). No
//! call may panic; a few known-bad inputs must give their documented error.

mod fuzz_replay;

use case::packing::Lateral;
use case::spec::CaseFile;
use case::{parse_csv_xy, parse_lammps_data, validate_column, CaseError, ImportedDisc};
use fuzz_replay::{corpus_dir, split_sets};

/// As in fuzz/src/lib.rs.
const DIAMETERS: [f64; 2] = [2e-4, 1.0];
const WIDTHS_D: [f64; 5] = [1.0, 2.0, 3.0, 10.0, 1e9];

fn read(target: &str, name: &str) -> String {
    let path = corpus_dir(target).join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Run `f` on every file as text; fail naming each file that panicked.
fn replay(target: &str, f: impl Fn(&str)) -> usize {
    fuzz_replay::replay(target, |bytes| f(&String::from_utf8_lossy(bytes)))
}

fn columns(discs: &[ImportedDisc], d: f64) {
    for w in WIDTHS_D {
        for lateral in [Lateral::Walls, Lateral::Periodic] {
            if let Err(e) = validate_column(discs, d, w * d, lateral) {
                let _ = e.to_string();
            }
        }
    }
}

#[test]
fn lammps_data_corpus_never_panics() {
    let n = replay("lammps_data", |text| {
        for d in DIAMETERS {
            match parse_lammps_data(text, d) {
                Ok(discs) => columns(&discs, d),
                Err(e) => {
                    let _ = e.to_string();
                }
            }
        }
    });
    assert!(n >= 10, "lammps_data corpus has only {n} files");
}

#[test]
fn csv_xy_corpus_never_panics() {
    let n = replay("csv_xy", |text| match parse_csv_xy(text) {
        Ok(discs) => DIAMETERS.iter().for_each(|&d| columns(&discs, d)),
        Err(e) => {
            let _ = e.to_string();
        }
    });
    assert!(n >= 10, "csv_xy corpus has only {n} files");
}

#[test]
fn case_toml_corpus_never_panics() {
    let n = replay("case_toml", |text| {
        // The `--set` arguments after a `#%set` line are not TOML: leave them out.
        let (toml_text, _) = split_sets(text);
        match toml::from_str::<CaseFile>(toml_text) {
            Ok(file) => {
                if let Err(e) = file.validate() {
                    let _ = e.to_string();
                }
            }
            Err(e) => {
                let _ = e.to_string();
            }
        }
    });
    assert!(n >= 10, "case_toml corpus has only {n} files");
}

#[test]
fn known_bad_lammps_inputs_give_their_errors() {
    let text = read("lammps_data", "bad_count_mismatch.data");
    assert!(matches!(
        parse_lammps_data(&text, 2e-4),
        Err(CaseError::AtomCountMismatch {
            declared: 5,
            found: 3,
            ..
        })
    ));
    let text = read("lammps_data", "bad_duplicate_ids.data");
    assert!(matches!(
        parse_lammps_data(&text, 2e-4),
        Err(CaseError::DuplicateId { id: 1, .. })
    ));
    let text = read("lammps_data", "edge_style_ellipsoid.data");
    assert!(matches!(
        parse_lammps_data(&text, 2e-4),
        Err(CaseError::UnsupportedAtomStyle { .. })
    ));
    // A header count of 2^64 - 1 is read, not allocated for.
    let text = read("lammps_data", "edge_max_count.data");
    assert!(matches!(
        parse_lammps_data(&text, 1.0),
        Err(CaseError::AtomCountMismatch { found: 1, .. })
    ));
}

#[test]
fn known_bad_csv_inputs_give_their_errors() {
    let discs = parse_csv_xy(&read("csv_xy", "seed_overlap.csv")).expect("parses");
    let err = validate_column(&discs, 2e-4, 10.0 * 2e-4, Lateral::Walls).unwrap_err();
    assert!(
        matches!(
            err,
            CaseError::Overlap {
                line_a: 2,
                line_b: 3,
                ..
            }
        ),
        "{err:?}"
    );
    let err = parse_csv_xy(&read("csv_xy", "seed_malformed.csv")).unwrap_err();
    assert!(
        matches!(err, CaseError::BadNumber { line: 3, .. }),
        "{err:?}"
    );
    // Across the periodic seam: x = 0.1 and x = 9.5 are 0.6 D apart in a 10 D period.
    let discs = parse_csv_xy(&read("csv_xy", "edge_periodic_seam.csv")).expect("parses");
    let err = validate_column(&discs, 1.0, 10.0, Lateral::Periodic).unwrap_err();
    assert!(
        matches!(
            err,
            CaseError::Overlap {
                line_a: 2,
                line_b: 3,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn known_bad_case_files_give_their_errors() {
    let text = read("case_toml", "seed_bad_unknown_key.toml");
    let err = toml::from_str::<CaseFile>(&text).unwrap_err().to_string();
    assert!(err.contains("unknown field"), "{err}");
    let text = read("case_toml", "seed_bad_density_high.toml");
    let file: CaseFile = toml::from_str(&text).expect("parses");
    assert!(matches!(
        file.validate(),
        Err(CaseError::InvalidParameter {
            name: "column.relative_density",
            ..
        })
    ));
}

/// Inputs the fuzz target `case_toml` found (fuzz/README.md, findings).
#[test]
fn case_toml_regressions() {
    // Both target masses, as a free-target run's case.toml records them, when they agree.
    let text = read("case_toml", "regress_free_both_masses.toml");
    let file: CaseFile = toml::from_str(&text).expect("parses");
    let case = file
        .validate()
        .expect("agreeing target masses are accepted");
    let again: CaseFile = toml::from_str(&toml::to_string(&case.file).unwrap()).unwrap();
    again.validate().expect("the resolved case validates again");
    // A height from an areal mass below 1 D is refused (case.toml could not record it).
    let text = read("case_toml", "regress_areal_mass_below_1D.toml");
    let file: CaseFile = toml::from_str(&text).expect("parses");
    assert!(matches!(
        file.validate(),
        Err(CaseError::InvalidParameter {
            name: "column.areal_mass",
            ..
        })
    ));
    let text = read("case_toml", "regress_free_default_mass_below_1D.toml");
    let file: CaseFile = toml::from_str(&text).expect("parses");
    assert!(matches!(
        file.validate(),
        Err(CaseError::InvalidParameter {
            name: "column.height",
            ..
        })
    ));
}

/// As fuzz/src/lib.rs: the run every `checkpoint` input is restored into.
const CHECKPOINT_CASE: &str = "[column]\nwidth = 6\nheight = 6\nrelative_density = 0.3\n\
    [run]\nend_t_bar = 2\noutput_interval_t_bar = 0.25\nprofile_times_t_bar = [0.5, 2]\n\
    snapshot_times_t_bar = [1]\n";

fn checkpoint_run() -> case::Run {
    let file: CaseFile = toml::from_str(CHECKPOINT_CASE).expect("parses");
    let case = file.validate().expect("validates");
    let positions = case::setup::generate_positions(&case).expect("packs");
    case::Run::new(case, &positions).expect("builds")
}

fn with_crc(data: &[u8]) -> Vec<u8> {
    let mut framed = data.to_vec();
    framed.extend_from_slice(&dem::codec::crc32(data).to_le_bytes());
    framed
}

/// What the fuzz target `checkpoint` does with one input: parse it as read and with its CRC-32
/// appended, and restore it into a fresh run.
fn replay_checkpoint(data: &[u8]) -> Vec<Result<(), CaseError>> {
    let mut results = vec![];
    for bytes in [data.to_vec(), with_crc(data)] {
        let restored = case::checkpoint::parse(&bytes).and_then(|parsed| {
            let mut run = checkpoint_run();
            // As the fuzz target: the restored run is not stepped (fuzz/README.md, finding 4).
            run.restore(&parsed)
        });
        if let Err(e) = &restored {
            let _ = e.to_string();
        }
        results.push(restored);
    }
    results
}

#[test]
fn checkpoint_corpus_never_panics() {
    fuzz_replay::replay("checkpoint", |bytes| {
        replay_checkpoint(bytes);
    });
    // The seeds are checkpoints of CHECKPOINT_CASE without their CRC: they restore once it is
    // appended, and not as they are.
    let seed = std::fs::read(corpus_dir("checkpoint").join("seed_mid.ckpt")).unwrap();
    let results = replay_checkpoint(&seed);
    assert!(results[0].is_err() && results[1].is_ok(), "{results:?}");
}
