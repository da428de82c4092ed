//! The foam shots of a campaign grouped by material and a similar blast, ordered by length,
//! L_cr and L_th bracketed by each group (Sec 5.4.1), and the models' L_cr on the blast of
//! the group's median shot: the RPPL's in closed form (Eq 3.11, 6.3), the finite volumes'
//! by bisection on length.

use super::lcr_search::{bisect_l_cr, refine};
use super::{CampaignError, CampaignSettings};
use crate::analysis::pulse::{bracket, load_after_rise, transmitted_pulse, Bracket};
use crate::compare::ModelSettings;
use crate::physics::fv::Foam;
use crate::physics::load::Load;
use crate::record::ShotKind;
use crate::reduce::ShotReduction;
use rayon::prelude::*;
use serde::Serialize;

/// The models' critical lengths of a group.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelLcr {
    pub rppl: Option<f64>,
    /// The RPPL's L_cr over the material's stated scatter (`uncertainty` in its material
    /// entry): its band, its ensemble and which parameter moves it most
    /// ([`crate::physics::ensemble`]); absent when the material states none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rppl_spread: Option<crate::physics::ensemble::Band>,
    pub fv: Option<f64>,
    /// Why the finite volumes' L_cr is missing, when it is.
    pub fv_note: Option<String>,
    /// The cells of the bisection's runs: `--cells N`, or where `--cells auto`'s doubling
    /// from the cells the blast shot's comparison chose ended.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fv_cells: Option<usize>,
    /// How `--cells auto` refined the L_cr ([`LCR_TOLERANCE`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fv_refinement: Option<crate::physics::fv::refine::Doubling>,
    /// The cells of the coarse runs that located the L_cr before the refinement's first
    /// rung (`--cells auto`; docs/REDUCTION.md); they take no part in its convergence.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub fv_scout_cells: Vec<usize>,
    /// The finite volumes' L_cr over the material's stated scatter (`campaign --fv-spread`:
    /// [`super::fv_spread`]), its band carried to [`ModelLcr::fv`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fv_spread: Option<crate::physics::ensemble::Band>,
    /// The cells of the band's draws.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fv_spread_cells: Option<usize>,
    /// Why the band is missing, when it was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fv_spread_note: Option<String>,
    /// The shot whose blast the models were run on.
    pub blast_shot: String,
}

/// Foam shots of one material under a similar blast, ordered by length.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Group {
    pub material: String,
    pub applied_peak_pa: f64,
    pub shots: Vec<String>,
    pub lengths_m: Vec<f64>,
    pub enhanced: Vec<bool>,
    pub above_applied: Vec<bool>,
    pub l_cr_bracket_m: Option<[f64; 2]>,
    pub l_th_bracket_m: Option<[f64; 2]>,
    pub l_cr: Bracket,
    pub l_th: Bracket,
    /// Each shot's probability of being enhanced and of being above the applied peak, given
    /// its figures' uncertainties ([`crate::reduce::uncertainty::verdicts`]).
    pub enhanced_probability: Vec<Option<f64>>,
    pub above_applied_probability: Vec<Option<f64>>,
    /// The probability that the bracket holds: that its longer end's shot shows the effect
    /// and its shorter end's does not (the effect taken to stop at one length), from the
    /// two shots' verdicts; None without a bracket or their uncertainties.
    pub l_cr_probability: Option<f64>,
    pub l_th_probability: Option<f64>,
    pub model_l_cr_m: ModelLcr,
    /// Shots of the group whose instruments were degraded (a gauge left out, a channel
    /// corrected: [`crate::dsp::health`]), each with what was found: the brackets rest on
    /// them.
    pub degraded_shots: Vec<(String, String)>,
}

/// The foam shots grouped, ordered by length, bracketed, with the models' L_cr.
pub(super) fn group(
    shots: &[ShotReduction],
    settings: &CampaignSettings,
) -> Result<Vec<Group>, CampaignError> {
    let mut foam: Vec<&ShotReduction> = shots
        .iter()
        .filter(|s| s.kind == ShotKind::Foam && s.applied.is_some() && s.specimen.is_some())
        .collect();
    let key = |s: &ShotReduction| {
        (
            s.specimen
                .as_ref()
                .map(|x| x.material.clone())
                .unwrap_or_default(),
            s.applied.as_ref().map_or(0.0, |a| a.peak_pa),
        )
    };
    foam.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    let mut sets: Vec<Vec<&ShotReduction>> = Vec::new();
    for s in foam {
        let (m, p) = key(s);
        match sets.last_mut() {
            Some(g) if key(g[0]).0 == m && p <= key(g[0]).1 * (1.0 + settings.blast_tolerance) => {
                g.push(s)
            }
            _ => sets.push(vec![s]),
        }
    }
    settings.progress.begin("bracket", sets.len() as u64);
    let out = sets
        .par_iter_mut()
        .map(|g| {
            g.sort_by(|a, b| {
                let l = |s: &ShotReduction| s.specimen.as_ref().map_or(0.0, |x| x.length_m);
                l(a).total_cmp(&l(b))
            });
            let lengths: Vec<f64> = g
                .iter()
                .map(|s| s.specimen.as_ref().map_or(0.0, |x| x.length_m))
                .collect();
            let tr = |s: &ShotReduction| s.transmitted.clone();
            let enhanced: Vec<bool> = g
                .iter()
                .map(|s| tr(s).is_some_and(|t| t.enhanced))
                .collect();
            let above: Vec<bool> = g
                .iter()
                .map(|s| {
                    tr(s).is_some_and(|t| t.regime == crate::analysis::pulse::Regime::AboveApplied)
                })
                .collect();
            let series = |flags: &[bool]| -> Vec<(f64, bool)> {
                lengths.iter().copied().zip(flags.iter().copied()).collect()
            };
            let l_cr = bracket(&series(&enhanced));
            let l_th = bracket(&series(&above));
            let odds = |f: fn(&crate::reduce::uncertainty::Verdicts) -> f64| -> Vec<Option<f64>> {
                g.iter()
                    .map(|s| s.transmitted.as_ref()?.verdicts.as_ref().map(f))
                    .collect()
            };
            let p_enh = odds(|v| v.enhanced);
            let p_above = odds(|v| v.above_applied);
            let holds = |b: &Bracket, p: &[Option<f64>]| -> Option<f64> {
                let [lo, hi] = b.pair()?;
                let at = |l: f64| lengths.iter().position(|x| *x == l).and_then(|i| p[i]);
                Some(at(lo)? * (1.0 - at(hi)?))
            };
            let l_cr_probability = holds(&l_cr, &p_enh);
            let l_th_probability = holds(&l_th, &p_above);
            let peaks: Vec<f64> = g
                .iter()
                .map(|s| s.applied.as_ref().map_or(0.0, |a| a.peak_pa))
                .collect();
            let mut order: Vec<usize> = (0..g.len()).collect();
            order.sort_by(|&a, &b| peaks[a].total_cmp(&peaks[b]));
            let rep = g[order[order.len() / 2]];
            let model = model_l_cr(rep, &lengths, &l_cr, settings)?;
            settings.progress.advance("bracket");
            Ok(Group {
                material: key(g[0]).0,
                applied_peak_pa: peaks.iter().sum::<f64>() / peaks.len() as f64,
                shots: g.iter().map(|s| s.shot_id.clone()).collect(),
                lengths_m: lengths.clone(),
                enhanced,
                above_applied: above,
                l_cr_bracket_m: l_cr.pair(),
                l_th_bracket_m: l_th.pair(),
                l_cr,
                l_th,
                enhanced_probability: p_enh,
                above_applied_probability: p_above,
                l_cr_probability,
                l_th_probability,
                model_l_cr_m: model,
                degraded_shots: g
                    .iter()
                    .filter_map(|s| {
                        let f: Vec<String> = s
                            .instruments
                            .iter()
                            .filter(|f| {
                                f.is_fault() || f.action != crate::dsp::health::Action::None
                            })
                            .map(|f| {
                                format!(
                                    "{} {} ({})",
                                    f.channel,
                                    f.verdict.as_str(),
                                    f.action.as_str()
                                )
                            })
                            .collect();
                        (!f.is_empty()).then(|| (s.shot_id.clone(), f.join(", ")))
                    })
                    .collect(),
            })
        })
        .collect();
    settings.progress.end("bracket");
    out
}

/// The blast of a reduced shot as the models' load, on the shot's samples: the load from the
/// top of the applied shock's rise, where it starts, and the windows the figures need.
pub(super) struct Blast {
    pub(super) load: Load,
    start: usize,
    dt: f64,
    trigger: usize,
    window: f64,
    ring: usize,
    n: usize,
    applied_peak: f64,
    phase_end: usize,
}

pub(super) fn blast_of(s: &ShotReduction) -> Option<Blast> {
    let tr = s.traces.as_ref()?;
    let a = s.applied.as_ref()?;
    let (dt, arrival) = (tr.dt_s, tr.applied_arrival?);
    let (start, load) = load_after_rise(&tr.applied_pa, arrival, dt);
    Some(Blast {
        load,
        start,
        dt,
        trigger: tr.trigger,
        window: s.filter_window_s / dt,
        ring: (s.filter_window_s / dt).round().max(1.0) as usize,
        n: tr.t_s.len(),
        applied_peak: a.peak_pa,
        phase_end: (arrival as f64 + a.positive_duration_s / dt).round() as usize,
    })
}

/// The samples a run of [`fv_enhanced`] spans: the applied phase and 2 ms more (within
/// the record), from the load's start.
fn run_end(b: &Blast) -> usize {
    (b.phase_end + (2e-3 / b.dt) as usize).min(b.n)
}

/// The cell updates of [`fv_enhanced`]'s run of `length` at `cells` (its estimate, as it
/// is charged).
pub(super) fn fv_updates(
    b: &Blast,
    foam: Foam,
    length: f64,
    cells: usize,
    rod: &crate::physics::rod::Rod,
) -> f64 {
    let steps = run_end(b).saturating_sub(b.start).max(1);
    let problem = crate::physics::rod::specimen_on_rod(
        foam,
        length,
        Some(cells),
        b.load.clone(),
        rod,
        steps as f64 * b.dt,
    );
    crate::physics::fv::estimate(&problem).0
}

/// Whether the finite-volume model of `length` under `b` shows a stress enhancement, over
/// the applied phase and 2 ms more (within the record).
pub(super) fn fv_enhanced(
    b: &Blast,
    foam: Foam,
    length: f64,
    cells: usize,
    rod: &crate::physics::rod::Rod,
    models: &ModelSettings,
) -> Result<bool, crate::compare::CompareError> {
    use crate::compare::store::{key_foam_rod, key_load, Reader, Writer};
    let end = run_end(b);
    let spec = crate::compare::FvSpecimen {
        foam,
        length_m: length,
        cells: Some(cells),
        xt_rows: 0,
        scheme: models.scheme,
        limits: models.limits,
        tally: &models.tally,
    };
    let key = || {
        let mut k = crate::provenance::ContentKey::new("fv_enhanced");
        key_load(&mut k, &b.load);
        key_foam_rod(&mut k, &foam, rod);
        crate::compare::store::key_scheme(&mut k, models.scheme);
        k.u64(b.start as u64)
            .u64(end as u64)
            .u64(b.n as u64)
            .u64(b.trigger as u64)
            .u64(b.ring as u64)
            .f64(b.dt)
            .f64(b.window)
            .f64(b.applied_peak)
            .f64(length)
            .u64(cells as u64);
        k.finish()
    };
    let decode = |bytes: &[u8]| {
        let mut r = Reader(bytes);
        let v = r.u64().filter(|v| *v <= 1)?;
        r.done().then_some(v == 1)
    };
    let encode = |v: &bool| {
        let mut w = Writer::default();
        w.u64(u64::from(*v));
        w.0
    };
    models.cache.get_or(key, decode, encode, || {
        let (x, _, _) = crate::compare::fv_on_record(
            &b.load,
            (b.start, end.saturating_sub(b.start), b.n),
            b.dt,
            b.window,
            spec,
            rod,
        )?;
        Ok(
            transmitted_pulse(&x, b.trigger.min(b.start), b.dt, b.ring, b.applied_peak)
                .is_some_and(|t| t.enhanced),
        )
    })
}

/// The RPPL's and (by bisection) the finite volumes' L_cr on the blast of `rep`.
fn model_l_cr(
    rep: &ShotReduction,
    lengths: &[f64],
    measured: &Bracket,
    settings: &CampaignSettings,
) -> Result<ModelLcr, CampaignError> {
    let spec = rep
        .specimen
        .as_ref()
        .expect("grouped shots have a specimen");
    let mut out = ModelLcr {
        rppl: None,
        rppl_spread: None,
        fv: None,
        fv_note: None,
        fv_cells: None,
        fv_refinement: None,
        fv_scout_cells: Vec::new(),
        fv_spread: None,
        fv_spread_cells: None,
        fv_spread_note: None,
        blast_shot: rep.shot_id.clone(),
    };
    let Some(b) = blast_of(rep) else {
        out.fv_note = Some("the shot's traces were not kept".into());
        return Ok(out);
    };
    let Ok(m) = crate::lab::materials::resolve(&spec.material) else {
        return Ok(out);
    };
    out.rppl = m.rppl.compaction(&b.load).ok().map(|c| c.l_cr_m);
    out.rppl_spread = crate::physics::ensemble::over_material(&m, settings.spread, |d| {
        Ok::<_, std::convert::Infallible>(vec![d.rppl.compaction(&b.load).ok().map(|c| c.l_cr_m)])
    })
    .unwrap_or_else(|e| match e {})
    .and_then(|e| e.bands().swap_remove(0));
    if !settings.fv_bisection || !settings.models.fv {
        out.fv_note = Some("not asked for".into());
        return Ok(out);
    }
    if m.envelope.is_none() {
        out.fv_note = Some("the material has no load envelope".into());
        return Ok(out);
    }
    let foam = m.fv_foam().map_err(|e| CampaignError::Model {
        material: m.name.clone(),
        source: e.into(),
    })?;
    // the rod the shot's own models stood on
    let Some(rod) = rep.rod.as_ref().map(|d| d.rod()) else {
        out.fv_note = Some("the shot's rod is not known".into());
        return Ok(out);
    };
    // each (length, cells) run once: a search may come back to a length it tried
    let tried = std::sync::Mutex::new(std::collections::HashMap::new());
    let enhanced = |l: f64, cells: usize| {
        let known = tried
            .lock()
            .ok()
            .and_then(|t| t.get(&(l.to_bits(), cells)).copied());
        if let Some(e) = known {
            return Ok::<bool, CampaignError>(e);
        }
        let e = fv_enhanced(&b, foam, l, cells, &rod, &settings.models).map_err(|e| {
            CampaignError::Model {
                material: m.name.clone(),
                source: e.into(),
            }
        })?;
        if let Ok(mut t) = tried.lock() {
            t.insert((l.to_bits(), cells), e);
        }
        Ok(e)
    };
    // a bracket: start from the measured one (or the group's lengths)
    let lmin = lengths.iter().copied().fold(f64::INFINITY, f64::min);
    let lmax = lengths.iter().copied().fold(0.0, f64::max);
    let bracket = (
        measured.lower_m.unwrap_or(lmin),
        measured.upper_m.unwrap_or(lmax),
    );
    let found = match settings.models.cells {
        crate::compare::FvCells::Fixed(n) => {
            out.fv_cells = Some(n);
            bisect_l_cr(|l| enhanced(l, n), bracket, LCR_BISECTION)?
        }
        crate::compare::FvCells::Auto(tol) => {
            // from half the cells the shot's own comparison chose (scouted from AUTO_START
            // cells), doubled until L_cr moves by at most LCR_TOLERANCE (or the shot's
            // tolerance, if looser); each rung to a quarter of that (super::lcr_search)
            let tol = tol.max(LCR_TOLERANCE);
            let start = (rep
                .models
                .fv
                .as_ref()
                .map_or(crate::compare::SEED_CELLS, |f| f.nominal.cells)
                / 2)
            .clamp(crate::compare::AUTO_START, LCR_MAX_CELLS / 2);
            let r = refine(
                &enhanced,
                bracket,
                (crate::compare::AUTO_START, start, LCR_MAX_CELLS),
                tol,
            )?;
            out.fv_cells = Some(r.doubling.cells);
            out.fv_refinement = Some(r.doubling);
            out.fv_scout_cells = r.scouts;
            r.found
        }
    };
    out.fv = found.length();
    out.fv_note = found.note();
    Ok(out)
}

/// The bisection's relative bracket with fixed cells (`--cells N`): 2%.
const LCR_BISECTION: f64 = 0.02;
/// With `--cells auto`, the L_cr is refined to 2% by default (the shot's tolerance when
/// looser): 1% would take 1600 cells on the bundled campaign's cement-384 at 1.1 MPa (its L_cr
/// still moves 1.2% from 400 to 800 cells) and minutes a group, for a figure compared with a
/// measured bracket tens of millimetres wide.
pub const LCR_TOLERANCE: f64 = 0.02;
/// The most cells the L_cr's refinement doubles to.
pub const LCR_MAX_CELLS: usize = 800;
