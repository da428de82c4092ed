//! The figures of the foam at the tube's end (`blastlab fsi --out`, seed Sec 3.5.2): the face's
//! overpressure, displacement and velocity, coupled and uncoupled (like the seed's Fig 3.7),
//! and the coupled run's energy terms (Eq 3.44, like Fig 3.11). Drawn from the typed study
//! ([`crate::physics::fsi_study::Study`]); nothing computed here that it does not hold.

use super::figure::{decimate, render, Axis, Chart, Series, Style};
use crate::physics::fsi;
use crate::physics::fsi_study::Study;

/// The two SVG pages of material `name`'s study: (fsi_face.svg, fsi_energy.svg).
pub fn fsi_charts(name: &str, st: &Study) -> (String, String) {
    let coupled = &st.coupled;
    let (tw, pw) = (&st.wall.t_s, &st.wall.pa);
    let (un_disp, un_v) = (&st.uncoupled.face_disp_m, &st.uncoupled.face_v_m_s);
    let ms = |t: &[f64]| t.iter().map(|x| x * 1e3).collect::<Vec<_>>();
    let tc = ms(&coupled.t_s);
    let tw_ms = ms(tw);
    let line = |label: &str, x: &[f64], y: Vec<f64>, k: usize| {
        Series::new(label, decimate(x, &y, 2000), Style::nth(k))
    };
    let mpa = |v: &[f64]| v.iter().map(|p| p / 1e6).collect::<Vec<_>>();
    let face = render(&[
        Chart::new(
            format!("{name}: overpressure at the face"),
            Axis::linear("time (ms)"),
            Axis::linear("overpressure (MPa)"),
        )
        .with(line("coupled", &tc, mpa(&coupled.face_pa), 0))
        .with(line("rigid wall (uncoupled)", &tw_ms, mpa(pw), 1)),
        Chart::new(
            "displacement of the loaded face",
            Axis::linear("time (ms)"),
            Axis::linear("displacement (mm)"),
        )
        .with(line(
            "coupled",
            &tc,
            coupled.face_disp_m.iter().map(|u| u * 1e3).collect(),
            0,
        ))
        .with(line(
            "uncoupled",
            &tc,
            un_disp.iter().map(|u| u * 1e3).collect(),
            1,
        )),
        Chart::new(
            "velocity of the loaded face",
            Axis::linear("time (ms)"),
            Axis::linear("velocity (m/s)"),
        )
        .with(line("coupled", &tc, coupled.face_v_m_s.clone(), 0))
        .with(line("uncoupled", &tc, un_v.clone(), 1)),
    ]);
    let get = |f: fn(&fsi::FsiEnergy) -> f64| {
        coupled
            .energy
            .iter()
            .map(|e| f(e) / 1e3)
            .collect::<Vec<_>>()
    };
    let total: Vec<f64> = coupled
        .energy
        .iter()
        .map(|e| (e.dissipated + e.kinetic + e.elastic + e.transmitted) / 1e3)
        .collect();
    let energy = render(&[Chart::new(
        format!("{name}: energy per unit area (Eq 3.44)"),
        Axis::linear("time (ms)"),
        Axis::linear("energy (kJ/m2)"),
    )
    .with(line("I work by the blast", &tc, get(|e| e.work), 0))
    .with(line("II kinetic", &tc, get(|e| e.kinetic), 1))
    .with(line(
        "III dissipated (shock chord)",
        &tc,
        get(|e| e.dissipated),
        2,
    ))
    .with(line("IV total (II + III)", &tc, total, 3))
    .with(line("V quasi-static area", &tc, get(|e| e.quasi_static), 4))]);
    (face, energy)
}
