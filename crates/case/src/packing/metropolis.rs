//! Local hard-disc Metropolis Monte Carlo. Lengths in D, positions in [0, len_x] × [0, len_y],
//! each axis either bounded by walls or periodic (then positions lie in [0, len)).

use rand::RngExt;
use rand_pcg::Pcg64;

use super::cells::{around, wrap, Cells, NONE};

/// Sweeps per round (each sweep tries to move every disc once).
const SWEEPS_PER_ROUND: usize = 5;
/// Acceptance rate the step size is steered towards.
const TARGET_ACCEPTANCE: f64 = 0.4;

pub(super) struct Metropolis {
    cells: Cells,
    len: [f64; 2],
    periodic: [bool; 2],
    contact_sq: f64,
    /// Half-side of the square of trial displacements.
    step: f64,
    max_step: f64,
}

impl Metropolis {
    /// A periodic axis must be at least 2 D long (so that the minimum image is unique).
    pub fn new(
        pos: &[[f64; 2]],
        len: [f64; 2],
        periodic: [bool; 2],
        sigma: f64,
        spacing: f64,
    ) -> Self {
        // Steps stay below half a period, so one wrap suffices.
        let mut max_step = spacing.max(1.0);
        for axis in 0..2 {
            if periodic[axis] {
                max_step = max_step.min(0.5 * len[axis]);
            }
        }
        Metropolis {
            cells: Cells::new(pos, len, periodic),
            len,
            periodic,
            contact_sq: sigma * sigma,
            step: (0.5 * (spacing - sigma)).clamp(1e-6, max_step),
            max_step,
        }
    }

    /// Renumber the discs in cell order; see [`Cells::renumber`].
    pub fn renumber(&mut self, pos: &mut [[f64; 2]], disp: &mut [[f64; 2]]) {
        self.cells.renumber(pos, disp);
    }

    /// [`SWEEPS_PER_ROUND`] sweeps; returns the number of accepted moves.
    pub fn round(&mut self, pos: &mut [[f64; 2]], disp: &mut [[f64; 2]], rng: &mut Pcg64) -> u64 {
        let mut accepted = 0;
        for _ in 0..SWEEPS_PER_ROUND {
            let acc = match self.periodic {
                [false, false] => self.sweep::<false, false>(pos, disp, rng),
                [true, false] => self.sweep::<true, false>(pos, disp, rng),
                [false, true] => self.sweep::<false, true>(pos, disp, rng),
                [true, true] => self.sweep::<true, true>(pos, disp, rng),
            };
            accepted += acc;
            let rate = acc as f64 / pos.len() as f64;
            self.step =
                (self.step * (rate / TARGET_ACCEPTANCE).clamp(0.7, 1.5)).clamp(1e-6, self.max_step);
        }
        accepted
    }

    /// Every disc in index order gets a trial displacement, uniform in a square of half-side
    /// `step`, accepted unless it leaves the region or brings the disc into contact.
    fn sweep<const PX: bool, const PY: bool>(
        &mut self,
        pos: &mut [[f64; 2]],
        disp: &mut [[f64; 2]],
        rng: &mut Pcg64,
    ) -> u64 {
        let [len_x, len_y] = self.len;
        let (half_x, half_y) = (0.5 * len_x, 0.5 * len_y);
        let mut accepted = 0;
        for i in 0..pos.len() {
            let dx = self.step * (2.0 * rng.random::<f64>() - 1.0);
            let dy = self.step * (2.0 * rng.random::<f64>() - 1.0);
            let mut x = pos[i][0] + dx;
            let mut y = pos[i][1] + dy;
            if PX {
                x = wrap(x, len_x);
            } else if !(0.0..=len_x).contains(&x) {
                continue;
            }
            if PY {
                y = wrap(y, len_y);
            } else if !(0.0..=len_y).contains(&y) {
                continue;
            }
            let c = self.cells.coords([x, y]);
            let (cols, n_cols) = around(c[0], self.cells.n[0], PX);
            let (rows, n_rows) = around(c[1], self.cells.n[1], PY);
            let mut free = true;
            'scan: for &row in &rows[..n_rows] {
                for &col in &cols[..n_cols] {
                    let mut j = self.cells.first(self.cells.index([col, row]));
                    while j != NONE {
                        let ju = j as usize;
                        if ju != i {
                            let q = pos[ju];
                            let ex = min_image::<PX>(x - q[0], len_x, half_x);
                            let ey = min_image::<PY>(y - q[1], len_y, half_y);
                            if ex * ex + ey * ey <= self.contact_sq {
                                free = false;
                                break 'scan;
                            }
                        }
                        j = self.cells.next(ju);
                    }
                }
            }
            if free {
                pos[i] = [x, y];
                self.cells.moved(i, [x, y]);
                disp[i][0] += dx;
                disp[i][1] += dy;
                accepted += 1;
            }
        }
        accepted
    }
}

/// The minimum image of a coordinate difference along a periodic axis (unchanged otherwise).
#[inline]
fn min_image<const PERIODIC: bool>(d: f64, len: f64, half: f64) -> f64 {
    if !PERIODIC {
        d
    } else if d > half {
        d - len
    } else if d < -half {
        d + len
    } else {
        d
    }
}
