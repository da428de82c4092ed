//! A deterministic record with the shape of a lab shot (6 channels, 625 kHz, 16-bit ADC
//! steps), for the format tests and benchmarks: a signal generator, not a physical model (the
//! digital twin computes records from the physics: `twin::synthetic::shot`). It lives with
//! the records so that the layers below the twin may test on it.

use crate::numerics::rng::SplitMix64;
use crate::record::model::{Channel, ChannelKind, Meta, Record};

/// A lab-like record: `P1`, `P2` (pressure, with sensitivities) and `SG1`..`SG4` (strain),
/// each a decaying pulse after the trigger with a 15.6 kHz ring and noise, quantised to the
/// 0.305 mV step of a 16-bit ADC over +-10 V. The trigger is at 10% of the record.
pub fn lab_like_record(shot_id: &str, n: usize, seed: u64) -> Record {
    let fs = 625_000.0;
    let trig = (n / 10) as i64;
    let mut meta = Meta::new();
    meta.set("shot_id", shot_id);
    meta.set("kind", "direct");
    meta.set("sample_rate_hz", 625_000i64);
    meta.set("trigger_sample", trig);
    meta.set("date", "2026-12-01T10:00:00+00:00");
    meta.set("rod_id", "R1");
    meta.set(
        "note",
        "synthetic signal for format tests, not a physical model",
    );
    let lsb = 20.0 / 65536.0;
    let mut rng = SplitMix64::new(seed);
    let specs: [(&str, f64, f64); 6] = [
        ("P1", 0.0, 1.6),
        ("P2", -40e-6, 0.9),
        ("SG1", 30e-6, 0.52),
        ("SG2", 30e-6, 0.49),
        ("SG3", 30e-6, 0.51),
        ("SG4", 30e-6, 0.48),
    ];
    let channels = specs
        .iter()
        .map(|&(name, delay, amp)| {
            let samples = (0..n)
                .map(|i| {
                    let t = (i as f64 - trig as f64) / fs - delay;
                    let pulse = if t >= 0.0 {
                        amp * (1.0 - t / 4e-3).max(0.0)
                            * (-t / 2e-3).exp()
                            * (1.0
                                + 0.3
                                    * (std::f64::consts::TAU * 15_625.0 * t).cos()
                                    * (-t / 1e-3).exp())
                    } else {
                        0.0
                    };
                    let v = pulse + 0.004 * rng.normal();
                    ((v / lsb).round() * lsb) as f32
                })
                .collect();
            let mut c = Channel::new(name, samples);
            if c.kind == ChannelKind::Pressure {
                c.sensitivity_pa_per_v = Some(if name == "P1" { 1.0e6 } else { 6.9e5 });
            }
            c
        })
        .collect();
    Record { meta, channels }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_and_valid() {
        let a = lab_like_record("T", 5000, 7);
        let b = lab_like_record("T", 5000, 7);
        assert_eq!(a, b);
        a.validate(std::path::Path::new("mem")).unwrap();
        assert_eq!(a.channels.len(), 6);
        // quantised to the ADC step
        let lsb = 20.0f64 / 65536.0;
        for &s in &a.channels[2].samples {
            let k = s as f64 / lsb;
            assert!((k - k.round()).abs() < 1e-3);
        }
    }

    #[test]
    fn normal_has_unit_variance() {
        let mut r = SplitMix64::new(1);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| r.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // standard errors: 1/sqrt(n) = 0.0022 for the mean, sqrt(2/n) = 0.0032 for the variance
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.015, "{var}");
    }
}
