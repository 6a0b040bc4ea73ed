//! Fixed placement of a step's parallel loops: the pool's threads as a team whose member t
//! always takes the same contiguous run of chunks (a [`Cuts`]), in every loop of the step, as an
//! MPI rank keeps its own subdomain.
//!
//! With work stealing, which thread runs a chunk changes from loop to loop, so a chunk's discs
//! move from one core's cache to the other's several times per step. On this project's 2-core
//! VM that costs what the second core gives: a loop over 17,000 discs' eight arrays took 21 µs on
//! one thread, 12–13 µs on two threads that kept their halves, and 18–32 µs on two that swapped
//! halves every pass. Placement changes no result: each chunk's work and every reduction are
//! the same whichever thread runs them.

use std::any::Any;
use std::cell::{Cell, RefCell};
use std::ops::Range;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// A task as the members see it: member t calls it with t.
type Task = dyn Fn(usize) + Sync;

/// The team of one loop of steps ([`on_pool`]): its leader (member 0, the thread running the
/// loop) posts tasks, the helpers that have joined run them.
struct Team {
    /// Helpers that have joined; helper k (from 1) is member k.
    helpers: AtomicUsize,
    /// Bumped by the leader each time it posts a task.
    posted: AtomicU64,
    /// The posted task and the members it is for.
    task: Mutex<Option<(&'static Task, usize)>>,
    /// Members still running the posted task (the leader excepted).
    pending: AtomicUsize,
    /// The first panic of a helper in the posted task.
    panic: Mutex<Option<Box<dyn Any + Send>>>,
    /// Set when the loop of steps is over.
    stop: AtomicBool,
}

thread_local! {
    /// Whether this worker is running the body of an `on_pool` (its own loop of steps, or,
    /// nested in a helper, another one's).
    static IN_BODY: Cell<bool> = const { Cell::new(false) };
    /// Whether this worker is a helper of some team (a worker helps one team at a time: one
    /// that took a second helper's job while looking for work would leave the first's tasks
    /// undone while it ran the second's loop).
    static HELPING: Cell<bool> = const { Cell::new(false) };
    /// The team this thread leads, while it runs a loop of steps.
    static LEADS: RefCell<Option<Arc<Team>>> = const { RefCell::new(None) };
}

/// Run `f` on a worker thread of the rayon pool and return its result, with the pool's other
/// workers as a team for the parallel loops of the step ([`run_homed`]). A loop of steps run through
/// this starts each parallel loop from inside the pool instead of handing it over from an
/// outside thread and waiting (a cross-thread wake-up per loop, several loops per step; case
/// B1, 8,000 steps, 1 thread: 16.1 -> 13.4 s).
///
/// While `f` runs, every other worker of the pool joins the team and stays awake: it runs the
/// team's tasks as they are posted, and between them looks for rayon work (`rayon::yield_now`,
/// which runs the rebuild's parallel loops), instead of going to sleep between loops: on a VM
/// waking a sleeping worker can cost as much as a loop. The idle workers therefore use their
/// CPUs fully, as MPI ranks polling do. Results do not depend on the team (the same fixed
/// chunks, reduced in the same order).
pub fn on_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    /// On drop: tells the helpers to stop (so that a panic in `f` does not leave them spinning
    /// and the scope waiting for them) and restores the worker's flag and team.
    struct Done<'a>(&'a Team, bool, Option<Arc<Team>>);
    impl Drop for Done<'_> {
        fn drop(&mut self) {
            self.0.stop.store(true, Ordering::Release);
            IN_BODY.set(self.1);
            LEADS.set(self.2.take());
        }
    }
    let team = Arc::new(Team {
        helpers: AtomicUsize::new(0),
        posted: AtomicU64::new(0),
        task: Mutex::new(None),
        pending: AtomicUsize::new(0),
        panic: Mutex::new(None),
        stop: AtomicBool::new(false),
    });
    let mut out = None;
    rayon::scope(|s| {
        let _done = Done(
            &team,
            IN_BODY.replace(true),
            LEADS.replace(Some(team.clone())),
        );
        for _ in 1..rayon::current_num_threads() {
            let team = &team;
            s.spawn(move |_| {
                // Only a worker outside every body helps: one inside a body (waiting in a join
                // of its loop of steps) must return to it, or that loop, and any other one
                // waiting on it, could never finish.
                if IN_BODY.get() || HELPING.get() || team.stop.load(Ordering::Acquire) {
                    return;
                }
                HELPING.set(true);
                help(team);
                HELPING.set(false);
            });
        }
        out = Some(f());
    });
    out.expect("rayon::scope runs its body")
}

/// A helper's loop: join the team, run its tasks, look for rayon work in between.
fn help(team: &Team) {
    let me = team.helpers.fetch_add(1, Ordering::AcqRel) + 1;
    let mut seen = team.posted.load(Ordering::Acquire);
    let mut idle = 0;
    // A task posted before this helper joined is not for it (the leader counted the members
    // when it posted); one posted since is seen below.
    while !team.stop.load(Ordering::Acquire) {
        let posted = team.posted.load(Ordering::Acquire);
        if posted != seen {
            seen = posted;
            let task = *team.task.lock().unwrap_or_else(|e| e.into_inner());
            if let Some((task, members)) = task {
                if me < members {
                    if let Err(e) = catch_unwind(AssertUnwindSafe(|| task(me))) {
                        let mut first = team.panic.lock().unwrap_or_else(|e| e.into_inner());
                        first.get_or_insert(e);
                    }
                    team.pending.fetch_sub(1, Ordering::AcqRel);
                }
            }
            idle = 0;
            continue;
        }
        if rayon::yield_now() == Some(rayon::Yield::Executed) {
            idle = 0;
        } else {
            idle = pause(idle);
        }
    }
}

/// One round of waiting: a spin, and every 64th round the CPU handed to the OS, so that a team
/// with more threads than the machine has CPUs still moves on (its members take turns).
/// Returns the next round's count.
#[inline]
fn pause(round: u32) -> u32 {
    if round % 64 == 63 {
        std::thread::yield_now();
    } else {
        std::hint::spin_loop();
    }
    round.wrapping_add(1)
}

/// The number of members of the calling thread's team: 1 and the helpers that have joined
/// (only grows), or 1 outside a loop of steps run by [`on_pool`].
pub fn members() -> usize {
    LEADS.with_borrow(|t| {
        t.as_ref()
            .map_or(1, |t| 1 + t.helpers.load(Ordering::Acquire))
    })
}

/// Call `task(t)` for every member t of the calling thread's team, member t on its own thread
/// (the same thread for the same t throughout the loop of steps); returns once every call has.
/// A panic in any call reaches the caller once all have returned.
fn run_members<'a>(task: &'a (dyn Fn(usize) + Sync + 'a)) {
    let team = LEADS.with_borrow(|t| t.clone());
    let Some(team) = team else {
        return task(0);
    };
    let members = 1 + team.helpers.load(Ordering::Acquire);
    if members == 1 {
        return task(0);
    }
    /// Waits, on return and on unwind alike, until no helper runs the task any more.
    struct Wait<'a>(&'a Team);
    impl Drop for Wait<'_> {
        fn drop(&mut self) {
            let mut round = 0;
            while self.0.pending.load(Ordering::Acquire) != 0 {
                round = pause(round);
            }
            *self.0.task.lock().unwrap_or_else(|e| e.into_inner()) = None;
        }
    }
    // SAFETY: the reference is given a 'static lifetime only to be handed to the helpers
    // through `team.task`. A helper calls it only for a task posted while it is a member, and
    // counts `pending` down after its call has returned (or unwound); `Wait`, dropped before
    // this function returns or unwinds, spins until `pending` is 0 and then clears the task.
    // So every call through the reference ends while `task` is still borrowed, and no helper
    // can reach it afterwards (a helper reads the task only after `posted` changes, and the
    // next post stores a new one first).
    let forever: &'static Task =
        unsafe { std::mem::transmute::<&'a (dyn Fn(usize) + Sync + 'a), &'static Task>(task) };
    team.pending.store(members - 1, Ordering::Release);
    *team.task.lock().unwrap_or_else(|e| e.into_inner()) = Some((forever, members));
    team.posted.fetch_add(1, Ordering::AcqRel);
    {
        let _wait = Wait(&team);
        task(0);
    }
    let panic = team.panic.lock().unwrap_or_else(|e| e.into_inner()).take();
    if let Some(e) = panic {
        resume_unwind(e);
    }
}

/// A member's home run of parts, `lo..hi` packed in one word: the member takes parts from the
/// front, the others, once out of their own, from the back.
#[repr(align(128))]
struct Home(AtomicU64);

impl Home {
    fn new(r: &Range<usize>) -> Self {
        Home(AtomicU64::new(pack(r.start, r.end)))
    }

    /// Parts left.
    fn left(&self) -> usize {
        let (lo, hi) = unpack(self.0.load(Ordering::Acquire));
        hi.saturating_sub(lo)
    }

    /// Claim the front part (`front`) or the back one; `None` once the run is empty.
    fn claim(&self, front: bool) -> Option<usize> {
        let mut v = self.0.load(Ordering::Acquire);
        loop {
            let (lo, hi) = unpack(v);
            if lo >= hi {
                return None;
            }
            let (next, got) = if front {
                (pack(lo + 1, hi), lo)
            } else {
                (pack(lo, hi - 1), hi - 1)
            };
            match self
                .0
                .compare_exchange_weak(v, next, Ordering::AcqRel, Ordering::Acquire)
            {
                Ok(_) => return Some(got),
                Err(now) => v = now,
            }
        }
    }
}

fn pack(lo: usize, hi: usize) -> u64 {
    (lo as u64) | ((hi as u64) << 32)
}

fn unpack(v: u64) -> (usize, usize) {
    ((v & 0xffff_ffff) as usize, (v >> 32) as usize)
}

/// A part and its result, for the one member that claimed its index.
struct Slot<P, R>(std::cell::UnsafeCell<(Option<P>, Option<R>)>);

// SAFETY: `run_homed` reaches a slot only through the index a member has just claimed, and
// every index is claimed at most once, so no two threads ever access one slot; P and R are
// Send, so moving them to that thread and back is sound.
unsafe impl<P: Send, R: Send> Sync for Slot<P, R> {}

/// Run `f` on every part and return the results in part order. Member t of the team first runs
/// the parts of its home run `homes[t]` (ascending, disjoint runs covering every part), front
/// to back; once out of its own it takes what is left of the others', from the back of the
/// fullest. So while the estimate behind the runs holds, each member keeps its parts from loop
/// to loop (and their data in its cache); where it does not, only the parts on either side of
/// where two members meet change hands. Every part runs once, whatever the number of members.
/// Panics in `f` reach the caller once every part has run. Allocates the runs, the slots and
/// the results (a few small blocks per loop, as the callers' `parts` do; whole b1 on 1 thread
/// took 12.47 s before the team and 12.51 s with it).
pub fn run_homed<P: Send, R: Send>(
    parts: Vec<P>,
    homes: &[Range<usize>],
    f: impl Fn(P) -> R + Sync,
) -> Vec<R> {
    let n = parts.len();
    if n <= 1 || members() == 1 {
        return parts.into_iter().map(f).collect();
    }
    assert!(n < u32::MAX as usize, "{n} parts");
    let runs: Vec<Home> = homes.iter().map(Home::new).collect();
    assert_eq!(
        runs.iter().map(Home::left).sum::<usize>(),
        n,
        "the home runs must cover every part once"
    );
    let slots: Vec<Slot<P, R>> = parts
        .into_iter()
        .map(|p| Slot(std::cell::UnsafeCell::new((Some(p), None))))
        .collect();
    let work = |i: usize| {
        // SAFETY: `i` was just claimed by this member, from a home run: the runs are disjoint,
        // and a claim moves the run's front or back past `i` atomically, so no other claim
        // returns `i` (see `Slot`'s Sync).
        let slot = unsafe { &mut *slots[i].0.get() };
        if let Some(p) = slot.0.take() {
            slot.1 = Some(f(p));
        }
    };
    run_members(&|me| {
        if let Some(home) = runs.get(me) {
            while let Some(i) = home.claim(true) {
                work(i);
            }
        }
        // Then from the back of whichever run has the most left.
        while let Some(victim) = runs
            .iter()
            .filter(|r| r.left() > 0)
            .max_by_key(|r| r.left())
        {
            if let Some(i) = victim.claim(false) {
                work(i);
            }
        }
    });
    slots
        .into_iter()
        .map(|s| s.0.into_inner().1.expect("every part runs once"))
        .collect()
}

/// Where the members' runs of chunks begin: member t takes chunks `at[t]..at[t + 1]`, the last
/// one everything from its start on.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Cuts {
    at: Vec<usize>,
}

impl Cuts {
    /// Cut `costs.len()` chunks into `members` runs of about equal total cost (each run ends
    /// at the first chunk where the running cost reaches its share).
    pub fn balance(&mut self, costs: impl Iterator<Item = f64> + Clone, members: usize) {
        let members = members.max(1);
        let total: f64 = costs.clone().sum();
        self.at.clear();
        self.at.push(0);
        let mut run = 0.0;
        let mut t = 1;
        for (c, cost) in costs.enumerate() {
            if t >= members {
                break;
            }
            run += cost;
            while t < members && run >= total * t as f64 / members as f64 {
                self.at.push(c + 1);
                t += 1;
            }
        }
        let end = *self.at.last().unwrap_or(&0);
        while self.at.len() < members {
            self.at.push(end);
        }
    }

    /// Members of the cut (1 before any [`Cuts::balance`]).
    pub fn members(&self) -> usize {
        self.at.len().max(1)
    }

    /// The chunks of member `t` among `nchunks`.
    pub fn chunks(&self, t: usize, nchunks: usize) -> Range<usize> {
        let lo = self.at.get(t).copied().unwrap_or(0).min(nchunks);
        let hi = if t + 1 >= self.members() {
            nchunks
        } else {
            self.at[t + 1].min(nchunks)
        };
        lo..hi.max(lo)
    }

    /// Every member's chunks among `nchunks` (the home runs of [`run_homed`]).
    pub fn homes(&self, nchunks: usize) -> Vec<Range<usize>> {
        (0..self.members())
            .map(|t| self.chunks(t, nchunks))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balance_splits_by_cost() {
        let mut cuts = Cuts::default();
        cuts.balance([4.0, 1.0, 1.0, 1.0, 1.0].into_iter(), 2);
        assert_eq!(cuts.chunks(0, 5), 0..1);
        assert_eq!(cuts.chunks(1, 5), 1..5);
        cuts.balance([1.0; 8].into_iter(), 4);
        let runs: Vec<_> = (0..4).map(|t| cuts.chunks(t, 8)).collect();
        assert_eq!(runs, vec![0..2, 2..4, 4..6, 6..8]);
        // More chunks later than at the cut: the last member takes them.
        assert_eq!(cuts.chunks(3, 10), 6..10);
        // Fewer: the runs shrink, none reaches past the end.
        assert_eq!(cuts.chunks(2, 3), 3..3);
        cuts.balance(std::iter::empty(), 3);
        assert_eq!(cuts.chunks(0, 4), 0..0);
        assert_eq!(cuts.chunks(2, 4), 0..4);
    }

    #[test]
    fn run_homed_runs_each_part_once_whatever_the_homes() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        for (parts, homes) in [
            (1usize, vec![0..1, 1..1]),
            (5, vec![0..2, 2..5]),
            (9, vec![0..9, 9..9]),
            (9, vec![0..0, 0..1, 1..9]),
            (20, vec![0..3, 3..11, 11..20]),
        ] {
            let want: Vec<_> = (0..parts).map(|p| p * 10).collect();
            assert_eq!(
                pool.install(|| run_homed((0..parts).collect(), &homes, |p| p * 10)),
                want
            );
            let out = pool.install(|| {
                on_pool(|| {
                    let mut last = None;
                    for _ in 0..200 {
                        last = Some(run_homed((0..parts).collect(), &homes, |p| p * 10));
                    }
                    last
                })
            });
            assert_eq!(out, Some(want));
        }
    }
}
