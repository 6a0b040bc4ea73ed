//! The FE foam column striking a sandwich structure (docs/physics.md §10): the foam analogue
//! of a sand column hitting a sandwich target, with the same structure model
//! ([`crate::sandwich::Sandwich`]) as a DEM run steps beside the engine.
//!
//! # Coupling
//! The front face is the target of the kinematic contact of [`super::run_fe`]'s model. Before
//! each foam step the contact sees the front face as a rigid body: its position, its velocity
//! predicted over the step (v + Δt·a, a the core's acceleration of the front face at its last
//! stress evaluation) and the inverse mass of its node, 1/(m_f + ρ_c h/2). The contact
//! impulse J ≥ 0 that closes the predicted gap acts on the foam's bottom node; the structure
//! is then advanced by Δt under the pressure J/Δt, in its own stable substeps, and the
//! contact sees where the front face really went at the next step. The foam's momentum loss
//! and the structure's gain are the same J in every step, so foam + structure (+ support)
//! momentum is conserved to round-off; the prediction only decides how exactly one step's
//! gap is closed (a residual overlap is closed at the next step).

use super::solver::Solver;
use super::{drive, fe_setup, new_history, new_solver, Drive, FeConfig};
use crate::error::FoamError;
use crate::history::FoamHistory;
use crate::params::{Column, FoamMaterial, Target};
use crate::sandwich::{Sandwich, SandwichSpec};

/// The structure as the time loop drives it, and what is asked of it at each row.
struct Structure<F> {
    s: Sandwich,
    dt: f64,
    on_row: F,
}

impl<F: FnMut(f64, &Sandwich)> Drive for Structure<F> {
    fn step(&mut self, solver: &mut Solver) {
        let (x, v) = self.s.front();
        solver.x_t = x;
        solver.v_t = v + self.dt * self.s.front_core_acceleration();
        solver.step();
        self.s.advance(self.dt, solver.last_impulse / self.dt);
        let (x, v) = self.s.front();
        solver.x_t = x;
        solver.v_t = v;
    }

    fn row(&mut self, _solver: &Solver, t: f64) -> Result<(), FoamError> {
        if let Some(element) = self.s.collapsed() {
            let c = self.s.spec().core;
            return Err(FoamError::CoreCollapsed {
                time: t,
                element,
                limit: c.modulus * (1.0 - c.densification_strain),
            });
        }
        (self.on_row)(t, &self.s);
        Ok(())
    }
}

/// Run the FE foam model of [`super::run_fe`] against the sandwich `spec` (its front face at
/// x2 = 0, where the foam's bottom node starts): the history's target impulse and velocity
/// are the front face's; `on_row(t, structure)` is called at every recorded row. Returns the
/// history and the structure at the end.
#[allow(clippy::too_many_arguments)]
pub fn run_fe_sandwich(
    material: &FoamMaterial,
    v0: f64,
    column: Column,
    spec: &SandwichSpec,
    cfg: &FeConfig,
    end_time: f64,
    output_interval: f64,
    on_row: impl FnMut(f64, &Sandwich),
) -> Result<(FoamHistory, Sandwich), FoamError> {
    let s = Sandwich::new(spec)?;
    // The whole structure as a free target: what fe_setup validates and sizes the run by.
    let target = Target::Free {
        areal_mass: spec.areal_mass(),
    };
    let setup = fe_setup(material, v0, column, target, cfg, end_time, output_interval)?;
    let mut solver = new_solver(&setup, cfg, v0, column, Some(s.front_mass()));
    let mut hist = new_history(&setup, v0);
    let mut structure = Structure {
        s,
        dt: setup.dt,
        on_row,
    };
    drive(
        &setup,
        cfg,
        (column, output_interval),
        &mut solver,
        &mut hist,
        &mut structure,
    )?;
    Ok((hist, structure.s))
}
