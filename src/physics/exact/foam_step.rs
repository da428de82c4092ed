//! Exact solutions of the step-load problems of seed Sec 4.5, from the wave relations
//! (Eqs 4.4-4.8) in closed form, written against [`Envelope`] alone so that they check the
//! solver independently of its Riemann code.
//!
//! A bar at rest, uniformly stressed to sigma_0 (on its elastic line or the envelope), is
//! loaded at X = 0 by a constant stress p from t = 0. The waves run right from the loaded
//! end and the solution is self-similar in X / t until the first wave reaches the far end.

use super::ExactSolution;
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

impl super::ExactSolution for StepSolution {
    type State = Uniform;
    /// The state at (X, t), t > 0, before any wave reaches the far end.
    fn state_at(&self, x: f64, t: f64) -> Uniform {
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
}

impl StepSolution {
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
            let s = self.state_at(0.5 * (w[0] + w[1]), t);
            let h = (w[1] - w[0]) / (b - a);
            acc.v += s.v * h;
            acc.sigma += s.sigma * h;
            acc.eps += s.eps * h;
        }
        acc
    }
}

/// Which number of a step solution a printed state is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Figure {
    /// The wave's speed (m/s).
    Speed,
    /// The particle velocity behind it (m/s).
    V,
    /// The stress behind it (Pa).
    Sigma,
    /// The strain behind it.
    Eps,
}

/// One state the seed prints for a step problem: the wave it belongs to (fastest first),
/// which figure, the value in SI and one unit of its last printed digit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrintedState {
    /// As the seed names it (`a_E`, `v_1`, ...).
    pub name: &'static str,
    /// Where it is stated (section and equation).
    pub source: &'static str,
    pub wave: usize,
    pub figure: Figure,
    pub value: f64,
    pub last_digit: f64,
    /// Whether the seed's number comes from its own iteration, carried to four or five
    /// digits (s_R = 148.25 for the 148.237 that Eqs 4.6-4.8 give with Fig 4.1's constants
    /// to round-off), so that a printed digit finer than that iteration's 0.05% is not held.
    pub iterated: bool,
}

impl PrintedState {
    /// The figure of `s`.
    pub fn of(&self, s: &StepSolution) -> Option<f64> {
        let w = s.waves.get(self.wave)?;
        Some(match self.figure {
            Figure::Speed => w.speed,
            Figure::V => w.behind.v,
            Figure::Sigma => w.behind.sigma,
            Figure::Eps => w.behind.eps,
        })
    }
}

/// One of the seed's step problems on the foam of Fig 4.1 at 351 kg/m3 and what it prints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedStep {
    /// `4.5.1`, ...
    pub section: &'static str,
    /// The step's stress (Pa).
    pub p: f64,
    /// Whether the bar starts stressed to the envelope's sigma_p0 (Sec 4.5.2), or at rest.
    pub prestressed: bool,
    pub states: &'static [PrintedState],
}

impl SeedStep {
    /// The exact solution of this problem on `env` at `rho0`.
    pub fn solve(&self, env: &Envelope, rho0: f64) -> StepSolution {
        let sigma0 = if self.prestressed {
            env.sigma_p0()
        } else {
            0.0
        };
        step_response(env, rho0, sigma0, self.p)
    }
}

const fn printed(
    name: &'static str,
    source: &'static str,
    (wave, figure): (usize, Figure),
    (value, last_digit): (f64, f64),
    iterated: bool,
) -> PrintedState {
    PrintedState {
        name,
        source,
        wave,
        figure,
        value,
        last_digit,
        iterated,
    }
}

/// The seed's three step problems (Sec 4.5.1: elastic; 4.5.2: a compaction front into a bar
/// at sigma_p0; 4.5.3: an elastic precursor and a compaction front) and the states it prints:
/// the reference the closed form above, and through it the finite volumes, are checked on
/// (`blastlab verify`'s group `foam-exact`).
pub const SEED_STEPS: [SeedStep; 3] = [
    SeedStep {
        section: "4.5.1",
        p: 2e6,
        prestressed: false,
        states: &[
            printed("a_E", "Sec 4.5.1", (0, Figure::Speed), (506.4, 0.1), false),
            printed(
                "v_1",
                "Sec 4.5.1, Eq 4.4",
                (0, Figure::V),
                (11.253, 1e-3),
                false,
            ),
            printed(
                "eps_1",
                "Sec 4.5.1",
                (0, Figure::Eps),
                (0.0222, 1e-4),
                false,
            ),
        ],
    },
    SeedStep {
        section: "4.5.2",
        p: 5e6,
        prestressed: true,
        states: &[
            printed(
                "s_R",
                "Sec 4.5.2, Eq 4.7",
                (0, Figure::Speed),
                (148.25, 0.01),
                true,
            ),
            printed(
                "v_1",
                "Sec 4.5.2, Eq 4.8",
                (0, Figure::V),
                (54.58, 0.01),
                true,
            ),
            printed("eps_1", "Sec 4.5.2", (0, Figure::Eps), (0.3921, 1e-4), true),
        ],
    },
    SeedStep {
        section: "4.5.3",
        p: 3.5e6,
        prestressed: false,
        states: &[
            printed(
                "v_1 (precursor)",
                "Sec 4.5.3",
                (0, Figure::V),
                (12.15, 0.01),
                true,
            ),
            printed(
                "sigma_1 = sigma_p0",
                "Sec 4.5.3",
                (0, Figure::Sigma),
                (2.16e6, 1e4),
                false,
            ),
            printed(
                "s_R",
                "Sec 4.5.3, Eq 4.13",
                (1, Figure::Speed),
                (129.62, 0.01),
                true,
            ),
            printed("v_2", "Sec 4.5.3", (1, Figure::V), (41.60, 0.01), true),
            printed("eps_2", "Sec 4.5.3", (1, Figure::Eps), (0.251, 1e-3), true),
        ],
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    fn fig41() -> Envelope {
        crate::physics::material::FIG_4_1
    }

    /// Every state the seed prints ([`SEED_STEPS`]) to half a unit of its last digit, or
    /// 0.05% where the seed's number is its own iteration's; and the closed form's own
    /// digits where they differ from the seed's.
    #[test]
    fn the_states_the_seed_prints() {
        let env = fig41();
        for step in SEED_STEPS {
            let s = step.solve(&env, 351.0);
            for st in step.states {
                let got = st.of(&s).unwrap();
                let tol = if st.iterated {
                    (0.5 * st.last_digit).max(5e-4 * st.value.abs())
                } else {
                    0.5 * st.last_digit
                };
                assert!(
                    (got - st.value).abs() <= tol,
                    "{} {}: {got}",
                    step.section,
                    st.name
                );
            }
        }
        // Sec 4.5.1: one wave at a_E = 506.37 m/s
        let s = SEED_STEPS[0].solve(&env, 351.0);
        assert_eq!(s.waves.len(), 1);
        assert!((s.waves[0].speed - 506.37).abs() < 0.01);
        // Sec 4.5.2: 148.237 from Eq 4.1; the seed (148.25) used its rounded strain 0.3921
        let s = SEED_STEPS[1].solve(&env, 351.0);
        assert_eq!(s.waves.len(), 1);
        assert!((s.waves[0].speed - 148.237).abs() < 5e-4);
        assert!((s.waves[0].behind.eps - 0.3922).abs() < 5e-5);
        // Sec 4.5.3: two waves; 129.605 from Eq 4.1 (the seed prints 129.62: 0.01%)
        let s = SEED_STEPS[2].solve(&env, 351.0);
        assert_eq!(s.waves.len(), 2);
        assert!((s.waves[1].speed - 129.605).abs() < 5e-4);
        // averages integrate the pieces
        let t = 1e-4;
        let x1 = s.waves[1].speed * t;
        let avg = s.average(x1 - 0.25e-3, x1 + 0.75e-3, t);
        let want = 0.25 * s.waves[1].behind.v + 0.75 * s.waves[0].behind.v;
        assert!((avg.v - want).abs() < 1e-9, "{}", avg.v);
        // and the field is the piecewise-constant solution
        assert_eq!(s.state_at(x1 - 1e-6, t), s.waves[1].behind);
        assert_eq!(s.state_at(x1 + 1e-6, t), s.waves[0].behind);
        assert_eq!(s.state_at(1.0, t), s.ahead);
    }
}
