//! Calibration of the instrumented short rod (seed Sec 5.3.3): the factor fitted on
//! direct-blast shots ([`fit`]) and the calibration files kept under `calibration/`
//! ([`store`]).

pub mod fit;
pub mod store;
