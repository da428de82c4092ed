//! `blastlab.study`: a design study's plan, its runs made here or handed to a Dask cluster
//! (python/blastlab/study.py), the answer assembled in Rust so that it is the same bytes
//! wherever the runs were made.

use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::sync::Mutex;

/// A study in progress (`blastlab::study::Plan`): the runs of each round as bytes
/// (`tasks`), their answers back (`feed`), the answer once `tasks` hands out nothing.
#[pyclass(module = "blastlab._blastlab")]
pub struct StudyPlan {
    plan: Mutex<blastlab::study::Plan>,
}

impl StudyPlan {
    fn with<T>(&self, f: impl FnOnce(&mut blastlab::study::Plan) -> T) -> PyResult<T> {
        let mut p = self
            .plan
            .lock()
            .map_err(|_| crate::Error::new_err("the study's plan was left broken by a panic"))?;
        Ok(f(&mut p))
    }
}

#[pymethods]
impl StudyPlan {
    /// The plan of the study file `path`, its runs kept in `cache` (a folder; None keeps none).
    #[new]
    #[pyo3(signature = (path, cache=None))]
    fn new(
        py: Python<'_>,
        path: std::path::PathBuf,
        cache: Option<std::path::PathBuf>,
    ) -> PyResult<Self> {
        let plan = crate::detached(py, || {
            let s = blastlab::study::spec::read(&path)?;
            Ok(blastlab::study::Plan::new(s, cache.as_deref())?)
        })?;
        Ok(StudyPlan {
            plan: Mutex::new(plan),
        })
    }

    /// The next round's runs not kept in the cache, each as bytes for `study_run`; an
    /// empty list when the study is done.
    fn tasks<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyBytes>>> {
        let tasks = self.with(|p| p.tasks())?;
        Ok(tasks.iter().map(|t| PyBytes::new(py, t)).collect())
    }

    /// The answers (`study_run`'s bytes) of the tasks `tasks` handed out, in its order.
    fn feed(&self, py: Python<'_>, answers: Vec<Vec<u8>>) -> PyResult<()> {
        self.with(|p| py.detach(|| p.feed(answers)))?
            .map_err(|e| crate::py_err(e.into()))
    }

    /// Make the remaining runs here, on every core.
    fn run_here(&self, py: Python<'_>) -> PyResult<()> {
        self.with(|p| {
            crate::interruptible(py, || {
                blastlab::study::run_here(p)?;
                Ok(())
            })
        })?
    }

    /// The answer as JSON (the command's `--json`).
    fn answer_json(&self) -> PyResult<String> {
        self.with(|p| serde_json::to_string_pretty(&p.answer()).unwrap_or_default())
    }

    /// The answer as the text the command prints.
    fn text(&self) -> PyResult<String> {
        self.with(|p| blastlab::study::text(&p.answer()))
    }

    /// Write study.json, study.txt, runs.csv and the charts into the folder `out`.
    fn write(&self, py: Python<'_>, out: std::path::PathBuf) -> PyResult<String> {
        self.with(|p| {
            crate::detached(py, || {
                let a = p.answer();
                Ok(blastlab::study::write(p, &a, &out)?
                    .to_string_lossy()
                    .into_owned())
            })
        })?
    }

    /// Runs made and fed back, and runs taken from the cache.
    #[getter]
    fn made(&self) -> PyResult<usize> {
        self.with(|p| p.made)
    }
    #[getter]
    fn kept(&self) -> PyResult<usize> {
        self.with(|p| p.kept)
    }
}

/// Make one study run from its task's bytes (`StudyPlan.tasks`), without the interpreter
/// lock: its answers as bytes. What a Dask worker calls.
#[pyfunction]
pub fn study_run<'py>(py: Python<'py>, task: Vec<u8>) -> PyResult<Bound<'py, PyBytes>> {
    let out = crate::detached(py, || Ok(blastlab::study::run_task(&task)?))?;
    Ok(PyBytes::new(py, &out))
}
