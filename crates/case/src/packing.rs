//! Random, spatially uniform, non-touching packings of identical discs in a column.
//!
//! All lengths here are in disc diameters (D = 1); multiply by D to get metres.
//!
//! # Algorithm
//! Disc centres may lie in the region R = [x_lo, x_lo + L_x] × [0.5, H − 0.5], with x_lo = 0.5,
//! L_x = W − 1 between walls and x_lo = 0, L_x = W (period) when periodic; L_y = H − 1.
//! 1. **Start lattice.** The number of discs is N = round(ρ̄·W·H/(π/4)). They are put on a
//!    staggered (hexagonal-like) lattice of `nx` sites per row and about N/nx rows spanning R,
//!    so the start is uniform on every scale above the lattice spacing; `nx` is the one that
//!    maximises the nearest-neighbour distance, and the (fewer than 2·nx) spare sites are left
//!    empty at random.
//! 2. **Relaxation** of hard discs of contact distance 1 + 2·10⁻⁹ D, with a cell list (O(N)
//!    per round). Each axis of R at least [`PERIODIC_MIN_LEN`] long (and x when the column is
//!    periodic) is made periodic while relaxing: then there is no layering at the walls or the
//!    target, the density is uniform right up to them, and no two discs are closer in the
//!    column than they were in the periodic region.
//!    - Dense regions (at least [`EVENT_CHAIN_MIN_DENSITY`], both axes periodic): every site
//!      is jittered within half the lattice gap, then event-chain Monte Carlo (Bernard,
//!      Krauth & Wilson, Phys. Rev. E 80, 056704 (2009): straight chains of 16 D along +x
//!      and +y in turn) moves the discs, in rounds of 1 D of chain per disc.
//!    - Otherwise: local Metropolis moves (uniform in a square, rejected on contact or when
//!      leaving R), in rounds of 5 sweeps, the step size steered to 40% acceptance.
//!
//!    Rounds go on until the lattice order parameter ([`lattice_order`]) is at most
//!    [`ORDER_NOISE`]/√N (statistical noise for N random discs), after at least a minimum
//!    number of rounds and at most a maximum (see [`PackingStats`]).
//! 3. **Placement.** The packing is shifted down so that the lowest centre is at y = 0.5
//!    exactly (the disc touches the target plane y = 0), then sorted by (y, x).
//!
//! Random numbers come from `rand_pcg::Pcg64` (PCG XSL RR 128/64, an LCG with 128-bit state)
//! seeded with `Pcg64::seed_from_u64(seed)`; the output depends only on the [`PackingSpec`].

mod cells;
mod event_chain;
mod lattice;
mod metropolis;

use rand::SeedableRng;
use rand_pcg::Pcg64;

use crate::error::CaseError;
use event_chain::EventChain;
use lattice::Lattice;
use metropolis::Metropolis;

/// Highest accepted relative density ρ̄ (area fraction of discs).
pub const MAX_REL_DENSITY: f64 = 0.55;
/// Every pair of output centres is farther apart than 1 + `CONTACT_GAP` (in D).
pub const CONTACT_GAP: f64 = 1e-9;
/// Contact distance while relaxing: above 1 + [`CONTACT_GAP`] by more than the rounding of the
/// final shift (at most about 1e-10 D at y = 10⁶ D).
const SIGMA: f64 = 1.0 + 2e-9;
/// Largest number of discs the generator builds (it needs about 100 bytes per disc while
/// relaxing, 5 GB at the limit).
pub const MAX_DISCS: usize = 50_000_000;
/// Largest width or height accepted, in D.
pub const MAX_EXTENT: f64 = 1e6;
/// An axis of the region at least this long (in D) is made periodic while relaxing.
pub const PERIODIC_MIN_LEN: f64 = 2.5;
/// Event chains relax regions of at least this density (N·π/4 over L_x·L_y); Metropolis moves
/// are faster below it.
pub const EVENT_CHAIN_MIN_DENSITY: f64 = 0.4;
/// Relaxation stops once [`lattice_order`] is at most `ORDER_NOISE / √N`.
pub const ORDER_NOISE: f64 = 4.0;
/// Event-chain rounds: chain length per disc per round (D), fewest and most rounds.
const CHAIN_PER_DISC: f64 = 1.0;
const EVENT_CHAIN_ROUNDS: (usize, usize) = (3, 300);
/// Metropolis rounds (of 5 sweeps): fewest and most.
const METROPOLIS_ROUNDS: (usize, usize) = (4, 100);

/// What bounds the column at x = 0 and x = W.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Lateral {
    /// Rigid walls at x = 0 and x = W: centres lie in [D/2, W − D/2].
    Walls,
    /// Periodic in x with period W: centres lie in [0, W) and distances use the minimum image.
    Periodic,
}

/// What column to pack. Lengths in D.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PackingSpec {
    /// Column width W/D: at least 1 with walls, at least 2 when periodic; at most [`MAX_EXTENT`].
    pub width: f64,
    /// Column height H/D: centres lie in [0.5, H − 0.5]; at least 1, at most [`MAX_EXTENT`].
    pub height: f64,
    /// Relative density ρ̄ (area fraction of discs), in (0, [`MAX_REL_DENSITY`]].
    pub rel_density: f64,
    /// Random seed; equal specs give equal packings.
    pub seed: u64,
    /// Side boundaries.
    pub lateral: Lateral,
}

/// Which relaxation made a packing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relaxation {
    /// Event-chain Monte Carlo (dense regions, both axes periodic).
    EventChain,
    /// Local Metropolis moves.
    Metropolis,
}

/// How a packing was made, for checking that the start lattice is forgotten.
#[derive(Clone, Debug, PartialEq)]
pub struct PackingStats {
    /// Number of discs N.
    pub count: usize,
    /// Start lattice: sites per row.
    pub lattice_nx: usize,
    /// Start lattice: rows.
    pub lattice_ny: usize,
    /// Start lattice: site spacing along a row, D.
    pub lattice_dx: f64,
    /// Start lattice: row spacing, D.
    pub lattice_dy: f64,
    /// Start lattice: nearest-neighbour distance, D.
    pub lattice_spacing: f64,
    /// The relaxation used.
    pub relaxation: Relaxation,
    /// Relaxation rounds done (event chain: 1 D of chain per disc; Metropolis: 5 sweeps).
    pub rounds: usize,
    /// Event chain: lifting events; Metropolis: accepted moves.
    pub moves: u64,
    /// RMS displacement of the discs from their lattice sites, less the mean displacement
    /// (event chains drift the whole packing along +x and +y), D.
    pub rms_displacement: f64,
    /// [`lattice_order`] of the start lattice (1 for a full lattice).
    pub order_initial: f64,
    /// The stop threshold [`ORDER_NOISE`]/√N.
    pub order_limit: f64,
    /// [`lattice_order`] of the output.
    pub order_final: f64,
}

/// The number of discs N = round(ρ̄·W·H/(π/4)) of a spec, after checking the spec.
pub fn disc_count(spec: &PackingSpec) -> Result<usize, CaseError> {
    let min_width = match spec.lateral {
        Lateral::Walls => 1.0,
        Lateral::Periodic => 2.0,
    };
    let bad = |name, value, allowed: String| CaseError::InvalidParameter {
        name,
        value,
        allowed,
    };
    if !(spec.width.is_finite() && spec.width >= min_width && spec.width <= MAX_EXTENT) {
        let why = match spec.lateral {
            Lateral::Walls => "with side walls",
            Lateral::Periodic => "when periodic (so that the minimum image is unique)",
        };
        return Err(bad(
            "width",
            spec.width,
            format!("give a width between {min_width} and {MAX_EXTENT} D {why}"),
        ));
    }
    if !(spec.height.is_finite() && spec.height >= 1.0 && spec.height <= MAX_EXTENT) {
        return Err(bad(
            "height",
            spec.height,
            format!("give a height between 1 and {MAX_EXTENT} D"),
        ));
    }
    if !(spec.rel_density > 0.0 && spec.rel_density <= MAX_REL_DENSITY) {
        return Err(bad(
            "rel_density",
            spec.rel_density,
            format!(
                "give a relative density in (0, {MAX_REL_DENSITY}]: non-touching random \
                 packings are generated up to {MAX_REL_DENSITY}"
            ),
        ));
    }
    let count = (spec.rel_density * spec.width * spec.height / std::f64::consts::FRAC_PI_4).round();
    if count < 1.0 {
        return Err(CaseError::NoDiscs {
            width: spec.width,
            height: spec.height,
            rel_density: spec.rel_density,
        });
    }
    if count > MAX_DISCS as f64 {
        return Err(CaseError::TooManyDiscs {
            count,
            max: MAX_DISCS,
        });
    }
    Ok(count as usize)
}

/// Generate the disc centres of a column (in D), lowest centre at y = 0.5, sorted by (y, x).
///
/// Guarantees: `disc_count(spec)` centres; x in [0.5, W − 0.5] with walls, in [0, W) when
/// periodic; y in [0.5, H − 0.5]; every pair (minimum image when periodic) farther apart than
/// 1 + [`CONTACT_GAP`]. See the module docs for the algorithm.
pub fn generate_column(spec: &PackingSpec) -> Result<Vec<[f64; 2]>, CaseError> {
    generate_column_with_stats(spec).map(|(positions, _)| positions)
}

/// [`generate_column`], also returning how the packing was made.
pub fn generate_column_with_stats(
    spec: &PackingSpec,
) -> Result<(Vec<[f64; 2]>, PackingStats), CaseError> {
    let count = disc_count(spec)?;
    let periodic_x = spec.lateral == Lateral::Periodic;
    let (x_lo, len) = match periodic_x {
        true => (0.0, [spec.width, spec.height - 1.0]),
        false => (0.5, [spec.width - 1.0, spec.height - 1.0]),
    };
    let periodic = [
        periodic_x || len[0] >= PERIODIC_MIN_LEN,
        len[1] >= PERIODIC_MIN_LEN,
    ];
    let relaxation = if len[0] >= PERIODIC_MIN_LEN
        && len[1] >= PERIODIC_MIN_LEN
        && count as f64 * std::f64::consts::FRAC_PI_4 / (len[0] * len[1]) >= EVENT_CHAIN_MIN_DENSITY
    {
        Relaxation::EventChain
    } else {
        Relaxation::Metropolis
    };
    let lattice = Lattice::choose(count, len, periodic);
    if lattice.spacing <= SIGMA {
        return Err(CaseError::PackingInfeasible {
            count,
            width: spec.width,
            height: spec.height,
            spacing: lattice.spacing,
        });
    }
    let mut rng = Pcg64::seed_from_u64(spec.seed);
    let mut pos = lattice.sites(count, len, &mut rng);
    let order = |pos: &[[f64; 2]]| lattice_order(pos, lattice.dx, lattice.dy);
    let order_initial = order(&pos);
    let order_limit = ORDER_NOISE / (count as f64).sqrt();

    let mut disp = vec![[0.0f64; 2]; count];
    let mut relax = match relaxation {
        Relaxation::EventChain => {
            event_chain::jitter(&mut pos, len, 0.4995 * (lattice.spacing - SIGMA), &mut rng);
            Relax::EventChain(EventChain::new(&pos, len, SIGMA))
        }
        Relaxation::Metropolis => {
            Relax::Metropolis(Metropolis::new(&pos, len, periodic, SIGMA, lattice.spacing))
        }
    };
    let (min_rounds, max_rounds) = match relaxation {
        Relaxation::EventChain => EVENT_CHAIN_ROUNDS,
        Relaxation::Metropolis => METROPOLIS_ROUNDS,
    };
    let (mut rounds, mut moves, mut order_now) = (0, 0, order_initial);
    while rounds < max_rounds && (rounds < min_rounds || order_now > order_limit) {
        match &mut relax {
            Relax::EventChain(r) => r.renumber(&mut pos, &mut disp),
            Relax::Metropolis(r) => r.renumber(&mut pos, &mut disp),
        }
        moves += match &mut relax {
            Relax::EventChain(r) => r.round(&mut pos, &mut disp, CHAIN_PER_DISC, &mut rng),
            Relax::Metropolis(r) => r.round(&mut pos, &mut disp, &mut rng),
        };
        rounds += 1;
        if rounds >= min_rounds {
            order_now = order(&pos);
        }
    }
    drop(relax);

    for p in pos.iter_mut() {
        p[0] += x_lo;
        p[1] += 0.5;
    }
    place_on_target(&mut pos);
    let stats = PackingStats {
        count,
        lattice_nx: lattice.nx,
        lattice_ny: lattice.ny,
        lattice_dx: lattice.dx,
        lattice_dy: lattice.dy,
        lattice_spacing: lattice.spacing,
        relaxation,
        rounds,
        moves,
        rms_displacement: rms_about_mean(&disp),
        order_initial,
        order_limit,
        order_final: order(&pos),
    };
    Ok((pos, stats))
}

enum Relax {
    EventChain(EventChain),
    Metropolis(Metropolis),
}

/// RMS of the displacements about their mean.
fn rms_about_mean(disp: &[[f64; 2]]) -> f64 {
    let n = disp.len().max(1) as f64;
    let mean = disp
        .iter()
        .fold([0.0, 0.0], |m, d| [m[0] + d[0] / n, m[1] + d[1] / n]);
    let sq: f64 = disp
        .iter()
        .map(|d| (d[0] - mean[0]).powi(2) + (d[1] - mean[1]).powi(2))
        .sum();
    (sq / n).sqrt()
}

/// Lattice order parameter: max over four Bragg vectors k of the start lattice with site
/// spacing `dx` and row spacing `dy` (in D) of |(1/N) Σ exp(i k·r)|.
///
/// The vectors are k = (0, 2π/dy), (2π/dx, ±π/dy) and (4π/dx, 0); they include the shortest
/// ones of the start lattice whichever way its hexagons are turned. It is 1 on the full
/// start lattice, does not change when the packing is shifted, and falls to about 1/√N for a
/// packing that keeps no memory of the lattice.
pub fn lattice_order(positions: &[[f64; 2]], dx: f64, dy: f64) -> f64 {
    if positions.is_empty() {
        return 0.0;
    }
    let tau = std::f64::consts::TAU;
    let ks = [
        [0.0, tau / dy],
        [tau / dx, 0.5 * tau / dy],
        [tau / dx, -0.5 * tau / dy],
        [2.0 * tau / dx, 0.0],
    ];
    // A lattice of one site per row in a zero-width region (W = 1 D between walls) or of one
    // row in a zero-height one has dx or dy = 0: those vectors do not exist.
    ks.iter()
        .filter(|k| k[0].is_finite() && k[1].is_finite())
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for p in positions {
                let (s, c) = (k[0] * p[0] + k[1] * p[1]).sin_cos();
                re += c;
                im += s;
            }
            re.hypot(im) / positions.len() as f64
        })
        .fold(0.0, f64::max)
}

/// Shift so that the lowest centre is at y = 0.5 exactly, then sort by (y, x).
fn place_on_target(pos: &mut [[f64; 2]]) {
    let Some(lowest) = (0..pos.len()).min_by(|&a, &b| pos[a][1].total_cmp(&pos[b][1])) else {
        return;
    };
    let shift = pos[lowest][1] - 0.5;
    for p in pos.iter_mut() {
        p[1] = (p[1] - shift).max(0.5);
    }
    pos[lowest][1] = 0.5;
    pos.sort_unstable_by(|a, b| a[1].total_cmp(&b[1]).then(a[0].total_cmp(&b[0])));
}
