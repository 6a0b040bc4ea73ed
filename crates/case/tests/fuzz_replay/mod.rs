//! What the two replays of the fuzz corpora share: this file is a module of
//! crates/case/tests/fuzz_corpus.rs and, through `#[path]`, of crates/study/tests/fuzz_corpus.rs.
//! The files of a corpus, a replay that names every input that panicked, and the split of a
//! `case_toml` input into its TOML text and its `--set` arguments, as in fuzz/src/lib.rs.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// As in fuzz/src/lib.rs.
const SET_MARKER: &str = "#%set";
const MAX_SETS: usize = 16;

/// The folder of a fuzz target's corpus.
pub fn corpus_dir(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target)
}

/// Every file of a corpus, sorted; panics if the folder is missing or empty.
pub fn corpus(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = corpus_dir(target);
    let entries = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("corpus folder {} is missing: {e}", dir.display()));
    let mut files: Vec<(String, Vec<u8>)> = entries
        .map(|e| e.expect("corpus entry").path())
        .filter(|p| p.is_file())
        .map(|p| {
            let bytes = std::fs::read(&p).expect("read corpus file");
            (p.file_name().unwrap().to_string_lossy().into_owned(), bytes)
        })
        .collect();
    assert!(
        !files.is_empty(),
        "corpus folder {} is empty",
        dir.display()
    );
    files.sort();
    files
}

/// Run `f` on every file of a corpus; fail naming each file that panicked. Returns the number
/// of files.
pub fn replay(target: &str, f: impl Fn(&[u8])) -> usize {
    let files = corpus(target);
    let failed: Vec<&str> = files
        .iter()
        .filter(|(_, bytes)| catch_unwind(AssertUnwindSafe(|| f(bytes))).is_err())
        .map(|(name, _)| name.as_str())
        .collect();
    assert!(failed.is_empty(), "{target}: panicked on {failed:?}");
    files.len()
}

/// The TOML text of a `case_toml` input and its `--set` arguments (the lines after a `#%set`
/// line, at most 16).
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
