//! The closed shock tube on a Lagrangian grid: the ALE grid of seed Eqs 3.18-3.21 with every
//! face moving with the gas (V_c = v in Eq 3.20, so no mass crosses a face). Each cell keeps
//! its mass and its gas, so a helium driver and an air driven section stay apart with a
//! sharp contact. Through a face moving at u* the flux is (0, p, p u) (Eq 3.19 with V = 0).
//!
//! Fluxes, per step:
//! - the exact Riemann solution at every face (Toro; each side its own gamma), Newton
//!   warm-started from the face's star pressure of the step before;
//! - Godunov: the star state; TVD WAF (Eqs 3.22-3.24): in mass coordinates the Riemann fan
//!   has two acoustic waves (the contact does not move), each taken as one wave whose mass
//!   speed is its chord C_K = (p* - p_K) / (u_K - u*) (the exact mass flux for a shock),
//!   Courant number dt C_K / m_K, and the SUPERBEE limiter on the pressure jumps (Eq 3.24;
//!   the same phi as the foam solver's, [`crate::physics::fv::limiter`]). A cell whose
//!   second-order update loses positive density or pressure is redone with the Godunov flux
//!   on its two faces (locally first order).
//! - the ends: the target end is a wall (mirror ghost, Eq 3.26) or a moving boundary whose
//!   star state (p, u) the caller supplies (the air-foam interface, Eq 3.35); the driver's
//!   back end is a wall. Boundary faces carry their star state.
//!
//! Quasi-1-D: the cross-section A(x) may vary (the driver-to-driven nozzle). Cell volumes
//! are exact integrals of A between the faces, the momentum gets the wall force p_i (A_r -
//! A_l), which keeps gas at rest at rest in the nozzle; the energy has no source (the walls
//! do not move). Masses, momenta and energies are per unit area of the driven section;
//! positions and widths in metres.

use crate::physics::exact::gas_riemann::{star_pu, star_pu_adaptive_c, GasError, Prim};
use crate::physics::fv::limiter::{ratio, Limiter};

/// The numerical flux of the tube.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TubeScheme {
    /// TVD WAF with SUPERBEE: second order.
    Waf,
    /// The Godunov flux of the exact solution: first order.
    Godunov,
}

/// The cross-section along the tube, relative to the driven section's.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Area {
    Uniform,
    /// A nozzle from diameter `ratio` (relative to the driven diameter) down to 1 between
    /// `start_m` and `start_m + length_m`, the diameter following half a cosine (a smooth
    /// contraction: the seed's "decreased smoothly", Sec 5.2.1); the tube is `ratio` wide
    /// before it and 1 after.
    Nozzle {
        start_m: f64,
        length_m: f64,
        ratio: f64,
    },
}

impl Area {
    /// A(x) / A_driven.
    pub fn at(&self, x: f64) -> f64 {
        match *self {
            Area::Uniform => 1.0,
            Area::Nozzle {
                start_m,
                length_m,
                ratio,
            } => {
                let s = ((x - start_m) / length_m).clamp(0.0, 1.0);
                let d =
                    0.5 * (ratio + 1.0) + 0.5 * (ratio - 1.0) * (std::f64::consts::PI * s).cos();
                d * d
            }
        }
    }

    /// The volume per driven area from x = 0 to x: the integral of A(x) / A_driven, exact.
    pub fn volume(&self, x: f64) -> f64 {
        match *self {
            Area::Uniform => x,
            Area::Nozzle {
                start_m,
                length_m,
                ratio,
            } => {
                let (al, be) = (0.5 * (ratio + 1.0), 0.5 * (ratio - 1.0));
                let pi = std::f64::consts::PI;
                // integral over the nozzle of (al + be cos(pi s / L))^2 ds from 0 to s
                let inside = |s: f64| {
                    let th = pi * s / length_m;
                    (al * al + 0.5 * be * be) * s
                        + 2.0 * al * be * length_m / pi * th.sin()
                        + 0.25 * be * be * length_m / pi * (2.0 * th).sin()
                };
                let before = ratio * ratio * x.min(start_m);
                if x <= start_m {
                    before
                } else if x <= start_m + length_m {
                    before + inside(x - start_m)
                } else {
                    before + inside(length_m) + (x - start_m - length_m)
                }
            }
        }
    }
}

/// The gas column, left (driver back wall) to right (target end).
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Cell states (gamma per cell).
    pub cells: Vec<Prim>,
    /// Cell widths.
    pub widths: Vec<f64>,
}

impl Column {
    /// Sections of uniform gas, left to right: (state, length, cells).
    pub fn sections(parts: &[(Prim, f64, usize)]) -> Column {
        let mut cells = Vec::new();
        let mut widths = Vec::new();
        for &(w, len, n) in parts {
            for _ in 0..n {
                cells.push(w);
                widths.push(len / n as f64);
            }
        }
        Column { cells, widths }
    }
}

/// A tube to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Tube {
    pub column: Column,
    pub area: Area,
    pub scheme: TubeScheme,
    pub cfl: f64,
    /// The driver's back end.
    pub left: LeftEnd,
}

/// The driver's back end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LeftEnd {
    /// A wall at rest (mirror ghost, Eq 3.26).
    Wall,
    /// A prescribed ghost state outside the back end (seed Eq 3.36: v = 0, rho = 1.225
    /// kg/m^3, p = 0.1 atm "at the virtual grid points at the left boundary until a blast
    /// pressure wave formed"): the face solves the Riemann problem between the ghost and the
    /// first cell and moves with its star velocity (gas leaves the column if the ghost's
    /// pressure is lower), until `until_s`; a wall at rest after that.
    Ghost { state: Prim, until_s: f64 },
}

/// The target end's face for a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RightFace {
    /// A wall at rest.
    Wall,
    /// A moving boundary with this star pressure and velocity over the step.
    Moving { p: f64, u: f64 },
}

/// The gas column in time: the state and the per-face work arrays (no allocation per step).
#[derive(Debug, Clone)]
pub struct Lagrangian {
    /// Cell states.
    pub cells: Vec<Prim>,
    /// Face positions (n + 1).
    pub faces: Vec<f64>,
    mass: Vec<f64>,
    mom: Vec<f64>,
    energy: Vec<f64>,
    area: Area,
    scheme: TubeScheme,
    cfl: f64,
    left: LeftEnd,
    // per face: star state, chord mass speeds of the two waves, pressure jumps, fluxes
    ps: Vec<f64>,
    us: Vec<f64>,
    cl: Vec<f64>,
    cr: Vec<f64>,
    dq1: Vec<f64>,
    dq2: Vec<f64>,
    fp: Vec<f64>,
    fu: Vec<f64>,
    fpu: Vec<f64>,
    first_order: Vec<bool>,
    /// Sound speed of each cell at the step's start.
    c: Vec<f64>,
    // the candidate update
    new_faces: Vec<f64>,
    new_cells: Vec<Prim>,
    new_mom: Vec<f64>,
    new_energy: Vec<f64>,
    /// Time and steps taken.
    pub t: f64,
    pub steps: u64,
    /// Steps in which some cell was redone first order to stay positive.
    pub positivity_fixes: u64,
    /// Energy per unit driven area that left through the back end (the work of the gas on a
    /// ghost it flows out into; zero for a wall).
    pub back_end_out: f64,
}

impl Lagrangian {
    pub fn new(tube: &Tube) -> Lagrangian {
        let col = &tube.column;
        let n = col.cells.len();
        let mut faces = vec![0.0; n + 1];
        for i in 0..n {
            faces[i + 1] = faces[i] + col.widths[i];
        }
        let vol: Vec<f64> = (0..n)
            .map(|i| tube.area.volume(faces[i + 1]) - tube.area.volume(faces[i]))
            .collect();
        let mass: Vec<f64> = (0..n).map(|i| col.cells[i].rho * vol[i]).collect();
        let mom = (0..n).map(|i| mass[i] * col.cells[i].u).collect();
        let energy = (0..n)
            .map(|i| {
                let w = &col.cells[i];
                vol[i] * (w.p / (w.gamma - 1.0) + 0.5 * w.rho * w.u * w.u)
            })
            .collect();
        let z = |x: f64| vec![x; n + 1];
        Lagrangian {
            cells: col.cells.clone(),
            c: vec![0.0; n],
            new_cells: col.cells.clone(),
            new_mom: vec![0.0; n],
            new_energy: vec![0.0; n],
            new_faces: faces.clone(),
            faces,
            mass,
            mom,
            energy,
            area: tube.area,
            scheme: tube.scheme,
            cfl: tube.cfl,
            left: tube.left,
            ps: z(0.0),
            us: z(0.0),
            cl: z(0.0),
            cr: z(0.0),
            dq1: z(0.0),
            dq2: z(0.0),
            fp: z(0.0),
            fu: z(0.0),
            fpu: z(0.0),
            first_order: vec![false; n + 1],
            t: 0.0,
            steps: 0,
            positivity_fixes: 0,
            back_end_out: 0.0,
        }
    }

    /// The cell at the target end (the gas state of the air-foam interface problem).
    pub fn last(&self) -> Prim {
        self.cells[self.cells.len() - 1]
    }

    /// The star pressure on the target end's face in the last step.
    pub fn wall_pressure(&self) -> f64 {
        self.ps[self.cells.len()]
    }

    /// The pressure of the cell over position x (clamped to the tube).
    pub fn pressure_at(&self, x: f64) -> f64 {
        let n = self.cells.len();
        let k = self.faces.partition_point(|&f| f <= x).clamp(1, n) - 1;
        self.cells[k].p
    }

    /// Total energy of the gas per unit driven area.
    pub fn total_energy(&self) -> f64 {
        self.energy.iter().sum()
    }

    /// Solve the interior faces' and the back end's Riemann problems and return the
    /// largest stable step: CFL times the smallest cell width over the fastest wave
    /// entering it (its sound speed, or a shock's speed relative to the gas), and no later
    /// than the release of a ghost back end.
    pub fn prepare(&mut self) -> Result<f64, GasError> {
        let n = self.cells.len();
        for i in 0..n {
            self.c[i] = self.cells[i].c();
        }
        let ghost = match self.left {
            LeftEnd::Ghost { state, until_s } if self.t < until_s => Some(state),
            _ => None,
        };
        for j in 0..n {
            let (l, r, cl, cr) = if j == 0 {
                let c = self.cells[0];
                match ghost {
                    Some(g) => (g, c, g.c(), self.c[0]),
                    None => (Prim { u: -c.u, ..c }, c, self.c[0], self.c[0]),
                }
            } else {
                (self.cells[j - 1], self.cells[j], self.c[j - 1], self.c[j])
            };
            let guess = (self.ps[j] > 0.0).then_some(self.ps[j]);
            let (p, u) = star_pu_adaptive_c(&l, &r, cl, cr, guess)?;
            self.ps[j] = p;
            self.us[j] = if j == 0 && ghost.is_none() { 0.0 } else { u };
            self.cl[j] = chord(&l, cl, p, l.u - u);
            self.cr[j] = chord(&r, cr, p, u - r.u);
            self.dq1[j] = p - l.p;
            self.dq2[j] = r.p - p;
        }
        // The wave the target end sends back into the last cell, taken as a wall's: the
        // reflected shock is the fastest wave there (a yielding face, as in the coupled
        // runs, sends a weaker one), and leaving it out let a strong shock's reflection
        // collapse the last cell (p4/p1 = 1432 at CFL 0.95, found by tests/stability.rs).
        let last = self.cells[n - 1];
        let guess = (self.ps[n] > 0.0).then_some(self.ps[n]);
        let (pw, _) = star_pu_adaptive_c(
            &last,
            &Prim { u: -last.u, ..last },
            self.c[n - 1],
            self.c[n - 1],
            guess,
        )?;
        self.cl[n] = chord(&last, self.c[n - 1], pw, last.u);
        let mut dt = f64::INFINITY;
        for i in 0..n {
            let w = &self.cells[i];
            let width = self.faces[i + 1] - self.faces[i];
            // mass speeds into cell i: the right wave of face i, the left wave of face i + 1
            let c_mass = (w.rho * self.c[i]).max(self.cr[i]).max(self.cl[i + 1]);
            dt = dt.min(self.cfl * width * w.rho / c_mass);
        }
        // the ghost is released at its time exactly
        if let LeftEnd::Ghost { until_s, .. } = self.left {
            if self.t < until_s {
                dt = dt.min(until_s - self.t);
            }
        }
        Ok(dt)
    }

    /// Advance by dt (at most what [`Lagrangian::prepare`] returned) with the target end's
    /// face as given.
    pub fn advance(&mut self, dt: f64, right: RightFace) -> Result<(), GasError> {
        let n = self.cells.len();
        let (pn, un) = match right {
            RightFace::Wall => {
                let c = self.cells[n - 1];
                let guess = (self.ps[n] > 0.0).then_some(self.ps[n]);
                let (p, _) = star_pu(&c, &Prim { u: -c.u, ..c }, guess)?;
                (p, 0.0)
            }
            RightFace::Moving { p, u } => (p, u),
        };
        self.ps[n] = pn;
        self.us[n] = un;
        self.first_order.iter_mut().for_each(|f| *f = false);
        for attempt in 0..2 {
            self.fluxes(dt);
            match self.update(dt) {
                Ok(()) => break,
                Err(bad) if attempt == 0 && self.scheme == TubeScheme::Waf => {
                    self.positivity_fixes += 1;
                    for i in bad {
                        self.first_order[i] = true;
                        self.first_order[i + 1] = true;
                    }
                }
                Err(bad) => {
                    return Err(GasError::State(self.new_cells[bad[0]]));
                }
            }
        }
        self.back_end_out -= dt * self.face_areas(0, dt).0 * self.fpu[0];
        self.t += dt;
        self.steps += 1;
        Ok(())
    }

    fn fluxes(&mut self, dt: f64) {
        let n = self.cells.len();
        for j in [0, n] {
            self.fp[j] = self.ps[j];
            self.fu[j] = self.us[j];
            self.fpu[j] = self.ps[j] * self.us[j];
        }
        for j in 1..n {
            let (l, r) = (&self.cells[j - 1], &self.cells[j]);
            let (p, u) = (self.ps[j], self.us[j]);
            if self.scheme == TubeScheme::Godunov || self.first_order[j] {
                self.fp[j] = p;
                self.fu[j] = u;
                self.fpu[j] = p * u;
                continue;
            }
            let lim = Limiter::Superbee;
            let nu1 = (dt * self.cl[j] / self.mass[j - 1]).min(1.0);
            let nu2 = (dt * self.cr[j] / self.mass[j]).min(1.0);
            let r1 = ratio(self.dq1[(j + 1).min(n)], self.dq1[j]);
            let r2 = ratio(self.dq2[j - 1], self.dq2[j]);
            let p1 = lim.phi(r1, nu1);
            let p2 = lim.phi(r2, nu2);
            let waf =
                |ql: f64, qs: f64, qr: f64| 0.5 * ((ql + qr) + p1 * (qs - ql) - p2 * (qr - qs));
            self.fp[j] = waf(l.p, p, r.p);
            self.fu[j] = waf(l.u, u, r.u);
            self.fpu[j] = waf(l.p * l.u, p * u, r.p * r.u);
        }
    }

    /// The state cell i would take with the current fluxes: (state, momentum, energy).
    #[inline]
    fn candidate(&self, i: usize, dt: f64, vol: f64) -> (Prim, f64, f64) {
        let (al, ar) = self.face_areas(i, dt);
        let w = &self.cells[i];
        let m = self.mass[i];
        let mom = self.mom[i] - dt * ((ar * self.fp[i + 1] - al * self.fp[i]) - w.p * (ar - al));
        let e = self.energy[i] - dt * (ar * self.fpu[i + 1] - al * self.fpu[i]);
        let rho = m / vol;
        let u = mom / m;
        let p = (w.gamma - 1.0) * (e / vol - 0.5 * rho * u * u);
        (
            Prim {
                rho,
                u,
                p,
                gamma: w.gamma,
            },
            mom,
            e,
        )
    }

    /// The volume between the candidate faces of cell i.
    #[inline]
    fn new_volume(&self, i: usize) -> f64 {
        let (xl, xr) = (self.new_faces[i], self.new_faces[i + 1]);
        match self.area {
            Area::Uniform => xr - xl,
            a => a.volume(xr) - a.volume(xl),
        }
    }

    /// The areas of cell i's faces at mid-step.
    #[inline]
    fn face_areas(&self, i: usize, dt: f64) -> (f64, f64) {
        match self.area {
            Area::Uniform => (1.0, 1.0),
            a => (
                a.at(self.faces[i] + 0.5 * dt * self.fu[i]),
                a.at(self.faces[i + 1] + 0.5 * dt * self.fu[i + 1]),
            ),
        }
    }

    /// Update every cell; on failure nothing is changed and the cells that left the
    /// admissible states are returned.
    fn update(&mut self, dt: f64) -> Result<(), Vec<usize>> {
        let n = self.cells.len();
        for j in 0..=n {
            self.new_faces[j] = self.faces[j] + dt * self.fu[j];
        }
        let mut bad = Vec::new();
        for i in 0..n {
            let vol = self.new_volume(i);
            let (c, mom, e) = self.candidate(i, dt, vol);
            if !(vol > 0.0 && c.rho > 0.0 && c.p > 0.0 && c.p.is_finite() && c.u.is_finite()) {
                bad.push(i);
            }
            self.new_cells[i] = c;
            self.new_mom[i] = mom;
            self.new_energy[i] = e;
        }
        if !bad.is_empty() {
            return Err(bad);
        }
        std::mem::swap(&mut self.cells, &mut self.new_cells);
        std::mem::swap(&mut self.mom, &mut self.new_mom);
        std::mem::swap(&mut self.energy, &mut self.new_energy);
        std::mem::swap(&mut self.faces, &mut self.new_faces);
        Ok(())
    }
}

/// The mass speed of the wave that takes state k to pressure p with velocity change du
/// (|du| = |f_K(p)|): the chord |p - p_K| / |du|, the exact mass flux of a shock; the
/// acoustic impedance rho c for a vanishing wave.
#[inline]
fn chord(k: &Prim, c: f64, p: f64, du: f64) -> f64 {
    let z = k.rho * c;
    let dp = p - k.p;
    if dp.abs() <= 1e-9 * k.p || du == 0.0 {
        z
    } else {
        (dp / du).abs().max(1e-3 * z)
    }
}

/// The run: the pressure at the target end over time, and the end state.
#[derive(Debug, Clone, PartialEq)]
pub struct TubeRun {
    /// Time at the end of each step.
    pub t_s: Vec<f64>,
    /// Pressure of the cell at the target end after each step.
    pub end_pa: Vec<f64>,
    pub column: Column,
    /// Face positions at the end (n + 1).
    pub faces_m: Vec<f64>,
    pub steps: u64,
    /// Pressure at each gauge position (fixed in space) after each step.
    pub gauge_pa: Vec<Vec<f64>>,
    /// Star pressure on the target end's wall over each step.
    pub wall_pa: Vec<f64>,
    pub positivity_fixes: u64,
}

/// A run of the tube: the closed tube marched to `t_end`, recording the pressure of the cell
/// over each gauge position (metres from the back end of the driver, fixed in space).
#[derive(Debug, Clone, PartialEq)]
pub struct TubeProblem {
    pub tube: Tube,
    pub t_end: f64,
    pub gauges: Vec<f64>,
}

/// Run the tube problem (the gas solvers' one signature: `run(&Problem)`,
/// `run_within(&Problem, &Limits)`, `estimate(&Problem)`).
pub fn run(p: &TubeProblem) -> Result<TubeRun, GasError> {
    run_within(p, &crate::physics::work::Limits::default())
}

/// A DAQ's record of a step history: means over the intervals [k, k + 1) / rate of a history held constant over each step
/// (`t_ends[i]` ends step i, which started at the step before's end or 0): the times (the
/// intervals' ends, up to t_end) and the means.
pub fn sampled(t_ends: &[f64], values: &[f64], rate: f64, t_end: f64) -> (Vec<f64>, Vec<f64>) {
    let n = (t_end * rate).floor() as usize;
    let mut out = Vec::with_capacity(n);
    let (mut i, mut t0) = (0, 0.0f64);
    for k in 0..n {
        let (a, b) = (k as f64 / rate, (k + 1) as f64 / rate);
        let mut acc = 0.0;
        while i < t_ends.len() {
            let lo = t0.max(a);
            let hi = t_ends[i].min(b);
            if hi > lo {
                acc += values[i] * (hi - lo);
            }
            if t_ends[i] > b {
                break;
            }
            t0 = t_ends[i];
            i += 1;
        }
        out.push(acc * rate);
    }
    ((1..=n).map(|k| k as f64 / rate).collect(), out)
}

/// The work and memory of a run of `tube` to `t_end` recording `gauges` histories.
///
/// The step is CFL times the narrowest cell over the fastest wave. The fastest wave is
/// bounded by |u| + c over the column's states and the star states of the Riemann problem
/// between its highest- and lowest-pressure cells (Lax's condition); Lagrangian cells shrink
/// as the gas is compressed, so the narrowest cell is taken as the narrowest at the start
/// over the incident shock's density ratio. The estimate errs high, as a guard should
/// (about 2x the steps of the seed's helium/air tube, measured: 4076 steps to 3.2 ms).
pub fn estimate(p: &TubeProblem) -> (f64, f64) {
    estimate_recording(&p.tube, p.t_end, p.gauges.len())
}

/// [`estimate`] of `tube` to `t_end` recording `gauges` histories (a coupled run records its
/// own).
pub(crate) fn estimate_recording(tube: &Tube, t_end: f64, gauges: usize) -> (f64, f64) {
    let cells = &tube.column.cells;
    let n = cells.len() as f64;
    let wmin = tube
        .column
        .widths
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let mut smax = cells.iter().map(|s| s.u.abs() + s.c()).fold(0.0, f64::max);
    let mut compression: f64 = 1.0;
    let hi = cells.iter().max_by(|a, b| a.p.total_cmp(&b.p));
    let lo = cells.iter().min_by(|a, b| a.p.total_cmp(&b.p));
    if let (Some(l), Some(r)) = (hi, lo) {
        if let Ok(st) = crate::physics::exact::gas_riemann::star(l, r) {
            for (rho, g) in [(st.rho_l, l.gamma), (st.rho_r, r.gamma)] {
                let s = Prim {
                    rho,
                    u: st.u,
                    p: st.p,
                    gamma: g,
                };
                smax = smax.max(s.u.abs() + s.c());
            }
            compression = (st.rho_r / r.rho).max(1.0);
        }
    }
    let steps = t_end * 1.1 * smax * compression / (tube.cfl * wmin);
    cost(steps, n, gauges)
}

/// The work and memory of `steps` steps of `n` cells recording `gauges` histories: the
/// cell updates at [`UPDATE_COST`], and 8 bytes a step for time, end, wall and each gauge
/// beside the column's 20 numbers a cell.
fn cost(steps: f64, n: f64, gauges: usize) -> (f64, f64) {
    (
        steps * n * UPDATE_COST,
        8.0 * (steps * (3.0 + gauges as f64) + 20.0 * n),
    )
}

/// One cell update of the gas tube in the limits' units (a foam cell update,
/// [`crate::physics::work::UPDATES_PER_S`]): the gas tube's two Riemann problems a face and
/// its WAF fluxes run 4.9e6 cell updates/s here against the foam's 2.2e7 (measured: 2e9
/// updates of the 2000-cell tube took 405 s), so the default limit is the same minute and a
/// half of waiting for either.
pub const UPDATE_COST: f64 = 4.5;

/// [`run`] within `limits`: refused up front when [`estimate`] exceeds them.
pub fn run_within(
    p: &TubeProblem,
    limits: &crate::physics::work::Limits,
) -> Result<TubeRun, GasError> {
    let (tube, t_end, gauges) = (&p.tube, p.t_end, &p.gauges[..]);
    let (updates, bytes) = estimate(p);
    crate::physics::work::admit(
        &format!(
            "a shock-tube run of {} cells over {t_end} s",
            tube.column.cells.len()
        ),
        updates,
        bytes,
        limits,
        "use fewer cells or a shorter window",
    )?;
    let mut g = Lagrangian::new(tube);
    let mut t_s = Vec::new();
    let mut end_pa = Vec::new();
    let mut gauge_pa = vec![Vec::new(); gauges.len()];
    let mut wall_pa = Vec::new();
    let n = tube.column.cells.len() as f64;
    while g.t < t_end {
        if g.steps % 64 == 0 {
            crate::physics::work::check_interrupt(g.t)?;
        }
        let dt = g.prepare()?.min(t_end - g.t);
        // the limits hold during the run too: the estimate sees the incident shock's
        // compression, but the driven gas of an extreme pressure ratio is squeezed into a
        // layer far thinner (helium 1e4 bar on air 1e-3 bar: 3.3 m into 5 mm, cells of
        // 1 um, steps of 0.3 ns: > 300 000 steps where 1 000 were estimated; issue 31 case
        // 9), so a run past the limits stops with what it would have needed at its pace
        let (done, held) = cost(g.steps as f64, n, gauges.len());
        if done > limits.max_cell_updates || held > limits.max_bytes {
            let left = (t_end - g.t) / dt;
            let steps_needed = g.steps as f64 + left;
            let (updates, bytes) = cost(steps_needed, n, gauges.len());
            return Err(GasError::TooMuchWork(Box::new(
                crate::physics::work::TooMuchWork {
                    what: format!(
                        "a shock-tube run of {} cells over {t_end} s (stopped at t = {:.4e} s after {} steps: the time step has shrunk to {dt:.2e} s)",
                        tube.column.cells.len(),
                        g.t,
                        g.steps
                    ),
                    updates,
                    mib: bytes / (1024.0 * 1024.0),
                    max_updates: limits.max_cell_updates,
                    max_mib: limits.max_bytes / (1024.0 * 1024.0),
                    hint: "the gas is compressed far past the estimate's incident shock (an extreme pressure ratio); use a lower pressure ratio, fewer cells or a shorter window".into(),
                },
            )));
        }
        g.advance(dt, RightFace::Wall)?;
        if t_end - g.t <= 1e-12 * t_end {
            g.t = t_end;
        }
        t_s.push(g.t);
        end_pa.push(g.last().p);
        wall_pa.push(g.wall_pressure());
        for (k, &x) in gauges.iter().enumerate() {
            gauge_pa[k].push(g.pressure_at(x));
        }
    }
    let n = g.cells.len();
    let widths = (0..n).map(|i| g.faces[i + 1] - g.faces[i]).collect();
    Ok(TubeRun {
        t_s,
        end_pa,
        faces_m: g.faces.clone(),
        column: Column {
            cells: g.cells,
            widths,
        },
        steps: g.steps,
        gauge_pa,
        wall_pa,
        positivity_fixes: g.positivity_fixes,
    })
}

#[cfg(test)]
mod tests;
