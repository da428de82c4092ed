//! `blastlab verify`: the seed's published numbers and exact solutions, reproduced by the
//! library functions the commands use, side by side: the quantity, the reference, blastlab's
//! value, the difference and the tolerance it is held to, with the source and why the
//! tolerance is what it is.
//!
//! Tolerances: a number printed in the seed or in Toro's book is held to half a unit of its
//! last printed digit (the printing's own rounding); a number the seed read off its own
//! finite-volume runs or figures, to the percent it was read to; a convergence order, to the
//! range a discontinuous solution allows. The seed's slips met on the way are listed with
//! what blastlab does instead ([`SLIPS`]).
//!
//! The rooms: [`case`] (one checked number and its verdict), a file a group (`riemann`,
//! `shock_tube`, `foam_exact`, `foam_fv`, `cement`, `plateau`, `rod`, `fsi`, `design`, `sdof`,
//! `blast`), [`render`] (JSON, Markdown, HTML) and [`work_precision`].

mod blast;
pub mod case;
mod cement;
mod design;
mod foam_exact;
mod foam_fv;
mod fsi;
mod plateau;
pub mod render;
mod riemann;
mod rod;
mod sdof;
mod shock_tube;
pub mod work_precision;

pub use case::{evidence_notes, explained, failures, note_of, Case, Status, Tolerance};
pub use render::{html, markdown, summary, to_json};

use rayon::prelude::*;

/// The groups, in order.
pub const GROUPS: &[&str] = &[
    "riemann",
    "shock-tube",
    "foam-exact",
    "foam-fv",
    "cement",
    "plateau",
    "rod",
    "fsi",
    "design",
    "sdof",
    "blast",
];

/// The seed's slips found on the way, and what blastlab does instead.
pub const SLIPS: &[(&str, &str)] = &[
    (
        "Eq 5.1 drops the minus sign of the first exponent",
        "the envelope is Eq 4.1's: sigma = E eps up to eps_p0, then A E [(1 - eps)^-alpha - (1 - eps_p0)^-alpha] on top",
    ),
    (
        "Eq 3.13 writes sigma_0 t where sigma_0 t^2 is meant",
        "the RPPL front position integrates the momentum with sigma_0 t^2 / 2 (physics::rppl)",
    ),
    (
        "Table 6.3 prints i_L of blasts 3 and 4 as 0.282 and 0.253; they compute to 0.2827 and 0.2524",
        "held to one unit of the last printed digit for those two; no constants give both roundings",
    ),
    (
        "two equations are numbered 5.1 (the envelope of Sec 5.2 and the densification strain of Sec 5.6.2), and Sec 5.5 calls the 480 kg/m3 foam 485 kg/m3",
        "the report names the second 'Eq 5.1 (the second one, Ashby-Gibson)'; the foam is cement-480 throughout",
    ),
    (
        "Sec 4.5.4 gives the first step a duration of 10.91 ms, after the 0.3554 ms output time",
        "the unloading step is applied at 0.29 ms, which reproduces the three-state solution of Fig 4.16",
    ),
];

/// A group's cases.
type Group = fn() -> Vec<Case>;

/// Every case of `only` (a group name) or of every group.
///
/// ```
/// // Toro's Riemann problems (his Tables 4.1-4.2): every star state within its tolerance
/// let cases = blastlab::verify::run(Some("riemann"));
/// assert!(cases.len() >= 10 && cases.iter().all(|c| c.pass));
/// ```
pub fn run(only: Option<&str>) -> Vec<Case> {
    let want = |g: &str| only.is_none_or(|o| o == g);
    let groups: [(&str, Group); 11] = [
        ("riemann", riemann::riemann),
        ("shock-tube", shock_tube::shock_tube),
        ("foam-exact", foam_exact::foam_exact),
        ("foam-fv", foam_fv::foam_fv),
        ("cement", cement::cement),
        ("plateau", plateau::plateau),
        ("rod", rod::rod),
        ("fsi", fsi::fsi),
        ("design", design::design),
        ("sdof", sdof::sdof),
        ("blast", blast::blast),
    ];
    // the groups in parallel, the cases in the order above
    groups
        .into_par_iter()
        .filter(|(g, _)| want(g))
        .map(|(_, f)| f())
        .collect::<Vec<_>>()
        .concat()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::load::Load;

    /// The seed's design tables (6.3 and 6.4) and the required length, row by row: every
    /// case of the design group within its tolerance (moved here from `physics::design`'s
    /// tests, which may not reach up to `verify`).
    #[test]
    fn the_design_tables_hold() {
        let cases = run(Some("design"));
        assert_eq!(cases.len(), 21);
        assert!(cases.iter().all(|c| c.pass), "{cases:#?}");
    }

    #[test]
    fn every_case_passes_and_every_group_has_cases() {
        let cases = run(None);
        for g in GROUPS {
            assert!(cases.iter().any(|c| c.group == *g), "{g}: no case");
        }
        let bad: Vec<_> = cases.iter().filter(|c| c.status == Status::Fail).collect();
        assert!(bad.is_empty(), "{bad:#?}");
        // which cases are explained rather than passed is itself held: a case that starts
        // to pass, or to need an explanation, shows here
        let explained: Vec<&str> = cases
            .iter()
            .filter(|c| c.status == Status::Explained)
            .map(|c| c.quantity.as_str())
            .collect();
        assert_eq!(
            explained,
            [
                "blast, 100 cells: peak on a rigid wall at the mass",
                "blast, 100 cells: from the peak to 1/e of it",
                "150 kg/m3, 100 cells: coupled L_cr",
                "150 kg/m3, 100 cells: uncoupled L_cr",
                "350 kg/m3, 100 cells: coupled L_cr",
                "150 kg/m3, 800 cells: coupled L_cr",
                "350 kg/m3, 800 cells: coupled L_cr",
                "350 kg/m3, 800 cells: uncoupled L_cr",
                "150 kg/m3: L_cr of exp(10 MPa, 0.32 ms)",
                "350 kg/m3: L_cr of exp(10 MPa, 0.32 ms)",
            ]
        );
        // the numbers the evidence states are the ones computed (to their printed digits)
        let value = |q: &str| cases.iter().find(|c| c.quantity == q).unwrap().value;
        assert!((value("blast, 100 cells: peak on a rigid wall at the mass") - 10.9).abs() < 0.05);
        assert!((value("blast, 100 cells: from the peak to 1/e of it") - 0.27).abs() < 0.005);
        assert!((value("150 kg/m3: L_cr of exp(10 MPa, 0.32 ms)") - 0.243).abs() < 5e-4);
        assert!((value("350 kg/m3: L_cr of exp(10 MPa, 0.32 ms)") - 0.0340).abs() < 5e-5);
        let rel = |q: &str, r: f64| value(q) / r - 1.0;
        for (q, r, lo, hi) in [
            ("150 kg/m3, 100 cells: coupled L_cr", 0.306, -0.15, -0.08),
            ("350 kg/m3, 100 cells: coupled L_cr", 0.0259, -0.15, -0.08),
            (
                "150 kg/m3, 100 cells: uncoupled L_cr",
                0.331,
                -0.065,
                -0.025,
            ),
            (
                "350 kg/m3, 100 cells: uncoupled L_cr",
                0.0311,
                -0.065,
                -0.025,
            ),
            ("150 kg/m3, 800 cells: coupled L_cr", 0.306, -0.065, -0.055),
            ("350 kg/m3, 800 cells: coupled L_cr", 0.0259, 0.105, 0.115),
            ("150 kg/m3, 800 cells: uncoupled L_cr", 0.331, 0.035, 0.045),
            ("350 kg/m3, 800 cells: uncoupled L_cr", 0.0311, 0.135, 0.145),
        ] {
            assert!((lo..=hi).contains(&rel(q, r)), "{q}: {:+.3}", rel(q, r));
        }
        // an exponential of 8.0 MPa and 0.56 ms gives both of the seed's uncoupled L_cr
        for (name, l) in [("al-foam-150", 0.331), ("al-foam-350", 0.0311)] {
            let m = crate::lab::materials::resolve(name).unwrap();
            let c = m
                .rppl
                .compaction(&Load::Exponential {
                    p0: 8.0e6,
                    t0: 0.5618e-3,
                })
                .unwrap();
            assert!((c.l_cr_m / l - 1.0).abs() < 0.01, "{name}: {}", c.l_cr_m);
        }
    }
}
