//! Contact history across neighbour rebuilds.
//!
//! History lives beside each neighbour-list entry (one ξ per entry, see
//! [`crate::neighbor::ListChunk`]). When the list is rebuilt and the discs are re-sorted, array
//! indices change, so a pair's ξ is found again by the stable ids of its discs: the new entry
//! (i, j) looks up disc i's old entries for the id of j. Entries whose ξ is zero (no contact, or a
//! contact with no tangential displacement, which behaves identically) are not carried, so ended
//! contacts are pruned at every rebuild.

use crate::neighbor::{ListChunk, CHUNK};

/// Read-only view of the previous list, for carrying history into the new one.
pub struct Carry<'a> {
    /// The previous list, in the previous array order.
    pub old: &'a [ListChunk],
    /// Stable ids in the previous array order.
    pub old_ids: &'a [u32],
    /// New index → previous index, when the store was re-sorted (`None`: indices unchanged).
    pub perm: Option<&'a [u32]>,
}

impl Carry<'_> {
    /// The previous index of the disc now at `i`.
    #[inline]
    pub fn old_index(&self, i: usize) -> usize {
        self.perm.map_or(i, |p| p[i] as usize)
    }

    /// The ξ of the previous entry (old disc `old_i`, neighbour with stable id `id_j`), or 0.
    #[inline]
    pub fn lookup(&self, old_i: usize, id_j: u32) -> f64 {
        let Some(chunk) = self.old.get(old_i / CHUNK) else {
            return 0.0;
        };
        let k = old_i % CHUNK;
        if k + 1 >= chunk.start.len() {
            return 0.0;
        }
        let (a, b) = (chunk.start[k] as usize, chunk.start[k + 1] as usize);
        for e in a..b {
            let xi = chunk.xi[e];
            if xi != 0.0 && self.old_ids[chunk.nbr[e] as usize] == id_j {
                return xi;
            }
        }
        0.0
    }
}
