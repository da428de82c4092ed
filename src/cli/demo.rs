//! `blastlab demo [OUT_DIR]`: the main job on the bundled campaign (`fixtures/twin/`),
//! through `pipelines/campaign.toml` (`blastlab run pipelines/campaign.toml` with the output
//! folder and the campaign folder given here): the rod calibrated on the direct shots
//! against P2 (P1 beside), every foam shot reduced and compared with the RPPL and
//! finite-volume models, the critical lengths bracketed beside the models'; the HTML report
//! in `OUT_DIR/report/index.html`. The finite-volume runs are kept in the pipeline's cache
//! (the `.blastlab-cache` folder beside the pipeline file, made by the first demo, or
//! `--cache DIR`), so a second demo makes none.

use blastlab::error::{Failure, Result};
use std::path::{Path, PathBuf};

/// The shipped pipeline, for a demo run where `pipelines/` is not at hand.
const CAMPAIGN_PIPELINE: &str = include_str!("../../pipelines/campaign.toml");

#[derive(clap::Args)]
pub struct Args {
    /// Where the results go (default demo-out); or give it with --out.
    #[arg(value_name = "OUT_DIR")]
    out_positional: Option<PathBuf>,
    /// Where the results go, as every command that writes a folder takes it.
    #[arg(long = "out", value_name = "DIR")]
    out_flag: Option<PathBuf>,
    /// The campaign folder.
    #[arg(long, default_value = "fixtures/twin")]
    fixtures: PathBuf,
    /// The pipeline (default: pipelines/campaign.toml, else the copy built in).
    #[arg(long, default_value = "pipelines/campaign.toml")]
    pipeline: PathBuf,
    /// The cache folder (default: .blastlab-cache beside the pipeline).
    #[arg(long)]
    cache: Option<PathBuf>,
    /// Print the plan and stop.
    #[arg(long)]
    explain: bool,
    /// Print the campaign report as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<()> {
    let out_dir = super::out_dir(
        a.out_positional.as_deref(),
        a.out_flag.as_deref(),
        Some(Path::new("demo-out")),
    )?;
    let text = std::fs::read_to_string(&a.pipeline).unwrap_or_else(|_| CAMPAIGN_PIPELINE.into());
    let mut p = blastlab::pipeline::load_text(&a.pipeline, &text, &[]).or_else(|_| {
        // the shipped pipeline's own folder may be missing where the binary runs
        let mut spec: blastlab::pipeline::Spec = toml::from_str(CAMPAIGN_PIPELINE)?;
        spec.inputs.folder = None;
        Ok::<_, Failure>(blastlab::pipeline::Pipeline {
            path: a.pipeline.clone(),
            spec,
            inputs: vec![a.fixtures.clone()],
            out_dir: out_dir.clone(),
            store: None,
            rods: None,
            settled: None,
        })
    })?;
    if !a.fixtures.is_dir() {
        return Err(super::BadInput(format!(
            "{}: not a folder (the campaign to run; give --fixtures DIR)",
            a.fixtures.display()
        ))
        .into());
    }
    p.inputs = vec![a.fixtures.clone()];
    p.out_dir = out_dir.clone();
    let cache = a
        .cache
        .clone()
        .unwrap_or_else(|| super::run::default_cache(&a.pipeline));
    super::run::execute(&p, &[], &cache, a.explain, false, a.json)
}
