//! `blastlab model fv`: the finite-volume foam bar (seed Ch. 4).

use super::{print_json, BadInput};
use blastlab::error::{Failure, Result};
use blastlab::physics::fv::{self, Distal, Drive, Problem, Scheme};
use blastlab::physics::material::TensionOverride;
use blastlab::units::{
    parse_quantity, DIMENSIONLESS, LENGTH, MASS_PER_AREA, PRESSURE, TIME, VELOCITY,
};

#[derive(clap::Args)]
pub struct FvArgs {
    /// A material of the library with a load envelope (al-foam-351, duocel-258, cement-384,
    /// cement-480) or a material TOML file.
    #[arg(long)]
    material: String,
    /// Specimen length (e.g. 200mm).
    #[arg(long)]
    length: String,
    /// Number of cells, or `auto[:TOL]`: from 25 cells, doubled until the distal face's peak,
    /// impulse and arrival change by at most TOL (default 1%) over a doubling (at most 3200
    /// cells); the run kept is the last, with the cells used and the estimate printed.
    #[arg(long)]
    cells: String,
    /// Courant number, (0, 1].
    #[arg(long, default_value_t = 0.6, value_parser = super::unit_fraction)]
    cfl: f64,
    /// waf (second order, Eq 4.15) or godunov (first order).
    #[arg(long, default_value = "waf")]
    scheme: String,
    /// WAF limiter: vanleer (Eq 4.19) or superbee.
    #[arg(long, default_value = "vanleer")]
    limiter: String,
    /// The load at X = 0: step:P, steps:P1@t1,P2@t2,..., triangle:P0:T0,
    /// exponential:P0:T0, friedlander:P:Td:b, record:FILE:CHANNEL, csv:FILE,
    /// threat:CHARGE@STANDOFF[:BURST] (e.g. threat:100kg@20m).
    #[arg(long)]
    load: Option<String>,
    /// The distal end: fixed, free, or elastic:RHO:C (a semi-infinite substrate, e.g.
    /// elastic:2700kg/m3:5100m/s for the aluminium rod).
    #[arg(long, default_value = "fixed")]
    boundary: String,
    /// A rigid impactor at X = 0 instead of a load: M_PER_AREA:V (e.g. 320kg/m2:52.6m/s).
    #[arg(long)]
    impactor: Option<String>,
    /// The bar starts at rest uniformly stressed to this (on its elastic line or envelope).
    #[arg(long, default_value = "0")]
    initial_stress: String,
    /// End of the window (e.g. 10ms).
    #[arg(long)]
    t_end: String,
    /// Times of the profiles, comma separated (e.g. 0.1ms,0.2ms).
    #[arg(long)]
    profiles: Option<String>,
    /// Rows of an x-t field of stress and velocity (decimated to at most 500 columns).
    #[arg(long, default_value_t = 0)]
    xt: usize,
    /// The foam's tensile strength (e.g. 80kPa), in place of the material's
    /// (`pipelines/materials.toml`): an interface that would pull harder breaks, then carries
    /// compression only on contact (issue 29). `none`: the foam carries any tension (the
    /// seed's model).
    #[arg(long)]
    tensile_strength: Option<String>,
    /// The bond of the distal end to the substrate (the glue, e.g. 50kPa), in place of the
    /// material's (default: as strong as the foam).
    #[arg(long)]
    bond: Option<String>,
    /// Past this permanent strain a cell is crushed and holds no tension, in place of the
    /// material's (cement foams: 0.05).
    #[arg(long)]
    crushed_strain: Option<String>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    work: super::WorkFlags,
}

fn bad(m: impl Into<String>) -> Failure {
    BadInput(m.into()).into()
}

fn problem(a: &FvArgs, given: &mut super::Given) -> Result<Problem> {
    let (_, foam) = blastlab::bench::materials::fv_foam(&a.material)?;
    let scheme = Scheme::parse(&a.scheme, &a.limiter)?;
    let drive = match (&a.load, &a.impactor) {
        (Some(_), Some(_)) => return Err(bad("give --load or --impactor, not both")),
        (None, None) => return Err(bad("--load (or --impactor) is required")),
        (Some(l), None) => Drive::Pressure(blastlab::bench::load::parse(l)?),
        (None, Some(i)) => {
            let (m, v) = i
                .split_once(':')
                .ok_or_else(|| bad(format!("--impactor {i:?}: expected M_PER_AREA:V")))?;
            Drive::Impactor {
                mass_per_area: parse_quantity(m, MASS_PER_AREA)?,
                speed: parse_quantity(v, VELOCITY)?,
            }
        }
    };
    let profile_times = match &a.profiles {
        None => Vec::new(),
        Some(list) => list
            .split(',')
            .map(|t| parse_quantity(t.trim(), TIME))
            .collect::<Result<_, _>>()?,
    };
    let wish = TensionOverride {
        strength_pa: match a.tensile_strength.as_deref() {
            None => None,
            Some("none") => Some(f64::INFINITY),
            Some(t) => Some(given.quantity("tensile-strength", t, PRESSURE, (1.0, 1e9))?),
        },
        crushed_strain: a
            .crushed_strain
            .as_deref()
            .map(|e| given.quantity("crushed-strain", e, DIMENSIONLESS, (1e-6, 1.0)))
            .transpose()?,
        bond_pa: a
            .bond
            .as_deref()
            .map(|b| given.quantity("bond", b, PRESSURE, (1.0, 1e9)))
            .transpose()?,
    };
    let tension = foam.tension.with(&wish)?;
    if wish.crushed_strain.is_some() && !tension.strength_pa.is_finite() {
        return Err(bad(
            "--crushed-strain: this foam carries any tension (give --tensile-strength)",
        ));
    }
    let foam = foam.with_tension(tension);
    Ok(Problem {
        foam,
        length_m: given.quantity("length", &a.length, LENGTH, (1e-4, 10.0))?,
        cells: match super::cells_flag(&a.cells)? {
            blastlab::compare::FvCells::Fixed(n) => n,
            blastlab::compare::FvCells::Auto(_) => blastlab::compare::AUTO_START,
        },
        cfl: a.cfl,
        scheme,
        drive,
        distal: Distal::parse(&a.boundary)?,
        initial_stress: given.quantity(
            "initial-stress",
            &a.initial_stress,
            PRESSURE,
            (-1e9, 1e9),
        )?,
        t_end: given.quantity("t-end", &a.t_end, TIME, (1e-9, 10.0))?,
        profile_times,
        xt_rows: a.xt,
    })
}

/// The bar's separations, as a person reads them: how many; every opening at the distal end
/// (the foam letting go of the rod), then the five widest cracks (most openings are
/// hairlines that close within a few steps).
fn print_separations(seps: &[fv::solver::Separation], dropped: u64, length: f64) {
    let distal: Vec<_> = seps.iter().filter(|s| s.distal).collect();
    println!(
        "  separations: {} ({} at the distal end){}",
        seps.len() as u64 + dropped,
        distal.len(),
        if dropped > 0 {
            format!(", {dropped} past the first {} not kept", seps.len())
        } else {
            String::new()
        }
    );
    for s in fv::solver::Separation::notable(seps, 5) {
        let place = s.place(length, "the substrate");
        let closed = s.closed_s.map_or("still open at the end".to_string(), |c| {
            format!("closes at {:.4} ms", c * 1e3)
        });
        println!(
            "    {place}: opens at {:.4} ms, {closed}, widest {:.4} mm",
            s.opened_s * 1e3,
            s.max_gap_m * 1e3
        );
    }
}

pub fn run(a: FvArgs) -> Result<()> {
    let mut given = super::Given::default();
    let p = problem(&a, &mut given)?;
    // both kinds are the request's: outside the model, or beyond what a run may spend
    // the answer as JSON values is admitted with the run (its profiles and histories)
    if a.json {
        let last = match super::cells_flag(&a.cells)? {
            blastlab::compare::FvCells::Fixed(_) => p.clone(),
            blastlab::compare::FvCells::Auto(_) => {
                fv::refine::last_rung(&p, blastlab::compare::AUTO_MAX)
            }
        };
        fv::solver::admit_answer(&last, &a.work.limits())?;
    }
    let (sol, refined) = match super::cells_flag(&a.cells)? {
        blastlab::compare::FvCells::Fixed(_) => (fv::run_within(&p, &a.work.limits())?, None),
        blastlab::compare::FvCells::Auto(tol) => {
            let r = fv::refine::refine(
                &p,
                tol,
                blastlab::compare::AUTO_MAX,
                &a.work.limits(),
                fv::refine::distal_figures,
            )?;
            (r.solution, Some(r.doubling))
        }
    };
    let cells = refined.as_ref().map_or(p.cells, |d| d.cells);
    let e = sol.energy;
    let i = sol.impulse;
    let peak = blastlab::compare::answers::fv_peak(&sol);
    if !a.json {
        if let Some(g) = given.line() {
            println!("{g}");
        }
        println!(
            "finite-volume bar: {} m in {} cells, {} steps, {} cell updates ({:.3} s)",
            p.length_m, cells, sol.stats.steps, sol.stats.cell_updates, sol.stats.wall_s
        );
        if let Some(d) = &refined {
            println!(
                "  {}",
                d.describe("the distal face's peak, impulse and arrival")
            );
        }
        println!(
            "  transmitted: peak {:.4} MPa; impulse applied {:.4} Pa s, transmitted {:.4}, in the bar {:.4}",
            peak / 1e6,
            i.applied,
            i.transmitted,
            i.momentum_in_bar
        );
        println!(
            "  energy (J/m2): work {:.3}, kinetic {:.3}, elastic {:.3}, dissipated {:.3}, into the substrate {:.3}",
            e.work, e.kinetic, e.elastic, e.dissipated, e.transmitted
        );
        let pmax = sol.permanent_strain.iter().cloned().fold(0.0, f64::max);
        println!("  permanent strain: up to {pmax:.4}");
        if let Some(seps) = &sol.separations {
            print_separations(seps, sol.separations_dropped, p.length_m);
        }
        if let Some(pieces) = sol
            .pieces
            .as_deref()
            .filter(|p| p.len() > 1 || !p[0].on_substrate)
        {
            let off: Vec<_> = pieces.iter().filter(|p| !p.on_substrate).collect();
            println!(
                "  at the end: {} piece(s), {} off the substrate with momentum {:.4} Pa s and kinetic energy {:.3} J/m2",
                pieces.len(),
                off.len(),
                off.iter().map(|p| p.momentum_pa_s).sum::<f64>(),
                off.iter().map(|p| p.kinetic_j_m2).sum::<f64>()
            );
        }
        return Ok(());
    }
    let mut out = blastlab::compare::answers::fv_json(&a.material, &sol);
    if let Some(d) = &refined {
        out["refinement"] = serde_json::to_value(d)?;
    }
    print_json(&out)
}
