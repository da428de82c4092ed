//! MATLAB `.mat` files (level 5: MATLAB's `save -v7` and older, scipy's `savemat`), read by
//! the `matfile` crate and recognised by their 128-byte text header; a `-v7.3` file is HDF5
//! and is refused with what to do.
//!
//! The record: every numeric vector at the top level of one length is a channel, named by
//! its variable (made safe) in the file's order; a vector named `t`, `time` or `Time` is the
//! time axis (seconds), and scalars name the rate (`fs`, `Fs`, `sample_rate_hz`,
//! `samplerate`), the interval (`dt`) and the trigger (`trigger_sample`). The vectors are
//! handed to the export reader as columns ([`super::foreign`]: numbers in their shortest
//! exact form), which finds the rate and the trigger from them as from a text export.
//! Structs, cells and text are not read (a note says which were passed over); channels are
//! volts unless `--set channel.NAME.unit=` says otherwise.

use super::error::{RecordError, Result};
use super::foreign::{self, ImportHints, ImportReport};
use super::model::Record;
use std::path::Path;

/// The text a level-5 MAT file's header starts with.
pub const MAGIC: &[u8] = b"MATLAB 5.0 MAT-file";
/// A `-v7.3` file's header (its HDF5 user block).
pub const MAGIC_73: &[u8] = b"MATLAB 7.3 MAT-file";

/// A numeric variable's values as f64, column-major.
fn values(a: &matfile::Array) -> Option<Vec<f64>> {
    use matfile::NumericData as N;
    Some(match a.data() {
        N::Double { real, .. } => real.clone(),
        N::Single { real, .. } => real.iter().map(|&x| x as f64).collect(),
        N::Int8 { real, .. } => real.iter().map(|&x| x as f64).collect(),
        N::UInt8 { real, .. } => real.iter().map(|&x| x as f64).collect(),
        N::Int16 { real, .. } => real.iter().map(|&x| x as f64).collect(),
        N::UInt16 { real, .. } => real.iter().map(|&x| x as f64).collect(),
        N::Int32 { real, .. } => real.iter().map(|&x| x as f64).collect(),
        N::UInt32 { real, .. } => real.iter().map(|&x| x as f64).collect(),
        N::Int64 { real, .. } => real.iter().map(|&x| x as f64).collect(),
        N::UInt64 { real, .. } => real.iter().map(|&x| x as f64).collect(),
    })
}

/// Read the MAT file `path` (module doc).
pub fn read(path: &Path, hints: &ImportHints) -> Result<(Record, ImportReport)> {
    let bytes = std::fs::read(path).map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if bytes.starts_with(MAGIC_73) {
        return Err(RecordError::invalid(
            path,
            "header",
            "a MATLAB -v7.3 file (HDF5 inside): save it again with `save(FILE, ..., '-v7')` or scipy.io.savemat, or export the channels as CSV",
        ));
    }
    let mat = matfile::MatFile::parse(std::io::Cursor::new(&bytes)).map_err(|e| {
        RecordError::invalid(
            path,
            "MAT file",
            format!("not a readable level-5 MAT file ({e})"),
        )
    })?;
    let mut head = Vec::new();
    let mut time: Option<Vec<f64>> = None;
    let mut cols: Vec<(String, Vec<f64>)> = Vec::new();
    let mut notes = Vec::new();
    for a in mat.arrays() {
        let Some(v) = values(a) else { continue };
        let n: usize = a.size().iter().product();
        let is_vector = a.size().iter().filter(|&&d| d > 1).count() == 1;
        match (a.name(), n) {
            ("fs" | "Fs" | "FS" | "sample_rate_hz" | "samplerate" | "SampleRate", 1) => {
                head.push(format!("Samplerate\t{:?} Hz", v[0]))
            }
            ("dt" | "Dt" | "sample_interval", 1) => head.push(format!("dt\t{:?}", v[0])),
            ("trigger_sample" | "TriggerSample", 1) => {
                head.push(format!("TriggerSample\t{}", v[0]))
            }
            ("t" | "time" | "Time" | "t_s", _) if is_vector => time = Some(v),
            (name, _) if is_vector => cols.push((name.to_string(), v)),
            (name, _) => notes.push(format!(
                "variable {name:?} ({:?}) is not a vector: passed over",
                a.size()
            )),
        }
    }
    let Some(n) = cols.first().map(|c| c.1.len()) else {
        return Err(RecordError::invalid(
            path,
            "MAT file",
            "no numeric vector at its top level (structs, cells and text are not read): save the channels as variables, e.g. scipy.io.savemat(FILE, {\"t\": t, \"P1\": p1})",
        ));
    };
    let (kept, other): (Vec<_>, Vec<_>) = cols.into_iter().partition(|c| c.1.len() == n);
    for (name, v) in &other {
        notes.push(format!(
            "variable {name:?} has {} values where {} has {n}: passed over",
            v.len(),
            kept[0].0
        ));
    }
    if let Some(t) = &time {
        if t.len() != n {
            return Err(RecordError::invalid(
                path,
                "variable time",
                format!("{} values where the channels have {n}", t.len()),
            ));
        }
    }
    let mut text = String::new();
    for h in &head {
        text += h;
        text.push('\n');
    }
    let mut names: Vec<String> = kept.iter().map(|c| c.0.clone()).collect();
    if time.is_some() {
        names.insert(0, "Time".into());
    }
    // the names row commented out, as numpy's savetxt writes it: a names row however few
    // the columns (two columns of names are otherwise a `key;value` line)
    text += "# ";
    text += &names.join("\t");
    text.push('\n');
    if time.is_some() {
        text += "s\t";
        text += &vec![""; kept.len()].join("\t");
        text.push('\n');
    }
    for k in 0..n {
        let mut row: Vec<String> = Vec::with_capacity(names.len());
        if let Some(t) = &time {
            row.push(format!("{:?}", t[k]));
        }
        row.extend(kept.iter().map(|c| format!("{:?}", c.1[k])));
        text += &row.join("\t");
        text.push('\n');
    }
    foreign::read_table(path, text.into_bytes(), "mat-v5", notes, hints)
}
