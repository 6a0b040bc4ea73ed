//! Loading a case: TOML text → `--set` overrides → [`CaseFile`] (unknown keys are errors) →
//! validated [`Case`], and the initial positions (generated or read from `column.initial`).

use case::spec::{Case, CaseFile};
use case::{parse_csv_xy, parse_lammps_data, validate_column, CaseError};
use std::path::{Path, PathBuf};

/// A user error: bad case file, bad key, bad value. The CLI exits with code 2 on these.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The case file could not be read.
    #[error("cannot read case file {path}: {source}")]
    Read {
        /// Path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// The sweep file could not be read (and no built-in sweep has that name).
    #[error(
        "cannot read sweep file {path}: {source}; without a file, a built-in sweep: {builtin}"
    )]
    ReadSweep {
        /// Path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
        /// The built-in sweeps' names.
        builtin: String,
    },
    /// TOML syntax, unknown keys, wrong types.
    #[error("{path}: {message}")]
    Toml {
        /// Path.
        path: String,
        /// Message from the TOML parser (names the key).
        message: String,
    },
    /// A `--set` argument that is not `key=value` or names an unknown table.
    #[error("--set {arg}: {message}")]
    Set {
        /// The argument.
        arg: String,
        /// What is wrong.
        message: String,
    },
    /// A value out of range or inconsistent keys.
    #[error("{0}")]
    Case(#[from] CaseError),
    /// A `--kernel` this processor cannot run, or an unknown one.
    #[error("--kernel: {0}")]
    Kernel(#[from] dem::simd::KernelError),
    /// A folder that lacks what a command needs.
    #[error("{path}: {message}")]
    Folder {
        /// Path.
        path: String,
        /// What is missing and how to make it.
        message: String,
    },
    /// An external program that is not installed or cannot be started.
    #[error("cannot run `{tool}`: {message}")]
    Tool {
        /// The program.
        tool: String,
        /// Why, and how to install it.
        message: String,
    },
    /// `--resume` cannot continue (no or damaged checkpoint, or a changed case).
    #[error("--resume: {message}")]
    Resume {
        /// What is wrong and what to do.
        message: String,
    },
    /// The initial-state file.
    #[error("column.initial = {path}: {message}")]
    Initial {
        /// Path.
        path: String,
        /// What is wrong.
        message: String,
    },
}

/// A loaded case: validated, with the folder relative paths are resolved against.
pub struct Loaded {
    /// The validated case.
    pub case: Case,
    /// Folder of the case file.
    pub base: PathBuf,
}

/// Parse case text with overrides.
pub fn parse_case(text: &str, origin: &str, sets: &[String]) -> Result<CaseFile, InputError> {
    let mut table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| InputError::Toml {
            path: origin.to_string(),
            message: e.to_string().trim().to_string(),
        })?;
    for arg in sets {
        apply_set(&mut table, arg)?;
    }
    let file: CaseFile = toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| InputError::Toml {
            path: origin.to_string(),
            message: e.to_string().trim().to_string(),
        })?;
    Ok(file)
}

/// Apply one `--set a.b=value` (value as TOML; bare words become strings).
pub fn apply_set(table: &mut toml::Table, arg: &str) -> Result<(), InputError> {
    let err = |m: &str| InputError::Set {
        arg: arg.to_string(),
        message: m.to_string(),
    };
    let (key, value) = arg
        .split_once('=')
        .ok_or_else(|| err("expected key=value, e.g. column.relative_density=0.3"))?;
    let key = key.trim();
    let parts: Vec<&str> = key.split('.').collect();
    if parts.len() != 2 || parts.iter().any(|p| p.is_empty()) {
        return Err(err("the key must be table.key, e.g. run.end_t_bar"));
    }
    let value = value.trim();
    let parsed: toml::Value = match format!("v = {value}").parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or(toml::Value::String(value.to_string())),
        Err(_) => toml::Value::String(value.to_string()),
    };
    let sub = table
        .entry(parts[0].to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let toml::Value::Table(sub) = sub else {
        return Err(err("that table is not a table in the case file"));
    };
    sub.insert(parts[1].to_string(), parsed);
    Ok(())
}

/// Read, override and validate a case file.
pub fn load_case(path: &Path, sets: &[String]) -> Result<Loaded, InputError> {
    let text = std::fs::read_to_string(path).map_err(|source| InputError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let file = parse_case(&text, &path.display().to_string(), sets)?;
    let case = file.validate()?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    Ok(Loaded { case, base })
}

/// Initial positions [m]: from `column.initial` (LAMMPS data or CSV by extension) or generated.
pub fn initial_positions(l: &Loaded) -> Result<Vec<[f64; 2]>, InputError> {
    let case = &l.case;
    let Some(rel) = &case.file.column.initial else {
        return Ok(case::setup::generate_positions(case)?);
    };
    let path = l.base.join(rel);
    let shown = path.display().to_string();
    let ierr = |message: String| InputError::Initial {
        path: shown.clone(),
        message,
    };
    let meta = std::fs::metadata(&path).map_err(|e| ierr(format!("cannot read it: {e}")))?;
    if meta.len() > 4 << 30 {
        return Err(ierr("larger than 4 GiB".into()));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| ierr(format!("cannot read it: {e}")))?;
    let is_csv = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let discs = if is_csv {
        parse_csv_xy(&text)
    } else {
        parse_lammps_data(&text, case.diameter)
    }
    .map_err(|e| ierr(e.to_string()))?;
    let lateral = case::setup::packing_lateral(case.sides);
    validate_column(&discs, case.diameter, case.width, lateral).map_err(|e| ierr(e.to_string()))?;
    Ok(discs.into_iter().map(|d| d.pos).collect())
}
