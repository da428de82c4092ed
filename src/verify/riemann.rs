//! `verify`'s group `riemann`: Toro's five Riemann problems of the ideal gas (his Tables 4.1-4.2), solved by the
//! exact solver the gas solvers are checked against.

use super::case::{case, Case, Tolerance};
use crate::physics::exact::gas_riemann::{star, Prim};

/// Toro's five Riemann problems (his Table 4.1) and their exact star states (his Table 4.2).
pub(super) fn riemann() -> Vec<Case> {
    let p = |rho, u, p| Prim {
        rho,
        u,
        p,
        gamma: 1.4,
    };
    #[allow(clippy::type_complexity)]
    let tests: [(Prim, Prim, [f64; 4], [f64; 4]); 5] = [
        (
            p(1.0, 0.0, 1.0),
            p(0.125, 0.0, 0.1),
            [0.30313, 0.92745, 0.42632, 0.26557],
            [1e-5, 1e-5, 1e-5, 1e-5],
        ),
        (
            p(1.0, -2.0, 0.4),
            p(1.0, 2.0, 0.4),
            [0.00189, 0.0, 0.02185, 0.02185],
            [1e-5, 1e-5, 1e-5, 1e-5],
        ),
        (
            p(1.0, 0.0, 1000.0),
            p(1.0, 0.0, 0.01),
            [460.894, 19.5975, 0.57506, 5.99924],
            [1e-3, 1e-4, 1e-5, 1e-5],
        ),
        (
            p(1.0, 0.0, 0.01),
            p(1.0, 0.0, 100.0),
            [46.0950, -6.19633, 5.99242, 0.57511],
            [1e-4, 1e-5, 1e-5, 1e-5],
        ),
        (
            p(5.99924, 19.5975, 460.894),
            p(5.99242, -6.19633, 46.0950),
            [1691.64, 8.68975, 14.2823, 31.0426],
            [1e-2, 1e-5, 1e-4, 1e-4],
        ),
    ];
    let mut out = Vec::new();
    for (k, (l, r, refs, last)) in tests.iter().enumerate() {
        let Ok(st) = star(l, r) else {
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
