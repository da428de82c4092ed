//! Tension in the time loop (issue 29, beyond the seed; the module doc of the loop): where
//! the bar may open (the weaker cell of an interface, none crushed, none once broken; the
//! distal bond), an interface opened into two free surfaces, the gaps advanced with their
//! sides' velocities and closed when they meet, and the separations kept for the answer.

use super::*;

/// A gap in the bar: where, when it opened and closed, how wide it grew.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Separation {
    /// Its place in the undeformed coordinate (the interface between two cells, or the
    /// distal end at the bar's length).
    pub x_m: f64,
    /// `true` at the distal end (the foam let go of the substrate).
    pub distal: bool,
    pub opened_s: f64,
    /// `None`: still open at the end of the run.
    pub closed_s: Option<f64>,
    pub max_gap_m: f64,
}

impl Separation {
    /// The openings a person reads (the command line's text, the report): every opening at
    /// the distal end (the foam letting go of the substrate), in time order, then the `widest`
    /// widest cracks (most openings are hairlines that close within a few steps).
    pub fn notable(seps: &[Separation], widest: usize) -> Vec<Separation> {
        let mut out: Vec<Separation> = seps.iter().filter(|s| s.distal).copied().collect();
        let mut cracks: Vec<Separation> = seps.iter().filter(|s| !s.distal).copied().collect();
        cracks.sort_by(|a, b| b.max_gap_m.total_cmp(&a.max_gap_m));
        out.extend(cracks.into_iter().take(widest));
        out
    }

    /// Where it is, as a person reads it in a bar of `length_m` on `substrate` (e.g.
    /// "the rod"): "lets go of the rod", or "crack at 99.0 mm (1.0 mm from the rod)".
    pub fn place(&self, length_m: f64, substrate: &str) -> String {
        if self.distal {
            format!("the foam lets go of {substrate}")
        } else {
            format!(
                "crack at {:.1} mm ({:.1} mm from {substrate})",
                self.x_m * 1e3,
                (length_m - self.x_m) * 1e3
            )
        }
    }
}

impl Bar {
    /// What cell i holds in tension now (Pa, >= 0), from its critical point.
    #[inline]
    pub(super) fn cell_strength(&self, i: usize) -> f64 {
        let perm = (self.cpe[i] - self.cps[i] / self.ul[i].e).max(0.0);
        self.foam.tension.cell_strength(perm)
    }

    /// What interface j holds in tension now: none once broken, else its weaker side's (at
    /// the distal end, the weaker of the bond and the last cell).
    pub(super) fn interface_strength(&self, j: usize) -> f64 {
        if self.broken[j] {
            0.0
        } else if j == self.n {
            self.foam.tension.bond_strength(self.strength[self.n - 1])
        } else {
            self.strength[j - 1].min(self.strength[j])
        }
    }

    /// Interior interface j open: each side a free surface. Returns the faster wave.
    pub(super) fn open_interior(&mut self, j: usize, l: &Side, r: &Side) -> f64 {
        let f = self.foam;
        let (phl, el, spl) = f.prescribed_stress(l, 0.0);
        let (phr, er, spr) = f.prescribed_stress(r, 0.0);
        self.sst[j] = 0.0;
        self.vst[j] = l.v - phl;
        self.vsr[j] = r.v + phr;
        self.sl[j] = -spl;
        self.sr[j] = spr;
        self.dq1[j] = -l.sigma;
        self.dq2[j] = r.sigma;
        self.el[j] = el;
        self.er[j] = er;
        self.broken[j] = true;
        self.open[j] = true;
        spl.max(spr)
    }

    /// The substrate's face velocity while the distal end is open (the wall's, or the
    /// elastic substrate's unloaded from the initial stress to zero).
    pub(super) fn substrate_velocity_open(&self) -> f64 {
        match self.distal {
            Distal::Elastic { rho, c } => -self.init.sigma / (rho * c),
            _ => 0.0,
        }
    }

    /// The gaps after a step of dt: grown by the two sides' velocities, closed where they
    /// met; the separations recorded. `t0` is the step's start.
    pub(super) fn advance_gaps(&mut self, upd: usize, dt: f64, t0: f64) {
        let n = self.n;
        let interior_end = if upd == n { n } else { upd };
        let wall = self.substrate_velocity_open();
        let last = if upd == n {
            n
        } else {
            interior_end.saturating_sub(1)
        };
        for j in 1..=last {
            if !self.open[j] {
                continue;
            }
            let right = if j == n { wall } else { self.fvr[j] };
            self.gap[j] += (right - self.fv[j]) * dt;
            let k = self.event_of[j];
            if self.gap[j] > 0.0 {
                if k == usize::MAX {
                    // an opening past MAX_SEPARATIONS, already counted
                } else if k > 0 {
                    let e = &mut self.separations[k - 1];
                    e.max_gap_m = e.max_gap_m.max(self.gap[j]);
                } else if self.separations.len() < MAX_SEPARATIONS {
                    self.separations.push(Separation {
                        x_m: j as f64 * self.dx,
                        distal: j == n,
                        opened_s: t0,
                        closed_s: None,
                        max_gap_m: self.gap[j],
                    });
                    self.event_of[j] = self.separations.len();
                } else {
                    self.separations_dropped += 1;
                    // counted once per opening: marked as if recorded
                    self.event_of[j] = usize::MAX;
                }
            } else {
                self.gap[j] = 0.0;
                if k > 0 && k != usize::MAX {
                    self.separations[k - 1].closed_s = Some(t0 + dt);
                }
                self.event_of[j] = 0;
            }
        }
    }

    /// Whether cell `i` at strain `e` stays within what it holds in tension: on its unloading
    /// line (e at or below its critical point's strain; beyond, it is on the envelope, in
    /// compression) the stress sigma_cp + E_u (e - eps_cp) may not pull harder than its
    /// strength (zero for a crushed cell), to rounding. The interfaces open where their star
    /// stress would pass the strength, but a second-order update, and the first-order one
    /// past a Courant number of 1/2, is no average of those star states and can take a cell
    /// past it (issue 49: -131 kPa in cement-384, which holds 57.6 kPa, at CFL 1); such a step
    /// is redone first order, then halved, as one that leaves the model. At a Courant number
    /// of at most 1/2 the first-order update averages the Riemann states on the cell's own
    /// unloading line, none of which pulls past the strength, so the redo always ends. The
    /// first cell may be pulled as hard as the loaded face pulls it (the face cannot open),
    /// and a cell already past its strength so (the face's pull, or the strength lost to
    /// crushing) no further.
    #[inline]
    pub(super) fn holds_in_tension(&self, i: usize, e: f64) -> bool {
        if e > self.cpe[i] {
            return true;
        }
        let s = self.cps[i] + self.ul[i].e * (e - self.cpe[i]);
        // the loaded face cannot open: its drive pulls the first cell as hard as it pulls
        // (a gas below ambient on a crushed face layer); and a cell the face pulled past its
        // strength may relax from there, not be pulled further
        let pulled = if i == 0 { -self.fs[0] } else { 0.0 };
        let strength = self.strength[i].max(pulled).max(-self.sig[i]);
        s >= -strength - Self::TENSION_SLACK * (strength + self.cps[i].abs())
    }
}
