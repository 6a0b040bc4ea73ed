//! The engine's run-time guards: each stops the step with its error, naming the step and the
//! disc, on a world made to trip it (and each test fails if its guard is taken out).

mod common;

use common::*;
use dem::*;

/// Three discs at rest well apart above the target, between walls 20 D apart.
fn world() -> World {
    let pos = vec![
        Vec2::new(5.0 * D, 3.0 * D),
        Vec2::new(10.0 * D, 3.0 * D),
        Vec2::new(15.0 * D, 3.0 * D),
    ];
    let vel = vec![Vec2::ZERO; 3];
    let mut s = spec(pos, vel, 0.8, 0.5, Lateral::Walls { width: 20.0 * D });
    s.max_overlap_fraction = 0.05;
    World::new(s).unwrap()
}

/// The stable id of the disc that starts at x1 = `x0`.
fn id_at(w: &World, x0: f64) -> (usize, u32) {
    let p = w.synced_particles().expect("positions current");
    let i = (0..p.n_local)
        .find(|&i| (p.x[i] - x0).abs() < 1e-3 * D)
        .unwrap();
    (i, p.id[i])
}

#[test]
fn a_non_finite_velocity_stops_the_step_naming_the_disc() {
    let mut w = world();
    let mut pipe = Pipeline::new();
    pipe.step(&mut w).unwrap();
    let (i, id) = id_at(&w, 10.0 * D);
    w.particles_mut().vx[i] = f64::NAN;
    match pipe.step(&mut w) {
        Err(DemError::NonFinite { id: got, step, .. }) => {
            assert_eq!((got, step), (id, 1));
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
}

#[test]
fn an_overlap_above_the_limit_stops_the_step_naming_both_discs() {
    let mut w = world();
    let mut pipe = Pipeline::new();
    pipe.step(&mut w).unwrap();
    // Two discs put at 0.1 D overlap (twice the limit), at rest: the next force pass sees it.
    let (i, a) = id_at(&w, 5.0 * D);
    let (j, b) = id_at(&w, 10.0 * D);
    w.particles_mut().x[j] = w.particles_mut().x[i] + 0.9 * D;
    w.options.always_rebuild = true;
    match pipe.step(&mut w) {
        Err(DemError::Overlap {
            id,
            other,
            overlap_over_d,
            ..
        }) => {
            let pair = [format!("disc {a}"), format!("disc {b}")];
            assert!(
                (id == a && other == pair[1]) || (id == b && other == pair[0]),
                "{id} against {other}"
            );
            assert!((overlap_over_d - 0.1).abs() < 1e-3, "{overlap_over_d}");
        }
        other => panic!("expected Overlap, got {other:?}"),
    }
}

#[test]
fn a_disc_past_a_side_wall_stops_the_step_as_escaped() {
    let mut w = world();
    let mut pipe = Pipeline::new();
    pipe.step(&mut w).unwrap();
    let (i, id) = id_at(&w, 15.0 * D);
    // Far past the wall at x1 = W, so far that no plane can have checked it.
    w.particles_mut().x[i] = 30.0 * D;
    w.options.always_rebuild = true;
    match pipe.step(&mut w) {
        Err(DemError::Escaped {
            id: got, through, ..
        }) => {
            assert_eq!(got, id);
            assert_eq!(through, "a side wall");
        }
        other => panic!("expected Escaped, got {other:?}"),
    }
}
