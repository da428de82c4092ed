//! `blastlab.models.rppl`, `blastlab.models.fv`, `blastlab.verify`: the models one at a time
//! and the verification against closed forms, as the command line gives them.

use crate::convert::{quantity, to_py};
use blastlab::physics::fv::{Distal, Drive, Problem, Scheme};
use blastlab::physics::material::TensionOverride;
use blastlab::units::{DENSITY, DIMENSIONLESS, LENGTH, MASS_PER_AREA, PRESSURE, TIME, VELOCITY};
use pyo3::prelude::*;

/// The RPPL shock model (seed Sec 3.2) under `load` (a load spec, as `--load`): critical
/// time and length, the transmitted stress, the energies; the dict of `model rppl --json`
/// with its histories as numpy arrays.
#[pyfunction]
#[pyo3(signature = (material=None, *, load, rho=None, sigma0=None, eps_d=None, length=None))]
pub fn rppl<'py>(
    py: Python<'py>,
    material: Option<String>,
    load: String,
    rho: Option<Bound<'py, PyAny>>,
    sigma0: Option<Bound<'py, PyAny>>,
    eps_d: Option<Bound<'py, PyAny>>,
    length: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let length = length
        .map(|l| quantity(&l, "length", LENGTH, (1e-4, 10.0)))
        .transpose()?;
    let given = [&rho, &sigma0, &eps_d].iter().any(|x| x.is_some());
    let (foam, mat) = match (&material, given) {
        (Some(_), true) => {
            return Err(crate::bad(
                "give a material or rho, sigma0 and eps_d, not both",
            ))
        }
        (Some(name), false) => {
            let m =
                blastlab::bench::materials::resolve(name).map_err(|e| crate::bad(e.to_string()))?;
            (m.rppl, Some(m))
        }
        (None, _) => {
            let need = |v: &Option<Bound<'py, PyAny>>, name: &str| {
                v.clone()
                    .ok_or_else(|| crate::bad(format!("{name} is required (or a material)")))
            };
            (
                blastlab::physics::rppl::Rppl {
                    rho: quantity(&need(&rho, "rho")?, "rho", DENSITY, (1.0, 2e4))?,
                    sigma0: quantity(&need(&sigma0, "sigma0")?, "sigma0", PRESSURE, (1e3, 1e9))?,
                    eps_d: quantity(&need(&eps_d, "eps_d")?, "eps_d", DIMENSIONLESS, (0.0, 1.0))?,
                },
                None,
            )
        }
    };
    let answer = crate::detached(py, || {
        let l = blastlab::bench::load::parse(&load)
            .map_err(|e| blastlab::error::BadInput(e.to_string()))?;
        Ok(blastlab::compare::answers::rppl(
            &foam,
            mat.as_ref().and_then(|m| m.envelope.as_ref()),
            mat.as_ref().map(|m| m.name.as_str()),
            &l,
            &load,
            length,
        )?
        .to_json())
    })?;
    to_py(py, &answer, true)
}

/// The finite-volume foam bar with the exact Riemann solution (seed Ch. 4): the dict of
/// `model fv --json` with its histories, profiles and x-t fields as numpy arrays. Quantities
/// are SI numbers or texts with units (`"100mm"`); `load` is a load spec (`step:3.5MPa`,
/// `friedlander:2MPa:6ms:1.5`, `threat:100kg@20m`, ...), or `impactor` (mass per area,
/// speed) drives the loaded end instead. The bar breaks in tension as the material says
/// (`pipelines/materials.toml`: cement foams at 0.15 sigma_p0) and the dict carries its
/// `separations`; `tensile_strength`, `bond` (the distal glue) and `crushed_strain` replace
/// the material's, `tensile_strength="none"` (or `math.inf`) carries any tension (the seed's
/// model; `model fv --tensile-strength`). `cells` is a number or `"auto[:TOL]"`, as
/// `model fv --cells` (the dict then carries `refinement`). Ctrl-C stops the run between two
/// steps.
#[pyfunction]
#[pyo3(signature = (material, length, cells, load=None, *, t_end, impactor=None, boundary="fixed".to_string(), cfl=0.6, scheme="waf".to_string(), limiter="vanleer".to_string(), initial_stress=None, profiles=Vec::new(), xt=0, max_work=2e9, max_memory=2147483648.0, tensile_strength=None, bond=None, crushed_strain=None))]
#[allow(clippy::too_many_arguments)]
pub fn fv<'py>(
    py: Python<'py>,
    material: String,
    length: Bound<'py, PyAny>,
    cells: Bound<'py, PyAny>,
    load: Option<String>,
    t_end: Bound<'py, PyAny>,
    impactor: Option<(Bound<'py, PyAny>, Bound<'py, PyAny>)>,
    boundary: String,
    cfl: f64,
    scheme: String,
    limiter: String,
    initial_stress: Option<Bound<'py, PyAny>>,
    profiles: Vec<Bound<'py, PyAny>>,
    xt: usize,
    max_work: f64,
    max_memory: f64,
    tensile_strength: Option<Bound<'py, PyAny>>,
    bond: Option<Bound<'py, PyAny>>,
    crushed_strain: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    // as the command line's --max-work and --max-memory: finite and positive
    if !(max_work > 0.0 && max_memory > 0.0 && max_work.is_finite() && max_memory.is_finite()) {
        return Err(crate::bad(
            "max_work and max_memory must be positive finite numbers",
        ));
    }
    // as --crushed-strain: a strain in 1e-6..1
    let crushed_strain = crushed_strain
        .as_ref()
        .map(|e| quantity(e, "crushed_strain", DIMENSIONLESS, (1e-6, 1.0)))
        .transpose()?;
    let bad = |e: &dyn std::fmt::Display| crate::bad(e.to_string());
    let (_, foam) = blastlab::bench::materials::fv_foam(&material).map_err(|e| bad(&e))?;
    let unlimited = |v: &Bound<'py, PyAny>| {
        v.extract::<String>().is_ok_and(|t| t == "none")
            || v.extract::<f64>().is_ok_and(|x| x == f64::INFINITY)
    };
    let wish = TensionOverride {
        strength_pa: match &tensile_strength {
            None => None,
            Some(t) if unlimited(t) => Some(f64::INFINITY),
            Some(t) => Some(quantity(t, "tensile_strength", PRESSURE, (1.0, 1e9))?),
        },
        crushed_strain,
        bond_pa: bond
            .as_ref()
            .map(|b| quantity(b, "bond", PRESSURE, (1.0, 1e9)))
            .transpose()?,
    };
    let tension = foam.tension.with(&wish).map_err(|e| bad(&e))?;
    if crushed_strain.is_some() && !tension.strength_pa.is_finite() {
        return Err(crate::bad(
            "crushed_strain: this foam carries any tension (give tensile_strength)",
        ));
    }
    let foam = foam.with_tension(tension);
    let drive = match (&load, &impactor) {
        (Some(_), Some(_)) => return Err(crate::bad("give load or impactor, not both")),
        (None, None) => return Err(crate::bad("load (or impactor) is required")),
        (Some(l), None) => Drive::Pressure(blastlab::bench::load::parse(l).map_err(|e| bad(&e))?),
        (None, Some((m, v))) => Drive::Impactor {
            mass_per_area: quantity(m, "impactor mass per area", MASS_PER_AREA, (1e-6, 1e7))?,
            speed: quantity(v, "impactor speed", VELOCITY, (-1e4, 1e4))?,
        },
    };
    let profile_times = profiles
        .iter()
        .map(|t| quantity(t, "profile time", TIME, (0.0, 10.0)))
        .collect::<PyResult<Vec<f64>>>()?;
    // a number of cells or "auto[:TOL]", as `model fv --cells` (a bool is no number here)
    let cells = {
        use pyo3::types::PyBool;
        let text = match cells.extract::<usize>() {
            Ok(n) if !cells.is_instance_of::<PyBool>() => n.to_string(),
            _ => cells
                .extract::<String>()
                .map_err(|_| crate::bad("cells: expected a number or \"auto[:TOL]\""))?,
        };
        blastlab::compare::FvCells::parse(&text).map_err(|e| crate::bad(e.to_string()))?
    };
    let problem = Problem {
        foam,
        length_m: quantity(&length, "length", LENGTH, (1e-4, 10.0))?,
        cells: match cells {
            blastlab::compare::FvCells::Fixed(n) => n,
            blastlab::compare::FvCells::Auto(_) => blastlab::compare::AUTO_START,
        },
        cfl,
        scheme: Scheme::parse(&scheme, &limiter).map_err(|e| bad(&e))?,
        drive,
        distal: Distal::parse(&boundary).map_err(|e| bad(&e))?,
        initial_stress: match &initial_stress {
            Some(s) => quantity(s, "initial_stress", PRESSURE, (-1e9, 1e9))?,
            None => 0.0,
        },
        t_end: quantity(&t_end, "t_end", TIME, (1e-9, 10.0))?,
        profile_times,
        xt_rows: xt,
    };
    let limits = blastlab::physics::work::Limits {
        max_cell_updates: max_work,
        max_bytes: max_memory,
    };
    let answer = crate::interruptible(py, move || {
        // the dict's numbers are admitted with the run (issue 49: 9999 profiles of 3000
        // cells passed the check on the run alone, and the interpreter grew to 18 GB)
        use blastlab::physics::fv::{refine, solver};
        match cells {
            blastlab::compare::FvCells::Fixed(_) => {
                solver::admit_answer(&problem, &limits)?;
                let sol = blastlab::physics::fv::run_within(&problem, &limits)?;
                Ok(blastlab::compare::answers::fv_json(&material, &sol))
            }
            // the refinement ladder of `model fv --cells auto`, its answer with `refinement`
            blastlab::compare::FvCells::Auto(tol) => {
                let max = blastlab::compare::AUTO_MAX;
                let last = refine::last_rung(&problem, max);
                solver::admit_answer(&last, &limits)?;
                let r = refine::refine(&problem, tol, max, &limits, refine::distal_figures)?;
                let mut out = blastlab::compare::answers::fv_json(&material, &r.solution);
                out["refinement"] = serde_json::to_value(&r.doubling)?;
                Ok(out)
            }
        }
    })?;
    to_py(py, &answer, true)
}

/// The verification against closed forms and published tables (`blastlab verify --json`):
/// every case, the failures, the explained differences; `only` one group.
#[pyfunction]
#[pyo3(signature = (only=None))]
pub fn verify(py: Python<'_>, only: Option<String>) -> PyResult<Bound<'_, PyAny>> {
    if let Some(g) = &only {
        if !blastlab::verify::GROUPS.contains(&g.as_str()) {
            return Err(crate::bad(format!(
                "only {g:?}: expected one of {}",
                blastlab::verify::GROUPS.join(", ")
            )));
        }
    }
    let v = crate::interruptible(py, move || {
        let cases = blastlab::verify::run(only.as_deref());
        Ok(blastlab::verify::to_json(&cases))
    })?;
    to_py(py, &v, false)
}
