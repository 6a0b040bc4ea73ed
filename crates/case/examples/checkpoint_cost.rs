//! Checkpoint size and encode time at 10⁶ discs, and the cost of the energy guard on case B1.
//! `cargo run --release -p sandslug-case --example checkpoint_cost`
use case::spec::{CaseFile, HeightFile};
use case::Run;
use std::time::Instant;

fn main() {
    let mut f = CaseFile::default();
    f.column.width = 1000.0;
    f.column.height = Some(HeightFile::Diameters(3927.0));
    f.column.relative_density = 0.2;
    f.run.end_t_bar = 1.0;
    let c = f.validate().unwrap();
    let pos = case::setup::generate_positions(&c).unwrap();
    let mut run = Run::new(c, &pos).unwrap();
    run.advance(20).unwrap();
    let t = Instant::now();
    let bytes = run.checkpoint("", b"");
    let enc = t.elapsed().as_secs_f64();
    let n = run.world.len();
    println!(
        "{n} discs: checkpoint {} bytes ({:.0} bytes per disc), encoded in {enc:.3} s",
        bytes.len(),
        bytes.len() as f64 / n as f64
    );
    let t = Instant::now();
    let tmp = std::env::temp_dir().join("sandslug_ckpt_cost.bin");
    std::fs::write(&tmp, &bytes).unwrap();
    std::fs::File::open(&tmp).unwrap().sync_all().unwrap();
    println!("written and fsynced in {:.3} s", t.elapsed().as_secs_f64());
    let _ = std::fs::remove_file(&tmp);
    let t = Instant::now();
    let reps = 20;
    for _ in 0..reps {
        std::hint::black_box(run.world.mechanical_energy());
    }
    let guard = t.elapsed().as_secs_f64() / reps as f64;
    println!(
        "energy guard: {:.2} ms per evaluation at {n} discs",
        guard * 1e3
    );
}
