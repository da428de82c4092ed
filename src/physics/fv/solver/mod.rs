//! The time loop of the finite-volume model: Eq 4.14 with the fluxes of the exact Riemann
//! solution, per step:
//!
//! 1. the Riemann problem at every interior interface (Eq 4.13), and the one-sided problems
//!    at the two ends (Eqs 4.20-4.22: the mirror ghost cells of Eqs 4.20-4.21 make the
//!    boundary Riemann problem's star state exactly (v_B, sigma_B), so it is solved
//!    directly: v_LB = f_R(p) for a pressure, Eq 4.22);
//! 2. the step from the fastest wave, dt = CFL dX / S_max (S_max >= a_E; faster only when a
//!    shock near densification outruns the precursor);
//! 3. the TVD WAF flux (Eq 4.15) with one fictitious wave per side (speeds Eq 4.23) and the
//!    limiter of Eq 4.19 on q = sigma (Eq 4.18), or the Godunov flux; at the two boundary
//!    interfaces the flux is the boundary's own star state, so the impulse passed in is
//!    exactly the applied one;
//! 4. the update (Eq 4.14) and the constitutive law of Eq 4.1 (critical point advanced).
//!
//! The pressure of a step is its mean over the step, (I(t + dt) - I(t)) / dt with the load's
//! exact integral: second-order in time, and the applied impulse is the load's to round-off.
//! A step whose second-order update would leave the model (eps >= 1 near densification) is
//! redone first order (the Godunov update averages exact solutions, all with eps < 1), with
//! halved steps if needed; such steps are counted.
//! Cells still at rest ahead of the first disturbance are not visited.
//!
//! Tension (issue 29, beyond the seed; [`crate::physics::material::Tension`]): when the foam
//! has a tensile strength, an interior interface whose star stress would go below minus the
//! strength of the weaker of its two cells (none for a crushed cell, none once broken), or
//! the distal end below minus its bond, opens: each side is then a free surface (stress
//! zero, the one-sided problem of a free end, first order there), and the gap between the
//! two sides grows with their velocities' difference. It closes when the gap does, and then
//! carries compression only. Momentum is conserved exactly (the two sides' fluxes are both
//! zero stress). The loaded face is driven by a pressure (or a gas), which pushes or pulls
//! whatever the sign, and cannot open; the impactor's contact already lets go. With no
//! strength set, no interface can open and the run is the seed's, to the last digit.

use super::limiter::ratio;
use super::{Distal, Drive, FvError, Problem, Scheme, Side};
use crate::numerics::optimize::interface_root;
use crate::physics::exact::gas_riemann::{gas_velocity, Prim};
use crate::physics::load::Load;
use crate::physics::material::{CriticalPoint, Unloading};
use crate::physics::work::{admit, Limits};
use crate::physics::{Setting, Stalled};
use std::time::Instant;

mod admit;
mod gas_loaded;
mod output;
mod separation;
use admit::check;
pub use admit::{admit_answer, answer_bytes, estimate};
pub use gas_loaded::{CoupledStep, GasLoadedBar};
use output::{solution, History, XtRecorder};
pub use output::{Energy, ImpactorEnd, Impulse, Piece, Profile, Solution, Stats, XtField};
pub use separation::Separation;

/// The loaded end during the run.
#[derive(Debug, Clone)]
enum Left {
    Pressure {
        load: Load,
        impulse_t: f64,
    },
    Impactor {
        m: f64,
        v: f64,
        gap: f64,
    },
    /// An incident bar ([`super::Drive::Bar`]): its wave's stress history, `1 / (rho c)` and
    /// `A_s / (A_b rho c)`.
    Bar {
        load: Load,
        impulse_t: f64,
        per_rho_c: f64,
        k: f64,
    },
    /// A gas against the face (the air-foam interface): its state next to the face and the
    /// ambient pressure the foam's zero stress stands for.
    Gas {
        gas: Prim,
        p_ambient: f64,
    },
}

/// The bar and its interface data; no allocation once built.
struct Bar {
    foam: super::Foam,
    n: usize,
    dx: f64,
    cfl: f64,
    scheme: Scheme,
    distal: Distal,
    init: Side,
    v: Vec<f64>,
    sig: Vec<f64>,
    eps: Vec<f64>,
    cpe: Vec<f64>,
    cps: Vec<f64>,
    /// The unloading line of each cell's critical point (its modulus, impedance, their
    /// reciprocals and wave speed).
    ul: Vec<Unloading>,
    // per interface j (between cells j-1 and j), j = 0..=n
    vst: Vec<f64>,
    sst: Vec<f64>,
    sl: Vec<f64>,
    sr: Vec<f64>,
    dq1: Vec<f64>,
    dq2: Vec<f64>,
    /// Star strains: in cell j-1 (left of interface j) and in cell j (right of it).
    el: Vec<f64>,
    er: Vec<f64>,
    fv: Vec<f64>,
    fs: Vec<f64>,
    /// Cells at and beyond `quiet` are still in the initial state.
    quiet: usize,
    /// Cells whose second-order update left the model (reused, no allocation).
    offending: Vec<usize>,
    /// 1.05^(-1 / alpha): the gap 1 - eps at which the envelope's stress is 5% higher.
    gap_factor: f64,
    /// Whether an interface can open (the foam has a tensile strength or a bond); if not,
    /// the arrays below are unused.
    limited: bool,
    /// Per interface: broken once (holds no tension since), open over this step, the gap
    /// between its two sides (m), the star velocity on its right side (cell j's; on the
    /// left, `vst`), the flux velocity cell j sees at its left face (`fv` is cell j-1's at
    /// its right face; the two differ only where open).
    broken: Vec<bool>,
    open: Vec<bool>,
    /// Per cell: what it holds in tension ([`Bar::cell_strength`], kept as its critical
    /// point moves).
    strength: Vec<f64>,
    gap: Vec<f64>,
    vsr: Vec<f64>,
    fvr: Vec<f64>,
    /// Where the bar came apart and closed again, in the order it opened; `event_of[j]`:
    /// 1 + the index of interface j's open separation, or 0.
    separations: Vec<Separation>,
    event_of: Vec<usize>,
    separations_dropped: u64,
    t: f64,
    left: Left,
    // budgets
    work: f64,
    out: f64,
    applied: f64,
    transmitted: f64,
    steps: u64,
    cell_updates: u64,
    max_updates: f64,
    first_order_steps: u64,
}

/// At most this many separations are kept (a shattering bar would open at every interface,
/// again and again); the rest are counted in [`Solution::separations_dropped`].
pub const MAX_SEPARATIONS: usize = 10_000;

/// The outcome of one step.
struct Step {
    dt: f64,
    face_sigma: f64,
    face_v: f64,
    distal_sigma: f64,
}

impl Bar {
    #[inline(always)]
    fn side(&self, i: usize) -> Side {
        Side::with_line(
            self.v[i],
            self.sig[i],
            self.eps[i],
            CriticalPoint {
                eps: self.cpe[i],
                sigma: self.cps[i],
            },
            self.ul[i],
        )
    }

    /// The right boundary's star state (sigma, v, fictitious wave speed, strain behind).
    fn distal_star(&self) -> (f64, f64, f64, f64) {
        let f = &self.foam;
        let side = self.side(self.n - 1);
        match self.distal {
            Distal::Fixed => {
                let (s, e, spd) = f.solve_boundary(&side, 0.0, side.v, self.sst[self.n]);
                (s, 0.0, spd, e)
            }
            Distal::Free => {
                let (phi, e, spd) = f.prescribed_stress(&side, 0.0);
                (0.0, side.v - phi, spd, e)
            }
            Distal::Elastic { rho, c } => {
                let k = 1.0 / (rho * c);
                let s0 = self.init.sigma;
                let (s, e, spd) = f.solve_boundary(&side, k, side.v + s0 * k, self.sst[self.n]);
                (s, (s - s0) * k, spd, e)
            }
        }
    }

    /// The loaded face's star state for a step dt: (sigma, v, wave speed, strain behind).
    fn face_star(&self, dt: f64) -> (f64, f64, f64, f64) {
        let f = &self.foam;
        let side = self.side(0);
        match &self.left {
            Left::Pressure { load, impulse_t } => {
                let p = (load.impulse(self.t + dt) - impulse_t) / dt;
                let (phi, e, spd) = f.prescribed_stress(&side, p);
                (p, side.v + phi, spd, e)
            }
            Left::Impactor { m, v, gap } => {
                if *gap <= 0.0 {
                    // contact: V - sigma dt / 2m = v_1 + phi(sigma), the impactor's mean speed
                    let k = dt / (2.0 * m);
                    let (s, e, spd) = f.solve_boundary(&side, k, v - side.v, self.sst[0]);
                    if s >= 0.0 {
                        return (s, v - s * k, spd, e);
                    }
                }
                let (phi, e, spd) = f.prescribed_stress(&side, 0.0);
                (0.0, side.v + phi, spd, e)
            }
            Left::Bar {
                load,
                impulse_t,
                per_rho_c,
                k,
            } => {
                // the bar's face: v = 2 sigma_i / (rho c) - sigma k, the step's mean wave
                let si = (load.impulse(self.t + dt) - impulse_t) / dt;
                let free = 2.0 * si * per_rho_c;
                let (s, e, spd) = f.solve_boundary(&side, *k, free - side.v, self.sst[0]);
                if s >= 0.0 {
                    return (s, free - s * k, spd, e);
                }
                let (phi, e, spd) = f.prescribed_stress(&side, 0.0);
                (0.0, side.v + phi, spd, e)
            }
            Left::Gas { gas, p_ambient } => {
                // the gas-solid Riemann problem: the gas's wave u_g - f_g(p) (Eq 3.27) meets
                // the foam's v_1 + phi(sigma) at sigma = p - p_ambient (the secant of Eq 3.35)
                let (gas, pa) = (*gas, *p_ambient);
                let mismatch =
                    |s: f64| gas_velocity(&gas, s + pa) - side.v - f.prescribed_stress(&side, s).0;
                let s = interface_root(mismatch, -pa, gas.p - pa, self.sst[0]);
                let (phi, e, spd) = f.prescribed_stress(&side, s);
                (s, side.v + phi, spd, e)
            }
        }
    }

    fn step(&mut self, dt_max: f64) -> Result<Step, FvError> {
        let n = self.n;
        let upd = (self.quiet + 1).min(n);
        let interior_end = if upd == n { n } else { upd };
        let mut smax = self.interior_stars(interior_end, self.foam.a_e);
        let (distal_sigma, distal_v) = self.distal_end(upd, &mut smax);
        let limit = self.cfl * self.dx;
        let dt = (limit / smax).min(dt_max);
        let (dt, face_sigma, face_v) = self.admissible_fluxes(upd, dt, dt_max)?;
        self.update_cells(upd, dt);
        if self.quiet < n && self.side(self.quiet) != self.init {
            self.quiet += 1;
        }
        self.close_step(upd, dt, (face_sigma, face_v), (distal_sigma, distal_v));
        Ok(Step {
            dt,
            face_sigma,
            face_v,
            distal_sigma,
        })
    }

    /// The Riemann problems at the interior interfaces `1..interior_end` (Eqs 4.9-4.13), or an
    /// open crack's two free faces; the fastest wave seen, from `smax`.
    ///
    /// (Measured, issue 51: the same loop over slices cut to its length, which needs no
    /// bounds checks, ran 25% slower whole run: its dozen slices' addresses and lengths do
    /// not stay in registers.)
    #[inline]
    fn interior_stars(&mut self, interior_end: usize, mut smax: f64) -> f64 {
        let f = self.foam;
        if interior_end < 2 {
            return smax;
        }
        // the cells do not change in this pass: the right side of one interface is the left
        // of the next
        let mut r = self.side(0);
        for j in 1..interior_end {
            let l = r;
            r = self.side(j);
            if self.limited && self.gap[j] > 0.0 {
                smax = smax.max(self.open_interior(j, &l, &r));
                continue;
            }
            let st = f.solve(&l, &r, self.sst[j]);
            if self.limited {
                if st.sigma < -self.interface_strength(j) {
                    smax = smax.max(self.open_interior(j, &l, &r));
                    continue;
                }
                self.open[j] = false;
                self.vsr[j] = st.v;
            }
            self.vst[j] = st.v;
            self.sst[j] = st.sigma;
            self.sl[j] = st.s_left;
            self.sr[j] = st.s_right;
            self.dq1[j] = st.sigma - l.sigma;
            self.dq2[j] = r.sigma - st.sigma;
            self.el[j] = st.eps_left;
            self.er[j] = st.eps_right;
            smax = smax.max(st.s_right).max(-st.s_left);
        }
        smax
    }

    /// The distal end's star state once the disturbance has reached it (the end lets go as a
    /// free end where a limited foam's bond breaks), else the undisturbed state; its wave
    /// speed raises `smax`.
    #[inline]
    fn distal_end(&mut self, upd: usize, smax: &mut f64) -> (f64, f64) {
        let (n, f) = (self.n, self.foam);
        if upd == n {
            let (mut s, mut v, mut spd, mut e) = self.distal_star();
            if self.limited {
                let opens = self.gap[n] > 0.0 || s < -self.interface_strength(n);
                self.open[n] = opens;
                if opens {
                    // the end lets go: a free end (as Distal::Free)
                    let side = self.side(n - 1);
                    let (phi, e_free, spd_free) = f.prescribed_stress(&side, 0.0);
                    (s, v, spd, e) = (0.0, side.v - phi, spd_free, e_free);
                    self.broken[n] = true;
                }
                self.vsr[n] = v;
            }
            self.sst[n] = s;
            self.vst[n] = v;
            self.sl[n] = -spd;
            self.el[n] = e;
            self.dq1[n] = s - self.sig[n - 1];
            *smax = smax.max(spd);
            (s, v)
        } else {
            (self.init.sigma, 0.0)
        }
    }

    /// The loaded face's star state and every interface's flux for a step of at most `dt`
    /// (shortened until the face's wave keeps the CFL limit); where the second-order update
    /// leaves the model, first order there (the fluxes either side of the cell), then
    /// everywhere, then halved steps. The step taken and the face's stress and velocity.
    #[inline]
    fn admissible_fluxes(
        &mut self,
        upd: usize,
        mut dt: f64,
        dt_max: f64,
    ) -> Result<(f64, f64, f64), FvError> {
        let limit = self.cfl * self.dx;
        let mut godunov = self.scheme == Scheme::Godunov;
        let mut attempts = 0;
        let (face_sigma, face_v) = loop {
            attempts += 1;
            let (mut fs0, mut fv0, mut spd, mut e0) = self.face_star(dt);
            for _ in 0..8 {
                if spd * dt <= limit * (1.0 + 1e-9) {
                    break;
                }
                dt = (limit / spd).min(dt_max);
                (fs0, fv0, spd, e0) = self.face_star(dt);
            }
            self.sst[0] = fs0;
            self.vst[0] = fv0;
            if self.limited {
                self.vsr[0] = fv0;
            }
            self.sr[0] = spd;
            self.er[0] = e0;
            self.dq2[0] = self.sig[0] - fs0;
            self.fluxes(upd, dt, godunov);
            let mut ok = self.admissible(upd, dt);
            for _ in 0..4 {
                if ok || godunov {
                    break;
                }
                for k in 0..self.offending.len() {
                    let i = self.offending[k];
                    for j in [i, i + 1] {
                        self.fv[j] = self.vst[j];
                        self.fs[j] = self.sst[j];
                        if self.limited {
                            self.fvr[j] = self.vsr[j];
                        }
                    }
                }
                ok = self.admissible(upd, dt);
            }
            if ok {
                break (fs0, fv0);
            }
            if !godunov {
                godunov = true;
            } else {
                dt *= 0.5;
            }
            if attempts > 60 || dt < 1e-300 {
                return Err(FvError::from(Stalled {
                    t_s: self.t,
                    why: "the update leaves the model (eps >= 1) however small the step"
                        .to_string(),
                }));
            }
        };
        if attempts > 1 {
            self.first_order_steps += 1;
        }
        Ok((dt, face_sigma, face_v))
    }

    /// Each disturbed cell's strain and velocity over the step (Eq 4.14) and its stress from
    /// the model (Eq 4.1), with the unloading branch of a new critical point; a limited foam's
    /// cracks open or close.
    #[inline]
    fn update_cells(&mut self, upd: usize, dt: f64) {
        let f = self.foam;
        let lam = dt / self.dx;
        let lr = lam / f.rho0;
        let limited = self.limited;
        for i in 0..upd {
            let v_in = if limited { self.fvr[i] } else { self.fv[i] };
            let eps = self.eps[i] + lam * (v_in - self.fv[i + 1]);
            self.v[i] += lr * (self.fs[i] - self.fs[i + 1]);
            let (s, cp) = f.constitute(
                CriticalPoint {
                    eps: self.cpe[i],
                    sigma: self.cps[i],
                },
                self.ul[i].e,
                eps,
            );
            self.eps[i] = eps;
            self.sig[i] = s;
            if cp.eps != self.cpe[i] {
                self.cpe[i] = cp.eps;
                self.cps[i] = cp.sigma;
                self.ul[i] = f.unloading_line(cp);
                if limited {
                    self.strength[i] = self.cell_strength(i);
                }
            }
        }
        if limited {
            self.advance_gaps(upd, dt, self.t);
        }
    }

    /// The ends' states (the impactor's motion and gap, the load's impulse so far) and the
    /// budgets: work in and out, impulses, counts, the clock.
    #[inline]
    fn close_step(
        &mut self,
        upd: usize,
        dt: f64,
        (face_sigma, face_v): (f64, f64),
        (distal_sigma, distal_v): (f64, f64),
    ) {
        if let Left::Impactor { m, v, gap } = &mut self.left {
            // the impactor's mean speed over the step, as its face's star state has it
            // (face_star: v - sigma k): in contact the two are the same number and the gap
            // stays shut exactly (written as sigma dt / 2m, round-off alone opened it)
            let k = dt / (2.0 * *m);
            let v_mean = *v - face_sigma * k;
            *gap += (face_v - v_mean) * dt;
            *v -= face_sigma * dt / *m;
        }
        if let Left::Pressure { load, impulse_t }
        | Left::Bar {
            load, impulse_t, ..
        } = &mut self.left
        {
            *impulse_t = load.impulse(self.t + dt);
        }
        self.work += face_sigma * face_v * dt;
        self.out += distal_sigma * distal_v * dt;
        self.applied += face_sigma * dt;
        self.transmitted += distal_sigma * dt;
        self.steps += 1;
        self.cell_updates += upd as u64;
        self.t += dt;
    }

    /// The numerical fluxes at interfaces 0..=upd for a step dt.
    fn fluxes(&mut self, upd: usize, dt: f64, godunov: bool) {
        let n = self.n;
        let lam = dt / self.dx;
        self.fv[0] = self.vst[0];
        self.fs[0] = self.sst[0];
        let interior_end = if upd == n { n } else { upd };
        match (godunov, self.scheme) {
            (false, Scheme::Waf(lim)) => {
                // the slices cut to the interfaces used, so the loop needs no bounds checks
                let m = interior_end.max(1);
                let (v, sig) = (&self.v[..m], &self.sig[..m]);
                let (vst, sst) = (&self.vst[..m], &self.sst[..m]);
                let (dq1, dq2) = (&self.dq1[..=m], &self.dq2[..m]);
                let (wl, wr) = (&self.sl[..m], &self.sr[..m]);
                let (fv, fs) = (&mut self.fv[..m], &mut self.fs[..m]);
                for j in 1..m {
                    let (vl, vr) = (v[j - 1], v[j]);
                    let (sl, sr) = (sig[j - 1], sig[j]);
                    let (vs, ss) = (vst[j], sst[j]);
                    let r1 = ratio(dq1[j + 1], dq1[j]);
                    let r2 = ratio(dq2[j - 1], dq2[j]);
                    let p1 = lim.phi(r1, -lam * wl[j]);
                    let p2 = lim.phi(r2, lam * wr[j]);
                    fv[j] = 0.5 * ((vl + vr) + p1 * (vs - vl) - p2 * (vr - vs));
                    fs[j] = 0.5 * ((sl + sr) + p1 * (ss - sl) - p2 * (sr - ss));
                }
            }
            _ => {
                for j in 1..interior_end {
                    self.fv[j] = self.vst[j];
                    self.fs[j] = self.sst[j];
                }
            }
        }
        if upd == n {
            self.fv[n] = self.vst[n];
            self.fs[n] = self.sst[n];
        }
        if self.limited {
            // open interfaces: each side's own free-surface flux, first order
            for j in 0..=upd.min(n) {
                if j > 0 && j < interior_end && self.open[j] {
                    self.fv[j] = self.vst[j];
                    self.fvr[j] = self.vsr[j];
                    self.fs[j] = 0.0;
                } else {
                    self.fvr[j] = self.fv[j];
                }
            }
        }
    }

    /// Every updated cell stays inside the model: a finite strain whose distance to
    /// densification, 1 - eps, is at least `gap_factor` of the smallest among the states the
    /// cell's Riemann problems bring (its own and the two star strains on its side): a
    /// second-order update may not take a cell further toward eps = 1 than 5% more envelope
    /// stress than those states hold (where the envelope's stress runs away, an overshoot
    /// would stiffen the cell's unloading and its wave speed by orders of magnitude). The
    /// Godunov update, an average of those states for CFL <= 1/2, always passes. The cells
    /// that fail are left in `offending`.
    fn admissible(&mut self, upd: usize, dt: f64) -> bool {
        let lam = dt / self.dx;
        let mut offending = std::mem::take(&mut self.offending);
        offending.clear();
        let gf = self.gap_factor;
        // the slices cut to the cells updated, so the loop needs no bounds checks
        let (eps, er) = (&self.eps[..upd], &self.er[..upd]);
        let (fv, fs, el) = (&self.fv[..=upd], &self.fs[..=upd], &self.el[..=upd]);
        let v_in = if self.limited {
            &self.fvr[..upd]
        } else {
            &self.fv[..upd]
        };
        for i in 0..upd {
            let e = eps[i] + lam * (v_in[i] - fv[i + 1]);
            let local = eps[i].max(er[i]).max(el[i + 1]);
            // every test evaluated (no early exit): the loop has one branch, rarely taken
            let fine = e.is_finite()
                & fs[i].is_finite()
                & fs[i + 1].is_finite()
                & (1.0 - e >= gf * (1.0 - local));
            if !fine || (self.limited && !self.holds_in_tension(i, e)) {
                offending.push(i);
            }
        }
        self.offending = offending;
        self.offending.is_empty()
    }

    /// How far past its strength a cell may be pulled, as a fraction of its strength and its
    /// critical point's stress: 1 Pa in a cell crushed at 1 MPa, far below a gauge's noise,
    /// and the size of the second-order update's ripple about zero in crushed cells that
    /// would otherwise redo a quarter of the steps.
    const TENSION_SLACK: f64 = 1e-6;

    fn profile(&self) -> Profile {
        Profile {
            t_s: self.t,
            v_m_s: self.v.clone(),
            sigma_pa: self.sig.clone(),
            eps: self.eps.clone(),
        }
    }
}

/// The bar of a problem, at rest in its initial state.
fn build(p: &Problem, limits: &Limits) -> Bar {
    let n = p.cells;
    let f = p.foam;
    let init = f.state_at(p.initial_stress);
    let left = match &p.drive {
        Drive::Pressure(load) => Left::Pressure {
            load: load.clone(),
            impulse_t: 0.0,
        },
        Drive::Impactor {
            mass_per_area,
            speed,
        } => Left::Impactor {
            m: *mass_per_area,
            v: *speed,
            gap: 0.0,
        },
        Drive::Bar {
            incident,
            rho_c,
            area_ratio,
        } => Left::Bar {
            load: incident.clone(),
            impulse_t: 0.0,
            per_rho_c: 1.0 / rho_c,
            k: 1.0 / (rho_c * area_ratio),
        },
    };
    let filled = |x: f64| vec![x; n];
    Bar {
        foam: f,
        n,
        dx: p.length_m / n as f64,
        cfl: p.cfl,
        scheme: p.scheme,
        distal: p.distal,
        init,
        v: filled(0.0),
        sig: filled(init.sigma),
        eps: filled(init.eps),
        cpe: filled(init.eps_p),
        cps: filled(init.sigma_p),
        ul: vec![
            f.unloading_line(CriticalPoint {
                eps: init.eps_p,
                sigma: init.sigma_p
            });
            n
        ],
        vst: vec![0.0; n + 1],
        sst: vec![init.sigma; n + 1],
        sl: vec![-f.a_e; n + 1],
        sr: vec![f.a_e; n + 1],
        dq1: vec![0.0; n + 1],
        dq2: vec![0.0; n + 1],
        el: vec![init.eps; n + 1],
        er: vec![init.eps; n + 1],
        fv: vec![0.0; n + 1],
        fs: vec![init.sigma; n + 1],
        quiet: 0,
        offending: Vec::with_capacity(n),
        gap_factor: 1.05f64.powf(-1.0 / f.env.alpha),
        limited: f.tension.limited(),
        broken: vec![false; n + 1],
        open: vec![false; n + 1],
        strength: vec![
            f.tension
                .cell_strength((init.eps_p - init.sigma_p / init.e_u).max(0.0));
            n
        ],
        gap: vec![0.0; n + 1],
        vsr: vec![0.0; n + 1],
        fvr: vec![0.0; n + 1],
        separations: Vec::new(),
        event_of: vec![0; n + 1],
        separations_dropped: 0,
        t: 0.0,
        left,
        work: 0.0,
        out: 0.0,
        applied: 0.0,
        transmitted: 0.0,
        steps: 0,
        cell_updates: 0,
        max_updates: limits.max_cell_updates,
        first_order_steps: 0,
    }
}

impl Bar {
    /// Refuse to go on once the limit's cell updates are spent (the estimate was passed, but
    /// a stress beyond the load's peak, from a reflection, stiffened the foam further).
    fn within_budget(&self) -> Result<(), FvError> {
        if self.steps % 64 == 0 {
            crate::physics::work::check_interrupt(self.t)?;
        }
        if self.cell_updates as f64 > self.max_updates {
            return Err(FvError::from(Stalled {
                t_s: self.t,
                why: format!(
                    "{:e} cell updates spent (the limit; --max-work raises it): near densification the envelope's stiffness makes the step tiny; use fewer cells or a shorter window",
                    self.max_updates
                ),
            }));
        }
        Ok(())
    }

    /// The energy budget now.
    fn energy(&self) -> Energy {
        let (n, dx, rho0) = (self.n, self.dx, self.foam.rho0);
        let kinetic: f64 = self.v.iter().map(|v| 0.5 * rho0 * v * v * dx).sum();
        let elastic: f64 = (0..n)
            .map(|i| self.sig[i] * self.sig[i] / (2.0 * self.ul[i].e) * dx)
            .sum();
        let initial_elastic =
            n as f64 * dx * self.init.sigma * self.init.sigma / (2.0 * self.foam.e);
        Energy {
            work: self.work,
            kinetic,
            elastic,
            dissipated: self.work + initial_elastic - kinetic - elastic - self.out,
            transmitted: self.out,
            initial_elastic,
        }
    }

    /// The bar's pieces between the interfaces open now ([`Piece`]).
    fn pieces(&self) -> Vec<Piece> {
        let (n, dx, rho0) = (self.n, self.dx, self.foam.rho0);
        let mut out = Vec::new();
        let mut start = 0;
        for j in 1..=n {
            if j == n || self.open[j] {
                let v = &self.v[start..j];
                out.push(Piece {
                    from_m: start as f64 * dx,
                    to_m: j as f64 * dx,
                    momentum_pa_s: v.iter().map(|v| rho0 * v * dx).sum(),
                    kinetic_j_m2: v.iter().map(|v| 0.5 * rho0 * v * v * dx).sum(),
                    on_substrate: j == n && !self.open[n] && !matches!(self.distal, Distal::Free),
                });
                start = j;
            }
        }
        out
    }

    /// The strain left after unloading to zero stress: eps_p - sigma_p / E_u.
    fn permanent_strain(&self) -> Vec<f64> {
        (0..self.n)
            .map(|i| (self.cpe[i] - self.cps[i] / self.ul[i].e).max(0.0))
            .collect()
    }
}

/// Run the finite-volume model.
///
/// ```
/// use blastlab::physics::fv::{self, Distal, Drive, Foam, Limiter, Problem, Scheme};
/// use blastlab::physics::load::Load;
/// use blastlab::physics::material::FIG_4_1;
/// // a step of half the foam's critical stress on the Fig 4.1 foam: an elastic wave, so the
/// // loaded face moves at p / (rho0 a_E) (Eq 4.4), exactly, before the wave comes back
/// let foam = Foam::new(FIG_4_1, 351.0)?;
/// let p = 0.5 * FIG_4_1.sigma_p0();
/// let problem = Problem {
///     foam,
///     length_m: 0.2,
///     cells: 100,
///     cfl: 0.6,
///     scheme: Scheme::Waf(Limiter::VanLeer),
///     drive: Drive::Pressure(Load::Step { p }),
///     distal: Distal::Fixed,
///     initial_stress: 0.0,
///     t_end: 0.5 * 0.2 / foam.a_e,
///     profile_times: vec![],
///     xt_rows: 0,
/// };
/// let sol = fv::run(&problem)?;
/// let v = *sol.face_v_m_s.last().unwrap();
/// assert!((v / (p / foam.z) - 1.0).abs() < 1e-9, "{v}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run(p: &Problem) -> Result<Solution, FvError> {
    run_within(p, &Limits::default())
}

/// [`run`] within `limits`: refused up front when [`estimate`] exceeds them.
pub fn run_within(p: &Problem, limits: &Limits) -> Result<Solution, FvError> {
    check(p, limits)?;
    let clock = Instant::now();
    let mut bar = build(p, limits);
    let stops = stops_of(p);
    let mut xt = XtRecorder::new(p);
    let est = (p.t_end * p.foam.a_e / (p.cfl * bar.dx)).ceil() as usize + stops.len() + 16;
    let mut history = History::with_capacity(est.min(50_000_000));
    let mut profiles: Vec<Profile> = Vec::with_capacity(p.profile_times.len());
    xt.take(&bar, false);
    for &stop in &stops {
        while bar.t < stop {
            let remaining = stop - bar.t;
            if remaining <= 1e-13 * p.t_end {
                bar.t = stop;
                break;
            }
            bar.within_budget()?;
            let st = bar.step(remaining)?;
            if st.dt < remaining && st.dt < 1e-12 * p.t_end {
                return Err(FvError::from(Stalled {
                    t_s: bar.t,
                    why: format!("the step fell to {:e} s, below 1e-12 of the window", st.dt),
                }));
            }
            if st.dt == remaining {
                bar.t = stop;
            }
            history.push(bar.t - 0.5 * st.dt, &st);
            xt.take(&bar, false);
        }
        for &pt in &p.profile_times {
            if pt == stop {
                profiles.push(bar.profile());
            }
        }
        xt.take(&bar, false);
    }
    xt.take(&bar, true);
    // profiles in the order asked
    // (each was taken with the bar's clock set to its stop, so t_s is the time asked)
    let ordered: Vec<Profile> = p
        .profile_times
        .iter()
        .filter_map(|&pt| profiles.iter().find(|pr| pr.t_s == pt).cloned())
        .collect();
    Ok(solution(&bar, history, ordered, xt.field(bar.dx), clock))
}

/// The times the run steps onto exactly: the profiles' and the end.
///
/// The x-t rows are not stops: stepping onto their times would change the run (its figures by
/// ~1e-4), so a field asked for beside a figure leaves the figure as it is; each row is the
/// state at the end of the first step reaching its time, and the field keeps the times it was
/// taken at.
fn stops_of(p: &Problem) -> Vec<f64> {
    let mut stops: Vec<f64> = p.profile_times.iter().copied().chain([p.t_end]).collect();
    stops.sort_by(f64::total_cmp);
    stops.dedup();
    stops
}

#[cfg(test)]
mod tests;
