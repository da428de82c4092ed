//! `blastlab.reduce`, `blastlab.campaign`, `blastlab.calibrate`: the shot's figures, the
//! series' brackets, the rod's factor, as the command line computes them.

use crate::convert::to_py;
use crate::record::Record;
use blastlab::reduce::ShotReduction;
use blastlab::request::{Asked, CalibrationAsked, CampaignAsked, Spelling};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;

/// `cells` as `--cells` takes it: a number or `"auto[:TOL]"` (None: the comparison's
/// default, `auto`).
fn cells_text(cells: Option<&Bound<'_, PyAny>>) -> PyResult<Option<String>> {
    cells
        .map(|c| match c.extract::<usize>() {
            Ok(n) => Ok(n.to_string()),
            Err(_) => c
                .extract::<String>()
                .map_err(|_| crate::bad("cells: expected a number or \"auto[:TOL]\"")),
        })
        .transpose()
}

/// The keywords `reduce` and `campaign` share, as the resolver takes them (the traces kept:
/// a `Reduction` holds them).
#[allow(clippy::too_many_arguments)]
fn asked(
    factor: Option<f64>,
    calibration: Option<String>,
    calibration_dir: Option<PathBuf>,
    rods_dir: Option<PathBuf>,
    models: Vec<String>,
    sweep: bool,
    cells: Option<&Bound<'_, PyAny>>,
    window: String,
    uncertainty: String,
) -> PyResult<Asked> {
    Ok(Asked {
        factor,
        calibration,
        calibration_dir,
        rods_dir,
        models,
        sweep,
        cells: cells_text(cells)?,
        window,
        uncertainty,
        keep_traces: true,
        ..Asked::new(Spelling::Keywords)
    })
}

/// A shot reduced: the figures (attributes named as the keys of `to_dict()`, which equals
/// `blastlab reduce FILE --json`), the traces and the models' histories as numpy arrays
/// (`traces`), and the report's own figures inline in Jupyter.
#[pyclass(frozen, module = "blastlab", name = "Reduction")]
pub struct Reduction {
    pub r: ShotReduction,
    json: serde_json::Value,
}

impl Reduction {
    pub fn new(r: ShotReduction) -> PyResult<Self> {
        let json = serde_json::to_value(&r)
            .map_err(|e| crate::Error::new_err(format!("the reduction as JSON: {e}")))?;
        Ok(Reduction { r, json })
    }
}

/// A history of the reduction as a read-only array over it.
fn view<'py>(owner: &Bound<'py, PyAny>, x: &[f64]) -> PyResult<Bound<'py, PyAny>> {
    // SAFETY: `x` belongs to the frozen Reduction `owner`, which nothing mutates
    unsafe { crate::convert::readonly_view(owner, x) }
}

#[pymethods]
impl Reduction {
    /// The figures as `blastlab reduce FILE --json` gives them (plain dicts and lists).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.json, false)
    }

    /// A top-level figure of `to_dict()` (`shot_id`, `applied`, `transmitted`, `models`,
    /// `instruments`, `warnings`, ...).
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        crate::convert::figure(py, &self.json, name, "Reduction")
    }

    fn __dir__(&self) -> Vec<String> {
        crate::convert::figure_names(
            &self.json,
            &["to_dict", "traces", "instruments", "warnings"],
        )
    }

    /// The warnings, in words.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.r.warnings.clone()
    }

    /// Every checked channel's verdict, its evidence and the action taken (an empty list
    /// when the record's channels were not checked).
    #[getter]
    fn instruments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self.json.get("instruments") {
            Some(v) => to_py(py, v, false),
            None => Ok(PyList::empty(py).into_any()),
        }
    }

    /// The histories behind the figures on the record's samples, read-only float64 arrays:
    /// `t_s` (from the trigger), `applied_pa`, `transmitted_pa` (filtered, calibrated gauge
    /// mean), `raw_gauges_pa`, `applied_impulse_pa_s`, `transmitted_impulse_pa_s`, and the
    /// models' transmitted stress `rppl_pa` / `fv_pa` when they ran.
    #[getter]
    fn traces<'py>(this: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let py = this.py();
        let me = this.get();
        let d = PyDict::new(py);
        let owner = this.clone().into_any();
        if let Some(t) = &me.r.traces {
            for (k, x) in [
                ("t_s", &t.t_s),
                ("applied_pa", &t.applied_pa),
                ("transmitted_pa", &t.transmitted_pa),
                ("raw_gauges_pa", &t.raw_gauges_pa),
                ("applied_impulse_pa_s", &t.applied_impulse_pa_s),
                ("transmitted_impulse_pa_s", &t.transmitted_impulse_pa_s),
            ] {
                if !x.is_empty() {
                    d.set_item(k, view(&owner, x)?)?;
                }
            }
        }
        for (k, x) in [
            ("rppl_pa", &me.r.models.rppl_pa),
            ("fv_pa", &me.r.models.fv_pa),
        ] {
            if let Some(x) = x {
                d.set_item(k, view(&owner, x)?)?;
            }
        }
        Ok(d)
    }

    /// The shot's page of the HTML report (its figures as SVG and its tables), for Jupyter.
    fn _repr_html_(&self) -> String {
        blastlab::report::html::shot_page(&self.r, None)
    }

    /// The text `blastlab reduce` prints for this shot (`print(r)`).
    fn __str__(&self) -> String {
        blastlab::report::shot_text::text(&self.r)
    }

    fn __repr__(&self) -> String {
        let plateau = self
            .r
            .transmitted
            .as_ref()
            .and_then(|t| t.plateau_pa)
            .map_or(String::new(), |p| format!(", plateau {:.4} MPa", p / 1e6));
        let peak = self.r.applied.as_ref().map_or(String::new(), |a| {
            format!(", applied peak {:.4} MPa", a.peak_pa / 1e6)
        });
        format!(
            "<blastlab.Reduction {} ({}){peak}{plateau}, {} warning(s)>",
            self.r.shot_id,
            self.r.kind,
            self.r.warnings.len()
        )
    }
}

/// What `reduce` was given: a record made or read in Python, or a record file.
enum Given<'a> {
    Held(&'a Record),
    File(PathBuf),
}

/// Reduce a shot (a `Record`, or a record file in any layout) as `blastlab reduce` does.
#[pyfunction]
#[pyo3(signature = (record, *, factor=None, calibration=None, calibration_dir=None, rods_dir=None, models=vec!["rppl".to_string(), "fv".to_string()], sweep=true, window="calibration".to_string(), threat=None, cells=None, uncertainty="linear".to_string()))]
#[allow(clippy::too_many_arguments)]
pub fn reduce(
    py: Python<'_>,
    record: &Bound<'_, PyAny>,
    factor: Option<f64>,
    calibration: Option<String>,
    calibration_dir: Option<PathBuf>,
    rods_dir: Option<PathBuf>,
    models: Vec<String>,
    sweep: bool,
    window: String,
    threat: Option<String>,
    cells: Option<Bound<'_, PyAny>>,
    uncertainty: String,
) -> PyResult<Reduction> {
    // no x-t rows: stepping onto their times moves the finite volumes' figures (by ~1e-4),
    // and to_dict() is `reduce --json`'s answer, which keeps none
    let settings = asked(
        factor,
        calibration,
        calibration_dir,
        rods_dir,
        models,
        sweep,
        cells.as_ref(),
        window,
        uncertainty,
    )?
    .reduction()
    .map_err(|e| crate::py_err(e.into()))?;
    let held = record.downcast::<Record>().ok();
    let given = match &held {
        Some(h) => Given::Held(h.get()),
        None => Given::File(record.extract::<PathBuf>().map_err(|_| {
            crate::bad("record: expected a blastlab.Record or a path to a record file")
        })?),
    };
    let r = crate::interruptible(py, move || {
        let mut r = match &given {
            Given::Held(held) => match &held.path {
                Some(f) => blastlab::reduce::shot_file(f, Some(&held.rec), &settings)?,
                None => blastlab::reduce::shot(&held.rec, &settings)?,
            },
            Given::File(f) => blastlab::reduce::shot_file(f, None, &settings)?,
        };
        if let Some(spec) = &threat {
            blastlab::request::threat(&mut r, spec, Spelling::Keywords)?;
        }
        Ok(r)
    })?;
    Reduction::new(r)
}

/// A series reduced: `to_dict()` equals `blastlab campaign ... --json`; `shots` the shots'
/// reductions, `groups` the brackets of L_cr and the models' L_cr per material and blast.
#[pyclass(frozen, module = "blastlab", name = "Campaign")]
pub struct Campaign {
    json: serde_json::Value,
    html: String,
    shots: Vec<Py<Reduction>>,
}

#[pymethods]
impl Campaign {
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.json, false)
    }

    /// The shots' reductions, in input order.
    #[getter]
    fn shots<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, self.shots.iter().map(|s| s.clone_ref(py)))
    }

    /// Per material and blast: the shots, the brackets of L_cr and L_th, the models' L_cr.
    #[getter]
    fn groups<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.json["groups"], false)
    }

    /// The rods calibrated on the campaign's direct shots.
    #[getter]
    fn rods<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.json["rods"], false)
    }

    #[getter]
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.json["warnings"], false)
    }

    /// The campaign's page of the HTML report, for Jupyter.
    fn _repr_html_(&self) -> String {
        self.html.clone()
    }

    /// One row a shot (pandas' `json_normalize` of each shot's `to_dict()`: nested figures
    /// as `applied.peak_pa`, ...), indexed by shot id; needs pandas.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pd = py.import("pandas").map_err(|_| {
            pyo3::exceptions::PyImportError::new_err(
                "Campaign.to_pandas needs pandas: pip install pandas",
            )
        })?;
        let rows = to_py(py, &self.json["shots"], false)?;
        let kw = PyDict::new(py);
        kw.set_item("sep", ".")?;
        let df = pd.call_method("json_normalize", (rows,), Some(&kw))?;
        if self.shots.is_empty() {
            return Ok(df);
        }
        df.call_method1("set_index", ("shot_id",))
    }

    fn __len__(&self) -> usize {
        self.shots.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<blastlab.Campaign {} shots, {} groups>",
            self.shots.len(),
            self.json["groups"].as_array().map_or(0, |g| g.len())
        )
    }
}

/// Reduce a series as `blastlab campaign` does: a folder (its records found by their
/// content) or a list of record files.
#[pyfunction]
#[pyo3(signature = (inputs, *, factor=None, calibration=None, calibration_dir=None, rods_dir=None, models=vec!["rppl".to_string(), "fv".to_string()], sweep=true, window="calibration".to_string(), bisection=true, blast_tolerance=0.15, cells=None, uncertainty="linear".to_string(), fv_spread=None))]
#[allow(clippy::too_many_arguments)]
pub fn campaign(
    py: Python<'_>,
    inputs: &Bound<'_, PyAny>,
    factor: Option<f64>,
    calibration: Option<String>,
    calibration_dir: Option<PathBuf>,
    rods_dir: Option<PathBuf>,
    models: Vec<String>,
    sweep: bool,
    window: String,
    bisection: bool,
    blast_tolerance: f64,
    cells: Option<Bound<'_, PyAny>>,
    uncertainty: String,
    fv_spread: Option<usize>,
) -> PyResult<Campaign> {
    use blastlab::campaign::CampaignInput;
    let paths: Vec<PathBuf> = if let Ok(p) = inputs.extract::<PathBuf>() {
        vec![p]
    } else {
        inputs.extract::<Vec<PathBuf>>().map_err(|_| {
            crate::bad("inputs: expected a folder, a record file or a list of record files")
        })?
    };
    let settings = CampaignAsked {
        shots: asked(
            factor,
            calibration,
            calibration_dir,
            rods_dir,
            models,
            sweep,
            cells.as_ref(),
            window,
            uncertainty,
        )?,
        blast_tolerance,
        bisection,
        fv_spread,
        strict: false,
    }
    .campaign()
    .map_err(|e| crate::py_err(e.into()))?;
    let (report, html) = crate::interruptible(py, move || {
        let input = CampaignInput::from_paths(&paths)?;
        let report = blastlab::campaign::run(&input, &settings)?;
        let html = blastlab::report::html::campaign_page(&report);
        Ok((report, html))
    })?;
    let json = serde_json::to_value(&report)
        .map_err(|e| crate::Error::new_err(format!("the campaign as JSON: {e}")))?;
    let shots = report
        .shots
        .into_iter()
        .map(|s| Py::new(py, Reduction::new(s)?))
        .collect::<PyResult<Vec<_>>>()?;
    Ok(Campaign { json, html, shots })
}

/// Calibrate a rod on direct shots as `blastlab calibrate` does; the answer equals its
/// `--json` (with `saved`, the file written, when `save`).
#[pyfunction]
#[pyo3(signature = (files, *, rod, reference="P2".to_string(), window="auto".to_string(), save=false, date=None, calibration_dir=None, rods_dir=None))]
#[allow(clippy::too_many_arguments)]
pub fn calibrate<'py>(
    py: Python<'py>,
    files: Vec<PathBuf>,
    rod: String,
    reference: String,
    window: String,
    save: bool,
    date: Option<String>,
    calibration_dir: Option<PathBuf>,
    rods_dir: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    let asked = CalibrationAsked {
        reference,
        window,
        save,
        date,
        calibration_dir,
        rods_dir,
        ..CalibrationAsked::new(Spelling::Keywords, files, &rod)
    };
    let out = crate::interruptible(py, move || Ok(asked.run()?.json()))?;
    to_py(py, &out, false)
}
