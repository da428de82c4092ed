//! Instrument faults the twin can make on demand (a shot's `faults = [...]` in a scenario),
//! so every verdict of [`crate::dsp::health`] can be tried on a record whose truth is known.
//!
//! Each fault is a string `KIND:ARGS`:
//!
//! | fault | what the record then holds |
//! |---|---|
//! | `dead:CH` | zeros on CH (a dead amplifier) |
//! | `disconnected:CH` | CH's noise only (a lead off: the amplifier's noise, no signal) |
//! | `inverted:CH` | CH with its sign flipped (a gauge wired the other way round) |
//! | `gain:CH:K` | CH times K (a wrong amplifier setting), clipped at the converter's range |
//! | `swap:A:B` | A's samples on B and B's on A (two leads swapped) |
//! | `spike:CH[:V]` | three lone samples V (default 1 V) off, at 30%, 52% and 70% of the record |
//! | `step:CH:V[@T]` | CH stepped by V at T from the trigger (default 1 ms before it) |
//! | `drift:CH:V` | CH plus a straight drift from 0 to V over the record |
//! | `trigger:CH` | the DAQ triggered on CH (P1 or P2) crossing the trigger level |
//! | `trigger_offset:T` | the trigger T after the P2 crossing (an external line; T may be negative) |
//! | `rate:F` | the DAQ sampling at F (the analog side at the nearest multiple of it to 10 MHz) |
//! | `pretrigger:T` | T of record kept before the trigger |
//!
//! The truth stays that of sound instruments: what a reduction should still recover where
//! the fault can be corrected.

use crate::numerics::rng::SplitMix64;
use crate::units::{parse_quantity, FREQUENCY, TIME};

/// One fault of a shot.
#[derive(Debug, Clone, PartialEq)]
pub enum Fault {
    Dead(String),
    Disconnected(String),
    Inverted(String),
    Gain(String, f64),
    Swap(String, String),
    Spike(String, f64),
    Step(String, f64, Option<f64>),
    Drift(String, f64),
    TriggerOn(String),
    TriggerOffset(f64),
    Rate(f64),
    Pretrigger(f64),
}

/// A fault spec the twin does not take: the spec as written and what is wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{spec:?}: {problem}")]
pub struct FaultSpecError {
    pub spec: String,
    #[source]
    pub problem: FaultProblem,
}

/// What is wrong with a fault spec ([`Fault::parse`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FaultProblem {
    #[error("names no channel")]
    NoChannel,
    #[error("no channel {0:?} (channels: {list})", list = CHANNELS.join(", "))]
    UnknownChannel(String),
    #[error("needs {0}")]
    Needs(String),
    #[error(transparent)]
    Unit(crate::units::UnitError),
    #[error("{0:?}: expected a voltage (e.g. 50mV, 0.3V)")]
    Volts(String),
    #[error("{0} must be finite")]
    NotFinite(String),
    #[error("too many parts (expected {0})")]
    TooManyParts(usize),
    #[error("gain:CH:K needs a number K")]
    GainNeedsNumber,
    #[error("swaps a channel with itself")]
    SwapsItself,
    #[error("the twin triggers on P1 or P2 (use trigger_offset for a later line)")]
    TriggerChannel,
    #[error("the rate must lie in 100 kHz .. 10 MHz")]
    Rate,
    #[error("a pre-trigger length is not negative")]
    NegativePretrigger,
    #[error("unknown fault {0:?} (known: dead, disconnected, inverted, gain, swap, spike, step, drift, trigger, trigger_offset, rate, pretrigger)")]
    UnknownKind(String),
}

// a scenario's fault list is the user's
crate::error::always_bad_input!(FaultSpecError, FaultProblem);

/// A voltage: a number with an optional `V`, `mV` or `uV` suffix.
fn volts(text: &str) -> Result<f64, FaultProblem> {
    let t = text.trim();
    let (num, scale) = if let Some(v) = t.strip_suffix("mV") {
        (v, 1e-3)
    } else if let Some(v) = t.strip_suffix("uV") {
        (v, 1e-6)
    } else if let Some(v) = t.strip_suffix('V') {
        (v, 1.0)
    } else {
        (t, 1.0)
    };
    num.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .map(|v| v * scale)
        .ok_or_else(|| FaultProblem::Volts(text.to_string()))
}

/// The channels a fault may name.
pub const CHANNELS: [&str; 6] = ["P1", "P2", "SG1", "SG2", "SG3", "SG4"];

impl Fault {
    /// Parse `KIND:ARGS` (module doc).
    pub fn parse(text: &str) -> Result<Fault, FaultSpecError> {
        let p = Parts {
            text,
            parts: text.split(':').map(str::trim).collect(),
        };
        let f = match p.parts[0] {
            "dead" => {
                p.arity(2)?;
                Fault::Dead(p.ch(1)?)
            }
            "disconnected" => {
                p.arity(2)?;
                Fault::Disconnected(p.ch(1)?)
            }
            "inverted" => {
                p.arity(2)?;
                Fault::Inverted(p.ch(1)?)
            }
            "gain" => {
                p.arity(3)?;
                let k = p
                    .parts
                    .get(2)
                    .and_then(|t| t.parse::<f64>().ok())
                    .filter(|k| k.is_finite())
                    .ok_or_else(|| p.bad(FaultProblem::GainNeedsNumber))?;
                Fault::Gain(p.ch(1)?, k)
            }
            "swap" => {
                p.arity(3)?;
                let (a, b) = (p.ch(1)?, p.ch(2)?);
                if a == b {
                    return Err(p.bad(FaultProblem::SwapsItself));
                }
                Fault::Swap(a, b)
            }
            "spike" => {
                p.arity(3)?;
                let v = if p.parts.len() > 2 {
                    p.num(2, None, "a height")?
                } else {
                    1.0
                };
                Fault::Spike(p.ch(1)?, v)
            }
            "step" => {
                p.arity(3)?;
                let (v, at) = match p.parts.get(2).and_then(|t| t.split_once('@')) {
                    Some((v, t)) => (
                        volts(v).map_err(|e| p.bad(e))?,
                        Some(parse_quantity(t, TIME).map_err(|e| p.bad(FaultProblem::Unit(e)))?),
                    ),
                    None => (p.num(2, None, "a height")?, None),
                };
                Fault::Step(p.ch(1)?, v, at)
            }
            "drift" => {
                p.arity(3)?;
                Fault::Drift(p.ch(1)?, p.num(2, None, "the drift over the record")?)
            }
            "trigger" => {
                p.arity(2)?;
                let c = p.ch(1)?;
                if c != "P1" && c != "P2" {
                    return Err(p.bad(FaultProblem::TriggerChannel));
                }
                Fault::TriggerOn(c)
            }
            "trigger_offset" => {
                p.arity(2)?;
                Fault::TriggerOffset(p.num(1, Some(TIME), "an offset")?)
            }
            "rate" => {
                p.arity(2)?;
                let r = p.num(1, Some(FREQUENCY), "a sample rate")?;
                if !(100e3..=10e6).contains(&r) {
                    return Err(p.bad(FaultProblem::Rate));
                }
                Fault::Rate(r)
            }
            "pretrigger" => {
                p.arity(2)?;
                let t = p.num(1, Some(TIME), "a duration")?;
                if t < 0.0 {
                    return Err(p.bad(FaultProblem::NegativePretrigger));
                }
                Fault::Pretrigger(t)
            }
            k => return Err(p.bad(FaultProblem::UnknownKind(k.to_string()))),
        };
        Ok(f)
    }
}

/// Apply the channel faults to a shot's digitised channels (`(name, samples)`), sampled at
/// `fs` with the trigger at `trigger`; `noise_v` gives each channel's own noise for a
/// disconnected one, `range_v` the converter's range; `seed` the shot's.
pub fn apply(
    channels: &mut [(String, Vec<f32>)],
    faults: &[Fault],
    fs: f64,
    trigger: usize,
    noise_v: impl Fn(&str) -> f64,
    range_v: f64,
    seed: u64,
) {
    let idx = |c: &str, ch: &[(String, Vec<f32>)]| ch.iter().position(|(n, _)| n == c);
    let clip = |v: f64| v.clamp(-range_v, range_v) as f32;
    for (k, f) in faults.iter().enumerate() {
        match f {
            Fault::Dead(c) => {
                if let Some(i) = idx(c, channels) {
                    channels[i].1.iter_mut().for_each(|v| *v = 0.0);
                }
            }
            Fault::Disconnected(c) => {
                if let Some(i) = idx(c, channels) {
                    let mut rng = SplitMix64::new(seed ^ (0xD15C_0000 + k as u64));
                    let s = noise_v(c);
                    let lsb = 2.0 * range_v / 65536.0;
                    channels[i].1.iter_mut().for_each(|v| {
                        *v = ((s * rng.normal() / lsb).round() * lsb) as f32;
                    });
                }
            }
            Fault::Inverted(c) => {
                if let Some(i) = idx(c, channels) {
                    channels[i].1.iter_mut().for_each(|v| *v = -*v);
                }
            }
            Fault::Gain(c, g) => {
                if let Some(i) = idx(c, channels) {
                    channels[i]
                        .1
                        .iter_mut()
                        .for_each(|v| *v = clip(*v as f64 * g));
                }
            }
            Fault::Swap(a, b) => {
                if let (Some(i), Some(j)) = (idx(a, channels), idx(b, channels)) {
                    let x = std::mem::take(&mut channels[i].1);
                    let y = std::mem::replace(&mut channels[j].1, x);
                    channels[i].1 = y;
                }
            }
            Fault::Spike(c, h) => {
                if let Some(i) = idx(c, channels) {
                    let n = channels[i].1.len();
                    for frac in [0.30, 0.52, 0.70] {
                        let at = (frac * n as f64) as usize;
                        if at < n {
                            let v = channels[i].1[at] as f64 + h;
                            channels[i].1[at] = clip(v);
                        }
                    }
                }
            }
            Fault::Step(c, h, at) => {
                if let Some(i) = idx(c, channels) {
                    let t = at.unwrap_or(-1e-3);
                    let from = (trigger as f64 + t * fs).round().max(0.0) as usize;
                    for v in channels[i].1.iter_mut().skip(from) {
                        *v = clip(*v as f64 + h);
                    }
                }
            }
            Fault::Drift(c, d) => {
                if let Some(i) = idx(c, channels) {
                    let n = channels[i].1.len().max(1) as f64;
                    for (k, v) in channels[i].1.iter_mut().enumerate() {
                        *v = clip(*v as f64 + d * k as f64 / n);
                    }
                }
            }
            Fault::TriggerOn(_)
            | Fault::TriggerOffset(_)
            | Fault::Rate(_)
            | Fault::Pretrigger(_) => {}
        }
    }
}

/// A fault's text split at its colons, and what each part must be.
struct Parts<'a> {
    text: &'a str,
    parts: Vec<&'a str>,
}

impl Parts<'_> {
    fn bad(&self, problem: FaultProblem) -> FaultSpecError {
        FaultSpecError {
            spec: self.text.to_string(),
            problem,
        }
    }

    /// Part `k`, a channel of the twin's record.
    fn ch(&self, k: usize) -> Result<String, FaultSpecError> {
        let c = self
            .parts
            .get(k)
            .ok_or_else(|| self.bad(FaultProblem::NoChannel))?;
        if CHANNELS.contains(c) {
            Ok(c.to_string())
        } else {
            Err(self.bad(FaultProblem::UnknownChannel(c.to_string())))
        }
    }

    /// Part `k`, a finite quantity of `dim` (volts when `None`).
    fn num(
        &self,
        k: usize,
        dim: Option<crate::units::Dim>,
        what: &str,
    ) -> Result<f64, FaultSpecError> {
        let t = self
            .parts
            .get(k)
            .ok_or_else(|| self.bad(FaultProblem::Needs(what.to_string())))?;
        let v = match dim {
            Some(d) => parse_quantity(t, d).map_err(|e| self.bad(FaultProblem::Unit(e)))?,
            None => volts(t).map_err(|e| self.bad(e))?,
        };
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.bad(FaultProblem::NotFinite(what.to_string())))
        }
    }

    /// At most `n` parts.
    fn arity(&self, n: usize) -> Result<(), FaultSpecError> {
        if self.parts.len() > n {
            Err(self.bad(FaultProblem::TooManyParts(n)))
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faults_parse_and_refuse() {
        assert_eq!(
            Fault::parse("gain:SG4:3").unwrap(),
            Fault::Gain("SG4".into(), 3.0)
        );
        assert_eq!(
            Fault::parse("step:SG2:50mV@-0.5ms").unwrap(),
            Fault::Step("SG2".into(), 0.05, Some(-0.5e-3))
        );
        assert_eq!(Fault::parse("rate:1.25MHz").unwrap(), Fault::Rate(1.25e6));
        for bad in [
            "dead:SG9",
            "swap:P1:P1",
            "rate:50kHz",
            "melt:SG1",
            "gain:SG1",
            "trigger:SG1",
        ] {
            assert!(Fault::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn channel_faults_do_what_they_say() {
        let mut ch: Vec<(String, Vec<f32>)> = CHANNELS
            .iter()
            .enumerate()
            .map(|(k, n)| (n.to_string(), vec![k as f32 * 0.1 + 0.1; 100]))
            .collect();
        let faults = [
            Fault::Dead("SG1".into()),
            Fault::Inverted("SG2".into()),
            Fault::Swap("P1".into(), "SG3".into()),
            Fault::Gain("SG4".into(), 200.0),
        ];
        apply(&mut ch, &faults, 625e3, 10, |_| 1e-3, 10.0, 1);
        assert!(ch[2].1.iter().all(|v| *v == 0.0));
        assert!(ch[3].1.iter().all(|v| (*v + 0.4).abs() < 1e-6));
        assert!((ch[0].1[0] - 0.5).abs() < 1e-6 && (ch[4].1[0] - 0.1).abs() < 1e-6);
        assert_eq!(ch[5].1[0], 10.0, "clipped at the converter's range");
    }
}
