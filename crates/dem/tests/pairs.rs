//! The pair pass (each pair once, both discs served, chunks of discs coloured by how far their
//! entries reach) against brute force over all pairs, on columns where entries cross one and two
//! chunk boundaries and the periodic seam; the same bits on 1 and 2 threads; and the same bits
//! from every kernel this processor runs and the scalar pass.

mod common;
use common::*;
use dem::*;

/// Force x, force y and torque of each disc [N, N, N·m].
type Loads = Vec<[f64; 3]>;
/// Touching pairs (i < j) with their history ξ [m].
type Contacts = Vec<(usize, usize, f64)>;

/// Forces, torques and histories of every touching pair by brute force, from the fresh state
/// (all histories zero): what the first force evaluation must give.
fn brute(w: &World) -> (Loads, Contacts) {
    let p = w.synced_particles().expect("positions current");
    let n = p.n_local;
    let width = w.walls.lateral.period().unwrap();
    let r = 0.5 * D;
    let mut f = vec![[0.0; 3]; n];
    let mut xis = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let dx = neighbor::min_image(p.x[j] - p.x[i], width);
            let dy = p.y[j] - p.y[i];
            let d = (dx * dx + dy * dy).sqrt();
            if d >= D {
                continue;
            }
            let inv = 1.0 / d;
            let nrm = Vec2::new(dx * inv, dy * inv);
            let u = Vec2::new(p.vx[i] - p.vx[j], p.vy[i] - p.vy[j]);
            let spin = r * (p.omega[i] + p.omega[j]);
            let mut xi = 0.0;
            let (fc, ft) = w
                .params()
                .pair
                .force(D - d, nrm, u, spin, w.params().dt, &mut xi);
            f[i][0] += fc.x;
            f[i][1] += fc.y;
            f[i][2] += r * ft;
            f[j][0] -= fc.x;
            f[j][1] -= fc.y;
            f[j][2] += r * ft;
            xis.push((i, j, xi));
        }
    }
    (f, xis)
}

fn check_against_brute_force(cols: usize, rows: usize, reach: usize) {
    let mut w = World::new(lattice(cols, rows, 7)).unwrap();
    Pipeline::new().prepare(&mut w).unwrap();
    assert!(
        w.neighbors.reach() >= reach,
        "the case must reach {reach} chunks ahead: {}",
        w.neighbors.reach()
    );
    let (f, xis) = brute(&w);
    assert!(xis.len() > 3 * w.len() / 2, "{} contacts", xis.len());
    assert_eq!(w.out.pair_contacts as usize, xis.len());
    let p = w.synced_particles().expect("positions current");
    let scale = f
        .iter()
        .flat_map(|a| a.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for (i, fi) in f.iter().enumerate() {
        let got = [p.fx[i], p.fy[i], p.tq[i]];
        for k in 0..3 {
            // The same terms summed in another order.
            assert!(
                (got[k] - fi[k]).abs() <= 1e-13 * scale,
                "disc {i} component {k}: {} vs {} (scale {scale:e})",
                got[k],
                fi[k]
            );
        }
        assert!(!p.untouched[i], "disc {i} is touching");
    }
    // Each contact's history, once, bit for bit.
    for &(i, j, xi) in &xis {
        assert_eq!(w.neighbors.history(i, j), Some(xi), "pair {i}-{j}");
    }
}

#[test]
fn pair_forces_match_brute_force_with_entries_one_chunk_ahead() {
    // Rows of 60 discs: a chunk of 256 discs reaches into the next.
    check_against_brute_force(60, 40, 1);
}

#[test]
fn pair_forces_match_brute_force_with_entries_several_chunks_ahead() {
    // Rows of 1500 discs, longer than a chunk: the row above lies several chunks ahead, so the
    // pair pass colours writer units of more than one chunk (reach 4 or more).
    check_against_brute_force(1500, 3, 4);
}

#[test]
fn pair_forces_are_the_same_bits_on_one_two_and_three_threads() {
    // Through `on_pool`, as a run steps: the pool's threads form a team, each taking its own run
    // of chunks in every loop of the step.
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            dem::on_pool(|| {
                let mut w = World::new(lattice(1500, 3, 9)).unwrap();
                let mut pipe = Pipeline::new();
                for _ in 0..200 {
                    pipe.step(&mut w).unwrap();
                }
                let p = w.synced_particles().expect("positions current");
                let bits: Vec<u64> = [&p.x, &p.y, &p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.tq]
                    .iter()
                    .flat_map(|a| a.iter().map(|v| v.to_bits()))
                    .collect();
                (bits, w.neighbors.builds)
            })
        })
    };
    let (a, builds) = run(1);
    assert!(builds > 1, "{builds} rebuilds");
    assert_eq!(a, run(2).0);
    assert_eq!(a, run(3).0);
}

/// The state after `steps` steps of `w` with `kernel` on `threads` threads, as bits: positions,
/// velocities, spins, forces, torques, every list entry's history, the target's impulse and the
/// largest overlap.
fn bits_after(mut w: World, kernel: Kernel, steps: usize, threads: usize) -> Vec<u64> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        dem::on_pool(|| {
            let mut pipe = Pipeline::new();
            pipe.kernel = kernel;
            for _ in 0..steps {
                pipe.step(&mut w).unwrap();
            }
        })
    });
    let p = w.synced_particles().expect("positions current");
    let mut bits: Vec<u64> = [&p.x, &p.y, &p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.tq]
        .iter()
        .flat_map(|a| a.iter().map(|v| v.to_bits()))
        .collect();
    bits.extend(
        w.neighbors
            .chunks
            .iter()
            .flat_map(|c| c.xi.iter().map(|v| v.to_bits())),
    );
    bits.push(w.impulses.target.to_bits());
    bits.push(w.out.peak_overlap.to_bits());
    bits
}

/// One pair pass over `w` with `kernel`, after a scalar pass that gives each chunk its touching
/// count (which picks the pass): the chunks' outcomes bar the pass taken.
fn pass_stats(mut w: World, kernel: Kernel) -> Vec<(f64, (u32, u32), u64)> {
    let mut stats = Vec::new();
    let period = w.walls.lateral.period();
    let n = w.len();
    let mut records = Vec::new();
    for k in [Kernel::scalar(), kernel] {
        let (particles, neighbors, params) = w.split_mut();
        let cuts = dem::Cuts::default();
        pairs::fill_records(k, particles, (0, n), &mut records, &cuts);
        pairs::pair_forces(
            k,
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
    stats
        .iter()
        .map(|s| (s.max_overlap, s.at, s.contacts))
        .collect()
}

/// The vector kernels this processor runs; the others are named as skipped in the test's
/// output, so that a run on a machine without them cannot be mistaken for a comparison.
fn vector_kernels() -> Vec<Kernel> {
    let mut runs = Vec::new();
    for isa in dem::simd::Isa::ALL {
        if isa == dem::simd::Isa::Scalar {
            continue;
        }
        match Kernel::new(isa) {
            Some(k) => runs.push(k),
            None => eprintln!("skipped: the {isa} kernel (this processor lacks it)"),
        }
    }
    runs
}

#[test]
fn every_kernel_gives_the_scalar_passs_bits() {
    let column = || {
        // A column striking the target between frictional side walls.
        let (pos, jitter) = random_box(1200, 20.0 * D, 150.0 * D, 20.0, 4);
        let vel: Vec<Vec2> = jitter.iter().map(|u| *u + Vec2::new(0.0, -150.0)).collect();
        let walls = Lateral::Walls { width: 20.0 * D };
        World::new(spec(pos, vel, 0.8, 0.7, walls)).unwrap()
    };
    // Periodic lattices jostled into sliding contacts: rows of 60 discs (entries one chunk
    // ahead) and of 1500 (several chunks ahead), both across the periodic seam.
    let narrow = || World::new(lattice(60, 40, 5)).unwrap();
    let wide = || World::new(lattice(1500, 3, 9)).unwrap();
    let reference = [
        bits_after(narrow(), Kernel::scalar(), 300, 1),
        bits_after(wide(), Kernel::scalar(), 300, 1),
        bits_after(column(), Kernel::scalar(), 3000, 1),
    ];
    for kernel in vector_kernels() {
        for threads in [1, 2, 3] {
            let name = kernel.name();
            eprintln!("compared: the {name} kernel on {threads} threads");
            let got = bits_after(narrow(), kernel, 300, threads);
            assert!(
                got == reference[0],
                "narrow lattice: {name} on {threads} threads differs"
            );
            let got = bits_after(wide(), kernel, 300, threads);
            assert!(
                got == reference[1],
                "wide lattice: {name} on {threads} threads differs"
            );
            let got = bits_after(column(), kernel, 3000, threads);
            assert!(
                got == reference[2],
                "column: {name} on {threads} threads differs"
            );
        }
        // Each chunk's largest overlap, where it is and the touching count (the overlap
        // guard's report), likewise.
        let mut w = wide();
        Pipeline::new().prepare(&mut w).unwrap();
        let a = pass_stats(w.clone(), kernel);
        assert!(a.iter().all(|s| s.2 > 0), "every chunk touches");
        assert_eq!(a, pass_stats(w, Kernel::scalar()), "{}", kernel.name());
    }
}
