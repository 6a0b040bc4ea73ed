//! The preallocated FE state and its explicit time step (allocation-free).
//!
//! Geometry: nodes 0..=N from the bottom (node 0 touches the target at t = 0) to the top;
//! element i joins nodes i and i+1. Positions and velocities are x2 components (x2 up),
//! so the foam starts with v2 = −v0. Quantities per unit target area throughout.

/// Material constants of one run, as used by the element update.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ElementLaw {
    /// Elastic modulus E \[Pa\] (Eq. 16 × modulus_scale).
    pub modulus: f64,
    /// Static strength σ_c = σ_pl \[Pa\] (Eq. A5).
    pub plateau: f64,
    /// Lock-up plastic strain ε_D [-] (nominal; Eq. A5's −ln(1 − ε_D) in log strain).
    pub eps_d: f64,
    /// Backward-Euler relaxation factor 1/(1 + EΔt/η) [-] of the over-stress (Eq. A3).
    pub relax: f64,
    /// 1/E [1/Pa].
    pub inv_modulus: f64,
    /// Linear bulk viscosity of locked elements divided by h: b1 ρ_m c_L [Pa·s/m], applied
    /// to the node velocity difference.
    pub damping_rate: f64,
}

impl ElementLaw {
    /// Stress update of one element (uniaxial strain, ν = ν_p = 0, so σ̂ = |σ|).
    ///
    /// `eps` is the total nominal compressive strain at the new time, `dv` the velocity of
    /// the element's top node minus that of its bottom node (x2, half step), `eps_p` the
    /// element's plastic strain (updated in place). Returns the compressive stress \[Pa\].
    ///
    /// * Locked (ε^p == ε_D): σ = E(ε − ε_D) − (b1 ρ_m c_L h)(dv/h), elastic plus the
    ///   linear bulk viscosity that damps element-scale ringing.
    /// * Otherwise trial σ* = E(ε − ε^p); if |σ*| ≤ σ_c it is elastic, else see
    ///   [`Self::flow`].
    #[inline(always)]
    pub fn stress(&self, eps: f64, dv: f64, eps_p: &mut f64) -> f64 {
        let ep = *eps_p;
        if ep >= self.eps_d {
            return self.modulus * (eps - self.eps_d) - self.damping_rate * dv;
        }
        let trial = self.modulus * (eps - ep);
        if trial.abs() <= self.plateau {
            trial
        } else {
            self.flow(trial, eps, eps_p)
        }
    }

    /// Over-stress flow |σ| = σ_c + η|ε̇^p| (Eq. A3) integrated by backward Euler:
    /// |σ| − σ_c = (|σ*| − σ_c)/(1 + EΔt/η), Δε^p = (σ* − σ)/E. When ε^p would pass ε_D it is
    /// set to ε_D and the element is locked for good: from then on only elastic strain, in
    /// tension too (Eq. A5).
    #[inline(never)]
    fn flow(&self, trial: f64, eps: f64, eps_p: &mut f64) -> f64 {
        let ep = *eps_p;
        let sign = if trial > 0.0 { 1.0 } else { -1.0 };
        let s = sign * (self.plateau + (trial.abs() - self.plateau) * self.relax);
        let ep_new = ep + (trial - s) * self.inv_modulus;
        if ep_new >= self.eps_d {
            *eps_p = self.eps_d;
            self.modulus * (eps - self.eps_d)
        } else {
            *eps_p = ep_new;
            s
        }
    }
}

/// Neumaier-compensated running sum (for impulse records summed over many steps).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Sum {
    s: f64,
    c: f64,
}

impl Sum {
    #[inline(always)]
    pub fn add(&mut self, x: f64) {
        let t = self.s + x;
        if self.s.abs() >= x.abs() {
            self.c += (self.s - t) + x;
        } else {
            self.c += (x - t) + self.s;
        }
        self.s = t;
    }
    #[inline(always)]
    pub fn value(&self) -> f64 {
        self.s + self.c
    }
}

/// Observables of the current state (downward positive, per unit area).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Observables {
    pub foam_momentum: f64,
    pub residual_momentum: f64,
    pub kinetic_energy: f64,
}

/// The FE column, the target and the contact, preallocated.
#[derive(Debug, Clone)]
pub(crate) struct Solver {
    pub law: ElementLaw,
    pub dt: f64,
    /// Reference element length h \[m\].
    h: f64,
    /// Node positions x2 \[m\], N+1.
    x: Vec<f64>,
    /// Node velocities v2 [m/s] at the last half step, N+1.
    v: Vec<f64>,
    /// Plastic nominal compressive strain per element, N.
    eps_p: Vec<f64>,
    /// Lumped areal mass of an interior node ρ_m h [kg/m²] and of an end node ρ_m h/2.
    m_in: f64,
    m_end: f64,
    /// Target position and velocity (x2) and inverse areal mass (0 for a fixed target). A
    /// deformable target (`super::sandwich`) sets them before each step: its front face's
    /// position, predicted velocity and inverse mass.
    pub x_t: f64,
    pub v_t: f64,
    pub inv_mt: f64,
    /// Impedance ρ_m c_L [Pa·s/m] of the transmitting top boundary (0: free top) and the
    /// far-field velocity it transmits (x2: −v0).
    top_impedance: f64,
    v_far: f64,
    /// Impulse given to the target (downward positive) and fed in at the top.
    pub target_impulse: Sum,
    pub inflow_impulse: Sum,
    /// Whether the last step closed the contact (nonzero contact impulse).
    pub in_contact: bool,
    /// The contact impulse of the last step, J ≥ 0 [N·s/m²].
    pub last_impulse: f64,
    pub steps: u64,
}

impl Solver {
    /// Build the mesh: `n` elements of reference length `h`, density `density`, all nodes
    /// at v2 = −v0; node 0 at x2 = 0 touching the target.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        n: usize,
        h: f64,
        density: f64,
        v0: f64,
        law: ElementLaw,
        dt: f64,
        target_mass: Option<f64>,
        top_impedance: f64,
    ) -> Self {
        let x = (0..=n).map(|i| i as f64 * h).collect();
        Self {
            law,
            dt,
            h,
            x,
            v: vec![-v0; n + 1],
            eps_p: vec![0.0; n],
            m_in: density * h,
            m_end: 0.5 * density * h,
            x_t: 0.0,
            v_t: 0.0,
            inv_mt: target_mass.map_or(0.0, |m| 1.0 / m),
            top_impedance,
            v_far: -v0,
            target_impulse: Sum::default(),
            inflow_impulse: Sum::default(),
            in_contact: false,
            last_impulse: 0.0,
            steps: 0,
        }
    }

    /// One central-difference step (Δt constant):
    /// 1. element stresses from the positions at t_n (and, for the bulk viscosity of locked
    ///    elements, the velocities at t_{n−½}); see [`ElementLaw::stress`];
    /// 2. v_{n+½} = v_{n−½} + Δt f_n/m (lumped masses; the top node of a semi-infinite
    ///    column also feels the transmitting boundary, integrated by backward Euler);
    /// 3. kinematic contact: if the predicted gap x_0 − x_t at t_{n+1} is negative, an
    ///    impulse J ≥ 0 acts on node 0 (up) and the target (down) that closes it exactly,
    ///    J = −g*/(Δt(1/m_0 + 1/M_t)); no impulse when the gap stays open (compression only);
    /// 4. x_{n+1} = x_n + Δt v_{n+½} for nodes and target.
    ///
    /// Stages 1, 2 and 4 are fused into a single pass over the column.
    pub fn step(&mut self) {
        let dt = self.dt;
        let law = self.law;
        let n = self.eps_p.len();
        let inv_h = 1.0 / self.h;
        let x = &mut self.x[..=n];
        let v = &mut self.v[..=n];
        let eps_p = &mut self.eps_p[..n];
        let dt_in = dt / self.m_in;
        let dt_end = dt / self.m_end;

        // Node 0 and element 0.
        let mut x_lo = x[1];
        let mut v_lo = v[1];
        let s0 = law.stress(1.0 - (x_lo - x[0]) * inv_h, v_lo - v[0], &mut eps_p[0]);
        let mut v0 = v[0] - dt_end * s0;
        let g_star = (x[0] + dt * v0) - (self.x_t + dt * self.v_t);
        if g_star < 0.0 {
            let j = -g_star / (dt * (1.0 / self.m_end + self.inv_mt));
            v0 += j / self.m_end;
            self.v_t -= j * self.inv_mt;
            self.target_impulse.add(j);
            self.in_contact = true;
            self.last_impulse = j;
        } else {
            self.in_contact = false;
            self.last_impulse = 0.0;
        }
        v[0] = v0;
        x[0] += dt * v0;
        self.x_t += dt * self.v_t;

        // Interior nodes 1..n-1 with elements 1..n-1.
        let mut s_below = s0;
        for i in 1..n {
            let x_hi = x[i + 1];
            let v_hi = v[i + 1];
            let s = law.stress(1.0 - (x_hi - x_lo) * inv_h, v_hi - v_lo, &mut eps_p[i]);
            let vi = v_lo + dt_in * (s_below - s);
            v[i] = vi;
            x[i] = x_lo + dt * vi;
            x_lo = x_hi;
            v_lo = v_hi;
            s_below = s;
        }

        // Top node n.
        let z = self.top_impedance;
        let vn = if z > 0.0 {
            let a = dt_end * z;
            let vn = (v_lo + dt_end * s_below + a * self.v_far) / (1.0 + a);
            // Boundary impulse on the node, x2 component −z(v − v_far)Δt; downward positive.
            self.inflow_impulse.add(z * (vn - self.v_far) * dt);
            vn
        } else {
            v_lo + dt_end * s_below
        };
        v[n] = vn;
        x[n] = x_lo + dt * vn;
        self.steps += 1;
    }

    /// Foam momentum, residual momentum and kinetic energy (downward positive).
    pub fn observables(&self) -> Observables {
        let n = self.eps_p.len();
        let mut p = 0.0;
        let mut r = 0.0;
        let mut k = 0.0;
        for (i, &vi) in self.v.iter().enumerate() {
            let m = if i == 0 || i == n {
                self.m_end
            } else {
                self.m_in
            };
            p -= m * vi;
            if vi < 0.0 {
                r -= m * vi;
            }
            k += 0.5 * m * vi * vi;
        }
        Observables {
            foam_momentum: p,
            residual_momentum: r,
            kinetic_energy: k,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> ElementLaw {
        let (e, eta, dt) = (1e9, 1e3, 1e-7);
        ElementLaw {
            modulus: e,
            plateau: 1e6,
            eps_d: 0.5,
            relax: 1.0 / (1.0 + e * dt / eta),
            inv_modulus: 1.0 / e,
            damping_rate: 0.0,
        }
    }

    #[test]
    fn elastic_below_plateau_and_backward_euler_above() {
        let l = law();
        let mut ep = 0.0;
        assert_eq!(l.stress(5e-4, 0.0, &mut ep), 5e5);
        assert_eq!(ep, 0.0);
        // Over-stress: σ − σ_c = (σ* − σ_c)/(1 + EΔt/η) and σ = E(ε − ε^p) afterwards.
        let s = l.stress(0.1, 0.0, &mut ep);
        let trial = 1e8;
        assert!((s - (1e6 + (trial - 1e6) * l.relax)).abs() < 1e-6 * s);
        assert!((s - l.modulus * (0.1 - ep)).abs() < 1e-6 * s);
        // Tension flows symmetrically.
        let mut ep2 = 0.0;
        let st = l.stress(-0.1, 0.0, &mut ep2);
        assert!((st + s).abs() < 1e-6 * s && (ep2 + ep).abs() < 1e-12);
    }

    #[test]
    fn lock_up_is_permanent_and_elastic() {
        let l = law();
        let mut ep = 0.49;
        let s = l.stress(0.9, 0.0, &mut ep);
        assert_eq!(ep, l.eps_d);
        assert_eq!(s, l.modulus * (0.9 - 0.5));
        // Once locked, no more flow, in compression or tension.
        assert_eq!(l.stress(0.4, 0.0, &mut ep), l.modulus * (0.4 - 0.5));
        assert_eq!(ep, l.eps_d);
    }

    #[test]
    fn compensated_sum() {
        let mut s = Sum::default();
        s.add(1.0);
        for _ in 0..1000 {
            s.add(1e-17);
        }
        assert!((s.value() - (1.0 + 1e-14)).abs() < 1e-16);
    }
}
