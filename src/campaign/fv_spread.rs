//! The finite volumes' L_cr with the spread its material's stated scatter implies
//! (`campaign --fv-spread`, issue 52): for each group, a seeded ensemble of drawn materials
//! ([`crate::physics::ensemble`]), each draw's L_cr found by bisection on length on the
//! group's blast, its band and which parameter moves it most.
//!
//! **Cost and what it rests on.** Each draw is a search of whole runs (an enhanced / not
//! enhanced answer each), and an ensemble is 128 to 512 draws: at the cells of the nominal
//! L_cr (up to 800) that is minutes a group. The draws are therefore run at
//! [`SPREAD_CELLS`] by default (`--fv-spread=CELLS` otherwise; never more than the nominal
//! L_cr's own cells; a run's work goes as cells^2, so one at 50 cells costs a sixty-fourth
//! of one at 400), and the band is carried to the nominal L_cr as ratios:
//! `band x L_cr(nominal cells) / L_cr(spread cells, nominal material)`. The
//! discretisation's error is then taken to be the same fraction of every draw's L_cr (a
//! captured front converges at first order with a coefficient set by the load, which the
//! draws share), so it cancels in the ratio. On the bundled campaign's cement-384 at 1.1 MPa
//! the band's relative width is 0.412, 0.408 and 0.403 drawn at 50, 100 and 200 cells
//! (0.286 at 25: too coarse), its ranking the same; `tests/model_spread.rs` holds 50
//! against 100 cells. Each draw's search starts from
//! the nominal's L_cr scaled by the RPPL's (Eq 6.3) for the drawn material (the two move
//! together: both are the momentum the front carries before the blast ends), bracketed to
//! [`SPREAD_BISECTION`].
//!
//! **Estimated before the first run**: every group's ensemble at its least size, at
//! [`SPREAD_RUNS_PER_DRAW`] runs a draw, against what the campaign's `--max-work` has left;
//! refused as a whole when it does not fit, and each group's ensemble may grow (by its own
//! convergence) only as far as its share of what is left.

use super::groups::{blast_of, fv_enhanced, Blast, Group};
use super::lcr_search::around;
use super::{CampaignError, CampaignSettings};
use crate::physics::ensemble::{self, Band};
use crate::physics::fv::Foam;
use crate::physics::material::Material;
use crate::physics::rod::Rod;
use crate::reduce::ShotReduction;
use rayon::prelude::*;

/// The cells of the band's runs (module doc).
pub const SPREAD_CELLS: usize = 50;
/// Each draw's L_cr to this relative bracket (1%: the bands of the bundled campaign are
/// 10-30% wide).
pub const SPREAD_BISECTION: f64 = 0.01;
/// Each draw's first bracket: its predicted L_cr -+ 4%.
const SPREAD_REACH: f64 = 0.04;
/// The runs of one draw's search in the estimate: the bracket's two ends and three
/// halvings to 1% with the prediction inside, and one step out when it misses.
pub const SPREAD_RUNS_PER_DRAW: f64 = 6.0;
/// The most draws a group's band grows to (its convergence stops it sooner, at 128 to 256
/// on the bundled campaign).
pub const SPREAD_MAX_DRAWS: usize = 512;

/// A group's band, or why it has none.
type Banded = (Option<Band>, Option<String>);

/// One group's part of the work: its blast, material, rod and nominal L_cr.
struct Job {
    group: usize,
    blast: Blast,
    material: Material,
    foam: Foam,
    rod: Rod,
    l_cr: f64,
    cells: usize,
}

fn model_err(material: &str, e: crate::compare::CompareError) -> CampaignError {
    CampaignError::Model {
        material: material.to_string(),
        source: e.into(),
    }
}

/// Each group's finite-volume L_cr band (module doc), or why it has none, into
/// `groups[i].model_l_cr_m`.
pub(super) fn spread(
    groups: &mut [Group],
    shots: &[ShotReduction],
    cells: usize,
    settings: &CampaignSettings,
) -> Result<(), CampaignError> {
    let mut jobs = Vec::new();
    for (i, g) in groups.iter_mut().enumerate() {
        let m = &mut g.model_l_cr_m;
        let note = |m: &mut super::groups::ModelLcr, n: &str| m.fv_spread_note = Some(n.into());
        let Some(l_cr) = m.fv else {
            note(m, "no finite-volume L_cr to spread");
            continue;
        };
        let Some(shot) = shots.iter().find(|s| s.shot_id == m.blast_shot) else {
            note(m, "the blast's shot is not among the reduced ones");
            continue;
        };
        let Some(material) = shot
            .specimen
            .as_ref()
            .and_then(|s| crate::lab::materials::resolve(&s.material).ok())
        else {
            note(m, "its material is not in the library");
            continue;
        };
        if material.spread.parameters().is_empty() {
            note(m, "its material states no scatter");
            continue;
        }
        let (Some(blast), Some(rod), Ok(foam)) = (
            blast_of(shot),
            shot.rod.as_ref().map(|d| d.rod()),
            material.fv_foam(),
        ) else {
            note(
                m,
                "the blast's traces, its rod or the material's envelope are not known",
            );
            continue;
        };
        let cells = cells.min(m.fv_cells.unwrap_or(cells));
        jobs.push(Job {
            group: i,
            blast,
            material,
            foam,
            rod,
            l_cr,
            cells,
        });
    }
    if jobs.is_empty() {
        return Ok(());
    }
    // the estimate: every group's least ensemble, before any of it runs
    let limits = settings.models.limits;
    let left = (limits.max_cell_updates - settings.models.tally.spent().updates).max(0.0);
    let least = settings.spread.min_draws.max(16);
    let per_draw: Vec<f64> = jobs
        .iter()
        .map(|j| {
            SPREAD_RUNS_PER_DRAW
                * super::groups::fv_updates(
                    &j.blast,
                    j.foam,
                    j.l_cr * (1.0 + 2.0 * SPREAD_REACH),
                    j.cells,
                    &j.rod,
                )
        })
        .collect();
    let need: f64 = per_draw.iter().map(|w| w * (least + 1) as f64).sum();
    crate::physics::work::admit(
        &format!(
            "the finite volumes' L_cr bands of {} group(s) ({least} draws at least, about {SPREAD_RUNS_PER_DRAW} runs a draw at {} cells), with the {:.1e} updates the campaign's runs took before them",
            jobs.len(),
            jobs[0].cells,
            limits.max_cell_updates - left,
        ),
        need + (limits.max_cell_updates - left),
        0.0,
        &limits,
        "leave out --fv-spread (the RPPL's band is given either way)",
    )?;
    // each group may grow to its share of what is left
    let share = left / need.max(f64::MIN_POSITIVE);
    let most = (share * least as f64) as usize;
    settings.progress.begin("fv spread", jobs.len() as u64);
    let found: Vec<(usize, Result<Banded, CampaignError>)> = jobs
        .par_iter()
        .map(|j| {
            let sizes = ensemble::Settings {
                // never below the least ensemble (clamp would panic on a cap under it)
                max_draws: most
                    .min(SPREAD_MAX_DRAWS.min(settings.spread.max_draws))
                    .max(least),
                ..settings.spread
            };
            let r = one(j, sizes, settings);
            settings.progress.advance("fv spread");
            (j.group, r)
        })
        .collect();
    settings.progress.end("fv spread");
    for (i, r) in found {
        let (band, note) = r?;
        let m = &mut groups[i].model_l_cr_m;
        m.fv_spread = band;
        m.fv_spread_note = note;
        m.fv_spread_cells = Some(jobs.iter().find(|j| j.group == i).map_or(0, |j| j.cells));
    }
    Ok(())
}

/// One group's band: the nominal material's L_cr at the spread's cells, the draws from it,
/// the band carried to the nominal L_cr (module doc).
fn one(
    j: &Job,
    sizes: ensemble::Settings,
    settings: &CampaignSettings,
) -> Result<Banded, CampaignError> {
    let name = j.material.name.as_str();
    let search = |foam: Foam, guess: f64| {
        around(
            &|l| {
                fv_enhanced(&j.blast, foam, l, j.cells, &j.rod, &settings.models)
                    .map_err(|e| model_err(name, e))
            },
            guess,
            SPREAD_REACH,
            SPREAD_BISECTION,
        )
    };
    let Some(coarse) = search(j.foam, j.l_cr)?.length() else {
        return Ok((
            None,
            Some(format!(
                "no L_cr at {} cells for the nominal material",
                j.cells
            )),
        ));
    };
    let rppl = |m: &Material| m.rppl.compaction(&j.blast.load).ok().map(|c| c.l_cr_m);
    let rppl_nominal = rppl(&j.material);
    let e = ensemble::over_material_from(
        &j.material,
        sizes,
        vec![Some(coarse)],
        |d| -> Result<Vec<Option<f64>>, CampaignError> {
            let foam = d.fv_foam().map_err(|e| CampaignError::Model {
                material: name.to_string(),
                source: e.into(),
            })?;
            let guess = match (rppl_nominal, rppl(d)) {
                (Some(a), Some(b)) if a > 0.0 && b > 0.0 => coarse * b / a,
                _ => coarse,
            };
            Ok(vec![search(foam, guess)?.length()])
        },
    )?;
    let Some(band) = e.and_then(|e| e.bands().swap_remove(0)) else {
        return Ok((None, Some("no draw found an L_cr".into())));
    };
    Ok((Some(band.scaled(j.l_cr / coarse)), None))
}
