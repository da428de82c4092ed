//! Load specifications on the command line, shared by the model commands:
//! `step:P`, `steps:P1@t1,P2@t2,...`, `triangle:P0:T0`, `exponential:P0:T0`,
//! `friedlander:P:Td:b`, `record:FILE:CHANNEL[@T0]` (a pressure channel of a shot record, in
//! Pa after its sensitivity and pre-trigger baseline; from the top of the shock's rise on,
//! the first front after the trigger found as the conditioning finds it, or from `T0` after
//! the trigger when given; negative values dropped, as the models take a measured load),
//! `csv:FILE` (two
//! columns t, p in SI; a header line is allowed), `threat:CHARGE@STANDOFF[:BURST]` (the
//! normally reflected pulse of a Kingery-Bulmash blast as a Friedlander of the same peak and
//! impulse, `physics::blast`: `threat:100kg@20m`, `threat:5kg-C4@3m:free-air`; a surface
//! burst unless said). Quantities take unit suffixes (`triangle:6MPa:1.1ms`).

use crate::physics::load::Load;
use crate::units::{parse_quantity, PRESSURE, TIME};
use std::path::Path;

/// Why a load spec was refused.
#[derive(Debug, thiserror::Error)]
pub enum LoadSpecError {
    #[error("--load {spec:?}: {problem}; expected step:P, steps:P1@t1,..., triangle:P0:T0, exponential:P0:T0, friedlander:P:Td:b, record:FILE:CHANNEL, csv:FILE or threat:CHARGE@STANDOFF[:surface|free-air] (record: FILE:CHANNEL[@T0])")]
    Spec { spec: String, problem: String },
    #[error(transparent)]
    Record(#[from] crate::record::RecordError),
}

impl crate::error::Blame for LoadSpecError {
    fn is_bad_input(&self) -> bool {
        match self {
            LoadSpecError::Spec { .. } => true,
            LoadSpecError::Record(r) => crate::error::Blame::is_bad_input(r),
        }
    }
}

fn bad(spec: &str, problem: impl Into<String>) -> LoadSpecError {
    LoadSpecError::Spec {
        spec: spec.to_string(),
        problem: problem.into(),
    }
}

/// The largest pressure a load may have, Pa (10 GPa: beyond any shock tube's or charge's
/// reflected pressure on a foam; issue 49: nothing bounded a load, and absurd ones ran for
/// minutes or gave nothing).
pub const PRESSURE_LIMIT_PA: f64 = 1e10;
/// The durations (T0, Td) and step times a load may have, s: 10 ns to 10 s (a blast's
/// positive phase runs from microseconds to a fraction of a second; a Td of 1e16 s made the
/// finite volumes apply 0 Pa s under 8 MPa).
pub const TIME_RANGE_S: (f64, f64) = (1e-8, 10.0);

/// Parse a load spec.
pub fn parse(spec: &str) -> Result<Load, LoadSpecError> {
    let (kind, rest) = spec.split_once(':').ok_or_else(|| bad(spec, "no kind"))?;
    let q = |text: &str, dim| {
        let v = quantity(spec, text, dim)?;
        if dim == PRESSURE && !(-PRESSURE_LIMIT_PA..=PRESSURE_LIMIT_PA).contains(&v) {
            return Err(bad(
                spec,
                format!(
                    "{text}: a pressure must lie within +-{} GPa",
                    PRESSURE_LIMIT_PA / 1e9
                ),
            ));
        }
        if dim == TIME && !(-TIME_RANGE_S.1..=TIME_RANGE_S.1).contains(&v) {
            return Err(bad(
                spec,
                format!("{text}: a time must lie within {} s", TIME_RANGE_S.1),
            ));
        }
        Ok(v)
    };
    let parts: Vec<&str> = rest.split(':').collect();
    let need = |n: usize| {
        if parts.len() == n {
            Ok(())
        } else {
            Err(bad(
                spec,
                format!("{kind} takes {n} value(s), found {}", parts.len()),
            ))
        }
    };
    let positive = |v: f64, what: &str| {
        if v >= TIME_RANGE_S.0 {
            Ok(v)
        } else if v > 0.0 {
            Err(bad(
                spec,
                format!(
                    "{what} must be {} ns to {} s (got {v:e} s)",
                    TIME_RANGE_S.0 * 1e9,
                    TIME_RANGE_S.1
                ),
            ))
        } else {
            Err(bad(spec, format!("{what} must be positive")))
        }
    };
    Ok(match kind {
        "step" => {
            need(1)?;
            Load::Step {
                p: q(parts[0], PRESSURE)?,
            }
        }
        "steps" => {
            let mut t = Vec::new();
            let mut p = Vec::new();
            for item in rest.split(',') {
                let (pv, tv) = item
                    .split_once('@')
                    .ok_or_else(|| bad(spec, format!("{item:?} is not P@t")))?;
                let tv = q(tv, TIME)?;
                if t.last().is_some_and(|&l| tv <= l) {
                    return Err(bad(spec, "times must increase"));
                }
                t.push(tv);
                p.push(q(pv, PRESSURE)?);
            }
            Load::Steps { t, p }
        }
        "triangle" => {
            need(2)?;
            Load::Triangle {
                p0: q(parts[0], PRESSURE)?,
                t0: positive(q(parts[1], TIME)?, "T0")?,
            }
        }
        "exponential" => {
            need(2)?;
            Load::Exponential {
                p0: q(parts[0], PRESSURE)?,
                t0: positive(q(parts[1], TIME)?, "T0")?,
            }
        }
        "friedlander" => {
            need(3)?;
            // the decay coefficient: finite and not negative (b < 0 would be a pulse growing
            // after its peak; b of 1e308 overflows the form to NaN)
            let b: f64 = parts[2]
                .trim()
                .parse()
                .ok()
                .filter(|b: &f64| b.is_finite() && (0.0..=1e3).contains(b))
                .ok_or_else(|| bad(spec, "b must be a number in [0, 1000]"))?;
            Load::Friedlander {
                p: q(parts[0], PRESSURE)?,
                td: positive(q(parts[1], TIME)?, "Td")?,
                b,
            }
        }
        "threat" => crate::physics::blast::Threat::parse_spec(rest)
            .and_then(|t| t.reflected_pulse())
            .map_err(|e| bad(spec, e.to_string()))?
            .load(),
        "record" => recorded(spec, rest)?,
        "csv" => {
            let (t, p) = two_columns(rest, true).map_err(|e| bad(spec, e.to_string()))?;
            Load::sampled(t, p)
        }
        other => return Err(bad(spec, format!("unknown kind {other:?}"))),
    })
}

/// A quantity of the spec, in SI.
fn quantity(spec: &str, text: &str, dim: crate::units::Dim) -> Result<f64, LoadSpecError> {
    parse_quantity(text, dim).map_err(|e| bad(spec, e.to_string()))
}

/// `record:FILE:CHANNEL[@T0]`: a recorded channel in Pa from its shock front's top (or
/// from T0 after the trigger), as the load.
fn recorded(spec: &str, rest: &str) -> Result<Load, LoadSpecError> {
    let q = |text: &str, dim| quantity(spec, text, dim);
    let (file, chan) = rest
        .rsplit_once(':')
        .ok_or_else(|| bad(spec, "record takes FILE:CHANNEL[@T0]"))?;
    let (channel, t0) = match chan.split_once('@') {
        Some((c, t)) => (c, Some(q(t, TIME)?)),
        None => (chan, None),
    };
    let rec = crate::record::read_record(Path::new(file))?.record;
    let c = rec
        .channel(channel)
        .ok_or_else(|| bad(spec, format!("{file} has no channel {channel:?}")))?;
    let scale = if c.unit == "V" {
        c.sensitivity_pa_per_v.ok_or_else(|| {
            bad(
                spec,
                format!("channel {channel} is in volts without sensitivity_pa_per_v"),
            )
        })?
    } else {
        1.0
    };
    let trig = rec.trigger_sample();
    let fs = rec.sample_rate_hz();
    let (pa, arrival) = channel_pa(spec, file, &rec, channel, c, scale)?;
    let start = match t0 {
        Some(t) => {
            let k = trig as f64 + t * fs;
            if !(k >= 0.0 && k < pa.len() as f64) {
                return Err(bad(spec, format!("@{t} s lies outside the record")));
            }
            k.round() as usize
        }
        None => {
            let front = arrival.ok_or_else(|| {
                bad(
                    spec,
                    format!("no shock front on {channel}; give the start with @T0"),
                )
            })?;
            let a = front.index.floor().max(0.0) as usize;
            crate::analysis::pulse::rise_top(
                &pa,
                a,
                (crate::analysis::pulse::RISE_S * fs).round() as usize,
            )
        }
    };
    let t = (0..pa.len() - start).map(|i| i as f64 / fs).collect();
    let p = pa[start..].iter().map(|v| v.max(0.0)).collect();
    Ok(Load::sampled(t, p))
}

/// The channel in Pa with its shock front: a pressure channel conditioned as a reduction
/// conditions it, another by its pre-trigger mean and `scale` (Pa/V, or 1 for Pa).
fn channel_pa(
    spec: &str,
    file: &str,
    rec: &crate::record::Record,
    channel: &str,
    c: &crate::record::Channel,
    scale: f64,
) -> Result<(Vec<f64>, Option<crate::dsp::arrival::Front>), LoadSpecError> {
    let trig = rec.trigger_sample();
    let fs = rec.sample_rate_hz();
    // a pressure channel is conditioned as a reduction conditions it (its baseline
    // from the record's quiet part, its front anywhere: dsp::condition), so a load
    // read here is the load the reduction's models take; another channel (an
    // export's column in pascals) by its pre-trigger mean
    let conditioned = if c.kind == crate::record::ChannelKind::Pressure {
        let opts = crate::dsp::condition::ConditionOptions {
            window: crate::dsp::window::Window::Seconds(crate::dsp::condition::FALLBACK_WINDOW_S),
            products: crate::dsp::condition::Products::TRACES,
            pressures: Some(vec![channel.to_string()]),
            ..Default::default()
        };
        let cond = crate::dsp::condition::condition(rec, &opts)
            .map_err(|e| bad(spec, format!("{file}: {e}")))?;
        cond.pressures
            .into_iter()
            .find(|p| p.name == channel)
            .map(|p| (p.pa, p.arrival))
    } else {
        None
    };
    Ok(match conditioned {
        Some(x) => x,
        None => {
            let base = crate::dsp::baseline::pretrigger_mean(&c.samples, trig).unwrap_or(0.0);
            let pa: Vec<f64> = c
                .samples
                .iter()
                .map(|&v| (v as f64 - base) * scale)
                .collect();
            let from = usize::try_from(trig).unwrap_or(0).min(pa.len());
            let quiet = if from >= 16 {
                crate::dsp::arrival::mean_std(&pa[..from])
            } else {
                (0.0, 0.0)
            };
            let front = crate::dsp::arrival::first_front(
                &pa,
                from,
                quiet.0,
                quiet.1,
                crate::dsp::arrival::FrontScale::at(fs),
            );
            (pa, front)
        }
    })
}

/// Why a two-column text file was refused ([`two_columns`]).
#[derive(Debug, thiserror::Error)]
pub enum ColumnsError {
    #[error("cannot read {path}: {source}")]
    Read {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{path} line {line}: the first column must increase")]
    NotIncreasing { path: String, line: usize },
    #[error("{path} line {line}: expected two numbers, found {found:?}")]
    NotNumbers {
        path: String,
        line: usize,
        found: String,
    },
    #[error("{path}: fewer than two rows of numbers")]
    TooFew { path: String },
}

// a file the user named: unreadable or not two columns of numbers
crate::error::always_bad_input!(ColumnsError);

/// Two numeric columns of a text file (comma, semicolon or tab; `#` comments and a header
/// line allowed); with `increasing`, the first column must increase strictly.
pub fn two_columns(path: &str, increasing: bool) -> Result<(Vec<f64>, Vec<f64>), ColumnsError> {
    let text = crate::io::read_text(Path::new(path)).map_err(|source| ColumnsError::Read {
        path: path.to_string(),
        source,
    })?;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split([',', ';', '\t']).map(str::trim).collect();
        let nums = (cells.len() >= 2).then(|| (cells[0].parse::<f64>(), cells[1].parse::<f64>()));
        match nums {
            Some((Ok(a), Ok(b))) if a.is_finite() && b.is_finite() => {
                if increasing && x.last().is_some_and(|&l| a <= l) {
                    return Err(ColumnsError::NotIncreasing {
                        path: path.to_string(),
                        line: k + 1,
                    });
                }
                x.push(a);
                y.push(b);
            }
            _ if x.is_empty() => continue, // a header
            _ => {
                return Err(ColumnsError::NotNumbers {
                    path: path.to_string(),
                    line: k + 1,
                    found: line.to_string(),
                })
            }
        }
    }
    if x.len() < 2 {
        return Err(ColumnsError::TooFew {
            path: path.to_string(),
        });
    }
    Ok((x, y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs() {
        assert_eq!(
            parse("triangle:6MPa:1.1ms").unwrap(),
            Load::Triangle {
                p0: 6e6,
                t0: 1.1e-3
            }
        );
        assert_eq!(parse("step:1.3MPa").unwrap(), Load::Step { p: 1.3e6 });
        assert_eq!(
            parse("friedlander:1.2MPa:4ms:1.3").unwrap(),
            Load::Friedlander {
                p: 1.2e6,
                td: 4e-3,
                b: 1.3
            }
        );
        assert_eq!(
            parse("steps:2MPa@0,1MPa@1ms").unwrap(),
            Load::Steps {
                t: vec![0.0, 1e-3],
                p: vec![2e6, 1e6]
            }
        );
        for bad in [
            "triangle:6MPa",
            "triangle:6m:1ms",
            "pulse:1",
            "steps:1MPa@2ms,1MPa@1ms",
            "exponential:1MPa:-1ms",
            "threat:100kg@20m:underwater",
            "threat:100kg@0.3m",
            "threat:100kg",
        ] {
            assert!(parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_threat_is_its_reflected_friedlander() {
        use crate::physics::blast::{Burst, Threat};
        for (spec, burst) in [
            ("threat:100kg@20m", Burst::Surface),
            ("threat:100kg@20m:surface", Burst::Surface),
            ("threat:5kg-C4@3m:free-air", Burst::FreeAir),
        ] {
            let load = parse(spec).unwrap();
            let charge = spec.trim_start_matches("threat:");
            let charge = charge.split(':').next().unwrap();
            let b = Threat::parse(charge, burst).unwrap().parameters().unwrap();
            let Load::Friedlander { p, td, .. } = load else {
                panic!("{spec}: {load:?}");
            };
            assert_eq!(p, b.reflected_overpressure_pa);
            assert_eq!(td, b.positive_duration_s);
            assert!((load.impulse(td) / b.reflected_impulse_pa_s - 1.0).abs() < 1e-6);
        }
        let e = parse("threat:100kg@0.3m").unwrap_err().to_string();
        assert!(e.contains("outside the Kingery-Bulmash fits' range"), "{e}");
    }
}
