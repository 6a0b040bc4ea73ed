//! From a validated [`Case`] to an engine [`World`]: the column (generated or imported), the
//! contact models per contact type, the boundaries and the time step.

use crate::error::CaseError;
use crate::packing::{generate_column, Lateral as PackLateral, PackingSpec};
use crate::spec::{Case, Sides, TargetSpec};
use dem::{ContactModel, ContactSpec, Disc, Lateral, Surface, TargetKind, Vec2, World, WorldSpec};

/// Overlap (over D) above which the engine stops a run as unstable: 20% of D, or 1.5 times the
/// largest overlap of a head-on disc–disc collision at the closing speed 2v0 (a disc rebounding
/// from the target meets an incoming one: 2v0/sqrt(2K_n/m_p) = √2·v0/ω_0 with ω_0 =
/// sqrt(K_n/m_p), undamped) when that is larger — at the paper's v0 = 500 m/s a lone disc already
/// overlaps the target by about 0.23 D, and with e = 0.99 (paper Figs. 6–8) disc pairs in the
/// column reach 0.42 D, at Δt = t_c/10 and t_c/33 alike (physical, not an instability). Capped
/// at 0.9 D.
pub fn max_overlap_fraction(case: &Case) -> f64 {
    let omega0 = (case.kn / case.disc_mass()).sqrt();
    (1.5 * std::f64::consts::SQRT_2 * case.v0 / omega0 / case.diameter).clamp(0.2, 0.9)
}

/// The packing generator's lateral mode for a case.
pub fn packing_lateral(sides: Sides) -> PackLateral {
    match sides {
        Sides::Periodic => PackLateral::Periodic,
        Sides::Walls | Sides::Open => PackLateral::Walls,
    }
}

/// Generate the case's column: positions [m], lowest disc touching the target at t = 0.
pub fn generate_positions(case: &Case) -> Result<Vec<[f64; 2]>, CaseError> {
    let d = case.diameter;
    let spec = PackingSpec {
        width: case.width / d,
        height: case.simulated_height() / d,
        rel_density: case.rel_density,
        seed: case.file.column.seed,
        lateral: packing_lateral(case.sides),
    };
    Ok(generate_column(&spec)?
        .into_iter()
        .map(|[x, y]| [x * d, y * d])
        .collect())
}

/// Disc–disc contact model of a case (validated; gives t_c and γ_n).
pub fn pair_model(case: &Case) -> Result<ContactModel, CaseError> {
    let p = &case.file.particles;
    Ok(ContactModel::new(ContactSpec {
        kn: case.kn,
        ks: case.ks,
        restitution: p.restitution,
        friction: p.friction,
        m_eff: 0.5 * case.disc_mass(),
    })?)
}

/// Disc–plane model for restitution `e` and friction `mu` (m_eff = m_p).
pub fn wall_model(case: &Case, e: f64, mu: f64) -> Result<ContactModel, CaseError> {
    Ok(ContactModel::new(ContactSpec {
        kn: case.kn,
        ks: case.ks,
        restitution: e,
        friction: mu,
        m_eff: case.disc_mass(),
    })?)
}

/// Time step Δt = dt_fraction × t_c(disc–disc) [s].
pub fn time_step(case: &Case) -> Result<f64, CaseError> {
    Ok(case.file.run.dt_fraction * pair_model(case)?.collision_time())
}

/// Build the world for `positions` [m] (all moving at −v0 ê2, no spin).
pub fn build_world(case: &Case, positions: &[[f64; 2]]) -> Result<World, CaseError> {
    let f = &case.file;
    let lateral = match case.sides {
        Sides::Walls => Lateral::Walls { width: case.width },
        Sides::Periodic => Lateral::Periodic { width: case.width },
        Sides::Open => Lateral::Open,
    };
    let target_kind = match case.target {
        TargetSpec::Fixed => TargetKind::Fixed,
        TargetSpec::Free { areal_mass } => TargetKind::Free {
            mass: areal_mass * case.width * case.thickness,
        },
        // The front face moves with the structure, which `Run` steps beside the engine.
        TargetSpec::Sandwich(_) => TargetKind::Driven,
    };
    let spec = WorldSpec {
        disc: Disc {
            diameter: case.diameter,
            thickness: case.thickness,
            density: case.density,
        },
        kn: case.kn,
        ks: case.ks,
        pair: Surface {
            restitution: f.particles.restitution,
            friction: f.particles.friction,
        },
        target: Surface {
            restitution: f.target.restitution,
            friction: f.target.friction,
        },
        side: Surface {
            restitution: f.side_walls.restitution,
            friction: f.side_walls.friction,
        },
        lateral,
        target_kind,
        dt: time_step(case)?,
        skin: f.run.skin * case.diameter,
        skin_mobile: f.run.skin_mobile * case.diameter,
        positions: positions.iter().map(|&[x, y]| Vec2::new(x, y)).collect(),
        velocities: vec![Vec2::new(0.0, -case.v0); positions.len()],
        max_overlap_fraction: max_overlap_fraction(case),
    };
    let mut w = World::new(spec)?;
    w.neighbors.mobile_speed = f.run.mobile_speed;
    w.neighbors.mobile_depth = f.run.mobile_depth * case.diameter;
    Ok(w)
}
