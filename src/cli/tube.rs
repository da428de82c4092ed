//! `blastlab tube`: the shot plan. Ideal shock-tube theory and the numerical tube (closed at
//! both ends, Lagrangian finite volumes with a gas per cell, the driver-to-driven nozzle as a
//! quasi-1-D contraction) with pressure histories at gauges given by their distance from the
//! target end.

use super::{print_json, BadInput};
use blastlab::error::{Failure, Result};

fn bad(m: String) -> Failure {
    BadInput(m).into()
}
use blastlab::bench::tube::end_wall::{reflected_phase, trust_warnings};
pub use blastlab::bench::tube::TubeSpec;
use blastlab::physics::gas::lagrangian::{run_within, sampled, TubeProblem};
use blastlab::units::{parse_quantity, FREQUENCY, LENGTH, TIME};
use serde_json::json;

#[derive(clap::Args)]
pub struct TubeArgs {
    #[command(flatten)]
    tube: TubeSpec,
    /// A gauge NAME:DIST, DIST from the target end (repeatable; default P1:0mm and P2:45mm).
    #[arg(long)]
    gauge: Vec<String>,
    /// End of the window (default: 1.5 times the incident shock's transit of the driven
    /// section).
    #[arg(long)]
    t_end: Option<String>,
    /// Sampling rate of the reported gauge histories: each sample is the mean pressure over
    /// its interval, as a DAQ's anti-aliased record would hold it (the seed's 625 kHz).
    #[arg(long, default_value = "625kHz")]
    rate: String,
    /// Find the shot that stands for a target within this tube: threat:CHARGE@STANDOFF[:BURST]
    /// or P:I[:W] (a reflected overpressure, its impulse, the window it counts over; e.g.
    /// 1.3MPa:2.7kPa.s). --driver then gives the gas, the largest pressure and the longest
    /// length; the driven section is taken as it is.
    #[arg(long = "match", allow_hyphen_values = true)]
    target: Option<String>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    work: super::WorkFlags,
}

/// `tube --match`: the setting, its errors, or "out of reach" with the nearest (exit 2).
fn run_match(a: &TubeArgs, target: &str) -> Result<()> {
    use blastlab::bench::tube::matching::{find, Target};
    let target = Target::parse(target)?;
    let mut given = blastlab::request::Given::new(blastlab::request::Spelling::Flags);
    let rate = given.quantity(blastlab::request::Key::Rate, &a.rate, FREQUENCY, (1e3, 1e9))?;
    let m = super::progress::listener(a.json).phase("tube match", || {
        find(&a.tube, &target, rate, &a.work.limits())
    })?;
    // the shot as `blastlab tube` takes it, run over the target's window from the pulse's
    // arrival, so that it prints the figures of the match
    let setting = |t: &blastlab::bench::tube::matching::Trial| -> Result<String> {
        Ok(format!(
            "{} --t-end {:.4}ms",
            a.tube
                .command_with(t.setting.driver_pa, t.setting.driver_m)?,
            (t.arrival_s + m.target.window_s) * 1e3
        ))
    };
    let best = m.best;
    if !m.reached {
        return Err(bad(format!(
            "{} is out of reach of this tube: {}; the nearest setting, {}, gives a peak of {:.4} MPa ({:+.1}%) and {:.1} Pa s ({:+.1}%) within {:.3} ms",
            m.target.what,
            m.reason.as_deref().unwrap_or("no setting came within 5%"),
            setting(&best)?,
            best.peak_pa / 1e6,
            best.peak_error * 100.0,
            best.impulse_pa_s,
            best.impulse_error * 100.0,
            m.target.window_s * 1e3
        )));
    }
    if a.json {
        return print_json(&json!({
            "match": m,
            "setting": setting(&best)?,
            "cells": a.tube.cells,
        }));
    }
    println!(
        "target: {}: reflected overpressure {:.4} MPa, impulse {:.1} Pa s within {:.3} ms of the arrival",
        m.target.what,
        m.target.peak_pa / 1e6,
        m.target.impulse_pa_s,
        m.target.window_s * 1e3
    );
    println!(
        "ideal theory: driver {:.4} bar, {:.4} m (p5 - p1 at the target; the plateau to the reflected rarefaction holds the impulse)",
        m.ideal.driver_pa / 1e5,
        m.ideal.driver_m
    );
    for (k, t) in m.trials.iter().enumerate() {
        println!(
            "  numerical run {}: driver {:.4} bar, {:.4} m: peak {:.4} MPa ({:+.1}%), impulse {:.1} Pa s ({:+.1}%)",
            k + 1,
            t.setting.driver_pa / 1e5,
            t.setting.driver_m,
            t.peak_pa / 1e6,
            t.peak_error * 100.0,
            t.impulse_pa_s,
            t.impulse_error * 100.0
        );
    }
    let first = m.trials[0];
    println!(
        "ideal theory's setting on the numerical tube: peak {:+.1}%, impulse {:+.1}%",
        first.peak_error * 100.0,
        first.impulse_error * 100.0
    );
    println!(
        "the shot: {} (numerical tube, {} cells: peak {:+.1}%, impulse {:+.1}%)",
        setting(&best)?,
        a.tube.cells,
        best.peak_error * 100.0,
        best.impulse_error * 100.0
    );
    Ok(())
}

pub fn run_cli(a: TubeArgs) -> Result<()> {
    if let Some(target) = a.target.clone() {
        if a.t_end.is_some() || !a.gauge.is_empty() {
            return Err(bad(
                "--match runs the tube over the target's window at the end wall: --t-end and --gauge do not apply to it".into(),
            ));
        }
        return run_match(&a, &target);
    }
    let b = a.tube.build()?;
    let id = b.ideal;
    let gauges = gauges_of(&a.gauge, b.l1)?;
    let mut given = blastlab::request::Given::new(blastlab::request::Spelling::Flags);
    let t_end = match &a.t_end {
        Some(t) => given.quantity(blastlab::request::Key::TEnd, t, TIME, (1e-7, 10.0))?,
        None => 1.5 * b.arrival_s(),
    };
    if !(t_end > 0.0 && t_end.is_finite()) {
        return Err(bad("--t-end must be positive".to_string()));
    }
    let positions: Vec<f64> = gauges.iter().map(|(_, d)| b.end_m() - d).collect();
    let rate = given.quantity(blastlab::request::Key::Rate, &a.rate, FREQUENCY, (1e3, 1e9))?;
    if !(rate > 0.0 && rate.is_finite() && t_end * rate >= 10.0 && t_end * rate <= 1e8) {
        return Err(bad(format!(
            "--rate {}: the window must hold 10 to 1e8 samples",
            a.rate
        )));
    }
    let samples = (t_end * rate).floor();
    admit_sampling(samples, gauges.len(), a.json, &a.work.limits())?;
    let problem = TubeProblem {
        tube: b.tube.clone(),
        t_end,
        gauges: positions.clone(),
    };
    let r = super::progress::listener(a.json)
        .phase("tube", || run_within(&problem, &a.work.limits()))?;
    let (ts, end) = sampled(&r.t_s, &r.end_pa, rate, t_end);
    let ph = reflected_phase(&ts, &end, b.p1, id.p5_pa - b.p1, t_end);
    let warnings = trust_warnings(&b, ph.peak);
    if a.json {
        let mut gj = serde_json::Map::new();
        for (k, (name, _)) in gauges.iter().enumerate() {
            let (_, pa) = sampled(&r.t_s, &r.gauge_pa[k], rate, t_end);
            gj.insert(name.clone(), json!({"t_s": ts, "pa": pa}));
        }
        let out = json!({
        "ideal": {"shock_mach": id.shock_mach, "p2_pa": id.p2_pa, "u2_m_s": id.u2_m_s, "t2_k": id.t2_k, "p5_pa": id.p5_pa,
                  "shock_arrival_s": b.arrival_s(), "rarefaction_arrival_s": b.rarefaction_arrival_s},
        "gauges": gj,
        "peak_reflected_pa": ph.peak,
        "peak_reflected_overpressure_pa": ph.peak - b.p1,
        "positive_duration_s": ph.duration,
        "positive_phase_complete": ph.complete,
        "impulse_pa_s": ph.impulse,
        "warnings": warnings,
        "stats": {"cells": b.tube.column.cells.len(), "steps": r.steps, "t_end_s": t_end,
                  "scheme": b.tube.scheme, "positivity_fixes": r.positivity_fixes},
        });
        return print_json(&out);
    }
    if let Some(g) = given.line() {
        println!("{g}");
    }
    print_text(&b, &r, &ph, t_end, &warnings);
    Ok(())
}

/// The gauges of `--gauge NAME:DIST` (distance from the end wall, in the driven section of
/// length `l1`), P1 at the wall and P2 45 mm upstream when none is given.
fn gauges_of(given: &[String], l1: f64) -> Result<Vec<(String, f64)>> {
    Ok(if given.is_empty() {
        use blastlab::dsp::condition::{FACE_CHANNEL, UPSTREAM_CHANNEL};
        vec![(FACE_CHANNEL.into(), 0.0), (UPSTREAM_CHANNEL.into(), 0.045)]
    } else {
        given
            .iter()
            .map(|g| {
                let (name, d) = g
                    .split_once(':')
                    .ok_or_else(|| bad(format!("--gauge {g:?}: expected NAME:DIST")))?;
                let d = parse_quantity(d, LENGTH)?;
                if !(0.0..=l1).contains(&d) {
                    return Err(bad(format!(
                        "--gauge {g:?}: must lie in the driven section (0 to {} m from the end)",
                        l1
                    )));
                }
                Ok((name.to_string(), d))
            })
            .collect::<Result<_>>()?
    })
}

/// The sampled histories are held too, so their memory is admitted before the run.
fn admit_sampling(
    samples: f64,
    gauges: usize,
    json: bool,
    limits: &blastlab::physics::work::Limits,
) -> Result<()> {
    // the sampled histories are held too (issue 31 case 9: `--rate 1e9` took 5.6 GB past
    // the 2 GB limit): 16 bytes a sample and series as numbers, and ~200 with --json (a
    // JSON value of 32 bytes, its text, the growth of both; measured 180 at 1e6 samples)
    let series = if json {
        2.0 * gauges as f64 * 200.0
    } else {
        (2.0 + gauges as f64) * 16.0
    };
    blastlab::physics::work::admit(
        &format!("{samples:.0} samples of {} gauges", gauges),
        0.0,
        samples * series,
        limits,
        "use a lower --rate or a shorter --t-end",
    )?;
    Ok(())
}

/// The tube's figures as a person reads them.
fn print_text(
    b: &blastlab::bench::tube::BuiltTube,
    r: &blastlab::physics::gas::lagrangian::TubeRun,
    ph: &blastlab::bench::tube::end_wall::ReflectedPhase,
    t_end: f64,
    warnings: &[String],
) {
    let id = b.ideal;
    for w in warnings {
        println!("warning: {w}");
    }
    println!(
        "ideal (constant section): Ms {:.4}, p2 {:.4} MPa, u2 {:.1} m/s, T2 {:.1} K, p5 {:.4} MPa, shock at the end {:.3} ms, reflected rarefaction {}",
        id.shock_mach,
        id.p2_pa / 1e6,
        id.u2_m_s,
        id.t2_k,
        id.p5_pa / 1e6,
        b.arrival_s() * 1e3,
        match b.rarefaction_arrival_s {
            Some(t) => format!("at {:.3} ms", t * 1e3),
            None => "beyond ideal theory (the reflected shock meets the contact first)".into(),
        }
    );
    println!(
        "numerical ({} cells, {} steps, to {:.3} ms): peak reflected {:.4} MPa (overpressure {:.4} MPa), positive phase {}, impulse {:.1} Pa s",
        b.tube.column.cells.len(),
        r.steps,
        t_end * 1e3,
        ph.peak / 1e6,
        (ph.peak - b.p1) / 1e6,
        match (ph.duration, ph.complete) {
            (Some(d), true) => format!("{:.3} ms", d * 1e3),
            (Some(d), false) => format!("> {:.3} ms (still positive at the window's end)", d * 1e3),
            _ => "none in the window".to_string(),
        },
        ph.impulse
    );
}
