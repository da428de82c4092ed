//! The tube as text: what `blastlab tube` and `blastlab tube --match` print (the CLI prints
//! this and nothing of its own), the same values as their `--json`.

#![warn(missing_docs)]

use crate::lab::tube::end_wall::ReflectedPhase;
use crate::lab::tube::matching::Match;
use crate::lab::tube::BuiltTube;
use crate::physics::gas::lagrangian::TubeRun;

/// The tube's figures as a person reads them: the warnings, ideal theory's states and
/// times, the numerical run's reflected peak, positive phase and impulse at the end wall.
pub fn run(
    b: &BuiltTube,
    r: &TubeRun,
    ph: &ReflectedPhase,
    t_end: f64,
    warnings: &[String],
) -> String {
    let mut o = String::new();
    let id = b.ideal;
    for w in warnings {
        say!(o, "warning: {w}");
    }
    say!(
        o,
        "ideal (constant section): Ms {:.4}, p2 {:.4} MPa, u2 {:.1} m/s, T2 {:.1} K, p5 {:.4} MPa, shock at the end {:.3} ms, reflected rarefaction {}",
        id.shock_mach,
        id.p2_pa / 1e6,
        id.u2_m_s,
        id.t2_k,
        id.p5_pa / 1e6,
        b.arrival_s() * 1e3,
        match b.rarefaction_arrival_s {
            Some(t) => format!("at {:.3} ms", t * 1e3),
            None => "beyond ideal theory (the reflected shock meets the contact first)".into(),
        }
    );
    say!(
        o,
        "numerical ({} cells, {} steps, to {:.3} ms): peak reflected {:.4} MPa (overpressure {:.4} MPa), positive phase {}, impulse {:.1} Pa s",
        b.tube.column.cells.len(),
        r.steps,
        t_end * 1e3,
        ph.peak / 1e6,
        (ph.peak - b.p1) / 1e6,
        match (ph.duration, ph.complete) {
            (Some(d), true) => format!("{:.3} ms", d * 1e3),
            (Some(d), false) => format!("> {:.3} ms (still positive at the window's end)", d * 1e3),
            _ => "none in the window".to_string(),
        },
        ph.impulse
    );
    o
}

/// A match as a person reads it: the target, ideal theory's setting, every numerical run
/// with its errors, ideal theory's errors on the numerical tube, and the shot to fire
/// (`setting`, a `blastlab tube` command) on the tube of `cells` cells.
pub fn matched(m: &Match, setting: &str, cells: usize) -> String {
    let mut o = String::new();
    say!(
        o,
        "target: {}: reflected overpressure {:.4} MPa, impulse {:.1} Pa s within {:.3} ms of the arrival",
        m.target.what,
        m.target.peak_pa / 1e6,
        m.target.impulse_pa_s,
        m.target.window_s * 1e3
    );
    say!(
        o,
        "ideal theory: driver {:.4} bar, {:.4} m (p5 - p1 at the target; the plateau to the reflected rarefaction holds the impulse)",
        m.ideal.driver_pa / 1e5,
        m.ideal.driver_m
    );
    for (k, t) in m.trials.iter().enumerate() {
        say!(
            o,
            "  numerical run {}: driver {:.4} bar, {:.4} m: peak {:.4} MPa ({:+.1}%), impulse {:.1} Pa s ({:+.1}%)",
            k + 1,
            t.setting.driver_pa / 1e5,
            t.setting.driver_m,
            t.peak_pa / 1e6,
            t.peak_error * 100.0,
            t.impulse_pa_s,
            t.impulse_error * 100.0
        );
    }
    if let Some(first) = m.trials.first() {
        say!(
            o,
            "ideal theory's setting on the numerical tube: peak {:+.1}%, impulse {:+.1}%",
            first.peak_error * 100.0,
            first.impulse_error * 100.0
        );
    }
    say!(
        o,
        "the shot: {setting} (numerical tube, {cells} cells: peak {:+.1}%, impulse {:+.1}%)",
        m.best.peak_error * 100.0,
        m.best.impulse_error * 100.0
    );
    o
}
