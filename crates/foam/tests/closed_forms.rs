//! Closed forms of the foam analogue against the check values printed in the spec
//! (docs/physics.md §3, §6) and against each other.

use approx::assert_relative_eq;
use foam::closed::*;
use foam::FoamMaterial;

#[test]
fn reference_normalised_velocity_eq11() {
    let mat = FoamMaterial::reference(0.2);
    // docs/physics.md §3 table: v̄0 = 0.3040 at v0 = 500 m/s.
    let vb = mat.normalised_velocity(500.0).unwrap();
    assert!((vb - 0.3040).abs() < 1e-4, "v̄0 = {vb}");
    let v0 = mat.velocity_from_normalised(vb).unwrap();
    assert_relative_eq!(v0, 500.0, max_relative = 1e-12);
}

#[test]
fn steady_pressure_check_value_eq15_16() {
    // docs/physics.md §6 check: ρ̄ = 0.2, v̄0 = 0.304 → p̄_ss = 1.257, p̄_ss ε_D = 0.9775.
    let pbar = normalised_steady_pressure(0.2, 0.304, 0.9).unwrap();
    let eps_d = densification_strain(0.2, 0.9).unwrap();
    assert!((pbar - 1.257).abs() < 5e-4, "p̄_ss = {pbar}");
    assert!(
        (pbar * eps_d - 0.9775).abs() < 5e-5,
        "p̄_ss ε_D = {}",
        pbar * eps_d
    );
}

#[test]
fn dimensional_and_normalised_eq15_agree() {
    for &(rb, vb) in &[(0.1, 0.1), (0.2, 0.304), (0.5, 0.6)] {
        let mat = FoamMaterial::reference(rb);
        let v0 = mat.velocity_from_normalised(vb).unwrap();
        let rho = mat.density();
        let p = steady_pressure(
            rho,
            v0,
            mat.modulus().unwrap(),
            mat.densification_strain().unwrap(),
        )
        .unwrap();
        let pbar = normalised_steady_pressure(rb, vb, mat.rho_max).unwrap();
        assert_relative_eq!(p / (rho * v0 * v0), pbar, max_relative = 1e-12);
        // The root satisfies Eqs. 13–14: p·ε_L = ρ v0², ε_L = ε_D + p/E.
        let e_l = lockup_strain(
            p,
            mat.modulus().unwrap(),
            mat.densification_strain().unwrap(),
        )
        .unwrap();
        assert_relative_eq!(p * e_l, rho * v0 * v0, max_relative = 1e-12);
        // Eq. 13b with Eq. 13a.
        assert_relative_eq!(
            rho * shock_speed(v0, e_l).unwrap() * v0,
            p,
            max_relative = 1e-12
        );
    }
}

#[test]
fn rigid_limit_and_plateau_correction() {
    let (rho, v0, ed) = (540.0, 500.0, 0.7);
    let rigid = steady_pressure(rho, v0, f64::INFINITY, ed).unwrap();
    assert_relative_eq!(rigid, rho * v0 * v0 / ed, max_relative = 1e-15);
    let e = 9.48e9;
    let p15 = steady_pressure(rho, v0, e, ed).unwrap();
    let p0 = steady_pressure_with_plateau(rho, v0, e, ed, 0.0).unwrap();
    assert_relative_eq!(p0, p15, max_relative = 1e-15);
    // With a plateau stress the jump conditions (p − σ_c)(ε_D + (p − σ_c)/E) = ρ v_a² hold.
    let sc = 0.01 * rho * v0 * v0;
    let p = steady_pressure_with_plateau(rho, v0, e, ed, sc).unwrap();
    let v_a = v0 - sc / (rho * (e / rho).sqrt());
    let q = p - sc;
    assert_relative_eq!(q * (ed + q / e), rho * v_a * v_a, max_relative = 1e-12);
}

#[test]
fn modulus_eq16() {
    let e = foam_modulus(7.3e6, 1e-3).unwrap();
    assert_relative_eq!(e, 3.0 * 3f64.sqrt() * 7.3e6 / 4e-3, max_relative = 1e-15);
    // ρ_m v0²/E = 4ρ̄v̄0²/(3√3) (docs/physics.md §6).
    let mat = FoamMaterial::reference(0.3);
    let v0 = 700.0;
    let vb = mat.normalised_velocity(v0).unwrap();
    assert_relative_eq!(
        mat.density() * v0 * v0 / mat.modulus().unwrap(),
        4.0 * 0.3 * vb * vb / (3.0 * 3f64.sqrt()),
        max_relative = 1e-12
    );
}

#[test]
fn momentum_sharing_eqs_20_22_23() {
    for &m in &[0.5, 1.0, 4.0, 16.0] {
        let plastic = plastic_collision_impulse_ratio(m).unwrap();
        assert_relative_eq!(plastic, m / (1.0 + m), max_relative = 1e-15);
        assert_relative_eq!(single_particle_impulse_ratio(m, 0.0).unwrap(), plastic);
        assert_relative_eq!(
            single_particle_impulse_ratio(m, 1.0).unwrap(),
            2.0 * plastic
        );
    }
    assert_relative_eq!(
        plastic_collision_time(0.8, 1.0).unwrap(),
        1.2,
        max_relative = 1e-15
    );
    // M̄ → ∞: t̂_ss → ε_D.
    assert_relative_eq!(
        plastic_collision_time(0.8, 1e12).unwrap(),
        0.8,
        max_relative = 1e-11
    );
}

#[test]
fn shock_width_eq_a6_roundtrip() {
    let eta = viscosity_for_shock_width(2e-3, 0.7, 540.0, 500.0).unwrap();
    assert_relative_eq!(
        shock_width(eta, 0.7, 540.0, 500.0).unwrap(),
        2e-3,
        max_relative = 1e-15
    );
}

#[test]
fn viscous_transient_eqs_a11_a15() {
    let (rho, v0, ed) = (540.0, 500.0, 0.7778);
    let eta = viscosity_for_shock_width(2e-3, ed, rho, v0).unwrap();
    let tr = ViscousTransient::new(rho, v0, eta, ed).unwrap();
    let tc = tr.end_time();
    // A14 from A13: ε(0, t_c) = ε_D.
    assert_relative_eq!(tr.strain(tc), ed, max_relative = 1e-12);
    // A15 from A11 at t_c.
    assert_relative_eq!(tr.pressure(tc), tr.end_pressure(), max_relative = 1e-12);
    // p ∝ t^−1/2 and the impulse is its integral.
    assert_relative_eq!(
        tr.pressure(4.0 * tc),
        0.5 * tr.pressure(tc),
        max_relative = 1e-12
    );
    let (a, b) = (0.3 * tc, 0.31 * tc);
    let mid = tr.pressure(0.5 * (a + b));
    assert_relative_eq!(
        (tr.impulse(b) - tr.impulse(a)) / (b - a),
        mid,
        max_relative = 1e-4
    );
    // p = η ε̇ at the wall (Eq. A8 with A12).
    assert_relative_eq!(
        tr.pressure(tc),
        eta * tr.strain_rate(tc),
        max_relative = 1e-12
    );
}
