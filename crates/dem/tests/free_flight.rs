//! The free-flight shortcut (undisturbed discs frozen out of the neighbour search) gives the
//! plain path's trajectory to round-off; the deferred tail and a half kick left pending give
//! its bits.

mod common;
use common::*;
use dem::*;

fn column(n: usize, w: f64, h: f64, seed: u64) -> Vec<Vec2> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut pos: Vec<Vec2> = Vec::new();
    while pos.len() < n {
        let p = Vec2::new(
            rng.random_range(0.5 * D..w - 0.5 * D),
            rng.random_range(0.5 * D..h),
        );
        if pos.iter().all(|q| (*q - p).norm2() > 1.0001 * D * D) {
            pos.push(p);
        }
    }
    let ymin = pos.iter().fold(f64::MAX, |a, p| a.min(p.y));
    pos.into_iter()
        .map(|p| p - Vec2::new(0.0, ymin - 0.5 * D))
        .collect()
}

fn run(free_flight: bool, lateral: Lateral) -> (World, usize, Vec<f64>) {
    run_with(free_flight, lateral, false, 0.0)
}

fn run_with(
    free_flight: bool,
    lateral: Lateral,
    always_rebuild: bool,
    lift: f64,
) -> (World, usize, Vec<f64>) {
    let pos: Vec<Vec2> = column(900, 20.0 * D, 120.0 * D, 5)
        .into_iter()
        .map(|p| p + Vec2::new(0.0, lift))
        .collect();
    let vel = vec![Vec2::new(0.0, -200.0); pos.len()];
    let mut w = World::new(spec(pos, vel, 0.8, 0.7, lateral)).unwrap();
    w.options.free_flight = free_flight;
    w.options.always_rebuild = always_rebuild;
    let mut pipe = Pipeline::new();
    let mut most_frozen = 0;
    let mut impulse = vec![];
    for k in 0..4000 {
        pipe.step(&mut w).unwrap();
        most_frozen = most_frozen.max(w.neighbors.frozen);
        if k % 100 == 0 {
            impulse.push(w.impulses.target);
        }
    }
    (w, most_frozen, impulse)
}

#[test]
fn frozen_discs_change_nothing_but_rounding() {
    for lateral in [
        Lateral::Walls { width: 20.0 * D },
        Lateral::Periodic { width: 20.0 * D },
    ] {
        let (a, frozen_a, ia) = run(true, lateral);
        let (b, frozen_b, ib) = run(false, lateral);
        // A second plain run, rebuilding at every step: the same physics in another cell and
        // summation order.
        let (_, _, ic) = run_with(false, lateral, true, 0.0);
        assert!(
            frozen_a > 500,
            "the shortcut must engage: {frozen_a} frozen"
        );
        assert_eq!(frozen_b, 0);
        let scale = ib.last().unwrap().abs();
        assert!(scale > 0.0);
        // Rebuilds fall at other steps, so the cell order and the summation order differ: the
        // runs part at round-off (~1e-13 of I_t by step 600), and the dense collisions amplify it
        // chaotically, exactly as they amplify the difference between the two plain runs (from
        // 1e-12 at step 600 to 1e-3 by step 1500 and up to 6e-2 by step 4000). So the shortcut
        // must stay within round-off of the plain run until the chaos sets in, and after that
        // within a few times the largest difference between the two plain runs so far; a missed
        // contact would show as a jump of order one at once.
        let mut spread = 0.0f64;
        for (k, ((x, y), z)) in ia.iter().zip(&ib).zip(&ic).enumerate() {
            spread = spread.max((z - y).abs());
            let tol = if k <= 6 {
                1e-9 * scale
            } else {
                3.0 * spread + 1e-3 * scale
            };
            assert!(
                (x - y).abs() <= tol,
                "sample {k}: target impulse {x} vs {y} (two plain runs differ by up to {spread})"
            );
        }
        assert_eq!(a.len(), b.len());
    }
}

#[test]
fn with_the_same_rebuilds_the_shortcut_is_bit_identical() {
    // Rebuilding at every step gives both runs the same cell order, so leaving the frozen discs'
    // (never touching) pairs out of the lists must not change a single bit.
    let (a, frozen, ia) = run_with(true, Lateral::Walls { width: 20.0 * D }, true, 0.0);
    let (b, _, ib) = run_with(false, Lateral::Walls { width: 20.0 * D }, true, 0.0);
    assert!(frozen > 500);
    assert_eq!(ia, ib);
    assert_eq!(a.synced_particles(), b.synced_particles());
}

#[test]
fn a_column_starting_above_the_frontier_still_hits_the_target() {
    // Every disc is frozen at the first rebuild; the target's own frontier test must still rebuild
    // before the first disc arrives.
    let lift = 15.0 * D;
    let (a, _, ia) = run_with(true, Lateral::Walls { width: 20.0 * D }, false, lift);
    let (_, _, ib) = run_with(false, Lateral::Walls { width: 20.0 * D }, false, lift);
    assert!(
        a.impulses.target > 0.0,
        "the column went through the target"
    );
    let scale = ib.last().unwrap().abs();
    for (k, (x, y)) in ia.iter().zip(&ib).enumerate() {
        let tol = if k <= 8 { 1e-9 } else { 0.1 };
        assert!((x - y).abs() <= tol * scale, "sample {k}: {x} vs {y}");
    }
}

#[test]
fn a_disc_far_away_on_a_thin_extent_keeps_the_grid_small() {
    // Two discs 1e7 D apart along x2 with no width: the cell count must stay bounded (found by
    // fuzzing restored checkpoints: the grid once asked for 12 GB).
    let pos = vec![Vec2::new(0.0, 0.5 * D), Vec2::new(0.0, 1e7 * D)];
    let vel = vec![Vec2::ZERO; 2];
    let mut w = World::new(spec(pos, vel, 0.8, 0.7, Lateral::Open)).unwrap();
    w.options.free_flight = false;
    let mut p = Pipeline::new();
    p.step(&mut w).unwrap();
    let g = w.neighbors.grid;
    assert!(g.nx * g.ny <= 64, "{} × {} cells", g.nx, g.ny);
    assert!(w.neighbors.heap_bytes() < 1 << 20);
}

/// A column that starts 40 D above the target (so most of it flies freely for a while), stepped
/// with or without the deferred tail; `sync_every` syncs the tail now and then, as observers do.
fn tail_run(defer: bool, lateral: Lateral, sync_every: usize) -> (World, usize) {
    let pos: Vec<Vec2> = column(900, 20.0 * D, 120.0 * D, 7)
        .into_iter()
        .map(|p| p + Vec2::new(0.0, 40.0 * D))
        .collect();
    let vel = vec![Vec2::new(0.0, -200.0); pos.len()];
    let mut w = World::new(spec(pos, vel, 0.8, 0.7, lateral)).unwrap();
    w.options.defer_tail = defer;
    let mut pipe = Pipeline::new();
    let mut most_deferred = 0;
    for k in 0..3000 {
        pipe.step(&mut w).unwrap();
        most_deferred = most_deferred.max(w.len() - w.active_end());
        if sync_every > 0 && k % sync_every == 0 {
            w.sync_tail();
        }
    }
    w.sync_tail();
    (w, most_deferred)
}

#[test]
fn the_deferred_tail_is_bit_identical_to_drifting_every_disc() {
    for lateral in [
        Lateral::Walls { width: 20.0 * D },
        Lateral::Periodic { width: 20.0 * D },
    ] {
        let (a, deferred) = tail_run(true, lateral, 0);
        let (b, none) = tail_run(false, lateral, 0);
        let (c, _) = tail_run(true, lateral, 37);
        assert!(deferred > 300, "the tail must engage: {deferred} discs");
        assert_eq!(none, 0);
        assert!(a.impulses.target > 0.0, "the column reached the target");
        same_discs(&a, &b);
        same_discs(&a, &c);
        assert_eq!(a.impulses, b.impulses);
        assert_eq!(a.neighbors.chunks, b.neighbors.chunks);
    }
}

/// Partial rebuilds, the frontier, discs leaving the deferred tail and the periodic wrap all
/// move discs between the drift and the pair pass: every vector kernel this processor runs
/// (whose pair pass may read the drift's copies of the kinematics) must still give the scalar
/// passes' bits. A column of 2400 discs (ten chunks) on the target, so that the compacted
/// sand below lets rebuilds keep its rows.
#[test]
fn with_the_tail_deferred_every_kernel_gives_the_scalar_bits() {
    let run = |kernel: Kernel, lateral: Lateral| {
        let pos: Vec<Vec2> = column(2400, 20.0 * D, 300.0 * D, 11)
            .into_iter()
            .map(|p| p + Vec2::new(0.0, 10.0 * D))
            .collect();
        let vel = vec![Vec2::new(0.0, -200.0); pos.len()];
        let mut w = World::new(spec(pos, vel, 0.8, 0.7, lateral)).unwrap();
        w.options.defer_tail = true;
        let mut pipe = Pipeline::new();
        pipe.kernel = kernel;
        let mut most_deferred = 0;
        for _ in 0..STEPS {
            pipe.step(&mut w).unwrap();
            most_deferred = most_deferred.max(w.len() - w.active_end());
        }
        w.sync_tail();
        (w, most_deferred)
    };
    const STEPS: usize = 5000;
    for lateral in [
        Lateral::Walls { width: 20.0 * D },
        Lateral::Periodic { width: 20.0 * D },
    ] {
        let (a, deferred) = run(Kernel::scalar(), lateral);
        assert!(deferred > 300, "the tail must engage: {deferred} discs");
        let partial = a.neighbors.partial_builds;
        assert!(partial > 0, "partial rebuilds must occur: {partial}");
        for isa in dem::simd::Isa::ALL {
            if isa == dem::simd::Isa::Scalar {
                continue;
            }
            let Some(kernel) = Kernel::new(isa) else {
                eprintln!("skipped: the {isa} kernel (this processor lacks it)");
                continue;
            };
            eprintln!("compared: the {} kernel", kernel.name());
            let (b, _) = run(kernel, lateral);
            same_discs(&a, &b);
            assert_eq!(a.impulses, b.impulses);
            assert_eq!(a.neighbors.chunks, b.neighbors.chunks);
        }
    }
}

#[test]
fn a_checkpoint_taken_while_the_tail_lags_restores_exactly() {
    let lateral = Lateral::Walls { width: 20.0 * D };
    let pos: Vec<Vec2> = column(900, 20.0 * D, 120.0 * D, 7)
        .into_iter()
        .map(|p| p + Vec2::new(0.0, 40.0 * D))
        .collect();
    let vel = vec![Vec2::new(0.0, -200.0); pos.len()];
    let make = || {
        let mut w = World::new(spec(pos.clone(), vel.clone(), 0.8, 0.7, lateral)).unwrap();
        w.options.defer_tail = true;
        w
    };
    let mut full = make();
    let mut pipe = Pipeline::new();
    let mut bytes = None;
    for k in 0..2000 {
        pipe.step(&mut full).unwrap();
        if k == 700 {
            assert!(full.tail_lag() > 0 && full.tail_start() < full.len());
            let mut out = dem::codec::Writer::new();
            dem::checkpoint::encode_state(&full, &mut out);
            bytes = Some(out.buf);
        }
    }
    full.sync_tail();
    let mut resumed = make();
    let mut p2 = Pipeline::new();
    p2.prepare(&mut resumed).unwrap();
    let b = bytes.unwrap();
    let mut r = dem::codec::Reader::new(&b);
    dem::checkpoint::decode_state(&mut resumed, &mut r).unwrap();
    while resumed.step < full.step {
        p2.step(&mut resumed).unwrap();
    }
    resumed.sync_tail();
    same_discs(&full, &resumed);
    assert_eq!(full.impulses, resumed.impulses);
}

#[test]
fn a_half_kick_left_pending_gives_the_plain_steps_bits() {
    // Every step of `b` leaves its second half kick to the next step's drift; `b` is synced at
    // irregular steps (as a run's outputs do) and once restored from a checkpoint taken with
    // the kick pending. The column has a deferred tail and partial rebuilds.
    let lateral = Lateral::Walls { width: 20.0 * D };
    let pos: Vec<Vec2> = column(2400, 20.0 * D, 300.0 * D, 13)
        .into_iter()
        .map(|p| p + Vec2::new(0.0, 10.0 * D))
        .collect();
    let vel = vec![Vec2::new(0.0, -200.0); pos.len()];
    let make = || {
        let mut w = World::new(spec(pos.clone(), vel.clone(), 0.8, 0.7, lateral)).unwrap();
        w.options.defer_tail = true;
        w
    };
    let (mut a, mut b) = (make(), make());
    let (mut pa, mut pb) = (Pipeline::new(), Pipeline::new());
    let (mut synced, mut deferred) = (0, 0);
    for k in 0..4000 {
        pa.step(&mut a).unwrap();
        deferred = deferred.max(a.len() - a.active_end());
        pb.step_leaving_kick(&mut b).unwrap();
        assert!(b.kick_pending());
        if k % 377 == 0 {
            b.sync();
            assert!(!b.kick_pending());
            assert_eq!(a.kinetic_energy().to_bits(), b.kinetic_energy().to_bits());
            synced += 1;
        }
        if k == 2000 {
            let mut out = dem::codec::Writer::new();
            dem::checkpoint::encode_state(&b, &mut out);
            assert!(b.kick_pending(), "the checkpoint syncs a copy");
            let mut c = make();
            Pipeline::new().prepare(&mut c).unwrap();
            let mut r = dem::codec::Reader::new(&out.buf);
            dem::checkpoint::decode_state(&mut c, &mut r).unwrap();
            (b, pb) = (c, Pipeline::new());
        }
    }
    assert!(synced > 5);
    assert!(deferred > 300, "the tail must engage: {deferred} discs");
    assert!(
        a.neighbors.partial_builds > 0,
        "partial rebuilds must occur"
    );
    a.sync();
    b.sync();
    same_discs(&a, &b);
    assert_eq!(a.impulses, b.impulses);
    assert_eq!(a.neighbors.chunks, b.neighbors.chunks);
}

/// The two worlds hold the same discs bit for bit (names the first difference).
fn same_discs(a: &World, b: &World) {
    let (p, q) = (
        a.synced_particles().expect("positions current"),
        b.synced_particles().expect("positions current"),
    );
    assert_eq!(p.id, q.id, "disc order");
    for (name, u, v) in [
        ("x", &p.x, &q.x),
        ("y", &p.y, &q.y),
        ("vx", &p.vx, &q.vx),
        ("vy", &p.vy, &q.vy),
        ("omega", &p.omega, &q.omega),
        ("fx", &p.fx, &q.fx),
        ("fy", &p.fy, &q.fy),
        ("tq", &p.tq, &q.tq),
    ] {
        if let Some(i) = (0..u.len()).find(|&i| u[i].to_bits() != v[i].to_bits()) {
            panic!(
                "{name} of disc id {} (index {i} of {}, tail from {} / {}): {:e} vs {:e}",
                p.id[i],
                u.len(),
                a.tail_start(),
                b.tail_start(),
                u[i],
                v[i]
            );
        }
    }
    assert_eq!(p.untouched, q.untouched);
    assert_eq!(p.frozen, q.frozen);
    assert_eq!(p.wall_xi, q.wall_xi);
}
