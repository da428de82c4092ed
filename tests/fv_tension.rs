//! The finite volumes' tension cut-off (issue 29) against closed forms outside the solver:
//! the Hopkinson spall of a triangular pulse at a free end, a glued bar letting go of an
//! elastic substrate with its momentum, and runs with no tension unchanged to the last digit.

use blastlab::physics::fv::solver::Solution;
use blastlab::physics::fv::{self, Distal, Drive, Foam, Limiter, Problem, Scheme};
use blastlab::physics::load::Load;
use blastlab::physics::material::{Tension, FIG_4_1};

const RHO: f64 = 351.0;

fn elastic_bar(tension: Tension, length: f64, cells: usize, load: Load, t_end: f64) -> Problem {
    Problem {
        foam: Foam::new(FIG_4_1, RHO).unwrap().with_tension(tension),
        length_m: length,
        cells,
        cfl: 0.6,
        scheme: Scheme::Waf(Limiter::VanLeer),
        drive: Drive::Pressure(load),
        distal: Distal::Free,
        initial_stress: 0.0,
        t_end,
        profile_times: vec![],
        xt_rows: 0,
    }
}

fn strength(s: f64) -> Tension {
    Tension {
        strength_pa: s,
        crushed_strain: 0.05,
        bond_pa: None,
    }
}

/// The README's example: 100 mm of `foam` in 100 cells on the aluminium rod (a
/// semi-infinite elastic substrate) under a Friedlander blast of 2 MPa, 6 ms, b = 1.5 that
/// reverses, to 20 ms.
fn readme_example(foam: Foam) -> Problem {
    Problem {
        foam,
        length_m: 0.1,
        cells: 100,
        cfl: 0.6,
        scheme: Scheme::Waf(Limiter::VanLeer),
        drive: Drive::Pressure(Load::Friedlander {
            p: 2.0e6,
            td: 6e-3,
            b: 1.5,
        }),
        distal: Distal::Elastic {
            rho: 2700.0,
            c: 5100.0,
        },
        initial_stress: 0.0,
        t_end: 20e-3,
        profile_times: vec![],
        xt_rows: 0,
    }
}

/// Each step's length from the midpoints the solution keeps (t_s), from t = 0.
fn steps(sol: &Solution) -> Vec<f64> {
    let mut end = 0.0;
    sol.t_s
        .iter()
        .map(|&mid| {
            let dt = 2.0 * (mid - end);
            end += dt;
            dt
        })
        .collect()
}

/// Hopkinson: a sharp-fronted triangular pulse of peak sigma and length lambda reflects at a
/// free end as tension; the net stress at the reflected front, depth x from the end, is
/// -2 sigma x / lambda, so the first spall is at x_s = lambda sigma_t / (2 sigma), and the
/// piece flies off with the momentum the incident pulse brought through that section before
/// the reflection reached it, the first 2 x of the pulse:
/// I = (sigma / c) 2 x (1 - x / lambda), v = I / (rho x) = 2 sigma (1 - x / lambda) / (rho c).
///
/// The scheme captures the sharp front over a few cells, and the crack forms where the
/// captured reflected front's tension reaches sigma_t, a few cells deeper than the sharp
/// front's (2 cells at 400, 3 at 800, 4 at 1600 and 3200 with van Leer: 1 mm, 0.75, 0.5,
/// 0.25 mm), and the piece is slower by what its smeared front did not yet bring (4.0%,
/// 2.4%, 1.5%, 1.0%). Checked: within 4 cells at 1600 cells and 2% on the velocity, and
/// both errors shrinking from 400 cells.
fn spall(cells: usize) -> (f64, f64, f64) {
    let (sigma, sigma_t, lambda, length) = (1.0e6, 0.3e6, 0.1, 0.2);
    // the foam stays on its elastic line: 1 MPa is below sigma_p0 = 2.16 MPa
    let c = (FIG_4_1.e_pa / RHO).sqrt();
    let dx = length / cells as f64;
    let load = Load::Triangle {
        p0: sigma,
        t0: lambda / c,
    };
    let x_s = lambda * sigma_t / (2.0 * sigma);
    let t_spall = (length + x_s) / c;
    let t_end = t_spall + 0.1 * length / c;
    let sol = fv::run(&elastic_bar(strength(sigma_t), length, cells, load, t_end)).unwrap();
    let seps = sol
        .separations
        .as_ref()
        .expect("a tension-limited run reports separations");
    let first = seps.first().expect("the bar spalls");
    assert!(!first.distal && first.closed_s.is_none(), "{first:?}");
    assert!(
        first.opened_s > t_spall - dx / c && first.opened_s < t_spall + 20.0 * dx / c,
        "opened at {} s, Hopkinson {t_spall} s",
        first.opened_s
    );
    // the piece beyond the first crack: its mean velocity from the cells' own state
    let fin = &sol.final_state;
    let k0 = (first.x_m / dx).round() as usize;
    let piece = &fin.v_m_s[k0..];
    let v_num = piece.iter().sum::<f64>() / piece.len() as f64;
    let x = length - k0 as f64 * dx;
    let v_hop = 2.0 * sigma * (1.0 - x / lambda) / (RHO * c);
    // the solver's last piece is this one (if the spalled piece cracked again, the pieces
    // beyond the first crack together): the same cells, the same momentum
    let pieces = sol.pieces.as_ref().expect("pieces where the bar can break");
    let beyond: Vec<_> = pieces
        .iter()
        .filter(|p| p.from_m >= first.x_m - 1e-12)
        .collect();
    assert!(
        (beyond[0].from_m - first.x_m).abs() < 1e-12 && !beyond.iter().any(|p| p.on_substrate),
        "{first:?} {pieces:?}"
    );
    let m_pieces: f64 = beyond.iter().map(|p| p.momentum_pa_s).sum();
    let m_cells = RHO * dx * piece.iter().sum::<f64>();
    assert!(
        (m_pieces - m_cells).abs() <= 1e-12 * m_cells.abs(),
        "{m_pieces} {m_cells}"
    );
    // no cell ever held more tension than the strength (with 1% for the step in which
    // its interfaces opened)
    for s in fin.sigma_pa.iter() {
        assert!(*s >= -1.01 * sigma_t, "a cell at {s} Pa");
    }
    ((length - first.x_m - x_s) / dx, v_num / v_hop - 1.0, dx)
}

#[test]
fn the_first_spall_is_where_and_as_fast_as_hopkinson_says() {
    let (depth_cells, dv, dx) = spall(1600);
    assert!(
        (-1e-6..=4.0 + 1e-6).contains(&depth_cells),
        "first spall {depth_cells} cells deeper than Hopkinson's"
    );
    assert!(
        dv.abs() < 0.02,
        "spalled piece {:+.2}% off Hopkinson's",
        100.0 * dv
    );
    let (coarse_cells, coarse_dv, coarse_dx) = spall(400);
    assert!(
        depth_cells * dx < coarse_cells * coarse_dx && dv.abs() < coarse_dv.abs(),
        "no convergence: {coarse_cells} cells of {coarse_dx} m and {coarse_dv} at 400, {depth_cells} of {dx} m and {dv} at 1600"
    );
}

/// A cement foam glued to an aluminium rod rebounds after the blast (the README's example):
/// the joint lets go as soon as it would pull past its bond, the rod never sees tension, and
/// the bar that flew off carries the applied impulse less what the rod received, from the
/// histories and the cells' state (not the solver's sums).
#[test]
fn a_glued_bar_lets_go_of_the_rod_with_its_momentum() {
    let (_, foam) = blastlab::lab::materials::fv_foam("cement-384").unwrap();
    let bond = 0.05e6;
    let p = readme_example(foam.with_tension(Tension {
        strength_pa: 0.08e6,
        crushed_strain: 0.05,
        bond_pa: Some(bond),
    }));
    let sol = fv::run(&p).unwrap();
    let min = sol
        .transmitted_pa
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    assert!(
        min >= -bond,
        "the rod pulled with {min} Pa (bond {bond} Pa)"
    );
    let seps = sol.separations.as_ref().unwrap();
    assert!(
        seps.iter().any(|s| s.distal),
        "the joint never opened: {seps:?}"
    );
    let dt = steps(&sol);
    let applied: f64 = sol.face_pa.iter().zip(&dt).map(|(s, d)| s * d).sum();
    let transmitted: f64 = sol.transmitted_pa.iter().zip(&dt).map(|(s, d)| s * d).sum();
    let dx = p.length_m / p.cells as f64;
    let momentum: f64 = sol
        .final_state
        .v_m_s
        .iter()
        .map(|v| p.foam.rho0 * v * dx)
        .sum();
    let scale = applied.abs() + transmitted.abs();
    assert!(
        (applied - transmitted - momentum).abs() < 1e-9 * scale,
        "applied {applied}, transmitted {transmitted}, in the bar {momentum}"
    );
    // the bar is off the rod at the end: its pieces, all flying, carry that momentum, and
    // the kinetic energy of the budget is theirs
    let pieces = sol.pieces.as_ref().unwrap();
    assert!(
        pieces.iter().all(|p| !p.on_substrate),
        "{:?}",
        pieces.last()
    );
    let flying: f64 = pieces.iter().map(|p| p.momentum_pa_s).sum();
    assert!(
        (applied - transmitted - flying).abs() < 1e-9 * scale,
        "applied {applied}, transmitted {transmitted}, the pieces {flying}"
    );
    let kinetic: f64 = pieces.iter().map(|p| p.kinetic_j_m2).sum();
    assert!((kinetic - sol.energy.kinetic).abs() <= 1e-9 * sol.energy.kinetic);
    let ends: Vec<f64> = pieces.iter().flat_map(|p| [p.from_m, p.to_m]).collect();
    assert_eq!((ends[0], *ends.last().unwrap()), (0.0, p.length_m));
    assert!(ends.windows(2).all(|w| w[0] <= w[1]), "pieces overlap");
}

/// Where nothing pulls past the strength, a strength changes nothing: the seed's step load
/// on al-foam-351 against the wall before the reflection comes back (Sec 4.5.1), and the same
/// with a strength, bit for bit.
#[test]
fn no_tension_no_change_to_the_last_digit() {
    let mk = |t: Tension| {
        let mut p = elastic_bar(t, 0.2, 200, Load::Step { p: 3.5e6 }, 0.3543e-3);
        p.distal = Distal::Fixed;
        p
    };
    let a = fv::run(&mk(Tension::UNLIMITED)).unwrap();
    let b = fv::run(&mk(strength(0.1e6))).unwrap();
    assert_eq!(a.transmitted_pa, b.transmitted_pa);
    assert_eq!(a.face_v_m_s, b.face_v_m_s);
    assert_eq!(a.final_state, b.final_state);
    assert_eq!(a.energy, b.energy);
    assert!(a.separations.is_none());
    assert_eq!(b.separations.as_deref(), Some(&[][..]));
}

/// Issue 29's "done when": no finite-volume run pulls past the material's own tensile
/// strength, now that the library's foams carry one by default. The README's example
/// (cement-384 on the aluminium rod, a Friedlander blast that reverses) with the material as
/// the library gives it: the rod and every cell of the x-t field (sampled at 400 times)
/// within the strength; the twin's bundled campaign (made with the same law): each
/// transmitted history of its foam shots within its material's strength.
#[test]
fn no_run_pulls_past_the_materials_strength() {
    let (m, foam) = blastlab::lab::materials::fv_foam("cement-384").unwrap();
    let s = m.tension.strength_pa;
    assert!(
        (s - 0.15 * 0.384e6).abs() < 1.0,
        "cement-384 holds {s} Pa in tension"
    );
    let p = Problem {
        xt_rows: 400,
        ..readme_example(foam)
    };
    let sol = fv::run(&p).unwrap();
    let min = |v: &mut dyn Iterator<Item = f64>| v.fold(f64::INFINITY, f64::min);
    let rod = min(&mut sol.transmitted_pa.iter().copied());
    assert!(rod >= -s, "the rod pulled with {rod} Pa (strength {s} Pa)");
    let xt = sol.xt.as_ref().unwrap();
    let cells = min(&mut xt.sigma_pa.iter().copied());
    assert!(
        cells >= -s,
        "a cell pulled with {cells} Pa (strength {s} Pa)"
    );
    // the glued bar (the seed's model) pulls far past it: the law is what holds it
    let glued = fv::run(&Problem {
        foam: foam.with_tension(Tension::UNLIMITED),
        xt_rows: 0,
        ..p.clone()
    })
    .unwrap();
    let glued_rod = min(&mut glued.transmitted_pa.iter().copied());
    assert!(glued_rod < -50.0 * s, "{glued_rod}");

    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/twin");
    let mut foam_shots = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let path = e.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !(name.starts_with('F') && name.ends_with(".truth.json")) {
            continue;
        }
        let truth: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let material = truth["specimen"]["material"].as_str().unwrap();
        let strength = blastlab::lab::materials::resolve(material)
            .unwrap()
            .tension
            .strength_pa;
        assert!(strength.is_finite(), "{material}");
        let lowest = truth["transmitted"]["history"]["pa"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        assert!(
            lowest >= -strength,
            "{name}: the twin's rod pulled with {lowest} Pa ({material} holds {strength} Pa)"
        );
        foam_shots += 1;
    }
    assert!(foam_shots >= 10, "{foam_shots} foam shots in the twin");

    // what the campaign runs on a measured shot: reduce's finite volumes on the recorded
    // applied pressure, the main run and its length sweep
    let settings = blastlab::reduce::ReduceSettings {
        calibration: blastlab::calibration::choose::CalibrationChoice::Factor(613059.87),
        ..Default::default()
    };
    let r = blastlab::reduce::shot_file(&dir.join("F384-L102.csv"), None, &settings).unwrap();
    let fv_pa = r
        .models
        .fv_pa
        .as_ref()
        .expect("reduce ran the finite volumes");
    let lowest = min(&mut fv_pa.iter().copied());
    assert!(
        lowest >= -s,
        "reduce's finite volumes pulled on the rod with {lowest} Pa (strength {s} Pa)"
    );
}

/// Issue 49, cause 5: the tension law holds at every Courant number the solver accepts,
/// 0.6 to 1.0, over random blasts into a free and a glued end: no cell pulls past its
/// strength, and no cell strained past the crushed strain (so crushed: its permanent strain,
/// eps - sigma/E_u, is larger still when sigma < 0) holds tension. At CFL 1 cells held
/// -131 kPa where the foam holds 57.6 kPa. The slack is the solver's 1e-6 of the cell's
/// stresses (a few Pa here) and rounding.
#[test]
fn the_tension_law_holds_at_every_courant_number() {
    let mut rng = blastlab::numerics::rng::SplitMix64::new(49);
    for case in 0..24 {
        let cfl = [0.6, 0.7, 0.8, 0.9, 0.95, 1.0][case % 6];
        let s_t = if case % 4 < 2 { 57.6e3 } else { 1e3 };
        let p = 0.5e6 + 2.5e6 * rng.next_f64();
        let td = 0.2e-3 + 5e-3 * rng.next_f64();
        let b = 3.0 * rng.next_f64();
        let distal = if case % 2 == 0 {
            Distal::Free
        } else {
            Distal::Elastic {
                rho: 2700.0,
                c: 5100.0,
            }
        };
        let t_end = 2.0 * td + 2e-3;
        let pr = Problem {
            foam: Foam::new(FIG_4_1, RHO).unwrap().with_tension(strength(s_t)),
            length_m: 0.1,
            cells: 100,
            cfl,
            scheme: Scheme::Waf(Limiter::VanLeer),
            drive: Drive::Pressure(Load::Friedlander { p, td, b }),
            distal,
            initial_stress: 0.0,
            t_end,
            profile_times: (1..200).map(|k| t_end * k as f64 / 200.0).collect(),
            xt_rows: 0,
        };
        let sol = fv::run(&pr).unwrap();
        let slack = 1e-6 * (s_t + 20e6) + 1e-9;
        let (mut worst_intact, mut worst_crushed) = (0.0f64, 0.0f64);
        for prof in &sol.profiles {
            for (s, e) in prof.sigma_pa.iter().zip(&prof.eps) {
                worst_intact = worst_intact.min(*s);
                if *e > 0.05 {
                    worst_crushed = worst_crushed.min(*s);
                }
            }
        }
        assert!(
            worst_intact >= -s_t - slack,
            "case {case}: CFL {cfl}, strength {s_t}, {p} Pa {td} s b {b}: a cell holds {worst_intact} Pa"
        );
        assert!(
            worst_crushed >= -slack,
            "case {case}: CFL {cfl}: a crushed cell holds {worst_crushed} Pa"
        );
    }
}
