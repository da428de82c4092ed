//! Spreadsheet workbooks a lab keeps its shots in (`.xlsx` and `.xlsm` from Excel or
//! openpyxl/pandas, `.ods` from LibreOffice, `.xls`/`.xlsb`), read by the `calamine` crate
//! and recognised by their bytes (a ZIP holding a workbook, or an OLE file), never by the
//! extension.
//!
//! The first sheet holding data rows is read (the others named in a note): its cells become
//! rows of text (numbers in their shortest exact form, text quoted) that the export reader
//! takes as it takes a CSV ([`super::foreign`]: names and units in the header or rows of
//! their own, a head of `key;value` lines, the time column, the units), so a sheet and the
//! CSV it was saved from give the same record.

use super::error::{RecordError, Result};
use super::foreign::{self, ImportHints, ImportReport};
use super::model::Record;
use calamine::{Data, Reader};
use std::path::Path;

/// The ZIP signature of `.xlsx`/`.ods` and the OLE signature of `.xls`.
pub const ZIP_MAGIC: &[u8; 4] = b"PK\x03\x04";
pub const OLE_MAGIC: &[u8; 8] = b"\xD0\xCF\x11\xE0\xA1\xB1\x1A\xE1";

/// Is `head` (a file's first bytes) a workbook: a ZIP whose first entries name a workbook
/// part (`xl/`, `[Content_Types].xml`, an ODF spreadsheet's mimetype), or an OLE file?
pub fn sniff(head: &[u8]) -> bool {
    if head.starts_with(OLE_MAGIC) {
        return true;
    }
    head.starts_with(ZIP_MAGIC)
        && [
            b"[Content_Types].xml".as_slice(),
            b"xl/",
            b"application/vnd.oasis.opendocument.spreadsheet",
        ]
        .iter()
        .any(|m| memchr::memmem::find(head, m).is_some())
}

/// One cell as text for the export reader: a number in its shortest exact form, text
/// quoted (a tab or a quote inside kept), nothing for an empty cell.
fn cell_text(c: &Data) -> String {
    match c {
        Data::Int(i) => i.to_string(),
        Data::Float(x) => format!("{x:?}"),
        Data::Bool(b) => b.to_string(),
        Data::String(s) | Data::DateTimeIso(s) | Data::DurationIso(s) => {
            format!("\"{}\"", s.replace('"', "\"\""))
        }
        Data::DateTime(d) => format!("{}", d.as_f64()),
        Data::Error(e) => format!("\"#{e:?}\""),
        Data::Empty => String::new(),
    }
}

/// Read the workbook `path` (module doc).
pub fn read(path: &Path, hints: &ImportHints) -> Result<(Record, ImportReport)> {
    let bytes = std::fs::read(path).map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let unreadable = |e: String| {
        RecordError::invalid(
            path,
            "workbook",
            format!("{e}; export the sheet as CSV (File > Save As > CSV) and read that"),
        )
    };
    let mut book = calamine::open_workbook_auto_from_rs(std::io::Cursor::new(bytes))
        .map_err(|e| unreadable(format!("the workbook does not open ({e})")))?;
    let names = book.sheet_names();
    let mut notes = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let range = book
            .worksheet_range(name)
            .map_err(|e| unreadable(format!("sheet {name:?} does not read ({e})")))?;
        let numeric_rows = range
            .rows()
            .filter(|r| r.iter().any(|c| matches!(c, Data::Float(_) | Data::Int(_))))
            .count();
        if numeric_rows < 2 {
            continue;
        }
        let mut text = String::new();
        for row in range.rows() {
            let cells: Vec<String> = row.iter().map(cell_text).collect();
            text += &cells.join("\t");
            text.push('\n');
        }
        notes.push(format!("sheet {name:?} of the workbook read"));
        let others: Vec<&String> = names
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != k)
            .map(|(_, n)| n)
            .collect();
        if !others.is_empty() {
            notes.push(format!("other sheets not read: {others:?}"));
        }
        return foreign::read_table(path, text.into_bytes(), "workbook", notes, hints);
    }
    Err(unreadable(format!(
        "no sheet of {names:?} holds rows of numbers"
    )))
}
