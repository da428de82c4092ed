//! Exact solutions of the step-load problems of seed Sec 4.5, from the wave relations
//! (Eqs 4.4-4.8) in closed form, written against [`Envelope`] alone so that they check the
//! solver independently of its Riemann code.
//!
//! A bar at rest, uniformly stressed to sigma_0 (on its elastic line or the envelope), is
//! loaded at X = 0 by a constant stress p from t = 0. The waves run right from the loaded
//! end and the solution is self-similar in X / t until the first wave reaches the far end.

use crate::physics::material::Envelope;

/// A state (v, sigma, eps).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Uniform {
    pub v: f64,
    pub sigma: f64,
    pub eps: f64,
}

/// A discontinuity moving right at `speed` with `behind` on its left.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wave {
    pub speed: f64,
    pub behind: Uniform,
}

/// The waves of a step load, fastest first.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSolution {
    pub ahead: Uniform,
    pub waves: Vec<Wave>,
}

/// The exact response to the step `p` applied to a bar at rest at stress `sigma0`.
pub fn step_response(env: &Envelope, rho0: f64, sigma0: f64, p: f64) -> StepSolution {
    let e = env.e_pa;
    let a_e = (e / rho0).sqrt();
    let z = rho0 * a_e;
    let sp0 = env.sigma_p0();
    // the initial state and its critical point
    let (eps0, eps_p, sigma_p) = if sigma0 <= sp0 {
        (sigma0 / e, env.eps_p0, sp0)
    } else {
        let e0 = env.strain(sigma0);
        (e0, e0, sigma0)
    };
    let ahead = Uniform {
        v: 0.0,
        sigma: sigma0,
        eps: eps0,
    };
    if p <= sigma_p {
        // Eq 4.4: one linear wave
        let behind = Uniform {
            v: (p - sigma0) / z,
            sigma: p,
            eps: eps0 + (p - sigma0) / e,
        };
        return StepSolution {
            ahead,
            waves: vec![Wave { speed: a_e, behind }],
        };
    }
    let eps2 = env.strain(p);
    // Eq 4.7: the front from the critical point P
    let s = ((p - sigma_p) / ((eps2 - eps_p) * rho0)).sqrt();
    if s <= a_e {
        let v1 = (sigma_p - sigma0) / z;
        let mut waves = Vec::new();
        if sigma_p > sigma0 {
            waves.push(Wave {
                speed: a_e,
                behind: Uniform {
                    v: v1,
                    sigma: sigma_p,
                    eps: eps_p,
                },
            });
        }
        // Eq 4.6 / 4.8
        waves.push(Wave {
            speed: s,
            behind: Uniform {
                v: v1 + (p - sigma_p) / (rho0 * s),
                sigma: p,
                eps: eps2,
            },
        });
        StepSolution { ahead, waves }
    } else {
        // the front would outrun its precursor: one shock from the initial state
        let s = ((p - sigma0) / ((eps2 - eps0) * rho0)).sqrt();
        StepSolution {
            ahead,
            waves: vec![Wave {
                speed: s,
                behind: Uniform {
                    v: (p - sigma0) / (rho0 * s),
                    sigma: p,
                    eps: eps2,
                },
            }],
        }
    }
}

impl StepSolution {
    /// The state at (X, t), t > 0, before any wave reaches the far end.
    pub fn at(&self, x: f64, t: f64) -> Uniform {
        let mut state = self.ahead;
        for w in &self.waves {
            if x < w.speed * t {
                state = w.behind;
            } else {
                break;
            }
        }
        state
    }

    /// The cell average over [a, b] at time t (the piecewise-constant solution integrated
    /// exactly).
    pub fn average(&self, a: f64, b: f64, t: f64) -> Uniform {
        let mut edges: Vec<f64> = self.waves.iter().map(|w| w.speed * t).collect();
        edges.retain(|&x| x > a && x < b);
        let mut pts = vec![a];
        pts.extend(edges.iter().rev());
        pts.push(b);
        let mut acc = Uniform {
            v: 0.0,
            sigma: 0.0,
            eps: 0.0,
        };
        for w in pts.windows(2) {
            let s = self.at(0.5 * (w[0] + w[1]), t);
            let h = (w[1] - w[0]) / (b - a);
            acc.v += s.v * h;
            acc.sigma += s.sigma * h;
            acc.eps += s.eps * h;
        }
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fig41() -> Envelope {
        crate::physics::material::FIG_4_1
    }

    #[test]
    fn the_states_the_seed_prints() {
        let env = fig41();
        // Sec 4.5.1
        let s = step_response(&env, 351.0, 0.0, 2e6);
        assert_eq!(s.waves.len(), 1);
        assert!((s.waves[0].speed - 506.37).abs() < 0.01);
        assert!((s.waves[0].behind.v - 11.253).abs() < 5e-4);
        assert!((s.waves[0].behind.eps - 0.0222).abs() < 5e-5);
        // Sec 4.5.2
        let s = step_response(&env, 351.0, env.sigma_p0(), 5e6);
        assert_eq!(s.waves.len(), 1);
        // 148.237 from Eq 4.1; the seed (148.25) used its rounded strain 0.3921
        assert!((s.waves[0].speed - 148.25).abs() < 0.02);
        assert!((s.waves[0].behind.v - 54.58).abs() < 0.005);
        // the seed prints 0.3921; Eq 4.1 gives 0.39221
        assert!((s.waves[0].behind.eps - 0.3922).abs() < 5e-5);
        // Sec 4.5.3
        let s = step_response(&env, 351.0, 0.0, 3.5e6);
        assert_eq!(s.waves.len(), 2);
        assert!((s.waves[0].behind.v - 12.15).abs() < 0.005);
        // 129.605 from Eq 4.1 (the seed prints 129.62: 0.01%)
        assert!((s.waves[1].speed - 129.62).abs() < 0.03);
        assert!((s.waves[1].behind.v - 41.60).abs() < 0.015);
        assert!((s.waves[1].behind.eps - 0.251).abs() < 5e-4);
        // averages integrate the pieces
        let t = 1e-4;
        let x1 = s.waves[1].speed * t;
        let avg = s.average(x1 - 0.25e-3, x1 + 0.75e-3, t);
        let want = 0.25 * 41.60 + 0.75 * 12.15;
        assert!((avg.v - want).abs() < 0.01, "{}", avg.v);
    }
}
