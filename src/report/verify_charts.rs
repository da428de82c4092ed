//! The figure of `verify`'s report: the work-precision study of the finite volumes against
//! the seed's Sec 4.5.3 exact solution ([`crate::verify::work_precision`]).

use crate::report::figure::{render, Axis, Chart, Series, Style};
use crate::verify::work_precision::Line;

/// Error against time, both logarithmic, one line a scheme (lower left is better).
pub fn work_precision(lines: &[Line]) -> String {
    let mut c = Chart::new(
        "Finite volumes on the seed's Sec 4.5.3 step: L1 stress error against run time",
        Axis::log("run time on this machine (s)"),
        Axis::log("L1 stress error against the exact solution, over p (-)"),
    );
    for (k, l) in lines.iter().enumerate() {
        let pts = l
            .points
            .iter()
            .filter(|p| p.seconds > 0.0 && p.l1_rel > 0.0)
            .map(|p| (p.seconds, p.l1_rel))
            .collect();
        c = c.with(Series::new(l.scheme, pts, Style::nth(k)));
    }
    render(&[c])
}
