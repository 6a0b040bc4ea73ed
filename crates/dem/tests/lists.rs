//! The neighbour lists against brute force: with quiet and mobile discs (two skins), every pair
//! is listed exactly when the rule of `neighbor/build.rs` says so at the discs' reference
//! positions, once (under its lower index), each chunk's reach covers its entries, and no
//! touching pair is ever missing between rebuilds, partial rebuilds included. Every check runs
//! with each kernel the processor has (the candidate scans' distance test runs with the
//! kernel's instructions) and the lists of all kernels are compared entry for entry; a kernel
//! the processor lacks is named as skipped in the test's output.

mod common;
use common::*;
use dem::*;

/// A settled-looking bed at rest (quiet) under a stream falling onto it (mobile), with a few
/// agitated discs in the bed.
fn bed_and_stream(seed: u64) -> (Vec<Vec2>, Vec<Vec2>) {
    let v = 40.0;
    let (pos, jitter) = random_box(300, 24.0 * D, 30.0 * D, 0.3 * v, seed);
    let vel = pos
        .iter()
        .zip(&jitter)
        .enumerate()
        .map(|(k, (p, j))| {
            if p.y > 12.0 * D {
                Vec2::new(0.0, -v)
            } else if k % 7 == 0 {
                *j
            } else {
                Vec2::ZERO
            }
        })
        .collect::<Vec<_>>();
    // The first disc's velocity is the free stream's.
    let first = vel.iter().position(|u| *u == Vec2::new(0.0, -v)).unwrap();
    let (mut pos, mut vel) = (pos, vel);
    pos.swap(0, first);
    vel.swap(0, first);
    (pos, vel)
}

/// Each disc's partners, from both sides of the half list (checked to hold each pair once,
/// under its lower index, within the chunk's reach).
fn listed(w: &World) -> Vec<Vec<u32>> {
    let n = w.len();
    let mut out = vec![vec![]; n];
    for (c, chunk) in w.neighbors.chunks.iter().enumerate() {
        for k in 0..chunk.start.len() - 1 {
            let i = c * neighbor::CHUNK + k;
            let (a, b) = (chunk.start[k] as usize, chunk.start[k + 1] as usize);
            for &j in &chunk.nbr[a..b] {
                assert!(j as usize > i, "entry {i}-{j} under the higher index");
                assert!(
                    j as usize / neighbor::CHUNK <= c + chunk.reach as usize,
                    "entry {i}-{j} beyond chunk {c}'s reach {}",
                    chunk.reach
                );
                assert!(!out[i].contains(&j), "pair {i}-{j} listed twice");
                out[i].push(j);
                out[j as usize].push(i as u32);
            }
        }
    }
    out
}

fn gap(w: &World, i: usize, j: usize) -> f64 {
    let p = w.synced_particles().expect("positions current");
    separation(w, (p.x[i], p.y[i]), (p.x[j], p.y[j]))
}

/// Distance of the reference positions (those the lists were built from).
fn ref_gap(w: &World, i: usize, j: usize) -> f64 {
    let p = w.synced_particles().expect("positions current");
    separation(w, (p.x_ref[i], p.y_ref[i]), (p.x_ref[j], p.y_ref[j]))
}

fn separation(w: &World, a: (f64, f64), b: (f64, f64)) -> f64 {
    let mut dx = b.0 - a.0;
    if let Some(period) = w.walls.lateral.period() {
        dx = neighbor::min_image(dx, period);
    }
    (dx * dx + (b.1 - a.1).powi(2)).sqrt()
}

fn check(lateral: Lateral, seed: u64, free_flight: bool) {
    let (pos, vel) = bed_and_stream(seed);
    let w = World::new(spec(pos, vel, 0.8, 0.5, lateral)).unwrap();
    check_world(w, free_flight, 600);
}

/// Every kernel this processor runs, the scalar one first; the others are named as skipped.
fn kernels() -> Vec<Kernel> {
    let mut runs = Vec::new();
    for isa in dem::simd::Isa::ALL {
        match Kernel::new(isa) {
            Some(k) => runs.push(k),
            None => eprintln!("skipped: the {isa} kernel (this processor lacks it)"),
        }
    }
    runs
}

/// Steps a copy of `w` with each kernel, checking the lists against brute force at every
/// step, and checks that every kernel listed the same entries, in the same order, with the
/// same histories, at the end; returns the scalar kernel's world.
fn check_world(w: World, free_flight: bool, steps: usize) -> World {
    let mut worlds = kernels()
        .into_iter()
        .map(|k| (k, check_kernel(w.clone(), free_flight, steps, k)));
    let (_, first) = worlds.next().expect("the scalar kernel");
    for (k, other) in worlds {
        for (a, b) in first.neighbors.chunks.iter().zip(&other.neighbors.chunks) {
            assert!(
                a.start == b.start
                    && a.nbr == b.nbr
                    && a.row == b.row
                    && a.xi
                        .iter()
                        .map(|x| x.to_bits())
                        .eq(b.xi.iter().map(|x| x.to_bits())),
                "the {} kernel listed other entries than the scalar one",
                k.name()
            );
        }
    }
    first
}

/// Steps `w` with `kernel`, checking the lists against brute force at every step; returns it.
fn check_kernel(mut w: World, free_flight: bool, steps: usize, kernel: Kernel) -> World {
    w.options.free_flight = free_flight;
    let mut pipe = Pipeline::new();
    pipe.kernel = kernel;
    let (s, sm) = (w.neighbors.skin, w.neighbors.skin_mobile);
    let mut builds = 0;
    let mut saw_mobile = (false, false);
    for k in 0..steps {
        pipe.step(&mut w).unwrap();
        if k == 0 {
            assert_eq!(w.neighbors.frozen > 0, free_flight, "frozen discs");
        }
        let lists = listed(&w);
        let n = w.len();
        let p = w.synced_particles().expect("positions current");
        if w.neighbors.builds != builds {
            builds = w.neighbors.builds;
            let mobile = p.mobile.iter().filter(|&&m| m).count();
            saw_mobile.0 |= mobile > 0;
            saw_mobile.1 |= mobile < n;
            // Just rebuilt: listed exactly by the rule, at the reference positions (the current
            // ones but for the discs a partial rebuild kept).
            for (i, list) in lists.iter().enumerate() {
                for j in 0..n {
                    if i == j {
                        continue;
                    }
                    let cut = if p.mobile[i] || p.mobile[j] { sm } else { s } + D;
                    let want = ref_gap(&w, i, j) < cut && !p.frozen[i] && !p.frozen[j];
                    let has = list.contains(&(j as u32));
                    assert_eq!(
                        has,
                        want,
                        "pair {i}-{j} (mobile {} {}) at {:.4} D, cutoff {:.2} D",
                        p.mobile[i],
                        p.mobile[j],
                        ref_gap(&w, i, j) / D,
                        cut / D
                    );
                }
            }
        }
        // Always: every touching pair is listed.
        for i in 0..n {
            for j in i + 1..n {
                if gap(&w, i, j) < D {
                    assert!(
                        lists[i].contains(&(j as u32)) && lists[j].contains(&(i as u32)),
                        "touching pair {i}-{j} is not listed at step {}",
                        w.step
                    );
                }
            }
        }
    }
    assert!(saw_mobile.0 && saw_mobile.1, "both classes must occur");
    assert!(builds > 3, "{builds} rebuilds");
    w
}

/// A nearly still bed of several chunks (a square lattice at 0.999 D, so disturbed from the
/// start, like compacted sand) on the target, and a stream falling onto it: the rebuilds the
/// stream sets off redo only the rows near the top.
fn bed_under_stream(cols: usize, rows: usize, stream: usize, seed: u64) -> (Vec<Vec2>, Vec<Vec2>) {
    let a = 0.999 * D;
    let mut pos: Vec<Vec2> = (0..rows * cols)
        .map(|k| {
            Vec2::new(
                (0.5 + (k % cols) as f64) * a + 0.1 * D,
                (0.5 + (k / cols) as f64) * a,
            )
        })
        .collect();
    let mut vel = vec![Vec2::ZERO; pos.len()];
    let top = rows as f64 * a;
    let (sp, _) = random_box(stream, cols as f64 * a, 12.0 * D, 1.0, seed);
    pos.extend(
        sp.iter()
            .map(|q| Vec2::new(q.x + 0.1 * D, q.y + top + 0.5 * D)),
    );
    vel.extend(sp.iter().map(|_| Vec2::new(0.0, -200.0)));
    // The first disc's velocity is the free stream's (the rebuilds re-sort the store by cell).
    let last = pos.len() - 1;
    pos.swap(0, last);
    vel.swap(0, last);
    (pos, vel)
}

#[test]
fn partial_rebuilds_miss_no_contact() {
    for (lateral, free_flight, seed) in [
        (
            Lateral::Walls {
                width: (40.0 * 0.999 + 0.2) * D,
            },
            false,
            1,
        ),
        (
            Lateral::Walls {
                width: (40.0 * 0.999 + 0.2) * D,
            },
            true,
            2,
        ),
        (
            Lateral::Periodic {
                width: (40.0 * 0.999 + 0.2) * D,
            },
            false,
            3,
        ),
    ] {
        let (pos, vel) = bed_under_stream(40, 30, 150, seed);
        let n = pos.len();
        let w = World::new(spec(pos, vel, 0.8, 0.5, lateral)).unwrap();
        let w = check_world(w, free_flight, 600);
        let nb = &w.neighbors;
        assert!(
            nb.partial_builds > 0 && nb.partial_builds < nb.builds,
            "{} partial of {} rebuilds",
            nb.partial_builds,
            nb.builds
        );
        // The kept rows were kept: fewer rows rebuilt than a full rebuild each time.
        assert!(
            nb.rebuilt_rows < n as u64 * nb.builds,
            "{} rows rebuilt in {} rebuilds of {n} discs",
            nb.rebuilt_rows,
            nb.builds
        );
    }
}

#[test]
fn two_skin_lists_match_brute_force_between_walls() {
    check(Lateral::Walls { width: 24.0 * D }, 3, false);
}

#[test]
fn two_skin_lists_match_brute_force_with_the_free_flight_shortcut() {
    // Frozen discs are listed with no one; the agitated band below the top is mobile.
    check(Lateral::Walls { width: 24.0 * D }, 5, true);
}

#[test]
fn two_skin_lists_match_brute_force_periodic() {
    check(Lateral::Periodic { width: 24.0 * D }, 4, false);
}

#[test]
fn a_narrow_periodic_column_falls_back_to_one_skin() {
    // W = 4.3 D < 2 (D + s_m) = 4.4 D: the longer reach could see a pair under two images, so
    // nothing may be mobile.
    let pos: Vec<Vec2> = (0..30)
        .map(|k| {
            Vec2::new(
                (0.7 + 1.4 * (k % 3) as f64) * D,
                (0.6 + 1.3 * (k / 3) as f64) * D,
            )
        })
        .collect();
    let vel = vec![Vec2::new(0.0, -40.0); pos.len()];
    let mut w = World::new(spec(
        pos,
        vel,
        0.8,
        0.5,
        Lateral::Periodic { width: 4.3 * D },
    ))
    .unwrap();
    let mut pipe = Pipeline::new();
    for _ in 0..50 {
        pipe.step(&mut w).unwrap();
        assert!(w.particles_mut().mobile.iter().all(|&m| !m));
    }
    // A little wider (4.5 D), and the falling discs near the target are mobile.
    let pos = (0..w.len()).map(|i| w.particles_mut().pos(i)).collect();
    let vel = vec![Vec2::new(0.0, -40.0); w.len()];
    let mut w = World::new(spec(
        pos,
        vel,
        0.8,
        0.5,
        Lateral::Periodic { width: 4.5 * D },
    ))
    .unwrap();
    Pipeline::new().step(&mut w).unwrap();
    assert!(w.particles_mut().mobile.iter().any(|&m| m));
}

#[test]
fn a_disc_falling_past_kept_rows_is_listed_with_them() {
    // A still bed 20 D wide (its top rows mobile by their depth, the rest quiet) and one disc
    // falling past its side, 1.7 D from its last column, without touching it. It keeps the
    // highest index between re-sorts, so a partial rebuild must rebuild the bed rows it passes.
    let a = 0.999 * D;
    let (cols, rows) = (20, 40);
    let mut pos = vec![Vec2::new(19.5 * a + 1.7 * D, 45.0 * D)];
    let mut vel = vec![Vec2::new(0.0, -200.0)];
    for k in 0..cols * rows {
        pos.push(Vec2::new(
            (0.5 + (k % cols) as f64) * a,
            (0.5 + (k / cols) as f64) * a,
        ));
        vel.push(Vec2::ZERO);
    }
    let w = World::new(spec(pos, vel, 0.8, 0.5, Lateral::Walls { width: 30.0 * D })).unwrap();
    let w = check_world(w, false, 1900);
    assert!(
        w.neighbors.partial_builds > 5,
        "{}",
        w.neighbors.partial_builds
    );
}
