//! The air-foam coupling of seed Sec 3.5.2: the foam's loaded face is the gas's moving right
//! boundary. Each step (Fig 3.6):
//!
//! 1. the interface pressure p* and velocity v* from the congruence conditions (Eqs 3.33-3.34)
//!    by the secant method on F(p*) = v*L(p*) - v*R(p*) = 0 (Eq 3.35), kept in a bracket
//!    ([`crate::numerics::optimize::interface_root`]); v*L is the gas's wave relation (Eq 3.27,
//!    the exact shock or rarefaction from the gas cell next to the face);
//! 2. the gas advanced with the face moving at v* ([`crate::physics::gas::lagrangian`]);
//! 3. the foam advanced under p*.
//!
//! The foam is either the RPPL foam of the seed (Eqs 3.7-3.10) or, beyond the seed, the
//! finite-volume foam of Ch. 4, whose face then solves a gas-solid Riemann problem
//! ([`crate::physics::fv::solver::GasLoadedBar`]).
//!
//! RPPL within a step under constant p*: the compacted foam's momentum per area is M (Eq
//! 3.9, m v = M with m = rho_f u_f / eps_D), so M' = M + (p* - sigma_0) dt and, from Eq
//! 3.8, u_f'^2 = u_f^2 + (eps_D / rho_f) [2 M dt + (p* - sigma_0) dt^2] (Eq 3.29 is this
//! increment of u_f^2). The face's mean velocity over the step is v*R = (u_f' - u_f) / dt.
//! The seed's Eq 3.31 writes sqrt of the bracket over dt^2, which is this only while u_f = 0
//! (the first step); later it would grow without bound as dt -> 0, so the general form is
//! used. Compaction stops within the step when M reaches zero (Eq 3.11); a stopped face is
//! a wall until the pressure exceeds sigma_0 again. A foam shorter than its compaction is
//! fully compacted when u_f = eps_D L; the face is then a wall (the RPPL cannot say what the
//! impact on the support does, Sec 3.7).
//!
//! The foam's stress is the gas pressure over the ambient pressure of the driven gas (the
//! ambient acts on every side of the specimen and its cells: only the overpressure loads
//! the skeleton).
//!
//! Energy per unit area (Eq 3.44): the work of the overpressure W = sum p* v* dt; for the
//! RPPL, the energy dissipated under the shock chord (Eq 3.41 at the front speed D_f =
//! u_f'/eps_D: rate (sigma_0 + rho_f u_f'^2 / (2 eps_D)) u_f', integrated over each step's
//! exact motion by 5-point Gauss-Legendre) and the kinetic energy rho_f X_f u_f'^2 / 2; the
//! quasi-static area sigma_0 u_f beside them. For the FV foam, the bar's own budget.
//!
//! ```
//! use blastlab::physics::fsi::{run, FoamModel, Fsi};
//! use blastlab::physics::gas::seed_blast;
//! use blastlab::physics::rppl::Rppl;
//! // Sec 3.6's 150 kg/m3 aluminium foam, 1 m long, at the end of the seed's blast tube:
//! // compaction ends inside it, and the blast's work is the chord's dissipation and the
//! // foam's kinetic energy (Eq 3.44; none left once it stops)
//! let foam = Rppl { rho: 150.0, sigma0: 1e6, eps_d: 0.922 };
//! let r = run(&Fsi {
//!     tube: seed_blast::tube(200).unwrap(),
//!     p_ambient: seed_blast::ATM,
//!     foam: FoamModel::Rppl { foam, length_m: 1.0 },
//!     t_end: 0.03,
//!     settle_s: 5e-4,
//! })?;
//! assert!(r.fully_compacted_s.is_none() && r.compaction_end_s.is_some());
//! assert!(r.compacted_m > 0.2 && r.compacted_m < 0.35, "{}", r.compacted_m);
//! let e = r.final_energy();
//! assert!((e.dissipated + e.kinetic - e.work).abs() < 1e-6 * e.work);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::numerics::optimize::interface_root;
use crate::numerics::quadrature::GL5;
use crate::physics::exact::gas_riemann::{gas_velocity, GasError, Prim};
use crate::physics::fv::solver::GasLoadedBar;
use crate::physics::fv::{FvError, Problem};
use crate::physics::gas::lagrangian::{self, Lagrangian, RightFace, Tube};
use crate::physics::load::Load;
use crate::physics::rppl::Rppl;
use crate::physics::Setting;

/// Why a coupled run cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FsiError {
    #[error("gas: {0}")]
    Gas(#[from] GasError),
    #[error("foam: {0}")]
    Foam(#[from] FvError),
    #[error("RPPL foam: {0}")]
    Rppl(#[from] crate::physics::rppl::RpplError),
    #[error(transparent)]
    Setting(#[from] crate::physics::Setting),
    /// The gas's shock did not reach the target within the window: no load to hand over.
    #[error("the shock does not reach the target end within the {window_s} s window")]
    NoArrival { window_s: f64 },
}

impl crate::error::Blame for FsiError {
    /// As the gas or foam run says; a setting, or a window too short for the shock, is the
    /// request's.
    fn is_bad_input(&self) -> bool {
        match self {
            FsiError::Gas(e) => e.is_bad_input(),
            FsiError::Foam(e) => e.is_bad_input(),
            FsiError::Rppl(e) => e.is_bad_input(),
            FsiError::Setting(_) | FsiError::NoArrival { .. } => true,
        }
    }
}

/// The foam at the target end.
#[derive(Debug, Clone)]
pub enum FoamModel {
    /// RPPL foam of this length.
    Rppl { foam: Rppl, length_m: f64 },
    /// The finite-volume foam (its drive ignored: the gas drives it).
    Fv(Box<Problem>),
}

/// The RPPL foam's state: loaded-end displacement, momentum of the compacted foam.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RpplState {
    u: f64,
    m: f64,
}

/// The RPPL foam's motion over one step of length dt under overpressure p (constant): the
/// new state and how long within the step it moved (it stops when M reaches zero or when it
/// is fully compacted).
fn rppl_motion(f: &Rppl, length: f64, s: RpplState, p: f64, dt: f64) -> (RpplState, f64) {
    let k = f.eps_d / f.rho;
    let net = p - f.sigma0;
    let u_max = f.eps_d * length;
    if s.u >= u_max {
        return (s, 0.0);
    }
    // how long it moves in this step: to M = 0, if it decelerates that far
    let m_end = s.m + net * dt;
    let tau = if m_end >= 0.0 {
        dt
    } else if s.m > 0.0 {
        s.m / (-net)
    } else {
        0.0
    };
    let u_new = (s.u * s.u + k * (2.0 * s.m * tau + net * tau * tau))
        .max(0.0)
        .sqrt()
        .max(s.u);
    if u_new < u_max {
        let m_new = if m_end >= 0.0 { m_end } else { 0.0 };
        return (RpplState { u: u_new, m: m_new }, tau);
    }
    // fully compacted within the step: when u_f reaches eps_D L
    let a = k * net;
    let b = 2.0 * k * s.m;
    let c = s.u * s.u - u_max * u_max;
    let t_full = if a.abs() < 1e-300 {
        -c / b
    } else {
        (-b + (b * b - 4.0 * a * c).max(0.0).sqrt()) / (2.0 * a)
    };
    (RpplState { u: u_max, m: 0.0 }, t_full.clamp(0.0, tau))
}

/// The energy dissipated under the shock chord while the RPPL foam moves for `moving` from
/// state s under overpressure p (Eq 3.41 at D_f = u_f'/eps_D, 5-point Gauss-Legendre over
/// the exact motion).
fn rppl_dissipation(f: &Rppl, s: RpplState, p: f64, moving: f64) -> f64 {
    let (k, net) = (f.eps_d / f.rho, p - f.sigma0);
    let mut diss = 0.0;
    if moving > 0.0 {
        for (x, w) in GL5 {
            let t = 0.5 * moving * (1.0 + x);
            let uu = (s.u * s.u + k * (2.0 * s.m * t + net * t * t))
                .max(1e-300)
                .sqrt();
            let v = k * (s.m + net * t) / uu;
            diss += 0.5 * moving * w * (f.sigma0 + 0.5 * f.rho * v * v / f.eps_d) * v;
        }
    }
    diss
}

/// One RPPL step: the new state and the dissipation over it.
fn rppl_step(f: &Rppl, length: f64, s: RpplState, p: f64, dt: f64) -> (RpplState, f64) {
    let (next, moving) = rppl_motion(f, length, s, p, dt);
    (next, rppl_dissipation(f, s, p, moving))
}

/// The velocity of the compacted RPPL foam (Eq 3.10).
fn rppl_velocity(f: &Rppl, s: RpplState) -> f64 {
    if s.u > 0.0 {
        f.eps_d / f.rho * s.m / s.u
    } else {
        0.0
    }
}

/// A coupled run.
#[derive(Debug, Clone)]
pub struct Fsi {
    pub tube: Tube,
    /// Ambient pressure: the foam's zero stress.
    pub p_ambient: f64,
    pub foam: FoamModel,
    pub t_end: f64,
    /// Stop early once the foam's compaction has ended (RPPL: momentum back to zero after it
    /// started; FV: every cell at rest within 1e-3 of the peak face speed) and stayed so for
    /// this long.
    pub settle_s: f64,
}

/// Energy terms per unit area (J/m^2), Eq 3.44.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FsiEnergy {
    /// Work of the overpressure on the face.
    pub work: f64,
    /// Dissipated: under the shock chord (RPPL, Eq 3.41) or the FV bar's absorbed energy.
    pub dissipated: f64,
    /// Kinetic energy of the foam.
    pub kinetic: f64,
    /// FV only: recoverable elastic energy and energy passed to the support.
    pub elastic: f64,
    pub transmitted: f64,
    /// sigma_0 u_f: the area under the quasi-static curve (RPPL).
    pub quasi_static: f64,
}

/// What a coupled run gives, per step (times at the step's end).
#[derive(Debug, Clone, PartialEq)]
pub struct FsiRun {
    pub t_s: Vec<f64>,
    /// Interface overpressure p* - p_ambient over each step.
    pub face_pa: Vec<f64>,
    /// Face displacement and velocity (RPPL: of the compacted foam, Eq 3.10; FV: the face's)
    /// at each step's end.
    pub face_disp_m: Vec<f64>,
    pub face_v_m_s: Vec<f64>,
    /// Stress on the support over each step (FV only; empty for the RPPL).
    pub transmitted_pa: Vec<f64>,
    /// The energy terms after each step.
    pub energy: Vec<FsiEnergy>,
    /// Compacted length (original configuration) at the end: u_f / eps_D for the RPPL, the
    /// extent of the cells whose permanent strain exceeds half the largest for the FV foam.
    pub compacted_m: f64,
    /// When the compaction ended (None: not within the window, or fully compacted first).
    pub compaction_end_s: Option<f64>,
    /// When the foam was fully compacted (RPPL, u_f = eps_D L).
    pub fully_compacted_s: Option<f64>,
    /// Gas energy lost (the work of the absolute pressure on the face, from the gas side).
    pub gas_energy_lost: f64,
    pub work_absolute: f64,
    /// Gas energy that left through the back end (a ghost back end, Eq 3.36).
    pub back_end_out: f64,
    pub steps: u64,
}

impl FsiRun {
    /// The energy terms at the end.
    pub fn final_energy(&self) -> FsiEnergy {
        self.energy.last().copied().unwrap_or(FsiEnergy {
            work: 0.0,
            dissipated: 0.0,
            kinetic: 0.0,
            elastic: 0.0,
            transmitted: 0.0,
            quasi_static: 0.0,
        })
    }
}

/// The foam face during a run.
enum Face {
    Rppl {
        foam: Rppl,
        length: f64,
        state: RpplState,
        dissipated: f64,
    },
    Fv {
        bar: Box<GasLoadedBar>,
        peak_v: f64,
    },
}

/// What a face step gives: its length, the interface pressure (absolute) and velocity, the
/// stress on the support (FV), and whether the foam is now fully compacted (RPPL).
struct FaceStep {
    dt: f64,
    p: f64,
    v: f64,
    transmitted: Option<f64>,
    full: bool,
}

impl Face {
    fn new(model: &FoamModel, p_ambient: f64) -> Result<Face, FsiError> {
        match model {
            FoamModel::Fv(p) => Ok(Face::Fv {
                bar: Box::new(GasLoadedBar::new(p, p_ambient)?),
                peak_v: 0.0,
            }),
            FoamModel::Rppl { foam, length_m } => {
                foam.check()?;
                if !(*length_m > 0.0 && length_m.is_finite()) {
                    return Err(FsiError::from(Setting {
                        what: "the foam length",
                        expected: "positive",
                        got: format!("{length_m} m"),
                    }));
                }
                Ok(Face::Rppl {
                    foam: *foam,
                    length: *length_m,
                    state: RpplState { u: 0.0, m: 0.0 },
                    dissipated: 0.0,
                })
            }
        }
    }

    /// Solve the interface against the gas cell next to it and advance the foam by a step of
    /// at most dt_max.
    fn step(
        &mut self,
        gas: Prim,
        pa: f64,
        dt_max: f64,
        p_guess: f64,
    ) -> Result<FaceStep, FsiError> {
        match self {
            Face::Rppl {
                foam,
                length,
                state,
                dissipated,
            } => {
                let (f, len, s, dt) = (*foam, *length, *state, dt_max);
                let full = s.u >= f.eps_d * len;
                let mismatch = |p: f64| {
                    let vr = if full {
                        0.0
                    } else {
                        (rppl_motion(&f, len, s, p - pa, dt).0.u - s.u) / dt
                    };
                    gas_velocity(&gas, p) - vr
                };
                let p = interface_root(mismatch, 0.0, gas.p, p_guess);
                let (next, d) = if full {
                    (s, 0.0)
                } else {
                    rppl_step(&f, len, s, p - pa, dt)
                };
                *dissipated += d;
                *state = next;
                Ok(FaceStep {
                    dt,
                    p,
                    v: (next.u - s.u) / dt,
                    transmitted: None,
                    full: next.u >= f.eps_d * len,
                })
            }
            Face::Fv { bar, .. } => {
                let st = bar.step(gas, dt_max)?;
                Ok(FaceStep {
                    dt: st.dt,
                    p: st.face_sigma + pa,
                    v: st.face_v,
                    transmitted: Some(st.distal_sigma),
                    full: false,
                })
            }
        }
    }

    /// The face's velocity now (RPPL: of the compacted foam, Eq 3.10; FV: the step's) and
    /// the energy terms given the work done so far.
    fn report(&self, v_step: f64, work: f64) -> (f64, FsiEnergy) {
        match self {
            Face::Rppl {
                foam,
                state,
                dissipated,
                ..
            } => {
                let v = rppl_velocity(foam, *state);
                let kinetic = 0.5 * foam.rho * (state.u / foam.eps_d) * v * v;
                let e = FsiEnergy {
                    work,
                    dissipated: *dissipated,
                    kinetic,
                    elastic: 0.0,
                    transmitted: 0.0,
                    quasi_static: foam.sigma0 * state.u,
                };
                (v, e)
            }
            Face::Fv { bar, .. } => {
                let en = bar.energy();
                let e = FsiEnergy {
                    work: en.work,
                    dissipated: en.dissipated,
                    kinetic: en.kinetic,
                    elastic: en.elastic,
                    transmitted: en.transmitted,
                    quasi_static: 0.0,
                };
                (v_step, e)
            }
        }
    }

    /// Whether the foam is still compacting (RPPL: momentum left; FV: some cell moving
    /// faster than 1e-3 of the fastest seen).
    fn moving(&mut self) -> bool {
        match self {
            Face::Rppl { state, .. } => state.m > 0.0,
            Face::Fv { bar, peak_v } => {
                let vmax = bar.velocities().iter().fold(0.0f64, |a, v| a.max(v.abs()));
                *peak_v = peak_v.max(vmax);
                vmax > 1e-3 * *peak_v
            }
        }
    }

    /// The compacted length now (see [`FsiRun::compacted_m`]).
    fn compacted(&self) -> f64 {
        match self {
            Face::Rppl { foam, state, .. } => state.u / foam.eps_d,
            Face::Fv { bar, .. } => compacted_extent(&bar.x_m(), &bar.permanent_strain()),
        }
    }
}

/// Run the coupled problem.
pub fn run(c: &Fsi) -> Result<FsiRun, FsiError> {
    run_within(c, &crate::physics::work::Limits::default())
}

/// [`run`] within `limits`: refused up front when the gas's work ([`lagrangian::estimate`]
/// over the window, with the run's per-step histories) exceeds them.
pub fn run_within(c: &Fsi, limits: &crate::physics::work::Limits) -> Result<FsiRun, FsiError> {
    let (updates, bytes) = lagrangian::estimate_recording(&c.tube, c.t_end, 8);
    crate::physics::work::admit(
        &format!(
            "the coupled run's gas ({} cells over {} s)",
            c.tube.column.cells.len(),
            c.t_end
        ),
        updates,
        bytes,
        limits,
        "use fewer cells or a shorter window",
    )
    .map_err(GasError::from)?;
    coupled(c)
}

/// The coupled run itself.
fn coupled(c: &Fsi) -> Result<FsiRun, FsiError> {
    if !(c.t_end > 0.0 && c.t_end.is_finite()) {
        return Err(FsiError::from(Setting {
            what: "the window",
            expected: "positive",
            got: format!("{} s", c.t_end),
        }));
    }
    if !(c.p_ambient > 0.0 && c.p_ambient.is_finite()) {
        return Err(FsiError::from(Setting {
            what: "the ambient pressure",
            expected: "positive",
            got: format!("{} Pa", c.p_ambient),
        }));
    }
    let mut gas = Lagrangian::new(&c.tube);
    let e0 = gas.total_energy();
    let pa = c.p_ambient;
    let mut out = FsiRun {
        t_s: Vec::new(),
        face_pa: Vec::new(),
        face_disp_m: Vec::new(),
        face_v_m_s: Vec::new(),
        transmitted_pa: Vec::new(),
        energy: Vec::new(),
        compacted_m: 0.0,
        compaction_end_s: None,
        fully_compacted_s: None,
        gas_energy_lost: 0.0,
        work_absolute: 0.0,
        back_end_out: 0.0,
        steps: 0,
    };
    let mut face = Face::new(&c.foam, pa)?;
    let (mut work, mut work_abs, mut disp) = (0.0, 0.0, 0.0);
    let mut started = false;
    let mut ended_at: Option<f64> = None;
    let mut p_guess = gas.last().p;
    while gas.t < c.t_end {
        let dt_gas = gas.prepare()?.min(c.t_end - gas.t);
        let st = face.step(gas.last(), pa, dt_gas, p_guess)?;
        if st.full && out.fully_compacted_s.is_none() {
            out.fully_compacted_s = Some(gas.t + st.dt);
        }
        gas.advance(st.dt, RightFace::Moving { p: st.p, u: st.v })?;
        p_guess = st.p;
        work += (st.p - pa) * st.v * st.dt;
        work_abs += st.p * st.v * st.dt;
        disp += st.v * st.dt;
        let t = gas.t;
        let (v_now, e) = face.report(st.v, work);
        out.t_s.push(t);
        out.face_pa.push(st.p - pa);
        out.face_disp_m.push(disp);
        out.face_v_m_s.push(v_now);
        if let Some(s) = st.transmitted {
            out.transmitted_pa.push(s);
        }
        out.energy.push(e);
        out.steps += 1;
        // the end of compaction
        if face.moving() {
            started = true;
            ended_at = None;
        } else if started && ended_at.is_none() && out.fully_compacted_s.is_none() {
            ended_at = Some(t);
        }
        if let Some(te) = ended_at {
            if t - te >= c.settle_s {
                break;
            }
        }
        if out.fully_compacted_s.is_some_and(|tf| t - tf >= c.settle_s) {
            break;
        }
    }
    out.compaction_end_s = ended_at;
    out.compacted_m = face.compacted();
    out.gas_energy_lost = e0 - gas.total_energy();
    out.back_end_out = gas.back_end_out;
    out.work_absolute = work_abs;
    Ok(out)
}

/// The compacted length of a finite-volume bar: the far edge of the cells whose permanent
/// strain exceeds half the largest (the compaction front is sharp, 2-3 cells).
pub fn compacted_extent(x_m: &[f64], permanent_strain: &[f64]) -> f64 {
    let top = permanent_strain.iter().fold(0.0f64, |a, &b| a.max(b));
    let dx = if x_m.len() > 1 { x_m[1] - x_m[0] } else { 0.0 };
    permanent_strain
        .iter()
        .rposition(|&e| top > 0.0 && e > 0.5 * top)
        .map_or(0.0, |k| x_m[k] + 0.5 * dx)
}

/// The uncoupled analysis's load: the overpressure on a rigid wall at the foam's place (the
/// same tube, closed there).
#[derive(Debug, Clone)]
pub struct WallLoad {
    /// Times at each step's end (from the diaphragm's opening, starting with 0) and the
    /// overpressure over each step (0 for the start).
    pub t_s: Vec<f64>,
    pub pa: Vec<f64>,
    /// The shock's arrival: the start of the step in which the wall's overpressure first
    /// passes half its peak (the middle of the two or three steps wide numerical rise).
    pub arrival_s: f64,
    /// The history from the arrival on (t = 0 there), each step's value at the step's middle
    /// and linear between: the load for the RPPL or FV foam.
    pub load: Load,
}

impl WallLoad {
    /// The peak overpressure and its time.
    pub fn peak(&self) -> (f64, f64) {
        self.t_s
            .iter()
            .zip(&self.pa)
            .fold((0.0, 0.0), |a, (&t, &p)| if p > a.1 { (t, p) } else { a })
    }

    /// The time from the peak until the overpressure first falls below 1/e of it (the decay
    /// time of an exponential blast; None when it does not within the window).
    pub fn e_fold_s(&self) -> Option<f64> {
        let (tp, pk) = self.peak();
        let k = self.t_s.partition_point(|&t| t < tp);
        self.pa[k..]
            .iter()
            .position(|&p| p < pk / std::f64::consts::E)
            .map(|j| self.t_s[k + j] - tp)
    }
}

/// The rigid-wall history and its load, over t_end.
pub fn rigid_wall_load(tube: &Tube, p_ambient: f64, t_end: f64) -> Result<WallLoad, FsiError> {
    rigid_wall_load_within(
        tube,
        p_ambient,
        t_end,
        &crate::physics::work::Limits::default(),
    )
}

/// [`rigid_wall_load`] within `limits` (the tube's run refused up front past them).
pub fn rigid_wall_load_within(
    tube: &Tube,
    p_ambient: f64,
    t_end: f64,
    limits: &crate::physics::work::Limits,
) -> Result<WallLoad, FsiError> {
    let problem = lagrangian::TubeProblem {
        tube: tube.clone(),
        t_end,
        gauges: Vec::new(),
    };
    let r = lagrangian::run_within(&problem, limits)?;
    let t_s: Vec<f64> = std::iter::once(0.0).chain(r.t_s).collect();
    let pa: Vec<f64> = std::iter::once(0.0)
        .chain(r.wall_pa.iter().map(|p| p - p_ambient))
        .collect();
    let top = pa.iter().fold(0.0f64, |a, &b| a.max(b));
    let k0 = pa
        .iter()
        .position(|&p| top > 0.0 && p > 0.5 * top)
        .ok_or(FsiError::NoArrival { window_s: t_end })?;
    let arrival_s = t_s[k0 - 1];
    // each step's value at the step's middle, linear between (second order in the step; at
    // the step's end it would lag by half a step), flat over the first half step
    let load = Load::sampled(
        std::iter::once(0.0)
            .chain((k0..t_s.len()).map(|k| 0.5 * (t_s[k - 1] + t_s[k]) - arrival_s))
            .collect(),
        std::iter::once(pa[k0])
            .chain(pa[k0..].iter().copied())
            .collect(),
    );
    Ok(WallLoad {
        t_s,
        pa,
        arrival_s,
        load,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A coupled run past the work limit is refused before it starts, naming the estimate.
    #[test]
    fn a_runaway_coupled_run_is_refused_up_front() {
        let tube = crate::physics::gas::seed_blast::tube(100_000).unwrap();
        let c = Fsi {
            tube,
            p_ambient: 101_325.0,
            foam: FoamModel::Rppl {
                foam: Rppl {
                    sigma0: 1e6,
                    rho: 150.0,
                    eps_d: 0.922,
                },
                length_m: 1.0,
            },
            t_end: 30e-3,
            settle_s: 5e-4,
        };
        match run_within(&c, &crate::physics::work::Limits::default()) {
            Err(FsiError::Gas(GasError::TooMuchWork(w))) => {
                assert!(w.to_string().contains("100000 cells"), "{w}")
            }
            other => panic!("{:?}", other.map(|r| r.steps)),
        }
    }

    /// Settings out of range and a window the shock does not cross are typed errors with
    /// their values; a bad RPPL foam is the RPPL's own error.
    #[test]
    fn bad_settings_are_typed_errors() {
        let tube = crate::physics::gas::seed_blast::tube(200).unwrap();
        let foam = Rppl {
            sigma0: 1e6,
            rho: 150.0,
            eps_d: 0.922,
        };
        let fsi = |foam: Rppl, length_m: f64, t_end: f64| Fsi {
            tube: tube.clone(),
            p_ambient: 101_325.0,
            foam: FoamModel::Rppl { foam, length_m },
            t_end,
            settle_s: 5e-4,
        };
        match run(&fsi(foam, 1.0, -1.0)) {
            Err(FsiError::Setting(Setting { what, got, .. })) => {
                assert_eq!((what, got.as_str()), ("the window", "-1 s"))
            }
            other => panic!("{:?}", other.map(|r| r.steps)),
        }
        match run(&fsi(foam, 0.0, 1e-3)) {
            Err(FsiError::Setting(Setting { what, got, .. })) => {
                assert_eq!((what, got.as_str()), ("the foam length", "0 m"))
            }
            other => panic!("{:?}", other.map(|r| r.steps)),
        }
        let bad = Rppl { eps_d: 1.5, ..foam };
        assert!(matches!(
            run(&fsi(bad, 1.0, 1e-3)),
            Err(FsiError::Rppl(
                crate::physics::rppl::RpplError::BadFoam { .. }
            ))
        ));
        match rigid_wall_load(&tube, 101_325.0, 1e-6) {
            Err(FsiError::NoArrival { window_s }) => assert_eq!(window_s, 1e-6),
            other => panic!("{:?}", other.map(|l| l.arrival_s)),
        }
    }

    /// The RPPL step is Eqs 3.7-3.10 exactly under a constant pressure: from rest,
    /// u_f = sqrt(eps_D (p - sigma_0) / rho_f) t, and over many steps it follows
    /// u_f^2 = (eps_D / rho_f) (p - sigma_0) t^2 whatever the step sizes; the chord's
    /// dissipation plus the kinetic energy is the work.
    #[test]
    fn rppl_steps_follow_the_closed_form() {
        let f = Rppl {
            rho: 150.0,
            sigma0: 1e6,
            eps_d: 0.922,
        };
        let p = 4e6;
        let mut s = RpplState { u: 0.0, m: 0.0 };
        let (mut t, mut diss, mut work) = (0.0, 0.0, 0.0);
        for k in 0..300 {
            let dt = 1e-6 * (1.0 + (k % 7) as f64);
            let (n, d) = rppl_step(&f, 10.0, s, p, dt);
            work += p * (n.u - s.u);
            diss += d;
            s = n;
            t += dt;
        }
        let v0 = (f.eps_d * (p - f.sigma0) / f.rho).sqrt();
        assert!(
            (s.u / (v0 * t) - 1.0).abs() < 1e-12,
            "{} vs {}",
            s.u,
            v0 * t
        );
        assert!((rppl_velocity(&f, s) / v0 - 1.0).abs() < 1e-12);
        let kinetic = 0.5 * f.rho * s.u / f.eps_d * v0 * v0;
        assert!(
            ((diss + kinetic) / work - 1.0).abs() < 1e-9,
            "{diss} {kinetic} {work}"
        );
        // a pressure below sigma_0 decelerates it to rest, where it stays
        let (stopped, _) = rppl_step(&f, 10.0, s, 0.0, 1.0);
        assert_eq!(stopped.m, 0.0);
        let m0 = s.m;
        let expected = (s.u * s.u + f.eps_d / f.rho * m0 * m0 / f.sigma0).sqrt();
        assert!((stopped.u / expected - 1.0).abs() < 1e-12);
        // a short foam locks at eps_D L
        let (full, _) = rppl_step(&f, 0.001, RpplState { u: 0.0, m: 0.0 }, p, 1.0);
        assert_eq!(full.u, f.eps_d * 0.001);
    }
}
