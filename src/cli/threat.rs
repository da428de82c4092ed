//! `blastlab threat CHARGE@STANDOFF`: the Kingery-Bulmash blast of a threat at a face and the
//! reflected pulse that stands for it (`physics::blast`).

use super::{print_json, BadInput};
use blastlab::error::Result;
use blastlab::physics::blast::{Burst, Threat};
use serde_json::json;

#[derive(clap::Args)]
pub struct Args {
    /// The charge and its standoff: MASS[-EXPLOSIVE]@DISTANCE, e.g. 100kg@20m, 5kg-C4@3m,
    /// 220lb@50ft (TNT unless named).
    #[arg(allow_hyphen_values = true)]
    spec: String,
    /// surface (a hemispherical charge on the ground) or free-air (a sphere far from any
    /// surface).
    #[arg(long, default_value = "surface")]
    burst: String,
    /// The explosive, when not named in the spec (TNT, C-4, Composition B, PETN, Pentolite,
    /// H-6, Tritonal).
    #[arg(long)]
    explosive: Option<String>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

/// The burst named on the command line.
pub fn burst(text: &str) -> Result<Burst, BadInput> {
    Burst::parse(text)
        .ok_or_else(|| BadInput(format!("--burst {text:?}: expected surface or free-air")))
}

pub fn run(a: Args) -> Result<()> {
    let t = Threat::parse_naming(&a.spec, burst(&a.burst)?, a.explosive.as_deref())?;
    let b = t.parameters()?;
    let pulse = t.reflected_pulse()?;
    let load = format!(
        "friedlander:{:.6e}Pa:{:.6e}s:{:.6}",
        pulse.peak_pa, pulse.duration_s, pulse.b
    );
    let (lo, hi) = t.burst.range();
    if a.json {
        return print_json(&json!({
            "threat": t,
            "description": t.describe(),
            "fits": match t.burst {
                Burst::Surface => "Swisdak 1994, simplified Kingery-Bulmash, hemispherical surface burst",
                Burst::FreeAir => "Kingery-Bulmash 1984, spherical free-air burst",
            },
            "scaled_range_m_per_kg_cbrt": [lo, hi],
            "parameters": b,
            "reflected_pulse": pulse,
            "load": load,
            "load_threat": format!("threat:{}", t.spec()),
        }));
    }
    println!("threat: {}", t.describe());
    if t.explosive.name != "TNT" {
        println!(
            "  TNT equivalent: {:.4} kg for pressures (x{}), {:.4} kg for impulses (x{}) (UFC 3-340-02 Table 2-1)",
            b.tnt_pressure_kg,
            t.explosive.pressure_factor,
            b.tnt_impulse_kg,
            t.explosive.impulse_factor
        );
    }
    println!(
        "  scaled distance Z = {:.4} m/kg^(1/3) (the fits cover {lo} to {hi})",
        b.scaled_distance
    );
    println!("  arrival                  {:>10.3} ms", b.arrival_s * 1e3);
    println!(
        "  shock-front speed        {:>10.1} m/s{}",
        b.shock_speed_m_s,
        if b.shock_speed_from == "fit" {
            ""
        } else {
            " (Rankine-Hugoniot of the incident overpressure)"
        }
    );
    println!(
        "  incident overpressure    {:>10.2} kPa   impulse {:>10.1} Pa.s",
        b.incident_overpressure_pa / 1e3,
        b.incident_impulse_pa_s
    );
    println!(
        "  reflected overpressure   {:>10.2} kPa   impulse {:>10.1} Pa.s (normal incidence)",
        b.reflected_overpressure_pa / 1e3,
        b.reflected_impulse_pa_s
    );
    println!(
        "  positive phase           {:>10.3} ms",
        b.positive_duration_s * 1e3
    );
    println!(
        "reflected pulse at the face: Friedlander P = {:.2} kPa, Td = {:.3} ms, b = {:.4} (impulse {:.1} Pa.s)",
        pulse.peak_pa / 1e3,
        pulse.duration_s * 1e3,
        pulse.b,
        pulse.impulse_pa_s
    );
    if let Some(td) = pulse.fitted_duration_s {
        println!(
            "  note: no Friedlander of the fitted {:.3} ms positive phase holds the impulse (it would be fuller than a triangle); the triangle of the same peak and impulse is used",
            td * 1e3
        );
    }
    println!("  as a load: threat:{} (or {load})", t.spec());
    Ok(())
}
