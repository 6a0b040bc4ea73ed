//! The sandwich's state and its explicit time step (see the module docs of `sandwich`).

use super::{Back, SandwichSpec};
use crate::error::FoamError;

/// Safety factor on the elastic time-step limit h/c.
const COURANT: f64 = 0.9;

/// Numbers before the per-node arrays in [`Sandwich::encode`].
const HEAD: usize = 7;

/// A sandwich structure in motion, per unit area.
#[derive(Clone, Debug)]
pub struct Sandwich {
    spec: SandwichSpec,
    /// Reference element length h \[m\].
    h: f64,
    /// Node positions x2 \[m\], N + 1 (node 0 the front face, N the back face).
    x: Vec<f64>,
    /// Node velocities x2 [m/s] at the last half step, and at the one before.
    v: Vec<f64>,
    v_prev: Vec<f64>,
    /// Lumped node masses [kg/m²].
    m: Vec<f64>,
    /// Plastic strain of each element.
    eps_p: Vec<f64>,
    /// Stress of each element at the last step \[Pa\], compressive positive.
    sigma: Vec<f64>,
    /// Largest stable step \[s\].
    dt_max: f64,
    /// Energy dissipated in plastic flow [J/m²].
    dissipated: f64,
    /// Impulse of the sand on the front face, along −x2 [N·s/m²].
    front_impulse: f64,
    /// Impulse of the support on the back face, along +x2 [N·s/m²] (the momentum that
    /// reached the support).
    support_impulse: f64,
    /// Largest compression of the core x_0 − x_N shortening \[m\].
    max_compression: f64,
    /// Work of the sand's pressure on the front face [J/m²].
    work_in: f64,
    /// Kinetic energy the support's plastic stops took [J/m²].
    support_loss: f64,
    /// Simulated time \[s\].
    t: f64,
}

impl Sandwich {
    /// The sandwich at rest, front face at x2 = 0.
    pub fn new(spec: &SandwichSpec) -> Result<Sandwich, FoamError> {
        spec.validate()?;
        let c = &spec.core;
        let n = c.elements;
        let h = c.thickness / n as f64;
        let x: Vec<f64> = (0..=n).map(|k| -(k as f64) * h).collect();
        let mut m = vec![c.density * h; n + 1];
        m[0] = spec.front_areal_mass + 0.5 * c.density * h;
        m[n] = spec.back_areal_mass + 0.5 * c.density * h;
        let dt_max = COURANT * h / (c.modulus / c.density).sqrt();
        Ok(Sandwich {
            spec: *spec,
            h,
            x,
            v: vec![0.0; n + 1],
            v_prev: vec![0.0; n + 1],
            m,
            eps_p: vec![0.0; n],
            sigma: vec![0.0; n],
            dt_max,
            dissipated: 0.0,
            front_impulse: 0.0,
            support_impulse: 0.0,
            max_compression: 0.0,
            work_in: 0.0,
            support_loss: 0.0,
            t: 0.0,
        })
    }

    /// Set every node's velocity: `front` [m/s] for the front face, `rest` for the others
    /// (x2; an impulsively loaded front face has `front` < 0, `rest` = 0).
    pub fn set_velocities(&mut self, front: f64, rest: f64) {
        self.v.fill(rest);
        self.v[0] = front;
        self.v_prev.copy_from_slice(&self.v);
    }

    /// Its description.
    pub fn spec(&self) -> &SandwichSpec {
        &self.spec
    }

    /// The largest stable time step \[s\].
    pub fn stable_dt(&self) -> f64 {
        self.dt_max
    }

    /// Advance by `dt` \[s\] under the sand's pressure `p` \[Pa\] (compressive, pushing the front
    /// face along −x2), in as many equal substeps as stability needs.
    pub fn advance(&mut self, dt: f64, p: f64) {
        // Nothing to do for a zero, negative or NaN step.
        if dt.is_nan() || dt <= 0.0 {
            return;
        }
        let k = (dt / self.dt_max).ceil().max(1.0);
        let sub = dt / k;
        for _ in 0..k as usize {
            self.step(sub, p);
        }
    }

    /// One central-difference step of `dt` \[s\] ≤ [`Sandwich::stable_dt`].
    fn step(&mut self, dt: f64, p: f64) {
        let c = self.spec.core;
        let n = self.eps_p.len();
        // Element stresses at the current positions.
        for e in 0..n {
            let len = self.x[e] - self.x[e + 1];
            let eps = 1.0 - len / self.h;
            let ep = self.eps_p[e];
            let locked = ep >= c.densification_strain;
            let trial = c.modulus * (eps - ep);
            let s = if locked || trial.abs() <= c.crush_stress {
                trial
            } else {
                let s = c.crush_stress.copysign(trial);
                let mut ep_new = eps - s / c.modulus;
                if ep_new >= c.densification_strain {
                    ep_new = c.densification_strain;
                }
                // Plastic work σ dε^p, per unit area (element length h).
                self.dissipated += s * (ep_new - ep) * self.h;
                self.eps_p[e] = ep_new;
                let out = c.modulus * (eps - ep_new);
                // At lock-up within the step the stress jumps from ±σ_c to `out`: the nodes
                // lose the step's trapezoidal work, which exceeds the plastic work and the
                // stored elastic energy by ½(out − s)Δε^p (zero while the element flows).
                self.dissipated += 0.5 * (out - s) * (ep_new - ep) * self.h;
                out
            };
            self.sigma[e] = s;
        }
        // Nodal forces (x2): a compressed element pushes its top node up, its bottom node down.
        self.v_prev.copy_from_slice(&self.v);
        for k in 0..=n {
            let above = if k > 0 { self.sigma[k - 1] } else { 0.0 };
            let below = if k < n { self.sigma[k] } else { 0.0 };
            let mut f = below - above;
            if k == 0 {
                f -= p;
            }
            self.v[k] += dt * f / self.m[k];
        }
        self.front_impulse += p * dt;
        // The pressure's work over the step, with the front face's velocity at the step's
        // time (the mean of the half steps around it), as central differences count it.
        self.work_in -= p * dt * 0.5 * (self.v_prev[0] + self.v[0]);
        // The support: a compression-only plane at the back face's starting position.
        if self.spec.back == Back::Supported {
            let plane = -self.spec.core.thickness;
            let predicted = self.x[n] + dt * self.v[n];
            if predicted < plane {
                let dv = (plane - self.x[n]) / dt - self.v[n];
                self.support_impulse += self.m[n] * dv;
                // The support's work, −(its impulse) × (the node's velocity at the step's
                // time), counted as the sand's is: zero for a back face resting on it.
                let after = self.v[n] + dv;
                self.support_loss -= self.m[n] * dv * 0.5 * (self.v_prev[n] + after);
                self.v[n] = after;
            }
        }
        for k in 0..=n {
            self.x[k] += dt * self.v[k];
        }
        self.max_compression = self.max_compression.max(self.compression());
        self.t += dt;
    }

    /// Front face position x2 \[m\] and velocity [m/s].
    pub fn front(&self) -> (f64, f64) {
        (self.x[0], self.v[0])
    }

    /// Back face position x2 \[m\] and velocity [m/s].
    pub fn back(&self) -> (f64, f64) {
        let n = self.x.len() - 1;
        (self.x[n], self.v[n])
    }

    /// Core compression h_c − (x_0 − x_N) \[m\].
    pub fn compression(&self) -> f64 {
        self.spec.core.thickness - (self.x[0] - self.x[self.x.len() - 1])
    }

    /// The largest compression so far \[m\].
    pub fn max_compression(&self) -> f64 {
        self.max_compression
    }

    /// Energy dissipated in the core so far [J/m²].
    pub fn dissipated(&self) -> f64 {
        self.dissipated
    }

    /// Work of the sand's pressure on the front face so far [J/m²]: what the structure took
    /// from the sand. It equals [`Sandwich::dissipated`] + [`Sandwich::kinetic_energy`] +
    /// [`Sandwich::elastic_energy`] + [`Sandwich::support_loss`] up to the time integration's
    /// error.
    pub fn work_in(&self) -> f64 {
        self.work_in
    }

    /// Kinetic energy taken by the support's plastic stops of the back face so far [J/m²]
    /// (0 for a free back face).
    pub fn support_loss(&self) -> f64 {
        self.support_loss
    }

    /// Areal mass of the front face's node, m_f + ρ_c h/2 [kg/m²]: what a contact on the
    /// front face moves.
    pub fn front_mass(&self) -> f64 {
        self.m[0]
    }

    /// The core's acceleration of the front face at the last stress evaluation, x2 [m/s²]
    /// (positive: a compressed core pushes the front face back up): the front face's velocity
    /// over the next step of length dt is about v + dt times this, before the sand's push.
    pub fn front_core_acceleration(&self) -> f64 {
        self.sigma[0] / self.m[0]
    }

    /// Impulse of the sand on the front face so far, along −x2 [N·s/m²].
    pub fn front_impulse(&self) -> f64 {
        self.front_impulse
    }

    /// Impulse that reached the support so far [N·s/m²] (0 for a free back face).
    pub fn support_impulse(&self) -> f64 {
        self.support_impulse
    }

    /// Momentum of the structure along −x2 [N·s/m²] (from the half-step velocities).
    pub fn momentum(&self) -> f64 {
        -self.m.iter().zip(&self.v).map(|(m, v)| m * v).sum::<f64>()
    }

    /// Kinetic energy of the structure [J/m²] at the time of the last stress evaluation, in the
    /// form central differences conserve: ½m v₋v₊ over the two half-step velocities around
    /// it. With it, kinetic plus [`Sandwich::elastic_energy`] of an elastic core is conserved
    /// exactly, and the work of the sand's pressure ([`Sandwich::work_in`]) and of the support
    /// are the trapezoidal sums that change it, even when the core's highest mesh modes ring
    /// (where ½m((v₋ + v₊)/2)² is off by up to the whole energy of those modes).
    pub fn kinetic_energy(&self) -> f64 {
        let mut ke = 0.0;
        for k in 0..self.m.len() {
            ke += 0.5 * self.m[k] * self.v[k] * self.v_prev[k];
        }
        ke
    }

    /// Elastic energy stored in the core at the last stress evaluation [J/m²].
    pub fn elastic_energy(&self) -> f64 {
        let e = self.spec.core.modulus;
        self.sigma.iter().map(|s| 0.5 * s * s / e * self.h).sum()
    }

    /// The first core element whose length is no longer positive, if any: the core's modulus
    /// could not carry the load after it densified (the locked law is linear, so a pressure
    /// beyond E_c(1 − ε_D,c) collapses an element), and the results stop meaning anything.
    pub fn collapsed(&self) -> Option<usize> {
        (0..self.eps_p.len()).find(|&e| self.x[e] - self.x[e + 1] <= 0.0)
    }

    /// Whether the whole core has densified (every element at its densification strain, so
    /// that it can crush no further and only deforms elastically).
    pub fn densified(&self) -> bool {
        let d = self.spec.core.densification_strain;
        self.eps_p.iter().all(|&e| e >= d)
    }

    /// Simulated time \[s\].
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The whole state as numbers, for checkpoints: [`Sandwich::decode`] with the same spec
    /// gives it back bit for bit.
    pub fn encode(&self) -> Vec<f64> {
        let mut out = vec![
            self.dissipated,
            self.front_impulse,
            self.support_impulse,
            self.max_compression,
            self.t,
            self.work_in,
            self.support_loss,
        ];
        for a in [&self.x, &self.v, &self.v_prev, &self.eps_p, &self.sigma] {
            out.extend_from_slice(a);
        }
        out
    }

    /// The sandwich of `spec` in the state `data` from [`Sandwich::encode`].
    pub fn decode(spec: &SandwichSpec, data: &[f64]) -> Result<Sandwich, FoamError> {
        let mut s = Sandwich::new(spec)?;
        let n = spec.core.elements;
        let want = HEAD + 3 * (n + 1) + 2 * n;
        if data.len() != want {
            return Err(FoamError::InvalidCount {
                name: "sandwich state length",
                value: data.len() as u64,
                allowed: "7 + 3(N + 1) + 2N numbers for a core of N elements",
            });
        }
        let (head, mut rest) = data.split_at(HEAD);
        [
            s.dissipated,
            s.front_impulse,
            s.support_impulse,
            s.max_compression,
            s.t,
            s.work_in,
            s.support_loss,
        ] = [
            head[0], head[1], head[2], head[3], head[4], head[5], head[6],
        ];
        for (a, len) in [
            (&mut s.x, n + 1),
            (&mut s.v, n + 1),
            (&mut s.v_prev, n + 1),
            (&mut s.eps_p, n),
            (&mut s.sigma, n),
        ] {
            let (part, tail) = rest.split_at(len);
            a.copy_from_slice(part);
            rest = tail;
        }
        Ok(s)
    }
}
