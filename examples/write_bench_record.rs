//! Write the benchmark record (6 channels, 1.25 M samples) in every layout, for comparisons
//! outside Rust: `cargo run --release --example write_bench_record -- OUT_DIR`.
use blastlab::record::write_record;
use blastlab::twin::synthetic::lab_like_record;
fn main() -> anyhow::Result<()> {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    std::fs::create_dir_all(&dir)?;
    let r = lab_like_record("BENCH", 1_250_000, 42);
    for ext in ["csv", "h5", "mcap"] {
        write_record(&r, &dir.join(format!("bench.{ext}")))?;
    }
    Ok(())
}
