//! `blastlab calibrate FILES... --rod ID [--reference P2] [--save] [--json]` and
//! `blastlab calibration list|show`.

use super::{print_json, BadInput, PathArg};
use blastlab::calibration::store;
use blastlab::error::Result;
use blastlab::report::calibration_text;
use blastlab::request::{CalibrationAsked, Spelling};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Direct-blast shot records (kind = direct).
    #[arg(required = true)]
    files: Vec<PathArg>,
    /// The rod being calibrated (must match each shot's rod_id when it has one).
    #[arg(long)]
    rod: String,
    /// The reference pressure channel.
    #[arg(long, default_value = blastlab::dsp::condition::UPSTREAM_CHANNEL)]
    reference: String,
    /// Moving-average window: `auto` (each shot's ring period) or a duration.
    #[arg(long, default_value = "auto")]
    window: String,
    /// Write calibration/ROD/DATE.toml (DATE: the newest shot's date, or --date).
    #[arg(long)]
    save: bool,
    /// The calibration's date (YYYY-MM-DD) when the shots carry none.
    #[arg(long)]
    date: Option<String>,
    /// The folder of calibrations (default: $BLASTLAB_CALIBRATION_DIR, else ./calibration,
    /// where `reduce` looks).
    #[arg(long)]
    calibration_dir: Option<PathBuf>,
    /// Where rod descriptions are looked for (default: $BLASTLAB_RODS_DIR, else data/rods;
    /// R1 is built in): the gauges' lag behind the face is the rod's gauge station over its
    /// wave speed.
    #[arg(long)]
    rods_dir: Option<PathBuf>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<()> {
    let done = CalibrationAsked {
        reference: a.reference,
        window: a.window,
        save: a.save,
        date: a.date,
        calibration_dir: a.calibration_dir,
        rods_dir: a.rods_dir,
        ..CalibrationAsked::new(Spelling::Flags, a.files, &a.rod)
    }
    .run()?;
    if a.json {
        return print_json(&done.json());
    }
    print!("{done}");
    Ok(())
}

#[derive(clap::Subcommand)]
pub enum CalibrationCommand {
    /// List the calibrations (of one rod, or all), oldest first.
    List {
        #[arg(long)]
        rod: Option<String>,
        #[arg(long, default_value = "calibration")]
        calibration_dir: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Show one calibration: ROD and its DATE (default: the newest).
    Show {
        rod: String,
        date: Option<String>,
        #[arg(long, default_value = "calibration")]
        calibration_dir: PathBuf,
        #[arg(long)]
        json: bool,
    },
}

pub fn run_store(cmd: CalibrationCommand) -> Result<()> {
    match cmd {
        CalibrationCommand::List {
            rod,
            calibration_dir,
            json,
        } => {
            let entries = store::list(&calibration_dir, rod.as_deref())?;
            if json {
                return print_json(&calibration_text::list_json(&entries));
            }
            print!("{}", calibration_text::list(&entries, &calibration_dir));
            Ok(())
        }
        CalibrationCommand::Show {
            rod,
            date,
            calibration_dir,
            json,
        } => {
            let entries = store::list(&calibration_dir, Some(&rod))?;
            let e = match &date {
                Some(d) => entries.into_iter().find(|e| &e.stem == d),
                None => entries.into_iter().next_back(),
            }
            .ok_or_else(|| {
                BadInput(format!(
                    "no calibration {rod}/{} in {}",
                    date.as_deref().unwrap_or("(any)"),
                    calibration_dir.display()
                ))
            })?;
            if json {
                return print_json(&serde_json::to_value(&e.calibration)?);
            }
            print!("{}", calibration_text::show(&e)?);
            Ok(())
        }
    }
}
