//! `blastlab fsi`: the foam specimen at the end of the shock tube, coupled to the gas (seed
//! Sec 3.5.2) beside the uncoupled analysis (the rigid-wall reflected overpressure applied to
//! the foam, Sec 3.6): face pressure, displacement and velocity histories, compacted length,
//! L_cr, the energy terms of Eq 3.44, and SVG plots like Figs 3.7 and 3.11 on request.

use super::tube::TubeSpec;
use super::{print_json, BadInput};
use blastlab::error::Result;
use blastlab::request::{FsiAsked, FsiTube, Spelling};
use clap::Parser;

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

pub fn run(a: FsiArgs) -> Result<()> {
    // `--tube`: the seed's blast as typed, or `blastlab tube`'s own flags in one argument
    let tube = if a.tube.trim().starts_with("sec3.6") {
        FsiTube::Seed(a.tube.clone())
    } else {
        let line = TubeLine::try_parse_from(a.tube.split_whitespace()).map_err(|e| {
            BadInput(format!(
                "--tube {:?}: {}",
                a.tube,
                e.to_string().lines().next().unwrap_or("")
            ))
        })?;
        FsiTube::Spec(Box::new(line.spec))
    };
    let asked = FsiAsked {
        spelling: Spelling::Flags,
        material: a.material,
        length: a.length,
        tube,
        foam_model: a.foam_model,
        foam_cells: a.foam_cells,
        t_end: a.t_end,
        out: a.plot,
        limits: a.work.limits(),
    };
    let done = asked.job()?.run(&super::progress::listener(a.json))?;
    if a.json {
        return print_json(&done.json());
    }
    print!("{done}");
    Ok(())
}
