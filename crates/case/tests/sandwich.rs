//! A column striking a sandwich target (docs/physics.md §10): its rigid limit against the free
//! rigid target of the same mass (problem B), momentum passed exactly between the sand and the
//! structure, checkpoints, and the keys' validation.

use case::spec::{BackFile, CaseFile, CoreFile, HeightFile, TargetKindFile};
use case::{checkpoint, Run, Summary};

/// Problem B at W = 30 D, H = 60 D (ρ̄ = 0.2, v̄0 = 0.304, frictionless walls) on a sandwich of
/// faces 3 kg/m² and a 10 mm core of 1 kg/m², to t̂ = 2.5.
fn sandwich(core: CoreFile, back: BackFile) -> CaseFile {
    let mut f = CaseFile::default();
    f.column.width = 30.0;
    f.column.height = Some(HeightFile::Diameters(60.0));
    f.column.relative_density = 0.2;
    f.column.normalised_velocity = Some(0.304);
    f.side_walls.friction = 0.0;
    f.target.kind = TargetKindFile::Sandwich;
    f.target.front_areal_mass = Some(3.0);
    f.target.back_areal_mass = Some(3.0);
    f.target.back = Some(back);
    f.core = Some(core);
    f.run.end_t_hat = Some(2.5);
    f.run.output_interval_t_bar = 2.0;
    f
}

fn run(f: &CaseFile) -> (Run, Summary) {
    let c = f.validate().unwrap();
    let pos = case::setup::generate_positions(&c).unwrap();
    let mut r = Run::new(c, &pos).unwrap();
    while !r.advance(100_000).unwrap() {}
    let s = r.summary(0.0);
    (r, s)
}

/// A core of σ_c = 20 MPa and E_c = 10¹⁰ Pa (50 elements) that the column crushes.
fn crushing() -> CoreFile {
    CoreFile {
        crush_stress: 2.0e7,
        modulus: 1.0e10,
        elements: 50,
        ..CoreFile::default()
    }
}

/// A core that neither crushes nor flexes measurably: σ_c far above any pressure the sand
/// exerts, E_c = 10¹³ Pa (elastic strain ≈ 10⁻⁵).
fn rigid() -> CoreFile {
    CoreFile {
        thickness: 0.01,
        density: 100.0,
        crush_stress: 1.0e12,
        densification_strain: 0.8,
        modulus: 1.0e13,
        elements: 20,
    }
}

#[test]
fn a_rigid_core_behaves_as_the_free_rigid_target_of_the_same_mass() {
    let f = sandwich(rigid(), BackFile::Free);
    let (_, s) = run(&f);
    let total = 3.0 + 3.0 + 100.0 * 0.01;
    let mut b = f.clone();
    b.target.kind = TargetKindFile::Free;
    b.target.front_areal_mass = None;
    b.target.back_areal_mass = None;
    b.target.back = None;
    b.target.areal_mass = Some(total);
    b.core = None;
    let (_, rigid_target) = run(&b);
    let (a, r) = (
        s.It_ss_over_I0.unwrap(),
        rigid_target.It_ss_over_I0.unwrap(),
    );
    eprintln!("Ī_t: sandwich with a rigid core {a:.5}, free rigid target {r:.5}");
    // The structure differs from a rigid body by its elastic strain (≈ 1e-5) and its wave
    // transit h_c/c (≈ 3e-8 s, one DEM step), and the plane follows the front face one step
    // late: 1% bounds what these can change in the momentum taken.
    assert!((a / r - 1.0).abs() <= 0.01, "{a} against {r}");
    let sw = s.sandwich.unwrap();
    // Both faces end at the common velocity of a rigid body.
    assert!((sw.front_velocity_final_over_v0 / sw.back_velocity_final_over_v0 - 1.0).abs() <= 0.01);
    assert!(sw.core_compression_max_over_h < 1e-3 && !sw.core_densified);
}

#[test]
fn a_soft_core_lets_the_front_face_alone_take_the_early_impulse() {
    // σ_c = 10⁵ Pa, three orders below the sand's pressure; E_c = 10¹¹ Pa, so that the
    // densified core carries the load once crushed; ρ_c = 1 kg/m³, so that the crushed core
    // that moves with the face (0.01 kg/m² in all) does not add to its mass.
    let soft = CoreFile {
        crush_stress: 1.0e5,
        modulus: 1.0e11,
        density: 1.0,
        elements: 50,
        ..CoreFile::default()
    };
    let f = sandwich(soft, BackFile::Supported);
    let (r, _) = run(&f);
    let mut b = f.clone();
    b.target.kind = TargetKindFile::Free;
    b.target.front_areal_mass = None;
    b.target.back_areal_mass = None;
    b.target.back = None;
    b.target.areal_mass = Some(3.0);
    b.core = None;
    let (face, _) = run(&b);
    // The same column on a rigid target of the whole structure's mass.
    b.target.areal_mass = Some(3.0 + 3.0 + 0.01);
    let (whole, _) = run(&b);
    // Early: while the crush is below half of what the core can take, ε_D,c h_c / 2.
    let early: Vec<(f64, f64, f64)> = r
        .rows
        .iter()
        .zip(face.rows.iter().zip(&whole.rows))
        .skip(1)
        .take_while(|(x, _)| x.structure.unwrap().core_compression < 0.5 * 0.8 * 0.01)
        .map(|(x, (y, z))| {
            (
                x.it_over_i0.unwrap(),
                y.it_over_i0.unwrap(),
                z.it_over_i0.unwrap(),
            )
        })
        .collect();
    assert!(early.len() >= 5, "{} early rows", early.len());
    // The sandwich follows the target of the front face's mass, not the target of the whole
    // structure's: the soft core passes almost no load to the back face. (Row by row the two
    // runs differ by a few per cent from the granular flow's sensitivity to the one-step lag of
    // the plane, so the test asks which of the two targets the sandwich is nearer.)
    let late = &early[early.len() / 2..];
    for (k, (a, f, w)) in late.iter().enumerate() {
        assert!(
            (a - f).abs() < (a - w).abs(),
            "row {k}: {a} nearer {w} (whole) than {f} (face)"
        );
    }
    let (a, f, w) = late[late.len() - 1];
    eprintln!("Ī_t at the end of the early window: sandwich {a:.4}, front face alone {f:.4}, whole structure {w:.4}");
}

#[test]
fn the_sand_and_the_structure_exchange_momentum_exactly() {
    let core = crushing();
    for back in [BackFile::Free, BackFile::Supported] {
        let (r, s) = run(&sandwich(core.clone(), back));
        // The structure takes each step's impulse Δt·p at once; the sand gives it in two half
        // kicks, the second at the start of the next step (velocity Verlet), so at a row the
        // structure is ahead by half of one step's impulse, ½Δt·p, and never more.
        let dt = r.world.params().dt;
        let mut worst: f64 = 0.0;
        for row in &r.rows {
            let st = row.structure.expect("a sandwich row");
            let ahead = st.i_front - row.it;
            assert!(ahead >= -1e-9 * row.it.abs().max(1.0), "{back:?}: {ahead}");
            worst = worst.max(ahead);
        }
        // At the end the lead is exactly half the last step's impulse.
        let area = r.case.width * r.case.thickness;
        let last = r.rows.last().unwrap();
        let lead = last.structure.unwrap().i_front - last.it;
        let half = -0.5 * dt * r.world.target.force / area;
        assert!(
            (lead - half).abs() <= 1e-9 * last.it,
            "{back:?}: {lead} against {half}"
        );
        eprintln!(
            "{back:?}: largest lead {worst:.3e} N·s/m², of I_front {:.3e}",
            r.rows.last().unwrap().it
        );
        let sw = s.sandwich.unwrap();
        assert!(sw.core_energy_over_ke0 > 0.0, "{back:?}: the core crushed");
        if back == BackFile::Supported {
            assert!(sw.i_back_over_i0 > 0.0, "the support took momentum");
        }
    }
}

#[test]
fn the_structure_holds_the_work_the_sand_did_on_it_and_the_sand_lost_more() {
    let core = crushing();
    for back in [BackFile::Free, BackFile::Supported] {
        let (r, _) = run(&sandwich(core.clone(), back));
        let st = r.structure().expect("a sandwich run");
        let area = r.case.width * r.case.thickness;
        let work = st.work_in();
        let held = st.dissipated() + st.kinetic_energy() + st.elastic_energy() + st.support_loss();
        eprintln!(
            "{back:?}: work on the structure {work:.1} J/m², held {held:.1} (core {:.1}, kinetic {:.1}, elastic {:.1}, support {:.1})",
            st.dissipated(),
            st.kinetic_energy(),
            st.elastic_energy(),
            st.support_loss()
        );
        // The structure's own balance, as in the foam crate's tests of the structure: central
        // differences' O(Δt²) error, 0.5% allowing for the ringing of the core's highest modes.
        assert!(
            (held / work - 1.0).abs() <= 0.005,
            "{back:?}: {held} against {work}"
        );
        // The sand's kinetic energy at t = 0 (every disc at v0) pays for that work and for its
        // own losses in collisions (damping and friction, ≥ 0); what remains is its kinetic and
        // contact energy now.
        let ke0 = 0.5 * r.i0().unwrap() * r.case.v0;
        let sand_lost = ke0 - r.world.mechanical_energy() / area;
        assert!(
            sand_lost >= work,
            "{back:?}: the sand lost {sand_lost} J/m², less than the {work} it did"
        );
        assert!(work > 0.0 && st.dissipated() > 0.0);
    }
}

#[test]
fn the_foam_fe_strikes_the_same_sandwich() {
    let core = crushing();
    let mut f = sandwich(core, BackFile::Supported);
    f.model.kind = case::spec::ModelKind::FoamFe;
    f.foam.elements = 300;
    let c = f.validate().unwrap();
    let run = case::foam_model::run_foam(&c, c.file.model.kind, None).unwrap();
    let s = run.summary(&c);
    let sw = s.sandwich.expect("the sandwich keys");
    // Every row carries the structure; the front face's impulse is the row's I_t (the foam's
    // contact impulse, taken by the structure in the same step).
    for r in &run.rows {
        let st = r.structure.expect("a sandwich row");
        assert!((st.i_front - r.it).abs() <= 1e-9 * r.it.abs().max(1.0));
    }
    assert!((sw.i_front_over_i0 - s.It_ss_over_I0.unwrap()).abs() <= 1e-9);
    assert!(sw.i_back_over_i0 > 0.0 && sw.core_energy_over_ke0 > 0.0);
    assert!(sw.core_compression_max_over_h > 0.0);
}

#[test]
fn a_sandwich_run_resumes_bit_identically() {
    let core = crushing();
    let c = sandwich(core, BackFile::Supported).validate().unwrap();
    let pos = case::setup::generate_positions(&c).unwrap();
    let mut full = Run::new(c.clone(), &pos).unwrap();
    while !full.advance(97).unwrap() {}
    let mut part = Run::new(c.clone(), &pos).unwrap();
    part.advance(1500).unwrap();
    let bytes = part.checkpoint("case", b"");
    let mut resumed = Run::new(c.clone(), &pos).unwrap();
    resumed
        .restore(&checkpoint::parse(&bytes).unwrap())
        .unwrap();
    while !resumed.advance(97).unwrap() {}
    assert_eq!(format!("{:?}", full.rows), format!("{:?}", resumed.rows));
    assert_eq!(full.checkpoint("x", b""), resumed.checkpoint("x", b""));
}

#[test]
fn sandwich_keys_are_checked_and_name_the_key() {
    let good = sandwich(rigid(), BackFile::Free);
    type Edit = fn(&mut CaseFile);
    let cases: [(Edit, &str); 7] = [
        (
            |f| f.target.front_areal_mass = Some(-1.0),
            "target.front_areal_mass",
        ),
        (
            |f| f.target.back_areal_mass = None,
            "target.back_areal_mass",
        ),
        (
            |f| f.core.as_mut().unwrap().densification_strain = 1.5,
            "core.densification_strain",
        ),
        (|f| f.core = None, "without [core]"),
        (
            |f| f.target.kind = TargetKindFile::Fixed,
            "without target.kind = \"sandwich\"",
        ),
        (|f| f.target.mass_ratio = Some(1.0), "target.mass_ratio"),
        (
            |f| f.model.kind = case::spec::ModelKind::FoamAnalytic,
            "no closed form covers a sandwich target",
        ),
    ];
    for (bad, says) in cases {
        let mut f = good.clone();
        bad(&mut f);
        let e = f.validate().unwrap_err().to_string();
        assert!(e.contains(says), "{says}: {e}");
    }
    // [core] with a rigid target.
    let f = CaseFile {
        core: Some(CoreFile::default()),
        ..CaseFile::default()
    };
    let e = f.validate().unwrap_err().to_string();
    assert!(e.contains("[core] without"), "{e}");
}
