//! Contact history across neighbour rebuilds.
//!
//! History lives beside each neighbour-list entry (one ξ per pair, see
//! [`crate::neighbor::ListChunk`]; the list is a half list, so a pair has one entry, under the
//! lower array index). When the list is rebuilt and the discs are re-sorted, array indices change
//! and a pair may end up under its other disc, so a pair's ξ is found again by the stable ids of
//! its discs: before the new list is built, the previous list's contacts are gathered into a
//! table that holds each contact under both its discs ([`OldContacts::gather`]); the new entry
//! (i, j) then looks up disc i's row for the id of j. A rebuild that does not re-sort keeps every
//! index, so a pair stays under the same disc and its entry is found in that disc's previous row
//! by the partner's index ([`Row::direct`]), with no table. Entries whose ξ is zero (no contact,
//! or a contact with no tangential displacement, which behaves identically) are not carried, so
//! ended contacts are pruned at every rebuild.

use crate::neighbor::{ListChunk, CHUNK};

/// The contacts (ξ ≠ 0) of the previous list, in the previous array order, each under both of
/// its discs (CSR by previous index). Scratch of the rebuild: no allocation once warm.
#[derive(Clone, Debug, Default)]
pub struct OldContacts {
    /// `start[i]..start[i + 1]` are the contacts of previous disc i (`n + 1` entries).
    start: Vec<u32>,
    /// Stable id of the partner.
    id: Vec<u32>,
    /// ξ of the contact [m].
    xi: Vec<f64>,
    /// The contacts once each: (disc, partner, ξ).
    pairs: Vec<(u32, u32, f64)>,
}

/// One disc's previous contacts: partners by key (stable id from [`OldContacts::of`], array
/// index from [`Row::direct`]) and their ξ.
#[derive(Clone, Copy, Debug)]
pub struct Row<'a> {
    key: &'a [u32],
    xi: &'a [f64],
}

impl<'a> Row<'a> {
    /// The previous entries of disc `i` in `old` (a half list in the current array order, so
    /// keyed by the partner's index), when the indices did not change.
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

impl OldContacts {
    /// Gather the contacts of `old` (a half list over `n` discs; `old_ids` their stable ids, in
    /// the same order). An empty `old` (the first build) gives no contacts.
    pub fn gather(&mut self, old: &[ListChunk], old_ids: &[u32], n: usize) {
        // The contacts, once each, as (disc, partner, ξ).
        self.pairs.clear();
        for (c, chunk) in old.iter().enumerate() {
            for k in 0..chunk.start.len().saturating_sub(1) {
                let i = (c * CHUNK + k) as u32;
                let (a, b) = (chunk.start[k] as usize, chunk.start[k + 1] as usize);
                for (&j, &xi) in chunk.nbr[a..b].iter().zip(&chunk.xi[a..b]) {
                    if xi != 0.0 {
                        self.pairs.push((i, j, xi));
                    }
                }
            }
        }
        // Count into start[i + 2], prefix-sum so start[i + 1] is row i's beginning, fill using
        // start[i + 1] as the cursor: afterwards start[i]..start[i + 1] is row i.
        self.start.clear();
        self.start.resize(n + 2, 0);
        for &(i, j, _) in &self.pairs {
            self.start[i as usize + 2] += 1;
            self.start[j as usize + 2] += 1;
        }
        for i in 2..n + 2 {
            self.start[i] += self.start[i - 1];
        }
        let total = self.start[n + 1] as usize;
        self.id.clear();
        self.id.resize(total, 0);
        self.xi.clear();
        self.xi.resize(total, 0.0);
        for &(i, j, xi) in &self.pairs {
            for (a, b) in [(i as usize, j as usize), (j as usize, i as usize)] {
                let s = self.start[a + 1] as usize;
                self.id[s] = old_ids[b];
                self.xi[s] = xi;
                self.start[a + 1] += 1;
            }
        }
        self.start.truncate(n + 1);
    }

    /// The previous contacts of previous disc `old_i` (none when out of range).
    #[inline]
    pub fn of(&self, old_i: usize) -> Row<'_> {
        match (self.start.get(old_i), self.start.get(old_i + 1)) {
            (Some(&a), Some(&b)) => Row {
                key: &self.id[a as usize..b as usize],
                xi: &self.xi[a as usize..b as usize],
            },
            _ => Row { key: &[], xi: &[] },
        }
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        (self.start.capacity() + self.id.capacity()) * 4
            + self.xi.capacity() * 8
            + self.pairs.capacity() * 16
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
        let ids = [10, 11, 12];
        let mut t = OldContacts::default();
        t.gather(std::slice::from_ref(&chunk), &ids, 3);
        assert_eq!(t.of(0).get(12), 0.5);
        assert_eq!(t.of(2).get(10), 0.5);
        assert_eq!(t.of(1).get(12), -0.25);
        assert_eq!(t.of(2).get(11), -0.25);
        assert_eq!(t.of(0).get(11), 0.0);
        assert_eq!(t.of(1).get(10), 0.0);
        assert_eq!(t.of(3).get(10), 0.0);
        // Indices unchanged: the old rows themselves, by index.
        let old = [chunk];
        assert_eq!(Row::direct(&old, 0).get(2), 0.5);
        assert_eq!(Row::direct(&old, 0).get(1), 0.0);
        assert_eq!(Row::direct(&old, 1).get(2), -0.25);
        assert_eq!(Row::direct(&old, 2).get(0), 0.0);
        assert_eq!(Row::direct(&old, 7).get(0), 0.0);
        // The first build: nothing carried.
        t.gather(&[], &ids, 3);
        assert_eq!(t.of(2).get(10), 0.0);
    }
}
