//! The foam at the tube's end as a user asked for it (`blastlab fsi`): the coupled run beside
//! the uncoupled analysis (seed Secs 3.5.2, 3.6). The words are read here in the command's
//! order (the tube, the material, the length, the window, the foam model); the run's answer
//! is JSON ([`FsiDone::json`]) and its text `Display`, its charts written when asked.

use super::{Given, Key, RequestError, Spelling};
use crate::error::Failure;
use crate::lab::tube::TubeSpec;
use crate::physics::fsi::{FoamModel, Fsi};
use crate::physics::fsi_study::Study;
use crate::physics::fv::{Distal, Drive, Limiter, Problem, Scheme};
use crate::physics::gas::lagrangian::Tube;
use crate::physics::gas::seed_blast;
use crate::physics::load::Load;
use crate::physics::material::Material;
use crate::physics::work::Limits;
use crate::progress::ProgressRef;
use crate::units::{LENGTH, TIME};
use serde_json::json;
use std::path::PathBuf;

/// The tube as a front end gave it: the seed's Sec 3.6 blast (`sec3.6[:CELLS]`, as typed),
/// or a tube as `blastlab tube` takes it (the front end has read its own syntax into it).
#[derive(Debug, Clone)]
pub enum FsiTube {
    /// `sec3.6` or `sec3.6:CELLS`, as typed.
    Seed(String),
    /// A tube's sections, nozzle, cells and flux.
    Spec(Box<TubeSpec>),
}

/// What a user asked of the coupled foam, in their words.
#[derive(Debug, Clone)]
pub struct FsiAsked {
    /// How the front end spells its inputs.
    pub spelling: Spelling,
    /// A material of the library or a material file.
    pub material: String,
    /// The specimen's length.
    pub length: String,
    /// The tube.
    pub tube: FsiTube,
    /// `rppl` (the seed's) or `fv` (the finite-volume foam of Ch. 4).
    pub foam_model: String,
    /// Cells of the finite-volume foam.
    pub foam_cells: usize,
    /// The longest window.
    pub t_end: String,
    /// Where the face and energy charts go (None: not drawn).
    pub out: Option<PathBuf>,
    /// What the runs may spend.
    pub limits: Limits,
}

/// The coupled foam's run resolved.
pub struct FsiJob {
    fsi: Fsi,
    material: Material,
    foam_model: String,
    length_m: f64,
    tube_cells: usize,
    out: Option<PathBuf>,
    limits: Limits,
    given: Given,
    spelling: Spelling,
}

impl FsiAsked {
    /// The words read in the module's order.
    pub fn job(&self) -> Result<FsiJob, Failure> {
        let sp = self.spelling;
        let (tube, p_ambient) = self.tube_of()?;
        let material = crate::lab::materials::resolve(&self.material)?;
        let mut given = Given::new(sp);
        let length = given.quantity(Key::Length, &self.length, LENGTH, (1e-4, 10.0))?;
        let t_end = given.quantity(Key::TEnd, &self.t_end, TIME, (1e-6, 1.0))?;
        let foam = match self.foam_model.as_str() {
            "rppl" => FoamModel::Rppl {
                foam: material.rppl,
                length_m: length,
            },
            "fv" => {
                let f = material
                    .fv_foam()
                    .map_err(|lacks| RequestError::NoEnvelope {
                        material: material.name.clone(),
                        lacks,
                        rppl: match sp {
                            Spelling::Flags => "--foam-model rppl",
                            _ => "foam_model=\"rppl\"",
                        },
                    })?;
                FoamModel::Fv(Box::new(Problem {
                    foam: f,
                    length_m: length,
                    cells: self.foam_cells,
                    cfl: 0.6,
                    scheme: Scheme::Waf(Limiter::VanLeer),
                    drive: Drive::Pressure(Load::Step { p: 0.0 }),
                    distal: Distal::Fixed,
                    initial_stress: 0.0,
                    t_end,
                    profile_times: Vec::new(),
                    xt_rows: 0,
                }))
            }
            s => {
                return Err(RequestError::Choice {
                    key: sp.name(Key::FoamModel),
                    given: s.to_string(),
                    expected: "rppl or fv",
                }
                .into())
            }
        };
        Ok(FsiJob {
            tube_cells: tube.column.cells.len(),
            fsi: Fsi {
                tube,
                p_ambient,
                foam,
                t_end,
                settle_s: 5e-4,
            },
            material,
            foam_model: self.foam_model.clone(),
            length_m: length,
            out: self.out.clone(),
            limits: self.limits,
            given,
            spelling: sp,
        })
    }

    /// The tube and its ambient pressure (Pa): the seed's Sec 3.6 blast, or the tube built.
    fn tube_of(&self) -> Result<(Tube, f64), Failure> {
        match &self.tube {
            FsiTube::Seed(arg) => {
                let rest = arg.trim().strip_prefix("sec3.6").unwrap_or("x");
                let cells = match rest.strip_prefix(':') {
                    None if rest.is_empty() => seed_blast::SEED_CELLS,
                    Some(n) => n
                        .parse::<usize>()
                        .ok()
                        .filter(|&n| n <= 100_000)
                        .unwrap_or(0),
                    None => 0,
                };
                let t = seed_blast::tube(cells).ok_or_else(|| RequestError::SeedTube {
                    key: self.spelling.name(Key::Tube),
                    given: arg.clone(),
                })?;
                Ok((t, seed_blast::ATM))
            }
            FsiTube::Spec(spec) => {
                let b = spec.build()?;
                Ok((b.tube, b.p1))
            }
        }
    }
}

impl FsiJob {
    /// The coupled and uncoupled runs (`progress` hears their phases), the charts written
    /// when asked.
    pub fn run(self, progress: &ProgressRef) -> Result<FsiDone, Failure> {
        let study = crate::physics::fsi_study::study(&self.fsi, &self.limits, progress)?;
        if let Some(dir) = &self.out {
            std::fs::create_dir_all(dir).map_err(|error| RequestError::OutFolder {
                key: self.spelling.name(Key::Out),
                path: dir.clone(),
                error,
            })?;
            let (face, energy) = crate::report::fsi_charts::fsi_charts(&self.material.name, &study);
            for (name, svg) in [("fsi_face.svg", face), ("fsi_energy.svg", energy)] {
                crate::io::write_atomic(&dir.join(name), &svg)?;
            }
        }
        Ok(FsiDone {
            material: self.material.name,
            foam_model: self.foam_model,
            length_m: self.length_m,
            tube_cells: self.tube_cells,
            study,
            given: self.given.line(),
        })
    }
}

/// The coupled foam's runs done. `Display` is the text `blastlab fsi` prints;
/// [`FsiDone::json`] its `--json`.
pub struct FsiDone {
    /// The material's name.
    pub material: String,
    /// `rppl` or `fv`.
    pub foam_model: String,
    /// The specimen's length (m).
    pub length_m: f64,
    /// The tube's cells.
    pub tube_cells: usize,
    /// The coupled run, the rigid wall's load and the uncoupled analysis.
    pub study: Study,
    given: Option<String>,
}

impl FsiDone {
    /// The answer as JSON: the coupled run's histories and energies, the uncoupled
    /// analysis on the rigid wall's load, the gas's energy terms, the run's size.
    pub fn json(&self) -> serde_json::Value {
        let st = &self.study;
        let c = &st.coupled;
        let un = &st.uncoupled;
        let e = c.final_energy();
        json!({
            "material": self.material,
            "foam_model": self.foam_model,
            "length_m": self.length_m,
            "coupled": {
                "t_s": c.t_s, "face_pa": c.face_pa, "face_disp_m": c.face_disp_m,
                "face_v_m_s": c.face_v_m_s, "transmitted_pa": c.transmitted_pa,
                "compacted_m": c.compacted_m, "l_cr_m": st.coupled_l_cr_m(),
                "compaction_end_s": c.compaction_end_s, "fully_compacted_s": c.fully_compacted_s,
                "energy_j_m2": e,
                "energy_history_j_m2": {
                    "work": c.energy.iter().map(|e| e.work).collect::<Vec<_>>(),
                    "dissipated": c.energy.iter().map(|e| e.dissipated).collect::<Vec<_>>(),
                    "kinetic": c.energy.iter().map(|e| e.kinetic).collect::<Vec<_>>(),
                    "elastic": c.energy.iter().map(|e| e.elastic).collect::<Vec<_>>(),
                },
            },
            "uncoupled": {
                "wall": {"t_s": st.wall.t_s, "pa": st.wall.pa}, "face_disp_m": un.face_disp_m,
                "face_v_m_s": un.face_v_m_s, "l_cr_m": un.l_cr_m,
                "compaction_end_s": un.compaction_end_s, "energy_j_m2": json!(un.energy),
            },
            "gas": {"energy_lost_j_m2": c.gas_energy_lost, "work_absolute_j_m2": c.work_absolute, "back_end_out_j_m2": c.back_end_out},
            "stats": {"steps": c.steps, "tube_cells": self.tube_cells},
        })
    }
}

impl std::fmt::Display for FsiDone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(g) = &self.given {
            writeln!(f, "{g}")?;
        }
        let c = &self.study.coupled;
        let e = c.final_energy();
        writeln!(
            f,
            "{} ({}), {} m: coupled compacted {:.4} m{}, uncoupled L_cr {:.4} m",
            self.material,
            self.foam_model,
            self.length_m,
            c.compacted_m,
            match (c.fully_compacted_s, c.compaction_end_s) {
                (Some(t), _) => format!(" (fully compacted at {:.3} ms: L < L_cr)", t * 1e3),
                (None, Some(t)) => format!(" = L_cr (compaction ended at {:.3} ms)", t * 1e3),
                _ => " (still compacting at the window's end)".into(),
            },
            self.study.uncoupled.l_cr_m
        )?;
        writeln!(
            f,
            "  energy (J/m2): work {:.1} = dissipated {:.1} + kinetic {:.1} + elastic {:.1} + transmitted {:.1}; quasi-static area {:.1}",
            e.work, e.dissipated, e.kinetic, e.elastic, e.transmitted, e.quasi_static
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn asked(tube: &str) -> FsiAsked {
        FsiAsked {
            spelling: Spelling::Keywords,
            material: "al-foam-350".into(),
            length: "0.1".into(),
            tube: FsiTube::Seed(tube.into()),
            foam_model: "rppl".into(),
            foam_cells: 100,
            t_end: "30ms".into(),
            out: None,
            limits: Limits::default(),
        }
    }

    /// The words become the run a hand-built one is (the seed's tube at the ambient of Sec
    /// 3.6, the length and window in SI), and each wrong word is named in its spelling.
    #[test]
    fn the_words_become_the_coupled_run() {
        let j = asked("sec3.6:40").job().unwrap();
        assert_eq!(j.fsi.p_ambient, seed_blast::ATM);
        assert_eq!(j.fsi.t_end, 0.03);
        assert_eq!(
            j.tube_cells,
            seed_blast::tube(40).unwrap().column.cells.len()
        );
        match j.fsi.foam {
            FoamModel::Rppl { length_m, .. } => assert_eq!(length_m, 0.1),
            _ => panic!("the RPPL foam"),
        }
        let e = asked("sec3.6:7").job().err().unwrap().to_string();
        assert!(e.starts_with("tube \"sec3.6:7\": expected sec3.6"), "{e}");
        let mut a = asked("sec3.6");
        a.foam_model = "x".into();
        assert_eq!(
            a.job().err().unwrap().to_string(),
            "foam_model \"x\": expected rppl or fv"
        );
        a.foam_model = "fv".into();
        a.material = "al-foam-150".into();
        let e = a.job().err().unwrap().to_string();
        assert!(e.ends_with("(foam_model=\"rppl\" does not)"), "{e}");
    }
}
