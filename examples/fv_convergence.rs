//! Run time against L1 error on the seed's Sec 4.5.3 case (3.5 MPa step on the foam of
//! Fig 4.1, 0.2 m, t = 0.3543 ms), N = 25 ... 3200, WAF (Van Leer) and Godunov:
//! `cargo run --release --example fv_convergence` prints the table of BENCHMARKS.md.

use blastlab::physics::exact::foam_step::step_response;
use blastlab::physics::fv::{self, Distal, Drive, Foam, Limiter, Problem, Scheme};
use blastlab::physics::load::Load;
use blastlab::physics::material::FIG_4_1;
use std::time::Instant;

fn main() {
    let env = FIG_4_1;
    let t = 3.543e-4;
    let ex = step_response(&env, 351.0, 0.0, 3.5e6);
    println!("| N | scheme | steps | cell updates | run time (ms, best of 5) | L1 v (m/s) | L1 sigma (Pa) |");
    println!("|---|---|---|---|---|---|---|");
    for n in [25, 50, 100, 200, 400, 800, 1600, 3200] {
        for (name, scheme) in [
            ("WAF", Scheme::Waf(Limiter::VanLeer)),
            ("Godunov", Scheme::Godunov),
        ] {
            let p = Problem {
                foam: Foam::new(env, 351.0).expect("foam"),
                length_m: 0.2,
                cells: n,
                cfl: 0.6,
                scheme,
                drive: Drive::Pressure(Load::Step { p: 3.5e6 }),
                distal: Distal::Fixed,
                initial_stress: 0.0,
                t_end: t,
                profile_times: vec![],
                xt_rows: 0,
            };
            let mut best = f64::INFINITY;
            let mut sol = None;
            for _ in 0..5 {
                let c = Instant::now();
                let s = fv::run(&p).expect("run");
                best = best.min(c.elapsed().as_secs_f64());
                sol = Some(s);
            }
            let sol = sol.expect("ran");
            let dx = 0.2 / n as f64;
            let (mut ev, mut es) = (0.0, 0.0);
            for i in 0..n {
                let a = ex.average(i as f64 * dx, (i + 1) as f64 * dx, t);
                ev += (sol.final_state.v_m_s[i] - a.v).abs() * dx / 0.2;
                es += (sol.final_state.sigma_pa[i] - a.sigma).abs() * dx / 0.2;
            }
            println!(
                "| {n} | {name} | {} | {} | {:.3} | {ev:.4} | {es:.0} |",
                sol.stats.steps,
                sol.stats.cell_updates,
                best * 1e3
            );
        }
    }
}
