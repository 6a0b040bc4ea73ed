//! Partial rebuilds: when only the top of the disturbed sand needs new lists.
//!
//! Most rebuilds are set off by the mobile discs (the free stream closing on the compacted
//! sand) or by the free flight's frontier, both at the top of the disturbed sand, while the
//! compacted sand below has barely moved. A partial rebuild keeps the list rows of a prefix of
//! the cell-ordered store, with the references and classes of every disc they list, and
//! rebuilds the rest ([`Span`]). It is exact, not an approximation: the lists afterwards hold
//! every pair the listing rule asks for at the reference positions, and the staleness tests
//! bound every pair's approach from those positions (`step.rs`).

use super::{NeighborList, CHUNK};
use crate::particles::Particles;
use crate::team::{self, Indices};

/// A partial rebuild ([`NeighborList::partial_span`]) keeps the rows of the discs below the
/// first one that is mobile, frozen or has moved more than this fraction of the quiet skin since
/// its reference position: a kept pair has then closed by at most 0.8 of the skin (the quiet
/// staleness bound, twice the largest displacement, stays below the skin), so a partial
/// rebuild is not followed at once by a full one. Tuned on paper-a's first 12,000 steps and
/// B1: 0.25 / 0.4 gave 32.2k / 24.4k rows rebuilt per rebuild at 919 / 918 rebuilds (paper-a)
/// and 9.6k / 8.1k at 1117 / 1154 (B1).
pub const PARTIAL_MOVED: f64 = 0.4;

/// Which part of the store a rebuild redoes. Discs from `rows_from` on get their list rows
/// rebuilt; discs from `reset_from` on also get their reference position, class and frozen flag
/// reset. The rows below `rows_from` are kept as they are, and so are the references and classes
/// of every disc they list (all below `reset_from`).
///
/// This is sound because a list stays valid for any mix of reference times: pair (i, j) is
/// listed when its *reference* positions are within D + s (D + s_m with a mobile disc), and the
/// staleness tests bound |d_i − d_j| with d = x − x_ref whatever time each reference was taken
/// at (`step.rs`). The kept rows are exactly what a rebuild at their discs' reference positions
/// would list.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Span {
    /// First disc whose row is rebuilt (a multiple of [`CHUNK`]).
    pub rows_from: usize,
    /// First disc whose reference, class and frozen flag are reset (at least `rows_from`).
    pub reset_from: usize,
}

impl Span {
    /// Every row and every disc: a full rebuild.
    pub const FULL: Span = Span {
        rows_from: 0,
        reset_from: 0,
    };

    /// True for a full rebuild.
    pub fn is_full(&self) -> bool {
        self.reset_from == 0
    }
}

impl NeighborList {
    /// Whether a rebuild may keep rows: not at a re-sort (indices change), and only with a list
    /// of the store's chunks.
    pub(super) fn can_keep_rows(&self, n_local: usize) -> bool {
        !self.sorts_next() && self.chunks.len() == n_local.div_ceil(CHUNK)
    }

    /// The span of a partial rebuild of discs `0..n` (`n` the rebuild's limit: the tail is
    /// synced and the discs that leave it are included; `period` the lateral period): the
    /// discs from the chunk of the first one that is mobile, frozen, or has moved more than
    /// [`PARTIAL_MOVED`] × skin since its reference position are reset; the rows below are
    /// kept as far as
    /// - their entries reach no reset disc (the discs they list keep their references and
    ///   classes), and
    /// - every reset disc lies, now, at least D + s_m above every kept disc's reference (so no
    ///   pair of a kept row and a reset disc can have come within a cutoff: the kept rows list
    ///   every pair they must).
    ///
    /// The rows between are rebuilt with their discs' references and classes as they were.
    ///
    /// The front and the free stream sit at the top of the cell-ordered store, so on a
    /// compacted column only a band at its top is rebuilt. [`Span::FULL`] when the next rebuild
    /// re-sorts or no row can be kept. Deterministic (scans in index order).
    pub fn partial_span(&self, p: &Particles, n: usize, period: Option<f64>) -> Span {
        let n = n.min(p.n_local);
        if !self.can_keep_rows(p.n_local) {
            return Span::FULL;
        }
        let cut = self.diameter + self.mobile_skin(period);
        let t = PARTIAL_MOVED * self.skin;
        let t2 = t * t;
        // Each pass by the team, over fixed parts: a first index and a minimum, the same
        // whatever the team.
        let first = team::first_where(n, team::LIGHT, |i| {
            let (dx, dy) = (p.x[i] - p.x_ref[i], p.y[i] - p.y_ref[i]);
            let d2 = dx * dx + dy * dy;
            // A NaN displacement counts as moved.
            p.mobile[i] || p.frozen[i] || d2 > t2 || d2.is_nan()
        })
        .unwrap_or(n);
        // (Discs still frozen from the last rebuild, those leaving the tail included, count as
        // moved: `first` is below them, and `bottom` holds them.)
        // Reset from the first such disc's chunk on; the lowest of them, now.
        let cm = first / CHUNK;
        let low = cm * CHUNK;
        let parts = (n - low).div_ceil(team::LIGHT);
        let bottom = team::run_homed_fold(
            Indices(parts),
            team::even(parts),
            || f64::INFINITY,
            |b, c, ()| {
                let r = low + c * team::LIGHT..(low + (c + 1) * team::LIGHT).min(n);
                *b = p.y[r].iter().fold(*b, |a, &y| a.min(y));
            },
            f64::min,
        );
        // Rows of chunks up to c list partners below `end` chunks, which must all keep their
        // references, and their discs' references may lie no higher than a cutoff below the
        // lowest reset disc: the rows are kept up to the first chunk that lists a partner from
        // chunk `cm` on or holds a reference within a cutoff of `bottom` (the running maximum
        // of the references passes a bound first at a chunk whose own maximum does).
        let breaks = |c: usize| {
            let top = p.y_ref[c * CHUNK..(c + 1) * CHUNK]
                .iter()
                .fold(f64::NEG_INFINITY, |a, &y| a.max(y));
            c + self.chunks[c].reach as usize + 1 > cm || top + cut > bottom
        };
        let c0 = team::first_where(cm, 16, breaks).unwrap_or(cm);
        if c0 == 0 {
            return Span::FULL;
        }
        Span {
            rows_from: c0 * CHUNK,
            reset_from: cm * CHUNK,
        }
    }
}
