//! The blastlab CSV layout of `RECORDS.md`: `# key: value` metadata lines (with
//! `channel.NAME.ATTR` for channel attributes), a header whose optional first column `t_s` is
//! time from the trigger in seconds, then one row per sample, comma-delimited, decimal point.
//!
//! Reading streams: rows go straight into per-channel f32 vectors sized from the file length,
//! so memory stays near the f32 size of the samples, not the size of the text.

use super::error::{RecordError, Result};
use super::model::{Channel, Meta, MetaValue, Record};
use super::text::{Brief, Shortest, ShortestF32};
use super::timebase::{rate_value, trigger_from_first_time, TimeColumn};
use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;

/// Parse one `# key: value` line (without the `#`).
fn parse_comment(body: &str) -> Option<(&str, &str)> {
    let (k, v) = body.split_once(':')?;
    let k = k.trim();
    if k.is_empty() {
        return None;
    }
    Some((k, v.trim()))
}

/// The head's text, a UTF-8 byte-order mark (which spreadsheet programs write) removed.
fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Does this file start like a blastlab CSV? (`#` lines then a comma header, or a header
/// starting with `t_s`.) See [`recognise`].
pub fn sniff(head: &[u8]) -> bool {
    recognise(head).is_ok()
}

/// Why the first bytes `head` of a file are (Ok) or are not (Err, the reason) the blastlab
/// CSV layout: `#` lines (`key: value` metadata, or free comments without a colon), then a
/// comma-delimited header without semicolons or tabs. A UTF-8 byte-order mark is ignored, and
/// so is a last line cut by the end of `head` (a header or metadata line longer than the
/// bytes sniffed), so long lines do not turn a blastlab CSV into a foreign export.
pub fn recognise(head: &[u8]) -> std::result::Result<(), NotBlastlabCsv> {
    let text = String::from_utf8_lossy(head);
    let text = strip_bom(&text);
    let cut = !text.ends_with('\n');
    let mut lines = text.split('\n').peekable();
    let mut n = 0;
    let mut signed = false;
    while let Some(line) = lines.next() {
        n += 1;
        let last = lines.peek().is_none();
        let line = line.trim_end_matches('\r');
        if line.trim().is_empty() {
            continue;
        }
        if line.starts_with('#') {
            signed |= is_signature_line(line);
            continue;
        }
        // the header line (or its start, when the sniffed bytes end inside it)
        if line.contains(';') {
            return Err(NotBlastlabCsv::Semicolons { line: n });
        }
        if line.contains('\t') {
            return Err(NotBlastlabCsv::Tabs { line: n });
        }
        let first = line
            .split(',')
            .next()
            .unwrap_or("")
            .trim()
            .trim_matches('"');
        if line.trim() == "t_s" || (last && cut && line.starts_with("t_s")) {
            return Ok(());
        }
        if line.contains(',') {
            // blastlab's own signature: its time column `t_s` first, or its `# key: value`
            // metadata; any other comma-delimited header is another program's export
            if first == "t_s" || signed {
                return Ok(());
            }
            return Err(NotBlastlabCsv::NoSignature {
                line: n,
                start: line.chars().take(60).collect(),
            });
        }
        return Err(NotBlastlabCsv::NotAHeader {
            line: n,
            start: line.chars().take(60).collect(),
        });
    }
    if cut && n > 0 {
        // only `#` lines in the bytes sniffed: the header lies beyond them
        return Ok(());
    }
    Err(NotBlastlabCsv::NoHeader)
}

/// Why a file is not the blastlab CSV layout ([`recognise`]): a reason given in the notes of
/// a file read as a foreign export, not an error.
#[derive(Debug, Clone, PartialEq)]
pub enum NotBlastlabCsv {
    Semicolons {
        line: usize,
    },
    Tabs {
        line: usize,
    },
    /// The line's first 60 characters.
    NotAHeader {
        line: usize,
        start: String,
    },
    NoHeader,
    /// A comma-delimited header without blastlab's signature (`t_s` first, or `# shot_id:`
    /// style metadata before it).
    NoSignature {
        line: usize,
        start: String,
    },
}

/// A `#` line of blastlab's own metadata: `# shot_id: S1`, `# sample_rate_hz: 625000`,
/// `# channel.P1.unit: V`, ... (what [`write`] puts first).
fn is_signature_line(line: &str) -> bool {
    let body = line.trim_start_matches('#').trim();
    body.split_once(':').is_some_and(|(k, _)| {
        let k = k.trim();
        matches!(
            k,
            "shot_id" | "kind" | "sample_rate_hz" | "trigger_sample" | "rod_id"
        ) || k.starts_with("channel.")
    })
}

impl std::fmt::Display for NotBlastlabCsv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NotBlastlabCsv::Semicolons { line } => {
                write!(f, "line {line} (the header) is delimited by semicolons")
            }
            NotBlastlabCsv::Tabs { line } => {
                write!(f, "line {line} (the header) is delimited by tabs")
            }
            NotBlastlabCsv::NotAHeader { line, start } => write!(
                f,
                "line {line} is neither a `#` line nor a comma-delimited header: {start:?}"
            ),
            NotBlastlabCsv::NoHeader => write!(f, "no header line after the `#` lines"),
            NotBlastlabCsv::NoSignature { line, start } => write!(
                f,
                "line {line} is a comma-delimited header without blastlab's signature (a first column t_s, or `# shot_id: ...` metadata): {start:?}"
            ),
        }
    }
}

struct PendingAttr {
    channel: String,
    attr: String,
    value: MetaValue,
    line: u64,
}

/// Read a blastlab CSV record: the rows on every core ([`super::csv_body`]); a body with
/// quoted fields through the `csv` crate.
pub fn read(path: &Path) -> Result<Record> {
    let open = || -> Result<(BufReader<File>, u64)> {
        let file = File::open(path).map_err(|source| RecordError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let file_len = file.metadata().map(|m| m.len()).unwrap_or(0);
        Ok((BufReader::with_capacity(1 << 18, file), file_len))
    };
    let (reader, file_len) = open()?;
    match read_from(path, reader, file_len, Body::Fast)? {
        Some(r) => Ok(r),
        None => {
            let (reader, file_len) = open()?;
            read_from(path, reader, file_len, Body::CsvCrate)?
                .ok_or_else(|| unreachable_quoted(path))
        }
    }
}

fn unreachable_quoted(path: &Path) -> RecordError {
    csv_err(
        path,
        0,
        "?",
        "well-formed CSV",
        "quoted fields the csv reader did not take",
    )
}

fn csv_err(
    path: &Path,
    line: u64,
    column: impl Into<String>,
    expected: impl Into<String>,
    found: impl Into<String>,
) -> RecordError {
    RecordError::Csv {
        path: path.to_path_buf(),
        line,
        column: column.into(),
        expected: expected.into(),
        found: found.into(),
    }
}

/// How the rows are read.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Body {
    /// [`super::csv_body`], in parallel; gives up on a quote.
    Fast,
    /// The `csv` crate, one row at a time (quoted fields).
    CsvCrate,
}

/// The metadata lines and the header.
struct Head {
    meta: Meta,
    pending: Vec<PendingAttr>,
    header: Vec<String>,
    header_line: u64,
    /// Bytes up to the end of the header line.
    consumed: u64,
}

impl Head {
    fn has_time(&self) -> bool {
        self.header[0] == "t_s"
    }

    fn names(&self) -> &[String] {
        &self.header[usize::from(self.has_time())..]
    }
}

/// Read the record; `None` when the fast body met a quote (read again with the csv crate).
fn read_from<R: BufRead + Send>(
    path: &Path,
    mut reader: R,
    file_len: u64,
    body: Body,
) -> Result<Option<Record>> {
    let head = read_head(path, &mut reader)?;
    let rows = match body {
        Body::Fast => {
            let shape = super::csv_body::Shape {
                fields: head.header.len(),
                has_time: head.has_time(),
                delimiter: b',',
            };
            match super::csv_body::parse(reader, shape, file_len.saturating_sub(head.consumed)) {
                Ok(rows) => rows,
                Err(super::csv_body::BodyError::Quoted) => return Ok(None),
                Err(e) => return Err(body_error(path, &head, e)),
            }
        }
        Body::CsvCrate => rows_by_csv_crate(path, &head, reader)?,
    };
    finish(path, head, rows).map(Some)
}

/// A body error as the CSV error of its line and column.
fn body_error(path: &Path, head: &Head, e: super::csv_body::BodyError) -> RecordError {
    use super::csv_body::BodyError;
    let ncols = head.header.len();
    match e {
        BodyError::Io(source) => RecordError::Read {
            path: path.to_path_buf(),
            source,
        },
        BodyError::Fields { line, found } => {
            let column = match head.header.get(found) {
                Some(name) => format!("{} ({name})", found + 1),
                None => format!("{}", ncols + 1),
            };
            csv_err(
                path,
                head.header_line + line,
                column,
                format!("{ncols} fields as in the header"),
                format!("{found} fields"),
            )
        }
        BodyError::Number { line, field, text } => {
            let line = head.header_line + line;
            if head.has_time() && field == 0 {
                csv_err(path, line, "1 (t_s)", "a time in seconds", text)
            } else {
                csv_err(
                    path,
                    line,
                    match head.header.get(field) {
                        Some(name) => format!("{} ({name})", field + 1),
                        None => format!("{}", field + 1),
                    },
                    "a finite number (volts)",
                    text,
                )
            }
        }
        BodyError::Quoted => unreachable_quoted(path),
    }
}

fn read_head<R: BufRead>(path: &Path, reader: &mut R) -> Result<Head> {
    let mut meta = Meta::new();
    let mut pending: Vec<PendingAttr> = Vec::new();
    let mut line_no: u64 = 0;
    let mut consumed: u64 = 0;
    let mut buf = Vec::new();
    let read_err = |source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    };
    // metadata lines and the header
    let header: Vec<String> = loop {
        buf.clear();
        let n = reader.read_until(b'\n', &mut buf).map_err(read_err)?;
        if n == 0 {
            return Err(csv_err(
                path,
                line_no + 1,
                "1",
                "a header line (t_s,P1,...)",
                "end of file",
            ));
        }
        consumed += n as u64;
        line_no += 1;
        let line = std::str::from_utf8(&buf)
            .map_err(|_| csv_err(path, line_no, "1", "UTF-8 text", "bytes that are not UTF-8"))?
            .trim_end_matches(['\n', '\r']);
        let line = if line_no == 1 { strip_bom(line) } else { line };
        if line.trim().is_empty() {
            continue;
        }
        if let Some(body) = line.strip_prefix('#') {
            metadata_line(path, line_no, body, &mut meta, &mut pending)?;
            continue;
        }
        break line.split(',').map(|s| s.trim().to_string()).collect();
    };
    let header_line = line_no;
    check_header(path, &header, header_line, &meta)?;
    Ok(Head {
        meta,
        pending,
        header,
        header_line,
        consumed,
    })
}

/// The header line's cells: channel names, each once and none empty, after an optional `t_s`;
/// without a time column the rate must come from the metadata.
fn check_header(path: &Path, header: &[String], header_line: u64, meta: &Meta) -> Result<()> {
    let has_time = header[0] == "t_s";
    let names: Vec<String> = header[usize::from(has_time)..].to_vec();
    if names.is_empty() {
        return Err(csv_err(
            path,
            header_line,
            "1",
            "at least one channel column after t_s",
            header.join(","),
        ));
    }
    for (i, n) in names.iter().enumerate() {
        let col = i + 1 + usize::from(has_time);
        if n.is_empty() {
            return Err(csv_err(
                path,
                header_line,
                col.to_string(),
                "a channel name",
                "an empty header cell",
            ));
        }
        if names[..i].contains(n) {
            return Err(csv_err(
                path,
                header_line,
                format!("{col} ({n})"),
                "unique channel names",
                format!("{n:?} a second time"),
            ));
        }
    }
    let fs_meta = meta.get("sample_rate_hz").and_then(MetaValue::as_f64);
    if !has_time && fs_meta.is_none() {
        return Err(csv_err(
            path,
            header_line,
            "1",
            "a first column t_s, or a `# sample_rate_hz:` line",
            header[0].clone(),
        ));
    }
    Ok(())
}

/// One `# key: value` line before the header (RECORDS.md): a channel's attribute, kept until
/// the header names the channels, or a record's metadata key, each once; `sample_rate_hz` is
/// checked here, where it is written.
fn metadata_line(
    path: &Path,
    line_no: u64,
    body: &str,
    meta: &mut Meta,
    pending: &mut Vec<PendingAttr>,
) -> Result<()> {
    // a `#` line without a colon is a free comment (RECORDS.md)
    let Some((k, v)) = parse_comment(body) else {
        return Ok(());
    };
    let value = MetaValue::from_text(v);
    if let Some(rest) = k.strip_prefix("channel.") {
        let (ch, attr) = rest.rsplit_once('.').ok_or_else(|| {
            csv_err(
                path,
                line_no,
                "1",
                "a channel attribute `# channel.NAME.ATTR: value`",
                k,
            )
        })?;
        // one channel attribute twice with two values: say which, not keep the last
        if let Some(first) = pending
            .iter()
            .find(|p| p.channel == ch && p.attr == attr && p.value.to_string() != value.to_string())
        {
            return Err(csv_err(
                path,
                line_no,
                "1",
                "each channel attribute once",
                format!(
                    "{k} = {value} here and {} on line {}",
                    first.value, first.line
                ),
            ));
        }
        pending.push(PendingAttr {
            channel: ch.to_string(),
            attr: attr.to_string(),
            value,
            line: line_no,
        });
    } else {
        if meta.contains(k) {
            return Err(csv_err(
                path,
                line_no,
                "1",
                "each metadata key once",
                format!("a second {k:?}"),
            ));
        }
        // the rate decides every time below: a bad one is the header's fault, not
        // the t_s column's (and a time column must not silently replace it)
        if k == "sample_rate_hz" && !value.as_f64().is_some_and(|f| f.is_finite() && f > 0.0) {
            return Err(csv_err(
                path,
                line_no,
                "1",
                "`# sample_rate_hz:` a positive, finite number of Hz",
                v,
            ));
        }
        meta.set(k, value);
    }
    Ok(())
}

/// The rows through the `csv` crate (quoted fields), one at a time.
fn rows_by_csv_crate<R: BufRead>(
    path: &Path,
    head: &Head,
    reader: R,
) -> Result<super::csv_body::Rows> {
    let (header, header_line, has_time) = (&head.header, head.header_line, head.has_time());
    let names = head.names();
    let ncols = header.len();
    let mut rows = super::csv_body::Rows {
        times: Vec::new(),
        columns: vec![Vec::new(); names.len()],
        blanks_before: Vec::new(),
    };
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(None)
        .from_reader(reader);
    let mut rec = csv::ByteRecord::new();
    let mut n: usize = 0;
    loop {
        let more = rdr.read_byte_record(&mut rec).map_err(|e| {
            let line = e.position().map_or(header_line, |p| header_line + p.line());
            csv_err(path, line, "?", "well-formed CSV", e.to_string())
        })?;
        if !more {
            break;
        }
        let line = header_line + rec.position().map_or(n as u64 + 1, |p| p.line());
        if rec.len() != ncols {
            if rec.len() == 1 && rec[0].is_empty() {
                rows.blanks_before.push(n);
                continue;
            }
            return Err(body_error(
                path,
                head,
                super::csv_body::BodyError::Fields {
                    line: line - header_line,
                    found: rec.len(),
                },
            ));
        }
        for (j, f) in rec.iter().enumerate() {
            let bad = || {
                body_error(
                    path,
                    head,
                    super::csv_body::BodyError::Number {
                        line: line - header_line,
                        field: j,
                        text: String::from_utf8_lossy(f).into_owned(),
                    },
                )
            };
            if has_time && j == 0 {
                rows.times
                    .push(super::csv_body::field_f64(f).ok_or_else(bad)?);
            } else {
                rows.columns[j - usize::from(has_time)]
                    .push(super::csv_body::field_f32(f).ok_or_else(bad)?);
            }
        }
        n += 1;
    }
    Ok(rows)
}

/// The rows and the head as a record: the time column against the rate, the trigger from
/// the first time, the channel attributes.
fn finish(path: &Path, head: Head, rows: super::csv_body::Rows) -> Result<Record> {
    let has_time = head.has_time();
    let names = head.names().to_vec();
    let Head {
        mut meta,
        pending,
        header_line,
        ..
    } = head;
    let n = rows.len();
    if n == 0 {
        return Err(csv_err(
            path,
            header_line + 1,
            "1",
            "at least one data row",
            "end of file",
        ));
    }
    let fs_meta = meta.get("sample_rate_hz").and_then(MetaValue::as_f64);
    let mut times = TimeColumn::new(fs_meta.map(|f| 1.0 / f));
    if has_time {
        for (k, &t) in rows.times.iter().enumerate() {
            times.push(t).map_err(|b| {
                csv_err(
                    path,
                    header_line + rows.line_of(k),
                    "1 (t_s)",
                    format!(
                        "times increasing by one sample interval ({} s)",
                        Brief(b.expected_s)
                    ),
                    format!("{} s after the previous row", Brief(b.found_s)),
                )
            })?;
        }
    }
    let columns = rows.columns;

    // Reconcile the t_s column with the metadata.
    if let (true, Some(fs_t)) = (has_time, times.rate_hz()) {
        match fs_meta {
            Some(fs) => {
                if ((fs_t - fs) / fs).abs() > 1e-3 {
                    return Err(RecordError::invalid(
                        path,
                        "column t_s",
                        format!(
                            "the times imply {} Hz but sample_rate_hz is {}",
                            Shortest(fs_t),
                            Shortest(fs)
                        ),
                    ));
                }
            }
            None => meta.set("sample_rate_hz", rate_value(fs_t, 1e-6)),
        }
    }
    if has_time {
        if let Some(fs) = meta.get("sample_rate_hz").and_then(MetaValue::as_f64) {
            let trig_t = trigger_from_first_time(times.first(), fs);
            match meta.get("trigger_sample").and_then(MetaValue::as_i64) {
                Some(trig) if (trig as f64 - trig_t).abs() > 0.5 => {
                    return Err(RecordError::invalid(
                        path,
                        "column t_s",
                        format!(
                            "the first time {} s puts the trigger at sample {}, but trigger_sample is {trig}",
                            Shortest(times.first()),
                            Shortest(trig_t)
                        ),
                    ));
                }
                None if trig_t.round() != 0.0 => meta.set("trigger_sample", trig_t.round() as i64),
                _ => {}
            }
        }
    }

    let mut channels: Vec<Channel> = names
        .into_iter()
        .zip(columns)
        .map(|(name, samples)| Channel::new(name, samples))
        .collect();
    for p in pending {
        let place = format!("line {}", p.line);
        let ch = channels
            .iter_mut()
            .find(|c| c.name == p.channel)
            .ok_or_else(|| {
                csv_err(
                    path,
                    p.line,
                    "1",
                    "an attribute of a channel in the header",
                    format!("channel {:?}", p.channel),
                )
            })?;
        ch.set_attr(&p.attr, p.value, path, &place)?;
    }
    Ok(Record { meta, channels })
}

/// Write `record` in the blastlab CSV layout.
pub fn write<W: Write>(record: &Record, out: W) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::with_capacity(1 << 18, out);
    for (k, v) in record.meta.iter() {
        writeln!(w, "# {k}: {v}")?;
    }
    for c in &record.channels {
        for (a, v) in c.attrs() {
            writeln!(w, "# channel.{}.{a}: {v}", c.name)?;
        }
    }
    write!(w, "t_s")?;
    for c in &record.channels {
        write!(w, ",{}", c.name)?;
    }
    writeln!(w)?;
    let n = record.n_samples();
    let fs = record.sample_rate_hz();
    let trig = record.trigger_sample() as f64;
    for i in 0..n {
        write!(w, "{}", Shortest((i as f64 - trig) / fs))?;
        for c in &record.channels {
            write!(w, ",{}", ShortestF32(c.samples[i]))?;
        }
        w.write_all(b"\n")?;
    }
    w.flush()
}

/// Read all of `r` into a record (for tests and in-memory use).
pub fn read_bytes(path: &Path, bytes: &[u8]) -> Result<Record> {
    let len = bytes.len() as u64;
    match read_from(path, BufReader::new(bytes), len, Body::Fast)? {
        Some(r) => Ok(r),
        None => read_from(path, BufReader::new(bytes), len, Body::CsvCrate)?
            .ok_or_else(|| unreachable_quoted(path)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "# shot_id: S042\n# kind: foam\n# sample_rate_hz: 625000\n# trigger_sample: 2\n# specimen.length_mm: 184\n# channel.P1.kind: pressure\n# channel.P1.unit: V\n# channel.P1.sensitivity_pa_per_v: 1.0e5\nt_s,P1,SG1\n-0.0000032,0.0012,-0.0003\n-0.0000016,0.5,1\n0,1.5,2\n0.0000016,2.5,3\n";

    fn p() -> &'static Path {
        Path::new("shot.csv")
    }

    #[test]
    fn reads_the_contract_example() {
        let r = read_bytes(p(), GOOD.as_bytes()).unwrap();
        assert_eq!(r.shot_id(), "S042");
        assert_eq!(r.sample_rate_hz(), 625000.0);
        assert_eq!(r.trigger_sample(), 2);
        assert_eq!(r.meta.get("specimen.length_mm"), Some(&MetaValue::Int(184)));
        assert_eq!(r.channels[0].sensitivity_pa_per_v, Some(1e5));
        assert_eq!(r.channels[0].samples, vec![0.0012, 0.5, 1.5, 2.5]);
        assert_eq!(r.channels[1].samples, vec![-0.0003, 1.0, 2.0, 3.0]);
        r.validate(p()).unwrap();
    }

    /// The parallel body and the csv crate's give the same record, bit for bit, on a record
    /// long enough for several windows; a quoted body falls back to the csv crate.
    #[test]
    fn the_fast_body_and_the_csv_crate_agree() {
        let r = crate::record::synthetic::lab_like_record("T", 150_000, 3);
        let mut text = Vec::new();
        write(&r, &mut text).unwrap();
        let len = text.len() as u64;
        let fast = read_from(p(), BufReader::new(&text[..]), len, Body::Fast)
            .unwrap()
            .unwrap();
        let slow = read_from(p(), BufReader::new(&text[..]), len, Body::CsvCrate)
            .unwrap()
            .unwrap();
        assert_eq!(fast, slow);
        assert_eq!(fast, r);
        let quoted = GOOD.replace("0,1.5,2\n", "0,\"1.5\",2\n");
        assert!(
            read_from(p(), BufReader::new(quoted.as_bytes()), 0, Body::Fast)
                .unwrap()
                .is_none()
        );
        let q = read_bytes(p(), quoted.as_bytes()).unwrap();
        assert_eq!(q, read_bytes(p(), GOOD.as_bytes()).unwrap());
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let r = read_bytes(p(), GOOD.as_bytes()).unwrap();
        let mut out = Vec::new();
        write(&r, &mut out).unwrap();
        let back = read_bytes(p(), &out).unwrap();
        assert_eq!(back, r);
    }

    #[test]
    fn time_column_supplies_rate_and_trigger() {
        let text = "# shot_id: a\n# kind: other\nt_s,SG1\n-0.000002,1\n0,2\n0.000002,3\n";
        let r = read_bytes(p(), text.as_bytes()).unwrap();
        assert_eq!(r.meta.get("sample_rate_hz"), Some(&MetaValue::Int(500000)));
        assert_eq!(r.trigger_sample(), 1);
    }

    #[test]
    fn errors_name_line_and_column() {
        let bad = GOOD.replace("0,1.5,2", "0,1.5,abc");
        let e = read_bytes(p(), bad.as_bytes()).unwrap_err().to_string();
        assert!(
            e.contains("line 12") && e.contains("column 3 (SG1)") && e.contains("\"abc\""),
            "{e}"
        );
        let bad = GOOD.replace("0,1.5,2", "0,NaN,2");
        let e = read_bytes(p(), bad.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("line 12") && e.contains("column 2 (P1)"), "{e}");
        let bad = GOOD.replace("0,1.5,2", "0,1.5");
        let e = read_bytes(p(), bad.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("line 12") && e.contains("3 fields"), "{e}");
        let bad = GOOD.replace("t_s,P1,SG1", "t_s,P1,P1");
        let e = read_bytes(p(), bad.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("line 9") && e.contains("unique"), "{e}");
        let bad = GOOD.replace("0.0000016,2.5", "0.0000048,2.5");
        let e = read_bytes(p(), bad.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("line 13") && e.contains("t_s"), "{e}");
        let bad = GOOD.replace("# trigger_sample: 2", "# trigger_sample: 7");
        let e = read_bytes(p(), bad.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("trigger_sample is 7"), "{e}");
        let bad = GOOD.replace("channel.P1.kind", "channel.P9.kind");
        let e = read_bytes(p(), bad.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("line 6") && e.contains("P9"), "{e}");
        let e = read_bytes(p(), b"# shot_id: x\n").unwrap_err().to_string();
        assert!(e.contains("header"), "{e}");
    }

    #[test]
    fn sniffing() {
        assert!(sniff(GOOD.as_bytes()));
        assert!(!sniff(b"Samplerate;1250000 Hz\nChannel;A1\n"));
        assert!(!sniff(b"\x89HDF\r\n\x1a\n"));
    }
}
