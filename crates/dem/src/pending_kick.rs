//! The second half kick left pending between steps: [`crate::Pipeline::step_leaving_kick`]
//! skips the kick v += ½Δt·F/m, ω += ½Δt·τ/I that ends a step, and the next step's drift gives
//! it together with its own first half kick, from the same forces: the same two additions in the
//! same order, so the same bits, and one pass over the discs' velocities and forces fewer per
//! step. [`World::sync`] gives it instead when the world is to be read in between.

use crate::neighbor::CHUNK;
use crate::team::{self, chunked};
use crate::world::World;

impl World {
    /// Whether the last step's second half kick is still to be given (the velocities are then
    /// those of the half step; see [`World::sync`]).
    pub fn kick_pending(&self) -> bool {
        self.book.kick_pending
    }

    /// Make the whole state current: the deferred tail's positions ([`World::sync_tail`]) and a
    /// pending half kick. Call before reading velocities through `&self` (the energies and
    /// momenta); [`World::particles`] calls it. Idempotent and exact at any time.
    pub fn sync(&mut self) {
        self.sync_tail();
        self.settle_kick();
    }

    /// Give a pending second half kick to every active disc, as the step would have
    /// (`integrate::kick_chunk`, the same factors).
    pub(crate) fn settle_kick(&mut self) {
        if !self.book.kick_pending {
            return;
        }
        self.book.kick_pending = false;
        let h = 0.5 * self.params.dt;
        let (hm, hi) = (h / self.params.mass, h / self.params.inertia);
        let n = self.active_end();
        let p = &mut self.particles;
        let (vx, vy, om) = (&mut p.vx[..n], &mut p.vy[..n], &mut p.omega[..n]);
        let (fx, fy, tq) = (&p.fx[..n], &p.fy[..n], &p.tq[..n]);
        // Each disc's kick is its own, so any cut of the discs gives the same bits.
        let count = n.div_ceil(CHUNK);
        let m = team::members();
        let homes = (0..m).map(|t| t * count / m..(t + 1) * count / m);
        team::run_homed(chunked!(CHUNK; vx, vy, om), homes, |c, (vx, vy, om)| {
            let (lo, len) = (c * CHUNK, vx.len());
            crate::integrate::kick_chunk(
                (vx, vy, om),
                (&fx[lo..lo + len], &fy[lo..lo + len], &tq[lo..lo + len]),
                hm,
                hi,
            );
        });
    }
}
