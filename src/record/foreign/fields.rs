//! A line of an export cut into its fields: by one delimiter byte (or runs of spaces), each
//! field trimmed, a field in double quotes taken whole (a delimiter inside it is text: a
//! channel name `"P1, face"`, a decimal comma `"1,5"` in a comma-delimited file) and without
//! its quotes; trailing empty fields (a row that ends with its delimiter) dropped.

/// The fields of a head line (header text), each trimmed and unquoted (a doubled `""`
/// inside quotes is one quote). `delim` None: the whole line is one field.
pub fn split_line(line: &str, delim: Option<char>) -> Vec<String> {
    let mut out: Vec<&[u8]> = Vec::new();
    let d = delim.map_or(b'\n', |c| c as u8);
    split_fields(line.as_bytes(), d, &mut out);
    out.iter()
        .map(|f| {
            let s = String::from_utf8_lossy(f);
            if s.contains("\"\"") {
                s.replace("\"\"", "\"")
            } else {
                s.into_owned()
            }
        })
        .collect()
}

/// The fields of one data row into `out` (no allocation): [`split_line`]'s rules on bytes.
/// `delim` b' ' splits at runs of spaces and tabs.
pub fn split_fields<'a>(line: &'a [u8], delim: u8, out: &mut Vec<&'a [u8]>) {
    out.clear();
    if delim == b' ' {
        if memchr::memchr(b'"', line).is_none() {
            out.extend(
                line.split(u8::is_ascii_whitespace)
                    .filter(|f| !f.is_empty()),
            );
        } else {
            split_quoted(line, None, out);
        }
        if out.is_empty() {
            out.push(&line[..0]);
        }
    } else if memchr::memchr(b'"', line).is_none() {
        let mut start = 0;
        for k in memchr::memchr_iter(delim, line) {
            out.push(line[start..k].trim_ascii());
            start = k + 1;
        }
        out.push(line[start..].trim_ascii());
    } else {
        split_quoted(line, Some(delim), out);
    }
    while out.len() > 1 && out.last().is_some_and(|f| f.is_empty()) {
        out.pop();
    }
}

/// The slow path of [`split_fields`]: a line with quotes. `delim` None: runs of blanks.
fn split_quoted<'a>(line: &'a [u8], delim: Option<u8>, out: &mut Vec<&'a [u8]>) {
    let is_delim = |b: u8| match delim {
        Some(d) => b == d,
        None => b == b' ' || b == b'\t',
    };
    let n = line.len();
    let mut i = 0;
    loop {
        while i < n && (line[i] == b' ' || line[i] == b'\t') && delim.is_some_and(|d| d != line[i])
        {
            i += 1;
        }
        if delim.is_none() {
            while i < n && is_delim(line[i]) {
                i += 1;
            }
            if i >= n {
                break;
            }
        }
        let field;
        if i < n && line[i] == b'"' {
            let start = i + 1;
            let mut j = start;
            while j < n {
                if line[j] == b'"' {
                    if j + 1 < n && line[j + 1] == b'"' {
                        j += 2;
                        continue;
                    }
                    break;
                }
                j += 1;
            }
            field = &line[start..j.min(n)];
            i = (j + 1).min(n);
            // anything after the closing quote up to the delimiter is dropped with the quote
            while i < n && !is_delim(line[i]) {
                i += 1;
            }
        } else {
            let start = i;
            while i < n && !is_delim(line[i]) {
                i += 1;
            }
            field = line[start..i].trim_ascii();
        }
        out.push(field);
        if i >= n {
            break;
        }
        i += 1; // the delimiter
        if i >= n && delim.is_some() {
            out.push(&line[n..]);
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cut(line: &str, d: u8) -> Vec<String> {
        let mut out = Vec::new();
        split_fields(line.as_bytes(), d, &mut out);
        out.iter()
            .map(|f| String::from_utf8_lossy(f).into_owned())
            .collect()
    }

    #[test]
    fn quotes_hold_delimiters_and_are_dropped() {
        assert_eq!(cut("\"1,5\",\"2,25\"", b','), ["1,5", "2,25"]);
        assert_eq!(cut("\"Time\";\"P1, face\";", b';'), ["Time", "P1, face"]);
        assert_eq!(cut(" 1 ; 2 ;; ", b';'), ["1", "2"]);
        assert_eq!(cut(",,,-1e-4,0.5", b','), ["", "", "", "-1e-4", "0.5"]);
        assert_eq!(cut("  \"a b\"   2.5 ", b' '), ["a b", "2.5"]);
        assert_eq!(cut("1\t  2", b' '), ["1", "2"]);
        assert_eq!(
            split_line("\"say \"\"hi\"\"\",2", Some(',')),
            ["say \"hi\"", "2"]
        );
        assert_eq!(split_line("1,5", None), ["1,5"]);
    }
}
