//! Composite 5-point Gauss-Legendre quadrature: exact for polynomials of degree 9 on each
//! panel, used for the RPPL energies and as the independent check of closed forms.

/// Nodes on [-1, 1] and their weights.
pub const GL5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// Integral of `f` over [a, b] with `panels` equal panels.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let h = (b - a) / panels as f64;
    let mut s = 0.0;
    for k in 0..panels {
        let c = a + (k as f64 + 0.5) * h;
        for (x, w) in GL5 {
            s += w * f(c + 0.5 * h * x);
        }
    }
    s * 0.5 * h
}

#[cfg(test)]
mod tests {
    #[test]
    fn exact_for_degree_nine_and_accurate_for_smooth() {
        let p = |x: f64| 3.0 * x.powi(9) - x.powi(4) + 2.0;
        let exact = 3.0 / 10.0 * 2f64.powi(10) - 2f64.powi(5) / 5.0 + 4.0;
        assert!((super::integrate(p, 0.0, 2.0, 1) - exact).abs() < 1e-10);
        assert!((super::integrate(f64::sin, 0.0, std::f64::consts::PI, 8) - 2.0).abs() < 1e-13);
    }
}
