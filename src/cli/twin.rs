//! `blastlab twin SCENARIO.toml OUT_DIR`: records of shots that were never fired, computed
//! from the physics, each with a truth file of what a reduction should recover.
//!
//! A scenario names blasts (a shock-tube setting run through the numerical tube of
//! `blastlab tube`, or an analytic pulse at the loaded face), shots (direct on the rod, or a
//! foam specimen whose transmitted stress the finite-volume solver computes with the rod as
//! its elastic support), quasi-static curves, and optional changes to the instruments of
//! [`Instruments::seed`]. Blasts shared by several shots run once.
//!
//! Choices a careful experimentalist would make where the seed is silent, stated here:
//! - the DAQ triggers when P2 (the first transducer the shock reaches) exceeds
//!   `trigger_level` (default 20 kPa) over ambient; the record keeps `pretrigger` before it;
//! - a specimen's face is loaded by the pressure the rigid end wall of the tube would see
//!   (the uncoupled load of Sec 3.6, what P1 measures in the lab), and the specimen sits where
//!   the direct shots' rod face sits;
//! - the analytic pulse is the reflected overpressure at the face; the incident shock that P2
//!   sees before the reflected one is the shock whose normal reflection gives the pulse's
//!   peak (Rankine-Hugoniot), decaying with the pulse's shape; behind its reflected front P2
//!   reads the face's pressure at the same time (the gas there is at rest);
//! - the transmitted plateau and the pulse's regime (rectangular, rising, enhanced) are those
//!   of [`crate::analysis::pulse`], on the stress the twin puts on the rod's face.
//!
//! Same scenario, same bytes: the noise is seeded per shot and channel, no clock or path
//! enters a file.

use super::tube::TubeSpec;
use super::BadInput;
use crate::analysis::pulse::{plateau, positive_phase, regime, rise_top, RISE_S};
use crate::physics::fv::Foam;
use crate::physics::gas::ideal_tube::{gas, shock_for_reflected};
use crate::physics::gas::lagrangian::run as run_tube;
use crate::physics::load::Load;
use crate::physics::twin::chain::{Adc, Resonator};
use crate::physics::twin::rng::SplitMix64;
use crate::physics::twin::{acquire, specimen_cells, specimen_on_rod, Histories, Instruments};
use crate::record::{write_record, Channel, ChannelKind, Meta, Record};
use crate::units::{parse_quantity, FREQUENCY, LENGTH, PRESSURE, TEMPERATURE, TIME};
use rayon::prelude::*;
use serde::Deserialize;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// The scenario (TOML): [blasts.NAME], [[shot]], [[quasistatic]], [instruments].
    scenario: PathBuf,
    /// Where the records and truth files go (created if missing).
    out_dir: PathBuf,
    /// Answer in JSON (the index of what was written).
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Scenario {
    #[serde(default)]
    instruments: InstrumentSpec,
    #[serde(default)]
    blasts: BTreeMap<String, BlastSpec>,
    #[serde(default)]
    shot: Vec<ShotSpec>,
    #[serde(default)]
    quasistatic: Vec<QsSpec>,
}

/// Changes to [`Instruments::seed`].
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct InstrumentSpec {
    head_length: Option<String>,
    damping_ratio: Option<f64>,
    cutoff: Option<String>,
    resonance: Option<String>,
    adc_range_v: Option<f64>,
    gauge_noise_v: Option<f64>,
    pressure_noise_v: Option<f64>,
    bending_ratio: Option<f64>,
    gauge_gain: Option<f64>,
    sensitivity_pa_per_v: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BlastSpec {
    tube: Option<TubeSpec>,
    /// A load at the face (`blastlab model --load` syntax, e.g. friedlander:1.2MPa:6ms:1).
    pulse: Option<String>,
    /// Pulse only: the driven gas's pressure and temperature (default 1 bar, 293.15 K) and
    /// when the reflected shock reaches the face.
    ambient: Option<String>,
    temperature: Option<String>,
    arrival: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShotSpec {
    id: String,
    kind: String,
    blast: String,
    #[serde(default = "default_layout")]
    layout: String,
    seed: u64,
    date: Option<String>,
    rod_id: Option<String>,
    material: Option<String>,
    length: Option<String>,
    diameter: Option<String>,
    cells: Option<usize>,
    duration: Option<String>,
    pretrigger: Option<String>,
    trigger_level: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct QsSpec {
    id: String,
    material: String,
    length: String,
    diameter: Option<String>,
    seed: u64,
    #[serde(default = "default_qs_layout")]
    layout: String,
    date: Option<String>,
    max_strain: Option<f64>,
    duration: Option<String>,
    rate: Option<String>,
}

fn default_layout() -> String {
    "h5".into()
}
fn default_qs_layout() -> String {
    "csv".into()
}

fn bad(m: String) -> anyhow::Error {
    BadInput(m).into()
}

/// A blast, run: the overpressures at P1, P2 and on the face over time (s from the
/// diaphragm's opening, or from the pulse's origin).
enum Blast {
    /// Values held over each step of the numerical tube, step k ending at `t_end[k]`.
    Tube {
        t_end: Vec<f64>,
        p1: Vec<f64>,
        p2: Vec<f64>,
        face: Vec<f64>,
    },
    Pulse {
        load: Load,
        t_face: f64,
        t_inc: f64,
        t_ref: f64,
        incident_ratio: f64,
    },
}

impl Blast {
    fn trigger(&self, level: f64) -> Option<f64> {
        match self {
            Blast::Tube { t_end, p2, .. } => {
                let k = p2.iter().position(|&p| p > level)?;
                Some(if k == 0 { 0.0 } else { t_end[k - 1] })
            }
            Blast::Pulse {
                load,
                t_inc,
                incident_ratio,
                ..
            } => (incident_ratio * load.at(0.0) > level).then_some(*t_inc),
        }
    }

    fn end(&self) -> f64 {
        match self {
            Blast::Tube { t_end, .. } => t_end.last().copied().unwrap_or(0.0),
            Blast::Pulse { .. } => f64::INFINITY,
        }
    }

    /// (p1, p2, face) at `n` times `t0 + m h`.
    fn sample(&self, t0: f64, h: f64, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (mut a, mut b, mut c) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        match self {
            Blast::Tube {
                t_end,
                p1,
                p2,
                face,
            } => {
                let mut k = 0;
                for m in 0..n {
                    let t = t0 + m as f64 * h;
                    while k + 1 < t_end.len() && t_end[k] < t {
                        k += 1;
                    }
                    a.push(p1[k]);
                    b.push(p2[k]);
                    c.push(face[k]);
                }
            }
            Blast::Pulse {
                load,
                t_face,
                t_inc,
                t_ref,
                incident_ratio,
            } => {
                for m in 0..n {
                    let t = t0 + m as f64 * h;
                    let f = if t >= *t_face {
                        load.at(t - t_face)
                    } else {
                        0.0
                    };
                    // behind its reflected front P2 reads the face's pressure at the same
                    // time (the gas there is at rest; see calibration::fit)
                    let p2 = if t >= *t_ref {
                        f
                    } else if t >= *t_inc {
                        incident_ratio * load.at(t - t_inc)
                    } else {
                        0.0
                    };
                    a.push(f);
                    b.push(p2);
                    c.push(f);
                }
            }
        }
        (a, b, c)
    }
}

/// A quantity of the scenario at `place` (its default when absent); a bad one names the file,
/// the table and the key.
fn quantity(
    text: &Option<String>,
    default: f64,
    dim: crate::units::Dim,
    place: &str,
    key: &str,
) -> anyhow::Result<f64> {
    match text {
        Some(t) => parse_quantity(t, dim).map_err(|e| bad(format!("{place}: {key}: {e}"))),
        None => Ok(default),
    }
}

fn instruments(spec: &InstrumentSpec, file: &str) -> anyhow::Result<Instruments> {
    let place = format!("{file}: [instruments]");
    let mut inst = Instruments::seed();
    if spec.head_length.is_some() {
        let h = quantity(&spec.head_length, 0.0, LENGTH, &place, "head_length")?;
        let total = inst.rod.length_m();
        if !(h > 0.0 && h < total) {
            return Err(bad(format!(
                "{file}: [instruments] head_length {h} m must lie inside the {total} m rod"
            )));
        }
        inst.rod.segments[0].length_m = h;
        inst.rod.segments[1].length_m = total - h;
    }
    if let Some(z) = spec.damping_ratio {
        inst.rod.damping_ratio = z;
    }
    inst.cutoff_hz = quantity(&spec.cutoff, inst.cutoff_hz, FREQUENCY, &place, "cutoff")?;
    if let Some(r) = &spec.resonance {
        inst.transducers.resonator = Resonator {
            natural_hz: quantity(&Some(r.clone()), 0.0, FREQUENCY, &place, "resonance")?,
            ..inst.transducers.resonator
        };
    }
    let set = |v: Option<f64>, into: &mut f64| {
        if let Some(v) = v {
            *into = v;
        }
    };
    set(spec.adc_range_v, &mut inst.adc_range_v);
    set(spec.gauge_noise_v, &mut inst.gauges.noise_v);
    set(spec.pressure_noise_v, &mut inst.transducers.noise_v);
    set(spec.bending_ratio, &mut inst.gauges.bending_ratio);
    set(spec.gauge_gain, &mut inst.gauges.amplifier_gain);
    if let Some(s) = spec.sensitivity_pa_per_v {
        inst.transducers.sensitivity_pa_per_v = [s, s];
    }
    let positive = [
        ("cutoff", inst.cutoff_hz),
        ("resonance", inst.transducers.resonator.natural_hz),
        ("adc_range_v", inst.adc_range_v),
        ("gauge_gain", inst.gauges.amplifier_gain),
        (
            "sensitivity_pa_per_v",
            inst.transducers.sensitivity_pa_per_v[0],
        ),
    ];
    for (name, v) in positive {
        if !(v > 0.0 && v.is_finite()) {
            return Err(bad(format!(
                "{file}: [instruments] {name} must be positive, got {v}"
            )));
        }
    }
    for (name, v) in [
        ("gauge_noise_v", inst.gauges.noise_v),
        ("pressure_noise_v", inst.transducers.noise_v),
        ("bending_ratio", inst.gauges.bending_ratio),
    ] {
        if !(0.0..1.0).contains(&v) {
            return Err(bad(format!(
                "{file}: [instruments] {name} must be in [0, 1), got {v}"
            )));
        }
    }
    inst.rod
        .check()
        .map_err(|e| bad(format!("{file}: [instruments] {e}")))?;
    Ok(inst)
}

/// Run one blast far enough for the longest record that uses it.
fn run_blast(name: &str, spec: &BlastSpec, window: f64, file: &str) -> anyhow::Result<Blast> {
    let place = format!("{file}: [blasts.{name}]");
    match (&spec.tube, &spec.pulse) {
        (Some(t), None) => {
            let built = t.build().map_err(|e| bad(format!("{place} tube: {e}")))?;
            let end = built.end_m();
            let t_run = 1.25 * built.arrival_s() + window;
            let r = run_tube(&built.tube, t_run, &[end, end - 0.045])
                .map_err(|e| bad(format!("{place}: the tube cannot be run: {e}")))?;
            let amb = built.p1;
            let over = |v: &[f64]| v.iter().map(|p| p - amb).collect::<Vec<f64>>();
            Ok(Blast::Tube {
                p1: over(&r.gauge_pa[0]),
                p2: over(&r.gauge_pa[1]),
                face: over(&r.wall_pa),
                t_end: r.t_s,
            })
        }
        (None, Some(p)) => {
            let load = crate::loadspec::parse(p).map_err(|e| bad(format!("{place} pulse: {e}")))?;
            let p1 = quantity(&spec.ambient, 1e5, PRESSURE, &place, "ambient")?;
            let t1 = quantity(
                &spec.temperature,
                293.15,
                TEMPERATURE,
                &place,
                "temperature",
            )?;
            let t_face = quantity(&spec.arrival, 1e-3, TIME, &place, "arrival")?;
            let air = gas("air").ok_or_else(|| bad("no air in the gas table".into()))?;
            let peak = load.at(0.0);
            let shock = shock_for_reflected(air, p1, t1, peak).ok_or_else(|| {
                bad(format!(
                    "{place}: the pulse must start with a positive overpressure (got {peak} Pa)"
                ))
            })?;
            let a1 = (air.gamma * air.r * t1).sqrt();
            Ok(Blast::Pulse {
                t_inc: t_face - 0.045 / (shock.shock_mach * a1),
                t_ref: t_face + 0.045 / shock.reflected_speed_m_s(air),
                incident_ratio: (shock.p2_pa - p1) / peak,
                load,
                t_face,
            })
        }
        _ => Err(bad(format!(
            "{place}: give either tube = {{...}} or pulse = \"...\""
        ))),
    }
}

fn round_to(v: f64, step: f64) -> f64 {
    (v / step).round() * step
}

/// A record and its truth, made and checked, not yet written.
struct Made {
    record: Record,
    truth: serde_json::Value,
    id: String,
    layout: String,
}

#[allow(clippy::too_many_arguments)]
fn make_shot(
    s: &ShotSpec,
    blast: &Blast,
    inst: &Instruments,
    file: &str,
    scenario_name: &str,
) -> anyhow::Result<Made> {
    let place = format!("{file}: [[shot]] {}", s.id);
    check_name(&s.id, &s.layout, &place)?;
    let fs = inst.sample_rate_hz;
    let os = inst.oversample;
    let h = inst.h();
    let duration = quantity(&s.duration, 16e-3, TIME, &place, "duration")?;
    let pre = quantity(&s.pretrigger, 2e-3, TIME, &place, "pretrigger")?;
    let level = quantity(&s.trigger_level, 20e3, PRESSURE, &place, "trigger_level")?;
    if !(duration > 0.0 && pre >= 0.0 && pre < duration && duration <= 1.0) {
        return Err(bad(format!(
            "{place}: need 0 <= pretrigger < duration <= 1 s (got {pre} s, {duration} s)"
        )));
    }
    let n = (duration * fs).round() as usize;
    let pre_n = (pre * fs).round() as usize;
    let t_trig = blast.trigger(level).ok_or_else(|| {
        bad(format!(
            "{place}: the blast never raises P2 above the trigger level {level} Pa"
        ))
    })?;
    let t0 = t_trig - pre_n as f64 / fs;
    if t0 + n as f64 / fs > blast.end() + 1e-12 {
        return Err(bad(format!(
            "{place}: the record runs past the blast's computed window"
        )));
    }
    let (p1, p2, face) = blast.sample(t0, h, n * os);
    let rod = &inst.rod;
    let face_daq: Vec<f64> = face.iter().step_by(os).copied().collect();
    let applied = positive_phase(&face_daq, 1.0 / fs)
        .ok_or_else(|| bad(format!("{place}: the blast never loads the face")))?;
    let (arr, peak) = (applied.arrival, applied.peak);
    let t_rel = |k: usize| (k as f64 - pre_n as f64) / fs;
    let mut meta = Meta::new();
    meta.set("shot_id", s.id.as_str());
    meta.set("kind", s.kind.as_str());
    meta.set("sample_rate_hz", fs);
    meta.set("trigger_sample", pre_n as i64);
    meta.set(
        "date",
        s.date.as_deref().unwrap_or("2026-11-20T09:00:00+00:00"),
    );
    meta.set("rod_id", s.rod_id.as_deref().unwrap_or("R1"));
    let mut truth = json!({
        "shot_id": s.id, "kind": s.kind,
        "generator": {"blastlab_version": crate::VERSION, "scenario": scenario_name, "seed": s.seed, "blast": s.blast},
        "rod": {
            "factor_pa_per_v": inst.factor_pa_per_v(),
            "ring_period_s": rod.ring_period_s(),
            "gauge_delay_s": rod.gauge_delay_s(),
            "static_gain": rod.static_gain(),
            "segments": rod.segments, "damping_ratio": rod.damping_ratio,
            "e_pa": rod.e_pa, "rho_kg_m3": rod.rho_kg_m3, "gauge_x_m": rod.gauge_x_m,
        },
        "trigger": {"level_pa": level, "blast_time_s": t_trig},
        "applied": {"arrival_s": t_rel(arr), "peak_pa": peak, "impulse_pa_s": applied.impulse, "positive_duration_s": applied.duration},
    });
    let face_stress: Vec<f64> = match s.kind.as_str() {
        "direct" => face,
        "foam" => {
            let mname = s
                .material
                .as_deref()
                .ok_or_else(|| bad(format!("{place}: a foam shot needs material")))?;
            let m = crate::materials::resolve(mname).map_err(|e| bad(format!("{place}: {e}")))?;
            let env = m.envelope.ok_or_else(|| {
                bad(format!(
                    "{place}: material {} has no load envelope for the finite-volume solver",
                    m.name
                ))
            })?;
            let length = quantity(&s.length, f64::NAN, LENGTH, &place, "length")?;
            if s.length.is_none() {
                return Err(bad(format!("{place}: a foam shot needs length")));
            }
            let diameter = quantity(&s.diameter, 44e-3, LENGTH, &place, "diameter")?;
            if !(length > 0.0 && length < 2.0 && diameter > 0.0) {
                return Err(bad(format!(
                    "{place}: length {length} m and diameter {diameter} m must be positive (length under 2 m)"
                )));
            }
            let cells = s.cells.unwrap_or_else(|| specimen_cells(length));
            if !(10..=20000).contains(&cells) {
                return Err(bad(format!("{place}: cells {cells}: 10 to 20000")));
            }
            let foam = Foam::new(env, m.rho_kg_m3).map_err(|e| bad(format!("{place}: {e}")))?;
            let times: Vec<f64> = (0..n).map(|k| k as f64 / fs).collect();
            let problem = specimen_on_rod(
                foam,
                length,
                Some(cells),
                Load::sampled(times, face_daq.clone()),
                rod,
                n as f64 / fs,
            );
            let sol = crate::physics::fv::run(&problem)
                .map_err(|e| bad(format!("{place}: the finite-volume run failed: {e}")))?;
            // the transmitted stress on the analog grid
            let out = sol.transmitted_at(0.0, h, n * os);
            let tr_daq: Vec<f64> = out.iter().step_by(os).copied().collect();
            let tp = positive_phase(&tr_daq, 1.0 / fs).ok_or_else(|| {
                bad(format!("{place}: no stress reaches the rod in the record"))
            })?;
            let ring = (rod.ring_period_s() * fs).round() as usize;
            let plat = plateau(&tr_daq, tp.arrival, ring);
            // the RPPL's critical length for this load (from the face's arrival)
            // (from the top of the reflected shock's rise: the RPPL's load starts with its jump)
            let jump = rise_top(&face_daq, arr, (RISE_S * fs) as usize);
            let from_jump: Vec<f64> = (jump..n).map(|k| (k - jump) as f64 / fs).collect();
            let rppl_load = Load::sampled(from_jump, face_daq[jump..].to_vec());
            let comp = m.rppl.compaction(&rppl_load).ok();
            let applied_impulse_record = face_daq.iter().sum::<f64>() / fs;
            let decim = 4;
            truth["specimen"] = json!({
                "material": m.name, "density_kg_m3": m.rho_kg_m3, "length_m": length,
                "diameter_m": diameter, "cells": cells,
                "sigma_p0_pa": env.sigma_p0(),
            });
            truth["transmitted"] = json!({
                "arrival_s": t_rel(tp.arrival),
                "peak_pa": tp.peak,
                "peak_time_s": t_rel(tp.peak_index),
                "plateau_pa": plat.map(|p| p.level),
                "plateau_window_s": plat.map(|p| [t_rel(p.lo), t_rel(p.hi)]),
                "peak_over_plateau": plat.map(|p| tp.peak / p.level),
                "enhancement": tp.peak / peak,
                "stress_enhanced": tp.peak > peak,
                "regime": regime(tp.peak, plat.map(|p| p.level), peak).as_str(),
                "impulse_pa_s": tr_daq.iter().sum::<f64>() / fs,
                "applied_impulse_pa_s": applied_impulse_record,
                "positive_impulse_pa_s": tp.impulse,
                // the stress the twin put on the rod face, every 4th sample (6.4 us) to 0.1 Pa
                "history": {
                    "t0_s": t_rel(0),
                    "dt_s": decim as f64 / fs,
                    "pa": tr_daq.iter().step_by(decim).map(|v| round_to(*v, 0.1)).collect::<Vec<f64>>(),
                },
            });
            truth["rppl"] = json!({
                "sigma0_pa": m.rppl.sigma0, "eps_d": m.rppl.eps_d,
                "t_c_s": comp.as_ref().map(|c| c.t_c_s),
                "l_cr_m": comp.as_ref().map(|c| c.l_cr_m),
                "length_over_l_cr": comp.as_ref().map(|c| length / c.l_cr_m),
            });
            meta.set("specimen.material", m.name.as_str());
            meta.set("specimen.density_kg_m3", m.rho_kg_m3);
            meta.set("specimen.length_mm", round_to(length * 1e3, 1e-6));
            meta.set("specimen.diameter_mm", round_to(diameter * 1e3, 1e-6));
            out
        }
        k => {
            return Err(bad(format!(
                "{place}: kind {k:?}: expected direct or foam (quasi-static curves are [[quasistatic]])"
            )))
        }
    };
    meta.set("twin.seed", s.seed as i64);
    meta.set("twin.scenario", scenario_name);
    meta.set("twin.blast", s.blast.as_str());
    meta.set(
        "note",
        "computed by blastlab twin (digital twin of the lab), not a measurement",
    );
    let hist = Histories {
        p1_pa: p1,
        p2_pa: p2,
        face_pa: face_stress,
    };
    let acq = acquire(inst, &hist, s.seed).map_err(|e| bad(format!("{place}: {e}")))?;
    let mut channels = Vec::new();
    let mut clipped = serde_json::Map::new();
    for ((name, samples), c) in acq.channels.into_iter().zip(acq.clipped) {
        clipped.insert(name.clone(), json!(c));
        let mut ch = Channel::new(name.as_str(), samples);
        if let Some(k) = ["P1", "P2"].iter().position(|p| *p == name) {
            ch.sensitivity_pa_per_v = Some(inst.transducers.sensitivity_pa_per_v[k]);
        }
        channels.push(ch);
    }
    truth["clipped_samples"] = serde_json::Value::Object(clipped);
    Ok(Made {
        record: Record { meta, channels },
        truth,
        id: s.id.clone(),
        layout: s.layout.clone(),
    })
}

fn check_name(id: &str, layout: &str, place: &str) -> anyhow::Result<()> {
    if !["csv", "h5", "mcap"].contains(&layout) {
        return Err(bad(format!(
            "{place}: layout {layout:?}: expected csv, h5 or mcap"
        )));
    }
    if id.is_empty() || id.contains(['/', '\\']) || id.starts_with('.') {
        return Err(bad(format!("{place}: id {id:?} must be a plain file name")));
    }
    Ok(())
}

impl Made {
    /// Write the record and its truth (each to a temporary, then renamed); the index entry.
    fn write(&self, out_dir: &Path) -> anyhow::Result<serde_json::Value> {
        let (id, layout) = (&self.id, &self.layout);
        let file = format!("{id}.{layout}");
        let truth_path = out_dir.join(format!("{id}.truth.json"));
        let mut truth = self.truth.clone();
        truth["file"] = json!(file);
        write_record(&self.record, &out_dir.join(&file))?;
        crate::report::write_atomic(&truth_path, &(serde_json::to_string_pretty(&truth)? + "\n"))
            .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", truth_path.display()))?;
        Ok(json!({
            "id": id,
            "kind": self.record.meta.get("kind").map(|v| v.to_json()),
            "file": file,
            "truth": format!("{id}.truth.json"),
        }))
    }
}

/// A quasi-static test in 1-D strain (Sec 5.3.1): a crosshead at constant speed to
/// `max_strain` (default 0.6), the load cell and displacement transducer in volts; the
/// foam follows its load envelope (Eq 4.1).
fn make_quasistatic(q: &QsSpec, file: &str, scenario_name: &str) -> anyhow::Result<Made> {
    let place = format!("{file}: [[quasistatic]] {}", q.id);
    check_name(&q.id, &q.layout, &place)?;
    let m = crate::materials::resolve(&q.material).map_err(|e| bad(format!("{place}: {e}")))?;
    let env = m
        .envelope
        .ok_or_else(|| bad(format!("{place}: material {} has no load envelope", m.name)))?;
    let length = quantity(&Some(q.length.clone()), 0.0, LENGTH, &place, "length")?;
    let diameter = quantity(&q.diameter, 44e-3, LENGTH, &place, "diameter")?;
    let duration = quantity(&q.duration, 300.0, TIME, &place, "duration")?;
    let rate = quantity(&q.rate, 10.0, FREQUENCY, &place, "rate")?;
    let max_strain = q.max_strain.unwrap_or(0.6);
    if !(length > 0.0 && diameter > 0.0 && duration > 0.0 && rate > 0.0) {
        return Err(bad(format!(
            "{place}: length, diameter, duration and rate must be positive"
        )));
    }
    if !(max_strain > env.eps_p0 && max_strain < 0.9) {
        return Err(bad(format!(
            "{place}: max_strain {max_strain} must lie between eps_p0 ({}) and 0.9",
            env.eps_p0
        )));
    }
    let n = (duration * rate).round() as usize + 1;
    if n > 1_000_000 {
        return Err(bad(format!("{place}: {n} samples is too many")));
    }
    let area = 0.25 * std::f64::consts::PI * diameter * diameter;
    let strain = |k: usize| max_strain * k as f64 / (n - 1) as f64;
    let peak_force = env.stress(max_strain) * area;
    // the load cell's range a little above the test's peak, 5 V full scale on both
    let n_per_v = (peak_force / 5.0 * 1.25).max(1.0);
    let m_per_v = max_strain * length / 5.0 * 1.25;
    let adc = Adc { range_v: 10.0 };
    let mut rng = SplitMix64::new(q.seed);
    let volts = |x: f64, rng: &mut SplitMix64| {
        let (c, _) = adc.count(x + 0.5e-3 * rng.normal());
        (c as f64 * adc.lsb()) as f32
    };
    let mut load = Vec::with_capacity(n);
    let mut disp = Vec::with_capacity(n);
    for k in 0..n {
        let e = strain(k);
        load.push(volts(env.stress(e) * area / n_per_v, &mut rng));
        disp.push(volts(e * length / m_per_v, &mut rng));
    }
    let mut meta = Meta::new();
    meta.set("shot_id", q.id.as_str());
    meta.set("kind", "quasistatic");
    meta.set("sample_rate_hz", rate);
    meta.set(
        "date",
        q.date.as_deref().unwrap_or("2026-11-18T14:00:00+00:00"),
    );
    meta.set("specimen.material", m.name.as_str());
    meta.set("specimen.density_kg_m3", m.rho_kg_m3);
    meta.set("specimen.length_mm", round_to(length * 1e3, 1e-6));
    meta.set("specimen.diameter_mm", round_to(diameter * 1e3, 1e-6));
    meta.set("twin.seed", q.seed as i64);
    meta.set("twin.scenario", scenario_name);
    meta.set(
        "note",
        "computed by blastlab twin (digital twin of the lab), not a measurement",
    );
    let mut lc = Channel::new("LOAD", load);
    lc.kind = ChannelKind::Other;
    lc.extra.set("sensitivity_n_per_v", n_per_v);
    lc.extra.set("label", "load cell");
    let mut dc = Channel::new("DISP", disp);
    dc.kind = ChannelKind::Other;
    dc.extra.set("sensitivity_m_per_v", m_per_v);
    dc.extra.set("label", "crosshead displacement");
    let truth = json!({
        "shot_id": q.id, "kind": "quasistatic",
        "generator": {"blastlab_version": crate::VERSION, "scenario": scenario_name, "seed": q.seed},
        "specimen": {"material": m.name, "length_m": length, "diameter_m": diameter, "area_m2": area},
        "envelope": {"e_pa": env.e_pa, "a": env.a, "alpha": env.alpha, "eps_p0": env.eps_p0, "sigma_p0_pa": env.sigma_p0()},
        "max_strain": max_strain,
        "sensitivity_n_per_v": n_per_v, "sensitivity_m_per_v": m_per_v,
    });
    Ok(Made {
        record: Record {
            meta,
            channels: vec![lc, dc],
        },
        truth,
        id: q.id.clone(),
        layout: q.layout.clone(),
    })
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let file = a.scenario.display().to_string();
    let text = std::fs::read_to_string(&a.scenario)
        .map_err(|e| bad(format!("{file}: cannot read: {e}")))?;
    let sc: Scenario = toml::from_str(&text).map_err(|e| bad(format!("{file}: {e}")))?;
    if sc.shot.is_empty() && sc.quasistatic.is_empty() {
        return Err(bad(format!(
            "{file}: no [[shot]] or [[quasistatic]] tables: nothing to make"
        )));
    }
    let mut ids = std::collections::BTreeSet::new();
    for id in sc
        .shot
        .iter()
        .map(|s| &s.id)
        .chain(sc.quasistatic.iter().map(|q| &q.id))
    {
        if !ids.insert(id) {
            return Err(bad(format!("{file}: id {id:?} is used twice")));
        }
    }
    for s in &sc.shot {
        if !sc.blasts.contains_key(&s.blast) {
            return Err(bad(format!(
                "{file}: [[shot]] {}: no [blasts.{}] (known: {})",
                s.id,
                s.blast,
                sc.blasts.keys().cloned().collect::<Vec<_>>().join(", ")
            )));
        }
    }
    let inst = instruments(&sc.instruments, &file)?;
    let scenario_name = a
        .scenario
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    // each blast used runs once, long enough for its longest record
    let mut window: BTreeMap<&str, f64> = BTreeMap::new();
    for s in &sc.shot {
        let place = format!("{file}: [[shot]] {}", s.id);
        let d = quantity(&s.duration, 16e-3, TIME, &place, "duration")?;
        let e = window.entry(s.blast.as_str()).or_insert(0.0);
        *e = e.max(d);
    }
    let blasts: BTreeMap<&str, Blast> = window
        .par_iter()
        .map(|(name, w)| run_blast(name, &sc.blasts[*name], *w + 1e-3, &file).map(|b| (*name, b)))
        .collect::<anyhow::Result<_>>()?;
    // everything is made before anything is written: a bad shot leaves no partial campaign
    let made: Vec<Made> = sc
        .shot
        .par_iter()
        .map(|s| make_shot(s, &blasts[s.blast.as_str()], &inst, &file, &scenario_name))
        .chain(
            sc.quasistatic
                .par_iter()
                .map(|q| make_quasistatic(q, &file, &scenario_name)),
        )
        .collect::<anyhow::Result<_>>()?;
    std::fs::create_dir_all(&a.out_dir)
        .map_err(|e| bad(format!("{}: cannot create: {e}", a.out_dir.display())))?;
    let entries: Vec<serde_json::Value> = made
        .par_iter()
        .map(|m| m.write(&a.out_dir))
        .collect::<anyhow::Result<_>>()?;
    let index = json!({
        "scenario": scenario_name,
        "blastlab_version": crate::VERSION,
        "records": entries,
    });
    let index_path = a.out_dir.join("index.json");
    crate::report::write_atomic(&index_path, &(serde_json::to_string_pretty(&index)? + "\n"))
        .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", index_path.display()))?;
    if a.json {
        return super::print_json(&index);
    }
    for e in &entries {
        println!(
            "wrote {} and {}",
            a.out_dir.join(e["file"].as_str().unwrap_or("")).display(),
            e["truth"].as_str().unwrap_or("")
        );
    }
    println!("index: {}", index_path.display());
    Ok(())
}
