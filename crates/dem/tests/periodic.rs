//! Periodic sides (`Lateral::Periodic`): discs that cross x1 = W are wrapped into [0, W) at the
//! next neighbour rebuild, pairs interact through the minimum image, and a contact that straddles
//! the boundary keeps its tangential history.

mod common;
use common::*;
use dem::*;

const W: f64 = 20.0 * D;
/// Common drift along x1 [m/s]: 2.4 D during the collision, 0.024 D per step at Δt = t_c/100,
/// so the skin (0.4 D) is used up about every 8 steps and the list is rebuilt ~12 times while the
/// discs touch.
const U: f64 = 2000.0;

/// Two discs that touch at t = 0 and collide obliquely with friction (normal approach 10 m/s,
/// tangential slip 6 m/s, μ = 0.7: they stick and slide in turn), both drifting at U along x1.
/// The pair's centre starts at x1 = `xc`; `u` is the common drift along x1.
fn pair(xc: f64, u: f64) -> World {
    let n = Vec2::new(0.8, 0.6); // from disc 0 to disc 1
    let t = n.perp();
    let gap = 1e-9 * D;
    let c = Vec2::new(xc, 50.0 * D);
    let half = n * (0.5 * (D + gap));
    let pos = vec![c - half, c + half];
    let (vn, vt) = (10.0, 6.0);
    let drift = Vec2::new(u, 0.0);
    let vel = vec![
        drift + n * (0.5 * vn) + t * (0.5 * vt),
        drift - n * (0.5 * vn) - t * (0.5 * vt),
    ];
    let mut s = spec(pos, vel, 0.8, 0.7, Lateral::Periodic { width: W });
    s.dt /= 10.0;
    // One skin: the lateral drift then rebuilds often enough to catch the straddling contact.
    s.skin_mobile = s.skin;
    World::new(s).unwrap()
}

/// Per disc id: (x, y, vx, vy, ω, fx, fy, τ).
fn state(w: &World) -> [[f64; 8]; 2] {
    let p = w.synced_particles().expect("positions current");
    let mut out = [[0.0; 8]; 2];
    for (id, o) in out.iter_mut().enumerate() {
        let i = p.index_of(id as u32).unwrap();
        *o = [
            p.x[i], p.y[i], p.vx[i], p.vy[i], p.omega[i], p.fx[i], p.fy[i], p.tq[i],
        ];
    }
    out
}

/// Tangential history ξ of the pair of disc ids 0 and 1 (0 if not listed).
fn pair_xi(w: &World) -> f64 {
    let p = w.synced_particles().expect("positions current");
    let (i, j) = (p.index_of(0).unwrap(), p.index_of(1).unwrap());
    w.neighbors.history(i, j).unwrap_or(0.0)
}

#[test]
fn a_contact_carried_across_the_periodic_boundary_matches_the_same_contact_elsewhere() {
    // The pair crosses x1 = W half-way through its collision. References: the same pair
    // drifting far from the boundary (shifted by −W/2), and the same pair without the drift,
    // which is never rebuilt while in contact. Galilean invariance of the contact law makes all
    // three the same collision.
    let mut a = pair(W - 1.2 * D, U);
    let refs = [
        (pair(W / 2.0 - 1.2 * D, U), 0.5 * W, U),
        (pair(W / 2.0, 0.0), 0.5 * W - 1.2 * D, 0.0),
    ];
    let mut refs: Vec<_> = refs
        .into_iter()
        .map(|(w, shift, u)| (w, Pipeline::new(), shift, u))
        .collect();
    let mut pa = Pipeline::new();
    pa.prepare(&mut a).unwrap();
    for (b, pb, _, _) in refs.iter_mut() {
        pb.prepare(b).unwrap();
    }
    let (mut fmax, mut worst_f, mut worst_x, mut worst_v, mut worst_xi): (f64, f64, f64, f64, f64) =
        (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut steps_in_contact, mut beyond_w, mut straddling_rebuilds) = (0, false, 0);
    let mut xi_at_straddle: f64 = 0.0;
    let mut builds = a.neighbors.builds;
    let still_builds = refs[1].0.neighbors.builds;
    for _ in 0..400 {
        pa.step(&mut a).unwrap();
        let sa = state(&a);
        if a.out.pair_contacts > 0 {
            steps_in_contact += 1;
        }
        // Between rebuilds positions run on past W; at a rebuild they are wrapped into [0, W).
        beyond_w |= sa.iter().any(|s| s[0] >= W);
        if a.neighbors.builds > builds {
            builds = a.neighbors.builds;
            for s in &sa {
                assert!(
                    (0.0..W).contains(&s[0]),
                    "not wrapped: x = {:e} D",
                    s[0] / D
                );
            }
            if (sa[0][0] - sa[1][0]).abs() > 0.5 * W && a.out.pair_contacts > 0 {
                straddling_rebuilds += 1;
                xi_at_straddle = xi_at_straddle.max(pair_xi(&a).abs());
            }
        }
        for (b, pb, shift, u) in refs.iter_mut() {
            pb.step(b).unwrap();
            let sb = state(b);
            assert_eq!(a.out.pair_contacts, b.out.pair_contacts, "step {}", a.step);
            for (p, q) in sa.iter().zip(&sb) {
                let dx = neighbor::min_image(p[0] - q[0] - *shift - (U - *u) * a.time, W);
                worst_x = worst_x.max(dx.abs()).max((p[1] - q[1]).abs());
                worst_v = worst_v
                    .max((p[2] - q[2] - (U - *u)).abs())
                    .max((p[3] - q[3]).abs())
                    .max((p[4] - q[4]).abs() * 0.5 * D);
                fmax = fmax.max(q[5].hypot(q[6]));
                worst_f = worst_f
                    .max((p[5] - q[5]).abs())
                    .max((p[6] - q[6]).abs())
                    .max((p[7] - q[7]).abs() / (0.5 * D));
            }
            worst_xi = worst_xi.max((pair_xi(&a) - pair_xi(b)).abs());
        }
    }
    // The scenario happened as designed.
    assert!(steps_in_contact > 50, "{steps_in_contact} steps in contact");
    assert_eq!(a.out.pair_contacts, 0, "the collision must be over");
    assert!(beyond_w, "no disc ran past x1 = W before a rebuild");
    assert!(
        straddling_rebuilds >= 2,
        "rebuilds while the contact straddled the boundary: {straddling_rebuilds}"
    );
    assert!(
        xi_at_straddle > 1e-4 * D,
        "the straddling contact must carry history: ξ = {xi_at_straddle:e} m"
    );
    assert_eq!(
        refs[1].0.neighbors.builds, still_builds,
        "the pair without drift must not be rebuilt"
    );
    // The crossing pair drifted 9.6 D past x1 = W: it ends in the first half of the strip.
    for s in &state(&a) {
        assert!(s[0] < 0.5 * W, "x = {} D", s[0] / D);
    }
    // Identical to round-off: a lost or mismatched history would change the tangential force by
    // up to μ|F_n| and the trajectories by ~1e-3 D.
    eprintln!(
        "max |Δx| = {:e} D, |Δv| = {worst_v:e} m/s, |ΔF|/F_max = {:e}; {straddling_rebuilds} \
         rebuilds while straddling, ξ = {:e} D (|Δξ| = {:e} D)",
        worst_x / D,
        worst_f / fmax,
        xi_at_straddle / D,
        worst_xi / D
    );
    assert!(worst_x < 1e-9 * D);
    assert!(worst_v < 1e-9 * U);
    assert!(worst_f < 1e-9 * fmax);
    assert!(
        worst_xi < 1e-9 * xi_at_straddle,
        "history differs by {worst_xi:e} m"
    );
}

#[test]
fn a_lone_disc_reappears_at_the_other_side_after_a_rebuild() {
    let mut s = spec(
        vec![Vec2::new(W - 0.1 * D, 10.0 * D)],
        vec![Vec2::new(U, 0.0)],
        0.8,
        0.7,
        Lateral::Periodic { width: W },
    );
    s.dt /= 10.0;
    let mut w = World::new(s).unwrap();
    let mut pipe = Pipeline::new();
    pipe.prepare(&mut w).unwrap();
    let mut unwrapped = W - 0.1 * D;
    let mut wrapped_once = false;
    for _ in 0..200 {
        let before = w.neighbors.builds;
        pipe.step(&mut w).unwrap();
        unwrapped += w.params().dt * U;
        let x = w.particles_mut().x[0];
        if w.neighbors.builds > before {
            assert!((0.0..W).contains(&x), "x = {} D", x / D);
        }
        // Whether wrapped yet or not, it is the same point of the periodic strip.
        let d = neighbor::min_image(x - unwrapped, W);
        assert!(d.abs() < 1e-12 * W, "drift {d:e} m");
        if unwrapped > W && x < 0.5 * W {
            wrapped_once = true;
            assert!((x - (unwrapped - W)).abs() < 1e-12 * W);
        }
        assert_eq!(w.particles_mut().vx[0], U);
        assert_eq!(w.particles_mut().vy[0], 0.0);
    }
    assert!(wrapped_once, "the disc was never wrapped");
    assert!(
        w.particles_mut().x[0] < 0.5 * W,
        "it ends near the start of the strip"
    );
}
