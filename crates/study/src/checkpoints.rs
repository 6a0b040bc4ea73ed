//! Checkpoint files: `DIR/checkpoint.bin` is written atomically (temporary file, fsync, rename)
//! every `run.checkpoint_every_t_bar` of simulated time (or every few minutes of wall time when
//! not set), on an interrupt (SIGINT/SIGTERM), and when a guard stops the run (the schedule is
//! the [`crate::driver`]'s); `--resume` continues from it to the same bits.

use crate::output::write_atomic;
use crate::snapshots::SnapshotFiles;
use anyhow::Result;
use case::checkpoint::{self, Parsed};
use case::Run;
use dem::codec::{Reader, Writer};
use std::path::{Path, PathBuf};

/// File name of the checkpoint inside the output folder.
pub const FILE: &str = "checkpoint.bin";

/// Wall-clock interval between checkpoints when `run.checkpoint_every_t_bar` is not set [s].
pub const DEFAULT_WALL_INTERVAL: f64 = 300.0;

/// Path of the checkpoint in `out`.
pub fn path(out: &Path) -> PathBuf {
    out.join(FILE)
}

fn encode_snapshots(s: &SnapshotFiles) -> Vec<u8> {
    let mut w = Writer::new();
    for list in [&s.vtu, &s.vtp, &s.png] {
        w.u64(list.len() as u64);
        for (t, name) in list.iter() {
            w.f64(*t);
            w.bytes(name.as_bytes());
        }
    }
    w.u64(s.dumps.len() as u64);
    for name in &s.dumps {
        w.bytes(name.as_bytes());
    }
    w.buf
}

fn decode_snapshots(bytes: &[u8]) -> Result<SnapshotFiles> {
    let mut r = Reader::new(bytes);
    let mut lists: Vec<Vec<(f64, String)>> = vec![];
    for _ in 0..3 {
        let n = r.u64("snapshots")? as usize;
        let mut v = Vec::with_capacity(n.min(bytes.len() / 16));
        for _ in 0..n {
            let t = r.f64("snapshots")?;
            let name = String::from_utf8(r.bytes("snapshots")?.to_vec())?;
            v.push((t, name));
        }
        lists.push(v);
    }
    let n = r.u64("snapshots")? as usize;
    let mut dumps = Vec::with_capacity(n.min(bytes.len() / 8));
    for _ in 0..n {
        dumps.push(String::from_utf8(r.bytes("snapshots")?.to_vec())?);
    }
    let png = lists.pop().unwrap_or_default();
    let vtp = lists.pop().unwrap_or_default();
    let vtu = lists.pop().unwrap_or_default();
    Ok(SnapshotFiles {
        vtu,
        vtp,
        png,
        dumps,
    })
}

/// Write the run's checkpoint atomically. The previous checkpoint stays valid if this fails.
pub fn save(out: &Path, run: &Run, case_toml: &str, snaps: &SnapshotFiles) -> Result<()> {
    let bytes = run.checkpoint(case_toml, &encode_snapshots(snaps));
    write_atomic(&path(out), &bytes)
}

/// Read and check `out`'s checkpoint for a run of `case_toml`, restore `run` from it and return
/// the snapshot files written before it.
pub fn resume(out: &Path, run: &mut Run, case_toml: &str) -> Result<SnapshotFiles> {
    let p = path(out);
    let bytes = std::fs::read(&p).map_err(|e| crate::config::InputError::Initial {
        path: p.display().to_string(),
        message: format!("cannot resume: {e}; run without --resume to start afresh"),
    })?;
    let parsed: Parsed = checkpoint::parse(&bytes).map_err(crate::config::InputError::Case)?;
    if parsed.case_toml != case_toml {
        let keys = changed_keys(parsed.case_toml, case_toml);
        return Err(crate::config::InputError::Resume {
            message: format!(
                "the case changed since the checkpoint was written (changed: {}); resume with the same case and --set values, or run without --resume",
                if keys.is_empty() { "formatting only".to_string() } else { keys.join(", ") }
            ),
        }
        .into());
    }
    run.restore(&parsed)
        .map_err(crate::config::InputError::Case)?;
    decode_snapshots(parsed.caller)
}

/// The dotted keys whose values differ between two case texts (TOML).
pub fn changed_keys(a: &str, b: &str) -> Vec<String> {
    use std::collections::BTreeMap;
    fn flat(prefix: &str, v: &toml::Value, out: &mut BTreeMap<String, String>) {
        match v {
            toml::Value::Table(t) => {
                for (k, v) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    flat(&key, v, out);
                }
            }
            other => {
                out.insert(prefix.to_string(), other.to_string());
            }
        }
    }
    let parse = |s: &str| {
        s.parse::<toml::Table>()
            .map(toml::Value::Table)
            .unwrap_or(toml::Value::Table(Default::default()))
    };
    let (mut fa, mut fb) = (BTreeMap::new(), BTreeMap::new());
    flat("", &parse(a), &mut fa);
    flat("", &parse(b), &mut fb);
    let mut keys: Vec<String> = fa
        .keys()
        .chain(fb.keys())
        .filter(|k| fa.get(*k) != fb.get(*k))
        .cloned()
        .collect();
    keys.sort();
    keys.dedup();
    keys
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changed_keys_names_each_difference() {
        let a = "[column]\nwidth = 10\nseed = 1\n[run]\nend_t_bar = 5\n";
        let b = "[column]\nwidth = 12\nseed = 1\n[run]\nend_t_bar = 5\ndt_fraction = 0.05\n";
        assert_eq!(changed_keys(a, b), vec!["column.width", "run.dt_fraction"]);
    }

    #[test]
    fn snapshot_lists_round_trip() {
        let s = SnapshotFiles {
            vtu: vec![(1.0, "a.vtu".into())],
            vtp: vec![(1.0, "a.vtp".into())],
            png: vec![(2.0, "a.png".into())],
            dumps: vec!["d.txt".into()],
        };
        let back = decode_snapshots(&encode_snapshots(&s)).unwrap();
        assert_eq!(back.vtu, s.vtu);
        assert_eq!(back.png, s.png);
        assert_eq!(back.dumps, s.dumps);
    }
}
