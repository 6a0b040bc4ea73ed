//! `on_pool` keeps the pool's other workers looking for work while a loop of steps runs; loops
//! run at once from several threads on one pool must all finish (a helper must never hold up a
//! worker that another loop is waiting on), and a panic in a loop must reach its caller.

use std::sync::mpsc;
use std::time::Duration;

/// A loop of many small parallel passes, like the steps of a small case.
fn steps(seed: u64) -> u64 {
    use rayon::prelude::*;
    let mut v: Vec<u64> = (0..4096).map(|k| k ^ seed).collect();
    for _ in 0..300 {
        v.par_chunks_mut(256).for_each(|c| {
            for x in c {
                *x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
            }
        });
    }
    v.iter().fold(0, |a, &x| a ^ x)
}

#[test]
fn loops_run_at_once_on_one_pool_all_finish() {
    let pool = std::sync::Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap(),
    );
    let (tx, rx) = mpsc::channel();
    for t in 0..4u64 {
        let (tx, pool) = (tx.clone(), pool.clone());
        std::thread::spawn(move || {
            for r in 0..5 {
                let got = pool.install(|| dem::on_pool(|| steps(t * 10 + r)));
                assert_eq!(got, steps(t * 10 + r));
            }
            tx.send(t).unwrap();
        });
    }
    for _ in 0..4 {
        rx.recv_timeout(Duration::from_secs(120))
            .expect("a loop of steps did not finish: the helpers held up a worker");
    }
}

#[test]
fn a_panic_in_the_loop_reaches_the_caller() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        pool.install(|| dem::on_pool(|| -> u64 { panic!("boom") }))
    }));
    assert!(r.is_err());
    // The pool still works.
    assert_eq!(pool.install(|| dem::on_pool(|| steps(1))), steps(1));
}
