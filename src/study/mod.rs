//! Design studies (issue 52): `blastlab study STUDY.toml`. For every threat of the study
//! (charges at standoffs, or peak:impulse loads) and every foam, the length the cladding
//! needs (the critical length L_cr, seed Ch. 6's step 1) with the band the foam's stated
//! scatter implies, the probability that each of the study's lengths suffices, the support's
//! largest stress under each length, and with a substrate the deflection's utilisation on
//! its p-i diagram (step 2), each with its band.
//!
//! **How it runs.** Each foam's answer is an ensemble ([`crate::physics::ensemble`]) over
//! its material's scatter: one run per draw, every threat in it ([`runs`]). A [`Plan`] hands
//! out the runs of each round ([`Plan::tasks`], bytes whole in themselves: [`wire`]) and
//! takes their answers back ([`Plan::feed`]); the ensemble doubles until its bands settle.
//! [`run_here`] makes the runs on every core; the Python package's
//! `blastlab.study(..., client=)` sends the same tasks to a Dask cluster
//! (`blastlab study --dask ADDRESS` through it). A run's answer is a pure function of its
//! task, and the plan assembles them in the draws' order, so the answer is the same bytes
//! wherever the runs were made.
//!
//! **Kept between runs.** Every run's answer is kept under its content key ([`runs::key`])
//! in the cache folder (`.blastlab-cache/` beside the study file, `--cache DIR`), as the
//! pipelines keep their runs ([`crate::pipeline::store::DirCache`]): a study run again, or
//! grown by a threat, makes only the runs it has not made.
//!
//! **Refused up front**: a finite-volume study whose runs at the ensemble's expected size
//! (twice its first round) would take more cell updates than `[study] max_cell_updates`
//! ([`MAX_CELL_UPDATES`] by default), each run's by [`crate::physics::fv::estimate`].

pub mod charts;
pub mod runs;
pub mod spec;
pub mod wire;

use crate::compare::store::RunCache;
use crate::physics::ensemble::{deviates, Band, Ensemble, Settings};
use crate::physics::material::{Material, Spread};
use runs::Layout;
use serde::Serialize;
use spec::{Case, Model, Study};
use std::path::PathBuf;

/// What went wrong with a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error("{}: cannot read: {source}", file.display())]
    Read {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: {place}: {problem}", file.display())]
    Input {
        file: PathBuf,
        place: String,
        problem: String,
    },
    #[error("material {material}: {source}")]
    Material {
        material: String,
        #[source]
        source: crate::physics::material::FoamError,
    },
    #[error("a finite-volume run of {:.1} mm: {source}", length_m * 1e3)]
    Fv {
        length_m: f64,
        #[source]
        source: crate::physics::fv::FvError,
    },
    #[error("{}: the study would take about {updates:.1e} finite-volume cell updates, about {hours:.1} h on two cores (limit {limit:.1e}); use fewer threats or foams, fewer cells or a smaller max_draws, or on a cluster raise [study] max_cell_updates", file.display())]
    TooMuchWork {
        file: PathBuf,
        updates: f64,
        limit: f64,
        hours: f64,
    },
    #[error("a study task that is not whole ({0}): it was not made by this version's Plan::tasks")]
    Task(&'static str),
    #[error("{0} answers fed back for {1} tasks")]
    Feed(usize, usize),
    #[error(transparent)]
    Output(#[from] crate::io::OutputError),
}

impl crate::error::Blame for StudyError {
    fn is_bad_input(&self) -> bool {
        match self {
            StudyError::Read { .. }
            | StudyError::Input { .. }
            | StudyError::Material { .. }
            | StudyError::TooMuchWork { .. }
            | StudyError::Task(_) => true,
            StudyError::Fv { source, .. } => crate::error::Blame::is_bad_input(source),
            StudyError::Feed(..) => false,
            StudyError::Output(e) => crate::error::Blame::is_bad_input(e),
        }
    }
}

/// The most cell updates a study may take by default (about an hour and a half on two
/// cores at the finite volumes' 20 M updates/s each); `[study] max_cell_updates` sets it
/// (a study sent to a cluster may take more).
pub const MAX_CELL_UPDATES: f64 = 2e11;

/// A run to make: which foam, which draw (None: the nominal foam), the draw's deviates.
#[derive(Debug, Clone, PartialEq)]
struct Task {
    foam: usize,
    draw: Option<usize>,
    z: Vec<f64>,
    key: String,
}

/// A task as the bytes a worker takes: the study (whole) and which run.
fn task_bytes(study: &[u8], t: &Task) -> Vec<u8> {
    let mut w = crate::compare::store::Writer::default();
    w.bytes(study)
        .u64(t.foam as u64)
        .u64(t.draw.map_or(0, |d| d as u64 + 1))
        .f64s(&t.z);
    w.0
}

/// Make one run from its task's bytes ([`Plan::tasks`]): its answers as bytes
/// ([`runs::encode`]). What a cluster's worker calls.
pub fn run_task(bytes: &[u8]) -> Result<Vec<u8>, StudyError> {
    let mut r = crate::compare::store::Reader(bytes);
    let study = r
        .bytes()
        .and_then(wire::decode_study)
        .ok_or(StudyError::Task("its study"))?;
    let foam = r.u64().ok_or(StudyError::Task("its foam"))? as usize;
    let draw = r.u64().ok_or(StudyError::Task("its draw"))?;
    let z = r.f64s().ok_or(StudyError::Task("its deviates"))?;
    if !r.done() {
        return Err(StudyError::Task("trailing bytes"));
    }
    let nominal = study.foams.get(foam).ok_or(StudyError::Task("its foam"))?;
    let m = if draw == 0 {
        nominal.clone()
    } else {
        nominal.drawn(&z).ok_or(StudyError::Task("its draw"))?
    };
    let limits = crate::physics::work::Limits::default();
    Ok(runs::encode(&runs::answers(&study, &m, &limits)?))
}

/// A study in progress: each foam's nominal run and ensemble, the round handed out, the
/// runs kept.
pub struct Plan {
    pub study: Study,
    bytes: Vec<u8>,
    settings: Settings,
    nominal: Vec<Option<Vec<Option<f64>>>>,
    ensembles: Vec<Option<Ensemble>>,
    /// The round handed out: its tasks and the answers the cache already had.
    round: Vec<(Task, Option<Vec<Option<f64>>>)>,
    cache: Option<crate::pipeline::store::DirCache>,
    /// Runs made (fed back) and runs taken from the cache.
    pub made: usize,
    pub kept: usize,
}

impl Plan {
    /// The plan of `study`, its runs kept in the cache folder `cache` (none: nothing kept).
    pub fn new(study: Study, cache: Option<&std::path::Path>) -> Result<Plan, StudyError> {
        let settings = Settings {
            seed: study.seed,
            max_draws: study.max_draws,
            ..Settings::default()
        };
        estimate(&study, &settings)?;
        let lay = Layout::of(&study);
        let ensembles = study
            .foams
            .iter()
            .map(|m| {
                (!m.spread.is_empty()).then(|| {
                    let mut s = settings;
                    s.min_draws = s.min_draws.min(s.max_draws);
                    let mut e = Ensemble::new(
                        m.spread
                            .parameters()
                            .into_iter()
                            .map(|(k, _)| k.to_string())
                            .collect(),
                        vec![None; lay.len()],
                        s,
                    );
                    e.watch = lay.watched();
                    e
                })
            })
            .collect();
        Ok(Plan {
            bytes: wire::encode_study(&study),
            nominal: vec![None; study.foams.len()],
            ensembles,
            study,
            settings,
            round: Vec::new(),
            cache: cache.map(|d| crate::pipeline::store::DirCache::of(d, "study")),
            made: 0,
            kept: 0,
        })
    }

    /// The runs of the next round not kept in the cache, as bytes for [`run_task`] (those
    /// kept are taken in now); empty when the study is done. The answers go back to
    /// [`Plan::feed`] in this order.
    pub fn tasks(&mut self) -> Vec<Vec<u8>> {
        loop {
            if !self.round.is_empty() {
                return self
                    .round
                    .iter()
                    .filter(|(_, got)| got.is_none())
                    .map(|(t, _)| task_bytes(&self.bytes, t))
                    .collect();
            }
            let mut round = Vec::new();
            for (f, m) in self.study.foams.iter().enumerate() {
                if self.nominal[f].is_none() {
                    round.push(Task {
                        foam: f,
                        draw: None,
                        z: Vec::new(),
                        key: runs::key(&self.study, m),
                    });
                }
                let Some(e) = &self.ensembles[f] else {
                    continue;
                };
                let n = e.parameters.len();
                for i in e.next_draws() {
                    let z = deviates(self.settings.seed, i, n, |z| m.drawn(z).is_some());
                    // a draw refused 1000 times over is no draw: it stays without answers
                    let (z, key) = match z.as_ref().and_then(|z| m.drawn(z)) {
                        Some(d) => (z.unwrap_or_default(), runs::key(&self.study, &d)),
                        None => (vec![0.0; n], String::new()),
                    };
                    round.push(Task {
                        foam: f,
                        draw: Some(i),
                        z,
                        key,
                    });
                }
            }
            if round.is_empty() {
                return Vec::new();
            }
            let lay = Layout::of(&self.study);
            self.round = round
                .into_iter()
                .map(|t| {
                    let kept = if t.key.is_empty() {
                        Some(vec![None; lay.len()])
                    } else {
                        self.cache
                            .as_ref()
                            .and_then(|c| c.get(&t.key))
                            .and_then(|b| runs::decode(&b))
                            .filter(|a| a.len() == lay.len())
                    };
                    (t, kept)
                })
                .collect();
            self.kept += self.round.iter().filter(|(_, k)| k.is_some()).count();
            if self.round.iter().all(|(_, k)| k.is_some()) {
                self.commit();
            }
        }
    }

    /// Take back the answers of the tasks [`Plan::tasks`] last handed out, in its order.
    pub fn feed(&mut self, answers: Vec<Vec<u8>>) -> Result<(), StudyError> {
        let open = self.round.iter().filter(|(_, a)| a.is_none()).count();
        if answers.len() != open {
            return Err(StudyError::Feed(answers.len(), open));
        }
        let lay = Layout::of(&self.study);
        let mut it = answers.into_iter();
        for (t, got) in self.round.iter_mut().filter(|(_, a)| a.is_none()) {
            let bytes = it.next().ok_or(StudyError::Feed(0, open))?;
            let a = runs::decode(&bytes)
                .filter(|a| a.len() == lay.len())
                .ok_or(StudyError::Task("an answer"))?;
            if let Some(c) = &self.cache {
                c.put(&t.key, &bytes);
            }
            *got = Some(a);
            self.made += 1;
        }
        self.commit();
        Ok(())
    }

    /// The round's answers into each foam's nominal and ensemble.
    fn commit(&mut self) {
        let round = std::mem::take(&mut self.round);
        let mut draws: Vec<Vec<crate::physics::ensemble::Draw>> =
            vec![Vec::new(); self.study.foams.len()];
        for (t, a) in round {
            let a = a.unwrap_or_default();
            match t.draw {
                None => self.nominal[t.foam] = Some(a),
                Some(_) => draws[t.foam].push((t.z, a)),
            }
        }
        for (f, d) in draws.into_iter().enumerate() {
            if let Some(e) = &mut self.ensembles[f] {
                if let Some(n) = &self.nominal[f] {
                    e.nominal = n.clone();
                }
                e.feed(d);
            }
        }
    }

    /// The study's answer (once [`Plan::tasks`] hands out nothing more).
    pub fn answer(&self) -> Answer {
        let lay = Layout::of(&self.study);
        let foams = self
            .study
            .foams
            .iter()
            .enumerate()
            .map(|(f, m)| foam_answer(&self.study, &lay, m, &self.nominal[f], &self.ensembles[f]))
            .collect();
        Answer {
            study: self
                .study
                .file
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            model: self.study.model,
            cells: (self.study.model == Model::Fv).then_some(self.study.cells),
            seed: self.study.seed,
            threats: self.study.threats.clone(),
            lengths_m: self.study.lengths_m.clone(),
            substrate: self.study.substrate,
            foams,
        }
    }
}

/// Refuse a finite-volume study past [`MAX_CELL_UPDATES`] at its expected size.
fn estimate(s: &Study, settings: &Settings) -> Result<(), StudyError> {
    if s.model != Model::Fv {
        return Ok(());
    }
    let per_draw: f64 = s.foams.iter().map(|m| runs::fv_updates(s, m)).sum();
    let draws = (2 * settings.min_draws).min(s.max_draws) as f64 + 1.0;
    let updates = per_draw * draws;
    if updates.is_nan() || updates > s.max_cell_updates {
        return Err(StudyError::TooMuchWork {
            file: s.file.clone(),
            updates,
            limit: s.max_cell_updates,
            hours: updates / (2.0 * 20e6) / 3600.0,
        });
    }
    Ok(())
}

/// A figure of the study: its nominal value and, with a scatter, its band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    pub nominal: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spread: Option<Band>,
}

/// One study length under one threat.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LengthAnswer {
    pub length_m: f64,
    /// The probability that the length suffices (is at least the draw's L_cr): the share
    /// of the draws, or 1 or 0 from the nominal foam without a scatter.
    pub suffices_probability: Option<f64>,
    /// The support's largest stress under it.
    pub transmitted_peak_pa: Figure,
}

/// One threat on one foam.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThreatAnswer {
    pub threat: String,
    pub l_cr_m: Figure,
    /// p / p_iso of the transmitted rectangular pulse on the substrate's iso-damage curve
    /// (at most 1: it holds), with a substrate.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub utilisation: Option<Figure>,
    /// The probability that the substrate holds (utilisation at most 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub holds_probability: Option<f64>,
    pub lengths: Vec<LengthAnswer>,
}

/// One foam over every threat.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FoamAnswer {
    pub material: String,
    /// The material's stated scatter (empty: the nominal foam alone).
    pub spread: Spread,
    /// The ensemble's draws, and whether its bands settled.
    pub draws: usize,
    pub converged: bool,
    /// The length every threat needs: the longest L_cr over them.
    pub required_length_m: Figure,
    /// The foam's plateau: the transmitted rectangular pulse's amplitude.
    pub sigma0_pa: Figure,
    pub threats: Vec<ThreatAnswer>,
}

/// A study's answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Answer {
    pub study: String,
    pub model: Model,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cells: Option<usize>,
    pub seed: u64,
    pub threats: Vec<Case>,
    pub lengths_m: Vec<f64>,
    pub substrate: Option<crate::physics::design::Structure>,
    pub foams: Vec<FoamAnswer>,
}

fn foam_answer(
    s: &Study,
    lay: &Layout,
    m: &Material,
    nominal: &Option<Vec<Option<f64>>>,
    e: &Option<Ensemble>,
) -> FoamAnswer {
    let bands = e.as_ref().map(|e| e.bands());
    let figure = |k: usize| Figure {
        nominal: nominal.as_ref().and_then(|n| n[k]),
        spread: bands.as_ref().and_then(|b| b[k].clone()),
    };
    // the share of the draws for which `holds` (a draw without the answer does not)
    let share = |k: usize, holds: &dyn Fn(f64) -> bool| -> Option<f64> {
        match e {
            Some(e) => {
                let a = e.answers(k);
                (!a.is_empty()).then(|| {
                    a.iter().filter(|v| v.is_some_and(holds)).count() as f64 / a.len() as f64
                })
            }
            None => nominal
                .as_ref()
                .map(|n| if n[k].is_some_and(holds) { 1.0 } else { 0.0 }),
        }
    };
    let threats = s
        .threats
        .iter()
        .enumerate()
        .map(|(t, c)| ThreatAnswer {
            threat: c.name.clone(),
            l_cr_m: figure(lay.l_cr(t)),
            utilisation: lay.utilisation(t).map(figure),
            holds_probability: lay.utilisation(t).and_then(|k| share(k, &|u| u <= 1.0)),
            lengths: s
                .lengths_m
                .iter()
                .enumerate()
                .map(|(l, &length)| LengthAnswer {
                    length_m: length,
                    suffices_probability: share(lay.l_cr(t), &|x| x <= length),
                    transmitted_peak_pa: figure(lay.peak(t, l)),
                })
                .collect(),
        })
        .collect();
    FoamAnswer {
        material: m.name.clone(),
        spread: m.spread,
        draws: e.as_ref().map_or(0, |e| e.drawn()),
        converged: bands
            .as_ref()
            .and_then(|b| b.iter().flatten().next().map(|b| b.converged))
            .unwrap_or(true),
        required_length_m: figure(Layout::REQUIRED),
        sigma0_pa: figure(Layout::SIGMA0),
        threats,
    }
}

/// Run the plan here, each round's runs on every core.
pub fn run_here(plan: &mut Plan) -> Result<Answer, StudyError> {
    use rayon::prelude::*;
    loop {
        let tasks = plan.tasks();
        if tasks.is_empty() {
            return Ok(plan.answer());
        }
        let answers = tasks
            .par_iter()
            .map(|t| run_task(t))
            .collect::<Result<Vec<_>, _>>()?;
        plan.feed(answers)?;
    }
}

/// The answer as the text the command prints.
pub fn text(a: &Answer) -> String {
    use std::fmt::Write;
    let mm = |v: Option<f64>| v.map_or("-".into(), |v| format!("{:.0}", v * 1e3));
    let band = |f: &Figure| match &f.spread {
        Some(b) => format!(" [{:.0}, {:.0}]", b.band[0] * 1e3, b.band[1] * 1e3),
        None => String::new(),
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Study {} ({}{}): the length each threat needs (L_cr, mm) with the 95% band of the foam's scatter",
        a.study,
        match a.model {
            Model::Rppl => "RPPL".to_string(),
            Model::Fv => "finite volumes on a rigid substrate".to_string(),
        },
        a.cells.map_or(String::new(), |c| format!(", {c} cells")),
    );
    for f in &a.foams {
        let _ = writeln!(
            out,
            "\n{}: {}; every threat needs {} mm{}",
            f.material,
            if f.spread.is_empty() {
                "no scatter stated (the nominal foam alone)".to_string()
            } else {
                format!(
                    "{} draws of its scatter{}",
                    f.draws,
                    if f.converged {
                        ""
                    } else {
                        " (the bands did not settle)"
                    }
                )
            },
            mm(f.required_length_m.nominal),
            band(&f.required_length_m),
        );
        if let Some(b) = &f.required_length_m.spread {
            let movers: Vec<String> = b
                .ranking
                .iter()
                .filter(|r| r.significant)
                .map(|r| format!("{} {:.0}%", r.parameter, 100.0 * r.share))
                .collect();
            if !movers.is_empty() {
                let _ = writeln!(out, "  moved most by: {}", movers.join(", "));
            }
        }
        let mut head = "  threat | peak (MPa) | impulse (kPa s) | L_cr (mm)".to_string();
        for l in &a.lengths_m {
            let _ = write!(head, " | P({:.0} mm suffices)", l * 1e3);
        }
        if a.substrate.is_some() {
            head += " | utilisation p/p_iso | P(holds)";
        }
        let _ = writeln!(out, "{head}");
        for (t, c) in f.threats.iter().zip(&a.threats) {
            let mut row = format!(
                "  {} | {:.3} | {:.3} | {}{}",
                t.threat,
                c.peak_pa / 1e6,
                c.impulse_pa_s / 1e3,
                mm(t.l_cr_m.nominal),
                band(&t.l_cr_m)
            );
            for l in &t.lengths {
                let _ = write!(
                    row,
                    " | {}",
                    l.suffices_probability
                        .map_or("-".into(), |p| format!("{p:.2}"))
                );
            }
            if let (Some(u), p) = (&t.utilisation, t.holds_probability) {
                let _ = write!(
                    row,
                    " | {}{} | {}",
                    u.nominal.map_or("-".into(), |v| format!("{v:.2}")),
                    u.spread.as_ref().map_or(String::new(), |b| format!(
                        " [{:.2}, {:.2}]",
                        b.band[0], b.band[1]
                    )),
                    p.map_or("-".into(), |p| format!("{p:.2}"))
                );
            }
            let _ = writeln!(out, "{row}");
        }
    }
    out
}

/// Write the answer into the folder `out` whole (replacing an earlier study's output):
/// `study.json`, `study.txt`, `runs.csv` (every draw's deviates and answers) and the charts
/// ([`charts`]).
pub fn write(plan: &Plan, a: &Answer, out: &std::path::Path) -> Result<PathBuf, StudyError> {
    let staged = crate::io::Staged::new(out)?;
    let json = serde_json::to_string_pretty(a).unwrap_or_default() + "\n";
    staged.write("study.json", &json)?;
    staged.write("study.txt", &text(a))?;
    staged.write("runs.csv", &plan.runs_csv())?;
    for (name, svg) in charts::charts(a) {
        staged.write(&name, &svg)?;
    }
    Ok(staged.commit()?)
}

impl Plan {
    /// Every run behind the answer: foam, draw (nominal first), the deviates of the
    /// material's stated parameters and the run's answers, one row each.
    pub fn runs_csv(&self) -> String {
        use std::fmt::Write;
        let mut out = String::from("foam,draw,deviates,answers\n");
        let num = |v: &Option<f64>| v.map_or(String::new(), |x| format!("{x:e}"));
        for (f, m) in self.study.foams.iter().enumerate() {
            if let Some(n) = &self.nominal[f] {
                let _ = writeln!(
                    out,
                    "{},nominal,,{}",
                    m.name,
                    n.iter().map(num).collect::<Vec<_>>().join(" ")
                );
            }
            if let Some(e) = &self.ensembles[f] {
                for (i, (z, a)) in e.draws().iter().enumerate() {
                    let _ = writeln!(
                        out,
                        "{},{i},{},{}",
                        m.name,
                        z.iter()
                            .map(|v| format!("{v:e}"))
                            .collect::<Vec<_>>()
                            .join(" "),
                        a.iter().map(num).collect::<Vec<_>>().join(" ")
                    );
                }
            }
        }
        out
    }
}
