//! The one error type of the case crate.
//!
//! Every message says what is wrong, where (the 1-based line of the input text, or the name of
//! the parameter), and what to change. Values quoted from the input are cut to
//! [`MAX_QUOTED_CHARS`] characters so that a hostile input cannot blow up a message.

use thiserror::Error;

/// Longest piece of input text (in characters) that an error message quotes.
pub const MAX_QUOTED_CHARS: usize = 40;

/// Quote at most [`MAX_QUOTED_CHARS`] characters of `s`, marking a cut with `...`.
pub(crate) fn quote(s: &str) -> String {
    let mut out: String = s.chars().take(MAX_QUOTED_CHARS).collect();
    if s.chars().nth(MAX_QUOTED_CHARS).is_some() {
        out.push_str("...");
    }
    out
}

/// Everything that can go wrong while building a case's initial state.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CaseError {
    /// A numeric parameter is outside its allowed range (or not finite).
    #[error("{name} = {value} is not allowed: {allowed}")]
    InvalidParameter {
        /// Parameter name as the user sees it (e.g. `rel_density`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range and what to change.
        allowed: String,
    },

    /// ρ̄·W·H/(π/4) rounds to zero discs.
    #[error(
        "a column of width {width} D, height {height} D at rel_density {rel_density} holds \
         round(rel_density*W*H/(pi/4)) = 0 discs: increase the width, the height or rel_density"
    )]
    NoDiscs {
        /// Column width in D.
        width: f64,
        /// Column height in D.
        height: f64,
        /// Requested area fraction.
        rel_density: f64,
    },

    /// The requested number of discs exceeds what the generator accepts.
    #[error(
        "the column would hold {count} discs, more than the limit of {max}: use a smaller \
         column or a lower rel_density"
    )]
    TooManyDiscs {
        /// Number of discs the column would hold.
        count: f64,
        /// The limit.
        max: usize,
    },

    /// No start lattice with all centre distances above 1 D fits the column (only small
    /// columns near the density limit, where the D/2 margins take much of the area).
    #[error(
        "no start lattice places {count} non-touching discs of diameter 1 D in a column of \
         width {width} D and height {height} D (its closest spacing is {spacing:.6} D, more than \
         1 D is needed): lower rel_density or enlarge the column"
    )]
    PackingInfeasible {
        /// Number of discs.
        count: usize,
        /// Column width in D.
        width: f64,
        /// Column height in D.
        height: f64,
        /// Best nearest-neighbour distance a start lattice could reach, in D.
        spacing: f64,
    },

    /// The input text is empty (or only blank lines and comments).
    #[error("the {format} input is empty: give a file with at least one disc")]
    EmptyInput {
        /// `LAMMPS data` or `CSV`.
        format: &'static str,
    },

    /// The LAMMPS data header has no `N atoms` line.
    #[error(
        "the LAMMPS data header has no `N atoms` line: add one (e.g. `1000 atoms`) before the \
         `Atoms` section"
    )]
    MissingAtomCount,

    /// A header keyword appears twice.
    #[error("line {line}: `{keyword}` is given again (first on line {first_line}): keep one")]
    DuplicateHeader {
        /// Line of the repeat.
        line: usize,
        /// Line of the first occurrence.
        first_line: usize,
        /// The keyword.
        keyword: &'static str,
    },

    /// The LAMMPS data file has no `Atoms` section.
    #[error(
        "the LAMMPS data file has no `Atoms` section: add `Atoms # sphere` and the atom lines"
    )]
    MissingAtomsSection,

    /// A second `Atoms` section.
    #[error(
        "line {line}: a second `Atoms` section (the first starts on line {first_line}): merge them"
    )]
    DuplicateAtomsSection {
        /// Line of the second section header.
        line: usize,
        /// Line of the first section header.
        first_line: usize,
    },

    /// The `Atoms` section is for an atom style other than `sphere`.
    #[error(
        "line {line}: `Atoms # {style}` is not supported: write the file with atom_style sphere \
         (`Atoms # sphere`, lines `id type diameter density x y z`)"
    )]
    UnsupportedAtomStyle {
        /// Line of the section header.
        line: usize,
        /// The style named in the header comment.
        style: String,
    },

    /// A data line has the wrong number of fields.
    #[error("line {line}: {found} fields, expected {expected}")]
    ColumnCount {
        /// 1-based line.
        line: usize,
        /// Number of fields found.
        found: usize,
        /// What the line should hold.
        expected: &'static str,
    },

    /// A field is not a number (or not an integer where one is needed).
    #[error("line {line}: {field} `{value}` is not {kind}: write {kind}")]
    BadNumber {
        /// 1-based line.
        line: usize,
        /// Field name.
        field: &'static str,
        /// The text found (cut to [`MAX_QUOTED_CHARS`] characters).
        value: String,
        /// `a number` or `a positive integer` etc.
        kind: &'static str,
    },

    /// A field is NaN or infinite.
    #[error("line {line}: {field} `{value}` is not finite: give a finite number")]
    NonFinite {
        /// 1-based line.
        line: usize,
        /// Field name.
        field: &'static str,
        /// The text found (cut to [`MAX_QUOTED_CHARS`] characters).
        value: String,
    },

    /// Non-zero image flags (positions not unwrapped).
    #[error(
        "line {line}: image flags must be 0 (found {found}): write unwrapped coordinates with \
         zero image flags, or drop the three image-flag columns"
    )]
    NonZeroImageFlags {
        /// 1-based line.
        line: usize,
        /// The three flags as written.
        found: String,
    },

    /// The `Atoms` section does not hold the number of atoms the header declares.
    #[error(
        "the header (line {header_line}) declares {declared} atoms but the `Atoms` section has \
         {found} atom lines: make them agree"
    )]
    AtomCountMismatch {
        /// Line of the `N atoms` header line.
        header_line: usize,
        /// Count in the header.
        declared: u64,
        /// Atom lines found.
        found: usize,
    },

    /// Two atoms share an id.
    #[error(
        "line {line}: atom id {id} is used again (first on line {first_line}): ids must be unique"
    )]
    DuplicateId {
        /// Line of the repeat.
        line: usize,
        /// Line of the first use.
        first_line: usize,
        /// The id.
        id: u64,
    },

    /// A disc's diameter is not the case's D.
    #[error(
        "line {line}: diameter {found} m differs from the case diameter D = {expected} m \
         (relative tolerance 1e-6): every disc must have diameter D; fix the file or the case's D"
    )]
    WrongDiameter {
        /// 1-based line.
        line: usize,
        /// Diameter in the file, m.
        found: f64,
        /// The case's D, m.
        expected: f64,
    },

    /// The CSV header is not `x,y`.
    #[error(
        "line {line}: expected the CSV header `x,y`, found `{found}`: make the first line `x,y`"
    )]
    CsvHeader {
        /// 1-based line.
        line: usize,
        /// The line found (cut to [`MAX_QUOTED_CHARS`] characters).
        found: String,
    },

    /// A disc centre is outside the side boundaries.
    #[error(
        "line {line}: disc centre x = {x} m is outside the column, allowed {allowed}: move the \
         disc or widen the column"
    )]
    OutsideColumn {
        /// 1-based line.
        line: usize,
        /// Centre x, m.
        x: f64,
        /// The allowed range, e.g. `0.0001 m <= x <= 0.0199 m`.
        allowed: String,
    },

    /// A disc is (partly) below the target plane y = 0.
    #[error(
        "line {line}: disc centre y = {y} m is below {min} m (the disc would cut the target plane \
         y = 0): move the column up so that every centre has y >= D/2"
    )]
    BelowTarget {
        /// 1-based line.
        line: usize,
        /// Centre y, m.
        y: f64,
        /// Smallest allowed y (D/2), m.
        min: f64,
    },

    /// A disc centre is above the highest y the importer accepts.
    #[error(
        "line {line}: disc centre y = {y} m is above the limit of {max} m (1e9 D): check the \
         units of the file (metres expected)"
    )]
    AboveLimit {
        /// 1-based line.
        line: usize,
        /// Centre y, m.
        y: f64,
        /// Highest accepted y, m.
        max: f64,
    },

    /// A line that is neither a header line nor a known section keyword.
    #[error(
        "line {line}: `{text}` is not a LAMMPS data header line (`N atoms`, `xlo xhi`, ...) nor \
         a known section (`Atoms`, `Velocities`, `Masses`, ... ; names are case-sensitive): fix \
         or remove it"
    )]
    UnknownKeyword {
        /// 1-based line.
        line: usize,
        /// The line (cut to [`MAX_QUOTED_CHARS`] characters).
        text: String,
    },

    /// Two discs overlap.
    #[error(
        "lines {line_a} and {line_b}: discs overlap, centre distance {distance} m < D = {diameter} m: \
         move them apart"
    )]
    Overlap {
        /// Line of the first disc.
        line_a: usize,
        /// Line of the second disc.
        line_b: usize,
        /// Centre distance, m.
        distance: f64,
        /// Disc diameter, m.
        diameter: f64,
    },

    /// Two keys that exclude each other, or a combination that makes no sense.
    #[error("{keys}: {hint}")]
    Conflict {
        /// The keys involved.
        keys: &'static str,
        /// What to change.
        hint: &'static str,
    },

    /// A word-valued key has a value it does not know.
    #[error("{key} = \"{value}\" is not allowed: {allowed}")]
    BadWord {
        /// The key.
        key: &'static str,
        /// The value given (quoted, cut to a bounded length).
        value: String,
        /// The allowed values.
        allowed: &'static str,
    },

    /// The engine refused the set-up or stopped the run.
    #[error(transparent)]
    Engine(#[from] dem::DemError),

    /// A sandwich target's `[target]`/`[core]` value out of range (the message names the key).
    #[error("{0}")]
    Sandwich(foam::FoamError),

    /// A sandwich core element collapsed (its length reached zero) after it densified.
    #[error(
        "step {step}: core element {element} of the sandwich collapsed under {pressure:.3e} Pa; \
         a densified core stays elastic with modulus E_c and carries at most about \
         E_c(1 − ε_D,c) = {limit:.3e} Pa: raise core.modulus or core.crush_stress"
    )]
    CoreCollapsed {
        /// Step number.
        step: u64,
        /// Element index from the front face.
        element: usize,
        /// The sand's pressure on the front face in that step [Pa].
        pressure: f64,
        /// E_c(1 − ε_D,c) [Pa].
        limit: f64,
    },

    /// The foam model refused the set-up (e.g. too much work for `foam.elements`).
    #[error("foam model: {0} (see the [foam] table: elements, modulus_scale, shock_width_D)")]
    Foam(#[from] foam::FoamError),

    /// A checkpoint could not be used.
    #[error("checkpoint: {0}")]
    Checkpoint(String),

    /// The energy guard stopped the run.
    #[error(
        "step {step}: the mechanical energy grew by {:.1}% since t = 0, which a dissipative \
         system cannot do — the run went unstable: lower run.dt_fraction (Δt = t_c × dt_fraction)",
        growth * 100.0
    )]
    EnergyGrowth {
        /// Step number.
        step: u64,
        /// Relative growth.
        growth: f64,
    },
}
