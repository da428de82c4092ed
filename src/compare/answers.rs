//! The models as a user asks for them one at a time (`blastlab model rppl|fv`, the Python
//! package's `blastlab.models`): the run and the figures of its answer, in one place so the
//! command line and the notebook give the same numbers and the same JSON.

use crate::physics::fv::{self, Solution};
use crate::physics::load::Load;
use crate::physics::material::Envelope;
use crate::physics::rppl::{Compaction, Energies, Rppl, RpplError};
use serde_json::{json, Value};

/// Why the RPPL model cannot answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RpplAnswerError {
    /// The load never pushes (bad input).
    #[error("the load {load}: the pressure is never positive: nothing loads the foam")]
    NoLoad { load: String },
    #[error(transparent)]
    Model(#[from] RpplError),
}

impl crate::error::Blame for RpplAnswerError {
    /// Always bad input (exit 2): the foam's parameters or the load asked for (a load that
    /// never pushes, or one that never falls below sigma0) leave the model nothing to answer.
    fn is_bad_input(&self) -> bool {
        true
    }
}

/// The RPPL model's answer to one load (seed Sec 3.2).
#[derive(Debug, Clone, PartialEq)]
pub enum RpplAnswer {
    /// The load never exceeds sigma0: nothing compacts (Eq 3.9: M never grows).
    Rigid {
        peak_pa: f64,
        sigma0_pa: f64,
    },
    Compacts(Box<RpplCompaction>),
}

/// A load that compacts the foam.
#[derive(Debug, Clone, PartialEq)]
pub struct RpplCompaction {
    pub compaction: Compaction,
    pub peak_pa: f64,
    /// L >= L_cr (or no length given): the model applies.
    pub applies: bool,
    /// For L < L_cr: when the front reaches the substrate and the compacted foam's speed.
    pub arrival: Option<(f64, f64)>,
    /// Eq 5.7's reflected stress at the substrate on the envelope, when L < L_cr.
    pub reflected_pa: Option<f64>,
    /// The time the energies are taken at (T_c, or the arrival).
    pub t_stop_s: f64,
    pub energies: Energies,
    /// The transmitted stress history (401 times and T_c).
    pub t_s: Vec<f64>,
    pub transmitted_pa: Vec<f64>,
    pub material: Option<String>,
}

impl RpplAnswer {
    /// The note of a load that compacts nothing.
    pub fn rigid_note(peak_pa: f64, sigma0_pa: f64) -> String {
        format!(
            "the load's peak {:.4} MPa never exceeds the crushing strength sigma0 {:.4} MPa: nothing compacts, the foam passes the load on unchanged",
            peak_pa / 1e6,
            sigma0_pa / 1e6
        )
    }

    /// The answer as `model rppl --json` gives it.
    pub fn to_json(&self) -> Value {
        match self {
            RpplAnswer::Rigid { peak_pa, sigma0_pa } => json!({
                "compacts": false, "peak_pa": peak_pa, "sigma0_pa": sigma0_pa,
                "t_c_s": 0.0, "l_cr_m": 0.0, "note": Self::rigid_note(*peak_pa, *sigma0_pa),
            }),
            RpplAnswer::Compacts(a) => {
                let c = &a.compaction;
                let e = &a.energies;
                let mut out = json!({
                    "t_c_s": c.t_c_s, "u_fc_m": c.u_fc_m, "l_cr_m": c.l_cr_m, "v0_m_s": c.v0_m_s,
                    "applies": a.applies, "compacts": true, "peak_pa": a.peak_pa,
                    "transmitted": {"t_s": a.t_s, "pa": a.transmitted_pa},
                    "energy_j_m2": {"work": e.work, "kinetic": e.kinetic, "dissipated_chord": e.dissipated_chord, "dissipated_quasistatic": e.dissipated_quasistatic},
                });
                if let Some((t, v)) = a.arrival {
                    out["substrate_arrival_s"] = json!(t);
                    out["substrate_velocity_m_s"] = json!(v);
                    out["reflected_stress_pa"] = json!(a.reflected_pa);
                    out["note"] = json!(if a.reflected_pa.is_some() {
                        "L < L_cr: the RPPL model does not apply; the compacted foam strikes the substrate at substrate_velocity_m_s and reflected_stress_pa is Eq 5.7 on the foam's envelope from the RPPL state behind the front (an estimate: the finite-volume model resolves the enhancement)"
                    } else {
                        "L < L_cr: the RPPL model does not apply; the compacted foam strikes the substrate at substrate_velocity_m_s (the reflected stress of Eq 5.7 needs the foam's envelope: use --material)"
                    });
                }
                if let Some(m) = &a.material {
                    out["material"] = json!(m);
                }
                out
            }
        }
    }
}

/// The RPPL model of `foam` under `load` (`load_text` names it in errors), for a specimen of
/// `length_m` if given; `envelope` (the material's, when it has one) gives Eq 5.7's
/// reflected stress when L < L_cr; `material` is named in the answer.
pub fn rppl(
    foam: &Rppl,
    envelope: Option<&Envelope>,
    material: Option<&str>,
    load: &Load,
    load_text: &str,
    length_m: Option<f64>,
) -> Result<RpplAnswer, RpplAnswerError> {
    foam.check()?;
    let peak = load.peak();
    if peak.is_nan() || peak <= 0.0 || !peak.is_finite() {
        return Err(RpplAnswerError::NoLoad {
            load: load_text.to_string(),
        });
    }
    if peak <= foam.sigma0 {
        return Ok(RpplAnswer::Rigid {
            peak_pa: peak,
            sigma0_pa: foam.sigma0,
        });
    }
    let c = foam.compaction(load)?;
    let applies = length_m.is_none_or(|l| l >= c.l_cr_m);
    // for L < L_cr: when the front reaches the substrate (X_f = L), and how fast the
    // compacted foam then moves (the 'projectile' of Sec 5.6.2)
    let arrival = match length_m {
        Some(l) if !applies => {
            let reached = |t: f64| l - foam.front_position(load, t, c.t_c_s);
            let t = crate::numerics::optimize::bisect(reached, 0.0, c.t_c_s);
            Some((t, foam.motion(load, t, c.t_c_s).1))
        }
        _ => None,
    };
    let t_stop = arrival.map_or(c.t_c_s, |x| x.0);
    let t_end = match arrival {
        Some((t, _)) => t,
        None => load
            .end()
            .unwrap_or(2.0 * c.t_c_s)
            .max(1.5 * c.t_c_s)
            .max(1e-6),
    };
    let n = 400;
    let mut ts: Vec<f64> = (0..=n).map(|k| t_end * k as f64 / n as f64).collect();
    if c.t_c_s > 0.0 && c.t_c_s < t_end {
        ts.push(c.t_c_s);
        ts.sort_by(f64::total_cmp);
    }
    let pa: Vec<f64> = ts
        .iter()
        .map(|&t| foam.transmitted(load, t, c.t_c_s))
        .collect();
    let energies = foam.energies(load, t_stop, c.t_c_s);
    // L < L_cr: the compacted foam strikes the substrate at velocity v. Its state behind the
    // front is taken on the envelope at the RPPL stress behind the front, sigma_D of
    // Eq 3.39 (as Sec 5.6.2 takes it from the envelope: 1.0 MPa at strain 0.55); the RPPL's
    // own strain eps_D is not on the envelope. Eq 5.7 then gives the reflected stress.
    let reflected_pa = arrival.and_then(|(_, v)| {
        let env = envelope?;
        let sigma_d = foam.sigma0 + foam.rho * v * v / foam.eps_d;
        Some(
            crate::physics::exact::wall_reflection::reflect_at_wall(
                env,
                sigma_d,
                env.strain(sigma_d),
                v,
                foam.rho,
            )
            .0,
        )
    });
    Ok(RpplAnswer::Compacts(Box::new(RpplCompaction {
        compaction: c,
        peak_pa: peak,
        applies,
        arrival,
        reflected_pa,
        t_stop_s: t_stop,
        energies,
        t_s: ts,
        transmitted_pa: pa,
        material: material.map(str::to_string),
    })))
}

/// The peak of the transmitted stress of a finite-volume run.
pub fn fv_peak(sol: &Solution) -> f64 {
    sol.transmitted_pa.iter().cloned().fold(f64::MIN, f64::max)
}

/// A finite-volume run's answer as `model fv --json` gives it (`material` as the user named
/// it).
pub fn fv_json(material: &str, sol: &Solution) -> Value {
    let prof = |pr: &fv::solver::Profile| json!({"t_s": pr.t_s, "x_m": sol.x_m, "v_m_s": pr.v_m_s, "sigma_pa": pr.sigma_pa, "eps": pr.eps});
    let mut out = json!({
        "material": material,
        "t_s": sol.t_s,
        "transmitted_pa": sol.transmitted_pa,
        "face_pa": sol.face_pa,
        "face_v_m_s": sol.face_v_m_s,
        "profiles": sol.profiles.iter().map(prof).collect::<Vec<_>>(),
        "permanent_strain": {"x_m": sol.x_m, "eps": sol.permanent_strain},
        "energy_j_m2": sol.energy,
        "impulse_pa_s": sol.impulse,
        "stats": sol.stats,
    });
    if let Some(imp) = &sol.impactor {
        out["impactor"] = json!(imp);
    }
    if let Some(xt) = &sol.xt {
        let rows =
            |a: &ndarray::Array2<f64>| a.outer_iter().map(|r| r.to_vec()).collect::<Vec<_>>();
        out["xt"] = json!({"t_s": xt.t_s, "x_m": xt.x_m, "sigma_pa": rows(&xt.sigma_pa), "v_m_s": rows(&xt.v_m_s)});
    }
    // only where the foam breaks in tension (issue 29): the seed's model's answer is as it was
    if let Some(seps) = &sol.separations {
        out["separations"] = json!(seps);
        out["separations_dropped"] = json!(sol.separations_dropped);
        out["pieces"] = json!(sol.pieces);
    }
    out
}
