//! A sandwich target's rows and summary (docs/physics.md §10): the structure of
//! `foam::sandwich`, stepped beside the engine by [`crate::Run`], seen as output.

use crate::series::StructureRow;
use foam::sandwich::{Back, Sandwich};
use serde::Serialize;

/// The structure's state as an output row records it (velocities along −x2).
pub(crate) fn row(s: &Sandwich) -> StructureRow {
    let (_, vf) = s.front();
    let (_, vb) = s.back();
    StructureRow {
        front_velocity: -vf + 0.0,
        back_velocity: -vb + 0.0,
        core_compression: s.compression(),
        i_front: s.front_impulse(),
        i_back: i_back(s),
        core_energy: s.dissipated(),
    }
}

/// The impulse that reached the support (supported back face) or the back face's momentum
/// along −x2 (free back face, which starts at rest) [N·s/m²].
fn i_back(s: &Sandwich) -> f64 {
    match s.spec().back {
        Back::Supported => s.support_impulse(),
        Back::Free => -s.spec().back_areal_mass * s.back().1 + 0.0,
    }
}

/// The keys a sandwich target adds to `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SandwichSummary {
    /// Front face velocity at the end over v0 (along the sand's motion).
    pub front_velocity_final_over_v0: f64,
    /// Back face velocity at the end over v0.
    pub back_velocity_final_over_v0: f64,
    /// Impulse of the sand on the front face over I_0.
    #[serde(rename = "I_front_over_I0")]
    pub i_front_over_i0: f64,
    /// Impulse that reached the back face (free) or its support (supported) over I_0.
    #[serde(rename = "I_back_over_I0")]
    pub i_back_over_i0: f64,
    /// Largest core compression over h_c.
    pub core_compression_max_over_h: f64,
    /// Whether the whole core densified.
    pub core_densified: bool,
    /// Energy dissipated in the core over the sand's initial kinetic energy.
    #[serde(rename = "core_energy_over_KE0")]
    pub core_energy_over_ke0: f64,
}

/// The summary keys of structure `s` for a column of initial areal momentum `i0` [N·s/m²] and
/// kinetic energy `ke0` [J/m²] moving at `v0` [m/s].
pub(crate) fn summary(s: &Sandwich, i0: f64, ke0: f64, v0: f64) -> SandwichSummary {
    let (_, vf) = s.front();
    let (_, vb) = s.back();
    SandwichSummary {
        front_velocity_final_over_v0: -vf / v0 + 0.0,
        back_velocity_final_over_v0: -vb / v0 + 0.0,
        i_front_over_i0: s.front_impulse() / i0,
        i_back_over_i0: i_back(s) / i0,
        core_compression_max_over_h: s.max_compression() / s.spec().core.thickness,
        core_densified: s.densified(),
        core_energy_over_ke0: s.dissipated() / ke0,
    }
}
