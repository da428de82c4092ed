//! A model run as text: what `blastlab model fv` and `blastlab model rppl` print (the CLI
//! prints this and nothing of its own), the same values as their `--json`.

#![warn(missing_docs)]

use crate::compare::answers::{fv_peak, RpplAnswer};
use crate::physics::fv::refine::Doubling;
use crate::physics::fv::solver::{Separation, Solution};
use crate::physics::rppl::Rppl;

/// The finite-volume run `sol` of a bar `length_m` long in `cells` cells as a person reads
/// it: its size and cost, how `--cells auto` found the cells, the transmitted peak and the
/// impulse and energy budgets, the permanent strain, the separations and the pieces left.
pub fn fv(sol: &Solution, length_m: f64, cells: usize, refined: Option<&Doubling>) -> String {
    let mut o = String::new();
    let (e, i) = (sol.energy, sol.impulse);
    say!(
        o,
        "finite-volume bar: {} m in {} cells, {} steps, {} cell updates ({:.3} s)",
        length_m,
        cells,
        sol.stats.steps,
        sol.stats.cell_updates,
        sol.stats.wall_s
    );
    if let Some(d) = refined {
        say!(
            o,
            "  {}",
            d.describe("the distal face's peak, impulse and arrival")
        );
    }
    say!(
        o,
        "  transmitted: peak {:.4} MPa; impulse applied {:.4} Pa s, transmitted {:.4}, in the bar {:.4}",
        fv_peak(sol) / 1e6,
        i.applied,
        i.transmitted,
        i.momentum_in_bar
    );
    say!(
        o,
        "  energy (J/m2): work {:.3}, kinetic {:.3}, elastic {:.3}, dissipated {:.3}, into the substrate {:.3}",
        e.work,
        e.kinetic,
        e.elastic,
        e.dissipated,
        e.transmitted
    );
    let pmax = sol.permanent_strain.iter().cloned().fold(0.0, f64::max);
    say!(o, "  permanent strain: up to {pmax:.4}");
    if let Some(seps) = &sol.separations {
        separations(&mut o, seps, sol.separations_dropped, length_m);
    }
    if let Some(pieces) = sol
        .pieces
        .as_deref()
        .filter(|p| p.len() > 1 || !p[0].on_substrate)
    {
        let off: Vec<_> = pieces.iter().filter(|p| !p.on_substrate).collect();
        say!(
            o,
            "  at the end: {} piece(s), {} off the substrate with momentum {:.4} Pa s and kinetic energy {:.3} J/m2",
            pieces.len(),
            off.len(),
            off.iter().map(|p| p.momentum_pa_s).sum::<f64>(),
            off.iter().map(|p| p.kinetic_j_m2).sum::<f64>()
        );
    }
    o
}

/// The bar's separations, as a person reads them: how many; every opening at the distal end
/// (the foam letting go of the rod), then the five widest cracks (most openings are
/// hairlines that close within a few steps).
fn separations(o: &mut String, seps: &[Separation], dropped: u64, length: f64) {
    let distal = seps.iter().filter(|s| s.distal).count();
    say!(
        o,
        "  separations: {} ({} at the distal end){}",
        seps.len() as u64 + dropped,
        distal,
        if dropped > 0 {
            format!(", {dropped} past the first {} not kept", seps.len())
        } else {
            String::new()
        }
    );
    for s in Separation::notable(seps, 5) {
        let place = s.place(length, "the substrate");
        let closed = s.closed_s.map_or("still open at the end".to_string(), |c| {
            format!("closes at {:.4} ms", c * 1e3)
        });
        say!(
            o,
            "    {place}: opens at {:.4} ms, {closed}, widest {:.4} mm",
            s.opened_s * 1e3,
            s.max_gap_m * 1e3
        );
    }
}

/// The RPPL model's answer for `foam` (and a specimen `length_m` long, when given) as a
/// person reads it: the foam, then the critical time and length with the face's speed, what
/// the length given meets (the front reaching the substrate, or the rectangular pulse), the
/// energies; or why nothing compacts.
pub fn rppl(foam: &Rppl, length_m: Option<f64>, answer: &RpplAnswer) -> String {
    let mut o = String::new();
    say!(
        o,
        "RPPL foam rho {} kg/m3, sigma0 {:.4} MPa, eps_D {:.4}",
        foam.rho,
        foam.sigma0 / 1e6,
        foam.eps_d
    );
    let a = match answer {
        RpplAnswer::Rigid { peak_pa, sigma0_pa } => {
            say!(o, "  {}", RpplAnswer::rigid_note(*peak_pa, *sigma0_pa));
            return o;
        }
        RpplAnswer::Compacts(a) => a,
    };
    let (c, e) = (&a.compaction, &a.energies);
    say!(
        o,
        "  T_c {:.4} ms, u_fc {:.3} mm, L_cr {:.3} mm, v0 {:.2} m/s",
        c.t_c_s * 1e3,
        c.u_fc_m * 1e3,
        c.l_cr_m * 1e3,
        c.v0_m_s
    );
    match (length_m, a.arrival) {
        (Some(l), Some((t, v))) => {
            say!(o, "  L = {:.1} mm < L_cr: the front reaches the substrate at {:.4} ms moving at {v:.2} m/s; the RPPL model does not apply", l * 1e3, t * 1e3);
            if let Some(r) = a.reflected_pa {
                say!(
                    o,
                    "  reflected stress at the substrate (Eq 5.7 on the envelope): {:.4} MPa",
                    r / 1e6
                );
            }
        }
        (Some(l), None) => say!(
            o,
            "  L = {:.1} mm >= L_cr: rectangular transmitted pulse of {:.4} MPa for {:.4} ms",
            l * 1e3,
            foam.sigma0 / 1e6,
            c.t_c_s * 1e3
        ),
        _ => {}
    }
    say!(
        o,
        "  energy (J/m2) at {:.4} ms: work {:.2}, kinetic {:.2}, under the shock chord {:.2}, quasi-static area {:.2}",
        a.t_stop_s * 1e3,
        e.work,
        e.kinetic,
        e.dissipated_chord,
        e.dissipated_quasistatic
    );
    o
}
