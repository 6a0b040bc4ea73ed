//! A single disc striking a free target (problem B's target, docs/physics.md §4) head-on: the momentum
//! exchange of Eq. 20, Ī_t = M̄/(1+M̄)·(1+e), with M̄ the target-to-disc mass ratio here.
//!
//! What the engine's contact law implies. Every disc–plane contact uses m_eff = m_p (docs/physics.md §3:
//! "walls and targets are rigid"), so the dashpot coefficient of a disc–target contact is
//! c = m_p·γ_w, with γ_w the wall value of Eq. 4 for the target's e. A target of finite mass M
//! makes the relative motion δ a damped oscillator with the true reduced mass
//! m_r = m_p·M/(m_p + M) = m_p/s, s = 1 + 1/M̄:
//!   m_r δ̈ + c δ̇ + K_n δ = 0,  ζ' = c/(2 sqrt(K_n m_r)) = ζ_w·sqrt(s),
//! with ζ_w = −ln e / sqrt(π² + ln² e) the damping ratio that gives e against a fixed wall. The
//! contact ends when δ returns to zero (no clamping), after half a damped period, and the
//! realised restitution is
//!   e' = exp(−π ζ'/sqrt(1 − ζ'²))  (< e for every finite M̄; e' → e as M̄ → ∞),
//! so the target receives Ī_t = M̄/(1+M̄)·(1+e'). For e = 0.8, M̄ = 1: e' = 0.7288, Ī_t = 0.8644
//! against 0.9 from Eq. 20 with the nominal e. In a real problem B the target outweighs one disc
//! by M̄·N (N discs in the column), so there e' = e to O(1/(M̄N)).

mod common;
use common::*;
use dem::*;

const V: f64 = 5.0;
const E: f64 = 0.8;

/// e' of the engine's disc–target law for a target of `mbar` disc masses (module docs).
fn e_free(e: f64, mbar: f64) -> f64 {
    let zeta_w = -e.ln() / (std::f64::consts::PI.powi(2) + e.ln().powi(2)).sqrt();
    let zeta = zeta_w * (1.0 + 1.0 / mbar).sqrt();
    (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp()
}

/// Eq. 20 for a single disc and restitution `e`.
fn eq20(mbar: f64, e: f64) -> f64 {
    mbar / (1.0 + mbar) * (1.0 + e)
}

/// A disc touching the target plane exactly at t = 0, moving at −V ê2; the target free with
/// `mbar` disc masses (or fixed for `None`); Δt = t_c(disc–disc)/`steps_per_tc`.
fn world(mbar: Option<f64>, steps_per_tc: f64) -> World {
    let pos = vec![Vec2::new(0.0, 0.5 * D)];
    let vel = vec![Vec2::new(0.0, -V)];
    let mut s = spec(pos, vel, E, 0.0, Lateral::Open);
    s.dt *= 10.0 / steps_per_tc;
    if let Some(mb) = mbar {
        s.target_kind = TargetKind::Free {
            mass: mb * disc().mass(),
        };
    }
    World::new(s).unwrap()
}

/// Step until the disc and the target have separated for good (the contact began at t = 0);
/// returns the number of steps in contact.
fn collide(w: &mut World) -> u64 {
    let mut pipe = Pipeline::new();
    let (mut started, mut in_contact) = (false, 0);
    for _ in 0..1_000_000 {
        pipe.step(w).unwrap();
        if w.out.target_contacts > 0 {
            started = true;
            in_contact += 1;
        } else if started && w.particles_mut().vy[0] > w.target.v {
            return in_contact;
        }
    }
    panic!("the contact never ended");
}

/// Ī_t: target momentum along −x2 over the disc's incoming momentum m_p·V.
fn it_bar(w: &World) -> f64 {
    -w.target.momentum() / (w.params().mass * V)
}

/// The engine's scheme written out for the two bodies alone, in the engine's order of operations
/// (half kick with the old force, drift, force from the half-step velocities, half kick). Returns
/// (disc v2, target v2, impulse on the target along −x2) after separation.
fn replica(m: f64, mt: f64, kn: f64, damp: f64, r: f64, dt: f64) -> (f64, f64, f64) {
    let h = 0.5 * dt;
    let (mut y, mut v, mut yt, mut vt) = (r, -V, 0.0, 0.0);
    let (mut f, mut started, mut imp) = (0.0, false, 0.0);
    for _ in 0..1_000_000 {
        v += h * f / m;
        y += dt * v;
        imp += h * f;
        vt -= h * f / mt;
        yt += dt * vt;
        let overlap = r - (y - yt);
        f = if overlap > 0.0 {
            started = true;
            kn * overlap + damp * (vt - v)
        } else {
            0.0
        };
        v += h * f / m;
        vt -= h * f / mt;
        imp += h * f;
        if started && overlap <= 0.0 && v > vt {
            return (v, vt, imp);
        }
    }
    panic!("replica: the contact never ended");
}

#[test]
fn the_engine_steps_a_free_target_exactly_as_velocity_verlet_prescribes() {
    // At the default Δt = t_c/10, where the integrator's bias is largest: the engine and the
    // two-body scheme written out above agree to round-off, so whatever differs from the closed
    // form below is the scheme itself, not the coupling of the target.
    for mbar in [0.5, 1.0, 4.0] {
        let mut w = world(Some(mbar), 10.0);
        collide(&mut w);
        let mt = mbar * w.params().mass;
        let m = &w.walls.target_model;
        let (v, vt, imp) = replica(w.params().mass, mt, m.kn, m.damp, 0.5 * D, w.params().dt);
        let scale = V;
        assert!(
            (w.particles_mut().vy[0] - v).abs() < 1e-12 * scale,
            "M̄ = {mbar}: disc v2 {} vs {v}",
            w.particles_mut().vy[0]
        );
        assert!(
            (w.target.v - vt).abs() < 1e-12 * scale,
            "M̄ = {mbar}: target v2 {} vs {vt}",
            w.target.v
        );
        // The engine's impulse record is the target's momentum, to round-off.
        let it = w.impulses.target;
        assert!((it - imp).abs() < 1e-12 * w.params().mass * V);
        assert!((it + mt * w.target.v).abs() < 1e-12 * w.params().mass * V);
        // Disc and target together keep the disc's incoming momentum.
        let total = w.params().mass * w.particles_mut().vy[0] + mt * w.target.v;
        assert!((total + w.params().mass * V).abs() < 1e-12 * w.params().mass * V);
    }
}

/// γ' = c/m_r [1/s], the damping rate of the disc–target oscillator (module docs); γ_w for a
/// fixed target.
fn gamma_rel(w: &World) -> f64 {
    let c = w.walls.target_model.damp;
    match w.target.kind {
        TargetKind::Fixed | TargetKind::Driven => c / w.params().mass,
        TargetKind::Free { mass } => c * (w.params().mass + mass) / (w.params().mass * mass),
    }
}

/// Tolerance on the momentum exchanged, relative: γ'Δt/2.
///
/// Velocity Verlet integrates the contact force with the trapezoidal rule, and the force jumps
/// twice: at onset from 0 to c·v0 (the first sample, at t = 0, has zero overlap and no force) and
/// at release from −c·e'v0 (the unclamped dashpot pulls) to 0, somewhere inside a step. Each jump
/// J costs at most (Δt/2)·J of impulse, so the relative velocity after the contact is off by at
/// most (Δt/2)(c/m_r)(v0 + e'v0), i.e. (1 + e') — and with it Ī_t — by a fraction γ'Δt/2. The
/// evaluation of the dashpot at the half-step velocity adds a smooth error of the same order but
/// a smaller coefficient. A scan of 16 values of Δt from t_c/10 to t_c/3200 and M̄ = 0.5, 1, 4
/// gave errors between −0.03 and +0.42 times γ'Δt, so the bound holds with room and the test
/// checks first-order convergence to the closed form.
fn tolerance(w: &World) -> f64 {
    0.5 * gamma_rel(w) * w.params().dt
}

#[test]
fn single_disc_on_a_free_target_follows_the_closed_form_of_the_contact_law() {
    for steps_per_tc in [10.0, 200.0, 2000.0] {
        // The fixed target first: the realised wall e, and Eq. 20's M̄ → ∞ limit 1 + e.
        let mut wall = world(None, steps_per_tc);
        collide(&mut wall);
        let e_wall = wall.particles_mut().vy[0] / V;
        let tol = tolerance(&wall);
        eprintln!(
            "fixed target, Δt = t_c/{steps_per_tc}: e = {e_wall:.6} ({:+.3}%, tolerance on 1 + e \
             {:.3}%)",
            (e_wall / E - 1.0) * 100.0,
            tol * 100.0
        );
        assert!(((1.0 + e_wall) / (1.0 + E) - 1.0).abs() <= tol);
        for mbar in [0.5, 1.0, 4.0] {
            let closed = eq20(mbar, e_free(E, mbar));
            let mut w = world(Some(mbar), steps_per_tc);
            collide(&mut w);
            let it = it_bar(&w);
            let tol = tolerance(&w);
            let e_meas = (w.particles_mut().vy[0] - w.target.v) / V;
            eprintln!(
                "M̄ = {mbar}, Δt = t_c/{steps_per_tc}: Ī_t = {it:.6}, closed form {closed:.6} \
                 ({:+.4}%, tolerance {:.4}%); e' = {e_meas:.6}, closed form {:.6}; Eq. 20 with \
                 e = {E}: {:.6}, with the measured wall e: {:.6}",
                (it / closed - 1.0) * 100.0,
                tol * 100.0,
                e_free(E, mbar),
                eq20(mbar, E),
                eq20(mbar, e_wall)
            );
            assert!(
                (it / closed - 1.0).abs() <= tol,
                "M̄ = {mbar}, Δt = t_c/{steps_per_tc}: Ī_t = {it} vs closed form {closed}"
            );
        }
    }
}

#[test]
fn eq20_with_the_nominal_e_overestimates_a_light_target_by_the_reduced_mass_effect() {
    // The engine's m_eff = m_p for disc–plane contacts (docs/physics.md §3) makes a light free target a
    // more dissipative partner than a wall: e' < e, the more so the lighter the target. Eq. 20
    // with the nominal e overestimates the single-disc exchange by the factor (1+e)/(1+e').
    // This pins that design choice: if disc–target contacts ever use the two-body reduced mass,
    // e' = e and this test must be revisited.
    let mut prev = 0.0;
    for mbar in [0.5, 1.0, 4.0, 1e3] {
        let mut w = world(Some(mbar), 2000.0);
        collide(&mut w);
        let it = it_bar(&w);
        let nominal = eq20(mbar, E);
        let expected_ratio = (1.0 + E) / (1.0 + e_free(E, mbar));
        eprintln!(
            "M̄ = {mbar}: Ī_t = {it:.5}, Eq. 20 (e = {E}) = {nominal:.5}, ratio {:.5}, \
             predicted {expected_ratio:.5}",
            nominal / it
        );
        assert!((nominal / it / expected_ratio - 1.0).abs() <= tolerance(&w));
        let deficit = nominal / it - 1.0;
        if mbar <= 4.0 {
            assert!(deficit > 0.005, "M̄ = {mbar}: deficit {deficit}");
        }
        if mbar > 0.5 {
            assert!(deficit < prev, "the deficit must fall as M̄ rises");
        }
        prev = deficit;
    }
    // A heavy target is a wall: Ī_t → 1 + e.
    let mut w = world(Some(1e9), 2000.0);
    collide(&mut w);
    let mut wall = world(None, 2000.0);
    collide(&mut wall);
    let e_wall = wall.particles_mut().vy[0] / V;
    assert!((it_bar(&w) / (1.0 + e_wall) - 1.0).abs() < 1e-6);
}
