//! The one rule for names that become paths: shot ids and rod ids, from records, manifests,
//! cache entries and the command line alike (issue 31).
//!
//! A shot id names a folder of `reduce`'s and `campaign`'s outputs (`OUT/ID/`), a page of
//! the report (`REPORT/ID.html`) and the link to it; a rod id names a description file
//! (`RODS/ID.toml`) and a folder of the calibration store. So a name is held to what is safe
//! as all of these on every file system a lab uses, chosen here as a careful lab would name
//! its shots (`F384-L165-low`, `2026-11-20_S3`, `R1`):
//! - 1 to [`MAX_LEN`] characters of ASCII letters, digits and `-`, `_`, `.`, `+`;
//! - starting with a letter or a digit (no `.`, `..` or hidden names, nothing read as a flag)
//!   and not ending in `.` (Windows drops it);
//! - not one of the names blastlab writes beside the shots ([`RESERVED`]: `index` would be
//!   the report's `index.html`, `summary.md` the campaign's summary) nor a Windows device name
//!   (`CON`, `NUL`, `COM1`, ...), compared without case on the part before the first `.`.
//!
//! So no separator, no `:` (a `javascript:` link), no space, quote or angle bracket (the
//! report's HTML) and no control character can reach a path or a link.

#![warn(missing_docs)]

/// The longest name: a path component of 255 bytes leaves room, but a shot's files add
/// suffixes (`ID.html`, `ID.truth.json`) and a store adds dates; 64 is far past any lab's ids.
pub const MAX_LEN: usize = 64;

/// What blastlab itself writes beside the shots' folders and pages: the campaign's
/// `summary.json`/`summary.md`, `calibration/`, `report/`, the report's `index.html`.
pub const RESERVED: &[&str] = &["index", "summary", "calibration", "report"];

/// Windows' reserved device names: a folder of one of them cannot be made there.
const DEVICES: &[&str] = &[
    "con", "prn", "aux", "nul", "com1", "com2", "com3", "com4", "com5", "com6", "com7", "com8",
    "com9", "lpt1", "lpt2", "lpt3", "lpt4", "lpt5", "lpt6", "lpt7", "lpt8", "lpt9",
];

/// Why a name was refused: the name's role ("shot id", "rod id"), the name and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what} {name:?} {problem}")]
pub struct BadName {
    /// The name's role: "shot id", "rod id", "channel name".
    pub what: &'static str,
    /// The name as given.
    pub name: String,
    /// What is wrong with it, in words (the rule it breaks: empty, a separator, a name the
    /// file systems reserve, too long).
    pub problem: String,
}

crate::error::always_bad_input!(BadName);

/// Check `name` against the rule above; `what` names its role in the message.
pub fn check(what: &'static str, name: &str) -> Result<(), BadName> {
    let bad = |problem: String| BadName {
        what,
        name: name.to_string(),
        problem,
    };
    if name.is_empty() {
        return Err(bad("is empty".into()));
    }
    if name.len() > MAX_LEN {
        return Err(bad(format!(
            "is {} characters long; at most {MAX_LEN}",
            name.chars().count()
        )));
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | '+')))
    {
        return Err(bad(format!(
            "holds {c:?}: names are made of ASCII letters, digits and '-', '_', '.', '+'"
        )));
    }
    if !name.starts_with(|c: char| c.is_ascii_alphanumeric()) {
        return Err(bad("must start with a letter or a digit".into()));
    }
    if name.ends_with('.') {
        return Err(bad("must not end with '.'".into()));
    }
    let stem = name.split('.').next().unwrap_or(name).to_ascii_lowercase();
    if RESERVED.contains(&stem.as_str()) {
        return Err(bad(format!(
            "is taken by blastlab's own outputs ({}): choose another",
            RESERVED.join(", ")
        )));
    }
    if DEVICES.contains(&stem.as_str()) {
        return Err(bad("is a device name on Windows: choose another".into()));
    }
    Ok(())
}

/// Whether `name` passes [`check`].
pub fn is_ok(name: &str) -> bool {
    check("name", name).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_labs_names_pass() {
        for n in [
            "S001",
            "F384-L165-low",
            "2026-11-20_S3",
            "R1",
            "D01",
            "shot.3",
            "A+B",
            "indexed",
            "summary2",
            &"a".repeat(MAX_LEN),
        ] {
            assert_eq!(check("shot id", n), Ok(()), "{n}");
        }
    }

    #[test]
    fn names_that_escape_collide_or_inject_are_refused() {
        for (n, why) in [
            ("", "is empty"),
            ("../escaped", "holds '/'"),
            ("/abs", "holds '/'"),
            ("a\\b", "holds '\\\\'"),
            (".hidden", "must start"),
            ("..", "must start"),
            ("-1", "must start"),
            ("javascript:alert(5)", "holds ':'"),
            ("a b", "holds ' '"),
            ("<b>", "holds '<'"),
            ("a\"b", "holds '\"'"),
            ("a\nb", "holds '\\n'"),
            ("a\0b", "holds '\\0'"),
            ("café", "holds 'é'"),
            ("index", "taken"),
            ("INDEX", "taken"),
            ("summary.md", "taken"),
            ("Summary.json", "taken"),
            ("calibration", "taken"),
            ("report", "taken"),
            ("nul", "device"),
            ("COM1.txt", "device"),
            ("shot.", "end with"),
        ] {
            let e = check("shot id", n).expect_err(n);
            assert!(e.to_string().contains(why), "{n:?}: {e}");
            assert!(e.to_string().starts_with("shot id "), "{e}");
        }
        let long = "a".repeat(MAX_LEN + 1);
        assert!(check("rod id", &long)
            .unwrap_err()
            .to_string()
            .contains("65 characters long; at most 64"));
        let huge = "b".repeat(5000);
        assert!(!is_ok(&huge));
    }
}
