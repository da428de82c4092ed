//! The run: the campaign for the stages the plan says run, its figures written into a
//! staging folder with the record of their keys, and the folder renamed into place.

use super::planner::{
    files_under, output_key, plan, read_states, reads_key, OutputsRecord, Plan, RecordedOutput,
    OUTPUTS_RECORD,
};
use super::spec::{formats, Output, Pipeline, Spec, Stage};
use super::{store, PipelineError};
use crate::campaign::{CampaignReport, CampaignSettings};
use crate::compare::RunCacheRef;
use std::collections::BTreeSet;
use std::path::Path;
use std::sync::Arc;

/// What a run did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunSummary {
    pub plan: Plan,
    /// The campaign report, when a stage ran.
    #[serde(skip)]
    pub report: Option<CampaignReport>,
    pub fv_runs_from_cache: usize,
    pub fv_runs_made: usize,
    /// Shots' reductions taken from the cache, and made (and kept).
    pub shots_from_cache: usize,
    pub shots_reduced: usize,
    /// Records read for a header not kept (a new or changed record).
    pub records_read: usize,
    pub out_dir: String,
}

/// The cache folder's stores: finite-volume runs, shots' reductions, records' headers.
#[derive(Debug, Clone)]
pub struct Stores {
    pub runs: Arc<store::DirCache>,
    pub shots: Arc<store::DirCache>,
    pub records: Arc<store::DirCache>,
}

impl Stores {
    pub fn new(cache_dir: &Path) -> Stores {
        Stores {
            runs: Arc::new(store::DirCache::new(cache_dir)),
            shots: Arc::new(store::DirCache::of(cache_dir, "shots")),
            records: Arc::new(store::DirCache::of(cache_dir, "records")),
        }
    }
}

/// The campaign settings the pipeline's stages give for the stages in `run`
/// ([`Spec::asked`], resolved), with the cache's stores.
pub fn settings(
    p: &Pipeline,
    run: &BTreeSet<Stage>,
    stores: &Stores,
) -> Result<CampaignSettings, crate::request::RequestError> {
    let mut asked = p.spec.asked(|s| run.contains(&s));
    asked.shots.calibration_dir = p.store.clone();
    asked.shots.rods_dir = p.rods.clone();
    let mut s = asked.campaign()?;
    s.models.cache = RunCacheRef::new(stores.runs.clone());
    s.calibration_only = !run.contains(&Stage::Analyse);
    s.reductions = RunCacheRef::new(stores.shots.clone());
    s.records = RunCacheRef::new(stores.records.clone());
    Ok(s)
}

/// Run the pipeline for `only` (all its outputs when empty), with the cache in `cache_dir`;
/// `progress` hears of each phase.
///
/// ```
/// use blastlab::pipeline::{load_text, run};
/// // one shot of the bundled campaign with the RPPL model: reduced once; run again, its
/// // output is up to date and nothing runs
/// let out = tempfile::tempdir()?;
/// let text = format!(
///     "[inputs]\nfiles = [\"../fixtures/twin/F480-L76.h5\"]\n\
///      [calibrate]\nfrom = \"factor\"\nfactor = 6.11e5\n\
///      [compare]\nfv = false\n\
///      [outputs]\ndir = {:?}\nwant = [\"impulses\"]\n",
///     out.path().join("result")
/// );
/// let p = load_text("pipelines/example.toml".as_ref(), &text, &[])?;
/// let cache = out.path().join("cache");
/// let first = run(&p, &[], &cache, Default::default())?;
/// assert_eq!(first.shots_reduced, 1);
/// assert!(out.path().join("result/impulses.csv").is_file());
/// let again = run(&p, &[], &cache, Default::default())?;
/// assert!(again.plan.outputs.iter().all(|o| o.up_to_date));
/// assert_eq!(again.shots_reduced, 0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run(
    p: &Pipeline,
    only: &[Output],
    cache_dir: &Path,
    progress: crate::progress::ProgressRef,
) -> Result<RunSummary, PipelineError> {
    let plan = plan(p, only, cache_dir)?;
    let mut summary = RunSummary {
        out_dir: p.out_dir.display().to_string(),
        report: None,
        fv_runs_from_cache: 0,
        fv_runs_made: 0,
        shots_from_cache: 0,
        shots_reduced: 0,
        records_read: 0,
        plan,
    };
    if !summary.plan.runs() {
        return Ok(summary);
    }
    let run_stages: BTreeSet<Stage> = summary
        .plan
        .parts
        .iter()
        .flat_map(|(o, _)| o.stages(&p.spec.compare))
        .collect();
    let stores = Stores::new(cache_dir);
    let report = if run_stages.contains(&Stage::Load) {
        let mut settings = settings(p, &run_stages, &stores)?;
        settings.progress = progress.clone();
        let input = p.records()?;
        Some(crate::campaign::run(&input, &settings)?)
    } else {
        None
    };
    let count = |c: &std::sync::atomic::AtomicUsize| c.load(std::sync::atomic::Ordering::Relaxed);
    summary.fv_runs_from_cache = count(&stores.runs.hits);
    summary.fv_runs_made = count(&stores.runs.stored);
    summary.shots_from_cache = count(&stores.shots.hits);
    summary.shots_reduced = count(&stores.shots.misses);
    summary.records_read = count(&stores.records.misses);
    // every output asked for is written (the ones up to date too: the folder is replaced
    // whole); outputs written before but not asked for this time are carried over
    progress.begin("write", summary.plan.parts.len() as u64);
    let previous = OutputsRecord::load(&p.out_dir);
    let stage = crate::io::Staged::new(&p.out_dir)?;
    // what this run's reductions read, as it was when they read it (the key part the plan
    // will compare against next time)
    let reads = match &report {
        Some(r) => read_states(r.reads.iter().filter_map(|p| p.to_str())),
        None => previous.reads.clone(),
    };
    let mut record = OutputsRecord {
        blastlab_version: crate::BUILD.to_string(),
        inputs: summary.plan.input_hashes.clone(),
        reads: reads.clone(),
        ..OutputsRecord::default()
    };
    for (o, parts) in &summary.plan.parts {
        let mut parts = parts.clone();
        for (n, v) in &mut parts {
            if n == "read" {
                *v = reads_key(&reads);
            }
        }
        let before = files_under(stage.path());
        write_output(&stage, *o, report.as_ref(), &p.spec)?;
        let files = files_written(&stage, &before)?;
        record.outputs.insert(
            o.name().to_string(),
            RecordedOutput {
                key: output_key(*o, &parts),
                parts,
                files,
            },
        );
        progress.advance("write");
    }
    carry_over(&previous, &mut record, &p.out_dir, &stage)?;
    let text =
        serde_json::to_string_pretty(&record).map_err(|e| crate::io::OutputError::Render {
            path: p.out_dir.join(OUTPUTS_RECORD),
            source: e.into(),
        })?;
    stage.write(OUTPUTS_RECORD, &(text + "\n"))?;
    stage.commit()?;
    progress.end("write");
    summary.report = report;
    Ok(summary)
}

/// The files written into the staging folder since `before` was listed, with their SHA-256.
fn files_written(
    stage: &crate::io::Staged,
    before: &[String],
) -> Result<Vec<(String, String)>, crate::io::OutputError> {
    files_under(stage.path())
        .into_iter()
        .filter(|f| !before.contains(f))
        .map(|f| {
            let sha = crate::provenance::sha256_file(&stage.path().join(&f)).map_err(|source| {
                crate::io::OutputError::Io {
                    path: stage.path().join(&f),
                    source,
                }
            })?;
            Ok((f, sha))
        })
        .collect()
}

/// Outputs written before but not asked for this time are carried over into the staging
/// folder (and `record`) when their files in `out_dir` are still the bytes recorded.
fn carry_over(
    previous: &OutputsRecord,
    record: &mut OutputsRecord,
    out_dir: &Path,
    stage: &crate::io::Staged,
) -> Result<(), crate::io::OutputError> {
    for (name, e) in &previous.outputs {
        if record.outputs.contains_key(name) {
            continue;
        }
        let mut ok = true;
        for (rel, sha) in &e.files {
            let (from, to) = (out_dir.join(rel), stage.path().join(rel));
            let same = crate::provenance::sha256_file(&from).is_ok_and(|h| &h == sha);
            if !same || to.exists() {
                ok = false;
                break;
            }
            if let Some(parent) = to.parent() {
                std::fs::create_dir_all(parent).map_err(|source| crate::io::OutputError::Io {
                    path: parent.to_path_buf(),
                    source,
                })?;
            }
            std::fs::copy(&from, &to).map_err(|source| crate::io::OutputError::Io {
                path: to.clone(),
                source,
            })?;
        }
        if ok {
            record.outputs.insert(name.clone(), e.clone());
        }
    }
    Ok(())
}

/// Write one output into the staging folder (`r`: the campaign, when a record output runs).
fn write_output(
    stage: &crate::io::Staged,
    o: Output,
    r: Option<&CampaignReport>,
    spec: &Spec,
) -> Result<(), crate::io::OutputError> {
    use crate::report::campaign as rc;
    let render = |file: &str, source: crate::error::Cause| crate::io::OutputError::Render {
        path: stage.path().join(file),
        source,
    };
    if o == Output::Design {
        let d = spec
            .design
            .as_ref()
            .ok_or_else(|| render("design.json", "no [design] section".into()))?
            .run()
            .map_err(|m| render("design.json", m.into()))?;
        let json = serde_json::to_string_pretty(&d).map_err(|e| render("design.json", e.into()))?;
        stage.write("design.json", &(json + "\n"))?;
        let charts = crate::report::design_charts::design_charts(
            &d.foam,
            &d.structure,
            &d.threats,
            &d.blasts,
            d.required_length_m,
        );
        for (name, text) in charts {
            stage.write(&format!("design/{name}"), &text)?;
        }
        return Ok(());
    }
    let r = r.ok_or_else(|| render(o.name(), "the campaign did not run".into()))?;
    match o {
        Output::Calibration => rc::write_calibrations(stage, r),
        Output::Impulses => {
            stage.write("impulses.csv", &rc::impulses_csv(r))?;
            Ok(())
        }
        Output::Brackets => {
            let json = serde_json::to_string_pretty(&r.groups)
                .map_err(|e| render("brackets.json", e.into()))?;
            stage.write("brackets.json", &(json + "\n"))?;
            Ok(())
        }
        Output::Shots => rc::write_shots(stage, r),
        Output::Summary => rc::write_summary(stage, r),
        Output::Report => {
            let formats = formats(&spec.report.formats).unwrap_or_default();
            crate::report::html::write_campaign(r, &stage.path().join("report"), formats)?;
            Ok(())
        }
        Output::Design => Ok(()),
    }
}
