//! The second-order Lagrangian finite-volume model of the foam bar (seed Ch. 4): the exact
//! local Riemann solution ([`riemann`], Eqs 4.4-4.13), the TVD WAF flux with single
//! fictitious waves (Eqs 4.15-4.19, 4.23; [`limiter`]), first-order Godunov for comparison,
//! the boundaries (Eqs 4.20-4.22 and beyond the seed: free end, elastic substrate, rigid
//! impactor) and the time loop ([`solver`]). [`crate::physics::exact::foam_step`] holds the closed-form step-load
//! solutions of Sec 4.5 the solver is checked against.

pub mod limiter;
pub mod refine;
pub mod riemann;
pub mod solver;

pub use crate::physics::material::{Foam, FoamError};
pub use limiter::Limiter;
pub use riemann::{Side, Star};
pub use solver::{estimate, run, run_within, Solution};

use crate::physics::load::Load;

/// The numerical flux.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Scheme {
    /// TVD WAF (Eq 4.15) with the given limiter: second order.
    Waf(Limiter),
    /// The Godunov flux of the exact Riemann solution: first order.
    Godunov,
}

impl Scheme {
    /// `waf` with a limiter (`vanleer`, `superbee`) or `godunov` (the limiter unused), as the
    /// command line and the Python package name them.
    pub fn parse(scheme: &str, limiter: &str) -> Result<Scheme, crate::physics::Setting> {
        match (scheme, limiter) {
            ("godunov", _) => Ok(Scheme::Godunov),
            ("waf", "vanleer") => Ok(Scheme::Waf(Limiter::VanLeer)),
            ("waf", "superbee") => Ok(Scheme::Waf(Limiter::Superbee)),
            ("waf", l) => Err(crate::physics::Setting {
                what: "the limiter",
                expected: "vanleer or superbee",
                got: format!("{l:?}"),
            }),
            (s, _) => Err(crate::physics::Setting {
                what: "the scheme",
                expected: "waf or godunov",
                got: format!("{s:?}"),
            }),
        }
    }
}

/// What drives the loaded end (X = 0).
#[derive(Debug, Clone, PartialEq)]
pub enum Drive {
    /// A pressure history (Eq 4.22), Pa against s.
    Pressure(Load),
    /// A rigid impactor of mass per unit area m (kg/m^2) arriving at speed v (m/s) at t = 0
    /// (Sec 4.7.1). It separates when the contact would pull, and moves on freely.
    Impactor { mass_per_area: f64, speed: f64 },
    /// An elastic incident bar against the face (a split-Hopkinson bar): the bar's incident
    /// wave `incident` (its stress in the bar, Pa against s, reaching the face at t = 0), its
    /// impedance `rho_c` (Pa s/m) and its section `area_ratio` times the specimen's. The face
    /// carries the bar's force, `sigma = area_ratio (2 sigma_i - rho_c v)` (the incident
    /// wave and its reflection); while that would pull, the face is free (sigma = 0: a
    /// specimen is not glued to its bars).
    Bar {
        incident: Load,
        rho_c: f64,
        area_ratio: f64,
    },
}

/// The distal end (X = L).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Distal {
    /// A rigid wall, v = 0 (Eq 4.20 with v_RB = 0): the seed's case.
    Fixed,
    /// A free end, sigma = 0.
    Free,
    /// A semi-infinite elastic substrate of density rho and wave speed c, in equilibrium
    /// with the bar at the start: sigma - sigma_initial = rho c v at the interface. The
    /// short aluminium rod of the tests is about 2700 kg/m^3 and 5100 m/s.
    Elastic { rho: f64, c: f64 },
}

impl Distal {
    /// `fixed`, `free` or `elastic:RHO:C` (quantities with units, e.g.
    /// `elastic:2700kg/m3:5100m/s`).
    pub fn parse(text: &str) -> Result<Distal, crate::physics::Setting> {
        let bad = || crate::physics::Setting {
            what: "the boundary",
            expected: "fixed, free or elastic:RHO:C with a positive density and wave speed",
            got: format!("{text:?}"),
        };
        match text {
            "fixed" => Ok(Distal::Fixed),
            "free" => Ok(Distal::Free),
            _ => {
                let parts: Vec<&str> = text.split(':').collect();
                if parts.len() != 3 || parts[0] != "elastic" {
                    return Err(bad());
                }
                let q = |t: &str, dim| crate::units::parse_quantity(t, dim).map_err(|_| bad());
                let rho = q(parts[1], crate::units::DENSITY)?;
                let c = q(parts[2], crate::units::VELOCITY)?;
                if !(rho.is_finite() && rho > 0.0 && c.is_finite() && c > 0.0) {
                    return Err(bad());
                }
                Ok(Distal::Elastic { rho, c })
            }
        }
    }
}

/// A finite-volume run.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub foam: Foam,
    pub length_m: f64,
    pub cells: usize,
    pub cfl: f64,
    pub scheme: Scheme,
    pub drive: Drive,
    pub distal: Distal,
    /// The bar starts at rest, uniformly stressed to this on its elastic line or envelope
    /// (Sec 4.5.2), Pa.
    pub initial_stress: f64,
    pub t_end: f64,
    /// Times of the profiles; the run steps onto each exactly.
    pub profile_times: Vec<f64>,
    /// Rows of the x-t field (0: none); at most 500 columns (cells decimated evenly).
    pub xt_rows: usize,
}

/// Why a run cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FvError {
    #[error(transparent)]
    Setting(#[from] crate::physics::Setting),
    #[error(transparent)]
    Stalled(#[from] crate::physics::Stalled),
    /// Stopped from outside ([`crate::physics::work::interrupt`]).
    #[error(transparent)]
    Interrupted(#[from] crate::physics::work::Interrupted),
    /// The run was refused up front: its estimate is past the limits.
    #[error(transparent)]
    TooMuchWork(Box<crate::physics::work::TooMuchWork>),
}

impl crate::error::Blame for FvError {
    /// Bad input (exit 2): the run's settings, or a run refused up front for its size. A run
    /// that stalls or is stopped from outside is not.
    fn is_bad_input(&self) -> bool {
        matches!(self, FvError::Setting(_) | FvError::TooMuchWork(_))
    }
}

impl From<crate::physics::work::TooMuchWork> for FvError {
    fn from(e: crate::physics::work::TooMuchWork) -> Self {
        FvError::TooMuchWork(Box::new(e))
    }
}
