//! `blastlab reduce FILE... [--calibration C | --factor F] [--models rppl,fv|none] [--out DIR]
//! [--json]`: one call of [`blastlab::reduce::shot`] per file.

use super::{print_json, BadInput, PathArg};
use blastlab::calibration::choose::{store_dir, CalibrationChoice};
use blastlab::compare::ModelSettings;
use blastlab::error::{Failure, Result};
use blastlab::reduce::ReduceSettings;
use serde_json::json;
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

pub use blastlab::report::XT_ROWS;

/// Parse `--format`.
pub fn formats(text: &str) -> Result<blastlab::report::html::Formats> {
    blastlab::report::html::Formats::parse(text)
        .ok_or_else(|| BadInput(format!("--format {text}: expected svg, png or svg,png")).into())
}

/// Parse `--models` ([`ModelSettings::named`]) and `--cells`.
pub fn model_settings(f: &ReductionFlags) -> Result<ModelSettings> {
    let text = &f.models;
    let mut m = ModelSettings::named(text.split(',').map(str::trim), !f.no_sweep).map_err(
        |e| -> Failure {
            BadInput(format!(
                "--models {text}: {e}; expected rppl, fv, rppl,fv or none"
            ))
            .into()
        },
    )?;
    super::cells_flag(&f.cells)?.apply(&mut m);
    m.limits = f.work.limits();
    Ok(m)
}

/// Parse `--calibration`/`--factor` into a choice ([`CalibrationChoice::given`]).
pub fn calibration_choice(
    calibration: &Option<String>,
    factor: Option<f64>,
    dir: &Option<PathBuf>,
) -> Result<Option<CalibrationChoice>> {
    Ok(CalibrationChoice::given(
        factor,
        calibration.clone(),
        store_dir(dir.as_deref()),
    )?)
}

pub fn run(a: Args) -> Result<()> {
    let f = &a.flags;
    let settings = ReduceSettings {
        calibration: calibration_choice(&f.calibration, f.factor, &f.calibration_dir)?
            .unwrap_or_else(|| CalibrationChoice::Store(store_dir(f.calibration_dir.as_deref()))),
        window: super::window_flag(&f.window)?,
        models: model_settings(f)?,
        rods_dir: f.rods_dir.clone(),
        reference: blastlab::dsp::condition::UPSTREAM_CHANNEL.into(),
        keep_traces: a.out.is_some() || a.report.report.is_some(),
        uncertainty: super::uncertainty_flag(&f.uncertainty)?,
    };
    let mut settings = settings;
    if a.report.report.is_some() {
        settings.models.xt_rows = XT_ROWS;
    }
    let formats = formats(&a.report.format)?;
    if let (Some(o), Some(r)) = (&a.out, &a.report.report) {
        blastlab::io::check_apart(("--out", o), ("--report", r))?;
    }
    let stage = match &a.out {
        Some(out) => Some(blastlab::io::Staged::new(out)?),
        None => None,
    };
    let mut all = Vec::new();
    let mut pressure_only: Vec<blastlab::reduce::pressure::PressureShot> = Vec::new();
    for f in &a.files {
        // a record with pressures and no gauges is reduced for what its pressures hold,
        // with no rod and no calibration (blastlab::reduce::pressure)
        let rec = blastlab::record::read_record(f)
            .map_err(blastlab::reduce::ReduceError::from)?
            .record;
        if blastlab::reduce::pressure::is_pressure_only(&rec) {
            let r = blastlab::reduce::pressure::shot_file(f, Some(&rec))?;
            let taken = all
                .iter()
                .map(|o: &blastlab::reduce::ShotReduction| {
                    (&o.shot_id, o.source.as_ref().map(|s| s.file.clone()))
                })
                .chain(
                    pressure_only
                        .iter()
                        .map(|o| (&o.shot_id, o.source.as_ref().map(|s| s.file.clone()))),
                )
                .find(|(id, _)| **id == r.shot_id)
                .map(|(_, file)| file.unwrap_or_else(|| "an earlier record".into()));
            if let Some(first) = taken {
                return Err(super::BadInput(format!(
                    "the same shot {} is in {first} and {}: give each record once, or set one's shot_id (blastlab import --set shot_id=...)",
                    r.shot_id,
                    f.display()
                ))
                .into());
            }
            if let Some(s) = &stage {
                let json = serde_json::to_string_pretty(&r)?;
                s.write(&format!("{}/reduction.json", r.shot_id), &json)?;
            }
            pressure_only.push(r);
            continue;
        }
        let mut r = blastlab::reduce::shot_file(f, Some(&rec), &settings)?;
        let file = f.display().to_string();
        if let Some(spec) = &a.threat {
            blastlab::reduce::threat::compare(&mut r, spec)
                .map_err(|e| super::BadInput(format!("--threat {e}")))?;
        }
        // one shot id, one folder and one page: a second record of it would replace the first
        if let Some(first) = all
            .iter()
            .find(|o: &&blastlab::reduce::ShotReduction| o.shot_id == r.shot_id)
        {
            return Err(super::BadInput(format!(
                "the same shot {} is in {} and {file}: give each record once, or set one's shot_id (blastlab import --set shot_id=...)",
                r.shot_id,
                first.source.as_ref().map_or("an earlier record", |s| s.file.as_str())
            ))
            .into());
        }
        if let Some(s) = &stage {
            blastlab::report::shot::write_into(s, &format!("{}/", r.shot_id), &r)?;
        }
        all.push(r);
    }
    let written = match stage {
        Some(s) => Some(s.commit()?),
        None => None,
    };
    let reported = match &a.report.report {
        Some(dir) if !all.is_empty() => {
            Some(blastlab::report::html::write_shots(&all, dir, formats)?)
        }
        _ => None,
    };
    if a.json {
        let v = match (all.len(), pressure_only.len()) {
            (1, 0) => serde_json::to_value(&all[0])?,
            (0, 1) => serde_json::to_value(&pressure_only[0])?,
            (_, 0) => json!({ "shots": all }),
            _ => json!({ "shots": all, "pressure_only": pressure_only }),
        };
        return print_json(&v);
    }
    for r in &all {
        print!("{}", blastlab::report::shot_text::text(r));
    }
    for r in &pressure_only {
        print!("{r}");
    }
    if a.report.report.is_some() && !pressure_only.is_empty() {
        println!(
            "note: the report has no page for a pressure-only shot ({}); its figures are above and in --json",
            pressure_only.iter().map(|r| r.shot_id.as_str()).collect::<Vec<_>>().join(", ")
        );
    }
    if let Some(w) = written {
        println!("written to {}/ (one folder per shot)", w.display());
    }
    if let Some(w) = reported {
        println!("report: {}/index.html", w.display());
    }
    Ok(())
}
