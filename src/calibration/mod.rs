//! Calibration of the instrumented short rod (seed Sec 5.3.3): the factor fitted on
//! direct-blast shots ([`fit`]: one shot, and [`fit::fit_rod`] over several), the
//! calibration files kept under `calibration/` ([`store`]) and the choice of the one a
//! reduction uses ([`choose`]).

pub mod choose;
pub mod fit;
pub mod store;
