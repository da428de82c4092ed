//! blastlab: shock-tube blast experiments on protective foams.
//!
//! Layers, each knowing only those before it (see `ARCHITECTURE.md`):
//! records -> dsp -> calibration -> analysis -> compare -> report, with pure physics beside.
//! This crate holds the library; the `blastlab` binary is a thin front end over it.

pub mod analysis;
pub mod calibration;
pub mod campaign;
pub mod cli;
pub mod compare;
pub mod dsp;
pub mod hook;
pub mod io;
pub mod lab;
pub mod loadspec;
pub mod materials;
pub mod numerics;
pub mod physics;
pub mod pipeline;
pub mod progress;
pub mod provenance;
pub mod record;
pub mod reduce;
pub mod report;
pub mod rods;
pub mod tubespec;
pub mod twin;
pub mod units;
pub mod verify;

/// The blastlab version written into every output's provenance.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
