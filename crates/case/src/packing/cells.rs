//! Cell list for the packing generator: a grid of cells, each with a doubly linked list of the
//! discs whose centre lies in it. Lengths in D, positions relative to the region's corner.

/// Marks "no disc".
pub(super) const NONE: u32 = u32::MAX;
/// Smallest cell side, in D: above the contact distance, with a margin for rounding in the
/// cell index (positions are at most 10⁶ D, so the index rounds by far less than 1e-6).
const MIN_SIDE: f64 = 1.0 + 1e-6;
/// Cells are numbered in square tiles of `TILE × TILE` cells (tiles row by row, cells row by
/// row within a tile), so that cells close in x or y are close in memory.
const TILE_BITS: u32 = 3;
const TILE: usize = 1 << TILE_BITS;

pub(super) struct Cells {
    /// Cells along x and y.
    pub n: [usize; 2],
    /// Cell sides along x and y (each at least [`MIN_SIDE`]).
    pub side: [f64; 2],
    inv_side: [f64; 2],
    /// Tiles along x.
    tiles_x: usize,
    head: Vec<u32>,
    next: Vec<u32>,
    prev: Vec<u32>,
    cell_of: Vec<u32>,
}

impl Cells {
    /// Cells over a region of lengths `len`; along a periodic axis the cells tile the period.
    /// Cells hold about half a disc each on average, and there are at most 4N + 16 of them.
    pub fn new(pos: &[[f64; 2]], len: [f64; 2], periodic: [bool; 2]) -> Self {
        let count = pos.len().max(1);
        let area_per_disc = len[0].max(1.0) * len[1].max(1.0) / count as f64;
        let mut side = (0.5 * area_per_disc).sqrt().max(MIN_SIDE);
        let along = |axis: usize, side: f64| {
            let cells = len[axis] / side;
            let cells = if periodic[axis] {
                cells.floor()
            } else {
                cells.ceil()
            };
            (cells as usize).max(1)
        };
        let n = loop {
            let n = [along(0, side), along(1, side)];
            if n[0].saturating_mul(n[1]) <= 4 * count + 16 {
                break n;
            }
            side *= 2.0;
        };
        let side_of = |axis: usize| {
            if periodic[axis] {
                len[axis] / n[axis] as f64
            } else {
                side
            }
        };
        let side = [side_of(0), side_of(1)];
        let tiles_x = n[0].div_ceil(TILE);
        let mut cells = Cells {
            n,
            side,
            inv_side: [1.0 / side[0], 1.0 / side[1]],
            tiles_x,
            head: vec![NONE; tiles_x * n[1].div_ceil(TILE) * TILE * TILE],
            next: vec![NONE; pos.len()],
            prev: vec![NONE; pos.len()],
            cell_of: vec![0; pos.len()],
        };
        cells.fill(pos);
        cells
    }

    fn fill(&mut self, pos: &[[f64; 2]]) {
        for (i, &p) in pos.iter().enumerate() {
            let c = self.index(self.coords(p));
            self.insert(i, c);
        }
    }

    /// Renumber the discs in cell order (so that discs close in space are close in memory),
    /// permuting `pos` and `disp` alike, and rebuild the lists.
    pub fn renumber(&mut self, pos: &mut [[f64; 2]], disp: &mut [[f64; 2]]) {
        // Counting sort by cell, stable.
        let mut start = vec![0u32; self.head.len() + 1];
        for &c in &self.cell_of {
            start[c as usize + 1] += 1;
        }
        for c in 0..self.head.len() {
            start[c + 1] += start[c];
        }
        let mut order = vec![0u32; pos.len()];
        for (i, &c) in self.cell_of.iter().enumerate() {
            order[start[c as usize] as usize] = i as u32;
            start[c as usize] += 1;
        }
        let old_pos = pos.to_vec();
        let old_disp = disp.to_vec();
        for (k, &i) in order.iter().enumerate() {
            pos[k] = old_pos[i as usize];
            disp[k] = old_disp[i as usize];
        }
        self.head.fill(NONE);
        self.fill(pos);
    }

    /// Cell column and row of a point (clamped to the grid).
    #[inline]
    pub fn coords(&self, p: [f64; 2]) -> [usize; 2] {
        [
            ((p[0] * self.inv_side[0]) as usize).min(self.n[0] - 1),
            ((p[1] * self.inv_side[1]) as usize).min(self.n[1] - 1),
        ]
    }

    /// Number of cell `c` (column, row); see [`TILE_BITS`].
    #[inline]
    pub fn index(&self, c: [usize; 2]) -> usize {
        let tile = (c[1] >> TILE_BITS) * self.tiles_x + (c[0] >> TILE_BITS);
        (tile << (2 * TILE_BITS)) | ((c[1] & (TILE - 1)) << TILE_BITS) | (c[0] & (TILE - 1))
    }

    /// First disc of cell `c` ([`NONE`] if empty).
    #[inline]
    pub fn first(&self, c: usize) -> u32 {
        self.head[c]
    }

    /// The disc after `i` in its cell ([`NONE`] at the end).
    #[inline]
    pub fn next(&self, i: usize) -> u32 {
        self.next[i]
    }

    /// Record that disc `i` is now at `p`.
    #[inline]
    pub fn moved(&mut self, i: usize, p: [f64; 2]) {
        let c = self.index(self.coords(p));
        if c != self.cell_of[i] as usize {
            self.remove(i);
            self.insert(i, c);
        }
    }

    #[inline]
    fn insert(&mut self, i: usize, c: usize) {
        let h = self.head[c];
        self.next[i] = h;
        self.prev[i] = NONE;
        if h != NONE {
            self.prev[h as usize] = i as u32;
        }
        self.head[c] = i as u32;
        self.cell_of[i] = c as u32;
    }

    #[inline]
    fn remove(&mut self, i: usize) {
        let (p, n) = (self.prev[i], self.next[i]);
        if p != NONE {
            self.next[p as usize] = n;
        } else {
            self.head[self.cell_of[i] as usize] = n;
        }
        if n != NONE {
            self.prev[n as usize] = p;
        }
    }
}

/// The distinct cells `c − 1, c, c + 1` along an axis of `n` cells: wrapped when periodic,
/// cut at the ends otherwise. Returns the cells and how many of them are valid.
#[inline]
pub(super) fn around(c: usize, n: usize, periodic: bool) -> ([usize; 3], usize) {
    if periodic {
        match n {
            1 => ([0; 3], 1),
            2 => ([0, 1, 0], 2),
            _ => {
                let below = if c == 0 { n - 1 } else { c - 1 };
                let above = if c + 1 == n { 0 } else { c + 1 };
                ([below, c, above], 3)
            }
        }
    } else {
        let lo = c.saturating_sub(1);
        let hi = (c + 1).min(n - 1);
        ([lo, lo + 1, lo + 2], hi - lo + 1)
    }
}

/// The distinct cells `c, c + 1, c + 2` along a periodic axis of `n` cells.
#[inline]
pub(super) fn ahead(c: usize, n: usize) -> ([usize; 3], usize) {
    let step = |k: usize| if k >= n { k - n } else { k };
    match n {
        1 => ([0; 3], 1),
        2 => ([c, 1 - c, 0], 2),
        _ => ([c, step(c + 1), step(c + 2)], 3),
    }
}

/// `x` wrapped into [0, len) (for |x| < 2·len).
#[inline]
pub(super) fn wrap(x: f64, len: f64) -> f64 {
    let x = if x < 0.0 {
        x + len
    } else if x >= len {
        x - len
    } else {
        x
    };
    // −tiny + len can round to len.
    if x >= len || x < 0.0 {
        0.0
    } else {
        x
    }
}
