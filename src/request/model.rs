//! The models one at a time, as a user asked for them: the finite-volume bar (`model fv`,
//! `blastlab.models.fv`) and the RPPL shock model (`model rppl`, `blastlab.models.rppl`).
//! Each front end hands over its words ([`FvAsked`], [`RpplAsked`]); they are read here in
//! one order with one quantity parser ([`Given`]), run, and answered as JSON and as the
//! text of [`crate::report::model_text`].
//!
//! The finite-volume bar's order of checks (the command's, as it always was): the material,
//! the scheme, the drive (a load or an impactor), the profiles' times, the tension's
//! overrides (strength, crushed strain, bond), the length, the cells, the boundary, the
//! initial stress, the window's end; then the run's work and, for an answer with its
//! histories, their memory. The RPPL model's: the material (or density, plateau stress and
//! densification strain), the load, the length.

use super::{Given, Key, RequestError, Spelling};
use crate::compare::answers::RpplAnswer;
use crate::compare::{FvCells, AUTO_MAX, AUTO_START};
use crate::error::Failure;
use crate::physics::fv::refine::{self, Doubling};
use crate::physics::fv::solver::{self, Solution};
use crate::physics::fv::{Distal, Drive, Problem, Scheme};
use crate::physics::material::Material;
use crate::physics::material::TensionOverride;
use crate::physics::rppl::Rppl;
use crate::physics::work::Limits;
use crate::units::{DENSITY, DIMENSIONLESS, LENGTH, MASS_PER_AREA, PRESSURE, TIME, VELOCITY};

/// What a user asked of the finite-volume bar, in their words: each field is what the
/// front end's flag or keyword of the same name gave; the defaults ([`FvAsked::new`]) are
/// the command line's.
#[derive(Debug, Clone)]
pub struct FvAsked {
    /// How the front end spells its inputs (for the refusals and the given line).
    pub spelling: Spelling,
    /// A material of the library with a load envelope, or a material file.
    pub material: String,
    /// The specimen's length, with its unit or in metres.
    pub length: String,
    /// A number of cells or `auto[:TOL]`.
    pub cells: String,
    /// The Courant number, (0, 1] (the front end's own parser holds it there).
    pub cfl: f64,
    /// `waf` or `godunov`.
    pub scheme: String,
    /// WAF's limiter: `vanleer` or `superbee`.
    pub limiter: String,
    /// The load spec at the loaded face ([`crate::lab::load::parse`]).
    pub load: Option<String>,
    /// A rigid impactor instead: `M_PER_AREA:V`.
    pub impactor: Option<String>,
    /// The distal end: `fixed`, `free` or `elastic:RHO:C`.
    pub boundary: String,
    /// The stress the bar starts at (None: at rest, unstressed).
    pub initial_stress: Option<String>,
    /// The end of the window.
    pub t_end: String,
    /// The times of the profiles.
    pub profiles: Vec<String>,
    /// Rows of an x-t field.
    pub xt: usize,
    /// The foam's tensile strength in place of the material's; `none`: any tension.
    pub tensile_strength: Option<String>,
    /// The distal end's bond in place of the material's.
    pub bond: Option<String>,
    /// The permanent strain past which a cell is crushed, in place of the material's.
    pub crushed_strain: Option<String>,
    /// What the run may spend.
    pub limits: Limits,
    /// Whether the answer's histories will be made (JSON, a Python dict): they are then
    /// admitted with the run.
    pub answer: bool,
}

impl FvAsked {
    /// The command line's defaults for the three inputs every run needs.
    pub fn new(spelling: Spelling, material: &str, length: &str, cells: &str) -> FvAsked {
        FvAsked {
            spelling,
            material: material.to_string(),
            length: length.to_string(),
            cells: cells.to_string(),
            cfl: 0.6,
            scheme: "waf".into(),
            limiter: "vanleer".into(),
            load: None,
            impactor: None,
            boundary: "fixed".into(),
            initial_stress: None,
            t_end: String::new(),
            profiles: Vec::new(),
            xt: 0,
            tensile_strength: None,
            bond: None,
            crushed_strain: None,
            limits: Limits::default(),
            answer: false,
        }
    }

    /// The run these words ask for, checked in the module's order.
    pub fn job(&self) -> Result<FvJob, Failure> {
        let sp = self.spelling;
        let name = |k| sp.name(k);
        let mut given = Given::new(sp);
        let (_, foam) = crate::lab::materials::fv_foam(&self.material)?;
        let scheme = Scheme::parse(&self.scheme, &self.limiter)?;
        let drive = match (&self.load, &self.impactor) {
            (Some(_), Some(_)) => {
                return Err(RequestError::Both {
                    one: name(Key::Load),
                    other: name(Key::Impactor),
                }
                .into())
            }
            (None, None) => {
                return Err(RequestError::Neither {
                    key: name(Key::Load),
                    or: name(Key::Impactor),
                }
                .into())
            }
            (Some(l), None) => Drive::Pressure(crate::lab::load::parse(l)?),
            (None, Some(i)) => {
                let (m, v) = i
                    .split_once(':')
                    .ok_or_else(|| RequestError::ImpactorForm {
                        key: name(Key::Impactor),
                        given: i.clone(),
                    })?;
                // not read back on the given line (the command never did)
                Drive::Impactor {
                    mass_per_area: given.read(Key::Impactor, m, MASS_PER_AREA, (1e-6, 1e7))?,
                    speed: given.read(Key::Impactor, v, VELOCITY, (-1e4, 1e4))?,
                }
            }
        };
        let profile_times = self
            .profiles
            .iter()
            .map(|t| given.read(Key::Profiles, t.trim(), TIME, (0.0, 10.0)))
            .collect::<Result<Vec<f64>, _>>()?;
        let wish = TensionOverride {
            strength_pa: match self.tensile_strength.as_deref() {
                None => None,
                Some("none") => Some(f64::INFINITY),
                Some(t) => Some(given.quantity(Key::TensileStrength, t, PRESSURE, (1.0, 1e9))?),
            },
            crushed_strain: self
                .crushed_strain
                .as_deref()
                .map(|e| given.quantity(Key::CrushedStrain, e, DIMENSIONLESS, (1e-6, 1.0)))
                .transpose()?,
            bond_pa: self
                .bond
                .as_deref()
                .map(|b| given.quantity(Key::Bond, b, PRESSURE, (1.0, 1e9)))
                .transpose()?,
        };
        let tension = foam.tension.with(&wish)?;
        if wish.crushed_strain.is_some() && !tension.strength_pa.is_finite() {
            return Err(RequestError::NoTensionToCrush {
                key: name(Key::CrushedStrain),
                strength: name(Key::TensileStrength),
            }
            .into());
        }
        let foam = foam.with_tension(tension);
        let length_m = given.quantity(Key::Length, &self.length, LENGTH, (1e-4, 10.0))?;
        let cells = FvCells::parse(&self.cells).map_err(|source| RequestError::Cells {
            key: name(Key::Cells),
            source,
        })?;
        let distal = Distal::parse(&self.boundary)?;
        let initial_stress = match &self.initial_stress {
            Some(s) => given.quantity(Key::InitialStress, s, PRESSURE, (-1e9, 1e9))?,
            None => 0.0,
        };
        let t_end = given.quantity(Key::TEnd, &self.t_end, TIME, (1e-9, 10.0))?;
        let l = self.limits;
        if !(l.max_cell_updates > 0.0
            && l.max_bytes > 0.0
            && l.max_cell_updates.is_finite()
            && l.max_bytes.is_finite())
        {
            return Err(RequestError::Limits {
                key: name(Key::Work),
            }
            .into());
        }
        let problem = Problem {
            foam,
            length_m,
            cells: match cells {
                FvCells::Fixed(n) => n,
                FvCells::Auto(_) => AUTO_START,
            },
            cfl: self.cfl,
            scheme,
            drive,
            distal,
            initial_stress,
            t_end,
            profile_times,
            xt_rows: self.xt,
        };
        Ok(FvJob {
            material: self.material.clone(),
            problem,
            cells,
            limits: self.limits,
            answer: self.answer,
            given,
        })
    }
}

/// A finite-volume run resolved from a user's words: the problem (at the first rung's
/// cells with `--cells auto`), how its cells are chosen, its limits.
#[derive(Debug, Clone)]
pub struct FvJob {
    /// The material as the user named it (the answer's `material`).
    pub material: String,
    /// The problem.
    pub problem: Problem,
    /// Fixed cells, or a doubling to a tolerance.
    pub cells: FvCells,
    /// What the run may spend.
    pub limits: Limits,
    /// Whether the answer's histories are admitted with the run.
    pub answer: bool,
    given: Given,
}

impl FvJob {
    /// Run it: refused up front past its limits (with its answer's memory when one is
    /// made), then the run, or the doubling of `--cells auto`.
    pub fn run(&self) -> Result<FvDone, Failure> {
        let p = &self.problem;
        if self.answer {
            let last = match self.cells {
                FvCells::Fixed(_) => p.clone(),
                FvCells::Auto(_) => refine::last_rung(p, AUTO_MAX),
            };
            solver::admit_answer(&last, &self.limits)?;
        }
        let (solution, refined) = match self.cells {
            FvCells::Fixed(_) => (crate::physics::fv::run_within(p, &self.limits)?, None),
            FvCells::Auto(tol) => {
                let r = refine::refine(p, tol, AUTO_MAX, &self.limits, refine::distal_figures)?;
                (r.solution, Some(r.doubling))
            }
        };
        Ok(FvDone {
            material: self.material.clone(),
            length_m: p.length_m,
            cells: refined.as_ref().map_or(p.cells, |d| d.cells),
            solution,
            refined,
            given: self.given.line(),
        })
    }
}

/// A finite-volume run done: its solution and how its cells were found. `Display` is the
/// text `model fv` prints; [`FvDone::json`] its `--json`.
#[derive(Debug, Clone)]
pub struct FvDone {
    /// The material as the user named it.
    pub material: String,
    /// The specimen's length (m).
    pub length_m: f64,
    /// The cells of the run kept.
    pub cells: usize,
    /// The run kept.
    pub solution: Solution,
    /// How `--cells auto` found the cells.
    pub refined: Option<Doubling>,
    given: Option<String>,
}

impl FvDone {
    /// The answer as JSON (`model fv --json`, the Python dict), with `refinement` after a
    /// doubling.
    pub fn json(&self) -> Result<serde_json::Value, serde_json::Error> {
        let mut out = crate::compare::answers::fv_json(&self.material, &self.solution);
        if let Some(d) = &self.refined {
            out["refinement"] = serde_json::to_value(d)?;
        }
        Ok(out)
    }
}

impl std::fmt::Display for FvDone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(g) = &self.given {
            writeln!(f, "{g}")?;
        }
        f.write_str(&crate::report::model_text::fv(
            &self.solution,
            self.length_m,
            self.cells,
            self.refined.as_ref(),
        ))
    }
}

/// What a user asked of the RPPL shock model, in their words: a material, or the foam's
/// density, plateau stress and densification strain.
#[derive(Debug, Clone)]
pub struct RpplAsked {
    /// How the front end spells its inputs.
    pub spelling: Spelling,
    /// A material of the library or a material file.
    pub material: Option<String>,
    /// The foam's density.
    pub rho: Option<String>,
    /// Its plateau stress sigma_0.
    pub sigma0: Option<String>,
    /// Its densification strain eps_D.
    pub eps_d: Option<String>,
    /// The specimen's length (None: only the critical length is answered).
    pub length: Option<String>,
    /// The load spec.
    pub load: String,
}

impl RpplAsked {
    /// Nothing but the load, spelled as `spelling`.
    pub fn new(spelling: Spelling, load: &str) -> RpplAsked {
        RpplAsked {
            spelling,
            material: None,
            rho: None,
            sigma0: None,
            eps_d: None,
            length: None,
            load: load.to_string(),
        }
    }

    /// Read the words in the module's order and run the model.
    pub fn run(&self) -> Result<RpplDone, Failure> {
        let sp = self.spelling;
        let mut given = Given::new(sp);
        let own = [&self.rho, &self.sigma0, &self.eps_d]
            .iter()
            .any(|x| x.is_some());
        let a_material = match sp {
            Spelling::Flags => "--material",
            _ => "a material",
        };
        let material = match (&self.material, own) {
            (Some(_), true) => {
                return Err(RequestError::Both {
                    one: a_material,
                    other: match sp {
                        Spelling::Flags => "--rho, --sigma0 and --eps-d",
                        _ => "rho, sigma0 and eps_d",
                    },
                }
                .into())
            }
            (Some(m), false) => Some(crate::lab::materials::resolve(m)?),
            (None, _) => None,
        };
        let foam = match &material {
            Some(m) => m.rppl,
            None => {
                let need = |v: &Option<String>, key: Key| {
                    v.clone().ok_or(RequestError::Required {
                        key: sp.name(key),
                        or: a_material,
                    })
                };
                Rppl {
                    rho: given.quantity(
                        Key::Rho,
                        &need(&self.rho, Key::Rho)?,
                        DENSITY,
                        (1.0, 2e4),
                    )?,
                    sigma0: given.quantity(
                        Key::Sigma0,
                        &need(&self.sigma0, Key::Sigma0)?,
                        PRESSURE,
                        (1e3, 1e9),
                    )?,
                    // not read back on the given line (the command never did)
                    eps_d: given.read(
                        Key::EpsD,
                        &need(&self.eps_d, Key::EpsD)?,
                        DIMENSIONLESS,
                        (0.0, 1.0),
                    )?,
                }
            }
        };
        let load = crate::lab::load::parse(&self.load)?;
        let length = self
            .length
            .as_deref()
            .map(|l| given.quantity(Key::Length, l, LENGTH, (1e-4, 10.0)))
            .transpose()?;
        let answer = crate::compare::answers::rppl(
            &foam,
            material.as_ref().and_then(|m| m.envelope.as_ref()),
            material.as_ref().map(|m| m.name.as_str()),
            &load,
            &self.load,
            length,
        )?;
        Ok(RpplDone {
            foam,
            length_m: length,
            answer,
            given: given.line(),
            material,
        })
    }
}

/// The RPPL model's answer. `Display` is the text `model rppl` prints; [`RpplDone::json`]
/// its `--json`.
#[derive(Debug, Clone)]
pub struct RpplDone {
    /// The foam the model ran with.
    pub foam: Rppl,
    /// The specimen's length, when one was given.
    pub length_m: Option<f64>,
    /// The answer.
    pub answer: RpplAnswer,
    /// The material, when one was named.
    pub material: Option<Material>,
    given: Option<String>,
}

impl RpplDone {
    /// The answer as JSON (`model rppl --json`, the Python dict).
    pub fn json(&self) -> serde_json::Value {
        self.answer.to_json()
    }
}

impl std::fmt::Display for RpplDone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(g) = &self.given {
            writeln!(f, "{g}")?;
        }
        f.write_str(&crate::report::model_text::rppl(
            &self.foam,
            self.length_m,
            &self.answer,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same wrong words in both spellings: named as each front end spells them, in the
    /// module's order (the drive before the length, the tension before the length).
    #[test]
    fn each_front_end_reads_its_words_back() {
        let mut a = FvAsked::new(Spelling::Flags, "cement-384", "100", "100");
        a.load = Some("step:1MPa".into());
        a.t_end = "1ms".into();
        let e = a.job().unwrap_err();
        assert!(
            e.to_string()
                .starts_with("--length 100: 100 m lies outside"),
            "{e}"
        );
        let mut k = a.clone();
        k.spelling = Spelling::Keywords;
        let e = k.job().unwrap_err().to_string();
        assert_eq!(e, "length = 100 m: expected 1e-4 to 1e1 m");
        k.impactor = Some("320kg/m2:52.6m/s".into());
        assert_eq!(
            k.job().unwrap_err().to_string(),
            "give load or impactor, not both"
        );
        k.load = None;
        k.impactor = None;
        assert_eq!(
            k.job().unwrap_err().to_string(),
            "load (or impactor) is required"
        );
        k.load = Some("step:1MPa".into());
        k.tensile_strength = Some("none".into());
        k.crushed_strain = Some("0.1".into());
        assert_eq!(
            k.job().unwrap_err().to_string(),
            "crushed_strain: this foam carries any tension (give tensile_strength)"
        );
        k.crushed_strain = None;
        k.length = "0.1".into();
        k.limits.max_cell_updates = f64::NAN;
        assert_eq!(
            k.job().unwrap_err().to_string(),
            "max_work and max_memory must be positive finite numbers"
        );
    }

    /// The job is the problem a hand-built one is: the length, the window, the cells of
    /// `auto`'s first rung, an impactor's mass and speed in SI.
    #[test]
    fn the_words_become_the_problem() {
        let mut a = FvAsked::new(Spelling::Keywords, "cement-384", "0.1", "auto:2%");
        a.impactor = Some("320kg/m2:52.6".into());
        a.t_end = "1ms".into();
        a.profiles = vec!["0.5ms".into(), " 1e-4".into()];
        let j = a.job().unwrap();
        assert_eq!(j.problem.length_m, 0.1);
        assert_eq!(j.problem.t_end, 1e-3);
        assert_eq!(j.problem.cells, AUTO_START);
        assert_eq!(j.cells, FvCells::Auto(0.02));
        assert_eq!(j.problem.profile_times, vec![5e-4, 1e-4]);
        match j.problem.drive {
            Drive::Impactor {
                mass_per_area,
                speed,
            } => assert_eq!((mass_per_area, speed), (320.0, 52.6)),
            _ => panic!("an impactor"),
        }
        assert_eq!(
            j.given.line().unwrap(),
            "given   length 0.1 = 0.1 m (a bare number is SI); t_end 1ms = 0.001 s"
        );
    }

    /// The RPPL model's words: a material and its figures both given are refused, a missing
    /// figure is named, and the figures given are the foam the model runs with, in SI.
    #[test]
    fn the_rppl_words() {
        let mut a = RpplAsked::new(Spelling::Keywords, "triangle:6MPa:1.1ms");
        a.material = Some("cement-384".into());
        a.rho = Some("60".into());
        assert_eq!(
            a.run().unwrap_err().to_string(),
            "give a material or rho, sigma0 and eps_d, not both"
        );
        a.material = None;
        assert_eq!(
            a.run().unwrap_err().to_string(),
            "sigma0 is required (or a material)"
        );
        a.sigma0 = Some("3.27MPa".into());
        a.eps_d = Some("0.5".into());
        let done = a.run().unwrap();
        assert_eq!(done.foam.rho, 60.0);
        assert_eq!(done.foam.sigma0, 3.27e6);
        assert_eq!(done.foam.eps_d, 0.5);
    }
}
