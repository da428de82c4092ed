//! Run time against error of what the comparison runs (issue 27, item 6): the finite
//! volumes' plateau, peak and arrival on each foam shot of the bundled campaign
//! (`fixtures/twin`), reduced as `blastlab reduce` does (the measured P1 as the load, the rod
//! under the specimen, the moving-average filter), with 25 ... 3200 cells, and the
//! campaign's finite-volume L_cr of each group (bisected to 2% at a fixed count, 25 ... 800
//! cells), for the scheme the comparison runs (WAF, van Leer) and for Godunov's.
//!
//! The error of each figure is taken against WAF's run with the most cells (3200, or 800 for
//! the L_cr; their own error, by the first-order convergence of captured fronts, is about
//! their difference from half as many): the plateau, the peak and the L_cr relative, the
//! arrival in microseconds (read on the record's samples, 1.6 us apart). The run time of a
//! shot's figures is the reduction with the finite volumes less the one without (best of 3;
//! one run from 1600 cells), the L_cr's the whole campaign at those cells (one run; it
//! includes the shots' own runs).
//!
//! `cargo run --release --example work_precision [OUT.svg]` prints the tables of
//! BENCHMARKS.md and, given a path, draws the work-precision figure (error against time, both
//! logarithmic, one line a scheme and figure, lower left is better).

use blastlab::calibration::choose::CalibrationChoice;
use blastlab::campaign::{CampaignCalibration, CampaignInput, CampaignSettings};
use blastlab::compare::{FvCells, ModelSettings};
use blastlab::physics::fv::{Limiter, Scheme};
use blastlab::reduce::{shot_file, ReduceSettings};
use std::path::Path;
use std::time::Instant;

const CELLS: [usize; 8] = [25, 50, 100, 200, 400, 800, 1600, 3200];
const LCR_CELLS: [usize; 6] = [25, 50, 100, 200, 400, 800];
const SCHEMES: [(&str, Scheme); 2] = [
    ("WAF", Scheme::Waf(Limiter::VanLeer)),
    ("Godunov", Scheme::Godunov),
];
const FACTOR: f64 = 613059.87;

fn models(cells: Option<usize>, scheme: Scheme) -> ModelSettings {
    let mut models = ModelSettings::none();
    models.scheme = scheme;
    if let Some(n) = cells {
        models.fv = true;
        FvCells::Fixed(n).apply(&mut models);
    }
    models
}

fn settings(cells: Option<usize>, scheme: Scheme) -> ReduceSettings {
    ReduceSettings {
        calibration: CalibrationChoice::Factor(FACTOR),
        models: models(cells, scheme),
        ..Default::default()
    }
}

fn best_of(n: usize, mut f: impl FnMut() -> f64) -> f64 {
    (0..n).map(|_| f()).fold(f64::INFINITY, f64::min)
}

type Figures = blastlab::compare::ModelFigures;

/// Each shot's figures at each of CELLS with `scheme`, and the time they took.
fn shot_runs(shots: &[std::path::PathBuf], scheme: Scheme) -> Vec<Vec<(usize, Figures, f64)>> {
    shots
        .iter()
        .map(|shot| {
            let base = best_of(3, || {
                let c = Instant::now();
                shot_file(shot, None, &settings(None, scheme)).expect("reduce");
                c.elapsed().as_secs_f64()
            });
            CELLS
                .iter()
                .map(|&n| {
                    let mut fig = None;
                    let t = best_of(if n >= 1600 { 1 } else { 3 }, || {
                        let c = Instant::now();
                        let r = shot_file(shot, None, &settings(Some(n), scheme)).expect("reduce");
                        let el = c.elapsed().as_secs_f64();
                        fig = r.models.fv.map(|f| f.nominal.figures);
                        el
                    });
                    (n, fig.expect("fv figures"), (t - base).max(1e-6))
                })
                .collect()
        })
        .collect()
}

/// Every group's finite-volume L_cr at `n` cells with `scheme`, and the campaign's time.
fn l_cr_run(dir: &Path, n: usize, scheme: Scheme) -> (Vec<Option<f64>>, f64) {
    let input = CampaignInput::discover(dir).expect("the bundled campaign");
    let mut m = models(Some(n), scheme);
    m.rppl = false;
    let s = CampaignSettings {
        calibration: CampaignCalibration::Given(CalibrationChoice::Factor(FACTOR)),
        models: m,
        ..Default::default()
    };
    let c = Instant::now();
    let r = blastlab::campaign::run(&input, &s).expect("campaign");
    let t = c.elapsed().as_secs_f64();
    (r.groups.iter().map(|g| g.model_l_cr_m.fv).collect(), t)
}

fn rel(a: Option<f64>, b: Option<f64>) -> f64 {
    match (a, b) {
        (Some(a), Some(b)) if b != 0.0 => (a / b - 1.0).abs(),
        _ => f64::NAN,
    }
}

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/twin");
    let mut shots: Vec<_> = std::fs::read_dir(&dir)
        .expect("fixtures/twin")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let n = p
                .file_name()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            n.starts_with('F') && !n.ends_with(".json")
        })
        .collect();
    shots.sort();
    let runs: Vec<_> = SCHEMES.iter().map(|(_, s)| shot_runs(&shots, *s)).collect();
    // the reference: WAF at the most cells, shot by shot
    let reference: Vec<Figures> = runs[0]
        .iter()
        .map(|r| r.last().expect("runs").1.clone())
        .collect();
    // per scheme and cells: worst error over the shots of plateau, peak, arrival; total time
    let mut worst = vec![vec![[0.0f64; 3]; CELLS.len()]; SCHEMES.len()];
    let mut time = vec![vec![0.0f64; CELLS.len()]; SCHEMES.len()];
    println!("| scheme | shot | cells | plateau (kPa) | peak (kPa) | arrival (ms) | plateau err | peak err | arrival err (us) | fv time (ms) |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (s, (scheme, _)) in SCHEMES.iter().enumerate() {
        for (j, shot) in shots.iter().enumerate() {
            let name = shot.file_stem().unwrap_or_default().to_string_lossy();
            let r0 = &reference[j];
            for (k, (n, f, t)) in runs[s][j].iter().enumerate() {
                let e = [
                    rel(f.plateau_pa, r0.plateau_pa),
                    rel(f.peak_pa, r0.peak_pa),
                    // the arrival in seconds: read on the record's samples (1.6 us apart), so
                    // no run gets it closer than a sample
                    match (f.arrival_s, r0.arrival_s) {
                        (Some(a), Some(b)) => (a - b).abs(),
                        _ => f64::NAN,
                    },
                ];
                for i in 0..3 {
                    if e[i].is_finite() {
                        worst[s][k][i] = worst[s][k][i].max(e[i]);
                    }
                }
                time[s][k] += t;
                println!(
                    "| {scheme} | {name} | {n} | {:.2} | {:.2} | {:.4} | {:.2e} | {:.2e} | {:.1} | {:.1} |",
                    f.plateau_pa.unwrap_or(f64::NAN) / 1e3,
                    f.peak_pa.unwrap_or(f64::NAN) / 1e3,
                    f.arrival_s.unwrap_or(f64::NAN) * 1e3,
                    e[0],
                    e[1],
                    e[2] * 1e6,
                    t * 1e3
                );
            }
        }
    }
    println!();
    println!("| scheme | cells | worst plateau err | worst peak err | worst arrival err (us) | fv time, all {} shots (ms) |", shots.len());
    println!("|---|---|---|---|---|---|");
    for (s, (scheme, _)) in SCHEMES.iter().enumerate() {
        for (k, n) in CELLS.iter().enumerate() {
            println!(
                "| {scheme} | {n} | {:.2e} | {:.2e} | {:.1} | {:.0} |",
                worst[s][k][0],
                worst[s][k][1],
                worst[s][k][2] * 1e6,
                time[s][k] * 1e3
            );
        }
    }
    // the campaign's L_cr: each group's against WAF at 800 cells
    let lcr: Vec<Vec<(Vec<Option<f64>>, f64)>> = SCHEMES
        .iter()
        .map(|(_, s)| LCR_CELLS.iter().map(|&n| l_cr_run(&dir, n, *s)).collect())
        .collect();
    let lcr_ref = lcr[0].last().expect("runs").0.clone();
    println!();
    println!("| scheme | cells | each group's FV L_cr (mm) | worst L_cr err | campaign time (s) |");
    println!("|---|---|---|---|---|");
    let mut lcr_worst = vec![vec![0.0f64; LCR_CELLS.len()]; SCHEMES.len()];
    for (s, (scheme, _)) in SCHEMES.iter().enumerate() {
        for (k, n) in LCR_CELLS.iter().enumerate() {
            let (l, t) = &lcr[s][k];
            let w = l
                .iter()
                .zip(&lcr_ref)
                .map(|(a, b)| rel(*a, *b))
                .filter(|e| e.is_finite())
                .fold(0.0, f64::max);
            lcr_worst[s][k] = w;
            let ls: Vec<String> = l
                .iter()
                .map(|x| x.map_or("-".into(), |x| format!("{:.1}", x * 1e3)))
                .collect();
            println!("| {scheme} | {n} | {} | {w:.2e} | {t:.1} |", ls.join(", "));
        }
    }
    if let Some(out) = std::env::args().nth(1) {
        use blastlab::report::figure::{render, Axis, Chart, Series, Style};
        let mut c = Chart::new(
            "The comparison's finite volumes on the bundled campaign: worst error against time",
            Axis::log("finite-volume time for all foam shots (s)"),
            Axis::log("worst relative error against WAF at 3200 cells (-)"),
        );
        // the arrival is in the table: an error in time, floored by the sampling
        let mut k = 0;
        for (s, (scheme, _)) in SCHEMES.iter().enumerate() {
            for (i, what) in ["plateau", "peak"].iter().enumerate() {
                let pts: Vec<(f64, f64)> = (0..CELLS.len())
                    .filter(|&j| worst[s][j][i] > 0.0)
                    .map(|j| (time[s][j], worst[s][j][i]))
                    .collect();
                c = c.with(Series::new(format!("{scheme} {what}"), pts, Style::nth(k)));
                k += 1;
            }
        }
        let mut d = Chart::new(
            "The campaign's finite-volume L_cr (bisected to 2%): worst error against time",
            Axis::log("whole campaign, every group bisected (s)"),
            Axis::log("worst relative error against WAF at 800 cells (-)"),
        );
        for (s, (scheme, _)) in SCHEMES.iter().enumerate() {
            let pts: Vec<(f64, f64)> = (0..LCR_CELLS.len())
                .filter(|&j| lcr_worst[s][j] > 0.0)
                .map(|j| (lcr[s][j].1, lcr_worst[s][j]))
                .collect();
            d = d.with(Series::new(format!("{scheme} L_cr"), pts, Style::nth(s)));
        }
        std::fs::write(&out, render(&[c, d])).expect("write the figure");
        println!("\nfigure: {out}");
    }
}
