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

use super::{scan, Grid, ListChunk, NeighborList, CHUNK};
use crate::particles::Particles;
use crate::simd::Kernel;
use crate::team::{self, Cuts, Each};

/// Class of a disc in the cell-ordered scratch, from which the scans' sources are made.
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
    /// Cell of each mobile disc (scratch of the binning).
    pub cell: Vec<u32>,
    pub row_lo: usize,
    pub row_hi: usize,
}

impl MobileGrid {
    pub(super) fn heap_bytes(&self) -> usize {
        (self.start.capacity() + self.idx.capacity() + self.cell.capacity()) * 4
            + (self.x.capacity() + self.y.capacity()) * 8
    }

    pub(super) fn is_empty(&self) -> bool {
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
pub(super) fn col_runs(
    cx: usize,
    r: usize,
    nx: usize,
    periodic: bool,
) -> ([(usize, usize); 5], usize) {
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
pub(super) struct Source<'a> {
    /// x of each slot, NaN where the slot's disc is of a class the scan does not take (its
    /// distance test then fails, as the class test would).
    pub x: &'a [f64],
    pub y: &'a [f64],
    /// Slot → store index (`None`: the identity, after a re-sort).
    pub map: Option<&'a [u32]>,
}

impl NeighborList {
    /// Copy the reference positions and classes of discs `lo..n` into cell order for the
    /// candidate scans and bin the mobile discs. After a re-sort (always full) the store itself
    /// is in cell order; `perm` (kept for the history carry) then maps new indices to old ones,
    /// and the cell run of slot k is disc k. `xs` holds NaN for the frozen discs, `xq` for all
    /// but the quiet ones (see [`Source::x`]).
    pub(super) fn gather_cells(&mut self, p: &Particles, lo: usize, n: usize, sorted: bool) {
        self.xs.clear();
        self.xq.clear();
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
            self.ys.extend_from_slice(&p.y_ref[..n]);
            self.cls.extend((0..n).map(class));
        } else {
            self.ys
                .extend(self.perm.iter().map(|&i| p.y_ref[i as usize]));
            self.cls
                .extend(self.perm.iter().map(|&i| class(i as usize)));
        }
        let x_of = |k: usize| p.x_ref[if sorted { k } else { self.perm[k] as usize }];
        for (k, &c) in self.cls.iter().enumerate() {
            let x = x_of(k);
            self.xs.push(if c == FROZEN { f64::NAN } else { x });
            self.xq.push(if c == QUIET { x } else { f64::NAN });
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
        m.finish(self.grid.nx);
        self.mobile = m.idx.len();
    }

    /// Lists for discs `lo..n` (by their reference positions); discs from `n` to `n_local` get
    /// empty ones, the rows of the chunks below `lo` (a multiple of [`CHUNK`]) are kept. The
    /// candidate tests run with `kernel`'s instructions (the lists do not depend on it).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn build_lists(
        &mut self,
        p: &Particles,
        lo: usize,
        n: usize,
        sorted: bool,
        skin_m: f64,
        cuts: &Cuts,
        kernel: Kernel,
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
        let cutm = self.diameter + skin_m;
        // Each pair's history from its previous entry, through the re-sort's permutation if
        // the store was re-sorted (see `contact/history.rs`).
        let map = if sorted { None } else { Some(&self.perm[..]) };
        let mg = &self.mobile_grid;
        let ctx = scan::Ctx {
            g,
            cut2: self.cutoff() * self.cutoff(),
            cutm2: cutm * cutm,
            cell_start: &self.cell_start,
            // Rows of the main grid that have cell runs (see `bin`).
            rows: (0, (self.cell_start.len() - 1) / g.nx - 1),
            old_list: &self.spare,
            perm: sorted.then_some(&self.perm[..]),
            p,
            live: Source {
                x: &self.xs,
                y: &self.ys,
                map,
            },
            quiet: Source {
                x: &self.xq,
                y: &self.ys,
                map,
            },
            mobile: Source {
                x: &mg.x,
                y: &mg.y,
                map: Some(&mg.idx),
            },
            mg,
            cell_of: &self.cell_of,
            kept,
            n,
        };
        // Each chunk's rows by the member that takes the chunk in the step's loops (its home
        // run of the cuts, less the kept chunks), so the lists are built where they are read.
        let homes = super::prep::homes_from(cuts, kept, nchunks);
        team::run_homed(Each::new(&mut self.chunks[kept..]), homes, |c, chunk| {
            scan::chunk_with(kernel, &ctx, kept + c, chunk)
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
