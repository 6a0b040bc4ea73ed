//! Cell grid and Verlet neighbour list with two skins.
//!
//! At each rebuild the discs are binned on a uniform grid of cells no smaller than the list
//! cutoff D + skin, re-sorted by cell (so neighbours sit close in memory), and a *half* list is
//! built: every pair within the cutoff appears once, under its lower array index. Each entry
//! carries the pair's tangential history ξ. The force pass evaluates each pair once and gives
//! both discs their share (Newton's third law); it stays parallel and deterministic by colouring
//! the chunks of discs (see [`crate::pairs`]), which needs to know how many chunks ahead a
//! chunk's entries reach ([`ListChunk::reach`]).
//!
//! Pairs of *quiet* discs (the compacted sand) are listed within D + s, pairs with a *mobile*
//! disc (the free stream and the shock, which close gaps at up to v0) within D + s_m, s_m > s
//! (`build.rs`). The list is valid while the displacements since the rebuild spread by less than
//! s among the quiet discs and by less than s_m among all of them (and likewise against the
//! planes; `step.rs`), so no pair closer than D can be missing. The quiet discs far outnumber the
//! mobile ones, so the lists stay nearly as short as with one skin s while the rebuilds come
//! as rarely as with s_m.
//!
//! Pairs are listed by the discs' *reference* positions (`x_ref`, from which the displacements
//! of the staleness tests are measured); a full rebuild sets every reference to the current
//! position. The rebuilds set off by the mobile discs, at the top of the disturbed sand, are
//! mostly *partial* (`partial.rs`): the rows of the still sand below keep their entries and
//! their discs their references, and only a band at the top of the cell-ordered store is
//! re-binned and re-listed.

mod build;
mod partial;
mod prep;
mod scan;

pub use partial::{Span, PARTIAL_MOVED};

use crate::error::DemError;
use crate::math::Vec2;
use crate::particles::{Particles, PermuteScratch};

/// Discs per chunk of the parallel loops. Fixed (never derived from the thread count), so the
/// work decomposition and every reduction order are the same on any number of threads.
pub const CHUNK: usize = 256;

/// The particle store is re-sorted by cell at the first rebuild and every `SORT_EVERY`-th after
/// it; the rebuilds between only bin (discs move less than a skin per rebuild, so the store stays
/// nearly cell-ordered, and re-sorting every time cost more than it saved: see the commit log).
pub const SORT_EVERY: u64 = 16;

/// Default [`NeighborList::mobile_depth`] in D. Tuned on case B1 and paper-a's first 6,000
/// steps (0 / 3 / 6 / 10 D: B1 1354 / 1291 / 1130 / 1111 rebuilds, 107.0k / 107.0k / 107.1k /
/// 108.7k list entries; paper-a 676 / – / 474 / – rebuilds, 219k / – / 220k / – entries).
/// Measured from the top of the disturbed sand *near* each disc (within `mobile_depth` across),
/// not the column's single highest disc: paper-a's first 20,000 steps take 1522 rebuilds
/// instead of 1644 (those from the quiet box 24 instead of 1169) at 321.0k instead of 320.0k
/// entries; B1 1111 instead of 1118.
pub const MOBILE_DEPTH: f64 = 6.0;

/// How the discs move at a rebuild, for telling mobile discs from quiet ones.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Reference velocity (the disturbed sand's mean) [m/s].
    pub reference: Vec2,
    /// Velocity of the free stream [m/s].
    pub free: Vec2,
    /// Floor of the disturbed sand's top [m]: the target's contact plane (+∞: no disc is mobile
    /// by its depth). Every non-frozen disc within [`NeighborList::mobile_depth`] below the top
    /// of the disturbed sand near it (the highest disturbed disc within `mobile_depth` across,
    /// or this floor) is mobile.
    pub floor: f64,
}

/// Default [`NeighborList::mobile_speed`]: a disc is mobile at a rebuild when it moves relative
/// to the disturbed sand faster than this fraction of the free stream's relative speed. Tuned on
/// case B1 (0.05 / 0.1 / 0.2: 1165 / 1354 / 1774 rebuilds, 130k / 107k / 104k list entries).
pub const MOBILE_SPEED: f64 = 0.1;

/// The neighbour entries of one chunk of consecutive discs (CSR layout, half list: disc i lists
/// only neighbours j > i).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ListChunk {
    /// `start[k]..start[k+1]` are the entries of the chunk's k-th disc.
    pub start: Vec<u32>,
    /// Array index of the neighbour, above the disc's own.
    pub nbr: Vec<u32>,
    /// Each entry's row: entry e belongs to the chunk's `row[e]`-th disc, the k with
    /// `start[k] <= e < start[k+1]` (kept with `nbr`, see [`ListChunk::set_rows`]), so that the
    /// vector pair pass loads its discs' indices as it loads the partners'.
    pub row: Vec<u8>,
    /// Tangential history ξ of the pair [m]; 0 when not in contact.
    pub xi: Vec<f64>,
    /// How many chunks ahead the entries reach: chunk c's neighbours all lie in chunks
    /// c ..= c + reach (kept by whoever writes `nbr`; see [`ListChunk::measure_reach`]).
    pub reach: u32,
}

// A row fits the byte of [`ListChunk::row`].
const _: () = assert!(CHUNK <= 256);

impl ListChunk {
    /// Set [`ListChunk::row`] from `start`.
    pub fn set_rows(&mut self) {
        self.row.clear();
        for (k, w) in self.start.windows(2).enumerate() {
            let len = w[1].saturating_sub(w[0]) as usize;
            self.row.extend(std::iter::repeat_n(k as u8, len));
        }
    }

    /// Set [`ListChunk::reach`] from the entries, for the chunk at position `c`.
    pub fn measure_reach(&mut self, c: usize) {
        let top = self.nbr.iter().max().map_or(0, |&j| j as usize / CHUNK);
        self.reach = top.saturating_sub(c) as u32;
    }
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
    /// Skin added to the contact distance D [m] for pairs of quiet discs.
    pub skin: f64,
    /// Skin for pairs with a mobile disc [m] (`skin ≤ skin_mobile ≤ D + 2·skin`; equal to `skin`:
    /// one class, the plain Verlet list). See [`NeighborList::mobile_skin`].
    pub skin_mobile: f64,
    /// A disc is mobile at a rebuild when its speed relative to the reference velocity given to
    /// [`NeighborList::rebuild`] exceeds this fraction of the free stream's relative speed
    /// (default [`MOBILE_SPEED`]). Any value gives correct lists: the
    /// staleness tests measure actual displacements; this only decides which discs get the
    /// longer reach.
    pub mobile_speed: f64,
    /// Mobile discs at the last rebuild.
    pub mobile: usize,
    /// Depth below the top of the disturbed sand within which every non-frozen disc is mobile,
    /// whatever its speed [m] (default [`MOBILE_DEPTH`] D): the sand just behind the shock
    /// front is agitated, and discs slow at a rebuild there pick up speed before the next.
    pub mobile_depth: f64,
    /// Disc diameter D [m].
    pub diameter: f64,
    /// Per-chunk entries, current.
    pub chunks: Vec<ListChunk>,
    /// Grid of the last rebuild.
    pub grid: Grid,
    /// Number of rebuilds so far.
    pub builds: u64,
    /// Of [`NeighborList::builds`], how many were partial (see [`Span`]).
    pub partial_builds: u64,
    /// Sum over rebuilds of the discs whose rows were rebuilt.
    pub rebuilt_rows: u64,
    /// Discs frozen in free flight at the last rebuild.
    pub frozen: usize,
    spare: Vec<ListChunk>,
    cell_start: Vec<u32>,
    cell_of: Vec<u32>,
    /// Cell-ordered disc indices (the counting sort's output).
    perm: Vec<u32>,
    /// Reference positions in cell order (`xs[k]` is disc `perm[k]`'s x), x as NaN where the
    /// disc is frozen (`xs`) or not quiet (`xq`), for the scans (see `build::Source`).
    xs: Vec<f64>,
    xq: Vec<f64>,
    ys: Vec<f64>,
    /// Classes in cell order (`build::QUIET`, `MOBILE`, `FROZEN`).
    cls: Vec<u8>,
    mobile_grid: build::MobileGrid,
    /// Per cell column: top of the disturbed sand, and the height above which discs are mobile.
    col_top: Vec<f64>,
    col_above: Vec<f64>,
    permute: PermuteScratch,
}

impl NeighborList {
    /// An empty list for discs of diameter `diameter` [m] with skin `skin` [m] for quiet pairs
    /// and `skin_mobile` [m] for pairs with a mobile disc.
    pub fn new(diameter: f64, skin: f64, skin_mobile: f64) -> Result<Self, DemError> {
        if !(skin.is_finite() && skin > 0.0 && skin <= 2.0 * diameter) {
            return Err(DemError::BadParameter {
                name: "neighbor skin",
                value: skin / diameter,
                allowed: "(0, 2] diameters",
            });
        }
        if !(skin_mobile >= skin && skin_mobile <= diameter + 2.0 * skin) {
            return Err(DemError::BadParameter {
                name: "mobile neighbor skin",
                value: skin_mobile / diameter,
                allowed: "from the skin to one diameter plus twice the skin",
            });
        }
        Ok(NeighborList {
            skin,
            skin_mobile,
            mobile_speed: MOBILE_SPEED,
            mobile_depth: MOBILE_DEPTH * diameter,
            diameter,
            ..Default::default()
        })
    }

    /// The skin of pairs with a mobile disc for lateral period `period` [m]: `skin_mobile`, or
    /// `skin` (no disc is mobile) when the column is too narrow for the longer reach to find
    /// each pair under one image only.
    pub fn mobile_skin(&self, period: Option<f64>) -> f64 {
        let longer = self.skin_mobile > self.skin
            && period.is_none_or(|w| w > 2.0 * (self.diameter + self.skin_mobile));
        if longer {
            self.skin_mobile
        } else {
            self.skin
        }
    }

    /// List cutoff D + skin [m].
    pub fn cutoff(&self) -> f64 {
        self.diameter + self.skin
    }

    /// Re-bin (and at every [`SORT_EVERY`]-th rebuild re-sort the particles by cell) and rebuild
    /// the list, carrying each pair's tangential history across (through the re-sort's
    /// permutation, see `contact/history.rs`). `period` is the lateral period for periodic
    /// sides (positions are wrapped into [0, period) first).
    /// Untouched discs above `frozen_above` [m] are frozen: they get no entries and appear in no
    /// one's entries. The other discs are mobile when their velocity differs from the
    /// reference by more than [`NeighborList::mobile_speed`] times |free − reference|, or when
    /// they lie within [`NeighborList::mobile_depth`] below the local top of the disturbed sand
    /// (see [`Motion::floor`]), else quiet (see `build.rs`).
    /// Only discs `0..limit` are looked at, binned and (at a re-sort, see
    /// [`NeighborList::sorts_next`]) permuted; the rest (the tail, see `tail.rs`) must be frozen
    /// already and stays so, in place. `span` says which rows to rebuild (a partial rebuild, see
    /// [`Span`] and [`NeighborList::partial_span`]; a re-sort is always full). Pairs are listed
    /// by the discs' reference positions, which the rebuild sets to the current ones from
    /// `span.reset_from` on. Each chunk's rows are built by the member of the team whose home
    /// run of `cuts` holds the chunk (see `crate::team`; the lists do not depend on it), its
    /// distance tests run with `kernel`'s instructions (nor do they depend on that).
    #[allow(clippy::too_many_arguments)]
    pub fn rebuild(
        &mut self,
        p: &mut Particles,
        period: Option<f64>,
        frozen_above: f64,
        limit: usize,
        motion: Motion,
        span: Span,
        cuts: &crate::team::Cuts,
        kernel: crate::simd::Kernel,
    ) -> Result<(), DemError> {
        let n_all = p.n_local;
        let n = limit.min(n_all);
        let sorted = self.sorts_next();
        let span = if self.can_keep_rows(n_all) {
            span
        } else {
            Span::FULL
        };
        let (lo, r0) = (span.rows_from.min(n), span.reset_from.min(n));
        debug_assert!(lo.is_multiple_of(CHUNK) && lo <= r0);
        // Binned (and listed) by the reference positions; the reset discs' are their current
        // ones. The grid spans every disc from `lo`, tail included, so that the cells and hence
        // every list are exactly those of a rebuild that looks at all of them.
        let bounds = prep::reset_and_bound(p, (lo, r0, n), period, cuts);
        self.grid = self.make_grid(p.n_local - lo, bounds, period)?;
        self.bin(p, lo, n, cuts);
        let skin_m = self.mobile_skin(period);
        let longer = skin_m > self.skin;
        // Only with the longer skin can a disc be mobile.
        self.agitated_above(p, lo, n, if longer { motion.floor } else { f64::INFINITY });
        if sorted {
            // The tail keeps its places (it is in cell order from an earlier re-sort).
            p.permute(&self.perm, &mut self.permute, cuts);
        }
        // The kept discs keep their flags (none is frozen when the span comes from
        // `partial_span`; counted all the same).
        let mut frozen = n_all - n + p.frozen[..r0].iter().filter(|&&f| f).count();
        let thr = self.mobile_speed * (motion.free - motion.reference).norm();
        let thr2 = if longer { thr * thr } else { f64::INFINITY };
        let nx = self.grid.nx;
        let (perm, cell_of, col_above) = (&self.perm, &self.cell_of, &self.col_above);
        // The depth rule's height for disc i, by the cell binned for it (`cell_of` is indexed
        // by the index at binning, less `lo`).
        let above = |i: usize| {
            let old_i = if sorted { perm[i] as usize } else { i };
            col_above[cell_of[old_i - lo] as usize % nx]
        };
        let classes = prep::Classes {
            frozen_above,
            reference: motion.reference,
            thr2,
            above: &above,
        };
        frozen += prep::classify(p, (r0, n), &classes, cuts);
        self.frozen = frozen;
        self.gather_cells(p, lo, n, sorted);
        self.build_lists(p, lo, n, sorted, skin_m, cuts, kernel);
        self.builds += 1;
        self.partial_builds += !span.is_full() as u64;
        self.rebuilt_rows += (n - lo) as u64;
        Ok(())
    }

    /// Per cell column of the grid, the height above which every non-frozen disc is mobile by
    /// its depth: the top of the disturbed discs (of `0..n`) in the columns within
    /// `mobile_depth` across (wrapped when periodic), or `floor`, less `mobile_depth`. Local,
    /// so that a rough front across a wide column does not leave its low parts quiet. Called
    /// after `bin`, before any re-sort.
    fn agitated_above(&mut self, p: &Particles, lo: usize, n: usize, floor: f64) {
        let g = self.grid;
        self.col_above.clear();
        if floor == f64::INFINITY {
            // No disc can be mobile by its depth (one skin, or a test without a target).
            self.col_above.resize(g.nx, f64::INFINITY);
            return;
        }
        self.col_top.clear();
        self.col_top.resize(g.nx, floor);
        for i in lo..n {
            if !p.untouched[i] {
                let cx = self.cell_of[i - lo] as usize % g.nx;
                self.col_top[cx] = self.col_top[cx].max(p.y_ref[i]);
            }
        }
        let k = ((self.mobile_depth / g.cw).ceil() as usize).min(g.nx);
        for c in 0..g.nx {
            let mut top = floor;
            for d in c as i64 - k as i64..=(c + k) as i64 {
                let d = if g.period.is_some() {
                    d.rem_euclid(g.nx as i64)
                } else if d < 0 || d >= g.nx as i64 {
                    continue;
                } else {
                    d
                };
                top = top.max(self.col_top[d as usize]);
            }
            self.col_above.push(top - self.mobile_depth);
        }
    }

    /// Whether the next rebuild re-sorts the store by cell (the first and every
    /// [`SORT_EVERY`]-th).
    pub fn sorts_next(&self) -> bool {
        self.builds.is_multiple_of(SORT_EVERY)
    }

    /// The grid over `bounds` [x_min, x_max, y_min, y_max] [m] of `count` discs (the reference
    /// positions of discs `lo..n` and the current ones of the tail, see
    /// `prep::reset_and_bound`).
    fn make_grid(
        &self,
        count: usize,
        bounds: [f64; 4],
        period: Option<f64>,
    ) -> Result<Grid, DemError> {
        let [mut xmin, mut xmax, mut ymin, mut ymax] = bounds;
        if count == 0 {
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
        let max_cells = (4 * count).max(64) as f64;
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
        }
        // Periodic: span_x is the period (at least 3 cells, so above the cutoff), from x1 = 0.
        Ok(Grid {
            x0: if period.is_some() { 0.0 } else { xmin },
            y0: ymin,
            cw: span_x / nx as f64,
            ch: span_y / ny as f64,
            nx,
            ny,
            period,
        })
    }

    /// Counting sort of discs `lo..n` by the cell of their reference position (stable, so
    /// deterministic): `perm` lists them in cell order, `cell_start` where each cell's run
    /// begins, `cell_of[i − lo]` disc i's cell.
    fn bin(&mut self, p: &Particles, lo: usize, n: usize, cuts: &crate::team::Cuts) {
        let g = self.grid;
        self.cell_of.clear();
        self.cell_of.resize(n - lo, 0);
        let (xr, yr) = (&p.x_ref[..], &p.y_ref[..]);
        // The cells by the team, each member its chunks; the highest cell with them.
        let top = crate::team::run_homed_fold(
            crate::team::Strided::chunks(&mut self.cell_of, CHUNK),
            prep::homes_from(cuts, lo / CHUNK, n.div_ceil(CHUNK)),
            || 0u32,
            |top, c, cells| {
                let base = lo + c * CHUNK;
                for (k, cell) in cells.iter_mut().enumerate() {
                    let (cx, cy) = g.cell_xy(xr[base + k], yr[base + k]);
                    *cell = (cy * g.nx + cx) as u32;
                    *top = (*top).max(*cell);
                }
            },
            u32::max,
        );
        // Only the rows up to two above the highest binned disc can be read by the list build
        // (the grid also spans the tail, which is not binned).
        let top_row = top as usize / g.nx;
        let ncell = ((top_row + 3) * g.nx).min(g.nx * g.ny);
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.perm.clear();
        self.perm.resize(n - lo, 0);
        // Fill using cell_start as running cursors, then restore it.
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.cell_start[c as usize];
            self.perm[*slot as usize] = (lo + i) as u32;
            *slot += 1;
        }
        for c in (1..=ncell).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
    }

    /// Number of list entries (pairs, each listed once).
    pub fn entries(&self) -> usize {
        self.chunks.iter().map(|c| c.nbr.len()).sum()
    }

    /// Heap bytes held by the list and its scratch buffers.
    pub fn heap_bytes(&self) -> usize {
        let lists = |v: &Vec<ListChunk>| -> usize {
            v.iter()
                .map(|c| {
                    c.start.capacity() * 4
                        + c.nbr.capacity() * 4
                        + c.row.capacity()
                        + c.xi.capacity() * 8
                })
                .sum()
        };
        lists(&self.chunks)
            + lists(&self.spare)
            + (self.cell_start.capacity() + self.cell_of.capacity() + self.perm.capacity()) * 4
            + (self.xs.capacity() + self.xq.capacity() + self.ys.capacity()) * 8
            + self.cls.capacity()
            + self.mobile_grid.heap_bytes()
            + (self.col_top.capacity() + self.col_above.capacity()) * 8
    }

    /// The largest [`ListChunk::reach`] of the current list.
    pub fn reach(&self) -> usize {
        self.chunks
            .iter()
            .map(|c| c.reach as usize)
            .max()
            .unwrap_or(0)
    }

    /// The entry of pair (i, j) (array indices, either order) as (chunk, entry), if listed.
    pub fn entry(&self, i: usize, j: usize) -> Option<(usize, usize)> {
        let (a, b) = (i.min(j), i.max(j));
        let c = a / CHUNK;
        let chunk = self.chunks.get(c)?;
        let k = a % CHUNK;
        let mut range = *chunk.start.get(k)? as usize..*chunk.start.get(k + 1)? as usize;
        range.find(|&e| chunk.nbr[e] as usize == b).map(|e| (c, e))
    }

    /// Tangential history ξ of pair (i, j) [m] (array indices, either order); `None` when the
    /// pair is not listed.
    pub fn history(&self, i: usize, j: usize) -> Option<f64> {
        self.entry(i, j).map(|(c, e)| self.chunks[c].xi[e])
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

/// [`min_image`] over a lane type: the same comparisons and operations, lane by lane, so the
/// same bits as the scalar function in every lane.
///
/// # Safety
/// The processor runs `L`'s instructions.
#[inline(always)]
pub(crate) unsafe fn min_image_lanes<L: crate::simd::Lanes>(d: L, w: f64) -> L {
    // SAFETY: the caller's contract.
    unsafe {
        let wv = L::splat(w);
        let above = d.gt(L::splat(0.5 * w));
        let below = d.lt(L::splat(-0.5 * w));
        L::select(above, d - wv, L::select(below, d + wv, d))
    }
}
