//! The blasts of a scenario: the numerical tube or an analytic pulse at the face.

use super::{input, quantity, BlastSpec, ScenarioError};
use crate::physics::exact::ideal_tube::{gas, shock_for_reflected};
use crate::physics::gas::lagrangian::{run_within as run_tube, TubeProblem};
use crate::physics::load::Load;
use crate::units::{PRESSURE, TEMPERATURE, TIME};

/// A blast, run: the overpressures at P1, P2 and on the face over time (s from the
/// diaphragm's opening, or from the pulse's origin).
pub(super) enum Blast {
    /// Values held over each step of the numerical tube, step k ending at `t_end[k]`.
    Tube {
        t_end: Vec<f64>,
        p1: Vec<f64>,
        p2: Vec<f64>,
        face: Vec<f64>,
    },
    Pulse {
        load: Load,
        t_face: f64,
        t_inc: f64,
        t_ref: f64,
        incident_ratio: f64,
    },
}

impl Blast {
    /// When P2 (or, `on_p1`, P1 at the face) first exceeds `level`.
    pub(super) fn trigger_on(&self, level: f64, on_p1: bool) -> Option<f64> {
        match self {
            Blast::Tube { t_end, p1, p2, .. } => {
                let p = if on_p1 { p1 } else { p2 };
                let k = p.iter().position(|&p| p > level)?;
                Some(if k == 0 { 0.0 } else { t_end[k - 1] })
            }
            Blast::Pulse { load, t_face, .. } if on_p1 => (load.at(0.0) > level).then_some(*t_face),
            Blast::Pulse {
                load,
                t_inc,
                incident_ratio,
                ..
            } => (incident_ratio * load.at(0.0) > level).then_some(*t_inc),
        }
    }

    pub(super) fn end(&self) -> f64 {
        match self {
            Blast::Tube { t_end, .. } => t_end.last().copied().unwrap_or(0.0),
            Blast::Pulse { .. } => f64::INFINITY,
        }
    }

    /// (p1, p2, face) at `n` times `t0 + m h`.
    pub(super) fn sample(&self, t0: f64, h: f64, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (mut a, mut b, mut c) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        match self {
            Blast::Tube {
                t_end,
                p1,
                p2,
                face,
            } => {
                let mut k = 0;
                for m in 0..n {
                    let t = t0 + m as f64 * h;
                    while k + 1 < t_end.len() && t_end[k] < t {
                        k += 1;
                    }
                    a.push(p1[k]);
                    b.push(p2[k]);
                    c.push(face[k]);
                }
            }
            Blast::Pulse {
                load,
                t_face,
                t_inc,
                t_ref,
                incident_ratio,
            } => {
                for m in 0..n {
                    let t = t0 + m as f64 * h;
                    let f = if t >= *t_face {
                        load.at(t - t_face)
                    } else {
                        0.0
                    };
                    // behind its reflected front P2 reads the face's pressure at the same
                    // time (the gas there is at rest; see calibration::fit)
                    let p2 = if t >= *t_ref {
                        f
                    } else if t >= *t_inc {
                        incident_ratio * load.at(t - t_inc)
                    } else {
                        0.0
                    };
                    a.push(f);
                    b.push(p2);
                    c.push(f);
                }
            }
        }
        (a, b, c)
    }
}

/// Run one blast far enough for the longest record that uses it.
pub(super) fn run_blast(
    name: &str,
    spec: &BlastSpec,
    window: f64,
    file: &str,
    limits: &crate::physics::work::Limits,
) -> Result<Blast, ScenarioError> {
    let place = format!("{file}: [blasts.{name}]");
    match (&spec.tube, &spec.pulse) {
        (Some(t), None) => {
            let built = t.build().map_err(|source| ScenarioError::Tube {
                place: format!("{place} tube"),
                source,
            })?;
            let end = built.end_m();
            let t_run = 1.25 * built.arrival_s() + window;
            let problem = TubeProblem {
                tube: built.tube.clone(),
                t_end: t_run,
                gauges: vec![end, end - 0.045],
            };
            let r = run_tube(&problem, limits).map_err(|source| ScenarioError::TubeRun {
                place: place.clone(),
                source,
            })?;
            let amb = built.p1;
            let over = |v: &[f64]| v.iter().map(|p| p - amb).collect::<Vec<f64>>();
            Ok(Blast::Tube {
                p1: over(&r.gauge_pa[0]),
                p2: over(&r.gauge_pa[1]),
                face: over(&r.wall_pa),
                t_end: r.t_s,
            })
        }
        (None, Some(p)) => {
            let load = crate::lab::load::parse(p).map_err(|source| ScenarioError::Pulse {
                place: place.clone(),
                source: Box::new(source),
            })?;
            let p1 = quantity(&spec.ambient, 1e5, PRESSURE, &place, "ambient")?;
            let t1 = quantity(
                &spec.temperature,
                293.15,
                TEMPERATURE,
                &place,
                "temperature",
            )?;
            let t_face = quantity(&spec.arrival, 1e-3, TIME, &place, "arrival")?;
            let air = gas("air").ok_or_else(|| input(&place, "no air in the gas table"))?;
            let peak = load.at(0.0);
            let shock = shock_for_reflected(air, p1, t1, peak).ok_or_else(|| {
                input(
                    &place,
                    format!("the pulse must start with a positive overpressure (got {peak} Pa)"),
                )
            })?;
            let a1 = (air.gamma * air.r * t1).sqrt();
            Ok(Blast::Pulse {
                t_inc: t_face - 0.045 / (shock.shock_mach * a1),
                t_ref: t_face + 0.045 / shock.reflected_speed_m_s(air),
                incident_ratio: (shock.p2_pa - p1) / peak,
                load,
                t_face,
            })
        }
        _ => Err(input(&place, "give either tube = {...} or pulse = \"...\"")),
    }
}
