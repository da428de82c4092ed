//! The `blastlab` command line: a thin clap front end over the library. Every command answers
//! a person (a short table with units) or a script (`--json`, SI units, stable keys).
//! Exit codes: 0 ok, 1 failure, 2 bad input.

mod calibrate;
mod campaign;
mod convert;
mod demo;
mod design;
mod filter;
mod fsi;
mod import;
mod info;
mod material;
mod model;
mod model_euler;
mod model_fv;
mod progress;
mod reduce;
mod run;
mod shpb;
mod study;
mod threat;
mod tube;
mod twin;
mod verify;
mod watch;

use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};

use blastlab::error::{BadInput, Result};

#[derive(Parser)]
#[command(
    name = "blastlab",
    version,
    about = "Shock-tube blast experiments on protective foams: records, reduction, models",
    after_help = "Exit codes: 0 ok, 1 failure, 2 bad input. Every command takes --json."
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Replace an output folder of blastlab's even when it holds files the user put there,
    /// and the twin's files of the same names in its folder (they are refused otherwise).
    #[arg(long, global = true)]
    force: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Describe a shot record in any layout (CSV, HDF5, MCAP, foreign text export).
    #[command(after_help = "Example:\n  blastlab info fixtures/foundation/S001.h5 --json")]
    Info(info::Args),
    /// Convert a record to the layout OUT's extension names (.csv, .h5, .mcap), losslessly.
    #[command(
        after_help = "Example:\n  blastlab convert fixtures/foundation/S001.csv /tmp/S001.mcap"
    )]
    Convert(convert::Args),
    /// Import another program's text export as a blastlab record.
    #[command(
        after_help = "Example:\n  blastlab import fixtures/external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt cama.h5 \\\n      --rename A1=SG1,A2=SG2 --set kind=other --set rod_id=SHPB-incident"
    )]
    Import(import::Args),
    /// Convert, filter and calibrate a shot: pressures in Pa, the ring-filtered gauge mean,
    /// the transmitted stress; arrivals, Friedlander fit and bending in the metadata.
    #[command(
        after_help = "Examples:\n  blastlab filter shot.h5 shot-filtered.h5 --window auto\n  blastlab filter shot.h5 out.csv --window 64us --factor 2.4e6 --json"
    )]
    Filter(filter::Args),
    /// Calibrate the short rod on direct-blast shots against the reference pressure.
    #[command(after_help = "Example:\n  blastlab calibrate D1.h5 D2.h5 D3.h5 --rod R1 --save")]
    Calibrate(calibrate::Args),
    /// The stored calibrations: list, show.
    #[command(
        subcommand,
        after_help = "Examples:\n  blastlab calibration list\n  blastlab calibration show R1 --json"
    )]
    Calibration(calibrate::CalibrationCommand),
    /// Foam materials: fit an envelope to a quasi-static curve, list the library.
    #[command(subcommand)]
    Material(material::MaterialCommand),
    /// Models of a specimen: the RPPL shock model, the finite-volume foam bar, and the Euler
    /// equations of the gas.
    #[command(subcommand)]
    Model(model::ModelCommand),
    /// Size a foam cladding for a set of threats (seed Ch. 6), or list iso-damage points.
    #[command(
        after_help = "Examples:\n  blastlab design --foam sigma0=3.27MPa,eps_d=0.5,rho=60 --structure k=5.38e8,m=193.53,yc=10mm --blast 6MPa:3.3kPa.s --blast 7.7MPa:3kPa.s\n  blastlab design pi --pulse rectangular --tau 0.5,1,2,4 --json"
    )]
    Design(design::Args),
    /// A design study: the foam length each threat needs, with the band of the foams'
    /// scatter, the p-i diagram and the runs behind it; here on every core, or on a Dask
    /// cluster.
    Study(study::Args),
    /// A threat: the Kingery-Bulmash blast of a charge at a standoff (arrival, incident and
    /// reflected overpressure and impulse, duration) and the reflected pulse at the face.
    #[command(
        after_help = "Examples:\n  blastlab threat 100kg@20m\n  blastlab threat 5kg-C4@3m --burst free-air --json"
    )]
    Threat(threat::Args),
    /// Plan a shot: ideal shock-tube theory and the numerical tube, with pressure histories
    /// at gauges (seed Sec 5.2, Ch. 3).
    #[command(
        after_help = "Example:\n  blastlab tube --driver helium:10bar:2m --driven air:1bar:1.5m --gauge P1:0mm --gauge P2:45mm --json"
    )]
    Tube(tube::TubeArgs),
    /// The foam specimen at the end of the shock tube, coupled to the gas (seed Sec 3.5.2)
    /// and uncoupled: face histories, compacted length, L_cr, energy terms (Eq 3.44).
    #[command(
        after_help = "Example:\n  blastlab fsi --material al-foam-150 --length 0.5m --tube \"--driver air:150atm:7.5cm:2270K --driven air:1atm:1.425m\" --out fsi-out --json"
    )]
    Fsi(fsi::FsiArgs),
    /// The digital twin: shot records computed from the physics (tube or pulse, foam by
    /// finite volumes, rod, transducers, amplifiers, ADC) with truth files.
    #[command(after_help = "Example:\n  blastlab twin fixtures/twin/campaign.toml fixtures/twin")]
    Twin(twin::Args),
    /// Reduce shots: applied peak and impulse, transmitted plateau, peak, impulse and
    /// enhancement, the RPPL and finite-volume models; a direct shot's drift check.
    #[command(
        after_help = "Examples:\n  blastlab reduce F384-L200.mcap\n  blastlab reduce shot.h5 --factor 6.1e5 --models none --json\n  blastlab reduce shot.h5 --calibration R1/2026-11-16 --out reduced"
    )]
    Reduce(reduce::Args),
    /// Reduce a split-Hopkinson (Kolsky) bar shot: the three waves at the specimen's faces,
    /// its stress, strain and strain rate, the faces' balance, and a foam's plateau,
    /// densification, energy and Eq 4.1 law (a material file for --material).
    #[command(
        after_help = "Examples:\n  blastlab shpb fixtures/shpb/al-foam-351.csv --bar AL20 --specimen 10mm:15mm --density 351kg/m3 --eps-d 0.818 --out bar-out\n  blastlab shpb fixtures/external-daq/SeeSst_SHPB_001_Ti25_30b_Al12b_0_001.txt --bar my-bar.toml --incident A1,A2 --transmitted A3,A4 --dispersion pochhammer-chree --json"
    )]
    Shpb(shpb::Args),
    /// A folder of shots: calibrate the rod on its direct shots, reduce every foam shot,
    /// group by material and blast, bracket L_cr and L_th beside the models' L_cr.
    #[command(
        after_help = "Examples:\n  blastlab campaign fixtures/twin --out campaign-out\n  blastlab campaign shots/ --factor 6.1e5 --json"
    )]
    Campaign(campaign::Args),
    /// The main job on the bundled campaign (fixtures/twin), as `campaign --out OUT_DIR`.
    #[command(after_help = "Example:\n  blastlab demo demo-out")]
    Demo(demo::Args),
    /// Run a pipeline (pipelines/*.toml): only the stages its outputs need, each finite-volume
    /// run taken from the cache when its inputs have not changed; --explain prints the plan.
    #[command(
        after_help = "Examples:\n  blastlab run pipelines/campaign.toml --explain\n  blastlab run pipelines/campaign.toml --only impulses\n  blastlab run pipelines/shot.toml --set compare.fv=false"
    )]
    Run(run::Args),
    /// Does blastlab reproduce the dissertation? The seed's published numbers and the exact
    /// solutions beside blastlab's, one table a group; exit 1 if any lies outside its
    /// tolerance.
    #[command(
        after_help = "Examples:\n  blastlab verify\n  blastlab verify --group riemann --json\n  blastlab verify --out verify-out"
    )]
    Verify(verify::Args),
}

/// Parse the arguments and run the command.
pub fn run() -> Result<()> {
    use clap::{CommandFactory, FromArgMatches};
    let cli = Cli::from_arg_matches(&negatives_are_values(Cli::command()).get_matches())
        .unwrap_or_else(|e| e.exit());
    blastlab::io::set_force(cli.force);
    match cli.command {
        Command::Info(a) => info::run(a),
        Command::Convert(a) => convert::run(a),
        Command::Import(a) => import::run(a),
        Command::Filter(a) => filter::run(a),
        Command::Shpb(a) => shpb::run(a),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Calibration(c) => calibrate::run_store(c),
        Command::Model(c) => model::run(c),
        Command::Material(c) => material::run(c),
        Command::Design(a) => design::run(a),
        Command::Study(a) => study::run(a),
        Command::Threat(a) => threat::run(a),
        Command::Tube(a) => tube::run_cli(a),
        Command::Fsi(a) => fsi::run(a),
        Command::Twin(a) => twin::run(a),
        Command::Reduce(a) => reduce::run(a),
        Command::Campaign(a) => campaign::run(a),
        Command::Demo(a) => demo::run(a),
        Command::Run(a) => run::run(a),
        Command::Verify(a) => verify::run(a),
    }
}

/// Every command takes `--x -1` as the value -1 (clap's default reads it as an unknown flag:
/// "unexpected argument '-1' found", issue 31 case 15), so a value's own check answers: a
/// negative lag or position is taken, a negative length is refused by its parser with the
/// value named. (`--x=-5us`, with a unit, always worked.)
fn negatives_are_values(c: clap::Command) -> clap::Command {
    let names: Vec<String> = c
        .get_subcommands()
        .map(|s| s.get_name().to_string())
        .collect();
    let mut c = c.allow_negative_numbers(true);
    for n in names {
        c = c.mut_subcommand(n, negatives_are_values);
    }
    c
}

/// The limits of a solver's work (`blastlab::physics::work`), shared by the commands that run
/// one.
#[derive(clap::Args, Debug, Clone)]
pub struct WorkFlags {
    /// The most cell updates the run may take (it is estimated and refused up front past
    /// this; the default is about a minute and a half of one core).
    #[arg(long, default_value = "2e9", value_parser = positive_number)]
    pub max_work: f64,
    /// The most memory its output may hold, in bytes with an optional suffix (kB, MB, GB).
    #[arg(long, default_value = "2GB", value_parser = byte_size)]
    pub max_memory: f64,
}

impl WorkFlags {
    pub fn limits(&self) -> blastlab::physics::work::Limits {
        blastlab::physics::work::Limits {
            max_cell_updates: self.max_work,
            max_bytes: self.max_memory,
        }
    }
}

/// A finite number (clap's own f64 parser takes "nan" and "inf").
pub fn finite_number(text: &str) -> Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{text:?} is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{text:?} is not a finite number"))
    }
}

/// A finite number above zero.
pub fn positive_number(text: &str) -> Result<f64, String> {
    let v = finite_number(text)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{text} is not above zero"))
    }
}

/// A finite number of zero or more.
pub fn non_negative_number(text: &str) -> Result<f64, String> {
    let v = finite_number(text)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("{text} is negative"))
    }
}

/// A finite number in (0, 1] (a Courant number, a fraction).
pub fn unit_fraction(text: &str) -> Result<f64, String> {
    let v = finite_number(text)?;
    if v > 0.0 && v <= 1.0 {
        Ok(v)
    } else {
        Err(format!("{text} lies outside (0, 1]"))
    }
}

/// A byte count: a number with an optional kB/MB/GB (powers of 1024) suffix.
pub fn byte_size(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let (num, scale) = [
        ("GB", 1024f64.powi(3)),
        ("MB", 1024f64.powi(2)),
        ("kB", 1024.0),
        ("B", 1.0),
    ]
    .iter()
    .find_map(|(u, k)| t.strip_suffix(u).map(|n| (n, *k)))
    .unwrap_or((t, 1.0));
    positive_number(num)
        .map(|v| v * scale)
        .map_err(|e| format!("{text:?}: {e}; expected e.g. 2GB"))
}

/// Refuse to write over an input, into a folder, or to a path no file system takes
/// ([`blastlab::io::refuse_overwrite`]).
fn refuse_overwrite(input: &Path, output: &Path) -> Result<()> {
    Ok(blastlab::io::refuse_overwrite(input, output)?)
}

/// Print JSON (pretty, with a final newline) to stdout.
fn print_json(v: &serde_json::Value) -> Result<()> {
    println!("{}", serde_json::to_string_pretty(v)?);
    Ok(())
}

/// Set the provenance keys of a derived record ([`blastlab::record::stamp_derived`]).
fn stamp_provenance(
    record: &mut blastlab::record::Record,
    input: &Path,
    action: &str,
) -> Result<()> {
    stamp_provenance_with(
        record,
        input,
        action,
        blastlab::provenance::PendingSha256::start(input),
    )
}

/// [`stamp_provenance`] with the hash started earlier.
fn stamp_provenance_with(
    record: &mut blastlab::record::Record,
    input: &Path,
    action: &str,
    hash: blastlab::provenance::PendingSha256,
) -> Result<()> {
    Ok(blastlab::record::stamp_derived(
        record, input, action, hash,
    )?)
}

type PathArg = PathBuf;

/// The folder a command writes: given as its positional OUT_DIR or as `--out DIR` (the same
/// in every command that writes a folder), not both unless they agree; `default` when
/// neither is given (None: one is required).
fn out_dir(
    positional: Option<&Path>,
    flag: Option<&Path>,
    default: Option<&Path>,
) -> Result<PathBuf> {
    match (positional, flag, default) {
        (Some(p), Some(f), _) if p != f => Err(BadInput(format!(
            "two output folders: {} and --out {}; give one",
            p.display(),
            f.display()
        ))
        .into()),
        (Some(p), _, _) | (None, Some(p), _) | (None, None, Some(p)) => Ok(p.to_path_buf()),
        (None, None, None) => {
            Err(BadInput("no output folder: give OUT_DIR or --out DIR".into()).into())
        }
    }
}

/// Parse `--window calibration|auto|DURATION` ([`blastlab::request::Spelling::window`]: one
/// rule for every command that filters).
pub fn window_flag(text: &str) -> Result<blastlab::dsp::window::Window> {
    Ok(blastlab::request::Spelling::Flags.window(text)?)
}
