//! Reports: SVG charts, the files of a reduced shot and of a campaign, written whole or not
//! at all through [`crate::io`].
//!
//! ```
//! use blastlab::report::figure::{render, Axis, Chart, Series, Style};
//! // one chart of one line, as every figure of a report is drawn: a standalone SVG
//! let line = Series::new("P1", vec![(0.0, 0.0), (1.0, 1.1), (5.0, 0.2)], Style::nth(0));
//! let svg = render(&[Chart::new("applied", Axis::linear("time (ms)"), Axis::linear("MPa"))
//!     .with(line)]);
//! assert!(svg.starts_with("<svg") && svg.contains("applied") && svg.trim_end().ends_with("</svg>"));
//! ```

/// Rows of the finite volumes' x-t maps in a report.
pub const XT_ROWS: usize = 80;

/// One line of a text (`writeln!` into a `String` cannot fail): the texts' one way of
/// writing (`shot_text`, `bar_text`, `calibration_text`, `model_text`, `tube_text`), seen by
/// the modules below.
macro_rules! say {
    ($out:expr, $($arg:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($out, $($arg)*);
    }};
}

pub mod bar_page;
pub mod bar_text;
pub mod calibration_text;
pub mod campaign;
pub mod campaign_text;
pub mod design_charts;
pub mod figure;
pub mod fsi_charts;
pub mod html;
pub mod model_text;
pub mod page;
pub mod png;
pub mod shot;
pub mod shot_text;
pub mod threat_text;
pub mod tube_text;
pub mod verify_charts;
