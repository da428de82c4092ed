//! `blastlab.read` and `blastlab.Record`: a shot record, its channels as numpy views of the
//! samples the reader filled (not copied).

use blastlab::record::model::{Channel, MetaValue};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::PathBuf;

/// One shot: metadata and channels (RECORDS.md). Made by `blastlab.read(path)`, or from a
/// metadata dict, a dict of channel arrays (volts; names by the lab's convention: P1, P2,
/// SG1..SG4) and optionally each channel's attributes (`{"P1": {"sensitivity_pa_per_v":
/// 4e5}}`).
#[pyclass(frozen, module = "blastlab", name = "Record")]
pub struct Record {
    pub rec: blastlab::record::model::Record,
    /// The file it was read from.
    pub path: Option<PathBuf>,
    pub layout: Option<&'static str>,
}

pub fn meta_to_py<'py>(py: Python<'py>, v: &MetaValue) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        MetaValue::Text(s) => PyString::new(py, s).into_any(),
        MetaValue::Int(i) => i.into_pyobject(py)?.into_any(),
        MetaValue::Float(f) => f.into_pyobject(py)?.into_any(),
    })
}

fn meta_from_py(key: &str, v: &Bound<'_, PyAny>) -> PyResult<MetaValue> {
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(crate::bad(format!(
            "meta {key}: a bool is not a record value; give a number or a text"
        )));
    }
    if let Ok(i) = v.extract::<i64>() {
        return Ok(MetaValue::Int(i));
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(MetaValue::Float(f));
    }
    if let Ok(s) = v.extract::<String>() {
        return Ok(MetaValue::Text(s));
    }
    Err(crate::bad(format!(
        "meta {key}: expected an int, a float or a str (got {})",
        v.get_type().name()?
    )))
}

/// A channel attribute by its name in the layouts (RECORDS.md): kind, unit,
/// sensitivity_pa_per_v, anything else kept as it is.
fn set_attr(c: &mut Channel, key: &str, v: MetaValue) -> PyResult<()> {
    use blastlab::record::model::ChannelKind;
    match key {
        "kind" => {
            c.kind = ChannelKind::parse(&v.to_string()).ok_or_else(|| {
                crate::bad(format!(
                    "channel {}: kind {v} is not one of pressure, strain, other",
                    c.name
                ))
            })?
        }
        "unit" => c.unit = v.to_string(),
        "sensitivity_pa_per_v" => {
            c.sensitivity_pa_per_v = Some(
                v.as_f64()
                    .filter(|s| *s != 0.0 && s.is_finite())
                    .ok_or_else(|| {
                        crate::bad(format!(
                            "channel {}: sensitivity_pa_per_v {v} is not a non-zero number",
                            c.name
                        ))
                    })?,
            )
        }
        _ => c.extra.set(key, v),
    }
    Ok(())
}

impl Record {
    fn view<'py>(this: &Bound<'py, Self>, samples: &[f32]) -> PyResult<Bound<'py, PyAny>> {
        // SAFETY: the samples belong to the frozen Record, which nothing mutates
        unsafe { crate::convert::readonly_view(this.as_any(), samples) }
    }
}

#[pymethods]
impl Record {
    #[new]
    #[pyo3(signature = (meta, channels, attrs=None))]
    fn new(
        meta: &Bound<'_, PyAny>,
        channels: &Bound<'_, PyAny>,
        attrs: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        // a wrong type is bad input, naming the argument (as every function's, blastlab._guard)
        fn dict<'py>(arg: &str, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
            v.downcast::<PyDict>().cloned().map_err(|_| {
                crate::bad(format!(
                    "blastlab.Record: argument '{arg}': expected a dict, not {}",
                    v.get_type()
                        .name()
                        .map_or_else(|_| "another type".to_string(), |n| n.to_string())
                ))
            })
        }
        let meta = &dict("meta", meta)?;
        let channels = &dict("channels", channels)?;
        let attrs = match attrs {
            Some(a) if !a.is_none() => Some(dict("attrs", a)?),
            _ => None,
        };
        let attrs = attrs.as_ref();
        let mut rec = blastlab::record::model::Record::default();
        for (k, v) in meta.iter() {
            let key: String = k
                .extract()
                .map_err(|_| crate::bad("meta: the keys must be str"))?;
            let value = meta_from_py(&key, &v)?;
            rec.meta.set(key, value);
        }
        let np = channels.py().import("numpy")?;
        for (k, v) in channels.iter() {
            let name: String = k
                .extract()
                .map_err(|_| crate::bad("channels: the names must be str"))?;
            let kw = PyDict::new(channels.py());
            kw.set_item("dtype", "float32")?;
            let arr = np
                .call_method("ascontiguousarray", (v,), Some(&kw))
                .map_err(|e| crate::bad(format!("channel {name}: not an array of numbers: {e}")))?;
            let arr: PyReadonlyArray1<f32> = arr
                .extract()
                .map_err(|_| crate::bad(format!("channel {name}: expected a 1-D array")))?;
            let samples = arr.as_slice()?.to_vec();
            let mut c = Channel::new(name.clone(), samples);
            if let Some(a) = attrs.and_then(|a| a.get_item(&name).ok().flatten()) {
                let a = a.downcast::<PyDict>().map_err(|_| {
                    crate::bad(format!("attrs[{name:?}]: expected a dict of attributes"))
                })?;
                for (k, v) in a.iter() {
                    let key: String = k.extract().map_err(|_| {
                        crate::bad(format!("attrs[{name:?}]: the keys must be str"))
                    })?;
                    set_attr(&mut c, &key, meta_from_py(&key, &v)?)?;
                }
            }
            rec.channels.push(c);
        }
        if let Some(a) = attrs {
            for k in a.keys() {
                let k: String = k
                    .extract()
                    .map_err(|_| crate::bad("attrs: the keys must be channel names (str)"))?;
                if rec.channel(&k).is_none() {
                    return Err(crate::bad(format!("attrs: no channel {k:?}")));
                }
            }
        }
        rec.validate(std::path::Path::new("<Record>"))
            .map_err(|e| crate::py_err(e.into()))?;
        Ok(Record {
            rec,
            path: None,
            layout: None,
        })
    }

    /// The metadata, typed (int, float or str), in the record's order.
    #[getter]
    fn meta<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.rec.meta.iter() {
            d.set_item(k, meta_to_py(py, v)?)?;
        }
        Ok(d)
    }

    /// Each channel's samples (volts) as a read-only float32 numpy array over the memory the
    /// reader filled: nothing is copied. `np.array(rec.channels["P1"])` gives a copy to edit.
    #[getter]
    fn channels<'py>(this: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(this.py());
        let me = this.get();
        for c in &me.rec.channels {
            d.set_item(&c.name, Record::view(this, &c.samples)?)?;
        }
        Ok(d)
    }

    /// Each channel's attributes (kind, unit, sensitivity_pa_per_v, and the rest).
    #[getter]
    fn channel_attrs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for c in &self.rec.channels {
            let a = PyDict::new(py);
            for (k, v) in c.attrs() {
                a.set_item(k, meta_to_py(py, &v)?)?;
            }
            d.set_item(&c.name, a)?;
        }
        Ok(d)
    }

    /// The samples' times from the trigger, s (float64).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let (n, fs, trig) = (
            self.rec.n_samples(),
            self.rec.sample_rate_hz(),
            self.rec.trigger_sample() as f64,
        );
        PyArray1::from_vec(py, (0..n).map(|i| (i as f64 - trig) / fs).collect())
    }

    #[getter]
    fn sample_rate_hz(&self) -> f64 {
        self.rec.sample_rate_hz()
    }

    #[getter]
    fn shot_id(&self) -> String {
        self.rec.shot_id()
    }

    #[getter]
    fn kind(&self) -> String {
        self.rec.kind()
    }

    #[getter]
    fn n_samples(&self) -> usize {
        self.rec.n_samples()
    }

    /// The file it was read from (None for a record made in Python).
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.path.clone()
    }

    /// The layout it was read from (csv, hdf5, mcap, ...).
    #[getter]
    fn layout(&self) -> Option<&'static str> {
        self.layout
    }

    /// Write the record to `path` in the layout its extension names (.csv, .h5, .mcap), as
    /// `blastlab convert` does; nothing is left half-written on an error.
    fn write(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        crate::detached(py, || {
            blastlab::record::write_record(&self.rec, &path)?;
            Ok(())
        })
    }

    /// The channels as a pandas DataFrame indexed by time from the trigger (`t_s`); needs
    /// pandas.
    fn to_pandas<'py>(this: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = this.py();
        let pd = py.import("pandas").map_err(|_| {
            pyo3::exceptions::PyImportError::new_err(
                "Record.to_pandas needs pandas: pip install pandas",
            )
        })?;
        let me = this.get();
        let index = pd.call_method1("Index", (me.t(py),))?;
        index.setattr("name", "t_s")?;
        let kw = PyDict::new(py);
        kw.set_item("index", index)?;
        kw.set_item("copy", false)?;
        pd.call_method("DataFrame", (Record::channels(this)?,), Some(&kw))
    }

    fn __len__(&self) -> usize {
        self.rec.n_samples()
    }

    fn __repr__(&self) -> String {
        let names: Vec<&str> = self.rec.channels.iter().map(|c| c.name.as_str()).collect();
        format!(
            "<blastlab.Record {} ({}), {} channels [{}], {} samples at {} Hz{}>",
            self.rec.shot_id(),
            self.rec.kind(),
            names.len(),
            names.join(", "),
            self.rec.n_samples(),
            self.rec.sample_rate_hz(),
            self.path
                .as_ref()
                .map_or(String::new(), |p| format!(", from {}", p.display()))
        )
    }
}

/// Read a shot record in any layout the command line reads (CSV, HDF5, MCAP, the DAQ
/// exports it recognises), without the interpreter lock.
#[pyfunction]
pub fn read(py: Python<'_>, path: PathBuf) -> PyResult<Record> {
    let loaded = crate::detached(py, || Ok(blastlab::record::read_record(&path)?))?;
    Ok(Record {
        rec: loaded.record,
        path: Some(path),
        layout: Some(loaded.layout.as_str()),
    })
}
