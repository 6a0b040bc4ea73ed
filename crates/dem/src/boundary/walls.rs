//! Disc–plane contacts for the target and the side walls, through the same contact kernel as
//! disc–disc contacts with each plane's own [`ContactModel`] (m_eff = m_p, its own e and μ).
//!
//! Only discs found near a plane at the last neighbour rebuild are checked (candidate lists):
//! within the skin of the plane then, a disc cannot reach it before the next rebuild.

use super::{Lateral, Target};
use crate::contact::ContactModel;
use crate::math::Vec2;
use crate::particles::{Particles, WALL_LEFT, WALL_RIGHT, WALL_TARGET};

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
        self.near_target.clear();
        self.near_left.clear();
        self.near_right.clear();
        let reaches = [radius + skins.0, radius + skins.1];
        let n = n.min(p.n_local);
        for i in 0..n {
            if p.y_ref[i] - target.y < reaches[p.mobile[i] as usize] {
                self.near_target.push(i as u32);
            }
        }
        if let Lateral::Walls { width } = self.lateral {
            for i in 0..n {
                let reach = reaches[p.mobile[i] as usize];
                if p.x_ref[i] < reach {
                    self.near_left.push(i as u32);
                }
                if width - p.x_ref[i] < reach {
                    self.near_right.push(i as u32);
                }
            }
        }
    }

    /// Add the plane forces to the discs' forces and return what the planes felt.
    pub fn apply(&self, p: &mut Particles, target: &Target, radius: f64, dt: f64) -> WallsForce {
        let mut out = WallsForce::default();
        // Target plane: normal from disc towards the plane is −ê2; the plane moves at (0, v_t).
        let n = Vec2::new(0.0, -1.0);
        let u = Vec2::new(0.0, target.v);
        for &i in &self.near_target {
            let i = i as usize;
            let overlap = radius - (p.y[i] - target.y);
            if let Some(f) = plane(
                &self.target_model,
                p,
                i,
                WALL_TARGET,
                overlap,
                n,
                u,
                radius,
                dt,
            ) {
                out.target_fy -= f.y;
                out.target_contacts += 1;
                if overlap > out.max_overlap.0 {
                    out.max_overlap = (overlap, i);
                }
            }
        }
        if let Lateral::Walls { width } = self.lateral {
            let left = Vec2::new(-1.0, 0.0);
            let right = Vec2::new(1.0, 0.0);
            for (list, slot, n) in [
                (&self.near_left, WALL_LEFT, left),
                (&self.near_right, WALL_RIGHT, right),
            ] {
                for &i in list {
                    let i = i as usize;
                    let gap = if slot == WALL_LEFT {
                        p.x[i]
                    } else {
                        width - p.x[i]
                    };
                    let overlap = radius - gap;
                    if let Some(f) = plane(
                        &self.side_model,
                        p,
                        i,
                        slot,
                        overlap,
                        n,
                        Vec2::ZERO,
                        radius,
                        dt,
                    ) {
                        out.side_fy -= f.y;
                        if overlap > out.max_overlap.0 {
                            out.max_overlap = (overlap, i);
                        }
                    }
                }
            }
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
    }

    /// Number of discs currently listed near the target.
    pub fn near_target_count(&self) -> usize {
        self.near_target.len()
    }
}

/// One disc–plane contact: adds the force and torque to disc `i`, returns the force on the disc,
/// or `None` (and clears the history) when not touching.
#[allow(clippy::too_many_arguments)]
#[inline]
fn plane(
    m: &ContactModel,
    p: &mut Particles,
    i: usize,
    slot: usize,
    overlap: f64,
    n: Vec2,
    u: Vec2,
    radius: f64,
    dt: f64,
) -> Option<Vec2> {
    if overlap <= 0.0 {
        p.wall_xi[i][slot] = 0.0;
        return None;
    }
    p.untouched[i] = false;
    let w = Vec2::new(p.vx[i], p.vy[i]) - u;
    let spin = radius * p.omega[i];
    let (f, ft) = m.force(overlap, n, w, spin, dt, &mut p.wall_xi[i][slot]);
    p.fx[i] += f.x;
    p.fy[i] += f.y;
    p.tq[i] += radius * ft;
    Some(f)
}
