//! The bytes of a text export as `\n`-ended UTF-8 lines: what a spreadsheet's or a Windows
//! program's save leaves beside the plain case.
//!
//! - UTF-8 (with or without a byte-order mark), LF or CRLF: streamed as it is.
//! - UTF-16 (LE or BE, by its byte-order mark, or without one by the zero bytes of ASCII
//!   text at every other place): decoded whole to UTF-8, with a note.
//! - CR-only line ends (a classic Mac or spreadsheet re-save): each CR made a line end, with
//!   a note. A file that mixes CR-only with LF ends keeps LF as the line end.
//!
//! Bytes that are not UTF-8 inside a line (a Latin-1, Windows-1252 or GBK header written by a
//! localised program) are read line by line in `read_line` (the head's reader): as Windows-1252 text,
//! with a note naming the line; a number is never read from such bytes.

use std::fs::File;
use std::io::{BufRead, BufReader, Cursor, Read};

/// A text export opened for reading: its lines, how its bytes were decoded, the notes.
pub struct Source {
    pub reader: Box<dyn BufRead + Send>,
    /// `utf-8`, `utf-16le` or `utf-16be`.
    pub encoding: &'static str,
    pub notes: Vec<String>,
}

/// How the first bytes `head` say the text is encoded.
fn utf16_order(head: &[u8]) -> Option<bool> {
    match head {
        [0xFF, 0xFE, ..] => return Some(true),
        [0xFE, 0xFF, ..] => return Some(false),
        _ => {}
    }
    // ASCII text in UTF-16 without a mark: a zero byte at every odd (LE) or even (BE) place
    let n = head.len().min(4096) & !1;
    if n < 16 {
        return None;
    }
    let (mut zero_odd, mut zero_even) = (0usize, 0usize);
    for pair in head[..n].chunks_exact(2) {
        zero_even += usize::from(pair[0] == 0);
        zero_odd += usize::from(pair[1] == 0);
    }
    let half = n / 2;
    if zero_odd * 10 >= half * 9 && zero_even * 10 <= half {
        Some(true)
    } else if zero_even * 10 >= half * 9 && zero_odd * 10 <= half {
        Some(false)
    } else {
        None
    }
}

/// Is `head` UTF-16 text (what [`open`] decodes)?
pub fn is_utf16(head: &[u8]) -> bool {
    utf16_order(head).is_some()
}

/// UTF-16 bytes as UTF-8 (a lone surrogate as U+FFFD), the byte-order mark dropped.
fn decode_utf16(bytes: &[u8], little: bool) -> (Vec<u8>, bool) {
    let units = bytes.chunks_exact(2).map(|p| {
        if little {
            u16::from_le_bytes([p[0], p[1]])
        } else {
            u16::from_be_bytes([p[0], p[1]])
        }
    });
    let mut lossy = false;
    let text: String = char::decode_utf16(units)
        .map(|r| {
            r.unwrap_or_else(|_| {
                lossy = true;
                char::REPLACEMENT_CHARACTER
            })
        })
        .collect();
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    (text.as_bytes().to_vec(), lossy)
}

/// Open `path` as lines of text (the module's doc says how).
pub fn open(path: &std::path::Path) -> std::io::Result<Source> {
    let mut file = File::open(path)?;
    let mut head = vec![0u8; 1 << 16];
    let mut got = 0;
    while got < head.len() {
        let n = file.read(&mut head[got..])?;
        if n == 0 {
            break;
        }
        got += n;
    }
    head.truncate(got);
    if let Some(little) = utf16_order(&head) {
        let mut all = head;
        file.read_to_end(&mut all)?;
        let (text, lossy) = decode_utf16(&all, little);
        let mut notes = vec![format!(
            "the text is UTF-16 ({}), decoded to UTF-8",
            if little {
                "little-endian"
            } else {
                "big-endian"
            }
        )];
        if lossy {
            notes.push("the UTF-16 text holds unpaired surrogates, read as U+FFFD".into());
        }
        let src = Source {
            reader: Box::new(Cursor::new(text)),
            encoding: if little { "utf-16le" } else { "utf-16be" },
            notes,
        };
        return cr_only(src);
    }
    let cr_only_head =
        memchr::memchr(b'\r', &head).is_some() && memchr::memchr(b'\n', &head).is_none();
    if cr_only_head {
        let mut all = head;
        file.read_to_end(&mut all)?;
        for b in all.iter_mut() {
            if *b == b'\r' {
                *b = b'\n';
            }
        }
        return Ok(Source {
            reader: Box::new(Cursor::new(all)),
            encoding: "utf-8",
            notes: vec!["lines end with CR only (a spreadsheet's or classic Mac save); each CR read as a line end".into()],
        });
    }
    let reader = Cursor::new(head).chain(file);
    Ok(Source {
        reader: Box::new(BufReader::with_capacity(1 << 18, reader)),
        encoding: "utf-8",
        notes: Vec::new(),
    })
}

/// A decoded UTF-16 text whose lines end with CR only: the same treatment as the bytes'.
fn cr_only(mut src: Source) -> std::io::Result<Source> {
    let mut text = Vec::new();
    src.reader.read_to_end(&mut text)?;
    if memchr::memchr(b'\r', &text).is_some() && memchr::memchr(b'\n', &text).is_none() {
        for b in text.iter_mut() {
            if *b == b'\r' {
                *b = b'\n';
            }
        }
        src.notes
            .push("lines end with CR only; each CR read as a line end".into());
    }
    src.reader = Box::new(Cursor::new(text));
    Ok(src)
}

/// A line's bytes as text: UTF-8 when they are, else each byte as Windows-1252 (Latin-1's
/// superset, what localised Windows programs write; a GBK pair reads as two Latin
/// letters). The bool says whether the bytes were not UTF-8.
pub fn line_text(bytes: &[u8]) -> (String, bool) {
    match std::str::from_utf8(bytes) {
        Ok(s) => (s.to_string(), false),
        Err(_) => (bytes.iter().map(|&b| windows_1252(b)).collect(), true),
    }
}

/// One byte as Windows-1252.
fn windows_1252(b: u8) -> char {
    const HIGH: [char; 32] = [
        '€', '\u{81}', '‚', 'ƒ', '„', '…', '†', '‡', 'ˆ', '‰', 'Š', '‹', 'Œ', '\u{8d}', 'Ž',
        '\u{8f}', '\u{90}', '‘', '’', '“', '”', '•', '–', '—', '˜', '™', 'š', '›', 'œ', '\u{9d}',
        'ž', 'Ÿ',
    ];
    match b {
        0x80..=0x9F => HIGH[(b - 0x80) as usize],
        _ => b as char,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_is_told_by_its_mark_or_its_zero_bytes() {
        let le: Vec<u8> = "Time;P1\n0;1\n0.1;2\n"
            .encode_utf16()
            .flat_map(u16::to_le_bytes)
            .collect();
        assert_eq!(utf16_order(&le), Some(true));
        let be: Vec<u8> = "\u{feff}Time;P1\n0;1\n0.1;2\n"
            .encode_utf16()
            .flat_map(u16::to_be_bytes)
            .collect();
        assert_eq!(utf16_order(&be), Some(false));
        assert_eq!(decode_utf16(&be, false).0, b"Time;P1\n0;1\n0.1;2\n");
        assert_eq!(utf16_order(b"Time;P1\n0;1\n0.1;2\n"), None);
    }

    #[test]
    fn latin1_bytes_read_as_windows_1252() {
        // "µV" in Latin-1 and "€" in Windows-1252
        assert_eq!(line_text(&[0xB5, b'V']), ("µV".to_string(), true));
        assert_eq!(line_text(&[0x80]), ("€".to_string(), true));
        assert_eq!(line_text("µV".as_bytes()), ("µV".to_string(), false));
    }
}
