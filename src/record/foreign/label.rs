//! A column's header text as a channel name and a unit, and the name made safe.
//!
//! Exports write a column's unit in its header in several ways: `Time/s`, `P1 [kPa]`,
//! `P1 (bar)`, `P1 {V}`, `P1 in kPa`, `Incident (V)`; a unit is taken from the header only when
//! it is one blastlab knows ([`crate::units::signal_unit`]), so `A1 (0.A1)` keeps its label
//! and has no unit from it.

use crate::units::signal_unit;

/// The name part and the unit of a header cell, when it carries a known unit.
pub fn split_label(label: &str) -> (String, Option<String>) {
    let l = label.trim();
    // a bracketed unit at the end: `P1 [kPa]`, `P1 (bar)`, `P1 {V}`
    for (open, close) in [('[', ']'), ('(', ')'), ('{', '}')] {
        if let Some(inner) = l.strip_suffix(close) {
            if let Some(k) = inner.rfind(open) {
                let unit = inner[k + open.len_utf8()..].trim();
                let name = inner[..k].trim();
                if signal_unit(unit).is_some() {
                    return (name.to_string(), Some(unit.to_string()));
                }
            }
        }
    }
    // `Time/s`, `P1/kPa`, `P1 in kPa` (not `Incident bar` nor `P1_bar`: a bar of an SHPB is
    // no unit, so a bare space or underscore never sets one)
    for sep in ["/", " in "] {
        if let Some(k) = l.rfind(sep) {
            let (name, unit) = (l[..k].trim(), l[k + sep.len()..].trim());
            if !name.is_empty() && signal_unit(unit).is_some() && !(sep == "/" && is_ratio(l)) {
                return (name.to_string(), Some(unit.to_string()));
            }
        }
    }
    (l.to_string(), None)
}

/// A header that is itself a ratio unit (`m/m`, `um/m`), not a name over a unit.
fn is_ratio(l: &str) -> bool {
    signal_unit(l).is_some()
}

/// A channel name every layout and command takes (letters, digits, `_`, `-`, `.`, `+`; the
/// record's own rule forbids `,` `/` and surrounding spaces, the outputs' file names want
/// less): every other character (spaces, brackets, commas, non-ASCII letters) becomes `_`,
/// runs of `_` one, none at the ends; `fallback` when nothing is left.
pub fn safe_name(text: &str, fallback: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        let keep = c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '+');
        let c = if keep { c } else { '_' };
        if c == '_' && out.ends_with('_') {
            continue;
        }
        out.push(c);
    }
    let t = out.trim_matches('_');
    if t.is_empty() {
        fallback.to_string()
    } else {
        t.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_in_the_header() {
        let s = |l: &str| {
            let (n, u) = split_label(l);
            (n, u.unwrap_or_default())
        };
        assert_eq!(s("Time/s"), ("Time".into(), "s".into()));
        assert_eq!(s("P1 [kPa]"), ("P1".into(), "kPa".into()));
        assert_eq!(s("P1 (bar)"), ("P1".into(), "bar".into()));
        assert_eq!(s("incident/V"), ("incident".into(), "V".into()));
        assert_eq!(s("Strain (µε)"), ("Strain".into(), "µε".into()));
        assert_eq!(s("P1 in kPa"), ("P1".into(), "kPa".into()));
        assert_eq!(s("Incident bar"), ("Incident bar".into(), "".into()));
        assert_eq!(s("A1 (0.A1)"), ("A1 (0.A1)".into(), "".into()));
        assert_eq!(s("SG_1"), ("SG_1".into(), "".into()));
        assert_eq!(s("um/m"), ("um/m".into(), "".into()));
    }

    #[test]
    fn names_made_safe() {
        assert_eq!(safe_name("P1, face", "CH1"), "P1_face");
        assert_eq!(safe_name("Druck [Düse]", "CH1"), "Druck_D_se");
        assert_eq!(safe_name("  ", "CH3"), "CH3");
        assert_eq!(safe_name("SG-1.a", "CH1"), "SG-1.a");
    }
}
