//! Pressure histories applied at the loaded end, with their first and second time integrals
//! in closed form (exact for the sampled, piecewise-linear case too), which the RPPL model
//! needs for the momentum M(t) (Eq 3.9) and the displacement u_f (Eq 3.7).
//!
//! - `Step`: p for t >= 0;
//! - `Steps`: piecewise constant, p_k from t_k on (p = 0 before the first);
//! - `Triangle`: P0 (1 - t/T0) up to T0, then 0 (Eq 6.4);
//! - `Exponential`: P0 exp(-t/T0) (Eq 3.12 without the atmospheric term);
//! - `Friedlander`: P (1 - t/Td) exp(-b t/Td) over the positive phase, 0 after Td (the
//!   negative phase is left out: a foam face does not pull);
//! - `Sampled`: linear between samples (t_k, p_k), 0 before the first and after the last;
//!   built with [`Load::sampled`], which caches the integrals at the samples so any
//!   integral costs one binary search, however long the record.
//!
//! Time 0 is the arrival. Pure numerics: the spec parser that reads files lives outside
//! `physics`.

/// A pressure history (Pa against s).
#[derive(Debug, Clone, PartialEq)]
pub enum Load {
    Step {
        p: f64,
    },
    Steps {
        t: Vec<f64>,
        p: Vec<f64>,
    },
    Triangle {
        p0: f64,
        t0: f64,
    },
    Exponential {
        p0: f64,
        t0: f64,
    },
    Friedlander {
        p: f64,
        td: f64,
        b: f64,
    },
    /// Build with [`Load::sampled`]: `cum[k]` holds (I1, I2) at `t[k]`.
    Sampled {
        t: Vec<f64>,
        p: Vec<f64>,
        cum: Vec<(f64, f64)>,
    },
}

/// (I1, I2) over a linear piece of length h from p0 to p1, given (I1, I2) at its start.
fn piece_integrals((i1, i2): (f64, f64), p0: f64, p1: f64, h: f64) -> (f64, f64) {
    (
        i1 + 0.5 * (p0 + p1) * h,
        i2 + i1 * h + h * h * (2.0 * p0 + p1) / 6.0,
    )
}

impl Load {
    /// A sampled history (times increasing), with its integrals at the samples cached.
    pub fn sampled(t: Vec<f64>, p: Vec<f64>) -> Load {
        let mut cum = Vec::with_capacity(t.len());
        let mut acc = (0.0, 0.0);
        for k in 0..t.len() {
            if k > 0 {
                acc = piece_integrals(acc, p[k - 1], p[k], t[k] - t[k - 1]);
            }
            cum.push(acc);
        }
        Load::Sampled { t, p, cum }
    }

    /// p(t).
    pub fn at(&self, t: f64) -> f64 {
        if t < 0.0 {
            return 0.0;
        }
        match self {
            Load::Step { p } => *p,
            Load::Steps { t: ts, p } => match ts.iter().rposition(|&tk| tk <= t) {
                Some(k) => p[k],
                None => 0.0,
            },
            Load::Triangle { p0, t0 } => {
                if t <= *t0 {
                    p0 * (1.0 - t / t0)
                } else {
                    0.0
                }
            }
            Load::Exponential { p0, t0 } => p0 * (-t / t0).exp(),
            Load::Friedlander { p, td, b } => {
                if t <= *td {
                    let x = t / td;
                    p * (1.0 - x) * (-b * x).exp()
                } else {
                    0.0
                }
            }
            Load::Sampled { t: ts, p, .. } => {
                if ts.is_empty() || t < ts[0] || t > ts[ts.len() - 1] {
                    return 0.0;
                }
                let k = ts
                    .partition_point(|&tk| tk <= t)
                    .saturating_sub(1)
                    .min(ts.len() - 2);
                let (ta, tb) = (ts[k], ts[k + 1]);
                let f = if tb > ta { (t - ta) / (tb - ta) } else { 0.0 };
                p[k] + f * (p[k + 1] - p[k])
            }
        }
    }

    /// The impulse so far, I1(t) = integral_0^t p.
    pub fn impulse(&self, t: f64) -> f64 {
        self.integrals(t).0
    }

    /// (I1, I2): integral_0^t p and integral_0^t integral_0^s p, exactly.
    pub fn integrals(&self, t: f64) -> (f64, f64) {
        if t <= 0.0 {
            return (0.0, 0.0);
        }
        match self {
            Load::Step { p } => (p * t, 0.5 * p * t * t),
            Load::Steps { t: ts, p } => {
                // piecewise constant: sum over pieces
                let (mut i1, mut i2) = (0.0, 0.0);
                for k in 0..ts.len() {
                    let a = ts[k].max(0.0);
                    if a >= t {
                        break;
                    }
                    let b = ts.get(k + 1).copied().unwrap_or(f64::INFINITY).min(t);
                    let h = b - a;
                    i2 += i1 * h + 0.5 * p[k] * h * h;
                    i1 += p[k] * h;
                }
                (i1, i2)
            }
            Load::Triangle { p0, t0 } => {
                let s = t.min(*t0);
                let i1 = p0 * (s - s * s / (2.0 * t0));
                let i2 = p0 * (s * s / 2.0 - s * s * s / (6.0 * t0));
                if t <= *t0 {
                    (i1, i2)
                } else {
                    (i1, i2 + i1 * (t - t0))
                }
            }
            Load::Exponential { p0, t0 } => {
                let e = (-t / t0).exp();
                (p0 * t0 * (1.0 - e), p0 * t0 * (t - t0 * (1.0 - e)))
            }
            Load::Friedlander { p, td, b } => {
                let s = t.min(*td);
                let (i1, i2) = friedlander_integrals(*p, *td, *b, s);
                if t <= *td {
                    (i1, i2)
                } else {
                    (i1, i2 + i1 * (t - td))
                }
            }
            Load::Sampled { t: ts, p, cum } => {
                // knots at or before t; p = 0 before the first and after the last
                let k = ts.partition_point(|&tk| tk <= t);
                if k == 0 {
                    (0.0, 0.0)
                } else if k == ts.len() {
                    let (i1, i2) = cum[k - 1];
                    (i1, i2 + i1 * (t - ts[k - 1]))
                } else {
                    let (a, b) = (ts[k - 1], ts[k]);
                    let h = t - a;
                    let pe = p[k - 1] + (p[k] - p[k - 1]) * h / (b - a);
                    piece_integrals(cum[k - 1], p[k - 1], pe, h)
                }
            }
        }
    }

    /// Times where p or its slope jumps (quadrature panels end there).
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Load::Step { .. } | Load::Exponential { .. } => vec![0.0],
            Load::Steps { t, .. } | Load::Sampled { t, .. } => t.clone(),
            Load::Triangle { t0, .. } => vec![0.0, *t0],
            Load::Friedlander { td, .. } => vec![0.0, *td],
        }
    }

    /// The largest pressure of the history (at its breakpoints: every form here peaks at
    /// one, or is monotonic between them).
    pub fn peak(&self) -> f64 {
        match self {
            Load::Steps { p, .. } | Load::Sampled { p, .. } => {
                p.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            }
            _ => self
                .breakpoints()
                .into_iter()
                .map(|t| self.at(t))
                .fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// The time after which p stays zero, if there is one.
    pub fn end(&self) -> Option<f64> {
        match self {
            Load::Step { .. } | Load::Exponential { .. } => None,
            Load::Steps { p, .. } => (p.last() == Some(&0.0))
                .then(|| self.breakpoints().last().copied())
                .flatten(),
            Load::Triangle { t0, .. } => Some(*t0),
            Load::Friedlander { td, .. } => Some(*td),
            Load::Sampled { t, .. } => t.last().copied(),
        }
    }
}

/// First and second integrals of P (1 - t/Td) exp(-b t/Td) from 0 to s (s <= Td).
///
/// In the form's own time u = t/Td, x = s/Td: with g_n(z) = integral_0^1 v^n e^(-z v) dv
/// and z = b x,
///   I1 = P Td (x g0 - x^2 g1),
///   I2 = P Td^2 (x^2 (g0 - g1) + x^3 (g2 - g1)),
/// sums of terms of one sign for 0 <= x <= 1 (g0 - g1 and g1 - g2 are integrals of positive
/// functions), so no digits cancel there; [`g012`] holds the g_n to full precision for
/// every z. The plain closed form, (1 - e^(-ks))/k and its kin with k = b/Td, cancels as k
/// goes to 0: `friedlander:2MPa:6ms:1e-7` gave an RPPL L_cr of 1.06 mm for ~509 (issue 49).
fn friedlander_integrals(p: f64, td: f64, b: f64, s: f64) -> (f64, f64) {
    let x = s / td;
    let (g0, g1, g2) = g012(b * x);
    let i1 = p * td * (x * g0 - x * x * g1);
    let i2 = p * td * td * (x * x * (g0 - g1) - x * x * x * (g1 - g2));
    (i1, i2)
}

/// (g0, g1, g2)(z), g_n(z) = integral_0^1 v^n e^(-z v) dv: by the series
/// sum_m (-z)^m / (m! (n + m + 1)) for |z| < 2 (its terms fall below 1e-17 of the first by
/// m = 30, and alternate without cancelling more than e^2 ~ a digit), by the closed forms
/// g0 = (1 - e^-z)/z, g1 = (1 - e^-z (1 + z))/z^2, g2 = (2 - e^-z (z^2 + 2z + 2))/z^3 beyond
/// (where the subtraction loses at most the digit it lost at z = 2).
pub(crate) fn g012(z: f64) -> (f64, f64, f64) {
    if z.abs() < 2.0 {
        let (mut g0, mut g1, mut g2) = (0.0, 0.0, 0.0);
        // term = (-z)^m / m!
        let mut term = 1.0;
        for m in 0..40 {
            let mf = m as f64;
            g0 += term / (mf + 1.0);
            g1 += term / (mf + 2.0);
            g2 += term / (mf + 3.0);
            term *= -z / (mf + 1.0);
            if term.abs() < 1e-18 {
                break;
            }
        }
        (g0, g1, g2)
    } else {
        let e = (-z).exp();
        (
            -(-z).exp_m1() / z,
            (1.0 - e * (1.0 + z)) / (z * z),
            (2.0 - e * (z * z + 2.0 * z + 2.0)) / (z * z * z),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::numerics::quadrature::integrate as quad;

    /// The Friedlander integrals over b from 1e-12 to 50 and s over the positive phase,
    /// against an adaptive-free quadrature of the form itself (Gauss-Legendre panels, 1e-12
    /// relative for these smooth integrands): the closed form cancelled as b/Td -> 0 (issue
    /// 49). Td from 1 us to 10 s: the form is scale-free in Td, so the errors must be too.
    #[test]
    fn friedlander_integrals_hold_for_every_decay() {
        for &td in &[1e-6, 6e-3, 10.0] {
            for &b in &[
                0.0, 1e-12, 1e-9, 1e-7, 1e-4, 0.01, 0.3, 1.0, 1.99, 2.0, 2.01, 5.0, 17.0, 50.0,
            ] {
                let l = Load::Friedlander { p: 2e6, td, b };
                for &x in &[1e-6, 0.01, 0.25, 0.5, 0.9, 1.0] {
                    let t = x * td;
                    let i1 = quad(|u| l.at(u), 0.0, t, 400);
                    let i2 = quad(|u| (t - u) * l.at(u), 0.0, t, 400);
                    let (a, c) = l.integrals(t);
                    assert!(
                        (a / i1 - 1.0).abs() < 1e-11,
                        "td {td} b {b} x {x}: I1 {a} vs {i1}"
                    );
                    assert!(
                        (c / i2 - 1.0).abs() < 1e-11,
                        "td {td} b {b} x {x}: I2 {c} vs {i2}"
                    );
                }
            }
        }
        // the triangle's at b = 0 exactly, and past the phase the impulse holds
        let l = Load::Friedlander {
            p: 2e6,
            td: 6e-3,
            b: 1e-7,
        };
        assert!((l.impulse(1.0) / 6000.0 - 1.0).abs() < 1e-7);
    }

    #[test]
    fn integrals_against_quadrature() {
        let loads = [
            Load::Step { p: 2e6 },
            Load::Steps {
                t: vec![0.0, 1e-3, 2.5e-3],
                p: vec![3e6, 1e6, 0.0],
            },
            Load::Triangle {
                p0: 6e6,
                t0: 1.1e-3,
            },
            Load::Exponential {
                p0: 4e6,
                t0: 0.32e-3,
            },
            Load::Friedlander {
                p: 1.2e6,
                td: 4e-3,
                b: 1.3,
            },
            Load::sampled(
                vec![0.0, 0.5e-3, 1.7e-3, 3e-3],
                vec![2e6, 1.5e6, 0.4e6, 0.0],
            ),
        ];
        for l in &loads {
            for &t in &[0.3e-3, 1.0e-3, 2.0e-3, 5e-3] {
                let mut bps = l.breakpoints();
                bps.push(t);
                bps.retain(|&b| b >= 0.0 && b <= t);
                bps.sort_by(f64::total_cmp);
                let mut i1 = 0.0;
                let mut i2 = 0.0;
                for w in bps.windows(2) {
                    i1 += quad(|x| l.at(x), w[0], w[1], 200);
                    i2 += quad(|x| (t - x) * l.at(x), w[0], w[1], 200);
                }
                let (a, b) = l.integrals(t);
                assert!(
                    (a - i1).abs() <= 1e-9 * i1.abs().max(1.0),
                    "{l:?} t {t}: I1 {a} vs {i1}"
                );
                assert!(
                    (b - i2).abs() <= 1e-9 * i2.abs().max(1e-6),
                    "{l:?} t {t}: I2 {b} vs {i2}"
                );
            }
        }
    }
}
