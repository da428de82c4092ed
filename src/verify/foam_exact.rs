//! `verify`'s group `foam-exact`: the exact states of the seed's step problems on the foam of
//! Fig 4.1 (Sec 4.5.1-4.5.3), the references beside the closed form they check
//! ([`crate::physics::exact::foam_step::SEED_STEPS`]).

use super::case::{case, Case, Tolerance, PRINTED};
use crate::physics::exact::foam_step::{Figure, SEED_STEPS};
use crate::physics::material::FIG_4_1;

/// The exact states of the seed's step problems (Sec 4.5.1-4.5.3, the foam of Fig 4.1).
pub(super) fn foam_exact() -> Vec<Case> {
    // the seed's states carry four or five digits from its own iteration (s_R = 148.25 for
    // the 148.237 that Eqs 4.6-4.8 give with Fig 4.1's constants to round-off): where a
    // printed digit is finer than that, held to 0.05%
    const SEED_ITER: &str =
        "half a unit of the printed digit, or 0.05% (the seed's own iteration), whichever is wider";
    let mut out = Vec::new();
    for step in SEED_STEPS {
        let s = step.solve(&FIG_4_1, 351.0);
        for st in step.states {
            // stresses are shown in MPa
            let (scale, unit) = match st.figure {
                Figure::Speed | Figure::V => (1.0, "m/s"),
                Figure::Eps => (1.0, ""),
                Figure::Sigma => (1e6, "MPa"),
            };
            let reference = st.value / scale;
            let half = 0.5 * st.last_digit / scale;
            let (tolerance, why) = if st.iterated {
                (Tolerance::Abs(half.max(5e-4 * reference.abs())), SEED_ITER)
            } else {
                (Tolerance::Abs(half), PRINTED)
            };
            let value = st.of(&s).map_or(f64::NAN, |v| v / scale);
            out.push(case(
                "foam-exact",
                format!("{} {}", step.section, st.name),
                st.source,
                (reference, value),
                unit,
                tolerance,
                why,
            ));
        }
    }
    out
}
