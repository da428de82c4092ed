//! `blastlab model euler`: a shock-tube Riemann problem by finite volumes against its exact
//! solution (seed Sec 3.5; Toro's tests).

use super::{print_json, BadInput};
use blastlab::error::{Failure, Result};
use blastlab::physics::exact::gas_riemann::{star, Prim};
use blastlab::physics::gas::euler::{self, GasScheme, Shock1d};
use blastlab::units::{parse_quantity, DENSITY, DIMENSIONLESS, LENGTH, PRESSURE, TIME, VELOCITY};
use serde_json::json;

#[derive(clap::Args)]
pub struct EulerArgs {
    /// The left state RHO,U,P (e.g. 1,0,1 or 1.2kg/m3,0m/s,100kPa).
    #[arg(long, allow_hyphen_values = true)]
    left: String,
    /// The right state RHO,U,P.
    #[arg(long, allow_hyphen_values = true)]
    right: String,
    /// Position of the initial discontinuity (default: the middle).
    #[arg(long)]
    x0: Option<String>,
    /// Length of the domain (default 1 m).
    #[arg(long, default_value = "1")]
    length: String,
    /// Ratio of specific heats.
    #[arg(long, default_value_t = 1.4, value_parser = super::finite_number)]
    gamma: f64,
    /// End time.
    #[arg(long)]
    t_end: String,
    /// Number of cells.
    #[arg(long)]
    cells: usize,
    /// Courant number.
    #[arg(long, default_value_t = 0.9, value_parser = super::unit_fraction)]
    cfl: f64,
    /// waf (SUPERBEE), godunov (exact) or roe.
    #[arg(long, default_value = "waf")]
    scheme: String,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    work: super::WorkFlags,
}

fn state(text: &str, gamma: f64, flag: &str) -> Result<Prim> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 3 {
        return Err(BadInput(format!("--{flag} {text:?}: expected RHO,U,P")).into());
    }
    Ok(Prim {
        rho: parse_quantity(parts[0], DENSITY)?,
        u: parse_quantity(parts[1], VELOCITY)?,
        p: parse_quantity(parts[2], PRESSURE)?,
        gamma,
    })
}

pub fn run(a: EulerArgs) -> Result<()> {
    let bad = |m: String| Failure::from(BadInput(m));
    let gamma = parse_quantity(&a.gamma.to_string(), DIMENSIONLESS)?;
    let left = state(&a.left, gamma, "left")?;
    let right = state(&a.right, gamma, "right")?;
    let mut given = blastlab::request::Given::new(blastlab::request::Spelling::Flags);
    let length = given.quantity(
        blastlab::request::Key::Length,
        &a.length,
        LENGTH,
        (1e-6, 1e4),
    )?;
    let x0 = match &a.x0 {
        Some(x) => parse_quantity(x, LENGTH)?,
        None => 0.5 * length,
    };
    let scheme = match a.scheme.as_str() {
        "waf" => GasScheme::Waf,
        "godunov" => GasScheme::Godunov,
        "roe" => GasScheme::Roe,
        s => return Err(bad(format!("--scheme {s:?}: expected waf, godunov or roe"))),
    };
    let p = Shock1d {
        left,
        right,
        x0,
        length,
        cells: a.cells,
        cfl: a.cfl,
        t_end: given.quantity(blastlab::request::Key::TEnd, &a.t_end, TIME, (1e-12, 1e3))?,
        scheme,
    };
    let st = star(&left, &right)?;
    let sol = euler::run_within(&p, &a.work.limits())?;
    let e = euler::l1_error(&p, &sol)?;
    if !a.json {
        if let Some(g) = given.line() {
            println!("{g}");
        }
        println!(
            "exact star state: p* {:.6e} Pa, u* {:.6} m/s, rho*L {:.6}, rho*R {:.6} kg/m3",
            st.p, st.u, st.rho_l, st.rho_r
        );
        println!(
            "{} cells, {} steps: L1 error rho {:.4e}, u {:.4e}, p {:.4e}",
            p.cells, sol.steps, e[0], e[1], e[2]
        );
        return Ok(());
    }
    print_json(&json!({
        "exact": {"p_star": st.p, "u_star": st.u, "rho_star_l": st.rho_l, "rho_star_r": st.rho_r},
        "x_m": sol.x_m,
        "rho": sol.w.iter().map(|w| w.rho).collect::<Vec<_>>(),
        "u": sol.w.iter().map(|w| w.u).collect::<Vec<_>>(),
        "p": sol.w.iter().map(|w| w.p).collect::<Vec<_>>(),
        "l1_error": {"rho": e[0], "u": e[1], "p": e[2]},
        "stats": {"steps": sol.steps, "positivity_fixes": sol.positivity_fixes},
    }))
}
