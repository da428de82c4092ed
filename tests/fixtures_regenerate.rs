//! The checked-in foundation fixtures are exactly what their generator writes today.

mod common;
use common::*;
use std::process::Command;

#[test]
fn foundation_fixtures_regenerate_byte_identically() {
    let dir = tempfile::tempdir().unwrap();
    let status = Command::new(env!("CARGO"))
        .args([
            "run",
            "--quiet",
            "--example",
            "make_foundation_fixtures",
            "--",
        ])
        .arg(dir.path())
        .current_dir(root())
        .status()
        .unwrap();
    assert!(status.success());
    for ext in ["csv", "h5", "mcap"] {
        let name = format!("S001.{ext}");
        let fresh = std::fs::read(dir.path().join(&name)).unwrap();
        let kept = std::fs::read(fixture(&format!("foundation/{name}"))).unwrap();
        assert!(fresh == kept, "{name} differs from its regeneration");
    }
}
