//! The per-disc passes of a rebuild before the list build, shared by the team chunk by chunk
//! (each member its run of the step's cuts, as in the step's loops): the reset of the reference
//! positions with the grid's bounds, and the classes of the discs. Every result is the same on
//! any number of threads (bounds by min and max, counts by sums of integers).

use std::ops::Range;

use super::CHUNK;
use crate::math::Vec2;
use crate::particles::Particles;
use crate::team::{self, Cuts, Strided};

/// The home runs of `cuts` among chunks `kept..nchunks`, numbered from `kept` (for arrays that
/// begin at disc `kept · CHUNK`).
pub(super) fn homes_from(
    cuts: &Cuts,
    kept: usize,
    nchunks: usize,
) -> impl Iterator<Item = Range<usize>> + '_ {
    cuts.homes(nchunks.max(kept))
        .map(move |r| r.start.max(kept) - kept..r.end.max(kept) - kept)
}

/// Wrap discs `r0..n` into the period (if any) and set their references to their current
/// positions; return the bounds [x_min, x_max, y_min, y_max] [m] of the references of discs
/// `lo..n` (`lo` a multiple of [`CHUNK`]) and the current positions of the tail `n..n_local`
/// (as `f64::min`/`max` from `f64::MAX`/`MIN`: non-finite values are left out).
pub(super) fn reset_and_bound(
    p: &mut Particles,
    (lo, r0, n): (usize, usize, usize),
    period: Option<f64>,
    cuts: &Cuts,
) -> [f64; 4] {
    let n_all = p.n_local;
    let first = lo / CHUNK;
    let Particles {
        x, y, x_ref, y_ref, ..
    } = p;
    let y = &y[..];
    let parts = (
        Strided::chunks(&mut x[..n_all], CHUNK),
        Strided::chunks(&mut x_ref[..n_all], CHUNK),
        Strided::chunks(&mut y_ref[..n_all], CHUNK),
    );
    let empty = || [f64::MAX, f64::MIN, f64::MAX, f64::MIN];
    team::run_homed_fold(
        parts,
        cuts.homes(n_all.div_ceil(CHUNK)),
        empty,
        |b, c, (x, xr, yr)| {
            if c < first {
                return;
            }
            let base = c * CHUNK;
            for k in 0..x.len() {
                let i = base + k;
                let (bx, by) = if i < n {
                    if i >= r0 {
                        if let Some(w) = period {
                            x[k] = x[k].rem_euclid(w);
                        }
                        xr[k] = x[k];
                        yr[k] = y[i];
                    }
                    (xr[k], yr[k])
                } else {
                    (x[k], y[i])
                };
                *b = [b[0].min(bx), b[1].max(bx), b[2].min(by), b[3].max(by)];
            }
        },
        |a, b| {
            [
                a[0].min(b[0]),
                a[1].max(b[1]),
                a[2].min(b[2]),
                a[3].max(b[3]),
            ]
        },
    )
}

/// How the discs `r0..n` are classed: frozen when untouched above `frozen_above` [m], else
/// mobile when their velocity differs from `reference` [m/s] by more than `sqrt(thr2)` [m/s]
/// or they lie above `above(i)` [m] (the depth rule), else quiet.
pub(super) struct Classes<'a> {
    pub frozen_above: f64,
    pub reference: Vec2,
    pub thr2: f64,
    pub above: &'a (dyn Fn(usize) -> f64 + Sync),
}

/// Set the frozen and mobile flags of discs `r0..n` by `classes`; returns how many are frozen.
pub(super) fn classify(
    p: &mut Particles,
    (r0, n): (usize, usize),
    classes: &Classes,
    cuts: &Cuts,
) -> usize {
    let Particles {
        y,
        vx,
        vy,
        untouched,
        frozen,
        mobile,
        ..
    } = p;
    let (y, vx, vy, untouched) = (&y[..], &vx[..], &vy[..], &untouched[..]);
    let parts = (
        Strided::chunks(&mut frozen[..n], CHUNK),
        Strided::chunks(&mut mobile[..n], CHUNK),
    );
    let reference = classes.reference;
    team::run_homed_fold(
        parts,
        cuts.homes(n.div_ceil(CHUNK)),
        || 0usize,
        |count, c, (fz, mb)| {
            let base = c * CHUNK;
            for k in r0.saturating_sub(base).min(fz.len())..fz.len() {
                let i = base + k;
                let f = untouched[i] && y[i] > classes.frozen_above;
                let (dvx, dvy) = (vx[i] - reference.x, vy[i] - reference.y);
                fz[k] = f;
                mb[k] = !f && (dvx * dvx + dvy * dvy > classes.thr2 || y[i] > (classes.above)(i));
                *count += f as usize;
            }
        },
        |a, b| a + b,
    )
}
