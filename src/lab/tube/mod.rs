//! A shock tube as the user describes it (`--driver GAS:P:LENGTH[:T]`, `--driven ...`,
//! `--nozzle D1:D2:LEN`, cells, scheme): parsed with units and built into the Lagrangian
//! tube of [`crate::physics::gas::lagrangian`] with its ideal theory beside it. Shared by
//! `blastlab tube`, `blastlab fsi --tube` and the twin's scenarios.

use crate::physics::exact::ideal_tube::{gas, ideal, rarefaction_arrival, Gas, IdealTube, GASES};
use crate::physics::gas::lagrangian::{Area, Column, LeftEnd, Tube, TubeScheme};
use crate::units::{parse_quantity, LENGTH, PRESSURE, TEMPERATURE};

pub mod end_wall;
pub mod matching;

/// The tube: what `blastlab tube` and `blastlab fsi --tube` share.
// the field docs are the command's help (`[:T]` is an optional part there, not a link)
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(clap::Args, Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TubeSpec {
    /// Driver section GAS:P:LENGTH[:T] (gas: air, helium, nitrogen, argon; T default
    /// 293.15 K), e.g. helium:10bar:2m.
    #[arg(long)]
    pub driver: String,
    /// Driven section GAS:P:LENGTH[:T], e.g. air:1bar:1.5m.
    #[arg(long)]
    pub driven: String,
    /// The driver-to-driven nozzle D1:D2:LEN (driver and driven inner diameters, length),
    /// e.g. 8.9cm:4.5cm:20cm (the seed's tube). It sits between the diaphragm and the
    /// driven section and holds driven gas; pressures are per area of the driven section.
    #[arg(long)]
    pub nozzle: Option<String>,
    /// Cells over the whole tube.
    #[arg(long, default_value_t = 2000)]
    #[serde(default = "default_cells")]
    pub cells: usize,
    /// The flux: waf (TVD WAF with SUPERBEE, second order) or godunov (first order).
    #[arg(long, default_value = "waf")]
    #[serde(default = "default_scheme")]
    pub scheme: String,
}

fn default_cells() -> usize {
    2000
}

fn default_scheme() -> String {
    "waf".into()
}

/// A tube ready to run, with what the reports need.
pub struct BuiltTube {
    pub tube: Tube,
    pub ideal: IdealTube,
    /// Driver, nozzle and driven lengths.
    pub l4: f64,
    pub ln: f64,
    pub l1: f64,
    pub driven: Gas,
    pub p1: f64,
    pub t1: f64,
    pub rarefaction_arrival_s: Option<f64>,
}

impl BuiltTube {
    /// Position of the target end from the driver's back wall.
    pub fn end_m(&self) -> f64 {
        self.l4 + self.ln + self.l1
    }
    /// The incident shock's transit time of the nozzle and driven section (ideal speed).
    pub fn arrival_s(&self) -> f64 {
        let a1 = (self.driven.gamma * self.driven.r * self.t1).sqrt();
        (self.ln + self.l1) / (self.ideal.shock_mach * a1)
    }
}

/// Why a tube cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum TubeSpecError {
    #[error("--{flag} {text:?}: {problem}")]
    Invalid {
        flag: &'static str,
        text: String,
        problem: String,
    },
    #[error(transparent)]
    Unit(#[from] crate::units::UnitError),
    /// `--FLAG TEXT` holds a quantity that does not parse (the cause: the unit parser's).
    #[error("--{flag} {text:?}: {source}")]
    Quantity {
        flag: &'static str,
        text: String,
        #[source]
        source: Box<crate::units::UnitError>,
    },
    /// `--match threat:...` names a threat the blast fits refuse.
    #[error("--{flag} {text:?}: {source}")]
    Threat {
        flag: &'static str,
        text: String,
        #[source]
        source: Box<crate::physics::blast::BlastError>,
    },
}

impl crate::error::Blame for TubeSpecError {
    /// Every tube error is the user's input.
    fn is_bad_input(&self) -> bool {
        true
    }
}

fn bad(flag: &'static str, text: &str, problem: impl Into<String>) -> TubeSpecError {
    TubeSpecError::Invalid {
        flag,
        text: text.to_string(),
        problem: problem.into(),
    }
}

fn section(text: &str, flag: &'static str) -> Result<(Gas, f64, f64, f64), TubeSpecError> {
    let parts: Vec<&str> = text.split(':').collect();
    if !(parts.len() == 3 || parts.len() == 4) {
        return Err(bad(flag, text, "expected GAS:P:LENGTH[:T]"));
    }
    let g = gas(parts[0]).ok_or_else(|| {
        let known: Vec<&str> = GASES.iter().map(|g| g.name).collect();
        bad(
            flag,
            text,
            format!("unknown gas {:?} (known: {})", parts[0], known.join(", ")),
        )
    })?;
    let p = parse_quantity(parts[1], PRESSURE)?;
    let len = parse_quantity(parts[2], LENGTH)?;
    let t = match parts.get(3) {
        Some(t) => parse_quantity(t, TEMPERATURE)?,
        None => 293.15,
    };
    if !(p > 0.0 && len > 0.0 && t > 0.0 && p.is_finite() && len.is_finite() && t.is_finite()) {
        return Err(bad(
            flag,
            text,
            "pressure, length and temperature must be positive",
        ));
    }
    Ok((g, p, len, t))
}

impl TubeSpec {
    pub fn build(&self) -> Result<BuiltTube, TubeSpecError> {
        self.build_with(None, None)
    }

    /// The driver section as given: gas, pressure, length, temperature.
    pub fn driver_section(&self) -> Result<(Gas, f64, f64, f64), TubeSpecError> {
        section(&self.driver, "driver")
    }

    /// The driven section as given: gas, pressure, length, temperature.
    pub fn driven_section(&self) -> Result<(Gas, f64, f64, f64), TubeSpecError> {
        section(&self.driven, "driven")
    }

    /// The flags of `blastlab tube` that build this tube with the driver's pressure and
    /// length replaced: what a planner prints as the shot ([`matching`]). Every choice that
    /// shapes the run is carried (the nozzle, and the cells and the scheme where not the
    /// defaults), so the command fired as printed builds the tube the planner ran (issue 49:
    /// the shot printed without its nozzle gave 0.72 MPa for 1.3). The pressure is printed
    /// in bar to 1 Pa and the length in m to 0.01 mm, the steps the planner's runs are
    /// made at ([`matching::printable`]).
    pub fn command_with(&self, driver_pa: f64, driver_m: f64) -> Result<String, TubeSpecError> {
        let (g4, _, _, t4) = self.driver_section()?;
        let temperature = if (t4 - 293.15).abs() > 1e-9 {
            format!(":{t4}K")
        } else {
            String::new()
        };
        let mut flags = format!(
            "--driver {}:{:.5}bar:{:.5}m{temperature} --driven {}",
            g4.name,
            driver_pa / 1e5,
            driver_m,
            self.driven
        );
        if let Some(n) = &self.nozzle {
            flags.push_str(&format!(" --nozzle {n}"));
        }
        if self.cells != default_cells() {
            flags.push_str(&format!(" --cells {}", self.cells));
        }
        if self.scheme != default_scheme() {
            flags.push_str(&format!(" --scheme {}", self.scheme));
        }
        Ok(flags)
    }

    /// The tube with the driver's pressure and length replaced (a shot planned within the
    /// lab's tube, [`matching`]).
    pub fn build_with(
        &self,
        driver_pa: Option<f64>,
        driver_m: Option<f64>,
    ) -> Result<BuiltTube, TubeSpecError> {
        let (g4, p4, l4, t4) = section(&self.driver, "driver")?;
        let (p4, l4) = (driver_pa.unwrap_or(p4), driver_m.unwrap_or(l4));
        let (g1, p1, l1, t1) = section(&self.driven, "driven")?;
        let id = ideal(g4, p4, t4, g1, p1, t1).ok_or_else(|| {
            bad(
                "driver",
                &self.driver,
                format!("the driver pressure ({p4} Pa) must exceed the driven one ({p1} Pa)"),
            )
        })?;
        let scheme = match self.scheme.as_str() {
            "waf" => TubeScheme::Waf,
            "godunov" => TubeScheme::Godunov,
            s => return Err(bad("scheme", s, "expected waf or godunov")),
        };
        if self.cells < 30 || self.cells > 1_000_000 {
            return Err(bad("cells", &self.cells.to_string(), "30 to 1000000"));
        }
        let (area, ln) = match &self.nozzle {
            None => (Area::Uniform, 0.0),
            Some(text) => {
                let parts: Vec<&str> = text.split(':').collect();
                if parts.len() != 3 {
                    return Err(bad("nozzle", text, "expected D1:D2:LEN"));
                }
                let d1 = parse_quantity(parts[0], LENGTH)?;
                let d2 = parse_quantity(parts[1], LENGTH)?;
                let ln = parse_quantity(parts[2], LENGTH)?;
                if !(d1 > 0.0 && d2 > 0.0 && ln > 0.0 && (d1 / d2).is_finite() && ln.is_finite()) {
                    return Err(bad("nozzle", text, "diameters and length must be positive"));
                }
                (
                    Area::Nozzle {
                        start_m: l4,
                        length_m: ln,
                        ratio: d1 / d2,
                    },
                    ln,
                )
            }
        };
        let total = l4 + ln + l1;
        let share = |l: f64| ((self.cells as f64 * l / total).round() as usize).max(10);
        let (n4, nn) = (share(l4), if ln > 0.0 { share(ln) } else { 0 });
        let n1 = self.cells.saturating_sub(n4 + nn).max(10);
        let driven = g1.at_rest(p1, t1);
        let mut parts = vec![(g4.at_rest(p4, t4), l4, n4)];
        if nn > 0 {
            parts.push((driven, ln, nn));
        }
        parts.push((driven, l1, n1));
        Ok(BuiltTube {
            tube: Tube {
                column: Column::sections(&parts),
                area,
                scheme,
                cfl: 0.9,
                left: LeftEnd::Wall,
            },
            ideal: id,
            l4,
            ln,
            l1,
            driven: g1,
            p1,
            t1,
            rarefaction_arrival_s: rarefaction_arrival(g4, p4, t4, l4, g1, p1, t1, ln + l1),
        })
    }
}
