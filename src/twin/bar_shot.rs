//! The twin's split-Hopkinson bar shot (issue 50): a striker on the incident bar, the foam
//! specimen by the finite volumes between the two bars, the gauges with their bridges and
//! noise, so that a bar test has a truth that shares nothing with `shpb`'s wave relations.
//!
//! - The striker, of the incident bar's material and section, hits at `striker_speed`: the
//!   incident wave is `eps_i = v / (2 c0)` for `2 L_striker / c0`, its two ends smoothed by a
//!   raised cosine of `rise_s` (a pulse shaper's, or an impact not quite flat).
//! - The specimen: [`crate::physics::fv`] with the incident bar as its loaded face
//!   ([`Drive::Bar`]: `sigma = (A_b / A_s)(2 sigma_i - rho c v)`) and the transmitted bar as
//!   its distal end (an elastic substrate of `rho c A_b / A_s`): the foam's own inertia,
//!   compaction fronts and unloading are in the shot.
//! - The gauges: the incident gauge sees the incident wave and, `2 x_i / c0` later, the
//!   reflected one, `(F1 / (E A) - eps_i)`; the transmitted gauge sees `F2 / (E A)`
//!   `x_i / c_i + x_t / c_t` after the incident foot, and its reflection from the free end
//!   (inverted) `2 x_f / c_t` after that. Volts through the bars' bridges (or strain when a
//!   bar gives none), with Gaussian noise of `noise_v`.
//!
//! The truth is the finite volumes' own faces: their stresses and velocities, and the
//! specimen's mean strain `integral (v1 - v2) / L0`.

use crate::lab::bars::BarPair;
use crate::physics::bar::kolsky::Specimen;
use crate::physics::fv::{Distal, Drive, Foam, Limiter, Problem, Scheme};
use crate::physics::load::Load;
use crate::record::{Channel, Meta, Record};

/// A bar shot to make.
#[derive(Debug, Clone)]
pub struct BarShotScenario {
    pub shot_id: String,
    pub bar: BarPair,
    pub specimen: Specimen,
    pub foam: Foam,
    pub striker_speed_m_s: f64,
    pub striker_length_m: f64,
    pub rise_s: f64,
    pub noise_v: f64,
    pub rate_hz: f64,
    pub cells: usize,
    pub seed: u64,
}

/// What the shot's specimen went through, on the face's clock (t = 0: the incident wave
/// reaches the specimen).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BarShotTruth {
    pub t_s: Vec<f64>,
    /// The stress on the front (incident) and back (transmitted) faces (Pa).
    pub front_pa: Vec<f64>,
    pub back_pa: Vec<f64>,
    pub front_v_m_s: Vec<f64>,
    pub back_v_m_s: Vec<f64>,
    /// `integral (v1 - v2) dt / L0`.
    pub strain: Vec<f64>,
    /// The incident wave's strain in the bar.
    pub incident_strain: f64,
    /// Where the incident foot reaches the incident gauge (s, record time).
    pub incident_foot_s: f64,
}

/// Why a bar shot cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum BarShotError {
    #[error("the finite-volume specimen: {0}")]
    Fv(#[from] crate::physics::fv::FvError),
    #[error("{what} must be {expected} (got {got})")]
    Setting {
        what: &'static str,
        expected: &'static str,
        got: String,
    },
}

impl crate::error::Blame for BarShotError {
    fn is_bad_input(&self) -> bool {
        match self {
            BarShotError::Fv(e) => crate::error::Blame::is_bad_input(e),
            BarShotError::Setting { .. } => true,
        }
    }
}

/// The incident wave's strain at time `t` from its foot: `amp` for `duration`, its ends
/// raised cosines of `rise`.
fn incident(t: f64, amp: f64, duration: f64, rise: f64) -> f64 {
    let edge = |x: f64| {
        if x <= 0.0 {
            0.0
        } else if x >= rise {
            1.0
        } else {
            0.5 - 0.5 * (std::f64::consts::PI * x / rise).cos()
        }
    };
    amp * edge(t).min(edge(duration + rise - t))
}

/// `x(t)` on the grid `ts` (increasing), by linear interpolation, 0 before, last after.
fn sample(ts: &[f64], x: &[f64], t: f64) -> f64 {
    if ts.is_empty() || t < ts[0] {
        return 0.0;
    }
    let i = ts.partition_point(|&s| s <= t);
    if i >= ts.len() {
        return *x.last().unwrap_or(&0.0);
    }
    let (t0, t1) = (ts[i - 1], ts[i]);
    x[i - 1] + (x[i] - x[i - 1]) * (t - t0) / (t1 - t0)
}

/// The most samples a bar shot's record may hold a channel.
const MAX_SAMPLES: f64 = 1e7;

/// Make the shot: its record and its truth ([`bar_shot_within`] the default limits).
pub fn bar_shot(s: &BarShotScenario) -> Result<(Record, BarShotTruth), BarShotError> {
    bar_shot_within(s, &crate::physics::work::Limits::default())
}

/// [`bar_shot`], the specimen's run admitted within `limits` before it starts.
pub fn bar_shot_within(
    s: &BarShotScenario,
    limits: &crate::physics::work::Limits,
) -> Result<(Record, BarShotTruth), BarShotError> {
    let positive = |what: &'static str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(BarShotError::Setting {
                what,
                expected: "finite and positive",
                got: format!("{v}"),
            })
        }
    };
    positive("the striker's speed", s.striker_speed_m_s)?;
    positive("the striker's length", s.striker_length_m)?;
    positive("the sample rate", s.rate_hz)?;
    positive("the specimen's length", s.specimen.length_m)?;
    positive("the specimen's diameter", s.specimen.diameter_m)?;
    let (bi, bt) = (&s.bar.incident, &s.bar.transmitted);
    let (ci, ct) = (bi.bar.wave_speed(), bt.bar.wave_speed());
    let a_s = s.specimen.area();
    let (ri, rt) = (bi.bar.area() / a_s, bt.bar.area() / a_s);
    let amp = s.striker_speed_m_s / (2.0 * ci);
    let duration = 2.0 * s.striker_length_m / ci;
    let rise = s.rise_s.max(0.0);
    // the record: from 200 us before the incident foot to past the reflection's end,
    // bounded before the specimen's run is made
    let pre = 200e-6;
    let span = pre + 2.0 * bi.gauge_to_specimen_m / ci + 1.4 * (duration + rise) + 50e-6;
    let samples = span * s.rate_hz;
    if !samples.is_finite() || samples > MAX_SAMPLES {
        return Err(BarShotError::Setting {
            what: "the record's samples (its span times the sample rate)",
            expected: "at most 1e7",
            got: format!("{samples:.2e} over {span:.2e} s at {:.3e} Hz", s.rate_hz),
        });
    }
    let n = samples.ceil() as usize;
    // the specimen's run: the incident wave's stress in the bar, finely sampled
    let t_end = duration + rise + 0.3 * duration;
    let m = 4000;
    let tl: Vec<f64> = (0..=m).map(|k| t_end * k as f64 / m as f64).collect();
    let pl: Vec<f64> = tl
        .iter()
        .map(|&t| bi.bar.e_pa * incident(t, amp, duration, rise))
        .collect();
    let problem = Problem {
        foam: s.foam,
        length_m: s.specimen.length_m,
        cells: s.cells,
        cfl: 0.6,
        scheme: Scheme::Waf(Limiter::VanLeer),
        drive: Drive::Bar {
            incident: Load::sampled(tl, pl),
            rho_c: bi.bar.rho_kg_m3 * ci,
            area_ratio: ri,
        },
        distal: Distal::Elastic {
            rho: bt.bar.rho_kg_m3 * rt,
            c: ct,
        },
        initial_stress: 0.0,
        t_end,
        profile_times: Vec::new(),
        xt_rows: 0,
    };
    let sol = crate::physics::fv::run_within(&problem, limits)?;
    let back_v: Vec<f64> = sol
        .transmitted_pa
        .iter()
        .map(|sg| sg / (bt.bar.rho_kg_m3 * rt * ct))
        .collect();
    let mut strain = vec![0.0; sol.t_s.len()];
    for k in 1..sol.t_s.len() {
        let r = |j: usize| (sol.face_v_m_s[j] - back_v[j]) / s.specimen.length_m;
        strain[k] = strain[k - 1] + 0.5 * (r(k) + r(k - 1)) * (sol.t_s[k] - sol.t_s[k - 1]);
    }
    // the gauges
    let (xi, xt) = (bi.gauge_to_specimen_m, bt.gauge_to_specimen_m);
    let xf = bt.gauge_to_free_end_m.unwrap_or(f64::INFINITY);
    let dt = 1.0 / s.rate_hz;
    let eps_i = |tau: f64| incident(tau, amp, duration, rise);
    let eps_r = |tau: f64| {
        if tau < 0.0 {
            0.0
        } else {
            sample(&sol.t_s, &sol.face_pa, tau) / (ri * bi.bar.e_pa) - eps_i(tau)
        }
    };
    let eps_t = |tau: f64| {
        if tau < 0.0 {
            0.0
        } else {
            sample(&sol.t_s, &sol.transmitted_pa, tau) / (rt * bt.bar.e_pa)
        }
    };
    let mut rng = crate::numerics::rng::SplitMix64::new(s.seed);
    let mut chan = |name: &str, side: &crate::lab::bars::BarSide, f: &dyn Fn(f64) -> f64| {
        let (k, unit) = match side.strain_per_volt() {
            Some(per_volt) => (1.0 / per_volt, "V"),
            None => (1.0, "strain"),
        };
        let samples: Vec<f32> = (0..n)
            .map(|j| (k * f(j as f64 * dt) + s.noise_v * rng.normal()) as f32)
            .collect();
        let mut c = Channel::new(name, samples);
        c.unit = unit.into();
        c
    };
    let inc_gauge = |t: f64| eps_i(t - pre) + eps_r(t - pre - 2.0 * xi / ci);
    let tr_gauge = |t: f64| {
        let tau = t - pre - xi / ci - xt / ct;
        eps_t(tau) - eps_t(tau - 2.0 * xf / ct)
    };
    let c1 = chan("incident", bi, &inc_gauge);
    let c2 = chan("transmitted", bt, &tr_gauge);
    let mut meta = Meta::new();
    meta.set("shot_id", s.shot_id.as_str());
    meta.set("kind", "other");
    meta.set("sample_rate_hz", s.rate_hz);
    meta.set(
        crate::record::specimen_keys::LENGTH_MM,
        s.specimen.length_m * 1e3,
    );
    meta.set(
        crate::record::specimen_keys::DIAMETER_MM,
        s.specimen.diameter_m * 1e3,
    );
    meta.set("bar", s.bar.name.as_str());
    meta.set("source", "blastlab twin bar shot");
    let truth = BarShotTruth {
        t_s: sol.t_s.clone(),
        front_pa: sol.face_pa.clone(),
        back_pa: sol.transmitted_pa.clone(),
        front_v_m_s: sol.face_v_m_s.clone(),
        back_v_m_s: back_v,
        strain,
        incident_strain: amp,
        incident_foot_s: pre,
    };
    Ok((
        Record {
            meta,
            channels: vec![c1, c2],
        },
        truth,
    ))
}

/// A `[[bar_shot]]` of a twin scenario made: the shot ([`bar_shot_within`]) of the library's
/// material and bar, its record carrying the specimen's material and density (what `shpb`
/// and a campaign's bar table read), its truth the faces' histories with the law the twin
/// used and what made the shot.
pub(super) fn make_bar_shot(
    b: &super::BarShotSpec,
    file: &str,
    scenario_name: &str,
    limits: &crate::physics::work::Limits,
) -> Result<super::shot::Made, super::ScenarioError> {
    use super::{input, quantity, ScenarioError};
    use crate::units::{FREQUENCY, LENGTH, TIME, VELOCITY};
    let place = format!("{file}: [[bar_shot]] {}", b.id);
    super::shot::check_name(&b.id, &b.layout, &place)?;
    let bar = crate::lab::bars::resolve(&b.bar)
        .map_err(|e| input(&place, format!("bar {}: {e}", b.bar)))?;
    let (m, foam) =
        crate::lab::materials::fv_foam(&b.material).map_err(|source| ScenarioError::Material {
            place: place.clone(),
            source,
        })?;
    let q = |text: &Option<String>, default: f64, dim, key: &str| {
        quantity(text, default, dim, &place, key)
    };
    let length = q(&Some(b.length.clone()), 0.0, LENGTH, "length")?;
    let diameter = q(&Some(b.diameter.clone()), 0.0, LENGTH, "diameter")?;
    let speed = q(
        &Some(b.striker_speed.clone()),
        0.0,
        VELOCITY,
        "striker_speed",
    )?;
    let striker = q(&b.striker_length, 0.5, LENGTH, "striker_length")?;
    let rise = q(&b.rise, 20e-6, TIME, "rise")?;
    let rate = q(&b.rate, 1e6, FREQUENCY, "rate")?;
    let noise = b.noise_v.unwrap_or(5e-6);
    let cells = b.cells.unwrap_or(100);
    if !(noise.is_finite() && noise >= 0.0) {
        return Err(input(
            &place,
            format!("noise_v {noise}: expected 0 or more"),
        ));
    }
    if !(4..=20_000).contains(&cells) {
        return Err(input(&place, format!("cells {cells}: expected 4 to 20000")));
    }
    if !(0.0..1e-3).contains(&rise) {
        return Err(input(&place, format!("rise {rise} s: expected 0 to 1 ms")));
    }
    let scenario = BarShotScenario {
        shot_id: b.id.clone(),
        bar,
        specimen: Specimen {
            length_m: length,
            diameter_m: diameter,
        },
        foam,
        striker_speed_m_s: speed,
        striker_length_m: striker,
        rise_s: rise,
        noise_v: noise,
        rate_hz: rate,
        cells,
        seed: b.seed,
    };
    let (mut record, truth) = bar_shot_within(&scenario, limits).map_err(|e| match e {
        BarShotError::Fv(source) => ScenarioError::Fv {
            place: place.clone(),
            source,
        },
        e @ BarShotError::Setting { .. } => input(&place, e.to_string()),
    })?;
    let meta = &mut record.meta;
    meta.set(crate::record::specimen_keys::MATERIAL, m.name.as_str());
    meta.set(crate::record::specimen_keys::DENSITY_KG_M3, m.rho_kg_m3);
    meta.set(
        "date",
        b.date.as_deref().unwrap_or("2026-11-18T15:00:00+00:00"),
    );
    meta.set("twin.seed", b.seed as i64);
    meta.set("twin.scenario", scenario_name);
    meta.set(
        "note",
        "computed by blastlab twin (digital twin of the lab), not a measurement",
    );
    let env = foam.env;
    let truth = serde_json::json!({
        "shot_id": b.id, "kind": "bar_shot",
        "generator": {"blastlab_version": crate::VERSION, "scenario": scenario_name, "seed": b.seed},
        "bar": scenario.bar.name,
        "specimen": {"material": m.name, "length_m": length, "diameter_m": diameter, "density_kg_m3": m.rho_kg_m3},
        "envelope": {"e_pa": env.e_pa, "a": env.a, "alpha": env.alpha, "eps_p0": env.eps_p0, "sigma_p0_pa": env.sigma_p0()},
        "striker": {"speed_m_s": speed, "length_m": striker, "rise_s": rise},
        "cells": cells, "noise": noise, "sample_rate_hz": rate,
        "faces": truth,
    });
    Ok(super::shot::Made::new(record, truth, &b.id, &b.layout))
}
