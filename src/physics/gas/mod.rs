//! Gas dynamics of the shock tube (seed Ch. 3, Sec 3.5): the exact Riemann solver of the
//! Euler equations for ideal gases ([`riemann`]). The finite-volume tube builds on it.

pub mod euler;
pub mod ideal_tube;
pub mod riemann;
