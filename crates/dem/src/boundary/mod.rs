//! Boundaries: the target plane at x2 = x_t (fixed or free) and the lateral boundary (side walls at
//! x1 = 0 and x1 = W, a periodic boundary of period W, or none).

pub mod target;
pub mod walls;

pub use target::{Target, TargetKind};
pub use walls::{PlaneChunk, PlaneFound, PlanePass, PushRuns, Walls, WallsForce};

/// What bounds the column laterally.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lateral {
    /// Rigid side walls at x1 = 0 and x1 = `width` [m].
    Walls {
        /// Column width W [m].
        width: f64,
    },
    /// Periodic in x1 with period `width` [m] (no walls).
    Periodic {
        /// Column width W [m].
        width: f64,
    },
    /// No lateral boundary: discs may spread sideways without limit (problem C).
    Open,
}

impl Lateral {
    /// The period for the neighbour search and the minimum image, if periodic.
    pub fn period(&self) -> Option<f64> {
        match *self {
            Lateral::Periodic { width } => Some(width),
            _ => None,
        }
    }
}
