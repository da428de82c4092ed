//! `blastlab campaign DIR|FILES... [--calibration C | --factor F] [--out DIR] [--json]`:
//! the flags as a [`blastlab::request::CampaignJob`], run (or watched), printed.

use super::reduce::{ReductionFlags, ReportFlags};
use super::{print_json, PathArg};
use blastlab::error::Result;
use blastlab::request::{CampaignAsked, CampaignJob};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// A folder of shot records (found by their content), or record files.
    #[arg(required = true)]
    inputs: Vec<PathArg>,
    #[command(flatten)]
    flags: ReductionFlags,
    /// Skip the finite volumes' L_cr by bisection on length.
    #[arg(long)]
    no_bisection: bool,
    /// The finite volumes' L_cr with its 95% band over the material's stated scatter and
    /// the parameter that moves it most: a seeded ensemble of 128-512 drawn materials a
    /// group, each a search of coarse runs (at CELLS, 50 by default), estimated before it
    /// starts (docs/REDUCTION.md). The RPPL's band is given without it.
    #[arg(long, value_name = "CELLS", num_args = 0..=1, require_equals = true, default_missing_value = "50", value_parser = clap::value_parser!(u64).range(25..=800), conflicts_with = "no_bisection")]
    fv_spread: Option<u64>,
    /// Applied peaks within this fraction of a group's lowest are one blast.
    #[arg(long, default_value_t = 0.15, value_parser = super::unit_fraction)]
    blast_tolerance: f64,
    /// Write summary.md, summary.json, calibration/ROD.toml and a folder per shot (and the
    /// HTML report in report/).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    report: ReportFlags,
    /// Make a file of the folder that cannot be read (or that no layout recognises) an error;
    /// without it such a file is listed under skipped with its reason and the rest are
    /// reduced.
    #[arg(long)]
    strict: bool,
    /// Answer in JSON (the campaign report).
    #[arg(long)]
    json: bool,
    /// Keep watching the folder: each record the DAQ finishes writing is reduced as it
    /// settles (held still 300 ms), the summary and report rewritten and its figures and
    /// verdicts printed, then its models run; until Ctrl-C (exit 130).
    #[arg(long, conflicts_with = "json")]
    watch: bool,
}

/// What the flags ask, in the library's words ([`blastlab::request::CampaignAsked`]).
fn asked(a: &Args) -> CampaignAsked {
    CampaignAsked {
        shots: super::reduce::asked(&a.flags),
        blast_tolerance: a.blast_tolerance,
        bisection: !a.no_bisection,
        fv_spread: a.fv_spread.map(|c| c as usize),
        strict: a.strict,
    }
}

pub fn run(a: Args) -> Result<()> {
    let mut job = CampaignJob::new(
        &asked(&a),
        a.inputs.clone(),
        a.out.clone(),
        a.report.report.clone(),
        &a.report.format,
    )?;
    // watching, each round's shots are printed as they come: no progress lines
    job.settings.progress = super::progress::listener(a.json || a.watch);
    if a.watch {
        return match a.inputs.as_slice() {
            [dir] => super::watch::watch(dir, &job),
            _ => Err(super::BadInput(
                "--watch takes one folder of shots (the DAQ's), not several inputs".into(),
            )
            .into()),
        };
    }
    let done = job.run()?;
    if a.json {
        return print_json(&serde_json::to_value(&done.report)?);
    }
    print!("{done}");
    Ok(())
}
