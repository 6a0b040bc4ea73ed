//! The engine's three kernels alone, on a jittered periodic lattice of 100 × 100 discs at
//! spacing 0.99 D (each disc touches its four neighbours; the list also holds the diagonals,
//! within the skin): the pair pass in ns per list entry, the two integration passes of a step in
//! ns per disc, and a rebuild (with its force pass subtracted) in ns per disc; min and median of
//! 15 rounds each. The state is fixed, so two builds compare without the noise of a whole run.
//! (The pair passes repeat without a drift, so the touching pairs' histories grow and they all
//! slide.)
//!
//! Usage: `cargo run --release -p sandslug-dem --example pair_kernel [THREADS] [SIDE] [KERNEL]`
//! (default 1 thread, a lattice of SIDE = 100 discs square, KERNEL `auto`, the fastest this
//! processor runs, or `scalar`, `avx2`, `avx512`, `neon`). Each round does the same work
//! whatever the size, so a larger SIDE gives fewer passes per round. The lattice is no guide to
//! the choice between the passes: its pattern of touching and non-touching entries repeats from
//! row to row, so the scalar pass's branch on it is well predicted, where in a run the pattern
//! is irregular (`sandslug bench` measures whole runs).
#[path = "../tests/common/mod.rs"]
mod common;
use common::D;
use dem::*;
use std::time::Instant;

fn main() {
    let arg = |k: usize, default: usize| match std::env::args().nth(k).map(|a| a.parse::<usize>()) {
        None => default,
        Some(Ok(t)) if t > 0 => t,
        _ => {
            eprintln!("usage: pair_kernel [THREADS] [SIDE] [KERNEL], THREADS and SIDE positive whole numbers");
            std::process::exit(2);
        }
    };
    let (threads, side) = (arg(1, 1), arg(2, 100));
    let name = std::env::args().nth(3).unwrap_or_else(|| "auto".into());
    let kernel = Kernel::from_name(&name).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let spec = common::lattice(side, side, 3);
    // The same work per round whatever the size.
    let scale = |reps: usize| (reps * 10_000 / (side * side)).max(1);
    let mut w = World::new(spec).unwrap();
    Pipeline::new().prepare(&mut w).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let entries = w.neighbors.entries();
    let n = w.len();
    let mut stats = Vec::new();
    let mut records = Vec::new();
    let period = w.walls.lateral.period();
    pool.install(|| dem::on_pool(|| {
        // The pool's other threads join the team as they start.
        let wait = Instant::now();
        while dem::team_members() < threads && wait.elapsed().as_secs_f64() < 1.0 {
            std::hint::spin_loop();
        }
        // Each thread its run of chunks, by the step's own estimate (from the touching counts of
        // the previous pass, as a step does).
        let mut cuts = dem::Cuts::default();
        let mut times = Vec::new();
        for _ in 0..15 {
            cuts.balance(
                pairs::chunk_costs(kernel, &w.neighbors.chunks, &stats, n),
                dem::team_members(),
            );
            let reps = scale(400);
            pairs::fill_records(kernel, w.particles(), (0, n), &mut records, &cuts);
            let t = Instant::now();
            for _ in 0..reps {
                let (particles, neighbors, params) = w.split_mut();
                pairs::pair_forces(
                    kernel,
                    particles,
                    n,
                    &mut neighbors.chunks,
                    &params.pair,
                    D,
                    period,
                    params.dt,
                    &cuts,
                    &mut stats,
                    &records,
                );
            }
            let ns = t.elapsed().as_secs_f64() / (reps * entries) as f64 * 1e9;
            times.push(ns);
        }
        times.sort_by(f64::total_cmp);
        // The quickest pair pass, subtracted from each rebuild-and-force pass below [ns].
        let pair_ns = times[0] * entries as f64;
        let touching: u64 = stats.iter().map(|s| s.contacts).sum();
        println!(
            "pairs ({}): min {:.2}, median {:.2} ns per entry ({entries} entries, {touching} touching, {n} discs)",
            kernel.name(), times[0], times[7]
        );
        // The two integration passes of a step (kick and drift, then kick), ns per disc.
        let fr = integrate::Frontier {
            y_star: f64::INFINITY,
            shift: (0.0, 0.0),
            reach: D,
            tol2: 0.0,
        };
        let mut times = Vec::new();
        for _ in 0..15 {
            let reps = scale(400);
            let t = Instant::now();
            for _ in 0..reps {
                let rec = kernel.uses_records().then_some(&mut records[..]);
                integrate::kick_drift(
                    kernel,
                    w.particles_mut(),
                    n,
                    &cuts,
                    (1e-12, 1e-12, false),
                    1e-12,
                    fr,
                    rec,
                );
                integrate::kick(w.particles_mut(), n, &cuts, 1e-12, 1e-12);
            }
            times.push(t.elapsed().as_secs_f64() / (reps * n) as f64 * 1e9);
        }
        times.sort_by(f64::total_cmp);
        println!("integrate: min {:.2}, median {:.2} ns per disc", times[0], times[7]);
        // A rebuild and a force pass (Pipeline::prepare), less the force pass: the rebuild.
        let mut pipe = Pipeline::new();
        let mut times = Vec::new();
        for _ in 0..15 {
            let reps = scale(32);
            let t = Instant::now();
            for _ in 0..reps {
                pipe.prepare(&mut w).unwrap();
            }
            times.push(t.elapsed().as_secs_f64() / reps as f64 * 1e9 - pair_ns);
        }
        times.sort_by(f64::total_cmp);
        println!(
            "rebuild: min {:.1}, median {:.1} ns per disc",
            times[0] / n as f64,
            times[7] / n as f64
        );
    }));
}
