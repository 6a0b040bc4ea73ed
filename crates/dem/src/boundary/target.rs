//! The target: a rigid plane at x2 = x_t, fixed (problem A, C) or free to translate in x2 under
//! the sand's contact forces alone (problem B), advanced with the same velocity Verlet as the
//! discs.

/// Fixed or free target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TargetKind {
    /// Never moves.
    Fixed,
    /// A rigid body of mass `mass` [kg] (= M_t·W·b) moving in x2 only.
    Free {
        /// Mass of the target body [kg].
        mass: f64,
    },
}

/// State of the target plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// Fixed or free.
    pub kind: TargetKind,
    /// Position of the plane x_t [m].
    pub y: f64,
    /// Velocity in x2 [m/s] (negative when pushed along the sand's motion).
    pub v: f64,
    /// x2 force of the sand on the target during the current step [N].
    pub force: f64,
    /// Position at the last neighbour rebuild [m].
    pub y_ref: f64,
}

impl Target {
    /// A target at rest at x2 = `y` [m].
    pub fn new(kind: TargetKind, y: f64) -> Self {
        Target {
            kind,
            y,
            v: 0.0,
            force: 0.0,
            y_ref: y,
        }
    }

    /// Half kick: v += ½Δt·F/M (free targets only).
    #[inline]
    pub fn kick(&mut self, half_dt: f64) {
        if let TargetKind::Free { mass } = self.kind {
            self.v += half_dt * self.force / mass;
        }
    }

    /// Drift: x_t += Δt·v.
    #[inline]
    pub fn drift(&mut self, dt: f64) {
        if let TargetKind::Free { .. } = self.kind {
            self.y += dt * self.v;
        }
    }

    /// Momentum of the target in x2 [kg·m/s].
    pub fn momentum(&self) -> f64 {
        match self.kind {
            TargetKind::Fixed => 0.0,
            TargetKind::Free { mass } => mass * self.v,
        }
    }
}
