//! The exact local Riemann problem of the foam (seed Sec 4.3, Eqs 4.4-4.13).
//!
//! A state is the particle velocity v, the stress sigma, the strain eps and the current
//! critical point (eps_p, sigma_p) of Eq 4.1 (compression positive, Lagrangian coordinate X).
//! Across the waves on one side the velocity changes by a *jump function* phi of the star
//! stress: v* = v_R + phi_R(sigma*) (right-running, Eqs 4.4, 4.6, 4.8) and
//! v* = v_L - phi_L(sigma*) (left-running, Eqs 4.9-4.11), so sigma* solves
//! `phi_L(s) + phi_R(s) = v_L - v_R` (Eq 4.13). Each phi is continuous and strictly
//! increasing, so the root is unique and is bracketed and found by safeguarded Newton.
//!
//! The jump function of a side with state (sigma_s, eps_s, eps_p, sigma_p):
//! - sigma* <= sigma_p: one linear wave at a_E = sqrt(E / rho0) (Eq 4.4): (s - sigma_s) / Z,
//!   Z = rho0 a_E. This covers unloading and tension (linear: the envelope of Eq 4.1 says
//!   nothing about tensile failure, so none is modelled). E is the side's unloading modulus
//!   ([`crate::physics::material::Envelope::unloading_modulus`]: the seed's E except near
//!   densification), so its a_E and Z belong to the side.
//! - sigma* > sigma_p: the precursor to the critical point P and the compaction front from
//!   P to the envelope at sigma* (Eqs 4.6-4.8): (sigma_p - sigma_s) / Z +
//!   sqrt((s - sigma_p)(eps* - eps_p) / rho0).
//! - Beyond the seed, near densification: when the chord from P to the star state is steeper
//!   than the elastic line the front would outrun its own precursor; the admissible wave is
//!   then one shock straight from the side state (its chord lies above the envelope, the
//!   Oleinik condition), sqrt((s - sigma_s)(eps* - eps_s) / rho0). Both forms agree where
//!   the chord slope equals E, so phi stays continuous and increasing.

use crate::physics::material::{CriticalPoint, Foam};

/// One side of a Riemann problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    pub v: f64,
    pub sigma: f64,
    pub eps: f64,
    /// Current critical point.
    pub eps_p: f64,
    pub sigma_p: f64,
    /// Unloading modulus at the critical point and its impedance sqrt(E_u rho0)
    /// ([`Foam::unloading`]).
    pub e_u: f64,
    pub z_u: f64,
    /// 1 / E_u, 1 / Z_u and the linear wave's speed Z_u / rho0
    /// ([`crate::physics::material::Unloading`]: what the wave relations divide by, computed
    /// once with the critical point).
    pub inv_e_u: f64,
    pub inv_z_u: f64,
    pub c_u: f64,
}

impl Side {
    /// A side from its velocity, stress, strain, critical point and unloading line.
    #[inline]
    pub fn with_line(
        v: f64,
        sigma: f64,
        eps: f64,
        cp: CriticalPoint,
        u: crate::physics::material::Unloading,
    ) -> Side {
        Side {
            v,
            sigma,
            eps,
            eps_p: cp.eps,
            sigma_p: cp.sigma,
            e_u: u.e,
            z_u: u.z,
            inv_e_u: u.inv_e,
            inv_z_u: u.inv_z,
            c_u: u.c,
        }
    }
}

/// The solution of a Riemann problem: the star state and the speeds of the single
/// fictitious wave on each side (Eq 4.23; `s_left` <= 0 <= `s_right`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Star {
    pub v: f64,
    pub sigma: f64,
    /// Strain in the star region left and right of the contact (they differ when the two
    /// sides have different histories).
    pub eps_left: f64,
    pub eps_right: f64,
    pub s_left: f64,
    pub s_right: f64,
}

impl Foam {
    /// A side from its velocity, strain, stress and critical point.
    #[inline]
    pub fn side(&self, v: f64, sigma: f64, eps: f64, cp: CriticalPoint) -> Side {
        Side::with_line(v, sigma, eps, cp, self.unloading_line(cp))
    }

    /// A state at rest stressed to sigma on its elastic line or the envelope.
    pub fn state_at(&self, sigma: f64) -> Side {
        let p0 = self.env.initial_point();
        if sigma <= p0.sigma {
            self.side(0.0, sigma, sigma / self.e, p0)
        } else {
            let eps = self.envelope_strain(sigma);
            let s = self.envelope_stress(eps);
            self.side(0.0, s, eps, CriticalPoint { eps, sigma: s })
        }
    }

    /// The jump function phi of a side and its derivative at stress s; `e_env` is the
    /// envelope strain at s, needed only when s > sigma_p.
    #[inline]
    fn jump(&self, side: &Side, s: f64, e_env: f64) -> (f64, f64) {
        if s <= side.sigma_p {
            return ((s - side.sigma) * side.inv_z_u, side.inv_z_u);
        }
        let tangent = self.envelope_tangent(e_env, s);
        // chords of the convex branch are no steeper than its tangent at s: de >= ds / T
        // holds exactly, and is enforced where round-off in the strain would break it
        let ds = s - side.sigma_p;
        let de = (e_env - side.eps_p).max(ds / tangent);
        let (base, ds, de) = if ds <= side.e_u * de {
            // precursor then compaction front (Eqs 4.6-4.8)
            ((side.sigma_p - side.sigma) * side.inv_z_u, ds, de)
        } else {
            // one shock from the side state (beyond the seed, see the module notes)
            let ds = s - side.sigma;
            (0.0, ds, (e_env - side.eps).max(ds / tangent))
        };
        let root = (ds * de / self.rho0).sqrt();
        let d = if root > 0.0 {
            (de + ds / tangent) / (2.0 * self.rho0 * root)
        } else {
            1.0 / (self.rho0 * (tangent / self.rho0).sqrt())
        };
        (base + root, d)
    }

    /// Strain on a side behind its waves at star stress s, and the speed of the single
    /// fictitious wave that replaces them (Eq 4.23, magnitude).
    #[inline]
    fn behind(&self, side: &Side, s: f64, e_env: f64) -> (f64, f64) {
        if s <= side.sigma_p {
            (side.eps + (s - side.sigma) * side.inv_e_u, side.c_u)
        } else {
            let ds = s - side.sigma;
            let de = (e_env - side.eps).max(ds / self.envelope_tangent(e_env, s));
            let speed = if de > 0.0 {
                (ds / (de * self.rho0)).sqrt()
            } else {
                side.c_u
            };
            (e_env.max(side.eps_p), speed)
        }
    }

    /// v on the right-running wave curve of `side` at stress s (Eqs 4.4, 4.6, 4.8).
    pub fn right_curve(&self, side: &Side, s: f64) -> f64 {
        side.v + self.jump(side, s, self.env_strain_if(side, s)).0
    }

    /// v on the left-running wave curve of `side` at stress s (Eqs 4.9-4.11).
    pub fn left_curve(&self, side: &Side, s: f64) -> f64 {
        side.v - self.jump(side, s, self.env_strain_if(side, s)).0
    }

    #[inline]
    fn env_strain_if(&self, side: &Side, s: f64) -> f64 {
        self.envelope_strain_above(side.sigma_p, s)
    }

    /// The envelope strain at s when s is above `knee` (needed only there), else NaN.
    #[inline]
    fn envelope_strain_above(&self, knee: f64, s: f64) -> f64 {
        if s > knee {
            self.envelope_strain(s)
        } else {
            f64::NAN
        }
    }

    /// The Riemann problem RP(W_L, W_R) solved exactly (Eq 4.13). `guess` (e.g. the star
    /// stress of the last step at this interface) only speeds up the iteration.
    pub fn solve(&self, l: &Side, r: &Side, guess: f64) -> Star {
        if l == r {
            return Star {
                v: l.v,
                sigma: l.sigma,
                eps_left: l.eps,
                eps_right: r.eps,
                s_left: -l.c_u,
                s_right: r.c_u,
            };
        }
        let dv = l.v - r.v;
        let knee = l.sigma_p.min(r.sigma_p);
        // both sides linear: the acoustic solution, exact when it stays below both knees
        let acoustic = if l.z_u == r.z_u {
            0.5 * (l.sigma + r.sigma + l.z_u * dv)
        } else {
            (r.z_u * l.sigma + l.z_u * r.sigma + l.z_u * r.z_u * dv) / (l.z_u + r.z_u)
        };
        // the last point the iteration evaluated: (s, envelope strain, phi_L, phi_R)
        let last = std::cell::Cell::new((f64::NAN, f64::NAN, 0.0, 0.0));
        let s = if acoustic <= knee {
            acoustic
        } else {
            let g = |s: f64| {
                let e_env = self.envelope_strain_above(knee, s);
                let (pl, dl) = self.jump(l, s, e_env);
                let (pr, dr) = self.jump(r, s, e_env);
                last.set((s, e_env, pl, pr));
                (pl + pr - dv, dl + dr)
            };
            solve_increasing(g, knee, acoustic, guess, self.sigma_p0())
        };
        let (e_env, pl, pr) = match last.get() {
            (at, e_env, pl, pr) if at == s => (e_env, pl, pr),
            _ => {
                let e_env = self.envelope_strain_above(knee, s);
                (e_env, self.jump(l, s, e_env).0, self.jump(r, s, e_env).0)
            }
        };
        let (eps_left, sl) = self.behind(l, s, e_env);
        let (eps_right, sr) = self.behind(r, s, e_env);
        Star {
            // the mean of the two wave relations: exactly mirror-symmetric
            v: 0.5 * ((l.v - pl) + (r.v + pr)),
            sigma: s,
            eps_left,
            eps_right,
            s_left: -sl,
            s_right: sr,
        }
    }

    /// One-sided problem at a boundary: the stress s with `phi(s) + k s = target` for the
    /// waves of `side` (k >= 0: 0 for a prescribed velocity, 1/Z_s for an elastic
    /// substrate, dt/2m for an impactor). Returns (s, strain behind, wave speed).
    pub fn solve_boundary(&self, side: &Side, k: f64, target: f64, guess: f64) -> (f64, f64, f64) {
        let knee = side.sigma_p;
        // linear: (s - sigma_s)/Z + k s = target
        let linear = (target + side.sigma * side.inv_z_u) / (side.inv_z_u + k);
        let last = std::cell::Cell::new((f64::NAN, f64::NAN));
        let s = if linear <= knee {
            linear
        } else {
            let g = |s: f64| {
                let e_env = self.envelope_strain_above(knee, s);
                let (p, d) = self.jump(side, s, e_env);
                last.set((s, e_env));
                (p + k * s - target, d + k)
            };
            solve_increasing(
                g,
                knee,
                f64::INFINITY,
                guess,
                self.sigma_p0().max(knee.abs()),
            )
        };
        let e_env = match last.get() {
            (at, e_env) if at == s => e_env,
            _ => self.env_strain_if(side, s),
        };
        let (eps, speed) = self.behind(side, s, e_env);
        (s, eps, speed)
    }

    /// The wave behind a prescribed stress s at a boundary: (v jump phi(s), strain behind,
    /// wave speed). For the pressure boundary of Eq 4.22, v_LB = v_1 + phi(p).
    pub fn prescribed_stress(&self, side: &Side, s: f64) -> (f64, f64, f64) {
        let e_env = self.env_strain_if(side, s);
        let (p, _) = self.jump(side, s, e_env);
        let (eps, speed) = self.behind(side, s, e_env);
        (p, eps, speed)
    }
}

/// The root of an increasing function g (value, derivative) with g(lo) < 0; `hi_hint` is
/// a likely upper bracket (+inf when none is known), evaluated only when an iterate would go
/// past it. Safeguarded Newton: a Newton step when it stays inside the bracket, else
/// bisection, or expansion while no upper bracket is known. Converges for any continuous
/// increasing g, near densification too (where g flattens in sigma), to a relative step of
/// 1e-13.
///
/// The iteration starts from `guess` when it lies above `lo` and below the hint (the last
/// step's root at this interface: one Newton step from it is usually the last), else from the
/// hint (or, without one, a scale above `lo`), and answers
/// the point it evaluated last when Newton's next step would move it by less than the
/// tolerance (so the caller can keep what g computed there; issue 51: before, the hint was
/// always evaluated first and the answer was that last Newton step, both a function
/// evaluation more, a power each).
fn solve_increasing(
    g: impl Fn(f64) -> (f64, f64),
    mut lo: f64,
    hi_hint: f64,
    guess: f64,
    scale: f64,
) -> f64 {
    let mut hi = f64::INFINITY;
    let hint = if hi_hint.is_finite() && hi_hint > lo {
        hi_hint
    } else {
        f64::INFINITY
    };
    let mut x = if guess > lo && guess < hint {
        guess
    } else if hint.is_finite() {
        hint
    } else {
        lo + scale.abs().max(lo.abs()).max(1.0)
    };
    let mut step = f64::INFINITY;
    for _ in 0..300 {
        let (gx, dg) = g(x);
        if gx == 0.0 {
            return x;
        }
        if gx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - gx / dg;
        let tol = 1e-13 * x.abs().max(scale.abs());
        // converged: Newton puts the root within the tolerance of x or of a bracket end
        // (rounding can put it on that end exactly, which must not be taken for a step out
        // of the bracket: bisecting a wide bracket from there cost ~30 more evaluations)
        if (newton - x).abs() <= tol {
            return x;
        }
        if (newton - lo).abs() <= tol {
            return lo;
        }
        if (newton - hi).abs() <= tol {
            return hi;
        }
        let next = if newton > lo && newton < hi && newton.is_finite() {
            if hi.is_infinite() && x < hint && newton >= hint {
                // past the likely upper bracket before one is known: try it first
                hint
            } else {
                newton
            }
        } else if hi.is_finite() {
            0.5 * (lo + hi)
        } else if x < hint {
            hint
        } else {
            // no upper bracket yet: move up geometrically
            x + 2.0 * (x - lo).abs().max(scale.abs()).max(1.0)
        };
        let last = step;
        step = (next - x).abs();
        x = next;
        let tol = 1e-13 * x.abs().max(scale.abs());
        if step <= tol || (hi.is_finite() && hi - lo <= tol) {
            return x;
        }
        // a Newton step that does not halve the last one: bisect instead next time round
        if hi.is_finite() && step > 0.5 * last && last.is_finite() {
            x = 0.5 * (lo + hi);
            step = f64::INFINITY;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn fig41() -> Foam {
        Foam::new(crate::physics::material::FIG_4_1, 351.0).unwrap()
    }

    #[test]
    fn acoustic_case_is_exact() {
        let f = fig41();
        let rest = f.state_at(0.0);
        let mut moving = rest;
        moving.v = 5.0;
        let st = f.solve(&moving, &rest, 0.0);
        // two linear waves: sigma* = Z (vL - vR) / 2, v* = 2.5
        assert!((st.sigma - f.z * 2.5).abs() < 1e-6);
        assert!((st.v - 2.5).abs() < 1e-12);
        assert_eq!(st.s_right, f.a_e);
        assert_eq!(st.s_left, -f.a_e);
    }

    #[test]
    fn pressure_boundary_states_of_sec_4_5() {
        // Sec 4.5.1-4.5.3: v1 = 11.253 (2 MPa, linear), 54.58 (5 MPa on sigma_p0),
        // 41.60 (3.5 MPa from rest; s_R = 129.62 m/s)
        let f = fig41();
        assert!((f.a_e - 506.37).abs() < 0.01);
        let rest = f.state_at(0.0);
        let (p, _, _) = f.prescribed_stress(&rest, 2e6);
        assert!((p - 11.253).abs() < 0.001, "{p}");
        let pre = f.state_at(f.sigma_p0());
        let (p, e, s) = f.prescribed_stress(&pre, 5e6);
        assert!((p - 54.58).abs() < 0.01, "{p}");
        // the seed prints 0.3921; Eq 4.1 gives 0.39221
        assert!((e - 0.3922).abs() < 1e-4, "{e}");
        assert!((s - 148.25).abs() < 0.02, "{s}");
        let (p, e, _) = f.prescribed_stress(&rest, 3.5e6);
        assert!((p - 41.60).abs() < 0.01, "{p}");
        assert!((e - 0.251).abs() < 5e-4, "{e}");
    }
}

#[cfg(test)]
mod properties {
    use super::*;
    use crate::physics::material::Envelope;
    use proptest::prelude::*;

    /// A state of a foam with the given history: critical strain `ep` on the envelope
    /// (>= eps_p0), unloaded from it by `unload` of stress (0: on the envelope), moving at v.
    fn state(f: &Foam, ep: f64, unload: f64, v: f64) -> Side {
        let cp = f.env.advance(f.env.initial_point(), ep.max(f.env.eps_p0));
        let e_u = f.env.unloading_modulus(cp);
        f.side(v, cp.sigma - unload, cp.eps - unload / e_u, cp)
    }

    fn foam(e: f64, a: f64, alpha: f64, eps_p0: f64, rho: f64) -> Foam {
        Foam::new(
            Envelope {
                e_pa: e,
                a,
                alpha,
                eps_p0,
            },
            rho,
        )
        .unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        #[test]
        fn star_state_satisfies_both_wave_relations(
            e in 1e6f64..1e9, a in 1e-4f64..0.1, alpha in 1.0f64..6.0, eps_p0 in 0.005f64..0.1,
            rho in 50.0f64..1000.0,
            epl in 0.0f64..0.95, epr in 0.0f64..0.95,
            ul in 0.0f64..1.5, ur in 0.0f64..1.5,
            vl in -200.0f64..400.0, vr in -200.0f64..200.0,
        ) {
            let f = foam(e, a, alpha, eps_p0, rho);
            let sp0 = f.sigma_p0();
            let l = state(&f, epl, ul * sp0, vl);
            let r = state(&f, epr, ur * sp0, vr);
            let st = f.solve(&l, &r, 0.0);
            let scale = vl.abs() + vr.abs() + st.v.abs() + sp0 / f.z;
            let fl = f.left_curve(&l, st.sigma);
            let fr = f.right_curve(&r, st.sigma);
            prop_assert!(((fl - st.v) / scale).abs() < 1e-10, "left {fl} vs {}", st.v);
            prop_assert!(((fr - st.v) / scale).abs() < 1e-10, "right {fr} vs {}", st.v);
            prop_assert!(st.eps_left < 1.0 && st.eps_right < 1.0);
            prop_assert!(st.s_left < 0.0 && st.s_right > 0.0);
            // mirror symmetry: swap the sides and reverse the velocities
            let mut lm = r; lm.v = -r.v;
            let mut rm = l; rm.v = -l.v;
            let sm = f.solve(&lm, &rm, 0.0);
            prop_assert_eq!(sm.sigma, st.sigma);
            prop_assert_eq!(sm.v, -st.v);
            prop_assert_eq!(sm.s_left, -st.s_right);
        }
    }

    /// The root finder on increasing concave and convex functions (the shapes of Eq 4.13's
    /// sum near and far from densification), from guesses on both sides of the root: the
    /// root to the stated 1e-13, in a handful of evaluations. A Newton step that rounds onto
    /// an end of the bracket used to be taken for a step out of it and bisected the whole
    /// bracket (~35 evaluations on the seed's Sec 4.5.3 case at 100 cells).
    #[test]
    fn the_root_finder_converges_in_few_evaluations() {
        let mut worst = 0;
        for i in 0..2000 {
            let r = 1e5 * (1.0 + 99.0 * ((i * 7919) % 2000) as f64 / 2000.0);
            let guess = r * (0.05 + 2.5 * ((i * 104_729) % 1999) as f64 / 1999.0);
            for shape in 0..3 {
                let evals = std::cell::Cell::new(0);
                let g = |s: f64| {
                    evals.set(evals.get() + 1);
                    match shape {
                        // stiffening: (s/r)^3 - 1
                        0 => ((s / r).powi(3) - 1.0, 3.0 * (s / r).powi(2) / r),
                        1 => (s.sqrt() - r.sqrt(), 0.5 / s.sqrt()),
                        // a root a tenth of an ulp below r: Newton's step from r rounds to
                        // r itself, an end of the bracket once g(r) > 0 is seen
                        _ => ((s - r) + r * 1e-17, 1.0),
                    }
                };
                let root = solve_increasing(g, 0.0, 2.0 * r, guess, 1e6);
                assert!((root - r).abs() <= 2e-13 * r.max(1e6), "{root} vs {r}");
                worst = worst.max(evals.get());
            }
        }
        assert!(worst <= 12, "{worst} evaluations");
    }

    #[test]
    fn near_densification_and_single_shock() {
        let f = foam(9e7, 0.0294, 1.5, 0.024, 351.0);
        let rest = f.state_at(0.0);
        // two bars colliding at 40 km/s: strain within 1e-3 of 1, shock faster than a_E
        let mut fast = rest;
        fast.v = 40000.0;
        let st = f.solve(&fast, &rest, 0.0);
        assert!(
            st.eps_right > 0.999 && st.eps_right < 1.0,
            "{}",
            st.eps_right
        );
        assert!(st.s_right > f.a_e, "{}", st.s_right);
        assert!((f.right_curve(&rest, st.sigma) - st.v).abs() < 1e-10 * 40000.0);
        assert!((st.v - 20000.0).abs() < 1e-7);
        // the single shock's Rankine-Hugoniot relations from the state at rest
        let s = st.s_right;
        assert!((st.sigma / (351.0 * s * st.v) - 1.0).abs() < 1e-10);
        assert!((st.eps_right / (st.v / s) - 1.0).abs() < 1e-10);
    }
}
