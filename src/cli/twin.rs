//! `blastlab twin SCENARIO.toml OUT_DIR`: one call of [`blastlab::twin::run`].

use blastlab::error::Result;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The scenario (TOML): [blasts.NAME], [[shot]], [[quasistatic]], [[bar_shot]],
    /// [instruments].
    scenario: PathBuf,
    /// Where the records and truth files go (created if missing); or give it with --out.
    #[arg(value_name = "OUT_DIR")]
    out_positional: Option<PathBuf>,
    /// Where the records and truth files go, as every command that writes a folder takes it.
    #[arg(long = "out", value_name = "DIR")]
    out_flag: Option<PathBuf>,
    /// Answer in JSON (the index of what was written).
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    work: super::WorkFlags,
}

pub fn run(a: Args) -> Result<()> {
    let out_dir = super::out_dir(a.out_positional.as_deref(), a.out_flag.as_deref(), None)?;
    let index = blastlab::twin::run_within(
        &a.scenario,
        &out_dir,
        &a.work.limits(),
        &super::progress::listener(a.json),
    )?;
    if a.json {
        return super::print_json(&index);
    }
    for e in index["records"].as_array().into_iter().flatten() {
        println!(
            "wrote {} and {}",
            out_dir.join(e["file"].as_str().unwrap_or("")).display(),
            e["truth"].as_str().unwrap_or("")
        );
    }
    println!("index: {}", out_dir.join("index.json").display());
    Ok(())
}
