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
use std::sync::atomic::{AtomicBool, AtomicPtr, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

mod parts;
mod signal;

pub(crate) use parts::{chunked, Each, Indices, Parts, Runs, Strided};
use signal::Bell;

/// A task as the members see it: member t calls it with t.
type Task = dyn Fn(usize) + Sync;

/// Bits of [`Post::word`] that hold the members of the post (the rest is its epoch).
const MEMBER_BITS: u32 = 16;

/// What the leader posts, in one cache line that every helper reads and only the leader writes.
#[repr(align(128))]
struct Post {
    /// `epoch << MEMBER_BITS | members`: bumped (Release) by the leader once `task` is set.
    word: AtomicU64,
    /// The leader's reference to the posted task (on its stack while the task runs).
    task: AtomicPtr<&'static Task>,
}

/// A cache line of its own for one helper: its progress, written only by that helper, and its
/// bell, which the leader rings after each post.
#[repr(align(128))]
struct Done {
    /// The epoch of the last post this helper has finished.
    epoch: AtomicU64,
    /// Set by the helper when it joins, before it first waits.
    bell: OnceLock<Bell>,
}

/// The team of one loop of steps ([`on_pool`]): its leader (member 0, the thread running the
/// loop) posts tasks, the helpers that have joined run them.
///
/// A post and its completion cost one exchange of cache lines each way: the leader writes
/// the post's line, each helper waiting on it reads it, runs the task and writes the epoch into
/// its own `done` line, which the leader waits on. Waiting is a short spin and then a park
/// (`signal.rs`), so a helper uses no CPU between loops that are far apart (the leader's serial
/// work: output rows, guards, profiles) nor while the caller is idle.
struct Team {
    post: Post,
    /// The leader's bell, rung by each helper when it finishes a post.
    leader: Bell,
    /// Helper k (member k, from 1) writes the epoch of each post it has finished into
    /// `done[k - 1]`.
    done: Vec<Done>,
    /// Each member's home run in the loop posted last (see [`run_homed`]).
    homes: Vec<Home>,
    /// Helpers that have joined; helper k (from 1) is member k.
    helpers: AtomicUsize,
    /// Set by a helper whose task panicked (the panic is in `panic`).
    panicked: AtomicBool,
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
    /// Whether this thread is running a team task (as leader or helper): a parallel loop
    /// started from inside one runs serially on the caller, since the team's post, homes and
    /// members are taken by the loop that is running.
    static IN_TASK: Cell<bool> = const { Cell::new(false) };
    /// The team this thread leads, while it runs a loop of steps.
    static LEADS: RefCell<Option<Arc<Team>>> = const { RefCell::new(None) };
}

/// Sets [`IN_TASK`] for its lifetime and restores it on drop (return or unwind).
struct InTask(bool);

impl InTask {
    fn enter() -> Self {
        InTask(IN_TASK.replace(true))
    }
}

impl Drop for InTask {
    fn drop(&mut self) {
        IN_TASK.set(self.0);
    }
}

/// Run `f` on a worker thread of the rayon pool and return its result, with the pool's other
/// workers as a team for the parallel loops of the step ([`run_homed`]). A loop of steps run through
/// this starts each parallel loop from inside the pool instead of handing it over from an
/// outside thread and waiting (a cross-thread wake-up per loop, several loops per step; case
/// B1, 8,000 steps, 1 thread: 16.1 -> 13.4 s).
///
/// While `f` runs, every other worker of the pool joins the team and runs the team's tasks as
/// they are posted. A helper that has waited some tens of µs for the next post parks until it
/// comes, so the team costs no CPU while the leader works alone. Helpers take no other rayon
/// work meanwhile (a helper that ran the scope's job meant for another worker would keep that
/// worker out of the team): rayon loops that `f` runs between steps run on the leader. Results do not depend on the
/// team (the same fixed chunks, reduced in the same order). Called from inside a team (a task,
/// a helper, or another `on_pool` body) it runs `f` on the caller, without a team of its own.
pub fn on_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    /// On drop: tells the helpers to stop and wakes them (so that a panic in `f` does not leave
    /// them waiting and the scope waiting for them), and restores the worker's flag and team.
    struct Finish<'a>(&'a Team, bool, Option<Arc<Team>>);
    impl Drop for Finish<'_> {
        fn drop(&mut self) {
            self.0.stop.store(true, Ordering::Release);
            for d in &self.0.done {
                if let Some(bell) = d.bell.get() {
                    bell.ring();
                }
            }
            IN_BODY.set(self.1);
            LEADS.set(self.2.take());
        }
    }
    let nested = IN_TASK.get() || HELPING.get() || LEADS.with_borrow(|t| t.is_some());
    if nested && rayon::current_thread_index().is_some() {
        return f();
    }
    let threads = rayon::current_num_threads();
    let mut out = None;
    rayon::scope(|s| {
        // Made here, on the worker that runs `f`: the leader's bell is for this thread.
        let team = Arc::new(Team {
            post: Post {
                word: AtomicU64::new(0),
                task: AtomicPtr::new(std::ptr::null_mut()),
            },
            leader: Bell::for_current(),
            done: (1..threads)
                .map(|_| Done {
                    epoch: AtomicU64::new(0),
                    bell: OnceLock::new(),
                })
                .collect(),
            homes: (0..threads).map(|_| Home::new(&(0..0))).collect(),
            helpers: AtomicUsize::new(0),
            panicked: AtomicBool::new(false),
            panic: Mutex::new(None),
            stop: AtomicBool::new(false),
        });
        let _finish = Finish(
            &team,
            IN_BODY.replace(true),
            LEADS.replace(Some(team.clone())),
        );
        for _ in 1..threads {
            let team = team.clone();
            s.spawn(move |_| {
                // Only a worker outside every body helps: one inside a body (waiting in a join
                // of its loop of steps) must return to it, or that loop, and any other one
                // waiting on it, could never finish.
                if IN_BODY.get() || HELPING.get() || team.stop.load(Ordering::Acquire) {
                    return;
                }
                HELPING.set(true);
                help(&team);
                HELPING.set(false);
            });
        }
        out = Some(f());
    });
    out.expect("rayon::scope runs its body")
}

/// A helper's loop: join the team, run its tasks, wait (spinning, then parked) in between.
fn help(team: &Team) {
    // The post seen before joining: any post that counts this helper among its members is
    // made after the leader has seen it join, so after this load, and is seen below.
    let mut seen = team.post.word.load(Ordering::Acquire) >> MEMBER_BITS;
    let me = team.helpers.fetch_add(1, Ordering::AcqRel) + 1;
    let Some(slot) = team.done.get(me - 1) else {
        // More helpers than the team was made for (cannot happen: one per other worker).
        team.helpers.fetch_sub(1, Ordering::AcqRel);
        return;
    };
    // A post made before the bell is set is not rung for this helper, but its first check of
    // the post word comes after this (and after a fence, before it parks: signal.rs).
    let bell = slot.bell.get_or_init(Bell::for_current);
    loop {
        bell.wait(
            || {
                team.stop.load(Ordering::Acquire)
                    || team.post.word.load(Ordering::Acquire) >> MEMBER_BITS != seen
            },
            |_| std::hint::spin_loop(),
        );
        let word = team.post.word.load(Ordering::Acquire);
        let epoch = word >> MEMBER_BITS;
        if epoch == seen {
            // Woken by `stop` (checked last: a post made before it is still run).
            return;
        }
        seen = epoch;
        // A post made before this helper joined is not for it (the leader counted the members
        // when it posted, and waits for those only).
        if me < (word & ((1 << MEMBER_BITS) - 1)) as usize {
            let task = team.post.task.load(Ordering::Acquire);
            // SAFETY: the leader stored `task` before the Release store of `word` that was just
            // read with Acquire, pointing to its reference to the task, which it keeps alive
            // (and unchanged) until this helper has written `epoch` into its `done` line below;
            // it posts nothing new before that either (see `run_members`).
            let task: &Task = unsafe { *task };
            let outcome = {
                let _in_task = InTask::enter();
                catch_unwind(AssertUnwindSafe(|| task(me)))
            };
            if let Err(e) = outcome {
                let mut first = team.panic.lock().unwrap_or_else(|e| e.into_inner());
                first.get_or_insert(e);
                team.panicked.store(true, Ordering::Release);
            }
            slot.epoch.store(epoch, Ordering::Release);
            team.leader.ring();
        }
    }
}

/// The number of members of the calling thread's team: 1 and the helpers that have joined
/// (only grows), or 1 outside a loop of steps run by [`on_pool`] and inside a team task.
pub fn members() -> usize {
    if IN_TASK.get() {
        return 1;
    }
    LEADS.with_borrow(|t| {
        t.as_ref()
            .map_or(1, |t| 1 + t.helpers.load(Ordering::Acquire))
    })
}

/// Call `task(t)` for every member t of the calling thread's team, member t on its own thread
/// (the same thread for the same t throughout the loop of steps); returns once every call has.
/// A panic in any call reaches the caller once all have returned.
fn run_members<'a>(team: &Team, members: usize, task: &'a (dyn Fn(usize) + Sync + 'a)) {
    /// Waits, on return and on unwind alike, until every helper of the post has finished it.
    struct Wait<'a>(&'a Team, u64, usize);
    impl Drop for Wait<'_> {
        fn drop(&mut self) {
            let Wait(team, epoch, members) = *self;
            for done in &team.done[..members - 1] {
                team.leader.wait(
                    || done.epoch.load(Ordering::Acquire) == epoch,
                    |_| std::hint::spin_loop(),
                );
            }
        }
    }
    // SAFETY: the reference is given a 'static lifetime only to be handed to the helpers
    // through `team.post`. A helper calls it only for a post that counts it among the members,
    // and writes the post's epoch into its `done` line after its call has returned (or
    // unwound); `Wait`, dropped before this function returns or unwinds, waits until every
    // such helper has. So every call through the reference, and every read of `forever` (on
    // this stack frame, pointed to by `post.task`), ends while `task` is still borrowed; no
    // helper reads `post.task` again before the next post, which stores a new pointer first.
    // No other post can be made meanwhile: only the leader posts, and a loop started from
    // inside its task runs serially (`IN_TASK`, `team_of_caller`).
    let forever: &'static Task =
        unsafe { std::mem::transmute::<&'a (dyn Fn(usize) + Sync + 'a), &'static Task>(task) };
    let epoch = (team.post.word.load(Ordering::Relaxed) >> MEMBER_BITS) + 1;
    team.post.task.store(
        &forever as *const &'static Task as *mut _,
        Ordering::Release,
    );
    team.post
        .word
        .store(epoch << MEMBER_BITS | members as u64, Ordering::Release);
    for done in &team.done[..members - 1] {
        if let Some(bell) = done.bell.get() {
            bell.ring();
        }
    }
    {
        let _wait = Wait(team, epoch, members);
        let _in_task = InTask::enter();
        task(0);
    }
    if team.panicked.load(Ordering::Acquire) {
        team.panicked.store(false, Ordering::Relaxed);
        let panic = team.panic.lock().unwrap_or_else(|e| e.into_inner()).take();
        if let Some(e) = panic {
            resume_unwind(e);
        }
    }
}

/// A member's home run of parts, `lo..hi` packed in one word: the member takes parts from the
/// front, the others, once out of their own, from the back. Kept by the team from loop to loop
/// (set by the leader before each post), one cache line each.
#[repr(align(128))]
struct Home(AtomicU64);

impl Home {
    fn new(r: &Range<usize>) -> Self {
        Home(AtomicU64::new(pack(r.start, r.end)))
    }

    fn set(&self, r: &Range<usize>) {
        self.0.store(pack(r.start, r.end), Ordering::Relaxed);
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

/// Member `me`'s claims: its home run front to back, then what is left of the others', from
/// the back of the fullest. Every index of the runs is handed to `work` once over all members.
fn claims(runs: &[Home], me: usize, mut work: impl FnMut(usize)) {
    if let Some(home) = runs.get(me) {
        while let Some(i) = home.claim(true) {
            work(i);
        }
    }
    while let Some(victim) = runs
        .iter()
        .filter(|r| r.left() > 0)
        .max_by_key(|r| r.left())
    {
        if let Some(i) = victim.claim(false) {
            work(i);
        }
    }
}

/// The team's runs set to `homes`, which must cut `0..n` into consecutive runs (panics
/// otherwise: every part must be handed out once). Runs beyond the team's size join the last.
fn set_runs(team: &Team, homes: impl IntoIterator<Item = Range<usize>>, n: usize) -> &[Home] {
    assert!(n < u32::MAX as usize, "{n} parts");
    let (mut at, mut k, mut last) = (0, 0, 0);
    for h in homes {
        assert!(
            h.start == at && h.end >= h.start,
            "home run {h:?} after one ending at {at}: the runs must cut 0..{n} into consecutive runs"
        );
        if k < team.homes.len() {
            team.homes[k].set(&h);
            (last, k) = (h.start, k + 1);
        } else {
            team.homes[k - 1].set(&(last..h.end));
        }
        at = h.end;
    }
    assert_eq!(at, n, "the home runs must cover 0..{n}, they end at {at}");
    &team.homes[..k]
}

/// The calling thread's team and its members, if it leads one with helpers and is not inside
/// one of its tasks.
fn team_of_caller() -> Option<(Arc<Team>, usize)> {
    if IN_TASK.get() {
        return None;
    }
    LEADS
        .with_borrow(|t| t.clone())
        .map(|t| {
            let m = 1 + t.helpers.load(Ordering::Acquire);
            (t, m)
        })
        .filter(|&(_, m)| m > 1)
}

/// Indices per part of the light passes over every disc that only read or filter
/// ([`first_where`], the planes' candidate lists): 16 chunks, so that claiming a part (an
/// atomic operation) costs little beside the part's work.
pub const LIGHT: usize = 16 * crate::neighbor::CHUNK;

/// `count` parts cut evenly among the calling thread's team: home runs for passes whose parts
/// cost alike and whose data no member holds in its cache.
pub fn even(count: usize) -> impl Iterator<Item = Range<usize>> + Clone {
    let m = members();
    (0..m).map(move |t| t * count / m..(t + 1) * count / m)
}

/// The first index of `0..n` for which `test` holds, by the team in fixed parts of `chunk`
/// indices cut evenly among the members; the same whatever the team.
pub fn first_where(n: usize, chunk: usize, test: impl Fn(usize) -> bool + Sync) -> Option<usize> {
    let parts = n.div_ceil(chunk);
    run_homed_fold(
        Indices(parts),
        even(parts),
        || None,
        |found: &mut Option<usize>, c, ()| {
            // A member's parts come in no fixed order (its home run, then others'): search a
            // chunk only if it lies below what this member has found.
            if found.is_none_or(|f| c * chunk < f) {
                if let Some(i) = (c * chunk..((c + 1) * chunk).min(n)).find(|&i| test(i)) {
                    *found = Some(i);
                }
            }
        },
        |a, b| match (a, b) {
            (Some(i), Some(j)) => Some(i.min(j)),
            (i, j) => i.or(j),
        },
    )
}

/// Run `f(i, part i)` for every part of `parts`. Member t of the team first runs the parts of
/// its home run `homes[t]` (consecutive runs cutting `0..parts.count()`), front to back; once
/// out of its own it takes what is left of the others', from the back of the fullest. So while
/// the estimate behind the runs holds, each member keeps its parts from loop to loop (and their
/// data in its cache); where it does not, only the parts on either side of where two members
/// meet change hands. Every part runs once, whatever the number of members; each member takes
/// its parts of the arrays itself (`parts.rs`). Panics in `f` reach the caller once every part
/// has run. Outside a team (or with one member), the parts run in order on the caller. The
/// homes come as an iterator, so that a loop of the step allocates nothing.
pub fn run_homed<P: Parts>(
    parts: P,
    homes: impl IntoIterator<Item = Range<usize>>,
    f: impl Fn(usize, P::Item) + Sync,
) {
    let n = parts.count();
    let team = team_of_caller().filter(|_| n > 1);
    let Some(team) = team else {
        for i in 0..n {
            // SAFETY: each index once.
            f(i, unsafe { parts.part(i) });
        }
        return;
    };
    let (team, members) = team;
    let runs = set_runs(&team, homes, n);
    run_members(&team, members, &|me| {
        claims(runs, me, |i| {
            // SAFETY: `claims` hands each index of the runs, which cut 0..n (`set_runs`), to
            // one member once; `parts` is this call's own, so no one else asks for any.
            f(i, unsafe { parts.part(i) })
        })
    });
}

/// [`run_homed`] with a result: each member folds its parts into its own accumulator (from
/// `init`, with `f`), and the members' accumulators are combined with `merge` in the order the
/// members finish. So `merge` must give the same result whatever the order and grouping (a
/// minimum, a maximum, a logical or) for the result not to depend on the team.
pub fn run_homed_fold<P: Parts, A: Send>(
    parts: P,
    homes: impl IntoIterator<Item = Range<usize>>,
    init: impl Fn() -> A + Sync,
    f: impl Fn(&mut A, usize, P::Item) + Sync,
    merge: impl Fn(A, A) -> A + Sync,
) -> A {
    let n = parts.count();
    let team = team_of_caller().filter(|_| n > 1);
    let Some(team) = team else {
        let mut acc = init();
        for i in 0..n {
            // SAFETY: each index once.
            f(&mut acc, i, unsafe { parts.part(i) });
        }
        return acc;
    };
    let (team, members) = team;
    let runs = set_runs(&team, homes, n);
    let total: Mutex<Option<A>> = Mutex::new(None);
    run_members(&team, members, &|me| {
        let mut acc = init();
        claims(runs, me, |i| {
            // SAFETY: as in `run_homed`.
            f(&mut acc, i, unsafe { parts.part(i) })
        });
        let mut t = total.lock().unwrap_or_else(|e| e.into_inner());
        *t = Some(match t.take() {
            Some(a) => merge(a, acc),
            None => acc,
        });
    });
    let total = total.into_inner().unwrap_or_else(|e| e.into_inner());
    total.unwrap_or_else(init)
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
    pub fn homes(&self, nchunks: usize) -> impl Iterator<Item = Range<usize>> + '_ {
        (0..self.members()).map(move |t| self.chunks(t, nchunks))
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
            (20, vec![0..3, 3..11, 11..12, 12..20]),
            (7, vec![0..7, 7..7]),
        ] {
            let want: Vec<_> = (0..parts).map(|p| p * 10 + 1).collect();
            // Each part adds its index to its slot once (a second run would show), and the
            // count of parts is folded.
            let run = |v: &mut Vec<usize>| {
                v.iter_mut().for_each(|x| *x = 1);
                run_homed(Each::new(v), homes.clone(), |i, x| *x += 10 * i);
                let count = |k: &mut usize, _, _| *k += 1;
                run_homed_fold(Each::new(v), homes.clone(), || 0, count, |a, b| a + b)
            };
            let mut v = vec![0; parts];
            assert_eq!(pool.install(|| run(&mut v)), parts);
            assert_eq!(v, want);
            let counts = pool.install(|| {
                on_pool(|| {
                    let mut v = vec![0; parts];
                    let counts: Vec<usize> = (0..200).map(|_| run(&mut v)).collect();
                    assert_eq!(v, want);
                    counts
                })
            });
            assert!(counts.iter().all(|&k| k == parts));
        }
    }

    #[test]
    fn first_where_finds_the_first_index_whatever_the_team() {
        // Hits at 37, 38 and 150 of 200 indices in parts of 8 (25 parts); a member that runs
        // out of its own parts takes others' from the back, below the one it found first.
        let hits = |i: usize| i == 37 || i == 38 || i == 150;
        for threads in [1, 2, 3] {
            let found = with_team(threads, || {
                (0..50)
                    .map(|_| {
                        let all = first_where(200, 8, hits);
                        let none = first_where(200, 8, |_| false);
                        let tail = first_where(151, 8, |i| i >= 150);
                        (all, none, tail)
                    })
                    .collect::<Vec<_>>()
            });
            assert!(
                found.iter().all(|&f| f == (Some(37), None, Some(150))),
                "{threads} threads: {found:?}"
            );
        }
    }

    /// Runs `f` inside `on_pool` on a pool of `threads`, once every helper has joined.
    fn with_team<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            on_pool(|| {
                let wait = std::time::Instant::now();
                while members() < threads && wait.elapsed().as_secs_f64() < 10.0 {
                    std::thread::yield_now();
                }
                assert_eq!(members(), threads, "the helpers did not join");
                f()
            })
        })
    }

    #[test]
    fn a_helpers_panic_reaches_the_caller() {
        let leader = std::sync::OnceLock::new();
        let started = AtomicBool::new(false);
        let got = with_team(2, || {
            leader.set(std::thread::current().id()).unwrap();
            catch_unwind(AssertUnwindSafe(|| {
                let mut v = vec![0u8; 2];
                run_homed(Each::new(&mut v), [0..1, 1..2], |i, _| {
                    if std::thread::current().id() != *leader.get().unwrap() {
                        started.store(true, Ordering::Release);
                        panic!("helper's part {i}");
                    }
                    // The leader's part waits for the helper to take its own, so that the
                    // panic comes from the helper's thread.
                    let wait = std::time::Instant::now();
                    while !started.load(Ordering::Acquire) && wait.elapsed().as_secs() < 10 {
                        std::thread::yield_now();
                    }
                });
            }))
        });
        assert!(started.load(Ordering::Acquire), "the helper ran no part");
        let e = got.expect_err("the helper's panic did not reach the caller");
        let msg = e.downcast_ref::<String>().cloned().unwrap_or_default();
        assert!(msg.starts_with("helper's part"), "{msg}");
        // The team is usable afterwards (its panic flag was cleared).
    }

    #[test]
    fn a_loop_started_inside_a_task_runs_serially_and_correctly() {
        let (outer, inner) = (12usize, 40usize);
        let sums = with_team(3, || {
            let mut sums = Vec::new();
            for round in 0..200 {
                let mut v = vec![0usize; outer];
                run_homed(Each::new(&mut v), [0..4, 4..8, 8..12], |i, x| {
                    // A nested loop from inside the task: it must not touch the team's post
                    // or homes (a second post while helpers claim from the first).
                    assert_eq!(members(), 1);
                    let mut w = vec![0usize; inner];
                    run_homed(Each::new(&mut w), [0..10, 10..20, 20..40], |j, y| {
                        *y = j + i
                    });
                    let k = run_homed_fold(
                        Each::new(&mut w),
                        std::iter::once(0..40),
                        || 0,
                        |a, _, y| *a += *y,
                        |a, b| a + b,
                    );
                    *x = k + round;
                });
                sums.push(v);
            }
            sums
        });
        for (round, v) in sums.iter().enumerate() {
            for (i, &x) in v.iter().enumerate() {
                assert_eq!(x, (0..inner).map(|j| j + i).sum::<usize>() + round);
            }
        }
    }

    /// The calling thread's user + system CPU time [s] (Linux), or None elsewhere.
    fn thread_cpu_seconds() -> Option<f64> {
        let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
        let rest = &stat[stat.rfind(')')? + 2..];
        let f: Vec<&str> = rest.split_whitespace().collect();
        let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
        Some(ticks / 100.0)
    }

    #[test]
    fn helpers_use_no_cpu_while_the_leader_works_alone() {
        if thread_cpu_seconds().is_none() {
            eprintln!("skipped: no /proc/thread-self/stat to read a thread's CPU time from");
            return;
        }
        // The leader sleeps between loops (as it writes output rows, alone): a helper that spun
        // through it would burn its CPU for the whole pause; one that parks burns next to none.
        // The helper reads its own CPU time in each loop; the bound is a quarter of the pauses,
        // far above what a park costs and far below a spin.
        let (pauses, pause) = (6, std::time::Duration::from_millis(100));
        let leader = std::sync::OnceLock::new();
        // (loop, the helper's CPU time) for each part the helper ran.
        let seen = Mutex::new(Vec::new());
        with_team(2, || {
            leader.set(std::thread::current().id()).unwrap();
            let mut v = vec![0u64; 16];
            for round in 0..=pauses {
                // Parts that take a while (and no CPU), so that the woken helper takes some.
                run_homed(Each::new(&mut v), [0..8, 8..16], |i, x| {
                    *x += i as u64;
                    std::thread::sleep(std::time::Duration::from_millis(2));
                    if std::thread::current().id() != *leader.get().unwrap() {
                        seen.lock()
                            .unwrap()
                            .push((round, thread_cpu_seconds().unwrap()));
                    }
                });
                std::thread::sleep(pause);
            }
        });
        let seen = seen.into_inner().unwrap();
        let (first, last) = (seen[0], seen[seen.len() - 1]);
        assert!(
            last.0 >= first.0 + 3,
            "the helper ran parts in loops {} to {} only of 0 to {pauses}",
            first.0,
            last.0
        );
        let busy = last.1 - first.1;
        let total = (last.0 - first.0) as f64 * pause.as_secs_f64();
        assert!(
            busy < 0.25 * total,
            "the helper used {busy:.3} s of CPU over {total:.1} s of the leader sleeping"
        );
    }

    #[test]
    #[should_panic(expected = "consecutive runs")]
    fn run_homed_refuses_overlapping_homes() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        pool.install(|| {
            on_pool(|| {
                let wait = std::time::Instant::now();
                while members() < 2 && wait.elapsed().as_secs_f64() < 5.0 {
                    std::hint::spin_loop();
                }
                let mut v = vec![0u8; 8];
                run_homed(Each::new(&mut v), [0..5, 3..8], |_, x| *x += 1);
            })
        });
    }
}
