//! The shot that stands for a threat: the driver pressure and length, within the lab's tube,
//! whose reflected pulse at the target end has the target's peak and impulse.
//!
//! The lab's tube is a [`TubeSpec`] read as limits: the driver's gas, its largest pressure
//! and its longest length (`--driver helium:40bar:2m`: up to 40 bar, up to 2 m), and the
//! driven section as it is. The target is a peak reflected overpressure `P`, an impulse `I`
//! and the window `W` over which the impulse counts (a threat's positive phase; `2 I / P`,
//! the triangle's, when only `P:I` is given). A closed tube's end does not return to ambient
//! after the pulse (the gas stays in the tube), so the tube's impulse is counted over the
//! target's window from the shock's arrival, not over a positive phase of its own.
//!
//! 1. Ideal theory ([`crate::physics::exact::ideal_tube`]): the driver pressure whose
//!    reflected shock has `p5 - p1 = P`, and the driver length whose plateau (from the
//!    shock's arrival to the reflected rarefaction's, [`rarefaction_arrival`]) holds `I` at
//!    height `P`.
//! 2. The numerical tube (Lagrangian finite volumes, sampled at the DAQ's rate as a record
//!    is): the peak and the impulse of that setting; then the pressure goal given to ideal
//!    theory is corrected by the ratio of the target's peak to the run's (the rarefaction
//!    that overtakes the shock lowers the peak), and the driver's length scaled by the ratio
//!    of the impulses, until both lie within 2% or ten runs have been made; the best run
//!    is kept.
//!
//! A target the tube cannot reach is reported with the reason (the largest driver pressure
//! too low for the peak; the longest driver too short for the impulse; the shortest too long)
//! and the nearest setting the tube can make.

use super::{BuiltTube, TubeSpec, TubeSpecError};
use crate::physics::exact::ideal_tube::{ideal, rarefaction_arrival};
use crate::physics::gas::lagrangian::{estimate, run_within, sampled, TubeProblem, UPDATE_COST};
use crate::physics::work::Limits;
use crate::units::{parse_quantity, IMPULSE, PRESSURE, TIME};

/// What the shot must deliver at the target end.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Target {
    /// Peak reflected overpressure, Pa.
    pub peak_pa: f64,
    /// Impulse of the overpressure over the window, Pa s.
    pub impulse_pa_s: f64,
    /// From the arrival, s.
    pub window_s: f64,
    /// What it stands for ("100 kg TNT at 20 m, surface burst" or "1.3 MPa, 2.7 kPa s").
    pub what: String,
}

/// The shortest driver the search considers (a few cells of the tube).
pub const MIN_DRIVER_M: f64 = 0.01;
/// Within this of the target on both figures a run ends the search.
pub const CLOSE: f64 = 0.02;
/// Within this on both figures the target is reached (the 5%).
pub const REACHED: f64 = 0.05;
const RUNS: usize = 10;
/// The runs a search usually takes, and what it is admitted for before the first (each run
/// is admitted after that within what the ones before it left): the first, two for the
/// Jacobian, three Newton steps; 6 on the seed's tube with and without its nozzle. Each run
/// is estimated about twice high (the fastest waves of its initial state all the way), so
/// the estimate holds a search of all [`RUNS`] too, and one of 6 within a factor of 3.
const USUAL_RUNS: usize = 6;

impl Target {
    /// `threat:CHARGE@STANDOFF[:BURST]` (the threat's reflected peak and impulse over its
    /// positive phase) or `P:I[:W]` (e.g. `1.3MPa:2.7kPa.s`).
    pub fn parse(text: &str) -> Result<Target, TubeSpecError> {
        let bad = |problem: String| TubeSpecError::Invalid {
            flag: "match",
            text: text.to_string(),
            problem,
        };
        let threat = |e| TubeSpecError::Threat {
            flag: "match",
            text: text.to_string(),
            source: Box::new(e),
        };
        if let Some(spec) = text.strip_prefix("threat:") {
            let t = crate::physics::blast::Threat::parse_spec(spec).map_err(threat)?;
            let b = t.parameters().map_err(threat)?;
            return Ok(Target {
                peak_pa: b.reflected_overpressure_pa,
                impulse_pa_s: b.reflected_impulse_pa_s,
                window_s: b.positive_duration_s,
                what: t.describe(),
            });
        }
        let parts: Vec<&str> = text.split(':').collect();
        if !(parts.len() == 2 || parts.len() == 3) {
            return Err(bad(
                "expected threat:CHARGE@STANDOFF or P:I[:W], e.g. 1.3MPa:2.7kPa.s".into(),
            ));
        }
        let q = |t: &str, dim| {
            parse_quantity(t, dim).map_err(|e| TubeSpecError::Quantity {
                flag: "match",
                text: text.to_string(),
                source: Box::new(e),
            })
        };
        let peak_pa = q(parts[0], PRESSURE)?;
        let impulse_pa_s = q(parts[1], IMPULSE)?;
        if !(peak_pa > 0.0 && impulse_pa_s > 0.0 && peak_pa.is_finite() && impulse_pa_s.is_finite())
        {
            return Err(bad("the peak and the impulse must be positive".into()));
        }
        let window_s = match parts.get(2) {
            Some(w) => q(w, TIME)?,
            None => 2.0 * impulse_pa_s / peak_pa,
        };
        if !(window_s > 0.0 && window_s <= 1.0) {
            return Err(bad("the window must be positive and at most 1 s".into()));
        }
        if impulse_pa_s > peak_pa * window_s {
            return Err(bad(format!(
                "an impulse of {impulse_pa_s} Pa s cannot come from a peak of {peak_pa} Pa within {window_s} s"
            )));
        }
        Ok(Target {
            peak_pa,
            impulse_pa_s,
            window_s,
            what: format!("{} MPa, {} Pa s", peak_pa / 1e6, impulse_pa_s),
        })
    }
}

/// A driver setting.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Setting {
    pub driver_pa: f64,
    pub driver_m: f64,
}

/// One run of the numerical tube at a setting: its peak overpressure at the end (sampled)
/// and its impulse over the target's window from the arrival.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Trial {
    pub setting: Setting,
    pub peak_pa: f64,
    pub impulse_pa_s: f64,
    /// (numerical - target) / target.
    pub peak_error: f64,
    pub impulse_error: f64,
    /// The start of the pulse at the end (the sampled interval in which it rose above 1% of
    /// the target's peak), s from the diaphragm's burst: the window counts from here.
    pub arrival_s: f64,
    /// The run's work in the limits' cell updates.
    #[serde(skip)]
    pub updates: f64,
}

impl Trial {
    fn worst(&self) -> f64 {
        self.peak_error.abs().max(self.impulse_error.abs())
    }
}

/// The answer.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Match {
    pub target: Target,
    /// Ideal theory's setting, and its errors on the numerical tube (the first trial).
    pub ideal: Setting,
    /// Every numerical run, in order.
    pub trials: Vec<Trial>,
    /// The run nearest the target (the largest of its two errors the least).
    pub best: Trial,
    /// Both figures within 5%.
    pub reached: bool,
    /// Why not, when not.
    pub reason: Option<String>,
    /// The work of every run, in the limits' cell updates (what the up-front estimate
    /// bounds).
    pub updates: f64,
}

/// The driver pressure (within `p_max`) whose ideal reflected overpressure is `p_over`, or
/// `None` when even `p_max` falls short.
fn ideal_pressure(spec: &Lab, p_over: f64) -> Option<f64> {
    let p5 =
        |p4: f64| ideal(spec.g4, p4, spec.t4, spec.g1, spec.p1, spec.t1).map(|i| i.p5_pa - spec.p1);
    if p5(spec.p4_max)? < p_over {
        return None;
    }
    // log-bisection between just above the driven pressure and the largest
    let (lo, hi) = ((spec.p1 * (1.0 + 1e-9)).ln(), spec.p4_max.ln());
    let x = crate::numerics::optimize::bisect(|x| p_over - p5(x.exp()).unwrap_or(0.0), lo, hi);
    Some(x.exp())
}

/// Ideal theory's plateau at the end (the reflected rarefaction's arrival after the
/// shock's) for a driver of `l4` at `p4`; infinite when the theory cannot follow the head
/// (the reflected shock meets the contact first: a long driver).
fn plateau(spec: &Lab, p4: f64, l4: f64) -> f64 {
    let Some(id) = ideal(spec.g4, p4, spec.t4, spec.g1, spec.p1, spec.t1) else {
        return 0.0;
    };
    let a1 = (spec.g1.gamma * spec.g1.r * spec.t1).sqrt();
    let arrive = spec.l_driven / (id.shock_mach * a1);
    match rarefaction_arrival(
        spec.g4,
        p4,
        spec.t4,
        l4,
        spec.g1,
        spec.p1,
        spec.t1,
        spec.l_driven,
    ) {
        Some(t) => (t - arrive).max(0.0),
        None => f64::INFINITY,
    }
}

/// The driver length (within the lab's) whose ideal plateau lasts `d`.
fn ideal_length(spec: &Lab, p4: f64, d: f64) -> f64 {
    if plateau(spec, p4, spec.l4_max) <= d {
        return spec.l4_max;
    }
    if plateau(spec, p4, MIN_DRIVER_M) >= d {
        return MIN_DRIVER_M;
    }
    let x = crate::numerics::optimize::bisect(
        |x| d - plateau(spec, p4, x.exp()),
        MIN_DRIVER_M.ln(),
        spec.l4_max.ln(),
    );
    x.exp()
}

/// The lab's tube as limits.
struct Lab {
    g4: crate::physics::exact::ideal_tube::Gas,
    p4_max: f64,
    l4_max: f64,
    t4: f64,
    g1: crate::physics::exact::ideal_tube::Gas,
    p1: f64,
    t1: f64,
    /// Nozzle and driven section: the shock's run to the end.
    l_driven: f64,
}

/// Run the numerical tube at `s` and measure it against `target`.
fn trial(
    spec: &TubeSpec,
    lab: &Lab,
    target: &Target,
    s: Setting,
    rate: f64,
    limits: &Limits,
) -> Result<Trial, MatchError> {
    let b: BuiltTube = spec.build_with(Some(s.driver_pa), Some(s.driver_m))?;
    // long enough for a shock slowed by the rarefaction that overtakes it, and the window
    let t_end = 1.5 * b.arrival_s() + target.window_s;
    let problem = TubeProblem {
        tube: b.tube.clone(),
        t_end,
        gauges: Vec::new(),
    };
    let r = run_within(&problem, limits).map_err(MatchError::Gas)?;
    let spent = r.steps as f64 * b.tube.column.cells.len() as f64 * UPDATE_COST;
    let (ts, pa) = sampled(&r.t_s, &r.end_pa, rate, t_end);
    let over: Vec<f64> = pa.iter().map(|p| p - lab.p1).collect();
    let start = over
        .iter()
        .position(|&o| o > 0.01 * target.peak_pa)
        .ok_or_else(|| {
            MatchError::Run(format!(
                "at driver {:.4} MPa, {:.3} m the pulse at the end stayed below 1% of the target's {:.4} MPa within {t_end:.4} s: the target is out of this tube's reach",
                s.driver_pa / 1e6,
                s.driver_m,
                target.peak_pa / 1e6
            ))
        })?;
    // each sample stands for the interval that ended at it
    let t0 = ts[start] - 1.0 / rate;
    let (mut peak, mut impulse) = (0.0f64, 0.0);
    for (t, o) in ts.iter().zip(&over).skip(start) {
        if *t > t0 + target.window_s + 0.5 / rate {
            break;
        }
        peak = peak.max(*o);
        impulse += o / rate;
    }
    Ok(Trial {
        setting: s,
        peak_pa: peak,
        impulse_pa_s: impulse,
        peak_error: peak / target.peak_pa - 1.0,
        impulse_error: impulse / target.impulse_pa_s - 1.0,
        arrival_s: t0,
        updates: spent,
    })
}

/// Why a match could not be run at all (a target out of reach is a [`Match`] with
/// `reached` false, not an error).
#[derive(Debug, thiserror::Error)]
pub enum MatchError {
    #[error(transparent)]
    Spec(#[from] TubeSpecError),
    /// The tube's run failed (refused past its limits, or stalled).
    #[error("the numerical tube: {0}")]
    Gas(#[source] crate::physics::exact::gas_riemann::GasError),
    /// The run gave nothing to match.
    #[error("the numerical tube: {0}")]
    Run(String),
}

impl crate::error::Blame for MatchError {
    fn is_bad_input(&self) -> bool {
        match self {
            MatchError::Spec(e) => e.is_bad_input(),
            // as the gas solver answers for its error (a run past its limits names them)
            MatchError::Gas(e) => e.is_bad_input(),
            MatchError::Run(_) => true,
        }
    }
}

/// Find the setting of `spec`'s tube (its driver pressure and length as the largest) whose
/// pulse at the end matches `target`, sampled at `rate`.
pub fn find(
    spec: &TubeSpec,
    target: &Target,
    rate: f64,
    limits: &Limits,
) -> Result<Match, MatchError> {
    // a pulse shorter than two samples cannot be measured, so no run can match it (a
    // 100 MPa peak with 1 Pa s lasts 20 ns: the nearest setting's figures were 0 "within
    // 0.000 ms", and its printed --t-end ended before the shock came)
    let samples = target.window_s * rate;
    if samples.is_nan() || samples < 2.0 {
        return Err(MatchError::Spec(TubeSpecError::Invalid {
            flag: "match",
            text: target.what.clone(),
            problem: format!(
                "a positive phase of {:.3e} s (twice the impulse over the peak, or the window given) is shorter than two samples at {rate} Hz: no shot's pulse can be measured against it (check the impulse's unit: Pa s, kPa s)",
                target.window_s
            ),
        }));
    }
    let lab = lab_of(spec)?;
    // 1. ideal theory
    let (first, mut reason) = ideal_first(&lab, target);
    // 2. the numerical tube: the search's every run admitted up front, each as the first
    // (issue 49: the limit held per run, and a search ran 243 s before "out of reach")
    admit_search(spec, target, first, limits)?;
    let trials = search(spec, &lab, target, rate, limits, first)?;
    let best = *trials
        .iter()
        .min_by(|a, b| a.worst().total_cmp(&b.worst()))
        .ok_or_else(|| MatchError::Run("no run".into()))?;
    let reached = best.worst() <= REACHED;
    let trials_updates = trials.iter().map(|t| t.updates).sum();
    if !reached && reason.is_none() {
        reason = Some(why_missed(&lab, target, &best, &trials));
    }
    Ok(Match {
        target: target.clone(),
        ideal: first,
        trials,
        best,
        reached,
        reason,
        updates: trials_updates,
    })
}

/// The bench's gases, limits and lengths; a driver shorter than [`MIN_DRIVER_M`] is refused.
fn lab_of(spec: &TubeSpec) -> Result<Lab, MatchError> {
    let (g4, p4_max, l4_max, t4) = spec.driver_section()?;
    let (g1, p1, l1, t1) = spec.driven_section()?;
    let ln = spec.build()?.ln;
    if l4_max < MIN_DRIVER_M {
        return Err(TubeSpecError::Invalid {
            flag: "driver",
            text: spec.driver.clone(),
            problem: format!("a driver shorter than {MIN_DRIVER_M} m cannot be matched"),
        }
        .into());
    }
    Ok(Lab {
        g4,
        p4_max,
        l4_max,
        t4,
        g1,
        p1,
        t1,
        l_driven: ln + l1,
    })
}

/// Ideal theory's setting for the target, and why the target is out of its reach when the
/// largest driver pressure cannot reflect its peak (the search then starts from that pressure).
fn ideal_first(lab: &Lab, target: &Target) -> (Setting, Option<String>) {
    let Lab {
        g4,
        p4_max,
        t4,
        g1,
        p1,
        t1,
        ..
    } = *lab;
    let mut reason = None;
    let p4 = match ideal_pressure(lab, target.peak_pa) {
        Some(p) => p,
        None => {
            reason = Some(format!(
                "the largest driver pressure ({:.4} MPa) reflects at most {:.4} MPa over the driven gas in ideal theory, below the target's {:.4} MPa",
                p4_max / 1e6,
                ideal(g4, p4_max, t4, g1, p1, t1).map_or(0.0, |i| i.p5_pa - p1) / 1e6,
                target.peak_pa / 1e6
            ));
            p4_max
        }
    };
    let l4 = ideal_length(lab, p4, target.impulse_pa_s / target.peak_pa);
    (
        Setting {
            driver_pa: p4,
            driver_m: l4,
        },
        reason,
    )
}

/// A setting as the shot is printed ([`TubeSpec::command_with`]: 1 Pa, 0.01 mm): every run
/// is made at a setting that the printed command gives back, so the shot fired as printed
/// is the run reported (issue 49).
pub fn printable(s: Setting) -> Setting {
    Setting {
        driver_pa: s.driver_pa.round(),
        driver_m: (s.driver_m * 1e5).round() / 1e5,
    }
}

/// Newton's method on the logarithms of the driver's pressure and length from `first`, the
/// residuals the logarithms of the peak's and the impulse's ratios to the target, the Jacobian
/// from two runs 15% off the first and Broyden's update after; every run tried, in order.
fn search(
    spec: &TubeSpec,
    lab: &Lab,
    target: &Target,
    rate: f64,
    limits: &Limits,
    first: Setting,
) -> Result<Vec<Trial>, MatchError> {
    let Lab {
        p4_max, l4_max, p1, ..
    } = *lab;
    let (p4, l4) = (first.driver_pa, first.driver_m);
    let lo = [(p1 * 1.01).ln(), MIN_DRIVER_M.ln()];
    let hi = [p4_max.ln(), l4_max.ln()];
    let clamp = |x: [f64; 2]| [x[0].clamp(lo[0], hi[0]), x[1].clamp(lo[1], hi[1])];
    let mut trials: Vec<Trial> = Vec::new();
    let run = |x: [f64; 2], trials: &mut Vec<Trial>| -> Result<[f64; 2], MatchError> {
        let s = printable(Setting {
            driver_pa: x[0].exp(),
            driver_m: x[1].exp(),
        });
        // the search as a whole within the limits: each run may spend what the runs
        // before it left
        let spent: f64 = trials.iter().map(|t| t.updates).sum();
        let left = Limits {
            max_cell_updates: limits.max_cell_updates - spent,
            ..*limits
        };
        let t = trial(spec, lab, target, s, rate, &left)?;
        trials.push(t);
        Ok([
            (t.peak_pa.max(1e-3) / target.peak_pa).ln(),
            (t.impulse_pa_s.max(1e-9) / target.impulse_pa_s).ln(),
        ])
    };
    let mut x = clamp([p4.ln(), l4.ln()]);
    let mut r = run(x, &mut trials)?;
    let h = 1.15f64.ln();
    let mut jac = [[0.0; 2]; 2];
    for k in 0..2 {
        if trials.last().is_some_and(|t| t.worst() <= CLOSE) {
            break;
        }
        let mut xk = x;
        // step inwards from a bound
        xk[k] = if x[k] + h <= hi[k] {
            x[k] + h
        } else {
            x[k] - h
        };
        let rk = run(xk, &mut trials)?;
        for i in 0..2 {
            jac[i][k] = (rk[i] - r[i]) / (xk[k] - x[k]);
        }
    }
    while trials.len() < RUNS && trials.iter().all(|t| t.worst() > CLOSE) {
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        if det.abs() <= 1e-12 || det.is_nan() {
            break;
        }
        let mut dx = [
            -(jac[1][1] * r[0] - jac[0][1] * r[1]) / det,
            -(-jac[1][0] * r[0] + jac[0][0] * r[1]) / det,
        ];
        // at most a factor of 3 a step
        let big = dx[0].abs().max(dx[1].abs());
        if big > 3f64.ln() {
            dx = [dx[0] * 3f64.ln() / big, dx[1] * 3f64.ln() / big];
        }
        let xn = clamp([x[0] + dx[0], x[1] + dx[1]]);
        let step = [xn[0] - x[0], xn[1] - x[1]];
        if step[0].abs() < 1e-6 && step[1].abs() < 1e-6 {
            break; // held at a limit
        }
        let rn = run(xn, &mut trials)?;
        // Broyden: J += ((dr - J dx) dx^T) / (dx^T dx)
        let dr = [rn[0] - r[0], rn[1] - r[1]];
        let n2 = step[0] * step[0] + step[1] * step[1];
        for i in 0..2 {
            let e = dr[i] - (jac[i][0] * step[0] + jac[i][1] * step[1]);
            for k in 0..2 {
                jac[i][k] += e * step[k] / n2;
            }
        }
        x = xn;
        r = rn;
    }
    Ok(trials)
}

/// The search's work before it starts: [`USUAL_RUNS`] runs of the tube at the first setting
/// (its window as [`trial`] takes it), refused past `limits` with the estimate in the message.
fn admit_search(
    spec: &TubeSpec,
    target: &Target,
    first: Setting,
    limits: &Limits,
) -> Result<(), MatchError> {
    let s = printable(first);
    let b = spec.build_with(Some(s.driver_pa), Some(s.driver_m))?;
    let problem = TubeProblem {
        t_end: 1.5 * b.arrival_s() + target.window_s,
        tube: b.tube,
        gauges: Vec::new(),
    };
    let (updates, bytes) = estimate(&problem);
    crate::physics::work::admit(
        &format!(
            "a search of about {USUAL_RUNS} shock-tube runs of {} cells (at most {RUNS}, each within what the runs before it left)",
            problem.tube.column.cells.len()
        ),
        updates * USUAL_RUNS as f64,
        bytes,
        limits,
        "use fewer --cells",
    )
    .map_err(|e| MatchError::Gas(e.into()))
}

/// Why the best run missed the target by more than [`REACHED`]: a limit of the bench that
/// held the search, a pulse the tube cannot shape, or a search that ran out of runs.
fn why_missed(lab: &Lab, target: &Target, best: &Trial, trials: &[Trial]) -> String {
    let (p4_max, l4_max) = (lab.p4_max, lab.l4_max);
    let at = |v: f64, lim: f64| (v / lim - 1.0).abs() < 1e-6;
    if at(best.setting.driver_pa, p4_max) && best.peak_error < -REACHED {
        format!(
            "the largest driver pressure ({:.4} MPa) gives a peak of {:.4} MPa on the numerical tube, below the target's {:.4} MPa",
            p4_max / 1e6,
            best.peak_pa / 1e6,
            target.peak_pa / 1e6
        )
    } else if at(best.setting.driver_m, l4_max) && best.impulse_error < -REACHED {
        format!(
            "a positive phase too long for the driver: the longest ({l4_max} m) delivers {:.1} Pa s of the target's {:.1} within its {:.3} ms",
            best.impulse_pa_s,
            target.impulse_pa_s,
            target.window_s * 1e3
        )
    } else if at(best.setting.driver_m, MIN_DRIVER_M) && best.impulse_error > REACHED {
        format!(
            "a pulse too short for the tube: even a {MIN_DRIVER_M} m driver delivers {:.1} Pa s, above the target's {:.1}",
            best.impulse_pa_s, target.impulse_pa_s
        )
    } else if let Some(min_i) = trials
        .iter()
        .filter(|t| t.peak_error.abs() <= REACHED)
        .map(|t| t.impulse_pa_s)
        .min_by(f64::total_cmp)
        .filter(|&i| i > target.impulse_pa_s * (1.0 + REACHED))
    {
        format!(
            "a pulse too sharp for the tube: at the target's peak it delivered at least {min_i:.1} Pa s within the {:.3} ms window, against the target's {:.1} (the gas behind a tube's shock does not decay as a free-air blast's does, and a closed tube's end stays above ambient)",
            target.window_s * 1e3,
            target.impulse_pa_s
        )
    } else {
        format!(
            "the search did not come within 5% in {} runs (peak {:+.1}%, impulse {:+.1}%)",
            trials.len(),
            best.peak_error * 100.0,
            best.impulse_error * 100.0
        )
    }
}
