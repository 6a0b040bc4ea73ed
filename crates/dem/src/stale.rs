//! Whether the neighbour lists may be stale after a drift, and why ([`Stale`]): the tests that
//! decide a rebuild, each a bound on how far discs may have closed the skin.

use crate::integrate;
use crate::world::World;

/// Why a rebuild was needed (the first test of `list_stale` that failed).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stale {
    /// The world asks for a rebuild every step.
    Always = 0,
    /// A non-frozen disc strayed towards the frozen free flight.
    Frontier = 1,
    /// Two quiet discs may have closed the skin.
    Spread = 2,
    /// Periodic sides: the column drifted half a skin (discs are wrapped at rebuilds).
    Wrap = 3,
    /// A disc not listed near the target or a side wall may have reached it.
    Plane = 4,
    /// The frozen free flight may have reached the target or a side wall.
    Frozen = 5,
    /// A mobile disc and another non-frozen one may have closed the mobile skin.
    SpreadMobile = 6,
}

impl Stale {
    /// Number of causes.
    pub const COUNT: usize = 7;
    /// Short names, in index order.
    pub const NAMES: [&'static str; Self::COUNT] = [
        "always",
        "frontier",
        "spread",
        "wrap",
        "plane",
        "frozen",
        "spread-mobile",
    ];
}

/// Whether some pair of discs, or a disc and a plane, may have closed the skin since the last
/// rebuild, so that a contact could be missing from the lists; the first reason found.
///
/// - Non-frozen pairs: |d_i − d_j| is at most the diagonal of the box holding every displacement
///   (a common drift of all discs costs nothing). Pairs of quiet discs were listed within D + s,
///   so the quiet discs' own box (or twice their largest displacement, when smaller) is held to
///   s; pairs with a mobile disc were listed within D + s_m, so the box of all non-frozen discs
///   is held to s_m. Displacements d = x − x_ref are measured from each disc's reference, the
///   position its pairs were listed by, whenever that was set (a partial rebuild keeps some):
///   the bounds hold for any mix.
/// - Non-frozen against frozen: the frontier test in the drift.
/// - Discs not listed near the target had a gap of at least their skin (s quiet, s_m mobile),
///   which closes by Δx_t − Δy_i; near a side wall likewise by |Δx_i|.
/// - Frozen discs lie more than y* − (x_t + R) above the target and all move by u.
pub(crate) fn list_stale(w: &World, d: &integrate::DriftStat) -> Option<Stale> {
    use crate::boundary::Lateral;
    let skin = w.neighbors.skin;
    let period = w.walls.lateral.period();
    let skin_m = w.neighbors.mobile_skin(period);
    let walls = matches!(w.walls.lateral, Lateral::Walls { .. });
    let dyt = w.target.y - w.target.y_ref;
    if d.frontier {
        return Some(Stale::Frontier);
    }
    if d.spread_quiet() >= skin {
        return Some(Stale::Spread);
    }
    if d.spread() >= skin_m {
        return Some(Stale::SpreadMobile);
    }
    // Periodic sides: rebuild on the lab-frame lateral displacement too, so discs that crossed
    // x1 = W are wrapped back into [0, W) regularly even when the whole column drifts sideways
    // together (x2 is not wrapped, so a drift along x2 needs no rebuild).
    if let Lateral::Periodic { .. } = w.walls.lateral {
        let b = d.disp_box;
        if d.any() && b[0].abs().max(b[1].abs()) > 0.5 * skin_m {
            return Some(Stale::Wrap);
        }
        if w.neighbors.frozen > 0 && w.book.free_shift.x.abs() > 0.5 * skin_m {
            return Some(Stale::Wrap);
        }
    }
    let plane = |b: &[f64; 4], s: f64| dyt - b[2] >= s || (walls && b[1].max(-b[0]) >= s);
    if (d.any_quiet() && plane(&d.quiet_box, skin)) || (d.any() && plane(&d.disp_box, skin_m)) {
        return Some(Stale::Plane);
    }
    if w.neighbors.frozen > 0 {
        let u = w.book.free_shift;
        let clearance = w.book.frozen_above
            - w.target.y_ref
            - w.params.disc.radius()
            - 1e-9 * w.params.disc.diameter;
        if dyt - u.y >= clearance || (walls && u.x.abs() >= skin) {
            return Some(Stale::Frozen);
        }
    }
    None
}
