//! `verify`'s group `foam-fv`: the finite volumes against the exact solution of Sec 4.5.3: the L1 error at the
//! seed's 200 cells and the observed order of WAF and Godunov.

use super::case::{case, Case, Tolerance};
use crate::physics::exact::foam_step::step_response;
use crate::physics::fv::{self, Distal, Drive, Foam, Limiter, Problem, Scheme};
use crate::physics::load::Load;
use crate::physics::material::FIG_4_1;

/// The L1 error of the stress of `cells` finite volumes on Sec 4.5.3's problem at its last
/// output time (3.543e-4 s), against cell averages of the exact solution, over p; and the
/// run's cell updates.
pub(super) fn fv_error_and_work(cells: usize, scheme: Scheme) -> Option<(f64, u64)> {
    let t = 3.543e-4;
    let p = Problem {
        foam: Foam::new(FIG_4_1, 351.0).ok()?,
        length_m: 0.2,
        cells,
        cfl: 0.6,
        scheme,
        drive: Drive::Pressure(Load::Step { p: 3.5e6 }),
        distal: Distal::Fixed,
        initial_stress: 0.0,
        t_end: t,
        profile_times: vec![],
        xt_rows: 0,
    };
    let sol = fv::run(&p).ok()?;
    let ex = step_response(&FIG_4_1, 351.0, 0.0, 3.5e6);
    let dx = 0.2 / cells as f64;
    let pr = &sol.final_state;
    let e: f64 = (0..cells)
        .map(|i| {
            (pr.sigma_pa[i] - ex.average(i as f64 * dx, (i + 1) as f64 * dx, t).sigma).abs() * dx
        })
        .sum();
    Some((e / 0.2 / 3.5e6, sol.stats.cell_updates))
}

/// [`fv_error_and_work`]'s error.
fn fv_error(cells: usize, scheme: Scheme) -> Option<f64> {
    fv_error_and_work(cells, scheme).map(|(e, _)| e)
}

/// The finite volumes against the exact solution of Sec 4.5.3: the error at the seed's 200
/// cells and the observed order of convergence of WAF and Godunov.
pub(super) fn foam_fv() -> Vec<Case> {
    let g = "foam-fv";
    let mut out = Vec::new();
    // a scheme of order q converges in L1 at q/(q+1) on a linear discontinuity (the elastic
    // precursor, Harten) and at 1 on a shock (the compaction front): the observed order of the
    // pair lies between
    for (name, scheme, q) in [
        ("WAF", Scheme::Waf(Limiter::VanLeer), 2.0),
        ("Godunov", Scheme::Godunov, 1.0),
    ] {
        let e: Vec<Option<f64>> = [100, 200, 400]
            .iter()
            .map(|&n| fv_error(n, scheme))
            .collect();
        if let [Some(e1), Some(e2), Some(e4)] = e[..] {
            if name == "WAF" {
                out.push(case(
                    g,
                    "WAF: L1 stress error at the seed's 200 cells, over p",
                    "Sec 4.5.3, Fig 4.14",
                    (0.0, e2),
                    "",
                    Tolerance::Abs(0.01),
                    "the seed's figure shows both fronts resolved in a few cells: within 1% of p in L1",
                ));
            }
            let order = 0.5 * ((e1 / e2).log2() + (e2 / e4).log2());
            let lo = q / (q + 1.0);
            out.push(case(
                g,
                format!("{name}: observed L1 order, 100-200-400 cells"),
                "Sec 4.5.3; Toro Ch. 13",
                (0.5 * (lo + 1.0), order),
                "",
                Tolerance::Abs(0.5 * (1.0 - lo) + 0.05),
                "between q/(q+1) (a linear discontinuity, the precursor) and 1 (a shock, the compaction front), 0.05 either side",
            ));
        }
    }
    out
}
