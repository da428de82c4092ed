//! `import FILE... OUT` as a whole: another program's exports (or any records) read with the
//! edits' hints, one shot's several files joined, the edits applied, the provenance stamped
//! and the record written; [`Imported`]'s `Display` the text `blastlab import` prints.

use super::edit::{EditError, Edits};
use super::{read_record_with, ImportReport, Layout, Record, RecordError};
use crate::io::OutputError;
use std::path::{Path, PathBuf};

/// Why an import cannot be made: the output refused, an edit, or a record's own error.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The output is the input, a folder, or no path a file system takes.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// An edit that cannot be made as given.
    #[error(transparent)]
    Edit(#[from] EditError),
    /// A record that cannot be read, joined or written.
    #[error(transparent)]
    Record(#[from] RecordError),
}

impl crate::error::Blame for ImportError {
    fn is_bad_input(&self) -> bool {
        match self {
            ImportError::Output(e) => e.is_bad_input(),
            ImportError::Edit(e) => e.is_bad_input(),
            ImportError::Record(e) => e.is_bad_input(),
        }
    }
}

/// What an import wrote: the record, where from and how it was read.
#[derive(Debug)]
pub struct Imported {
    /// The record written.
    pub record: Record,
    /// The files read, in the order given.
    pub inputs: Vec<PathBuf>,
    /// The file written.
    pub output: PathBuf,
    /// The first input's layout.
    pub layout: Layout,
    /// What the reader of a foreign export found (its delimiter, rate, trigger, notes).
    pub report: Option<ImportReport>,
    /// What joining several files of one shot noted.
    pub join_notes: Vec<String>,
}

/// Import `inputs` into `output` with the edits as given (`--rename`, `--set`,
/// `--resample`: [`Edits::parse`]): the output's layout and its path checked first (an input
/// is never written over), then the edits, each input read with their hints, several joined
/// into one record, the edits applied, the provenance of the first input stamped.
pub fn import(
    inputs: &[PathBuf],
    output: &Path,
    renames: &[String],
    sets: &[String],
    resample: Option<&str>,
) -> Result<Imported, ImportError> {
    Layout::for_output(output)?;
    for input in inputs {
        crate::io::refuse_overwrite(input, output)?;
    }
    let edits = Edits::parse(renames, sets, resample)?;
    let mut parts = Vec::new();
    let mut first = None;
    for input in inputs {
        let l = read_record_with(input, &edits.hints)?;
        first.get_or_insert((l.layout, l.import));
        parts.push((input.to_path_buf(), l.record));
    }
    let Some((layout, report)) = first else {
        return Err(RecordError::Request {
            path: output.to_path_buf(),
            problem: "import: expected FILE... OUT".into(),
        }
        .into());
    };
    let (mut record, join_notes) = if parts.len() == 1 {
        (parts.remove(0).1, Vec::new())
    } else {
        super::join::join(parts)?
    };
    let input = &inputs[0];
    edits.apply(&mut record, input)?;
    super::stamp_derived(
        &mut record,
        input,
        "import",
        crate::provenance::PendingSha256::start(input),
    )?;
    super::write_record(&record, output)?;
    Ok(Imported {
        record,
        inputs: inputs.to_vec(),
        output: output.to_path_buf(),
        layout,
        report,
        join_notes,
    })
}

impl Imported {
    /// `--json`: the inputs, their layout, the output, the channels and samples, and what
    /// the reader found.
    pub fn json(&self) -> Result<serde_json::Value, serde_json::Error> {
        let r = &self.record;
        let mut v = serde_json::json!({
            "input": self.inputs[0], "inputs": self.inputs, "input_layout": self.layout.as_str(),
            "output": self.output, "join_notes": self.join_notes, "n_channels": r.channels.len(), "n_samples": r.n_samples(),
            "channels": r.channels.iter().map(|c| c.name.clone()).collect::<Vec<_>>(),
        });
        if let Some(rep) = &self.report {
            v["import"] = serde_json::to_value(rep)?;
        }
        Ok(v)
    }
}

impl std::fmt::Display for Imported {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(rep) = &self.report {
            writeln!(
                f,
                "detected: delimiter {:?}, decimal mark {:?}, data from line {}, {} Hz ({}), trigger at sample {} ({})",
                rep.delimiter,
                rep.decimal_mark,
                rep.data_start_line,
                rep.sample_rate_hz,
                rep.sample_rate_source,
                rep.trigger_sample,
                rep.trigger_source
            )?;
            for n in &rep.notes {
                writeln!(f, "note: {n}")?;
            }
        }
        for n in &self.join_notes {
            writeln!(f, "note: {n}")?;
        }
        let r = &self.record;
        writeln!(
            f,
            "wrote {} ({} channels: {}; {} samples)",
            self.output.display(),
            r.channels.len(),
            r.channels
                .iter()
                .map(|c| c.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            r.n_samples()
        )
    }
}
