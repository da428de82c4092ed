//! Gas dynamics of the shock tube (seed Ch. 3, Sec 3.5): the exact Riemann solver of the
//! Euler equations for ideal gases ([`crate::physics::exact::gas_riemann`]), the fixed-grid Euler solver with Godunov,
//! Roe and TVD WAF fluxes ([`euler`]), the moving-grid (ALE) tube between walls or a piston
//! ([`ale`], the seed's evenly spaced grid), the shock tube on a Lagrangian grid with a gas
//! per cell, WAF or Godunov, the nozzle as a quasi-1-D contraction and the target end a wall
//! or a moving face ([`lagrangian`]: what `blastlab tube` and `blastlab fsi` run), and ideal
//! shock-tube theory ([`crate::physics::exact::ideal_tube`]); the blast of Sec 3.6 built the seed's way
//! ([`seed_blast`]).
//!
//! The three solvers have one signature: a problem type ([`euler::Shock1d`],
//! [`ale::Walled`], [`lagrangian::TubeProblem`]) and `run(&Problem)`, `run_within(&Problem,
//! &Limits)` (refused up front past the limits) and `estimate(&Problem) -> (cell updates,
//! bytes)`; their exact solutions are fields ([`crate::physics::exact::ExactSolution`]).
//!
//! ```
//! use blastlab::physics::exact::gas_riemann::Prim;
//! use blastlab::physics::gas::euler::{l1_error, run, GasScheme, Shock1d};
//! // Sod's tube (Toro's test 1) by WAF on 200 cells to t = 0.25, against its exact solution
//! let p = Shock1d {
//!     left: Prim { rho: 1.0, u: 0.0, p: 1.0, gamma: 1.4 },
//!     right: Prim { rho: 0.125, u: 0.0, p: 0.1, gamma: 1.4 },
//!     x0: 0.5,
//!     length: 1.0,
//!     cells: 200,
//!     cfl: 0.9,
//!     t_end: 0.25,
//!     scheme: GasScheme::Waf,
//! };
//! let sol = run(&p)?;
//! let [rho, _, _] = l1_error(&p, &sol)?;
//! assert!(rho < 0.01, "L1 density error {rho}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod ale;
pub mod euler;
pub mod lagrangian;
pub mod seed_blast;

#[cfg(test)]
mod tests {
    use super::{ale, euler, lagrangian};
    use crate::physics::work::Limits;

    /// The solvers' one signature, held by the compiler: a solver whose `run`, `run_within`
    /// or `estimate` takes or gives anything else does not build.
    #[test]
    fn the_solvers_have_one_signature() {
        fn solver<P, S, E>(
            _run: fn(&P) -> Result<S, E>,
            _within: fn(&P, &Limits) -> Result<S, E>,
            _estimate: fn(&P) -> (f64, f64),
        ) -> usize {
            1
        }
        let n = solver(euler::run, euler::run_within, euler::estimate)
            + solver(ale::run, ale::run_within, ale::estimate)
            + solver(
                lagrangian::run,
                lagrangian::run_within,
                lagrangian::estimate,
            );
        assert_eq!(n, 3);
    }
}
