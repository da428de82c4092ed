//! The plan of a run, before it runs: each output's key (the content of its inputs, the
//! settings of the stages it needs, the build), the record an output folder keeps of the
//! keys it was written with, and from the two which outputs are up to date and why the
//! others are not.

use super::spec::{Output, Pipeline, Stage, STAGES};
use super::{store, PipelineError};
use crate::campaign::CampaignInput;
use crate::provenance::ContentKey;
use std::collections::BTreeSet;
use std::path::Path;

/// One stage in the plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlannedStage {
    pub stage: &'static str,
    /// "runs", "up to date" (every output needing it is), or "not needed".
    pub status: &'static str,
    pub why: String,
}

/// One output in the plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlannedOutput {
    pub output: &'static str,
    pub key: String,
    pub up_to_date: bool,
    pub why: String,
}

/// What a run will do, before it does it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Plan {
    pub pipeline: String,
    pub out_dir: String,
    pub cache_dir: String,
    pub outputs: Vec<PlannedOutput>,
    pub stages: Vec<PlannedStage>,
    #[serde(skip)]
    pub(super) parts: Vec<(Output, Vec<(String, String)>)>,
    #[serde(skip)]
    pub(super) input_hashes: Vec<(String, String)>,
}

impl Plan {
    pub fn runs(&self) -> bool {
        self.outputs.iter().any(|o| !o.up_to_date)
    }

    /// The plan as a person reads it.
    pub fn text(&self) -> String {
        let mut s = format!(
            "plan of {} (outputs in {}, cache in {}):\n",
            self.pipeline, self.out_dir, self.cache_dir
        );
        for o in &self.outputs {
            s += &format!(
                "  output {:<12} {}\n",
                o.output,
                if o.up_to_date {
                    "up to date: left as it is".to_string()
                } else {
                    format!("written: {}", o.why)
                }
            );
        }
        for st in &self.stages {
            s += &format!("  stage  {:<12} {:<11} {}\n", st.stage, st.status, st.why);
        }
        s
    }
}

/// The record of an output folder: each output's key, the parts of the key and its files.
pub const OUTPUTS_RECORD: &str = ".blastlab-outputs.json";

#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct OutputsRecord {
    pub(super) blastlab_version: String,
    pub(super) outputs: std::collections::BTreeMap<String, RecordedOutput>,
    /// The input records the outputs were made from (path and sets, SHA-256), to name the
    /// ones that changed.
    #[serde(default)]
    pub(super) inputs: Vec<(String, String)>,
    /// The files and folders besides the records the reductions read (a rod description, a
    /// calibration store's folder, a material file) with their states
    /// ([`crate::provenance::path_state`]) when the outputs were made.
    #[serde(default)]
    pub(super) reads: Vec<(String, String)>,
}

/// The states now of the paths `reads` names.
pub(super) fn read_states<'a>(reads: impl IntoIterator<Item = &'a str>) -> Vec<(String, String)> {
    reads
        .into_iter()
        .map(|p| (p.to_string(), crate::provenance::path_state(Path::new(p))))
        .collect()
}

/// The key part of what the reductions read besides the records.
pub(super) fn reads_key(states: &[(String, String)]) -> String {
    let mut k = ContentKey::new("reads");
    for (p, s) in states {
        k.text(p).text(s);
    }
    k.finish()
}

/// An output's key from its parts.
pub(super) fn output_key(o: Output, parts: &[(String, String)]) -> String {
    let mut k = ContentKey::new(o.name());
    for (n, v) in parts {
        k.text(n).text(v);
    }
    k.finish()
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct RecordedOutput {
    pub(super) key: String,
    pub(super) parts: Vec<(String, String)>,
    pub(super) files: Vec<(String, String)>,
}

impl OutputsRecord {
    pub(super) fn load(dir: &Path) -> OutputsRecord {
        crate::io::read_text(&dir.join(OUTPUTS_RECORD))
            .ok()
            .and_then(|t| serde_json::from_str::<OutputsRecord>(&t).ok())
            .filter(|m| m.blastlab_version == crate::BUILD)
            .unwrap_or_default()
    }
}

/// Every file under `dir` (relative, sorted), but the record and the marker.
pub(super) fn files_under(dir: &Path) -> Vec<String> {
    let mut out = crate::io::files_under(dir);
    out.retain(|f| f != OUTPUTS_RECORD && f != crate::io::MARKER);
    out
}

/// Which inputs changed between two lists of (input, hash): "F1 changed, F2 new, F3 gone".
fn input_changes(before: &[(String, String)], now: &[(String, String)]) -> String {
    let short = |f: &str| {
        let path = f.split(' ').next().unwrap_or(f);
        Path::new(path)
            .file_name()
            .map_or(path.to_string(), |n| n.to_string_lossy().to_string())
    };
    let mut out = Vec::new();
    for (f, h) in now {
        match before.iter().find(|(g, _)| g == f) {
            None => out.push(format!("{} new", short(f))),
            Some((_, k)) if k != h => out.push(format!("{} changed", short(f))),
            _ => {}
        }
    }
    for (g, _) in before {
        if !now.iter().any(|(f, _)| f == g) {
            out.push(format!("{} gone", short(g)));
        }
    }
    if out.is_empty() {
        "the same records, read from elsewhere".into()
    } else {
        out.join(", ")
    }
}

/// The outputs asked for: `only` when given, else the pipeline's `want`.
pub fn wanted(p: &Pipeline, only: &[Output]) -> Vec<Output> {
    let mut w: Vec<Output> = if only.is_empty() {
        p.spec.outputs.want.clone()
    } else {
        only.to_vec()
    };
    w.sort();
    w.dedup();
    w
}

/// The settings of a stage, as key material.
fn stage_settings(p: &Pipeline, s: Stage) -> String {
    let sp = &p.spec;
    match s {
        Stage::Load => String::new(),
        Stage::Condition => format!("{:?}", sp.condition),
        Stage::Calibrate => format!("{:?} {:?} {:?}", sp.calibrate, p.store, p.rods),
        Stage::Analyse => format!("{:?}", sp.analyse),
        Stage::Rppl => "rppl".into(),
        Stage::Fv => format!(
            "{:?} {:?} {:?}",
            sp.compare.fv_cells(),
            sp.compare.sweep,
            sp.compare.bisection
        ),
        Stage::Bracket => format!("{:?}", sp.analyse.blast_tolerance),
        Stage::Report => format!("{:?}", sp.report),
        Stage::Design => format!("{:?}", sp.design),
    }
}

/// The records the outputs asked for read, with their sets (none when no output reads one).
fn records_wanted(p: &Pipeline, wanted: &[Output]) -> Result<CampaignInput, PipelineError> {
    if wanted.contains(&Output::Design) && p.spec.design.is_none() {
        return Err(PipelineError::Spec {
            path: p.path.clone(),
            line: 1,
            message: "--only design: the pipeline has no [design] section to size a cladding from"
                .into(),
        });
    }
    if !wanted.iter().any(|o| o.needs_records()) {
        return Ok(CampaignInput::default());
    }
    if p.inputs.is_empty() {
        return Err(PipelineError::Spec {
            path: p.path.clone(),
            line: 1,
            message: "inputs: give a folder or files for the outputs asked for".into(),
        });
    }
    Ok(p.records()?)
}

/// The records' hashes, each as (path and sets, SHA-256), sorted, and the names of those
/// whose header the cache does not hold (new or changed records), sorted.
type Hashed = (Vec<(String, String)>, Vec<String>);

fn hash_records(input: &CampaignInput, cache_dir: &Path) -> Result<Hashed, PipelineError> {
    let records = store::DirCache::of(cache_dir, "records");
    let mut unseen = Vec::new();
    let mut hashes: Vec<(String, String)> = input
        .files
        .iter()
        .map(|(f, sets)| {
            let sha = crate::campaign::shot_sha256(f, input.parts.get(f)).map_err(|source| {
                crate::campaign::CampaignError::Hash {
                    path: f.clone(),
                    source,
                }
            })?;
            // the campaign's key of the record's header (campaign::load_input)
            let key = crate::reduce::store::record_key_of(f, &sha, sets);
            if !records.holds(&key) {
                unseen.push(
                    f.file_name()
                        .map_or(f.display().to_string(), |n| n.to_string_lossy().to_string()),
                );
            }
            Ok((format!("{} {sets:?}", f.display()), sha))
        })
        .collect::<Result<_, PipelineError>>()?;
    hashes.sort();
    unseen.sort();
    Ok((hashes, unseen))
}

/// An output folder as the plan finds it: the record of the last run, what that run's
/// reductions read as it is now, and whether files no recorded output owns are in it.
struct Folder {
    record: OutputsRecord,
    reads_now: Vec<(String, String)>,
    strays: bool,
}

impl Folder {
    fn read(out_dir: &Path) -> Result<Folder, PipelineError> {
        // the folder is checked for being blastlab's before anything in it is listed
        crate::io::check_output_dir(out_dir)?;
        let record = OutputsRecord::load(out_dir);
        let reads_now = read_states(record.reads.iter().map(|r| r.0.as_str()));
        // files no recorded output owns (a stale or foreign file) make the folder not ours
        let owned: BTreeSet<&str> = record
            .outputs
            .values()
            .flat_map(|e| e.files.iter().map(|f| f.0.as_str()))
            .collect();
        let strays = files_under(out_dir)
            .iter()
            .any(|f| !owned.contains(f.as_str()));
        Ok(Folder {
            record,
            reads_now,
            strays,
        })
    }

    /// Whether output `o` with key `key` (made of `parts`) is up to date in the folder, and
    /// when not, why (`hashes`: the records' hashes now).
    fn state(
        &self,
        out_dir: &Path,
        o: Output,
        key: &str,
        parts: &[(String, String)],
        hashes: &[(String, String)],
    ) -> (bool, String) {
        let record = &self.record;
        let prev = record.outputs.get(o.name());
        // (an output may hold no file: the calibration of a campaign with no direct shot)
        let files_ok = prev.is_some_and(|e| {
            e.files.iter().all(|(rel, sha)| {
                crate::provenance::sha256_file(&out_dir.join(rel)).is_ok_and(|h| &h == sha)
            })
        });
        let up_to_date = prev.is_some_and(|e| e.key == key) && files_ok && !self.strays;
        let why = match prev {
            _ if up_to_date => String::new(),
            None => "not written before".into(),
            Some(e) if e.key != key => {
                let changed: Vec<&str> = parts
                    .iter()
                    .filter(|(n, v)| !e.parts.iter().any(|(m, w)| m == n && w == v))
                    .map(|(n, _)| n.as_str())
                    .collect();
                if changed.is_empty() {
                    "its stages changed".into()
                } else {
                    let mut why = format!("changed since it was written: {}", changed.join(", "));
                    if changed.contains(&"inputs") && !record.inputs.is_empty() {
                        why += &format!(" ({})", input_changes(&record.inputs, hashes));
                    }
                    if changed.contains(&"read") {
                        let what: Vec<&str> = record
                            .reads
                            .iter()
                            .zip(&self.reads_now)
                            .filter(|(a, b)| a.1 != b.1)
                            .map(|(a, _)| a.0.as_str())
                            .collect();
                        why += &format!(" ({} changed)", what.join(", "));
                    }
                    why
                }
            }
            Some(_) if !files_ok => "its files in the output folder were changed or removed".into(),
            Some(_) => "the output folder holds files no output wrote".into(),
        };
        (up_to_date, why)
    }
}

/// The parts of output `o`'s key: the build, the records and what the reductions read
/// (when it reads records), and the settings of each stage it needs.
fn key_parts(p: &Pipeline, o: Output, inputs_key: &str, reads_part: &str) -> Vec<(String, String)> {
    let mut parts = vec![("blastlab".to_string(), crate::BUILD.to_string())];
    if o.needs_records() {
        parts.push(("inputs".to_string(), inputs_key.to_string()));
        parts.push(("read".to_string(), reads_part.to_string()));
    }
    for s in o.stages(&p.spec.compare) {
        let mut k = ContentKey::new("stage settings");
        k.text(&stage_settings(p, s));
        parts.push((s.name().to_string(), k.finish()));
    }
    parts
}

/// What the load stage's line adds: how many records are new or changed, and that the other
/// shots' reductions come from the cache.
fn shot_note(cache_dir: &Path, unseen: &[String], records: usize) -> String {
    let shots = store::DirCache::of(cache_dir, "shots").kept();
    let kept = |others: &str| {
        format!("{others} reduction is taken from the cache when its calibration, specimen, rod and settings are those of a kept one ({shots} kept)")
    };
    match unseen.len() {
        0 => format!("; no record is new or changed: {}", kept("each shot's")),
        n if n == records => {
            format!("; all {n} records are new or changed: each is read and reduced")
        }
        n => format!(
            "; {n} of {records} records new or changed, read and reduced ({}); {}",
            unseen.join(", "),
            kept("each other shot's")
        ),
    }
}

/// The plan's line for each stage of the graph: it runs (for which outputs, with `notes`
/// added to the load and finite-volume lines), is up to date, or is not needed.
fn stage_lines(
    p: &Pipeline,
    wanted: &[Output],
    running: &BTreeSet<Stage>,
    needed: &BTreeSet<Stage>,
    (load_note, fv_note): (&str, &str),
) -> Vec<PlannedStage> {
    STAGES
        .iter()
        .map(|&s| {
            let users: Vec<&str> = wanted
                .iter()
                .filter(|o| o.stages(&p.spec.compare).contains(&s))
                .map(|o| o.name())
                .collect();
            let (status, why) = if running.contains(&s) {
                let mut why = format!("for {}", users.join(", "));
                if s == Stage::Fv {
                    why += fv_note;
                }
                if s == Stage::Load {
                    why += load_note;
                }
                ("runs", why)
            } else if needed.contains(&s) {
                ("up to date", format!("{} up to date", users.join(", ")))
            } else {
                let why = match s {
                    Stage::Rppl | Stage::Fv if !p.spec.compare.rppl || !p.spec.compare.fv => {
                        "switched off in [compare] or not needed by the outputs asked for"
                    }
                    _ => "no output asked for needs it",
                };
                ("not needed", why.to_string())
            };
            PlannedStage {
                stage: s.name(),
                status,
                why,
            }
        })
        .collect()
}

/// The plan of a run: which outputs are up to date, which stages run and why. Hashes the
/// input records (the outputs' keys are made of their contents); loads nothing else.
pub fn plan(p: &Pipeline, only: &[Output], cache_dir: &Path) -> Result<Plan, PipelineError> {
    let wanted = wanted(p, only);
    let records = records_wanted(p, &wanted)?;
    let (hashes, unseen) = hash_records(&records, cache_dir)?;
    let inputs_key = {
        let mut k = ContentKey::new("inputs");
        for (f, h) in &hashes {
            k.text(f).text(h);
        }
        k.finish()
    };
    let folder = Folder::read(&p.out_dir)?;
    let reads_part = reads_key(&folder.reads_now);
    let mut outputs = Vec::new();
    let mut parts_of = Vec::new();
    let mut running: BTreeSet<Stage> = BTreeSet::new();
    let mut needed: BTreeSet<Stage> = BTreeSet::new();
    for &o in &wanted {
        let stages = o.stages(&p.spec.compare);
        let parts = key_parts(p, o, &inputs_key, &reads_part);
        let key = output_key(o, &parts);
        let (up_to_date, why) = folder.state(&p.out_dir, o, &key, &parts, &hashes);
        needed.extend(stages.iter().copied());
        if !up_to_date {
            running.extend(stages.iter().copied());
        }
        outputs.push(PlannedOutput {
            output: o.name(),
            key,
            up_to_date,
            why,
        });
        parts_of.push((o, parts));
    }
    let fv_note = if running.contains(&Stage::Fv) {
        let runs = store::DirCache::new(cache_dir).kept();
        format!(
            "; each finite-volume run is taken from the cache when its inputs are those of a kept run ({runs} kept)"
        )
    } else {
        String::new()
    };
    let load_note = if running.contains(&Stage::Load) {
        shot_note(cache_dir, &unseen, records.files.len())
    } else {
        String::new()
    };
    let stages = stage_lines(p, &wanted, &running, &needed, (&load_note, &fv_note));
    Ok(Plan {
        pipeline: p.path.display().to_string(),
        out_dir: p.out_dir.display().to_string(),
        cache_dir: cache_dir.display().to_string(),
        outputs,
        stages,
        parts: parts_of,
        input_hashes: hashes,
    })
}
