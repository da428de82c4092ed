//! The one reading of a quantity a user typed: a number with its unit (bare numbers are
//! SI), refused outside what is plausible for its input, with a hint when a bare number
//! would be plausible in a prefixed unit (`--length 200: ... did you mean 200mm?`), and
//! remembered as given and as read for the line a person reads back (`given   --length
//! 200mm = 0.2 m`). The command line's model, tube and coupled-bar commands and the Python
//! package's models read their quantities here.

use super::{Key, RequestError, Spelling};
use crate::units::{parse_quantity, Dim};

/// The quantities a front end was given, read in SI and kept as given, for
/// [`Given::line`].
#[derive(Debug, Clone)]
pub struct Given {
    spelling: Spelling,
    read: Vec<String>,
}

impl Given {
    /// Nothing given yet; refusals and the line spell the inputs as `spelling`.
    pub fn new(spelling: Spelling) -> Given {
        Given {
            spelling,
            read: Vec::new(),
        }
    }

    /// `text` for `key` as a quantity of `dim` in SI, refused outside `[lo, hi]`
    /// ([`RequestError::Implausible`]; its unit unread is the parser's own error), and
    /// remembered for [`Given::line`].
    pub fn quantity(
        &mut self,
        key: Key,
        text: &str,
        dim: Dim,
        range: (f64, f64),
    ) -> Result<f64, RequestError> {
        let v = self.read(key, text, dim, range)?;
        let (name, unit) = (self.spelling.name(key), dim.si_unit());
        self.read
            .push(if text.trim().parse::<f64>().is_ok() && v != 0.0 {
                format!("{name} {} = {v} {unit} (a bare number is SI)", text.trim())
            } else {
                format!("{name} {} = {v} {unit}", text.trim())
            });
        Ok(v)
    }

    /// [`Given::quantity`] without remembering it (a quantity the given line has never
    /// shown: an impactor's, a profile's time, the densification strain).
    pub fn read(
        &self,
        key: Key,
        text: &str,
        dim: Dim,
        (lo, hi): (f64, f64),
    ) -> Result<f64, RequestError> {
        let name = self.spelling.name(key);
        // a number alone is SI, infinities and NaN included (a Python float arrives so: it is
        // then refused for its range, not for its spelling)
        let v = match text.trim().parse::<f64>() {
            Ok(x) => x,
            Err(_) => parse_quantity(text, dim)?,
        };
        let unit = dim.si_unit();
        let bare = text.trim().parse::<f64>().is_ok();
        if !(v >= lo && v <= hi) {
            let prefixes: &[(&str, f64)] = match unit {
                "m" => &[("mm", 1e-3), ("cm", 1e-2), ("um", 1e-6)],
                "s" => &[("ms", 1e-3), ("us", 1e-6)],
                "Pa" => &[("MPa", 1e6), ("kPa", 1e3), ("bar", 1e5)],
                "Hz" => &[("kHz", 1e3), ("MHz", 1e6)],
                _ => &[],
            };
            let hint = prefixes
                .iter()
                .find(|(_, k)| bare && v * k >= lo && v * k <= hi)
                .map(|(u, _)| format!("{}{u}", text.trim()));
            return Err(RequestError::Implausible(Box::new(Implausible {
                key: name,
                spelling: self.spelling,
                given: text.to_string(),
                value: v,
                unit,
                range: (lo, hi),
                hint,
                bare,
            })));
        }
        Ok(v)
    }

    /// "given   --length 200mm = 0.2 m; --t-end 10ms = 0.01 s" (None when nothing was given).
    pub fn line(&self) -> Option<String> {
        (!self.read.is_empty()).then(|| format!("given   {}", self.read.join("; ")))
    }
}

/// A quantity outside what is plausible for its input ([`RequestError::Implausible`]):
/// what was given, what it reads as and the range it had to lie in. It says so in the command
/// line's words (its value in exponent form outside 1e-3 to 1e6, the hint, whether bare
/// numbers are SI) or the Python package's shorter form, as each always said it.
#[derive(Debug, Clone, PartialEq)]
pub struct Implausible {
    /// The input as the front end spells it.
    pub key: &'static str,
    /// How the front end spells its inputs.
    pub spelling: Spelling,
    /// What was given, as given.
    pub given: String,
    /// What it reads as, in SI.
    pub value: f64,
    /// The SI unit.
    pub unit: &'static str,
    /// The plausible range, in SI.
    pub range: (f64, f64),
    /// The number with a prefixed unit that would be plausible, when a bare number was
    /// given.
    pub hint: Option<String>,
    /// Whether a bare number (SI) was given.
    pub bare: bool,
}

impl std::fmt::Display for Implausible {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let Implausible {
            key,
            spelling,
            given,
            value: v,
            unit,
            range: (lo, hi),
            hint,
            bare,
        } = self;
        if *spelling == Spelling::Keywords {
            return write!(f, "{key} = {v} {unit}: expected {lo:e} to {hi:e} {unit}");
        }
        let shown = if *v != 0.0 && !(1e-3..1e6).contains(&v.abs()) {
            format!("{v:e}")
        } else {
            v.to_string()
        };
        write!(
            f,
            "{key} {given}: {shown} {unit} lies outside the plausible {lo:e} to {hi:e} {unit}"
        )?;
        if let Some(h) = hint {
            write!(f, "; did you mean {h}?")?;
        }
        if *bare {
            f.write_str(" (bare numbers are SI)")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{LENGTH, TIME};

    /// The reading against numbers worked by hand: a unit taken, a bare number as SI, the
    /// line a person reads back, and a refusal that suggests the unit a bare number missed.
    #[test]
    fn a_quantity_is_read_once_and_read_back() {
        let mut g = Given::new(Spelling::Flags);
        assert_eq!(
            g.quantity(Key::Length, "200mm", LENGTH, (1e-4, 10.0))
                .unwrap(),
            0.2
        );
        assert_eq!(
            g.quantity(Key::TEnd, "0.01", TIME, (1e-9, 10.0)).unwrap(),
            0.01
        );
        assert_eq!(
            g.line().unwrap(),
            "given   --length 200mm = 0.2 m; --t-end 0.01 = 0.01 s (a bare number is SI)"
        );
        let e = g
            .quantity(Key::Length, "200", LENGTH, (1e-4, 10.0))
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "--length 200: 200 m lies outside the plausible 1e-4 to 1e1 m; did you mean 200mm? (bare numbers are SI)"
        );
        let mut k = Given::new(Spelling::Keywords);
        let e = k
            .quantity(Key::TEnd, "20s", TIME, (1e-9, 10.0))
            .unwrap_err();
        assert_eq!(e.to_string(), "t_end = 20 s: expected 1e-9 to 1e1 s");
        assert!(k.line().is_none());
        assert!(crate::error::Failure::from(e).is_bad_input());
    }
}
