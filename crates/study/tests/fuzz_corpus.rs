//! The fuzz corpora (`fuzz/corpus/`, see fuzz/README.md) replayed in normal CI through the
//! `sandslug` binary's loading code (`study::config`, which the fuzz target `case_toml` calls):
//! `parse_case` with the `--set` arguments an input carries after a `#%set` line, validation and
//! the resolved `case.toml` read back; and every LAMMPS data and CSV input of the corpora as a
//! `column.initial` file through `initial_positions`. Nothing may panic.

/// The corpus files, the replay and the `#%set` split, shared with the case crate's replay.
#[path = "../../case/tests/fuzz_replay/mod.rs"]
mod fuzz_replay;

use fuzz_replay::{corpus, corpus_dir, replay, split_sets};
use std::panic::{catch_unwind, AssertUnwindSafe};
use study::config::{initial_positions, parse_case, InputError, Loaded};

/// What the fuzz target `case_toml` does with one input.
fn load(text: &str) {
    let (toml_text, sets) = split_sets(text);
    let file = match parse_case(toml_text, "fuzz.toml", &sets) {
        Ok(file) => file,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let case = match file.validate() {
        Ok(case) => case,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    // As the fuzz target (fuzz/src/lib.rs, `runnable`): only a case whose run can start
    // writes a case.toml.
    let (Ok(dt), Ok(pair)) = (
        case::setup::time_step(&case),
        case::setup::pair_model(&case),
    ) else {
        return;
    };
    let vs = case.file.velocity_scale();
    let runnable = dt.is_finite()
        && dt > 0.0
        && dt <= dem::world::stability_limit(&pair)
        && [
            vs,
            case.v0 / vs,
            case.width,
            case.simulated_height(),
            case.end_time,
            case.output_interval,
            case.disc_mass(),
        ]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0);
    if !runnable {
        return;
    }
    let resolved = toml::to_string(&case.file).expect("resolved case serialises");
    let again = parse_case(&resolved, "case.toml", &[]).expect("resolved case.toml parses");
    again
        .validate()
        .unwrap_or_else(|e| panic!("resolved case.toml does not validate: {e}\n{resolved}"));
}

#[test]
fn case_toml_corpus_through_parse_case() {
    replay("case_toml", |bytes| load(&String::from_utf8_lossy(bytes)));
}

#[test]
fn set_overrides_from_the_corpus() {
    let text = std::fs::read_to_string(corpus_dir("case_toml").join("seed_sets.toml")).unwrap();
    let (toml_text, sets) = split_sets(&text);
    assert_eq!(sets.len(), 6);
    let case = parse_case(toml_text, "seed_sets.toml", &sets)
        .expect("parses")
        .validate()
        .expect("validates");
    assert_eq!(case.file.column.width, 20.0);
    assert!(matches!(case.target, case::spec::TargetSpec::Free { .. }));

    let text = std::fs::read_to_string(corpus_dir("case_toml").join("edge_bad_sets.toml")).unwrap();
    let (toml_text, sets) = split_sets(&text);
    let err = parse_case(toml_text, "edge_bad_sets.toml", &sets).err();
    assert!(
        matches!(&err, Some(InputError::Set { arg, .. }) if arg == "noequals"),
        "{err:?}"
    );
}

/// Every LAMMPS data and CSV input as `column.initial` of a 10 D column (walls and periodic).
#[test]
fn initial_file_corpora_through_initial_positions() {
    let dir = tempfile::tempdir().expect("temp dir");
    for (target, file_name) in [("lammps_data", "column.data"), ("csv_xy", "column.csv")] {
        let files = corpus(target);
        let mut failed = Vec::new();
        for (name, bytes) in &files {
            std::fs::write(dir.path().join(file_name), bytes).expect("write");
            for sides in ["walls", "periodic"] {
                let text = format!(
                    "[column]\nwidth = 10\nheight = 10\nsides = \"{sides}\"\ninitial = \"{file_name}\"\n"
                );
                let case = parse_case(&text, "case.toml", &[])
                    .expect("parses")
                    .validate()
                    .expect("validates");
                let loaded = Loaded {
                    case,
                    base: dir.path().to_path_buf(),
                };
                let result = catch_unwind(AssertUnwindSafe(|| {
                    if let Err(e) = initial_positions(&loaded) {
                        let _ = e.to_string();
                    }
                }));
                if result.is_err() {
                    failed.push(format!("{name} ({sides})"));
                }
            }
        }
        assert!(failed.is_empty(), "{target}: panicked on {failed:?}");
    }
}
