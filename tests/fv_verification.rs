//! The finite-volume model against exact solutions (seed Sec 4.5), conservation laws and
//! closed forms (Eq 5.4, rigid-mass impact, acoustic transmission), and under stress.

use blastlab::physics::exact::foam_step::{step_response, StepSolution, Uniform};
use blastlab::physics::fv::solver::{Profile, Solution};
use blastlab::physics::fv::{self, Distal, Drive, Foam, Limiter, Problem, Scheme};
use blastlab::physics::load::Load;
use blastlab::physics::material::Envelope;

fn fig41() -> Envelope {
    blastlab::physics::material::FIG_4_1
}

fn cement(e_pa: f64, a: f64, alpha: f64, eps_p0: f64) -> Envelope {
    Envelope {
        e_pa,
        a,
        alpha,
        eps_p0,
    }
}

fn problem(env: Envelope, rho: f64, length: f64, cells: usize, load: Load, t_end: f64) -> Problem {
    Problem {
        foam: Foam::new(env, rho).unwrap(),
        length_m: length,
        cells,
        cfl: 0.6,
        scheme: Scheme::Waf(Limiter::VanLeer),
        drive: Drive::Pressure(load),
        distal: Distal::Fixed,
        initial_stress: 0.0,
        t_end,
        profile_times: vec![],
        xt_rows: 0,
    }
}

/// Run and check what every run must hold: the impulse budget to round-off, finite states
/// inside the model, the energy budget not creating energy.
fn run(p: &Problem) -> Solution {
    let sol = fv::run(p).unwrap();
    let i = sol.impulse;
    let scale = i.applied.abs() + i.transmitted.abs() + i.momentum_in_bar.abs() + 1e-300;
    assert!(
        ((i.applied - i.transmitted - i.momentum_in_bar) / scale).abs() < 1e-12,
        "impulse budget {i:?}"
    );
    for pr in sol.profiles.iter().chain([&sol.final_state]) {
        for k in 0..pr.eps.len() {
            assert!(
                pr.eps[k] < 1.0 && pr.eps[k].is_finite(),
                "eps {}",
                pr.eps[k]
            );
            assert!(pr.v_m_s[k].is_finite() && pr.sigma_pa[k].is_finite());
        }
    }
    assert!(sol.transmitted_pa.iter().all(|s| s.is_finite()));
    let e = sol.energy;
    let total = e.work.abs() + e.initial_elastic;
    assert!(e.dissipated >= -1e-3 * total, "energy created: {e:?}");
    sol
}

/// L1 errors of v and sigma per unit length against cell averages of an exact solution.
fn l1(pr: &Profile, exact: impl Fn(f64, f64) -> Uniform, dx: f64) -> (f64, f64) {
    let (mut ev, mut es) = (0.0, 0.0);
    for i in 0..pr.v_m_s.len() {
        let a = exact(i as f64 * dx, (i + 1) as f64 * dx);
        ev += (pr.v_m_s[i] - a.v).abs() * dx;
        es += (pr.sigma_pa[i] - a.sigma).abs() * dx;
    }
    let len = dx * pr.v_m_s.len() as f64;
    (ev / len, es / len)
}

fn step_l1(pr: &Profile, ex: &StepSolution, dx: f64) -> (f64, f64) {
    l1(pr, |a, b| ex.average(a, b, pr.t_s), dx)
}

/// Cells strictly between 10% and 90% of a jump from `behind` to `ahead`, in (x_a, x_b).
fn width(vals: &[f64], x: &[f64], x_a: f64, x_b: f64, behind: f64, ahead: f64) -> usize {
    vals.iter()
        .zip(x)
        .filter(|(_, &xx)| xx > x_a && xx < x_b)
        .filter(|(&v, _)| {
            let f = (v - ahead) / (behind - ahead);
            f > 0.1 && f < 0.9
        })
        .count()
}

fn max(v: &[f64]) -> f64 {
    v.iter().cloned().fold(f64::MIN, f64::max)
}

const SEED_TIMES: [f64; 3] = [1.173e-4, 2.358e-4, 3.543e-4];

// The L1 bounds below, 1% of the sum of the jumps per unit length at N = 200, are what
// smearing every jump over about two cells costs; the seed's runs (3 cells for the front, 6 for the linear
// wave) are at that level. Godunov's smearing exceeds them (checked in `waf_beats_godunov`).

#[test]
fn sec_4_5_1_one_linear_wave() {
    let env = fig41();
    let mut p = problem(env, 351.0, 0.2, 200, Load::Step { p: 2e6 }, SEED_TIMES[2]);
    p.profile_times = SEED_TIMES.to_vec();
    let sol = run(&p);
    let ex = step_response(&env, 351.0, 0.0, 2e6);
    let v1 = ex.waves[0].behind.v;
    assert!((v1 - 11.253).abs() < 5e-4);
    for pr in &sol.profiles {
        let (ev, es) = step_l1(pr, &ex, 1e-3);
        assert!(
            ev < 0.01 * v1 && es < 0.01 * 2e6,
            "t {}: L1 {ev} {es}",
            pr.t_s
        );
        let w = width(&pr.sigma_pa, &sol.x_m, 0.0, 0.2, 2e6, 0.0);
        assert!(w <= 6, "linear wave over {w} cells at t {}", pr.t_s);
        assert!(max(&pr.sigma_pa) < 1.02 * 2e6 && max(&pr.v_m_s) < 1.02 * v1);
    }
}

#[test]
fn sec_4_5_2_one_compaction_front() {
    let env = fig41();
    let times = [4e-4, 8e-4, 12e-4];
    let sp0 = env.sigma_p0();
    let mut p = problem(env, 351.0, 0.2, 200, Load::Step { p: 5e6 }, 12e-4);
    p.initial_stress = sp0;
    p.profile_times = times.to_vec();
    let sol = run(&p);
    let ex = step_response(&env, 351.0, sp0, 5e6);
    assert_eq!(ex.waves.len(), 1);
    let (s, v1) = (ex.waves[0].speed, ex.waves[0].behind.v);
    for pr in &sol.profiles {
        let (ev, es) = step_l1(pr, &ex, 1e-3);
        assert!(
            ev < 0.01 * v1 && es < 0.01 * (5e6 - sp0),
            "t {}: L1 {ev} {es}",
            pr.t_s
        );
        let w = width(&pr.sigma_pa, &sol.x_m, 0.0, 0.2, 5e6, sp0);
        assert!(w <= 3, "front over {w} cells at t {}", pr.t_s);
        // where is it: the compacted length against s t
        let xf: f64 = pr.eps.iter().map(|e| (e - env.eps_p0) * 1e-3).sum::<f64>()
            / (ex.waves[0].behind.eps - env.eps_p0);
        assert!(
            (xf - s * pr.t_s).abs() < 1e-3,
            "front at {xf} vs {}",
            s * pr.t_s
        );
        assert!(max(&pr.sigma_pa) < sp0 + 1.02 * (5e6 - sp0) && max(&pr.v_m_s) < 1.02 * v1);
    }
}

#[test]
fn sec_4_5_3_linear_wave_and_compaction_front() {
    let env = fig41();
    let mut p = problem(env, 351.0, 0.2, 200, Load::Step { p: 3.5e6 }, SEED_TIMES[2]);
    p.profile_times = SEED_TIMES.to_vec();
    let sol = run(&p);
    let ex = step_response(&env, 351.0, 0.0, 3.5e6);
    let v2 = ex.waves[1].behind.v;
    for pr in &sol.profiles {
        let (ev, es) = step_l1(pr, &ex, 1e-3);
        assert!(
            ev < 0.01 * v2 && es < 0.01 * 3.5e6,
            "t {}: L1 {ev} {es}",
            pr.t_s
        );
        let x_lin = ex.waves[0].speed * pr.t_s;
        let x_front = ex.waves[1].speed * pr.t_s;
        let mid = 0.5 * (x_lin + x_front);
        let sp0 = env.sigma_p0();
        let wf = width(&pr.sigma_pa, &sol.x_m, 0.0, mid, 3.5e6, sp0);
        let wl = width(&pr.sigma_pa, &sol.x_m, mid, 0.2, sp0, 0.0);
        assert!(
            wf <= 3 && wl <= 6,
            "front {wf}, linear {wl} cells at t {}",
            pr.t_s
        );
        assert!(max(&pr.sigma_pa) < 1.02 * 3.5e6 && max(&pr.v_m_s) < 1.02 * v2);
        // the precursor plateau
        let k = sol.x_m.iter().position(|&x| x > mid).unwrap();
        assert!((pr.sigma_pa[k] / sp0 - 1.0).abs() < 0.01 && (pr.v_m_s[k] - 12.15).abs() < 0.1);
    }
}

/// Sec 4.5.4: 3.5 MPa, then a third of it. The seed's "duration 10.91 ms" cannot be meant:
/// it ends after the output time (0.3554 ms), and any duration below 0.264 ms lets the
/// unloading wave overtake the compaction front before then, which the three-state exact
/// solution of its Fig 4.16 excludes. We unload at 0.29 ms: the unloading wave is 13 cells
/// behind the front at 0.3554 ms.
#[test]
fn sec_4_5_4_unloading_wave() {
    let env = fig41();
    let (tu, p1, p2, t) = (2.9e-4, 3.5e6, 3.5e6 / 3.0, 3.554e-4);
    let load = Load::Steps {
        t: vec![0.0, tu],
        p: vec![p1, p2],
    };
    let mut p = problem(env, 351.0, 0.2, 200, load, t);
    p.profile_times = vec![t];
    let sol = run(&p);
    let ex = step_response(&env, 351.0, 0.0, p1);
    let s2 = ex.waves[1].behind;
    let a_e = ex.waves[0].speed;
    let z = 351.0 * a_e;
    let s3 = Uniform {
        v: s2.v - (p1 - p2) / z,
        sigma: p2,
        eps: s2.eps - (p1 - p2) / env.e_pa,
    };
    // the seed's state (3): 28.48 m/s, 0.225
    assert!(
        (s3.v - 28.48).abs() < 0.02 && (s3.eps - 0.225).abs() < 5e-4,
        "{s3:?}"
    );
    let x_u = a_e * (t - tu);
    assert!(x_u < ex.waves[1].speed * t);
    let exact = |a: f64, b: f64| {
        let m = ex.average(a, b, t);
        // the unloading wave: state 3 on [0, x_u]
        let f = ((x_u - a) / (b - a)).clamp(0.0, 1.0);
        Uniform {
            v: (1.0 - f) * m.v + f * s3.v,
            sigma: (1.0 - f) * m.sigma + f * s3.sigma,
            eps: (1.0 - f) * m.eps + f * s3.eps,
        }
    };
    let pr = &sol.profiles[0];
    let (ev, es) = l1(pr, exact, 1e-3);
    // 1% of the sum of the jumps (three waves here)
    let (jv, js) = (s2.v + (s2.v - s3.v), p1 + (p1 - p2));
    assert!(ev < 0.01 * jv && es < 0.01 * js, "L1 {ev} {es}");
    // unloaded material keeps its compaction: permanent strain eps2 - sigma2/E behind
    let k = sol.x_m.iter().position(|&x| x > 0.5 * x_u).unwrap();
    assert!(
        (pr.sigma_pa[k] / p2 - 1.0).abs() < 0.01,
        "{}",
        pr.sigma_pa[k]
    );
    assert!((pr.v_m_s[k] - s3.v).abs() < 0.1, "{}", pr.v_m_s[k]);
    assert!((sol.permanent_strain[k] - (s2.eps - p1 / env.e_pa)).abs() < 2e-3);
}

#[test]
fn waf_beats_godunov_and_shocked_errors_fall_with_cells() {
    let env = fig41();
    let t = SEED_TIMES[2];
    let ex = step_response(&env, 351.0, 0.0, 3.5e6);
    let mut last = [f64::INFINITY; 2];
    let mut errs = Vec::new();
    for scheme in [Scheme::Waf(Limiter::VanLeer), Scheme::Godunov] {
        let mut row = Vec::new();
        for n in [100, 200, 400, 800] {
            let mut p = problem(env, 351.0, 0.2, n, Load::Step { p: 3.5e6 }, t);
            p.scheme = scheme;
            p.profile_times = vec![t];
            let sol = run(&p);
            let (ev, es) = step_l1(&sol.profiles[0], &ex, 0.2 / n as f64);
            row.push((ev, es));
        }
        for w in row.windows(2) {
            assert!(
                w[1].0 < 0.8 * w[0].0 && w[1].1 < 0.8 * w[0].1,
                "{scheme:?}: {row:?}"
            );
        }
        last = [row[1].0, row[1].1];
        errs.push(row);
    }
    // at N = 200 Godunov misses the 1% bound WAF meets
    assert!(last[1] > 0.01 * 3.5e6 || last[0] > 0.01 * 41.6, "{errs:?}");
    for k in 0..4 {
        assert!(errs[0][k].1 < 0.7 * errs[1][k].1, "{errs:?}");
    }
}

/// A smooth pulse below sigma_p0: the linear wave equation, sigma(X, t) = p(t - X / a_E).
fn smooth_order(scheme: Scheme) -> Vec<f64> {
    let env = fig41();
    let (pk, tp) = (1.0e6, 1.0e-4);
    let pulse = move |t: f64| {
        if t > 0.0 && t < tp {
            pk * (std::f64::consts::PI * t / tp).sin().powi(2)
        } else {
            0.0
        }
    };
    let ts: Vec<f64> = (0..=100_000).map(|k| tp * k as f64 / 100_000.0).collect();
    let ps: Vec<f64> = ts.iter().map(|&t| pulse(t)).collect();
    let load = Load::sampled(ts, ps);
    let a_e = (env.e_pa / 351.0).sqrt();
    let z = 351.0 * a_e;
    let t = 3.0e-4;
    let mut errs = Vec::new();
    for n in [50, 100, 200, 400, 800] {
        let mut p = problem(env, 351.0, 0.2, n, load.clone(), t);
        p.scheme = scheme;
        p.profile_times = vec![t];
        let sol = run(&p);
        let dx = 0.2 / n as f64;
        let (_, es) = l1(
            &sol.profiles[0],
            |a, b| {
                let s = blastlab::numerics::quadrature::integrate(|x| pulse(t - x / a_e), a, b, 4)
                    / (b - a);
                Uniform {
                    v: s / z,
                    sigma: s,
                    eps: s / env.e_pa,
                }
            },
            dx,
        );
        errs.push(es);
    }
    errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn observed_order_on_a_smooth_pulse() {
    let waf = smooth_order(Scheme::Waf(Limiter::VanLeer));
    let god = smooth_order(Scheme::Godunov);
    eprintln!("orders WAF {waf:?} Godunov {god:?}");
    // the finest pairs: second order for WAF (Van Leer clips little at the smooth peak),
    // first for Godunov
    assert!(waf[2] > 1.7 && waf[3] > 1.7 && waf[3] < 2.3, "WAF {waf:?}");
    assert!(god[3] > 0.85 && god[3] < 1.15, "Godunov {god:?}");
}

#[test]
fn compaction_energy_is_the_chord_area_swept() {
    // Sec 4.5.2 at N = 400: work by the load = kinetic + area under the shock chord
    // (Eq 3.41) times the compacted length, within 1%
    let env = fig41();
    let sp0 = env.sigma_p0();
    let t = 8e-4;
    let mut p = problem(env, 351.0, 0.2, 400, Load::Step { p: 5e6 }, t);
    p.initial_stress = sp0;
    let sol = run(&p);
    let ex = step_response(&env, 351.0, sp0, 5e6);
    let w = ex.waves[0];
    let dx = 0.2 / 400.0;
    let de = w.behind.eps - env.eps_p0;
    let xf: f64 = sol
        .final_state
        .eps
        .iter()
        .map(|e| (e - env.eps_p0) * dx)
        .sum::<f64>()
        / de;
    let chord = 0.5 * (5e6 + sp0) * de * xf;
    let e = sol.energy;
    assert!(
        ((e.kinetic + chord) / e.work - 1.0).abs() < 0.01,
        "{e:?} chord {chord}"
    );
    // and the work against the exact p v1 t
    assert!(
        (e.work / (5e6 * w.behind.v * t) - 1.0).abs() < 0.01,
        "{e:?}"
    );
    // the dissipated part is the chord area less the elastic energy gained
    let elastic_gain = e.elastic - e.initial_elastic;
    assert!(
        ((e.dissipated + elastic_gain) / chord - 1.0).abs() < 0.02,
        "{e:?}"
    );
}

/// The plateau transmitted through a long specimen (L > L_cr), between the arrival of the
/// precursor and that of anything after it, against Eq 5.4 solved exactly (Sec 5.6.1).
fn plateau(env: Envelope, rho: f64) -> (f64, f64) {
    let load = Load::Triangle { p0: 3e6, t0: 3e-3 };
    let length = 0.3;
    let mut p = problem(env, rho, length, 300, load, 2.5e-3);
    p.cfl = 0.6;
    let sol = run(&p);
    let a_e = (env.e_pa / rho).sqrt();
    let arrival = length / a_e;
    // the reflected wave returns after compacting; the window: a quarter of the transit
    // after arrival to well before the main front could arrive
    let (a, b) = (arrival * 1.25, arrival * 1.75);
    let win: Vec<f64> = sol
        .t_s
        .iter()
        .zip(&sol.transmitted_pa)
        .filter(|(&t, _)| t > a && t < b)
        .map(|(_, &s)| s)
        .collect();
    assert!(win.len() > 20);
    let mean = win.iter().sum::<f64>() / win.len() as f64;
    let spread = win.iter().map(|s| (s - mean).abs()).fold(0.0, f64::max);
    (mean, spread)
}

#[test]
fn transmitted_plateau_is_the_reflected_precursor_of_eq_5_4() {
    for (env, rho) in [
        (cement(24e6, 1.0 / 350.0, 2.9, 0.016), 384.0),
        (cement(35e6, 1.0 / 250.0, 2.8, 0.018), 480.0),
    ] {
        let exact = blastlab::physics::exact::wall_reflection::reflected_precursor(&env);
        let (mean, spread) = plateau(env, rho);
        assert!((mean / exact - 1.0).abs() < 0.01, "{mean} vs {exact}");
        assert!(spread < 0.01 * exact, "not flat: {spread}");
        // and it is the exact root, not the tangent approximation of Eq 5.6
        let tangent = blastlab::physics::exact::wall_reflection::reflected_precursor_tangent(&env);
        assert!(
            (mean - exact).abs() < 0.2 * (mean - tangent).abs(),
            "{mean}"
        );
    }
}

#[test]
fn rigid_mass_on_the_elastic_foam_decays_exponentially() {
    // a rigid mass m at V on a linear bar: sigma(t) = Z V exp(-Z t / m) until the first
    // reflection returns (2 L / a_E)
    let env = fig41();
    let f = Foam::new(env, 351.0).unwrap();
    let (m, v0) = (10.0, 5.0);
    let mut p = problem(env, 351.0, 0.2, 400, Load::Step { p: 0.0 }, 6e-4);
    p.drive = Drive::Impactor {
        mass_per_area: m,
        speed: v0,
    };
    let sol = run(&p);
    assert!(f.z * v0 < env.sigma_p0());
    let mut worst: f64 = 0.0;
    for (&t, &s) in sol.t_s.iter().zip(&sol.face_pa) {
        let exact = f.z * v0 * (-f.z * t / m).exp();
        worst = worst.max((s - exact).abs());
    }
    assert!(worst < 0.005 * f.z * v0, "worst {worst}");
    // momentum and energy of the impactor against what it passed on
    let imp = sol.impactor.unwrap();
    assert!((m * (v0 - imp.speed_m_s) - sol.impulse.applied).abs() < 1e-12 * m * v0);
    let ke0 = 0.5 * m * v0 * v0;
    assert!(((ke0 - imp.kinetic_j_m2) - sol.energy.work).abs() < 1e-12 * ke0);
}

#[test]
fn free_and_elastic_ends_reflect_and_transmit_as_acoustics_says() {
    let env = fig41();
    let f = Foam::new(env, 351.0).unwrap();
    let (pa, l) = (1e6, 0.2);
    let transit = l / f.a_e;
    // free end: behind the reflected wave sigma = 0, v = 2 p / Z
    let mut p = problem(env, 351.0, l, 400, Load::Step { p: pa }, 1.5 * transit);
    p.distal = Distal::Free;
    let sol = run(&p);
    let fs = &sol.final_state;
    let k = sol.x_m.iter().position(|&x| x > 0.8 * l).unwrap();
    assert!(fs.sigma_pa[k].abs() < 0.005 * pa, "{}", fs.sigma_pa[k]);
    assert!(
        (fs.v_m_s[k] / (2.0 * pa / f.z) - 1.0).abs() < 0.005,
        "{}",
        fs.v_m_s[k]
    );
    assert!(sol.transmitted_pa.iter().all(|&s| s == 0.0));
    // elastic substrate (the aluminium rod): transmitted 2 Zs / (Zs + Z) p
    for (rho, c) in [(2700.0, 5100.0), (351.0, f.a_e), (100.0, 100.0)] {
        let zs = rho * c;
        let mut p = problem(env, 351.0, l, 400, Load::Step { p: pa }, 1.8 * transit);
        p.distal = Distal::Elastic { rho, c };
        let sol = run(&p);
        let want = 2.0 * zs / (zs + f.z) * pa;
        let late: Vec<f64> = sol
            .t_s
            .iter()
            .zip(&sol.transmitted_pa)
            .filter(|(&t, _)| t > 1.2 * transit)
            .map(|(_, &s)| s)
            .collect();
        let mean = late.iter().sum::<f64>() / late.len() as f64;
        assert!(
            (mean / want - 1.0).abs() < 0.002,
            "Zs {zs}: {mean} vs {want}"
        );
        // the energy passed on: sigma v = sigma^2 / Zs over the time since arrival
        let e_out = want * want / zs * (1.8 - 1.0) * transit;
        assert!(
            (sol.energy.transmitted / e_out - 1.0).abs() < 0.02,
            "{:?}",
            sol.energy
        );
    }
    // the rigid wall doubles it
    let sol = run(&problem(
        env,
        351.0,
        l,
        400,
        Load::Step { p: pa },
        1.8 * transit,
    ));
    let last = *sol.transmitted_pa.last().unwrap();
    assert!((last / (2.0 * pa) - 1.0).abs() < 0.002, "{last}");
}

fn invariants_hold(env: Envelope, rho: f64, p: &mut Problem) -> Solution {
    p.foam = Foam::new(env, rho).unwrap();
    let sol = run(p);
    assert!(sol.final_state.eps.iter().all(|&e| e < 1.0));
    sol
}

#[test]
fn stress_cfl_load_levels_and_envelope_shapes() {
    let env = fig41();
    // CFL up to 0.95 on the seed's case: still within the seed's resolution
    for cfl in [0.3, 0.8, 0.95] {
        let mut p = problem(env, 351.0, 0.2, 200, Load::Step { p: 3.5e6 }, SEED_TIMES[2]);
        p.cfl = cfl;
        let sol = run(&p);
        let fs = &sol.final_state;
        assert!(
            max(&fs.sigma_pa) < 1.02 * 3.5e6,
            "cfl {cfl}: {}",
            max(&fs.sigma_pa)
        );
        let ex = step_response(&env, 351.0, 0.0, 3.5e6);
        let (ev, es) = step_l1(fs, &ex, 1e-3);
        assert!(
            ev < 0.015 * 41.6 && es < 0.015 * 3.5e6,
            "cfl {cfl}: {ev} {es}"
        );
    }
    // load / sigma_p0 from 0.5 to 200, alpha 1 to 6, A 1e-4 to 0.1, until the first wave
    // nears the wall or the slowest has crossed 90% of the bar (reflections in nearly
    // locking foams, A = 1e-4 with alpha = 1, are water-hammer impacts of compacted
    // material: stresses of rho c v with c growing without bound toward densification, and
    // steps shrinking with it; reflections are stressed below on the seed's foam)
    for alpha in [1.0, 3.0, 6.0] {
        for a in [1e-4, 1e-2, 0.1] {
            for ratio in [0.5, 2.0, 20.0, 200.0] {
                if alpha == 1.0 && a == 1e-4 && ratio > 2.0 {
                    // a nearly locking foam (flat to eps = 0.996, then vertical) at 20 and
                    // 200 sigma_p0: 1 - eps of 2e-4 and 2e-5 behind the front, where the
                    // envelope's wave speed exceeds 1e5 m/s and the explicit step follows
                    // it down; these runs need more than 1e10 cell updates (refused, see
                    // MAX_CELL_UPDATES) and are left out here
                    continue;
                }
                let e = Envelope { alpha, a, ..env };
                let load = ratio * e.sigma_p0();
                let slowest = step_response(&e, 351.0, 0.0, load)
                    .waves
                    .last()
                    .unwrap()
                    .speed;
                let a_e = (e.e_pa / 351.0).sqrt();
                let t_end = (0.9 * 0.05 / slowest).min(0.95 * 0.05 / a_e);
                let mut p = problem(e, 351.0, 0.05, 100, Load::Step { p: load }, t_end);
                let sol = invariants_hold(e, 351.0, &mut p);
                // the loaded end sits on the envelope at the load (or the elastic line)
                let want = e.strain(load);
                let got = sol.final_state.eps[0];
                assert!(
                    (got - want).abs() < 0.01 * want.max(1e-3),
                    "alpha {alpha} A {a} load {ratio}: eps {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn stress_densification_reflections_cycles_and_fast_impact() {
    let env = fig41();
    // the load that drives the strain to 0.999 (84 GPa: the front runs at 15 km/s, faster
    // than the precursor); up to the wall, where reflections drive it closer still and the
    // stiffening envelope shrinks the step by orders of magnitude
    let p_dense = env.stress(0.999);
    let mut p = problem(env, 351.0, 0.05, 100, Load::Step { p: p_dense }, 2e-6);
    let sol = invariants_hold(env, 351.0, &mut p);
    let fs = &sol.final_state;
    assert!((fs.eps[0] - 0.999).abs() < 2e-4, "{}", fs.eps[0]);
    // the compacted foam moves with the exact particle velocity, the foam ahead is at rest
    // (the stress behind the front rings: in a foam this close to locking a strain error of
    // 1e-5 is a stress error of the order of the load)
    let v1 = step_response(&env, 351.0, 0.0, p_dense).waves[0].behind.v;
    assert!(
        (fs.v_m_s[0] / v1 - 1.0).abs() < 0.02,
        "{} vs {v1}",
        fs.v_m_s[0]
    );
    assert!(fs.v_m_s[99].abs() < 1e-3 * v1, "{}", fs.v_m_s[99]);

    // hundreds of reflections in a short bar. Below sigma_p0 the bar rings elastically
    // (exactly: between 0 and 2p for ever; the scheme may only damp it) about the mean p
    let l = 0.01;
    let t = 300.0 * l / (env.e_pa / 351.0).sqrt();
    let pa = 1e6;
    let mut p = problem(env, 351.0, l, 50, Load::Step { p: pa }, t);
    let sol = invariants_hold(env, 351.0, &mut p);
    assert!(sol
        .final_state
        .sigma_pa
        .iter()
        .all(|&s| s > -0.02 * pa && s < 2.02 * pa));
    let n = sol.transmitted_pa.len();
    let tail = &sol.transmitted_pa[n - n / 10..];
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    assert!((mean / pa - 1.0).abs() < 0.02, "{mean}");
    // above it the whole bar compacts at least to the envelope at p, and rings on
    // elastically (along its unloading lines) about the mean p
    let pa = 3.5e6;
    let mut p = problem(env, 351.0, l, 50, Load::Step { p: pa }, t);
    let sol = invariants_hold(env, 351.0, &mut p);
    let e_p = env.strain(pa);
    for k in 0..50 {
        let s = sol.final_state.sigma_pa[k];
        assert!(s > 0.0 && s < 2.0 * pa, "{s}");
        // at least the compaction of the load (reflections compact some cells further)
        assert!(sol.permanent_strain[k] > e_p - pa / env.e_pa - 0.01);
    }
    let n = sol.transmitted_pa.len();
    let tail = &sol.transmitted_pa[n - n / 10..];
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    assert!((mean / pa - 1.0).abs() < 0.01, "{mean}");

    // load, unload, reload: the critical point only advances
    let load = Load::Steps {
        t: vec![0.0, 1e-4, 2e-4, 3e-4, 4e-4],
        p: vec![3.5e6, 1e6, 5e6, 0.5e6, 6e6],
    };
    let mut p = problem(env, 351.0, 0.1, 200, load, 6e-4);
    let sol = invariants_hold(env, 351.0, &mut p);
    let pe = sol.permanent_strain[0];
    let e6 = env.strain(6e6);
    assert!((pe - (e6 - 6e6 / env.e_pa)).abs() < 0.01, "{pe}");

    // an impactor far faster than the precursor: 1000 m/s against a_E = 506 m/s
    let mut p = problem(env, 351.0, 0.1, 200, Load::Step { p: 0.0 }, 3e-4);
    p.drive = Drive::Impactor {
        mass_per_area: 5.0,
        speed: 1000.0,
    };
    let sol = invariants_hold(env, 351.0, &mut p);
    let imp = sol.impactor.unwrap();
    assert!(imp.speed_m_s < 1000.0);
    assert!((5.0 * (1000.0 - imp.speed_m_s) - sol.impulse.applied).abs() < 1e-9 * 5000.0);
    let ke0 = 0.5 * 5.0 * 1e6;
    assert!(((ke0 - imp.kinetic_j_m2) - sol.energy.work).abs() < 1e-12 * ke0);
}

#[test]
fn requests_outside_the_model_are_refused() {
    let env = fig41();
    let base = problem(env, 351.0, 0.2, 200, Load::Step { p: 1e6 }, 1e-4);
    type Edit = Box<dyn Fn(&mut Problem)>;
    let cases: Vec<(Edit, &str)> = vec![
        (Box::new(|p| p.cells = 1), "cells"),
        (Box::new(|p| p.cfl = 1.5), "CFL"),
        (Box::new(|p| p.length_m = -1.0), "length"),
        (Box::new(|p| p.t_end = 0.0), "end time"),
        (Box::new(|p| p.profile_times = vec![1.0]), "profile time"),
        (
            Box::new(|p| {
                p.distal = Distal::Free;
                p.initial_stress = 1e6
            }),
            "free end",
        ),
        (
            Box::new(|p| {
                p.drive = Drive::Impactor {
                    mass_per_area: -1.0,
                    speed: 10.0,
                }
            }),
            "impactor",
        ),
        (
            Box::new(|p| {
                p.cells = 100_000;
                p.t_end = 1.0
            }),
            "cell updates",
        ),
    ];
    for (edit, word) in cases {
        let mut p = base.clone();
        edit(&mut p);
        let err = fv::run(&p).unwrap_err().to_string();
        assert!(err.contains(word), "{word}: {err}");
    }
    let bad = Envelope { a: 0.0, ..env };
    assert!(Foam::new(bad, 351.0)
        .unwrap_err()
        .to_string()
        .contains("A > 0"));
    assert!(Foam::new(env, 0.0).is_err());
}
