//! The target: a rigid plane at x2 = x_t, fixed (problem A, C), free to translate in x2 under
//! the sand's contact forces alone (problem B), advanced with the same velocity Verlet as the
//! discs, or driven by a structure outside the engine (a sandwich's front face).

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
    /// Moved by its owner: the plane is the face of a structure that the engine does not
    /// integrate (a sandwich's front face, `case` crate). The owner reads the sand's force
    /// after each step and sets the plane's position and velocity for the next; the engine
    /// neither kicks nor drifts it.
    Driven,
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
            // A driven plane's momentum is its owner's to count.
            TargetKind::Fixed | TargetKind::Driven => 0.0,
            TargetKind::Free { mass } => mass * self.v,
        }
    }
}
