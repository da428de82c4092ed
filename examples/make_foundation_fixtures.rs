//! Regenerate `fixtures/foundation/`: one lab-like record (10 ms, 6 channels) in the three
//! layouts. `cargo run --example make_foundation_fixtures [OUT_DIR]`; the output is
//! byte-identical on every run (checked by `tests/fixtures_regenerate.rs`).

use blastlab::record::write_record;
use blastlab::twin::synthetic::lab_like_record;
use std::path::PathBuf;

fn main() -> anyhow::Result<()> {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("fixtures/foundation"));
    std::fs::create_dir_all(&dir)?;
    let r = lab_like_record("S001", 6250, 2026);
    for ext in ["csv", "h5", "mcap"] {
        let p = dir.join(format!("S001.{ext}"));
        write_record(&r, &p)?;
        println!("wrote {}", p.display());
    }
    Ok(())
}
