//! A foam's wave reflected at a rigid wall (seed Sec 5.6, Eqs 5.4-5.7): the state behind
//! the reflected wave on the envelope, solved exactly, and the plateau it gives a long
//! specimen (the elastic precursor reflected, Eq 5.4; its tangent estimate, Eq 5.6).
//! Checked against the seed's Table 5.1 foams (Eq 5.6: 0.420 and 0.699 MPa; the exact root:
//! the 0.425 and 0.71 MPa of its finite-volume runs) and the projectile of Sec 5.6.2.

use crate::physics::material::Envelope;

/// The state behind a wave reflecting at a rigid wall (Eqs 5.4 and 5.7): from the
/// pre-wave state (sigma2, eps2) moving at v2 toward the wall, the post-wave state on
/// the envelope with (sigma3 - sigma2)(eps3 - eps2) = rho0 v2^2 and v3 = 0. The first
/// root above eps2, bracketed and bisected to round-off.
pub fn reflect_at_wall(env: &Envelope, sigma2: f64, eps2: f64, v2: f64, rho0: f64) -> (f64, f64) {
    let target = rho0 * v2 * v2;
    let g = |e: f64| (env.stress(e) - sigma2) * (e - eps2) - target;
    let mut lo = eps2;
    let mut hi = eps2;
    // march toward eps = 1 (g -> +inf there) to bracket the first root
    let mut step = ((1.0 - eps2) * 1e-3).max(1e-12);
    while g(hi) <= 0.0 {
        lo = hi;
        hi = (hi + step).min(1.0 - 1e-15);
        step *= 1.5;
        if hi >= 1.0 - 1e-15 {
            break;
        }
    }
    let e3 = crate::numerics::optimize::bisect(|e| -g(e), lo, hi);
    (env.stress(e3), e3)
}

/// The plateau transmitted for L > L_cr: the elastic precursor (sigma_p0, moving at
/// sigma_p0 / (a_E rho0), Eq 5.3) reflected at the wall, Eq 5.4 solved exactly.
pub fn reflected_precursor(env: &Envelope) -> f64 {
    // rho0 v2^2 = sigma_p0^2 / E whatever the density (a_E^2 = E / rho0)
    let s = env.sigma_p0();
    reflect_at_wall(env, s, env.eps_p0, s / env.e_pa.sqrt(), 1.0).0
}

/// Eq 5.6: the tangent approximation of the same plateau.
pub fn reflected_precursor_tangent(env: &Envelope) -> f64 {
    let s = env.sigma_p0();
    s + (env.a * env.alpha / (1.0 - env.eps_p0).powf(env.alpha + 1.0)).sqrt() * s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflected_plateaus_of_the_cement_foams() {
        // Table 5.1; Eq 5.6 gives 0.420 and 0.699 MPa (Sec 5.6.1)
        let c384 = Envelope {
            e_pa: 24e6,
            a: 1.0 / 350.0,
            alpha: 2.9,
            eps_p0: 0.016,
        };
        let c480 = Envelope {
            e_pa: 35e6,
            a: 1.0 / 250.0,
            alpha: 2.8,
            eps_p0: 0.018,
        };
        assert!((reflected_precursor_tangent(&c384) / 1e6 - 0.420).abs() < 0.5e-3);
        assert!((reflected_precursor_tangent(&c480) / 1e6 - 0.699).abs() < 0.5e-3);
        // solved exactly, Eq 5.4 gives the plateau the seed's finite-volume runs found,
        // 0.425 and 0.71 MPa (Sec 5.6.1), above the tangent estimate (the secant is steeper)
        for (env, fv) in [(c384, 0.425e6), (c480, 0.71e6)] {
            let (s3, e3) = reflect_at_wall(
                &env,
                env.sigma_p0(),
                env.eps_p0,
                env.sigma_p0() / env.e_pa.sqrt(),
                1.0,
            );
            // both wave relations hold at the solution
            let lhs = (s3 - env.sigma_p0()) * (e3 - env.eps_p0);
            assert!((lhs / (env.sigma_p0().powi(2) / env.e_pa) - 1.0).abs() < 1e-10);
            assert!((s3 - env.stress(e3)).abs() < 1e-6);
            assert!((s3 / fv - 1.0).abs() < 0.01, "exact {s3} vs FV {fv}");
            assert!(s3 > reflected_precursor_tangent(&env));
            assert_eq!(reflected_precursor(&env), s3);
        }
    }

    #[test]
    fn the_projectile_of_sec_5_6_2() {
        // sigma2 = 1.0 MPa, eps2 = 0.55, v2 = 23.5 m/s in cement-384: sigma3 = 2.46 MPa
        let c384 = Envelope {
            e_pa: 24e6,
            a: 1.0 / 350.0,
            alpha: 2.9,
            eps_p0: 0.016,
        };
        let (s3, _) = reflect_at_wall(&c384, 1.0e6, 0.55, 23.5, 384.0);
        assert!((s3 / 1e6 - 2.46).abs() < 0.005, "{s3}");
    }
}
