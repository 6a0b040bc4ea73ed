//! The free-flight tail: frozen discs at the end of the store that nothing touches between
//! rebuilds.
//!
//! A frozen disc (see [`crate::neighbor`]) has no list entries and feels no force, so each step
//! velocity Verlet only does x ← x + Δt·v for it (its kicks add +0). The maximal run of such
//! discs at the end of the store, the *tail*, is left out of the rebuilds (binning, re-sorts,
//! wall candidates) on both paths, so they stay bit-identical. When [`World::defer_tail`] is on
//! it is also left out of the kicks, the drift and the pair pass, and the steps it missed are
//! replayed one by one by [`World::sync_tail`]: the same additions in the same order, so
//! positions are bit for bit those of the plain path. After the first re-sort the tail is the top
//! of the column, the free stream the front has not reached; it shrinks as the frontier moves up,
//! and re-sorts (of the discs before it) let frozen discs join it again.
//!
//! Eligible for the tail: frozen, no lateral velocity and no spin (x stays fixed, so a disc clear
//! of the side walls stays clear and needs no wall check), clear of both side walls.

use crate::boundary::Lateral;
use crate::neighbor::CHUNK;
use crate::team::{self, Strided};
use crate::world::World;

impl World {
    /// Index where the tail begins (`n_local` when there is none).
    pub fn tail_start(&self) -> usize {
        self.book.tail
    }

    /// Discs `0..active_end()` are integrated and get pair forces at each step: all of them, or
    /// all but the tail when [`World::defer_tail`] is on.
    pub fn active_end(&self) -> usize {
        let n = self.particles.n_local;
        if self.options.defer_tail {
            self.book.tail.min(n)
        } else {
            n
        }
    }

    /// Steps the tail has not been drifted for (see [`World::sync_tail`]).
    pub fn tail_lag(&self) -> u64 {
        self.book.tail_lag
    }

    /// Bring the tail's positions up to date: replay the drift of every step it missed
    /// (x ← x + Δt·v, once per step, exactly as the plain path). Call before reading positions;
    /// the pipeline calls it at every rebuild. Idempotent and exact at any time.
    pub fn sync_tail(&mut self) {
        let lag = self.book.tail_lag;
        if lag == 0 {
            return;
        }
        self.book.tail_lag = 0;
        let dt = self.params.dt;
        let (lo, n) = (self.book.tail, self.particles.n_local);
        let p = &mut self.particles;
        // Tail discs have vx = +0 exactly (eligibility and the +0 kick), so x + Δt·vx = x: only
        // x2 moves. By the team (outside a step too), the tail's chunks cut evenly: each disc's
        // additions are its own, so the grouping changes nothing.
        let (y, vy) = (&mut p.y[lo..n], &p.vy[lo..n]);
        let count = y.len().div_ceil(CHUNK);
        let m = team::members();
        let homes = (0..m).map(|t| t * count / m..(t + 1) * count / m);
        team::run_homed(Strided::chunks(y, CHUNK), homes, |c, y| {
            let vy = &vy[c * CHUNK..c * CHUNK + y.len()];
            // Blocks of 64 discs, the steps outside the discs: the additions of one disc stay
            // in order, those of different discs vectorise.
            for (yb, vb) in y.chunks_mut(64).zip(vy.chunks(64)) {
                let mut c = [0.0f64; 64];
                for (ci, v) in c.iter_mut().zip(vb) {
                    *ci = dt * v;
                }
                for _ in 0..lag {
                    for (yi, ci) in yb.iter_mut().zip(&c) {
                        *yi += ci;
                    }
                }
            }
        });
    }

    /// Whether disc `i` may sit in the tail.
    fn tail_eligible(&self, i: usize) -> bool {
        let p = &self.particles;
        if !(p.frozen[i] && p.vx[i] == 0.0 && p.omega[i] == 0.0) {
            return false;
        }
        match self.walls.lateral {
            Lateral::Walls { width } => {
                let r = self.params.disc.radius();
                p.x[i] >= r && p.x[i] <= width - r
            }
            _ => true,
        }
    }

    /// Recompute the tail after a rebuild that looked at discs `0..limit` (re-sorting or not):
    /// the maximal run of eligible discs at the end of the store; discs from `limit` on are still eligible, so only the ones before
    /// are examined. After a re-sort the tail's discs get the +0 kick the plain path gives them
    /// (it only turns a −0 velocity into +0; discs that were ever outside the tail have had it),
    /// so that skipping later kicks is exact. A pure function of the stored state when called
    /// with `limit = n_local`, so a restored checkpoint finds the same tail.
    pub fn settle_tail(&mut self, limit: usize, sorted: bool) {
        let n = self.particles.n_local;
        debug_assert_eq!(self.book.tail_lag, 0);
        let mut t = limit.min(n);
        while t > 0 && self.tail_eligible(t - 1) {
            t -= 1;
        }
        if sorted {
            let p = &mut self.particles;
            for i in t..n {
                p.vx[i] += 0.0;
                p.vy[i] += 0.0;
                p.omega[i] += 0.0;
            }
        }
        self.book.tail = t;
    }

    /// Index up to which a rebuild must look, given the new frontier height `frozen_above` [m]:
    /// the tail's discs at or below it leave the tail (with everything before them). The whole
    /// tail is scanned (one comparison per disc): after re-sorts that left the tail in place it
    /// is made of runs sorted by different grids, so no early stop is safe.
    pub(crate) fn rebuild_limit(&self, frozen_above: f64) -> usize {
        let p = &self.particles;
        let n = p.n_local;
        let lo = self.book.tail.min(n);
        match p.y[lo..n].iter().rposition(|&y| y <= frozen_above) {
            Some(k) => lo + k + 1,
            None => lo,
        }
    }
}
