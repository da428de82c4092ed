//! `verify`'s group `sdof`: the SDOF p-i points (Eqs 6.10-6.20) against the undamped oscillator's closed form.

use super::case::{case, Case, Tolerance};

/// The SDOF p-i points of the rectangular pulse (seed Eqs 6.10-6.20): the Duhamel
/// integration the design method uses for every shape, against the closed form of the
/// undamped oscillator under a suddenly applied constant load for tau (written here: y_max /
/// y_static = 2 sin(tau / 2) while the pulse ends before the first peak, 2 after), and the
/// impulsive asymptote i = 1 of a short triangular pulse.
pub(super) fn sdof() -> Vec<Case> {
    use crate::physics::design::{iso_damage_duhamel, Pulse};
    let g = "sdof";
    let mut out = Vec::new();
    for tau in [0.25, 1.0, 2.0, 3.0, 5.0] {
        let amplification = if tau < std::f64::consts::PI {
            2.0 * (tau / 2.0).sin()
        } else {
            2.0
        };
        let pt = iso_damage_duhamel(Pulse::Rectangular, tau);
        out.push(case(
            g,
            format!("rectangular, tau = {tau}: p"),
            "Eqs 6.14, 6.20",
            (1.0 / amplification, pt.p),
            "",
            Tolerance::Rel(1e-9),
            "exact: piecewise-linear Duhamel, peak by bisection",
        ));
    }
    let short = iso_damage_duhamel(Pulse::Triangular, 1e-3);
    out.push(case(
        g,
        "triangular, tau = 1e-3: i (impulsive asymptote 1)",
        "Sec 6.2.2",
        (1.0, short.i),
        "",
        Tolerance::Abs(1e-3),
        "the asymptote's first correction is of order tau",
    ));
    out
}
