//! `blastlab reduce FILE... [--calibration C | --factor F] [--models rppl,fv|none] [--out DIR]
//! [--json]`: one call of [`blastlab::reduce::shot`] per file.

use super::{print_json, BadInput, PathArg};
use blastlab::calibration::choose::{store_dir, CalibrationChoice};
use blastlab::compare::ModelSettings;
use blastlab::error::{Failure, Result};
use blastlab::reduce::{ReduceSettings, ShotReduction};
use serde_json::json;
use std::path::PathBuf;

/// The flags `reduce` and `campaign` share: the calibration, the rods, the models, the
/// filter window.
#[derive(clap::Args)]
pub struct ReductionFlags {
    /// A calibration file, or ROD/DATE under the calibration folder, for every shot.
    /// Default: the newest calibration of each record's rod dated on or before the record
    /// (a campaign calibrates on its own direct shots first).
    #[arg(long, conflicts_with = "factor")]
    pub calibration: Option<String>,
    /// A calibration factor in Pa per volt of the filtered gauge mean, for every shot.
    #[arg(long, value_parser = super::positive_number)]
    pub factor: Option<f64>,
    /// The folder of calibrations (else $BLASTLAB_CALIBRATION_DIR, else ./calibration).
    #[arg(long)]
    pub calibration_dir: Option<PathBuf>,
    /// The folder of rod descriptions (else $BLASTLAB_RODS_DIR, else ./data/rods; R1 is built in).
    #[arg(long)]
    pub rods_dir: Option<PathBuf>,
    /// The models to compare with: rppl, fv, both (rppl,fv) or none.
    #[arg(long, default_value = "rppl,fv")]
    pub models: String,
    /// Skip the finite-volume runs at 0.8, 0.9, 1.1 and 1.2 times the length.
    #[arg(long)]
    pub no_sweep: bool,
    /// Cells of the finite-volume bar: `auto[:TOL]` (from 25, doubled until the nominal
    /// run's plateau, peak and arrival change by at most TOL, default 1%, over a doubling;
    /// the sweep at the cells chosen; a campaign's L_cr refined from half of them to 2%) or a
    /// number (the seed's setup: 100).
    #[arg(long, default_value = "auto")]
    pub cells: String,
    /// Moving-average window: `calibration` (the one stored with the calibration, else
    /// auto), `auto` (this shot's ring period) or a duration such as `64us`.
    #[arg(long, default_value = "calibration")]
    pub window: String,
    /// How each figure's uncertainty (k = 2) is propagated from its sources: `linear`, or
    /// `mc[:DRAWS]` (a Monte Carlo over the shot's own reduction, 1000 draws by default).
    #[arg(long, default_value = "linear")]
    pub uncertainty: String,
    /// The limits of one shot's finite volumes as a whole (the ladder of `--cells auto` to
    /// its last rung and the sweep, estimated before the first run); in a campaign also of
    /// every run of its shots and L_cr searches together (each charged before it starts).
    #[command(flatten)]
    pub work: super::WorkFlags,
}

/// The report flags `reduce` and `campaign` share.
#[derive(clap::Args)]
pub struct ReportFlags {
    /// Write the HTML report: DIR/index.html and DIR/ID.html per shot (inline figures,
    /// opens offline).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// With --report: also write the figures as files, svg, png or svg,png (DIR/figures/).
    #[arg(long, default_value = "")]
    pub format: String,
}

#[derive(clap::Args)]
pub struct Args {
    /// Shot records (any layout), foam or direct.
    #[arg(required = true)]
    files: Vec<PathArg>,
    #[command(flatten)]
    flags: ReductionFlags,
    /// Write DIR/ID/: the filtered record, the traces, the plot and the reduction (JSON).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    report: ReportFlags,
    /// Compare the applied pressure with a threat, CHARGE@STANDOFF[:BURST] (e.g. 100kg@20m):
    /// its reflected pulse beside the measured one in the figures, the report and the JSON.
    #[arg(long)]
    threat: Option<String>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

pub use blastlab::report::XT_ROWS;

/// Parse `--format`.
pub fn formats(text: &str) -> Result<blastlab::report::html::Formats> {
    blastlab::report::html::Formats::parse(text)
        .ok_or_else(|| BadInput(format!("--format {text}: expected svg, png or svg,png")).into())
}

/// Parse `--models` ([`ModelSettings::named`]) and `--cells`.
pub fn model_settings(f: &ReductionFlags) -> Result<ModelSettings> {
    let text = &f.models;
    let mut m = ModelSettings::named(text.split(',').map(str::trim), !f.no_sweep).map_err(
        |e| -> Failure {
            BadInput(format!(
                "--models {text}: {e}; expected rppl, fv, rppl,fv or none"
            ))
            .into()
        },
    )?;
    super::cells_flag(&f.cells)?.apply(&mut m);
    m.limits = f.work.limits();
    Ok(m)
}

/// Parse `--calibration`/`--factor` into a choice ([`CalibrationChoice::given`]).
pub fn calibration_choice(
    calibration: &Option<String>,
    factor: Option<f64>,
    dir: &Option<PathBuf>,
) -> Result<Option<CalibrationChoice>> {
    Ok(CalibrationChoice::given(
        factor,
        calibration.clone(),
        store_dir(dir.as_deref()),
    )?)
}

fn mpa(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{:.4} MPa", x / 1e6))
}

/// The text a person reads.
pub fn print_text(r: &ShotReduction) {
    print_setup(r);
    print_applied(r);
    print_transmitted(r);
    if let Some(b) = &r.uncertainty {
        print!("{}", blastlab::reduce::uncertainty::text(b));
    }
    print_models(r);
    print_direct(r);
    print_instruments(r);
}

/// The shot, its calibration, filter window and specimen.
fn print_setup(r: &ShotReduction) {
    println!("{} ({})", r.shot_id, r.kind);
    println!(
        "  calibration  {:.5e} Pa/V{} ({})",
        r.calibration.factor_pa_per_v,
        r.calibration
            .uncertainty_rel
            .map_or(String::new(), |u| format!(" +- {:.2}%", 100.0 * u)),
        r.calibration.source
    );
    println!(
        "  window       {:.2} us ({}); ring {}",
        r.filter_window_s * 1e6,
        r.window_source,
        r.ring_period_s
            .map_or("-".into(), |p| format!("{:.2} us", p * 1e6))
    );
    if let Some(s) = &r.specimen {
        println!(
            "  specimen     {} ({:.0} kg/m3), L = {:.1} mm",
            s.material,
            s.density_kg_m3,
            s.length_m * 1e3
        );
    }
}

/// The applied pressure and its Friedlander fit.
fn print_applied(r: &ShotReduction) {
    if let Some(a) = &r.applied {
        println!(
            "  applied      arrival {:.3} ms, peak {} (raw max {}), impulse {:.1} Pa.s over {:.3} ms",
            a.arrival_s * 1e3,
            mpa(Some(a.peak_pa)),
            mpa(Some(a.raw_max_pa)),
            a.impulse_pa_s,
            a.positive_duration_s * 1e3
        );
        if let Some(f) = &a.friedlander {
            println!(
                "  Friedlander  peak {}, Td {:.3} ms, b {:.3}, impulse {:.1} Pa.s, residual {:.1}%",
                mpa(Some(f.peak_pa)),
                f.duration_s * 1e3,
                f.decay,
                f.impulse_pa_s,
                100.0 * f.residual_rel
            );
        }
    }
}

/// The transmitted stress, the impulse ratio and the threat it is set against.
fn print_transmitted(r: &ShotReduction) {
    if let Some(t) = &r.transmitted {
        let u = t.uncertainty_rel.map_or(String::new(), |u| {
            format!(" (+- {:.2}% from the calibration)", 100.0 * u)
        });
        println!(
            "  transmitted  arrival {:.3} ms, plateau {}{} from {} for {}{}",
            t.arrival_s * 1e3,
            mpa(t.plateau_pa),
            u,
            t.plateau_start_s
                .map_or("-".into(), |s| format!("{:.3} ms", s * 1e3)),
            t.plateau_duration_s
                .map_or("-".into(), |s| format!("{:.3} ms", s * 1e3)),
            t.no_plateau
                .as_deref()
                .map_or(String::new(), |w| format!(" (no plateau: {w})"))
        );
        println!(
            "               peak {} at {:.3} ms, impulse {:.1} Pa.s, peak after plateau / plateau {}, {} -> {}",
            mpa(Some(t.peak_pa)),
            t.peak_time_s * 1e3,
            t.impulse_pa_s,
            t.enhancement_ratio.map_or("-".into(), |r| format!("{r:.2}")),
            if t.enhanced { "enhanced" } else { "not enhanced" },
            t.regime
        );
        if let Some(v) = &t.verdicts {
            println!("               {}", v.text(t.regime));
        }
    }
    if let Some(i) = r.impulse_ratio {
        println!("  impulse ratio {i:.3} (transmitted / applied)");
    }
    if let Some(t) = &r.threat {
        let ratio = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:.3}"));
        println!(
            "  threat       {}: reflected peak {}, impulse {:.1} Pa.s, Td {:.3} ms; measured / threat: peak {}, impulse {}",
            t.description,
            mpa(Some(t.peak_pa)),
            t.impulse_pa_s,
            t.duration_s * 1e3,
            ratio(t.peak_ratio),
            ratio(t.impulse_ratio)
        );
    }
}

/// The RPPL and finite-volume comparisons.
fn print_models(r: &ShotReduction) {
    if let Some(m) = &r.models.rppl {
        println!(
            "  RPPL         sigma0 {}, eps_D {:.2}: T_c {:.3} ms, L_cr {:.1} mm; plateau error {}, duration error {}, nrmse {:.3}",
            mpa(Some(m.sigma0_pa)),
            m.eps_d,
            m.t_c_s * 1e3,
            m.l_cr_m * 1e3,
            pct(m.errors.plateau_rel),
            pct(m.errors.plateau_duration_rel),
            m.errors.nrmse
        );
        if let Some(s) = &m.spread {
            println!(
                "  RPPL band    {}",
                blastlab::report::campaign::rppl_spread_text(s)
            );
        }
        if let Some(i) = &m.implied {
            println!(
                "  implied RPPL sigma0 {}{}, eps_D {} ({})",
                mpa(Some(i.sigma0_pa)),
                i.sigma0_from_duration_pa.map_or(String::new(), |s| format!(
                    " (from the duration: {})",
                    mpa(Some(s))
                )),
                match (i.eps_d, i.eps_d_min) {
                    (Some(e), _) => format!("{e:.3}"),
                    (None, Some(e)) => format!("> {e:.3}"),
                    _ => "-".into(),
                },
                i.basis
            );
        }
    }
    if let Some(f) = &r.models.fv {
        let n = &f.nominal;
        println!(
            "  FV ({} cells) plateau {}, peak {}, {}; errors: plateau {}, peak {}, arrival {}, nrmse {:.3}",
            n.cells,
            mpa(n.figures.plateau_pa),
            mpa(n.figures.peak_pa),
            n.figures.regime.map_or("-", |r| r.as_str()),
            pct(n.errors.plateau_rel),
            pct(n.errors.peak_rel),
            n.errors.arrival_s.map_or("-".into(), |a| format!("{:+.3} ms", a * 1e3)),
            n.errors.nrmse
        );
        if let Some(r) = &f.refinement {
            println!("    {}", r.describe("plateau, peak and arrival"));
        }
        for s in &f.sweep {
            println!(
                "    x{:.1} L = {:.0} mm: plateau {}, peak {}, {}, nrmse {:.3}",
                s.length_factor,
                s.length_m * 1e3,
                mpa(s.figures.plateau_pa),
                mpa(s.figures.peak_pa),
                s.figures.regime.map_or("-", |r| r.as_str()),
                s.errors.nrmse
            );
        }
    }
}

/// A direct shot's rod peak and the factors it implies.
fn print_direct(r: &ShotReduction) {
    if let Some(d) = &r.direct {
        println!("  rod peak     {}", mpa(Some(d.rod_peak_pa)));
        for i in [&d.against_reference, &d.against_p1].into_iter().flatten() {
            println!(
                "  against {:<4} {:.5e} Pa/V ({:+.2}% from the calibration used), residual {:.1}%",
                i.reference,
                i.factor_pa_per_v,
                100.0 * i.drift_rel,
                100.0 * i.residual_rel
            );
        }
    }
}

/// The channels' verdicts and the warnings.
fn print_instruments(r: &ShotReduction) {
    let faults: Vec<&blastlab::dsp::health::Finding> = r
        .instruments
        .iter()
        .filter(|f| f.is_fault() || f.action != blastlab::dsp::health::Action::None)
        .collect();
    if faults.is_empty() {
        println!("  instruments  all {} channels ok", r.instruments.len());
    } else {
        println!(
            "  instruments  {} of {} channel verdicts not ok (each also a warning below):",
            faults.len(),
            r.instruments.len()
        );
        for f in faults {
            println!("               {}", f.line());
        }
    }
    for w in &r.warnings {
        println!("  warning: {w}");
    }
}

fn pct(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{:+.1}%", 100.0 * x))
}

pub fn run(a: Args) -> Result<()> {
    let f = &a.flags;
    let settings = ReduceSettings {
        calibration: calibration_choice(&f.calibration, f.factor, &f.calibration_dir)?
            .unwrap_or_else(|| CalibrationChoice::Store(store_dir(f.calibration_dir.as_deref()))),
        window: super::window_flag(&f.window)?,
        models: model_settings(f)?,
        rods_dir: f.rods_dir.clone(),
        reference: blastlab::dsp::condition::UPSTREAM_CHANNEL.into(),
        keep_traces: a.out.is_some() || a.report.report.is_some(),
        uncertainty: super::uncertainty_flag(&f.uncertainty)?,
    };
    let mut settings = settings;
    if a.report.report.is_some() {
        settings.models.xt_rows = XT_ROWS;
    }
    let formats = formats(&a.report.format)?;
    if let (Some(o), Some(r)) = (&a.out, &a.report.report) {
        blastlab::io::check_apart(("--out", o), ("--report", r))?;
    }
    let stage = match &a.out {
        Some(out) => Some(blastlab::io::Staged::new(out)?),
        None => None,
    };
    let mut all = Vec::new();
    let mut pressure_only: Vec<blastlab::reduce::pressure::PressureShot> = Vec::new();
    for f in &a.files {
        // a record with pressures and no gauges is reduced for what its pressures hold,
        // with no rod and no calibration (blastlab::reduce::pressure)
        let rec = blastlab::record::read_record(f)
            .map_err(blastlab::reduce::ReduceError::from)?
            .record;
        if blastlab::reduce::pressure::is_pressure_only(&rec) {
            let r = blastlab::reduce::pressure::shot_file(f, Some(&rec))?;
            let taken = all
                .iter()
                .map(|o: &blastlab::reduce::ShotReduction| {
                    (&o.shot_id, o.source.as_ref().map(|s| s.file.clone()))
                })
                .chain(
                    pressure_only
                        .iter()
                        .map(|o| (&o.shot_id, o.source.as_ref().map(|s| s.file.clone()))),
                )
                .find(|(id, _)| **id == r.shot_id)
                .map(|(_, file)| file.unwrap_or_else(|| "an earlier record".into()));
            if let Some(first) = taken {
                return Err(super::BadInput(format!(
                    "the same shot {} is in {first} and {}: give each record once, or set one's shot_id (blastlab import --set shot_id=...)",
                    r.shot_id,
                    f.display()
                ))
                .into());
            }
            if let Some(s) = &stage {
                let json = serde_json::to_string_pretty(&r)?;
                s.write(&format!("{}/reduction.json", r.shot_id), &json)?;
            }
            pressure_only.push(r);
            continue;
        }
        let mut r = blastlab::reduce::shot_file(f, Some(&rec), &settings)?;
        let file = f.display().to_string();
        if let Some(spec) = &a.threat {
            blastlab::reduce::threat::compare(&mut r, spec)
                .map_err(|e| super::BadInput(format!("--threat {e}")))?;
        }
        // one shot id, one folder and one page: a second record of it would replace the first
        if let Some(first) = all
            .iter()
            .find(|o: &&blastlab::reduce::ShotReduction| o.shot_id == r.shot_id)
        {
            return Err(super::BadInput(format!(
                "the same shot {} is in {} and {file}: give each record once, or set one's shot_id (blastlab import --set shot_id=...)",
                r.shot_id,
                first.source.as_ref().map_or("an earlier record", |s| s.file.as_str())
            ))
            .into());
        }
        if let Some(s) = &stage {
            blastlab::report::shot::write_into(s, &format!("{}/", r.shot_id), &r)?;
        }
        all.push(r);
    }
    let written = match stage {
        Some(s) => Some(s.commit()?),
        None => None,
    };
    let reported = match &a.report.report {
        Some(dir) if !all.is_empty() => {
            Some(blastlab::report::html::write_shots(&all, dir, formats)?)
        }
        _ => None,
    };
    if a.json {
        let v = match (all.len(), pressure_only.len()) {
            (1, 0) => serde_json::to_value(&all[0])?,
            (0, 1) => serde_json::to_value(&pressure_only[0])?,
            (_, 0) => json!({ "shots": all }),
            _ => json!({ "shots": all, "pressure_only": pressure_only }),
        };
        return print_json(&v);
    }
    for r in &all {
        print_text(r);
    }
    for r in &pressure_only {
        print!("{r}");
    }
    if a.report.report.is_some() && !pressure_only.is_empty() {
        println!(
            "note: the report has no page for a pressure-only shot ({}); its figures are above and in --json",
            pressure_only.iter().map(|r| r.shot_id.as_str()).collect::<Vec<_>>().join(", ")
        );
    }
    if let Some(w) = written {
        println!("written to {}/ (one folder per shot)", w.display());
    }
    if let Some(w) = reported {
        println!("report: {}/index.html", w.display());
    }
    Ok(())
}
