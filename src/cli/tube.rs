//! `blastlab tube`: the shot plan. Ideal shock-tube theory and the numerical tube (closed at
//! both ends, Lagrangian finite volumes with a gas per cell, the driver-to-driven nozzle as a
//! quasi-1-D contraction) with pressure histories at gauges given by their distance from the
//! target end.

use super::print_json;
use blastlab::error::Result;
pub use blastlab::lab::tube::TubeSpec;
use blastlab::request::{Spelling, TubeAsked, TubeJob};

#[derive(clap::Args)]
pub struct TubeArgs {
    #[command(flatten)]
    tube: TubeSpec,
    /// A gauge NAME:DIST, DIST from the target end (repeatable; default P1:0mm and P2:45mm).
    #[arg(long)]
    gauge: Vec<String>,
    /// End of the window (default: 1.5 times the incident shock's transit of the driven
    /// section).
    #[arg(long)]
    t_end: Option<String>,
    /// Sampling rate of the reported gauge histories: each sample is the mean pressure over
    /// its interval, as a DAQ's anti-aliased record would hold it (the seed's 625 kHz).
    #[arg(long, default_value = "625kHz")]
    rate: String,
    /// Find the shot that stands for a target within this tube: threat:CHARGE@STANDOFF[:BURST]
    /// or P:I[:W] (a reflected overpressure, its impulse, the window it counts over; e.g.
    /// 1.3MPa:2.7kPa.s). --driver then gives the gas, the largest pressure and the longest
    /// length; the driven section is taken as it is.
    #[arg(long = "match", allow_hyphen_values = true)]
    target: Option<String>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    work: super::WorkFlags,
}

pub fn run_cli(a: TubeArgs) -> Result<()> {
    let json = a.json;
    let asked = TubeAsked {
        gauges: a.gauge,
        t_end: a.t_end,
        rate: a.rate,
        target: a.target,
        limits: a.work.limits(),
        answer: json,
        ..TubeAsked::new(Spelling::Flags, a.tube)
    };
    let listener = super::progress::listener(json);
    match asked.job()? {
        TubeJob::Match(job) => {
            let done = listener.phase("tube match", || job.run())?;
            if json {
                return print_json(&done.json()?);
            }
            print!("{done}");
        }
        TubeJob::Run(job) => {
            let done = listener.phase("tube", || job.run())?;
            if json {
                return print_json(&done.json());
            }
            print!("{done}");
        }
    }
    Ok(())
}
