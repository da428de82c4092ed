//! The digital twin of the shock-tube lab's instruments: from the pressures at the two
//! transducers and the stress on the rod's face (computed by the tube and foam models) to
//! the volts a DAQ records, with the truth a reduction should recover.
//!
//! - [`crate::physics::rod`]: the stepped short rod as 1-D elastic waves, the stress at its
//!   gauges;
//! - [`super::chain`]: transducer resonance, amplifiers (roll-off, AC coupling), noise, ADC;
//! - [`acquire`]: one shot's six channels (`P1`, `P2`, `SG1`..`SG4`).
//!
//! The analog side runs at `oversample` times the DAQ rate (16 x 625 kHz = 10 MHz), the DAQ
//! takes every `oversample`-th value (the PCI-6120 samples; the amplifiers' roll-off is the
//! only anti-aliasing, as in the lab).

use super::chain::{Adc, Amplifier, Resonator};
use crate::numerics::rng::SplitMix64;
use crate::physics::rod::{GeometryError, Rod};

/// The four semiconductor gauges at mid-rod, 90 degrees apart (Sec 5.2.2-5.2.3), each
/// powered by a constant current: `V = I R_g GF eps`, then amplified.
#[derive(Debug, Clone, PartialEq)]
pub struct Gauges {
    /// Excitation current per gauge (0.6 mA, Sec 5.2.3).
    pub excitation_a: f64,
    pub resistance_ohm: f64,
    /// Nominal gauge factor of the semiconductor gauges (50-75 times a foil gauge's 2).
    pub gauge_factor: f64,
    /// Each gauge's factor relative to the nominal (the batch's spread).
    pub spread: [f64; 4],
    /// Bending strain at the surface over the axial strain (misalignment, unsymmetric
    /// loading), about an axis at `bending_angle_rad` from gauge 1.
    pub bending_ratio: f64,
    pub bending_angle_rad: f64,
    pub amplifier_gain: f64,
    pub noise_v: f64,
    /// The converter's offset on each gauge channel.
    pub offsets_v: [f64; 4],
}

/// The two Kulite transducers and their amplifiers.
#[derive(Debug, Clone, PartialEq)]
pub struct Transducers {
    pub resonator: Resonator,
    /// Transducer plus amplifier, Pa per volt, for P1 and P2.
    pub sensitivity_pa_per_v: [f64; 2],
    pub noise_v: f64,
    pub offsets_v: [f64; 2],
}

/// The whole chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Instruments {
    pub rod: Rod,
    pub gauges: Gauges,
    pub transducers: Transducers,
    /// HF roll-off of every amplifier (6 dB/octave above this).
    pub cutoff_hz: f64,
    /// AC coupling time constant (10 s).
    pub ac_tau_s: f64,
    pub adc_range_v: f64,
    pub sample_rate_hz: f64,
    pub oversample: usize,
    /// The sensitivities' stated uncertainties: what the records say, and what each shot's
    /// instruments are drawn from ([`Instruments::drawn`]).
    pub stated: Tolerances,
}

/// The relative standard uncertainties a lab states for its instruments' sensitivities:
/// the transducers' (`channel.P1.sensitivity_u_rel`) and the gauges' since the rod's
/// calibration (`channel.SGk.sensitivity_u_rel`). None: not stated, and not drawn.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tolerances {
    pub sensitivity_u_rel: Option<f64>,
    pub gauge_u_rel: Option<f64>,
}

impl Instruments {
    /// One shot's instruments as they were: each transducer's sensitivity and each gauge's
    /// factor drawn from a normal of the stated relative uncertainty about the nominal
    /// (seeded by the shot), with each channel's actual over nominal sensitivity. The record
    /// states the nominal ones: the draws are the instrument errors a reduction's
    /// uncertainty must cover.
    pub fn drawn(&self, seed: u64) -> (Instruments, Vec<(String, f64)>) {
        let mut out = self.clone();
        let mut errors = Vec::new();
        let mut rng = SplitMix64::new(seed ^ 0x005E_ED0F_u64.wrapping_mul(0x2545_F491_4F6C_DD1D));
        if let Some(u) = self.stated.sensitivity_u_rel {
            for k in 0..2 {
                let r = (1.0 + u * rng.normal()).max(0.1);
                out.transducers.sensitivity_pa_per_v[k] *= r;
                errors.push((format!("P{}", k + 1), r));
            }
        }
        if let Some(u) = self.stated.gauge_u_rel {
            for k in 0..4 {
                let r = (1.0 + u * rng.normal()).max(0.1);
                out.gauges.spread[k] *= r;
                errors.push((format!("SG{}", k + 1), r));
            }
        }
        (out, errors)
    }

    /// The seed's lab: the rod of [`Rod::seed`], 500-ohm gauges of factor 140 at 0.6 mA
    /// amplified 500 times (about 1.6 V per MPa on the face), transducers at 0.4 MPa/V,
    /// 100 kHz roll-off, 10 s AC coupling, +-10 V, 625 kHz.
    pub fn seed() -> Instruments {
        Instruments {
            rod: Rod::seed(),
            gauges: Gauges {
                excitation_a: 0.6e-3,
                resistance_ohm: 500.0,
                gauge_factor: 140.0,
                spread: [1.03, 0.98, 1.01, 0.97],
                bending_ratio: 0.04,
                bending_angle_rad: 0.6,
                amplifier_gain: 500.0,
                noise_v: 1.5e-3,
                offsets_v: [2.1e-3, -1.4e-3, 0.6e-3, -2.6e-3],
            },
            transducers: Transducers {
                resonator: super::chain::KULITE,
                sensitivity_pa_per_v: [4.0e5, 4.0e5],
                noise_v: 2.0e-3,
                offsets_v: [1.2e-3, -0.8e-3],
            },
            cutoff_hz: 100e3,
            ac_tau_s: crate::instruments::AC_COUPLING_TAU_S,
            adc_range_v: 10.0,
            sample_rate_hz: 625e3,
            oversample: 16,
            stated: Tolerances::default(),
        }
    }

    /// The internal (analog) time step.
    pub fn h(&self) -> f64 {
        1.0 / (self.sample_rate_hz * self.oversample as f64)
    }

    /// Each gauge's volts per unit axial strain at its section (before the amplifier).
    fn gauge_scale(&self, k: usize) -> f64 {
        let g = &self.gauges;
        let angle = k as f64 * std::f64::consts::FRAC_PI_2 - g.bending_angle_rad;
        g.excitation_a
            * g.resistance_ohm
            * g.gauge_factor
            * g.spread[k]
            * (1.0 + g.bending_ratio * angle.cos())
    }

    /// The calibration factor a perfect reduction finds: face pressure per volt of the mean
    /// of the four amplified gauge signals, once the rod is in equilibrium.
    pub fn factor_pa_per_v(&self) -> f64 {
        let mean_scale = (0..4).map(|k| self.gauge_scale(k)).sum::<f64>() / 4.0;
        self.rod.e_pa / (self.rod.static_gain() * mean_scale * self.gauges.amplifier_gain)
    }
}

/// The pressures and the face stress on the analog grid (step [`Instruments::h`], from the
/// record's first sample; `oversample` values per DAQ sample), Pa over ambient.
#[derive(Debug, Clone, Default)]
pub struct Histories {
    pub p1_pa: Vec<f64>,
    pub p2_pa: Vec<f64>,
    pub face_pa: Vec<f64>,
}

/// One digitised shot.
#[derive(Debug, Clone)]
pub struct Acquired {
    /// `P1`, `P2`, `SG1`..`SG4`: volts (ADC counts times the LSB).
    pub channels: Vec<(String, Vec<f32>)>,
    /// Samples clipped per channel.
    pub clipped: Vec<usize>,
    /// The stress at the gauges' section at each DAQ sample (before the gauges).
    pub gauge_stress_pa: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TwinError {
    #[error(transparent)]
    Rod(#[from] GeometryError),
    /// The histories handed over are not one length, or empty.
    #[error(
        "the histories must be non-empty and of one length (P1 {p1}, P2 {p2}, face {face} samples)"
    )]
    Histories { p1: usize, p2: usize, face: usize },
    /// The sampling is not a positive rate and oversampling.
    #[error("sample rate and oversampling must be positive (got {rate_hz} Hz, x{oversample})")]
    Sampling { rate_hz: f64, oversample: usize },
}

impl crate::error::Blame for TwinError {
    /// The rod and the sampling are the scenario's.
    fn is_bad_input(&self) -> bool {
        true
    }
}

/// Digitise one shot: the rod's response to the face stress, the gauges, the transducers,
/// amplifiers, noise and converter. Each channel draws its noise from its own stream of
/// `seed`, so the result does not depend on the order of the work.
pub fn acquire(inst: &Instruments, hist: &Histories, seed: u64) -> Result<Acquired, TwinError> {
    use rayon::prelude::*;
    let n = hist.face_pa.len();
    if hist.p1_pa.len() != n || hist.p2_pa.len() != n || n == 0 {
        return Err(TwinError::Histories {
            p1: hist.p1_pa.len(),
            p2: hist.p2_pa.len(),
            face: n,
        });
    }
    if inst.oversample == 0 || inst.sample_rate_hz.is_nan() || inst.sample_rate_hz <= 0.0 {
        return Err(TwinError::Sampling {
            rate_hz: inst.sample_rate_hz,
            oversample: inst.oversample,
        });
    }
    let h = inst.h();
    let stress = inst.rod.respond(&hist.face_pa, h)?;
    let amp = |gain: f64| Amplifier {
        gain,
        cutoff_hz: inst.cutoff_hz,
        ac_tau_s: inst.ac_tau_s,
    };
    let adc = Adc {
        range_v: inst.adc_range_v,
    };
    let tr = &inst.transducers;
    let out: Vec<(String, Vec<f32>, usize)> = (0..6usize)
        .into_par_iter()
        .map(|ch| {
            let mut rng =
                SplitMix64::new(seed ^ (0x9E37_79B9_7F4A_7C15u64.wrapping_mul(ch as u64 + 1)));
            let (name, mut x, gain, noise, offset) = if ch < 2 {
                let p = if ch == 0 { &hist.p1_pa } else { &hist.p2_pa };
                let s = 1.0 / tr.sensitivity_pa_per_v[ch];
                (
                    format!("P{}", ch + 1),
                    tr.resonator.apply(p, h),
                    s,
                    tr.noise_v,
                    tr.offsets_v[ch],
                )
            } else {
                let k = ch - 2;
                let scale = inst.gauge_scale(k) / inst.rod.e_pa;
                (
                    format!("SG{}", k + 1),
                    stress.iter().map(|s| s * scale).collect(),
                    inst.gauges.amplifier_gain,
                    inst.gauges.noise_v,
                    inst.gauges.offsets_v[k],
                )
            };
            amp(gain).apply(&mut x, h);
            let (v, clipped) =
                super::chain::digitise(&x, inst.oversample, noise, offset, adc, &mut rng);
            (name, v, clipped)
        })
        .collect();
    Ok(Acquired {
        clipped: out.iter().map(|o| o.2).collect(),
        channels: out.into_iter().map(|o| (o.0, o.1)).collect(),
        gauge_stress_pa: stress.iter().step_by(inst.oversample).copied().collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::moving_average::moving_average;

    /// Sec 5.3.2 (Figs 5.9, 5.10): the rod under a triangular pulse of 7.46 MPa (on the
    /// narrow section) and 2 ms. The gauge stress oscillates about the applied history with
    /// the ring period, its first rise reaches about twice the applied stress, the moving
    /// average over one period recovers the applied history and rises in about half a
    /// period; doubling the load doubles the response. In 1-D the first peak is 2.20 times
    /// the applied stress: the step's higher modes add to the fundamental's overshoot of 2;
    /// in the seed's 3-D model dispersion spreads them ("double").
    #[test]
    fn rod_under_the_seeds_triangular_pulse() {
        let inst = Instruments::seed();
        let rod = &inst.rod;
        let h = inst.h();
        let t_on = 0.2e-3;
        let n = (3e-3 / h) as usize;
        let p0 = 7.46e6 / rod.static_gain(); // on the face: 7.46 MPa on the narrow section
        let tri = |t: f64| {
            let tau = t - t_on;
            if (0.0..2e-3).contains(&tau) {
                p0 * (1.0 - tau / 2e-3)
            } else {
                0.0
            }
        };
        let face: Vec<f64> = (0..n).map(|i| tri(i as f64 * h)).collect();
        let g = rod.respond(&face, h).unwrap();
        let delay = rod.gauge_delay_s();
        let applied = |t: f64| tri(t - delay) * rod.static_gain();
        let period = rod.ring_period_s();
        // the first rise: about twice the applied stress
        let first = g[..((t_on + delay + period) / h) as usize]
            .iter()
            .copied()
            .fold(0.0, f64::max);
        assert!(
            (1.8..2.25).contains(&(first / 7.46e6)),
            "first peak {:.3} x applied",
            first / 7.46e6
        );
        // the ring's period in the spectrum of the response
        let fs = 1.0 / h;
        let decimate = 16;
        let gd: Vec<f64> = g.iter().step_by(decimate).copied().collect();
        let ring =
            crate::dsp::ring_period::ring_period(&gd, fs / decimate as f64, (5e3, 50e3)).unwrap();
        assert!(
            (ring.period_s / period - 1.0).abs() < 0.02,
            "{} vs {period}",
            ring.period_s
        );
        // the moving average over one period recovers the history
        let w = period / h;
        let f = moving_average(&g, w);
        let (lo, hi) = (
            ((t_on + delay + period) / h) as usize,
            ((t_on + delay + 1.9e-3) / h) as usize,
        );
        let worst = (lo..hi)
            .map(|i| (f[i] - applied(i as f64 * h)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 0.05 * 7.46e6, "filtered off by {worst:.3e} Pa");
        // the filtered rise reaches the applied level in about half a period
        let start = ((t_on + delay) / h) as usize;
        let reach = (start..hi)
            .find(|&i| {
                let a = applied(i as f64 * h);
                a > 0.0 && f[i] >= a
            })
            .unwrap();
        let rise = (reach - start) as f64 * h;
        assert!(
            (0.3 * period..0.75 * period).contains(&rise),
            "rise {rise:.3e} s, period {period:.3e} s"
        );
        eprintln!(
            "triangle: first peak {:.3} x applied, ring {:.2} us (modes {:.2} us), filtered within {:.2}% of 7.46 MPa, rise {:.1} us",
            first / 7.46e6,
            ring.period_s * 1e6,
            period * 1e6,
            100.0 * worst / 7.46e6,
            rise * 1e6
        );
        // linear in the load
        let g2 = rod
            .respond(&face.iter().map(|p| 2.0 * p).collect::<Vec<_>>(), h)
            .unwrap();
        let worst = g
            .iter()
            .zip(&g2)
            .map(|(a, b)| (b - 2.0 * a).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-6 * 7.46e6, "{worst}");
    }

    /// The factor: the mean gauge volts of a face pressure in equilibrium, through the gauges'
    /// spread and bending, gives the pressure back.
    #[test]
    fn factor_converts_the_gauge_mean_back_to_face_pressure() {
        let mut inst = Instruments::seed();
        inst.transducers.noise_v = 0.0;
        inst.gauges.noise_v = 0.0;
        inst.gauges.offsets_v = [0.0; 4];
        inst.ac_tau_s = f64::INFINITY;
        let os = inst.oversample;
        let n = 4000 * os;
        let ramp: Vec<f64> = (0..n)
            .map(|i| 1e6 * (i as f64 / (2000.0 * os as f64)).min(1.0))
            .collect();
        let hist = Histories {
            p1_pa: ramp.clone(),
            p2_pa: ramp.clone(),
            face_pa: ramp,
        };
        let a = acquire(&inst, &hist, 7).unwrap();
        let last = |k: usize| a.channels[k].1[3999] as f64;
        let mean = (2..6).map(last).sum::<f64>() / 4.0;
        assert!(
            (mean * inst.factor_pa_per_v() / 1e6 - 1.0).abs() < 3e-3,
            "{}",
            mean * inst.factor_pa_per_v()
        );
        // the pressure channel reads p / sensitivity
        assert!((last(0) * 4e5 / 1e6 - 1.0).abs() < 1e-3);
        // the gauges differ by their spread and bending
        assert!((last(2) / last(5) - 1.0).abs() > 0.03);
        assert_eq!(a.clipped, vec![0; 6]);
    }

    /// The same seed gives the same numbers; another seed other noise.
    #[test]
    fn seeded() {
        let inst = Instruments::seed();
        let hist = Histories {
            p1_pa: vec![1e5; 3200],
            p2_pa: vec![1e5; 3200],
            face_pa: vec![1e5; 3200],
        };
        let a = acquire(&inst, &hist, 3).unwrap();
        let b = acquire(&inst, &hist, 3).unwrap();
        let c = acquire(&inst, &hist, 4).unwrap();
        assert_eq!(a.channels, b.channels);
        assert_ne!(a.channels, c.channels);
    }
}
