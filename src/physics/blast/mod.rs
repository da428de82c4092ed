//! Air-blast loads of a threat: a charge of high explosive at a standoff.
//!
//! The Kingery-Bulmash parameters of a TNT burst (arrival time, incident and normally
//! reflected overpressure and impulse, positive-phase duration, shock-front speed) at the
//! scaled distance `Z = R / W^(1/3)` (m/kg^(1/3)), from
//! - a hemispherical **surface** burst: Swisdak's simplified fits ([`swisdak`], the form
//!   UFC 3-340-02 Fig 2-15 plots), valid for 0.2 <= Z <= 40;
//! - a spherical **free-air** burst: Kingery and Bulmash's original fits
//!   ([`kingery_bulmash`], UFC 3-340-02 Fig 2-7), valid for 0.147 <= Z <= 40.
//!
//! Outside those ranges the polynomials are not data and a threat is refused with the range.
//! Another explosive is replaced by its TNT equivalents ([`tnt`]): the pressure-equivalent
//! mass for the peak overpressures, the arrival and the shock speed, the impulse-equivalent
//! mass for the impulses and the duration (Z and the W^(1/3) scaling of each from its own
//! mass).
//!
//! The seed's design method (Ch. 6) loads the cladding with the reflected pulse at its face:
//! [`Threat::reflected_pulse`] is the Friedlander `Pr (1 - t/td) exp(-b t/td)` with the
//! reflected peak, the positive-phase duration and `b` solved so its impulse is the
//! reflected impulse (Eq 6.x's pulse is the normally reflected one; oblique incidence is not
//! modelled). Standard sea-level air ahead of the shock (101.325 kPa, 340.3 m/s), as the
//! fits assume.

pub mod fit;
pub mod kingery_bulmash;
pub mod swisdak;
pub mod tnt;

use crate::physics::load::Load;
use fit::Curve;
pub use tnt::{explosive, Explosive, EXPLOSIVES};

/// Ambient pressure of the fits (standard sea level), Pa.
pub const P_AMBIENT: f64 = 101_325.0;
/// Ambient speed of sound of the fits (standard sea level, 15 C), m/s.
pub const C_AMBIENT: f64 = 340.3;

/// How the charge sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Burst {
    /// A hemispherical charge on the ground (the usual threat: a vehicle or a bag).
    Surface,
    /// A spherical charge in free air, far from any surface.
    FreeAir,
}

impl Burst {
    pub fn parse(text: &str) -> Option<Burst> {
        match text.trim().to_ascii_lowercase().as_str() {
            "surface" | "hemispherical" | "ground" => Some(Burst::Surface),
            "free-air" | "freeair" | "air" | "spherical" => Some(Burst::FreeAir),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Burst::Surface => "surface",
            Burst::FreeAir => "free-air",
        }
    }

    /// The scaled distances over which every parameter of the burst is fitted.
    pub fn range(self) -> (f64, f64) {
        let curves = self.curves();
        let ranges = [
            curves.incident_pressure.range(),
            curves.reflected_pressure.range(),
            curves.incident_impulse.range(),
            curves.reflected_impulse.range(),
            curves.arrival.range(),
            curves.duration.range(),
        ];
        let mut lo = ranges.iter().map(|r| r.0).fold(0.0, f64::max);
        let mut hi = ranges.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
        if let Some(u) = curves.shock_speed {
            lo = lo.max(u.range().0);
            hi = hi.min(u.range().1);
        }
        (lo, hi)
    }

    fn curves(self) -> Curves {
        match self {
            Burst::Surface => Curves {
                incident_pressure: swisdak::INCIDENT_PRESSURE,
                reflected_pressure: swisdak::REFLECTED_PRESSURE,
                incident_impulse: swisdak::INCIDENT_IMPULSE,
                reflected_impulse: swisdak::REFLECTED_IMPULSE,
                arrival: swisdak::ARRIVAL,
                duration: swisdak::DURATION,
                shock_speed: Some(swisdak::SHOCK_SPEED),
            },
            Burst::FreeAir => Curves {
                incident_pressure: kingery_bulmash::INCIDENT_PRESSURE,
                reflected_pressure: kingery_bulmash::REFLECTED_PRESSURE,
                incident_impulse: kingery_bulmash::INCIDENT_IMPULSE,
                reflected_impulse: kingery_bulmash::REFLECTED_IMPULSE,
                arrival: kingery_bulmash::ARRIVAL,
                duration: kingery_bulmash::DURATION,
                shock_speed: None,
            },
        }
    }
}

struct Curves {
    incident_pressure: Curve,
    reflected_pressure: Curve,
    incident_impulse: Curve,
    reflected_impulse: Curve,
    arrival: Curve,
    duration: Curve,
    shock_speed: Option<Curve>,
}

/// Why a threat was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BlastError {
    #[error("{spec:?}: {problem}; expected CHARGE@STANDOFF, e.g. 100kg@20m or 5kg-C4@3m")]
    Spec { spec: String, problem: String },
    #[error("unknown explosive {name:?}; known: {known}")]
    UnknownExplosive { name: String, known: String },
    #[error("a {burst} burst at scaled distance Z = {z:.4} m/kg^(1/3) ({which}) is outside the Kingery-Bulmash fits' range {lo} to {hi} m/kg^(1/3); {hint}")]
    OutOfRange {
        burst: &'static str,
        which: &'static str,
        z: f64,
        lo: f64,
        hi: f64,
        hint: String,
    },
}

crate::error::always_bad_input!(BlastError);

/// A charge at a standoff.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Threat {
    /// Mass of explosive, kg.
    pub mass_kg: f64,
    pub explosive: &'static Explosive,
    /// Distance from the charge's centre to the loaded face, m.
    pub standoff_m: f64,
    pub burst: Burst,
}

/// The blast a threat puts on a face, SI units.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BlastParameters {
    /// TNT mass equivalent for pressures and for impulses, kg.
    pub tnt_pressure_kg: f64,
    pub tnt_impulse_kg: f64,
    /// Z of the pressure-equivalent and of the impulse-equivalent charge, m/kg^(1/3).
    pub scaled_distance: f64,
    pub scaled_distance_impulse: f64,
    pub arrival_s: f64,
    pub incident_overpressure_pa: f64,
    pub reflected_overpressure_pa: f64,
    pub incident_impulse_pa_s: f64,
    pub reflected_impulse_pa_s: f64,
    pub positive_duration_s: f64,
    pub shock_speed_m_s: f64,
    /// Where the shock speed came from: "fit" (Swisdak's) or "rankine-hugoniot".
    pub shock_speed_from: &'static str,
}

/// The normally reflected pulse as a Friedlander with the threat's peak and impulse.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ReflectedPulse {
    pub peak_pa: f64,
    pub duration_s: f64,
    pub b: f64,
    /// The pulse's own impulse (equal to the reflected impulse to round-off).
    pub impulse_pa_s: f64,
    /// The fitted positive phase when the Friedlander could not hold the impulse within it
    /// (`Pr td / Ir <= 2`: fuller than a triangle) and the duration was lengthened to the
    /// triangle's `2 Ir / Pr` (b = 0), keeping the peak and the impulse.
    pub fitted_duration_s: Option<f64>,
}

impl ReflectedPulse {
    pub fn load(&self) -> Load {
        Load::Friedlander {
            p: self.peak_pa,
            td: self.duration_s,
            b: self.b,
        }
    }
}

/// Shock-front speed of an incident overpressure in ideal air (gamma = 1.4): the normal
/// shock's Rankine-Hugoniot relation `U = c0 sqrt(1 + 6 ps / (7 p0))`.
pub fn rankine_hugoniot_speed(ps: f64) -> f64 {
    C_AMBIENT * (1.0 + 6.0 * ps / (7.0 * P_AMBIENT)).sqrt()
}

/// Normal reflection of an incident overpressure in ideal air (gamma = 1.4):
/// `pr = 2 ps (7 p0 + 4 ps) / (7 p0 + ps)` (the factor runs from 2 for a weak shock to 8).
pub fn ideal_reflected(ps: f64) -> f64 {
    2.0 * ps * (7.0 * P_AMBIENT + 4.0 * ps) / (7.0 * P_AMBIENT + ps)
}

/// `b` of the Friedlander `p (1 - t/td) exp(-b t/td)` whose positive-phase impulse is
/// `impulse`, or `None` when no `b >= 0` gives it (`impulse >= p td / 2`, a pulse fuller than
/// a triangle, or one so thin that b would pass 1000).
pub fn friedlander_decay(p: f64, td: f64, impulse: f64) -> Option<f64> {
    let target = impulse / (p * td);
    let shape = |b: f64| Load::Friedlander { p: 1.0, td: 1.0, b }.impulse(1.0);
    if !(target > shape(1e3) && target < 0.5) {
        return None;
    }
    Some(crate::numerics::optimize::bisect(
        |b| shape(b) - target,
        0.0,
        1e3,
    ))
}

impl Threat {
    /// `CHARGE@STANDOFF`: `100kg@20m`, `5kg-C4@3m`, `220lb-TNT@50ft` (a mass with its unit,
    /// optionally `-EXPLOSIVE`, then `@` and a length). The burst is given apart.
    pub fn parse(spec: &str, burst: Burst) -> Result<Threat, BlastError> {
        Threat::parse_naming(spec, burst, None)
    }

    /// [`Threat::parse`] with the explosive also given apart (`--explosive`): used when the
    /// spec names none, refused when it names another.
    pub fn parse_naming(
        spec: &str,
        burst: Burst,
        named: Option<&str>,
    ) -> Result<Threat, BlastError> {
        use crate::units::{parse_quantity, LENGTH, MASS};
        let bad = |problem: String| BlastError::Spec {
            spec: spec.to_string(),
            problem,
        };
        let (charge, standoff) = spec
            .split_once('@')
            .ok_or_else(|| bad("no '@' between the charge and the standoff".into()))?;
        let standoff_m = parse_quantity(standoff.trim(), LENGTH).map_err(|e| bad(e.to_string()))?;
        // the mass is the longest head that reads as a mass: "1e-3kg-C4" splits after "kg"
        let charge = charge.trim();
        let mut split = None;
        if let Ok(m) = parse_quantity(charge, MASS) {
            split = Some((m, named.unwrap_or("TNT")));
        } else {
            for (k, _) in charge.match_indices('-') {
                if let Ok(m) = parse_quantity(&charge[..k], MASS) {
                    split = Some((m, &charge[k + 1..]));
                    break;
                }
            }
        }
        let (mass_kg, name) = split.ok_or_else(|| {
            bad(format!(
                "{charge:?} is not a mass with its unit (e.g. 100kg), optionally followed by -EXPLOSIVE"
            ))
        })?;
        if !(MASS_RANGE_KG.0..=MASS_RANGE_KG.1).contains(&mass_kg) {
            return Err(bad(format!(
                "the charge must be {} g to {} t (got {} kg)",
                MASS_RANGE_KG.0 * 1e3,
                MASS_RANGE_KG.1 / 1e3,
                fmt_short(mass_kg)
            )));
        }
        if let Some(other) = named {
            // "5kg-C4@3m --explosive PETN": say which one is meant rather than pick
            let canonical = |n: &str| tnt::explosive(n).map(|e| e.name);
            if canonical(other) != canonical(name) {
                return Err(bad(format!(
                    "it names {} and --explosive names {other:?}: give one",
                    canonical(name).unwrap_or(name)
                )));
            }
        }
        if !(STANDOFF_RANGE_M.0..=STANDOFF_RANGE_M.1).contains(&standoff_m) {
            return Err(bad(format!(
                "the standoff must be {} mm to {} km (got {} m)",
                STANDOFF_RANGE_M.0 * 1e3,
                STANDOFF_RANGE_M.1 / 1e3,
                fmt_short(standoff_m)
            )));
        }
        let explosive = tnt::explosive(name).ok_or_else(|| BlastError::UnknownExplosive {
            name: name.to_string(),
            known: tnt::known(),
        })?;
        let t = Threat {
            mass_kg,
            explosive,
            standoff_m,
            burst,
        };
        t.parameters()?;
        Ok(t)
    }

    /// `CHARGE@STANDOFF[:BURST]`, the form a load spec and a design take
    /// (`100kg@20m`, `5kg-C4@3m:free-air`): a surface burst unless said.
    pub fn parse_spec(spec: &str) -> Result<Threat, BlastError> {
        match spec.rsplit_once(':') {
            Some((charge, burst)) => {
                let burst = Burst::parse(burst).ok_or_else(|| BlastError::Spec {
                    spec: spec.to_string(),
                    problem: format!("{burst:?} is not a burst (surface or free-air)"),
                })?;
                Threat::parse(charge, burst)
            }
            None => Threat::parse(spec, Burst::Surface),
        }
    }

    /// The threat as a load spec takes it back (`threat:` + this): `5kg-C-4@3m`,
    /// `100kg-TNT@20m:free-air`. Every choice that shaped the blast is written (the explosive
    /// always, the burst when not a surface burst) and the numbers in their shortest form that
    /// reads back to the same value, so the spec printed is the threat computed (issue 49:
    /// `threat 5kg@3m --explosive C4` printed `threat:5kg@3m`, 5 kg of TNT).
    pub fn spec(&self) -> String {
        format!(
            "{}kg-{}@{}m{}",
            self.mass_kg,
            self.explosive.name.replace(' ', ""),
            self.standoff_m,
            match self.burst {
                Burst::Surface => String::new(),
                b => format!(":{}", b.name()),
            }
        )
    }

    /// The threat as it is written: `100 kg TNT at 20 m, surface burst`.
    pub fn describe(&self) -> String {
        format!(
            "{} kg {} at {} m, {} burst",
            fmt_g(self.mass_kg),
            self.explosive.name,
            fmt_g(self.standoff_m),
            self.burst.name()
        )
    }

    /// The Kingery-Bulmash parameters at the face.
    pub fn parameters(&self) -> Result<BlastParameters, BlastError> {
        let wp = self.mass_kg * self.explosive.pressure_factor;
        let wi = self.mass_kg * self.explosive.impulse_factor;
        let (cp, ci) = (wp.cbrt(), wi.cbrt());
        let (zp, zi) = (self.standoff_m / cp, self.standoff_m / ci);
        let (lo, hi) = self.burst.range();
        for (z, which, w) in [(zp, "pressure", wp), (zi, "impulse", wi)] {
            if !(z >= lo && z <= hi) {
                let hint = if z < lo {
                    format!(
                        "closer than {:.3} m to {} kg of TNT is the fireball's near field, which the fits do not cover",
                        lo * w.cbrt(),
                        fmt_g(w)
                    )
                } else {
                    format!(
                        "past {:.1} m from {} kg of TNT the blast is below the fits' weakest",
                        hi * w.cbrt(),
                        fmt_g(w)
                    )
                };
                return Err(BlastError::OutOfRange {
                    burst: self.burst.name(),
                    which,
                    z,
                    lo,
                    hi,
                    hint,
                });
            }
        }
        let c = self.burst.curves();
        // every curve covers [lo, hi] (Burst::range is their intersection)
        let at = |curve: &Curve, z: f64| curve.at(z).unwrap_or(f64::NAN);
        let ps = 1e3 * at(&c.incident_pressure, zp);
        let (shock_speed_m_s, shock_speed_from) = match &c.shock_speed {
            Some(u) => (1e3 * at(u, zp), "fit"),
            None => (rankine_hugoniot_speed(ps), "rankine-hugoniot"),
        };
        Ok(BlastParameters {
            tnt_pressure_kg: wp,
            tnt_impulse_kg: wi,
            scaled_distance: zp,
            scaled_distance_impulse: zi,
            arrival_s: 1e-3 * at(&c.arrival, zp) * cp,
            incident_overpressure_pa: ps,
            reflected_overpressure_pa: 1e3 * at(&c.reflected_pressure, zp),
            // kPa ms = Pa s
            incident_impulse_pa_s: at(&c.incident_impulse, zi) * ci,
            reflected_impulse_pa_s: at(&c.reflected_impulse, zi) * ci,
            positive_duration_s: 1e-3 * at(&c.duration, zi) * ci,
            shock_speed_m_s,
            shock_speed_from,
        })
    }

    /// The normally reflected pulse at the face (see the module's doc).
    pub fn reflected_pulse(&self) -> Result<ReflectedPulse, BlastError> {
        let b = self.parameters()?;
        Ok(pulse_of(
            b.reflected_overpressure_pa,
            b.positive_duration_s,
            b.reflected_impulse_pa_s,
        ))
    }
}

/// The Friedlander of peak `p`, positive phase `td` and impulse `impulse` (b solved), or
/// the triangle of that peak and impulse when no Friedlander of that duration holds it.
pub fn pulse_of(p: f64, td: f64, impulse: f64) -> ReflectedPulse {
    let (duration_s, b, fitted) = match friedlander_decay(p, td, impulse) {
        Some(b) => (td, b, None),
        None => (2.0 * impulse / p, 0.0, Some(td)),
    };
    let load = Load::Friedlander {
        p,
        td: duration_s,
        b,
    };
    ReflectedPulse {
        peak_pa: p,
        duration_s,
        b,
        impulse_pa_s: load.impulse(duration_s),
        fitted_duration_s: fitted,
    }
}

/// A number as a person writes it: 100, 2.5, 0.125.
/// The charges a threat may have: 1 g to 1000 t of explosive. Kingery and Bulmash's fits
/// scale by the cube root of the charge and hold for any mass within their scaled range, but a
/// charge outside this is no threat a foam cladding is sized for, and one of 1e300 kg at 1e100
/// m (inside the fits' scaled range) printed 300-digit figures (issue 49).
pub const MASS_RANGE_KG: (f64, f64) = (1e-3, 1e6);
/// The standoffs a threat may have: 1 mm to 10 km.
pub const STANDOFF_RANGE_M: (f64, f64) = (1e-3, 1e4);

/// A number in its shortest exact form, or in scientific notation when that would be long
/// (a message's "got ..." for an absurd input).
fn fmt_short(v: f64) -> String {
    if v != 0.0 && !(1e-4..1e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn fmt_g(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

#[cfg(test)]
mod tests;
