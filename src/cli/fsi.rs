//! `blastlab fsi`: the foam specimen at the end of the shock tube, coupled to the gas (seed
//! Sec 3.5.2) beside the uncoupled analysis (the rigid-wall reflected overpressure applied to
//! the foam, Sec 3.6): face pressure, displacement and velocity histories, compacted length,
//! L_cr, the energy terms of Eq 3.44, and SVG plots like Figs 3.7 and 3.11 on request.

use super::tube::TubeSpec;
use super::{print_json, BadInput};
use blastlab::error::{Failure, Result};
use blastlab::io::write_atomic;
use blastlab::physics::fsi::{FoamModel, Fsi};
use blastlab::physics::fv::{Distal, Drive, Limiter, Problem, Scheme};
use blastlab::physics::gas::seed_blast;
use blastlab::physics::load::Load;
use blastlab::units::{LENGTH, TIME};
use clap::Parser;
use serde_json::json;

#[derive(clap::Args)]
pub struct FsiArgs {
    /// A material of the library (al-foam-150, al-foam-350, cement-384, ...) or a material
    /// TOML file. The FV foam needs a load envelope.
    #[arg(long)]
    material: String,
    /// Specimen length (e.g. 0.5m).
    #[arg(long)]
    length: String,
    /// The tube, as `blastlab tube` takes it, in one argument: e.g.
    /// "--driver air:150atm:7.5cm:2270K --driven air:1atm:1.425m"; or `sec3.6[:CELLS]`, the
    /// blast of seed Sec 3.6 built the seed's way (1.5 m, 100 cells by default; see
    /// `blastlab verify --group fsi`).
    #[arg(long, allow_hyphen_values = true)]
    tube: String,
    /// The foam: rppl (the seed's) or fv (the finite-volume foam of Ch. 4).
    #[arg(long, default_value = "rppl")]
    foam_model: String,
    /// Cells of the FV foam.
    #[arg(long, default_value_t = 100)]
    foam_cells: usize,
    /// Longest window; the run stops 0.5 ms after the compaction ends (default 30 ms).
    #[arg(long, default_value = "30ms")]
    t_end: String,
    /// Write fsi_face.svg (pressure, displacement, velocity: coupled and uncoupled, like Fig
    /// 3.7) and fsi_energy.svg (the terms of Eq 3.44, like Fig 3.11) into this directory
    /// (`--plot`, the old name, is taken too).
    #[arg(long = "out", alias = "plot", value_name = "DIR")]
    plot: Option<std::path::PathBuf>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    work: super::WorkFlags,
}

/// `--tube` parsed as `blastlab tube`'s own flags.
#[derive(Parser)]
#[command(name = "--tube", no_binary_name = true)]
struct TubeLine {
    #[command(flatten)]
    spec: TubeSpec,
}

fn bad(m: impl Into<String>) -> Failure {
    BadInput(m.into()).into()
}

pub fn run(a: FsiArgs) -> Result<()> {
    let (tube, pa) = tube_of(&a.tube)?;
    let m = blastlab::lab::materials::resolve(&a.material)?;
    let mut given = blastlab::request::Given::new(blastlab::request::Spelling::Flags);
    let length = given.quantity(
        blastlab::request::Key::Length,
        &a.length,
        LENGTH,
        (1e-4, 10.0),
    )?;
    let t_end = given.quantity(blastlab::request::Key::TEnd, &a.t_end, TIME, (1e-6, 1.0))?;
    if !(length > 0.0 && length.is_finite() && t_end > 0.0 && t_end <= 1.0) {
        return Err(bad(
            "--length must be positive and --t-end in (0, 1 s]".to_string()
        ));
    }
    let foam = foam_model(&a, &m, length, t_end)?;
    let progress = super::progress::listener(a.json);
    let st = blastlab::physics::fsi_study::study(
        &Fsi {
            tube: tube.clone(),
            p_ambient: pa,
            foam,
            t_end,
            settle_s: 5e-4,
        },
        &a.work.limits(),
        &progress,
    )?;
    let coupled = &st.coupled;
    let (tw, pw) = (&st.wall.t_s, &st.wall.pa);
    let un = &st.uncoupled;
    let (un_disp, un_v, un_len, un_end) = (
        &un.face_disp_m,
        &un.face_v_m_s,
        un.l_cr_m,
        un.compaction_end_s,
    );
    let un_energy = json!(un.energy);
    let e = coupled.final_energy();
    let coupled_l_cr = st.coupled_l_cr_m();
    if let Some(dir) = &a.plot {
        write_plots(dir, &m.name, &st)?;
    }
    let out = json!({
        "material": m.name,
        "foam_model": a.foam_model,
        "length_m": length,
        "coupled": {
            "t_s": coupled.t_s, "face_pa": coupled.face_pa, "face_disp_m": coupled.face_disp_m,
            "face_v_m_s": coupled.face_v_m_s, "transmitted_pa": coupled.transmitted_pa,
            "compacted_m": coupled.compacted_m, "l_cr_m": coupled_l_cr,
            "compaction_end_s": coupled.compaction_end_s, "fully_compacted_s": coupled.fully_compacted_s,
            "energy_j_m2": e,
            "energy_history_j_m2": {
                "work": coupled.energy.iter().map(|e| e.work).collect::<Vec<_>>(),
                "dissipated": coupled.energy.iter().map(|e| e.dissipated).collect::<Vec<_>>(),
                "kinetic": coupled.energy.iter().map(|e| e.kinetic).collect::<Vec<_>>(),
                "elastic": coupled.energy.iter().map(|e| e.elastic).collect::<Vec<_>>(),
            },
        },
        "uncoupled": {
            "wall": {"t_s": tw, "pa": pw}, "face_disp_m": un_disp, "face_v_m_s": un_v,
            "l_cr_m": un_len, "compaction_end_s": un_end, "energy_j_m2": un_energy,
        },
        "gas": {"energy_lost_j_m2": coupled.gas_energy_lost, "work_absolute_j_m2": coupled.work_absolute, "back_end_out_j_m2": coupled.back_end_out},
        "stats": {"steps": coupled.steps, "tube_cells": tube.column.cells.len()},
    });
    if a.json {
        return print_json(&out);
    }
    if let Some(g) = given.line() {
        println!("{g}");
    }
    println!(
        "{} ({}), {} m: coupled compacted {:.4} m{}, uncoupled L_cr {:.4} m",
        m.name,
        a.foam_model,
        length,
        coupled.compacted_m,
        match (coupled.fully_compacted_s, coupled.compaction_end_s) {
            (Some(t), _) => format!(" (fully compacted at {:.3} ms: L < L_cr)", t * 1e3),
            (None, Some(t)) => format!(" = L_cr (compaction ended at {:.3} ms)", t * 1e3),
            _ => " (still compacting at the window's end)".into(),
        },
        un_len
    );
    println!(
        "  energy (J/m2): work {:.1} = dissipated {:.1} + kinetic {:.1} + elastic {:.1} + transmitted {:.1}; quasi-static area {:.1}",
        e.work, e.dissipated, e.kinetic, e.elastic, e.transmitted, e.quasi_static
    );
    Ok(())
}

/// The tube of `--tube`: the seed's Sec 3.6 blast, or `blastlab tube`'s flags in one
/// argument; with its ambient pressure (Pa).
fn tube_of(arg: &str) -> Result<(blastlab::physics::gas::lagrangian::Tube, f64)> {
    Ok(match arg.trim().strip_prefix("sec3.6") {
        Some(rest) => {
            let cells = match rest.strip_prefix(':') {
                None if rest.is_empty() => seed_blast::SEED_CELLS,
                Some(n) => n
                    .parse::<usize>()
                    .ok()
                    .filter(|&n| n <= 100_000)
                    .unwrap_or(0),
                None => 0,
            };
            let t = seed_blast::tube(cells).ok_or_else(|| {
                bad(format!(
                    "--tube {:?}: expected sec3.6 or sec3.6:CELLS with CELLS a multiple of 20 from 20 to 100000",
                    arg
                ))
            })?;
            (t, seed_blast::ATM)
        }
        None => {
            let line = TubeLine::try_parse_from(arg.split_whitespace()).map_err(|e| {
                bad(format!(
                    "--tube {:?}: {}",
                    arg,
                    e.to_string().lines().next().unwrap_or("")
                ))
            })?;
            let b = line.spec.build()?;
            (b.tube, b.p1)
        }
    })
}

/// The foam of `--foam-model`: the seed's RPPL, or the finite volumes (a load envelope needed).
fn foam_model(
    a: &FsiArgs,
    m: &blastlab::physics::material::Material,
    length: f64,
    t_end: f64,
) -> Result<FoamModel> {
    Ok(match a.foam_model.as_str() {
        "rppl" => FoamModel::Rppl {
            foam: m.rppl,
            length_m: length,
        },
        "fv" => {
            let f = m.fv_foam().map_err(|e| {
                bad(format!(
                    "material {}: {e} (--foam-model rppl does not)",
                    m.name
                ))
            })?;
            FoamModel::Fv(Box::new(Problem {
                foam: f,
                length_m: length,
                cells: a.foam_cells,
                cfl: 0.6,
                scheme: Scheme::Waf(Limiter::VanLeer),
                drive: Drive::Pressure(Load::Step { p: 0.0 }),
                distal: Distal::Fixed,
                initial_stress: 0.0,
                t_end,
                profile_times: Vec::new(),
                xt_rows: 0,
            }))
        }
        s => return Err(bad(format!("--foam-model {s:?}: expected rppl or fv"))),
    })
}

/// `--out DIR`: the face and energy charts (Figs 3.7, 3.11).
fn write_plots(
    dir: &std::path::Path,
    material: &str,
    st: &blastlab::physics::fsi_study::Study,
) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| bad(format!("--out {}: {e}", dir.display())))?;
    let (face, energy) = blastlab::report::fsi_charts::fsi_charts(material, st);
    for (name, svg) in [("fsi_face.svg", face), ("fsi_energy.svg", energy)] {
        let path = dir.join(name);
        write_atomic(&path, &svg).map_err(|e| bad(format!("{}: {e}", path.display())))?;
    }
    Ok(())
}
