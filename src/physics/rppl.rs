//! The RPPL shock model of foam compaction (seed Sec 3.2, 3.7 and 6.2.1): a rigid,
//! perfectly-plastic, locking foam (plateau sigma_0, densification strain eps_D, density
//! rho_f) on a rigid support under a pressure history p(t).
//!
//! - momentum transferred, M(t) = integral_0^t (p - sigma_0) (Eq 3.9);
//! - loaded-end displacement, u_f^2 = (2 eps_D / rho_f) integral_0^t M (Eqs 3.7-3.8);
//! - its velocity, u_f' = (eps_D / rho_f) M / u_f (Eq 3.10);
//! - the compaction front at X_f = u_f / eps_D in the original configuration (Eq 3.1);
//! - the critical time T_c, the first return of M to zero (Eq 3.11), u_fc = u_f(T_c), and
//!   the critical length L_cr = u_fc / eps_D (Eq 6.3);
//! - energies per unit area (Sec 3.7): work of the load W = integral p du_f; kinetic energy of
//!   the compacted foam K = rho_f X_f u_f'^2 / 2; energy dissipated under the shock chord
//!   D = integral (sigma_0 + rho_f u_f'^2 / (2 eps_D)) du_f (Eqs 3.39, 3.41 with the
//!   front speed D_f = u_f'/eps_D); and the quasi-static area sigma_0 u_f, the traditional
//!   under-estimate. W = K + D holds identically (the test checks the quadrature).
//!
//! M and its integral come from the load's exact integrals, so the model is exact for any
//! history the load can describe (sampled ones included); only T_c needs a root finder.

use super::load::Load;
use crate::numerics::optimize::bisect;
use crate::numerics::quadrature::GL5;

/// RPPL foam parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Rppl {
    pub rho: f64,
    pub sigma0: f64,
    pub eps_d: f64,
}

/// Why the model cannot be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RpplError {
    #[error("foam parameters out of range: need rho > 0, sigma0 > 0 and 0 < eps_d < 1 (got rho {rho}, sigma0 {sigma0}, eps_d {eps_d})")]
    BadFoam { rho: f64, sigma0: f64, eps_d: f64 },
    #[error("the load never returns the momentum to zero (it does not decay below sigma0): no critical time")]
    NoEnd,
}

// the foam's parameters, or a load that never falls below sigma0
crate::error::always_bad_input!(RpplError);

/// The model's answer for one load.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Compaction {
    /// Critical time T_c (s); 0 when the load never exceeds sigma_0 (nothing compacts).
    pub t_c_s: f64,
    /// Final loaded-end displacement u_fc (m).
    pub u_fc_m: f64,
    /// Critical length L_cr (m).
    pub l_cr_m: f64,
    /// Initial compaction speed of the loaded end, sqrt(eps_D (p(0) - sigma_0) / rho) (m/s).
    pub v0_m_s: f64,
}

impl Rppl {
    pub fn check(&self) -> Result<(), RpplError> {
        let ok = self.rho > 0.0 && self.sigma0 > 0.0 && self.eps_d > 0.0 && self.eps_d < 1.0;
        if ok && self.rho.is_finite() && self.sigma0.is_finite() {
            Ok(())
        } else {
            Err(RpplError::BadFoam {
                rho: self.rho,
                sigma0: self.sigma0,
                eps_d: self.eps_d,
            })
        }
    }

    /// M(t) (Eq 3.9) and integral_0^t M.
    pub fn momentum(&self, load: &Load, t: f64) -> (f64, f64) {
        let (i1, i2) = load.integrals(t);
        (i1 - self.sigma0 * t, i2 - 0.5 * self.sigma0 * t * t)
    }

    /// Critical time: the first t > 0 where M returns to zero (Eq 3.11).
    pub fn critical_time(&self, load: &Load) -> Result<f64, RpplError> {
        let m = |t: f64| self.momentum(load, t).0;
        if load.at(0.0) <= self.sigma0 {
            return Ok(0.0);
        }
        // bracket: march on a geometric grid past the load's breakpoints
        let mut scale = load
            .breakpoints()
            .into_iter()
            .filter(|&b| b > 0.0)
            .fold(f64::INFINITY, f64::min);
        if !scale.is_finite() {
            scale = match load {
                Load::Exponential { t0, .. } => *t0,
                _ => 1e-3,
            };
        }
        let mut lo = 0.0;
        let mut hi = scale * 1e-3;
        let mut guard = 0;
        while m(hi) > 0.0 {
            lo = hi;
            hi *= 1.25;
            guard += 1;
            if guard > 400 {
                return Err(RpplError::NoEnd);
            }
        }
        // M is continuous: bisect the bracket to round-off
        Ok(bisect(m, lo, hi))
    }

    /// Loaded-end displacement and velocity at t (Eqs 3.7, 3.10), frozen after T_c.
    pub fn motion(&self, load: &Load, t: f64, t_c: f64) -> (f64, f64) {
        let s = t.min(t_c);
        if s <= 0.0 {
            return (0.0, 0.0);
        }
        let (m, im) = self.momentum(load, s);
        let u = (2.0 * self.eps_d / self.rho * im.max(0.0)).sqrt();
        let v = if t >= t_c || u == 0.0 {
            0.0
        } else {
            self.eps_d / self.rho * m / u
        };
        (u, v)
    }

    /// T_c and integral_0^T_c M for a sampled load: M at the samples straight from the
    /// load's cached integrals (one pass), the first sample where M <= 0, then bisection
    /// inside that piece; past the last sample p = 0 and M falls at -sigma0.
    fn sampled_end(&self, load: &Load, t: &[f64], p: &[f64], cum: &[(f64, f64)]) -> (f64, f64) {
        let s0 = self.sigma0;
        if p.first().copied().unwrap_or(0.0) <= s0 || t.first().copied().unwrap_or(0.0) > 0.0 {
            return (0.0, 0.0);
        }
        let m = |x: f64| self.momentum(load, x).0;
        let t_c = match (1..t.len()).find(|&k| cum[k].0 - s0 * t[k] <= 0.0) {
            Some(k) => bisect(m, t[k - 1], t[k]),
            None => {
                let last = t.last().copied().unwrap_or(0.0);
                last + m(last) / s0
            }
        };
        (t_c, self.momentum(load, t_c).1)
    }

    /// Position of the compaction front at t, in the original configuration (Eq 3.1:
    /// X_f = u_f / eps_D), frozen at L_cr after T_c.
    pub fn front_position(&self, load: &Load, t: f64, t_c: f64) -> f64 {
        self.motion(load, t, t_c).0 / self.eps_d
    }

    /// T_c, u_fc, L_cr, v0 for `load`.
    ///
    /// ```
    /// use blastlab::physics::load::Load;
    /// // Sec 3.6's stated blast, exp(10 MPa, 0.32 ms), on the 150 kg/m3 aluminium foam:
    /// // Eqs 3.11-3.14 give L_cr = 0.243 m (the same from a separate integration)
    /// let foam = blastlab::lab::materials::resolve("al-foam-150")?.rppl;
    /// let c = foam.compaction(&Load::Exponential { p0: 10e6, t0: 0.32e-3 })?;
    /// assert!((c.l_cr_m - 0.243).abs() < 5e-4, "{}", c.l_cr_m);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn compaction(&self, load: &Load) -> Result<Compaction, RpplError> {
        self.check()?;
        let (t_c, im) = match load {
            Load::Sampled { t, p, cum } => self.sampled_end(load, t, p, cum),
            // the closed forms for the analytic blasts (Eqs 6.5 and 3.14)
            Load::Triangle { p0, t0 } => {
                let t_c = triangle_t_c(*p0, *t0, self.sigma0);
                (t_c, self.momentum(load, t_c).1)
            }
            Load::Exponential { p0, t0 } => {
                let t_c = exponential_t_c(*p0, *t0, self.sigma0);
                (t_c, self.momentum(load, t_c).1)
            }
            _ => {
                let t_c = self.critical_time(load)?;
                (t_c, self.momentum(load, t_c).1)
            }
        };
        let u_fc = (2.0 * self.eps_d / self.rho * im.max(0.0)).sqrt();
        let p0 = load.at(0.0);
        Ok(Compaction {
            t_c_s: t_c,
            u_fc_m: u_fc,
            l_cr_m: u_fc / self.eps_d,
            v0_m_s: (self.eps_d * (p0 - self.sigma0).max(0.0) / self.rho).sqrt(),
        })
    }

    /// When the compaction front of a foam of `length` (shorter than L_cr) reaches the
    /// support: the time the front position (Eq 3.9) reaches `length`, None when it does not
    /// by the critical time `t_c` (the foam is longer than L_cr).
    pub fn full_compaction(&self, load: &Load, t_c: f64, length: f64) -> Option<f64> {
        if self.front_position(load, t_c, t_c) < length {
            return None;
        }
        Some(bisect(
            |t| length - self.front_position(load, t, t_c),
            0.0,
            t_c,
        ))
    }

    /// The largest stress the support sees under a foam of `length` (the RPPL's
    /// transmitted history, Figs 3.8, 5.26): sigma_0 when the foam is at least L_cr long
    /// (or the blast does not exceed it), else the load when the front reaches the support
    /// (the compacted foam then passes the load on as a rigid body).
    pub fn transmitted_peak(&self, load: &Load, length: f64) -> Result<f64, RpplError> {
        let c = self.compaction(load)?;
        Ok(match self.full_compaction(load, c.t_c_s, length) {
            Some(t) if c.l_cr_m > length => load.at(t).max(self.sigma0),
            _ => self.sigma0.min(load.peak()),
        })
    }

    /// Stress transmitted to the support by a foam longer than L_cr: sigma_0 while it
    /// compacts, then the load itself through the now rigid foam (Figs 3.8, 5.26).
    pub fn transmitted(&self, load: &Load, t: f64, t_c: f64) -> f64 {
        if t < 0.0 {
            0.0
        } else if t < t_c {
            self.sigma0
        } else {
            load.at(t)
        }
    }

    /// Energies per unit area at t (Sec 3.7): (work, kinetic, dissipated under the chord,
    /// quasi-static area), by Gauss-Legendre quadrature of the rates over panels that end
    /// at the load's breakpoints.
    pub fn energies(&self, load: &Load, t: f64, t_c: f64) -> Energies {
        let end = t.min(t_c);
        let (u, v) = self.motion(load, end, f64::INFINITY);
        let kinetic = if t >= t_c {
            0.0
        } else {
            0.5 * self.rho * (u / self.eps_d) * v * v
        };
        let mut edges: Vec<f64> = load
            .breakpoints()
            .into_iter()
            .filter(|&b| b > 0.0 && b < end)
            .collect();
        edges.push(0.0);
        edges.push(end);
        edges.sort_by(f64::total_cmp);
        let (mut work, mut diss) = (0.0, 0.0);
        // panels in proportion to a piece's share of [0, end], at most 64: a few-piece
        // load gets 64 on each, a long sampled record one 5-point panel on each short piece
        // (the rates are smooth there) and 64 on the long tail after its last sample
        for w in edges.windows(2) {
            let (a, b) = (w[0], w[1]);
            if b <= a {
                continue;
            }
            let panels = ((4096.0 * (b - a) / end).ceil() as usize).clamp(1, 64);
            let h = (b - a) / panels as f64;
            for k in 0..panels {
                let c = a + (k as f64 + 0.5) * h;
                for (x, wt) in GL5 {
                    let tt = c + 0.5 * h * x;
                    let (_, vv) = self.motion(load, tt, f64::INFINITY);
                    let wgt = wt * 0.5 * h;
                    work += wgt * load.at(tt) * vv;
                    diss += wgt * (self.sigma0 + self.rho * vv * vv / (2.0 * self.eps_d)) * vv;
                }
            }
        }
        Energies {
            work,
            kinetic,
            dissipated_chord: diss,
            dissipated_quasistatic: self.sigma0 * u,
        }
    }
}

/// Energies per unit area (J/m^2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Energies {
    pub work: f64,
    pub kinetic: f64,
    pub dissipated_chord: f64,
    pub dissipated_quasistatic: f64,
}

/// Triangular load (Eq 6.4): T_c in closed form (Eq 6.5).
pub fn triangle_t_c(p0: f64, t0: f64, sigma0: f64) -> f64 {
    let r = sigma0 / p0;
    if r >= 1.0 {
        0.0
    } else if r > 0.5 {
        2.0 * t0 * (1.0 - r)
    } else {
        0.5 * t0 * p0 / sigma0
    }
}

/// Triangular load: L_cr in the normalised form of Eq 6.6, from p_sigma = P0/sigma0 (6.7)
/// and i_L = i0 / sqrt(rho eps_D sigma0) (6.8).
pub fn triangle_l_cr(p_sigma: f64, i_l: f64) -> f64 {
    if p_sigma <= 1.0 {
        0.0
    } else if p_sigma < 2.0 {
        4.0 / 3f64.sqrt() * i_l * (1.0 - 1.0 / p_sigma).powf(1.5) * (1.0 / p_sigma).sqrt()
    } else {
        i_l * (1.0 - 4.0 / (3.0 * p_sigma)).sqrt()
    }
}

/// Exponential load (Eq 3.12 without atm): T_c from 1 - e^(-T_c/T0) = sigma0 T_c/(P0 T0)
/// (Eq 3.14), by Newton from the upper bound P0 T0 / sigma0.
pub fn exponential_t_c(p0: f64, t0: f64, sigma0: f64) -> f64 {
    if sigma0 >= p0 {
        return 0.0;
    }
    let r = sigma0 / p0; // solve g(x) = 1 - e^-x - r x = 0 for x > 0
    let mut x = 1.0 / r;
    for _ in 0..100 {
        let g = 1.0 - (-x).exp() - r * x;
        let dg = (-x).exp() - r;
        let nx = x - g / dg;
        if (nx - x).abs() <= 1e-15 * x {
            x = nx;
            break;
        }
        x = nx.max(1e-300);
    }
    x * t0
}

/// Exponential load: u_f^2 from Eq 3.13 (with sigma0 t^2, the seed's slip corrected).
pub fn exponential_u_f2(f: &Rppl, p0: f64, t0: f64, t: f64) -> f64 {
    f.eps_d / f.rho
        * (2.0 * p0 * t0 * t + 2.0 * p0 * t0 * t0 * ((-t / t0).exp() - 1.0) - f.sigma0 * t * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn foam() -> Rppl {
        Rppl {
            rho: 60.0,
            sigma0: 3.27e6,
            eps_d: 0.5,
        }
    }

    #[test]
    fn closed_forms_against_the_general_model() {
        let f = foam();
        let mut worst: f64 = 0.0;
        for k in 0..=60 {
            // p_sigma from 1.01 to 100, log-spaced
            let ps = 1.01 * (100.0f64 / 1.01).powf(k as f64 / 60.0);
            let p0 = ps * f.sigma0;
            let t0 = 1.1e-3;
            let tri = Load::Triangle { p0, t0 };
            let c = f.compaction(&tri).unwrap();
            assert!((f.critical_time(&tri).unwrap() / c.t_c_s - 1.0).abs() < 1e-9);
            let front = f.front_position(&tri, 2.0 * c.t_c_s, c.t_c_s);
            assert!((front - c.l_cr_m).abs() < 1e-12 * c.l_cr_m.max(1.0));
            let tc = triangle_t_c(p0, t0, f.sigma0);
            let i_l = 0.5 * p0 * t0 / (f.rho * f.eps_d * f.sigma0).sqrt();
            let l = triangle_l_cr(ps, i_l);
            worst = worst
                .max((c.t_c_s / tc - 1.0).abs())
                .max((c.l_cr_m / l - 1.0).abs());
            let ex = Load::Exponential { p0, t0: 0.32e-3 };
            let c = f.compaction(&ex).unwrap();
            let tc = exponential_t_c(p0, 0.32e-3, f.sigma0);
            let u2 = exponential_u_f2(&f, p0, 0.32e-3, tc);
            worst = worst
                .max((c.t_c_s / tc - 1.0).abs())
                .max((c.u_fc_m / u2.sqrt() - 1.0).abs());
            // and against plain quadrature of the definition, u_fc^2 = (2 eps_D / rho)
            // integral_0^Tc (Tc - tau)(p - sigma0) dtau, with no closed form involved
            let tri = Load::Triangle { p0, t0 };
            for (load, tc) in [(tri, triangle_t_c(p0, t0, f.sigma0)), (ex, tc)] {
                let mut edges = vec![0.0, tc];
                if let Some(e) = load.end().filter(|&e| e < tc) {
                    edges.insert(1, e);
                }
                let mut i2 = 0.0;
                for w in edges.windows(2) {
                    let h = (w[1] - w[0]) / 400.0;
                    for k in 0..400 {
                        let c0 = w[0] + (k as f64 + 0.5) * h;
                        for (x, wt) in GL5 {
                            let tau = c0 + 0.5 * h * x;
                            i2 += wt * 0.5 * h * (tc - tau) * (load.at(tau) - f.sigma0);
                        }
                    }
                }
                let u_quad = (2.0 * f.eps_d / f.rho * i2).sqrt();
                let closed = match load {
                    Load::Triangle { .. } => triangle_l_cr(ps, i_l) * f.eps_d,
                    _ => exponential_u_f2(&f, p0, 0.32e-3, tc).sqrt(),
                };
                worst = worst.max((closed / u_quad - 1.0).abs());
            }
        }
        assert!(worst < 1e-6, "worst relative difference {worst:e}");
    }

    #[test]
    fn energy_balance_at_every_time() {
        let f = Rppl {
            rho: 150.0,
            sigma0: 1e6,
            eps_d: 0.922,
        };
        for load in [
            Load::Exponential {
                p0: 10e6,
                t0: 0.32e-3,
            },
            Load::Triangle {
                p0: 6e6,
                t0: 1.1e-3,
            },
            Load::Friedlander {
                p: 4e6,
                td: 2e-3,
                b: 1.5,
            },
            Load::sampled(vec![0.0, 0.2e-3, 0.9e-3, 2e-3], vec![5e6, 3e6, 1.2e6, 0.0]),
        ] {
            let c = f.compaction(&load).unwrap();
            for k in 1..=10 {
                let t = c.t_c_s * k as f64 / 10.0 * 0.999;
                let e = f.energies(&load, t, c.t_c_s);
                let balance = (e.work - e.kinetic - e.dissipated_chord).abs() / e.work;
                assert!(balance < 1e-6, "{load:?} t {t}: {balance:e}");
                assert!(e.dissipated_quasistatic < e.dissipated_chord);
            }
        }
    }

    #[test]
    fn sampled_fast_path_agrees_with_the_general_path() {
        let f = foam();
        // a Friedlander sampled at 625 kHz, ending before and after T_c
        for &n in &[800usize, 5000] {
            let t: Vec<f64> = (0..n).map(|i| i as f64 / 625e3).collect();
            let fr = Load::Friedlander {
                p: 9e6,
                td: 4e-3,
                b: 1.1,
            };
            let p: Vec<f64> = t.iter().map(|&x| fr.at(x)).collect();
            let load = Load::sampled(t, p);
            let fast = f.compaction(&load).unwrap();
            let tc = f.critical_time(&load).unwrap();
            let slow = (2.0 * f.eps_d / f.rho * f.momentum(&load, tc).1).sqrt() / f.eps_d;
            assert!(
                (fast.t_c_s / tc - 1.0).abs() < 1e-9,
                "{n}: {} vs {tc}",
                fast.t_c_s
            );
            assert!(
                (fast.l_cr_m / slow - 1.0).abs() < 1e-9,
                "{n}: {} vs {slow}",
                fast.l_cr_m
            );
        }
    }

    #[test]
    fn momentum_returns_to_zero_and_motion_stops() {
        let f = foam();
        let load = Load::Triangle {
            p0: 6e6,
            t0: 1.1e-3,
        };
        let c = f.compaction(&load).unwrap();
        assert!(f.momentum(&load, c.t_c_s).0.abs() < 1e-9 * 6e6 * 1.1e-3);
        let (u, v) = f.motion(&load, 2.0 * c.t_c_s, c.t_c_s);
        assert_eq!(v, 0.0);
        assert!((u - c.u_fc_m).abs() < 1e-15);
        assert_eq!(f.transmitted(&load, 0.5 * c.t_c_s, c.t_c_s), f.sigma0);
        // below the plateau nothing compacts
        let weak = Load::Triangle { p0: 3e6, t0: 1e-3 };
        assert_eq!(f.compaction(&weak).unwrap().l_cr_m, 0.0);
        assert!(f.compaction(&Load::Step { p: 5e6 }).is_err());
    }
}
