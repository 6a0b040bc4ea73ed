//! The figures: which runs, how they are drawn, and the checks of the claims they bear on.
//!
//! Conventions: DEM runs are markers (or thin lines for time histories), foam FE runs solid
//! lines, foam analytic runs (Eq. 15, the plastic-collision ODE, Eqs. 22–23) dashed lines; one
//! colour per value of the curve parameter. M̄ is plotted as log₁₀ M̄ and M̄ → ∞ (the fixed
//! target) as a dotted asymptote. Tolerances are stated with every check.
//!
//! One file per group of figures: [`a_pressure`] (Figs. 5b, 9a, 9b) and [`a_shock`] (Figs. 7,
//! 8a–c) for problem A, [`b_mass_ratio`] (Figs. 13, 14a, 15, 16) and [`b_density_velocity`]
//! (Figs. 14b, 17a, 17b and P11) for problem B, [`c_aspect`] (Figs. 19a, 19b) for problem C;
//! [`common`] holds what they share.

mod a_pressure;
mod a_shock;
mod b_density_velocity;
mod b_mass_ratio;
mod c_aspect;
mod common;

use super::{Ctx, FigOut, Sizes};
use anyhow::{bail, Result};

/// The built-in sweeps a figure uses (what `figure` asks `Ctx::runs` for).
pub fn sweeps_of(id: &str, z: &Sizes) -> Vec<String> {
    let v: Vec<&str> = match id {
        "5b" => vec!["A_5b"],
        "7" | "8a" => return vec![z.shock_sweep("e")],
        "8b" => return vec![z.shock_sweep("rho")],
        "9a" => vec!["A_rho"],
        "8c" => return vec![z.shock_sweep("v")],
        "9b" => vec!["A_e", "A_mu", "A_rho"],
        "13" | "14a" | "15" | "16" => vec!["B_M"],
        "14b" => vec!["B_fixed"],
        "17a" => vec!["B_v", "B_props"],
        "17b" => vec!["B_v"],
        "19a" => return vec![format!("C_open_mu{}", z.c_mu[0]), "C_walls".into()],
        "19b" => {
            let mut r: Vec<String> = z.c_mu.iter().map(|m| format!("C_open_mu{m}")).collect();
            r.push("C_walls".into());
            return r;
        }
        _ => vec![],
    };
    v.into_iter().map(str::to_string).collect()
}

/// Dispatch.
/// The problem a figure's runs solve: "A", "B" or "C".
pub fn problem_of(fig: &str) -> &'static str {
    match fig {
        "5b" | "7" | "8a" | "8b" | "8c" | "9a" | "9b" => "A",
        "19a" | "19b" => "C",
        _ => "B",
    }
}

pub fn figure(ctx: &mut Ctx, id: &str) -> Result<FigOut> {
    match id {
        "5b" => a_pressure::fig_5b(ctx),
        "7" => a_shock::fig_7(ctx),
        "8a" => a_shock::fig_8(ctx, "8a"),
        "8b" => a_shock::fig_8(ctx, "8b"),
        "8c" => a_shock::fig_8(ctx, "8c"),
        "9a" => a_pressure::fig_9a(ctx),
        "9b" => a_pressure::fig_9b(ctx),
        "13" => b_mass_ratio::fig_13(ctx),
        "14a" => b_mass_ratio::fig_14a(ctx),
        "14b" => b_density_velocity::fig_14b(ctx),
        "15" => b_mass_ratio::fig_15(ctx),
        "16" => b_mass_ratio::fig_16(ctx),
        "17a" => b_density_velocity::fig_17(ctx, "17a"),
        "17b" => b_density_velocity::fig_17(ctx, "17b"),
        "19a" => c_aspect::fig_19a(ctx),
        "19b" => c_aspect::fig_19b(ctx),
        _ => bail!("no figure {id}"),
    }
}
