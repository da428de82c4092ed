//! Dispersion in a bar: the first longitudinal mode of the Pochhammer-Chree frequency
//! equation (Pochhammer 1876, Chree 1889), and a pulse carried along the bar by it.
//!
//! Axisymmetric waves `exp(i (k x - w t))` in a solid cylinder of radius `a` satisfy
//!
//! `(2 p / a)(q^2 + k^2) J1(p a) J1(q a) - (q^2 - k^2)^2 J0(p a) J1(q a)
//!     - 4 k^2 p q J1(p a) J0(q a) = 0`,
//!
//! with `p^2 = w^2 / c1^2 - k^2`, `q^2 = w^2 / c2^2 - k^2`, `c1` and `c2` the dilatational and
//! shear speeds. Divided by `q` and written with `Jhat0(s) = J0(sqrt s)` and
//! `Jhat1(s) = J1(sqrt s) / sqrt s` (entire functions of `s`, so one form serves both signs of
//! `p^2` and `q^2`: a negative argument is the modified Bessel function), every term is real:
//!
//! `2 (Q + K) P Jhat1(P) Jhat1(Q) - (Q - K)^2 Jhat0(P) Jhat1(Q) - 4 K P Jhat1(P) Jhat0(Q) = 0`,
//!
//! `P = p^2 a^2`, `Q = q^2 a^2`, `K = k^2 a^2`. For the first mode the phase velocity falls
//! from the bar speed `c0 = sqrt(E / rho)` at long wavelengths (Rayleigh's limit
//! `c / c0 = 1 - nu^2 pi^2 (a / Lambda)^2`) to the Rayleigh surface-wave speed at short ones.
//!
//! What is corrected: the phase of each frequency (the pulse's shape), not the radial
//! distribution of strain over the section (the gauge reads the surface); above the table's
//! last frequency (`w a / c0` of [`OMEGA_MAX`], past which a bar's gauges see little energy)
//! the phase velocity is held at its last value.

/// The largest dimensionless frequency `w a / c0` of the table.
pub const OMEGA_MAX: f64 = 6.0;
const KAPPA_STEP: f64 = 0.005;

/// `J0(sqrt s)` by its power series (s of either sign; `|s|` up to a few hundred here).
pub fn jhat0(s: f64) -> f64 {
    let (mut term, mut sum) = (1.0, 1.0);
    for m in 1..400 {
        term *= -0.25 * s / (m * m) as f64;
        sum += term;
        if term.abs() <= 1e-17 * sum.abs() && m as f64 > 0.5 * s.abs().sqrt() {
            break;
        }
    }
    sum
}

/// `J1(sqrt s) / sqrt s` by its power series (its value at 0 is 1/2).
pub fn jhat1(s: f64) -> f64 {
    let (mut term, mut sum) = (0.5, 0.5);
    for m in 1..400 {
        term *= -0.25 * s / (m * (m + 1)) as f64;
        sum += term;
        if term.abs() <= 1e-17 * sum.abs() && m as f64 > 0.5 * s.abs().sqrt() {
            break;
        }
    }
    sum
}

/// The root of `f` between `lo` and `hi`, where it changes sign (either way).
fn root(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let s = if f(lo) > 0.0 { 1.0 } else { -1.0 };
    crate::numerics::optimize::bisect(|x| s * f(x), lo, hi)
}

/// `(c0/c1)^2` and `(c0/c2)^2` for Poisson's ratio `nu`.
fn speed_ratios(nu: f64) -> (f64, f64) {
    ((1.0 + nu) * (1.0 - 2.0 * nu) / (1.0 - nu), 2.0 * (1.0 + nu))
}

/// The frequency equation (module notes) at phase velocity `zeta = c / c0` and `kappa = k a`,
/// divided by `kappa^4` so that it stays of order one as `kappa -> 0`.
pub fn frequency_equation(zeta: f64, kappa: f64, nu: f64) -> f64 {
    let (r1, r2) = speed_ratios(nu);
    let k2 = kappa * kappa;
    let (p, q) = (k2 * (zeta * zeta * r1 - 1.0), k2 * (zeta * zeta * r2 - 1.0));
    let (j0p, j1p, j0q, j1q) = (jhat0(p), jhat1(p), jhat0(q), jhat1(q));
    (2.0 * (q + k2) * p * j1p * j1q - (q - k2).powi(2) * j0p * j1q - 4.0 * k2 * p * j1p * j0q)
        / (k2 * k2)
}

/// The Rayleigh surface-wave speed over `c0`: the root in (0, 1) of Rayleigh's cubic
/// `x^3 - 8 x^2 + (24 - 16 g) x - 16 (1 - g) = 0`, `x = (c_R / c2)^2`, `g = (c2 / c1)^2`
/// (negative at 0, 1 at 1).
pub fn rayleigh_ratio(nu: f64) -> f64 {
    let (r1, r2) = speed_ratios(nu);
    let g = r1 / r2; // (c2/c1)^2
    let f = |x: f64| ((x - 8.0) * x + 24.0 - 16.0 * g) * x - 16.0 * (1.0 - g);
    let x = root(f, 0.0, 1.0);
    (x / r2).sqrt()
}

/// The first mode's phase velocity over a range of frequencies, for one Poisson ratio.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseVelocity {
    pub nu: f64,
    /// `w a / c0`, increasing from 0.
    omega: Vec<f64>,
    /// `c / c0` there.
    zeta: Vec<f64>,
}

impl PhaseVelocity {
    /// The first mode for Poisson's ratio `nu` in (0, 0.5): followed from the long-wave limit
    /// in steps of `k a` of 0.005, each root bracketed just below the last and bisected.
    pub fn first_mode(nu: f64) -> Result<PhaseVelocity, super::super::Setting> {
        if !(nu > 0.0 && nu < 0.5) {
            return Err(super::super::Setting {
                what: "Poisson's ratio of a dispersive bar",
                expected: "in (0, 0.5)",
                got: format!("{nu}"),
            });
        }
        let mut omega = vec![0.0];
        let mut zeta = vec![1.0];
        let floor = 0.5 * rayleigh_ratio(nu);
        let mut kappa = 0.0;
        let mut last: f64 = 1.0;
        while *omega.last().unwrap_or(&0.0) < OMEGA_MAX {
            kappa += KAPPA_STEP;
            let f = |z: f64| frequency_equation(z, kappa, nu);
            // step down from just above the last root to the first change of sign
            let mut hi = (last + 1e-9).min(1.0 + 1e-9);
            let f_hi = f(hi);
            let mut lo = hi;
            let mut found = false;
            for _ in 0..2000 {
                lo = hi - 2e-4;
                if lo < floor {
                    break;
                }
                if f(lo).signum() != f_hi.signum() {
                    found = true;
                    break;
                }
                hi = lo;
            }
            if !found {
                break;
            }
            let z = root(f, lo, hi);
            omega.push(kappa * z);
            zeta.push(z);
            last = z;
        }
        Ok(PhaseVelocity { nu, omega, zeta })
    }

    /// `c / c0` at the dimensionless frequency `w a / c0` (linear between the table's
    /// points, held at the last one beyond it).
    pub fn ratio_at(&self, omega: f64) -> f64 {
        let w = omega.abs();
        let i = self.omega.partition_point(|&o| o < w);
        if i == 0 {
            return self.zeta[0];
        }
        if i >= self.omega.len() {
            return *self.zeta.last().unwrap_or(&1.0);
        }
        let (o0, o1) = (self.omega[i - 1], self.omega[i]);
        let s = (w - o0) / (o1 - o0);
        self.zeta[i - 1] + s * (self.zeta[i] - self.zeta[i - 1])
    }

    /// The largest frequency of the table (`w a / c0`).
    pub fn omega_max(&self) -> f64 {
        *self.omega.last().unwrap_or(&0.0)
    }
}

/// `x` (a whole channel, step `dt`) carried `distance_m` along a bar of bar speed `c0` and
/// radius `radius_m`: each frequency delayed by `distance / c(w)` (a negative distance
/// carries it back towards where it came from). Zero-padded to twice its length, so what
/// moves past either end is dropped, not wrapped round.
pub fn propagate(
    x: &[f64],
    dt: f64,
    distance_m: f64,
    c0: f64,
    radius_m: f64,
    pv: &PhaseVelocity,
) -> Vec<f64> {
    use realfft::num_complex::Complex;
    let n = x.len();
    if n < 2 {
        return x.to_vec();
    }
    let m = (2 * n).next_power_of_two();
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(m);
    let inv = planner.plan_fft_inverse(m);
    let mut buf = vec![0.0; m];
    buf[..n].copy_from_slice(x);
    let mut spec = fwd.make_output_vec();
    // sizes come from the planner itself: the transforms cannot fail
    if fwd.process(&mut buf, &mut spec).is_err() {
        return x.to_vec();
    }
    let df = 1.0 / (m as f64 * dt);
    for (j, c) in spec.iter_mut().enumerate() {
        let w = 2.0 * std::f64::consts::PI * df * j as f64;
        let speed = c0 * pv.ratio_at(w * radius_m / c0);
        let phase = -w * distance_m / speed;
        *c *= Complex::new(phase.cos(), phase.sin());
    }
    // the transform of a real signal: the zero and Nyquist bins are real
    spec[0].im = 0.0;
    if let Some(last) = spec.last_mut() {
        last.im = 0.0;
    }
    let mut out = inv.make_output_vec();
    if inv.process(&mut spec, &mut out).is_err() {
        return x.to_vec();
    }
    out.truncate(n);
    for v in &mut out {
        *v /= m as f64;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series against tabulated values (Abramowitz & Stegun Table 9.1 and 9.8):
    /// J0(1) = 0.7651976866, J1(2) = 0.5767248078, I0(1) = 1.2660658778,
    /// I1(2) = 1.5906368546.
    #[test]
    fn the_series_are_bessel_functions() {
        assert!((jhat0(1.0) - 0.765_197_686_6).abs() < 1e-10);
        assert!((jhat1(4.0) * 2.0 - 0.576_724_807_8).abs() < 1e-10);
        assert!((jhat0(-1.0) - 1.266_065_877_8).abs() < 1e-10);
        assert!((jhat1(-4.0) * 2.0 - 1.590_636_854_6).abs() < 1e-10);
        // a zero of J0 at 2.404825558 and of J1 at 3.831705970
        assert!(jhat0(2.404_825_557_7f64.powi(2)).abs() < 1e-9);
        assert!(jhat1(3.831_705_970_2f64.powi(2)).abs() < 1e-9);
    }

    /// Rayleigh's long-wave limit, `c/c0 = 1 - nu^2 kappa^2 / 4` to order `kappa^2`, and the
    /// short-wave limit, the Rayleigh speed (0.9194 c2 for nu = 0.25, Viktorov's value).
    #[test]
    fn the_first_mode_has_both_limits() {
        for nu in [0.25, 0.29, 0.33] {
            let pv = PhaseVelocity::first_mode(nu).unwrap();
            for kappa in [0.05, 0.1, 0.2] {
                let z = root(|z| frequency_equation(z, kappa, nu), 0.9, 1.0);
                let rayleigh = 1.0 - nu * nu * kappa * kappa / 4.0;
                // the next term is of order kappa^4
                assert!(
                    (z - rayleigh).abs() < 0.5 * kappa.powi(4),
                    "{nu} {kappa} {z}"
                );
                assert!((pv.ratio_at(kappa * z) - z).abs() < 1e-5);
            }
            let (_, r2) = speed_ratios(nu);
            let cr = rayleigh_ratio(nu);
            // over the table the phase velocity falls monotonically, to within 1% of the
            // Rayleigh speed at its end (it dips 0.5% below it near k a = 14, then rises back
            // to it: the first mode's known minimum)
            let last = pv.ratio_at(pv.omega_max());
            assert!((last - cr).abs() < 0.01 * cr, "{nu} {last} {cr}");
            assert!(pv.zeta.windows(2).all(|w| w[1] < w[0]));
            if nu == 0.25 {
                assert!((cr * r2.sqrt() - 0.9194).abs() < 1e-4, "{}", cr * r2.sqrt());
            }
        }
        assert!(PhaseVelocity::first_mode(0.5).is_err());
    }

    /// Carried out and back, a pulse is itself again; carried without dispersion (a long,
    /// smooth pulse), it is only delayed by `distance / c0`.
    #[test]
    fn propagation_is_a_delay_for_long_waves_and_reversible() {
        let pv = PhaseVelocity::first_mode(0.3).unwrap();
        let dt = 1e-6;
        let n = 2000;
        let pulse: Vec<f64> = (0..n)
            .map(|j| {
                let t = j as f64 * dt - 400e-6;
                (-(t / 60e-6).powi(2)).exp()
            })
            .collect();
        let (c0, a) = (5000.0, 0.005);
        let there = propagate(&pulse, dt, 1.0, c0, a, &pv);
        let back = propagate(&there, dt, -1.0, c0, a, &pv);
        let err = pulse
            .iter()
            .zip(&back)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // round-off of two transforms of 4096 points and what slips past the ends
        assert!(err < 1e-7, "{err}");
        // 1 m at 5000 m/s: 200 samples later; the Gaussian's content sits below
        // w a / c0 = 0.05, where c differs from c0 by 3e-4 at most
        let peak = there
            .iter()
            .enumerate()
            .fold((0, 0.0), |b, (j, &v)| if v > b.1 { (j, v) } else { b });
        assert_eq!(peak.0, 600);
        assert!((peak.1 - 1.0).abs() < 2e-3, "{}", peak.1);
    }

    /// A second implementation of the frequency equation in its original form, with `J0`,
    /// `J1`, `I0` and `I1` from Bessel's integrals (the trapezoidal rule on a periodic
    /// integrand, exact to round-off with 200 points), and `p`, `q` real or imaginary as the
    /// phase velocity makes them: its roots are the table's.
    #[test]
    fn the_table_solves_the_original_equation() {
        let bessel = |n: f64, x: f64, modified: bool| {
            let m = 200;
            let h = std::f64::consts::PI / m as f64;
            let mut s = 0.0;
            for j in 0..=m {
                let t = j as f64 * h;
                let w = if j == 0 || j == m { 0.5 } else { 1.0 };
                s += w * if modified {
                    (x * t.cos()).exp() * (n * t).cos()
                } else {
                    (n * t - x * t.sin()).cos()
                };
            }
            s * h / std::f64::consts::PI
        };
        for nu in [0.25_f64, 0.3] {
            let pv = PhaseVelocity::first_mode(nu).unwrap();
            let c1 = ((1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu))).sqrt();
            let c2 = 1.0 / (2.0 * (1.0 + nu)).sqrt();
            for kappa in [0.5, 1.5, 2.5, 4.0, 7.0] {
                // in units a = 1, c0 = 1: p = alpha, q = beta
                let f = |z: f64| {
                    let w = kappa * z;
                    let p2 = (w / c1).powi(2) - kappa * kappa;
                    let q2 = (w / c2).powi(2) - kappa * kappa;
                    let k2 = kappa * kappa;
                    // p is imaginary for the first mode (c < c1): p = i|p|, and
                    // J0(i x) = I0(x), J1(i x) = i I1(x)
                    let pa = (-p2).sqrt();
                    let (j0p, j1p_over_p) = (bessel(0.0, pa, true), bessel(1.0, pa, true) / pa);
                    // q real above the shear speed, imaginary below it
                    let (j0q, j1q_over_q) = if q2 >= 0.0 {
                        let qa = q2.sqrt();
                        (bessel(0.0, qa, false), bessel(1.0, qa, false) / qa)
                    } else {
                        let qa = (-q2).sqrt();
                        (bessel(0.0, qa, true), bessel(1.0, qa, true) / qa)
                    };
                    // the equation over q, with J1(p)/p and J1(q)/q as computed
                    2.0 * (q2 + k2) * p2 * j1p_over_p * j1q_over_q
                        - (q2 - k2).powi(2) * j0p * j1q_over_q
                        - 4.0 * k2 * p2 * j1p_over_p * j0q
                };
                // the table's c/c0 at this k a (its points are at k a = omega / zeta)
                let table = {
                    let ka: Vec<f64> = pv.omega.iter().zip(&pv.zeta).map(|(w, z)| w / z).collect();
                    let i = ka.partition_point(|&k| k < kappa).max(1);
                    let s = (kappa - ka[i - 1]) / (ka[i] - ka[i - 1]);
                    pv.zeta[i - 1] + s * (pv.zeta[i] - pv.zeta[i - 1])
                };
                let (lo, hi) = (table - 2e-3, table + 2e-3);
                assert!(f(lo).signum() != f(hi).signum(), "{nu} {kappa} {table}");
                let exact = root(f, lo, hi);
                assert!((exact - table).abs() < 2e-4, "{nu} {kappa} {exact} {table}");
            }
        }
    }
}
