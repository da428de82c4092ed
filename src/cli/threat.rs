//! `blastlab threat CHARGE@STANDOFF`: the Kingery-Bulmash blast of a threat at a face and the
//! reflected pulse that stands for it (`physics::blast`).

use super::{print_json, BadInput};
use blastlab::error::Result;
use blastlab::physics::blast::{Burst, Threat};
use blastlab::report::threat_text::ThreatAnswer;

#[derive(clap::Args)]
pub struct Args {
    /// The charge and its standoff: MASS[-EXPLOSIVE]@DISTANCE, e.g. 100kg@20m, 5kg-C4@3m,
    /// 220lb@50ft (TNT unless named).
    #[arg(allow_hyphen_values = true)]
    spec: String,
    /// surface (a hemispherical charge on the ground) or free-air (a sphere far from any
    /// surface).
    #[arg(long, default_value = "surface")]
    burst: String,
    /// The explosive, when not named in the spec (TNT, C-4, Composition B, PETN, Pentolite,
    /// H-6, Tritonal).
    #[arg(long)]
    explosive: Option<String>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

/// The burst named on the command line.
pub fn burst(text: &str) -> Result<Burst, BadInput> {
    Burst::parse(text)
        .ok_or_else(|| BadInput(format!("--burst {text:?}: expected surface or free-air")))
}

pub fn run(a: Args) -> Result<()> {
    let t = Threat::parse_naming(&a.spec, burst(&a.burst)?, a.explosive.as_deref())?;
    let answer = ThreatAnswer::of(t)?;
    if a.json {
        return print_json(&answer.json());
    }
    print!("{answer}");
    Ok(())
}
