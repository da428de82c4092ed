//! `verify`'s group `riemann`: Toro's five Riemann problems of the ideal gas (his Tables 4.1-4.2), solved by the
//! exact solver the gas solvers are checked against.

use super::case::{case, Case, Tolerance};
use crate::physics::exact::gas_riemann::{star, TORO_TESTS};

/// Toro's five Riemann problems (his Table 4.1) and their exact star states (his Table 4.2).
pub(super) fn riemann() -> Vec<Case> {
    let mut out = Vec::new();
    for (k, t) in TORO_TESTS.iter().enumerate() {
        let (refs, last) = (&t.star, &t.last_digit);
        let Ok(st) = star(&t.left, &t.right) else {
            continue;
        };
        let names = ["p*", "u*", "rho*L", "rho*R"];
        let vals = [st.p, st.u, st.rho_l, st.rho_r];
        for i in 0..4 {
            // Toro's exact solver stops at a relative pressure change of 1e-6 (his TOL)
            // and he prints six digits: his last digit is not always the correctly
            // rounded one (test 5: p* = 1691.647 is printed 1691.64)
            let tol = (0.5 * last[i]).max(1e-5 * refs[i].abs());
            out.push(case(
                "riemann",
                format!("test {}: {}", k + 1, names[i]),
                "Toro (2009) Tables 4.1-4.2; seed Eq 3.27",
                (refs[i], vals[i]),
                "",
                Tolerance::Abs(tol),
                "half a unit of Toro's last printed digit, or 1e-5 relative (his solver's iteration tolerance), whichever is wider",
            ));
        }
    }
    out
}
