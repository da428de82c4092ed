//! `blastlab run PIPELINE [--only OUTPUT]... [--explain] [--set stage.key=value]...
//! [--cache DIR] [--json] [--watch]`: one call of [`blastlab::pipeline::run`] (or
//! [`blastlab::pipeline::plan`] with `--explain`; with `--watch` one a round, as the DAQ writes
//! into the pipeline's folder: [`super::watch`]).

use super::{print_json, BadInput};
use blastlab::error::Result;
use blastlab::pipeline::{self, Output, Pipeline};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// The pipeline file (e.g. pipelines/campaign.toml).
    pipeline: PathBuf,
    /// Compute only this output and what it needs (repeatable): calibration, impulses,
    /// brackets, shots, summary, report.
    #[arg(long, value_parser = output_name)]
    only: Vec<Output>,
    /// Print the plan (each output and stage: runs or up to date, and why) and stop.
    #[arg(long)]
    explain: bool,
    /// Override a setting of the pipeline file: stage.key=value (repeatable), e.g.
    /// `--set compare.fv=false` or `--set condition.window=64us`.
    #[arg(long = "set")]
    sets: Vec<String>,
    /// The cache folder (default: .blastlab-cache beside the pipeline file).
    #[arg(long)]
    cache: Option<PathBuf>,
    /// Answer in JSON (the plan, and what ran).
    #[arg(long)]
    json: bool,
    /// Keep watching the pipeline's folder of shots (its inputs must be one folder): each
    /// record the DAQ finishes writing is reduced as it settles, the outputs written again
    /// without the models first, then with them; a file still being written is not read.
    /// Ctrl-C stops (exit 130), the outputs whole.
    #[arg(long, conflicts_with_all = ["json", "explain"])]
    watch: bool,
}

fn output_name(s: &str) -> Result<Output, String> {
    Output::parse(s).ok_or_else(|| {
        format!(
            "unknown output {s:?}; expected one of {}",
            Output::ALL.map(|o| o.name()).join(", ")
        )
    })
}

/// The cache beside the pipeline file.
pub fn default_cache(pipeline: &Path) -> PathBuf {
    pipeline
        .parent()
        .unwrap_or(Path::new("."))
        .join(".blastlab-cache")
}

/// Run (or explain) a loaded pipeline and print what it did; `summary_json` prints the
/// campaign report instead (as `demo --json` does).
pub fn execute(
    p: &Pipeline,
    only: &[Output],
    cache: &Path,
    explain: bool,
    json: bool,
    summary_json: bool,
) -> Result<()> {
    if explain {
        let plan = pipeline::plan(p, only, cache)?;
        if json {
            return print_json(&serde_json::to_value(&plan)?);
        }
        print!("{}", plan.text());
        return Ok(());
    }
    let started = std::time::Instant::now();
    let s = pipeline::run(
        p,
        only,
        cache,
        super::progress::listener(json || summary_json),
    )?;
    let wall = started.elapsed().as_secs_f64();
    let ran = s.plan.runs();
    if summary_json {
        let text = std::fs::read_to_string(p.out_dir.join("summary.json")).map_err(|e| {
            BadInput(format!(
                "{}: no summary.json ({e}); the pipeline's outputs must include summary",
                p.out_dir.display()
            ))
        })?;
        let v: serde_json::Value = serde_json::from_str(&text)?;
        return print_json(&v);
    }
    if json {
        return print_json(&serde_json::to_value(&s)?);
    }
    // progress and timings on stderr (the outputs' bytes never hold a clock)
    for o in &s.plan.outputs {
        eprintln!(
            "{} {}",
            o.output,
            if o.up_to_date {
                "up to date (left as it is)"
            } else {
                "written"
            }
        );
    }
    if ran {
        eprintln!(
            "shots: {} reductions from the cache, {} reduced (records read: {}); finite-volume runs: {} from the cache, {} made; {wall:.2} s",
            s.shots_from_cache, s.shots_reduced, s.records_read, s.fv_runs_from_cache, s.fv_runs_made
        );
    } else {
        eprintln!("nothing to do: every output asked for is up to date ({wall:.2} s)");
    }
    if let Ok(md) = std::fs::read_to_string(p.out_dir.join("summary.md")) {
        print!("{md}");
    }
    println!("\nresults in {}/", p.out_dir.display());
    Ok(())
}

pub fn run(a: Args) -> Result<()> {
    let p = pipeline::load(&a.pipeline, &a.sets)?;
    let cache = a
        .cache
        .clone()
        .unwrap_or_else(|| default_cache(&a.pipeline));
    if a.watch {
        return super::watch::watch_pipeline(&p, &a.only, &cache);
    }
    execute(&p, &a.only, &cache, a.explain, a.json, false)
}
