//! Cell grid and Verlet neighbour list with a skin.
//!
//! At each rebuild the discs are binned on a uniform grid of cells no smaller than the list
//! cutoff D + skin, re-sorted by cell (so neighbours sit close in memory), and a *full* list is
//! built: every pair within the cutoff appears under both discs. Each entry carries the pair's
//! tangential history ξ; the two copies of a pair evolve bit-for-bit identically because the
//! contact kernel is exactly antisymmetric (see [`crate::contact::ContactModel::force`]), which
//! lets every disc sum its own forces in a fixed order with no write conflicts: the force pass is
//! parallel over fixed chunks of discs and deterministic for any number of threads.
//!
//! The list is valid while no disc has moved more than skin/2 since the rebuild (and the target
//! no more than skin/2), so no pair closer than D can be missing.

use crate::contact::history;
use crate::error::DemError;
use crate::particles::{Particles, PermuteScratch};
use rayon::prelude::*;

/// Discs per chunk of the parallel loops. Fixed (never derived from the thread count), so the
/// work decomposition and every reduction order are the same on any number of threads.
pub const CHUNK: usize = 1024;

/// The particle store is re-sorted by cell at the first rebuild and every `SORT_EVERY`-th after
/// it; the rebuilds between only bin (discs move less than a skin per rebuild, so the store stays
/// nearly cell-ordered, and re-sorting every time cost more than it saved: see the commit log).
pub const SORT_EVERY: u64 = 16;

/// The neighbour entries of one chunk of consecutive discs (CSR layout).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ListChunk {
    /// `start[k]..start[k+1]` are the entries of the chunk's k-th disc.
    pub start: Vec<u32>,
    /// Array index of the neighbour.
    pub nbr: Vec<u32>,
    /// Tangential history ξ of the pair [m]; 0 when not in contact.
    pub xi: Vec<f64>,
}

/// The uniform binning grid of the last rebuild.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Grid {
    /// Lower-left corner [m].
    pub x0: f64,
    /// Lower-left corner [m].
    pub y0: f64,
    /// Cell width [m].
    pub cw: f64,
    /// Cell height [m].
    pub ch: f64,
    /// Cells across.
    pub nx: usize,
    /// Cells along the column.
    pub ny: usize,
    /// Periodic in x1 with this period [m].
    pub period: Option<f64>,
}

impl Grid {
    #[inline(always)]
    fn cell_xy(&self, x: f64, y: f64) -> (usize, usize) {
        // `as` truncates towards zero and saturates (negative and NaN give 0), which equals
        // floor-then-clamp here and avoids a libm call per disc.
        let cx = (((x - self.x0) / self.cw) as usize).min(self.nx - 1);
        let cy = (((y - self.y0) / self.ch) as usize).min(self.ny - 1);
        (cx, cy)
    }
}

/// Verlet list, binning grid and the scratch buffers of rebuilding.
#[derive(Clone, Debug, Default)]
pub struct NeighborList {
    /// Skin added to the contact distance D [m].
    pub skin: f64,
    /// Disc diameter D [m].
    pub diameter: f64,
    /// Per-chunk entries, current.
    pub chunks: Vec<ListChunk>,
    /// Grid of the last rebuild.
    pub grid: Grid,
    /// Number of rebuilds so far.
    pub builds: u64,
    /// Discs frozen in free flight at the last rebuild.
    pub frozen: usize,
    spare: Vec<ListChunk>,
    cell_start: Vec<u32>,
    cell_of: Vec<u32>,
    /// Cell-ordered disc indices (the counting sort's output).
    perm: Vec<u32>,
    /// Positions and frozen flags in cell order (`xs[k]` is disc `perm[k]`'s x).
    xs: Vec<f64>,
    ys: Vec<f64>,
    fs: Vec<bool>,
    old_ids: Vec<u32>,
    permute: PermuteScratch,
}

impl NeighborList {
    /// An empty list for discs of diameter `diameter` [m] with skin `skin` [m].
    pub fn new(diameter: f64, skin: f64) -> Result<Self, DemError> {
        if !(skin.is_finite() && skin > 0.0 && skin <= 2.0 * diameter) {
            return Err(DemError::BadParameter {
                name: "neighbor skin",
                value: skin / diameter,
                allowed: "(0, 2] diameters",
            });
        }
        Ok(NeighborList {
            skin,
            diameter,
            ..Default::default()
        })
    }

    /// List cutoff D + skin [m].
    pub fn cutoff(&self) -> f64 {
        self.diameter + self.skin
    }

    /// Re-bin (and at every [`SORT_EVERY`]-th rebuild re-sort the particles by cell) and rebuild
    /// the list, carrying each pair's tangential history across by stable id. `period` is the
    /// lateral period for periodic sides (positions are wrapped into [0, period) first).
    /// Untouched discs above `frozen_above` [m] are frozen: they get no entries and appear in no
    /// one's entries. Only discs `0..limit` are looked at, binned and (at a re-sort, see
    /// [`NeighborList::sorts_next`]) permuted; the rest (the tail, see `tail.rs`) must be frozen
    /// already and stays so, in place.
    pub fn rebuild(
        &mut self,
        p: &mut Particles,
        period: Option<f64>,
        frozen_above: f64,
        limit: usize,
    ) -> Result<(), DemError> {
        let n_all = p.n_local;
        let n = limit.min(n_all);
        let sorted = self.sorts_next();
        if let Some(w) = period {
            for x in p.x[..n].iter_mut() {
                *x = x.rem_euclid(w);
            }
        }
        // The grid spans every disc, tail included, so that the cells and hence every list are
        // exactly those of a rebuild that looks at all discs.
        self.grid = self.make_grid(p, n_all, period)?;
        self.bin(p, n);
        if sorted {
            self.old_ids.clear();
            self.old_ids.extend_from_slice(&p.id);
            // The tail keeps its places (it is in cell order from an earlier re-sort).
            p.permute(&self.perm, &mut self.permute);
        }
        let mut frozen = n_all - n;
        for i in 0..n {
            let f = p.untouched[i] && p.y[i] > frozen_above;
            p.frozen[i] = f;
            frozen += f as usize;
        }
        self.frozen = frozen;
        self.gather_cells(p, n, sorted);
        self.build_lists(p, n, sorted);
        p.x_ref[..n].copy_from_slice(&p.x[..n]);
        p.y_ref[..n].copy_from_slice(&p.y[..n]);
        self.builds += 1;
        Ok(())
    }

    /// Whether the next rebuild re-sorts the store by cell (the first and every
    /// [`SORT_EVERY`]-th).
    pub fn sorts_next(&self) -> bool {
        self.builds.is_multiple_of(SORT_EVERY)
    }

    fn make_grid(&self, p: &Particles, n: usize, period: Option<f64>) -> Result<Grid, DemError> {
        let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for i in 0..n {
            xmin = xmin.min(p.x[i]);
            xmax = xmax.max(p.x[i]);
            ymin = ymin.min(p.y[i]);
            ymax = ymax.max(p.y[i]);
        }
        if n == 0 {
            (xmin, xmax, ymin, ymax) = (0.0, 0.0, 0.0, 0.0);
        }
        if !(xmin.is_finite() && xmax.is_finite() && ymin.is_finite() && ymax.is_finite()) {
            return Err(DemError::Setup(
                "non-finite particle position at neighbour rebuild".into(),
            ));
        }
        let c = self.cutoff();
        // Cap the number of cells at a few per disc so a stray disc far away cannot blow up
        // memory: cells only grow (still correct, just more candidate pairs).
        let max_cells = (4 * n).max(64) as f64;
        let span_x = period.unwrap_or(xmax - xmin).max(c);
        let span_y = (ymax - ymin).max(c);
        let mut cell = c;
        let count = |cell: f64| (span_x / cell).floor().max(1.0) * (span_y / cell).floor().max(1.0);
        let cells = count(cell);
        if cells > max_cells {
            cell *= (cells / max_cells).sqrt();
        }
        // An elongated extent (one side under a cell) needs more growth than the square root.
        while count(cell) > max_cells {
            cell *= 2.0;
        }
        let nx = ((span_x / cell).floor() as usize).max(1);
        let ny = ((span_y / cell).floor() as usize).max(1);
        if let Some(w) = period {
            if nx < 3 {
                return Err(DemError::Setup(format!(
                    "a periodic column must be at least 3 neighbour cells wide: W = {:.3} D < {:.3} D",
                    w / self.diameter,
                    3.0 * c / self.diameter
                )));
            }
            Ok(Grid {
                x0: 0.0,
                y0: ymin,
                cw: w / nx as f64,
                ch: span_y / ny as f64,
                nx,
                ny,
                period,
            })
        } else {
            Ok(Grid {
                x0: xmin,
                y0: ymin,
                cw: span_x / nx as f64,
                ch: span_y / ny as f64,
                nx,
                ny,
                period,
            })
        }
    }

    /// Counting sort by cell (stable, so deterministic): `perm` lists the discs in cell order,
    /// `cell_start` where each cell's run begins.
    fn bin(&mut self, p: &Particles, n: usize) {
        let g = self.grid;
        self.cell_of.clear();
        self.cell_of.extend((0..n).map(|i| {
            let (cx, cy) = g.cell_xy(p.x[i], p.y[i]);
            (cy * g.nx + cx) as u32
        }));
        // Only the rows up to one above the highest binned disc can be read by the list build
        // (the grid also spans the tail, which is not binned).
        let top_row = self.cell_of.iter().max().map_or(0, |&c| c as usize / g.nx);
        let ncell = ((top_row + 2) * g.nx).min(g.nx * g.ny);
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.perm.clear();
        self.perm.resize(n, 0);
        // Fill using cell_start as running cursors, then restore it.
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.cell_start[c as usize];
            self.perm[*slot as usize] = i as u32;
            *slot += 1;
        }
        for c in (1..=ncell).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
    }

    /// Copy positions and frozen flags into cell order for the candidate scans. After a re-sort
    /// the store itself is in cell order; `perm` (kept for the history carry) then maps new
    /// indices to old ones, and the cell run of slot k is disc k.
    fn gather_cells(&mut self, p: &Particles, n: usize, sorted: bool) {
        self.xs.clear();
        self.ys.clear();
        self.fs.clear();
        if sorted {
            self.xs.extend_from_slice(&p.x[..n]);
            self.ys.extend_from_slice(&p.y[..n]);
            self.fs.extend_from_slice(&p.frozen[..n]);
        } else {
            self.xs.extend(self.perm.iter().map(|&i| p.x[i as usize]));
            self.ys.extend(self.perm.iter().map(|&i| p.y[i as usize]));
            self.fs
                .extend(self.perm.iter().map(|&i| p.frozen[i as usize]));
        }
    }

    /// Lists for discs `0..n`; discs from `n` to `n_local` get empty ones.
    fn build_lists(&mut self, p: &Particles, n: usize, sorted: bool) {
        let n_all = p.n_local;
        let nchunks = n_all.div_ceil(CHUNK);
        std::mem::swap(&mut self.chunks, &mut self.spare);
        self.chunks.resize_with(nchunks, ListChunk::default);
        let g = self.grid;
        let cut2 = self.cutoff() * self.cutoff();
        let cell_start = &self.cell_start;
        // Without a re-sort the indices did not change: old index = new index.
        let carry = history::Carry {
            old: &self.spare,
            old_ids: if sorted { &self.old_ids } else { &p.id },
            perm: if sorted { Some(&self.perm) } else { None },
        };
        let (x, y, id, frozen) = (&p.x, &p.y, &p.id, &p.frozen);
        let (xs, ys, fs) = (&self.xs, &self.ys, &self.fs);
        let members = &self.perm;
        let cell_of = &self.cell_of;
        let period = g.period.unwrap_or(f64::INFINITY);
        self.chunks
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, chunk)| {
                let lo = c * CHUNK;
                let hi = (lo + CHUNK).min(n_all);
                chunk.start.clear();
                chunk.nbr.clear();
                chunk.xi.clear();
                if lo >= n {
                    // All in the tail: no entries.
                    chunk.start.resize(hi - lo + 1, 0);
                    return;
                }
                chunk.start.push(0);
                for i in lo..hi {
                    if i >= n || frozen[i] {
                        chunk.start.push(chunk.nbr.len() as u32);
                        continue;
                    }
                    let (xi, yi) = (x[i], y[i]);
                    let old_i = carry.old_index(i);
                    // The cell binned for this disc (indexed by its index at binning time).
                    let cell = cell_of[old_i] as usize;
                    let (cx, cy) = (cell % g.nx, cell / g.nx);
                    let contacts = carry.contacts_of(old_i);
                    let scan = |a: usize, b: usize, chunk: &mut ListChunk| {
                        // Candidates in blocks of BLOCK: the distance test writes each
                        // candidate's slot and advances the count by the test's outcome (no
                        // branch to mispredict on the ~1 in 3 that pass), then the hits are
                        // listed in slot order, so the list is the same as a branchy scan's.
                        const BLOCK: usize = 32;
                        let mut hits = [0u32; BLOCK];
                        let (xr, yr, fr) = (&xs[a..b], &ys[a..b], &fs[a..b]);
                        for base in (0..xr.len()).step_by(BLOCK) {
                            let end = (base + BLOCK).min(xr.len());
                            let mut cnt = 0usize;
                            for ((k, (&xk, &yk)), &fk) in (base..end)
                                .zip(xr[base..end].iter().zip(&yr[base..end]))
                                .zip(&fr[base..end])
                            {
                                // An infinite period leaves ddx as it is.
                                let ddx = min_image(xk - xi, period);
                                let ddy = yk - yi;
                                let hit = (ddx * ddx + ddy * ddy < cut2) & !fk;
                                hits[cnt % BLOCK] = (a + k) as u32;
                                cnt += hit as usize;
                            }
                            for &k in &hits[..cnt] {
                                let j = if sorted {
                                    k as usize
                                } else {
                                    members[k as usize] as usize
                                };
                                if j == i {
                                    continue;
                                }
                                chunk.nbr.push(j as u32);
                                chunk.xi.push(contacts.get(&carry, old_i, id[j]));
                            }
                        }
                    };
                    for dy in -1i64..=1 {
                        let ny = cy as i64 + dy;
                        if ny < 0 || ny >= g.ny as i64 {
                            continue;
                        }
                        let row = ny as usize * g.nx;
                        if g.period.is_none() || (cx >= 1 && cx + 1 < g.nx) {
                            // The row's three cells are one run of the cell-ordered arrays.
                            let (c0, c1) = (cx.saturating_sub(1), (cx + 1).min(g.nx - 1));
                            scan(
                                cell_start[row + c0] as usize,
                                cell_start[row + c1 + 1] as usize,
                                chunk,
                            );
                        } else {
                            for dx in -1i64..=1 {
                                let nx = (cx as i64 + dx).rem_euclid(g.nx as i64) as usize;
                                scan(
                                    cell_start[row + nx] as usize,
                                    cell_start[row + nx + 1] as usize,
                                    chunk,
                                );
                            }
                        }
                    }
                    chunk.start.push(chunk.nbr.len() as u32);
                }
            });
    }

    /// Number of list entries (each pair counted twice).
    pub fn entries(&self) -> usize {
        self.chunks.iter().map(|c| c.nbr.len()).sum()
    }

    /// Heap bytes held by the list and its scratch buffers.
    pub fn heap_bytes(&self) -> usize {
        let lists = |v: &Vec<ListChunk>| -> usize {
            v.iter()
                .map(|c| c.start.capacity() * 4 + c.nbr.capacity() * 4 + c.xi.capacity() * 8)
                .sum()
        };
        lists(&self.chunks)
            + lists(&self.spare)
            + (self.cell_start.capacity()
                + self.cell_of.capacity()
                + self.perm.capacity()
                + self.old_ids.capacity())
                * 4
            + (self.xs.capacity() + self.ys.capacity()) * 8
            + self.fs.capacity()
    }
}

/// Minimum-image separation for a period `w` [m]; exactly antisymmetric in its argument.
#[inline(always)]
pub fn min_image(d: f64, w: f64) -> f64 {
    if d > 0.5 * w {
        d - w
    } else if d < -0.5 * w {
        d + w
    } else {
        d
    }
}
