//! The ground floor: numerical methods with no domain words (optimisation, root finding,
//! quadrature), used by `physics` and `dsp` alike so neither imports the other.

#![warn(missing_docs)]

pub mod linear;
pub mod normal;
pub mod optimize;
pub mod quadrature;
pub mod rng;
