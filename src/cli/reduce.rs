//! `blastlab reduce FILE... [--calibration C | --factor F] [--models rppl,fv|none] [--out DIR]
//! [--json]`: the flags as a [`blastlab::request::ReductionJob`], run, printed.

use super::{print_json, PathArg};
use blastlab::error::Result;
use blastlab::request::{Asked, ReductionJob, Spelling};
use std::path::PathBuf;

/// The flags `reduce` and `campaign` share: the calibration, the rods, the models, the
/// filter window.
#[derive(clap::Args)]
pub struct ReductionFlags {
    /// A calibration file, or ROD/DATE under the calibration folder, for every shot.
    /// Default: the newest calibration of each record's rod dated on or before the record
    /// (a campaign calibrates on its own direct shots first).
    #[arg(long, conflicts_with = "factor")]
    pub calibration: Option<String>,
    /// A calibration factor in Pa per volt of the filtered gauge mean, for every shot.
    #[arg(long, value_parser = super::positive_number)]
    pub factor: Option<f64>,
    /// The folder of calibrations (else $BLASTLAB_CALIBRATION_DIR, else ./calibration).
    #[arg(long)]
    pub calibration_dir: Option<PathBuf>,
    /// The folder of rod descriptions (else $BLASTLAB_RODS_DIR, else ./data/rods; R1 is built in).
    #[arg(long)]
    pub rods_dir: Option<PathBuf>,
    /// The models to compare with: rppl, fv, both (rppl,fv) or none.
    #[arg(long, default_value = "rppl,fv")]
    pub models: String,
    /// Skip the finite-volume runs at 0.8, 0.9, 1.1 and 1.2 times the length.
    #[arg(long)]
    pub no_sweep: bool,
    /// Cells of the finite-volume bar: `auto[:TOL]` (from 25, doubled until the nominal
    /// run's plateau, peak and arrival change by at most TOL, default 1%, over a doubling;
    /// the sweep at the cells chosen; a campaign's L_cr refined from half of them to 2%) or a
    /// number (the seed's setup: 100).
    #[arg(long, default_value = "auto")]
    pub cells: String,
    /// Moving-average window: `calibration` (the one stored with the calibration, else
    /// auto), `auto` (this shot's ring period) or a duration such as `64us`.
    #[arg(long, default_value = "calibration")]
    pub window: String,
    /// How each figure's uncertainty (k = 2) is propagated from its sources: `linear`, or
    /// `mc[:DRAWS]` (a Monte Carlo over the shot's own reduction, 1000 draws by default).
    #[arg(long, default_value = "linear")]
    pub uncertainty: String,
    /// The limits of one shot's finite volumes as a whole (the ladder of `--cells auto` to
    /// its last rung and the sweep, estimated before the first run); in a campaign also of
    /// every run of its shots and L_cr searches together (each charged before it starts).
    #[command(flatten)]
    pub work: super::WorkFlags,
}

/// The report flags `reduce` and `campaign` share.
#[derive(clap::Args)]
pub struct ReportFlags {
    /// Write the HTML report: DIR/index.html and DIR/ID.html per shot (inline figures,
    /// opens offline).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// With --report: also write the figures as files, svg, png or svg,png (DIR/figures/).
    #[arg(long, default_value = "")]
    pub format: String,
}

#[derive(clap::Args)]
pub struct Args {
    /// Shot records (any layout), foam or direct.
    #[arg(required = true)]
    files: Vec<PathArg>,
    #[command(flatten)]
    flags: ReductionFlags,
    /// Write DIR/ID/: the filtered record, the traces, the plot and the reduction (JSON).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    report: ReportFlags,
    /// Compare the applied pressure with a threat, CHARGE@STANDOFF[:BURST] (e.g. 100kg@20m):
    /// its reflected pulse beside the measured one in the figures, the report and the JSON.
    #[arg(long)]
    threat: Option<String>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

/// What the shared flags ask, in the library's words ([`blastlab::request::Asked`]): the
/// comma list of `--models` split, nothing checked here.
pub fn asked(f: &ReductionFlags) -> Asked {
    Asked {
        factor: f.factor,
        calibration: f.calibration.clone(),
        calibration_dir: f.calibration_dir.clone(),
        rods_dir: f.rods_dir.clone(),
        models: f.models.split(',').map(|m| m.trim().to_string()).collect(),
        sweep: !f.no_sweep,
        cells: Some(f.cells.clone()),
        limits: f.work.limits(),
        window: f.window.clone(),
        uncertainty: f.uncertainty.clone(),
        ..Asked::new(Spelling::Flags)
    }
}

pub fn run(a: Args) -> Result<()> {
    let job = ReductionJob::new(
        &asked(&a.flags),
        a.files,
        a.out,
        a.report.report,
        &a.report.format,
        a.threat,
    )?;
    let done = job.run()?;
    if a.json {
        return print_json(&done.json()?);
    }
    print!("{done}");
    Ok(())
}
