//! JSON answers as Python objects, and quantities from Python arguments.

use numpy::{Element, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use serde_json::Value;

/// `x` as a read-only numpy array over the memory it is in (nothing copied), `owner` its
/// base, which keeps that memory alive.
///
/// # Safety
/// `x` must be memory `owner` holds and nothing mutates while `owner` lives: a field of a
/// frozen pyclass. The array is made read-only, so numpy cannot write to memory Rust
/// shares.
pub unsafe fn readonly_view<'py, T: Element>(
    owner: &Bound<'py, PyAny>,
    x: &[T],
) -> PyResult<Bound<'py, PyAny>> {
    let v = numpy::ndarray::ArrayView1::from(x);
    // SAFETY: the caller's contract (above)
    let arr = unsafe { PyArray1::<T>::borrow_from_array(&v, owner.clone()) };
    let kw = PyDict::new(owner.py());
    kw.set_item("write", false)?;
    arr.call_method("setflags", (), Some(&kw))?;
    Ok(arr.into_any())
}

/// A number list as f64s, when every element is a number (and there is at least one).
fn numbers(a: &[Value]) -> Option<Vec<f64>> {
    if a.is_empty() {
        return None;
    }
    a.iter().map(Value::as_f64).collect()
}

/// `v` as Python: objects as dicts (in order), arrays as lists, numbers as int or float as
/// `json.loads` would give them. With `arrays`, a list of numbers becomes a float64 numpy
/// array and a list of equal-length number lists a 2-D one (the models' histories and
/// fields).
pub fn to_py<'py>(py: Python<'py>, v: &Value, arrays: bool) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) => {
            if arrays {
                if let Some(x) = numbers(a) {
                    return Ok(PyArray1::from_vec(py, x).into_any());
                }
                let rows: Option<Vec<Vec<f64>>> = a
                    .iter()
                    .map(|r| r.as_array().and_then(|r| numbers(r)))
                    .collect();
                if let Some(rows) = rows {
                    if !rows.is_empty() && rows.iter().all(|r| r.len() == rows[0].len()) {
                        if let Ok(m) = numpy::PyArray2::from_vec2(py, &rows) {
                            return Ok(m.into_any());
                        }
                    }
                }
            }
            let list = PyList::empty(py);
            for x in a {
                list.append(to_py(py, x, arrays)?)?;
            }
            list.into_any()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_py(py, x, arrays)?)?;
            }
            d.into_any()
        }
    })
}

/// A quantity argument as the resolver takes it (`blastlab::request::Given`): a text with
/// its unit (`"100mm"`) as it is, a number (SI) as its words; anything else refused naming
/// the keyword and its SI `unit`.
pub fn word(v: &Bound<'_, PyAny>, name: &str, unit: &str) -> PyResult<String> {
    if let Ok(s) = v.extract::<String>() {
        return Ok(s);
    }
    v.extract::<f64>().map(|x| x.to_string()).map_err(|_| {
        crate::bad(format!(
            "{name}: expected a number in {unit} or a text with its unit"
        ))
    })
}

/// A top-level figure of a result's JSON as a Python attribute (`class` names the result in
/// the error), for the result classes' `__getattr__`.
pub fn figure<'py>(
    py: Python<'py>,
    json: &serde_json::Value,
    name: &str,
    class: &str,
) -> PyResult<Bound<'py, PyAny>> {
    match json.get(name) {
        Some(v) => to_py(py, v, false),
        None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
            "{class} has no figure {name:?} (see to_dict().keys())"
        ))),
    }
}

/// The names a result class shows to `dir()`: its JSON's top-level keys and `extra`.
pub fn figure_names(json: &serde_json::Value, extra: &[&str]) -> Vec<String> {
    let mut names: Vec<String> = json
        .as_object()
        .map(|o| o.keys().cloned().collect())
        .unwrap_or_default();
    names.extend(extra.iter().map(|s| s.to_string()));
    names.sort();
    names.dedup();
    names
}
