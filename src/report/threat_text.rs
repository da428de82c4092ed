//! A threat as text: what `blastlab threat` prints (the CLI prints this and nothing of its
//! own), and its `--json`, from the same values.

#![warn(missing_docs)]

use crate::physics::blast::{BlastError, BlastParameters, Burst, ReflectedPulse, Threat};
use std::fmt;

/// A threat's blast at a face (Kingery-Bulmash) and the reflected pulse that stands for it,
/// with the spellings of it a model's `--load` takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThreatAnswer {
    /// The charge at its standoff.
    pub threat: Threat,
    /// The blast it puts on the face.
    pub parameters: BlastParameters,
    /// The normally reflected pulse as a Friedlander.
    pub pulse: ReflectedPulse,
}

impl ThreatAnswer {
    /// The blast of `threat` and its reflected pulse.
    pub fn of(threat: Threat) -> Result<ThreatAnswer, BlastError> {
        Ok(ThreatAnswer {
            threat,
            parameters: threat.parameters()?,
            pulse: threat.reflected_pulse()?,
        })
    }

    /// The reflected pulse as a model's load, `friedlander:P:Td:b` in SI.
    pub fn load(&self) -> String {
        let p = &self.pulse;
        format!(
            "friedlander:{:.6e}Pa:{:.6e}s:{:.6}",
            p.peak_pa, p.duration_s, p.b
        )
    }

    /// What `blastlab threat --json` prints.
    pub fn json(&self) -> serde_json::Value {
        let t = &self.threat;
        let (lo, hi) = t.burst.range();
        serde_json::json!({
            "threat": t,
            "description": t.describe(),
            "fits": match t.burst {
                Burst::Surface => "Swisdak 1994, simplified Kingery-Bulmash, hemispherical surface burst",
                Burst::FreeAir => "Kingery-Bulmash 1984, spherical free-air burst",
            },
            "scaled_range_m_per_kg_cbrt": [lo, hi],
            "parameters": self.parameters,
            "reflected_pulse": self.pulse,
            "load": self.load(),
            "load_threat": format!("threat:{}", t.spec()),
        })
    }
}

/// The blast's figures as a person reads them, then the reflected pulse and the load that
/// stands for it.
impl fmt::Display for ThreatAnswer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (t, b, pulse) = (&self.threat, &self.parameters, &self.pulse);
        let (lo, hi) = t.burst.range();
        writeln!(f, "threat: {}", t.describe())?;
        if t.explosive.name != "TNT" {
            writeln!(
                f,
                "  TNT equivalent: {:.4} kg for pressures (x{}), {:.4} kg for impulses (x{}) (UFC 3-340-02 Table 2-1)",
                b.tnt_pressure_kg,
                t.explosive.pressure_factor,
                b.tnt_impulse_kg,
                t.explosive.impulse_factor
            )?;
        }
        writeln!(
            f,
            "  scaled distance Z = {:.4} m/kg^(1/3) (the fits cover {lo} to {hi})",
            b.scaled_distance
        )?;
        writeln!(
            f,
            "  arrival                  {:>10.3} ms",
            b.arrival_s * 1e3
        )?;
        writeln!(
            f,
            "  shock-front speed        {:>10.1} m/s{}",
            b.shock_speed_m_s,
            if b.shock_speed_from == "fit" {
                ""
            } else {
                " (Rankine-Hugoniot of the incident overpressure)"
            }
        )?;
        writeln!(
            f,
            "  incident overpressure    {:>10.2} kPa   impulse {:>10.1} Pa.s",
            b.incident_overpressure_pa / 1e3,
            b.incident_impulse_pa_s
        )?;
        writeln!(
            f,
            "  reflected overpressure   {:>10.2} kPa   impulse {:>10.1} Pa.s (normal incidence)",
            b.reflected_overpressure_pa / 1e3,
            b.reflected_impulse_pa_s
        )?;
        writeln!(
            f,
            "  positive phase           {:>10.3} ms",
            b.positive_duration_s * 1e3
        )?;
        writeln!(
            f,
            "reflected pulse at the face: Friedlander P = {:.2} kPa, Td = {:.3} ms, b = {:.4} (impulse {:.1} Pa.s)",
            pulse.peak_pa / 1e3,
            pulse.duration_s * 1e3,
            pulse.b,
            pulse.impulse_pa_s
        )?;
        if let Some(td) = pulse.fitted_duration_s {
            writeln!(
                f,
                "  note: no Friedlander of the fitted {:.3} ms positive phase holds the impulse (it would be fuller than a triangle); the triangle of the same peak and impulse is used",
                td * 1e3
            )?;
        }
        writeln!(f, "  as a load: threat:{} (or {})", t.spec(), self.load())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::blast::Burst;

    /// The text and the JSON read the same values: the load spelled in both, the pulse's
    /// peak in kPa in the text and in Pa in the JSON.
    #[test]
    fn the_text_and_the_json_say_the_same_threat() {
        let t = Threat::parse_naming("100kg@20m", Burst::Surface, None).unwrap();
        let a = ThreatAnswer::of(t).unwrap();
        let text = a.to_string();
        let j = a.json();
        assert_eq!(j["load"], a.load());
        assert!(text.contains(&format!("(or {})", a.load())), "{text}");
        let peak = j["reflected_pulse"]["peak_pa"].as_f64().unwrap();
        assert!(
            text.contains(&format!("P = {:.2} kPa", peak / 1e3)),
            "{text}"
        );
        assert!(text.starts_with("threat: ") && text.ends_with('\n'));
        // TNT: no equivalence line
        assert!(!text.contains("TNT equivalent"));
    }
}
