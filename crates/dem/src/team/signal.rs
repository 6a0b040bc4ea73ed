//! How the team's threads wait for one another: spin briefly, then park until rung.
//!
//! A [`Bell`] belongs to one waiting thread. The waiter spins on its condition for
//! [`SPIN_ROUNDS`] rounds (some hundred µs, long enough to cover the gaps between the parallel
//! loops of one step, so a step's posts seldom pay a wake-up), then raises its `sleeping` flag and parks.
//! Whoever makes the condition true rings the bell afterwards: one load of a line the waiter
//! writes only when it goes to sleep, so ringing a thread that is awake costs next to nothing.
//!
//! No wake-up is lost (the two sides are Dekker's pattern, made sound by a sequentially
//! consistent fence on each side): the waiter stores `sleeping = true`, fences, then reads the
//! condition; the ringer makes the condition true, fences, then reads `sleeping`. Of the two
//! fences one comes first in their single total order, so either the waiter's read sees the
//! condition or the ringer's read sees the flag and unparks the waiter. An unpark that comes
//! before the park leaves the thread's token set, so the park returns at once; a spurious
//! wake-up only makes the waiter check its condition again. `tests::loom_*` check the protocol
//! under every interleaving loom explores (`RUSTFLAGS="--cfg loom" cargo test -p sandslug-dem
//! --release --lib loom`).

#[cfg(loom)]
use loom::sync::atomic::{fence, AtomicBool, Ordering};
#[cfg(loom)]
use loom::thread::{current, park, Thread};
#[cfg(not(loom))]
use std::sync::atomic::{fence, AtomicBool, Ordering};
#[cfg(not(loom))]
use std::thread::{current, park, Thread};

/// Rounds a waiter spins before it parks. One round is a check of the condition and a
/// `spin_loop` hint (a `pause`: about 10–40 ns on current x86-64 cores), so this is a few
/// hundred µs at most (8192 rounds took 0.26 ms on the AMD EPYC VM of `docs/performance.md`).
/// That covers the leader's serial work inside a rebuild of tens of thousands of discs: with
/// 2048 rounds a helper parked about six times per rebuild in the dense benchmark (13,727
/// futex calls over its 24,000 steps, 3,000 with 8192), and each wake-up costs the step about
/// 25 µs on that VM (a park/unpark round trip). Under loom, one round: the model checker
/// explores the park either way.
#[cfg(not(loom))]
pub(super) const SPIN_ROUNDS: u32 = 8192;
#[cfg(loom)]
pub(super) const SPIN_ROUNDS: u32 = 1;

/// One thread's doorbell.
pub(super) struct Bell {
    /// Set by the owner just before it parks, cleared when it wakes.
    sleeping: AtomicBool,
    /// The owner.
    thread: Thread,
}

impl Bell {
    /// A bell for the calling thread.
    pub(super) fn for_current() -> Self {
        Bell {
            sleeping: AtomicBool::new(false),
            thread: current(),
        }
    }

    /// A bell for `thread` (the loom model makes the helper's bell on the leader's side).
    #[cfg(all(test, loom))]
    fn for_thread(thread: Thread) -> Self {
        Bell {
            sleeping: AtomicBool::new(false),
            thread,
        }
    }

    /// Wait on the owner's thread until `ready()` holds: spin, running `between(round)` after
    /// each unsuccessful round (it may spin or yield to other work), then park until rung. Only
    /// the owner may call this. `ready` must read with `Acquire` what the ringer wrote with
    /// `Release` (or stronger) before [`Bell::ring`].
    pub(super) fn wait(&self, ready: impl Fn() -> bool, mut between: impl FnMut(u32)) {
        for round in 0..SPIN_ROUNDS {
            if ready() {
                return;
            }
            between(round);
        }
        loop {
            self.sleeping.store(true, Ordering::Relaxed);
            fence(Ordering::SeqCst);
            if ready() {
                self.sleeping.store(false, Ordering::Relaxed);
                return;
            }
            park();
            self.sleeping.store(false, Ordering::Relaxed);
            if ready() {
                return;
            }
        }
    }

    /// Wake the owner if it sleeps. Call after making the owner's condition true.
    pub(super) fn ring(&self) {
        fence(Ordering::SeqCst);
        if self.sleeping.load(Ordering::Relaxed) {
            self.thread.unpark();
        }
    }
}

#[cfg(all(test, loom))]
mod tests {
    //! The post/done protocol of the team (mod.rs) on loom's atomics: a leader posts an epoch
    //! and rings its helper, the helper waits for it, runs the task and writes the epoch into
    //! its done line, then rings the leader, who waits for that; at the end the leader sets
    //! `stop` and rings again. Loom explores the interleavings (with parks) and fails on a lost
    //! wake-up (a thread parked for ever: a deadlock) or a task that runs twice or not at all.
    //! No thread joins or blocks on anything but a park (loom's unpark would wake a thread
    //! blocked on anything, which std's does not).
    use super::*;
    use loom::sync::atomic::{AtomicU64, AtomicUsize};
    use loom::sync::Arc;
    use std::sync::OnceLock;

    struct Shared {
        post: AtomicU64,
        done: AtomicU64,
        stop: AtomicBool,
        runs: AtomicUsize,
        /// The helper's bell, made by the leader from the helper's handle and published by
        /// `ready` (Release/Acquire, so that loom sees it made before the helper uses it).
        helper: OnceLock<Bell>,
        ready: AtomicBool,
    }

    fn helper(s: &Shared, leader: &Bell) {
        while !s.ready.load(Ordering::Acquire) {
            loom::thread::yield_now();
        }
        let bell = s.helper.get().unwrap();
        let mut seen = 0;
        loop {
            bell.wait(
                || s.stop.load(Ordering::Acquire) || s.post.load(Ordering::Acquire) != seen,
                |_| loom::thread::yield_now(),
            );
            let epoch = s.post.load(Ordering::Acquire);
            if epoch == seen {
                return;
            }
            seen = epoch;
            s.runs.fetch_add(1, Ordering::Relaxed);
            s.done.store(epoch, Ordering::Release);
            leader.ring();
        }
    }

    /// Every interleaving with at most three preemptions (loom's bound; unbounded, two posts
    /// take hours), which covers the lost wake-up: it needs one.
    fn protocol(posts: u64) {
        let mut model = loom::model::Builder::new();
        model.preemption_bound = Some(3);
        model.check(move || {
            let s = Arc::new(Shared {
                post: AtomicU64::new(0),
                done: AtomicU64::new(0),
                stop: AtomicBool::new(false),
                runs: AtomicUsize::new(0),
                helper: OnceLock::new(),
                ready: AtomicBool::new(false),
            });
            let leader = Arc::new(Bell::for_current());
            let (hs, hl) = (s.clone(), leader.clone());
            let h = loom::thread::spawn(move || helper(&hs, &hl));
            let _ = s.helper.set(Bell::for_thread(h.thread().clone()));
            s.ready.store(true, Ordering::Release);
            let bell = s.helper.get().unwrap();
            for epoch in 1..=posts {
                s.post.store(epoch, Ordering::Release);
                bell.ring();
                leader.wait(
                    || s.done.load(Ordering::Acquire) == epoch,
                    |_| loom::thread::yield_now(),
                );
                assert_eq!(s.runs.load(Ordering::Relaxed), epoch as usize);
            }
            s.stop.store(true, Ordering::Release);
            bell.ring();
        });
    }

    #[test]
    fn loom_one_post_and_stop() {
        protocol(1);
    }

    #[test]
    fn loom_two_posts_and_stop() {
        protocol(2);
    }
}
