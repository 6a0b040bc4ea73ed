//! `sandslug check`: a case's derived values (disc mass, stiffnesses, damping of each contact
//! type, the time step against its stability limit, the paper's dimensionless groups, the size
//! of the run and of its foam FE model).

use crate::config::{initial_positions, InputError, Loaded};
use crate::execute::{fmt_opt, p_dt};
use anyhow::Result;
use case::foam_model;
use case::spec::{Case, Height, ModelKind, TargetSpec};
use std::fmt::Write as _;
use std::path::Path;

/// What `sandslug check` prints for the case loaded from `path`: that it is valid, then its
/// derived values. Its errors are those a run stops with before writing anything.
pub fn report(path: &Path, loaded: &Loaded) -> Result<String> {
    if loaded.case.file.column.initial.is_some() {
        initial_positions(loaded)?;
    }
    let c = &loaded.case;
    let fe = if c.model == ModelKind::FoamFe {
        Some(foam_model::fe_check(c, None).map_err(InputError::Case)?)
    } else {
        None
    };
    let mut out = String::new();
    let _ = writeln!(out, "case {} is valid", path.display());
    contacts(&mut out, c)?;
    column(&mut out, c);
    let d = c.diameter;
    let n = (c.rel_density * (c.width / d) * (c.simulated_height() / d)
        / std::f64::consts::FRAC_PI_4)
        .round();
    let steps = (c.end_time / p_dt(c)?).round();
    let _ = writeln!(
        out,
        "  run: t̄ = {:.1} ({:.4e} s), {} steps, output every {} t̄; about {:.2e} discs × steps",
        c.end_time / c.t_bar_unit(),
        c.end_time,
        steps,
        c.file.run.output_interval_t_bar,
        n * steps
    );
    let _ = writeln!(out, "  discs ≈ {n}   memory ≈ {:.0} MB", n * 400.0 / 1e6);
    let _ = writeln!(
        out,
        "  model: {}   foam: ρ̄_max = {}, ε_D = {:.4}, p̄_ss (Eq. 15) = {}",
        c.model.name(),
        c.file.foam.rho_max,
        c.eps_d(),
        fmt_opt(case::run::eq15_p_bar(c))
    );
    if let Some(s) = fe {
        let elements = c.file.foam.elements;
        let steps = s.steps_per_output * s.outputs;
        let _ = writeln!(
            out,
            "  foam FE: {elements} elements of {:.3} D over {:.1} D, E = {:.4e} Pa, c_L = {:.1} m/s, Δt = {:.4e} s, {steps} steps, {:.2e} element-steps",
            s.element_length / d,
            s.column_length / d,
            s.modulus,
            s.wave_speed,
            s.dt,
            steps as f64 * elements as f64
        );
    }
    Ok(out)
}

/// The disc, its contact laws (K_n, K_s, γ_n of each contact type) and the time step against
/// the collision time t_c (Eq. 5) and the stability limit.
fn contacts(out: &mut String, c: &Case) -> Result<()> {
    let pair = case::setup::pair_model(c).map_err(InputError::Case)?;
    let p = &c.file.particles;
    let tw = case::setup::wall_model(c, c.file.target.restitution, c.file.target.friction)
        .map_err(InputError::Case)?;
    let sw = case::setup::wall_model(c, c.file.side_walls.restitution, c.file.side_walls.friction)
        .map_err(InputError::Case)?;
    let dt = p_dt(c)?;
    let limit = dem::world::stability_limit(&pair);
    let d = c.diameter;
    let _ = writeln!(
        out,
        "  m_p            = {:.6e} kg   I_p = {:.6e} kg m²",
        c.disc_mass(),
        c.disc_mass() * d * d / 8.0
    );
    let _ = writeln!(out, "  K_n, K_s       = {:.4e}, {:.4e} N/m", c.kn, c.ks);
    let _ = writeln!(
        out,
        "  γ_n disc–disc  = {:.6e} 1/s (m_eff = m_p/2, e = {})",
        pair.gamma_n, p.restitution
    );
    let _ = writeln!(
        out,
        "  γ_n disc–target= {:.6e} 1/s (m_eff = m_p, e = {})",
        tw.gamma_n, c.file.target.restitution
    );
    let _ = writeln!(
        out,
        "  γ_n disc–side  = {:.6e} 1/s (m_eff = m_p, e = {})",
        sw.gamma_n, c.file.side_walls.restitution
    );
    let _ = writeln!(
        out,
        "  t_c (Eq. 5)    = {:.6e} s   Δt = {:.6e} s (t_c × {}; stability limit {:.3e} s)",
        pair.collision_time(),
        dt,
        c.file.run.dt_fraction,
        limit
    );
    Ok(())
}

/// v0 and v̄0 (Eq. 11), ε_D (Eq. 12), W, H, M_s and I_0, and the target.
fn column(out: &mut String, c: &Case) {
    let d = c.diameter;
    let h = c.simulated_height();
    let _ = writeln!(
        out,
        "  v0 = {} m/s   v̄0 (Eq. 11) = {:.4}   ε_D (Eq. 12) = {:.4}",
        c.v0,
        c.v0 / c.file.velocity_scale(),
        c.eps_d()
    );
    let _ = writeln!(
        out,
        "  W = {:.1} D = {:.4e} m   sides = {:?}",
        c.width / d,
        c.width,
        c.sides
    );
    let _ = match c.height {
        Height::Finite(hh) => writeln!(out, "  H = {:.1} D = {:.4e} m", hh / d, hh),
        Height::SemiInfinite => writeln!(
            out,
            "  H = semi-infinite: {:.1} D = {:.4e} m simulated",
            h / d,
            h
        ),
    };
    if let Some(ms) = c.areal_mass() {
        let _ = writeln!(
            out,
            "  M_s = {ms:.4} kg/m²   I_0 = M_s v0 = {:.4} N s/m²",
            ms * c.v0
        );
    }
    if let TargetSpec::Free { areal_mass } = c.target {
        let _ = writeln!(
            out,
            "  M_t = {areal_mass:.4} kg/m²   M̄ = {:.4}",
            areal_mass / c.areal_mass().unwrap_or(f64::NAN)
        );
    } else {
        let _ = writeln!(out, "  target fixed");
    }
}
