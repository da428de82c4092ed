//! The solvers' stability suite (issue 14): property tests over random materials, loads and
//! settings. What must hold on every run, whatever the inputs the checks admit:
//!
//! - the foam bar (seed Ch. 4): finite states, strain below 1 (the envelope's asymptote,
//!   Eq 4.1), the impulse budget (applied = transmitted + momentum in the bar) to round-off,
//!   no energy created (the dissipated share, work minus what the bar and the substrate
//!   hold, not negative beyond the scheme's 0.1%);
//! - the gas tube between walls (seed Ch. 3): density and pressure positive in every cell,
//!   each Lagrangian cell's mass exactly its own, the total energy conserved to round-off
//!   (the walls do no work), the cells still tiling the tube;
//! - the exact gas Riemann solver (Toro): the star state satisfies both wave relations.
//!
//! Each failing case proptest finds is kept in `proptest-regressions/` and rerun first.

use blastlab::physics::exact::gas_riemann::{star, Prim};
use blastlab::physics::fv::{self, Distal, Drive, Foam, Problem, Scheme};
use blastlab::physics::gas::lagrangian::{
    run as run_tube, Area, Column, LeftEnd, Tube, TubeProblem, TubeScheme,
};
use blastlab::physics::load::Load;
use blastlab::physics::material::Envelope;
use proptest::prelude::*;

fn envelope() -> impl Strategy<Value = (Envelope, f64)> {
    (
        1e7f64..5e8,    // E (Pa)
        0.002f64..0.05, // A
        1.2f64..3.2,    // alpha
        0.005f64..0.04, // eps_p0
        100f64..1000.0, // rho0 (kg/m3)
    )
        .prop_map(|(e_pa, a, alpha, eps_p0, rho)| {
            (
                Envelope {
                    e_pa,
                    a,
                    alpha,
                    eps_p0,
                },
                rho,
            )
        })
}

fn load() -> impl Strategy<Value = Load> {
    prop_oneof![
        (1e5f64..2e7).prop_map(|p| Load::Step { p }),
        (1e5f64..2e7, 1e-5f64..2e-3).prop_map(|(p0, t0)| Load::Triangle { p0, t0 }),
        (1e5f64..2e7, 1e-4f64..5e-3, 0.0f64..3.0).prop_map(|(p, td, b)| Load::Friedlander {
            p,
            td,
            b
        }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_foam_bar_stays_in_its_model_and_keeps_its_budgets(
        (env, rho) in envelope(),
        length in 0.02f64..0.4,
        cells in 10usize..150,
        cfl in 0.2f64..1.0,
        godunov in any::<bool>(),
        load in load(),
        distal in 0usize..3,
        t_frac in 0.2f64..3.0,
        tension in prop::option::of(0.02f64..1.0),
    ) {
        // with a tensile strength (a fraction of the crushing stress sigma_p0), the bar
        // breaks in tension (issue 29); the budgets hold all the same
        let strength = tension.map(|f| f * env.sigma_p0());
        let foam = match strength {
            Some(s) => Foam::new(env, rho).unwrap().with_tension(blastlab::physics::material::Tension {
                strength_pa: s,
                crushed_strain: 0.05,
                bond_pa: None,
            }),
            None => Foam::new(env, rho).unwrap(),
        };
        // a window of t_frac elastic transits
        let t_end = t_frac * length / foam.a_e;
        let p = Problem {
            foam,
            length_m: length,
            cells,
            cfl,
            scheme: if godunov { Scheme::Godunov } else { Scheme::Waf(fv::Limiter::VanLeer) },
            drive: Drive::Pressure(load),
            distal: match distal {
                0 => Distal::Fixed,
                1 => Distal::Free,
                _ => Distal::Elastic { rho: 2700.0, c: 5100.0 },
            },
            initial_stress: 0.0,
            t_end,
            profile_times: vec![0.5 * t_end],
            xt_rows: 0,
        };
        let sol = match fv::run(&p) {
            Ok(s) => s,
            // refused up front (too much work near densification) is an answer, not a crash
            Err(fv::FvError::TooMuchWork(_)) | Err(fv::FvError::Stalled(_)) => return Ok(()),
            Err(e) => panic!("{e}"),
        };
        for pr in sol.profiles.iter().chain([&sol.final_state]) {
            for k in 0..pr.eps.len() {
                prop_assert!(pr.eps[k] < 1.0 && pr.eps[k].is_finite(), "eps {}", pr.eps[k]);
                prop_assert!(pr.v_m_s[k].is_finite() && pr.sigma_pa[k].is_finite());
            }
        }
        prop_assert!(sol.transmitted_pa.iter().all(|s| s.is_finite()));
        if let Some(s) = strength {
            // the rod is never pulled past the joint's strength (the foam's: no bond given)
            let min = sol.transmitted_pa.iter().cloned().fold(f64::INFINITY, f64::min);
            prop_assert!(min >= -s * (1.0 + 1e-12), "the distal end pulled with {} Pa, strength {} Pa", min, s);
        }
        let i = sol.impulse;
        let scale = i.applied.abs() + i.transmitted.abs() + i.momentum_in_bar.abs() + 1e-300;
        prop_assert!(((i.applied - i.transmitted - i.momentum_in_bar) / scale).abs() < 1e-11,
            "impulse budget {:?}", i);
        let e = sol.energy;
        prop_assert!(e.work.is_finite() && e.kinetic >= 0.0 && e.elastic >= 0.0);
        prop_assert!(e.dissipated >= -1e-3 * (e.work.abs() + e.initial_elastic), "energy created: {:?}", e);
    }

    #[test]
    fn the_gas_tube_stays_positive_and_conserves_mass_and_energy(
        p4 in 2e5f64..5e7,
        p1 in 1e3f64..2e5,
        rho4 in 0.1f64..60.0,
        rho1 in 0.01f64..5.0,
        helium in any::<bool>(),
        l4 in 0.1f64..2.0,
        l1 in 0.2f64..3.0,
        n4 in 10usize..120,
        n1 in 10usize..200,
        waf in any::<bool>(),
        cfl in 0.3f64..0.95,
        transits in 0.2f64..3.0,
    ) {
        let g4 = if helium { 5.0 / 3.0 } else { 1.4 };
        let driver = Prim { rho: rho4, u: 0.0, p: p4, gamma: g4 };
        let driven = Prim { rho: rho1, u: 0.0, p: p1, gamma: 1.4 };
        let tube = Tube {
            column: Column::sections(&[(driver, l4, n4), (driven, l1, n1)]),
            area: Area::Uniform,
            scheme: if waf { TubeScheme::Waf } else { TubeScheme::Godunov },
            cfl,
            left: LeftEnd::Wall,
        };
        let energy = |c: &Column| -> f64 {
            c.cells
                .iter()
                .zip(&c.widths)
                .map(|(s, w)| (s.p / (s.gamma - 1.0) + 0.5 * s.rho * s.u * s.u) * w)
                .sum()
        };
        let masses: Vec<f64> = tube.column.cells.iter().zip(&tube.column.widths).map(|(s, w)| s.rho * w).collect();
        let e0 = energy(&tube.column);
        let t_end = transits * (l4 + l1) / driver.c().max(driven.c());
        let r = match run_tube(&TubeProblem {
            tube: tube.clone(),
            t_end,
            gauges: vec![],
        }) {
            Ok(r) => r,
            Err(blastlab::physics::exact::gas_riemann::GasError::TooMuchWork(_)) => return Ok(()),
            Err(e) => panic!("{e}"),
        };
        for s in &r.column.cells {
            prop_assert!(s.rho > 0.0 && s.p > 0.0 && s.u.is_finite(), "{:?}", s);
        }
        for ((s, w), m) in r.column.cells.iter().zip(&r.column.widths).zip(&masses) {
            prop_assert!(*w > 0.0);
            prop_assert!((s.rho * w / m - 1.0).abs() < 1e-9, "cell mass {} vs {}", s.rho * w, m);
        }
        let e1 = energy(&r.column);
        prop_assert!((e1 / e0 - 1.0).abs() < 1e-9, "energy {e0} -> {e1}");
        let span = r.faces_m.last().unwrap() - r.faces_m[0];
        prop_assert!((span / (l4 + l1) - 1.0).abs() < 1e-12, "the walls moved: {span}");
    }

    #[test]
    fn the_exact_riemann_star_state_satisfies_both_wave_relations(
        rl in 0.01f64..20.0, ul in -800f64..800.0, pl in 1e2f64..1e7,
        rr in 0.01f64..20.0, ur in -800f64..800.0, pr in 1e2f64..1e7,
    ) {
        let (l, r) = (
            Prim { rho: rl, u: ul, p: pl, gamma: 1.4 },
            Prim { rho: rr, u: ur, p: pr, gamma: 1.4 },
        );
        if let Ok(st) = star(&l, &r) {
            prop_assert!(st.p > 0.0 && st.rho_l > 0.0 && st.rho_r > 0.0 && st.u.is_finite());
            // Toro's f_L(p*) + f_R(p*) + u_R - u_L = 0, written here from his Eqs 4.6-4.7
            let f = |p: f64, s: &Prim| {
                let g = s.gamma;
                let c = (g * s.p / s.rho).sqrt();
                if p > s.p {
                    let a = 2.0 / ((g + 1.0) * s.rho);
                    let b = (g - 1.0) / (g + 1.0) * s.p;
                    (p - s.p) * (a / (p + b)).sqrt()
                } else {
                    2.0 * c / (g - 1.0) * ((p / s.p).powf((g - 1.0) / (2.0 * g)) - 1.0)
                }
            };
            let resid = f(st.p, &l) + f(st.p, &r) + (ur - ul);
            let scale = l.c() + r.c() + ul.abs() + ur.abs();
            prop_assert!(resid.abs() < 1e-8 * scale, "residual {resid}");
            // and u* from either side
            let u_from_l = ul - f(st.p, &l);
            prop_assert!((u_from_l - st.u).abs() < 1e-8 * scale);
        }
    }
}

/// The work estimate sees the stiffness of a foam stressed near densification: a run from a
/// 1e20 Pa initial stress is refused up front (the old guard used the elastic wave's speed
/// and let it run for hours).
#[test]
fn a_run_from_an_absurd_initial_stress_is_refused_up_front() {
    let foam = Foam::new(blastlab::physics::material::FIG_4_1, 351.0).unwrap();
    let p = Problem {
        foam,
        length_m: 0.2,
        cells: 100,
        cfl: 0.6,
        scheme: Scheme::Godunov,
        drive: Drive::Pressure(Load::Step { p: 1e6 }),
        distal: Distal::Fixed,
        initial_stress: 1e20,
        t_end: 1e-3,
        profile_times: vec![],
        xt_rows: 0,
    };
    let (updates, _) = fv::estimate(&p);
    assert!(updates > 1e12, "{updates:e}");
    match fv::run(&p) {
        Err(fv::FvError::TooMuchWork(w)) => assert!(w.updates > 1e12),
        other => panic!("{other:?}"),
    }
}

/// The case proptest found on CI: a 1432:1 air-air tube, Godunov at CFL 0.945. The time step
/// left out the wave the right-hand wall sends back, so the reflected shock (42 MPa on a
/// 13 MPa cell) swept the last cell's whole width in one step and its density went negative.
#[test]
fn a_strong_shock_reflecting_from_the_wall_keeps_the_last_cell_positive() {
    let driver = Prim {
        rho: 5.015865562043052,
        u: 0.0,
        p: 33650997.54177409,
        gamma: 1.4,
    };
    let driven = Prim {
        rho: 1.8638088167034381,
        u: 0.0,
        p: 23500.494935617968,
        gamma: 1.4,
    };
    let (l4, l1) = (1.3267918774111784, 0.2);
    let tube = Tube {
        column: Column::sections(&[(driver, l4, 19), (driven, l1, 20)]),
        area: Area::Uniform,
        scheme: TubeScheme::Godunov,
        cfl: 0.9452219846572215,
        left: LeftEnd::Wall,
    };
    let t_end = 0.2 * (l4 + l1) / driver.c().max(driven.c());
    let r = run_tube(&TubeProblem {
        tube: tube.clone(),
        t_end,
        gauges: vec![],
    })
    .expect("the run stays admissible");
    for s in &r.column.cells {
        assert!(s.rho > 0.0 && s.p > 0.0, "{s:?}");
    }
    // the reflection happened inside the window: the wall holds more than the incident shock
    assert!(
        r.wall_pa.iter().cloned().fold(0.0, f64::max) > 3e7,
        "no reflection in the window"
    );
}
