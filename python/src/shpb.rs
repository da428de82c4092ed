//! `blastlab.shpb`: a split-Hopkinson bar shot reduced as `blastlab shpb` reduces it.

use crate::convert::to_py;
use crate::record::Record;
use blastlab::request::{BarAsked, BarJob, Spelling};
use blastlab::shpb::BarShot as Shot;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A bar shot reduced: `to_dict()` equals `blastlab shpb FILE --json`; its curve and waves
/// as read-only numpy arrays (`curve`); the fitted material's text (`material_toml`, None
/// when it cannot be had: `to_dict()["material_toml"]["none"]` says why); its page inline
/// in Jupyter.
#[pyclass(frozen, module = "blastlab", name = "BarShot")]
pub struct BarShot {
    s: Shot,
    json: serde_json::Value,
    material: Option<String>,
}

#[pymethods]
impl BarShot {
    /// The figures as `blastlab shpb FILE --json` gives them.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.json, false)
    }

    /// A top-level figure of `to_dict()` (`peak_stress_pa`, `balance`, `foam`, ...).
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        crate::convert::figure(py, &self.json, name, "BarShot")
    }

    fn __dir__(&self) -> Vec<String> {
        crate::convert::figure_names(&self.json, &["to_dict", "curve", "material_toml"])
    }

    /// The fitted law as a material file's text (for `--material PATH`), or None.
    #[getter]
    fn material_toml(&self) -> Option<String> {
        self.material.clone()
    }

    /// The curve and the face waves, read-only float64 arrays on one time grid: `t_s`,
    /// `strain`, `stress_pa`, `strain_rate_per_s`, `true_strain`, `true_stress_pa`,
    /// `incident`, `reflected`, `transmitted`.
    #[getter]
    fn curve<'py>(this: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let py = this.py();
        let s = &this.get().s;
        let d = PyDict::new(py);
        let owner = this.clone().into_any();
        for (k, x) in [
            ("t_s", &s.t_s),
            ("strain", &s.strain),
            ("stress_pa", &s.stress_pa),
            ("strain_rate_per_s", &s.strain_rate_per_s),
            ("true_strain", &s.true_strain),
            ("true_stress_pa", &s.true_stress_pa),
            ("incident", &s.waves.incident),
            ("reflected", &s.waves.reflected),
            ("transmitted", &s.waves.transmitted),
        ] {
            // SAFETY: `x` belongs to the frozen BarShot `owner`, which nothing mutates
            d.set_item(k, unsafe { crate::convert::readonly_view(&owner, x) }?)?;
        }
        Ok(d)
    }

    /// The shot's page (the waves, the balance, the curve and its fit), for Jupyter.
    fn _repr_html_(&self) -> String {
        blastlab::report::bar_page::bar_page(&self.s)
    }

    fn __repr__(&self) -> String {
        format!(
            "<blastlab.BarShot {} on {}: peak stress {:.4} MPa, peak strain {:.4}, {} warning(s)>",
            self.s.shot_id,
            self.s.bar,
            self.s.peak_stress_pa / 1e6,
            self.s.peak_strain,
            self.s.warnings.len()
        )
    }
}

/// Reduce a bar shot (a `Record`, or a record file in any layout) as `blastlab shpb` does.
/// `specimen` is (length, diameter) in metres (None: the record's `specimen.length_mm` and
/// `specimen.diameter_mm`); `align_bound` None (not aligned), "auto", seconds or a time
/// with its unit ("5us"); `density` in kg/m^3 (None: the record's) and `eps_d` for the
/// material file.
#[pyfunction]
#[pyo3(signature = (record, *, bar, specimen=None, incident=None, transmitted=None, mode="compression".to_string(), method="one-wave".to_string(), dispersion=None, align_bound=None, density=None, eps_d=None))]
#[allow(clippy::too_many_arguments)]
pub fn shpb(
    py: Python<'_>,
    record: &Bound<'_, PyAny>,
    bar: String,
    specimen: Option<(f64, f64)>,
    incident: Option<Vec<String>>,
    transmitted: Option<Vec<String>>,
    mode: String,
    method: String,
    dispersion: Option<String>,
    align_bound: Option<Bound<'_, PyAny>>,
    density: Option<f64>,
    eps_d: Option<f64>,
) -> PyResult<BarShot> {
    // the keywords as the resolver takes them: numbers in SI as their words
    let align_bound =
        match &align_bound {
            None => None,
            Some(a) => match a.extract::<String>() {
                Ok(t) => Some(t),
                Err(_) => match a.extract::<f64>() {
                    Ok(b) if a.extract::<bool>().is_err() => Some(b.to_string()),
                    _ => return Err(crate::bad(
                        "align_bound: expected None, \"auto\" or a time of 0 or more in seconds",
                    )),
                },
            },
        };
    let asked = BarAsked {
        specimen: specimen.map(|(l, d)| format!("{l}:{d}")),
        incident: incident.unwrap_or_default(),
        transmitted: transmitted.unwrap_or_default(),
        mode,
        method,
        dispersion,
        align_bound,
        density: density.map(|d| d.to_string()),
        eps_d,
        ..BarAsked::new(Spelling::Keywords, &bar)
    };
    let job = BarJob {
        asked,
        out: None,
        report: None,
    };
    let held = record.downcast::<Record>().ok();
    let (rec, source) = match &held {
        Some(h) => {
            let r = h.get();
            (
                Some(r.rec.clone()),
                r.path
                    .as_ref()
                    .map_or_else(|| "record".to_string(), |p| p.display().to_string()),
            )
        }
        None => {
            let p = record.extract::<PathBuf>().map_err(|_| {
                crate::bad("record: expected a blastlab.Record or a path to a record file")
            })?;
            (None, p.display().to_string())
        }
    };
    let (s, json, material) = crate::detached(py, move || {
        let done = match rec {
            Some(r) => job.run_record(&r, &source)?,
            None => job.run_file(std::path::Path::new(&source))?,
        };
        let json = done.json()?;
        Ok((done.shot, json, done.material.ok()))
    })?;
    Ok(BarShot { s, json, material })
}
