//! The candidate scans of a rebuild: which discs go into each disc's list.
//!
//! Discs come in three classes, fixed at the rebuild (see [`super::NeighborList::rebuild`]):
//! - *frozen* (free flight above the frontier): no entries, in no one's entries;
//! - *mobile* (moving relative to the disturbed sand faster than a fraction of the free stream,
//!   or just below the local top of the disturbed sand: the free stream below the frontier and
//!   the shock): listed with every non-frozen disc within D + s_m (the mobile skin);
//! - *quiet* (the rest, mostly the compacted sand): listed with quiet discs within D + s.
//!
//! So pair (i, j) is listed iff its distance is below D + s_m when either disc is mobile and
//! below D + s when both are quiet: the same rule seen from i and from j, so keeping only the
//! partners j > i of each disc lists every such pair exactly once (a half list). Mobile discs
//! scan ±2 cells (a cell is at least D + s, and s_m ≤ D + 2s); quiet discs scan ±1 cell for
//! quiet partners and ±2 cells of a second grid that holds only the mobile discs, for mobile
//! partners. With no mobile disc this is exactly the one-class scan.

use super::{min_image, Grid, ListChunk, NeighborList, CHUNK};
use crate::contact::history;
use crate::particles::Particles;
use crate::team::{self, Cuts, Each};

/// Class of a disc in the cell-ordered scratch (quiet < mobile < frozen, so "accept up to
/// class c" is one comparison).
pub(super) const QUIET: u8 = 0;
pub(super) const MOBILE: u8 = 1;
pub(super) const FROZEN: u8 = 2;

/// The mobile discs binned on the rows `row_lo..=row_hi` of the main grid, in cell order.
#[derive(Clone, Debug, Default)]
pub(super) struct MobileGrid {
    /// Run start of each cell of the rows, relative to `row_lo · nx` (one more entry than cells).
    pub start: Vec<u32>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Store index of each mobile disc.
    pub idx: Vec<u32>,
    /// All `MOBILE`, so the scan can share the class test with the main grid.
    pub class: Vec<u8>,
    /// Cell of each mobile disc (scratch of the binning).
    pub cell: Vec<u32>,
    pub row_lo: usize,
    pub row_hi: usize,
}

impl MobileGrid {
    pub(super) fn heap_bytes(&self) -> usize {
        (self.start.capacity() + self.idx.capacity() + self.cell.capacity()) * 4
            + (self.x.capacity() + self.y.capacity()) * 8
            + self.class.capacity()
    }

    fn is_empty(&self) -> bool {
        self.idx.is_empty()
    }

    /// Bin the mobile discs, given in cell order with their cells (nondecreasing).
    fn finish(&mut self, nx: usize) {
        self.start.clear();
        let (Some(&first), Some(&last)) = (self.cell.first(), self.cell.last()) else {
            return;
        };
        self.row_lo = first as usize / nx;
        self.row_hi = last as usize / nx;
        let base = self.row_lo * nx;
        let ncell = (self.row_hi - self.row_lo + 1) * nx;
        self.start.resize(ncell + 1, 0);
        for &c in &self.cell {
            self.start[c as usize - base + 1] += 1;
        }
        for c in 0..ncell {
            self.start[c + 1] += self.start[c];
        }
    }
}

/// Inclusive column ranges covering columns cx − r ..= cx + r once each (wrapped when periodic).
fn col_runs(cx: usize, r: usize, nx: usize, periodic: bool) -> ([(usize, usize); 5], usize) {
    let mut runs = [(0, 0); 5];
    if !periodic {
        runs[0] = (cx.saturating_sub(r), (cx + r).min(nx - 1));
        (runs, 1)
    } else if cx >= r && cx + r < nx {
        runs[0] = (cx - r, cx + r);
        (runs, 1)
    } else if nx > 2 * r {
        for (k, dx) in (-(r as i64)..=r as i64).enumerate() {
            let c = (cx as i64 + dx).rem_euclid(nx as i64) as usize;
            runs[k] = (c, c);
        }
        (runs, 2 * r + 1)
    } else {
        runs[0] = (0, nx - 1);
        (runs, 1)
    }
}

/// Cell-ordered candidate arrays and how a slot maps to a store index.
struct Source<'a> {
    x: &'a [f64],
    y: &'a [f64],
    class: &'a [u8],
    /// Slot → store index (`None`: the identity, after a re-sort).
    map: Option<&'a [u32]>,
}

impl NeighborList {
    /// Copy the reference positions and classes of discs `lo..n` into cell order for the
    /// candidate scans and bin the mobile discs. After a re-sort (always full) the store itself
    /// is in cell order; `perm` (kept for the history carry) then maps new indices to old ones,
    /// and the cell run of slot k is disc k.
    pub(super) fn gather_cells(&mut self, p: &Particles, lo: usize, n: usize, sorted: bool) {
        self.xs.clear();
        self.ys.clear();
        self.cls.clear();
        let class = |i: usize| {
            if p.frozen[i] {
                FROZEN
            } else if p.mobile[i] {
                MOBILE
            } else {
                QUIET
            }
        };
        if sorted {
            self.xs.extend_from_slice(&p.x_ref[..n]);
            self.ys.extend_from_slice(&p.y_ref[..n]);
            self.cls.extend((0..n).map(class));
        } else {
            self.xs
                .extend(self.perm.iter().map(|&i| p.x_ref[i as usize]));
            self.ys
                .extend(self.perm.iter().map(|&i| p.y_ref[i as usize]));
            self.cls
                .extend(self.perm.iter().map(|&i| class(i as usize)));
        }
        let m = &mut self.mobile_grid;
        m.x.clear();
        m.y.clear();
        m.idx.clear();
        m.cell.clear();
        for (k, &c) in self.cls.iter().enumerate() {
            if c == MOBILE {
                let j = if sorted { k } else { self.perm[k] as usize };
                m.idx.push(j as u32);
                m.x.push(self.xs[k]);
                m.y.push(self.ys[k]);
                m.cell.push(self.cell_of[self.perm[k] as usize - lo]);
            }
        }
        m.class.clear();
        m.class.resize(m.idx.len(), MOBILE);
        m.finish(self.grid.nx);
        self.mobile = m.idx.len();
    }

    /// Lists for discs `lo..n` (by their reference positions); discs from `n` to `n_local` get
    /// empty ones, the rows of the chunks below `lo` (a multiple of [`CHUNK`]) are kept.
    pub(super) fn build_lists(
        &mut self,
        p: &Particles,
        lo: usize,
        n: usize,
        sorted: bool,
        skin_m: f64,
        cuts: &Cuts,
    ) {
        let n_all = p.n_local;
        let nchunks = n_all.div_ceil(CHUNK);
        std::mem::swap(&mut self.chunks, &mut self.spare);
        self.chunks.resize_with(nchunks, ListChunk::default);
        let kept = lo / CHUNK;
        for (new, old) in self.chunks[..kept].iter_mut().zip(&mut self.spare[..kept]) {
            std::mem::swap(new, old);
        }
        let g: Grid = self.grid;
        let cut2 = self.cutoff() * self.cutoff();
        let cutm = self.diameter + skin_m;
        let cutm2 = cutm * cutm;
        let cell_start = &self.cell_start;
        // After a re-sort, the previous contacts by stable id under both their discs; else each
        // disc's previous row, by index (see `contact/history.rs`).
        if sorted {
            self.old_contacts.gather(&self.spare, &self.old_ids, n_all);
        }
        let old_contacts = &self.old_contacts;
        let old_list = &self.spare;
        let perm = sorted.then_some(&self.perm[..]);
        let old_index = |i: usize| perm.map_or(i, |p| p[i] as usize);
        let (x, y, id, frozen, mobile) = (&p.x_ref, &p.y_ref, &p.id, &p.frozen, &p.mobile);
        let main = Source {
            x: &self.xs,
            y: &self.ys,
            class: &self.cls,
            map: if sorted { None } else { Some(&self.perm) },
        };
        let mg = &self.mobile_grid;
        let mob = Source {
            x: &mg.x,
            y: &mg.y,
            class: &mg.class,
            map: Some(&mg.idx),
        };
        let cell_of = &self.cell_of;
        let periodic = g.period.is_some();
        let period = g.period.unwrap_or(f64::INFINITY);
        // Rows of the main grid that have cell runs (see `bin`).
        let rows = (0, (cell_start.len() - 1) / g.nx - 1);
        // Each chunk's rows by the member that takes the chunk in the step's loops (its home
        // run of the cuts, less the kept chunks), so the lists are built where they are read.
        let homes = super::prep::homes_from(cuts, kept, nchunks);
        team::run_homed(Each::new(&mut self.chunks[kept..]), homes, |c, chunk| {
            let c = kept + c;
            let lo = c * CHUNK;
            let hi = (lo + CHUNK).min(n_all);
            chunk.start.clear();
            chunk.nbr.clear();
            chunk.row.clear();
            chunk.xi.clear();
            if lo >= n {
                // All in the tail: no entries.
                chunk.start.resize(hi - lo + 1, 0);
                chunk.reach = 0;
                return;
            }
            chunk.start.push(0);
            for i in lo..hi {
                if i >= n || frozen[i] {
                    chunk.start.push(chunk.nbr.len() as u32);
                    continue;
                }
                let (xi, yi) = (x[i], y[i]);
                let old_i = old_index(i);
                // The cell binned for this disc (indexed by its index at binning time).
                let cell = cell_of[old_i - kept * CHUNK] as usize;
                let (cx, cy) = (cell % g.nx, cell / g.nx);
                let contacts = if sorted {
                    old_contacts.of(old_i)
                } else {
                    history::Row::direct(old_list, i)
                };
                // Candidates of slots a..b of `src` closer than sqrt(cut2) and of class at
                // most `max_class`, in blocks of BLOCK: the distance test writes each
                // candidate's slot and advances the count by the test's outcome (no branch to
                // mispredict on the ~1 in 3 that pass), then the hits are listed in slot
                // order, so the list is the same as a branchy scan's.
                let scan = |src: &Source,
                            a: usize,
                            b: usize,
                            cut2: f64,
                            max_class: u8,
                            chunk: &mut ListChunk| {
                    const BLOCK: usize = 32;
                    let mut hits = [0u32; BLOCK];
                    let (xr, yr, cr) = (&src.x[a..b], &src.y[a..b], &src.class[a..b]);
                    for base in (0..xr.len()).step_by(BLOCK) {
                        let end = (base + BLOCK).min(xr.len());
                        let mut cnt = 0usize;
                        for ((k, (&xk, &yk)), &ck) in (base..end)
                            .zip(xr[base..end].iter().zip(&yr[base..end]))
                            .zip(&cr[base..end])
                        {
                            // An infinite period leaves ddx as it is.
                            let ddx = min_image(xk - xi, period);
                            let ddy = yk - yi;
                            let hit = (ddx * ddx + ddy * ddy < cut2) & (ck <= max_class);
                            hits[cnt % BLOCK] = (a + k) as u32;
                            cnt += hit as usize;
                        }
                        for &k in &hits[..cnt] {
                            let j = src.map.map_or(k as usize, |m| m[k as usize] as usize);
                            if j <= i {
                                continue;
                            }
                            chunk.nbr.push(j as u32);
                            chunk.row.push((i - lo) as u8);
                            let key = if sorted { id[j] } else { j as u32 };
                            chunk.xi.push(contacts.get(key));
                        }
                    }
                };
                // Rows cy − r ..= cy + r within rows lo..=hi of a grid whose cell runs are
                // `starts` (relative to row `lo`).
                let scan_grid = |src: &Source,
                                 starts: &[u32],
                                 (row_lo, row_hi): (usize, usize),
                                 r: usize,
                                 cut2: f64,
                                 max_class: u8,
                                 chunk: &mut ListChunk| {
                    let (runs, nruns) = col_runs(cx, r, g.nx, periodic);
                    let (r0, r1) = (cy.saturating_sub(r).max(row_lo), (cy + r).min(row_hi));
                    // Within a cell the slots hold increasing store indices (the binning's
                    // counting sort is stable, and a re-sort lays the store out in that
                    // order), so a cell whose last disc is not above i holds no partner of
                    // i's half list, nor do the slots of a cell up to i: those are skipped
                    // (the rows below i's, and the cells to its left, mostly), which lists
                    // exactly what the whole run would.
                    let index = |k: usize| src.map.map_or(k, |m| m[k] as usize);
                    for row in r0..=r1 {
                        let base = (row - row_lo) * g.nx;
                        for &(c0, c1) in &runs[..nruns] {
                            let b = starts[base + c1 + 1] as usize;
                            let Some(c) = (c0..=c1).find(|&c| {
                                let (s, e) = (starts[base + c], starts[base + c + 1]);
                                e > s && index(e as usize - 1) > i
                            }) else {
                                continue;
                            };
                            let mut a = starts[base + c] as usize;
                            while index(a) <= i {
                                a += 1;
                            }
                            scan(src, a, b, cut2, max_class, chunk);
                        }
                    }
                };
                if mobile[i] {
                    scan_grid(&main, cell_start, rows, 2, cutm2, MOBILE, chunk);
                } else {
                    scan_grid(&main, cell_start, rows, 1, cut2, QUIET, chunk);
                    if !mg.is_empty() && cy + 2 >= mg.row_lo && cy <= mg.row_hi + 2 {
                        let rows = (mg.row_lo, mg.row_hi);
                        scan_grid(&mob, &mg.start, rows, 2, cutm2, MOBILE, chunk);
                    }
                }
                chunk.start.push(chunk.nbr.len() as u32);
            }
            chunk.measure_reach(c);
        });
    }
}

#[cfg(test)]
mod tests {
    use super::col_runs;

    fn cols(cx: usize, r: usize, nx: usize, periodic: bool) -> Vec<usize> {
        let (runs, n) = col_runs(cx, r, nx, periodic);
        runs[..n].iter().flat_map(|&(a, b)| a..=b).collect()
    }

    #[test]
    fn column_runs_cover_each_column_once() {
        assert_eq!(cols(0, 2, 10, false), vec![0, 1, 2]);
        assert_eq!(cols(9, 2, 10, false), vec![7, 8, 9]);
        assert_eq!(cols(5, 2, 10, true), vec![3, 4, 5, 6, 7]);
        assert_eq!(cols(0, 2, 10, true), vec![8, 9, 0, 1, 2]);
        assert_eq!(cols(0, 1, 3, true), vec![2, 0, 1]);
        let mut four = cols(1, 2, 4, true);
        four.sort();
        assert_eq!(four, vec![0, 1, 2, 3]);
    }
}
