//! What a finite-volume run gives back ([`Solution`]: histories, profiles, the x-t field,
//! budgets, the pieces of a bar that broke) and how the time loop gathers it ([`History`],
//! [`XtRecorder`], [`solution`]).

use super::{Bar, Left, Separation, Step};
use crate::physics::fv::Problem;
use ndarray::Array2;
use std::time::Instant;

/// The bar at one time.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Profile {
    /// The time the profile was taken.
    pub t_s: f64,
    pub v_m_s: Vec<f64>,
    pub sigma_pa: Vec<f64>,
    pub eps: Vec<f64>,
}

/// The energy budget per unit area (J/m^2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Energy {
    /// Work done on the bar at the loaded end.
    pub work: f64,
    /// Kinetic energy of the bar.
    pub kinetic: f64,
    /// Recoverable elastic energy, sigma^2 / 2 E_u per unit volume (E_u: the cell's
    /// unloading modulus).
    pub elastic: f64,
    /// work + initial_elastic - kinetic - elastic - transmitted: what the foam absorbed
    /// (compaction along the envelope, the jump across the fronts, Eq 3.41).
    pub dissipated: f64,
    /// Energy passed into the substrate (zero at a rigid wall or free end).
    pub transmitted: f64,
    /// Elastic energy of the initial stress.
    pub initial_elastic: f64,
}

/// The impulse budget per unit area (Pa s): applied = transmitted + momentum_in_bar.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Impulse {
    pub applied: f64,
    pub transmitted: f64,
    pub momentum_in_bar: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Stats {
    pub steps: u64,
    pub cell_updates: u64,
    /// Steps redone first order to stay inside the model (see the module notes).
    pub first_order_steps: u64,
    /// Wall-clock seconds the run took: for the text output only, never in a result's JSON
    /// (results rerun byte for byte).
    #[serde(skip)]
    pub wall_s: f64,
}

/// Snapshots of the bar, decimated in X to at most 500 columns.
#[derive(Debug, Clone, PartialEq)]
pub struct XtField {
    pub t_s: Vec<f64>,
    pub x_m: Vec<f64>,
    /// rows: times, columns: positions.
    pub sigma_pa: Array2<f64>,
    pub v_m_s: Array2<f64>,
    /// Strain (compression positive).
    pub eps: Array2<f64>,
}

/// The impactor at the end of the run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ImpactorEnd {
    pub speed_m_s: f64,
    pub kinetic_j_m2: f64,
    pub in_contact: bool,
}

/// What a run gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Cell centres in the undeformed coordinate.
    pub x_m: Vec<f64>,
    /// Middle of each step.
    pub t_s: Vec<f64>,
    /// Stress on the distal face over each step.
    pub transmitted_pa: Vec<f64>,
    /// Stress and velocity of the loaded face over each step.
    pub face_pa: Vec<f64>,
    pub face_v_m_s: Vec<f64>,
    pub profiles: Vec<Profile>,
    pub final_state: Profile,
    /// The strain left after unloading to zero stress: eps_p - sigma_p / E_u.
    pub permanent_strain: Vec<f64>,
    pub energy: Energy,
    pub impulse: Impulse,
    pub stats: Stats,
    pub xt: Option<XtField>,
    pub impactor: Option<ImpactorEnd>,
    /// Where the bar came apart (issue 29): `None` when the foam carries any tension (no
    /// strength set), else every opening in time order (at most [`MAX_SEPARATIONS`](super::MAX_SEPARATIONS)).
    pub separations: Option<Vec<Separation>>,
    /// Openings past [`MAX_SEPARATIONS`](super::MAX_SEPARATIONS), not kept.
    pub separations_dropped: u64,
    /// What the bar is at the end (issue 29): its pieces between the interfaces open then,
    /// loaded end first, each with its momentum and kinetic energy (the separated parts'
    /// share of the budgets); `None` as for `separations`.
    pub pieces: Option<Vec<Piece>>,
}

/// A piece of the bar at the end of the run, between two interfaces open then (or the
/// bar's ends).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Piece {
    /// Its ends in the undeformed coordinate.
    pub from_m: f64,
    pub to_m: f64,
    /// Its momentum per unit area (Pa s, rho0 sum v dx) and kinetic energy (J/m^2).
    pub momentum_pa_s: f64,
    pub kinetic_j_m2: f64,
    /// Whether it rests on the substrate (the last piece, its distal joint closed; never at
    /// a free end).
    pub on_substrate: bool,
}

impl Solution {
    /// The stress on the distal face at the `n` times `t0 + k dt`: linear between the steps'
    /// midpoints, zero before the first, the last step's after the run.
    pub fn transmitted_at(&self, t0: f64, dt: f64, n: usize) -> Vec<f64> {
        let (ts, v) = (&self.t_s, &self.transmitted_pa);
        let mut out = Vec::with_capacity(n);
        let mut k = 0;
        for i in 0..n {
            let t = t0 + i as f64 * dt;
            while k + 1 < ts.len() && ts[k + 1] < t {
                k += 1;
            }
            out.push(if ts.is_empty() || t <= ts[0] {
                0.0
            } else if k + 1 >= ts.len() {
                v[k]
            } else {
                let f = (t - ts[k]) / (ts[k + 1] - ts[k]);
                v[k] * (1.0 - f) + v[k + 1] * f
            });
        }
        out
    }
}

/// The histories, one entry a step at its middle.
pub(super) struct History {
    t_s: Vec<f64>,
    transmitted: Vec<f64>,
    face_pa: Vec<f64>,
    face_v: Vec<f64>,
}

impl History {
    pub(super) fn with_capacity(cap: usize) -> History {
        History {
            t_s: Vec::with_capacity(cap),
            transmitted: Vec::with_capacity(cap),
            face_pa: Vec::with_capacity(cap),
            face_v: Vec::with_capacity(cap),
        }
    }

    #[inline]
    pub(super) fn push(&mut self, t: f64, st: &Step) {
        self.t_s.push(t);
        self.transmitted.push(st.distal_sigma);
        self.face_pa.push(st.face_sigma);
        self.face_v.push(st.face_v);
    }
}

/// The x-t field as the run goes: every `n / 500`-th cell (rounded up) at the asked rows'
/// times.
pub(super) struct XtRecorder {
    cols: Vec<usize>,
    times: Vec<f64>,
    sigma: Array2<f64>,
    v: Array2<f64>,
    eps: Array2<f64>,
    row: usize,
    taken: Vec<f64>,
}

impl XtRecorder {
    pub(super) fn new(p: &Problem) -> XtRecorder {
        let stride = p.cells.div_ceil(500);
        let cols: Vec<usize> = (0..p.cells).step_by(stride).collect();
        let times: Vec<f64> = match p.xt_rows {
            0 => Vec::new(),
            1 => vec![p.t_end],
            r => (0..r)
                .map(|k| p.t_end * k as f64 / (r - 1) as f64)
                .collect(),
        };
        let shape = (times.len(), cols.len());
        XtRecorder {
            cols,
            sigma: Array2::<f64>::zeros(shape),
            v: Array2::<f64>::zeros(shape),
            eps: Array2::<f64>::zeros(shape),
            row: 0,
            taken: Vec::with_capacity(times.len()),
            times,
        }
    }

    /// The rows whose time the bar has reached; `all`: the rows left at the end of the run (a
    /// row time of t_end k / (r - 1) may round past t_end).
    #[inline]
    pub(super) fn take(&mut self, bar: &Bar, all: bool) {
        while self.row < self.times.len() && (all || bar.t >= self.times[self.row]) {
            for (c, &i) in self.cols.iter().enumerate() {
                self.sigma[[self.row, c]] = bar.sig[i];
                self.v[[self.row, c]] = bar.v[i];
                self.eps[[self.row, c]] = bar.eps[i];
            }
            self.taken.push(bar.t);
            self.row += 1;
        }
    }

    /// The field, when rows were asked for.
    pub(super) fn field(self, dx: f64) -> Option<XtField> {
        (!self.times.is_empty()).then(|| XtField {
            t_s: self.taken,
            x_m: self.cols.iter().map(|&i| (i as f64 + 0.5) * dx).collect(),
            sigma_pa: self.sigma,
            v_m_s: self.v,
            eps: self.eps,
        })
    }
}

/// The run's answer from the bar at its end: the histories, the profiles, the budgets.
pub(super) fn solution(
    bar: &Bar,
    history: History,
    profiles: Vec<Profile>,
    xt: Option<XtField>,
    clock: Instant,
) -> Solution {
    let dx = bar.dx;
    let momentum: f64 = bar.v.iter().map(|v| bar.foam.rho0 * v * dx).sum();
    let energy = bar.energy();
    let permanent_strain = bar.permanent_strain();
    let impactor = match bar.left {
        Left::Impactor { m, v, gap } => Some(ImpactorEnd {
            speed_m_s: v,
            kinetic_j_m2: 0.5 * m * v * v,
            in_contact: gap <= 0.0,
        }),
        _ => None,
    };
    Solution {
        x_m: (0..bar.n).map(|i| (i as f64 + 0.5) * dx).collect(),
        t_s: history.t_s,
        transmitted_pa: history.transmitted,
        face_pa: history.face_pa,
        face_v_m_s: history.face_v,
        profiles,
        final_state: bar.profile(),
        permanent_strain,
        energy,
        impulse: Impulse {
            applied: bar.applied,
            transmitted: bar.transmitted,
            momentum_in_bar: momentum,
        },
        stats: Stats {
            steps: bar.steps,
            cell_updates: bar.cell_updates,
            first_order_steps: bar.first_order_steps,
            wall_s: clock.elapsed().as_secs_f64(),
        },
        xt,
        impactor,
        separations: bar.limited.then(|| bar.separations.clone()),
        separations_dropped: bar.separations_dropped,
        pieces: bar.limited.then(|| bar.pieces()),
    }
}
