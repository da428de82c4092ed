//! Steps 1-4 of a text export's reading: its head (the lines up to a run of data rows), then
//! its dialect: the delimiter and decimal mark under which the most columns are numbers in
//! every data row, the columns of data among its fields (the others beside them: an
//! oscilloscope's metadata columns, or empty), and where the data start.

use super::*;
/// One line of the head, without its end and a byte-order mark; None at the end. Bytes that
/// are not UTF-8 are read as Windows-1252 ([`source::line_text`]) with a note.
pub(super) fn read_line(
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
pub(super) fn looks_numeric(l: &str) -> bool {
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
pub(super) fn read_head(
    reader: &mut dyn BufRead,
    notes: &mut Vec<String>,
    at: &At,
) -> Result<Vec<String>> {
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
pub(super) struct Dialect {
    pub(super) delim: Option<char>,
    pub(super) decimal_comma: bool,
    /// Fields a line has at most.
    pub(super) ncols: usize,
    /// The columns numeric in every data row (0-based); the others are beside the data
    /// (metadata, or empty).
    pub(super) data_cols: Vec<usize>,
    pub(super) data_start: usize,
    pub(super) first_data: usize,
}

impl Dialect {
    pub(super) fn delim_byte(&self) -> u8 {
        self.delim.map_or(b'\n', |c| c as u8)
    }
    pub(super) fn split(&self, l: &str) -> Vec<String> {
        split_line(l, self.delim)
    }
}

/// The data columns of `probe` under one delimiter and decimal mark: the columns that are a
/// number in every probe line, when every other column is empty or text in them.
pub(super) fn data_columns(
    probe: &[&String],
    delim: Option<char>,
    dc: bool,
) -> (usize, Vec<usize>) {
    let rows: Vec<Vec<String>> = probe.iter().map(|l| split_line(l, delim)).collect();
    let ncols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let numeric = |j: usize| {
        rows.iter()
            .all(|r| r.get(j).is_some_and(|c| parse_num::<f64>(c, dc).is_some()))
    };
    (ncols, (0..ncols).filter(|&j| numeric(j)).collect())
}

/// Step 2-4: the dialect, from the last lines of the head.
pub(super) fn dialect(head: &[String], at: &At) -> Result<Dialect> {
    let candidates: Vec<&String> = head.iter().filter(|l| !l.trim().is_empty()).collect();
    // the probe: the head's last run of lines that read as data rows (a short file's header
    // lines are not probed as data), else its last lines
    let run = candidates
        .iter()
        .rev()
        .take(DATA_RUN)
        .take_while(|l| looks_numeric(l))
        .count();
    let probe: Vec<&String> = candidates
        .iter()
        .rev()
        .take(if run > 0 { run } else { DATA_RUN })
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
pub(super) fn is_head_key(k: &str) -> bool {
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
