//! The fewest cells for a stated tolerance (issue 27, item 6): successive refinement of a
//! finite-volume run, doubling the cells until its figures settle.
//!
//! Captured fronts converge at first order (BENCHMARKS.md, the work-precision study: the
//! peak and the arrival halve their error with each doubling), so the change of a figure
//! from N to 2N cells is an estimate of the error left at 2N (for an error C/N, the change is
//! C/2N, the error at 2N itself). The run at 2N is kept once every figure changed by less than
//! the tolerance; the estimate is that change.

use super::solver::{estimate, run_within, Solution};
use super::{FvError, Problem};
use crate::physics::work::{admit, Limits};

/// How a doubling went: its tolerance, the cells it stopped at, the estimate of the
/// figures' error there (their largest relative change over the last doubling), whether that
/// met the tolerance before the cells ran out, and each run's cells and change.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Doubling {
    pub tolerance_rel: f64,
    pub cells: usize,
    pub estimate_rel: f64,
    pub converged: bool,
    pub runs: Vec<DoublingRun>,
}

/// One run of a doubling: its cells and the figures' largest relative change from the run
/// before (none for the first).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DoublingRun {
    pub cells: usize,
    pub change_rel: Option<f64>,
}

impl Doubling {
    /// A line for a person: "cells auto to 1.00%: 400 cells, {figures} within 0.724% of the
    /// run at half as many (runs at 25, 50, ...)".
    pub fn describe(&self, figures: &str) -> String {
        let runs: Vec<String> = self.runs.iter().map(|r| r.cells.to_string()).collect();
        format!(
            "cells auto to {:.2}%: {} cells, {figures} within {:.3}% of the run at half as many{} (runs at {})",
            self.tolerance_rel * 100.0,
            self.cells,
            self.estimate_rel * 100.0,
            if self.converged {
                ""
            } else {
                ": NOT within the tolerance at the most cells auto takes"
            },
            runs.join(", ")
        )
    }
}

/// A refined finite-volume run: its solution and how its cells were found.
#[derive(Debug, Clone)]
pub struct Refined {
    pub solution: Solution,
    pub doubling: Doubling,
}

/// The figures a refined `model fv` run must settle (Pa, Pa s, s): the peak stress on the
/// distal face, its impulse, and its arrival (the first step at half the peak; none when
/// nothing arrives).
pub fn distal_figures(sol: &Solution) -> Vec<Option<f64>> {
    let peak = sol.transmitted_pa.iter().copied().fold(0.0, f64::max);
    let arrival = sol
        .t_s
        .iter()
        .zip(&sol.transmitted_pa)
        .find(|(_, s)| peak > 0.0 && **s >= 0.5 * peak)
        .map(|(t, _)| *t);
    vec![Some(peak), Some(sol.impulse.transmitted), arrival]
}

/// The largest relative change between two sets of figures: a figure zero in both, or
/// missing in both, has not changed; one that one run has and the other lacks has changed
/// entirely.
pub fn change(a: &[Option<f64>], b: &[Option<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .map(|pair| match (*pair.0, *pair.1) {
            (Some(x), Some(y)) => {
                let scale = x.abs().max(y.abs());
                if scale > 0.0 {
                    (x - y).abs() / scale
                } else {
                    0.0
                }
            }
            (None, None) => 0.0,
            _ => 1.0,
        })
        .fold(0.0, f64::max)
}

/// Successive refinement of anything run on a number of cells: `run` at `start` cells, then
/// at twice as many, until every figure of `figures` changes by at most `tol` (relative)
/// over a doubling, or the next doubling would pass `max_cells`. Returns the last run and
/// how the doubling went.
pub fn doubling<T, E>(
    start: usize,
    max_cells: usize,
    tol: f64,
    mut run: impl FnMut(usize) -> Result<T, E>,
    figures: impl Fn(&T) -> Vec<Option<f64>>,
) -> Result<(T, Doubling), E> {
    let mut n = start;
    let mut last = run(n)?;
    let mut fig = figures(&last);
    let mut runs = vec![DoublingRun {
        cells: n,
        change_rel: None,
    }];
    let (mut estimate, mut converged) = (f64::INFINITY, false);
    while n * 2 <= max_cells {
        n *= 2;
        let next = run(n)?;
        let f = figures(&next);
        estimate = change(&fig, &f);
        runs.push(DoublingRun {
            cells: n,
            change_rel: Some(estimate),
        });
        last = next;
        fig = f;
        if estimate <= tol {
            converged = true;
            break;
        }
    }
    Ok((
        last,
        Doubling {
            tolerance_rel: tol,
            cells: n,
            estimate_rel: estimate,
            converged,
            runs,
        },
    ))
}

/// [`doubling`] of the finite-volume run `p` from `p.cells` cells to at most `max_cells`,
/// within `limits` as a whole: the ladder to its last rung is estimated and admitted before
/// the first run (the sum of every rung's cell updates, the largest rung's memory), and each
/// run may spend only what the runs before it left (issue 49: `--cells auto:1e-9` was
/// estimated as its first 25-cell run, "~0 s", and ran 151 s).
pub fn refine(
    p: &Problem,
    tol: f64,
    max_cells: usize,
    limits: &Limits,
    figures: impl Fn(&Solution) -> Vec<Option<f64>>,
) -> Result<Refined, FvError> {
    let at = |n: usize| Problem {
        cells: n,
        ..p.clone()
    };
    let (updates, bytes) = ladder_estimate(p.cells, max_cells, |n| estimate(&at(n)));
    admit(
        &format!(
            "a refinement of the finite volumes from {} to at most {} cells (every rung)",
            p.cells,
            rungs(p.cells, max_cells).last().copied().unwrap_or(p.cells)
        ),
        updates,
        bytes,
        limits,
        "use a looser tolerance, a shorter window or fixed cells",
    )?;
    let mut spent = 0.0;
    let (solution, doubling) = doubling(
        p.cells,
        max_cells,
        tol,
        |n| {
            let left = Limits {
                max_cell_updates: limits.max_cell_updates - spent,
                ..*limits
            };
            let sol = run_within(&at(n), &left)?;
            spent += sol.stats.cell_updates as f64;
            Ok::<_, FvError>(sol)
        },
        figures,
    )?;
    Ok(Refined { solution, doubling })
}

/// `p` at the cells of the last rung a refinement from `p.cells` to `max` may run: the run
/// whose answer is the largest (what `model fv --json` and the Python package admit).
pub fn last_rung(p: &Problem, max: usize) -> Problem {
    Problem {
        cells: *rungs(p.cells, max).last().unwrap_or(&p.cells),
        ..p.clone()
    }
}

/// The cells of every rung [`doubling`] may run: `start`, twice as many, ... up to `max`.
pub fn rungs(start: usize, max: usize) -> Vec<usize> {
    let mut out = vec![start];
    let mut n = start;
    while n * 2 <= max {
        n *= 2;
        out.push(n);
    }
    out
}

/// The work of a whole ladder ([`rungs`]) from each rung's estimate (cell updates, bytes):
/// the sum of the updates and the largest rung's bytes (one run is held at a time, and the
/// last kept).
pub fn ladder_estimate(start: usize, max: usize, rung: impl Fn(usize) -> (f64, f64)) -> (f64, f64) {
    rungs(start, max)
        .into_iter()
        .map(rung)
        .fold((0.0, 0.0), |(u, b), (ur, br)| (u + ur, b.max(br)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::fv::{Distal, Drive, Foam, Limiter, Scheme};
    use crate::physics::load::Load;
    use crate::physics::material::FIG_4_1;

    /// A 1 MPa step on the Fig 4.1 foam (elastic: below sigma_p0 = 2.16 MPa) against a rigid
    /// wall: the wall's stress is 2 MPa once the wave has reflected (linear elasticity: the
    /// reflection at a fixed end doubles the stress), arriving at L / c. The refined run's
    /// figures meet the tolerance against these closed forms, at the cells it chose.
    #[test]
    fn the_refined_run_meets_its_tolerance_against_the_closed_form() {
        let rho = 351.0;
        let c = (FIG_4_1.e_pa / rho).sqrt();
        let length = 0.2;
        let p = Problem {
            foam: Foam::new(FIG_4_1, rho).unwrap(),
            length_m: length,
            cells: 25,
            cfl: 0.6,
            scheme: Scheme::Waf(Limiter::VanLeer),
            drive: Drive::Pressure(Load::Step { p: 1e6 }),
            distal: Distal::Fixed,
            initial_stress: 0.0,
            t_end: 1.5 * length / c,
            profile_times: vec![],
            xt_rows: 0,
        };
        let tol = 0.01;
        let r = refine(&p, tol, 3200, &Limits::default(), distal_figures).unwrap();
        let d = &r.doubling;
        assert!(d.converged, "{:?}", d.runs);
        assert!(d.cells > 25 && d.cells <= 3200);
        let f: Vec<f64> = distal_figures(&r.solution)
            .into_iter()
            .map(|x| x.unwrap())
            .collect();
        // the impulse at the wall: 2 MPa from L / c to t_end
        let impulse = 2e6 * (p.t_end - length / c);
        assert!(
            (f[1] / impulse - 1.0).abs() < tol,
            "impulse {} against {impulse} at {} cells",
            f[1],
            d.cells
        );
        assert!((f[2] / (length / c) - 1.0).abs() < tol, "arrival {}", f[2]);
        // the estimate is the last doubling's change, and the runs before it missed
        assert_eq!(d.runs.last().unwrap().change_rel, Some(d.estimate_rel));
        assert!(d.runs[1..d.runs.len() - 1]
            .iter()
            .all(|r| r.change_rel.is_some_and(|e| e > tol)));
    }
}
