//! Quantities with unit suffixes, as typed on the command line: `184mm`, `0.184m`, `1.3MPa`,
//! `64us`, `3.3kPa.s`, `625kHz`, `293K`, `384kg/m3`, or a plain SI number.
//!
//! A unit is a product of factors joined by `.` or `*` (or a space), with `/` dividing by
//! what follows it; each factor is an SI-prefixed base unit with an optional integer
//! exponent (`m3`, `m^3`, `s-1`). The parser works out the dimension of the unit (mass,
//! length, time, temperature) and refuses one that does not fit what the caller asked for,
//! so `184MPa` given as a length is an error, not 184e6 metres.
//!
//! Temperatures: `K` is absolute; `degC`/`°C` (offset 273.15) is accepted only alone, as a
//! temperature.

#![warn(missing_docs)]

use thiserror::Error;

/// Physical dimension as exponents of (mass, length, time, temperature).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dim {
    /// The exponent of mass (kg).
    pub mass: i8,
    /// The exponent of length (m).
    pub length: i8,
    /// The exponent of time (s).
    pub time: i8,
    /// The exponent of temperature (K).
    pub temperature: i8,
}

impl Dim {
    const fn new(mass: i8, length: i8, time: i8, temperature: i8) -> Self {
        Dim {
            mass,
            length,
            time,
            temperature,
        }
    }
    fn mul(self, o: Dim, power: i32) -> Dim {
        let p = power as i8;
        Dim::new(
            self.mass + o.mass * p,
            self.length + o.length * p,
            self.time + o.time * p,
            self.temperature + o.temperature * p,
        )
    }
    /// A short human name of the dimension, for error messages.
    pub fn describe(self) -> &'static str {
        DIMENSIONS
            .iter()
            .find(|d| d.0 == self)
            .map_or("a quantity of another dimension", |d| d.1)
    }
    /// An example value with a unit, for error messages.
    pub fn example(self) -> &'static str {
        DIMENSIONS
            .iter()
            .find(|d| d.0 == self)
            .map_or("1.5", |d| d.2)
    }
    /// The SI unit the value is held in ("" for a plain number).
    pub fn si_unit(self) -> &'static str {
        DIMENSIONS.iter().find(|d| d.0 == self).map_or("", |d| d.3)
    }
}

/// A pure number (a strain, a ratio).
pub const DIMENSIONLESS: Dim = Dim::new(0, 0, 0, 0);
/// m.
pub const LENGTH: Dim = Dim::new(0, 1, 0, 0);
/// s.
pub const TIME: Dim = Dim::new(0, 0, 1, 0);
/// kg.
pub const MASS: Dim = Dim::new(1, 0, 0, 0);
/// K.
pub const TEMPERATURE: Dim = Dim::new(0, 0, 0, 1);
/// Pa (a stress too).
pub const PRESSURE: Dim = Dim::new(1, -1, -2, 0);
/// Pa s (an impulse per area).
pub const IMPULSE: Dim = Dim::new(1, -1, -1, 0);
/// Hz.
pub const FREQUENCY: Dim = Dim::new(0, 0, -1, 0);
/// kg/m^3.
pub const DENSITY: Dim = Dim::new(1, -3, 0, 0);
/// m/s.
pub const VELOCITY: Dim = Dim::new(0, 1, -1, 0);
/// kg/m^2 (an impactor's or a cladding's areal mass).
pub const MASS_PER_AREA: Dim = Dim::new(1, -2, 0, 0);

/// Each named dimension: its description, an example and its SI unit.
const DIMENSIONS: &[(Dim, &str, &str, &str)] = &[
    (DIMENSIONLESS, "a plain number", "1.5", ""),
    (LENGTH, "a length (e.g. 184mm, 0.184m)", "184mm", "m"),
    (TIME, "a time (e.g. 64us, 2ms)", "64us", "s"),
    (
        PRESSURE,
        "a pressure or stress (e.g. 1.3MPa, 350kPa)",
        "1.3MPa",
        "Pa",
    ),
    (
        IMPULSE,
        "an impulse per area (e.g. 3.3kPa.s)",
        "3.3kPa.s",
        "Pa s",
    ),
    (FREQUENCY, "a frequency (e.g. 625kHz)", "625kHz", "Hz"),
    (TEMPERATURE, "a temperature (e.g. 293K)", "293K", "K"),
    (DENSITY, "a density (e.g. 384kg/m3)", "384kg/m3", "kg/m3"),
    (VELOCITY, "a velocity (e.g. 52.6m/s)", "52.6m/s", "m/s"),
    (
        MASS_PER_AREA,
        "a mass per area (e.g. 20kg/m2)",
        "20kg/m2",
        "kg/m2",
    ),
    (MASS, "a mass (e.g. 1.46kg)", "1.46kg", "kg"),
];

/// Why a quantity did not parse.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum UnitError {
    /// The text does not start with a number.
    #[error("{text:?}: expected a number with an optional unit suffix, e.g. {example}")]
    NotANumber {
        /// What was given.
        text: String,
        /// A quantity of the dimension asked for, as it may be written.
        example: &'static str,
    },
    /// The number is NaN or infinite.
    #[error("{text:?}: the number is not finite")]
    NotFinite {
        /// What was given.
        text: String,
    },
    /// A factor of the unit is not a known unit.
    #[error("{text:?}: unknown unit {unit:?}; expected {expected}")]
    UnknownUnit {
        /// What was given.
        text: String,
        /// The factor no unit has.
        unit: String,
        /// The dimension asked for, with examples.
        expected: &'static str,
    },
    /// The unit is known but measures something else.
    #[error("{text:?}: the unit {unit:?} is not {expected}")]
    WrongDimension {
        /// What was given.
        text: String,
        /// The unit as written.
        unit: String,
        /// The dimension asked for, with examples.
        expected: &'static str,
    },
}

crate::error::always_bad_input!(UnitError);

/// Base units: symbol, scale to SI, dimension. Longest symbols are tried first by the
/// prefix split, so `Pa` is never read as peta-annum and `min` never as milli-inch.
const BASE_UNITS: &[(&str, f64, Dim)] = &[
    ("m", 1.0, LENGTH),
    ("s", 1.0, TIME),
    ("g", 1e-3, MASS),
    ("K", 1.0, TEMPERATURE),
    ("Pa", 1.0, PRESSURE),
    ("bar", 1e5, PRESSURE),
    ("psi", 6_894.757_293_168_361, PRESSURE),
    ("atm", 101_325.0, PRESSURE),
    ("Hz", 1.0, FREQUENCY),
    ("N", 1.0, Dim::new(1, 1, -2, 0)),
    ("J", 1.0, Dim::new(1, 2, -2, 0)),
    ("W", 1.0, Dim::new(1, 2, -3, 0)),
    ("min", 60.0, TIME),
    ("h", 3600.0, TIME),
    ("in", 0.0254, LENGTH),
    ("ft", 0.3048, LENGTH),
    ("t", 1000.0, MASS),
    ("lb", 0.453_592_37, MASS),
];

/// Units that take no prefix (a prefixed `min`, `in`, `ft`, `h`, `t`, `psi`, `atm` would be
/// misread far more often than meant).
const UNPREFIXED: &[&str] = &["min", "h", "in", "ft", "t", "lb", "psi", "atm"];

const PREFIXES: &[(&str, f64)] = &[
    ("G", 1e9),
    ("M", 1e6),
    ("k", 1e3),
    ("h", 1e2),
    ("c", 1e-2),
    ("m", 1e-3),
    ("u", 1e-6),
    ("µ", 1e-6),
    ("μ", 1e-6),
    ("n", 1e-9),
    ("p", 1e-12),
];

fn example_for(dim: Dim) -> &'static str {
    dim.example()
}

/// One factor (`kPa`, `m3`, `s^-1`) -> (scale, dimension), or None if unknown.
fn parse_factor(factor: &str) -> Option<(f64, Dim)> {
    let (sym, power) = split_power(factor)?;
    let (scale, dim) = parse_symbol(sym)?;
    Some((scale.powi(power), DIMENSIONLESS.mul(dim, power)))
}

fn split_power(factor: &str) -> Option<(&str, i32)> {
    let body = factor.trim_end_matches(|c: char| c.is_ascii_digit() || c == '-' || c == '^');
    let tail = &factor[body.len()..];
    if body.is_empty() {
        return None;
    }
    let tail = tail.strip_prefix('^').unwrap_or(tail);
    let power = if tail.is_empty() {
        1
    } else {
        tail.parse::<i32>().ok()?
    };
    if power == 0 || power.abs() > 4 {
        return None;
    }
    Some((body, power))
}

fn parse_symbol(sym: &str) -> Option<(f64, Dim)> {
    if let Some(&(_, s, d)) = BASE_UNITS.iter().find(|(b, _, _)| *b == sym) {
        return Some((s, d));
    }
    for (p, ps) in PREFIXES {
        if let Some(rest) = sym.strip_prefix(p) {
            if UNPREFIXED.contains(&rest) {
                continue;
            }
            if let Some(&(_, s, d)) = BASE_UNITS.iter().find(|(b, _, _)| *b == rest) {
                return Some((ps * s, d));
            }
        }
    }
    None
}

/// Split `text` into the leading number and the unit text after it.
fn split_number(text: &str) -> (&str, &str) {
    let bytes = text.as_bytes();
    let mut i = 0;
    if i < bytes.len() && (bytes[i] == b'+' || bytes[i] == b'-') {
        i += 1;
    }
    while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
        i += 1;
    }
    // exponent: only when followed by a digit (so `1e` stays a number 1 with unit `e`)
    if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
        let mut j = i + 1;
        if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
            j += 1;
        }
        if j < bytes.len() && bytes[j].is_ascii_digit() {
            while j < bytes.len() && bytes[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    (&text[..i], &text[i..])
}

/// Parse the unit part alone: returns (scale to SI, dimension, offset for temperatures).
fn parse_unit(unit: &str) -> Option<(f64, Dim, f64)> {
    match unit {
        "" => return Some((1.0, DIMENSIONLESS, 0.0)),
        "degC" | "°C" | "C" => return Some((1.0, TEMPERATURE, 273.15)),
        "%" => return Some((0.01, DIMENSIONLESS, 0.0)),
        _ => {}
    }
    let mut scale = 1.0;
    let mut dim = DIMENSIONLESS;
    // "a/b.c" means a / (b c): everything after the first '/' divides.
    let (num, den) = match unit.split_once('/') {
        Some((n, d)) => (n, Some(d)),
        None => (unit, None),
    };
    let factors = |s: &'_ str| -> Vec<String> {
        s.split(['.', '*', ' ', '·'])
            .filter(|f| !f.is_empty())
            .map(str::to_string)
            .collect()
    };
    let nf = factors(num);
    if nf.is_empty() && num != "1" && !num.is_empty() {
        return None;
    }
    for f in nf {
        if f == "1" {
            continue;
        }
        let (s, d) = parse_factor(&f)?;
        scale *= s;
        dim = dim.mul(d, 1);
    }
    if let Some(den) = den {
        let df = factors(den);
        if df.is_empty() || den.contains('/') {
            return None;
        }
        for f in df {
            let (s, d) = parse_factor(&f)?;
            scale /= s;
            dim = dim.mul(d, -1);
        }
    }
    Some((scale, dim, 0.0))
}

/// Parse `text` as a quantity of dimension `expected`, returning its SI value.
///
/// ```
/// use blastlab::units::{parse_quantity, LENGTH, PRESSURE, IMPULSE, DENSITY};
/// assert!((parse_quantity("184mm", LENGTH).unwrap() - 0.184).abs() < 1e-15);
/// assert_eq!(parse_quantity("1.3MPa", PRESSURE).unwrap(), 1.3e6);
/// assert!((parse_quantity("3.3kPa.s", IMPULSE).unwrap() - 3300.0).abs() < 1e-9);
/// assert_eq!(parse_quantity("384kg/m3", DENSITY).unwrap(), 384.0);
/// assert!(parse_quantity("184MPa", LENGTH).is_err());
/// ```
pub fn parse_quantity(text: &str, expected: Dim) -> Result<f64, UnitError> {
    let t = text.trim();
    let (num, unit) = split_number(t);
    let example = example_for(expected);
    let value: f64 = num.parse().map_err(|_| UnitError::NotANumber {
        text: text.to_string(),
        example,
    })?;
    if !value.is_finite() {
        return Err(UnitError::NotFinite {
            text: text.to_string(),
        });
    }
    let unit = unit.trim();
    let Some((scale, dim, offset)) = parse_unit(unit) else {
        return Err(UnitError::UnknownUnit {
            text: text.to_string(),
            unit: unit.to_string(),
            expected: expected.describe(),
        });
    };
    // A plain number is taken as SI in whatever dimension was asked for.
    if unit.is_empty() {
        return Ok(value);
    }
    if dim != expected {
        return Err(UnitError::WrongDimension {
            text: text.to_string(),
            unit: unit.to_string(),
            expected: expected.describe(),
        });
    }
    let si = value * scale + offset;
    if !si.is_finite() {
        return Err(UnitError::NotFinite {
            text: text.to_string(),
        });
    }
    Ok(si)
}

/// A calendar date `YYYY-MM-DD` (the month 1-12, the day within the month, leap years
/// counted): what a calibration file is named by.
pub fn is_date(d: &str) -> bool {
    let b = d.as_bytes();
    if b.len() != 10 || b[4] != b'-' || b[7] != b'-' {
        return false;
    }
    let num = |r: std::ops::Range<usize>| d.get(r).and_then(|x| x.parse::<u32>().ok());
    let (Some(y), Some(m), Some(day)) = (num(0..4), num(5..7), num(8..10)) else {
        return false;
    };
    if !d
        .bytes()
        .enumerate()
        .all(|(i, c)| i == 4 || i == 7 || c.is_ascii_digit())
    {
        return false;
    }
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let days = match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => return false,
    };
    (1..=days).contains(&day)
}

/// What a recorded channel's unit measures: the DAQ's volts, a physical pressure or strain a
/// transducer's own software already converted to, a time axis, or another physical quantity
/// kept as it is (an accelerometer's g, a load cell's N).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SignalQuantity {
    /// The DAQ's volts (V, mV, uV).
    Voltage,
    /// A pressure or stress already converted (Pa, kPa, MPa, bar, psi).
    Pressure,
    /// A strain already converted (strain, microstrain, %).
    Strain,
    /// A time axis (s, ms, us).
    Time,
    /// Another physical quantity, kept as read.
    Other,
}

/// A channel unit recognised by [`signal_unit`]: what it measures and its factor to the SI
/// unit (`V`, `Pa`, strain as a plain ratio, `s`; 1 for [`SignalQuantity::Other`], which is
/// kept as read).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignalUnit {
    /// What the unit measures.
    pub quantity: SignalQuantity,
    /// The factor from the unit to SI (1 for [`SignalQuantity::Other`]).
    pub to_si: f64,
    /// The SI unit the samples are turned into (`V`, `Pa`, `strain`, `s`), or the unit as
    /// written for another quantity.
    pub si: &'static str,
}

/// Strain spellings of gauge amplifiers and exports: ratio, micro- and milli-strain.
const STRAIN_UNITS: &[(&str, f64)] = &[
    ("strain", 1.0),
    ("m/m", 1.0),
    ("mm/mm", 1.0),
    ("ε", 1.0),
    ("mm/m", 1e-3),
    ("ue", 1e-6),
    ("uε", 1e-6),
    ("µε", 1e-6),
    ("με", 1e-6),
    ("µe", 1e-6),
    ("μe", 1e-6),
    ("um/m", 1e-6),
    ("µm/m", 1e-6),
    ("μm/m", 1e-6),
    ("microstrain", 1e-6),
    ("ustrain", 1e-6),
    ("µstrain", 1e-6),
    ("μstrain", 1e-6),
];

/// Units of other quantities a lab's channels carry, kept as read (never converted, never
/// taken for volts).
const OTHER_UNITS: &[&str] = &[
    "-", "1", "%", "A", "mA", "N", "kN", "g", "m/s2", "m/s^2", "m/s", "m", "mm", "um", "µm", "K",
    "degC", "°C", "Hz", "counts", "count", "LSB", "Ohm", "Ω",
];

/// The unit `text` of a recorded channel (a header cell, a units row, a file's property), or
/// None when it is not one blastlab knows. Voltage: `V`, `mV`, `uV`/`µV`, `kV`; pressure: any
/// prefixed `Pa`, `bar`/`mbar`, `psi`, `atm` (1 psi = 6894.757 Pa, 1 atm = 101 325 Pa);
/// strain: `strain`, `m/m`, `mm/m`, `ue`, `µε`, `um/m`, `microstrain`; time: `s`, `ms`,
/// `us`, `ns`, `min`.
///
/// ```
/// use blastlab::units::{signal_unit, SignalQuantity};
/// let kpa = signal_unit("kPa").unwrap();
/// assert_eq!((kpa.quantity, kpa.to_si), (SignalQuantity::Pressure, 1e3));
/// assert!((signal_unit("psi").unwrap().to_si - 6894.757).abs() < 1e-3);
/// assert_eq!(signal_unit("µε").unwrap().to_si, 1e-6);
/// assert_eq!(signal_unit("mV").unwrap().quantity, SignalQuantity::Voltage);
/// assert!(signal_unit("furlong").is_none());
/// ```
pub fn signal_unit(text: &str) -> Option<SignalUnit> {
    let u = text.trim();
    let unit = |quantity, to_si, si| {
        Some(SignalUnit {
            quantity,
            to_si,
            si,
        })
    };
    match u {
        "" => return None,
        "V" | "v" | "Volt" | "volt" | "Volts" | "volts" => {
            return unit(SignalQuantity::Voltage, 1.0, "V")
        }
        "mV" => return unit(SignalQuantity::Voltage, 1e-3, "V"),
        "uV" | "µV" | "μV" => return unit(SignalQuantity::Voltage, 1e-6, "V"),
        "kV" => return unit(SignalQuantity::Voltage, 1e3, "V"),
        _ => {}
    }
    if let Some(&(_, f)) = STRAIN_UNITS.iter().find(|(s, _)| s.eq_ignore_ascii_case(u)) {
        return unit(SignalQuantity::Strain, f, "strain");
    }
    if let Some(&o) = OTHER_UNITS.iter().find(|o| **o == u) {
        return unit(SignalQuantity::Other, 1.0, o);
    }
    // a number before the unit, as the command line's parser takes it; a plain number (no
    // unit) was excluded above
    let q = format!("1{u}");
    if let Ok(pa) = parse_quantity(&q, PRESSURE) {
        return unit(SignalQuantity::Pressure, pa, "Pa");
    }
    if let Ok(s) = parse_quantity(&q, TIME) {
        return unit(SignalQuantity::Time, s, "s");
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn issue_examples() {
        assert_relative_eq!(parse_quantity("184mm", LENGTH).unwrap(), 0.184);
        assert_relative_eq!(parse_quantity("0.184m", LENGTH).unwrap(), 0.184);
        assert_relative_eq!(parse_quantity("1.3MPa", PRESSURE).unwrap(), 1.3e6);
        assert_relative_eq!(parse_quantity("64us", TIME).unwrap(), 64e-6);
        assert_relative_eq!(parse_quantity("3.3kPa.s", IMPULSE).unwrap(), 3300.0);
        assert_relative_eq!(parse_quantity("625kHz", FREQUENCY).unwrap(), 625e3);
        assert_relative_eq!(parse_quantity("293K", TEMPERATURE).unwrap(), 293.0);
        assert_relative_eq!(parse_quantity("384kg/m3", DENSITY).unwrap(), 384.0);
        assert_relative_eq!(parse_quantity("0.25", LENGTH).unwrap(), 0.25);
        assert_relative_eq!(parse_quantity("-2.5e-3", PRESSURE).unwrap(), -2.5e-3);
    }

    #[test]
    fn other_spellings() {
        assert_relative_eq!(parse_quantity("64 µs", TIME).unwrap(), 64e-6);
        assert_relative_eq!(parse_quantity("3.3 kPa*s", IMPULSE).unwrap(), 3300.0);
        assert_relative_eq!(parse_quantity("3.3kPa.ms", IMPULSE).unwrap(), 3.3);
        assert_relative_eq!(parse_quantity("0.384g/cm3", DENSITY).unwrap(), 384.0);
        assert_relative_eq!(parse_quantity("2bar", PRESSURE).unwrap(), 2e5);
        assert_relative_eq!(parse_quantity("1250000 Hz", FREQUENCY).unwrap(), 1.25e6);
        assert_relative_eq!(parse_quantity("20degC", TEMPERATURE).unwrap(), 293.15);
        assert_relative_eq!(parse_quantity("52.6m/s", VELOCITY).unwrap(), 52.6);
        assert_relative_eq!(parse_quantity("20kg/m2", MASS_PER_AREA).unwrap(), 20.0);
        assert_relative_eq!(parse_quantity("1e3m", LENGTH).unwrap(), 1000.0);
        assert_relative_eq!(parse_quantity("2min", TIME).unwrap(), 120.0);
        assert_relative_eq!(parse_quantity("5kg.m^-3", DENSITY).unwrap(), 5.0);
    }

    #[test]
    fn refusals() {
        assert!(matches!(
            parse_quantity("184MPa", LENGTH),
            Err(UnitError::WrongDimension { .. })
        ));
        assert!(matches!(
            parse_quantity("12 furlongs", LENGTH),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("mm", LENGTH),
            Err(UnitError::NotANumber { .. })
        ));
        assert!(matches!(
            parse_quantity("inf", LENGTH),
            Err(UnitError::NotANumber { .. })
        ));
        assert!(matches!(
            parse_quantity("1e400", LENGTH),
            Err(UnitError::NotFinite { .. })
        ));
        assert!(parse_quantity("3kPa/s/m", IMPULSE).is_err());
        let msg = parse_quantity("3zz", PRESSURE).unwrap_err().to_string();
        assert!(msg.contains("\"zz\"") && msg.contains("pressure"), "{msg}");
    }
}
