//! A run checkpointed part-way and resumed produces the same rows, profiles and state bits as an
//! uninterrupted run; damaged checkpoints are refused.

use case::spec::{CaseFile, HeightFile, Sides, TargetKindFile};
use case::{checkpoint, Run};

fn case(sides: Sides, free: bool) -> case::Case {
    let mut f = CaseFile::default();
    f.column.width = 30.0;
    f.column.height = Some(HeightFile::Diameters(60.0));
    f.column.relative_density = 0.3;
    f.column.sides = sides;
    if free {
        f.target.kind = TargetKindFile::Free;
        f.target.mass_ratio = Some(2.0);
    }
    f.run.end_t_bar = 60.0;
    f.run.output_interval_t_bar = 2.0;
    f.run.profile_times_t_bar = vec![10.0, 30.0, 50.0];
    f.validate().unwrap()
}

fn finish(mut r: Run) -> Run {
    while !r.advance(97).unwrap() {}
    r
}

#[test]
fn resumed_runs_are_bit_identical() {
    for (sides, free) in [
        (Sides::Walls, false),
        (Sides::Periodic, true),
        (Sides::Open, false),
    ] {
        let c = case(sides, free);
        let pos = case::setup::generate_positions(&c).unwrap();
        let full = finish(Run::new(c.clone(), &pos).unwrap());
        let mut part = Run::new(c.clone(), &pos).unwrap();
        part.advance(333).unwrap();
        let bytes = part.checkpoint("case text", b"caller");
        drop(part);
        let parsed = checkpoint::parse(&bytes).unwrap();
        assert_eq!(parsed.case_toml, "case text");
        assert_eq!(parsed.caller, b"caller");
        let mut resumed = Run::new(c.clone(), &pos).unwrap();
        resumed.restore(&parsed).unwrap();
        let resumed = finish(resumed);
        assert_eq!(full.rows.len(), resumed.rows.len());
        for (a, b) in full.rows.iter().zip(&resumed.rows) {
            assert_eq!(format!("{a:?}"), format!("{b:?}"), "{sides:?}");
        }
        assert_eq!(full.profiles, resumed.profiles);
        assert_eq!(
            full.checkpoint("x", b""),
            resumed.checkpoint("x", b""),
            "{sides:?}: final state differs"
        );
    }
}

#[test]
fn damaged_checkpoints_are_refused() {
    let c = case(Sides::Walls, false);
    let pos = case::setup::generate_positions(&c).unwrap();
    let mut r = Run::new(c.clone(), &pos).unwrap();
    r.advance(100).unwrap();
    let bytes = r.checkpoint("case", b"");
    // Every flipped byte is caught by the checksum (or the magic).
    for k in (0..bytes.len()).step_by(bytes.len() / 97 + 1) {
        let mut b = bytes.clone();
        b[k] ^= 0x10;
        let e = checkpoint::parse(&b).unwrap_err().to_string();
        assert!(
            e.contains("corrupt") || e.contains("magic"),
            "byte {k}: {e}"
        );
    }
    // Truncations too.
    for cut in [0, 10, bytes.len() / 2, bytes.len() - 1] {
        assert!(checkpoint::parse(&bytes[..cut]).is_err());
    }
    // A checkpoint of another case (other disc count) is refused on restore.
    let mut other = case(Sides::Walls, false);
    other.width *= 2.0;
    let pos2 = case::setup::generate_positions(&other).unwrap();
    let mut r2 = Run::new(other, &pos2).unwrap();
    assert!(r2.restore(&checkpoint::parse(&bytes).unwrap()).is_err());
}
