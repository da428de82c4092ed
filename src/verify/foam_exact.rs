//! `verify`'s group `foam-exact`: the exact states of the seed's step problems on the foam of Fig 4.1
//! (Sec 4.5.1-4.5.3).

use super::case::{case, Case, Tolerance, PRINTED};
use crate::physics::exact::foam_step::step_response;
use crate::physics::material::FIG_4_1;

/// The exact states of the seed's step problems (Sec 4.5.1-4.5.3, the foam of Fig 4.1).
pub(super) fn foam_exact() -> Vec<Case> {
    // the seed's states carry four or five digits from its own iteration (s_R = 148.25 for
    // the 148.237 that Eqs 4.6-4.8 give with Fig 4.1's constants to round-off): where a
    // printed digit is finer than that, held to 0.05%
    const SEED_ITER: &str =
        "half a unit of the printed digit, or 0.05% (the seed's own iteration), whichever is wider";
    let wide =
        |printed: f64, reference: f64| Tolerance::Abs((0.5 * printed).max(5e-4 * reference.abs()));
    let mut out = Vec::new();
    let g = "foam-exact";
    let lin = step_response(&FIG_4_1, 351.0, 0.0, 2e6);
    let w = &lin.waves[0];
    out.push(case(
        g,
        "4.5.1 a_E",
        "Sec 4.5.1",
        (506.4, w.speed),
        "m/s",
        Tolerance::Abs(0.05),
        PRINTED,
    ));
    out.push(case(
        g,
        "4.5.1 v_1",
        "Sec 4.5.1, Eq 4.4",
        (11.253, w.behind.v),
        "m/s",
        Tolerance::Abs(5e-4),
        PRINTED,
    ));
    out.push(case(
        g,
        "4.5.1 eps_1",
        "Sec 4.5.1",
        (0.0222, w.behind.eps),
        "",
        Tolerance::Abs(5e-5),
        PRINTED,
    ));
    let sp0 = FIG_4_1.sigma_p0();
    let cf = step_response(&FIG_4_1, 351.0, sp0, 5e6);
    let w = &cf.waves[0];
    out.push(case(
        g,
        "4.5.2 s_R",
        "Sec 4.5.2, Eq 4.7",
        (148.25, w.speed),
        "m/s",
        wide(0.01, 148.25),
        SEED_ITER,
    ));
    out.push(case(
        g,
        "4.5.2 v_1",
        "Sec 4.5.2, Eq 4.8",
        (54.58, w.behind.v),
        "m/s",
        wide(0.01, 54.58),
        SEED_ITER,
    ));
    out.push(case(
        g,
        "4.5.2 eps_1",
        "Sec 4.5.2",
        (0.3921, w.behind.eps),
        "",
        wide(1e-4, 0.3921),
        SEED_ITER,
    ));
    let two = step_response(&FIG_4_1, 351.0, 0.0, 3.5e6);
    let (a, b) = (&two.waves[0], &two.waves[1]);
    out.push(case(
        g,
        "4.5.3 v_1 (precursor)",
        "Sec 4.5.3",
        (12.15, a.behind.v),
        "m/s",
        wide(0.01, 12.15),
        SEED_ITER,
    ));
    out.push(case(
        g,
        "4.5.3 sigma_1 = sigma_p0",
        "Sec 4.5.3",
        (2.16, a.behind.sigma / 1e6),
        "MPa",
        Tolerance::Abs(5e-3),
        PRINTED,
    ));
    out.push(case(
        g,
        "4.5.3 s_R",
        "Sec 4.5.3, Eq 4.13",
        (129.62, b.speed),
        "m/s",
        wide(0.01, 129.62),
        SEED_ITER,
    ));
    out.push(case(
        g,
        "4.5.3 v_2",
        "Sec 4.5.3",
        (41.60, b.behind.v),
        "m/s",
        wide(0.01, 41.60),
        SEED_ITER,
    ));
    out.push(case(
        g,
        "4.5.3 eps_2",
        "Sec 4.5.3",
        (0.251, b.behind.eps),
        "",
        wide(1e-3, 0.251),
        SEED_ITER,
    ));
    out
}
