//! Exact solutions, gathered: what the solvers and the lab's quick answers are checked
//! against, each beside the reference values it is tested on.
//!
//! - [`foam_step`]: the foam bar under a step load (seed Sec 4.5, Eqs 4.4-4.8) in closed
//!   form from the envelope alone, independent of the finite volumes' Riemann code (the
//!   Sec 4.5.3 test cases, `tests/fv_verification.rs`);
//! - [`gas_riemann`]: the exact Riemann problem of the Euler equations for ideal gases, a
//!   gamma on each side (Toro 1999, Ch. 4; seed Sec 3.5), the star region and its sampler
//!   (Toro's Table 4.2 star states); the gas solvers also take it as their flux;
//! - [`ideal_tube`]: ideal shock-tube theory (the shock-tube equation, the normal-shock and
//!   reflected-shock relations; seed Sec 5.2), the shot planner's first answer (a Mach 2
//!   shock in air: p2/p1 = 4.5, p5/p1 = 15; and the exact Riemann solutions of the same
//!   tubes);
//! - [`wall_reflection`]: a foam's wave reflected at a rigid wall (Eqs 5.4-5.7) on the
//!   envelope, with the seed's 0.420 and 0.699 MPa plateaus (Eq 5.6), its finite volumes'
//!   0.425 and 0.71 MPa, and the 2.46 MPa of the projectile of Sec 5.6.2.
//!
//! ```
//! use blastlab::physics::exact::gas_riemann::{star, Prim, Riemann};
//! use blastlab::physics::exact::ExactSolution;
//! // Toro's test 1 (Sod): p* = 0.30313, u* = 0.92745 (his Table 4.2)
//! let l = Prim { rho: 1.0, u: 0.0, p: 1.0, gamma: 1.4 };
//! let r = Prim { rho: 0.125, u: 0.0, p: 0.1, gamma: 1.4 };
//! let s = star(&l, &r)?;
//! assert!((s.p - 0.30313).abs() < 5e-6 && (s.u - 0.92745).abs() < 1e-5);
//! // the same problem as a field, its diaphragm at 0.5: the star state just right of the
//! // contact at t = 0.25 (the contact runs at u*, the shock at 1.75)
//! let sod = Riemann::new(l, r, 0.5)?;
//! let w = sod.state_at(0.5 + 0.25 * 1.2, 0.25);
//! assert!((w.p - s.p).abs() < 1e-12 && (w.rho - s.rho_r).abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod foam_step;
pub mod gas_riemann;
pub mod ideal_tube;
pub mod wall_reflection;

/// An exact solution of a one-dimensional problem as a field: the state at (x, t). The
/// solvers are checked against it by sampling it where their cells are
/// ([`gas_riemann::Riemann`] for the gas, [`foam_step::StepSolution`] for the foam bar);
/// the published reference values each is checked on lie beside it
/// ([`gas_riemann::TORO_TESTS`], [`foam_step::SEED_STEPS`]). (The ideal tube's relations and
/// the wall reflection give uniform states, not fields: they are functions of their inputs.)
pub trait ExactSolution {
    /// The state the solution gives at a point.
    type State;
    /// The state at `x` (m, or the problem's unit of length) at time `t` > 0.
    fn state_at(&self, x: f64, t: f64) -> Self::State;
}
