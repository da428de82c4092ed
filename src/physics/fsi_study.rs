//! The coupled run beside the uncoupled analysis of the same specimen (seed Sec 3.5.2; Fig
//! 3.7 compares the two, Fig 3.11 the coupled run's energy): the gas and the foam solved together ([`crate::physics::fsi::run`]), and the
//! foam under the load a rigid wall would see at the tube's end
//! ([`crate::physics::fsi::rigid_wall_load`]), the way a design that ignores the coupling
//! would load it. What the `fsi` command prints and plots, and what a library user compares.
//!
//! The uncoupled face history is put on the coupled run's clock (each coupled step's end):
//! the RPPL foam by its closed-form motion (Eq 3.8-3.10, displacement capped at full
//! compaction, eps_D L); the finite-volume foam by integrating its face velocity over its
//! own steps and taking the last step ended by each coupled time (a sample-and-hold: the
//! finite-volume steps are much finer than the coupled ones).

use super::fsi::{
    compacted_extent, rigid_wall_load_within, run_within, FoamModel, Fsi, FsiError, FsiRun,
    WallLoad,
};
use super::fv::solver::Energy as FvEnergy;
use super::fv::Drive;
use super::rppl::Energies as RpplEnergies;
use crate::physics::work::Limits;
use crate::progress::ProgressRef;

/// The uncoupled analysis is run over the coupled run's window and half as long again (the
/// rigid-wall load lasts longer than the coupled face's: the face does not give way).
pub const UNCOUPLED_WINDOW: f64 = 1.5;

/// The energy budget of the uncoupled foam, as its model states it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum UncoupledEnergy {
    Rppl(RpplEnergies),
    Fv(FvEnergy),
}

/// The foam under the rigid-wall load, on the coupled run's clock.
#[derive(Debug, Clone, PartialEq)]
pub struct Uncoupled {
    pub face_disp_m: Vec<f64>,
    pub face_v_m_s: Vec<f64>,
    /// RPPL: the critical length of the rigid-wall load (Eq 3.12); FV: the compacted extent
    /// of the run ([`compacted_extent`]).
    pub l_cr_m: f64,
    /// RPPL only: when the compaction ends (on the tube's clock).
    pub compaction_end_s: Option<f64>,
    pub energy: UncoupledEnergy,
}

/// The coupled run, the rigid-wall load and the uncoupled foam under it.
#[derive(Debug, Clone)]
pub struct Study {
    pub coupled: FsiRun,
    pub wall: WallLoad,
    pub uncoupled: Uncoupled,
}

impl Study {
    /// The coupled critical length: the compacted length when compaction ended within the
    /// specimen (None when the specimen was fully compacted: L < L_cr).
    pub fn coupled_l_cr_m(&self) -> Option<f64> {
        self.coupled
            .fully_compacted_s
            .is_none()
            .then_some(self.coupled.compacted_m)
    }
}

/// Run the coupled problem `c` and the uncoupled analysis of its foam, each within
/// `limits`; `progress` hears the phases ("coupled run", "rigid wall", "uncoupled").
pub fn study(c: &Fsi, limits: &Limits, progress: &ProgressRef) -> Result<Study, FsiError> {
    let coupled = progress.phase("coupled run", || run_within(c, limits))?;
    let window = (UNCOUPLED_WINDOW * coupled.t_s.last().copied().unwrap_or(c.t_end)).min(c.t_end);
    let wall = progress.phase("rigid wall", || {
        rigid_wall_load_within(&c.tube, c.p_ambient, window, limits)
    })?;
    let (load, arrival) = (&wall.load, wall.arrival_s);
    let uncoupled = match &c.foam {
        FoamModel::Rppl { foam: f, length_m } => {
            let comp = f.compaction(load)?;
            let (mut d, mut v) = (Vec::new(), Vec::new());
            for &t in &coupled.t_s {
                let (u, uv) = f.motion(load, (t - arrival).max(0.0), comp.t_c_s);
                d.push(u.min(f.eps_d * length_m));
                v.push(uv);
            }
            Uncoupled {
                face_disp_m: d,
                face_v_m_s: v,
                l_cr_m: comp.l_cr_m,
                compaction_end_s: Some(comp.t_c_s + arrival),
                energy: UncoupledEnergy::Rppl(f.energies(load, comp.t_c_s, comp.t_c_s)),
            }
        }
        FoamModel::Fv(p) => {
            let mut p = (**p).clone();
            p.drive = Drive::Pressure(load.clone());
            p.t_end = window - arrival;
            let sol = progress.phase("uncoupled", || super::fv::run_within(&p, limits))?;
            // the face's displacement: sol.t_s are the steps' middles, so each step is
            // twice as long as from the previous step's end to its middle
            let (mut disp, mut end) = (0.0, 0.0);
            let mut d = Vec::with_capacity(sol.t_s.len());
            for (&mid, &v) in sol.t_s.iter().zip(&sol.face_v_m_s) {
                let dt = 2.0 * (mid - end);
                disp += v * dt;
                end += dt;
                d.push(disp);
            }
            // onto the coupled run's clock
            let pick = |xs: &[f64]| -> Vec<f64> {
                coupled
                    .t_s
                    .iter()
                    .map(|&t| {
                        let k = sol.t_s.partition_point(|&s| s + arrival <= t);
                        if k == 0 {
                            0.0
                        } else {
                            xs[k - 1]
                        }
                    })
                    .collect()
            };
            Uncoupled {
                face_disp_m: pick(&d),
                face_v_m_s: pick(&sol.face_v_m_s),
                l_cr_m: compacted_extent(&sol.x_m, &sol.permanent_strain),
                compaction_end_s: None,
                energy: UncoupledEnergy::Fv(sol.energy),
            }
        }
    };
    Ok(Study {
        coupled,
        wall,
        uncoupled,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::rppl::Rppl;

    /// Sec 3.6's aluminium foam (150 kg/m3) at the end of the seed's blast tube: the uncoupled
    /// histories are on the coupled clock; the uncoupled face travels toward eps_D L_cr (Eq
    /// 3.12: the compacted length is the face's travel over eps_D), its displacement is the
    /// integral of its velocity; and the coupling shortens the compaction (seed Sec 3.6, Fig
    /// 3.7: "the uncoupled analysis over-predicts the final compacted length"), 0.28 m
    /// against 0.33 m here.
    #[test]
    fn the_uncoupled_foam_beside_the_coupled_one() {
        let foam = Rppl {
            rho: 150.0,
            sigma0: 1e6,
            eps_d: 0.922,
        };
        let c = Fsi {
            tube: crate::physics::gas::seed_blast::tube(200).unwrap(),
            p_ambient: crate::physics::gas::seed_blast::ATM,
            foam: FoamModel::Rppl {
                foam,
                length_m: 1.0,
            },
            t_end: 0.03,
            settle_s: 5e-4,
        };
        let st = study(&c, &Limits::default(), &ProgressRef::default()).unwrap();
        let (co, un) = (&st.coupled, &st.uncoupled);
        assert_eq!(un.face_disp_m.len(), co.t_s.len());
        assert_eq!(un.face_v_m_s.len(), co.t_s.len());
        // compaction ended inside the 1 m specimen, in both
        assert_eq!(st.coupled_l_cr_m(), Some(co.compacted_m));
        assert!(un.l_cr_m < 1.0, "{}", un.l_cr_m);
        let last = *un.face_disp_m.last().unwrap();
        // the uncoupled face creeps on to eps_D L_cr, 0.64 ms after the coupled run (which
        // stops once its own compaction has settled) ends: 99.3% of the way there
        let full = foam.eps_d * un.l_cr_m;
        assert!(un.face_disp_m.iter().all(|&u| u <= full * (1.0 + 1e-12)));
        assert!(
            last < full && last > 0.98 * full,
            "{last} m against eps_D L_cr = {full} m"
        );
        assert!(un.compaction_end_s.unwrap() > *co.t_s.last().unwrap());
        // the displacement is the integral of the velocity (trapezoids on the coupled clock,
        // whose steps are microseconds against a compaction of milliseconds)
        let mut integral = 0.0;
        for k in 1..co.t_s.len() {
            integral +=
                0.5 * (un.face_v_m_s[k] + un.face_v_m_s[k - 1]) * (co.t_s[k] - co.t_s[k - 1]);
        }
        let first = un.face_disp_m[0];
        assert!(
            ((integral + first) / last - 1.0).abs() < 5e-3,
            "integral {integral} + {first} against {last}"
        );
        assert!(
            co.compacted_m < 0.9 * un.l_cr_m && co.compacted_m > 0.7 * un.l_cr_m,
            "coupled {} m, uncoupled {} m",
            co.compacted_m,
            un.l_cr_m
        );
    }
}
