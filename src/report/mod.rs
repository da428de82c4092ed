//! Reports: SVG charts, the files of a reduced shot and of a campaign, written whole or not
//! at all through [`crate::io`].

/// Rows of the finite volumes' x-t maps in a report.
pub const XT_ROWS: usize = 80;

pub mod campaign;
pub mod design_charts;
pub mod figure;
pub mod html;
pub mod png;
pub mod shot;
pub mod verify_charts;
