//! Contact history across neighbour rebuilds.
//!
//! History lives beside each neighbour-list entry (one ξ per pair, see
//! [`crate::neighbor::ListChunk`]; the list is a half list, so a pair has one entry, under the
//! lower array index). The previous list is kept through the rebuild, in the previous array
//! order, and each new entry (i, j) takes its ξ from the previous entry of the same pair
//! ([`Previous`]): that of the pair's lower previous index, found by the other's previous
//! index. A rebuild that does not re-sort keeps every index, so this is disc i's own previous
//! row; after a re-sort the previous indices come from the sort's permutation, and a pair may
//! have been listed under either of its discs. Stable ids need no table: the permutation maps
//! each disc to where it was. Entries whose ξ is zero (no contact, or a contact with no
//! tangential displacement, which behaves identically) carry nothing, so ended contacts are
//! pruned at every rebuild.

use crate::neighbor::{ListChunk, CHUNK};

/// One disc's previous entries: partners by previous array index, and their ξ [m].
#[derive(Clone, Copy, Debug)]
pub struct Row<'a> {
    key: &'a [u32],
    xi: &'a [f64],
}

impl<'a> Row<'a> {
    /// The entries of disc `i` in `old`, a half list: keyed by the partner's index in the same
    /// array order (none when `i` has no row there).
    #[inline]
    pub fn direct(old: &'a [ListChunk], i: usize) -> Row<'a> {
        let empty = Row { key: &[], xi: &[] };
        let Some(chunk) = old.get(i / CHUNK) else {
            return empty;
        };
        let k = i % CHUNK;
        match (chunk.start.get(k), chunk.start.get(k + 1)) {
            (Some(&a), Some(&b)) => Row {
                key: &chunk.nbr[a as usize..b as usize],
                xi: &chunk.xi[a as usize..b as usize],
            },
            _ => empty,
        }
    }

    /// The ξ of the previous contact with the partner of key `key` [m], or 0.
    #[inline]
    pub fn get(&self, key: u32) -> f64 {
        for (k, &id) in self.key.iter().enumerate() {
            if id == key {
                return self.xi[k];
            }
        }
        0.0
    }
}

/// Disc i's previous contacts in a rebuild's new rows: the previous list (over the previous
/// array order) and the map from new to previous indices after a re-sort.
#[derive(Clone, Copy, Debug)]
pub struct Previous<'a> {
    old: &'a [ListChunk],
    /// New index → previous index after a re-sort (indices from its length on did not move);
    /// `None` when no disc moved.
    perm: Option<&'a [u32]>,
    /// Disc i's previous index and previous row.
    old_i: usize,
    own: Row<'a>,
}

/// The previous index of the disc now at `i`.
#[inline]
fn previous_index(perm: Option<&[u32]>, i: usize) -> usize {
    match perm {
        Some(p) => p.get(i).map_or(i, |&o| o as usize),
        None => i,
    }
}

impl<'a> Previous<'a> {
    /// Disc `i`'s previous contacts in `old` (empty for the first build), `perm` as in
    /// [`Previous`].
    #[inline]
    pub fn of(old: &'a [ListChunk], perm: Option<&'a [u32]>, i: usize) -> Self {
        let old_i = previous_index(perm, i);
        Previous {
            old,
            perm,
            old_i,
            own: Row::direct(old, old_i),
        }
    }

    /// The ξ of the previous contact with the disc now at `j` [m], or 0: the pair's entry was
    /// under the lower of their previous indices.
    #[inline]
    pub fn xi(&self, j: usize) -> f64 {
        let old_j = previous_index(self.perm, j);
        if old_j > self.old_i {
            self.own.get(old_j as u32)
        } else {
            Row::direct(self.old, old_j).get(self.old_i as u32)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_contact_is_found_from_both_discs() {
        // Disc 0 touches 2 (ξ = 0.5) and lists 1 with no contact; disc 1 touches 2 (ξ = −0.25).
        let mut chunk = ListChunk {
            start: vec![0, 2, 3, 3],
            nbr: vec![1, 2, 2],
            xi: vec![0.0, 0.5, -0.25],
            ..ListChunk::default()
        };
        chunk.set_rows();
        // Indices unchanged: the old rows themselves, by index.
        let old = [chunk];
        assert_eq!(Row::direct(&old, 0).get(2), 0.5);
        assert_eq!(Row::direct(&old, 0).get(1), 0.0);
        assert_eq!(Row::direct(&old, 1).get(2), -0.25);
        assert_eq!(Row::direct(&old, 2).get(0), 0.0);
        assert_eq!(Row::direct(&old, 7).get(0), 0.0);
        assert_eq!(Previous::of(&old, None, 0).xi(2), 0.5);
        assert_eq!(Previous::of(&old, None, 1).xi(2), -0.25);
        assert_eq!(Previous::of(&old, None, 0).xi(1), 0.0);
        // Re-sorted: new 0, 1, 2 were 2, 0, 1, and disc 3 (past the permutation) stayed. The
        // pair (0, 2) is now (1, 0), listed under new 0 but found under its old lower index.
        let perm = [2, 0, 1];
        assert_eq!(Previous::of(&old, Some(&perm), 0).xi(1), 0.5);
        assert_eq!(Previous::of(&old, Some(&perm), 1).xi(0), 0.5);
        assert_eq!(Previous::of(&old, Some(&perm), 0).xi(2), -0.25);
        assert_eq!(Previous::of(&old, Some(&perm), 2).xi(0), -0.25);
        assert_eq!(Previous::of(&old, Some(&perm), 1).xi(2), 0.0);
        assert_eq!(Previous::of(&old, Some(&perm), 0).xi(3), 0.0);
        // The first build: nothing carried.
        assert_eq!(Previous::of(&[], Some(&perm), 0).xi(1), 0.0);
    }
}
