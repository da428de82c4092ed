//! `verify`'s group `plateau`: the plateau (Eqs 5.4, 5.6) and the enhancement (Eq 5.7) on the cement foams of
//! Table 5.1.

use super::case::{case, Case, Tolerance, PRINTED};
use crate::physics::exact::wall_reflection;

/// Eqs 5.4 and 5.6 (the plateau from the reflected precursor) and Eq 5.7 (the enhancement
/// from the reflected compaction front) on the cement foams of Table 5.1.
pub(super) fn plateau() -> Vec<Case> {
    let g = "plateau";
    let mut out = Vec::new();
    for (name, eq56, fv) in [("cement-384", 0.420, 0.425), ("cement-480", 0.699, 0.71)] {
        let Some(env) = crate::lab::materials::resolve(name)
            .ok()
            .and_then(|m| m.envelope)
        else {
            continue;
        };
        out.push(case(
            g,
            format!("{name}: plateau, tangent estimate"),
            "Sec 5.6.1, Eq 5.6",
            (
                eq56,
                wall_reflection::reflected_precursor_tangent(&env) / 1e6,
            ),
            "MPa",
            Tolerance::Abs(5e-4),
            PRINTED,
        ));
        out.push(case(
            g,
            format!("{name}: plateau, exact root of Eq 5.4"),
            "Sec 5.6.1, Eq 5.4 (the seed's FV plateau)",
            (fv, wall_reflection::reflected_precursor(&env) / 1e6),
            "MPa",
            Tolerance::Rel(0.01),
            "the seed quotes its finite-volume plateau to two or three digits: 1%",
        ));
    }
    if let Some(env) = crate::lab::materials::resolve("cement-384")
        .ok()
        .and_then(|m| m.envelope)
    {
        let (s3, _) = wall_reflection::reflect_at_wall(&env, 1.0e6, 0.55, 23.5, 384.0);
        out.push(case(
            g,
            "cement-384: stress behind the reflected front (1.0 MPa, eps 0.55, 23.5 m/s)",
            "Sec 5.6.2, Eq 5.7",
            (2.46, s3 / 1e6),
            "MPa",
            Tolerance::Abs(5e-3),
            PRINTED,
        ));
    }
    out
}
