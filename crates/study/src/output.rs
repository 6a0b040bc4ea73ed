//! Writing outputs: every file goes to a temporary name in the same folder and is renamed into
//! place, so an interrupted run never leaves a half-written file.

use anyhow::{Context, Result};
use case::profile::Profile;
use case::series::Row;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

/// This machine's name as temporary files carry it (letters, digits, `-` and `.`; `host` when
/// it cannot be read): two processes on two nodes of a shared file system may have one pid.
pub fn host() -> &'static str {
    static HOST: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    HOST.get_or_init(|| {
        let raw = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .ok()
            .or_else(|| std::env::var("HOSTNAME").ok())
            .unwrap_or_default();
        let clean: String = raw
            .trim()
            .chars()
            .filter(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '.')
            .collect();
        if clean.is_empty() {
            "host".into()
        } else {
            clean
        }
    })
}

/// Write `bytes` to `path` atomically (a temporary file named for the host and the process,
/// fsync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.tmp-{}-{}", host(), std::process::id()));
    let res = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if res.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    res.with_context(|| {
        format!(
            "cannot write {} (is the disk full or the folder read-only?)",
            path.display()
        )
    })
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

/// `timeseries.csv`: one row per output interval.
pub fn timeseries_csv(rows: &[Row]) -> String {
    let sandwich = rows.iter().any(|r| r.structure.is_some());
    let mut s = String::from("t,t_bar,p,p_bar,It,It_over_I0,ke,ke_rot,t_hat,target_velocity,target_position,IR,sand_momentum,target_contacts");
    if sandwich {
        s.push_str(",front_velocity,back_velocity,core_compression,I_front,I_back,core_energy");
    }
    s.push('\n');
    for r in rows {
        let _ = write!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.t,
            r.t_bar,
            r.p,
            r.p_bar,
            r.it,
            opt(r.it_over_i0),
            r.ke,
            r.ke_rot,
            opt(r.t_hat),
            r.target_velocity,
            r.target_position,
            r.i_r,
            r.sand_momentum,
            r.target_contacts
        );
        if sandwich {
            let x = r.structure.unwrap_or(case::series::StructureRow {
                front_velocity: f64::NAN,
                back_velocity: f64::NAN,
                core_compression: f64::NAN,
                i_front: f64::NAN,
                i_back: f64::NAN,
                core_energy: f64::NAN,
            });
            let _ = write!(
                s,
                ",{},{},{},{},{},{}",
                x.front_velocity,
                x.back_velocity,
                x.core_compression,
                x.i_front,
                x.i_back,
                x.core_energy
            );
        }
        s.push('\n');
    }
    s
}

/// `profiles.csv`: strip profiles.
pub fn profiles_csv(profiles: &[Profile]) -> String {
    let mut s = String::from("t_bar,x2_over_D,v2_over_v0,count\n");
    for p in profiles {
        for st in &p.strips {
            let _ = writeln!(
                s,
                "{},{},{},{}",
                p.t_bar, st.x2_over_d, st.v2_over_v0, st.count
            );
        }
    }
    s
}
