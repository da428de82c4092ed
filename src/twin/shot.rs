//! One shot or quasi-static test of a scenario, made in memory with its truth.

use super::blast::Blast;
use super::truth::{
    AppliedTruth, Generator, History, RodTruth, RpplTruth, SpecimenTruth, TransmittedTruth,
    TriggerTruth, Truth,
};
use super::{input, quantity, QsSpec, ScenarioError, ShotSpec};
use crate::analysis::pulse::{load_after_rise, positive_phase, transmitted_pulse, PositivePhase};
use crate::numerics::rng::SplitMix64;
use crate::physics::load::Load;
use crate::physics::rod::{specimen_cells, specimen_on_rod};
use crate::record::specimen_keys as key;
use crate::record::{write_record, Channel, ChannelKind, Meta, MetaValue, Record};
use crate::twin::chain::Adc;
use crate::twin::faults::Fault;
use crate::twin::instruments::{acquire, Histories, Instruments};
use crate::units::{FREQUENCY, LENGTH, PRESSURE, TIME};
use serde_json::json;
use std::collections::BTreeMap;
use std::path::Path;

fn round_to(v: f64, step: f64) -> f64 {
    (v / step).round() * step
}

/// A record and its truth, made and checked, not yet written.
pub(super) struct Made {
    record: Record,
    truth: serde_json::Value,
    id: String,
    layout: String,
}

/// The specimens' runs of a scenario, shared by its shots: shots that differ only in their
/// seed, date, id and layout (the same blast, specimen, record span and faults) put the same
/// stress on the rod, so their finite-volume run is made once (the first shot to need it
/// runs it while the others wait). The run holds its specimen's lock: it must not hand work
/// to rayon (a stolen shot of the same specimen would wait on it); the finite volumes are
/// serial.
#[derive(Default)]
pub(super) struct SpecimenRuns(
    std::sync::Mutex<BTreeMap<String, std::sync::Arc<std::sync::Mutex<Option<FoamShot>>>>>,
);

impl SpecimenRuns {
    /// What decides a shot's specimen run.
    fn key(s: &ShotSpec) -> String {
        format!(
            "{}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}",
            s.blast,
            s.material,
            s.length,
            s.diameter,
            s.cells,
            s.duration,
            s.pretrigger,
            s.trigger_level,
            s.faults
        )
    }

    fn get_or_run(
        &self,
        s: &ShotSpec,
        run: impl FnOnce() -> Result<FoamShot, ScenarioError>,
    ) -> Result<FoamShot, ScenarioError> {
        let cell = {
            let mut map = self.0.lock().unwrap_or_else(|e| e.into_inner());
            map.entry(Self::key(s)).or_default().clone()
        };
        let mut slot = cell.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(f) = slot.as_ref() {
            return Ok(f.clone());
        }
        let f = run()?;
        *slot = Some(f.clone());
        Ok(f)
    }
}

pub(super) fn make_shot(
    s: &ShotSpec,
    blast: &Blast,
    inst: &Instruments,
    file: &str,
    scenario_name: &str,
    (limits, runs): (&crate::physics::work::Limits, &SpecimenRuns),
) -> Result<Made, ScenarioError> {
    let place = format!("{file}: [[shot]] {}", s.id);
    check_name(&s.id, &s.layout, &place)?;
    let faults: Vec<Fault> = s
        .faults
        .iter()
        .map(|f| {
            Fault::parse(f).map_err(|source| ScenarioError::Fault {
                place: place.clone(),
                source,
            })
        })
        .collect::<Result<_, _>>()?;
    // a fault that changes the DAQ: its rate (the analog side stays near 10 MHz)
    let mut inst = inst.clone();
    for f in &faults {
        if let Fault::Rate(r) = f {
            inst.oversample = ((10e6 / r).round() as usize).max(1);
            inst.sample_rate_hz = *r;
        }
    }
    let inst = &inst;
    let fs = inst.sample_rate_hz;
    let os = inst.oversample;
    let h = inst.h();
    let Timing {
        n,
        pre_n,
        level,
        t_trig,
        t0,
    } = timing(s, blast, fs, &faults, &place)?;
    let (p1, p2, face) = blast.sample(t0, h, n * os);
    let face_daq: Vec<f64> = face.iter().step_by(os).copied().collect();
    let applied = positive_phase(&face_daq, 1.0 / fs)
        .ok_or_else(|| input(&place, "the blast never loads the face"))?;
    let clock = Clock {
        fs,
        os,
        h,
        n,
        pre_n,
    };
    let t_rel = |k: usize| clock.t_rel(k);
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
    let mut truth = shot_truth(
        s,
        scenario_name,
        inst,
        (level, t_trig),
        &applied,
        t_rel(applied.arrival),
    );
    let face_stress: Vec<f64> = match s.kind.as_str() {
        "direct" => face,
        "foam" => {
            let foam = runs.get_or_run(s, || {
                foam_shot(s, &place, inst, &clock, &face_daq, &applied, limits)
            })?;
            meta.set(key::MATERIAL, foam.specimen.material.as_str());
            meta.set(key::DENSITY_KG_M3, foam.specimen.density_kg_m3);
            meta.set(key::LENGTH_MM, round_to(foam.specimen.length_m * 1e3, 1e-6));
            meta.set(
                key::DIAMETER_MM,
                round_to(foam.specimen.diameter_m * 1e3, 1e-6),
            );
            truth.specimen = Some(foam.specimen);
            truth.transmitted = Some(foam.transmitted);
            truth.rppl = Some(foam.rppl);
            foam.stress
        }
        k => {
            return Err(input(
                &place,
                format!(
                    "kind {k:?}: expected direct or foam (quasi-static curves are [[quasistatic]])"
                ),
            ))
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
    truth.faults = s.faults.clone();
    // the instruments as they were on this shot (the record states the nominal ones)
    let (actual, errors) = inst.drawn(s.seed);
    truth.instrument_errors = errors.into_iter().collect();
    let (channels, clipped) =
        digitise((inst, &actual), &hist, &faults, (fs, pre_n), s.seed, &place)?;
    truth.clipped_samples = clipped;
    let truth = serde_json::to_value(&truth).map_err(|e| input(&place, e.to_string()))?;
    Ok(Made {
        record: Record { meta, channels },
        truth,
        id: s.id.clone(),
        layout: s.layout.clone(),
    })
}

/// The truth every shot has (the generator, the rod, the trigger, the applied pulse), before
/// its specimen's, its channels' clipping and its faults.
fn shot_truth(
    s: &ShotSpec,
    scenario_name: &str,
    inst: &Instruments,
    (level, t_trig): (f64, f64),
    applied: &PositivePhase,
    arrival_s: f64,
) -> Truth {
    let rod = &inst.rod;
    Truth {
        shot_id: s.id.clone(),
        kind: s.kind.clone(),
        generator: Generator {
            blastlab_version: crate::VERSION.to_string(),
            scenario: scenario_name.to_string(),
            seed: s.seed,
            blast: s.blast.clone(),
        },
        rod: RodTruth {
            factor_pa_per_v: inst.factor_pa_per_v(),
            ring_period_s: rod.ring_period_s(),
            gauge_delay_s: rod.gauge_delay_s(),
            static_gain: rod.static_gain(),
            segments: rod.segments.clone(),
            damping_ratio: rod.damping_ratio,
            e_pa: rod.e_pa,
            rho_kg_m3: rod.rho_kg_m3,
            gauge_x_m: rod.gauge_x_m,
        },
        trigger: TriggerTruth {
            level_pa: level,
            blast_time_s: t_trig,
        },
        applied: AppliedTruth {
            arrival_s,
            peak_pa: applied.peak,
            impulse_pa_s: applied.impulse,
            positive_duration_s: applied.duration,
        },
        specimen: None,
        transmitted: None,
        rppl: None,
        clipped_samples: serde_json::Map::new(),
        file: None,
        faults: Vec::new(),
        instrument_errors: Default::default(),
    }
}

/// When the shot's record runs on the blast's clock: its samples, the trigger's sample and
/// level, the blast's time at the trigger and at the record's first sample; the DAQ's
/// pretrigger and trigger faults applied.
fn timing(
    s: &ShotSpec,
    blast: &Blast,
    fs: f64,
    faults: &[Fault],
    place: &str,
) -> Result<Timing, ScenarioError> {
    let duration = quantity(&s.duration, 16e-3, TIME, place, "duration")?;
    let mut pre = quantity(&s.pretrigger, 2e-3, TIME, place, "pretrigger")?;
    let mut on_p1 = false;
    let mut offset = 0.0;
    for f in faults {
        match f {
            Fault::Pretrigger(t) => pre = *t,
            Fault::TriggerOn(c) => on_p1 = c == "P1",
            Fault::TriggerOffset(t) => offset += t,
            _ => {}
        }
    }
    let level = quantity(&s.trigger_level, 20e3, PRESSURE, place, "trigger_level")?;
    if !(duration > 0.0 && pre >= 0.0 && pre < duration && duration <= 1.0) {
        return Err(input(
            place,
            format!("need 0 <= pretrigger < duration <= 1 s (got {pre} s, {duration} s)"),
        ));
    }
    let n = (duration * fs).round() as usize;
    let pre_n = (pre * fs).round() as usize;
    let t_trig = blast.trigger_on(level, on_p1).ok_or_else(|| {
        input(
            place,
            format!(
                "the blast never raises {} above the trigger level {level} Pa",
                if on_p1 { "P1" } else { "P2" }
            ),
        )
    })? + offset;
    let t0 = t_trig - pre_n as f64 / fs;
    if t0 + n as f64 / fs > blast.end() + 1e-12 {
        return Err(input(
            place,
            "the record runs past the blast's computed window",
        ));
    }
    Ok(Timing {
        n,
        pre_n,
        level,
        t_trig,
        t0,
    })
}

/// A shot's record on the blast's clock ([`timing`]).
struct Timing {
    n: usize,
    pre_n: usize,
    level: f64,
    t_trig: f64,
    t0: f64,
}

/// The histories through the instruments as they were (`actual`) and the DAQ (their noise,
/// the ADC's range), the scenario's channel faults applied; the channels, stating the
/// nominal instruments' sensitivities and uncertainties, and each one's clipped samples.
fn digitise(
    (inst, actual): (&Instruments, &Instruments),
    hist: &Histories,
    faults: &[Fault],
    (fs, pre_n): (f64, usize),
    seed: u64,
    place: &str,
) -> Result<(Vec<Channel>, serde_json::Map<String, serde_json::Value>), ScenarioError> {
    let acq = acquire(actual, hist, seed).map_err(|source| ScenarioError::Instruments {
        place: place.to_string(),
        source,
    })?;
    let mut acquired = acq.channels;
    super::faults::apply(
        &mut acquired,
        faults,
        fs,
        pre_n,
        |c| {
            if c.starts_with('P') {
                inst.transducers.noise_v
            } else {
                inst.gauges.noise_v
            }
        },
        inst.adc_range_v,
        seed,
    );
    let mut channels = Vec::new();
    let mut clipped = serde_json::Map::new();
    for ((name, samples), c) in acquired.into_iter().zip(acq.clipped) {
        clipped.insert(name.clone(), json!(c));
        let mut ch = Channel::new(name.as_str(), samples);
        if let Some(k) = ["P1", "P2"].iter().position(|p| *p == name) {
            ch.sensitivity_pa_per_v = Some(inst.transducers.sensitivity_pa_per_v[k]);
            if let Some(u) = inst.stated.sensitivity_u_rel {
                ch.extra.set(
                    crate::reduce::uncertainty::SENSITIVITY_U,
                    MetaValue::Float(u),
                );
            }
        } else if let Some(u) = inst.stated.gauge_u_rel {
            ch.extra.set(
                crate::reduce::uncertainty::SENSITIVITY_U,
                MetaValue::Float(u),
            );
        }
        channels.push(ch);
    }
    Ok((channels, clipped))
}

/// The DAQ's clock of a shot: its rate, the oversampling of the analog side and its step,
/// the samples and where the trigger falls.
struct Clock {
    fs: f64,
    os: usize,
    h: f64,
    n: usize,
    pre_n: usize,
}

impl Clock {
    /// Seconds from the trigger of sample `k`.
    fn t_rel(&self, k: usize) -> f64 {
        (k as f64 - self.pre_n as f64) / self.fs
    }
}

/// A foam shot's specimen run: the stress it puts on the rod face (on the analog grid) and
/// the truth of its specimen, its transmitted pulse and the RPPL's critical length.
#[derive(Clone)]
struct FoamShot {
    stress: Vec<f64>,
    specimen: SpecimenTruth,
    transmitted: TransmittedTruth,
    rppl: RpplTruth,
}

/// The specimen of foam shot `s` on the rod under the face's load `face_daq` (at the DAQ's
/// rate, its positive phase `applied`), run by the finite volumes within `limits`.
fn foam_shot(
    s: &ShotSpec,
    place: &str,
    inst: &Instruments,
    clock: &Clock,
    face_daq: &[f64],
    applied: &PositivePhase,
    limits: &crate::physics::work::Limits,
) -> Result<FoamShot, ScenarioError> {
    let Clock { fs, os, h, n, .. } = *clock;
    let t_rel = |k: usize| clock.t_rel(k);
    let (arr, peak) = (applied.arrival, applied.peak);
    let rod = &inst.rod;
    let ring_period = rod.ring_period_s();
    let Specimen {
        material: m,
        length,
        diameter,
        cells,
        foam,
    } = specimen(s, place)?;
    let times: Vec<f64> = (0..n).map(|k| k as f64 / fs).collect();
    let problem = specimen_on_rod(
        foam,
        length,
        Some(cells),
        Load::sampled(times, face_daq.to_vec()),
        rod,
        n as f64 / fs,
    );
    let sol =
        crate::physics::fv::run_within(&problem, limits).map_err(|source| ScenarioError::Fv {
            place: place.to_string(),
            source,
        })?;
    // the transmitted stress on the analog grid
    let out = sol.transmitted_at(0.0, h, n * os);
    let tr_daq: Vec<f64> = out.iter().step_by(os).copied().collect();
    let ring = (ring_period * fs).round() as usize;
    let pulse = transmitted_pulse(&tr_daq, 0, 1.0 / fs, ring, peak)
        .ok_or_else(|| input(place, "no stress reaches the rod in the record"))?;
    let tp = pulse.phase;
    let plat = pulse.plateau.ok();
    // the RPPL's critical length for this load, from the top of the reflected shock's
    // rise (the RPPL's load starts with its jump)
    let (_, rppl_load) = load_after_rise(face_daq, arr, 1.0 / fs);
    let comp = m.rppl.compaction(&rppl_load).ok();
    let applied_impulse_record = face_daq.iter().sum::<f64>() / fs;
    let decim = 4;
    let specimen = SpecimenTruth {
        material: m.name.clone(),
        density_kg_m3: m.rho_kg_m3,
        length_m: length,
        diameter_m: diameter,
        cells,
        sigma_p0_pa: foam.sigma_p0(),
    };
    let transmitted = TransmittedTruth {
        arrival_s: t_rel(tp.arrival),
        peak_pa: tp.peak,
        peak_time_s: t_rel(tp.peak_index),
        plateau_pa: plat.map(|p| p.level),
        plateau_window_s: plat.map(|p| [t_rel(p.lo), t_rel(p.hi)]),
        plateau_start_s: plat.map(|p| t_rel(p.start)),
        plateau_duration_s: plat.map(|p| (p.hi - p.start) as f64 / fs),
        peak_over_plateau: plat.map(|p| tp.peak / p.level),
        enhancement_ratio: pulse.enhancement_ratio,
        enhanced: pulse.enhanced,
        above_applied: tp.peak > peak,
        peak_over_applied: tp.peak / peak,
        regime: pulse.regime.as_str().to_string(),
        impulse_pa_s: tr_daq.iter().sum::<f64>() / fs,
        applied_impulse_pa_s: applied_impulse_record,
        positive_impulse_pa_s: tp.impulse,
        // the stress the twin put on the rod face, every 4th sample (6.4 us) to 0.1 Pa
        history: History {
            t0_s: t_rel(0),
            dt_s: decim as f64 / fs,
            pa: tr_daq
                .iter()
                .step_by(decim)
                .map(|v| round_to(*v, 0.1))
                .collect(),
        },
    };
    let rppl = RpplTruth {
        sigma0_pa: m.rppl.sigma0,
        eps_d: m.rppl.eps_d,
        t_c_s: comp.as_ref().map(|c| c.t_c_s),
        l_cr_m: comp.as_ref().map(|c| c.l_cr_m),
        length_over_l_cr: comp.as_ref().map(|c| length / c.l_cr_m),
    };
    Ok(FoamShot {
        stress: out,
        specimen,
        transmitted,
        rppl,
    })
}

/// The specimen a foam shot names.
struct Specimen {
    material: crate::physics::material::Material,
    /// m
    length: f64,
    /// m
    diameter: f64,
    /// The finite volumes' cells.
    cells: usize,
    /// The material as the finite volumes' foam (it must have their load envelope).
    foam: crate::physics::fv::Foam,
}

/// The specimen a foam shot names: its material (which must have the finite volumes' load
/// envelope), length and diameter, and the cells it is run with.
fn specimen(s: &ShotSpec, place: &str) -> Result<Specimen, ScenarioError> {
    let mname = s
        .material
        .as_deref()
        .ok_or_else(|| input(place, "a foam shot needs material"))?;
    let m = crate::lab::materials::resolve(mname).map_err(|source| ScenarioError::Material {
        place: place.to_string(),
        source,
    })?;
    if s.length.is_none() {
        return Err(input(place, "a foam shot needs length"));
    }
    let length = quantity(&s.length, 0.0, LENGTH, place, "length")?;
    let diameter = quantity(&s.diameter, 44e-3, LENGTH, place, "diameter")?;
    if !(length > 0.0 && length < 2.0 && diameter > 0.0) {
        return Err(input(
            place,
            format!(
                "length {length} m and diameter {diameter} m must be positive (length under 2 m)"
            ),
        ));
    }
    let cells = s.cells.unwrap_or_else(|| specimen_cells(length));
    if !(10..=20000).contains(&cells) {
        return Err(input(place, format!("cells {cells}: 10 to 20000")));
    }
    let foam = m.fv_foam().map_err(|source| ScenarioError::Foam {
        place: place.to_string(),
        material: m.name.clone(),
        source,
    })?;
    Ok(Specimen {
        material: m,
        length,
        diameter,
        cells,
        foam,
    })
}

pub(super) fn check_name(id: &str, layout: &str, place: &str) -> Result<(), ScenarioError> {
    if !["csv", "h5", "mcap"].contains(&layout) {
        return Err(input(
            place,
            format!("layout {layout:?}: expected csv, h5 or mcap"),
        ));
    }
    if id.is_empty() || id.contains(['/', '\\']) || id.starts_with('.') {
        return Err(input(place, format!("id {id:?} must be a plain file name")));
    }
    Ok(())
}

impl Made {
    pub(super) fn new(record: Record, truth: serde_json::Value, id: &str, layout: &str) -> Made {
        Made {
            record,
            truth,
            id: id.to_string(),
            layout: layout.to_string(),
        }
    }

    /// Write the record and its truth (each to a temporary, then renamed); the index entry.
    pub(super) fn write(&self, out_dir: &Path) -> Result<serde_json::Value, ScenarioError> {
        let (id, layout) = (&self.id, &self.layout);
        let file = format!("{id}.{layout}");
        let truth_path = out_dir.join(format!("{id}.truth.json"));
        let mut truth = self.truth.clone();
        truth["file"] = json!(file);
        write_record(&self.record, &out_dir.join(&file))?;
        let werr = |source: crate::error::Cause| ScenarioError::Write {
            path: truth_path.clone(),
            source,
        };
        let text = serde_json::to_string_pretty(&truth).map_err(|e| werr(e.into()))? + "\n";
        crate::io::write_atomic(&truth_path, &text).map_err(|e| werr(e.into()))?;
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
pub(super) fn make_quasistatic(
    q: &QsSpec,
    file: &str,
    scenario_name: &str,
) -> Result<Made, ScenarioError> {
    let place = format!("{file}: [[quasistatic]] {}", q.id);
    check_name(&q.id, &q.layout, &place)?;
    let m =
        crate::lab::materials::resolve(&q.material).map_err(|source| ScenarioError::Material {
            place: place.clone(),
            source,
        })?;
    let env = m
        .envelope
        .ok_or_else(|| input(&place, format!("material {} has no load envelope", m.name)))?;
    let length = quantity(&Some(q.length.clone()), 0.0, LENGTH, &place, "length")?;
    let diameter = quantity(&q.diameter, 44e-3, LENGTH, &place, "diameter")?;
    let duration = quantity(&q.duration, 300.0, TIME, &place, "duration")?;
    let rate = quantity(&q.rate, 10.0, FREQUENCY, &place, "rate")?;
    let max_strain = q.max_strain.unwrap_or(0.6);
    if !(length > 0.0 && diameter > 0.0 && duration > 0.0 && rate > 0.0) {
        return Err(input(
            &place,
            "length, diameter, duration and rate must be positive",
        ));
    }
    if !(max_strain > env.eps_p0 && max_strain < 0.9) {
        return Err(input(
            &place,
            format!(
                "max_strain {max_strain} must lie between eps_p0 ({}) and 0.9",
                env.eps_p0
            ),
        ));
    }
    let n = (duration * rate).round() as usize + 1;
    if n > 1_000_000 {
        return Err(input(&place, format!("{n} samples is too many")));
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
    meta.set(key::MATERIAL, m.name.as_str());
    meta.set(key::DENSITY_KG_M3, m.rho_kg_m3);
    meta.set(key::LENGTH_MM, round_to(length * 1e3, 1e-6));
    meta.set(key::DIAMETER_MM, round_to(diameter * 1e3, 1e-6));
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
