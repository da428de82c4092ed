//! `verify`'s group `shock-tube`: ideal shock-tube relations at published operating points (NACA Report 1135,
//! Sod 1978, the reflected shock in closed form).

use super::case::{case, Case, Tolerance, PRINTED};

/// Ideal shock-tube relations at published operating points: the normal-shock table of NACA
/// Report 1135 (M = 2 and 3 in air) through the incident shock of a pressure ratio, Sod's
/// problem (1978; the states every shock-tube code prints) through the whole ideal tube, and
/// the reflected shock against its closed form in the Mach number (written here, not the
/// library's form in the pressure ratio).
pub(super) fn shock_tube() -> Vec<Case> {
    use crate::physics::exact::ideal_tube::{gas, ideal, incident_shock, Gas};
    let g = "shock-tube";
    let mut out = Vec::new();
    let Some(air) = gas("air") else {
        return out;
    };
    let gm = air.gamma;
    for (ms, t_ratio) in [(2.0, 1.6875), (3.0, 2.6790)] {
        // NACA 1135: p2/p1 = 1 + 2 gamma/(gamma + 1) (M^2 - 1), exact for the table's M
        let y = 1.0 + 2.0 * gm / (gm + 1.0) * (ms * ms - 1.0);
        let id = incident_shock(air, 1e5, 300.0, y);
        out.push(case(
            g,
            format!("air, p2/p1 = {y:.4}: shock Mach number"),
            "NACA Report 1135, normal-shock table",
            (ms, id.shock_mach),
            "",
            Tolerance::Abs(1e-9),
            "exact: the table's M defines p2/p1",
        ));
        out.push(case(
            g,
            format!("air, M = {ms}: T2/T1"),
            "NACA Report 1135, normal-shock table",
            (t_ratio, id.t2_k / 300.0),
            "",
            Tolerance::Abs(5e-5),
            PRINTED,
        ));
        let m2 = ms * ms;
        let p5_p2 = ((3.0 * gm - 1.0) * m2 - 2.0 * (gm - 1.0)) / ((gm - 1.0) * m2 + 2.0);
        out.push(case(
            g,
            format!("air, M = {ms}: reflected p5/p2"),
            "ideal shock-tube theory, closed form in M",
            (p5_p2, id.p5_pa / id.p2_pa),
            "",
            Tolerance::Rel(1e-12),
            "exact arithmetic",
        ));
    }
    // Sod: rho, p = (1, 1) | (0.125, 0.1), gamma 1.4; with R = 1, T = p / rho
    let unit = Gas {
        name: "sod",
        gamma: 1.4,
        r: 1.0,
    };
    if let Some(id) = ideal(unit, 1.0, 1.0, unit, 0.1, 0.8) {
        let a1 = (1.4f64 * 0.8).sqrt();
        for (q, reference, value) in [
            ("Sod: p2 behind the shock", 0.30313, id.p2_pa),
            ("Sod: u2 behind the shock", 0.92745, id.u2_m_s),
            ("Sod: shock speed", 1.75216, id.shock_mach * a1),
        ] {
            out.push(case(
                g,
                q,
                "Sod (1978); Toro Sec 4.3.3",
                (reference, value),
                "",
                Tolerance::Abs(5e-6),
                PRINTED,
            ));
        }
    }
    out
}
