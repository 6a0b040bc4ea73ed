//! The start lattice of the packing generator. Lengths in D, positions relative to the corner
//! of the region open to disc centres, which has lengths `len` (x, y).

use rand::RngExt;
use rand_pcg::Pcg64;

/// Staggered lattice: row j at y = len_y·(j + 1/2)/ny, its sites at
/// x = len_x·(i + 1/4)/nx in even rows and len_x·(i + 3/4)/nx in odd rows.
pub(super) struct Lattice {
    pub nx: usize,
    pub ny: usize,
    /// Site spacing along a row.
    pub dx: f64,
    /// Row spacing.
    pub dy: f64,
    /// Nearest-neighbour distance (minimum image along periodic axes).
    pub spacing: f64,
}

impl Lattice {
    /// The lattice of at least `count` sites with the largest nearest-neighbour distance.
    pub fn choose(count: usize, len: [f64; 2], periodic: [bool; 2]) -> Self {
        // Rows of more than len_x sites have a spacing below 1; nx = 1 is always a candidate.
        let nx_max = (len[0].ceil() as usize).clamp(1, count);
        let mut best = Lattice::new(1, count, len, periodic);
        for nx in 1..=nx_max {
            let ny = count.div_ceil(nx);
            // Along a periodic y an odd number of rows puts two rows of the same offset across
            // the seam; one more row (and more empty sites) may space them better.
            let more = usize::from(periodic[1] && ny % 2 == 1);
            for rows in ny..=ny + more {
                let candidate = Lattice::new(nx, rows, len, periodic);
                if candidate.spacing > best.spacing {
                    best = candidate;
                }
            }
        }
        best
    }

    fn new(nx: usize, ny: usize, len: [f64; 2], periodic: [bool; 2]) -> Self {
        let dx = len[0] / nx as f64;
        let dy = len[1] / ny as f64;
        let mut spacing = f64::INFINITY;
        if nx >= 2 {
            spacing = spacing.min(dx);
        }
        if ny >= 2 {
            spacing = spacing.min(dy.hypot(0.5 * dx));
            if periodic[1] && ny % 2 == 1 {
                spacing = spacing.min(dy);
            }
        }
        if ny >= 3 {
            spacing = spacing.min(2.0 * dy);
        }
        Lattice {
            nx,
            ny,
            dx,
            dy,
            spacing,
        }
    }

    /// `count` of the `nx·ny` sites, row by row, the empty ones chosen at random.
    pub fn sites(&self, count: usize, len: [f64; 2], rng: &mut Pcg64) -> Vec<[f64; 2]> {
        let total = self.nx * self.ny;
        let empty = marked(total, total - count, rng);
        let mut pos = Vec::with_capacity(count);
        for j in 0..self.ny {
            let y = len[1] * (j as f64 + 0.5) / self.ny as f64;
            let offset = if j % 2 == 0 { 0.25 } else { 0.75 };
            for i in 0..self.nx {
                if !empty[j * self.nx + i] {
                    pos.push([len[0] * (i as f64 + offset) / self.nx as f64, y]);
                }
            }
        }
        pos
    }
}

/// `total` flags, exactly `k` of them set, at positions drawn uniformly at random.
fn marked(total: usize, k: usize, rng: &mut Pcg64) -> Vec<bool> {
    // Rejection sampling of the smaller set: each draw succeeds with probability >= 1/2.
    let invert = 2 * k > total;
    let mut flags = vec![invert; total];
    let mut left = if invert { total - k } else { k };
    while left > 0 {
        let s = rng.random_range(0..total as u64) as usize;
        if flags[s] == invert {
            flags[s] = !invert;
            left -= 1;
        }
    }
    flags
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// Smallest pair distance, by brute force, minimum image along periodic axes.
    fn min_distance(pos: &[[f64; 2]], len: [f64; 2], periodic: [bool; 2]) -> f64 {
        let mut best = f64::INFINITY;
        for (i, p) in pos.iter().enumerate() {
            for q in &pos[i + 1..] {
                let mut d = [p[0] - q[0], p[1] - q[1]];
                for a in 0..2 {
                    if periodic[a] {
                        d[a] -= len[a] * (d[a] / len[a]).round();
                    }
                }
                best = best.min(d[0].hypot(d[1]));
            }
        }
        best
    }

    #[test]
    fn spacing_never_overstates_the_nearest_neighbour_distance() {
        let mut rng = Pcg64::seed_from_u64(1);
        let cases = [
            (50, [9.0, 9.0], [false, false]),
            (50, [9.0, 9.0], [true, true]),
            (37, [7.3, 11.1], [true, true]),
            (61, [12.0, 5.0], [true, true]),
            (12, [0.0, 20.0], [false, false]),
            (30, [3.0, 40.0], [false, true]),
            (20, [15.0, 0.0], [false, false]),
            (9, [2.5, 2.5], [true, true]),
        ];
        for (count, len, periodic) in cases {
            let lattice = Lattice::choose(count, len, periodic);
            let pos = lattice.sites(count, len, &mut rng);
            assert_eq!(pos.len(), count);
            for p in &pos {
                for a in 0..2 {
                    assert!(p[a] >= 0.0 && p[a] <= len[a], "{p:?} outside {len:?}");
                    assert!(!periodic[a] || p[a] < len[a]);
                }
            }
            let d = min_distance(&pos, len, periodic);
            assert!(
                d >= lattice.spacing - 1e-12,
                "{count} sites in {len:?} {periodic:?}: spacing {} but pairs at {d}",
                lattice.spacing
            );
        }
    }
}
