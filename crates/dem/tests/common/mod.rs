//! Shared set-up for the engine tests: the paper's reference disc and contact law.
#![allow(dead_code)]

use dem::*;

pub const D: f64 = 2e-4;
pub const KN: f64 = 7.3e6;

pub fn disc() -> Disc {
    Disc {
        diameter: D,
        thickness: 1e-3,
        density: 2700.0,
    }
}

/// Binary disc–disc collision time t_c [s] of the reference law with restitution `e` (Eq. 5).
pub fn collision_time(e: f64) -> f64 {
    ContactModel::new(ContactSpec {
        kn: KN,
        ks: KN * 2.0 / 7.0,
        restitution: e,
        friction: 0.0,
        m_eff: disc().mass() / 2.0,
    })
    .unwrap()
    .collision_time()
}

/// A world of `pos`/`vel` under the reference law (K_s = 2K_n/7), the same e and μ for pairs,
/// target and side walls, Δt = t_c/10.
pub fn spec(pos: Vec<Vec2>, vel: Vec<Vec2>, e: f64, mu: f64, lateral: Lateral) -> WorldSpec {
    let s = Surface {
        restitution: e,
        friction: mu,
    };
    WorldSpec {
        disc: disc(),
        kn: KN,
        ks: KN * 2.0 / 7.0,
        pair: s,
        target: s,
        side: s,
        lateral,
        target_kind: TargetKind::Fixed,
        dt: collision_time(e) / 10.0,
        skin: 0.4 * D,
        skin_mobile: 1.2 * D,
        positions: pos,
        velocities: vel,
        max_overlap_fraction: 0.2,
    }
}

/// A random non-touching box of discs (simple rejection sampling; small n only), velocities
/// uniform in [-v, v]², zero mean.
pub fn random_box(n: usize, w: f64, h: f64, v: f64, seed: u64) -> (Vec<Vec2>, Vec<Vec2>) {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut pos: Vec<Vec2> = Vec::new();
    while pos.len() < n {
        let p = Vec2::new(
            rng.random_range(0.6 * D..w - 0.6 * D),
            rng.random_range(0.6 * D..h - 0.6 * D),
        );
        if pos.iter().all(|q| (*q - p).norm2() > 1.0001 * D * D) {
            pos.push(p);
        }
    }
    let mut vel: Vec<Vec2> = (0..n)
        .map(|_| Vec2::new(rng.random_range(-v..v), rng.random_range(-v..v)))
        .collect();
    let mean = vel.iter().fold(Vec2::ZERO, |a, b| a + *b) * (1.0 / n as f64);
    for u in vel.iter_mut() {
        *u -= mean;
    }
    (pos, vel)
}

/// A square lattice of `cols` × `rows` discs at spacing 0.99 D (each disc overlaps its four
/// neighbours, across the periodic seam too), jittered, with random velocities, 3 D above the
/// target so that only pairs touch.
pub fn lattice(cols: usize, rows: usize, seed: u64) -> WorldSpec {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let a = 0.99 * D;
    let mut pos = Vec::new();
    let mut vel = Vec::new();
    for r in 0..rows {
        for c in 0..cols {
            let j = 0.003 * D;
            pos.push(Vec2::new(
                (c as f64 + 0.5) * a + rng.random_range(-j..j),
                3.0 * D + r as f64 * a + rng.random_range(-j..j),
            ));
            vel.push(Vec2::new(
                rng.random_range(-2.0..2.0),
                rng.random_range(-2.0..2.0),
            ));
        }
    }
    let width = cols as f64 * a;
    spec(pos, vel, 0.8, 0.5, Lateral::Periodic { width })
}
