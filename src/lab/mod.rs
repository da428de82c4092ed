//! What a lab writes down about its bench, read by several layers: the instrumented rods
//! ([`rods`], `data/rods/*.toml`), the foams ([`materials`]: the library and a lab's own
//! files), the shock tube as the user describes it ([`tube`]: its build, the shot that stands
//! for a threat, the reflected pulse as the planner states it), and the loads a command line
//! names ([`load`]).
//!
//! Floors (docs/ARCHITECTURE.md): `rods`, `materials` and `tube` sit with `physics`, which
//! they describe and build on; `load` sits with `compare`, because one of its loads is a
//! recorded pressure channel (`record:FILE:CHANNEL`) conditioned and started at the shock's
//! arrival, which needs the record, conditioning and analysis floors below it.

pub mod bars;
pub mod load;
pub mod materials;
pub mod rods;
pub mod tube;
