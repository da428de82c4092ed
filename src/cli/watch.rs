//! `blastlab campaign DIR --out OUT --watch` and `blastlab run PIPELINE --watch`: the
//! campaign (or the pipeline, whose inputs are one folder) kept current as the DAQ writes its
//! records into the folder (issue 51).
//!
//! Each time files settle ([`blastlab::campaign::watch`]: size and time still for 300 ms over
//! two polls, 100 ms apart), or a shot's file goes, the campaign of every settled file is
//! run twice: first without
//! its models (a reduction of the shots, from the kept reductions of the ones seen before),
//! its summary and report written and the new shots' figures and verdicts printed; then with
//! the models asked for (their runs kept in the run cache, so only the new shot's and its
//! group's are made), written again. A file that settles while the models run stops them
//! (between two steps of a finite-volume run) and the round starts again with it. A file
//! still growing is not read; one that fails to read is listed as skipped, and read again
//! when it changes. Ctrl-C stops the models the same way; outputs are written whole (staged
//! and swapped in: [`blastlab::io::Staged`]) or not at all, so each is the last round's.
//! It exits 130, as a shell reports a command stopped by Ctrl-C.
//!
//! A pipeline's rounds are [`blastlab::pipeline::run`] of its settled files
//! ([`blastlab::pipeline::Pipeline::settled`]), the first with its compare stage off; its
//! caches make the shots seen before free.

use blastlab::campaign::watch::{Watcher, POLL, SETTLE};
use blastlab::campaign::{CampaignInput, CampaignReport, CampaignSettings};
use blastlab::error::Result;
use blastlab::request::CampaignJob;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// Set by SIGINT (the only thing the handler does: async-signal-safe).
static STOP: AtomicBool = AtomicBool::new(false);

fn on_interrupt() {
    #[cfg(unix)]
    {
        extern "C" fn handler(_: libc::c_int) {
            STOP.store(true, Ordering::SeqCst);
        }
        let h = handler as extern "C" fn(libc::c_int) as libc::sighandler_t;
        unsafe {
            libc::signal(libc::SIGINT, h);
            libc::signal(libc::SIGTERM, h);
        }
    }
}

/// What the poller and the rounds share.
struct Shared {
    watcher: Mutex<Watcher>,
    /// Files settled since the round began.
    pending: Mutex<Vec<PathBuf>>,
    /// A round's models are running (a settled file or Ctrl-C then stops them).
    models: AtomicBool,
    stop_models: Mutex<Option<blastlab::physics::work::InterruptGuard>>,
    done: AtomicBool,
}

/// What a watched folder's rounds run: a campaign or a pipeline.
trait Rounds {
    /// What one round reads, taken from the watcher at its start.
    type Input;
    fn input(&self, w: &Watcher) -> Result<Self::Input>;
    /// Whether models are asked for (a second pass, with them).
    fn models_asked(&self) -> bool;
    /// One pass, its outputs written: the campaign's report (None when nothing needed it).
    fn pass(&self, input: &Self::Input, models: bool) -> Result<Option<CampaignReport>>;
}

/// `campaign DIR --watch`.
struct CampaignRounds<'a> {
    job: &'a CampaignJob,
    without_models: CampaignSettings,
}

impl Rounds for CampaignRounds<'_> {
    type Input = CampaignInput;
    fn input(&self, w: &Watcher) -> Result<CampaignInput> {
        Ok(w.settled_input()?)
    }
    fn models_asked(&self) -> bool {
        self.job.settings.models.rppl || self.job.settings.models.fv
    }
    fn pass(&self, input: &CampaignInput, models: bool) -> Result<Option<CampaignReport>> {
        let s = if models {
            &self.job.settings
        } else {
            &self.without_models
        };
        let r = blastlab::campaign::run(input, s)?;
        self.job.write(&r)?;
        Ok(Some(r))
    }
}

/// `run PIPELINE --watch`.
struct PipelineRounds<'a> {
    pipeline: &'a blastlab::pipeline::Pipeline,
    without_models: blastlab::pipeline::Pipeline,
    only: &'a [blastlab::pipeline::Output],
    cache: &'a Path,
}

impl Rounds for PipelineRounds<'_> {
    type Input = blastlab::campaign::watch::Settled;
    fn input(&self, w: &Watcher) -> Result<Self::Input> {
        Ok(w.snapshot())
    }
    fn models_asked(&self) -> bool {
        let c = &self.pipeline.spec.compare;
        c.rppl || c.fv
    }
    fn pass(&self, input: &Self::Input, models: bool) -> Result<Option<CampaignReport>> {
        let mut p = if models {
            self.pipeline.clone()
        } else {
            self.without_models.clone()
        };
        p.settled = Some(input.clone());
        let s = blastlab::pipeline::run(&p, self.only, self.cache, Default::default())?;
        Ok(s.report)
    }
}

/// Watch `dir` with the campaign `job` until Ctrl-C, writing its outputs each round.
pub fn watch(dir: &Path, job: &CampaignJob) -> Result<()> {
    job.check_outputs()?;
    watch_with(
        dir,
        &CampaignRounds {
            job,
            without_models: job.settings.without_models(),
        },
    )
}

/// Watch the one folder of a pipeline's inputs until Ctrl-C, running the pipeline (its
/// outputs `only`, its runs kept in `cache`) each round.
pub fn watch_pipeline(
    p: &blastlab::pipeline::Pipeline,
    only: &[blastlab::pipeline::Output],
    cache: &Path,
) -> Result<()> {
    let [dir] = p.inputs.as_slice() else {
        return Err(super::BadInput(format!(
            "{}: --watch watches one folder of shots; the pipeline's inputs are {} paths",
            p.path.display(),
            p.inputs.len()
        ))
        .into());
    };
    watch_with(
        dir,
        &PipelineRounds {
            pipeline: p,
            without_models: p.without_models(),
            only,
            cache,
        },
    )
}

fn watch_with<R: Rounds>(dir: &Path, rounds: &R) -> Result<()> {
    if !dir.is_dir() {
        return Err(super::BadInput(format!(
            "--watch: {} is not a folder (it watches one folder of shots)",
            dir.display()
        ))
        .into());
    }
    on_interrupt();
    let shared = Arc::new(Shared {
        watcher: Mutex::new(Watcher::new(dir, SETTLE)),
        pending: Mutex::new(Vec::new()),
        models: AtomicBool::new(false),
        stop_models: Mutex::new(None),
        done: AtomicBool::new(false),
    });
    let poller = {
        let s = Arc::clone(&shared);
        std::thread::spawn(move || poll(&s))
    };
    println!(
        "watching {} for records (a file is read once it has held still for {} ms; Ctrl-C to stop)",
        dir.display(),
        SETTLE.as_millis()
    );
    let models_asked = rounds.models_asked();
    let mut count = 0u64;
    while !STOP.load(Ordering::SeqCst) {
        let new: Vec<PathBuf> = std::mem::take(&mut *lock(&shared.pending));
        if new.is_empty() {
            std::thread::sleep(POLL / 2);
            continue;
        }
        count += 1;
        lock(&shared.stop_models).take();
        let input = {
            let w = lock(&shared.watcher);
            rounds.input(&w)
        };
        let input = match input {
            Ok(i) => i,
            Err(e) => {
                eprintln!("error: {}", e.message());
                continue;
            }
        };
        // 1. the shots without their models: current within a second of the file closing
        let report = match rounds.pass(&input, false) {
            Ok(Some(r)) => r,
            Ok(None) => continue,
            Err(e) => {
                eprintln!("error: {}", e.message());
                continue;
            }
        };
        for s in blastlab::campaign::watch::shots_from(&report, &new) {
            println!("{}", blastlab::report::campaign::shot_line(s));
        }
        for (file, why) in report.skipped.iter().filter(|(f, _)| {
            new.iter()
                .any(|p| p.file_name() == Path::new(f).file_name())
        }) {
            println!("{file}: skipped ({why}); read again when it changes");
        }
        if !models_asked {
            continue;
        }
        // 2. the models, unless more files came in meanwhile (their round makes them)
        if !lock(&shared.pending).is_empty() || STOP.load(Ordering::SeqCst) {
            continue;
        }
        shared.models.store(true, Ordering::SeqCst);
        let result = rounds.pass(&input, true);
        shared.models.store(false, Ordering::SeqCst);
        let interrupted = STOP.load(Ordering::SeqCst) || !lock(&shared.pending).is_empty();
        match result {
            Ok(Some(report)) => {
                for s in blastlab::campaign::watch::shots_from(&report, &new)
                    .filter(|s| s.models.rppl.is_some() || s.models.fv.is_some())
                {
                    println!("  models: {}", blastlab::report::campaign::shot_line(s));
                }
                for g in &report.groups {
                    println!("  {}", blastlab::report::campaign::group_line(g));
                }
            }
            Ok(None) => {}
            Err(_) if interrupted => println!("  (models stopped: a new file, or Ctrl-C)"),
            Err(e) => eprintln!("error: {}", e.message()),
        }
    }
    shared.done.store(true, Ordering::SeqCst);
    let _ = poller.join();
    println!("stopped after {count} round(s); the outputs are the last round's");
    std::process::exit(130);
}

/// The poller: every [`POLL`], the files that settled go to `pending`, and a running
/// round's models are stopped (by a new file or Ctrl-C).
fn poll(s: &Shared) {
    while !s.done.load(Ordering::SeqCst) {
        std::thread::sleep(POLL);
        let stop = STOP.load(Ordering::SeqCst);
        let new = lock(&s.watcher).poll().unwrap_or_default();
        let any = !new.is_empty();
        if any {
            lock(&s.pending).extend(new);
        }
        if (stop || any) && s.models.load(Ordering::SeqCst) {
            let mut g = lock(&s.stop_models);
            if g.is_none() {
                *g = Some(blastlab::physics::work::interrupt());
            }
        }
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}
