//! `blastlab model fv`: the finite-volume foam bar (seed Ch. 4).

use super::print_json;
use blastlab::error::Result;
use blastlab::request::{FvAsked, Spelling};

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

pub fn run(a: FvArgs) -> Result<()> {
    let asked = FvAsked {
        load: a.load,
        impactor: a.impactor,
        cfl: a.cfl,
        scheme: a.scheme,
        limiter: a.limiter,
        boundary: a.boundary,
        initial_stress: Some(a.initial_stress),
        t_end: a.t_end,
        profiles: a
            .profiles
            .map_or_else(Vec::new, |l| l.split(',').map(str::to_string).collect()),
        xt: a.xt,
        tensile_strength: a.tensile_strength,
        bond: a.bond,
        crushed_strain: a.crushed_strain,
        limits: a.work.limits(),
        answer: a.json,
        ..FvAsked::new(Spelling::Flags, &a.material, &a.length, &a.cells)
    };
    let done = asked.job()?.run()?;
    if a.json {
        print_json(&done.json()?)
    } else {
        print!("{done}");
        Ok(())
    }
}
