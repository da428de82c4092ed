//! `verify`'s group `fsi`: the coupled shock tube and foam of Sec 3.6 against the seed's figures, with the
//! evidence where its numbers cannot be reproduced from what it states.

use super::case::{case, Case, Tolerance};
use crate::physics::fsi::{self, FoamModel, Fsi, WallLoad};
use crate::physics::gas::seed_blast::{self, ATM, SEED_CELLS};
use crate::physics::load::Load;
use crate::physics::material::Material;
use rayon::prelude::*;

const BLAST_EVIDENCE: &str = "the seed's setup as written (Sec 3.6: 40 atm and 49 kg/m3 in the first 5 of 100 cells over 1.5 m, the 69.6e6 J source read as J/m3 of the driver cells, Eq 3.36 at the back end until the blast reaches the mass; physics::gas::seed_blast) gives on a rigid wall at the mass 10.9 MPa falling to 1/e of it in 0.27 ms with the seed's 100 cells (12.2-13.1 MPa and 0.22-0.24 ms at 400 to 1600 cells: the peak of a reading behind a sharp front settles slowly), not the 10 MPa and 0.32 ms the seed states; the other readings of the source's unit give drivers of 1.4 GPa (J/kg) or 375 MPa (J/m2 over the driver), or add nothing (a rate over the first microsecond step)";

const STATED_EVIDENCE: &str = "the seed's own uncoupled L_cr are not those of the blast it states: an exponential of 10 MPa and 0.32 ms gives 0.243 and 0.0340 m by Eqs 3.11-3.14 (these rows, the closed form of physics::rppl; the same from a separate integration in Python); both 0.331 and 0.0311 m are those of an exponential of 8.0 MPa and 0.56 ms (4.5 kPa s against the stated 3.2 kPa s): the seed's blast at the mass was longer than it says, so its L_cr cannot be reproduced from its stated blast to 5%";

const LCR_EVIDENCE: &str = "L_cr follows the blast's impulse and shape, and the blast the seed's setup produces is not the one it states (the two notes above): with the seed's 100 cells the coupled L_cr fall 8-15% short and the uncoupled 3-6%; converged (800 cells, within 1% of 1600) the coupled lie at -6% and +11% and the uncoupled at +4% and +14%. What the seed concludes holds in both: the uncoupled analysis over-predicts, the more for the stronger foam (coupled/uncoupled 0.83 and 0.79 here at 100 cells, 0.92 and 0.83 in the seed)";

/// Sec 3.6: the blast built the seed's way and the coupled and uncoupled L_cr of the two
/// aluminium foams, at the seed's 100 cells and converged (800 cells).
pub(super) fn fsi() -> Vec<Case> {
    let mut out = Vec::new();
    let foams: Vec<Foam> = [
        ("al-foam-150", 0.306, 0.331),
        ("al-foam-350", 0.0259, 0.0311),
    ]
    .into_iter()
    .filter_map(|(n, c, u)| crate::lab::materials::resolve(n).ok().map(|m| (m, c, u)))
    .collect();
    let runs: Vec<_> = [SEED_CELLS, 800]
        .into_par_iter()
        .map(|cells| run_at(cells, &foams))
        .collect();
    for (cells, wall, per_foam) in &runs {
        if *cells == SEED_CELLS {
            blast_cases(wall.as_ref(), &mut out);
        }
        lcr_cases(*cells, &foams, per_foam, &mut out);
    }
    stated_blast_cases(&foams, &mut out);
    out
}

const G: &str = "fsi";
const WHY5: &str = "the issue's 5% on a number the seed read off its own coupled runs";

/// A foam, the seed's coupled L_cr and its uncoupled L_cr (m).
type Foam = (Material, f64, f64);

/// The seed's blast with `cells` cells: its load on a rigid wall at the mass, and each foam's
/// coupled and uncoupled L_cr (NaN where a run fails, so the case fails).
fn run_at(cells: usize, foams: &[Foam]) -> (usize, Option<WallLoad>, Vec<(f64, f64)>) {
    let tube = seed_blast::tube(cells);
    let wall = tube
        .as_ref()
        .and_then(|t| fsi::rigid_wall_load(t, ATM, 30e-3).ok());
    let per_foam: Vec<(f64, f64)> = foams
        .par_iter()
        .map(|(m, _, _)| {
            let coupled = tube
                .as_ref()
                .and_then(|t| {
                    fsi::run(&Fsi {
                        tube: t.clone(),
                        p_ambient: ATM,
                        foam: FoamModel::Rppl {
                            foam: m.rppl,
                            length_m: 10.0,
                        },
                        t_end: 30e-3,
                        settle_s: 5e-4,
                    })
                    .ok()
                })
                .map_or(f64::NAN, |r| r.compacted_m);
            let uncoupled = wall
                .as_ref()
                .and_then(|w| m.rppl.compaction(&w.load).ok())
                .map_or(f64::NAN, |c| c.l_cr_m);
            (coupled, uncoupled)
        })
        .collect();
    (cells, wall, per_foam)
}

/// The blast at the mass with the seed's 100 cells: its peak and its e-folding time.
fn blast_cases(wall: Option<&WallLoad>, out: &mut Vec<Case>) {
    let (pk, fold) = wall.map_or((f64::NAN, None), |w| (w.peak().1, w.e_fold_s()));
    out.push(
        case(
            G,
            "blast, 100 cells: peak on a rigid wall at the mass",
            "Sec 3.6",
            (10.0, pk / 1e6),
            "MPa",
            Tolerance::Rel(0.05),
            WHY5,
        )
        .explained(BLAST_EVIDENCE),
    );
    out.push(
        case(
            G,
            "blast, 100 cells: from the peak to 1/e of it",
            "Sec 3.6",
            (0.32, fold.map_or(f64::NAN, |f| f * 1e3)),
            "ms",
            Tolerance::Rel(0.05),
            WHY5,
        )
        .explained(BLAST_EVIDENCE),
    );
}

/// Each foam's coupled and uncoupled L_cr with `cells` cells against the seed's.
fn lcr_cases(cells: usize, foams: &[Foam], per_foam: &[(f64, f64)], out: &mut Vec<Case>) {
    for ((m, coupled_ref, uncoupled_ref), (coupled, uncoupled)) in foams.iter().zip(per_foam) {
        let rho = m.rho_kg_m3;
        out.push(
            case(
                G,
                format!("{rho} kg/m3, {cells} cells: coupled L_cr"),
                "Sec 3.6",
                (*coupled_ref, *coupled),
                "m",
                Tolerance::Rel(0.05),
                WHY5,
            )
            .explained(LCR_EVIDENCE),
        );
        out.push(
            case(
                G,
                format!("{rho} kg/m3, {cells} cells: uncoupled L_cr"),
                "Sec 3.6; Eqs 3.11-3.14 on the rigid-wall load",
                (*uncoupled_ref, *uncoupled),
                "m",
                Tolerance::Rel(0.05),
                WHY5,
            )
            .explained(LCR_EVIDENCE),
        );
    }
}

/// The blast the seed states, exponential, through the closed form of Eqs 3.11-3.14.
fn stated_blast_cases(foams: &[Foam], out: &mut Vec<Case>) {
    let stated = Load::Exponential {
        p0: 10e6,
        t0: 0.32e-3,
    };
    for (m, _, uncoupled_ref) in foams {
        let l = m.rppl.compaction(&stated).map_or(f64::NAN, |c| c.l_cr_m);
        out.push(
            case(
                G,
                format!("{} kg/m3: L_cr of exp(10 MPa, 0.32 ms)", m.rho_kg_m3),
                "Sec 3.6 (the stated blast), Eqs 3.11-3.14",
                (*uncoupled_ref, l),
                "m",
                Tolerance::Rel(0.05),
                "the issue's 5%",
            )
            .explained(STATED_EVIDENCE),
        );
    }
}
