//! The numerical tube's answer at its end wall, as the shot planner states it: the reflected
//! pulse's positive phase against the driven gas's ambient pressure, and what says the
//! numbers are not to be believed.
//!
//! The phase here is a planner's, not a record's ([`crate::analysis::pulse::positive_phase`]
//! reads a measured history): it starts at the first rise above 1% of the ideal reflected
//! overpressure p5 - p1 (a model's history has no noise to rise through, and ideal theory
//! gives the scale before the run), it may still be open at the window's end (`complete`
//! false, the duration then a lower bound), and each sample stands for the interval that
//! ended at it, as the tube's DAQ-like sampling
//! ([`crate::physics::gas::lagrangian::sampled`]) averages over it.

/// The positive phase of a pressure history against ambient p1 (the peak is that of the
/// sampled record: the Lagrangian reflection's start-up spike, a cell wide and a microsecond
/// long, is averaged as a DAQ would): the peak, when it starts (the first rise above 1% of
/// `scale`), how long it lasts (None when it never starts; `complete` false when still
/// positive at the end) and its impulse (rectangle rule over the samples, each standing for
/// the interval that ended at it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReflectedPhase {
    pub peak: f64,
    pub duration: Option<f64>,
    pub complete: bool,
    pub impulse: f64,
}

/// The positive phase of the overpressure `pa - p1` sampled at `t_s` ([`ReflectedPhase`]),
/// started by a rise above 1% of `scale`, open at `t_end` when it never falls back.
pub fn reflected_phase(t_s: &[f64], pa: &[f64], p1: f64, scale: f64, t_end: f64) -> ReflectedPhase {
    let mut t_prev = 0.0;
    let (mut peak, mut start, mut stop, mut impulse) = (p1, None, None, 0.0);
    for (&t, &p) in t_s.iter().zip(pa) {
        let over = p - p1;
        if start.is_none() && over > 0.01 * scale {
            start = Some(t_prev);
        }
        if start.is_some() && stop.is_none() {
            if over <= 0.0 {
                stop = Some(t);
            } else {
                impulse += over * (t - t_prev);
            }
        }
        peak = peak.max(p);
        t_prev = t;
    }
    ReflectedPhase {
        peak,
        duration: start.map(|s| stop.unwrap_or(t_end) - s),
        complete: stop.is_some(),
        impulse,
    }
}

/// What says the numerical tube is not to be believed. The reflected pressure of a constant
/// section cannot exceed ideal theory's p5 by much (a nozzle's contraction raises it by tens
/// of percent, seed Sec 5.2); twice p5 or more is the solver's, not the gas's. Seen at an
/// extreme pressure ratio (helium 1e4 bar on air 1e-3 bar: 114 MPa against p5 = 0.081
/// MPa), where one Lagrangian cell of the driver outweighs the driven cells beside it a
/// million times and cannot expand as the rarefaction asks, so it drives the air like a
/// piston (issue 31 case 9).
pub fn trust_warnings(b: &super::BuiltTube, peak_pa: f64) -> Vec<String> {
    let p5 = b.ideal.p5_pa;
    if peak_pa.is_nan() || peak_pa <= 2.0 * p5 {
        return Vec::new();
    }
    let c = &b.tube.column;
    let mass = |i: usize| c.cells[i].rho * c.widths[i];
    let ratio = (1..c.cells.len())
        .map(|i| {
            let (a, b) = (mass(i - 1), mass(i));
            a.max(b) / a.min(b)
        })
        .fold(1.0, f64::max);
    vec![format!(
        "the numerical peak ({:.4} MPa) is {:.0} times ideal theory's p5 ({:.4} MPa): not to be believed; neighbouring cells' masses differ up to {ratio:.1e} times (the driver's cells cannot expand as its rarefaction asks): lower the pressure ratio",
        peak_pa / 1e6,
        peak_pa / p5,
        p5 / 1e6
    )]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rectangle of 1 MPa over ambient, ten samples long: it starts at the sample before the
    /// rise (the jump came within that interval), ends at the first sample back at ambient,
    /// and its impulse is ten intervals of 1 MPa; one still high at the end is open.
    #[test]
    fn a_rectangle_at_the_wall() {
        let dt = 1.6e-6;
        let t: Vec<f64> = (1..=40).map(|k| k as f64 * dt).collect();
        let p1 = 1e5;
        let pa: Vec<f64> = (1..=40)
            .map(|k| if (11..=20).contains(&k) { p1 + 1e6 } else { p1 })
            .collect();
        let ph = reflected_phase(&t, &pa, p1, 1e6, 40.0 * dt);
        assert!(ph.complete);
        assert_eq!(ph.peak, p1 + 1e6);
        assert!((ph.duration.unwrap() / (11.0 * dt) - 1.0).abs() < 1e-9);
        assert!((ph.impulse / (10.0 * 1e6 * dt) - 1.0).abs() < 1e-9);
        let open: Vec<f64> = (1..=40)
            .map(|k| if k >= 31 { p1 + 1e6 } else { p1 })
            .collect();
        let ph = reflected_phase(&t, &open, p1, 1e6, 40.0 * dt);
        assert!(!ph.complete);
        // from the sample before the rise (30 dt) to the window's end (40 dt): a lower bound
        assert!((ph.duration.unwrap() / (10.0 * dt) - 1.0).abs() < 1e-9);
        // a rise of less than 1% of the scale starts nothing
        let ripple: Vec<f64> = pa.iter().map(|p| p1 + (p - p1) * 0.005).collect();
        assert_eq!(
            reflected_phase(&t, &ripple, p1, 1e6, 40.0 * dt).duration,
            None
        );
    }
}
