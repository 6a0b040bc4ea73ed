//! Disc–disc forces over the full neighbour list, parallel over fixed chunks of discs.
//!
//! Each disc sums the forces of its own list entries in list order and writes only its own
//! force, torque and history entries, so the result is the same bits on any number of threads.

use crate::contact::ContactModel;
use crate::math::Vec2;
use crate::neighbor::{min_image, ListChunk, CHUNK};
use crate::particles::Particles;
use rayon::prelude::*;

/// Per-chunk outcome of the pair pass.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairStat {
    /// Largest pair overlap [m].
    pub max_overlap: f64,
    /// Disc with that overlap and its partner (array indices).
    pub at: (u32, u32),
    /// Number of touching (ordered) pairs.
    pub contacts: u64,
}

/// Overwrite the force and torque of discs `0..n` with the sum of their pair contacts (discs
/// from `n` on, a deferred tail, have no entries and keep their zero forces).
/// `stats` receives one entry per chunk (resized as needed; no allocation once warm).
#[allow(clippy::too_many_arguments)]
pub fn pair_forces(
    p: &mut Particles,
    n: usize,
    lists: &mut [ListChunk],
    model: &ContactModel,
    diameter: f64,
    period: Option<f64>,
    dt: f64,
    stats: &mut Vec<PairStat>,
) {
    let n = n.min(p.n_local);
    stats.clear();
    stats.resize(n.div_ceil(CHUNK), PairStat::default());
    let Particles {
        x,
        y,
        vx,
        vy,
        omega,
        fx,
        fy,
        tq,
        untouched,
        ..
    } = p;
    let (x, y, vx, vy, omega) = (&x[..], &y[..], &vx[..], &vy[..], &omega[..]);
    let radius = 0.5 * diameter;
    let d2 = diameter * diameter;
    lists
        .par_iter_mut()
        .zip(fx[..n].par_chunks_mut(CHUNK))
        .zip(fy[..n].par_chunks_mut(CHUNK))
        .zip(tq[..n].par_chunks_mut(CHUNK))
        .zip(untouched[..n].par_chunks_mut(CHUNK))
        .zip(stats.par_iter_mut())
        .enumerate()
        .for_each(|(c, (((((list, fx), fy), tq), untouched), stat))| {
            let lo = c * CHUNK;
            let mut st = PairStat::default();
            for k in 0..fx.len() {
                let i = lo + k;
                let (xi, yi) = (x[i], y[i]);
                let vi = Vec2::new(vx[i], vy[i]);
                let wi = omega[i];
                let mut f = Vec2::ZERO;
                let mut t = 0.0;
                let mut touching = false;
                let (a, b) = (list.start[k] as usize, list.start[k + 1] as usize);
                for e in a..b {
                    let j = list.nbr[e] as usize;
                    let mut dx = x[j] - xi;
                    if let Some(w) = period {
                        dx = min_image(dx, w);
                    }
                    let dy = y[j] - yi;
                    let r2 = dx * dx + dy * dy;
                    if r2 >= d2 {
                        // Only a contact that just ended has history to discard; skip the store
                        // for the many entries that are already zero.
                        if list.xi[e] != 0.0 {
                            list.xi[e] = 0.0;
                        }
                        continue;
                    }
                    let r = r2.sqrt();
                    let nrm = Vec2::new(dx / r, dy / r);
                    let overlap = diameter - r;
                    let w = vi - Vec2::new(vx[j], vy[j]);
                    let spin = radius * (wi + omega[j]);
                    let (fc, ft) = model.force(overlap, nrm, w, spin, dt, &mut list.xi[e]);
                    f += fc;
                    t += radius * ft;
                    st.contacts += 1;
                    touching = true;
                    if overlap > st.max_overlap {
                        st.max_overlap = overlap;
                        st.at = (i as u32, j as u32);
                    }
                }
                fx[k] = f.x;
                fy[k] = f.y;
                tq[k] = t;
                if touching {
                    untouched[k] = false;
                }
            }
            *stat = st;
        });
}
