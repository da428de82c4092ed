//! The shot plan as a user asked for it (`blastlab tube`): the tube run with its gauges, or
//! the search for the setting that stands for a target (`--match`). The words are read
//! here, in the command's order; the run's answer is JSON ([`TubeDone::json`]) and the text
//! of [`crate::report::tube_text`].
//!
//! The order of checks: `--match` with a window or gauges of its own; then, for a run, the
//! tube, the gauges, the window's end, the sample rate and the samples the window holds,
//! the memory of the sampled histories; for a match, the target, then the sample rate.

use super::{Given, Key, RequestError, Spelling};
use crate::dsp::condition::{FACE_CHANNEL, UPSTREAM_CHANNEL};
use crate::error::Failure;
use crate::lab::tube::end_wall::{reflected_phase, trust_warnings, ReflectedPhase};
use crate::lab::tube::matching::{find, Match, Target, Trial};
use crate::lab::tube::{BuiltTube, TubeSpec};
use crate::physics::gas::lagrangian::{run_within, sampled, TubeProblem, TubeRun};
use crate::physics::work::Limits;
use crate::units::{parse_quantity, FREQUENCY, LENGTH, TIME};
use serde_json::json;

/// What a user asked of the tube, in their words: each field is what the front end's flag
/// of the same name gave.
#[derive(Debug, Clone)]
pub struct TubeAsked {
    /// How the front end spells its inputs.
    pub spelling: Spelling,
    /// The tube: its sections, nozzle, cells and flux.
    pub tube: TubeSpec,
    /// Gauges `NAME:DIST` from the target end (none: P1 at the wall, P2 45 mm upstream).
    pub gauges: Vec<String>,
    /// The end of the window (None: 1.5 times the incident shock's transit).
    pub t_end: Option<String>,
    /// The sample rate of the gauges' histories.
    pub rate: String,
    /// A target to find the setting for: `threat:CHARGE@STANDOFF[:BURST]` or `P:I[:W]`.
    pub target: Option<String>,
    /// What the runs may spend.
    pub limits: Limits,
    /// Whether the answer's histories will be made as JSON (their memory is admitted).
    pub answer: bool,
}

/// What a tube's words ask for: a run, or a search for a target.
pub enum TubeJob {
    /// The tube run with its gauges.
    Run(Box<TubeRunJob>),
    /// The search for the setting of a target.
    Match(MatchJob),
}

/// A tube run resolved: the tube built, the gauges placed, the window and its sampling.
pub struct TubeRunJob {
    built: BuiltTube,
    gauges: Vec<(String, f64)>,
    t_end: f64,
    rate: f64,
    limits: Limits,
    given: Given,
}

/// A match resolved: the target read, the rate of its figures.
#[derive(Debug)]
pub struct MatchJob {
    tube: TubeSpec,
    target: Target,
    rate: f64,
    limits: Limits,
}

impl TubeAsked {
    /// The command line's defaults for `tube`, spelled as `spelling`.
    pub fn new(spelling: Spelling, tube: TubeSpec) -> TubeAsked {
        TubeAsked {
            spelling,
            tube,
            gauges: Vec::new(),
            t_end: None,
            rate: "625kHz".into(),
            target: None,
            limits: Limits::default(),
            answer: false,
        }
    }

    /// The words read in the module's order.
    pub fn job(&self) -> Result<TubeJob, Failure> {
        let sp = self.spelling;
        let mut given = Given::new(sp);
        if let Some(target) = &self.target {
            if self.t_end.is_some() || !self.gauges.is_empty() {
                return Err(RequestError::MatchWindow {
                    key: sp.name(Key::Match),
                    t_end: sp.name(Key::TEnd),
                    gauge: sp.name(Key::Gauge),
                }
                .into());
            }
            let target = Target::parse(target)?;
            let rate = given.quantity(Key::Rate, &self.rate, FREQUENCY, (1e3, 1e9))?;
            return Ok(TubeJob::Match(MatchJob {
                tube: self.tube.clone(),
                target,
                rate,
                limits: self.limits,
            }));
        }
        let built = self.tube.build()?;
        let gauges = self.gauges_of(built.l1)?;
        let t_end = match &self.t_end {
            Some(t) => given.quantity(Key::TEnd, t, TIME, (1e-7, 10.0))?,
            None => 1.5 * built.arrival_s(),
        };
        if !(t_end > 0.0 && t_end.is_finite()) {
            return Err(RequestError::TEndPositive {
                key: sp.name(Key::TEnd),
            }
            .into());
        }
        let rate = given.quantity(Key::Rate, &self.rate, FREQUENCY, (1e3, 1e9))?;
        if !(rate > 0.0 && rate.is_finite() && t_end * rate >= 10.0 && t_end * rate <= 1e8) {
            return Err(RequestError::RateWindow {
                key: sp.name(Key::Rate),
                given: self.rate.clone(),
            }
            .into());
        }
        admit_sampling(
            (t_end * rate).floor(),
            gauges.len(),
            self.answer,
            &self.limits,
        )?;
        Ok(TubeJob::Run(Box::new(TubeRunJob {
            built,
            gauges,
            t_end,
            rate,
            limits: self.limits,
            given,
        })))
    }

    /// The gauges of `NAME:DIST` (distance from the end wall, in the driven section of
    /// length `l1`), P1 at the wall and P2 45 mm upstream when none is given.
    fn gauges_of(&self, l1: f64) -> Result<Vec<(String, f64)>, RequestError> {
        let key = self.spelling.name(Key::Gauge);
        if self.gauges.is_empty() {
            return Ok(vec![
                (FACE_CHANNEL.into(), 0.0),
                (UPSTREAM_CHANNEL.into(), 0.045),
            ]);
        }
        self.gauges
            .iter()
            .map(|g| {
                let (name, d) = g.split_once(':').ok_or_else(|| RequestError::GaugeForm {
                    key,
                    given: g.clone(),
                })?;
                let d = parse_quantity(d, LENGTH)?;
                if !(0.0..=l1).contains(&d) {
                    return Err(RequestError::GaugeOutside {
                        key,
                        given: g.clone(),
                        driven_m: l1,
                    });
                }
                Ok((name.to_string(), d))
            })
            .collect()
    }
}

/// The sampled histories are held too, so their memory is admitted before the run (issue
/// 31 case 9: `--rate 1e9` took 5.6 GB past the 2 GB limit): 16 bytes a sample and series as
/// numbers, and ~200 as JSON (a JSON value of 32 bytes, its text, the growth of both;
/// measured 180 at 1e6 samples).
fn admit_sampling(samples: f64, gauges: usize, json: bool, limits: &Limits) -> Result<(), Failure> {
    let series = if json {
        2.0 * gauges as f64 * 200.0
    } else {
        (2.0 + gauges as f64) * 16.0
    };
    crate::physics::work::admit(
        &format!("{samples:.0} samples of {} gauges", gauges),
        0.0,
        samples * series,
        limits,
        "use a lower --rate or a shorter --t-end",
    )?;
    Ok(())
}

impl TubeRunJob {
    /// Run the tube and read its end wall's reflected phase.
    pub fn run(&self) -> Result<TubeDone<'_>, Failure> {
        let b = &self.built;
        let problem = TubeProblem {
            tube: b.tube.clone(),
            t_end: self.t_end,
            gauges: self.gauges.iter().map(|(_, d)| b.end_m() - d).collect(),
        };
        let run = run_within(&problem, &self.limits)?;
        let (ts, end) = sampled(&run.t_s, &run.end_pa, self.rate, self.t_end);
        let phase = reflected_phase(&ts, &end, b.p1, b.ideal.p5_pa - b.p1, self.t_end);
        let warnings = trust_warnings(b, phase.peak);
        Ok(TubeDone {
            given: self.given.line(),
            t_s: ts,
            run,
            phase,
            warnings,
            job: self,
        })
    }
}

/// A tube run done. `Display` is the text `blastlab tube` prints; [`TubeDone::json`] its
/// `--json`.
pub struct TubeDone<'a> {
    /// The run.
    pub run: TubeRun,
    /// The end wall's reflected phase, from its sampled history.
    pub phase: ReflectedPhase,
    /// Where the tube's answer is not to be trusted.
    pub warnings: Vec<String>,
    /// The sampled times.
    pub t_s: Vec<f64>,
    given: Option<String>,
    job: &'a TubeRunJob,
}

impl TubeDone<'_> {
    /// The answer as JSON: ideal theory, each gauge's sampled history, the reflected phase,
    /// the warnings, the run's size.
    pub fn json(&self) -> serde_json::Value {
        let (b, j, r, ph) = (&self.job.built, self.job, &self.run, &self.phase);
        let id = b.ideal;
        let mut gj = serde_json::Map::new();
        for (k, (name, _)) in j.gauges.iter().enumerate() {
            let (_, pa) = sampled(&r.t_s, &r.gauge_pa[k], j.rate, j.t_end);
            gj.insert(name.clone(), json!({"t_s": self.t_s, "pa": pa}));
        }
        json!({
        "ideal": {"shock_mach": id.shock_mach, "p2_pa": id.p2_pa, "u2_m_s": id.u2_m_s, "t2_k": id.t2_k, "p5_pa": id.p5_pa,
                  "shock_arrival_s": b.arrival_s(), "rarefaction_arrival_s": b.rarefaction_arrival_s},
        "gauges": gj,
        "peak_reflected_pa": ph.peak,
        "peak_reflected_overpressure_pa": ph.peak - b.p1,
        "positive_duration_s": ph.duration,
        "positive_phase_complete": ph.complete,
        "impulse_pa_s": ph.impulse,
        "warnings": self.warnings,
        "stats": {"cells": b.tube.column.cells.len(), "steps": r.steps, "t_end_s": j.t_end,
                  "scheme": b.tube.scheme, "positivity_fixes": r.positivity_fixes},
        })
    }
}

impl std::fmt::Display for TubeDone<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(g) = &self.given {
            writeln!(f, "{g}")?;
        }
        f.write_str(&crate::report::tube_text::run(
            &self.job.built,
            &self.run,
            &self.phase,
            self.job.t_end,
            &self.warnings,
        ))
    }
}

impl MatchJob {
    /// Search for the setting; a target out of reach is refused with the nearest setting
    /// ([`RequestError::OutOfReach`]).
    pub fn run(&self) -> Result<MatchDone, Failure> {
        let m = find(&self.tube, &self.target, self.rate, &self.limits)?;
        let setting = self.setting(&m, &m.best)?;
        if !m.reached {
            let best = m.best;
            return Err(RequestError::OutOfReach {
                what: m.target.what.clone(),
                reason: m
                    .reason
                    .clone()
                    .unwrap_or_else(|| "no setting came within 5%".into()),
                setting,
                peak_pa: best.peak_pa,
                peak_error: best.peak_error,
                impulse_pa_s: best.impulse_pa_s,
                impulse_error: best.impulse_error,
                window_s: m.target.window_s,
            }
            .into());
        }
        Ok(MatchDone {
            found: m,
            setting,
            cells: self.tube.cells,
        })
    }

    /// The shot as `blastlab tube` takes it, run over the target's window from the pulse's
    /// arrival, so that it prints the figures of the match.
    fn setting(&self, m: &Match, t: &Trial) -> Result<String, Failure> {
        Ok(format!(
            "{} --t-end {:.4}ms",
            self.tube
                .command_with(t.setting.driver_pa, t.setting.driver_m)?,
            (t.arrival_s + m.target.window_s) * 1e3
        ))
    }
}

/// A match found. `Display` is the text `blastlab tube --match` prints; [`MatchDone::json`]
/// its `--json`.
#[derive(Debug)]
pub struct MatchDone {
    /// The search and its runs.
    pub found: Match,
    /// The best run's setting as a `blastlab tube` command.
    pub setting: String,
    /// The tube's cells.
    pub cells: usize,
}

impl MatchDone {
    /// The answer as JSON: the search, the setting, the tube's cells.
    pub fn json(&self) -> Result<serde_json::Value, serde_json::Error> {
        Ok(json!({
            "match": serde_json::to_value(&self.found)?,
            "setting": self.setting,
            "cells": self.cells,
        }))
    }
}

impl std::fmt::Display for MatchDone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&crate::report::tube_text::matched(
            &self.found,
            &self.setting,
            self.cells,
        ))
    }
}
