//! Contact history survives neighbour rebuilds and the re-sorting of the particle store: exactly,
//! rebuild by rebuild, and over a whole run, where two skins (rebuilds at different times) give
//! the same trajectory to round-off.

mod common;
use common::*;
use dem::*;

/// 300 discs in a box 20 D × 30 D with random velocities, all falling at 20 m/s onto the
/// target, between walls or periodic; skins `skin_d` D (quiet) and 3 `skin_d` D (mobile).
fn falling_box(skin_d: f64, period: bool) -> World {
    let (pos, vel) = random_box(300, 20.0 * D, 30.0 * D, 3.0, 11);
    // Everyone falls onto the target too, so wall histories are exercised.
    let vel: Vec<Vec2> = vel.into_iter().map(|v| v + Vec2::new(0.0, -20.0)).collect();
    let lateral = if period {
        Lateral::Periodic { width: 20.0 * D }
    } else {
        Lateral::Walls { width: 20.0 * D }
    };
    let mut s = spec(pos, vel, 0.8, 0.7, lateral);
    s.skin = skin_d * D;
    s.skin_mobile = 3.0 * skin_d * D;
    World::new(s).unwrap()
}

fn run(skin_d: f64, period: bool) -> (World, u64) {
    let mut w = falling_box(skin_d, period);
    let mut pipe = Pipeline::new();
    let mut contacts = 0;
    for _ in 0..3000 {
        pipe.step(&mut w).unwrap();
        contacts += w.out.pair_contacts;
    }
    assert!(
        contacts > 20_000,
        "the test needs lasting frictional contacts: {contacts}"
    );
    let rebuilds = w.neighbors.builds;
    (w, rebuilds)
}

fn by_id(w: &World) -> Vec<(f64, f64, f64)> {
    let p = w.synced_particles().expect("positions current");
    let mut v: Vec<(u32, f64, f64, f64)> = (0..p.n_local)
        .map(|i| (p.id[i], p.x[i], p.y[i], p.omega[i]))
        .collect();
    v.sort_by_key(|a| a.0);
    v.into_iter().map(|a| (a.1, a.2, a.3)).collect()
}

/// Every contact's ξ, by the stable ids of its discs (lower id first).
fn histories(w: &World) -> std::collections::BTreeMap<(u32, u32), f64> {
    let p = w.synced_particles().expect("positions current");
    let mut out = std::collections::BTreeMap::new();
    for i in 0..p.n_local {
        for j in i + 1..p.n_local {
            if let Some(xi) = w.neighbors.history(i, j).filter(|&xi| xi != 0.0) {
                let (a, b) = (p.id[i], p.id[j]);
                out.insert((a.min(b), a.max(b)), xi);
            }
        }
    }
    out
}

#[test]
fn every_rebuild_carries_each_contact_history_exactly() {
    for period in [false, true] {
        let mut w = falling_box(0.4, period);
        let mut pipe = Pipeline::new();
        let motion = neighbor::Motion {
            reference: Vec2::ZERO,
            free: Vec2::new(0.0, -20.0),
            floor: f64::INFINITY,
        };
        let (mut checked, mut sorts) = (0, 0);
        for k in 1..=3000 {
            pipe.step(&mut w).unwrap();
            if k % 100 != 0 {
                continue;
            }
            // Rebuild a copy in place, enough times for a re-sort (every SORT_EVERY-th) and
            // several plain rebuilds: nothing moves, so every contact must keep its ξ.
            let mut c = w.clone();
            let before = histories(&c);
            for _ in 0..=neighbor::SORT_EVERY {
                sorts += c.neighbors.sorts_next() as u32;
                let (n, period) = (c.len(), c.walls.lateral.period());
                let (particles, neighbors, _) = c.split_mut();
                neighbors
                    .rebuild(
                        particles,
                        period,
                        f64::INFINITY,
                        n,
                        motion,
                        neighbor::Span::FULL,
                        &dem::Cuts::default(),
                        dem::Kernel::best(),
                    )
                    .unwrap();
                assert_eq!(histories(&c), before, "periodic {period:?}, step {k}");
            }
            checked += before.len();
        }
        assert!(
            checked > 200 && sorts > 10,
            "{checked} contacts, {sorts} re-sorts"
        );
    }
}

#[test]
fn doubling_the_skin_gives_the_same_trajectory_to_round_off() {
    // Between walls: with periodic sides the wrap (x ± W) adds rounding that the collisions
    // amplify past the bound; the exact test above covers the periodic carry.
    for period in [false] {
        let (a, ra) = run(0.2, period);
        let (b, rb) = run(0.4, period);
        assert!(
            ra > rb + 10,
            "the runs must rebuild at different times: {ra} vs {rb}"
        );
        let (pa, pb) = (by_id(&a), by_id(&b));
        let mut worst: f64 = 0.0;
        let mut wworst: f64 = 0.0;
        for (u, v) in pa.iter().zip(&pb) {
            let mut dx = u.0 - v.0;
            if period {
                dx = dem::neighbor::min_image(dx, 20.0 * D);
            }
            worst = worst.max(dx.abs()).max((u.1 - v.1).abs());
            wworst = wworst.max((u.2 - v.2).abs());
        }
        // Rounding differences only (summation order, and the periodic wrap x ± W), amplified by
        // the chaotic collisions; a lost history would move discs by ~1e-2 D.
        assert!(
            worst < 1e-5 * D,
            "periodic {period}: position difference {:e} D",
            worst / D
        );
        // Spins reach v/R ≈ 2e5 rad/s here.
        assert!(
            wworst < 1e-4 * 20.0 / (0.5 * D),
            "spin difference {wworst:e} rad/s"
        );
    }
}
