//! The pressure channels' checks: dead, without a front, and where P1 and P2 sit against
//! each other and the rod's gauges (the module doc of [`super`]).

use super::*;

/// The evidence that a channel without a front holds a signal: its largest excursion from
/// the baseline, when more than [`NO_FRONT_SIGMAS`] times its noise (a channel of noise only
/// gives `None`: it is disconnected, not without a front). The noise is the smaller of the
/// quiet part's and that of the channel's stillest stretch (its quietest block of four level
/// spans, at least 64 samples): where no quiet part precedes the signal, the one read
/// holds the signal itself.
pub(super) fn no_front(x: &[f64], noise: f64, fs: f64) -> Option<String> {
    let (i, e) =
        x.iter().enumerate().fold(
            (0, 0.0f64),
            |(k, e), (i, v)| if v.abs() > e { (i, v.abs()) } else { (k, e) },
        );
    let block = (4 * crate::dsp::arrival::FrontScale::at(fs).level).max(64);
    let stillest = x
        .chunks_exact(block)
        .map(|c| crate::dsp::arrival::mean_std(c).1)
        .fold(f64::INFINITY, f64::min);
    let noise = noise.min(stillest);
    let ratio = e / noise;
    (noise > 0.0 && ratio > NO_FRONT_SIGMAS).then(|| {
        format!(
            "no front found, though it moves {ratio:.0} times its quiet noise from its baseline ({:.3} ms into the record)",
            i as f64 / fs * 1e3
        )
    })
}

/// The pressure channels: dead or without a front (`unusable`, the first of the two
/// returned), and where they sit: P2 (`upstream`) must see the incident shock before P1
/// (`face`), and P1 its load before the rod's gauges in their place (those not in
/// `wrong_gauges`); the channels found in the wrong place, the second.
pub(super) fn pressure_checks<'a>(
    g: &[GaugeView],
    p: &[PressureView<'a>],
    (face, upstream): (&str, &str),
    fs: f64,
    wrong_gauges: &[usize],
    findings: &mut Vec<Finding>,
) -> (Vec<String>, Vec<&'a str>) {
    let us = |samples: f64| samples / fs * 1e6;
    let tol = crate::dsp::arrival::FrontScale::at(fs).level as f64;
    let mut unusable = Vec::new();
    for v in p {
        if v.dead {
            unusable.push(v.name.to_string());
            findings.push(Finding::new(
                v.name,
                Verdict::Dead,
                Action::Dropped,
                "fewer than three distinct values over the record (a flat line)".into(),
            ));
        } else if v.front.is_none() {
            unusable.push(v.name.to_string());
            findings.push(match no_front(v.x, v.noise, fs) {
                Some(evidence) => Finding::new(
                    v.name,
                    Verdict::NoFront,
                    Action::Dropped,
                    format!("{evidence}: its arrival, peak and impulse are not read"),
                ),
                None => Finding::new(
                    v.name,
                    Verdict::Disconnected,
                    Action::Dropped,
                    "no front above its quiet noise anywhere in the record".into(),
                ),
            });
        }
    }
    let find = |name: &str| {
        p.iter()
            .find(|v| v.name == name && !v.dead && v.front.is_some())
    };
    let (pf, pu) = (find(face), find(upstream));
    let mut wrong_pressures: Vec<&str> = Vec::new();
    if let (Some(a), Some(b)) = (pf, pu) {
        let (fa, fb) = (a.front.unwrap_or(0.0), b.front.unwrap_or(0.0));
        // P2 sits 45 mm upstream (RECORDS.md): the incident shock reaches it 45 mm / U
        // before P1, more than a level span for any shock slower than Mach 10
        if fb > fa - tol {
            // which of the two holds the other's signal the data cannot say when no gauge
            // carries a pressure: both are named
            wrong_pressures.push(b.name);
            findings.push(Finding::new(
                b.name,
                Verdict::WrongPlace,
                Action::Refused,
                format!(
                    "its first front comes {:+.1} us from {}'s, but it sits 45 mm upstream and sees the incident shock first (or the record starts after that shock: no quiet part before it)",
                    us(fb - fa),
                    a.name
                ),
            ));
            if wrong_gauges.is_empty() {
                wrong_pressures.push(a.name);
                findings.push(Finding::new(
                    a.name,
                    Verdict::WrongPlace,
                    Action::Refused,
                    format!(
                        "its first front comes {:+.1} us from {}'s, which sits upstream of the face and should see the shock first",
                        us(fa - fb),
                        b.name
                    ),
                ));
            }
        }
    }
    // the rod's front from the gauges in their place
    let mut placed: Vec<f64> = g
        .iter()
        .enumerate()
        .filter(|(k, v)| !v.dead && !wrong_gauges.contains(k))
        .filter_map(|(_, v)| v.front)
        .collect();
    let placed_front = (!placed.is_empty()).then(|| median_of(&mut placed));
    if let (Some(a), Some(f)) = (pf, placed_front) {
        let fa = a.front.unwrap_or(0.0);
        // a gauge carrying a pressure while P1 reads the rod's front: the two swapped
        let p2_wrong = wrong_pressures.contains(&upstream);
        let swapped_with_gauge = !wrong_gauges.is_empty() && !p2_wrong && fa > f - tol;
        if swapped_with_gauge {
            wrong_pressures.push(a.name);
            findings.push(Finding::new(
                a.name,
                Verdict::WrongPlace,
                Action::Refused,
                format!(
                    "its first front comes with the rod's gauges' ({:+.1} us), not before them as the face's load does: a gauge-shaped signal on a pressure channel",
                    us(fa - f)
                ),
            ));
        } else if f < fa - tol && wrong_gauges.is_empty() {
            wrong_pressures.push(a.name);
            findings.push(Finding::new(
                a.name,
                Verdict::WrongPlace,
                Action::Refused,
                format!(
                    "its first front comes {:.1} us after the rod's gauges', but the face is loaded before the rod",
                    us(fa - f)
                ),
            ));
        }
    }

    (unusable, wrong_pressures)
}

/// The refusal when channels sit in the wrong place: two of them look swapped, or they are
/// named.
pub(super) fn misplaced_refusal(names: &[&str]) -> String {
    if names.len() == 2 {
        format!(
            "{} and {} look swapped (see their verdicts); check the wiring, or state each channel's status in the metadata (channel.NAME.status)",
            names[0], names[1]
        )
    } else {
        format!(
            "{} in the wrong place (see the verdicts); check the wiring, or state the channel's status in the metadata (channel.NAME.status)",
            names.join(", ")
        )
    }
}
