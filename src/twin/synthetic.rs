//! A deterministic record with the shape of a lab shot (6 channels, 625 kHz, 16-bit ADC
//! steps), for format tests, benchmarks and the foundation fixtures. It is a signal
//! generator, not a physical model: the digital twin computes records from the physics.

use crate::dsp::friedlander::Friedlander;
use crate::record::model::{Channel, Meta, Record};

pub use crate::numerics::rng::SplitMix64;
pub use crate::record::synthetic::lab_like_record;
use crate::twin::chain::{digitise, Adc, Amplifier};

/// A shot on the instrumented rod with known truth, for the signal-conditioning tests.
///
/// The chain, each part simple but of the right shape (the digital twin models the physics):
/// - the face pressure is a Friedlander pulse arriving at `t_face_s`; P1 sits at the face;
///   P2, `p2_distance_m` upstream, sees the incident pulse (`incident_ratio` of the
///   reflected peak) `p2_distance_m / incident_speed` earlier, its reflected front
///   `p2_distance_m / reflected_speed` later and after it the face's pressure at the same
///   time (the gas behind the reflected shock is at rest: see [`crate::calibration::fit`]);
/// - the transducers ring at 240 kHz after each jump;
/// - the rod: the gauge stress is the face stress delayed by `gauge_delay_s` plus a ring of
///   period `ring_period_s` excited by every change of the stress, `sum dS cos(w t) e^(-t/T)`,
///   so a step first rises to twice the applied stress and oscillates about it (Sec 5.3.2);
/// - four gauges with gain spread and bending about an axis; their mean in volts is the
///   gauge stress divided by [`ShotTruth::factor_pa_per_v`];
/// - amplifiers: one-pole roll-off at `amp_cutoff_hz`, AC coupling with a 10 s time
///   constant; Gaussian noise; a 16-bit ADC over +-`adc_range_v` with clipping.
#[derive(Debug, Clone)]
pub struct ShotSpec {
    pub shot_id: String,
    pub kind: String,
    pub rod_id: String,
    pub date: String,
    pub n_samples: usize,
    pub trigger_sample: usize,
    pub fs: f64,
    pub peak_pa: f64,
    pub duration_s: f64,
    pub decay: f64,
    pub t_face_s: f64,
    pub incident_ratio: f64,
    pub incident_speed_m_s: f64,
    pub reflected_speed_m_s: f64,
    pub p2_distance_m: f64,
    /// Stress at the rod face when it is not the face pressure (a foam shot): samples at fs
    /// from the trigger sample on. None: a direct shot, the face stress is the pressure.
    pub transmitted_pa: Option<Vec<f64>>,
    pub factor_pa_per_v: f64,
    pub ring_period_s: f64,
    pub ring_decay_s: f64,
    pub gauge_delay_s: f64,
    pub gauge_gains: [f64; 4],
    pub bending: f64,
    pub bending_angle_rad: f64,
    pub sensitivity_p1: f64,
    pub sensitivity_p2: f64,
    pub transducer_ring: f64,
    pub gauge_noise_v: f64,
    pub pressure_noise_v: f64,
    pub amp_cutoff_hz: f64,
    pub adc_range_v: f64,
    pub seed: u64,
}

impl ShotSpec {
    /// A direct blast on the rod like the seed's calibration shots: 1.2 MPa, 4 ms.
    pub fn direct(shot_id: &str, peak_pa: f64, seed: u64) -> ShotSpec {
        ShotSpec {
            shot_id: shot_id.to_string(),
            kind: "direct".into(),
            rod_id: "R1".into(),
            date: "2026-11-20T09:00:00+00:00".into(),
            n_samples: 8192,
            trigger_sample: 1000,
            fs: 625e3,
            peak_pa,
            duration_s: 4e-3,
            decay: 1.2,
            t_face_s: 200e-6,
            incident_ratio: 0.4,
            incident_speed_m_s: 620.0,
            reflected_speed_m_s: 430.0,
            p2_distance_m: 0.045,
            transmitted_pa: None,
            factor_pa_per_v: 2.4e6,
            ring_period_s: 64e-6,
            ring_decay_s: 1.2e-3,
            gauge_delay_s: 6.8e-6,
            gauge_gains: [1.03, 0.98, 1.01, 0.97],
            bending: 0.06,
            bending_angle_rad: 0.7,
            sensitivity_p1: 4.0e5,
            sensitivity_p2: 4.0e5,
            transducer_ring: 0.3,
            gauge_noise_v: 0.004,
            pressure_noise_v: 0.003,
            amp_cutoff_hz: 200e3,
            adc_range_v: 10.0,
            seed,
        }
    }
}

/// What a reduction of a [`ShotSpec`] record should recover.
#[derive(Debug, Clone, PartialEq)]
pub struct ShotTruth {
    /// Pa per volt of the gauge mean (gains and bending included).
    pub factor_pa_per_v: f64,
    pub ring_period_s: f64,
    /// Times from the trigger.
    pub p1_arrival_s: f64,
    pub p2_incident_s: f64,
    pub p2_reflected_s: f64,
    pub rod_arrival_s: f64,
    pub peak_pa: f64,
    pub duration_s: f64,
    pub decay: f64,
    pub impulse_pa_s: f64,
    /// The time by which P2's reflected history lags the stress at the gauge: after its
    /// reflected front P2 reads the face's pressure at the same time, the gauge `gauge_delay_s`
    /// later, so the lag is `-gauge_delay_s`.
    pub lag_s: f64,
}

/// Generate the record of a [`ShotSpec`] and its truth.
pub fn shot(spec: &ShotSpec) -> (Record, ShotTruth) {
    let fr = Friedlander {
        peak_pa: spec.peak_pa,
        duration_s: spec.duration_s,
        decay: spec.decay,
    };
    let p = pressures(spec, &fr);
    let gauge_stress = gauge_stress(spec, &fr);
    let gauge_scale = gauge_scales(spec);
    let mean_scale = gauge_scale.iter().sum::<f64>() / 4.0;
    let channels = digitised(spec, &p, &gauge_stress, &gauge_scale);
    let mut meta = Meta::new();
    meta.set("shot_id", spec.shot_id.as_str());
    meta.set("kind", spec.kind.as_str());
    meta.set("sample_rate_hz", spec.fs);
    meta.set("trigger_sample", spec.trigger_sample as i64);
    meta.set("date", spec.date.as_str());
    meta.set("rod_id", spec.rod_id.as_str());
    let truth = ShotTruth {
        factor_pa_per_v: spec.factor_pa_per_v / mean_scale,
        ring_period_s: spec.ring_period_s,
        p1_arrival_s: spec.t_face_s,
        p2_incident_s: p.t_inc,
        p2_reflected_s: p.t_ref,
        rod_arrival_s: spec.t_face_s + spec.gauge_delay_s,
        peak_pa: spec.peak_pa,
        duration_s: spec.duration_s,
        decay: spec.decay,
        impulse_pa_s: fr.impulse_pa_s(),
        lag_s: -spec.gauge_delay_s,
    };
    (Record { meta, channels }, truth)
}

/// The time of sample `i` from the trigger: its index from the trigger times the sample
/// interval.
fn t_of(spec: &ShotSpec, i: usize) -> f64 {
    let dt = 1.0 / spec.fs;
    (i as f64 - spec.trigger_sample as f64) * dt
}

/// The two transducers' pressures (Pa) and P2's incident and reflected fronts (s).
struct Pressures {
    p1_pa: Vec<f64>,
    p2_pa: Vec<f64>,
    t_inc: f64,
    t_ref: f64,
}

/// P1 sees the reflected blast at the face; P2, upstream, the incident front first and the
/// reflected one after it; each transducer rings after each jump (240 kHz, 8 us decay).
fn pressures(spec: &ShotSpec, fr: &Friedlander) -> Pressures {
    let n = spec.n_samples;
    let face = |t: f64| fr.at(t - spec.t_face_s);
    let t_inc = spec.t_face_s - spec.p2_distance_m / spec.incident_speed_m_s;
    let t_ref = spec.t_face_s + spec.p2_distance_m / spec.reflected_speed_m_s;
    let p2 = |t: f64| {
        if t >= t_ref {
            face(t)
        } else {
            spec.incident_ratio * fr.at(t - t_inc)
        }
    };
    // transducer ringing after each jump: 240 kHz, 8 us decay
    let ring_after = |t: f64, t_jump: f64, h: f64| {
        let tau = t - t_jump;
        if tau >= 0.0 {
            spec.transducer_ring
                * h
                * (-tau / 8e-6).exp()
                * (std::f64::consts::TAU * 240e3 * tau).sin()
        } else {
            0.0
        }
    };
    let p1_pa: Vec<f64> = (0..n)
        .map(|i| face(t_of(spec, i)) + ring_after(t_of(spec, i), spec.t_face_s, spec.peak_pa))
        .collect();
    let p2_pa: Vec<f64> = (0..n)
        .map(|i| {
            let t = t_of(spec, i);
            p2(t)
                + ring_after(t, t_inc, spec.incident_ratio * spec.peak_pa)
                + ring_after(t, t_ref, spec.peak_pa - p2(t_ref - 1e-9))
        })
        .collect();
    Pressures {
        p1_pa,
        p2_pa,
        t_inc,
        t_ref,
    }
}

/// The stress at the gauges: the face's (the given history, or the blast itself) delayed by
/// the rod's transit, with the rod's ring excited by each change of it.
fn gauge_stress(spec: &ShotSpec, fr: &Friedlander) -> Vec<f64> {
    let (fs, n) = (spec.fs, spec.n_samples);
    let dt = 1.0 / fs;
    let face = |t: f64| fr.at(t - spec.t_face_s);
    let face_stress: Vec<f64> = match &spec.transmitted_pa {
        Some(h) => (0..n)
            .map(|i| {
                let k = i as i64 - spec.trigger_sample as i64;
                if k >= 0 {
                    h.get(k as usize).copied().unwrap_or(0.0)
                } else {
                    0.0
                }
            })
            .collect(),
        None => (0..n).map(|i| face(t_of(spec, i))).collect(),
    };
    let delay = spec.gauge_delay_s * fs;
    let at_gauge: Vec<f64> = (0..n)
        .map(|i| {
            let x = i as f64 - delay;
            if x < 0.0 {
                return 0.0;
            }
            let k = x.floor() as usize;
            let f = x - k as f64;
            let a = face_stress[k.min(n - 1)];
            let b = face_stress[(k + 1).min(n - 1)];
            // a front between samples enters as a whole step at the next sample
            if a == 0.0 && b != 0.0 {
                if f > 0.0 {
                    b
                } else {
                    a
                }
            } else {
                a + f * (b - a)
            }
        })
        .collect();
    let w = std::f64::consts::TAU / spec.ring_period_s;
    let (cr, ci) = num_complex_exp(-dt / spec.ring_decay_s, w * dt);
    let (mut zr, mut zi) = (0.0f64, 0.0f64);
    let mut prev = 0.0;
    at_gauge
        .iter()
        .map(|&s| {
            let (nr, ni) = (zr * cr - zi * ci, zr * ci + zi * cr);
            zr = nr + (s - prev);
            zi = ni;
            prev = s;
            s + zr
        })
        .collect()
}

/// Each gauge's gain with the bending's share at its angle around the rod.
fn gauge_scales(spec: &ShotSpec) -> [f64; 4] {
    let angles = [
        0.0,
        std::f64::consts::FRAC_PI_2,
        std::f64::consts::PI,
        1.5 * std::f64::consts::PI,
    ];
    std::array::from_fn(|k| {
        spec.gauge_gains[k] * (1.0 + spec.bending * (angles[k] - spec.bending_angle_rad).cos())
    })
}

/// The six channels through the twin's front end (roll-off, AC coupling, noise, ADC), in the
/// record's order, the noise drawn from the shot's seed in that order.
fn digitised(
    spec: &ShotSpec,
    p: &Pressures,
    gauge_stress: &[f64],
    gauge_scale: &[f64; 4],
) -> Vec<Channel> {
    let dt = 1.0 / spec.fs;
    let mut rng = SplitMix64::new(spec.seed);
    let amp = Amplifier {
        gain: 1.0,
        cutoff_hz: spec.amp_cutoff_hz,
        ac_tau_s: crate::instruments::AC_COUPLING_TAU_S,
    };
    let adc = Adc {
        range_v: spec.adc_range_v,
    };
    let mut front_end = |mut x: Vec<f64>, noise: f64| -> Vec<f32> {
        amp.apply(&mut x, dt);
        digitise(&x, 1, noise, 0.0, adc, &mut rng).0
    };
    let mut channels = Vec::new();
    let mut p1c = Channel::new(
        "P1",
        front_end(
            p.p1_pa.iter().map(|p| p / spec.sensitivity_p1).collect(),
            spec.pressure_noise_v,
        ),
    );
    p1c.sensitivity_pa_per_v = Some(spec.sensitivity_p1);
    let mut p2c = Channel::new(
        "P2",
        front_end(
            p.p2_pa.iter().map(|p| p / spec.sensitivity_p2).collect(),
            spec.pressure_noise_v,
        ),
    );
    p2c.sensitivity_pa_per_v = Some(spec.sensitivity_p2);
    channels.push(p1c);
    channels.push(p2c);
    for (k, scale) in gauge_scale.iter().enumerate() {
        let samples = front_end(
            gauge_stress
                .iter()
                .map(|s| s / spec.factor_pa_per_v * scale)
                .collect(),
            spec.gauge_noise_v,
        );
        channels.push(Channel::new(format!("SG{}", k + 1), samples));
    }
    channels
}

/// exp(a + i b) as (re, im).
fn num_complex_exp(a: f64, b: f64) -> (f64, f64) {
    let m = a.exp();
    (m * b.cos(), m * b.sin())
}
