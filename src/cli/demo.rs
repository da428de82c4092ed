//! `blastlab demo [OUT_DIR]`: the main job on the bundled campaign (`fixtures/twin/`), as
//! `blastlab campaign fixtures/twin --out OUT_DIR` runs it: the rod calibrated on the direct
//! shots against P2 (P1 beside), every foam shot reduced and compared with the RPPL and
//! finite-volume models, the critical lengths bracketed beside the models'; the HTML report
//! in `OUT_DIR/report/index.html`.

use super::campaign::{run_with, Outputs};
use crate::campaign::CampaignSettings;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Where the results go.
    #[arg(default_value = "demo-out")]
    out_dir: PathBuf,
    /// The campaign folder.
    #[arg(long, default_value = "fixtures/twin")]
    fixtures: PathBuf,
    /// Print the campaign report as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let mut settings = CampaignSettings {
        keep_traces: true,
        ..CampaignSettings::default()
    };
    settings.models.xt_rows = super::reduce::XT_ROWS;
    let outs = Outputs {
        out: Some(&a.out_dir),
        report: None,
    };
    run_with(&[a.fixtures], &settings, outs, a.json)
}
