//! The instrument chain between the physics and the DAQ's numbers (seed Sec 5.2.3): the
//! Kulite XCL-072 pressure transducers (natural frequency 240 kHz), the EG&G PARC 5113
//! pre-amplifiers (HF roll-off 6 dB/octave, AC coupling with a 10 s time constant), noise and
//! the NI PCI-6120's 16-bit converter with its range and clipping.
//!
//! Every element is a linear system discretised exactly for an input held over each step
//! (zero-order hold), so a chain run at a fine internal rate has no discretisation error of
//! its own beyond the hold.

use crate::numerics::rng::SplitMix64;

/// A second-order transducer `x'' + 2 zeta w x' + w^2 x = w^2 u` (unit static gain): a
/// pressure sensor's diaphragm ringing at its natural frequency after a shock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resonator {
    pub natural_hz: f64,
    pub damping_ratio: f64,
}

/// The Kulite XCL-072: 240 kHz (Sec 5.2.3); the damping ratio is not given, 0.05 is typical
/// of an undamped silicon diaphragm in air.
pub const KULITE: Resonator = Resonator {
    natural_hz: crate::instruments::TRANSDUCER_RESONANCE_HZ,
    damping_ratio: crate::instruments::TRANSDUCER_DAMPING,
};

impl Resonator {
    /// The response to `u` sampled every `h` (held over each step), starting at rest.
    pub fn apply(&self, u: &[f64], h: f64) -> Vec<f64> {
        let w = std::f64::consts::TAU * self.natural_hz;
        let z = self.damping_ratio.clamp(0.0, 0.999);
        let a = z * w;
        let wd = w * (1.0 - z * z).sqrt();
        let e = (-a * h).exp();
        let (sn, cs) = (wd * h).sin_cos();
        let (mut x, mut v) = (0.0f64, 0.0f64);
        u.iter()
            .map(|&ui| {
                let out = x;
                let y = x - ui;
                x = ui + e * (y * cs + (v + a * y) / wd * sn);
                v = e * (v * cs - (a * v + w * w * y) / wd * sn);
                out
            })
            .collect()
    }
}

/// One-pole low-pass (6 dB/octave above `cutoff_hz`) followed by AC coupling (a one-pole
/// high-pass of time constant `ac_tau_s`; infinite: DC-coupled), both with unit pass-band
/// gain, applied in place to a signal sampled every `h`. Both start settled at zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Amplifier {
    pub gain: f64,
    pub cutoff_hz: f64,
    pub ac_tau_s: f64,
}

impl Amplifier {
    pub fn apply(&self, x: &mut [f64], h: f64) {
        let lp = 1.0 - (-std::f64::consts::TAU * self.cutoff_hz * h).exp();
        let hp = if self.ac_tau_s.is_finite() {
            1.0 - (-h / self.ac_tau_s).exp()
        } else {
            0.0
        };
        let (mut y, mut dc) = (0.0f64, 0.0f64);
        for v in x.iter_mut() {
            let out = y - dc;
            dc += hp * (y - dc);
            y += lp * (self.gain * *v - y);
            *v = out;
        }
    }
}

/// A 16-bit converter over +-`range_v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adc {
    pub range_v: f64,
}

impl Adc {
    pub fn lsb(&self) -> f64 {
        2.0 * self.range_v / 65536.0
    }
    /// The count of a voltage, clipped to the 16-bit range; true when it clipped.
    pub fn count(&self, v: f64) -> (i16, bool) {
        let q = (v / self.lsb()).round();
        let c = q.clamp(-32768.0, 32767.0);
        (c as i16, c != q)
    }
}

/// Sample the analog signal `x` (at `oversample` times the DAQ rate) at every DAQ instant,
/// add white noise of `noise_v` rms and an `offset_v`, and convert: the volts (count times
/// LSB, as f32) and the number of clipped samples.
pub fn digitise(
    x: &[f64],
    oversample: usize,
    noise_v: f64,
    offset_v: f64,
    adc: Adc,
    rng: &mut SplitMix64,
) -> (Vec<f32>, usize) {
    let lsb = adc.lsb();
    let mut clipped = 0;
    let out = x
        .iter()
        .step_by(oversample.max(1))
        .map(|&v| {
            let (c, clip) = adc.count(v + offset_v + noise_v * rng.normal());
            clipped += clip as usize;
            (c as f64 * lsb) as f32
        })
        .collect();
    (out, clipped)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A step on the resonator overshoots by exp(-pi zeta / sqrt(1 - zeta^2)) at half the
    /// damped period and settles at the step.
    #[test]
    fn resonator_step_response_is_the_closed_form() {
        let r = KULITE;
        let h = 1e-8;
        let y = r.apply(&vec![1.0; 20000], h);
        let w = std::f64::consts::TAU * r.natural_hz;
        let z = r.damping_ratio;
        let wd = w * (1.0 - z * z).sqrt();
        for (i, &yi) in y.iter().enumerate().step_by(37) {
            // y(t) for the unit input held from t = 0
            let t = i as f64 * h;
            let want = 1.0 - (-z * w * t).exp() * ((wd * t).cos() + z * w / wd * (wd * t).sin());
            assert!((yi - want).abs() < 1e-9, "t {t}: {yi} vs {want}");
        }
        let peak = y.iter().copied().fold(0.0, f64::max);
        let over = (-std::f64::consts::PI * z / (1.0 - z * z).sqrt()).exp();
        assert!((peak - 1.0 - over).abs() < 1e-3, "{peak}");
        assert!((y[19999] - 1.0).abs() < 0.01);
    }

    /// The amplifier's roll-off is -3 dB at its cutoff and -6 dB an octave above that (one
    /// pole); the AC coupling removes a constant with its time constant.
    #[test]
    fn amplifier_roll_off_and_ac_coupling() {
        let h = 1e-7;
        let amp = Amplifier {
            gain: 2.0,
            cutoff_hz: 100e3,
            ac_tau_s: f64::INFINITY,
        };
        for (f, want) in [
            (100e3, 2.0 / 2f64.sqrt()),
            (200e3, 2.0 / 5f64.sqrt()),
            (1e3, 2.0),
        ] {
            let n = (20.0 / (f * h)) as usize;
            let mut x: Vec<f64> = (0..n)
                .map(|i| (std::f64::consts::TAU * f * i as f64 * h).sin())
                .collect();
            amp.apply(&mut x, h);
            let tail = &x[n / 2..];
            let amp_out = tail.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(
                (amp_out / want - 1.0).abs() < 0.01,
                "{f}: {amp_out} vs {want}"
            );
        }
        let ac = Amplifier {
            gain: 1.0,
            cutoff_hz: 1e9,
            ac_tau_s: 1e-3,
        };
        let mut x = vec![1.0; 30000];
        ac.apply(&mut x, h);
        // after 2 ms (two time constants) the coupled level is e^-2
        assert!((x[20000] - (-2.0f64).exp()).abs() < 1e-3, "{}", x[20000]);
    }

    #[test]
    fn converter_rounds_and_clips() {
        let adc = Adc { range_v: 10.0 };
        assert_eq!(adc.count(0.0), (0, false));
        assert_eq!(adc.count(adc.lsb() * 3.4), (3, false));
        assert_eq!(adc.count(12.0), (32767, true));
        assert_eq!(adc.count(-12.0), (-32768, true));
        let mut rng = SplitMix64::new(1);
        let (v, clipped) = digitise(&[0.0, 5.0, 11.0, -11.0], 1, 0.0, 0.0, adc, &mut rng);
        assert_eq!(clipped, 2);
        assert!((v[1] as f64 - 5.0).abs() <= adc.lsb());
    }
}
