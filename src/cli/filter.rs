//! `blastlab filter FILE OUT [--window auto|64us] [--calibration C | --factor F] [--json]`

use super::{print_json, refuse_overwrite, BadInput, PathArg};
use blastlab::dsp::condition::{condition, ConditionOptions, Conditioned};
use blastlab::dsp::window::Window;
use blastlab::error::Result;
use blastlab::record::{read_record, Layout, Record};
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The shot record (any layout).
    input: PathArg,
    /// Where to write the conditioned traces (.csv, .h5, .mcap).
    output: PathArg,
    /// Moving-average window: `auto` (the ring period found in the gauge signal),
    /// `calibration` (the window stored with the calibration used: the rod's ring period as
    /// its direct shots showed it) or a duration such as `64us`.
    #[arg(long, default_value = "auto")]
    window: String,
    /// A calibration file, or ROD/DATE under the calibration folder. Default: the newest
    /// calibration of the shot's rod dated on or before the shot, if there is one.
    #[arg(long, conflicts_with = "factor")]
    calibration: Option<String>,
    /// A calibration factor in Pa per volt of the filtered gauge mean.
    #[arg(long, value_parser = super::positive_number)]
    factor: Option<f64>,
    /// The channels to average as the rod's gauges (default: every strain channel).
    #[arg(long, value_delimiter = ',')]
    gauges: Vec<String>,
    /// Undo the amplifiers' AC coupling (10 s time constant).
    #[arg(long)]
    ac_coupling: bool,
    /// The folder of calibrations.
    #[arg(long, default_value = "calibration")]
    calibration_dir: PathBuf,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

/// The calibration to apply: (factor, where it came from, its filter window if stored).
type Resolved = (f64, String, Option<f64>);

fn resolve(a: &Args, record: &Record) -> Result<Option<Resolved>> {
    use blastlab::calibration::choose::{choose_if_any, CalibrationChoice};
    if let Some(f) = a.factor {
        // the store's plausibility range, as reduce's factor gets
        if !blastlab::calibration::choose::plausible(f) {
            let (lo, hi) = blastlab::calibration::store::FACTOR_RANGE;
            return Err(BadInput(format!(
                "--factor {f:e}: expected a factor of {lo:e} to {hi:e} Pa per volt (a rod's plausible range)"
            ))
            .into());
        }
        return Ok(Some((f, "given with --factor".into(), None)));
    }
    let dir = a.calibration_dir.clone();
    let choice = match &a.calibration {
        Some(c) => CalibrationChoice::Named {
            name: c.clone(),
            dir,
        },
        // without a named calibration, a shot with none stays in volts
        None => CalibrationChoice::Store(dir),
    };
    Ok(choose_if_any(&choice, record)?.map(|u| (u.factor_pa_per_v, u.source, u.filter_window_s)))
}

/// The JSON summary of a conditioning.
pub fn summary(c: &Conditioned) -> serde_json::Value {
    let t = |f: Option<blastlab::dsp::arrival::Front>| f.map(|f| c.time(f.index));
    let p1 = c
        .pressure(blastlab::dsp::condition::FACE_CHANNEL)
        .and_then(|p| p.arrival);
    let p2 = c.pressure(blastlab::dsp::condition::UPSTREAM_CHANNEL);
    json!({
        "window_s": c.window_s,
        "window_source": c.window_source,
        "ring_period_s": c.ring.map(|r| r.period_s),
        "ring_frequency_hz": c.ring.map(|r| r.frequency_hz),
        "ring_prominence": c.ring.map(|r| r.prominence),
        "ring_uncertainty_s": c.ring.map(|r| r.uncertainty_s),
        "ring_strongest_hz": c.ring.map(|r| r.strongest_hz),
        "ring_confidence": c.ring.map(|r| r.confidence(blastlab::dsp::condition::MIN_PROMINENCE)),
        "bending_ratio": c.bending_measured.then_some(c.bending_ratio),
        "bending_flagged": c.bending_flagged,
        "arrivals_s": {
            "P1": t(p1),
            "P2_incident": t(p2.and_then(|p| p.arrival)),
            "P2_reflected": t(p2.and_then(|p| p.reflected)),
            "rod": t(c.rod_arrival),
        },
        "friedlander": c.applied.map(|a| json!({
            "arrival_s": c.time(a.arrival_index),
            "peak_pa": a.params.peak_pa,
            "duration_s": a.params.duration_s,
            "decay": a.params.decay,
            "impulse_pa_s": a.impulse_pa_s,
            "residual_rel": a.residual_rel,
            "poor_fit": a.residual_rel.is_nan() || a.residual_rel > blastlab::reduce::FIT_WARNING,
        })),
        "clipped": c.clipped.iter().map(|(n, k)| json!({"channel": n, "high": k.high, "low": k.low})).collect::<Vec<_>>(),
        "notes": c.notes,
    })
}

pub fn run(a: Args) -> Result<()> {
    Layout::for_output(&a.output)?;
    refuse_overwrite(&a.input, &a.output)?;
    let hash = blastlab::provenance::PendingSha256::start(&a.input);
    let loaded = read_record(&a.input)?;
    let record = loaded.record;
    let resolved = resolve(&a, &record)?;
    let window = match super::window_flag(&a.window)? {
        // filter names the window it used: a calibration without one is refused, not guessed
        Window::Calibration => match resolved.as_ref().and_then(|c| c.2) {
            Some(w) => Window::Seconds(w),
            None => {
                return Err(BadInput(format!(
                    "--window calibration: {} has no calibration with a filter window (give --calibration, or save one for the shot's rod)",
                    a.input.display()
                ))
                .into())
            }
        },
        w => w,
    };
    let cal = resolved.map(|(f, src, _)| (f, src));
    let opts = ConditionOptions {
        window,
        factor_pa_per_v: cal.as_ref().map(|c| c.0),
        undo_ac_coupling: a.ac_coupling,
        gauges: (!a.gauges.is_empty()).then(|| a.gauges.clone()),
        ..ConditionOptions::default()
    };
    let c =
        condition(&record, &opts).map_err(|e| BadInput(format!("{}: {e}", a.input.display())))?;
    let mut out =
        blastlab::reduce::filtered_record(&record, &c, cal.as_ref().map(|(f, s)| (*f, s.as_str())));
    if out.channels.is_empty() {
        return Err(BadInput(format!(
            "{}: no pressure or strain channels to condition",
            a.input.display()
        ))
        .into());
    }
    super::stamp_provenance_with(&mut out, &a.input, "filter", hash)?;
    blastlab::record::write_record_packed(&out, &a.output, blastlab::record::Packing::Derived)?;
    let mut s = summary(&c);
    s["input"] = json!(a.input);
    s["output"] = json!(a.output);
    s["factor_pa_per_v"] = json!(cal.as_ref().map(|c| c.0));
    s["calibration_source"] = json!(cal.as_ref().map(|c| c.1.clone()));
    if a.json {
        return print_json(&s);
    }
    println!("{} -> {}", a.input.display(), a.output.display());
    println!(
        "  window      {:.2} us ({})",
        c.window_s * 1e6,
        c.window_source
    );
    if let Some(r) = c.ring {
        println!(
            "  ring        {:.2} +- {:.2} us = {:.3} kHz (prominence {:.0}; {}{})",
            r.period_s * 1e6,
            r.uncertainty_s * 1e6,
            r.frequency_hz / 1e3,
            r.prominence,
            r.confidence(blastlab::dsp::condition::MIN_PROMINENCE),
            if r.prominence < blastlab::dsp::condition::MIN_PROMINENCE {
                ", too weak to set the window"
            } else {
                ""
            }
        );
    }
    match &cal {
        Some((f, src)) => println!("  calibration {f:.5e} Pa/V ({src})"),
        None => println!("  calibration none: the gauge mean stays in volts (no sigma_t)"),
    }
    if let Some(ap) = c.applied {
        println!(
            "  Friedlander P {:.4} MPa, Td {:.3} ms, b {:.3}, impulse {:.4} kPa.s, residual {:.1}% (the form fitted to the applied pressure; its measured peak and impulse: blastlab reduce)",
            ap.params.peak_pa / 1e6,
            ap.params.duration_s * 1e3,
            ap.params.decay,
            ap.impulse_pa_s / 1e3,
            100.0 * ap.residual_rel
        );
        if ap.residual_rel.is_nan() || ap.residual_rel > blastlab::reduce::FIT_WARNING {
            println!(
                "  warning: the applied pressure is not Friedlander-shaped (the fit misses it by {:.0}%): use the measured peak and impulse",
                100.0 * ap.residual_rel
            );
        }
    }
    if c.bending_measured {
        println!(
            "  bending     {:.1}%{}",
            100.0 * c.bending_ratio,
            if c.bending_flagged { " FLAGGED" } else { "" }
        );
    } else {
        println!(
            "  bending     not measured ({})",
            if c.gauge_names.len() < 2 {
                "it takes two or more gauges"
            } else {
                "no front on the gauges' mean"
            }
        );
    }
    for n in &c.notes {
        println!("  note: {n}");
    }
    Ok(())
}
