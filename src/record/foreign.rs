//! Import of other programs' text exports (oscilloscope and DAQ software): semicolon, tab,
//! comma or space delimiters, decimal points or commas, a localised header block
//! (`Samplerate;1250000 Hz`, `TriggerSample;-4340`, `Kanal;A1 (0.A1);...`), a units row.
//!
//! Nothing is guessed silently: what was detected (delimiter, decimal mark, where the data
//! start, the sample rate and where it came from, the trigger, each column's label and unit)
//! is returned in an [`ImportReport`] that `blastlab info` prints. Where two sources disagree
//! (the header's sample rate and the time column's spacing), the import stops with both.
//!
//! Conventions taken for such exports:
//! - the trigger sample is the index of time 0 counted from the first data row (so
//!   `TriggerSample;-4340` means the trigger came 4340 samples before the first row, whose
//!   time is then +4340/fs);
//! - a column is time if its unit is a time unit or its label is `Time`/`Zeit`/`t`;
//! - a channel's name is its label up to the first space or parenthesis (`A1 (0.A1)` -> `A1`),
//!   the full label kept as the channel attribute `label`;
//! - samples in mV or uV are scaled to volts; other units are kept as they are, with a note.

use super::csv_body::{self, BodyError, Rows};
use super::error::{RecordError, Result};
use super::model::{Channel, Meta, MetaValue, Record};
use super::text::{Brief, Shortest};
use super::timebase::{rate_value, trigger_from_first_time, TimeColumn};
use crate::units::{parse_quantity, FREQUENCY, TIME};
use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

/// What the importer found in a foreign export.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ImportReport {
    pub delimiter: String,
    pub decimal_mark: String,
    /// 1-based line of the first data row.
    pub data_start_line: u64,
    pub n_rows: usize,
    pub sample_rate_hz: f64,
    pub sample_rate_source: String,
    pub trigger_sample: i64,
    pub trigger_source: String,
    pub time_column: Option<String>,
    pub columns: Vec<ImportColumn>,
    /// Key/value pairs of the header block, as found.
    pub header: Vec<(String, String)>,
    pub notes: Vec<String>,
}

/// One imported channel column.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ImportColumn {
    pub column: usize,
    pub label: String,
    pub name: String,
    pub unit: String,
    /// Factor applied to reach the stored unit (1e-3 for mV -> V).
    pub scale: f64,
}

/// Values the user supplies that take precedence over what the file says.
#[derive(Debug, Clone, Default)]
pub struct ImportHints {
    pub sample_rate_hz: Option<f64>,
    pub trigger_sample: Option<i64>,
}

const HEAD_LIMIT: usize = 10_000;
const DATA_RUN: usize = 20;

fn norm_key(k: &str) -> String {
    k.chars()
        .filter(|c| c.is_alphanumeric())
        .flat_map(char::to_lowercase)
        .collect()
}

const RATE_KEYS: &[&str] = &[
    "samplerate",
    "samplingrate",
    "samplingfrequency",
    "samplefrequency",
    "abtastrate",
    "abtastfrequenz",
    "fs",
    "rate",
];
const INTERVAL_KEYS: &[&str] = &[
    "sampleinterval",
    "samplinginterval",
    "abtastintervall",
    "dt",
    "xincrement",
];
const TRIGGER_KEYS: &[&str] = &[
    "triggersample",
    "triggerpoint",
    "triggerindex",
    "triggerpunkt",
];
const TIME_LABELS: &[&str] = &["time", "zeit", "t", "ts", "temps", "tiempo"];
const NAME_ROW_LABELS: &[&str] = &[
    "channel",
    "kanal",
    "name",
    "channelname",
    "kanalname",
    "canal",
];

fn split_line(line: &str, delim: char) -> Vec<&str> {
    let mut f: Vec<&str> = if delim == ' ' {
        line.split_whitespace().collect()
    } else {
        line.split(delim).map(str::trim).collect()
    };
    while f.len() > 1 && f.last().is_some_and(|s| s.is_empty()) {
        f.pop();
    }
    f
}

/// A field written with a decimal point or, with `decimal_comma`, a decimal comma, as the
/// finite `T` it spells (f32 samples rounded once, from the decimal text), by the rows' own
/// number parser ([`csv_body::field_f32`]).
fn parse_num<T: Num>(s: &str, decimal_comma: bool) -> Option<T> {
    parse_field(s.trim().as_bytes(), decimal_comma)
}

/// [`parse_num`] on a field's bytes (already trimmed).
#[inline]
fn parse_field<T: Num>(f: &[u8], decimal_comma: bool) -> Option<T> {
    if decimal_comma && f.contains(&b',') {
        let mut b = [0u8; 64];
        let b = b.get_mut(..f.len())?;
        for (d, &c) in b.iter_mut().zip(f) {
            *d = if c == b',' { b'.' } else { c };
        }
        T::field(b)
    } else {
        T::field(f)
    }
}

/// The two sample types a field is parsed into.
trait Num: Copy {
    fn field(f: &[u8]) -> Option<Self>;
}

impl Num for f32 {
    fn field(f: &[u8]) -> Option<f32> {
        csv_body::field_f32(f)
    }
}

impl Num for f64 {
    fn field(f: &[u8]) -> Option<f64> {
        csv_body::field_f64(f)
    }
}

/// The fields of one data row, as [`split_line`] cuts them, into `out` (no allocation).
fn split_fields<'a>(line: &'a [u8], delim: u8, out: &mut Vec<&'a [u8]>) {
    out.clear();
    if delim == b' ' {
        out.extend(
            line.split(u8::is_ascii_whitespace)
                .filter(|f| !f.is_empty()),
        );
        if out.is_empty() {
            out.push(&line[..0]);
        }
    } else {
        let mut start = 0;
        for k in memchr::memchr_iter(delim, line) {
            out.push(line[start..k].trim_ascii());
            start = k + 1;
        }
        out.push(line[start..].trim_ascii());
    }
    while out.len() > 1 && out.last().is_some_and(|f| f.is_empty()) {
        out.pop();
    }
}

/// How the data rows are read: their delimiter and decimal mark, the time column and the
/// channel columns.
struct RowGrammar<'a> {
    delim: u8,
    decimal_comma: bool,
    ncols: usize,
    time: Option<(usize, f64)>,
    columns: &'a [ImportColumn],
}

/// One piece of complete data lines (the [`csv_body::parse_lines`] contract): times scaled to
/// seconds, samples to the stored unit; an error names the piece's line (1-based) and the
/// row's field (0-based).
fn parse_rows(text: &[u8], g: &RowGrammar) -> std::result::Result<(Rows, u64), (u64, BodyError)> {
    let mut rows = Rows::for_piece(text, g.columns.len(), g.time.is_some());
    let mut fields: Vec<&[u8]> = Vec::with_capacity(g.ncols + 1);
    let mut n_rows = 0usize;
    let mut line_no = 0u64;
    for line in csv_body::lines(text) {
        line_no += 1;
        if line.trim_ascii().is_empty() {
            rows.blanks_before.push(n_rows);
            continue;
        }
        split_fields(line, g.delim, &mut fields);
        if fields.len() != g.ncols {
            return Err((
                line_no,
                BodyError::Fields {
                    line: 0,
                    found: fields.len(),
                },
            ));
        }
        let bad = |field: usize, text: &[u8]| {
            (
                line_no,
                BodyError::Number {
                    line: 0,
                    field,
                    text: String::from_utf8_lossy(text).into_owned(),
                },
            )
        };
        if let Some((tc, ts)) = g.time {
            let t: f64 =
                parse_field(fields[tc], g.decimal_comma).ok_or_else(|| bad(tc, fields[tc]))?;
            rows.times.push(t * ts);
        }
        for (col, c) in rows.columns.iter_mut().zip(g.columns) {
            let text = fields[c.column - 1];
            let v = if c.scale == 1.0 {
                parse_field::<f32>(text, g.decimal_comma)
            } else {
                parse_field::<f64>(text, g.decimal_comma).map(|v| (v * c.scale) as f32)
            };
            col.push(
                v.filter(|v| v.is_finite())
                    .ok_or_else(|| bad(c.column - 1, text))?,
            );
        }
        n_rows += 1;
    }
    Ok((rows, line_no))
}

/// Is this label a time axis? (`Time`, `Zeit`, `t`, `t_s`, `Time (s)`, ...)
fn is_time_label(label: &str) -> bool {
    let k = norm_key(label);
    TIME_LABELS.contains(&k.as_str()) || k.starts_with("time") || k.starts_with("zeit")
}

fn is_numeric_row(fields: &[&str], decimal_comma: bool) -> bool {
    !fields.is_empty()
        && fields
            .iter()
            .all(|f| parse_num::<f64>(f, decimal_comma).is_some())
}

/// Does this look like text (no NUL bytes, mostly printable)?
pub fn sniff(head: &[u8]) -> bool {
    !head.is_empty() && !head.contains(&0) && {
        let text = String::from_utf8_lossy(head);
        text.lines().any(|l| !l.trim().is_empty())
    }
}

fn volts_scale(unit: &str) -> Option<f64> {
    match unit {
        "V" | "v" | "Volt" | "volt" => Some(1.0),
        "mV" => Some(1e-3),
        "uV" | "µV" | "μV" => Some(1e-6),
        "kV" => Some(1e3),
        _ => None,
    }
}

fn is_unit_token(s: &str) -> bool {
    volts_scale(s).is_some()
        || parse_quantity(&format!("1{s}"), TIME).is_ok() && !s.is_empty()
        || matches!(
            s,
            "Pa" | "kPa"
                | "MPa"
                | "bar"
                | "mbar"
                | "psi"
                | "%"
                | "A"
                | "mA"
                | "g"
                | "N"
                | "kN"
                | "m"
                | "mm"
                | "-"
        )
}

/// Where an import's errors are: the file.
struct At<'a>(&'a Path);

impl At<'_> {
    fn csv(&self, line: u64, column: String, expected: String, found: String) -> RecordError {
        RecordError::Csv {
            path: self.0.to_path_buf(),
            line,
            column,
            expected,
            found,
        }
    }
    fn io(&self, source: std::io::Error) -> RecordError {
        RecordError::Read {
            path: self.0.to_path_buf(),
            source,
        }
    }
}

/// Read a foreign export: its head (the lines before the data), the dialect, the header
/// block, the columns, the data rows, the sample rate and trigger, the record.
pub fn read(path: &Path, hints: &ImportHints) -> Result<(Record, ImportReport)> {
    let at = At(path);
    let file = File::open(path).map_err(|e| at.io(e))?;
    let mut reader = BufReader::with_capacity(1 << 18, file);
    let head = read_head(&mut reader, &at)?;
    let d = dialect(&head, &at)?;
    let h = header_block(&head, &d);
    let mut cols = columns(&h, &d, &at)?;
    let (rows, times) = data_rows(path, &head, reader, &d, &cols, &at)?;
    let tb = timebase(&h, &d, cols.time, &times, hints, &mut cols.notes, &at)?;
    Ok(build(path, &d, &h, cols, rows, tb))
}

/// One line of the head, without its end and a byte-order mark; None at the end.
fn read_line(reader: &mut BufReader<File>, buf: &mut Vec<u8>, at: &At) -> Result<Option<String>> {
    buf.clear();
    let n = reader.read_until(b'\n', buf).map_err(|e| at.io(e))?;
    if n == 0 {
        return Ok(None);
    }
    let s = String::from_utf8_lossy(buf);
    Ok(Some(
        s.trim_start_matches('\u{feff}')
            .trim_end_matches(['\n', '\r'])
            .to_string(),
    ))
}

/// Step 1: the head: lines until a run of numeric-looking rows (or the end).
fn read_head(reader: &mut BufReader<File>, at: &At) -> Result<Vec<String>> {
    let mut buf = Vec::new();
    let mut head: Vec<String> = Vec::new();
    while head.len() < HEAD_LIMIT {
        match read_line(reader, &mut buf, at)? {
            Some(l) => head.push(l),
            None => break,
        }
        let tail_numeric = head.len() >= DATA_RUN
            && head[head.len() - DATA_RUN..].iter().all(|l| {
                l.bytes()
                    .next()
                    .is_some_and(|b| b.is_ascii_digit() || b == b'-' || b == b'+' || b == b'.')
            });
        if tail_numeric {
            break;
        }
    }
    Ok(head)
}

/// How the export is written: its delimiter and decimal mark, its columns, where its data
/// start (0-based lines of the head: after the header block, and the first data row).
struct Dialect {
    delim: char,
    decimal_comma: bool,
    ncols: usize,
    data_start: usize,
    first_data: usize,
}

/// Step 2-4: the dialect, from the last lines of the head.
fn dialect(head: &[String], at: &At) -> Result<Dialect> {
    let candidates: Vec<&String> = head.iter().filter(|l| !l.trim().is_empty()).collect();
    let probe: Vec<&String> = candidates
        .iter()
        .rev()
        .take(DATA_RUN)
        .rev()
        .copied()
        .collect();
    if probe.is_empty() {
        return Err(at.csv(
            1,
            "1".into(),
            "a text export with data rows".into(),
            "an empty file".into(),
        ));
    }
    // 2. Delimiter: the first candidate that splits the last lines into equal counts > 1.
    let delim = [';', '\t', ',', ' ']
        .into_iter()
        .find(|&d| {
            let counts: Vec<usize> = probe.iter().map(|l| split_line(l, d).len()).collect();
            counts[0] > 1 && counts.iter().all(|&c| c == counts[0])
        })
        .ok_or_else(|| {
            at.csv(
                1,
                "-".into(),
                "rows split by ';', tab, ',' or spaces into equal numbers of fields".into(),
                probe[0].chars().take(80).collect(),
            )
        })?;
    // 3. Decimal mark: the one under which more of the last lines are rows of numbers.
    let count_ok = |dc: bool| {
        probe
            .iter()
            .filter(|l| is_numeric_row(&split_line(l, delim), dc))
            .count()
    };
    let (with_point, with_comma) = (
        count_ok(false),
        if delim != ',' { count_ok(true) } else { 0 },
    );
    let decimal_comma = with_comma > with_point;
    if with_point.max(with_comma) * 2 < probe.len() {
        let line = head
            .iter()
            .position(|l| l == probe[0])
            .map_or(1, |i| i as u64 + 1);
        return Err(at.csv(
            line,
            "-".into(),
            "data rows of numbers (decimal point or comma)".into(),
            probe[0].chars().take(80).collect(),
        ));
    }
    let ncols = split_line(probe[probe.len() - 1], delim).len();
    // 4. Where the data start: after the last line of the head that is not a data row. A
    // data row has the data's field count and at least half its cells numbers, so a damaged
    // cell in the first rows is reported as a cell (step 8), not taken for header text.
    let is_data_row = |l: &str| {
        let f = split_line(l, delim);
        f.len() == ncols
            && 2 * f
                .iter()
                .filter(|c| parse_num::<f64>(c, decimal_comma).is_some())
                .count()
                >= f.len()
    };
    let last_text = head
        .iter()
        .rposition(|l| !l.trim().is_empty() && !is_data_row(l));
    let data_start = last_text.map_or(0, |i| i + 1);
    let first_data = head[data_start..]
        .iter()
        .position(|l| !l.trim().is_empty())
        .map(|i| i + data_start);
    let Some(first_data) = first_data else {
        return Err(at.csv(
            head.len() as u64 + 1,
            "1".into(),
            "data rows after the header block".into(),
            "end of file".into(),
        ));
    };
    Ok(Dialect {
        delim,
        decimal_comma,
        ncols,
        data_start,
        first_data,
    })
}

/// The header block: key/value pairs (with their 1-based lines) and table rows with a cell
/// per column (with the rows holding the units and the channel names, when found).
struct Header {
    pairs: Vec<(String, String)>,
    pair_lines: Vec<u64>,
    table: Vec<(usize, Vec<String>)>,
    units_row: Option<usize>,
    names_row: Option<usize>,
}

impl Header {
    fn cell(&self, row: Option<usize>, j: usize) -> String {
        row.and_then(|r| self.table.get(r))
            .map(|(_, r)| r[j].clone())
            .unwrap_or_default()
    }
    fn value(&self, keys: &[&str]) -> Option<(usize, &(String, String))> {
        self.pairs
            .iter()
            .enumerate()
            .find(|(_, (k, _))| keys.contains(&norm_key(k).as_str()))
    }
}

/// Step 5: the header block: key/value lines and table rows with a cell per column.
fn header_block(head: &[String], d: &Dialect) -> Header {
    let (delim, ncols) = (d.delim, d.ncols);
    let mut pairs: Vec<(String, String)> = Vec::new();
    let mut pair_lines: Vec<u64> = Vec::new();
    let mut table: Vec<(usize, Vec<String>)> = Vec::new();
    for (i, l) in head[..d.data_start].iter().enumerate() {
        let f = split_line(l, delim);
        if f.len() >= ncols && ncols > 2 {
            table.push((i, f.iter().map(|s| s.to_string()).collect()));
        } else if f.len() >= 2 && !f[0].is_empty() {
            pair_lines.push(i as u64 + 1);
            pairs.push((
                f[0].to_string(),
                f[1..].join(&delim.to_string()).trim().to_string(),
            ));
        } else if f.len() == 1 && !f[0].is_empty() {
            if let Some((k, v)) = f[0].split_once([':', '=']) {
                pair_lines.push(i as u64 + 1);
                pairs.push((k.trim().to_string(), v.trim().to_string()));
            }
        }
    }
    let units_row = table
        .iter()
        .position(|(_, r)| r[..ncols].iter().all(|c| c.is_empty() || is_unit_token(c)));
    let names_row = table
        .iter()
        .position(|(_, r)| NAME_ROW_LABELS.contains(&norm_key(&r[0]).as_str()))
        .or_else(|| (0..table.len()).find(|&i| Some(i) != units_row));
    Header {
        pairs,
        pair_lines,
        table,
        units_row,
        names_row,
    }
}

/// The time column (0-based, with its unit's factor to seconds) and the channel columns.
struct Columns {
    time: Option<(usize, f64)>,
    columns: Vec<ImportColumn>,
    notes: Vec<String>,
}

/// Step 6-7: the time column and the channel columns.
fn columns(h: &Header, d: &Dialect, at: &At) -> Result<Columns> {
    let ncols = d.ncols;
    // 6. Time column.
    let time_col = (0..ncols).find(|&j| {
        let unit = h.cell(h.units_row, j);
        let is_time_unit = !unit.is_empty() && parse_quantity(&format!("1{unit}"), TIME).is_ok();
        is_time_unit || h.table.iter().any(|(_, r)| is_time_label(&r[j]))
    });
    let time_scale = time_col.map(|j| {
        let unit = h.cell(h.units_row, j);
        if unit.is_empty() {
            1.0
        } else {
            parse_quantity(&format!("1{unit}"), TIME).unwrap_or(1.0)
        }
    });
    // 7. Channel columns.
    let mut notes = Vec::new();
    let mut columns: Vec<ImportColumn> = Vec::new();
    for j in (0..ncols).filter(|&j| Some(j) != time_col) {
        let label = h.cell(h.names_row, j);
        let short: String = label
            .split([' ', '(', '\t'])
            .next()
            .unwrap_or("")
            .trim()
            .to_string();
        let mut name = if short.is_empty() {
            format!("CH{}", j + 1)
        } else {
            short
        };
        if columns.iter().any(|c| c.name == name) {
            name = if label.is_empty() {
                format!("CH{}", j + 1)
            } else {
                label.clone()
            };
        }
        let unit_text = h.cell(h.units_row, j);
        let (unit, scale) = match volts_scale(&unit_text) {
            Some(s) => ("V".to_string(), s),
            None if unit_text.is_empty() => {
                notes.push(format!(
                    "column {} ({name}) has no unit; taken as volts",
                    j + 1
                ));
                ("V".to_string(), 1.0)
            }
            None => {
                notes.push(format!(
                    "column {} ({name}) is in {unit_text:?}, not volts; kept in its unit",
                    j + 1
                ));
                (unit_text.clone(), 1.0)
            }
        };
        columns.push(ImportColumn {
            column: j + 1,
            label,
            name,
            unit,
            scale,
        });
    }
    if columns.is_empty() {
        return Err(at.csv(
            d.first_data as u64 + 1,
            "-".into(),
            "at least one channel column besides time".into(),
            format!("{ncols} column(s)"),
        ));
    }
    Ok(Columns {
        time: time_col.zip(time_scale),
        columns,
        notes,
    })
}

/// Step 8: the data rows, on every core: the head's data lines first, then the rest of the
/// file; the time column's steps checked at each row's line.
fn data_rows(
    path: &Path,
    head: &[String],
    reader: BufReader<File>,
    d: &Dialect,
    cols: &Columns,
    at: &At,
) -> Result<(Rows, TimeColumn)> {
    let (ncols, first_data) = (d.ncols, d.first_data as u64);
    let grammar = RowGrammar {
        delim: d.delim as u8,
        decimal_comma: d.decimal_comma,
        ncols,
        time: cols.time,
        columns: &cols.columns,
    };
    let mut first_lines = head[d.first_data..].join("\n").into_bytes();
    first_lines.push(b'\n');
    let body_bytes = std::fs::metadata(path).map_or(0, |m| m.len());
    let rows = csv_body::parse_lines(
        std::io::Cursor::new(first_lines).chain(reader),
        cols.columns.len(),
        grammar.time.is_some(),
        body_bytes,
        |piece| parse_rows(piece, &grammar),
    )
    .map_err(|e| match e {
        BodyError::Io(source) => at.io(source),
        BodyError::Fields { line, found } => at.csv(
            first_data + line,
            "-".into(),
            format!("{ncols} fields as in the first data row"),
            format!("{found} fields"),
        ),
        BodyError::Number { line, field, text } => {
            let (column, expected) = match cols.columns.iter().find(|c| c.column == field + 1) {
                Some(c) => (format!("{} ({})", c.column, c.name), "a finite number"),
                None => (format!("{} (time)", field + 1), "a time"),
            };
            at.csv(first_data + line, column, expected.into(), text)
        }
        BodyError::Quoted => at.csv(
            first_data + 1,
            "-".into(),
            "unquoted fields".into(),
            "a quote".into(),
        ),
    })?;
    let mut times = TimeColumn::new(None);
    if let Some((tc, _)) = grammar.time {
        for (k, &t) in rows.times.iter().enumerate() {
            times.push(t).map_err(|b| {
                at.csv(
                    first_data + rows.line_of(k),
                    format!("{} (time)", tc + 1),
                    format!(
                        "times increasing by one sample interval ({} s)",
                        Brief(b.expected_s)
                    ),
                    format!("{} s after the previous row", Brief(b.found_s)),
                )
            })?;
        }
    }
    Ok((rows, times))
}

/// The sample rate and the trigger, each with where it came from.
struct Timebase {
    fs: f64,
    fs_source: String,
    trigger: i64,
    trig_source: String,
}

/// Step 9: sample rate and trigger, from the header, the time column and the user's hints.
fn timebase(
    h: &Header,
    d: &Dialect,
    time: Option<(usize, f64)>,
    times: &TimeColumn,
    hints: &ImportHints,
    notes: &mut Vec<String>,
    at: &At,
) -> Result<Timebase> {
    let path = at.0;
    let time_col = time.map(|t| t.0);
    let fix = |v: &str| {
        if d.decimal_comma {
            v.replace(',', ".")
        } else {
            v.to_string()
        }
    };
    let fs_header = if let Some((i, (k, v))) = h.value(RATE_KEYS) {
        let fs = parse_quantity(&fix(v), FREQUENCY).map_err(|e| {
            at.csv(
                h.pair_lines[i],
                format!("2 ({k})"),
                "a sample rate (e.g. 1250000 Hz)".into(),
                e.to_string(),
            )
        })?;
        Some((fs, format!("header {k:?} = {v:?}")))
    } else if let Some((i, (k, v))) = h.value(INTERVAL_KEYS) {
        let dt = parse_quantity(&fix(v), TIME).map_err(|e| {
            at.csv(
                h.pair_lines[i],
                format!("2 ({k})"),
                "a sample interval".into(),
                e.to_string(),
            )
        })?;
        Some((1.0 / dt, format!("header {k:?} = {v:?}")))
    } else {
        None
    };
    let fs_time = time_col.and(times.rate_hz());
    let (fs, fs_source) = match (hints.sample_rate_hz, &fs_header, fs_time) {
        (Some(fs), _, _) => (fs, "given by the user".to_string()),
        (None, Some((fh, src)), Some(ft)) => {
            if ((ft - fh) / fh).abs() > 1e-3 {
                return Err(RecordError::invalid(
                    path,
                    "sample rate",
                    format!("the header says {} Hz ({src}) but the time column's spacing gives {} Hz", Shortest(*fh), Shortest(ft)),
                ));
            }
            (*fh, format!("{src}, agreeing with the time column"))
        }
        (None, Some((fh, src)), None) => (*fh, src.clone()),
        (None, None, Some(ft)) => (
            rate_value(ft, 1e-6).as_f64().unwrap_or(ft),
            "spacing of the time column".to_string(),
        ),
        (None, None, None) => {
            return Err(RecordError::invalid(
                path,
                "sample rate",
                "no header line such as `Samplerate;1250000 Hz` and no time column; give it with --set sample_rate_hz=...",
            ))
        }
    };
    if !(fs.is_finite() && fs > 0.0) {
        return Err(RecordError::invalid(
            path,
            "sample rate",
            format!("{} Hz is not a positive rate", Shortest(fs)),
        ));
    }
    let trig_time = time_col.map(|_| trigger_from_first_time(times.first(), fs));
    let trig_header = match h.value(TRIGGER_KEYS) {
        Some((i, (k, v))) => Some((
            v.trim().parse::<i64>().map_err(|_| {
                at.csv(
                    h.pair_lines[i],
                    format!("2 ({k})"),
                    "an integer trigger sample".into(),
                    v.clone(),
                )
            })?,
            format!("header {k:?} = {v:?}"),
        )),
        None => None,
    };
    let (trigger, trig_source) = match (hints.trigger_sample, trig_header, trig_time) {
        (Some(t), _, _) => (t, "given by the user".to_string()),
        (None, Some((th, src)), Some(tt)) => {
            if (th as f64 - tt).abs() > 1.0 {
                return Err(RecordError::invalid(
                    path,
                    "trigger",
                    format!("the header puts the trigger at sample {th} ({src}) but the time column puts t = 0 at sample {}", Shortest(tt)),
                ));
            }
            (th, format!("{src}, agreeing with the time column"))
        }
        (None, Some((th, src)), None) => (th, src),
        (None, None, Some(tt)) => (tt.round() as i64, "time column (t = 0)".to_string()),
        (None, None, None) => {
            notes.push("no trigger information; time 0 is the first sample".to_string());
            (0, "none (first sample)".to_string())
        }
    };
    Ok(Timebase {
        fs,
        fs_source,
        trigger,
        trig_source,
    })
}

/// Step 10: the record and the report of what was found.
fn build(
    path: &Path,
    d: &Dialect,
    h: &Header,
    cols: Columns,
    rows: Rows,
    tb: Timebase,
) -> (Record, ImportReport) {
    let n_rows = rows.len();
    let time_col = cols.time.map(|t| t.0);
    let mut meta = Meta::new();
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    meta.set("shot_id", stem);
    meta.set("kind", "other");
    meta.set("sample_rate_hz", rate_value(tb.fs, 1e-12));
    meta.set("trigger_sample", tb.trigger);
    if let Some(date) = h.pairs.iter().find_map(|(k, v)| {
        matches!(
            norm_key(k).as_str(),
            "starttime" | "startzeit" | "date" | "datum"
        )
        .then(|| parse_date(v))
        .flatten()
    }) {
        meta.set("date", date);
    }
    meta.set(
        "import.source",
        path.file_name()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default(),
    );
    for (k, v) in &h.pairs {
        let key: String = k
            .chars()
            .map(|c| {
                if c.is_alphanumeric() || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        meta.set(format!("import.{key}"), MetaValue::from_text(v));
    }
    let channels = cols
        .columns
        .iter()
        .zip(rows.columns)
        .map(|(c, s)| {
            let mut ch = Channel::new(c.name.clone(), s);
            ch.unit = c.unit.clone();
            if !c.label.is_empty() {
                ch.extra.set("label", c.label.clone());
            }
            ch
        })
        .collect();
    let report = ImportReport {
        delimiter: match d.delim {
            '\t' => "tab".into(),
            ' ' => "space".into(),
            c => c.to_string(),
        },
        decimal_mark: if d.decimal_comma {
            ",".into()
        } else {
            ".".into()
        },
        data_start_line: d.first_data as u64 + 1,
        n_rows,
        sample_rate_hz: tb.fs,
        sample_rate_source: tb.fs_source,
        trigger_sample: tb.trigger,
        trigger_source: tb.trig_source,
        time_column: time_col.map(|j| {
            // label from the row that says "Time"/"Zeit" for this column, if any
            let l = h
                .table
                .iter()
                .map(|(_, r)| r[j].clone())
                .find(|c| is_time_label(c))
                .unwrap_or_else(|| "time".into());
            let u = h.cell(h.units_row, j);
            format!(
                "column {} ({l}{})",
                j + 1,
                if u.is_empty() {
                    String::new()
                } else {
                    format!(", {u}")
                }
            )
        }),
        columns: cols.columns,
        header: h.pairs.clone(),
        notes: cols.notes,
    };
    (Record { meta, channels }, report)
}

/// RFC 3339 from the two unambiguous spellings DAQ programs use: `06.03.2019 14:39:34`
/// (day.month.year, German) and `7/8/2020 11:23:00 AM` (month/day/year with AM/PM, US).
/// Anything else is left alone (kept as `import.*` text only).
fn parse_date(v: &str) -> Option<String> {
    let mut parts = v.split_whitespace();
    let date = parts.next()?;
    let time = parts.next()?;
    let ampm = parts.next();
    let (d, m, y) = if date.contains('.') && ampm.is_none() {
        let p: Vec<&str> = date.split('.').collect();
        (
            p.first()?.parse::<u32>().ok()?,
            p.get(1)?.parse::<u32>().ok()?,
            p.get(2)?.parse::<u32>().ok()?,
        )
    } else if date.contains('/') && ampm.is_some() {
        let p: Vec<&str> = date.split('/').collect();
        (
            p.get(1)?.parse::<u32>().ok()?,
            p.first()?.parse::<u32>().ok()?,
            p.get(2)?.parse::<u32>().ok()?,
        )
    } else {
        return None;
    };
    let t: Vec<u32> = time
        .split(':')
        .map(|s| s.parse().ok())
        .collect::<Option<_>>()?;
    let (mut hh, mm, ss) = (*t.first()?, *t.get(1)?, t.get(2).copied().unwrap_or(0));
    match ampm.map(|s| s.to_ascii_uppercase()) {
        Some(a) if a == "PM" && hh < 12 => hh += 12,
        Some(a) if a == "AM" && hh == 12 => hh = 0,
        Some(a) if a != "AM" && a != "PM" => return None,
        _ => {}
    }
    if !(1..=12).contains(&m) || !(1..=31).contains(&d) || hh > 23 || mm > 59 || ss > 60 || y < 1900
    {
        return None;
    }
    // RFC 3339 section 4.3: "-00:00" marks a local time whose offset is unknown.
    Some(format!(
        "{y:04}-{m:02}-{d:02}T{hh:02}:{mm:02}:{ss:02}-00:00"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates() {
        assert_eq!(
            parse_date("06.03.2019 14:39:34").as_deref(),
            Some("2019-03-06T14:39:34-00:00")
        );
        assert_eq!(
            parse_date("7/8/2020 11:23:00 AM").as_deref(),
            Some("2020-07-08T11:23:00-00:00")
        );
        assert_eq!(
            parse_date("7/1/2020 1:27:54 PM").as_deref(),
            Some("2020-07-01T13:27:54-00:00")
        );
        assert_eq!(parse_date("7/8/2020 11:23:00"), None);
    }

    #[test]
    fn numbers_with_decimal_commas() {
        assert_eq!(parse_num::<f64>("-4,48936160e00", true), Some(-4.4893616));
        assert_eq!(parse_num::<f32>("1,00000e-02", true), Some(0.01f32));
        assert_eq!(parse_num::<f64>("1,0", false), None);
        assert_eq!(parse_num::<f32>("nan", false), None);
    }
}
