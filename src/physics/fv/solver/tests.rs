//! The time loop's tests: an incident bar's load on the face against the impedances' closed
//! form, the x-t rows leaving the run unchanged to the bit, settings out of range refused
//! as typed errors.

use super::*;
use crate::physics::fv::{FvError, Limiter};
use crate::physics::load::Load;
use crate::physics::material::FIG_4_1;

/// An incident bar on an elastic foam: before the distal end answers, the face's
/// stress is the impedances' closed form, `sigma = 2 r sigma_i z / (z + r rho c)`, with
/// `z = rho0 a_E` the foam's and `r` the bar's area over the specimen's; a bar's wave
/// that would pull leaves the face free.
#[test]
fn an_incident_bar_loads_the_face_by_the_impedances() {
    let mut p = problem();
    let (rho_c, r, si) = (2810.0 * 5051.3, 1.78, 0.5e6);
    p.drive = Drive::Bar {
        incident: Load::Step { p: si },
        rho_c,
        area_ratio: r,
    };
    // elastic: 2 r sigma_i z / (z + r rho c) stays below sigma_p0 (2.16 MPa)
    let f = p.foam;
    let want = 2.0 * r * si * f.z / (f.z + r * rho_c);
    assert!(want < FIG_4_1.sigma_p0(), "{want}");
    // within the first transit (0.1 m at 506 m/s: 198 us)
    p.t_end = 100e-6;
    let sol = run(&p).unwrap();
    let late = sol.t_s.iter().position(|&t| t > 20e-6).unwrap();
    for j in late..sol.t_s.len() {
        assert!(
            (sol.face_pa[j] / want - 1.0).abs() < 1e-6,
            "{} {want}",
            sol.face_pa[j]
        );
        let v = sol.face_v_m_s[j];
        assert!((v - want / f.z).abs() < 1e-6 * v.abs(), "{v}");
    }
    // a tensile wave in the bar: the face stays free and unloaded
    p.drive = Drive::Bar {
        incident: Load::Step { p: -si },
        rho_c,
        area_ratio: r,
    };
    let sol = run(&p).unwrap();
    assert!(sol.face_pa.iter().all(|s| *s == 0.0));
    p.drive = Drive::Bar {
        incident: Load::Step { p: si },
        rho_c: -1.0,
        area_ratio: r,
    };
    assert!(run(&p).is_err());
}

fn problem() -> Problem {
    Problem {
        foam: crate::physics::fv::Foam::new(FIG_4_1, 351.0).unwrap(),
        length_m: 0.1,
        cells: 50,
        cfl: 0.6,
        scheme: Scheme::Waf(Limiter::VanLeer),
        drive: Drive::Pressure(Load::Step { p: 1e5 }),
        distal: Distal::Fixed,
        initial_stress: 0.0,
        t_end: 1e-5,
        profile_times: vec![],
        xt_rows: 0,
    }
}

/// A setting out of range is refused as a typed error naming the setting, its range
/// and the value given.
/// An x-t field asked for beside the figures leaves them as they are (its rows are not
/// stops): `reduce --report` and `reduce --json` give the same finite-volume figures.
#[test]
fn xt_rows_do_not_move_the_run() {
    let mut p = problem();
    p.drive = Drive::Pressure(Load::Friedlander {
        p: 3e6,
        td: 2e-4,
        b: 1.0,
    });
    p.t_end = 4e-4;
    let plain = run(&p).unwrap();
    p.xt_rows = 9;
    let with = run(&p).unwrap();
    assert_eq!(plain.transmitted_pa, with.transmitted_pa);
    assert_eq!(plain.t_s, with.t_s);
    assert_eq!(plain.final_state, with.final_state);
    let xt = with.xt.unwrap();
    assert_eq!(xt.t_s.len(), 9);
    assert_eq!(xt.sigma_pa.nrows(), 9);
    assert_eq!((xt.t_s[0], xt.t_s[8]), (0.0, p.t_end));
    // each row at the end of the first step reaching its time: within one step of it
    let dt_max = p.cfl * p.length_m / p.cells as f64 / p.foam.a_e;
    for (k, t) in xt.t_s.iter().enumerate() {
        let asked = (p.t_end * k as f64 / 8.0).min(p.t_end);
        assert!(
            *t >= asked && *t - asked <= dt_max * (1.0 + 1e-9),
            "row {k} at {t}"
        );
    }
}

#[test]
fn settings_out_of_range_are_typed_errors() {
    type Case = (fn(&mut Problem), &'static str, &'static str);
    let cases: [Case; 4] = [
        (|p| p.cells = 1, "the number of cells", "1"),
        (|p| p.cfl = 1.5, "the CFL number", "1.5"),
        (|p| p.length_m = -1.0, "the length", "-1 m"),
        (
            |p| p.profile_times = vec![1.0],
            "a profile time",
            "1 s with t_end = 0.00001 s",
        ),
    ];
    for (change, what, got) in cases {
        let mut p = problem();
        change(&mut p);
        match run(&p) {
            Err(FvError::Setting(Setting {
                what: w, got: g, ..
            })) => {
                assert_eq!((w, g.as_str()), (what, got));
            }
            other => panic!("{what}: {:?}", other.map(|_| ())),
        }
    }
    assert!(run(&problem()).is_ok());
}
