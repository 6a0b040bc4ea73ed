//! Event-chain Monte Carlo for hard discs in a periodic box (Bernard, Krauth & Wilson,
//! Phys. Rev. E 80, 056704 (2009)): straight chains along +x and +y in turn. Lengths in D,
//! positions in [0, len_x) × [0, len_y).

use rand::RngExt;
use rand_pcg::Pcg64;

use super::cells::{ahead, around, wrap, Cells, NONE};

/// Length of one event chain, in D.
const CHAIN_LENGTH: f64 = 16.0;
/// A chain that lifts this often is cut short (only a closed ring of touching discs around the
/// period could do it).
const MAX_LIFTS: u64 = 100_000;

pub(super) struct EventChain {
    cells: Cells,
    len: [f64; 2],
    /// Longest free flight examined per cell-list scan, per axis.
    reach: [f64; 2],
    /// Contact distance of the discs being moved.
    sigma: f64,
    axis: usize,
}

/// Move every disc by a random vector, uniform in a disc of radius `radius`, wrapping into the
/// box. With `radius` below half the gap between the lattice spacing and the contact distance,
/// no two discs come into contact; it removes the exact alignment of the lattice rows, which
/// would otherwise make the first chains lift through long rows of touching discs.
pub(super) fn jitter(pos: &mut [[f64; 2]], len: [f64; 2], radius: f64, rng: &mut Pcg64) {
    for p in pos.iter_mut() {
        let (u, v) = loop {
            let u = 2.0 * rng.random::<f64>() - 1.0;
            let v = 2.0 * rng.random::<f64>() - 1.0;
            if u * u + v * v <= 1.0 {
                break (u, v);
            }
        };
        p[0] = wrap(p[0] + radius * u, len[0]);
        p[1] = wrap(p[1] + radius * v, len[1]);
    }
}

impl EventChain {
    /// Both `len` must be at least 2·`sigma` + 0.1, so that the minimum image is unique.
    pub fn new(pos: &[[f64; 2]], len: [f64; 2], sigma: f64) -> Self {
        let cells = Cells::new(pos, len, [true, true]);
        let reach = [
            (2.0 * cells.side[0] - sigma).min(0.5 * len[0]),
            (2.0 * cells.side[1] - sigma).min(0.5 * len[1]),
        ];
        EventChain {
            cells,
            len,
            reach,
            sigma,
            axis: 0,
        }
    }

    /// Renumber the discs in cell order; see [`Cells::renumber`].
    pub fn renumber(&mut self, pos: &mut [[f64; 2]], disp: &mut [[f64; 2]]) {
        self.cells.renumber(pos, disp);
    }

    /// Chains from random discs, along +x and +y in turn, until their lengths add up to
    /// `per_disc` D per disc. `disp` accumulates each disc's displacement. Returns the number
    /// of lifting events.
    pub fn round(
        &mut self,
        pos: &mut [[f64; 2]],
        disp: &mut [[f64; 2]],
        per_disc: f64,
        rng: &mut Pcg64,
    ) -> u64 {
        let target = per_disc * pos.len() as f64;
        let (mut done, mut lifts) = (0.0, 0);
        while done < target {
            let start = rng.random_range(0..pos.len() as u64) as usize;
            lifts += match self.axis {
                0 => self.chain::<0>(pos, disp, start),
                _ => self.chain::<1>(pos, disp, start),
            };
            self.axis ^= 1;
            done += CHAIN_LENGTH;
        }
        lifts
    }

    /// One chain along +axis `A`: the active disc flies until it touches another one, which
    /// then takes over the rest of the chain length.
    fn chain<const A: usize>(
        &mut self,
        pos: &mut [[f64; 2]],
        disp: &mut [[f64; 2]],
        start: usize,
    ) -> u64 {
        let b = 1 - A;
        let (len_a, len_b) = (self.len[A], self.len[b]);
        let half_b = 0.5 * len_b;
        let (sigma, sigma_sq) = (self.sigma, self.sigma * self.sigma);
        let (mut active, mut left, mut lifts) = (start, CHAIN_LENGTH, 0);
        while left > 0.0 && lifts < MAX_LIFTS {
            let reach = self.reach[A].min(left);
            let p = pos[active];
            let c = self.cells.coords(p);
            let (along, n_along) = ahead(c[A], self.cells.n[A]);
            let (across, n_across) = around(c[b], self.cells.n[b], true);
            let (mut flight, mut hit) = (reach, NONE);
            for &ca in &along[..n_along] {
                for &cb in &across[..n_across] {
                    let cell = if A == 0 {
                        self.cells.index([ca, cb])
                    } else {
                        self.cells.index([cb, ca])
                    };
                    let mut j = self.cells.first(cell);
                    while j != NONE {
                        let ju = j as usize;
                        let q = pos[ju];
                        let mut d_b = q[b] - p[b];
                        if d_b > half_b {
                            d_b -= len_b;
                        } else if d_b < -half_b {
                            d_b += len_b;
                        }
                        if ju != active && d_b.abs() < sigma {
                            // Distance ahead along +A to j (or its periodic image).
                            let mut d_a = q[A] - p[A];
                            if d_a < 0.0 {
                                d_a += len_a;
                            }
                            let t = d_a - (sigma_sq - d_b * d_b).sqrt();
                            if t < flight {
                                // A pair left touching by rounding gives t slightly below 0.
                                flight = t.max(0.0);
                                hit = j;
                            }
                        }
                        j = self.cells.next(ju);
                    }
                }
            }
            let mut to = p;
            to[A] = wrap(p[A] + flight, len_a);
            pos[active] = to;
            disp[active][A] += flight;
            self.cells.moved(active, to);
            left -= flight;
            if hit != NONE {
                active = hit as usize;
                lifts += 1;
            }
        }
        lifts
    }
}
