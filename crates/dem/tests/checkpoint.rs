//! Saving and restoring the engine state resumes to the same bits.

mod common;
use common::*;
use dem::codec::{Reader, Writer};
use dem::*;

fn world(lateral: Lateral, kind: TargetKind) -> World {
    let (pos, vel) = random_box(400, 20.0 * D, 40.0 * D, 3.0, 21);
    let vel: Vec<Vec2> = vel.into_iter().map(|v| v + Vec2::new(0.0, -30.0)).collect();
    let mut s = spec(pos, vel, 0.8, 0.7, lateral);
    s.target_kind = kind;
    World::new(s).unwrap()
}

fn state_bits(w: &World) -> Vec<u8> {
    let mut out = Writer::new();
    dem::checkpoint::encode_state(w, &mut out);
    out.buf
}

#[test]
fn resume_from_a_saved_state_gives_identical_bits() {
    let cases = [
        (Lateral::Walls { width: 20.0 * D }, TargetKind::Fixed),
        (
            Lateral::Periodic { width: 20.0 * D },
            TargetKind::Free {
                mass: 50.0 * disc().mass(),
            },
        ),
        (Lateral::Open, TargetKind::Fixed),
    ];
    for (lateral, kind) in cases {
        let mut a = world(lateral, kind);
        let mut pa = Pipeline::new();
        for _ in 0..1500 {
            pa.step(&mut a).unwrap();
        }
        let saved = state_bits(&a);
        for _ in 0..1500 {
            pa.step(&mut a).unwrap();
        }
        let mut b = world(lateral, kind);
        dem::checkpoint::decode_state(&mut b, &mut Reader::new(&saved)).unwrap();
        let mut pb = Pipeline::new();
        for _ in 0..1500 {
            pb.step(&mut b).unwrap();
        }
        assert!(a.out.pair_contacts > 0 || a.out.target_contacts > 0 || a.neighbors.builds > 10);
        assert_eq!(
            state_bits(&a),
            state_bits(&b),
            "{lateral:?} {kind:?}: resumed state differs"
        );
    }
}

/// The walled world after `steps` steps.
fn walled_after(steps: usize) -> World {
    let mut a = world(Lateral::Walls { width: 20.0 * D }, TargetKind::Fixed);
    let mut p = Pipeline::new();
    for _ in 0..steps {
        p.step(&mut a).unwrap();
    }
    a
}

#[test]
fn damaged_states_are_refused() {
    let a = walled_after(200);
    let saved = state_bits(&a);
    for cut in [0, 7, 100, saved.len() / 2, saved.len() - 1] {
        let mut b = world(Lateral::Walls { width: 20.0 * D }, TargetKind::Fixed);
        assert!(
            dem::checkpoint::decode_state(&mut b, &mut Reader::new(&saved[..cut])).is_err(),
            "cut {cut}"
        );
    }
    // A world of another size refuses the state.
    let (pos, vel) = random_box(10, 20.0 * D, 40.0 * D, 3.0, 1);
    let mut small =
        World::new(spec(pos, vel, 0.8, 0.7, Lateral::Walls { width: 20.0 * D })).unwrap();
    let e = dem::checkpoint::decode_state(&mut small, &mut Reader::new(&saved)).unwrap_err();
    assert!(e.to_string().contains("discs"), "{e}");
}

#[test]
fn states_with_impossible_values_are_refused() {
    let a = walled_after(200);
    let refused = |edit: &dyn Fn(&mut World), expect: &str| {
        let mut bad = a.clone();
        edit(&mut bad);
        let bytes = state_bits(&bad);
        let mut b = world(Lateral::Walls { width: 20.0 * D }, TargetKind::Fixed);
        let e = dem::checkpoint::decode_state(&mut b, &mut Reader::new(&bytes)).unwrap_err();
        assert!(e.to_string().contains(expect), "{expect}: {e}");
    };
    // The untouched state is accepted, so the edits below are what is refused.
    let mut b = world(Lateral::Walls { width: 20.0 * D }, TargetKind::Fixed);
    dem::checkpoint::decode_state(&mut b, &mut Reader::new(&state_bits(&a))).unwrap();
    refused(&|w| w.particles_mut().vx[3] = f64::NAN, "non-finite vx");
    refused(&|w| w.particles_mut().y[0] = f64::INFINITY, "non-finite y");
    refused(
        &|w| w.particles_mut().wall_xi[5][1] = f64::NAN,
        "wall history",
    );
    refused(&|w| w.target.v = f64::NAN, "target velocity");
    refused(&|w| w.time += w.params().dt, "not its step");
    refused(
        &|w| {
            let c = &mut w.neighbors.chunks[0];
            let k = (0..c.start.len() - 1)
                .find(|&k| c.start[k + 1] > c.start[k])
                .expect("a disc with neighbours");
            let e = c.start[k] as usize;
            c.nbr[e] = k as u32;
        },
        "damaged neighbour list",
    );
    // A frozen disc (the deferred tail is frozen) with no entries of its own, listed as someone's
    // neighbour.
    refused(
        &|w| {
            let c = &w.neighbors.chunks[0];
            let j = c
                .nbr
                .iter()
                .map(|&j| j as usize)
                .find(|&j| j + 1 < c.start.len() && c.start[j + 1] == c.start[j])
                .expect("a listed disc with no entries of its own");
            w.particles_mut().frozen[j] = true;
        },
        "damaged neighbour list",
    );
}
