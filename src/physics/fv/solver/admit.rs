//! What a run will cost before it starts: the fastest wave and so the steps (Eq 4.14's
//! CFL condition), the cell updates and the bytes of its answer, checked against the
//! limits ([`crate::physics::work`]) with the problem's own checks, so a run that would
//! take minutes or gigabytes is refused up front.

use super::*;

/// The fastest wave a run of `p` can carry (m/s): the elastic one, the unloading wave of the
/// initial state, or the compacted foam's under the load's peak (the envelope stiffens
/// without bound towards densification, so a large stress makes the step tiny).
fn fastest_wave(p: &Problem) -> f64 {
    let f = &p.foam;
    let init = f.state_at(p.initial_stress);
    let peak = match &p.drive {
        Drive::Pressure(load) => load.peak(),
        // an impactor's stress is the foam's impedance times its speed at most
        Drive::Impactor { speed, .. } => f.rho0 * f.a_e * speed.abs(),
        // a bar's face carries at most twice its incident wave (a rigid specimen)
        Drive::Bar {
            incident,
            area_ratio,
            ..
        } => 2.0 * area_ratio * incident.peak(),
    };
    let loaded = f.state_at(peak.max(p.initial_stress).max(0.0));
    let speed = |e_u: f64| (e_u / f.rho0).sqrt();
    f.a_e.max(speed(init.e_u)).max(speed(loaded.e_u))
}

/// The work and memory of a run of `p`: cell updates at the fastest wave's step
/// (`fastest_wave`), four f64 per step of history, three per x-t cell and per profile cell.
pub fn estimate(p: &Problem) -> (f64, f64) {
    let steps = estimated_steps(p);
    let updates = steps * p.cells as f64;
    let cols = p.cells.min(500) as f64;
    let bytes = 8.0
        * (4.0 * steps
            + 3.0 * p.xt_rows as f64 * cols
            + 3.0 * p.profile_times.len() as f64 * p.cells as f64
            + 40.0 * p.cells as f64);
    (updates, bytes)
}

/// The steps of a run of `p` at the fastest wave's step ([`estimate`]).
fn estimated_steps(p: &Problem) -> f64 {
    let dx = p.length_m / p.cells as f64;
    p.t_end * fastest_wave(p) / (p.cfl * dx)
}

/// Bytes a run's answer takes as JSON values (`model fv --json`, the Python package's dict):
/// every number of the histories (four a step), the profiles (three a cell) and the x-t
/// field (three a cell of at most 500 columns) held as a `serde_json::Value`, its text and
/// the growth of both: ~200 bytes a number (measured: 1.19 GB at the peak for 6.2 M numbers,
/// `model fv --cells 1000 --profiles` x 2000 --json; 110 MB without --json). Issue 49: 9999
/// profiles of 3000 cells passed the 2 GB check, and the interpreter grew to 18 GB.
pub fn answer_bytes(p: &Problem) -> f64 {
    let cols = p.cells.min(500) as f64;
    let numbers = 4.0 * estimated_steps(p)
        + 3.0 * p.profile_times.len() as f64 * p.cells as f64
        + 3.0 * p.xt_rows as f64 * cols;
    200.0 * numbers
}

/// Admit the answer of a run of `p` as JSON values ([`answer_bytes`]) beside the run's own
/// memory ([`estimate`]), or refuse it before it starts.
pub fn admit_answer(p: &Problem, limits: &Limits) -> Result<(), FvError> {
    let (updates, bytes) = estimate(p);
    admit(
        &format!(
            "a finite-volume run of {} cells over {} s with its answer as JSON ({} profiles)",
            p.cells,
            p.t_end,
            p.profile_times.len()
        ),
        updates,
        bytes + answer_bytes(p),
        limits,
        "use fewer profiles, fewer cells, fewer x-t rows or a shorter window",
    )?;
    Ok(())
}

pub(super) fn check(p: &Problem, limits: &Limits) -> Result<(), FvError> {
    let bad = |what: &'static str, expected: &'static str, got: String| {
        Err(FvError::from(Setting {
            what,
            expected,
            got,
        }))
    };
    if !(p.length_m.is_finite() && p.length_m > 0.0) {
        return bad("the length", "positive", format!("{} m", p.length_m));
    }
    if p.cells < 2 {
        return bad("the number of cells", "at least 2", p.cells.to_string());
    }
    if !(p.cfl > 0.0 && p.cfl <= 1.0) {
        return bad("the CFL number", "in (0, 1]", p.cfl.to_string());
    }
    p.foam.tension.check()?;
    if !(p.t_end.is_finite() && p.t_end > 0.0) {
        return bad("the end time", "positive", format!("{} s", p.t_end));
    }
    if !p.initial_stress.is_finite() {
        return bad(
            "the initial stress",
            "finite",
            format!("{} Pa", p.initial_stress),
        );
    }
    // a bar may not start pulled past what its foam holds in tension (issue 49: -100 kPa
    // was accepted past cement-384's 57.6 kPa and pulled the rod)
    let holds = p.foam.tension.bond_strength(p.foam.tension.strength_pa);
    if p.initial_stress < -holds {
        return bad(
            "the initial stress",
            "no more tension than the foam's tensile strength and its bond",
            format!("{} Pa with a strength of {} Pa", p.initial_stress, holds),
        );
    }
    for &t in &p.profile_times {
        if !(t >= 0.0 && t <= p.t_end) {
            return bad(
                "a profile time",
                "in [0, t_end]",
                format!("{t} s with t_end = {} s", p.t_end),
            );
        }
    }
    match p.distal {
        Distal::Free if p.initial_stress != 0.0 => {
            return bad(
                "the initial stress of a bar with a free end",
                "zero (a free end cannot hold it; use a fixed or elastic end)",
                format!("{} Pa", p.initial_stress),
            )
        }
        Distal::Elastic { rho, c } if !(rho > 0.0 && c > 0.0 && (rho * c).is_finite()) => {
            return bad(
                "an elastic substrate's density and wave speed",
                "positive",
                format!("{rho} kg/m^3, {c} m/s"),
            )
        }
        _ => {}
    }
    if let Drive::Impactor {
        mass_per_area,
        speed,
    } = p.drive
    {
        if !(mass_per_area > 0.0 && mass_per_area.is_finite() && speed.is_finite()) {
            return bad(
                "an impactor's mass per area and speed",
                "positive and finite",
                format!("{mass_per_area} kg/m^2, {speed} m/s"),
            );
        }
    }
    if let Drive::Bar {
        rho_c, area_ratio, ..
    } = p.drive
    {
        if !(rho_c > 0.0 && rho_c.is_finite() && area_ratio > 0.0 && area_ratio.is_finite()) {
            return bad(
                "an incident bar's impedance and area ratio",
                "positive and finite",
                format!("{rho_c} Pa s/m, {area_ratio}"),
            );
        }
    }
    // a run the machine cannot finish is refused up front
    let (updates, bytes) = estimate(p);
    admit(
        &format!(
            "a finite-volume run of {} cells over {} s",
            p.cells, p.t_end
        ),
        updates,
        bytes,
        limits,
        "use fewer cells, a shorter window, fewer x-t rows or a smaller initial stress",
    )?;
    Ok(())
}
