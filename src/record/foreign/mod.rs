//! Import of other programs' text exports (oscilloscope, DAQ and spreadsheet software):
//! semicolon, tab, comma or space delimiters, decimal points or commas, quoted fields, LF,
//! CRLF or CR line ends, UTF-8, UTF-16 or Windows-1252 text ([`source`]); a localised header
//! block (`Samplerate;1250000 Hz`, `TriggerSample;-4340`, `Kanal;A1 (0.A1);...`), `# key
//! value` heads, a units row or units in the names (`Time/s`, `P1 [kPa]`: [`label`]), and
//! metadata in columns beside the data (an oscilloscope's `Record Length`, `Sample
//! Interval`, `Trigger Point` in columns 1-3, time and value in 4-5).
//!
//! Nothing is guessed silently: what was detected (delimiter, decimal mark, where the data
//! start, the sample rate and where it came from, the trigger, each column's label and unit)
//! is returned in an [`ImportReport`] that `blastlab info` prints. Where two sources disagree
//! (the header's sample rate and the time column's spacing), the import stops with both.
//!
//! Conventions taken for such exports:
//! - the trigger sample is the index of time 0 counted from the first data row (so
//!   `TriggerSample;-4340` means the trigger came 4340 samples before the first row, whose
//!   time is then +4340/fs); a head's start time (`timeStart`, `XStart`) is the first
//!   row's time;
//! - a column is time if its unit is a time unit or its label is `Time`/`Zeit`/`t`; with
//!   neither, the first of two or more data columns is taken as time when it rises by one
//!   constant step over the rows sniffed (said in a note), unless the head says
//!   `withTimeColumn no`;
//! - a time column printed coarser than its sampling (times that repeat) or jittered (a
//!   simulation's output steps) gives the rate of a straight-line fit over the whole column,
//!   with a note; one whose steps truly vary is refused at the row where they do;
//! - a channel's name is its label up to the first space or parenthesis (`A1 (0.A1)` -> `A1`),
//!   made safe ([`label::safe_name`]: `P1, face` -> `P1`, `Druck Düse` -> `Druck`), the full
//!   label kept as the channel attribute `label`;
//! - samples in mV or uV are scaled to volts; a channel in a pressure unit (Pa, kPa, MPa,
//!   bar, mbar, psi, atm) or a strain unit (strain, µε, ...) keeps the values and the unit as
//!   read, and takes the kind the unit says (the conditioning converts to SI before any
//!   figure); a unit blastlab does not know is refused naming the column.

mod fields;
mod label;
pub mod source;

use super::csv_body::{self, BodyError, Rows};
use super::error::{RecordError, Result};
use super::model::{Channel, ChannelKind, Meta, MetaValue, Record};
use super::text::{Brief, Shortest};
use super::timebase::{fit_uniform, rate_value, roundest_within, trigger_from_first_time};
use crate::units::{parse_quantity, signal_unit, SignalQuantity, FREQUENCY, TIME};
use fields::{split_fields, split_line};
use std::io::{BufRead, Read};
use std::path::Path;

pub use label::safe_name;

/// What the importer found in a foreign export.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ImportReport {
    pub delimiter: String,
    pub decimal_mark: String,
    /// `utf-8`, `utf-16le` or `utf-16be` (bytes of a header line that were not UTF-8 are
    /// named in the notes).
    pub encoding: String,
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
    /// The unit the samples are stored in (`V` for volts, else the unit as read).
    pub unit: String,
    /// Factor applied to reach the stored unit (1e-3 for mV -> V).
    pub scale: f64,
    /// What the unit measures (`voltage`, `pressure`, `strain`, `other`).
    pub quantity: SignalQuantity,
}

/// Values the user supplies that take precedence over what the file says.
#[derive(Debug, Clone, Default)]
pub struct ImportHints {
    pub sample_rate_hz: Option<f64>,
    pub trigger_sample: Option<i64>,
    /// A column's unit by its channel name or its label as written
    /// (`--set channel.NAME.unit=kPa`): over the file's, before the unit is checked.
    pub units: Vec<(String, String)>,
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
    "timeinterval",
    "timeincrement",
    "wfincrement",
    "horizontalresolution",
];
const TRIGGER_KEYS: &[&str] = &[
    "triggersample",
    "triggerpoint",
    "triggerindex",
    "triggerpunkt",
];
/// The first row's time, in seconds unless it carries a unit.
const START_KEYS: &[&str] = &["timestart", "xstart", "wfstartoffset", "t0"];
/// The data columns' unit, for a head that gives one for all.
const UNIT_KEYS: &[&str] = &[
    "dataunits",
    "dataunit",
    "verticalunits",
    "yunits",
    "unit",
    "units",
];
/// The time column's unit (an oscilloscope's `Horizontal Units`).
const TIME_UNIT_KEYS: &[&str] = &["horizontalunits", "xunits", "timeunits", "timeunit"];
/// The name of a file's one channel, when its column has no label (a scope's `Source;CH1`, a
/// tunnel file's `# name pitot`).
const NAME_KEYS: &[&str] = &["source", "name", "channelname", "signalname", "gauge"];
/// Whether the first column is time (`withTimeColumn no`).
const TIME_COLUMN_KEYS: &[&str] = &["withtimecolumn", "timecolumn", "hastimecolumn"];
const TIME_LABELS: &[&str] = &["time", "zeit", "t", "ts", "temps", "tiempo"];
const NAME_ROW_LABELS: &[&str] = &[
    "channel",
    "kanal",
    "name",
    "channelname",
    "kanalname",
    "canal",
];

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

/// How the data rows are read: their delimiter and decimal mark, the time column and the
/// channel columns.
struct RowGrammar<'a> {
    delim: u8,
    decimal_comma: bool,
    /// Fields a data row has at most, and at least (the last data column's).
    ncols: usize,
    min_fields: usize,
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
        if fields.len() < g.min_fields || fields.len() > g.ncols {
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

/// Does this look like text (no NUL bytes, mostly printable; UTF-16 text by its mark or its
/// zero bytes)?
pub fn sniff(head: &[u8]) -> bool {
    if source::is_utf16(head) {
        return true;
    }
    !head.is_empty() && !head.contains(&0) && {
        let text = String::from_utf8_lossy(head);
        text.lines().any(|l| !l.trim().is_empty())
    }
}

fn is_unit_token(s: &str) -> bool {
    signal_unit(s).is_some()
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
    let src = source::open(path).map_err(|e| at.io(e))?;
    let encoding = src.encoding;
    let mut notes = src.notes;
    let mut reader = src.reader;
    let head = read_head(&mut reader, &mut notes, &at)?;
    let d = dialect(&head, &at)?;
    let h = header_block(&head, &d);
    let mut cols = columns(&h, &d, &head[d.first_data..], hints, &at)?;
    notes.append(&mut cols.notes);
    cols.notes = notes;
    let rows = data_rows(path, &head, reader, &d, &cols, &at)?;
    let tb = timebase(&h, &d, &cols, &rows, hints, &at)?;
    let (rec, mut rep) = build(path, &d, &h, cols, rows, tb);
    rep.encoding = encoding.into();
    Ok((rec, rep))
}

/// One line of the head, without its end and a byte-order mark; None at the end. Bytes that
/// are not UTF-8 are read as Windows-1252 ([`source::line_text`]) with a note.
fn read_line(
    reader: &mut dyn BufRead,
    buf: &mut Vec<u8>,
    line_no: usize,
    notes: &mut Vec<String>,
    at: &At,
) -> Result<Option<String>> {
    buf.clear();
    let n = reader.read_until(b'\n', buf).map_err(|e| at.io(e))?;
    if n == 0 {
        return Ok(None);
    }
    let (s, lossy) = source::line_text(buf);
    let s = s
        .trim_start_matches('\u{feff}')
        .trim_end_matches(['\n', '\r'])
        .to_string();
    if lossy {
        notes.push(format!(
            "line {line_no} holds bytes that are not UTF-8 (a Latin-1, Windows-1252 or GBK header), read as Windows-1252: {:?}",
            s.chars().take(60).collect::<String>()
        ));
    }
    Ok(Some(s))
}

/// A line that reads as a data row: a digit, and no letters but an exponent's `e`/`E` (or
/// `nan`/`inf` spellings); quotes, delimiters and signs allowed.
fn looks_numeric(l: &str) -> bool {
    let mut digit = false;
    for c in l.chars() {
        if c.is_ascii_digit() {
            digit = true;
        } else if c.is_alphabetic() && !matches!(c, 'e' | 'E') {
            return false;
        }
    }
    digit
}

/// Step 1: the head: lines until a run of numeric-looking rows (or the end).
fn read_head(reader: &mut dyn BufRead, notes: &mut Vec<String>, at: &At) -> Result<Vec<String>> {
    let mut buf = Vec::new();
    let mut head: Vec<String> = Vec::new();
    let mut run = 0usize;
    while head.len() < HEAD_LIMIT {
        match read_line(reader, &mut buf, head.len() + 1, notes, at)? {
            Some(l) => {
                run = if looks_numeric(&l) { run + 1 } else { 0 };
                head.push(l)
            }
            None => break,
        }
        if run >= DATA_RUN {
            break;
        }
    }
    Ok(head)
}

/// How the export is written: its delimiter (None: one field a line) and decimal mark, the
/// data columns among its fields, where its data start (0-based lines of the head: after
/// the header block, and the first data row).
struct Dialect {
    delim: Option<char>,
    decimal_comma: bool,
    /// Fields a line has at most.
    ncols: usize,
    /// The columns numeric in every data row (0-based); the others are beside the data
    /// (metadata, or empty).
    data_cols: Vec<usize>,
    data_start: usize,
    first_data: usize,
}

impl Dialect {
    fn delim_byte(&self) -> u8 {
        self.delim.map_or(b'\n', |c| c as u8)
    }
    fn split(&self, l: &str) -> Vec<String> {
        split_line(l, self.delim)
    }
}

/// The data columns of `probe` under one delimiter and decimal mark: the columns that are a
/// number in every probe line, when every other column is empty or text in them.
fn data_columns(probe: &[&String], delim: Option<char>, dc: bool) -> (usize, Vec<usize>) {
    let rows: Vec<Vec<String>> = probe.iter().map(|l| split_line(l, delim)).collect();
    let ncols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let numeric = |j: usize| {
        rows.iter()
            .all(|r| r.get(j).is_some_and(|c| parse_num::<f64>(c, dc).is_some()))
    };
    (ncols, (0..ncols).filter(|&j| numeric(j)).collect())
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
    // 2-3. Delimiter and decimal mark: the pair under which the most columns are numbers in
    // every probe line (ties to the earlier delimiter and to the decimal point); one field a
    // line when no delimiter gives a numeric column.
    let mut best: Option<(Option<char>, bool, usize, Vec<usize>)> = None;
    for delim in [Some(';'), Some('\t'), Some(','), Some(' '), None] {
        for dc in [false, true] {
            if dc && delim == Some(',') && !probe.iter().any(|l| l.contains('"')) {
                continue;
            }
            let (ncols, cols) = data_columns(&probe, delim, dc);
            if delim.is_some() && ncols < 2 {
                continue;
            }
            if best.as_ref().is_none_or(|b| cols.len() > b.3.len()) {
                best = Some((delim, dc, ncols, cols));
            }
        }
    }
    let (delim, decimal_comma, ncols, data_cols) = match best {
        Some(b) if !b.3.is_empty() => b,
        _ => {
            let line = head
                .iter()
                .position(|l| l == probe[0])
                .map_or(1, |i| i as u64 + 1);
            return Err(at.csv(
                line,
                "-".into(),
                "data rows of numbers split by ';', tab, ',' or spaces (decimal point or comma)"
                    .into(),
                probe[0].chars().take(80).collect(),
            ));
        }
    };
    let mut d = Dialect {
        delim,
        decimal_comma,
        ncols,
        data_cols,
        data_start: 0,
        first_data: 0,
    };
    // 4. Where the data start: after the last line of the head that is not a data row. A
    // data row has every data column a number, so a damaged cell in the first rows is
    // reported as a cell (step 8) only when half its data columns still are; a line of
    // header text beside numbers (an oscilloscope's `Record Length,2500,,-1e-4,0.01`) is a
    // data row with metadata beside it.
    let is_data_like = |l: &str| {
        let f = d.split(l);
        let nums = d
            .data_cols
            .iter()
            .filter(|&&j| {
                f.get(j)
                    .is_some_and(|c| parse_num::<f64>(c, decimal_comma).is_some())
            })
            .count();
        f.len() <= ncols
            && nums > 0
            && 2 * nums >= d.data_cols.len()
            && !(d.data_cols.first() == Some(&0) && f.first().is_some_and(|k| is_head_key(k)))
    };
    let last_text = head
        .iter()
        .rposition(|l| !l.trim().is_empty() && !is_data_like(l));
    d.data_start = last_text.map_or(0, |i| i + 1);
    let first_data = head[d.data_start..]
        .iter()
        .position(|l| !l.trim().is_empty())
        .map(|i| i + d.data_start);
    let Some(first_data) = first_data else {
        return Err(at.csv(
            head.len() as u64 + 1,
            "1".into(),
            "data rows after the header block".into(),
            "end of file".into(),
        ));
    };
    d.first_data = first_data;
    Ok(d)
}

/// A key of the head blastlab reads (a rate, an interval, a trigger, a start, a unit): a
/// `dt;1e-7` line is the head's, not a data row of two columns.
fn is_head_key(k: &str) -> bool {
    let k = norm_key(k);
    [
        RATE_KEYS,
        INTERVAL_KEYS,
        TRIGGER_KEYS,
        START_KEYS,
        UNIT_KEYS,
        TIME_COLUMN_KEYS,
    ]
    .iter()
    .any(|keys| keys.contains(&k.as_str()))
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
            .and_then(|(_, r)| r.get(j).cloned())
            .unwrap_or_default()
    }
    fn value(&self, keys: &[&str]) -> Option<(usize, &(String, String))> {
        self.pairs
            .iter()
            .enumerate()
            .find(|(_, (k, _))| keys.contains(&norm_key(k).as_str()))
    }
    fn push_pair(&mut self, line: usize, k: &str, v: &str) {
        self.pair_lines.push(line as u64 + 1);
        self.pairs
            .push((k.trim().to_string(), v.trim().to_string()));
    }
}

/// A `# key value`, `# key: value` or `# key = value` comment line's pair.
fn comment_pair(l: &str) -> Option<(&str, &str)> {
    let body = l.trim_start().strip_prefix('#')?.trim();
    if body.is_empty() {
        return None;
    }
    if let Some((k, v)) = body.split_once([':', '=']) {
        if !k.trim().contains(' ') || k.trim().len() < 40 {
            return Some((k, v));
        }
    }
    body.split_once(char::is_whitespace)
}

/// Step 5: the header block: key/value lines, `#` comment pairs, table rows with a cell per
/// data column, and the metadata beside the data.
fn header_block(head: &[String], d: &Dialect) -> Header {
    let delim = d.delim.unwrap_or(';');
    let last_col = d.data_cols.last().copied().unwrap_or(0);
    let mut h = Header {
        pairs: Vec::new(),
        pair_lines: Vec::new(),
        table: Vec::new(),
        units_row: None,
        names_row: None,
    };
    for (i, l) in head[..d.data_start].iter().enumerate() {
        // a `#` line is a comment pair, unless it is a names or units row commented out
        // (numpy's `savetxt(header=...)`: `# Time P1 P2` above the data)
        let uncommented = l.trim_start().strip_prefix('#').map(str::trim_start);
        if let Some(body) = uncommented {
            let f = d.split(body);
            if d.ncols >= 2
                && f.len() == d.ncols
                && f.iter()
                    .all(|c| parse_num::<f64>(c, d.decimal_comma).is_none())
            {
                h.table.push((i, f));
            } else if let Some((k, v)) = comment_pair(l) {
                h.push_pair(i, k, v);
            }
            continue;
        }
        let f = d.split(l);
        let table_row =
            f.len() > last_col && d.ncols >= 2 && (d.ncols > 2 || two_column_table_row(&f));
        if table_row {
            h.table.push((i, f));
        } else if f.len() >= 2 && !f[0].is_empty() {
            let v = f[1..].join(&delim.to_string());
            h.push_pair(i, &f[0], &v);
        } else if f.len() == 1 && !f[0].is_empty() {
            if let Some((k, v)) = f[0].split_once([':', '=']) {
                h.push_pair(i, k, v);
            }
        }
    }
    // the metadata beside the data: in every line of the head, the cells outside the data
    // columns, a key and its value
    if d.data_cols.len() < d.ncols {
        for (i, l) in head.iter().enumerate().skip(d.data_start) {
            let f = d.split(l);
            let side: Vec<&String> = f
                .iter()
                .enumerate()
                .filter(|(j, c)| !d.data_cols.contains(j) && !c.is_empty())
                .map(|(_, c)| c)
                .collect();
            if side.len() >= 2 && parse_num::<f64>(side[0], d.decimal_comma).is_none() {
                let v: Vec<&str> = side[1..].iter().map(|s| s.as_str()).collect();
                h.push_pair(i, side[0], &v.join(" "));
            }
        }
    }
    let data_cells = |r: &[String]| -> Vec<String> {
        d.data_cols
            .iter()
            .map(|&j| r.get(j).cloned().unwrap_or_default())
            .collect()
    };
    // the units row: every cell a unit (or empty); else a row where most are, whose other
    // cells are then units blastlab does not know (refused by name in step 7, never taken
    // for names)
    let units_in = |r: &[String]| {
        let cells = data_cells(r);
        let filled = cells.iter().filter(|c| !c.is_empty()).count();
        let units = cells
            .iter()
            .filter(|c| !c.is_empty() && is_unit_token(c))
            .count();
        (filled, units)
    };
    h.units_row = h
        .table
        .iter()
        .position(|(_, r)| matches!(units_in(r), (f, u) if f > 0 && u == f))
        .or_else(|| {
            h.table
                .iter()
                .position(|(_, r)| matches!(units_in(r), (f, u) if f > 1 && 2 * u > f))
        });
    h.names_row = h
        .table
        .iter()
        .position(|(_, r)| {
            r.first()
                .is_some_and(|c| NAME_ROW_LABELS.contains(&norm_key(c).as_str()))
        })
        .or_else(|| (0..h.table.len()).find(|&i| Some(i) != h.units_row));
    h
}

/// With two columns, a header line is a table row (names or units of the two columns) only
/// when it says so: a time label, units in both cells, or a names row's label; otherwise it
/// is a `key;value` pair (`Samplerate;1250000 Hz`).
fn two_column_table_row(f: &[String]) -> bool {
    f.len() == 2
        && (is_time_label(&f[0])
            || is_time_label(&label::split_label(&f[0]).0)
            || (is_unit_token(&f[0]) && is_unit_token(&f[1]))
            || NAME_ROW_LABELS.contains(&norm_key(&f[0]).as_str()))
}

/// The time column (0-based, with its unit's factor to seconds) and the channel columns.
struct Columns {
    time: Option<(usize, f64)>,
    columns: Vec<ImportColumn>,
    notes: Vec<String>,
}

/// A head's yes/no value.
fn says_no(v: &str) -> bool {
    matches!(
        norm_key(v).as_str(),
        "no" | "false" | "0" | "n" | "nein" | "off"
    )
}

/// Step 6-7: the time column and the channel columns.
fn columns(
    h: &Header,
    d: &Dialect,
    first_rows: &[String],
    hints: &ImportHints,
    at: &At,
) -> Result<Columns> {
    let mut notes = Vec::new();
    // each data column's label (its names row cell) and its unit (the units row, the label,
    // a head's unit for all)
    let label_of = |j: usize| h.cell(h.names_row, j);
    let unit_in_label = |j: usize| label::split_label(&label_of(j)).1;
    let head_unit = h.value(UNIT_KEYS).map(|(_, (_, v))| v.clone());
    let time_unit = h.value(TIME_UNIT_KEYS).map(|(_, (_, v))| v.clone());
    let unit_of = |j: usize| -> String {
        let row = h.cell(h.units_row, j);
        if !row.is_empty() {
            return row;
        }
        unit_in_label(j).unwrap_or_default()
    };
    // 6. Time column.
    let time_said = h.value(TIME_COLUMN_KEYS).map(|(_, (_, v))| !says_no(v));
    let is_time_unit = |u: &str| signal_unit(u).is_some_and(|u| u.quantity == SignalQuantity::Time);
    let labelled = d.data_cols.iter().copied().find(|&j| {
        is_time_unit(&unit_of(j))
            || h.table.iter().any(|(_, r)| {
                r.get(j)
                    .is_some_and(|c| is_time_label(c) || is_time_label(&label::split_label(c).0))
            })
    });
    let time_col = match time_said {
        Some(false) => None,
        Some(true) => d.data_cols.first().copied(),
        None => labelled.or_else(|| {
            let j = *d.data_cols.first()?;
            let rising = d.data_cols.len() >= 2 && rises_by_one_step(first_rows, d, j);
            if rising {
                notes.push(format!(
                    "column {} has no label or unit but rises by one constant step: taken as time in seconds",
                    j + 1
                ));
            }
            rising.then_some(j)
        }),
    };
    let time_scale = time_col.map(|j| {
        let u = unit_of(j);
        let u = if u.is_empty() {
            time_unit.clone().unwrap_or_default()
        } else {
            u
        };
        signal_unit(&u)
            .filter(|s| s.quantity == SignalQuantity::Time)
            .map_or(1.0, |s| s.to_si)
    });
    // 7. Channel columns.
    let mut columns: Vec<ImportColumn> = Vec::new();
    let channel_cols: Vec<usize> = d
        .data_cols
        .iter()
        .copied()
        .filter(|&j| Some(j) != time_col)
        .collect();
    let head_name = h.value(NAME_KEYS).map(|(_, (_, v))| v.clone());
    for &j in &channel_cols {
        let mut label = label_of(j);
        if label.is_empty() && channel_cols.len() == 1 {
            label = head_name.clone().unwrap_or_default();
        }
        let bare = label::split_label(&label).0;
        let short: String = bare
            .split([' ', '(', '\t', '['])
            .next()
            .unwrap_or("")
            .trim()
            .to_string();
        let fallback = format!("CH{}", j + 1);
        let mut name = safe_name(&short, &fallback);
        if columns.iter().any(|c| c.name == name) {
            name = safe_name(&bare, &fallback);
        }
        if columns.iter().any(|c| c.name == name) {
            name = fallback.clone();
        }
        if name != short && !short.is_empty() {
            notes.push(format!(
                "column {} ({label:?}) named {name} (a channel name is letters, digits, '_', '-', '.', '+'; the label kept)",
                j + 1
            ));
        }
        let given = hints
            .units
            .iter()
            .find(|(k, _)| *k == name || *k == label || *k == short)
            .map(|(_, u)| u.clone());
        let unit_text = given.clone().unwrap_or_else(|| {
            let u = unit_of(j);
            if u.is_empty() {
                head_unit.clone().unwrap_or_default()
            } else {
                u
            }
        });
        let (unit, scale, quantity) = match signal_unit(&unit_text) {
            None if unit_text.is_empty() => {
                notes.push(format!("column {} ({name}) has no unit; taken as volts", j + 1));
                ("V".to_string(), 1.0, SignalQuantity::Voltage)
            }
            None => {
                return Err(at.csv(
                    h.units_row.map_or(d.first_data as u64, |r| h.table[r].0 as u64) + 1,
                    format!("{} ({name})", j + 1),
                    "a unit blastlab knows: V, mV, uV; Pa, kPa, MPa, bar, mbar, psi, atm; strain, ue, µε, um/m; or another physical unit (g, N, A, m); give it with --set channel.NAME.unit=...".into(),
                    format!("{unit_text:?}"),
                ))
            }
            Some(u) => match u.quantity {
                SignalQuantity::Voltage => ("V".to_string(), u.to_si, u.quantity),
                SignalQuantity::Time => {
                    notes.push(format!(
                        "column {} ({name}) is in {unit_text}, a time unit, beside the time column; kept as a channel in {unit_text}",
                        j + 1
                    ));
                    (unit_text.clone(), 1.0, SignalQuantity::Other)
                }
                _ => (unit_text.clone(), 1.0, u.quantity),
            },
        };
        if given.is_some() {
            notes.push(format!(
                "column {} ({name}): unit {unit_text} given by the user",
                j + 1
            ));
        }
        columns.push(ImportColumn {
            column: j + 1,
            label,
            name,
            unit,
            scale,
            quantity,
        });
    }
    if columns.is_empty() {
        return Err(at.csv(
            d.first_data as u64 + 1,
            "-".into(),
            "at least one channel column besides time".into(),
            format!("{} column(s)", d.data_cols.len()),
        ));
    }
    Ok(Columns {
        time: time_col.zip(time_scale),
        columns,
        notes,
    })
}

/// Does column `j` of the rows rise by one step (to 1%) over the rows sniffed (at least
/// three), a step of a DAQ's clock in seconds (1 ns to 1 ms: a column 1, 2, 3 of integers is
/// a sample index or data, not a time in seconds)?
fn rises_by_one_step(rows: &[String], d: &Dialect, j: usize) -> bool {
    let t: Vec<f64> = rows
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map_while(|l| parse_num::<f64>(d.split(l).get(j)?, d.decimal_comma))
        .collect();
    t.len() >= 3 && {
        let step = t[1] - t[0];
        (1e-9..=1e-3).contains(&step)
            && t.windows(2)
                .all(|w| ((w[1] - w[0] - step) / step).abs() <= super::timebase::STEP_TOLERANCE)
    }
}

/// Step 8: the data rows, on every core: the head's data lines first, then the rest of the
/// file.
fn data_rows(
    path: &Path,
    head: &[String],
    reader: Box<dyn BufRead + Send>,
    d: &Dialect,
    cols: &Columns,
    at: &At,
) -> Result<Rows> {
    let first_data = d.first_data as u64;
    let ncols = d.ncols;
    let grammar = RowGrammar {
        delim: d.delim_byte(),
        decimal_comma: d.decimal_comma,
        ncols,
        min_fields: d.data_cols.last().map_or(1, |j| j + 1),
        time: cols.time,
        columns: &cols.columns,
    };
    let mut first_lines = head[d.first_data..].join("\n").into_bytes();
    first_lines.push(b'\n');
    let body_bytes = std::fs::metadata(path).map_or(0, |m| m.len());
    csv_body::parse_lines(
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
            if grammar.min_fields == ncols {
                format!("{ncols} fields as in the data rows")
            } else {
                format!(
                    "{} to {ncols} fields as in the data rows",
                    grammar.min_fields
                )
            },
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
    })
}

/// The sample rate and the trigger, each with where it came from.
struct Timebase {
    fs: f64,
    fs_source: String,
    trigger: i64,
    trig_source: String,
    notes: Vec<String>,
}

/// What the time column says of the rate and the first row's time: the rate of its steps
/// when they are one interval each (to [`super::timebase::STEP_TOLERANCE`]), else of a
/// straight-line fit when the column is printed coarser than its sampling or jitters about
/// a constant step (said in a note); a column whose steps truly vary, or that goes back, is
/// refused at the row where it does.
fn time_column_rate(
    rows: &Rows,
    cols: &Columns,
    d: &Dialect,
    notes: &mut Vec<String>,
    at: &At,
) -> Result<Option<(f64, f64)>> {
    let Some((tc, _)) = cols.time else {
        return Ok(None);
    };
    let t = &rows.times;
    if t.len() < 2 {
        return Ok(None);
    }
    let bad_row = |k: usize, expected: String, found: String| {
        at.csv(
            d.first_data as u64 + rows.line_of(k),
            format!("{} (time)", tc + 1),
            expected,
            found,
        )
    };
    if let Some(k) = (1..t.len()).find(|&k| t[k] < t[k - 1]) {
        return Err(bad_row(
            k,
            "times that do not go back".into(),
            format!(
                "{} s after {} s on the row before",
                Brief(t[k]),
                Brief(t[k - 1])
            ),
        ));
    }
    let tol = super::timebase::STEP_TOLERANCE;
    // the clock's step: the median step (a column of one step but for a missing or doubled
    // row has it nearly everywhere)
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mid = steps.len() / 2;
    let step = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
    let on_step = |s: f64| step > 0.0 && ((s - step) / step).abs() <= tol;
    let n_on = t.windows(2).filter(|w| on_step(w[1] - w[0])).count();
    if n_on == t.len() - 1 {
        let fs = (t.len() - 1) as f64 / (t[t.len() - 1] - t[0]);
        return Ok(Some((fs, t[0])));
    }
    if 10 * n_on >= 9 * (t.len() - 1) {
        // a clock of one step with rows missing or repeated: named at the first such row
        let k = (1..t.len())
            .find(|&k| !on_step(t[k] - t[k - 1]))
            .unwrap_or(1);
        return Err(bad_row(
            k,
            format!(
                "times increasing by one sample interval ({} s)",
                Brief(step)
            ),
            format!("{} s after the previous row", Brief(t[k] - t[k - 1])),
        ));
    }
    let fit = fit_uniform(t);
    if fit.dt.is_nan() || fit.dt <= 0.0 {
        return Err(bad_row(
            t.len() - 1,
            "times that increase over the column".into(),
            "the same time throughout".into(),
        ));
    }
    let digits = significant_digits(t);
    let resolution = |x: f64| match digits {
        Some(s) if x != 0.0 => 10f64.powi(x.abs().log10().floor() as i32 - s as i32 + 1),
        _ => fit.quantum,
    };
    let strays = (0..t.len()).find(|&k| {
        fit.residual_at(t, k).abs() > 0.5 * resolution(t[k]).max(fit.quantum).max(fit.dt) * 1.05
    });
    if strays.is_none() {
        let why = if let Some(s) = digits {
            format!(
                "the time column is printed to {s} significant digits, coarser than its sampling"
            )
        } else if fit.quantum > fit.dt * (1.0 + tol) {
            format!(
                "the time column is printed coarser than its sampling (times repeat; its finest step {} s)",
                Brief(fit.quantum)
            )
        } else {
            format!(
                "the time column's steps jitter about {} s (within ±{} s of a uniform clock)",
                Brief(fit.dt),
                Brief(fit.max_residual)
            )
        };
        // the fit's rate to its 3-sigma band, the roundest within it
        let fs_fit = 1.0 / fit.dt;
        let fs = roundest_within(fs_fit, 3.0 * fs_fit * fit.dt_std / fit.dt);
        notes.push(format!(
            "{why}: the rate {} Hz from a straight-line fit over all {} rows ({} +- {} Hz at 1 sigma, the roundest rate within 3 sigma taken)",
            Shortest(fs),
            t.len(),
            Shortest(fs_fit),
            Brief(fs_fit * fit.dt_std / fit.dt)
        ));
        // the first row's time on that clock, from the fit's centre
        let kc = (t.len() as f64 - 1.0) / 2.0;
        let tc = fit.t0 + kc * fit.dt;
        return Ok(Some((fs, tc - kc / fs)));
    }
    // the first row that a uniform clock cannot explain
    let k = strays.unwrap_or(fit.worst);
    Err(bad_row(
        k.max(1),
        format!(
            "times of one sample rate (steps of about {} s, each row within half a step of a uniform clock); blastlab does not resample silently",
            Brief(fit.dt)
        ),
        format!(
            "a time {} s off the uniform clock (steps vary: {} s here)",
            Brief(fit.residual_at(t, k)),
            Brief(t[k.max(1)] - t[k.max(1) - 1])
        ),
    ))
}

/// The significant digits a column of times was printed with (`%.3g` gives 3), when every
/// time (of up to 2000 spread over the column) is a whole number of its last digit's unit;
/// None for a column printed to fixed decimals or full precision.
fn significant_digits(t: &[f64]) -> Option<u32> {
    let step = (t.len() / 2000).max(1);
    (1..=12).find(|&s| {
        t.iter().step_by(step).filter(|x| **x != 0.0).all(|&x| {
            let unit = 10f64.powi(x.abs().log10().floor() as i32 - s as i32 + 1);
            let q = x / unit;
            (q - q.round()).abs() < 1e-6
        })
    })
}

/// Step 9: sample rate and trigger, from the header, the time column and the user's hints.
fn timebase(
    h: &Header,
    d: &Dialect,
    cols: &Columns,
    rows: &Rows,
    hints: &ImportHints,
    at: &At,
) -> Result<Timebase> {
    let path = at.0;
    let mut notes = Vec::new();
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
    let from_time = time_column_rate(rows, cols, d, &mut notes, at)?;
    let fs_time = from_time.map(|t| t.0);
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
                "no header line such as `Samplerate;1250000 Hz` and no time column; give it with `blastlab import FILE OUT --set sample_rate_hz=...`",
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
    let trig_time = from_time.map(|(_, t0)| trigger_from_first_time(t0, fs));
    let trig_header = match h.value(TRIGGER_KEYS) {
        Some((i, (k, v))) => Some((
            parse_num::<f64>(v, d.decimal_comma)
                .filter(|t| t.fract() == 0.0 && t.abs() < 1e15)
                .map(|t| t as i64)
                .ok_or_else(|| {
                    at.csv(
                        h.pair_lines[i],
                        format!("2 ({k})"),
                        "an integer trigger sample".into(),
                        v.clone(),
                    )
                })?,
            format!("header {k:?} = {v:?}"),
        )),
        None => match h.value(START_KEYS) {
            Some((i, (k, v))) => {
                let t0 = parse_quantity(&fix(v), TIME).map_err(|e| {
                    at.csv(
                        h.pair_lines[i],
                        format!("2 ({k})"),
                        "the first sample's time (e.g. -0.001 or -1ms)".into(),
                        e.to_string(),
                    )
                })?;
                let tr = trigger_from_first_time(t0, fs);
                if (tr - tr.round()).abs() > 0.01 {
                    notes.push(format!(
                        "the head's start time {v} is {} samples before the trigger: rounded",
                        Shortest(tr)
                    ));
                }
                Some((
                    tr.round() as i64,
                    format!("header {k:?} = {v:?} (the first sample's time)"),
                ))
            }
            None => None,
        },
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
        notes,
    })
}

/// Step 10: the record and the report of what was found.
fn build(
    path: &Path,
    d: &Dialect,
    h: &Header,
    mut cols: Columns,
    rows: Rows,
    mut tb: Timebase,
) -> (Record, ImportReport) {
    let n_rows = rows.len();
    let time_col = cols.time.map(|t| t.0);
    cols.notes.append(&mut tb.notes);
    let mut meta = Meta::new();
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    meta.set("shot_id", safe_name(&stem, "shot"));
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
            // the unit says what the channel measures where the name's convention does not
            if ch.kind == ChannelKind::Other {
                ch.kind = match c.quantity {
                    SignalQuantity::Pressure => ChannelKind::Pressure,
                    SignalQuantity::Strain => ChannelKind::Strain,
                    _ => ChannelKind::Other,
                };
            }
            if !c.label.is_empty() {
                ch.extra.set("label", c.label.clone());
            }
            ch
        })
        .collect();
    let report = ImportReport {
        delimiter: match d.delim {
            Some('\t') => "tab".into(),
            Some(' ') => "space".into(),
            Some(c) => c.to_string(),
            None => "none (one column)".into(),
        },
        decimal_mark: if d.decimal_comma {
            ",".into()
        } else {
            ".".into()
        },
        encoding: String::new(),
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
                .filter_map(|(_, r)| r.get(j).cloned())
                .find(|c| is_time_label(c) || is_time_label(&label::split_label(c).0))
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
