//! `blastlab.models.rppl`, `blastlab.models.fv`, `blastlab.verify`: the models one at a time
//! and the verification against closed forms, as the command line gives them.

use crate::convert::{to_py, word};
use blastlab::request::{FvAsked, RpplAsked, Spelling};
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
    let w = |v: &Option<Bound<'py, PyAny>>, name: &str, unit: &str| {
        v.as_ref().map(|v| word(v, name, unit)).transpose()
    };
    let asked = RpplAsked {
        material,
        rho: w(&rho, "rho", "kg/m^3")?,
        sigma0: w(&sigma0, "sigma0", "Pa")?,
        eps_d: w(&eps_d, "eps_d", "")?,
        length: w(&length, "length", "m")?,
        ..RpplAsked::new(Spelling::Keywords, &load)
    };
    let answer = crate::detached(py, || Ok(asked.run()?.json()))?;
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
/// steps. The keywords are checked as the command checks its flags
/// (`blastlab::request::FvAsked`).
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
    let w = |v: &Option<Bound<'py, PyAny>>, name: &str, unit: &str| {
        v.as_ref().map(|v| word(v, name, unit)).transpose()
    };
    // "none" or math.inf: the seed's foam, which carries any tension
    let unlimited = |v: &Bound<'py, PyAny>| {
        v.extract::<String>().is_ok_and(|t| t == "none")
            || v.extract::<f64>().is_ok_and(|x| x == f64::INFINITY)
    };
    // a number of cells or "auto[:TOL]", as `model fv --cells` (a bool is no number here)
    let cells = {
        use pyo3::types::PyBool;
        match cells.extract::<usize>() {
            Ok(n) if !cells.is_instance_of::<PyBool>() => n.to_string(),
            _ => cells
                .extract::<String>()
                .map_err(|_| crate::bad("cells: expected a number or \"auto[:TOL]\""))?,
        }
    };
    let asked = FvAsked {
        load,
        impactor: match &impactor {
            Some((m, v)) => Some(format!(
                "{}:{}",
                word(m, "impactor mass per area", "kg/m^2")?,
                word(v, "impactor speed", "m/s")?
            )),
            None => None,
        },
        cfl,
        scheme,
        limiter,
        boundary,
        initial_stress: w(&initial_stress, "initial_stress", "Pa")?,
        t_end: word(&t_end, "t_end", "s")?,
        profiles: profiles
            .iter()
            .map(|t| word(t, "profile time", "s"))
            .collect::<PyResult<_>>()?,
        xt,
        tensile_strength: match &tensile_strength {
            Some(t) if unlimited(t) => Some("none".into()),
            t => w(t, "tensile_strength", "Pa")?,
        },
        bond: w(&bond, "bond", "Pa")?,
        crushed_strain: w(&crushed_strain, "crushed_strain", "")?,
        limits: blastlab::physics::work::Limits {
            max_cell_updates: max_work,
            max_bytes: max_memory,
        },
        // the dict's numbers are admitted with the run (issue 49: 9999 profiles of 3000
        // cells passed the check on the run alone, and the interpreter grew to 18 GB)
        answer: true,
        ..FvAsked::new(
            Spelling::Keywords,
            &material,
            &word(&length, "length", "m")?,
            &cells,
        )
    };
    let answer = crate::interruptible(py, move || Ok(asked.job()?.run()?.json()?))?;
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
