//! Run time against error of the finite volumes on the seed's Sec 4.5.3 problem (a 3.5 MPa
//! step on the foam of Fig 4.1, 0.2 m, to t = 0.3543 ms), against its exact solution
//! ([`crate::physics::exact::foam_step`]): the L1 stress error over the bar (cell averages
//! of the exact profile, over p and the length) and the run's time, WAF (van Leer) and
//! Godunov, 25 to 800 cells: the work-precision figure of `verify`'s report (issue 27).
//!
//! The time is this machine's, best of three runs (one from 800 cells), so the figure is a
//! measurement, not a reference: it is drawn beside the cases, never checked as one. What it
//! shows (the test below checks it from the errors alone): both schemes converge, WAF at
//! about 0.7 over 25-800 cells (between the precursor's 2/3 and the shock's 1), Godunov at
//! about 0.5, and WAF is the more accurate at every size, even against Godunov on twice its
//! cells (four times the cell updates): so for the same time too, as long as a WAF update
//! costs less than four Godunov ones (here it costs less than one). The bundled campaign's
//! study (the comparison's plateau, peak and arrival against 3200 cells) is BENCHMARKS.md's
//! and `examples/work_precision.rs`'s: it takes minutes, too long for `verify`.

use super::foam_fv::fv_error_and_work;
use crate::physics::fv::{Limiter, Scheme};
use serde::Serialize;
use std::time::Instant;

/// What the figure shows, under it.
pub const CAPTION: &str = "The finite volumes on the seed's Sec 4.5.3 step (3.5 MPa on the foam of Fig 4.1, 0.2 m, t = 0.3543 ms): the L1 stress error against the exact solution over p, against the run's time on this machine (best of three; the HTML page's figure) and its cell updates (the table), 25 to 800 cells, one line a scheme; lower left is better. The times are a measurement, not a case. The comparison's own study, on the bundled campaign, is in BENCHMARKS.md.";

/// The cells of the study.
pub const CELLS: [usize; 6] = [25, 50, 100, 200, 400, 800];

/// One run: its cells, its time and its error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Point {
    pub cells: usize,
    /// The run's cell updates (cells times steps): the work, the same on any machine.
    pub cell_updates: u64,
    pub seconds: f64,
    /// L1 stress error over p and the length.
    pub l1_rel: f64,
}

/// One scheme's runs, fewest cells first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Line {
    pub scheme: &'static str,
    pub points: Vec<Point>,
}

/// The study: one line a scheme (WAF first). Runs one after another, on one core (the
/// times must not share the cores with each other).
pub fn study() -> Vec<Line> {
    [
        ("WAF (van Leer)", Scheme::Waf(Limiter::VanLeer)),
        ("Godunov", Scheme::Godunov),
    ]
    .into_iter()
    .map(|(name, scheme)| Line {
        scheme: name,
        points: CELLS
            .iter()
            .filter_map(|&n| {
                let mut best = f64::INFINITY;
                let mut run = None;
                for _ in 0..if n >= 800 { 1 } else { 3 } {
                    let c = Instant::now();
                    run = fv_error_and_work(n, scheme);
                    best = best.min(c.elapsed().as_secs_f64());
                }
                let (l1_rel, cell_updates) = run?;
                Some(Point {
                    cells: n,
                    cell_updates,
                    seconds: best,
                    l1_rel,
                })
            })
            .collect(),
    })
    .collect()
}

/// The study as a Markdown table: the work as cell updates, so the page is the same on every
/// machine (the times are in the HTML page's figure).
pub fn markdown(lines: &[Line]) -> String {
    let mut s = String::from(
        "| scheme | cells | cell updates | L1 stress error / p |\n|---|---|---|---|\n",
    );
    for l in lines {
        for p in &l.points {
            s.push_str(&format!(
                "| {} | {} | {} | {:.3e} |\n",
                l.scheme, p.cells, p.cell_updates, p.l1_rel
            ));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each line's error falls with the cells at an order within the schemes' bounds
    /// (measured from the exact solution, not from the solver's sums), and WAF beats Godunov
    /// at every size, even Godunov on twice the cells (four times the updates): so at equal
    /// time while a WAF update costs less than four Godunov ones (checked on the cells, as
    /// the times are this machine's).
    #[test]
    fn both_schemes_converge_and_waf_is_the_more_accurate() {
        let lines = study();
        assert_eq!(lines.len(), 2);
        for l in &lines {
            assert_eq!(l.points.len(), CELLS.len(), "{}", l.scheme);
            let (first, last) = (l.points[0], l.points[CELLS.len() - 1]);
            // 25 -> 800 cells is 5 doublings: Godunov 0.50, WAF 0.73 here; below 0.4 or
            // above a shock's 1 (with a margin) is a scheme gone wrong
            let order = (first.l1_rel / last.l1_rel).log2() / 5.0;
            assert!((0.4..1.1).contains(&order), "{}: order {order}", l.scheme);
            assert!(l.points.iter().all(|p| p.seconds > 0.0));
            // the work grows as cells squared (steps follow the cell size at a fixed CFL)
            let w = last.cell_updates as f64 / first.cell_updates as f64;
            assert!(
                (0.8 * 1024.0..1.25 * 1024.0).contains(&w),
                "{}: work x{w}",
                l.scheme
            );
        }
        assert!(lines[0].points[CELLS.len() - 1].l1_rel > 0.0);
        for (w, g) in lines[0].points.iter().zip(&lines[1].points[1..]) {
            assert!(
                w.l1_rel < g.l1_rel,
                "WAF at {} cells {} against Godunov at {} {}",
                w.cells,
                w.l1_rel,
                g.cells,
                g.l1_rel
            );
        }
    }
}
