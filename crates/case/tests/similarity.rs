//! The disc thickness b at fixed v̄0 is an exact similarity of the 2D model (docs/physics.md
//! §3): every disc mass and every contact's effective mass scale with b while the stiffness
//! stays, so ω_0, γ_n, Δt and 1/v0 (v0 = v̄0·√(K_n/(ρ_s b))) all scale with √b, and the
//! normalised histories (t̂, p̄, Ī_t) are the same. With b multiplied by 4 every one of those
//! factors is an exact power of two, so the two runs agree to the last bit or nearly: this is
//! why the paper check of P11 does not judge D/b (a check that holds by construction).

use case::setup::generate_positions;
use case::spec::{EndFile, HeightFile, TargetKindFile};
use case::{CaseFile, Run};

/// Problem B at test scale (W = 20 D, H = 40 D, ρ̄ = 0.2, v̄0 = 0.304, M̄ = 4) with disc
/// thickness `b` [m], run to t̂ = 1.
fn rows(b: f64) -> Vec<(f64, f64, f64, f64)> {
    let mut f = CaseFile::default();
    f.column.relative_density = 0.2;
    f.column.normalised_velocity = Some(0.304);
    f.column.width = 20.0;
    f.column.height = Some(HeightFile::Diameters(40.0));
    f.target.kind = TargetKindFile::Free;
    f.target.mass_ratio = Some(4.0);
    f.particles.thickness = b;
    f.run.end = EndFile::Time;
    f.run.end_t_hat = Some(1.0);
    f.run.output_interval_t_bar = 2.0;
    let c = f.validate().unwrap();
    let pos = generate_positions(&c).unwrap();
    let mut r = Run::new(c, &pos).unwrap();
    while !r.advance(100_000).unwrap() {}
    r.rows
        .iter()
        .map(|row| {
            (
                row.t_hat.unwrap(),
                row.p_bar,
                row.it_over_i0.unwrap(),
                row.it,
            )
        })
        .collect()
}

#[test]
fn disc_thickness_at_fixed_normalised_velocity_changes_no_normalised_value() {
    let (a, b) = (rows(1e-3), rows(4e-3));
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 20, "{} rows", a.len());
    let mut worst: f64 = 0.0;
    for (x, y) in a.iter().zip(&b) {
        // The runs do differ: the areal impulse m·v0/(W b) scales as 4 × ½ / 4.
        if x.3 != 0.0 {
            assert_eq!(y.3 / x.3, 0.5, "impulse {} against {}", x.3, y.3);
        }
        for (u, v) in [(x.0, y.0), (x.1, y.1), (x.2, y.2)] {
            let scale = u.abs().max(v.abs()).max(1e-300);
            worst = worst.max((u - v).abs() / scale);
        }
    }
    eprintln!("largest relative difference of t̂, p̄, Ī_t between b and 4b: {worst:e}");
    // Round-off only: the power-of-two factors are exact, and what is not (the Δt chosen from
    // t_c, sums in another order) differs by a few ulps, which a short impact does not amplify
    // beyond 1e-9.
    assert!(worst <= 1e-9, "{worst:e}");
}
