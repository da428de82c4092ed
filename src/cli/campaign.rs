//! `blastlab campaign DIR|FILES... [--calibration C | --factor F] [--out DIR] [--json]`: one
//! call of [`crate::campaign::run`], then its files ([`crate::report::campaign::write`]).

use super::reduce::{calibration_choice, model_settings, window};
use super::{print_json, PathArg};
use crate::calibration::choose::store_dir;
use crate::campaign::{CampaignCalibration, CampaignInput, CampaignSettings};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// A folder of shot records (found by their content), or record files.
    #[arg(required = true)]
    inputs: Vec<PathArg>,
    /// One calibration file (or ROD/DATE) for every shot, instead of the campaign's direct
    /// shots or the store.
    #[arg(long, conflicts_with = "factor")]
    calibration: Option<String>,
    /// One factor (Pa per volt of the filtered gauge mean) for every shot.
    #[arg(long)]
    factor: Option<f64>,
    /// The folder of calibrations used when the campaign has no direct shots.
    #[arg(long)]
    calibration_dir: Option<PathBuf>,
    /// The folder of rod descriptions.
    #[arg(long)]
    rods_dir: Option<PathBuf>,
    /// The models to compare with: rppl, fv, both (rppl,fv) or none.
    #[arg(long, default_value = "rppl,fv")]
    models: String,
    /// Skip the finite-volume runs at 0.8-1.2 times each length.
    #[arg(long)]
    no_sweep: bool,
    /// Skip the finite volumes' L_cr by bisection on length.
    #[arg(long)]
    no_bisection: bool,
    /// Applied peaks within this fraction of a group's lowest are one blast.
    #[arg(long, default_value_t = 0.15)]
    blast_tolerance: f64,
    /// Moving-average window: calibration, auto or a duration.
    #[arg(long, default_value = "calibration")]
    window: String,
    /// Write summary.md, summary.json, calibration/ROD.toml and a folder per shot.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Answer in JSON (the campaign report).
    #[arg(long)]
    json: bool,
}

/// The settings the flags give (shared with `demo`).
pub fn settings(a: &Args) -> anyhow::Result<CampaignSettings> {
    if !(a.blast_tolerance.is_finite() && a.blast_tolerance >= 0.0 && a.blast_tolerance < 1.0) {
        return Err(super::BadInput(format!(
            "--blast-tolerance {}: expected a fraction in [0, 1)",
            a.blast_tolerance
        ))
        .into());
    }
    let calibration = match calibration_choice(&a.calibration, a.factor, &a.calibration_dir)? {
        Some(c) => CampaignCalibration::Given(c),
        None => CampaignCalibration::Auto {
            store: store_dir(a.calibration_dir.as_deref()),
        },
    };
    Ok(CampaignSettings {
        calibration,
        window: window(&a.window)?,
        models: model_settings(&a.models, !a.no_sweep)?,
        blast_tolerance: a.blast_tolerance,
        fv_bisection: !a.no_bisection,
        rods_dir: a.rods_dir.clone(),
        keep_traces: a.out.is_some(),
        ..CampaignSettings::default()
    })
}

/// Run, write and print.
pub fn run_with(
    inputs: &[PathBuf],
    settings: &CampaignSettings,
    out: Option<&PathBuf>,
    json: bool,
) -> anyhow::Result<()> {
    let input = if inputs.len() == 1 && inputs[0].is_dir() {
        CampaignInput::discover(&inputs[0])?
    } else {
        CampaignInput::files(inputs)
    };
    let report = crate::campaign::run(&input, settings)?;
    let written = match out {
        Some(o) => Some(crate::report::campaign::write(&report, o)?),
        None => None,
    };
    if json {
        return print_json(&serde_json::to_value(&report)?);
    }
    print!("{}", crate::report::campaign::markdown(&report));
    if let Some(w) = written {
        println!(
            "\nresults in {}/: summary.md, summary.json, calibration/ (rods calibrated here), one folder per shot (filtered.h5, trace.csv, plot.svg, reduction.json)",
            w.display()
        );
    }
    Ok(())
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let s = settings(&a)?;
    run_with(&a.inputs, &s, a.out.as_ref(), a.json)
}
