//! `blastlab campaign DIR|FILES... [--calibration C | --factor F] [--out DIR] [--json]`: one
//! call of [`blastlab::campaign::run`], then its files ([`blastlab::report::campaign::write`]).

use super::reduce::{calibration_choice, model_settings, ReductionFlags, ReportFlags};
use super::{print_json, PathArg};
use blastlab::calibration::choose::store_dir;
use blastlab::campaign::{CampaignCalibration, CampaignInput, CampaignSettings};
use blastlab::error::Result;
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

/// The settings the flags give (shared with `demo`).
pub fn settings(a: &Args) -> Result<CampaignSettings> {
    if !(a.blast_tolerance.is_finite() && a.blast_tolerance >= 0.0 && a.blast_tolerance < 1.0) {
        return Err(super::BadInput(format!(
            "--blast-tolerance {}: expected a fraction in [0, 1)",
            a.blast_tolerance
        ))
        .into());
    }
    let f = &a.flags;
    let calibration = match calibration_choice(&f.calibration, f.factor, &f.calibration_dir)? {
        Some(c) => CampaignCalibration::Given(c),
        None => CampaignCalibration::Auto {
            store: store_dir(f.calibration_dir.as_deref()),
        },
    };
    Ok(CampaignSettings {
        calibration,
        window: super::window_flag(&f.window)?,
        uncertainty: super::uncertainty_flag(&f.uncertainty)?,
        models: {
            let mut m = model_settings(f)?;
            if a.out.is_some() || a.report.report.is_some() {
                m.xt_rows = super::reduce::XT_ROWS;
            }
            m
        },
        blast_tolerance: a.blast_tolerance,
        fv_bisection: !a.no_bisection,
        fv_spread: a.fv_spread.map(|c| c as usize),
        rods_dir: f.rods_dir.clone(),
        keep_traces: a.out.is_some() || a.report.report.is_some(),
        // watching, each round's shots are printed as they come: no progress lines
        progress: super::progress::listener(a.json || a.watch),
        strict: a.strict,
        ..CampaignSettings::default()
    })
}

/// Where a campaign's results go.
pub struct Outputs<'a> {
    pub out: Option<&'a PathBuf>,
    pub report: Option<(&'a PathBuf, blastlab::report::html::Formats)>,
}

/// Run, write and print.
pub fn run_with(
    inputs: &[PathBuf],
    settings: &CampaignSettings,
    outs: Outputs,
    json: bool,
) -> Result<()> {
    if let (Some(o), Some((r, _))) = (outs.out, &outs.report) {
        blastlab::io::check_apart(("--out", o), ("--report", r))?;
    }
    let input = CampaignInput::from_paths(inputs)?;
    let report = blastlab::campaign::run(&input, settings)?;
    let written = match outs.out {
        Some(o) => Some(blastlab::report::campaign::write(&report, o)?),
        None => None,
    };
    let reported = match outs.report {
        Some((dir, formats)) => Some(blastlab::report::html::write_campaign(
            &report, dir, formats,
        )?),
        None => None,
    };
    if json {
        return print_json(&serde_json::to_value(&report)?);
    }
    if let Some(w) = reported {
        println!("report: {}/index.html", w.display());
    }
    print!("{}", blastlab::report::campaign::markdown(&report));
    if let Some(w) = written {
        // what was written, as a lab engineer looks for it
        let mut parts = vec!["summary.md, summary.json".to_string()];
        if !report.rods.is_empty() {
            parts.push("calibration/ (rods calibrated here)".into());
        }
        if !report.shots.is_empty() {
            parts.push(
                "one folder per shot (filtered.h5, trace.csv, plot.svg, reduction.json)".into(),
            );
        }
        parts.push("report/index.html (the HTML report)".into());
        println!("\nresults in {}/: {}", w.display(), parts.join(", "));
    }
    Ok(())
}

pub fn run(a: Args) -> Result<()> {
    let s = settings(&a)?;
    let formats = super::reduce::formats(&a.report.format)?;
    let outs = Outputs {
        out: a.out.as_ref(),
        report: a.report.report.as_ref().map(|r| (r, formats)),
    };
    if a.watch {
        return match a.inputs.as_slice() {
            [dir] => super::watch::watch(dir, &s, outs),
            _ => Err(super::BadInput(
                "--watch takes one folder of shots (the DAQ's), not several inputs".into(),
            )
            .into()),
        };
    }
    run_with(&a.inputs, &s, outs, a.json)
}
