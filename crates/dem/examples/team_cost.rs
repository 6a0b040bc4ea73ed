//! What a parallel loop of the step costs through the team (`dem::team`): an empty post, and a
//! second half kick (v += h·F/m on three arrays) over 17,376 discs, the mean of case B1, in 68
//! chunks of 256 discs cut into two equal home runs.
//!
//! `cargo run --release -p sandslug-dem --example team_cost [THREADS]` (default 2) prints
//! microseconds per loop, the minimum over five rounds.

use std::time::Instant;

use dem::neighbor::CHUNK;
use dem::team::{self, Strided};

fn main() {
    let threads: usize = std::env::args()
        .nth(1)
        .map_or(2, |s| s.parse().expect("THREADS: a whole number"));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    pool.install(|| {
        dem::on_pool(|| {
            let wait = Instant::now();
            while team::members() < threads && wait.elapsed().as_secs_f64() < 1.0 {
                std::hint::spin_loop();
            }
            let n = 17_376;
            let nchunks = n / CHUNK + usize::from(n % CHUNK > 0);
            let m = team::members();
            let homes: Vec<_> = (0..m)
                .map(|t| t * nchunks / m..(t + 1) * nchunks / m)
                .collect();
            let mut v: Vec<Vec<f64>> = (0..6).map(|k| vec![k as f64; n]).collect();
            let (mut empty, mut kick) = (f64::INFINITY, f64::INFINITY);
            for _ in 0..5 {
                let reps = 20_000;
                let t = Instant::now();
                for _ in 0..reps {
                    let parts = Strided::chunks(&mut v[0][..], CHUNK);
                    team::run_homed(parts, homes.iter().cloned(), |c, x| {
                        std::hint::black_box((c, x.len()));
                    });
                }
                empty = empty.min(t.elapsed().as_secs_f64() / reps as f64 * 1e6);
                let t = Instant::now();
                for _ in 0..reps {
                    let (a, b) = v.split_at_mut(3);
                    let [vx, vy, om] = a else { unreachable!() };
                    let (fx, fy, tq) = (&b[0][..], &b[1][..], &b[2][..]);
                    let parts = (
                        Strided::chunks(&mut vx[..], CHUNK),
                        Strided::chunks(&mut vy[..], CHUNK),
                        Strided::chunks(&mut om[..], CHUNK),
                    );
                    team::run_homed(parts, homes.iter().cloned(), |c, (vx, vy, om)| {
                        let (lo, len) = (c * CHUNK, vx.len());
                        let (vy, om) = (&mut vy[..len], &mut om[..len]);
                        let (fx, fy, tq) = (&fx[lo..lo + len], &fy[lo..lo + len], &tq[lo..lo + len]);
                        for k in 0..len {
                            vx[k] += 1e-9 * fx[k];
                            vy[k] += 1e-9 * fy[k];
                            om[k] += 1e-9 * tq[k];
                        }
                    });
                }
                kick = kick.min(t.elapsed().as_secs_f64() / reps as f64 * 1e6);
            }
            println!(
                "{m} member(s): empty loop {empty:.2} µs, kick over {n} discs {kick:.2} µs (min of 5 rounds)"
            );
        })
    });
}
