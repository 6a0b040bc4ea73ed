//! Write seeds for the `checkpoint` target: checkpoints of the run of
//! `sandslug_fuzz::CHECKPOINT_CASE` at its start, mid-run and at its end, without their CRC-32
//! (the target appends it), plus one complete checkpoint.
//!
//! `cargo run --release --example checkpoint_seeds -- corpus/checkpoint`

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or("corpus/checkpoint".into());
    std::fs::create_dir_all(&dir).expect("create the corpus folder");
    let mut run = sandslug_fuzz::checkpoint_run();
    let case_toml = sandslug_fuzz::CHECKPOINT_CASE;
    let write = |name: &str, bytes: &[u8]| {
        std::fs::write(format!("{dir}/{name}"), bytes).expect("write a seed");
        println!("{dir}/{name}: {} bytes", bytes.len());
    };
    let start = run.checkpoint(case_toml, b"");
    write("seed_start.ckpt", &start[..start.len() - 4]);
    write("seed_start_with_crc.ckpt", &start);
    let half = run.total_steps() / 2;
    run.advance(half).expect("advance");
    let mid = run.checkpoint(case_toml, b"caller block");
    write("seed_mid.ckpt", &mid[..mid.len() - 4]);
    while !run.advance(1000).expect("advance") {}
    let end = run.checkpoint(case_toml, b"");
    write("seed_end.ckpt", &end[..end.len() - 4]);
}
