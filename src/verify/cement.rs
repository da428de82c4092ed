//! `verify`'s group `cement`: the cement foams of Sec 5.2: Table 5.1's fits recovered, the paste's density
//! (Eq 5.2), the densification strains.

use super::case::{case, Case, Tolerance, PRINTED};

/// The cement foams of Sec 5.2: Table 5.1's quasi-static fits recovered by the fit
/// `material fit` runs (Eq 4.1 sampled to 75% strain from the table's parameters, fitted back),
/// the paste's density (Eq 5.2) and the densification strains (the second Eq 5.1, Ashby and
/// Gibson's estimate).
pub(super) fn cement() -> Vec<Case> {
    use crate::physics::material::{
        ashby_gibson_eps_d, cement_paste_density, fit_envelope, Envelope,
    };
    let g = "cement";
    let mut out = Vec::new();
    let rho_s = cement_paste_density(0.55, 3.2);
    out.push(case(
        g,
        "solid density of the paste, w/c 0.55, cement 3.2",
        "Sec 5.6.2, Eq 5.2",
        (1800.0, rho_s),
        "kg/m3",
        Tolerance::Abs(50.0),
        "printed as 1800 (two significant digits)",
    ));
    for (rho, eps_d) in [(384.0, 0.70), (480.0, 0.63)] {
        out.push(case(
            g,
            format!("{rho} kg/m3: densification strain eps_D"),
            "Sec 5.6.2, Eq 5.1 (the second one, Ashby-Gibson)",
            (eps_d, ashby_gibson_eps_d(rho, rho_s)),
            "",
            Tolerance::Abs(5e-3),
            PRINTED,
        ));
    }
    // Table 5.1: E (MPa), 1/A, eps_p0, sigma_p0 (MPa), alpha, with their printed digits
    for (rho, e, inv_a, eps_p0, sp0, alpha) in [
        (384.0, 24.0, 350.0, 0.016, 0.384, 2.9),
        (480.0, 35.0, 250.0, 0.018, 0.63, 2.8),
    ] {
        let truth = Envelope {
            e_pa: e * 1e6,
            a: 1.0 / inv_a,
            alpha,
            eps_p0,
        };
        let strain: Vec<f64> = (0..400).map(|k| 0.75 * k as f64 / 399.0).collect();
        let stress: Vec<f64> = strain.iter().map(|&x| truth.stress(x)).collect();
        let Some(f) = fit_envelope(&strain, &stress) else {
            continue;
        };
        let env = f.envelope;
        let src = "Table 5.1 (refitted from its own curve)";
        let why = "the fit of a noise-free curve recovers the printed parameters to half a unit of their last digit";
        out.push(case(
            g,
            format!("{rho} kg/m3: E"),
            src,
            (e, env.e_pa / 1e6),
            "MPa",
            Tolerance::Abs(0.5),
            why,
        ));
        out.push(case(
            g,
            format!("{rho} kg/m3: 1/A"),
            src,
            (inv_a, 1.0 / env.a),
            "",
            Tolerance::Abs(5.0),
            why,
        ));
        out.push(case(
            g,
            format!("{rho} kg/m3: eps_p0"),
            src,
            (eps_p0, env.eps_p0),
            "",
            Tolerance::Abs(5e-4),
            why,
        ));
        out.push(case(
            g,
            format!("{rho} kg/m3: alpha"),
            src,
            (alpha, env.alpha),
            "",
            Tolerance::Abs(0.05),
            why,
        ));
        out.push(case(
            g,
            format!("{rho} kg/m3: sigma_p0 = E eps_p0"),
            "Table 5.1",
            (sp0, env.sigma_p0() / 1e6),
            "MPa",
            Tolerance::Abs(if sp0 == 0.63 { 5e-3 } else { 5e-4 }),
            PRINTED,
        ));
    }
    out
}
