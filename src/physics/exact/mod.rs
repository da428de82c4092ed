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
//! - the wall reflection of a foam's wave (Eqs 5.4 and 5.7) is
//!   [`crate::physics::material::Envelope::reflect_at_wall`], with the seed's 0.420 and
//!   0.699 MPa plateaus (Eq 5.6) among its tests.

pub mod foam_step;
pub mod gas_riemann;
pub mod ideal_tube;
