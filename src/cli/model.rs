//! `blastlab model rppl (--rho R --sigma0 S --eps-d E) [--length L] --load SPEC [--json]`

use super::{print_json, BadInput};
use blastlab::compare::answers::RpplAnswer;
use blastlab::error::Result;
use blastlab::physics::rppl::Rppl;
use blastlab::units::{parse_quantity, DENSITY, DIMENSIONLESS, PRESSURE};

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

/// The text output's first lines: the parsed quantities and the foam.
fn print_head(given: &super::Given, foam: &Rppl) {
    if let Some(g) = given.line() {
        println!("{g}");
    }
    println!(
        "RPPL foam rho {} kg/m3, sigma0 {:.4} MPa, eps_D {:.4}",
        foam.rho,
        foam.sigma0 / 1e6,
        foam.eps_d
    );
}

fn rppl(a: RpplArgs) -> Result<()> {
    let need = |v: &Option<String>, flag: &str| {
        v.clone()
            .ok_or_else(|| BadInput(format!("--{flag} is required (or --material)")))
    };
    let material = a
        .material
        .as_deref()
        .map(blastlab::bench::materials::resolve)
        .transpose()?;
    let mut given = super::Given::default();
    let foam = match &material {
        Some(m) => m.rppl,
        None => Rppl {
            rho: given.quantity("rho", &need(&a.rho, "rho")?, DENSITY, (1.0, 2e4))?,
            sigma0: given.quantity("sigma0", &need(&a.sigma0, "sigma0")?, PRESSURE, (1e3, 1e9))?,
            eps_d: parse_quantity(&need(&a.eps_d, "eps-d")?, DIMENSIONLESS)?,
        },
    };
    let load = blastlab::bench::load::parse(&a.load)?;
    let length = a
        .length
        .as_deref()
        .map(|l| given.quantity("length", l, blastlab::units::LENGTH, (1e-4, 10.0)))
        .transpose()?;
    let answer = blastlab::compare::answers::rppl(
        &foam,
        material.as_ref().and_then(|m| m.envelope.as_ref()),
        material.as_ref().map(|m| m.name.as_str()),
        &load,
        &a.load,
        length,
    )?;
    if a.json {
        return print_json(&answer.to_json());
    }
    let a = match answer {
        RpplAnswer::Rigid { peak_pa, sigma0_pa } => {
            print_head(&given, &foam);
            println!("  {}", RpplAnswer::rigid_note(peak_pa, sigma0_pa));
            return Ok(());
        }
        RpplAnswer::Compacts(a) => a,
    };
    let (c, e, t_stop, arrival, reflected) = (
        &a.compaction,
        &a.energies,
        a.t_stop_s,
        a.arrival,
        a.reflected_pa,
    );
    print_head(&given, &foam);
    println!(
        "  T_c {:.4} ms, u_fc {:.3} mm, L_cr {:.3} mm, v0 {:.2} m/s",
        c.t_c_s * 1e3,
        c.u_fc_m * 1e3,
        c.l_cr_m * 1e3,
        c.v0_m_s
    );
    match (length, arrival) {
        (Some(l), Some((t, v))) => {
            println!("  L = {:.1} mm < L_cr: the front reaches the substrate at {:.4} ms moving at {v:.2} m/s; the RPPL model does not apply", l * 1e3, t * 1e3);
            if let Some(r) = reflected {
                println!(
                    "  reflected stress at the substrate (Eq 5.7 on the envelope): {:.4} MPa",
                    r / 1e6
                );
            }
        }
        (Some(l), None) => println!(
            "  L = {:.1} mm >= L_cr: rectangular transmitted pulse of {:.4} MPa for {:.4} ms",
            l * 1e3,
            foam.sigma0 / 1e6,
            c.t_c_s * 1e3
        ),
        _ => {}
    }
    println!(
        "  energy (J/m2) at {:.4} ms: work {:.2}, kinetic {:.2}, under the shock chord {:.2}, quasi-static area {:.2}",
        t_stop * 1e3, e.work, e.kinetic, e.dissipated_chord, e.dissipated_quasistatic
    );
    Ok(())
}
