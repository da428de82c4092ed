//! The exact Riemann solver of the Euler equations for ideal gases (Toro 1999, Ch. 4; seed
//! Sec 3.5), with a gamma on each side (a driver gas against a driven gas).

/// A primitive state: density, velocity, pressure, and the ratio of specific heats.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Prim {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
    pub gamma: f64,
}

impl Prim {
    /// A state of air (gamma = 1.4).
    pub fn air(rho: f64, u: f64, p: f64) -> Prim {
        Prim {
            rho,
            u,
            p,
            gamma: 1.4,
        }
    }
    /// Speed of sound.
    pub fn c(&self) -> f64 {
        (self.gamma * self.p / self.rho).sqrt()
    }
}

/// The star region of a Riemann problem.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StarRegion {
    pub p: f64,
    pub u: f64,
    pub rho_l: f64,
    pub rho_r: f64,
}

/// Why a Riemann problem has no star region.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GasError {
    #[error("the states must have positive density and pressure and gamma > 1 (got {0:?})")]
    State(Prim),
    #[error("the states separate into vacuum (u_R - u_L = {du} >= {critical}, the pressure-positivity limit)")]
    Vacuum { du: f64, critical: f64 },
}

/// Toro's pressure function f_K and its derivative (Eqs 4.6-4.7 of Toro).
fn pressure_function(p: f64, s: &Prim) -> (f64, f64) {
    let g = s.gamma;
    if p > s.p {
        let a = 2.0 / ((g + 1.0) * s.rho);
        let b = (g - 1.0) / (g + 1.0) * s.p;
        let q = (a / (p + b)).sqrt();
        ((p - s.p) * q, q * (1.0 - 0.5 * (p - s.p) / (b + p)))
    } else {
        let c = s.c();
        let r = p / s.p;
        let e = (g - 1.0) / (2.0 * g);
        (
            2.0 * c / (g - 1.0) * (r.powf(e) - 1.0),
            1.0 / (s.rho * c) * r.powf(-(g + 1.0) / (2.0 * g)),
        )
    }
}

fn valid(s: &Prim) -> bool {
    s.rho > 0.0
        && s.p > 0.0
        && s.gamma > 1.0
        && s.rho.is_finite()
        && s.p.is_finite()
        && s.u.is_finite()
}

/// The star state, by Newton on f(p) = f_L(p) + f_R(p) + u_R - u_L from the two-rarefaction
/// guess (f is increasing and concave: Newton from below converges monotonically), to a
/// relative change of 1e-14.
pub fn star(l: &Prim, r: &Prim) -> Result<StarRegion, GasError> {
    for s in [l, r] {
        if !valid(s) {
            return Err(GasError::State(*s));
        }
    }
    let du = r.u - l.u;
    let critical = 2.0 * l.c() / (l.gamma - 1.0) + 2.0 * r.c() / (r.gamma - 1.0);
    if du >= critical {
        return Err(GasError::Vacuum { du, critical });
    }
    let f = |p: f64| {
        let (fl, dl) = pressure_function(p, l);
        let (fr, dr) = pressure_function(p, r);
        (fl + fr + du, dl + dr)
    };
    // two-rarefaction approximation (Toro Eq 4.46), a lower bound of the root for equal
    // gammas and a good start otherwise
    let g = 0.5 * (l.gamma + r.gamma);
    let z = (g - 1.0) / (2.0 * g);
    let num = l.c() + r.c() - 0.5 * (g - 1.0) * du;
    let den = l.c() / l.p.powf(z) + r.c() / r.p.powf(z);
    let mut p = (num / den).powf(1.0 / z).max(1e-12 * l.p.min(r.p));
    // bracket: f(lo) < 0 at a tiny pressure, f(hi) >= 0 found by doubling
    let mut lo = 0.0;
    let mut hi = f64::INFINITY;
    for _ in 0..200 {
        let (v, d) = f(p);
        if v == 0.0 {
            break;
        }
        if v < 0.0 {
            lo = p;
        } else {
            hi = p;
        }
        let mut next = p - v / d;
        if !(next > lo && next < hi && next.is_finite()) {
            next = if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * p.max(lo)
            };
        }
        let change = (next - p).abs() / (0.5 * (next + p));
        p = next;
        if change < 1e-14 {
            break;
        }
    }
    let (fl, _) = pressure_function(p, l);
    let (fr, _) = pressure_function(p, r);
    let u = 0.5 * (l.u + r.u) + 0.5 * (fr - fl);
    let side_rho = |s: &Prim| {
        let g = s.gamma;
        let ratio = p / s.p;
        if p > s.p {
            let k = (g - 1.0) / (g + 1.0);
            s.rho * (ratio + k) / (k * ratio + 1.0)
        } else {
            s.rho * ratio.powf(1.0 / g)
        }
    };
    Ok(StarRegion {
        p,
        u,
        rho_l: side_rho(l),
        rho_r: side_rho(r),
    })
}

/// The solution at speed x/t = s (Toro's sampling, Sec 4.5).
pub fn sample(l: &Prim, r: &Prim, st: &StarRegion, s: f64) -> Prim {
    if s <= st.u {
        sample_side(l, st.p, st.u, st.rho_l, s)
    } else {
        // mirror the right side onto a left one
        let m = Prim { u: -r.u, ..*r };
        let w = sample_side(&m, st.p, -st.u, st.rho_r, -s);
        Prim { u: -w.u, ..w }
    }
}

/// The solution at speed s when the two states separate into vacuum (Toro Sec 4.6): each
/// state's rarefaction runs to zero density at u_K -+ 2 c_K / (gamma_K - 1).
pub fn sample_vacuum(l: &Prim, r: &Prim, s: f64) -> Prim {
    let tail_l = l.u + 2.0 * l.c() / (l.gamma - 1.0);
    let tail_r = r.u - 2.0 * r.c() / (r.gamma - 1.0);
    if s <= l.u - l.c() {
        *l
    } else if s < tail_l {
        fan(l, s)
    } else if s <= tail_r {
        Prim {
            rho: 0.0,
            u: s,
            p: 0.0,
            gamma: l.gamma,
        }
    } else if s < r.u + r.c() {
        let m = Prim { u: -r.u, ..*r };
        let w = fan(&m, -s);
        Prim { u: -w.u, ..w }
    } else {
        *r
    }
}

/// Inside the left-facing rarefaction fan of state k at speed s (Toro Eq 4.56).
fn fan(k: &Prim, s: f64) -> Prim {
    let g = k.gamma;
    let c = k.c();
    let a = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * c) * (k.u - s);
    Prim {
        rho: k.rho * a.powf(2.0 / (g - 1.0)),
        u: 2.0 / (g + 1.0) * (c + 0.5 * (g - 1.0) * k.u + s),
        p: k.p * a.powf(2.0 * g / (g - 1.0)),
        gamma: g,
    }
}

/// The left side of the solution at speed s <= u* (the right side by mirroring).
fn sample_side(k: &Prim, p_star: f64, u_star: f64, rho_star: f64, s: f64) -> Prim {
    let g = k.gamma;
    let c = k.c();
    let behind = Prim {
        rho: rho_star,
        u: u_star,
        p: p_star,
        gamma: g,
    };
    if p_star > k.p {
        // shock
        let speed = k.u - c * ((g + 1.0) / (2.0 * g) * p_star / k.p + (g - 1.0) / (2.0 * g)).sqrt();
        if s <= speed {
            *k
        } else {
            behind
        }
    } else {
        let head = k.u - c;
        let c_star = c * (p_star / k.p).powf((g - 1.0) / (2.0 * g));
        let tail = u_star - c_star;
        if s <= head {
            *k
        } else if s >= tail {
            behind
        } else {
            fan(k, s)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Toro's Table 4.3: the exact star states of his five tests, to the digits printed.
    #[test]
    fn toros_five_tests() {
        let p = Prim::air;
        let cases = [
            (
                p(1.0, 0.0, 1.0),
                p(0.125, 0.0, 0.1),
                [0.30313, 0.92745, 0.42632, 0.26557],
            ),
            (
                p(1.0, -2.0, 0.4),
                p(1.0, 2.0, 0.4),
                [0.00189, 0.00000, 0.02185, 0.02185],
            ),
            (
                p(1.0, 0.0, 1000.0),
                p(1.0, 0.0, 0.01),
                [460.894, 19.5975, 0.57506, 5.99924],
            ),
            (
                p(1.0, 0.0, 0.01),
                p(1.0, 0.0, 100.0),
                [46.0950, -6.19633, 5.99242, 0.57511],
            ),
            (
                p(5.99924, 19.5975, 460.894),
                p(5.99242, -6.19633, 46.0950),
                [1691.64, 8.68975, 14.2823, 31.0426],
            ),
        ];
        for (l, r, want) in cases {
            let want: [f64; 4] = want;
            let s = star(&l, &r).unwrap();
            let got = [s.p, s.u, s.rho_l, s.rho_r];
            for k in 0..4 {
                // five significant digits (absolute 1e-5 where the value is printed as 0)
                let tol = (want[k].abs() * 5e-5).max(if k == 0 { 5e-6 } else { 1e-5 });
                assert!(
                    (got[k] - want[k]).abs() <= tol,
                    "{l:?} {r:?}: {got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn vacuum_and_bad_states_are_refused() {
        let p = Prim::air;
        assert!(matches!(
            star(&p(1.0, -10.0, 0.4), &p(1.0, 10.0, 0.4)),
            Err(GasError::Vacuum { .. })
        ));
        assert!(star(&p(-1.0, 0.0, 1.0), &p(1.0, 0.0, 1.0)).is_err());
    }
}
