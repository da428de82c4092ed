//! blastlab: shock-tube blast experiments on protective foams.
//!
//! Layers, each knowing only those before it (see `docs/ARCHITECTURE.md`):
//! records -> dsp -> calibration -> analysis -> compare -> report, with pure physics beside.
//! This crate holds the library; the `blastlab` binary is a thin front end over it.

pub mod analysis;
pub mod calibration;
pub mod campaign;
pub mod compare;
pub mod dsp;
pub mod error;
pub mod hook;
pub mod huge_pages;
pub mod instruments;
pub mod io;
pub mod lab;
pub mod names;
pub mod numerics;
pub mod physics;
pub mod pipeline;
pub mod progress;
pub mod provenance;
pub mod record;
pub mod reduce;
pub mod report;
pub mod request;
pub mod shpb;
pub mod study;
pub mod twin;
pub mod units;
pub mod verify;

/// The blastlab version written into every output's provenance.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
/// The build: the version and a hash of the sources it was compiled from (`build.rs`). The
/// caches key their entries by it, so a build of other sources never takes them back; the
/// outputs' provenance names [`VERSION`].
pub const BUILD: &str = concat!(env!("CARGO_PKG_VERSION"), "+", env!("BLASTLAB_SOURCE"));
