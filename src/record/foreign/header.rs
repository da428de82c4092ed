//! Step 5 of a text export's reading: its header block, the key/value lines (`key;value`,
//! `key: value`, `# key value`), the table rows with a cell per data column (the names and
//! units rows, a names row commented out as numpy's `savetxt` writes it) and the metadata
//! beside the data.

use super::dialect::Dialect;
use super::*;
/// The header block: key/value pairs (with their 1-based lines) and table rows with a cell
/// per column (with the rows holding the units and the channel names, when found).
pub(super) struct Header {
    pub(super) pairs: Vec<(String, String)>,
    pub(super) pair_lines: Vec<u64>,
    pub(super) table: Vec<(usize, Vec<String>)>,
    pub(super) units_row: Option<usize>,
    pub(super) names_row: Option<usize>,
}

impl Header {
    pub(super) fn cell(&self, row: Option<usize>, j: usize) -> String {
        row.and_then(|r| self.table.get(r))
            .and_then(|(_, r)| r.get(j).cloned())
            .unwrap_or_default()
    }
    pub(super) fn value(&self, keys: &[&str]) -> Option<(usize, &(String, String))> {
        self.pairs
            .iter()
            .enumerate()
            .find(|(_, (k, _))| keys.contains(&norm_key(k).as_str()))
    }
    pub(super) fn push_pair(&mut self, line: usize, k: &str, v: &str) {
        self.pair_lines.push(line as u64 + 1);
        self.pairs
            .push((k.trim().to_string(), v.trim().to_string()));
    }
}

/// A `# key value`, `# key: value` or `# key = value` comment line's pair.
pub(super) fn comment_pair(l: &str) -> Option<(&str, &str)> {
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
pub(super) fn header_block(head: &[String], d: &Dialect) -> Header {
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
pub(super) fn two_column_table_row(f: &[String]) -> bool {
    f.len() == 2
        && (is_time_label(&f[0])
            || is_time_label(&label::split_label(&f[0]).0)
            || (is_unit_token(&f[0]) && is_unit_token(&f[1]))
            || NAME_ROW_LABELS.contains(&norm_key(&f[0]).as_str()))
}
