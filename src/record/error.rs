//! Errors of the record layer. Every variant names the file and the place in it.

use std::path::PathBuf;
use thiserror::Error;

/// What went wrong reading, checking or writing a shot record.
#[derive(Debug, Error)]
pub enum RecordError {
    /// The file could not be opened or read (missing, permissions, I/O failure).
    #[error("{path}: cannot read: {source}")]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The output could not be written (directory missing, disk full, permissions): the
    /// cause is the file system's or the HDF5 library's error when there is one, else what
    /// the writer found.
    #[error("{path}: cannot write: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: WriteCause,
    },
    /// The content matches none of the layouts read (CSV, HDF5, MCAP, text exports, TDMS,
    /// MAT, workbooks).
    #[error("{path}: not a shot record: {found}; expected a blastlab CSV, HDF5 or MCAP record, a text export of a DAQ program, scope or spreadsheet, NI TDMS, a MATLAB .mat (level 5) or an .xlsx/.ods/.xls workbook (another program's binary file: export it as CSV)")]
    UnknownLayout { path: PathBuf, found: String },
    /// The output's extension does not name a layout.
    #[error("{path}: cannot tell the layout to write from the extension {ext:?}; expected .csv, .h5 (or .hdf5) or .mcap")]
    UnknownExtension { path: PathBuf, ext: String },
    /// A cell or line of a CSV or text export is not what the layout requires.
    #[error("{path}: line {line}, column {column}: expected {expected}, found {found:?}")]
    Csv {
        path: PathBuf,
        line: u64,
        column: String,
        expected: String,
        found: String,
    },
    /// Something in an HDF5 file is not what the contract requires: the cause is the HDF5
    /// library's error when there is one, else what the reader found.
    #[error("{path}: HDF5 {object}: {source}")]
    Hdf5 {
        path: PathBuf,
        object: String,
        #[source]
        source: crate::error::Cause,
    },
    /// Something in an MCAP file is not what the contract requires, or the file is corrupt.
    #[error("{path}: MCAP {place}: {problem}")]
    Mcap {
        path: PathBuf,
        place: String,
        problem: String,
    },
    /// A chunk of an MCAP file does not decode.
    #[error("{path}: MCAP {place}: {source}")]
    McapChunk {
        path: PathBuf,
        place: String,
        source: ChunkError,
    },
    /// The record parsed but breaks the model: a required key missing, channels of unequal
    /// length, duplicate names, a sample that is NaN or infinite, a bad metadata value.
    #[error("{path}: {place}: {problem}")]
    Invalid {
        path: PathBuf,
        place: String,
        problem: String,
    },
    /// A name in the record that would not make a safe file or folder name (the shot id names
    /// the outputs' folders, files and links: [`crate::names`]).
    #[error("{path}: {place}: {source}")]
    Name {
        path: PathBuf,
        place: String,
        #[source]
        source: crate::names::BadName,
    },
    /// A request about the record cannot be honoured (a rename of an absent channel, a
    /// `--set` without `=`, writing over the input).
    #[error("{path}: {problem}")]
    Request { path: PathBuf, problem: String },
}

impl RecordError {
    pub(crate) fn invalid(
        path: impl Into<PathBuf>,
        place: impl Into<String>,
        problem: impl Into<String>,
    ) -> Self {
        RecordError::Invalid {
            path: path.into(),
            place: place.into(),
            problem: problem.into(),
        }
    }
}

impl crate::error::Blame for RecordError {
    /// True when the error is the user's input (exit code 2), false for failures of the
    /// machine (a write that failed: exit code 1).
    fn is_bad_input(&self) -> bool {
        !matches!(self, RecordError::Write { .. })
    }
}

/// Why a chunk of an MCAP file cannot be decoded (the file is corrupt, or written with a
/// compression this reader does not take).
#[derive(Debug, thiserror::Error)]
pub enum ChunkError {
    #[error("{codec} chunk does not decompress: {source}")]
    Decompress {
        codec: &'static str,
        source: std::io::Error,
    },
    #[error("chunk compression {0:?} is not supported; expected zstd, lz4 or none")]
    Compression(String),
    #[error("chunk decompresses to {got} bytes, its header says {header}")]
    Size { got: usize, header: usize },
    #[error("chunk CRC {crc:08x} does not match the stored {stored:08x}: the chunk is corrupt")]
    Crc { crc: u32, stored: u32 },
    /// The records inside do not tile the chunk.
    #[error("{0}")]
    Layout(&'static str),
    #[error("record in chunk does not parse: {0}")]
    Record(#[source] mcap::McapError),
}

crate::error::always_bad_input!(ChunkError);

pub type Result<T> = std::result::Result<T, RecordError>;

/// Why a write failed: the lower error itself (an `io::Error`, an HDF5 error), or the
/// writer's own words when there is none (`"text".into()`): the crate's
/// [`crate::error::Cause`].
pub type WriteCause = crate::error::Cause;

#[cfg(test)]
mod tests {
    use super::*;

    /// A write that fails keeps the file system's error as its source (a caller can ask its
    /// kind), and says it in its message.
    #[test]
    fn a_failed_write_keeps_its_cause() {
        let record = crate::record::synthetic::lab_like_record("S1", 1000, 1);
        let path = std::path::Path::new("/nonexistent-folder/x.csv");
        let e = crate::record::write_record(&record, path).unwrap_err();
        assert!(matches!(e, RecordError::Write { .. }));
        assert!(e
            .to_string()
            .starts_with("/nonexistent-folder/x.csv: cannot write: "));
        let cause = std::error::Error::source(&e).expect("a source");
        assert!(
            cause.to_string().contains("No such file or directory"),
            "{cause}"
        );
    }
}
