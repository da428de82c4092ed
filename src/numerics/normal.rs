//! The standard normal distribution's cumulative function, for probabilities of figures
//! with a stated uncertainty.

/// `P(Z <= x)` for a standard normal `Z`, from the complementary error function of W. H.
/// Press et al.'s Chebyshev fit (`erfcc`, fractional error under 1.2e-7 everywhere).
pub fn cdf(x: f64) -> f64 {
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

/// The complementary error function (fractional error under 1.2e-7).
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the tabulated values (Abramowitz and Stegun Table 26.1) and the symmetry.
    #[test]
    fn the_normal_cdf_at_tabulated_points() {
        for (x, p) in [
            (0.0, 0.5),
            (1.0, 0.841_344_746),
            (1.959_963_985, 0.975),
            (2.0, 0.977_249_868),
            (3.0, 0.998_650_102),
            (-1.5, 0.066_807_201),
        ] {
            assert!((cdf(x) - p).abs() < 2e-7, "{x}: {} vs {p}", cdf(x));
        }
        for x in [0.3, 1.7, 4.2] {
            assert!((cdf(x) + cdf(-x) - 1.0).abs() < 1e-7);
        }
    }
}
