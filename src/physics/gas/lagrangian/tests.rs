//! The closed shock tube's tests, each against a result written here: the exact Riemann
//! problem of a ghost back end, ideal shock-tube theory for helium driving air, a nozzle's
//! volume at rest, and the area-Mach relation with the mass flux through it.

use super::*;
use crate::physics::exact::ideal_tube::{gas, ideal};

/// A prescribed ghost of lower pressure at the back end (Eq 3.36's boundary): the gas
/// flows out through the back face, which moves with the star velocity of the Riemann
/// problem between the ghost and the column, and the cells next to it take the star
/// pressure; both against the exact solution written here (Toro's pressure functions
/// for ideal gases, a shock into the ghost and a rarefaction into the column, solved by
/// bisection). Once the ghost is released the face is a wall and stays where it is.
#[test]
fn a_ghost_back_end_lets_the_gas_out_as_the_exact_riemann_problem_says() {
    let g = 1.4;
    let col = Prim {
        rho: 1.2,
        u: 0.0,
        p: 1e5,
        gamma: g,
    };
    let gh = Prim {
        rho: 1.2,
        u: 0.0,
        p: 1e4,
        gamma: g,
    };
    let f = |s: &Prim, p: f64| {
        let c = (g * s.p / s.rho).sqrt();
        if p > s.p {
            let (a, b) = (2.0 / ((g + 1.0) * s.rho), (g - 1.0) / (g + 1.0) * s.p);
            (p - s.p) * (a / (p + b)).sqrt()
        } else {
            2.0 * c / (g - 1.0) * ((p / s.p).powf((g - 1.0) / (2.0 * g)) - 1.0)
        }
    };
    let (mut lo, mut hi) = (gh.p, col.p);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if f(&gh, m) + f(&col, m) > 0.0 {
            hi = m
        } else {
            lo = m
        }
    }
    let p_star = 0.5 * (lo + hi);
    let u_star = 0.5 * (f(&col, p_star) - f(&gh, p_star));
    assert!(u_star < -100.0, "{u_star}");
    let until = 4e-4;
    let tube = Tube {
        column: Column::sections(&[(col, 1.0, 400)]),
        area: Area::Uniform,
        scheme: TubeScheme::Waf,
        cfl: 0.9,
        left: LeftEnd::Ghost {
            state: gh,
            until_s: until,
        },
    };
    let r = run(&TubeProblem {
        tube: tube.clone(),
        t_end: until,
        gauges: vec![],
    })
    .unwrap();
    let face = r.faces_m[0];
    assert!(
        (face / (u_star * until) - 1.0).abs() < 2e-3,
        "face at {face} m, exact {}",
        u_star * until
    );
    for k in 1..4 {
        let p = r.column.cells[k].p;
        assert!(
            (p / p_star - 1.0).abs() < 0.01,
            "cell {k}: {p} vs p* {p_star}"
        );
    }
    let later = run(&TubeProblem {
        tube: tube.clone(),
        t_end: 2.0 * until,
        gauges: vec![],
    })
    .unwrap();
    assert!(
        (later.faces_m[0] - face).abs() < 1e-3 * face.abs(),
        "{} vs {face}",
        later.faces_m[0]
    );
}

fn mass(c: &Column) -> f64 {
    c.cells.iter().zip(&c.widths).map(|(s, w)| s.rho * w).sum()
}

/// Helium at 10 bar driving air at 1 bar (2 m of driver, 1.5 m driven): the numerical
/// tube's shocked air and the reflected pressure at the closed end against ideal
/// shock-tube theory, for both fluxes.
#[test]
fn helium_driving_air_against_ideal_theory() {
    let (he, air) = (gas("helium").unwrap(), gas("air").unwrap());
    let t = 293.15;
    let (p4, p1) = (10e5, 1e5);
    let id = ideal(he, p4, t, air, p1, t).unwrap();
    for scheme in [TubeScheme::Godunov, TubeScheme::Waf] {
        let tube = Tube {
            column: Column::sections(&[
                (he.at_rest(p4, t), 2.0, 400),
                (air.at_rest(p1, t), 1.5, 600),
            ]),
            area: Area::Uniform,
            scheme,
            cfl: 0.9,
            left: LeftEnd::Wall,
        };
        let mass0 = mass(&tube.column);
        let a1 = (air.gamma * air.r * t).sqrt();
        let arrival = 1.5 / (id.shock_mach * a1);
        // before the shock arrives: the shocked air between the contact and the shock
        let before = run(&TubeProblem {
            tube: tube.clone(),
            t_end: 0.9 * arrival,
            gauges: vec![],
        })
        .unwrap();
        assert!((mass(&before.column) / mass0 - 1.0).abs() < 1e-13);
        let contact = before.faces_m[400];
        let shock = 2.0 + 0.9 * arrival * id.shock_mach * a1;
        let mid = before
            .faces_m
            .iter()
            .position(|&x| x > 0.5 * (contact + shock))
            .unwrap();
        let c = before.column.cells[mid];
        let tol = 0.005;
        assert!(
            (c.p / id.p2_pa - 1.0).abs() < tol,
            "{scheme:?} {} vs p2 {}",
            c.p,
            id.p2_pa
        );
        assert!(
            (c.u / id.u2_m_s - 1.0).abs() < tol,
            "{scheme:?} {} vs u2 {}",
            c.u,
            id.u2_m_s
        );
        let t2 = c.p / (c.rho * air.r);
        assert!((t2 / id.t2_k - 1.0).abs() < 0.01, "{t2} vs T2 {}", id.t2_k);
        // the contact moves with u2 and stays a face: helium on one side, air on the other
        assert!(
            (contact - 2.0 - id.u2_m_s * 0.9 * arrival).abs() < 0.01,
            "{contact}"
        );
        assert_eq!(before.column.cells[399].gamma, he.gamma);
        assert_eq!(before.column.cells[400].gamma, air.gamma);
        // the shock's width (10-90% of the jump) in cells: WAF keeps it sharper
        let ps: Vec<f64> = before.column.cells.iter().map(|c| c.p).collect();
        let lo = ps
            .iter()
            .filter(|&&p| p < p1 + 0.1 * (id.p2_pa - p1))
            .count();
        let hi = ps
            .iter()
            .filter(|&&p| p < p1 + 0.9 * (id.p2_pa - p1))
            .count();
        let width = hi - lo;
        match scheme {
            TubeScheme::Waf => assert!(width <= 3, "WAF shock over {width} cells"),
            TubeScheme::Godunov => assert!(width <= 8, "Godunov shock over {width} cells"),
        }
        // after the reflection at the closed end: p5
        let after = run(&TubeProblem {
            tube: tube.clone(),
            t_end: 1.1 * arrival,
            gauges: vec![],
        })
        .unwrap();
        let p_end = *after.end_pa.last().unwrap();
        assert!(
            (p_end / id.p5_pa - 1.0).abs() < 0.005,
            "{p_end} vs p5 {}",
            id.p5_pa
        );
    }
}

/// The nozzle's volume is the integral of its area (checked by Simpson's rule), and gas at
/// rest stays at rest in it (the wall force balances the pressure on the faces).
#[test]
fn nozzle_volume_and_rest_state() {
    let a = Area::Nozzle {
        start_m: 1.0,
        length_m: 0.2,
        ratio: 8.9 / 4.5,
    };
    assert!((a.at(0.5) - (8.9f64 / 4.5).powi(2)).abs() < 1e-12);
    assert!((a.at(1.3) - 1.0).abs() < 1e-12);
    let n = 20_000;
    let (x0, x1) = (0.3, 1.7);
    let h = (x1 - x0) / n as f64;
    let mut simpson = a.at(x0) + a.at(x1);
    for k in 1..n {
        simpson += if k % 2 == 1 { 4.0 } else { 2.0 } * a.at(x0 + k as f64 * h);
    }
    simpson *= h / 3.0;
    assert!(
        (a.volume(x1) - a.volume(x0) - simpson).abs() < 1e-9,
        "{simpson}"
    );
    let air = gas("air").unwrap();
    let tube = Tube {
        column: Column::sections(&[(air.at_rest(1e5, 293.15), 2.0, 200)]),
        area: a,
        scheme: TubeScheme::Waf,
        cfl: 0.9,
        left: LeftEnd::Wall,
    };
    let r = run(&TubeProblem {
        tube: tube.clone(),
        t_end: 2e-3,
        gauges: vec![],
    })
    .unwrap();
    for c in &r.column.cells {
        assert!(c.u.abs() < 1e-6 && (c.p / 1e5 - 1.0).abs() < 1e-9, "{c:?}");
    }
}

/// A steady subsonic flow through a contraction: the quasi-1-D tube reproduces the
/// isentropic area-Mach relation. A weak shock tube with a long nozzle: the flow behind
/// the shock accelerates through the contraction; mass flux rho u A is constant across
/// the nozzle where the flow has settled, and the Mach number rises as the area-Mach
/// relation says.
#[test]
fn flow_through_the_nozzle_keeps_mass_flux_and_the_area_mach_relation() {
    let air = gas("air").unwrap();
    let t = 293.15;
    let ratio: f64 = 1.4;
    // the contraction 1 m into the driven gas, which the weak shock leaves nearly
    // homentropic; the driver long enough that its rarefaction has not come back
    let area = Area::Nozzle {
        start_m: 4.0,
        length_m: 0.5,
        ratio,
    };
    let tube = Tube {
        column: Column::sections(&[
            (air.at_rest(1.5e5, t), 3.0, 1500),
            (air.at_rest(1e5, t), 4.5, 2250),
        ]),
        area,
        scheme: TubeScheme::Waf,
        cfl: 0.8,
        left: LeftEnd::Wall,
    };
    let t_end = 6e-3;
    let r = run(&TubeProblem {
        tube: tube.clone(),
        t_end,
        gauges: vec![],
    })
    .unwrap();
    // states a little upstream of the nozzle (wide part) and a little downstream
    let pick = |x: f64| {
        let k = r.faces_m.partition_point(|&f| f <= x) - 1;
        r.column.cells[k]
    };
    let (w1, w2) = (pick(3.9), pick(4.6));
    let flux1 = w1.rho * w1.u * area.at(3.9);
    let flux2 = w2.rho * w2.u * area.at(4.6);
    assert!(w1.u > 10.0 && w2.u > w1.u, "{w1:?} {w2:?}");
    assert!(
        (flux1 / flux2 - 1.0).abs() < 0.02,
        "mass flux {flux1} vs {flux2}"
    );
    // area-Mach relation, A/A* = (1/M) [(2/(g+1)) (1 + (g-1)/2 M^2)]^((g+1)/(2(g-1)))
    let g = 1.4;
    let am = |m: f64| {
        (1.0 / m)
            * ((2.0 / (g + 1.0)) * (1.0 + 0.5 * (g - 1.0) * m * m))
                .powf((g + 1.0) / (2.0 * (g - 1.0)))
    };
    let (m1, m2) = (w1.u / w1.c(), w2.u / w2.c());
    let predicted = am(m1) / am(m2);
    assert!(
        (predicted / (ratio * ratio) - 1.0).abs() < 0.03,
        "A1/A2 from the Mach numbers {predicted} vs {}",
        ratio * ratio
    );
    // stagnation enthalpy is the same on both sides (steady, adiabatic)
    let h0 = |w: &Prim| g / (g - 1.0) * w.p / w.rho + 0.5 * w.u * w.u;
    assert!((h0(&w1) / h0(&w2) - 1.0).abs() < 0.005);
}
