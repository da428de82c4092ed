//! `blastlab model rppl (--rho R --sigma0 S --eps-d E) [--length L] --load SPEC [--json]`

use super::print_json;
use blastlab::error::Result;
use blastlab::request::{RpplAsked, Spelling};

#[derive(clap::Subcommand)]
pub enum ModelCommand {
    /// The RPPL shock model (seed Sec 3.2): critical time and length, transmitted stress,
    /// energies.
    #[command(
        after_help = "Example:\n  blastlab model rppl --rho 60 --sigma0 3.27MPa --eps-d 0.5 --length 0.25m --load triangle:6MPa:1.1ms --json"
    )]
    Rppl(RpplArgs),
    /// The finite-volume foam bar with the exact Riemann solution (seed Ch. 4): transmitted
    /// stress, profiles, permanent strain, energy and impulse budgets.
    #[command(
        after_help = "Example:\n  blastlab model fv --material al-foam-351 --length 0.2m --cells 200 --load step:3.5MPa --t-end 0.3543ms --profiles 0.1173ms,0.2358ms --json"
    )]
    Fv(super::model_fv::FvArgs),
    /// A Riemann problem of the Euler equations by finite volumes against its exact solution
    /// (seed Sec 3.5; Toro's tests): star state, profiles, L1 errors.
    #[command(
        after_help = "Example:\n  blastlab model euler --left 1,0,1 --right 0.125,0,0.1 --x0 0.5 --t-end 0.25 --cells 400 --json"
    )]
    Euler(super::model_euler::EulerArgs),
}

#[derive(clap::Args)]
pub struct RpplArgs {
    /// A material of the library (al-foam-351, duocel-258, cement-384, cement-480,
    /// al-foam-150, al-foam-350) or a material TOML file.
    #[arg(long, conflicts_with_all = ["rho", "sigma0", "eps_d"])]
    material: Option<String>,
    /// Foam density (e.g. 384kg/m3).
    #[arg(long)]
    rho: Option<String>,
    /// Plateau stress sigma_0 (e.g. 1MPa).
    #[arg(long)]
    sigma0: Option<String>,
    /// Densification strain eps_D.
    #[arg(long)]
    eps_d: Option<String>,
    /// Specimen length (e.g. 184mm); without it only L_cr is reported.
    #[arg(long)]
    length: Option<String>,
    /// The load: step:P, steps:..., triangle:P0:T0, exponential:P0:T0, friedlander:P:Td:b,
    /// record:FILE:CHANNEL, csv:FILE, threat:CHARGE@STANDOFF[:BURST] (e.g. threat:100kg@20m).
    #[arg(long)]
    load: String,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(cmd: ModelCommand) -> Result<()> {
    match cmd {
        ModelCommand::Rppl(a) => rppl(a),
        ModelCommand::Fv(a) => super::model_fv::run(a),
        ModelCommand::Euler(a) => super::model_euler::run(a),
    }
}

fn rppl(a: RpplArgs) -> Result<()> {
    let asked = RpplAsked {
        material: a.material,
        rho: a.rho,
        sigma0: a.sigma0,
        eps_d: a.eps_d,
        length: a.length,
        ..RpplAsked::new(Spelling::Flags, &a.load)
    };
    let done = asked.run()?;
    if a.json {
        print_json(&done.json())
    } else {
        print!("{done}");
        Ok(())
    }
}
