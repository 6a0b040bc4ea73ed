//! Reference free-target case of the paper (§4): M_s = 135 kg/m², v0 = 500 m/s, ρ̄ = 0.2,
//! M̄ = 1, run with the FE foam model to steady state, and timed.
//!
//! `cargo run --release -p sandslug-foam --example reference [elements]`

use foam::{closed, run_fe, run_ode, Column, FeConfig, FoamMaterial, Target};
use std::time::Instant;

fn main() {
    let elements: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let mat = FoamMaterial::reference(0.2);
    let v0 = 500.0;
    let m_s = 135.0;
    let mass_ratio = 1.0;
    let height = mat
        .height_for_areal_mass(m_s)
        .expect("valid reference material");
    let target = Target::Free {
        areal_mass: mass_ratio * m_s,
    };
    let cfg = FeConfig {
        elements,
        stop_at_steady: true,
        ..FeConfig::default()
    };
    let end_time = 10.0 * height / v0;
    let output_interval = 1e-6;

    let start = Instant::now();
    let fe = run_fe(
        &mat,
        v0,
        Column::Finite { height },
        target,
        &cfg,
        end_time,
        output_interval,
    )
    .expect("valid FE input");
    let wall = start.elapsed();

    let ode = run_ode(&mat, v0, height, target, output_interval).expect("valid ODE input");
    let i0 = fe.initial_momentum;
    let eps_d = mat.densification_strain().expect("valid material");
    println!(
        "reference case: rho_bar = 0.2, v0 = {v0} m/s, M_s = {m_s} kg/m^2, M_bar = {mass_ratio}"
    );
    println!(
        "FE: {elements} elements, dt = {:.4e} s, {} steps, stopped at t = {:.4e} s (steady: {})",
        fe.dt, fe.steps, fe.end_time, fe.reached_steady
    );
    println!("FE wall time: {:.3} s", wall.as_secs_f64());
    println!(
        "FE  I_t^ss/I_0 = {:.5}, target velocity/v0 = {:.5}, residual I_R/I_0 = {:.5}",
        fe.final_target_impulse() / i0,
        fe.target_velocity.last().copied().unwrap_or(0.0) / v0,
        fe.residual_momentum.last().copied().unwrap_or(0.0) / i0
    );
    println!(
        "ODE (E -> inf) I_t^ss/I_0 = {:.5} at t_hat = {:.5}; Eqs. 22/23: {:.5}, {:.5}",
        ode.history.final_target_impulse() / ode.history.initial_momentum,
        ode.history.end_time * v0 / height,
        closed::plastic_collision_impulse_ratio(mass_ratio).expect("valid"),
        closed::plastic_collision_time(eps_d, mass_ratio).expect("valid"),
    );
}
