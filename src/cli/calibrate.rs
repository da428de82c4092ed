//! `blastlab calibrate FILES... --rod ID [--reference P2] [--save] [--json]` and
//! `blastlab calibration list|show`.

use super::{print_json, BadInput, PathArg};
use blastlab::calibration::store;
use blastlab::error::Result;
use serde_json::json;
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
    let window = super::window_flag(&a.window)?;
    let fitted = blastlab::calibration::fit::fit_named_rod(
        &a.files,
        &a.rod,
        &a.reference,
        window,
        a.rods_dir.as_deref(),
    )?;
    let (all, shots, ring, win, consistent) = (
        &fitted.combined,
        &fitted.shots,
        fitted.ring_period_s,
        fitted.filter_window_s,
        fitted.consistent,
    );
    let mut out = fitted.to_json();
    if a.save {
        let dir = blastlab::calibration::choose::store_dir(a.calibration_dir.as_deref());
        let path = fitted.save(&dir, a.date.as_deref())?;
        out["saved"] = json!(path);
    }
    if a.json {
        return print_json(&out);
    }
    println!(
        "rod {}: {:.5e} Pa/V +- {:.2}% from {} shot(s){}",
        a.rod,
        all.factor_pa_per_v,
        100.0 * all.uncertainty_rel,
        shots.len(),
        if consistent { "" } else { "  INCONSISTENT" }
    );
    println!(
        "  uncertainty: shots' spread {:.2}%, the fit's choices {:.2}%, the references {:.2}%",
        100.0 * all.spread_rel,
        100.0 * all.systematic_rel,
        100.0 * all.references_rel
    );
    if let Some((n, f)) = &all.other_reference {
        println!(
            "  against {n}: {f:.5e} Pa/V ({:+.2}%)",
            100.0 * (f / all.factor_pa_per_v - 1.0)
        );
    }
    if let Some(r) = ring {
        println!(
            "ring period {:.2} us, filter window {:.2} us",
            r * 1e6,
            win * 1e6
        );
    }
    println!(
        "  {:<16} {:>14} {:>10} {:>10}  agrees",
        "shot", "Pa/V", "lag (us)", "residual"
    );
    for sh in shots {
        println!(
            "  {:<16} {:>14.5e} {:>10.2} {:>9.2}%  {}",
            sh.shot_id,
            sh.factor_pa_per_v,
            sh.lag_s * 1e6,
            100.0 * sh.residual_rel,
            if sh.agrees { "yes" } else { "NO" }
        );
    }
    for w in &fitted.warnings {
        println!("warning: {w}");
    }
    if let Some(p) = out.get("saved") {
        println!("saved {}", p.as_str().unwrap_or_default());
    }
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
                let v: Vec<_> = entries
                    .iter()
                    .map(|e| json!({"rod_id": e.calibration.rod_id, "date": e.calibration.date, "file": e.path, "factor_pa_per_v": e.calibration.factor_pa_per_v, "uncertainty_rel": e.calibration.uncertainty_rel, "consistent": e.calibration.consistent}))
                    .collect();
                return print_json(&json!({ "calibrations": v }));
            }
            if entries.is_empty() {
                println!("no calibrations in {}", calibration_dir.display());
            }
            for e in entries {
                println!(
                    "{:<10} {:<14} {:>13.5e} Pa/V +- {:.2}%  {}",
                    e.calibration.rod_id,
                    e.stem,
                    e.calibration.factor_pa_per_v,
                    100.0 * e.calibration.uncertainty_rel,
                    e.path.display()
                );
            }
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
            println!("# {}", e.path.display());
            print!("{}", toml::to_string_pretty(&e.calibration)?);
            Ok(())
        }
    }
}
