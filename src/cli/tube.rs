//! `blastlab tube`: the shot plan. Ideal shock-tube theory and the numerical tube (closed at
//! both ends, constant section, Lagrangian finite volumes with a gas per cell) with pressure
//! histories at gauges given by their distance from the target end.

use super::{print_json, BadInput};
use crate::physics::gas::ideal_tube::{gas, ideal, Gas, GASES};
use crate::physics::gas::lagrangian::{run_with_gauges, Column};
use crate::units::{parse_quantity, LENGTH, PRESSURE, TEMPERATURE, TIME};
use serde_json::json;

#[derive(clap::Args)]
pub struct TubeArgs {
    /// Driver section GAS:P:LENGTH[:T] (gas: air, helium, nitrogen, argon; T default
    /// 293.15 K), e.g. helium:10bar:2m.
    #[arg(long)]
    driver: String,
    /// Driven section GAS:P:LENGTH[:T], e.g. air:1bar:1.5m.
    #[arg(long)]
    driven: String,
    /// The driver-to-driven nozzle D1:D2:LEN (not modelled yet: refused).
    #[arg(long)]
    nozzle: Option<String>,
    /// A gauge NAME:DIST, DIST from the target end (repeatable; default P1:0mm and P2:45mm).
    #[arg(long)]
    gauge: Vec<String>,
    /// End of the window (default: 1.5 times the incident shock's transit of the driven
    /// section).
    #[arg(long)]
    t_end: Option<String>,
    /// Cells over the whole tube.
    #[arg(long, default_value_t = 2000)]
    cells: usize,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

fn bad(m: String) -> anyhow::Error {
    BadInput(m).into()
}

fn section(text: &str, flag: &str) -> anyhow::Result<(Gas, f64, f64, f64)> {
    let parts: Vec<&str> = text.split(':').collect();
    if !(parts.len() == 3 || parts.len() == 4) {
        return Err(bad(format!("--{flag} {text:?}: expected GAS:P:LENGTH[:T]")));
    }
    let g = gas(parts[0]).ok_or_else(|| {
        let known: Vec<&str> = GASES.iter().map(|g| g.name).collect();
        bad(format!(
            "--{flag} {text:?}: unknown gas {:?} (known: {})",
            parts[0],
            known.join(", ")
        ))
    })?;
    let p = parse_quantity(parts[1], PRESSURE)?;
    let len = parse_quantity(parts[2], LENGTH)?;
    let t = match parts.get(3) {
        Some(t) => parse_quantity(t, TEMPERATURE)?,
        None => 293.15,
    };
    if !(p > 0.0 && len > 0.0 && t > 0.0) {
        return Err(bad(format!(
            "--{flag} {text:?}: pressure, length and temperature must be positive"
        )));
    }
    Ok((g, p, len, t))
}

pub fn run(a: TubeArgs) -> anyhow::Result<()> {
    if let Some(n) = &a.nozzle {
        return Err(bad(format!(
            "--nozzle {n:?}: the area change is not modelled yet; the tube is of constant section"
        )));
    }
    let (g4, p4, l4, t4) = section(&a.driver, "driver")?;
    let (g1, p1, l1, t1) = section(&a.driven, "driven")?;
    let id = ideal(g4, p4, t4, g1, p1, t1).ok_or_else(|| {
        bad(format!(
            "the driver pressure ({p4} Pa) must exceed the driven one ({p1} Pa)"
        ))
    })?;
    let gauges: Vec<(String, f64)> = if a.gauge.is_empty() {
        vec![("P1".into(), 0.0), ("P2".into(), 0.045)]
    } else {
        a.gauge
            .iter()
            .map(|g| {
                let (name, d) = g
                    .split_once(':')
                    .ok_or_else(|| bad(format!("--gauge {g:?}: expected NAME:DIST")))?;
                let d = parse_quantity(d, LENGTH)?;
                if !(0.0..=l1).contains(&d) {
                    return Err(bad(format!(
                        "--gauge {g:?}: must lie in the driven section (0 to {l1} m from the end)"
                    )));
                }
                Ok((name.to_string(), d))
            })
            .collect::<anyhow::Result<_>>()?
    };
    if a.cells < 20 {
        return Err(bad(format!("--cells {}: at least 20", a.cells)));
    }
    let a1 = (g1.gamma * g1.r * t1).sqrt();
    let arrival = l1 / (id.shock_mach * a1);
    let t_end = match &a.t_end {
        Some(t) => parse_quantity(t, TIME)?,
        None => 1.5 * arrival,
    };
    if t_end.is_nan() || t_end <= 0.0 {
        return Err(bad("--t-end must be positive".to_string()));
    }
    let n4 = ((a.cells as f64 * l4 / (l4 + l1)).round() as usize).clamp(10, a.cells - 10);
    let col = Column::sections(&[
        (g4.at_rest(p4, t4), l4, n4),
        (g1.at_rest(p1, t1), l1, a.cells - n4),
    ]);
    let positions: Vec<f64> = gauges.iter().map(|(_, d)| l4 + l1 - d).collect();
    let r = run_with_gauges(col, t_end, 0.9, &positions).map_err(|e| bad(e.to_string()))?;
    // at the target end: peak, positive phase (above p1 from the first rise) and its impulse
    let mut t_prev = 0.0;
    let (mut peak, mut start, mut stop, mut impulse) = (p1, None, None, 0.0);
    for (&t, &p) in r.t_s.iter().zip(&r.end_pa) {
        let over = p - p1;
        if start.is_none() && over > 0.01 * (id.p5_pa - p1) {
            start = Some(t);
        }
        if start.is_some() && stop.is_none() {
            if over <= 0.0 {
                stop = Some(t);
            } else {
                impulse += over * (t - t_prev);
            }
        }
        peak = peak.max(p);
        t_prev = t;
    }
    let duration = start.map(|s| stop.unwrap_or(t_end) - s);
    let mut gj = serde_json::Map::new();
    for (k, (name, _)) in gauges.iter().enumerate() {
        gj.insert(name.clone(), json!({"t_s": r.t_s, "pa": r.gauge_pa[k]}));
    }
    let out = json!({
        "ideal": {"shock_mach": id.shock_mach, "p2_pa": id.p2_pa, "u2_m_s": id.u2_m_s, "t2_k": id.t2_k, "p5_pa": id.p5_pa},
        "gauges": gj,
        "peak_reflected_pa": peak,
        "positive_duration_s": duration,
        "positive_phase_complete": stop.is_some(),
        "impulse_pa_s": impulse,
        "stats": {"cells": a.cells, "steps": r.steps, "t_end_s": t_end},
    });
    if a.json {
        return print_json(&out);
    }
    println!(
        "ideal: Ms {:.4}, p2 {:.4} MPa, u2 {:.1} m/s, T2 {:.1} K, p5 {:.4} MPa",
        id.shock_mach,
        id.p2_pa / 1e6,
        id.u2_m_s,
        id.t2_k,
        id.p5_pa / 1e6
    );
    println!(
        "numerical ({} cells, {} steps, to {:.3} ms): peak reflected {:.4} MPa, positive phase {}, impulse {:.2} Pa s",
        a.cells,
        r.steps,
        t_end * 1e3,
        peak / 1e6,
        match (duration, stop) {
            (Some(d), Some(_)) => format!("{:.3} ms", d * 1e3),
            (Some(d), None) => format!("> {:.3} ms (still positive at the window's end)", d * 1e3),
            _ => "none in the window".to_string(),
        },
        impulse
    );
    Ok(())
}
