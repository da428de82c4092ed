//! One foam shot against the two models of the seed (Sec 5.5): the RPPL shock model
//! (Sec 5.5.2, Ch. 3) and the finite-volume foam bar with the exact Riemann solution
//! (Sec 5.5.1, Ch. 4), both driven by the measured applied pressure.
//!
//! Choices, stated (the seed drives its models "with the blast pressure history obtained
//! from the experiment" and says no more):
//! - the load is P1 from the top of its reflected shock's rise on, negative values dropped
//!   (the gas cannot pull on the foam): [`crate::analysis::pulse::load_after_rise`];
//! - the distal boundary is the rod's elastic impedance `rho c` (from the rod's
//!   description), not the seed's rigid wall: the rod is aluminium, ~40 times stiffer than
//!   the foam's elastic impedance, so the two differ by a few percent;
//! - the RPPL's rigid precursor is shifted by the elastic transit `L / sqrt(E / rho)` to be
//!   compared at the rod; a foam shorter than its L_cr is taken as rigid once the compaction
//!   front reaches the rod (the load passes through it: the RPPL cannot give the spike);
//! - finite volumes at CFL 0.6 (Sec 5.5.1) with the fewest cells (doubled from 25) whose
//!   plateau, peak and arrival change by at most 1% over a doubling ([`DEFAULT_CELLS`]),
//!   not the seed's 100 cells: those miss 1% on an enhanced shot's peak (BENCHMARKS.md's
//!   work-precision study); `--cells 100` is the seed's setup. The sweep runs at the cells
//!   the nominal length chose (the campaign's L_cr is refined on its own, from half of them:
//!   `campaign`'s module doc);
//! - the finite-volume history is filtered with the same moving average as the measurement
//!   (so both carry the same smoothing of fronts) and runs only as long as the measured
//!   transmitted pulse lasts (plus two ring periods): a run stops when the window ends;
//! - every figure of a model's history is the one [`crate::analysis::pulse`] gives the
//!   measurement; the errors are (model - measured) / measured, the arrival error in
//!   seconds, and the NRMSE the root-mean-square difference over the measured pulse
//!   divided by the measured peak;
//! - finite volumes also at 0.8, 0.9, 1.1 and 1.2 times the nominal length (Sec 5.5.1 ran
//!   "slightly longer" lengths by hand to account for the spread of the envelope);
//! - the RPPL parameters the shot implies: sigma_0 is the measured plateau; for a rectangular
//!   pulse (L > L_cr) the plateau duration is T_c, so Eq 3.11 gives sigma_0 = I(T_c) / T_c as
//!   a second estimate and L > L_cr bounds eps_D from below, eps_D > 2 int_0^T_c M / (rho L^2)
//!   (Eqs 3.7, 3.8); for an enhanced pulse the plateau ends when the compaction front reaches
//!   the rod, X_f(t_f) = L, so eps_D = 2 int_0^t_f M dt / (rho L^2) (Eqs 3.1, 3.7, 3.9),
//!   the routine form of the seed's eps_D = 0.7 against 0.4 discussion (Sec 5.5.2).

use crate::analysis::pulse::{load_after_rise, transmitted_pulse, Regime, TransmittedPulse};
use crate::dsp::moving_average::moving_average;
use crate::physics::fv::solver::Separation;
use crate::physics::fv::{Foam, Scheme};
use crate::physics::load::Load;
use crate::physics::material::Material;
use crate::physics::rod::specimen_on_rod;
use crate::physics::rod::Rod;
use crate::physics::rppl::Rppl;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

pub mod answers;
mod settings;
pub mod store;
pub use settings::{
    CompareError, FvCells, FvCellsError, ModelSettings, UnknownModel, AUTO_MAX, AUTO_START,
    DEFAULT_CELLS, DEFAULT_TOLERANCE, SEED_CELLS, SEED_SCHEME, SWEEP,
};
pub use store::{RunCache, RunCacheRef};

/// The measurement a model is compared with: histories on the record's samples.
#[derive(Debug, Clone, Copy)]
pub struct Measured<'a> {
    /// Sample interval (s).
    pub dt: f64,
    /// The trigger's sample (time 0).
    pub trigger: usize,
    /// The applied pressure (P1, Pa over ambient).
    pub applied_pa: &'a [f64],
    /// The sample of the applied pressure's (reflected) arrival.
    pub applied_arrival: usize,
    pub applied_peak_pa: f64,
    /// The filtered, calibrated transmitted stress.
    pub transmitted_pa: &'a [f64],
    pub transmitted: &'a TransmittedPulse,
    /// The moving-average window (samples, fractional) and the ring period (samples).
    pub window_samples: f64,
    pub ring_samples: usize,
}

/// The figures of a model's transmitted history, by the measurement's definitions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelFigures {
    pub arrival_s: Option<f64>,
    pub plateau_pa: Option<f64>,
    pub plateau_duration_s: Option<f64>,
    /// Why there is no plateau, when there is none.
    pub no_plateau: Option<Cow<'static, str>>,
    pub peak_pa: Option<f64>,
    pub peak_time_s: Option<f64>,
    pub impulse_pa_s: Option<f64>,
    pub enhanced: Option<bool>,
    pub enhancement_ratio: Option<f64>,
    pub regime: Option<Regime>,
}

/// Model minus measurement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelErrors {
    pub plateau_rel: Option<f64>,
    pub plateau_duration_rel: Option<f64>,
    pub peak_rel: Option<f64>,
    pub arrival_s: Option<f64>,
    /// RMS of (model - measured) over the measured pulse, over the measured peak.
    pub nrmse: f64,
}

/// The RPPL parameters a shot implies (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpliedRppl {
    /// The measured plateau.
    pub sigma0_pa: f64,
    /// Eq 3.11 with the plateau duration as T_c (rectangular pulses only).
    pub sigma0_from_duration_pa: Option<f64>,
    /// From the front's arrival at the rod (enhanced pulses).
    pub eps_d: Option<f64>,
    /// The lower bound L > L_cr sets (rectangular pulses).
    pub eps_d_min: Option<f64>,
    pub library_sigma0_pa: f64,
    pub library_eps_d: f64,
    pub basis: Cow<'static, str>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RpplComparison {
    pub sigma0_pa: f64,
    pub eps_d: f64,
    pub t_c_s: f64,
    pub l_cr_m: f64,
    /// When the front reaches the rod (L < L_cr), from the trigger.
    pub fully_compacted_s: Option<f64>,
    pub figures: ModelFigures,
    pub errors: ModelErrors,
    pub implied: Option<ImpliedRppl>,
    /// The model's answers over the material's stated scatter, when it states one
    /// ([`RpplSpread`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread: Option<RpplSpread>,
}

/// The RPPL's answers for the shot over its material's stated scatter (`uncertainty` in the
/// material's entry; [`crate::physics::ensemble`]): each a 95% band, the ensemble's size by
/// its own convergence, the parameters ranked. The transmitted peak is the model's own
/// (`Rppl::transmitted_peak`: sigma_0, or the load when the front reaches the rod) carried
/// in ratio to the peak of its filtered history ([`ModelFigures::peak_pa`]); the plateau is
/// sigma_0's spread.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RpplSpread {
    pub l_cr_m: crate::physics::ensemble::Band,
    pub peak_pa: Option<crate::physics::ensemble::Band>,
    pub plateau_pa: crate::physics::ensemble::Band,
}

/// [`RpplSpread`] of a specimen of `length_m` under `load`, the peak carried to `peak_pa`.
fn rppl_spread(
    material: &Material,
    load: &Load,
    length_m: f64,
    peak_pa: Option<f64>,
) -> Option<RpplSpread> {
    let e = crate::physics::ensemble::over_material(
        material,
        crate::physics::ensemble::Settings::default(),
        |d| {
            Ok::<_, std::convert::Infallible>(vec![
                d.rppl.compaction(load).ok().map(|c| c.l_cr_m),
                d.rppl.transmitted_peak(load, length_m).ok(),
                Some(d.rppl.sigma0),
            ])
        },
    )
    .unwrap_or_else(|e| match e {})?;
    let mut b = e.bands().into_iter();
    let (l_cr, peak, plateau) = (b.next()??, b.next()?, b.next()??);
    let peak = match (peak, peak_pa) {
        (Some(p), Some(f)) if p.nominal > 0.0 => {
            let k = f / p.nominal;
            Some(p.scaled(k))
        }
        _ => None,
    };
    Some(RpplSpread {
        l_cr_m: l_cr,
        peak_pa: peak,
        plateau_pa: plateau,
    })
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FvRun {
    pub length_m: f64,
    pub length_factor: f64,
    pub cells: usize,
    pub figures: ModelFigures,
    pub errors: ModelErrors,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FvComparison {
    #[serde(flatten)]
    pub nominal: FvRun,
    pub sweep: Vec<FvRun>,
    /// How the cells were chosen, with `--cells auto`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refinement: Option<crate::physics::fv::refine::Doubling>,
}

/// The models of one shot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Comparison {
    pub rppl: Option<RpplComparison>,
    pub fv: Option<FvComparison>,
    /// The models' histories on the record's samples (for traces and plots).
    #[serde(skip)]
    pub rppl_pa: Option<Vec<f64>>,
    #[serde(skip)]
    pub fv_pa: Option<Vec<f64>>,
    /// The nominal finite-volume run's fields, when asked for ([`ModelSettings::xt_rows`]).
    #[serde(skip)]
    pub fv_field: Option<FvField>,
}

/// What the report draws of the nominal finite-volume run (Figs 5.22-5.24): the x-t fields
/// of stress and strain (times from the trigger) and the permanent strain along the bar.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FvField {
    pub t_s: Vec<f64>,
    pub x_m: Vec<f64>,
    /// `[time][position]`.
    pub sigma_pa: Vec<Vec<f64>>,
    pub eps: Vec<Vec<f64>>,
    pub cell_x_m: Vec<f64>,
    pub permanent_strain: Vec<f64>,
    /// Where the specimen came apart (issue 29), times from the trigger: every opening at the
    /// rod, then the five widest cracks ([`Separation::notable`]); empty when nothing broke.
    pub openings: Vec<Separation>,
}

fn time(m: &Measured, i: usize) -> f64 {
    (i as f64 - m.trigger as f64) * m.dt
}

/// The figures of `x` (on the record's samples) by the measurement's definitions.
pub fn figures(m: &Measured, x: &[f64]) -> ModelFigures {
    // from the trigger, or the applied arrival when the DAQ triggered later (a model's
    // history is zero before its load starts)
    let from = m.trigger.min(m.applied_arrival);
    let p = transmitted_pulse(x, from, m.dt, m.ring_samples, m.applied_peak_pa);
    ModelFigures {
        arrival_s: p.map(|p| time(m, p.phase.arrival)),
        plateau_pa: p.and_then(|p| p.plateau.ok()).map(|q| q.level),
        plateau_duration_s: p
            .and_then(|p| p.plateau.ok())
            .map(|q| (q.hi - q.start) as f64 * m.dt),
        no_plateau: p
            .and_then(|p| p.plateau.err())
            .map(|e| Cow::Borrowed(e.reason())),
        peak_pa: p.map(|p| p.phase.peak),
        peak_time_s: p.map(|p| time(m, p.phase.peak_index)),
        impulse_pa_s: p.map(|p| p.phase.impulse),
        enhanced: p.map(|p| p.enhanced),
        enhancement_ratio: p.and_then(|p| p.enhancement_ratio),
        regime: p.map(|p| p.regime),
    }
}

fn rel(model: Option<f64>, measured: Option<f64>) -> Option<f64> {
    match (model, measured) {
        (Some(a), Some(b)) if b != 0.0 => Some(a / b - 1.0),
        _ => None,
    }
}

/// The errors of a model's history `x` and its figures against the measurement.
pub fn errors(m: &Measured, x: &[f64], f: &ModelFigures) -> ModelErrors {
    let t = m.transmitted;
    let plat = t.plateau.ok();
    let (lo, hi) = (m.applied_arrival.min(t.phase.arrival), t.phase.end);
    let n = hi.saturating_sub(lo).max(1) as f64;
    let ss: f64 = (lo..hi)
        .map(|i| (x.get(i).copied().unwrap_or(0.0) - m.transmitted_pa[i]).powi(2))
        .sum();
    ModelErrors {
        plateau_rel: rel(f.plateau_pa, plat.map(|p| p.level)),
        plateau_duration_rel: rel(
            f.plateau_duration_s,
            plat.map(|p| (p.hi - p.start) as f64 * m.dt),
        ),
        peak_rel: rel(f.peak_pa, Some(t.phase.peak)),
        arrival_s: f.arrival_s.map(|a| a - time(m, t.phase.arrival)),
        nrmse: (ss / n).sqrt() / t.phase.peak,
    }
}

/// The RPPL parameters the measured plateau and its duration imply (module doc).
fn implied(
    m: &Measured,
    load_start: usize,
    load: &Load,
    material: &Material,
    length_m: f64,
) -> Option<ImpliedRppl> {
    let t = m.transmitted;
    let p = t.plateau.ok()?;
    let lib = material.rppl;
    let trial = Rppl {
        sigma0: p.level,
        ..lib
    };
    let rho = material.rho_kg_m3;
    if t.enhanced {
        // the front reaches the rod where the plateau ends
        let t_f = (p.hi as f64 - load_start as f64) * m.dt;
        let (_, im) = trial.momentum(load, t_f);
        Some(ImpliedRppl {
            sigma0_pa: p.level,
            sigma0_from_duration_pa: None,
            eps_d: (im > 0.0).then(|| 2.0 * im / (rho * length_m * length_m)),
            eps_d_min: None,
            library_sigma0_pa: lib.sigma0,
            library_eps_d: lib.eps_d,
            basis: Cow::Borrowed("enhanced: the plateau ends when the compaction front reaches the rod (Eqs 3.1, 3.7)"),
        })
    } else {
        let t_c = (p.hi - p.start) as f64 * m.dt;
        let (i1, _) = load.integrals(t_c);
        let s_dur = i1 / t_c;
        let (_, im) = Rppl {
            sigma0: s_dur,
            ..lib
        }
        .momentum(load, t_c);
        Some(ImpliedRppl {
            sigma0_pa: p.level,
            sigma0_from_duration_pa: Some(s_dur),
            eps_d: None,
            eps_d_min: (im > 0.0).then(|| 2.0 * im / (rho * length_m * length_m)),
            library_sigma0_pa: lib.sigma0,
            library_eps_d: lib.eps_d,
            basis: Cow::Borrowed(
                "rectangular: the plateau lasts T_c (Eq 3.11) and L > L_cr bounds eps_D",
            ),
        })
    }
}

/// The RPPL model of the shot.
fn rppl(
    m: &Measured,
    a: usize,
    load: &Load,
    material: &Material,
    length_m: f64,
) -> Result<(RpplComparison, Vec<f64>), CompareError> {
    let f = material.rppl;
    let comp = f.compaction(load)?;
    let n = m.transmitted_pa.len();
    let c0 = material
        .envelope
        .map_or(f64::INFINITY, |e| (e.e_pa / material.rho_kg_m3).sqrt());
    let shift = length_m / c0;
    let t_full = if comp.l_cr_m > length_m {
        f.full_compaction(load, comp.t_c_s, length_m)
    } else {
        None
    };
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = (i as f64 - a as f64) * m.dt - shift;
            match t_full {
                Some(tf) if t >= tf => load.at(t),
                _ => f.transmitted(load, t, comp.t_c_s),
            }
        })
        .collect();
    let mut fig = figures(m, &x);
    // the RPPL's plateau lasts T_c, or until the front reaches the rod
    fig.plateau_pa = Some(f.sigma0);
    fig.plateau_duration_s = Some(t_full.unwrap_or(comp.t_c_s));
    fig.no_plateau = None;
    let err = errors(m, &x, &fig);
    let spread = rppl_spread(material, load, length_m, fig.peak_pa);
    Ok((
        RpplComparison {
            sigma0_pa: f.sigma0,
            eps_d: f.eps_d,
            t_c_s: comp.t_c_s,
            l_cr_m: comp.l_cr_m,
            fully_compacted_s: t_full.map(|t| t + time(m, a) + shift),
            figures: fig,
            errors: err,
            implied: implied(m, a, load, material, length_m),
            spread,
        },
        x,
    ))
}

/// One finite-volume specimen: the foam, its length, its cells and the x-t rows to keep.
#[derive(Debug, Clone, Copy)]
pub struct FvSpecimen<'a> {
    pub foam: Foam,
    pub length_m: f64,
    pub cells: Option<usize>,
    pub xt_rows: usize,
    pub scheme: Scheme,
    /// The most work and memory the run may take.
    pub limits: crate::physics::work::Limits,
    /// The total the run is charged to ([`ModelSettings::tally`]).
    pub tally: &'a crate::physics::work::Tally,
}

/// The finite-volume run of `spec` under `load` on a record's samples: the load starts at
/// the sample `start`, the run lasts `steps` samples of `dt`, the transmitted history (zero
/// before the start, `n` samples in all) is filtered over `window` samples as the
/// measurement is. Returns the history, the cells, and the solution (its fields).
pub fn fv_on_record(
    load: &Load,
    (start, steps, n): (usize, usize, usize),
    dt: f64,
    window: f64,
    spec: FvSpecimen,
    rod: &Rod,
) -> Result<(Vec<f64>, usize, crate::physics::fv::Solution), CompareError> {
    let mut problem = specimen_on_rod(
        spec.foam,
        spec.length_m,
        spec.cells,
        load.clone(),
        rod,
        steps.max(1) as f64 * dt,
    );
    problem.xt_rows = spec.xt_rows;
    problem.scheme = spec.scheme;
    let cells = problem.cells;
    let fv_err = |source| CompareError::Fv {
        length_m: spec.length_m,
        source,
    };
    let (updates, bytes) = crate::physics::fv::estimate(&problem);
    spec.tally
        .charge(
            &format!(
                "a finite-volume run of {:.1} mm at {cells} cells",
                spec.length_m * 1e3
            ),
            updates,
            bytes,
            &spec.limits,
            "use a looser --cells tolerance (auto:0.01), fixed --cells, --no-sweep, or in a campaign --no-bisection or fewer shots",
        )
        .map_err(|e| fv_err(e.into()))?;
    let sol = crate::physics::fv::run_within(&problem, &spec.limits).map_err(fv_err)?;
    let mut out = vec![0.0; start];
    out.extend(sol.transmitted_at(0.0, dt, steps.max(1)));
    out.resize(n.max(out.len()), 0.0);
    Ok((moving_average(&out, window), cells, sol))
}

/// The finite-volume transmitted history of the specimen, on the record's samples, filtered
/// as the measurement is, as long as the measured pulse lasts plus two ring periods; with
/// its cells and, when asked, its fields.
pub fn fv_history(
    m: &Measured,
    a: usize,
    load: &Load,
    spec: FvSpecimen,
    rod: &Rod,
) -> Result<(Vec<f64>, usize, Option<FvField>), CompareError> {
    let n = m.transmitted_pa.len();
    let steps = run_end(m).saturating_sub(a);
    let (x, cells, sol) = fv_on_record(load, (a, steps, n), m.dt, m.window_samples, spec, rod)?;
    let t0 = time(m, a);
    let field = sol.xt.as_ref().map(|xt| {
        let rows = |f: &ndarray::Array2<f64>| f.rows().into_iter().map(|r| r.to_vec()).collect();
        FvField {
            t_s: xt.t_s.iter().map(|t| t + t0).collect(),
            x_m: xt.x_m.clone(),
            sigma_pa: rows(&xt.sigma_pa),
            eps: rows(&xt.eps),
            cell_x_m: sol.x_m.clone(),
            permanent_strain: sol.permanent_strain.clone(),
            openings: sol
                .separations
                .as_deref()
                .map(|s| Separation::notable(s, 5))
                .unwrap_or_default()
                .into_iter()
                .map(|s| Separation {
                    opened_s: s.opened_s + t0,
                    closed_s: s.closed_s.map(|c| c + t0),
                    ..s
                })
                .collect(),
        }
    });
    Ok((x, cells, field))
}

/// The sample a shot's finite-volume run ends at: the measured pulse's end plus two ring
/// periods, within the record.
fn run_end(m: &Measured) -> usize {
    (m.transmitted.phase.end + 2 * m.ring_samples).min(m.transmitted_pa.len())
}

/// [`fv_history`], taken from `cache` when a run with the same inputs (to the bit) is kept
/// there.
pub fn fv_history_cached(
    m: &Measured,
    a: usize,
    load: &Load,
    spec: FvSpecimen,
    rod: &Rod,
    cache: &RunCacheRef,
) -> Result<store::History, CompareError> {
    let key = || {
        let mut k = crate::provenance::ContentKey::new("fv_history");
        store::key_load(&mut k, load);
        store::key_foam_rod(&mut k, &spec.foam, rod);
        store::key_scheme(&mut k, spec.scheme);
        let n = m.transmitted_pa.len();
        let end = run_end(m);
        k.u64(a as u64)
            .u64(n as u64)
            .u64(end as u64)
            .u64(m.trigger as u64)
            .f64(m.dt)
            .f64(m.window_samples)
            .f64(spec.length_m)
            .u64(spec.cells.map_or(u64::MAX, |c| c as u64))
            .u64(spec.xt_rows as u64);
        k.finish()
    };
    cache.get_or(key, store::decode_history, store::encode_history, || {
        fv_history(m, a, load, spec, rod)
    })
}

/// The finite volumes' whole work for one comparison, estimated and admitted before the
/// first run (issue 49: `--cells auto:1e-9` ran 54 s with no estimate): with `--cells auto`
/// every rung of the ladder from [`AUTO_START`] to [`AUTO_MAX`] cells and the sweep's runs at
/// the most cells, with fixed cells the nominal run and the sweep's at them; against the
/// settings' limits (`--max-work`, `--max-memory`), refused with the estimate past them.
fn admit_fv(
    m: &Measured,
    a: usize,
    load: &Load,
    foam: Foam,
    length_m: f64,
    rod: &Rod,
    settings: &ModelSettings,
) -> Result<(), CompareError> {
    let t_end = run_end(m).saturating_sub(a).max(1) as f64 * m.dt;
    let work = |cells: usize, length: f64| {
        let mut p = specimen_on_rod(foam, length, Some(cells), load.clone(), rod, t_end);
        p.xt_rows = settings.xt_rows;
        p.scheme = settings.scheme;
        crate::physics::fv::estimate(&p)
    };
    let (nominal, top) = match settings.cells {
        FvCells::Fixed(c) => (work(c, length_m), c),
        FvCells::Auto(_) => (
            crate::physics::fv::refine::ladder_estimate(AUTO_START, AUTO_MAX, |c| {
                work(c, length_m)
            }),
            *crate::physics::fv::refine::rungs(AUTO_START, AUTO_MAX)
                .last()
                .unwrap_or(&AUTO_START),
        ),
    };
    let (updates, bytes) = settings
        .sweep
        .iter()
        .map(|k| work(top, k * length_m))
        .fold(nominal, |(u, b), (ur, br)| (u + ur, b.max(br)));
    let what = match settings.cells {
        FvCells::Fixed(c) => format!(
            "the finite volumes of one shot ({c} cells, the nominal run and {} of the sweep)",
            settings.sweep.len()
        ),
        FvCells::Auto(tol) => format!(
            "the finite volumes of one shot (cells auto to {:.2e}: every rung from {AUTO_START} to {top} cells, and {} runs of the sweep at {top})",
            tol,
            settings.sweep.len()
        ),
    };
    crate::physics::work::admit(
        &what,
        updates,
        bytes,
        &settings.limits,
        "use a looser --cells tolerance (auto:0.01), fixed --cells or --no-sweep",
    )
    .map_err(|e| CompareError::Fv {
        length_m,
        source: e.into(),
    })
}

/// Compare the shot with the models `settings` asks for; `material` and `length_m` are the
/// specimen's, `rod` the rod it sat on.
///
/// ```
/// use blastlab::analysis::pulse::transmitted_pulse;
/// use blastlab::compare::{compare, Measured, ModelSettings};
/// // 1.1 MPa decaying over 10 ms on cement-384, sampled at 625 kHz: the RPPL model's L_cr
/// // against Eqs 3.8-3.12 integrated here in closed form
/// let (dt, n, at, p0, tau) = (1.6e-6, 30_000, 500, 1.1e6, 10e-3);
/// let applied: Vec<f64> = (0..n)
///     .map(|i| if i < at { 0.0 } else { p0 * (-((i - at) as f64) * dt / tau).exp() })
///     .collect();
/// let transmitted: Vec<f64> = (0..n)
///     .map(|i| if (at + 100..at + 5000).contains(&i) { 0.4e6 } else { 0.0 })
///     .collect();
/// let pulse = transmitted_pulse(&transmitted, 0, dt, 40, p0).unwrap();
/// let m = Measured {
///     dt,
///     trigger: 0,
///     applied_pa: &applied,
///     applied_arrival: at,
///     applied_peak_pa: p0,
///     transmitted_pa: &transmitted,
///     transmitted: &pulse,
///     window_samples: 40.0,
///     ring_samples: 40,
/// };
/// let foam = blastlab::lab::materials::resolve("cement-384")?;
/// let rod = blastlab::lab::rods::resolve("R1", None)?.rod();
/// let settings = ModelSettings { rppl: true, ..ModelSettings::none() };
/// let model = compare(&m, &foam, 0.3, &rod, &settings)?.rppl.unwrap();
/// // M(t) = p0 tau (1 - e^(-t/tau)) - sigma0 t is zero at t_c (Eq 3.11), and
/// // L_cr^2 = 2 / (rho eps_D) * (the integral of M to t_c) (Eqs 3.8-3.10, 3.12)
/// let f = foam.rppl;
/// let mom = |t: f64| p0 * tau * (1.0 - (-t / tau).exp()) - f.sigma0 * t;
/// let (mut lo, mut hi) = (1e-6, 1.0);
/// for _ in 0..200 {
///     let mid = 0.5 * (lo + hi);
///     if mom(mid) > 0.0 { lo = mid } else { hi = mid }
/// }
/// let area = p0 * tau * (lo - tau * (1.0 - (-lo / tau).exp())) - f.sigma0 * lo * lo / 2.0;
/// let l_cr = (2.0 * area / (f.rho * f.eps_d)).sqrt();
/// assert!((model.l_cr_m / l_cr - 1.0).abs() < 0.01, "{} m against {l_cr} m", model.l_cr_m);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn compare(
    m: &Measured,
    material: &Material,
    length_m: f64,
    rod: &Rod,
    settings: &ModelSettings,
) -> Result<Comparison, CompareError> {
    let mut out = Comparison::default();
    if !settings.any() {
        return Ok(out);
    }
    if m.applied_arrival >= m.applied_pa.len() {
        return Err(CompareError::NoLoad);
    }
    let (a, load) = load_after_rise(m.applied_pa, m.applied_arrival, m.dt);
    if settings.rppl {
        let (r, x) = rppl(m, a, &load, material, length_m)?;
        out.rppl = Some(r);
        out.rppl_pa = Some(x);
    }
    if settings.fv {
        let foam = material.fv_foam().map_err(|e| CompareError::Material {
            material: material.name.clone(),
            source: Box::new(e),
        })?;
        // --cells auto: the nominal run refined first (its last run is the nominal one); the
        // sweep at the cells it chose
        let nominal_spec = |n: usize| FvSpecimen {
            foam,
            length_m,
            cells: Some(n),
            xt_rows: settings.xt_rows,
            scheme: settings.scheme,
            limits: settings.limits,
            tally: &settings.tally,
        };
        admit_fv(m, a, &load, foam, length_m, rod, settings)?;
        let mut refinement = None;
        let mut chosen = match settings.cells {
            FvCells::Fixed(n) => n,
            FvCells::Auto(_) => AUTO_START,
        };
        let mut nominal_run = None;
        if let FvCells::Auto(tol) = settings.cells {
            let run =
                |n: usize| fv_history_cached(m, a, &load, nominal_spec(n), rod, &settings.cache);
            // the plateau, the peak and the arrival from the trigger
            let settle = |h: &store::History| {
                let f = figures(m, &h.0);
                vec![f.plateau_pa, f.peak_pa, f.arrival_s]
            };
            let (last, d) =
                crate::physics::fv::refine::doubling(AUTO_START, AUTO_MAX, tol, run, settle)?;
            chosen = d.cells;
            refinement = Some(d);
            nominal_run = Some(last);
        }
        let mut factors = vec![1.0];
        factors.extend(settings.sweep.iter().copied());
        type Run = (f64, Vec<f64>, usize, Option<FvField>);
        let mut runs: Vec<Run> = factors
            .par_iter()
            .filter(|&&k| k != 1.0 || nominal_run.is_none())
            .map(|&k| {
                let spec = if k == 1.0 {
                    nominal_spec(chosen)
                } else {
                    FvSpecimen {
                        foam,
                        length_m: k * length_m,
                        cells: Some(chosen),
                        xt_rows: 0,
                        scheme: settings.scheme,
                        limits: settings.limits,
                        tally: &settings.tally,
                    }
                };
                fv_history_cached(m, a, &load, spec, rod, &settings.cache)
                    .map(|(x, c, f)| (k, x, c, f))
            })
            .collect::<Result<_, _>>()?;
        if let Some((x, c, f)) = nominal_run {
            runs.insert(0, (1.0, x, c, f));
        }
        let mut made: Vec<FvRun> = Vec::new();
        let mut nominal_x = None;
        for (k, x, cells, field) in runs {
            if field.is_some() {
                out.fv_field = field;
            }
            let fig = figures(m, &x);
            let err = errors(m, &x, &fig);
            made.push(FvRun {
                length_m: k * length_m,
                length_factor: k,
                cells,
                figures: fig,
                errors: err,
            });
            if k == 1.0 {
                nominal_x = Some(x);
            }
        }
        let nominal = made.remove(0);
        out.fv = Some(FvComparison {
            nominal,
            sweep: made,
            refinement,
        });
        out.fv_pa = nominal_x;
    }
    Ok(out)
}
