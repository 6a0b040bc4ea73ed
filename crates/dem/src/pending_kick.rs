//! The second half kick left pending between steps: [`crate::Pipeline::step_leaving_kick`]
//! skips the kick v += ½Δt·F/m, ω += ½Δt·τ/I that ends a step, and the next step's drift gives
//! it together with its own first half kick, from the same forces: the same two additions in the
//! same order, so the same bits, and one pass over the discs' velocities and forces fewer per
//! step. [`World::sync`] gives it instead when the world is to be read in between.

use crate::integrate;
use crate::neighbor::CHUNK;
use crate::step::HalfKick;
use crate::team::{self, Cuts};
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

    /// Give a pending second half kick to every active disc, as the step would have (the
    /// step's factors and `integrate::kick_chunk`; each disc's kick is its own, so an even cut
    /// of the discs gives the same bits).
    pub(crate) fn settle_kick(&mut self) {
        if !self.book.kick_pending {
            return;
        }
        self.book.kick_pending = false;
        let k = HalfKick::of(self);
        let n = self.active_end();
        let mut cuts = Cuts::default();
        cuts.balance(std::iter::repeat_n(1.0, n.div_ceil(CHUNK)), team::members());
        integrate::kick(&mut self.particles, n, &cuts, k.m, k.i);
    }
}
