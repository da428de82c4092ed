//! One run of a study: a foam (nominal or one draw of its scatter) against every threat, its
//! answers in the order of [`Layout`]. A run is a pure function of the study's threats,
//! lengths, substrate, model and the drawn foam, so it is kept under a content key of those
//! ([`key`]) and gives the same bytes wherever it ran.
//!
//! - **RPPL**: the critical length of each threat's pulse at the face (Eqs 3.11-3.14: the
//!   reflected Friedlander by quadrature, a triangle in closed form), and the support's
//!   largest stress under each study length ([`crate::physics::rppl::Rppl::transmitted_peak`]).
//! - **Finite volumes** on a rigid substrate (Ch. 4, the distal end fixed, `cells` cells):
//!   the critical length as the seed defines it (Sec 3.3: the length the compaction front
//!   crushes before it stops), the front's extent in a specimen long enough to hold it
//!   (`fv_l_cr`: one run, to a cell of it). Not the campaign's criterion on the support's
//!   stress (Sec 5.4.1), which a rigid support confounds: it doubles the elastic wave, so a
//!   blast below the plateau reads as "enhanced" at every length. The largest stress under
//!   each study length is the support's stress read as the lab's rod shows it (sampled at
//!   625 kHz and averaged over the seed's 64 us ring period).
//! - **The substrate** (when given): the deflection's utilisation p / p_iso of the
//!   transmitted rectangular pulse on the structure's iso-damage curve (Eqs 6.14-6.20,
//!   [`crate::physics::design::assess`]): at most 1 the structure holds.

use super::spec::{Model, Study};
use super::StudyError;
use crate::physics::fv::{Distal, Drive, Foam, Limiter, Problem, Scheme};
use crate::physics::load::Load;
use crate::physics::material::Material;

/// Where each answer of a run sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub threats: usize,
    pub lengths: usize,
    pub substrate: bool,
}

impl Layout {
    pub fn of(s: &Study) -> Layout {
        Layout {
            threats: s.threats.len(),
            lengths: s.lengths_m.len(),
            substrate: s.substrate.is_some(),
        }
    }
    /// The length every threat needs: the longest L_cr over them.
    pub const REQUIRED: usize = 0;
    /// The foam's plateau sigma0 (the transmitted rectangular pulse's amplitude, Eq 6.1).
    pub const SIGMA0: usize = 1;
    pub fn l_cr(&self, t: usize) -> usize {
        2 + t
    }
    /// The deflection's utilisation of threat `t` (with a substrate).
    pub fn utilisation(&self, t: usize) -> Option<usize> {
        self.substrate.then_some(2 + self.threats + t)
    }
    /// The support's largest stress under threat `t` at length `l`.
    pub fn peak(&self, t: usize, l: usize) -> usize {
        2 + self.threats * (1 + usize::from(self.substrate)) + t * self.lengths + l
    }
    pub fn len(&self) -> usize {
        self.peak(0, 0) + self.threats * self.lengths
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The answers the ensemble's convergence watches: the lengths and utilisations (the
    /// peaks at the study's lengths are carried with them).
    pub fn watched(&self) -> usize {
        self.peak(0, 0)
    }
}

/// The sampling and averaging the finite volumes' support stress is read with: the DAQ's
/// 625 kHz and the seed's 64 us ring period (Sec 5.2).
const DT: f64 = 1.6e-6;
const RING: usize = 40;

/// A finite-volume run of `foam` of `length` under `load` on a rigid support, to the end
/// of the load's positive phase and a return trip of the elastic wave after it.
fn fv_run(
    foam: Foam,
    load: &Load,
    length: f64,
    cells: usize,
    limits: &crate::physics::work::Limits,
) -> Result<(crate::physics::fv::Solution, f64), StudyError> {
    let p = problem(foam, load, length, cells);
    let t_end = p.t_end;
    let sol = crate::physics::fv::run_within(&p, limits).map_err(|source| StudyError::Fv {
        length_m: length,
        source,
    })?;
    Ok((sol, t_end))
}

/// The finite-volume problem of a foam of `length` under `load` on a rigid support
/// ([`fv_run`]).
fn problem(foam: Foam, load: &Load, length: f64, cells: usize) -> Problem {
    let duration = load.end().unwrap_or(20e-3);
    let t_end = duration + 2.0 * length / foam.a_e;
    Problem {
        foam,
        length_m: length,
        cells,
        cfl: 0.6,
        scheme: Scheme::Waf(Limiter::VanLeer),
        drive: Drive::Pressure(load.clone()),
        distal: Distal::Fixed,
        initial_stress: 0.0,
        t_end,
        profile_times: Vec::new(),
        xt_rows: 0,
    }
}

/// The cell updates of one run of the nominal foam `m` against every threat
/// ([`crate::physics::fv::estimate`] of each run it makes: the front's specimen at twice
/// the RPPL's L_cr, a third as much again for the doublings, and each study length).
pub fn fv_updates(s: &Study, m: &Material) -> f64 {
    let Ok(foam) = m.fv_foam() else { return 0.0 };
    let est =
        |load: &Load, l: f64| crate::physics::fv::estimate(&problem(foam, load, l, s.cells)).0;
    s.threats
        .iter()
        .map(|c| {
            let l = m
                .rppl
                .compaction(&c.load)
                .map_or(0.05, |x| (2.0 * x.l_cr_m).max(0.05));
            1.33 * est(&c.load, l) + s.lengths_m.iter().map(|&x| est(&c.load, x)).sum::<f64>()
        })
        .sum()
}

/// The support's largest stress under a foam of `length`, read as the lab's rod shows it
/// (module doc).
fn fv_peak(
    foam: Foam,
    load: &Load,
    length: f64,
    cells: usize,
    limits: &crate::physics::work::Limits,
) -> Result<Option<f64>, StudyError> {
    let (sol, t_end) = fv_run(foam, load, length, cells, limits)?;
    let x = sol.transmitted_at(0.0, DT, (t_end / DT).ceil() as usize + 1);
    Ok(crate::dsp::moving_average::moving_average(&x, RING as f64)
        .into_iter()
        .reduce(f64::max))
}

/// How far the compaction front went from the loaded face: the cells from the face on whose
/// permanent strain is at least half the face cell's (the front is sharp, 2-3 cells), to
/// the far edge of the last. Zero when the face cell was not crushed (the blast stays below
/// the plateau). Counted from the face, not as the far edge of every crushed cell
/// ([`crate::physics::fsi::compacted_extent`]), because a rigid support doubles the elastic
/// wave and may crush the cells at the support on their own: that is no front that
/// reached it.
fn front_extent(x_m: &[f64], permanent_strain: &[f64], eps_p0: f64) -> f64 {
    let Some(&face) = permanent_strain.first() else {
        return 0.0;
    };
    if face <= eps_p0 {
        return 0.0;
    }
    let dx = if x_m.len() > 1 { x_m[1] - x_m[0] } else { 0.0 };
    let k = permanent_strain
        .iter()
        .position(|&e| e < 0.5 * face)
        .unwrap_or(permanent_strain.len());
    x_m.get(k.saturating_sub(1)).map_or(0.0, |x| x + 0.5 * dx)
}

/// The finite volumes' critical length: the front's extent in a specimen long enough that
/// it stops inside (twice the RPPL's L_cr to begin with, doubled while the front reaches
/// the last tenth, at most four times); None when it still reaches the support at 16 times.
fn fv_l_cr(
    foam: Foam,
    load: &Load,
    rppl_l_cr: Option<f64>,
    cells: usize,
    limits: &crate::physics::work::Limits,
) -> Result<Option<f64>, StudyError> {
    let mut length = rppl_l_cr.map_or(0.05, |l| (2.0 * l).max(0.05));
    for _ in 0..4 {
        let (sol, _) = fv_run(foam, load, length, cells, limits)?;
        let extent = front_extent(&sol.x_m, &sol.permanent_strain, foam.env.eps_p0);
        if extent < 0.9 * length {
            return Ok(Some(extent));
        }
        length *= 2.0;
    }
    Ok(None)
}

/// The answers of one run (module doc), [`Layout`]'s order.
pub fn answers(
    s: &Study,
    m: &Material,
    limits: &crate::physics::work::Limits,
) -> Result<Vec<Option<f64>>, StudyError> {
    let lay = Layout::of(s);
    let mut out = vec![None; lay.len()];
    let fv = match s.model {
        Model::Fv => Some(m.fv_foam().map_err(|source| StudyError::Material {
            material: m.name.clone(),
            source,
        })?),
        Model::Rppl => None,
    };
    let mut required: Option<f64> = Some(0.0);
    for (t, c) in s.threats.iter().enumerate() {
        let rppl_l_cr = m.rppl.compaction(&c.load).ok().map(|x| x.l_cr_m);
        let l_cr = match fv {
            None => rppl_l_cr,
            Some(foam) => fv_l_cr(foam, &c.load, rppl_l_cr, s.cells, limits)?,
        };
        out[lay.l_cr(t)] = l_cr;
        required = match (required, l_cr) {
            (Some(r), Some(l)) => Some(r.max(l)),
            _ => None,
        };
        if let (Some(k), Some(st)) = (lay.utilisation(t), &s.substrate) {
            let a =
                crate::physics::design::assess(&m.rppl, st, s.k_sigma, c.peak_pa, c.impulse_pa_s);
            out[k] = Some(a.p / a.p_iso);
        }
        for (l, &length) in s.lengths_m.iter().enumerate() {
            out[lay.peak(t, l)] = match fv {
                None => m.rppl.transmitted_peak(&c.load, length).ok(),
                Some(foam) => fv_peak(foam, &c.load, length, s.cells, limits)?,
            };
        }
    }
    out[Layout::REQUIRED] = required;
    out[Layout::SIGMA0] = Some(m.rppl.sigma0);
    Ok(out)
}

/// The content key of a run: the build, the model and its cells, the threats' loads, the
/// lengths, the substrate and the drawn foam, every number to the bit.
pub fn key(s: &Study, m: &Material) -> String {
    let mut k = crate::provenance::ContentKey::new("study_run");
    k.text(match s.model {
        Model::Rppl => "rppl",
        Model::Fv => "fv",
    })
    .u64(s.cells as u64)
    .f64(s.k_sigma);
    for c in &s.threats {
        crate::compare::store::key_load(&mut k, &c.load);
        k.f64(c.peak_pa).f64(c.impulse_pa_s);
    }
    for l in &s.lengths_m {
        k.f64(*l);
    }
    if let Some(st) = &s.substrate {
        k.f64(st.k)
            .f64(st.m)
            .f64(st.yc)
            .f64(st.sigma_as.unwrap_or(-1.0));
    }
    k.f64(m.rho_kg_m3)
        .f64(m.rppl.sigma0)
        .f64(m.rppl.eps_d)
        .f64(m.tension.strength_pa)
        .f64(m.tension.crushed_strain)
        .f64(m.tension.bond_pa.unwrap_or(-1.0));
    if let Some(e) = m.envelope {
        k.f64(e.e_pa).f64(e.a).f64(e.alpha).f64(e.eps_p0);
    }
    k.finish()
}

/// A run's answers as the bytes kept (and sent back from a cluster): each answer as a
/// flag and its f64 bits.
pub fn encode(a: &[Option<f64>]) -> Vec<u8> {
    let mut w = crate::compare::store::Writer::default();
    w.u64(a.len() as u64);
    for v in a {
        w.u64(u64::from(v.is_some())).f64(v.unwrap_or(0.0));
    }
    w.0
}

/// The answers back from [`encode`]'s bytes (None when they are not whole).
pub fn decode(b: &[u8]) -> Option<Vec<Option<f64>>> {
    let mut r = crate::compare::store::Reader(b);
    let n = r.u64()? as usize;
    let mut out = Vec::with_capacity(n.min(1 << 20));
    for _ in 0..n {
        let some = r.u64()?;
        let v = r.f64()?;
        out.push((some == 1).then_some(v));
    }
    r.done().then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The support's peak under a specimen far longer than its L_cr: the front stops inside,
    /// so the support sees only the elastic precursor, capped at sigma_p0 (where Eq 4.1's
    /// envelope leaves the elastic line) and moving at v0 = sigma_p0 / (rho c_e), brought to
    /// rest by the rigid support through a reflected shock on the envelope. Its jump
    /// conditions, [sigma] = rho U [v] and [eps] = [v] / U, give
    /// (sigma(eps1) - sigma_p0) (eps1 - eps_p0) = rho v0^2 = E eps_p0^2, solved here by
    /// bisection: a check of the study's finite-volume peak that shares no code with the
    /// solver (the envelope's stress alone is the material's).
    #[test]
    fn a_long_specimens_support_sees_the_precursor_stopped_by_the_support() {
        let m = crate::lab::materials::resolve("cement-384").unwrap();
        let foam = m.fv_foam().unwrap();
        let env = foam.env;
        let (e, ep) = (env.e_pa, env.eps_p0);
        let jump = |eps: f64| (env.stress(eps) - env.sigma_p0()) * (eps - ep) - e * ep * ep;
        let (mut lo, mut hi) = (ep, 0.999);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if jump(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let want = env.stress(0.5 * (lo + hi));
        let limits = crate::physics::work::Limits::default();
        for (p0, t0) in [(1.1e6, 4.9e-3), (2.5e6, 2e-3)] {
            let load = Load::Triangle { p0, t0 };
            let l = 5.0 * m.rppl.compaction(&load).unwrap().l_cr_m;
            let peak = fv_peak(foam, &load, l, 400, &limits).unwrap().unwrap();
            // the captured shock's level under the ring average: found within 0.05% (426.5
            // against 426.3 kPa, 11% over sigma_p0), held to 1%
            assert!((peak / want - 1.0).abs() < 0.01, "{p0}: {peak} vs {want}");
        }
    }

    /// The front's extent in the finite volumes against the RPPL's closed form with the
    /// finite volumes' own strain behind the front: the momentum balance of Eqs 3.8-3.11
    /// (L_cr = u_fc / eps, u_fc^2 = 2 eps I / rho) holds for any locking strain, so the two
    /// models must agree once they lock at the same strain; they share no code.
    #[test]
    fn the_front_extent_is_the_rppl_l_cr_at_the_finite_volumes_strain() {
        let m = crate::lab::materials::resolve("cement-384").unwrap();
        let foam = m.fv_foam().unwrap();
        let limits = crate::physics::work::Limits::default();
        for (p0, t0) in [(1.1e6, 4.9e-3), (2.5e6, 2e-3), (0.8e6, 6e-3)] {
            let load = Load::Triangle { p0, t0 };
            let length = 1.0;
            let (sol, _) = fv_run(foam, &load, length, 400, &limits).unwrap();
            let extent = front_extent(&sol.x_m, &sol.permanent_strain, foam.env.eps_p0);
            let crushed: Vec<f64> = sol
                .x_m
                .iter()
                .zip(&sol.permanent_strain)
                .filter(|(x, _)| **x < extent)
                .map(|(_, e)| *e)
                .collect();
            let eps = crushed.iter().sum::<f64>() / crushed.len() as f64;
            let rppl = crate::physics::rppl::Rppl {
                eps_d: eps,
                ..m.rppl
            };
            let l = rppl.compaction(&load).unwrap().l_cr_m;
            // found within 3-5% (the front's extent is read to a cell, 2.5 mm, and the
            // elastic precursor carries a little of the momentum)
            assert!(
                (extent / l - 1.0).abs() < 0.08,
                "{p0}: {extent} vs {l} (eps {eps})"
            );
        }
    }
}
