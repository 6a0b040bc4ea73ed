//! Velocity Verlet for translation and spin (the paper's Newmark-β with β = ½): a half kick and a
//! drift before the force evaluation, a half kick after it.

use crate::neighbor::CHUNK;
use crate::particles::Particles;
use rayon::prelude::*;

/// Per-chunk outcome of the first half step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DriftStat {
    /// Largest squared displacement since the last rebuild [m²].
    pub max_disp2: f64,
    /// Index of the first disc with a non-finite position or velocity, if any.
    pub non_finite: Option<usize>,
}

/// v += ½Δt·F/m, ω += ½Δt·τ/I, then x += Δt·v. Returns the largest squared displacement since the
/// last rebuild and the first non-finite disc, if any. Deterministic (max and first index do not
/// depend on the order of reduction).
pub fn kick_drift(p: &mut Particles, half_dt_m: f64, half_dt_i: f64, dt: f64) -> DriftStat {
    let n = p.n_local;
    let Particles {
        x,
        y,
        vx,
        vy,
        omega,
        fx,
        fy,
        tq,
        x_ref,
        y_ref,
        ..
    } = p;
    x[..n]
        .par_chunks_mut(CHUNK)
        .zip(y[..n].par_chunks_mut(CHUNK))
        .zip(vx[..n].par_chunks_mut(CHUNK))
        .zip(vy[..n].par_chunks_mut(CHUNK))
        .zip(omega[..n].par_chunks_mut(CHUNK))
        .enumerate()
        .map(|(c, ((((x, y), vx), vy), om))| {
            let lo = c * CHUNK;
            let (fx, fy, tq) = (
                &fx[lo..lo + x.len()],
                &fy[lo..lo + x.len()],
                &tq[lo..lo + x.len()],
            );
            let (xr, yr) = (&x_ref[lo..lo + x.len()], &y_ref[lo..lo + x.len()]);
            let mut st = DriftStat::default();
            for k in 0..x.len() {
                vx[k] += half_dt_m * fx[k];
                vy[k] += half_dt_m * fy[k];
                om[k] += half_dt_i * tq[k];
                x[k] += dt * vx[k];
                y[k] += dt * vy[k];
                let (dx, dy) = (x[k] - xr[k], y[k] - yr[k]);
                let d2 = dx * dx + dy * dy;
                if d2 > st.max_disp2 {
                    st.max_disp2 = d2;
                }
                // NaN fails every comparison; ±inf fails `is_finite`.
                if !d2.is_finite() && st.non_finite.is_none() {
                    st.non_finite = Some(lo + k);
                }
            }
            st
        })
        .reduce(DriftStat::default, |a, b| DriftStat {
            max_disp2: a.max_disp2.max(b.max_disp2),
            non_finite: match (a.non_finite, b.non_finite) {
                (Some(i), Some(j)) => Some(i.min(j)),
                (i, j) => i.or(j),
            },
        })
}

/// Second half kick: v += ½Δt·F/m, ω += ½Δt·τ/I.
pub fn kick(p: &mut Particles, half_dt_m: f64, half_dt_i: f64) {
    let n = p.n_local;
    let Particles {
        vx,
        vy,
        omega,
        fx,
        fy,
        tq,
        ..
    } = p;
    vx[..n]
        .par_chunks_mut(CHUNK)
        .zip(vy[..n].par_chunks_mut(CHUNK))
        .zip(omega[..n].par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(c, ((vx, vy), om))| {
            let lo = c * CHUNK;
            for k in 0..vx.len() {
                vx[k] += half_dt_m * fx[lo + k];
                vy[k] += half_dt_m * fy[lo + k];
                om[k] += half_dt_i * tq[lo + k];
            }
        });
}
