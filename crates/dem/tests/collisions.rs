//! Binary collisions against the closed forms of the contact law (docs/physics.md §3, Eqs. 4–5).

mod common;
use common::*;
use dem::*;

/// Run until the contact has ended; return the world and the time the contact ended, found by
/// linear interpolation of the overlap between the last step in contact and the first step out
/// (the contact starts at t = 0: the bodies touch exactly then).
fn collide(mut w: World, mut overlap: impl FnMut(&World) -> f64) -> (World, f64) {
    let mut pipe = Pipeline::new();
    let mut prev = overlap(&w);
    let mut started = false;
    for _ in 0..100_000 {
        pipe.step(&mut w).unwrap();
        let ov = overlap(&w);
        if ov > 0.0 {
            started = true;
        } else if started {
            let t_end = w.time - w.params().dt * (-ov) / (prev - ov);
            return (w, t_end);
        }
        prev = ov;
    }
    panic!("the contact never ended");
}

fn pair_overlap(w: &World) -> f64 {
    let p = w.synced_particles().expect("positions current");
    D - (p.pos(1) - p.pos(0)).norm()
}

fn target_overlap(w: &World) -> f64 {
    0.5 * D - w.synced_particles().expect("positions current").y[0]
}

fn touching(w: &World) -> f64 {
    if w.out.pair_contacts > 0 || w.out.target_contacts > 0 {
        1.0
    } else {
        -1.0
    }
}

#[test]
fn head_on_disc_disc_restitution_and_duration() {
    for e in [0.5, 0.8, 0.99] {
        let v = 5.0;
        let pos = vec![Vec2::new(0.0, 10.0 * D), Vec2::new(D, 10.0 * D)];
        let vel = vec![Vec2::new(v, 0.0), Vec2::new(-v, 0.0)];
        // Velocity Verlet evaluates the dashpot with the half-step velocity (as LAMMPS does),
        // an O(Δt) bias in e: +4.4% for e = 0.8 at the default Δt = t_c/10 (see
        // `cargo run --example restitution_scan`). At Δt = t_c/200 it is below 0.4%.
        let mut s = spec(pos, vel, e, 0.7, Lateral::Open);
        s.dt /= 20.0;
        let w = World::new(s).unwrap();
        let tc = w.params().pair.collision_time();
        let tc_eq5 = -2.0 * e.ln() / w.params().pair.gamma_n;
        assert!((tc / tc_eq5 - 1.0).abs() < 1e-12, "Eq. 5 two ways");
        let dt = w.params().dt;
        let (w, dur) = collide(w, pair_overlap);
        let p = w.synced_particles().expect("positions current");
        let i0 = p.index_of(0).unwrap();
        let i1 = p.index_of(1).unwrap();
        let e_meas = (p.vx[i1] - p.vx[i0]) / (2.0 * v);
        assert!(
            (e_meas / e - 1.0).abs() < 0.005,
            "e = {e}: measured {e_meas}"
        );
        assert!(
            (dur - tc).abs() <= dt,
            "e = {e}: contact lasted {dur:e} s, Eq. 5 gives {tc:e} s"
        );
    }
}

#[test]
fn head_on_disc_wall_restitution_and_duration() {
    for e in [0.5, 0.8, 0.99] {
        let v = 5.0;
        // Touching exactly at t = 0, so the contact starts at t = 0.
        let pos = vec![Vec2::new(5.0 * D, 0.5 * D)];
        let vel = vec![Vec2::new(0.0, -v)];
        let mut s = spec(pos, vel, e, 0.7, Lateral::Walls { width: 10.0 * D });
        s.dt /= 20.0;
        let w = World::new(s).unwrap();
        let tc = w.walls.target_model.collision_time();
        let dt = w.params().dt;
        let (w, dur) = collide(w, target_overlap);
        let e_meas = w.synced_particles().expect("positions current").vy[0] / v;
        assert!(
            (e_meas / e - 1.0).abs() < 0.005,
            "e = {e}: measured {e_meas}"
        );
        assert!(
            (dur - tc).abs() <= dt,
            "e = {e}: contact lasted {dur:e} s, Eq. 5 gives {tc:e} s"
        );
        // The target received the impulse m v (1 + e) (measured), within round-off.
        let jt = w.impulses.target;
        assert!((jt / (w.params().mass * v * (1.0 + e_meas)) - 1.0).abs() < 1e-9);
    }
}

#[test]
fn oblique_sliding_impact_gives_the_coulomb_impulse_ratio() {
    // e = 1 keeps F_n ≥ 0 throughout (no attractive dashpot tail), so a disc that slides for the
    // whole contact receives a tangential impulse of exactly μ times the normal impulse, and a
    // spin change R·J_t/I.
    for mu in [0.1, 0.3, 0.7] {
        let (vt, vn) = (50.0, 2.0);
        let pos = vec![Vec2::new(5.0 * D, 0.5 * D + 1e-9)];
        let vel = vec![Vec2::new(vt, -vn)];
        let w = World::new(spec(pos, vel, 1.0, mu, Lateral::Open)).unwrap();
        let (w, _) = collide(w, touching);
        let p = w.synced_particles().expect("positions current");
        let jn = w.params().mass * (p.vy[0] + vn);
        let jt = w.params().mass * (p.vx[0] - vt);
        assert!(
            (-jt / jn / mu - 1.0).abs() < 1e-9,
            "μ = {mu}: ratio {}",
            -jt / jn
        );
        // Friction at the bottom of a disc moving in +x1 spins it clockwise: Δω = R·J_t/I.
        let dw = w.params().disc.radius() * jt / w.params().inertia;
        assert!((p.omega[0] / dw - 1.0).abs() < 1e-9);
    }
}

#[test]
fn oblique_sticking_impact_spins_the_disc_up_as_the_closed_form_says() {
    // Full stick: with K_s = K_n/3 the tangential oscillation of the contact point of a disc
    // (effective mass m/3, since 1/m + R²/I = 3/m for I = mD²/8) has the period of the normal
    // one, and F_t/F_n = K_s v_t/(K_n v_n) stays constant, so with μ above it the contact never
    // slips. Closed form at separation: the contact point's slip velocity is reversed, the centre
    // keeps v_t/3 and the disc spins at ω = −4v_t/(3R).
    let (vt, vn) = (1.0, 5.0);
    let pos = vec![Vec2::new(5.0 * D, 0.5 * D + 1e-12)];
    let vel = vec![Vec2::new(vt, -vn)];
    let mut s = spec(pos, vel, 1.0, 1.0, Lateral::Open);
    s.ks = KN / 3.0;
    s.dt /= 10.0;
    let w = World::new(s).unwrap();
    let r = w.params().disc.radius();
    let (w, _) = collide(w, touching);
    let p = w.synced_particles().expect("positions current");
    assert!(
        (p.vx[0] / (vt / 3.0) - 1.0).abs() < 2e-3,
        "v1 = {}",
        p.vx[0]
    );
    assert!(
        (p.omega[0] * r / (-4.0 * vt / 3.0) - 1.0).abs() < 2e-3,
        "Rω = {}",
        p.omega[0] * r
    );
    let slip = p.vx[0] + r * p.omega[0];
    assert!((slip / -vt - 1.0).abs() < 2e-3);
}

/// The target is a half-space: a disc striking it so fast that its centre passes the surface
/// (peak overlap v/ω_0 > R for an undamped contact) is pushed back out like any other, with the
/// closed-form peak overlap and restitution; only a disc farther past the surface than the
/// overlap guard allows counts as escaped.
#[test]
fn a_disc_pressed_past_the_target_surface_is_pushed_back() {
    let pos = vec![Vec2::new(5.0 * D, 0.5 * D)];
    let mut s = spec(
        pos,
        vec![Vec2::ZERO],
        1.0,
        0.0,
        Lateral::Walls { width: 10.0 * D },
    );
    s.dt /= 20.0;
    s.max_overlap_fraction = 0.9;
    // A small skin, so that the lists are rebuilt (and escapes checked) while the centre is
    // below the surface.
    s.skin = 0.1 * D;
    let m = s.disc.mass();
    let omega0 = (s.kn / m).sqrt();
    // Peak overlap 0.7 D: the centre ends 0.2 D below the surface.
    let v = 0.7 * D * omega0;
    s.velocities = vec![Vec2::new(0.0, -v)];
    let w = World::new(s).unwrap();
    let mut peak = 0.0f64;
    let (w, _) = collide(w, |w| {
        let ov = target_overlap(w);
        peak = peak.max(ov);
        ov
    });
    assert!(
        (peak / (0.7 * D) - 1.0).abs() < 2e-3,
        "peak overlap {} D",
        peak / D
    );
    assert!(
        (w.synced_particles().expect("positions current").vy[0] / v - 1.0).abs() < 2e-3,
        "e = 1 rebound"
    );
    assert!(w.synced_particles().expect("positions current").y[0] > 0.5 * D);
}
