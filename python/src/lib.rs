//! `blastlab._blastlab`: the library's records, reduction, campaign, calibration and models
//! for Python (the package `blastlab`, python/blastlab/, wraps it).
//!
//! Rules this module keeps:
//! - every call that reads, reduces or runs a model releases the interpreter lock
//!   (`Python::detach`), so Python threads run them in parallel;
//! - the long ones (reduce, campaign, the finite volumes) run on a worker thread while the
//!   calling thread watches for Ctrl-C, which sets the run's stop flag
//!   (`blastlab::physics::work::Limits::stop`) and raises `KeyboardInterrupt`;
//! - errors split as the command line's exit code does (`blastlab::error::Failure`): bad
//!   input is `blastlab.BadInput` (a `ValueError`) with the message the command prints, the
//!   rest `blastlab.Error` (a `RuntimeError`); a panic becomes `blastlab.Error`, never a
//!   `PanicException`.

mod convert;
mod models;
mod record;
mod reduce;
mod shpb;
mod study;

/// The library's allocator for the extension's own memory (`blastlab::huge_pages`): the
/// records and traces it makes advised for huge pages, placed where the interpreter's malloc
/// puts them, whose settings stay as they are.
#[global_allocator]
static ALLOCATOR: blastlab::huge_pages::Allocator = blastlab::huge_pages::Allocator::advising();

use pyo3::prelude::*;

pyo3::create_exception!(
    blastlab,
    BadInput,
    pyo3::exceptions::PyValueError,
    "Bad input: a record, its metadata or an argument (the command line's exit code 2)."
);
pyo3::create_exception!(
    blastlab,
    Error,
    pyo3::exceptions::PyRuntimeError,
    "A failure on sound input (a model that cannot go on, a disk that will not take a file)."
);

/// A library error as a Python exception, split as the command line splits its exit code.
pub(crate) fn py_err(e: blastlab::error::Failure) -> PyErr {
    let msg = e.message();
    // a run stopped by Ctrl-C is Python's own interrupt
    let interrupted = e.chain().any(|c| {
        matches!(
            c.downcast_ref::<blastlab::physics::fv::FvError>(),
            Some(blastlab::physics::fv::FvError::Interrupted(_))
        )
    });
    if interrupted {
        return pyo3::exceptions::PyKeyboardInterrupt::new_err(msg);
    }
    if e.is_bad_input() {
        BadInput::new_err(msg)
    } else {
        Error::new_err(msg)
    }
}

/// Bad input with a message.
pub(crate) fn bad(msg: impl Into<String>) -> PyErr {
    BadInput::new_err(msg.into())
}

/// A panic as `blastlab.Error` (never a `PanicException`).
fn internal(p: Box<dyn std::any::Any + Send>) -> PyErr {
    let text = p
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "unknown".into());
    Error::new_err(format!("internal error (a bug: please report it): {text}"))
}

/// `f` without the interpreter lock, a panic turned into `blastlab.Error`.
pub(crate) fn detached<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> blastlab::error::Result<T> + Send,
) -> PyResult<T> {
    let out = py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)));
    match out {
        Ok(r) => r.map_err(py_err),
        Err(p) => Err(internal(p)),
    }
}

/// `f` on a worker thread without the interpreter lock while this thread checks for Ctrl-C
/// every 50 ms; on one, the runs in progress are asked to stop
/// (`blastlab::physics::work::interrupt`: the finite volumes check between steps) and
/// `KeyboardInterrupt` is raised once `f` has ended.
pub(crate) fn interruptible<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> blastlab::error::Result<T> + Send,
) -> PyResult<T> {
    type Answer<T> = std::thread::Result<blastlab::error::Result<T>>;
    let (out, interrupted): (Answer<T>, Option<PyErr>) = py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = std::sync::mpsc::channel();
            s.spawn(move || {
                let _ = tx.send(std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)));
            });
            let mut interrupted: Option<(PyErr, blastlab::physics::work::InterruptGuard)> = None;
            loop {
                match rx.recv_timeout(std::time::Duration::from_millis(50)) {
                    Ok(r) => return (r, interrupted.map(|(e, _guard)| e)),
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                        if interrupted.is_none() {
                            if let Err(e) = Python::attach(|py| py.check_signals()) {
                                interrupted = Some((e, blastlab::physics::work::interrupt()));
                            }
                        }
                    }
                    Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                        let gone: Box<dyn std::any::Any + Send> =
                            Box::new("the worker ended without an answer".to_string());
                        return (Err(gone), interrupted.map(|(e, _guard)| e));
                    }
                }
            }
        })
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    match out {
        Ok(r) => r.map_err(py_err),
        Err(p) => Err(internal(p)),
    }
}

#[pymodule]
fn _blastlab(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("BadInput", py.get_type::<BadInput>())?;
    m.add("Error", py.get_type::<Error>())?;
    m.add("__version__", blastlab::VERSION)?;
    m.add_class::<record::Record>()?;
    m.add_class::<reduce::Reduction>()?;
    m.add_class::<reduce::Campaign>()?;
    m.add_class::<shpb::BarShot>()?;
    m.add_function(wrap_pyfunction!(shpb::shpb, m)?)?;
    m.add_function(wrap_pyfunction!(record::read, m)?)?;
    m.add_function(wrap_pyfunction!(reduce::reduce, m)?)?;
    m.add_function(wrap_pyfunction!(reduce::campaign, m)?)?;
    m.add_function(wrap_pyfunction!(reduce::calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(models::rppl, m)?)?;
    m.add_function(wrap_pyfunction!(models::fv, m)?)?;
    m.add_function(wrap_pyfunction!(models::verify, m)?)?;
    m.add_class::<study::StudyPlan>()?;
    m.add_function(wrap_pyfunction!(study::study_run, m)?)?;
    Ok(())
}
