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
//! use blastlab::physics::exact::gas_riemann::{star, Prim};
//! // Toro's test 1 (Sod): p* = 0.30313, u* = 0.92745 (his Table 4.2)
//! let l = Prim { rho: 1.0, u: 0.0, p: 1.0, gamma: 1.4 };
//! let r = Prim { rho: 0.125, u: 0.0, p: 0.1, gamma: 1.4 };
//! let s = star(&l, &r)?;
//! assert!((s.p - 0.30313).abs() < 5e-6 && (s.u - 0.92745).abs() < 1e-5);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod foam_step;
pub mod gas_riemann;
pub mod ideal_tube;
pub mod wall_reflection;
