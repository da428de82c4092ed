//! `verify`'s group `blast`: a threat's air blast against what shares no code with it (Kingery-Bulmash beside
//! Swisdak, the normal shock, the surface-burst rule, the reflected impulse by quadrature).

use super::case::{case, Case, Tolerance};
use crate::physics::blast::{
    ideal_reflected, kingery_bulmash as kb, rankine_hugoniot_speed, BlastError, BlastParameters,
    Burst, Threat, EXPLOSIVES,
};

/// The threats' air blast (`physics::blast`) against what shares no code with it: Kingery and
/// Bulmash's own polynomials beside Swisdak's simplified fits of them, the ideal-gas normal
/// shock, the 1.8-times-the-charge rule between a surface and a free-air burst, and the
/// reflected pulse's impulse by quadrature.
pub(super) fn blast() -> Vec<Case> {
    let mut out = Vec::new();
    swisdak_against_kingery_bulmash(&mut out);
    weak_shocks_reflect_as_ideal_air(&mut out);
    free_air_against_surface(&mut out);
    friedlander_holds_the_impulse(&mut out);
    out
}

const G: &str = "blast";

/// `w` kg of TNT at `r` m.
fn tnt(w: f64, r: f64, burst: Burst) -> Result<BlastParameters, BlastError> {
    Threat {
        mass_kg: w,
        explosive: &EXPLOSIVES[0],
        standoff_m: r,
        burst,
    }
    .parameters()
}

/// A surface burst's five figures at four scaled distances against Swisdak's fits, and its
/// front speed against Rankine-Hugoniot.
fn swisdak_against_kingery_bulmash(out: &mut Vec<Case>) {
    for z in [0.5, 1.0, 5.0, 20.0] {
        let Ok(b) = tnt(1.0, z, Burst::Surface) else {
            continue;
        };
        for (what, curve, ours, scale, unit) in [
            (
                "incident overpressure",
                kb::SURFACE_INCIDENT_PRESSURE,
                b.incident_overpressure_pa,
                1e3,
                "Pa",
            ),
            (
                "reflected overpressure",
                kb::SURFACE_REFLECTED_PRESSURE,
                b.reflected_overpressure_pa,
                1e3,
                "Pa",
            ),
            (
                "incident impulse",
                kb::SURFACE_INCIDENT_IMPULSE,
                b.incident_impulse_pa_s,
                1.0,
                "Pa s",
            ),
            (
                "reflected impulse",
                kb::SURFACE_REFLECTED_IMPULSE,
                b.reflected_impulse_pa_s,
                1.0,
                "Pa s",
            ),
            (
                "positive phase",
                kb::SURFACE_DURATION,
                b.positive_duration_s,
                1e-3,
                "s",
            ),
        ] {
            out.push(case(
                G,
                format!("surface burst, Z = {z}: {what} (Swisdak / Kingery-Bulmash)"),
                "Swisdak 1994; ARBRL-TR-02555",
                (curve.at(z).unwrap_or(f64::NAN) * scale, ours),
                unit,
                Tolerance::Rel(0.025),
                "two fits of the same curves: Swisdak's simplified forms are within 2.1% of the originals over 0.2 <= Z <= 40 (largest at the segment joins)",
            ));
        }
        out.push(case(
            G,
            format!("surface burst, Z = {z}: shock-front speed against Rankine-Hugoniot"),
            "normal shock, gamma = 1.4",
            (
                rankine_hugoniot_speed(b.incident_overpressure_pa),
                b.shock_speed_m_s,
            ),
            "m/s",
            Tolerance::Rel(0.045),
            "the speed and the pressure are fitted apart; at most 4.1% apart (Z = 0.2)",
        ));
    }
}

/// Far from the charge the reflected overpressure is the ideal gas's normal reflection.
fn weak_shocks_reflect_as_ideal_air(out: &mut Vec<Case>) {
    for burst in [Burst::Surface, Burst::FreeAir] {
        for z in [10.0, 40.0] {
            let Ok(b) = tnt(1.0, z, burst) else {
                continue;
            };
            out.push(case(
                G,
                format!(
                    "{} burst, Z = {z}: reflected against ideal-gas reflection",
                    burst.name()
                ),
                "normal reflection, gamma = 1.4",
                (
                    ideal_reflected(b.incident_overpressure_pa),
                    b.reflected_overpressure_pa,
                ),
                "Pa",
                Tolerance::Rel(0.015),
                "a weak shock reflects as ideal air; the fits' joins step by up to 1.3%",
            ));
        }
    }
}

/// UFC 3-340-02's rule: a surface burst of W reflects the impulse of a free-air burst of 1.8 W.
fn free_air_against_surface(out: &mut Vec<Case>) {
    for z in [1.0, 5.0, 20.0] {
        let w = 100.0f64;
        let r = z * w.cbrt();
        let (Ok(free), Ok(surf)) = (tnt(1.8 * w, r, Burst::FreeAir), tnt(w, r, Burst::Surface))
        else {
            continue;
        };
        out.push(case(
            G,
            format!("Z = {z}: reflected impulse, free air of 1.8 W against surface of W"),
            "UFC 3-340-02 Sec 2-13",
            (surf.reflected_impulse_pa_s, free.reflected_impulse_pa_s),
            "Pa s",
            Tolerance::Rel(0.025),
            "the ground doubles the hemisphere's energy less losses: 1.8 W holds within 2.2% for the impulses",
        ));
    }
}

/// The reflected Friedlander pulse integrates to the reflected impulse it was fitted to.
fn friedlander_holds_the_impulse(out: &mut Vec<Case>) {
    if let Ok(t) = Threat::parse("100kg@20m", Burst::Surface) {
        if let (Ok(b), Ok(p)) = (t.parameters(), t.reflected_pulse()) {
            let load = p.load();
            out.push(case(
                G,
                "100 kg TNT at 20 m: the reflected Friedlander's impulse (quadrature)",
                "Friedlander fit",
                (
                    b.reflected_impulse_pa_s,
                    crate::numerics::quadrature::integrate(|s| load.at(s), 0.0, p.duration_s, 4000),
                ),
                "Pa s",
                Tolerance::Rel(1e-3),
                "b solved so the pulse holds the reflected impulse",
            ));
        }
    }
}
