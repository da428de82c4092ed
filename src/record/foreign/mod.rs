//! Import of other programs' text exports (oscilloscope, DAQ and spreadsheet software):
//! semicolon, tab, comma or space delimiters, decimal points or commas, quoted fields, LF,
//! CRLF or CR line ends, UTF-8, UTF-16 or Windows-1252 text ([`source`]); a localised header
//! block (`Samplerate;1250000 Hz`, `TriggerSample;-4340`, `Kanal;A1 (0.A1);...`), `# key
//! value` heads, a units row or units in the names (`Time/s`, `P1 [kPa]`: the `label` room), and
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
//!   made safe ([`safe_name`]: `P1, face` -> `P1`, `Druck Düse` -> `Druck`), the full
//!   label kept as the channel attribute `label`;
//! - samples in mV or uV are scaled to volts; a channel in a pressure unit (Pa, kPa, MPa,
//!   bar, mbar, psi, atm) or a strain unit (strain, µε, ...) keeps the values and the unit as
//!   read, and takes the kind the unit says (the conditioning converts to SI before any
//!   figure); a unit blastlab does not know is refused naming the column.

mod clock;
mod dialect;
mod fields;
mod header;
mod label;
pub mod source;

use super::csv_body::{self, BodyError, Rows};
use super::error::{RecordError, Result};
use super::model::{Channel, ChannelKind, Meta, MetaValue, Record};
use super::text::{Brief, Shortest};
use super::timebase::{fit_uniform, rate_value, roundest_within, trigger_from_first_time};
use crate::units::{parse_quantity, signal_unit, SignalQuantity, FREQUENCY, TIME};
use clock::{timebase, Timebase};
use dialect::{dialect, read_head, Dialect};
use fields::{split_fields, split_line};
use header::{header_block, Header};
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
    /// Resample every channel onto a uniform clock at this rate from the time column
    /// (`import --resample RATE`, for a record whose steps truly vary): linear interpolation
    /// between the rows, from the first row's time to the last, said in a note. Never done
    /// unless asked.
    pub resample_hz: Option<f64>,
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
    let src = source::open(path).map_err(|e| At(path).io(e))?;
    read_source(path, src, hints)
}

/// [`read`] of a table another reader made text of (a spreadsheet's sheet, a MAT file's
/// variables: [`super::sheet`], [`super::mat`]): `text` is its rows, `encoding` names the
/// file's own format in the report.
pub fn read_table(
    path: &Path,
    text: Vec<u8>,
    encoding: &'static str,
    notes: Vec<String>,
    hints: &ImportHints,
) -> Result<(Record, ImportReport)> {
    let src = source::Source {
        reader: Box::new(std::io::Cursor::new(text)),
        encoding,
        notes,
    };
    read_source(path, src, hints)
}

fn read_source(
    path: &Path,
    src: source::Source,
    hints: &ImportHints,
) -> Result<(Record, ImportReport)> {
    let at = At(path);
    let encoding = src.encoding;
    let mut notes = src.notes;
    let mut reader = src.reader;
    let head = read_head(&mut reader, &mut notes, &at)?;
    let d = dialect(&head, &at)?;
    let h = header_block(&head, &d);
    let mut cols = columns(&h, &d, &head[d.first_data..], hints, &at)?;
    notes.append(&mut cols.notes);
    cols.notes = notes;
    let mut rows = data_rows(path, &head, reader, &d, &cols, &at)?;
    if let Some(fs) = hints.resample_hz {
        resample(&mut rows, fs, &mut cols.notes, &at)?;
    }
    let tb = timebase(&h, &d, &cols, &rows, hints, &at)?;
    let (rec, mut rep) = build(path, &d, &h, cols, rows, tb);
    rep.encoding = encoding.into();
    Ok((rec, rep))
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
            && t.windows(2).all(|w| {
                ((w[1] - w[0] - step) / step).abs() <= crate::record::timebase::STEP_TOLERANCE
            })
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

/// The rows resampled onto a uniform clock at `fs` from their time column, by linear
/// interpolation (the `resample_hz` hint): the times must not go back; the new clock runs
/// from the first row's time for as many samples as fit before the last's.
fn resample(rows: &mut Rows, fs: f64, notes: &mut Vec<String>, at: &At) -> Result<()> {
    let t = &rows.times;
    let bad = |why: String| RecordError::invalid(at.0, "--resample", why);
    if t.len() < 2 {
        return Err(bad("the file has no time column (or one row): there is nothing to resample from; give the rate with --set sample_rate_hz=...".into()));
    }
    if !(fs.is_finite() && fs > 0.0) {
        return Err(bad(format!("{} Hz is not a positive rate", Shortest(fs))));
    }
    if let Some(k) = (1..t.len()).find(|&k| t[k] < t[k - 1]) {
        return Err(bad(format!(
            "the time column goes back at its row {}: times must not go back to be resampled",
            k + 1
        )));
    }
    let (t0, t1) = (t[0], t[t.len() - 1]);
    let n = ((t1 - t0) * fs).floor() as usize + 1;
    if n > 1 << 28 {
        return Err(bad(format!(
            "{n} samples at {} Hz over {} s: more than a record holds",
            Shortest(fs),
            Brief(t1 - t0)
        )));
    }
    let mut new_cols: Vec<Vec<f32>> = vec![Vec::with_capacity(n); rows.columns.len()];
    let mut j = 0usize;
    let mut new_t = Vec::with_capacity(n);
    for k in 0..n {
        let tk = t0 + k as f64 / fs;
        while j + 2 < t.len() && t[j + 1] < tk {
            j += 1;
        }
        let (ta, tb) = (t[j], t[j + 1]);
        let w = if tb > ta {
            ((tk - ta) / (tb - ta)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        for (dst, src) in new_cols.iter_mut().zip(&rows.columns) {
            let (a, b) = (src[j] as f64, src[j + 1] as f64);
            dst.push((a + w * (b - a)) as f32);
        }
        new_t.push(tk);
    }
    notes.push(format!(
        "resampled as asked: {} rows onto {n} samples at {} Hz by linear interpolation between the rows",
        t.len(),
        Shortest(fs)
    ));
    rows.times = new_t;
    rows.columns = new_cols;
    rows.blanks_before.clear();
    Ok(())
}

/// The metadata an imported file's record starts with: its shot id from the file's stem
/// (made safe), kind `other` (`import --set kind=...` says what the shot was).
pub(crate) fn imported_meta(path: &Path) -> Meta {
    let mut meta = Meta::new();
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    meta.set("shot_id", safe_name(&stem, "shot"));
    meta.set("kind", "other");
    meta
}

/// An imported column's channel: its name, samples and unit, and its kind from the name's
/// convention (`P1`, `SG3`), else from what the unit measures (a pressure or a strain).
pub(crate) fn imported_channel(c: &ImportColumn, samples: Vec<f32>) -> Channel {
    let mut ch = Channel::new(c.name.clone(), samples);
    ch.unit = c.unit.clone();
    if ch.kind == ChannelKind::Other {
        ch.kind = match c.quantity {
            SignalQuantity::Pressure => ChannelKind::Pressure,
            SignalQuantity::Strain => ChannelKind::Strain,
            _ => ChannelKind::Other,
        };
    }
    ch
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
    let mut meta = imported_meta(path);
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
            let mut ch = imported_channel(c, s);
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
