//! The energy guard: a run whose mechanical energy has grown (which no dissipative system can do)
//! stops at the next output row with `EnergyGrowth`, naming the step. The test doubles every
//! velocity part-way (four times the kinetic energy), as an unstable integration would.

use case::setup::generate_positions;
use case::spec::{CaseFile, HeightFile};
use case::{CaseError, Run};

#[test]
fn energy_that_grows_stops_the_run_at_the_next_output_row() {
    let mut f = CaseFile::default();
    f.column.width = 20.0;
    f.column.height = Some(HeightFile::Diameters(40.0));
    f.run.end_t_bar = 40.0;
    f.run.output_interval_t_bar = 2.0;
    let c = f.validate().unwrap();
    let pos = generate_positions(&c).unwrap();
    let mut run = Run::new(c, &pos).unwrap();
    // Whole rows pass the guard while the energy only falls.
    assert!(!run.advance(200).unwrap());
    let step = run.world.step;
    let p = run.world.particles_mut();
    for k in 0..p.n_local {
        p.vx[k] *= 2.0;
        p.vy[k] *= 2.0;
    }
    let mut stopped = None;
    for _ in 0..100 {
        match run.advance(50) {
            Err(e) => {
                stopped = Some(e);
                break;
            }
            Ok(true) => break,
            Ok(false) => {}
        }
    }
    match stopped {
        Some(CaseError::EnergyGrowth { step: at, growth }) => {
            assert!(
                at > step,
                "stopped at step {at}, before the change at {step}"
            );
            assert!(growth > 1.0, "growth {growth}");
        }
        other => panic!("expected EnergyGrowth, got {other:?}"),
    }
}
