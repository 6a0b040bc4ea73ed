//! Disc–plane contacts for the target and the side walls, through the same contact kernel as
//! disc–disc contacts with each plane's own [`ContactModel`] (m_eff = m_p, its own e and μ).
//!
//! Only discs found near a plane at the last neighbour rebuild are checked (candidate lists):
//! within the skin of the plane then, a disc cannot reach it before the next rebuild.

use super::{Lateral, Target};
use crate::contact::ContactModel;
use crate::math::Vec2;
use crate::neighbor::CHUNK;
use crate::particles::{Particles, N_WALLS, WALL_LEFT, WALL_RIGHT, WALL_TARGET};
use crate::team::{self, Each, Runs};

/// Side walls and target contact models with their candidate discs.
#[derive(Clone, Debug)]
pub struct Walls {
    /// Contact model disc–target.
    pub target_model: ContactModel,
    /// Contact model disc–side wall.
    pub side_model: ContactModel,
    /// Lateral boundary.
    pub lateral: Lateral,
    near_target: Vec<u32>,
    near_left: Vec<u32>,
    near_right: Vec<u32>,
    /// Per list (target, left, right): where each chunk of discs' candidates begin, for the
    /// chunk count in `bounds_for` (recomputed when the lists or that count change).
    bounds: [Vec<u32>; 3],
    bounds_for: usize,
    /// Per list: each candidate's x2 force on its plane in the last pass [N] (+0 when not
    /// touching), summed in list order by the leader.
    pushes: [Vec<f64>; 3],
    /// Scratch of [`Walls::rebuild`]: each part's candidates per list, and where each part's
    /// begin in each list.
    counts: Vec<[u32; 3]>,
    starts: [Vec<u32>; 3],
}

/// What the planes did in one force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallsForce {
    /// x2 force of the sand on the target [N].
    pub target_fy: f64,
    /// x2 force of the sand on the side walls (friction) [N].
    pub side_fy: f64,
    /// Discs touching the target.
    pub target_contacts: u32,
    /// Largest overlap with any plane [m] and the index of that disc.
    pub max_overlap: (f64, usize),
}

impl Walls {
    /// Planes with their models.
    pub fn new(target_model: ContactModel, side_model: ContactModel, lateral: Lateral) -> Self {
        Walls {
            target_model,
            side_model,
            lateral,
            near_target: vec![],
            near_left: vec![],
            near_right: vec![],
            bounds: Default::default(),
            bounds_for: usize::MAX,
            pushes: Default::default(),
            counts: Vec::new(),
            starts: Default::default(),
        }
    }

    /// Rebuild the candidate lists: discs whose gap to a plane, from their reference position
    /// (the current one but after a partial neighbour rebuild, see [`crate::neighbor::Span`]),
    /// is below their skin [m] (`skins.1` for mobile discs, `skins.0` for the others).
    /// Only discs `0..n` are considered (the deferred tail is clear of every plane).
    pub fn rebuild(
        &mut self,
        p: &Particles,
        n: usize,
        target: &Target,
        radius: f64,
        skins: (f64, f64),
    ) {
        self.bounds_for = usize::MAX;
        let reaches = [radius + skins.0, radius + skins.1];
        let n = n.min(p.n_local);
        let width = match self.lateral {
            Lateral::Walls { width } => Some(width),
            _ => None,
        };
        // Disc i's membership of the three lists.
        let near = |i: usize| {
            let reach = reaches[p.mobile[i] as usize];
            let (left, right) = match width {
                Some(w) => (p.x_ref[i] < reach, w - p.x_ref[i] < reach),
                None => (false, false),
            };
            [p.y_ref[i] - target.y < reach, left, right]
        };
        // By the team, in index order: each part's counts, where each part's candidates begin
        // in each list, then the lists filled part by part (the parts with none skipped).
        let nparts = n.div_ceil(team::LIGHT);
        let part = |c: usize| c * team::LIGHT..((c + 1) * team::LIGHT).min(n);
        self.counts.clear();
        self.counts.resize(nparts, [0; 3]);
        team::run_homed(
            Each::new(&mut self.counts),
            team::even(nparts),
            |c, count| {
                for i in part(c) {
                    let [t, l, r] = near(i);
                    count[0] += t as u32;
                    count[1] += l as u32;
                    count[2] += r as u32;
                }
            },
        );
        let lists = [
            &mut self.near_target,
            &mut self.near_left,
            &mut self.near_right,
        ];
        for (k, (list, starts)) in lists.into_iter().zip(&mut self.starts).enumerate() {
            starts.clear();
            starts.push(0);
            let mut total = 0;
            for count in &self.counts {
                total += count[k];
                starts.push(total);
            }
            list.clear();
            list.resize(total as usize, 0);
        }
        let parts = (
            Runs::new(&mut self.near_target, &self.starts[0]),
            Runs::new(&mut self.near_left, &self.starts[1]),
            Runs::new(&mut self.near_right, &self.starts[2]),
        );
        team::run_homed(parts, team::even(nparts), |c, (t, l, r)| {
            let lists = [t, l, r];
            if lists.iter().all(|l| l.is_empty()) {
                return;
            }
            let mut at = [0; 3];
            for i in part(c) {
                for (k, hit) in near(i).into_iter().enumerate() {
                    if hit {
                        lists[k][at[k]] = i as u32;
                        at[k] += 1;
                    }
                }
            }
        });
    }

    /// Ready a pass of the plane contacts over discs `0..n`, the active ones (the candidates
    /// are among them), chunk by chunk: the pass, and each list's pushes in runs by chunk.
    /// Whoever takes chunk c calls [`PlanePass::chunk`] for it; [`Walls::finish`] then sums
    /// what the planes felt in list order, so the sums do not depend on who took which chunk.
    pub fn pass(
        &mut self,
        n: usize,
        target: &Target,
        radius: f64,
        dt: f64,
    ) -> (PlanePass<'_>, PushRuns<'_>) {
        let lists = [
            &self.near_target[..],
            &self.near_left[..],
            &self.near_right[..],
        ];
        let last = lists.iter().filter_map(|l| l.last()).max();
        let cover = n.max(last.map_or(0, |&i| i as usize + 1));
        let nchunks = cover.div_ceil(CHUNK);
        if self.bounds_for != nchunks {
            for ((b, list), push) in self.bounds.iter_mut().zip(lists).zip(&mut self.pushes) {
                b.clear();
                b.extend(
                    (0..=nchunks)
                        .map(|c| list.partition_point(|&i| (i as usize) < c * CHUNK) as u32),
                );
                push.clear();
                push.resize(list.len(), 0.0);
            }
            self.bounds_for = nchunks;
        }
        let walls = match self.lateral {
            Lateral::Walls { width } => Some(width),
            _ => None,
        };
        let [pt, pl, pr] = &mut self.pushes;
        let bounds = &self.bounds;
        let pushes = (
            Runs::new(pt, &bounds[0]),
            Runs::new(pl, &bounds[1]),
            Runs::new(pr, &bounds[2]),
        );
        let pass = PlanePass {
            lists,
            bounds,
            offset: [0, lists[0].len(), lists[0].len() + lists[1].len()],
            models: [&self.target_model, &self.side_model, &self.side_model],
            width: walls.unwrap_or(f64::INFINITY),
            planes: if walls.is_some() { 3 } else { 1 },
            target_y: target.y,
            normals: [
                Vec2::new(0.0, -1.0),
                Vec2::new(-1.0, 0.0),
                Vec2::new(1.0, 0.0),
            ],
            // The target plane moves at (0, v_t); the side walls are still.
            speeds: [Vec2::new(0.0, target.v), Vec2::ZERO, Vec2::ZERO],
            radius,
            dt,
            cover,
            nchunks,
        };
        (pass, pushes)
    }

    /// What the planes felt in the pass that gave `found`: the x2 forces summed over each list
    /// in order (a candidate not touching adds +0, which changes no sum).
    pub fn finish(&self, found: PlaneFound) -> WallsForce {
        let mut out = WallsForce {
            target_contacts: found.target_contacts,
            max_overlap: (found.best.0, found.best.2),
            ..WallsForce::default()
        };
        for f in &self.pushes[WALL_TARGET] {
            out.target_fy -= f;
        }
        for f in self.pushes[WALL_LEFT]
            .iter()
            .chain(&self.pushes[WALL_RIGHT])
        {
            out.side_fy -= f;
        }
        out
    }

    /// The candidate lists (target, left wall, right wall), for checkpoints.
    pub fn candidates(&self) -> [&[u32]; 3] {
        [&self.near_target, &self.near_left, &self.near_right]
    }

    /// Restore the candidate lists from a checkpoint.
    pub fn set_candidates(&mut self, c: [Vec<u32>; 3]) {
        let [t, l, r] = c;
        self.near_target = t;
        self.near_left = l;
        self.near_right = r;
        self.bounds_for = usize::MAX;
    }

    /// Number of discs currently listed near the target.
    pub fn near_target_count(&self) -> usize {
        self.near_target.len()
    }
}

/// Each list's pushes (target, left, right), in runs by chunk of discs (see [`Walls::pass`]).
pub type PushRuns<'a> = (Runs<'a, f64>, Runs<'a, f64>, Runs<'a, f64>);

/// A pass of the plane contacts, chunk by chunk (see [`Walls::pass`]).
pub struct PlanePass<'w> {
    lists: [&'w [u32]; 3],
    bounds: &'w [Vec<u32>; 3],
    /// Where each list's candidates come in the order of the serial pass (target, left, right).
    offset: [usize; 3],
    models: [&'w ContactModel; 3],
    /// The column's width [m] (no side walls: only the target's list is looked at).
    width: f64,
    /// Lists looked at: the target's, and the side walls' when there are some.
    planes: usize,
    /// The target's height [m].
    target_y: f64,
    /// Per plane, its normal from the disc and its velocity [m/s].
    normals: [Vec2; 3],
    speeds: [Vec2; 3],
    radius: f64,
    dt: f64,
    /// Discs covered (every candidate lies below): at least the `n` asked for.
    pub cover: usize,
    /// Chunks of discs covered.
    pub nchunks: usize,
}

/// One chunk's arrays for the plane contacts: positions and velocities read, forces, wall
/// histories and the untouched flags written (index 0 is the chunk's first disc).
pub struct PlaneChunk<'a> {
    /// x1 [m].
    pub x: &'a [f64],
    /// x2 [m].
    pub y: &'a [f64],
    /// v1 [m/s].
    pub vx: &'a [f64],
    /// v2 [m/s].
    pub vy: &'a [f64],
    /// ω [rad/s].
    pub omega: &'a [f64],
    /// F1 [N].
    pub fx: &'a mut [f64],
    /// F2 [N].
    pub fy: &'a mut [f64],
    /// Torque [N·m].
    pub tq: &'a mut [f64],
    /// Tangential history per plane [m].
    pub wall_xi: &'a mut [[f64; N_WALLS]],
    /// Whether the disc has touched nothing yet.
    pub untouched: &'a mut [bool],
}

impl PlanePass<'_> {
    /// The plane contacts of the candidates in chunk `c` (whose arrays `ch` holds): their x2
    /// forces into `pushes`, the chunk's runs of the lists' pushes (+0 when not touching), the
    /// target's contacts and the largest overlap into `found`.
    pub fn chunk(
        &self,
        c: usize,
        ch: &mut PlaneChunk,
        pushes: [&mut [f64]; 3],
        found: &mut PlaneFound,
    ) {
        let base = c * CHUNK;
        for (s, push) in pushes.into_iter().enumerate().take(self.planes) {
            let first = self.bounds[s][c] as usize;
            for (k, f_y) in push.iter_mut().enumerate() {
                let i = self.lists[s][first + k] as usize - base;
                let gap = match s {
                    WALL_TARGET => ch.y[i] - self.target_y,
                    WALL_LEFT => ch.x[i],
                    _ => self.width - ch.x[i],
                };
                let overlap = self.radius - gap;
                let at = Contact {
                    i,
                    slot: s,
                    overlap,
                    n: self.normals[s],
                    u: self.speeds[s],
                };
                *f_y = match plane(self.models[s], ch, at, self.radius, self.dt) {
                    Some(f) => {
                        found.note(s, self.offset[s] + first + k, overlap, base + i);
                        f.y
                    }
                    None => 0.0,
                };
            }
        }
    }
}

/// What a pass of the plane contacts found besides the forces: the target's contacts and the
/// largest overlap, with its place in the serial order (target, left, right list) and the disc.
#[derive(Clone, Copy, Debug)]
pub struct PlaneFound {
    target_contacts: u32,
    best: (f64, usize, usize),
}

impl Default for PlaneFound {
    fn default() -> Self {
        PlaneFound {
            target_contacts: 0,
            best: (0.0, usize::MAX, 0),
        }
    }
}

impl PlaneFound {
    /// A contact of plane `s` at place `at` of the serial order, disc `i`.
    fn note(&mut self, s: usize, at: usize, overlap: f64, i: usize) {
        self.target_contacts += (s == WALL_TARGET) as u32;
        let b = (overlap, at, i);
        if Self::before(b, self.best) {
            self.best = b;
        }
    }

    /// Whether `a` is the larger overlap, or the same one earlier in the serial order (which
    /// kept the first of equal overlaps): any grouping of the candidates gives the same.
    fn before(a: (f64, usize, usize), b: (f64, usize, usize)) -> bool {
        a.0 > b.0 || (a.0 == b.0 && a.1 < b.1)
    }

    /// Both passes' findings (the same whatever the order).
    pub fn merge(a: PlaneFound, b: PlaneFound) -> PlaneFound {
        PlaneFound {
            target_contacts: a.target_contacts + b.target_contacts,
            best: if Self::before(b.best, a.best) {
                b.best
            } else {
                a.best
            },
        }
    }
}

/// A disc near a plane: its index in the chunk, the plane's slot, the overlap [m], the plane's
/// normal from the disc and its velocity [m/s].
struct Contact {
    i: usize,
    slot: usize,
    overlap: f64,
    n: Vec2,
    u: Vec2,
}

/// One disc–plane contact: adds the force and torque to the disc, returns the force on the
/// disc, or `None` (and clears the history) when not touching.
#[inline]
fn plane(m: &ContactModel, c: &mut PlaneChunk, at: Contact, radius: f64, dt: f64) -> Option<Vec2> {
    let i = at.i;
    if at.overlap <= 0.0 {
        c.wall_xi[i][at.slot] = 0.0;
        return None;
    }
    c.untouched[i] = false;
    let w = Vec2::new(c.vx[i], c.vy[i]) - at.u;
    let spin = radius * c.omega[i];
    let (f, ft) = m.force(at.overlap, at.n, w, spin, dt, &mut c.wall_xi[i][at.slot]);
    c.fx[i] += f.x;
    c.fy[i] += f.y;
    c.tq[i] += radius * ft;
    Some(f)
}
