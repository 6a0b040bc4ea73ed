//! One chunk's rows of a rebuild: each disc's candidate scans (see `build.rs` for the rule),
//! written once over a lane type ([`crate::simd`]) so that the distance test runs several
//! candidates at a time; the lists are the same whichever instructions ran.
//!
//! A scan reads a row of cells as one run of the cell-ordered arrays, in blocks of [`BLOCK`]
//! candidates. For a block, the distance test writes the slots of the candidates within the
//! cutoff, in slot order, a vector at a time (a compressed store, no branch per candidate);
//! then the hits above the disc's own index are listed in that order, with their history.
//! A candidate of a class the scan does not take has a NaN x in its source
//! ([`super::build::Source`]), so its distance test fails as the class test would.

use super::build::{col_runs, MobileGrid, Source};
use super::{min_image, min_image_lanes, Grid, ListChunk, CHUNK};
use crate::contact::history::Previous;
use crate::particles::Particles;
use crate::simd::{Isa, Kernel, Lanes};

/// Candidates per block of the distance test (a multiple of every lane count).
const BLOCK: usize = 32;

/// What the scans of a rebuild read, shared by every chunk.
pub(super) struct Ctx<'a> {
    pub g: Grid,
    /// Squared cutoffs [m²]: quiet pairs, pairs with a mobile disc.
    pub cut2: f64,
    pub cutm2: f64,
    /// Cell runs of the main grid, and the rows that have them.
    pub cell_start: &'a [u32],
    pub rows: (usize, usize),
    /// The previous list, in the previous array order (see [`Previous`]).
    pub old_list: &'a [ListChunk],
    /// New index → old index after a re-sort.
    pub perm: Option<&'a [u32]>,
    pub p: &'a Particles,
    /// The main grid with every non-frozen disc, with the quiet ones only, and the mobile grid.
    pub live: Source<'a>,
    pub quiet: Source<'a>,
    pub mobile: Source<'a>,
    pub mg: &'a MobileGrid,
    /// The cell binned for each disc, by its index at binning less `kept · CHUNK`.
    pub cell_of: &'a [u32],
    /// Chunks kept from the last build, and the discs listed (the rest are in the tail).
    pub kept: usize,
    pub n: usize,
}

/// Chunk `c`'s rows with `kernel`'s instructions.
#[inline(always)]
pub(super) fn chunk_with(kernel: Kernel, ctx: &Ctx, c: usize, chunk: &mut ListChunk) {
    // A `Kernel` of an instruction set exists only where the processor runs it
    // (`Kernel::new` checks), which is the vector code's one requirement.
    match kernel.isa() {
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 | Isa::Avx512 => {
            // SAFETY: the kernel proves AVX2 (AVX-512F processors have it too).
            unsafe { isa::avx2(ctx, c, chunk) }
        }
        #[cfg(target_arch = "aarch64")]
        Isa::Neon => {
            // SAFETY: the kernel proves NEON.
            unsafe { isa::neon(ctx, c, chunk) }
        }
        _ => {
            // SAFETY: the scalar lane type needs no instructions beyond the baseline.
            unsafe { chunk_rows::<f64>(ctx, c, chunk) }
        }
    }
}

/// Chunk `c`'s rows over lane type `L`.
///
/// # Safety
/// The processor runs `L`'s instructions.
#[inline(always)]
unsafe fn chunk_rows<L: Lanes>(ctx: &Ctx, c: usize, chunk: &mut ListChunk) {
    let n_all = ctx.p.n_local;
    let lo = c * CHUNK;
    let hi = (lo + CHUNK).min(n_all);
    chunk.start.clear();
    chunk.nbr.clear();
    chunk.row.clear();
    chunk.xi.clear();
    if lo >= ctx.n {
        // All in the tail: no entries.
        chunk.start.resize(hi - lo + 1, 0);
        chunk.reach = 0;
        return;
    }
    chunk.start.push(0);
    for i in lo..hi {
        if i < ctx.n && !ctx.p.frozen[i] {
            // SAFETY: the caller's contract.
            unsafe { disc_row::<L>(ctx, i, lo, chunk) };
        }
        chunk.start.push(chunk.nbr.len() as u32);
    }
    chunk.measure_reach(c);
}

/// Disc `i`'s entries (of the chunk starting at `lo`), appended to `chunk`.
///
/// # Safety
/// The processor runs `L`'s instructions.
#[inline(always)]
unsafe fn disc_row<L: Lanes>(ctx: &Ctx, i: usize, lo: usize, chunk: &mut ListChunk) {
    let g = ctx.g;
    let old_i = ctx.perm.map_or(i, |p| p[i] as usize);
    // The cell binned for this disc (indexed by its index at binning time).
    let cell = ctx.cell_of[old_i - ctx.kept * CHUNK] as usize;
    let (cx, cy) = (cell % g.nx, cell / g.nx);
    let disc = Disc {
        i,
        lo,
        at: (ctx.p.x_ref[i], ctx.p.y_ref[i]),
        cell: (cx, cy),
        contacts: Previous::of(ctx.old_list, ctx.perm, i),
    };
    let periodic = g.period.is_some();
    let main = (ctx.cell_start, ctx.rows);
    // SAFETY: the caller's contract (L's instructions), for each scan.
    unsafe {
        if ctx.p.mobile[i] {
            scan_grid::<L>(&disc, &ctx.live, main, (2, ctx.cutm2), (g, periodic), chunk);
        } else {
            scan_grid::<L>(&disc, &ctx.quiet, main, (1, ctx.cut2), (g, periodic), chunk);
            let mg = ctx.mg;
            if !mg.is_empty() && cy + 2 >= mg.row_lo && cy <= mg.row_hi + 2 {
                let rows = (mg.start.as_slice(), (mg.row_lo, mg.row_hi));
                scan_grid::<L>(
                    &disc,
                    &ctx.mobile,
                    rows,
                    (2, ctx.cutm2),
                    (g, periodic),
                    chunk,
                );
            }
        }
    }
}

/// The disc whose row is being listed.
struct Disc<'a> {
    i: usize,
    /// The chunk's first disc.
    lo: usize,
    /// Reference position [m] and cell.
    at: (f64, f64),
    cell: (usize, usize),
    /// Its previous contacts.
    contacts: Previous<'a>,
}

/// Rows cy − r ..= cy + r, within rows `row_lo..=row_hi`, of a grid whose cell runs are
/// `starts` (relative to row `row_lo`), scanned for partners within √cut2.
///
/// # Safety
/// The processor runs `L`'s instructions.
#[inline(always)]
unsafe fn scan_grid<L: Lanes>(
    d: &Disc,
    src: &Source,
    (starts, (row_lo, row_hi)): (&[u32], (usize, usize)),
    (r, cut2): (usize, f64),
    (g, periodic): (Grid, bool),
    chunk: &mut ListChunk,
) {
    let (cx, cy) = d.cell;
    let i = d.i;
    let (runs, nruns) = col_runs(cx, r, g.nx, periodic);
    let (r0, r1) = (cy.saturating_sub(r).max(row_lo), (cy + r).min(row_hi));
    // Within a cell the slots hold increasing store indices (the binning's counting sort is
    // stable, and a re-sort lays the store out in that order), so a cell whose last disc is
    // not above i holds no partner of i's half list, nor do the slots of a cell up to i: those
    // are skipped (the rows below i's, and the cells to its left, mostly), which lists exactly
    // what the whole run would.
    let index = |k: usize| src.map.map_or(k, |m| m[k] as usize);
    for row in r0..=r1 {
        let base = (row - row_lo) * g.nx;
        for &(c0, c1) in &runs[..nruns] {
            let b = starts[base + c1 + 1] as usize;
            // The first cell of the run holding a disc above i (a plain loop: the iterator's
            // `find` was not inlined).
            let mut c = c0;
            while c <= c1 {
                let (s, e) = (starts[base + c], starts[base + c + 1]);
                if e > s && index(e as usize - 1) > i {
                    break;
                }
                c += 1;
            }
            if c > c1 {
                continue;
            }
            let mut a = starts[base + c] as usize;
            while index(a) <= i {
                a += 1;
            }
            // SAFETY: the caller's contract.
            unsafe { scan::<L>(d, src, (a, b), cut2, g.period, chunk) };
        }
    }
}

/// Slots `a..b` of `src` closer than √cut2 to the disc, listed above its own index with their
/// history, in slot order.
///
/// # Safety
/// The processor runs `L`'s instructions.
#[inline(always)]
unsafe fn scan<L: Lanes>(
    d: &Disc,
    src: &Source,
    (a, b): (usize, usize),
    cut2: f64,
    period: Option<f64>,
    chunk: &mut ListChunk,
) {
    let mut hits = [0i32; BLOCK];
    let (xr, yr) = (&src.x[a..b], &src.y[a..b]);
    for from in (0..xr.len()).step_by(BLOCK) {
        let end = (from + BLOCK).min(xr.len());
        let (xs, ys) = (&xr[from..end], &yr[from..end]);
        let first = (a + from) as i32;
        // SAFETY: the caller's contract; xs and ys hold the same number of slots, at most
        // BLOCK.
        let cnt = unsafe { block_hits::<L>(xs, ys, d.at, cut2, period, first, &mut hits) };
        for &k in &hits[..cnt] {
            let j = src.map.map_or(k as usize, |m| m[k as usize] as usize);
            if j <= d.i {
                continue;
            }
            chunk.nbr.push(j as u32);
            chunk.row.push((d.i - d.lo) as u8);
            chunk.xi.push(d.contacts.xi(j));
        }
    }
}

/// The distance test of slots `first..` (x `xs`, y `ys`, at most [`BLOCK`]) against the disc
/// at `(xi, yi)`: the slots within √cut2 written to `hits` in order, their number returned.
/// The whole vectors over `L`, the rest one at a time; the same test, operation for operation,
/// as the scalar code (an infinite or absent period leaves dx as it is).
///
/// # Safety
/// The processor runs `L`'s instructions, and `xs.len() == ys.len() <= BLOCK`.
#[inline(always)]
unsafe fn block_hits<L: Lanes>(
    xs: &[f64],
    ys: &[f64],
    (xi, yi): (f64, f64),
    cut2: f64,
    period: Option<f64>,
    first: i32,
    hits: &mut [i32; BLOCK],
) -> usize {
    let m = xs.len();
    debug_assert!(m == ys.len() && m <= BLOCK);
    let whole = m - m % L::N;
    let mut cnt = 0usize;
    // SAFETY: the vectors read slots v..v + N ≤ whole ≤ m of both slices; a compressed store
    // writes N values at cnt ≤ v (no more hits than slots before v), so below v + N ≤ BLOCK.
    unsafe {
        let (px, py) = (L::splat(xi), L::splat(yi));
        let cut = L::splat(cut2);
        for v in (0..whole).step_by(L::N) {
            let mut dx = L::load(xs.as_ptr().add(v)) - px;
            if let Some(w) = period {
                dx = min_image_lanes(dx, w);
            }
            let dy = L::load(ys.as_ptr().add(v)) - py;
            let hit = (dx * dx + dy * dy).lt(cut);
            L::compress_idx(L::iota(first + v as i32), hit, hits.as_mut_ptr().add(cnt));
            cnt += L::bits(hit).count_ones() as usize;
        }
    }
    let period = period.unwrap_or(f64::INFINITY);
    for k in whole..m {
        let dx = min_image(xs[k] - xi, period);
        let dy = ys[k] - yi;
        hits[cnt] = first + k as i32;
        cnt += (dx * dx + dy * dy < cut2) as usize;
    }
    cnt
}

/// The chunk's rows for each lane type, compiled with its instructions enabled.
mod isa {
    use super::*;

    macro_rules! instance {
        ($name:ident, $lanes:ty, $feature:literal) => {
            /// [`super::chunk_rows`] over this lane type.
            ///
            /// # Safety
            /// The processor runs the instructions of the lane type.
            #[target_feature(enable = $feature)]
            pub(super) unsafe fn $name(ctx: &Ctx, c: usize, chunk: &mut ListChunk) {
                // SAFETY: the caller's contract.
                unsafe { chunk_rows::<$lanes>(ctx, c, chunk) }
            }
        };
    }
    #[cfg(target_arch = "x86_64")]
    instance!(avx2, crate::simd::avx2::F64x4, "avx2");
    #[cfg(target_arch = "aarch64")]
    instance!(neon, crate::simd::neon::F64x2, "neon");
}
