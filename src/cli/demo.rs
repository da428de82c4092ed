//! `blastlab demo [OUT_DIR]`: the main job on a campaign (by default the bundled
//! `fixtures/twin/`), end to end as far as blastlab reaches:
//!
//! 1. calibrate the rod on the direct shots against P2 (Sec 5.3.3; P1, at the rod's face, is
//!    fitted too and reported beside it);
//! 2. filter and calibrate every foam shot (`OUT/filtered/ID.h5`, as `blastlab filter` writes)
//!    over the rod's ring period as the calibration measured it (a property of the rod, best
//!    seen in the strong ring of a direct blast);
//! 3. the figures of each shot (applied peak and impulse, transmitted plateau, peak,
//!    enhancement, regime: [`crate::analysis::pulse`]) and the critical length bracketed by
//!    each length series under one blast;
//! 4. the RPPL and finite-volume models of each specimen under its measured applied pressure;
//! 5. traces (`OUT/traces/ID.csv`), SVG plots (`OUT/plots/ID.svg`: applied pressure,
//!    transmitted stress, the models) and a summary (`OUT/summary.md`, `OUT/summary.json`).
//!
//! Where the campaign carries the twin's truth files (`ID.truth.json`), the summary sets the
//! recovered figures beside them.
//!
//! Model choices, stated: both models are driven by the measured P1 history from the top of
//! its shock's rise on (negative values dropped: the gas cannot pull on the foam); the RPPL's rigid precursor
//! is shifted by the elastic transit `L / sqrt(E / rho)` to be compared at the rod; a foam
//! shorter than its L_cr is taken as rigid once the compaction front reaches the rod (the
//! load passes through it; the momentum of the compacted foam is not drawn as a spike); the
//! finite-volume history is filtered with the same moving average as the measurement.

use super::calibrate::fit_files;
use super::filter::traces;
use super::BadInput;
use crate::analysis::pulse::{
    bracket, load_after_rise, plateau, positive_phase, regime, Bracket, Regime,
};
use crate::dsp::condition::{condition, ConditionOptions, WindowChoice};
use crate::dsp::moving_average::moving_average;
use crate::physics::fv::Foam;
use crate::physics::load::Load;
use crate::physics::twin::rod::Rod;
use crate::physics::twin::specimen_on_rod;
use crate::record::{read_record, write_record};
use crate::report::line_chart::{decimate, render, Line, Panel};
use crate::report::write_atomic;
use rayon::prelude::*;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// Where the results go.
    #[arg(default_value = "demo-out")]
    out_dir: PathBuf,
    /// The campaign: a folder written by `blastlab twin` (with index.json) or any folder
    /// whose index.json lists records the same way.
    #[arg(long, default_value = "fixtures/twin")]
    fixtures: PathBuf,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

fn bad(m: String) -> anyhow::Error {
    BadInput(m).into()
}

/// One foam shot reduced and modelled.
struct FoamResult {
    id: String,
    material: String,
    length_m: f64,
    applied_peak: f64,
    summary: Value,
    regime: Regime,
}

fn write_text(path: &Path, text: &str) -> anyhow::Result<()> {
    write_atomic(path, text).map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))
}

fn read_truth(dir: &Path, id: &str) -> Option<Value> {
    let text = std::fs::read_to_string(dir.join(format!("{id}.truth.json"))).ok()?;
    serde_json::from_str(&text).ok()
}

/// The time the RPPL's compaction front reaches `length` (None if it stops short).
fn full_compaction(
    f: &crate::physics::rppl::Rppl,
    load: &Load,
    t_c: f64,
    length: f64,
) -> Option<f64> {
    if f.front_position(load, t_c, t_c) < length {
        return None;
    }
    Some(crate::physics::optimize::bisect(
        |t| length - f.front_position(load, t, t_c),
        0.0,
        t_c,
    ))
}

fn foam_shot(
    id: &str,
    file: &Path,
    (factor, window_s): (f64, f64),
    fixtures: &Path,
    out: &Path,
    rod: &Rod,
) -> anyhow::Result<FoamResult> {
    let place = file.display().to_string();
    let record = read_record(file)?.record;
    let opts = ConditionOptions {
        factor_pa_per_v: Some(factor),
        window: WindowChoice::Seconds(window_s),
        ..ConditionOptions::default()
    };
    let c = condition(&record, &opts).map_err(|e| bad(format!("{place}: {e}")))?;
    let cal = Some((
        factor,
        "blastlab demo: calibrated on the campaign's direct shots".to_string(),
    ));
    let mut filtered = traces(&record, &c, &cal);
    super::stamp_provenance(&mut filtered, file, "filter")?;
    write_record(&filtered, &out.join("filtered").join(format!("{id}.h5")))?;
    let fs = c.fs;
    let dt = 1.0 / fs;
    let trig = c.trigger.max(0) as usize;
    let t_of = |i: usize| (i as f64 - trig as f64) / fs;
    let p1 = c
        .pressure("P1")
        .ok_or_else(|| bad(format!("{place}: no P1 channel (the applied pressure)")))?;
    let sigma = c.transmitted_pa.as_ref().ok_or_else(|| {
        bad(format!(
            "{place}: no strain channels: no transmitted stress"
        ))
    })?;
    // the measurement: positive phases after the trigger, the plateau two periods in
    let after = |x: &[f64]| {
        x.iter()
            .enumerate()
            .map(|(i, v)| if i >= trig { *v } else { 0.0 })
            .collect::<Vec<f64>>()
    };
    let p1_pa = after(&p1.pa);
    let applied = positive_phase(&p1_pa, dt).ok_or_else(|| {
        bad(format!(
            "{place}: P1 shows no applied pressure after the trigger"
        ))
    })?;
    let tr = positive_phase(&after(sigma), dt)
        .ok_or_else(|| bad(format!("{place}: no transmitted stress after the trigger")))?;
    let ring = (c.window_s * fs).round() as usize;
    let plat = plateau(sigma, tr.arrival, ring);
    let reg = regime(tr.peak, plat.map(|p| p.level), applied.peak);
    // the specimen
    let text = |k: &str| record.meta.get(k).map(|v| v.to_string());
    let mname = text("specimen.material")
        .ok_or_else(|| bad(format!("{place}: no specimen.material in the metadata")))?;
    let length_m = record
        .meta
        .get("specimen.length_mm")
        .and_then(|v| v.as_f64())
        .filter(|l| *l > 0.0)
        .ok_or_else(|| bad(format!("{place}: no positive specimen.length_mm")))?
        * 1e-3;
    let m = crate::materials::resolve(&mname).map_err(|e| bad(format!("{place}: {e}")))?;
    // the load from the top of P1's rise on
    let (a, load) = load_after_rise(&p1_pa, applied.arrival, dt);
    let n = sigma.len();
    // RPPL
    let f = m.rppl;
    let comp = f
        .compaction(&load)
        .map_err(|e| bad(format!("{place}: RPPL: {e}")))?;
    let env = m.envelope;
    let c0 = env.map_or(f64::INFINITY, |e| (e.e_pa / m.rho_kg_m3).sqrt());
    let shift = length_m / c0;
    let t_full = if comp.l_cr_m > length_m {
        full_compaction(&f, &load, comp.t_c_s, length_m)
    } else {
        None
    };
    let rppl: Vec<f64> = (0..n)
        .map(|i| {
            let t = (i as f64 - a as f64) * dt - shift;
            match t_full {
                Some(tf) if t >= tf => load.at(t),
                _ => f.transmitted(&load, t, comp.t_c_s),
            }
        })
        .collect();
    // finite volumes (when the material has an envelope)
    let fv: Option<Vec<f64>> = match env {
        None => None,
        Some(env) => {
            let foam = Foam::new(env, m.rho_kg_m3).map_err(|e| bad(format!("{place}: {e}")))?;
            let t_end = (n - a) as f64 * dt;
            let problem = specimen_on_rod(foam, length_m, None, load.clone(), rod, t_end);
            let sol = crate::physics::fv::run(&problem)
                .map_err(|e| bad(format!("{place}: finite volumes: {e}")))?;
            let mut out = vec![0.0; a];
            out.extend(sol.transmitted_at(0.0, dt, n - a));
            Some(moving_average(&out, c.window_s * fs))
        }
    };
    let model_figures = |x: &[f64]| {
        let p = positive_phase(x, dt);
        let pl = p.and_then(|p| plateau(x, p.arrival, ring));
        json!({
            "peak_pa": p.map(|p| p.peak),
            "plateau_pa": pl.map(|q| q.level),
            "regime": p.map(|p| regime(p.peak, pl.map(|q| q.level), applied.peak).as_str()),
            "rms_off_pa": (x.iter().zip(sigma).skip(a).map(|(m, s)| (m - s).powi(2)).sum::<f64>() / (n - a) as f64).sqrt(),
        })
    };
    let mut summary = json!({
        "id": id,
        "file": file.file_name().map(|s| s.to_string_lossy().to_string()),
        "material": m.name,
        "length_m": length_m,
        "applied": {"arrival_s": t_of(applied.arrival), "peak_pa": applied.peak, "impulse_pa_s": applied.impulse, "positive_duration_s": applied.duration},
        "transmitted": {
            "arrival_s": t_of(tr.arrival), "peak_pa": tr.peak, "peak_time_s": t_of(tr.peak_index),
            "plateau_pa": plat.map(|p| p.level),
            "plateau_window_s": plat.map(|p| [t_of(p.lo), t_of(p.hi)]),
            "enhancement": tr.peak / applied.peak,
            "impulse_pa_s": tr.impulse,
            "regime": reg.as_str(),
        },
        "rppl": {
            "sigma0_pa": f.sigma0, "eps_d": f.eps_d, "t_c_s": comp.t_c_s, "l_cr_m": comp.l_cr_m,
            "fully_compacted_s": t_full.map(|t| t + t_of(a) + shift),
            "model": model_figures(&rppl),
        },
        "fv": fv.as_ref().map(|x| model_figures(x)),
        "filtered": format!("filtered/{id}.h5"),
        "trace": format!("traces/{id}.csv"),
        "plot": format!("plots/{id}.svg"),
    });
    if let Some(t) = read_truth(fixtures, id) {
        summary["twin_truth"] = json!({
            "plateau_pa": t["transmitted"]["plateau_pa"],
            "peak_pa": t["transmitted"]["peak_pa"],
            "regime": t["transmitted"]["regime"],
            "applied_peak_pa": t["applied"]["peak_pa"],
        });
    }
    // traces, every 4th sample
    let mut csv = String::from("t_s,applied_pa,transmitted_pa,rppl_pa,fv_pa\n");
    for i in (0..n).step_by(4) {
        let _ = writeln!(
            csv,
            "{:.7},{:.1},{:.1},{:.1},{}",
            t_of(i),
            p1.pa[i],
            sigma[i],
            rppl[i],
            fv.as_ref()
                .map_or(String::new(), |x| format!("{:.1}", x[i]))
        );
    }
    write_text(&out.join("traces").join(format!("{id}.csv")), &csv)?;
    // the plot
    let t_ms: Vec<f64> = (0..n).map(|i| t_of(i) * 1e3).collect();
    let mpa = |x: &[f64]| x.iter().map(|v| v / 1e6).collect::<Vec<f64>>();
    let line = |label: &str, y: &[f64], color: usize, dashed: bool| Line {
        label: label.to_string(),
        points: decimate(&t_ms, &mpa(y), 2000),
        color,
        dashed,
    };
    let mut models = vec![
        line("transmitted (measured)", sigma, 1, false),
        line("RPPL", &rppl, 2, true),
    ];
    if let Some(x) = &fv {
        models.push(line("finite volumes", x, 3, true));
    }
    let svg = render(&[
        Panel {
            title: format!(
                "{id}: {} L = {:.0} mm, applied and transmitted",
                m.name,
                length_m * 1e3
            ),
            x_label: "time from trigger (ms)".into(),
            y_label: "stress (MPa)".into(),
            lines: vec![
                line("applied (P1)", &p1.pa, 0, false),
                line("transmitted (rod)", sigma, 1, false),
            ],
        },
        Panel {
            title: format!(
                "{id}: transmitted stress against the models ({})",
                reg.as_str()
            ),
            x_label: "time from trigger (ms)".into(),
            y_label: "stress (MPa)".into(),
            lines: models,
        },
    ])
    .map_err(|e| anyhow::anyhow!("{id}: {e}"))?;
    write_text(&out.join("plots").join(format!("{id}.svg")), &svg)?;
    Ok(FoamResult {
        id: id.to_string(),
        material: m.name,
        length_m,
        applied_peak: applied.peak,
        summary,
        regime: reg,
    })
}

/// The calibrated gauges of a direct shot against its face pressure.
fn direct_plot(file: &Path, factor: f64, out: &Path, id: &str) -> anyhow::Result<()> {
    let record = read_record(file)?.record;
    let opts = ConditionOptions {
        factor_pa_per_v: Some(factor),
        reference: "P1".into(),
        ..ConditionOptions::default()
    };
    let c = condition(&record, &opts).map_err(|e| bad(format!("{}: {e}", file.display())))?;
    let t_ms: Vec<f64> = (0..c.n).map(|i| c.time(i as f64) * 1e3).collect();
    let mpa = |x: &[f64]| x.iter().map(|v| v / 1e6).collect::<Vec<f64>>();
    let mut lines = Vec::new();
    if let Some(p) = c.pressure("P1") {
        lines.push(Line {
            label: "P1 (rod face)".into(),
            points: decimate(&t_ms, &mpa(&p.pa), 2000),
            color: 0,
            dashed: false,
        });
    }
    let raw: Vec<f64> = c.gauge_mean_v.iter().map(|v| v * factor).collect();
    lines.push(Line {
        label: "gauges, unfiltered x factor".into(),
        points: decimate(&t_ms, &mpa(&raw), 2000),
        color: 5,
        dashed: false,
    });
    if let Some(s) = &c.transmitted_pa {
        lines.push(Line {
            label: "gauges, filtered x factor".into(),
            points: decimate(&t_ms, &mpa(s), 2000),
            color: 1,
            dashed: false,
        });
    }
    let svg = render(&[Panel {
        title: format!(
            "{id}: direct blast on the rod (Fig 5.11), window {:.1} us",
            c.window_s * 1e6
        ),
        x_label: "time from trigger (ms)".into(),
        y_label: "stress (MPa)".into(),
        lines,
    }])
    .map_err(|e| anyhow::anyhow!("{id}: {e}"))?;
    write_text(&out.join("plots").join(format!("{id}.svg")), &svg)
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let index_path = a.fixtures.join("index.json");
    let text = std::fs::read_to_string(&index_path).map_err(|e| {
        bad(format!(
            "{}: cannot read ({e}); a campaign folder has an index.json (blastlab twin writes one)",
            index_path.display()
        ))
    })?;
    let index: Value = serde_json::from_str(&text)
        .map_err(|e| bad(format!("{}: not JSON: {e}", index_path.display())))?;
    let recs = index["records"].as_array().ok_or_else(|| {
        bad(format!(
            "{}: expected a \"records\" list",
            index_path.display()
        ))
    })?;
    let mut direct = Vec::new();
    let mut foam = Vec::new();
    for (k, r) in recs.iter().enumerate() {
        let (Some(id), Some(kind), Some(file)) =
            (r["id"].as_str(), r["kind"].as_str(), r["file"].as_str())
        else {
            return Err(bad(format!(
                "{}: records[{k}] needs id, kind and file",
                index_path.display()
            )));
        };
        let path = a.fixtures.join(file);
        match kind {
            "direct" => direct.push((id.to_string(), path)),
            "foam" => foam.push((id.to_string(), path)),
            _ => {}
        }
    }
    if direct.is_empty() {
        return Err(bad(format!(
            "{}: no direct shots to calibrate the rod on",
            index_path.display()
        )));
    }
    let out = &a.out_dir;
    for sub in ["filtered", "traces", "plots"] {
        std::fs::create_dir_all(out.join(sub))
            .map_err(|e| bad(format!("{}: cannot create: {e}", out.join(sub).display())))?;
    }
    // 1: the rod
    let files: Vec<PathBuf> = direct.iter().map(|d| d.1.clone()).collect();
    let rod_id = read_record(&files[0])?
        .record
        .meta
        .get("rod_id")
        .map(|v| v.to_string())
        .unwrap_or_else(|| "R1".into());
    let fitted = fit_files(&files, &rod_id, "P2", WindowChoice::Auto)?;
    let against_p1 = fit_files(&files, &rod_id, "P1", WindowChoice::Auto).ok();
    let factor = fitted.combined.factor_pa_per_v;
    let date = fitted
        .dates
        .iter()
        .max()
        .cloned()
        .unwrap_or_else(|| "1970-01-01".into());
    let cal = fitted.calibration(&rod_id, date, "P2");
    write_text(
        &out.join("calibration.toml"),
        &toml::to_string_pretty(&cal)?,
    )?;
    for (id, path) in &direct {
        direct_plot(path, factor, out, id)?;
    }
    let rod_truth = read_truth(&a.fixtures, &direct[0].0).map(|t| t["rod"].clone());
    let truth_factor = rod_truth
        .as_ref()
        .and_then(|r| r["factor_pa_per_v"].as_f64());
    let truth_ring = rod_truth.as_ref().and_then(|r| r["ring_period_s"].as_f64());
    // 2-5: the foam shots
    let rod = Rod::seed();
    let mut results: Vec<FoamResult> = foam
        .par_iter()
        .map(|(id, path)| foam_shot(id, path, (factor, fitted.window_s), &a.fixtures, out, &rod))
        .collect::<anyhow::Result<_>>()?;
    results.sort_by(|x, y| {
        x.material
            .cmp(&y.material)
            .then(y.length_m.total_cmp(&x.length_m))
    });
    // length series: shots of one material whose applied peaks agree within 5%
    let mut brackets: Vec<(String, f64, Vec<String>, Bracket)> = Vec::new();
    for r in &results {
        let group: Vec<&FoamResult> = results
            .iter()
            .filter(|s| {
                s.material == r.material && (s.applied_peak / r.applied_peak - 1.0).abs() < 0.05
            })
            .collect();
        if group.len() < 2 || brackets.iter().any(|b| b.2.contains(&r.id)) {
            continue;
        }
        let series: Vec<(f64, Regime)> = group.iter().map(|s| (s.length_m, s.regime)).collect();
        let peak = group.iter().map(|s| s.applied_peak).sum::<f64>() / group.len() as f64;
        brackets.push((
            r.material.clone(),
            peak,
            group.iter().map(|s| s.id.clone()).collect(),
            bracket(&series),
        ));
    }
    let summary = json!({
        "campaign": a.fixtures,
        "blastlab_version": crate::VERSION,
        "calibration": {
            "rod_id": rod_id,
            "reference": "P2",
            "factor_pa_per_v": factor,
            "uncertainty_rel": fitted.combined.uncertainty_rel,
            "ring_period_s": fitted.ring,
            "consistent": fitted.consistent,
            "shots": fitted.shots.iter().map(|s| json!({"shot_id": s.shot_id, "factor_pa_per_v": s.factor_pa_per_v, "lag_s": s.lag_s, "residual_rel": s.residual_rel})).collect::<Vec<_>>(),
            "against_p1_factor_pa_per_v": against_p1.as_ref().map(|f| f.combined.factor_pa_per_v),
            "twin_truth": {"factor_pa_per_v": truth_factor, "ring_period_s": truth_ring},
            "file": "calibration.toml",
        },
        "foam_shots": results.iter().map(|r| r.summary.clone()).collect::<Vec<_>>(),
        "critical_length": brackets.iter().map(|b| json!({
            "material": b.0, "applied_peak_pa": b.1, "shots": b.2,
            "above_m": b.3.lower_m, "below_m": b.3.upper_m, "consistent": b.3.consistent,
        })).collect::<Vec<_>>(),
    });
    write_text(
        &out.join("summary.json"),
        &(serde_json::to_string_pretty(&summary)? + "\n"),
    )?;
    write_text(&out.join("summary.md"), &markdown(&summary))?;
    if a.json {
        return super::print_json(&summary);
    }
    print!("{}", markdown(&summary));
    println!();
    println!("demo results in {}/: summary.md, summary.json, calibration.toml, filtered/ (records), traces/ (CSV), plots/ (SVG)", out.display());
    Ok(())
}

fn mpa(v: &Value) -> String {
    v.as_f64().map_or("-".into(), |x| format!("{:.3}", x / 1e6))
}

/// The summary as a short Markdown report.
fn markdown(s: &Value) -> String {
    let mut m = String::new();
    let c = &s["calibration"];
    let _ = writeln!(
        m,
        "# blastlab demo: {}\n",
        s["campaign"].as_str().unwrap_or("")
    );
    let _ = writeln!(
        m,
        "Rod {}: {:.5e} Pa/V +- {:.2}% against P2 (ring period {:.2} us){}",
        c["rod_id"].as_str().unwrap_or(""),
        c["factor_pa_per_v"].as_f64().unwrap_or(0.0),
        100.0 * c["uncertainty_rel"].as_f64().unwrap_or(0.0),
        c["ring_period_s"].as_f64().unwrap_or(0.0) * 1e6,
        if c["consistent"].as_bool() == Some(true) {
            ""
        } else {
            ", INCONSISTENT"
        }
    );
    if let Some(p1) = c["against_p1_factor_pa_per_v"].as_f64() {
        let f = c["factor_pa_per_v"].as_f64().unwrap_or(1.0);
        let _ = writeln!(
            m,
            "(against P1, at the rod's face: {p1:.5e} Pa/V, {:+.2}%)",
            100.0 * (p1 / f - 1.0)
        );
    }
    if let (Some(tf), Some(tr)) = (
        c["twin_truth"]["factor_pa_per_v"].as_f64(),
        c["twin_truth"]["ring_period_s"].as_f64(),
    ) {
        let f = c["factor_pa_per_v"].as_f64().unwrap_or(0.0);
        let r = c["ring_period_s"].as_f64().unwrap_or(0.0);
        let _ = writeln!(
            m,
            "The twin's rod: {tf:.5e} Pa/V (recovered {:+.2}%), ring {:.2} us ({:+.2}%)",
            100.0 * (f / tf - 1.0),
            tr * 1e6,
            100.0 * (r / tr - 1.0)
        );
    }
    let _ = writeln!(m, "\n| shot | foam | L (mm) | applied peak (MPa) | impulse (Pa s) | plateau (MPa) | transmitted peak (MPa) | enhancement | regime | RPPL L_cr (mm) | RPPL plateau / peak | FV plateau / peak | twin plateau |");
    let _ = writeln!(m, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in s["foam_shots"].as_array().into_iter().flatten() {
        let t = &r["transmitted"];
        let _ = writeln!(
            m,
            "| {} | {} | {:.0} | {} | {:.0} | {} | {} | {:.2} | {} | {:.0} | {} / {} | {} / {} | {} |",
            r["id"].as_str().unwrap_or(""),
            r["material"].as_str().unwrap_or(""),
            r["length_m"].as_f64().unwrap_or(0.0) * 1e3,
            mpa(&r["applied"]["peak_pa"]),
            r["applied"]["impulse_pa_s"].as_f64().unwrap_or(0.0),
            mpa(&t["plateau_pa"]),
            mpa(&t["peak_pa"]),
            t["enhancement"].as_f64().unwrap_or(0.0),
            t["regime"].as_str().unwrap_or(""),
            r["rppl"]["l_cr_m"].as_f64().unwrap_or(0.0) * 1e3,
            mpa(&r["rppl"]["model"]["plateau_pa"]),
            mpa(&r["rppl"]["model"]["peak_pa"]),
            mpa(&r["fv"]["plateau_pa"]),
            mpa(&r["fv"]["peak_pa"]),
            mpa(&r["twin_truth"]["plateau_pa"]),
        );
    }
    let _ = writeln!(m, "\nCritical length from the length series (longest non-rectangular < L_cr < shortest rectangular):\n");
    for b in s["critical_length"].as_array().into_iter().flatten() {
        let mm = |v: &Value| v.as_f64().map_or("?".into(), |x| format!("{:.0}", x * 1e3));
        let _ = writeln!(
            m,
            "- {} at {} MPa ({} shots): {} mm < L_cr < {} mm{}",
            b["material"].as_str().unwrap_or(""),
            mpa(&b["applied_peak_pa"]),
            b["shots"].as_array().map_or(0, |v| v.len()),
            mm(&b["above_m"]),
            mm(&b["below_m"]),
            if b["consistent"].as_bool() == Some(true) {
                ""
            } else {
                " (inconsistent series)"
            }
        );
    }
    m
}
