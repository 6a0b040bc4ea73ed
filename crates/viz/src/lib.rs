//! sandslug-viz: pictures and file formats for sandslug runs.
//!
//! No physics and no file I/O: every function returns the bytes (or text) of
//! a file, and the caller decides where to write them.
//!
//! * [`plot`]: line/marker figures (PNG) such as p̄ vs t̄ (paper Fig. 5b).
//! * [`snapshot`]: particle snapshots coloured by a value (PNG, Figs. 6, 12, 18).
//! * [`colormap`]: the colour maps used by snapshots.
//! * [`vtk`]: ParaView files (`.vtu` particles, `.vtp` target, `.pvd` series).
//! * [`dump`]: LAMMPS text dumps, writer and reader.
//! * [`report`]: a self-contained HTML run report.
//! * [`font`]: the embedded DejaVu Sans font used for all text.
//!
//! Nothing here panics on bad data: NaNs are skipped, zero ranges padded,
//! and impossible requests return a [`VizError`].

#![forbid(unsafe_code)]

mod clip;
pub mod colormap;
pub mod dump;
mod error;
pub mod font;
pub mod plot;
pub mod report;
pub mod snapshot;
mod text;
mod util;
pub mod vtk;

pub use colormap::{Colormap, Rgb};
pub use dump::{dump_text, parse_dump, DumpAtom, DumpBox, DumpFrame, DumpParticles};
pub use error::VizError;
pub use plot::{
    line_figure, render_figure, ColourBar, Figure, LegendPosition, Marker, PixelMap,
    RenderedFigure, Series, Style,
};
pub use report::{referenced_files, report_html, symbol_html, FigureRef, Report, SummaryRow};
pub use snapshot::{render_snapshot, snapshot_png, RenderedSnapshot, Snapshot, SnapshotLayout};
pub use vtk::{pvd_bytes, vtp_target_bytes, vtu_bytes, VtuParticles};
