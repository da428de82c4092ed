//! The two-step design of a foam cladding (seed Ch. 6).
//!
//! Step 1, stress (short time scale): a foam of plateau sigma_p0 = k_sigma sigma_as (Eq 6.1)
//! turns a blast (P0, i0) into a rectangular pulse of amplitude sigma_p0 when it is longer
//! than L_cr; with p_sigma = P0 / sigma_p0 (Eq 6.7) and i_L = i0 / sqrt(rho eps_D sigma_p0)
//! (Eq 6.8), L_cr of a triangular blast is Eq 6.6 and the iso-L_cr curves of the
//! p_sigma-i_L chart are Eq 6.9.
//!
//! Step 2, deflection (long time scale): the transmitted rectangular pulse drives the
//! structure's elastic SDOF model m y'' + k y = sigma f(t) (Eq 6.10); with p = sigma /
//! (y_c k) and i = i0 / (y_c sqrt(m k)) (Eqs 6.14) the iso-damage curve y_max = y_c is
//! Eq 6.20 for rectangles. For other pulse shapes the Duhamel integral (Eq 6.16) is
//! evaluated exactly for piecewise-linear pulses (triangles are exactly that; exponential
//! and Friedlander pulses are sampled finely enough for 1e-5), and its maximum is found from
//! the roots of y' (Eq 6.17) during the pulse and the free-vibration amplitude after it.

use super::rppl::{triangle_l_cr, Rppl};

/// p_sigma of Eq 6.7.
pub fn p_sigma(p0: f64, sigma0: f64) -> f64 {
    p0 / sigma0
}

/// i_L of Eq 6.8 (m).
pub fn i_l(i0: f64, foam: &Rppl) -> f64 {
    i0 / (foam.rho * foam.eps_d * foam.sigma0).sqrt()
}

/// i_L on the iso-L_cr curve through p_sigma (Eq 6.9); None for p_sigma <= 1 (no
/// compaction, any impulse is attenuated).
pub fn iso_l_cr(l_cr: f64, p_sigma: f64) -> Option<f64> {
    if p_sigma <= 1.0 {
        None
    } else if p_sigma <= 2.0 {
        Some(3f64.sqrt() / 4.0 * l_cr * (1.0 - 1.0 / p_sigma).powf(-1.5) * p_sigma.sqrt())
    } else {
        Some(l_cr * (1.0 - 4.0 / (3.0 * p_sigma)).powf(-0.5))
    }
}

/// The equivalent elastic SDOF structure (per unit area) and its damage criterion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Structure {
    /// Stiffness k (N/m per m^2).
    pub k: f64,
    /// Mass m (kg/m^2).
    pub m: f64,
    /// Critical deflection y_c (m).
    pub yc: f64,
    /// Allowable stress sigma_as (Pa), when known.
    pub sigma_as: Option<f64>,
}

impl Structure {
    /// p of Eq 6.14a for a pulse of amplitude `sigma`.
    pub fn p(&self, sigma: f64) -> f64 {
        sigma / (self.yc * self.k)
    }
    /// i of Eq 6.14b for an impulse `i0`.
    pub fn i(&self, i0: f64) -> f64 {
        i0 / (self.yc * (self.m * self.k).sqrt())
    }
}

/// The shapes of pulse for the SDOF iso-damage curves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pulse {
    /// f = 1 for tau < tau0 (Eq 6.11).
    Rectangular,
    /// f = 1 - tau/tau0.
    Triangular,
    /// f = exp(-tau/tau0).
    Exponential,
    /// f = (1 - tau/tau0) exp(-b tau/tau0) over the positive phase.
    Friedlander { b: f64 },
}

impl Pulse {
    /// f at normalised time z for the shape parameter tau0.
    fn f(&self, z: f64, tau0: f64) -> f64 {
        match self {
            Pulse::Rectangular => f64::from(z < tau0),
            Pulse::Triangular => (1.0 - z / tau0).max(0.0),
            Pulse::Exponential => (-z / tau0).exp(),
            Pulse::Friedlander { b } => {
                if z < tau0 {
                    (1.0 - z / tau0) * (-b * z / tau0).exp()
                } else {
                    0.0
                }
            }
        }
    }
    /// Integral of f (the normalised impulse per unit p).
    pub fn area(&self, tau0: f64) -> f64 {
        match self {
            Pulse::Rectangular => tau0,
            Pulse::Triangular => 0.5 * tau0,
            Pulse::Exponential => tau0,
            Pulse::Friedlander { b } => super::load::Load::Friedlander {
                p: 1.0,
                td: tau0,
                b: *b,
            }
            .impulse(tau0),
        }
    }
    /// The pulse as linear pieces: knots (z, f).
    fn knots(&self, tau0: f64) -> Vec<(f64, f64)> {
        match self {
            Pulse::Rectangular => vec![(0.0, 1.0), (tau0, 1.0)],
            Pulse::Triangular => vec![(0.0, 1.0), (tau0, 0.0)],
            Pulse::Exponential | Pulse::Friedlander { .. } => {
                let end = if matches!(self, Pulse::Exponential) {
                    40.0 * tau0
                } else {
                    tau0
                };
                // pieces no longer than tau0/400 and than 1/400 of a natural period
                let h = (tau0 / 400.0).min(std::f64::consts::TAU / 400.0);
                let n = ((end / h).ceil() as usize).clamp(8, 2_000_000);
                (0..=n)
                    .map(|k| {
                        let z = end * k as f64 / n as f64;
                        (
                            z,
                            if k == n && matches!(self, Pulse::Friedlander { .. }) {
                                0.0
                            } else {
                                self.f(z, tau0)
                            },
                        )
                    })
                    .collect()
            }
        }
    }
}

/// A(z) = integral f cos and B(z) = integral f sin over a linear piece from (z0, f0) to
/// (z, f0 + s (z - z0)).
fn piece(z0: f64, f0: f64, s: f64, z: f64) -> (f64, f64) {
    // with f = a + s x: integral (a + s x) cos x = a sin x + s (cos x + x sin x),
    // integral (a + s x) sin x = -a cos x + s (sin x - x cos x)
    let a = f0 - s * z0;
    let ca = |x: f64| a * x.sin() + s * (x.cos() + x * x.sin());
    let sa = |x: f64| -a * x.cos() + s * (x.sin() - x * x.cos());
    (ca(z) - ca(z0), sa(z) - sa(z0))
}

/// The peak of y(tau)/(p y_c) = integral_0^tau f(z) sin(tau - z) dz over all tau, for a
/// piecewise-linear pulse given by its knots (f = 0 after the last knot).
fn peak_response(knots: &[(f64, f64)]) -> f64 {
    let (mut a, mut b) = (0.0, 0.0); // A, B at the start of the current piece
    let mut best: f64 = 0.0;
    for w in knots.windows(2) {
        let ((z0, f0), (z1, f1)) = (w[0], w[1]);
        if z1 <= z0 {
            continue;
        }
        let s = (f1 - f0) / (z1 - z0);
        let y_at = |z: f64| {
            let (da, db) = piece(z0, f0, s, z);
            z.sin() * (a + da) - z.cos() * (b + db)
        };
        let dy_at = |z: f64| {
            let (da, db) = piece(z0, f0, s, z);
            z.cos() * (a + da) + z.sin() * (b + db)
        };
        // maxima inside the piece: sign changes of y' from + to -, scanned at pi/16
        let steps = (((z1 - z0) / (std::f64::consts::PI / 16.0)).ceil() as usize).max(1);
        let mut za = z0;
        let mut da_ = dy_at(za);
        for k in 1..=steps {
            let zb = z0 + (z1 - z0) * k as f64 / steps as f64;
            let db_ = dy_at(zb);
            if da_ > 0.0 && db_ <= 0.0 {
                best = best.max(y_at(crate::numerics::optimize::bisect(dy_at, za, zb)));
            }
            best = best.max(y_at(zb));
            za = zb;
            da_ = db_;
        }
        let (da, db) = piece(z0, f0, s, z1);
        a += da;
        b += db;
    }
    // free vibration after the pulse: amplitude sqrt(A^2 + B^2)
    best.max((a * a + b * b).sqrt())
}

/// A point of an elastic iso-damage curve (y_max = y_c).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PiPoint {
    pub tau: f64,
    pub p: f64,
    pub i: f64,
}

/// The worked example of Sec 6.3 (Tables 6.1 and 6.2): the foam (60 kg/m3, sigma_0 3.27
/// MPa, eps_D 0.5), the structure (k 5.38e8 N/m per m2, m 193.53 kg/m2, y_c 10 mm, allowable
/// stress 3.27 MPa) and the five blasts (peak pressure, impulse) it is designed against.
pub fn worked_example() -> (Rppl, Structure, [(f64, f64); 5]) {
    (
        Rppl {
            rho: 60.0,
            sigma0: 3.27e6,
            eps_d: 0.5,
        },
        Structure {
            k: 5.38e8,
            m: 193.53,
            yc: 0.010,
            sigma_as: Some(3.27e6),
        },
        [
            (6e6, 3.3e3),
            (7.7e6, 3.0e3),
            (5e6, 2.8e3),
            (10e6, 2.5e3),
            (9e6, 2.0e3),
        ],
    )
}

/// The largest tau a p-i point is computed for. The response is scanned over the pulse in
/// steps of a thirty-second of a natural period, so the work grows with tau; the point
/// approaches the curve's pressure asymptote (p = 1/2: a suddenly applied load doubles the
/// response) as about 1.6/tau, so at 1e4 it sits on it to 2e-4 (tested), a longer pulse
/// tells nothing new, and a tau of 1e300 would scan forever.
pub const MAX_TAU: f64 = 1e4;

/// The smallest tau a p-i point is computed for. Below it the point sits on the curve's
/// impulse asymptote (i = 1) to 1e-5, and the closed forms' cancellation grows as 1/tau^2:
/// measured, the Friedlander's i reads 0.993 at 1e-6, 1.11 at 1e-7, 0.49 at 1e-8 and inf at
/// 1e-10 (issue 31), the exponential's 1.05 at 1e-7.
pub const MIN_TAU: f64 = 1e-4;

/// The iso-damage point for `pulse` with shape parameter tau (omega times the duration, or
/// times the decay time for the exponential); tau in [[`MIN_TAU`], [`MAX_TAU`]].
pub fn iso_damage(pulse: Pulse, tau: f64) -> PiPoint {
    let p = match pulse {
        // Eq 6.20
        Pulse::Rectangular if tau >= std::f64::consts::PI => 0.5,
        Pulse::Rectangular => 1.0 / (2.0 * (tau / 2.0).sin()),
        _ => 1.0 / peak_response(&pulse.knots(tau)),
    };
    PiPoint {
        tau,
        p,
        i: p * pulse.area(tau),
    }
}

/// The same point by the Duhamel integration, whatever the shape (for the rectangular
/// pulse this checks Eq 6.20).
pub fn iso_damage_duhamel(pulse: Pulse, tau: f64) -> PiPoint {
    let p = 1.0 / peak_response(&pulse.knots(tau));
    PiPoint {
        tau,
        p,
        i: p * pulse.area(tau),
    }
}

/// One threat assessed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Assessment {
    pub p_sigma: f64,
    pub i_l_m: f64,
    pub l_cr_m: f64,
    /// The transmitted rectangular pulse, normalised by Eqs 6.14.
    pub p: f64,
    pub i: f64,
    /// The iso-damage p at that pulse's normalised duration.
    pub p_iso: f64,
    pub stress_ok: bool,
    pub deflection_ok: bool,
}

/// Assess blasts (P0, i0), taken as triangular (T0 = 2 i0 / P0) as in Sec 6.2, for `foam`
/// on `structure`. The stress criterion is sigma_p0 <= k_sigma sigma_as (Eq 6.1); without a
/// sigma_as the foam is taken as chosen by Eq 6.1 (sigma_as = sigma_p0 / k_sigma), so it
/// holds. The deflection criterion: the transmitted pulse (p, i) lies on or below the
/// rectangular iso-damage curve.
pub fn assess(foam: &Rppl, structure: &Structure, k_sigma: f64, p0: f64, i0: f64) -> Assessment {
    let ps = p_sigma(p0, foam.sigma0);
    let il = i_l(i0, foam);
    let l_cr = triangle_l_cr(ps, il);
    let p = structure.p(foam.sigma0);
    let i = structure.i(i0);
    let p_iso = iso_damage(Pulse::Rectangular, i / p).p;
    let stress_ok = structure
        .sigma_as
        .is_none_or(|s| foam.sigma0 <= k_sigma * s * (1.0 + 1e-12));
    Assessment {
        p_sigma: ps,
        i_l_m: il,
        l_cr_m: l_cr,
        p,
        i,
        p_iso,
        stress_ok,
        deflection_ok: p <= p_iso,
    }
}

/// L_cr over a grid of (p_sigma, i_L) for the design chart: `n_p` values of p_sigma
/// log-spaced over `p_range`, `n_i` of i_L over `i_range`; row-major by p_sigma.
pub fn chart(p_range: (f64, f64), i_range: (f64, f64), n_p: usize, n_i: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(n_p * n_i);
    for a in 0..n_p {
        let ps = p_range.0 * (p_range.1 / p_range.0).powf(a as f64 / (n_p.max(2) - 1) as f64);
        for b in 0..n_i {
            let il = i_range.0 * (i_range.1 / i_range.0).powf(b as f64 / (n_i.max(2) - 1) as f64);
            out.push(triangle_l_cr(ps, il));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example() -> (Rppl, Structure, [(f64, f64); 5]) {
        worked_example()
    }

    #[test]
    fn long_pulses_sit_on_the_pressure_asymptote_before_max_tau() {
        for pulse in [
            Pulse::Triangular,
            Pulse::Exponential,
            Pulse::Friedlander { b: 1.0 },
        ] {
            let (a, b) = (iso_damage(pulse, 100.0), iso_damage(pulse, MAX_TAU));
            // the step's asymptote, 0.5 (a suddenly applied load doubles the response),
            // approached from above about as 1/tau
            assert!((b.p - 0.5).abs() < 2e-4, "{pulse:?}: {}", b.p);
            assert!(
                a.p - 0.5 > 10.0 * (b.p - 0.5),
                "{pulse:?}: {} vs {}",
                a.p,
                b.p
            );
        }
    }

    #[test]
    fn tables_6_3_and_6_4_and_the_required_length() {
        // the printed tables, row by row, are `blastlab verify`'s design group (one place
        // for the seed's numbers; its test holds every row to its tolerance); here: each
        // blast's assessment passes both checks of Sec 6.3
        let (foam, st, blasts) = example();
        for (k, &(p0, i0)) in blasts.iter().enumerate() {
            let a = assess(&foam, &st, 1.0, p0, i0);
            assert!(a.stress_ok && a.deflection_ok, "blast {}: {a:?}", k + 1);
        }
    }

    #[test]
    fn iso_l_cr_inverts_eq_6_6() {
        for &ps in &[1.05, 1.5, 1.99, 2.0, 2.01, 3.0, 50.0] {
            let il = iso_l_cr(0.2, ps).unwrap();
            assert!((triangle_l_cr(ps, il) - 0.2).abs() < 1e-12, "{ps}");
        }
        assert!(iso_l_cr(0.2, 0.9).is_none());
    }

    #[test]
    fn sdof_duhamel_matches_the_rectangular_closed_form() {
        for k in 0..40 {
            let tau = 0.01 * (1000.0f64).powf(k as f64 / 39.0); // 0.01 .. 10
            let c = iso_damage(Pulse::Rectangular, tau);
            let d = iso_damage_duhamel(Pulse::Rectangular, tau);
            assert!(
                (c.p / d.p - 1.0).abs() < 1e-6,
                "tau {tau}: {} vs {}",
                c.p,
                d.p
            );
        }
    }

    #[test]
    fn sdof_asymptotes() {
        for pulse in [
            Pulse::Rectangular,
            Pulse::Triangular,
            Pulse::Exponential,
            Pulse::Friedlander { b: 1.0 },
        ] {
            // long pulses: quasi-static with dynamic amplification 2, p -> 1/2
            let long = iso_damage(pulse, 2000.0);
            assert!((long.p - 0.5).abs() < 2e-3, "{pulse:?} long p {}", long.p);
            // short pulses: impulsive, i -> 1
            let short = iso_damage(pulse, 1e-3);
            assert!(
                (short.i - 1.0).abs() < 1e-4,
                "{pulse:?} short i {}",
                short.i
            );
        }
        // the triangular curve lies above the rectangular one (same peak, less impulse)
        let (r, t) = (
            iso_damage(Pulse::Rectangular, 2.0),
            iso_damage(Pulse::Triangular, 2.0),
        );
        assert!(t.p > r.p);
    }
}
