//! WAF limiter functions (seed Eq 4.19; Toro 1999, Sec 14.3): phi(r, |c|) =
//! 1 - (1 - |c|) B(r), where B is the flux limiter of the TVD version of WAF. phi = 1 is the
//! first-order Godunov flux, phi = |c| the unlimited second-order WAF flux.

/// The limiter used in the TVD WAF flux of Eq 4.15.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Limiter {
    /// Van Leer, Eq 4.19: B(r) = 2r / (1 + r) for r > 0.
    VanLeer,
    /// SUPERBEE: B(r) = max(0, min(2r, 1), min(r, 2)).
    Superbee,
}

/// r of Eq 4.18 (and of Toro's WAF, Sec 14.3): the upwind jump over the local one (0 when
/// the local jump vanishes: the wave carries nothing and the limiter does not matter).
#[inline]
pub fn ratio(up: f64, local: f64) -> f64 {
    if local == 0.0 {
        0.0
    } else {
        up / local
    }
}

impl Limiter {
    /// phi(r, |c|) of Eq 4.19 (Van Leer) or its SUPERBEE counterpart.
    #[inline]
    pub fn phi(self, r: f64, c_abs: f64) -> f64 {
        if r.is_nan() || r <= 0.0 {
            return 1.0;
        }
        let b = match self {
            Limiter::VanLeer => 2.0 * r / (1.0 + r),
            Limiter::Superbee => (2.0 * r).min(1.0).max(r.min(2.0)),
        };
        1.0 - (1.0 - c_abs) * b
    }
}

#[cfg(test)]
mod tests {
    use super::Limiter;

    #[test]
    fn limiters_against_their_formulas() {
        let c = 0.6;
        for l in [Limiter::VanLeer, Limiter::Superbee] {
            // r <= 0 (and NaN): Godunov; r = 1: unlimited WAF (phi = |c|)
            assert_eq!(l.phi(-1.0, c), 1.0);
            assert_eq!(l.phi(f64::NAN, c), 1.0);
            assert!((l.phi(1.0, c) - c).abs() < 1e-15);
        }
        // Eq 4.19 at r = 3: 1 - (1 - c) 6/4
        assert!((Limiter::VanLeer.phi(3.0, c) - (1.0 - 0.4 * 1.5)).abs() < 1e-15);
        // Toro's SUPERBEE pieces: 1 - 2(1-|c|)r, |c|, 1 - (1-|c|)r, 2|c| - 1
        let sb = Limiter::Superbee;
        assert!((sb.phi(0.25, c) - (1.0 - 2.0 * 0.4 * 0.25)).abs() < 1e-15);
        assert!((sb.phi(0.75, c) - c).abs() < 1e-15);
        assert!((sb.phi(1.5, c) - (1.0 - 0.4 * 1.5)).abs() < 1e-15);
        assert!((sb.phi(5.0, c) - (2.0 * c - 1.0)).abs() < 1e-15);
    }
}
