//! `blastlab twin SCENARIO.toml OUT_DIR`: one call of [`crate::twin::run`].

use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The scenario (TOML): [blasts.NAME], [[shot]], [[quasistatic]], [instruments].
    scenario: PathBuf,
    /// Where the records and truth files go (created if missing).
    out_dir: PathBuf,
    /// Answer in JSON (the index of what was written).
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    work: super::WorkFlags,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let index = crate::twin::run_within(
        &a.scenario,
        &a.out_dir,
        &a.work.limits(),
        &super::progress::listener(a.json),
    )?;
    if a.json {
        return super::print_json(&index);
    }
    for e in index["records"].as_array().into_iter().flatten() {
        println!(
            "wrote {} and {}",
            a.out_dir.join(e["file"].as_str().unwrap_or("")).display(),
            e["truth"].as_str().unwrap_or("")
        );
    }
    println!("index: {}", a.out_dir.join("index.json").display());
    Ok(())
}
