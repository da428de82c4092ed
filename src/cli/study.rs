//! `blastlab study STUDY.toml [--out DIR] [--json] [--cache DIR | --no-cache] [--dask
//! ADDRESS]`: one call of [`blastlab::study::run_here`] (or, with `--dask`, the Python
//! package's `blastlab.study` on that cluster), its answer printed.

use super::BadInput;
use blastlab::error::{Failure, Result};
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(
    after_help = "Examples:\n  blastlab study studies/cladding.toml\n  blastlab study studies/cladding.toml --out study-out --json\n  blastlab study studies/cladding.toml --dask tcp://scheduler:8786"
)]
pub struct Args {
    /// The study file (TOML): [study], [threats], [[foams]], [substrate] (docs/STUDY.md).
    study: PathBuf,
    /// Write study.json, study.txt, runs.csv and the charts into this folder.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
    /// Keep the runs in this folder (default: .blastlab-cache beside the study file).
    #[arg(long, value_name = "DIR", conflicts_with = "no_cache")]
    cache: Option<PathBuf>,
    /// Keep no runs: make every one.
    #[arg(long)]
    no_cache: bool,
    /// Send the runs to the Dask cluster whose scheduler is at ADDRESS (tcp://host:8786),
    /// through the Python package (BLASTLAB_PYTHON, default python3, with blastlab and
    /// dask.distributed installed).
    #[arg(long, value_name = "ADDRESS")]
    dask: Option<String>,
}

pub fn run(a: Args) -> Result<()> {
    let cache = (!a.no_cache).then(|| {
        a.cache
            .clone()
            .unwrap_or_else(|| super::run::default_cache(&a.study))
    });
    if let Some(address) = &a.dask {
        return on_dask(&a, address, cache.as_deref());
    }
    let study = blastlab::study::spec::read(&a.study)?;
    let started = std::time::Instant::now();
    let mut plan = blastlab::study::Plan::new(study, cache.as_deref())?;
    let answer = blastlab::study::run_here(&mut plan)?;
    let written = match &a.out {
        Some(out) => Some(blastlab::study::write(&plan, &answer, out)?),
        None => None,
    };
    if a.json {
        super::print_json(&serde_json::to_value(&answer)?)?;
    } else {
        print!("{}", blastlab::study::text(&answer));
        if let Some(w) = &written {
            println!(
                "\nwritten to {}/: study.json, study.txt, runs.csv, charts (SVG)",
                w.display()
            );
        }
    }
    eprintln!(
        "runs: {} made, {} from the cache; {:.2} s",
        plan.made,
        plan.kept,
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `python -m blastlab._study`, exiting 3 (not 1 with a traceback) when the package is not
/// there.
const DRIVER: &str = "import sys\ntry:\n    import blastlab._study as s\nexcept ImportError as e:\n    print(f'--dask: {e}', file=sys.stderr)\n    sys.exit(3)\nsys.exit(s.main(sys.argv[1:]))\n";

/// The study on a Dask cluster: the Python package's driver, with this command's flags.
fn on_dask(a: &Args, address: &str, cache: Option<&std::path::Path>) -> Result<()> {
    let python = std::env::var("BLASTLAB_PYTHON").unwrap_or_else(|_| "python3".into());
    let mut cmd = std::process::Command::new(&python);
    // the driver, or exit 3 when that Python has no blastlab package to drive
    cmd.args(["-c", DRIVER])
        .arg(&a.study)
        .args(["--dask", address]);
    if let Some(out) = &a.out {
        cmd.arg("--out").arg(out);
    }
    match cache {
        Some(c) => {
            cmd.arg("--cache").arg(c);
        }
        None => {
            cmd.arg("--no-cache");
        }
    }
    if a.json {
        cmd.arg("--json");
    }
    let status = cmd.status().map_err(|e| {
        BadInput(format!(
            "--dask: cannot run {python:?} ({e}); set BLASTLAB_PYTHON to a Python with the blastlab package and dask.distributed"
        ))
    })?;
    match status.code() {
        Some(0) => Ok(()),
        Some(2) => Err(BadInput(format!("--dask {address}: the study was refused (above)")).into()),
        Some(3) => Err(BadInput(format!(
            "--dask: {python} has no blastlab package or no dask.distributed; install both (pip install ./python dask[distributed]) or set BLASTLAB_PYTHON"
        ))
        .into()),
        _ => Err(Failure::failed(format!("--dask {address}: the study did not finish (above)"))),
    }
}
