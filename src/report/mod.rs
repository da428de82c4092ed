//! Reports: SVG charts, the files of a reduced shot and of a campaign, written whole or not
//! at all through [`crate::io`].

pub mod campaign;
pub mod design_charts;
pub mod figure;
pub mod html;
pub mod png;
pub mod shot;
