//! `verify`'s group `design`: the design method's worked example (Sec 6.3, Tables 6.3 and 6.4).

use super::case::{case, Case, Tolerance, PRINTED};

/// The design method's worked example (Sec 6.3, Tables 6.3 and 6.4).
pub(super) fn design() -> Vec<Case> {
    use crate::physics::design::{assess, worked_example};
    let g = "design";
    let (foam, st, blasts) = worked_example();
    let t63 = [
        (1.835, 0.333),
        (2.355, 0.303),
        (1.529, 0.282),
        (3.058, 0.253),
        (2.752, 0.202),
    ];
    let t64 = [1.0227, 0.9297, 0.8677, 0.7748, 0.6198];
    let mut out = Vec::new();
    let mut required: f64 = 0.0;
    for (k, &(p0, i0)) in blasts.iter().enumerate() {
        let a = assess(&foam, &st, 1.0, p0, i0);
        required = required.max(a.l_cr_m);
        out.push(case(
            g,
            format!("blast {}: p_sigma", k + 1),
            "Table 6.3, Eq 6.4",
            (t63[k].0, a.p_sigma),
            "",
            Tolerance::Abs(5e-4),
            PRINTED,
        ));
        let (tol, why) = if k == 2 || k == 3 {
            (1e-3, "one unit of the last printed digit: the seed's rounding slips here (see the slips)")
        } else {
            (5e-4, PRINTED)
        };
        out.push(case(
            g,
            format!("blast {}: i_L", k + 1),
            "Table 6.3, Eq 6.5",
            (t63[k].1, a.i_l_m),
            "m",
            Tolerance::Abs(tol),
            why,
        ));
        out.push(case(
            g,
            format!("blast {}: p", k + 1),
            "Table 6.4, Eq 6.14a",
            (0.6078, a.p),
            "",
            Tolerance::Abs(5e-5),
            PRINTED,
        ));
        out.push(case(
            g,
            format!("blast {}: i", k + 1),
            "Table 6.4, Eq 6.14b",
            (t64[k], a.i),
            "",
            Tolerance::Abs(5e-5),
            PRINTED,
        ));
    }
    out.push(case(
        g,
        "required foam length",
        "Sec 6.3",
        (0.2, required),
        "m",
        Tolerance::Abs(0.005),
        "the seed states it as 0.2 m (one digit): within 5 mm",
    ));
    out
}
