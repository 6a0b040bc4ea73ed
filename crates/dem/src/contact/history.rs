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

    /// The touching entries (ξ ≠ 0) of old disc `old_i`, gathered once per disc so that each of
    /// its new entries is matched against a few ids instead of rescanning the old list.
    #[inline]
    pub fn contacts_of(&self, old_i: usize) -> OldContacts {
        let mut out = OldContacts::default();
        let Some(chunk) = self.old.get(old_i / CHUNK) else {
            return out;
        };
        let k = old_i % CHUNK;
        if k + 1 >= chunk.start.len() {
            return out;
        }
        for e in chunk.start[k] as usize..chunk.start[k + 1] as usize {
            let xi = chunk.xi[e];
            if xi != 0.0 {
                if out.len == OldContacts::CAP {
                    out.overflow = true;
                    break;
                }
                out.ids[out.len] = self.old_ids[chunk.nbr[e] as usize];
                out.xi[out.len] = xi;
                out.len += 1;
            }
        }
        out
    }
}

/// Up to [`OldContacts::CAP`] (id, ξ) of one disc's previous contacts.
#[derive(Clone, Copy, Debug, Default)]
pub struct OldContacts {
    ids: [u32; Self::CAP],
    xi: [f64; Self::CAP],
    len: usize,
    overflow: bool,
}

impl OldContacts {
    /// More contacts than a disc can have without overlapping beyond the run's limit.
    pub const CAP: usize = 12;

    /// The ξ of the previous contact with the disc of stable id `id_j`, or 0 (falls back to the
    /// old list when the disc had more than [`OldContacts::CAP`] contacts).
    #[inline]
    pub fn get(&self, carry: &Carry, old_i: usize, id_j: u32) -> f64 {
        if self.overflow {
            return carry.lookup(old_i, id_j);
        }
        for k in 0..self.len {
            if self.ids[k] == id_j {
                return self.xi[k];
            }
        }
        0.0
    }
}
