//! `blastlab verify`: the seed's published numbers and exact solutions, reproduced by the
//! library functions the commands use, side by side: the quantity, the reference, blastlab's
//! value, the difference and the tolerance it is held to, with the source and why the
//! tolerance is what it is.
//!
//! Tolerances: a number printed in the seed or in Toro's book is held to half a unit of its
//! last printed digit (the printing's own rounding); a number the seed read off its own
//! finite-volume runs or figures, to the percent it was read to; a convergence order, to the
//! range a discontinuous solution allows. The seed's slips met on the way are listed with
//! what blastlab does instead ([`SLIPS`]).

use crate::physics::exact::foam_step::step_response;
use crate::physics::exact::gas_riemann::{star, Prim};
use crate::physics::exact::wall_reflection;
use crate::physics::fv::{self, Distal, Drive, Foam, Limiter, Problem, Scheme};
use crate::physics::load::Load;
use crate::physics::material::FIG_4_1;
use rayon::prelude::*;
use serde::Serialize;

pub mod work_precision;

/// How far a value may lie from its reference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Tolerance {
    /// |value - reference| <= this, in the case's unit.
    Abs(f64),
    /// |value / reference - 1| <= this.
    Rel(f64),
}

/// One checked number.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case {
    pub group: &'static str,
    pub quantity: String,
    /// Section, equation, table or figure.
    pub source: &'static str,
    pub reference: f64,
    pub value: f64,
    pub unit: &'static str,
    pub tolerance: Tolerance,
    /// Why the tolerance is what it is.
    pub why: &'static str,
    pub pass: bool,
    /// For a number blastlab cannot reproduce within its tolerance from what the seed states:
    /// the evidence of why (a case outside its tolerance with evidence is `explained`, not
    /// failed; which cases are explained is itself tested).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub evidence: Option<&'static str>,
    pub status: Status,
}

/// A case's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Within its tolerance.
    Pass,
    /// Outside it, with the evidence of why the seed's number cannot be reproduced.
    Explained,
    /// Outside it, unexplained: `blastlab verify` exits 1.
    Fail,
}

impl Status {
    pub fn label(self) -> &'static str {
        match self {
            Status::Pass => "yes",
            Status::Explained => "explained",
            Status::Fail => "NO",
        }
    }
}

impl Case {
    /// value - reference.
    pub fn difference(&self) -> f64 {
        self.value - self.reference
    }

    /// The same case with the evidence of why it may lie outside its tolerance.
    fn explained(mut self, evidence: &'static str) -> Case {
        self.evidence = Some(evidence);
        if !self.pass && self.value.is_finite() {
            self.status = Status::Explained;
        }
        self
    }
}

/// The cases that failed (outside their tolerance, unexplained).
pub fn failures(cases: &[Case]) -> usize {
    cases.iter().filter(|c| c.status == Status::Fail).count()
}

/// The cases outside their tolerance with evidence.
pub fn explained(cases: &[Case]) -> usize {
    cases
        .iter()
        .filter(|c| c.status == Status::Explained)
        .count()
}

/// The evidence texts of `rows`, each once, in order: (number, text).
pub fn evidence_notes(rows: &[&Case]) -> Vec<(usize, &'static str)> {
    let mut notes: Vec<&'static str> = Vec::new();
    for c in rows {
        if let Some(e) = c.evidence {
            if !notes.contains(&e) {
                notes.push(e);
            }
        }
    }
    notes
        .into_iter()
        .enumerate()
        .map(|(k, e)| (k + 1, e))
        .collect()
}

/// The note number of a case's evidence among `notes`.
pub fn note_of(c: &Case, notes: &[(usize, &'static str)]) -> Option<usize> {
    let e = c.evidence?;
    notes.iter().find(|(_, t)| *t == e).map(|(k, _)| *k)
}

fn case(
    group: &'static str,
    quantity: impl Into<String>,
    source: &'static str,
    (reference, value): (f64, f64),
    unit: &'static str,
    tolerance: Tolerance,
    why: &'static str,
) -> Case {
    let pass = value.is_finite()
        && match tolerance {
            Tolerance::Abs(t) => (value - reference).abs() <= t * (1.0 + 1e-12),
            Tolerance::Rel(t) => (value / reference - 1.0).abs() <= t * (1.0 + 1e-12),
        };
    Case {
        group,
        quantity: quantity.into(),
        source,
        reference,
        value,
        unit,
        tolerance,
        why,
        pass,
        evidence: None,
        status: if pass { Status::Pass } else { Status::Fail },
    }
}

const PRINTED: &str = "printed to this many digits: half a unit of the last";

/// The groups, in order.
pub const GROUPS: &[&str] = &[
    "riemann",
    "shock-tube",
    "foam-exact",
    "foam-fv",
    "cement",
    "plateau",
    "rod",
    "fsi",
    "design",
    "sdof",
    "blast",
];

/// The seed's slips found on the way, and what blastlab does instead.
pub const SLIPS: &[(&str, &str)] = &[
    (
        "Eq 5.1 drops the minus sign of the first exponent",
        "the envelope is Eq 4.1's: sigma = E eps up to eps_p0, then A E [(1 - eps)^-alpha - (1 - eps_p0)^-alpha] on top",
    ),
    (
        "Eq 3.13 writes sigma_0 t where sigma_0 t^2 is meant",
        "the RPPL front position integrates the momentum with sigma_0 t^2 / 2 (physics::rppl)",
    ),
    (
        "Table 6.3 prints i_L of blasts 3 and 4 as 0.282 and 0.253; they compute to 0.2827 and 0.2524",
        "held to one unit of the last printed digit for those two; no constants give both roundings",
    ),
    (
        "two equations are numbered 5.1 (the envelope of Sec 5.2 and the densification strain of Sec 5.6.2), and Sec 5.5 calls the 480 kg/m3 foam 485 kg/m3",
        "the report names the second 'Eq 5.1 (the second one, Ashby-Gibson)'; the foam is cement-480 throughout",
    ),
    (
        "Sec 4.5.4 gives the first step a duration of 10.91 ms, after the 0.3554 ms output time",
        "the unloading step is applied at 0.29 ms, which reproduces the three-state solution of Fig 4.16",
    ),
];

/// Toro's five Riemann problems (his Table 4.1) and their exact star states (his Table 4.2).
fn riemann() -> Vec<Case> {
    let p = |rho, u, p| Prim {
        rho,
        u,
        p,
        gamma: 1.4,
    };
    #[allow(clippy::type_complexity)]
    let tests: [(Prim, Prim, [f64; 4], [f64; 4]); 5] = [
        (
            p(1.0, 0.0, 1.0),
            p(0.125, 0.0, 0.1),
            [0.30313, 0.92745, 0.42632, 0.26557],
            [1e-5, 1e-5, 1e-5, 1e-5],
        ),
        (
            p(1.0, -2.0, 0.4),
            p(1.0, 2.0, 0.4),
            [0.00189, 0.0, 0.02185, 0.02185],
            [1e-5, 1e-5, 1e-5, 1e-5],
        ),
        (
            p(1.0, 0.0, 1000.0),
            p(1.0, 0.0, 0.01),
            [460.894, 19.5975, 0.57506, 5.99924],
            [1e-3, 1e-4, 1e-5, 1e-5],
        ),
        (
            p(1.0, 0.0, 0.01),
            p(1.0, 0.0, 100.0),
            [46.0950, -6.19633, 5.99242, 0.57511],
            [1e-4, 1e-5, 1e-5, 1e-5],
        ),
        (
            p(5.99924, 19.5975, 460.894),
            p(5.99242, -6.19633, 46.0950),
            [1691.64, 8.68975, 14.2823, 31.0426],
            [1e-2, 1e-5, 1e-4, 1e-4],
        ),
    ];
    let mut out = Vec::new();
    for (k, (l, r, refs, last)) in tests.iter().enumerate() {
        let Ok(st) = star(l, r) else {
            continue;
        };
        let names = ["p*", "u*", "rho*L", "rho*R"];
        let vals = [st.p, st.u, st.rho_l, st.rho_r];
        for i in 0..4 {
            // Toro's exact solver stops at a relative pressure change of 1e-6 (his TOL)
            // and he prints six digits: his last digit is not always the correctly
            // rounded one (test 5: p* = 1691.647 is printed 1691.64)
            let tol = (0.5 * last[i]).max(1e-5 * refs[i].abs());
            out.push(case(
                "riemann",
                format!("test {}: {}", k + 1, names[i]),
                "Toro (2009) Tables 4.1-4.2; seed Eq 3.27",
                (refs[i], vals[i]),
                "",
                Tolerance::Abs(tol),
                "half a unit of Toro's last printed digit, or 1e-5 relative (his solver's iteration tolerance), whichever is wider",
            ));
        }
    }
    out
}

/// The exact states of the seed's step problems (Sec 4.5.1-4.5.3, the foam of Fig 4.1).
fn foam_exact() -> Vec<Case> {
    // the seed's states carry four or five digits from its own iteration (s_R = 148.25 for
    // the 148.237 that Eqs 4.6-4.8 give with Fig 4.1's constants to round-off): where a
    // printed digit is finer than that, held to 0.05%
    const SEED_ITER: &str =
        "half a unit of the printed digit, or 0.05% (the seed's own iteration), whichever is wider";
    let wide =
        |printed: f64, reference: f64| Tolerance::Abs((0.5 * printed).max(5e-4 * reference.abs()));
    let mut out = Vec::new();
    let g = "foam-exact";
    let lin = step_response(&FIG_4_1, 351.0, 0.0, 2e6);
    let w = &lin.waves[0];
    out.push(case(
        g,
        "4.5.1 a_E",
        "Sec 4.5.1",
        (506.4, w.speed),
        "m/s",
        Tolerance::Abs(0.05),
        PRINTED,
    ));
    out.push(case(
        g,
        "4.5.1 v_1",
        "Sec 4.5.1, Eq 4.4",
        (11.253, w.behind.v),
        "m/s",
        Tolerance::Abs(5e-4),
        PRINTED,
    ));
    out.push(case(
        g,
        "4.5.1 eps_1",
        "Sec 4.5.1",
        (0.0222, w.behind.eps),
        "",
        Tolerance::Abs(5e-5),
        PRINTED,
    ));
    let sp0 = FIG_4_1.sigma_p0();
    let cf = step_response(&FIG_4_1, 351.0, sp0, 5e6);
    let w = &cf.waves[0];
    out.push(case(
        g,
        "4.5.2 s_R",
        "Sec 4.5.2, Eq 4.7",
        (148.25, w.speed),
        "m/s",
        wide(0.01, 148.25),
        SEED_ITER,
    ));
    out.push(case(
        g,
        "4.5.2 v_1",
        "Sec 4.5.2, Eq 4.8",
        (54.58, w.behind.v),
        "m/s",
        wide(0.01, 54.58),
        SEED_ITER,
    ));
    out.push(case(
        g,
        "4.5.2 eps_1",
        "Sec 4.5.2",
        (0.3921, w.behind.eps),
        "",
        wide(1e-4, 0.3921),
        SEED_ITER,
    ));
    let two = step_response(&FIG_4_1, 351.0, 0.0, 3.5e6);
    let (a, b) = (&two.waves[0], &two.waves[1]);
    out.push(case(
        g,
        "4.5.3 v_1 (precursor)",
        "Sec 4.5.3",
        (12.15, a.behind.v),
        "m/s",
        wide(0.01, 12.15),
        SEED_ITER,
    ));
    out.push(case(
        g,
        "4.5.3 sigma_1 = sigma_p0",
        "Sec 4.5.3",
        (2.16, a.behind.sigma / 1e6),
        "MPa",
        Tolerance::Abs(5e-3),
        PRINTED,
    ));
    out.push(case(
        g,
        "4.5.3 s_R",
        "Sec 4.5.3, Eq 4.13",
        (129.62, b.speed),
        "m/s",
        wide(0.01, 129.62),
        SEED_ITER,
    ));
    out.push(case(
        g,
        "4.5.3 v_2",
        "Sec 4.5.3",
        (41.60, b.behind.v),
        "m/s",
        wide(0.01, 41.60),
        SEED_ITER,
    ));
    out.push(case(
        g,
        "4.5.3 eps_2",
        "Sec 4.5.3",
        (0.251, b.behind.eps),
        "",
        wide(1e-3, 0.251),
        SEED_ITER,
    ));
    out
}

/// The L1 error of the stress of `cells` finite volumes on Sec 4.5.3's problem at its last
/// output time (3.543e-4 s), against cell averages of the exact solution, over p; and the
/// run's cell updates.
fn fv_error_and_work(cells: usize, scheme: Scheme) -> Option<(f64, u64)> {
    let t = 3.543e-4;
    let p = Problem {
        foam: Foam::new(FIG_4_1, 351.0).ok()?,
        length_m: 0.2,
        cells,
        cfl: 0.6,
        scheme,
        drive: Drive::Pressure(Load::Step { p: 3.5e6 }),
        distal: Distal::Fixed,
        initial_stress: 0.0,
        t_end: t,
        profile_times: vec![],
        xt_rows: 0,
    };
    let sol = fv::run(&p).ok()?;
    let ex = step_response(&FIG_4_1, 351.0, 0.0, 3.5e6);
    let dx = 0.2 / cells as f64;
    let pr = &sol.final_state;
    let e: f64 = (0..cells)
        .map(|i| {
            (pr.sigma_pa[i] - ex.average(i as f64 * dx, (i + 1) as f64 * dx, t).sigma).abs() * dx
        })
        .sum();
    Some((e / 0.2 / 3.5e6, sol.stats.cell_updates))
}

/// [`fv_error_and_work`]'s error.
fn fv_error(cells: usize, scheme: Scheme) -> Option<f64> {
    fv_error_and_work(cells, scheme).map(|(e, _)| e)
}

/// The finite volumes against the exact solution of Sec 4.5.3: the error at the seed's 200
/// cells and the observed order of convergence of WAF and Godunov.
fn foam_fv() -> Vec<Case> {
    let g = "foam-fv";
    let mut out = Vec::new();
    // a scheme of order q converges in L1 at q/(q+1) on a linear discontinuity (the elastic
    // precursor, Harten) and at 1 on a shock (the compaction front): the observed order of the
    // pair lies between
    for (name, scheme, q) in [
        ("WAF", Scheme::Waf(Limiter::VanLeer), 2.0),
        ("Godunov", Scheme::Godunov, 1.0),
    ] {
        let e: Vec<Option<f64>> = [100, 200, 400]
            .iter()
            .map(|&n| fv_error(n, scheme))
            .collect();
        if let [Some(e1), Some(e2), Some(e4)] = e[..] {
            if name == "WAF" {
                out.push(case(
                    g,
                    "WAF: L1 stress error at the seed's 200 cells, over p",
                    "Sec 4.5.3, Fig 4.14",
                    (0.0, e2),
                    "",
                    Tolerance::Abs(0.01),
                    "the seed's figure shows both fronts resolved in a few cells: within 1% of p in L1",
                ));
            }
            let order = 0.5 * ((e1 / e2).log2() + (e2 / e4).log2());
            let lo = q / (q + 1.0);
            out.push(case(
                g,
                format!("{name}: observed L1 order, 100-200-400 cells"),
                "Sec 4.5.3; Toro Ch. 13",
                (0.5 * (lo + 1.0), order),
                "",
                Tolerance::Abs(0.5 * (1.0 - lo) + 0.05),
                "between q/(q+1) (a linear discontinuity, the precursor) and 1 (a shock, the compaction front), 0.05 either side",
            ));
        }
    }
    out
}

/// The cement foams of Sec 5.2: Table 5.1's quasi-static fits recovered by the fit
/// `material fit` runs (Eq 4.1 sampled to 75% strain from the table's parameters, fitted back),
/// the paste's density (Eq 5.2) and the densification strains (the second Eq 5.1, Ashby and
/// Gibson's estimate).
fn cement() -> Vec<Case> {
    use crate::physics::material::{
        ashby_gibson_eps_d, cement_paste_density, fit_envelope, Envelope,
    };
    let g = "cement";
    let mut out = Vec::new();
    let rho_s = cement_paste_density(0.55, 3.2);
    out.push(case(
        g,
        "solid density of the paste, w/c 0.55, cement 3.2",
        "Sec 5.6.2, Eq 5.2",
        (1800.0, rho_s),
        "kg/m3",
        Tolerance::Abs(50.0),
        "printed as 1800 (two significant digits)",
    ));
    for (rho, eps_d) in [(384.0, 0.70), (480.0, 0.63)] {
        out.push(case(
            g,
            format!("{rho} kg/m3: densification strain eps_D"),
            "Sec 5.6.2, Eq 5.1 (the second one, Ashby-Gibson)",
            (eps_d, ashby_gibson_eps_d(rho, rho_s)),
            "",
            Tolerance::Abs(5e-3),
            PRINTED,
        ));
    }
    // Table 5.1: E (MPa), 1/A, eps_p0, sigma_p0 (MPa), alpha, with their printed digits
    for (rho, e, inv_a, eps_p0, sp0, alpha) in [
        (384.0, 24.0, 350.0, 0.016, 0.384, 2.9),
        (480.0, 35.0, 250.0, 0.018, 0.63, 2.8),
    ] {
        let truth = Envelope {
            e_pa: e * 1e6,
            a: 1.0 / inv_a,
            alpha,
            eps_p0,
        };
        let strain: Vec<f64> = (0..400).map(|k| 0.75 * k as f64 / 399.0).collect();
        let stress: Vec<f64> = strain.iter().map(|&x| truth.stress(x)).collect();
        let Some(f) = fit_envelope(&strain, &stress) else {
            continue;
        };
        let env = f.envelope;
        let src = "Table 5.1 (refitted from its own curve)";
        let why = "the fit of a noise-free curve recovers the printed parameters to half a unit of their last digit";
        out.push(case(
            g,
            format!("{rho} kg/m3: E"),
            src,
            (e, env.e_pa / 1e6),
            "MPa",
            Tolerance::Abs(0.5),
            why,
        ));
        out.push(case(
            g,
            format!("{rho} kg/m3: 1/A"),
            src,
            (inv_a, 1.0 / env.a),
            "",
            Tolerance::Abs(5.0),
            why,
        ));
        out.push(case(
            g,
            format!("{rho} kg/m3: eps_p0"),
            src,
            (eps_p0, env.eps_p0),
            "",
            Tolerance::Abs(5e-4),
            why,
        ));
        out.push(case(
            g,
            format!("{rho} kg/m3: alpha"),
            src,
            (alpha, env.alpha),
            "",
            Tolerance::Abs(0.05),
            why,
        ));
        out.push(case(
            g,
            format!("{rho} kg/m3: sigma_p0 = E eps_p0"),
            "Table 5.1",
            (sp0, env.sigma_p0() / 1e6),
            "MPa",
            Tolerance::Abs(if sp0 == 0.63 { 5e-3 } else { 5e-4 }),
            PRINTED,
        ));
    }
    out
}

/// Eqs 5.4 and 5.6 (the plateau from the reflected precursor) and Eq 5.7 (the enhancement
/// from the reflected compaction front) on the cement foams of Table 5.1.
fn plateau() -> Vec<Case> {
    let g = "plateau";
    let mut out = Vec::new();
    for (name, eq56, fv) in [("cement-384", 0.420, 0.425), ("cement-480", 0.699, 0.71)] {
        let Some(env) = crate::materials::resolve(name)
            .ok()
            .and_then(|m| m.envelope)
        else {
            continue;
        };
        out.push(case(
            g,
            format!("{name}: plateau, tangent estimate"),
            "Sec 5.6.1, Eq 5.6",
            (
                eq56,
                wall_reflection::reflected_precursor_tangent(&env) / 1e6,
            ),
            "MPa",
            Tolerance::Abs(5e-4),
            PRINTED,
        ));
        out.push(case(
            g,
            format!("{name}: plateau, exact root of Eq 5.4"),
            "Sec 5.6.1, Eq 5.4 (the seed's FV plateau)",
            (fv, wall_reflection::reflected_precursor(&env) / 1e6),
            "MPa",
            Tolerance::Rel(0.01),
            "the seed quotes its finite-volume plateau to two or three digits: 1%",
        ));
    }
    if let Some(env) = crate::materials::resolve("cement-384")
        .ok()
        .and_then(|m| m.envelope)
    {
        let (s3, _) = wall_reflection::reflect_at_wall(&env, 1.0e6, 0.55, 23.5, 384.0);
        out.push(case(
            g,
            "cement-384: stress behind the reflected front (1.0 MPa, eps 0.55, 23.5 m/s)",
            "Sec 5.6.2, Eq 5.7",
            (2.46, s3 / 1e6),
            "MPa",
            Tolerance::Abs(5e-3),
            PRINTED,
        ));
    }
    out
}

/// The short rod's ring period (Sec 5.3.2-5.3.3).
fn rod() -> Vec<Case> {
    use crate::physics::rod::{Rod, Segment};
    let g = "rod";
    let uniform = Rod {
        segments: vec![Segment {
            length_m: 68.5e-3,
            diameter_m: 19.2e-3,
        }],
        e_pa: 69e9,
        rho_kg_m3: 2700.0,
        damping_ratio: 0.0,
        gauge_x_m: 0.03,
    };
    let mut out = vec![case(
        g,
        "uniform 68.5 mm rod, fixed-free: 4 L / c",
        "Sec 5.3.2",
        (54.2, uniform.ring_period_s() * 1e6),
        "us",
        Tolerance::Abs(0.05),
        PRINTED,
    )];
    if let Ok(r1) = crate::rods::resolve("R1", None) {
        out.push(case(
            g,
            "stepped rod R1: its fundamental mode",
            "Sec 5.3.3 (64 us measured, 66.6 us by finite elements)",
            (65.3, r1.rod().ring_period_s() * 1e6),
            "us",
            Tolerance::Abs(1.3),
            "between the measured 64 us and the finite-element model's 66.6 us",
        ));
    }
    out
}

/// The design method's worked example (Sec 6.3, Tables 6.3 and 6.4).
fn design() -> Vec<Case> {
    use crate::physics::design::{assess, worked_example};
    let g = "design";
    let (foam, st, blasts) = worked_example();
    let t63 = [
        (1.835, 0.333),
        (2.355, 0.303),
        (1.529, 0.282),
        (3.058, 0.253),
        (2.752, 0.202),
    ];
    let t64 = [1.0227, 0.9297, 0.8677, 0.7748, 0.6198];
    let mut out = Vec::new();
    let mut required: f64 = 0.0;
    for (k, &(p0, i0)) in blasts.iter().enumerate() {
        let a = assess(&foam, &st, 1.0, p0, i0);
        required = required.max(a.l_cr_m);
        out.push(case(
            g,
            format!("blast {}: p_sigma", k + 1),
            "Table 6.3, Eq 6.4",
            (t63[k].0, a.p_sigma),
            "",
            Tolerance::Abs(5e-4),
            PRINTED,
        ));
        let (tol, why) = if k == 2 || k == 3 {
            (1e-3, "one unit of the last printed digit: the seed's rounding slips here (see the slips)")
        } else {
            (5e-4, PRINTED)
        };
        out.push(case(
            g,
            format!("blast {}: i_L", k + 1),
            "Table 6.3, Eq 6.5",
            (t63[k].1, a.i_l_m),
            "m",
            Tolerance::Abs(tol),
            why,
        ));
        out.push(case(
            g,
            format!("blast {}: p", k + 1),
            "Table 6.4, Eq 6.14a",
            (0.6078, a.p),
            "",
            Tolerance::Abs(5e-5),
            PRINTED,
        ));
        out.push(case(
            g,
            format!("blast {}: i", k + 1),
            "Table 6.4, Eq 6.14b",
            (t64[k], a.i),
            "",
            Tolerance::Abs(5e-5),
            PRINTED,
        ));
    }
    out.push(case(
        g,
        "required foam length",
        "Sec 6.3",
        (0.2, required),
        "m",
        Tolerance::Abs(0.005),
        "the seed states it as 0.2 m (one digit): within 5 mm",
    ));
    out
}

const BLAST_EVIDENCE: &str = "the seed's setup as written (Sec 3.6: 40 atm and 49 kg/m3 in the first 5 of 100 cells over 1.5 m, the 69.6e6 J source read as J/m3 of the driver cells, Eq 3.36 at the back end until the blast reaches the mass; physics::gas::seed_blast) gives on a rigid wall at the mass 10.9 MPa falling to 1/e of it in 0.27 ms with the seed's 100 cells (12.2-13.1 MPa and 0.22-0.24 ms at 400 to 1600 cells: the peak of a reading behind a sharp front settles slowly), not the 10 MPa and 0.32 ms the seed states; the other readings of the source's unit give drivers of 1.4 GPa (J/kg) or 375 MPa (J/m2 over the driver), or add nothing (a rate over the first microsecond step)";

const STATED_EVIDENCE: &str = "the seed's own uncoupled L_cr are not those of the blast it states: an exponential of 10 MPa and 0.32 ms gives 0.243 and 0.0340 m by Eqs 3.11-3.14 (these rows, the closed form of physics::rppl; the same from a separate integration in Python); both 0.331 and 0.0311 m are those of an exponential of 8.0 MPa and 0.56 ms (4.5 kPa s against the stated 3.2 kPa s): the seed's blast at the mass was longer than it says, so its L_cr cannot be reproduced from its stated blast to 5%";

const LCR_EVIDENCE: &str = "L_cr follows the blast's impulse and shape, and the blast the seed's setup produces is not the one it states (the two notes above): with the seed's 100 cells the coupled L_cr fall 8-15% short and the uncoupled 3-6%; converged (800 cells, within 1% of 1600) the coupled lie at -6% and +11% and the uncoupled at +4% and +14%. What the seed concludes holds in both: the uncoupled analysis over-predicts, the more for the stronger foam (coupled/uncoupled 0.83 and 0.79 here at 100 cells, 0.92 and 0.83 in the seed)";

/// Sec 3.6: the blast built the seed's way and the coupled and uncoupled L_cr of the two
/// aluminium foams, at the seed's 100 cells and converged (800 cells).
fn fsi() -> Vec<Case> {
    use crate::physics::fsi::{self, FoamModel, Fsi};
    use crate::physics::gas::seed_blast::{self, ATM, SEED_CELLS};
    let g = "fsi";
    let why5 = "the issue's 5% on a number the seed read off its own coupled runs";
    let mut out = Vec::new();
    let foams: Vec<_> = [
        ("al-foam-150", 0.306, 0.331),
        ("al-foam-350", 0.0259, 0.0311),
    ]
    .into_iter()
    .filter_map(|(n, c, u)| crate::materials::resolve(n).ok().map(|m| (m, c, u)))
    .collect();
    let runs: Vec<_> = [SEED_CELLS, 800]
        .into_par_iter()
        .map(|cells| {
            let tube = seed_blast::tube(cells);
            let wall = tube
                .as_ref()
                .and_then(|t| fsi::rigid_wall_load(t, ATM, 30e-3).ok());
            let per_foam: Vec<(f64, f64)> = foams
                .par_iter()
                .map(|(m, _, _)| {
                    let coupled = tube
                        .as_ref()
                        .and_then(|t| {
                            fsi::run(&Fsi {
                                tube: t.clone(),
                                p_ambient: ATM,
                                foam: FoamModel::Rppl {
                                    foam: m.rppl,
                                    length_m: 10.0,
                                },
                                t_end: 30e-3,
                                settle_s: 5e-4,
                            })
                            .ok()
                        })
                        .map_or(f64::NAN, |r| r.compacted_m);
                    let uncoupled = wall
                        .as_ref()
                        .and_then(|w| m.rppl.compaction(&w.load).ok())
                        .map_or(f64::NAN, |c| c.l_cr_m);
                    (coupled, uncoupled)
                })
                .collect();
            (cells, wall, per_foam)
        })
        .collect();
    for (cells, wall, per_foam) in &runs {
        if *cells == SEED_CELLS {
            let (pk, fold) = wall
                .as_ref()
                .map_or((f64::NAN, None), |w| (w.peak().1, w.e_fold_s()));
            out.push(
                case(
                    g,
                    "blast, 100 cells: peak on a rigid wall at the mass",
                    "Sec 3.6",
                    (10.0, pk / 1e6),
                    "MPa",
                    Tolerance::Rel(0.05),
                    why5,
                )
                .explained(BLAST_EVIDENCE),
            );
            out.push(
                case(
                    g,
                    "blast, 100 cells: from the peak to 1/e of it",
                    "Sec 3.6",
                    (0.32, fold.map_or(f64::NAN, |f| f * 1e3)),
                    "ms",
                    Tolerance::Rel(0.05),
                    why5,
                )
                .explained(BLAST_EVIDENCE),
            );
        }
        for ((m, coupled_ref, uncoupled_ref), (coupled, uncoupled)) in foams.iter().zip(per_foam) {
            let rho = m.rho_kg_m3;
            out.push(
                case(
                    g,
                    format!("{rho} kg/m3, {cells} cells: coupled L_cr"),
                    "Sec 3.6",
                    (*coupled_ref, *coupled),
                    "m",
                    Tolerance::Rel(0.05),
                    why5,
                )
                .explained(LCR_EVIDENCE),
            );
            out.push(
                case(
                    g,
                    format!("{rho} kg/m3, {cells} cells: uncoupled L_cr"),
                    "Sec 3.6; Eqs 3.11-3.14 on the rigid-wall load",
                    (*uncoupled_ref, *uncoupled),
                    "m",
                    Tolerance::Rel(0.05),
                    why5,
                )
                .explained(LCR_EVIDENCE),
            );
        }
    }
    // the blast the seed states, exponential, through the closed form of Eqs 3.11-3.14
    let stated = Load::Exponential {
        p0: 10e6,
        t0: 0.32e-3,
    };
    for (m, _, uncoupled_ref) in &foams {
        let l = m.rppl.compaction(&stated).map_or(f64::NAN, |c| c.l_cr_m);
        out.push(
            case(
                g,
                format!("{} kg/m3: L_cr of exp(10 MPa, 0.32 ms)", m.rho_kg_m3),
                "Sec 3.6 (the stated blast), Eqs 3.11-3.14",
                (*uncoupled_ref, l),
                "m",
                Tolerance::Rel(0.05),
                "the issue's 5%",
            )
            .explained(STATED_EVIDENCE),
        );
    }
    out
}

/// Ideal shock-tube relations at published operating points: the normal-shock table of NACA
/// Report 1135 (M = 2 and 3 in air) through the incident shock of a pressure ratio, Sod's
/// problem (1978; the states every shock-tube code prints) through the whole ideal tube, and
/// the reflected shock against its closed form in the Mach number (written here, not the
/// library's form in the pressure ratio).
fn shock_tube() -> Vec<Case> {
    use crate::physics::exact::ideal_tube::{gas, ideal, incident_shock, Gas};
    let g = "shock-tube";
    let mut out = Vec::new();
    let Some(air) = gas("air") else {
        return out;
    };
    let gm = air.gamma;
    for (ms, t_ratio) in [(2.0, 1.6875), (3.0, 2.6790)] {
        // NACA 1135: p2/p1 = 1 + 2 gamma/(gamma + 1) (M^2 - 1), exact for the table's M
        let y = 1.0 + 2.0 * gm / (gm + 1.0) * (ms * ms - 1.0);
        let id = incident_shock(air, 1e5, 300.0, y);
        out.push(case(
            g,
            format!("air, p2/p1 = {y:.4}: shock Mach number"),
            "NACA Report 1135, normal-shock table",
            (ms, id.shock_mach),
            "",
            Tolerance::Abs(1e-9),
            "exact: the table's M defines p2/p1",
        ));
        out.push(case(
            g,
            format!("air, M = {ms}: T2/T1"),
            "NACA Report 1135, normal-shock table",
            (t_ratio, id.t2_k / 300.0),
            "",
            Tolerance::Abs(5e-5),
            PRINTED,
        ));
        let m2 = ms * ms;
        let p5_p2 = ((3.0 * gm - 1.0) * m2 - 2.0 * (gm - 1.0)) / ((gm - 1.0) * m2 + 2.0);
        out.push(case(
            g,
            format!("air, M = {ms}: reflected p5/p2"),
            "ideal shock-tube theory, closed form in M",
            (p5_p2, id.p5_pa / id.p2_pa),
            "",
            Tolerance::Rel(1e-12),
            "exact arithmetic",
        ));
    }
    // Sod: rho, p = (1, 1) | (0.125, 0.1), gamma 1.4; with R = 1, T = p / rho
    let unit = Gas {
        name: "sod",
        gamma: 1.4,
        r: 1.0,
    };
    if let Some(id) = ideal(unit, 1.0, 1.0, unit, 0.1, 0.8) {
        let a1 = (1.4f64 * 0.8).sqrt();
        for (q, reference, value) in [
            ("Sod: p2 behind the shock", 0.30313, id.p2_pa),
            ("Sod: u2 behind the shock", 0.92745, id.u2_m_s),
            ("Sod: shock speed", 1.75216, id.shock_mach * a1),
        ] {
            out.push(case(
                g,
                q,
                "Sod (1978); Toro Sec 4.3.3",
                (reference, value),
                "",
                Tolerance::Abs(5e-6),
                PRINTED,
            ));
        }
    }
    out
}

/// The SDOF p-i points of the rectangular pulse (seed Eqs 6.10-6.20): the Duhamel
/// integration the design method uses for every shape, against the closed form of the
/// undamped oscillator under a suddenly applied constant load for tau (written here: y_max /
/// y_static = 2 sin(tau / 2) while the pulse ends before the first peak, 2 after), and the
/// impulsive asymptote i = 1 of a short triangular pulse.
fn sdof() -> Vec<Case> {
    use crate::physics::design::{iso_damage_duhamel, Pulse};
    let g = "sdof";
    let mut out = Vec::new();
    for tau in [0.25, 1.0, 2.0, 3.0, 5.0] {
        let amplification = if tau < std::f64::consts::PI {
            2.0 * (tau / 2.0).sin()
        } else {
            2.0
        };
        let pt = iso_damage_duhamel(Pulse::Rectangular, tau);
        out.push(case(
            g,
            format!("rectangular, tau = {tau}: p"),
            "Eqs 6.14, 6.20",
            (1.0 / amplification, pt.p),
            "",
            Tolerance::Rel(1e-9),
            "exact: piecewise-linear Duhamel, peak by bisection",
        ));
    }
    let short = iso_damage_duhamel(Pulse::Triangular, 1e-3);
    out.push(case(
        g,
        "triangular, tau = 1e-3: i (impulsive asymptote 1)",
        "Sec 6.2.2",
        (1.0, short.i),
        "",
        Tolerance::Abs(1e-3),
        "the asymptote's first correction is of order tau",
    ));
    out
}

/// The threats' air blast (`physics::blast`) against what shares no code with it: Kingery and
/// Bulmash's own polynomials beside Swisdak's simplified fits of them, the ideal-gas normal
/// shock, the 1.8-times-the-charge rule between a surface and a free-air burst, and the
/// reflected pulse's impulse by quadrature.
fn blast() -> Vec<Case> {
    use crate::physics::blast::{
        ideal_reflected, kingery_bulmash as kb, rankine_hugoniot_speed, Burst, Threat, EXPLOSIVES,
    };
    let g = "blast";
    let tnt = |w: f64, r: f64, burst| {
        Threat {
            mass_kg: w,
            explosive: &EXPLOSIVES[0],
            standoff_m: r,
            burst,
        }
        .parameters()
    };
    let mut out = Vec::new();
    for z in [0.5, 1.0, 5.0, 20.0] {
        let Ok(b) = tnt(1.0, z, Burst::Surface) else {
            continue;
        };
        for (what, curve, ours, scale, unit) in [
            (
                "incident overpressure",
                kb::SURFACE_INCIDENT_PRESSURE,
                b.incident_overpressure_pa,
                1e3,
                "Pa",
            ),
            (
                "reflected overpressure",
                kb::SURFACE_REFLECTED_PRESSURE,
                b.reflected_overpressure_pa,
                1e3,
                "Pa",
            ),
            (
                "incident impulse",
                kb::SURFACE_INCIDENT_IMPULSE,
                b.incident_impulse_pa_s,
                1.0,
                "Pa s",
            ),
            (
                "reflected impulse",
                kb::SURFACE_REFLECTED_IMPULSE,
                b.reflected_impulse_pa_s,
                1.0,
                "Pa s",
            ),
            (
                "positive phase",
                kb::SURFACE_DURATION,
                b.positive_duration_s,
                1e-3,
                "s",
            ),
        ] {
            out.push(case(
                g,
                format!("surface burst, Z = {z}: {what} (Swisdak / Kingery-Bulmash)"),
                "Swisdak 1994; ARBRL-TR-02555",
                (curve.at(z).unwrap_or(f64::NAN) * scale, ours),
                unit,
                Tolerance::Rel(0.025),
                "two fits of the same curves: Swisdak's simplified forms are within 2.1% of the originals over 0.2 <= Z <= 40 (largest at the segment joins)",
            ));
        }
        out.push(case(
            g,
            format!("surface burst, Z = {z}: shock-front speed against Rankine-Hugoniot"),
            "normal shock, gamma = 1.4",
            (
                rankine_hugoniot_speed(b.incident_overpressure_pa),
                b.shock_speed_m_s,
            ),
            "m/s",
            Tolerance::Rel(0.045),
            "the speed and the pressure are fitted apart; at most 4.1% apart (Z = 0.2)",
        ));
    }
    for burst in [Burst::Surface, Burst::FreeAir] {
        for z in [10.0, 40.0] {
            let Ok(b) = tnt(1.0, z, burst) else {
                continue;
            };
            out.push(case(
                g,
                format!(
                    "{} burst, Z = {z}: reflected against ideal-gas reflection",
                    burst.name()
                ),
                "normal reflection, gamma = 1.4",
                (
                    ideal_reflected(b.incident_overpressure_pa),
                    b.reflected_overpressure_pa,
                ),
                "Pa",
                Tolerance::Rel(0.015),
                "a weak shock reflects as ideal air; the fits' joins step by up to 1.3%",
            ));
        }
    }
    for z in [1.0, 5.0, 20.0] {
        let w = 100.0f64;
        let r = z * w.cbrt();
        let (Ok(free), Ok(surf)) = (tnt(1.8 * w, r, Burst::FreeAir), tnt(w, r, Burst::Surface))
        else {
            continue;
        };
        out.push(case(
            g,
            format!("Z = {z}: reflected impulse, free air of 1.8 W against surface of W"),
            "UFC 3-340-02 Sec 2-13",
            (surf.reflected_impulse_pa_s, free.reflected_impulse_pa_s),
            "Pa s",
            Tolerance::Rel(0.025),
            "the ground doubles the hemisphere's energy less losses: 1.8 W holds within 2.2% for the impulses",
        ));
    }
    if let Ok(t) = Threat::parse("100kg@20m", Burst::Surface) {
        if let (Ok(b), Ok(p)) = (t.parameters(), t.reflected_pulse()) {
            let load = p.load();
            out.push(case(
                g,
                "100 kg TNT at 20 m: the reflected Friedlander's impulse (quadrature)",
                "Friedlander fit",
                (
                    b.reflected_impulse_pa_s,
                    crate::numerics::quadrature::integrate(|s| load.at(s), 0.0, p.duration_s, 4000),
                ),
                "Pa s",
                Tolerance::Rel(1e-3),
                "b solved so the pulse holds the reflected impulse",
            ));
        }
    }
    out
}

/// A group's cases.
type Group = fn() -> Vec<Case>;

/// Every case of `only` (a group name) or of every group.
///
/// ```
/// // Toro's Riemann problems (his Tables 4.1-4.2): every star state within its tolerance
/// let cases = blastlab::verify::run(Some("riemann"));
/// assert!(cases.len() >= 10 && cases.iter().all(|c| c.pass));
/// ```
pub fn run(only: Option<&str>) -> Vec<Case> {
    let want = |g: &str| only.is_none_or(|o| o == g);
    let groups: [(&str, Group); 11] = [
        ("riemann", riemann),
        ("shock-tube", shock_tube),
        ("foam-exact", foam_exact),
        ("foam-fv", foam_fv),
        ("cement", cement),
        ("plateau", plateau),
        ("rod", rod),
        ("fsi", fsi),
        ("design", design),
        ("sdof", sdof),
        ("blast", blast),
    ];
    // the groups in parallel, the cases in the order above
    groups
        .into_par_iter()
        .filter(|(g, _)| want(g))
        .map(|(_, f)| f())
        .collect::<Vec<_>>()
        .concat()
}

/// "N cases: P within their tolerance, E outside it with the evidence of why, F failed".
/// The cases as `verify --json` gives them: each case, the failures, the explained
/// differences and the slips the report warns of.
pub fn to_json(cases: &[Case]) -> serde_json::Value {
    serde_json::json!({
        "cases": cases,
        "failed": failures(cases),
        "explained": explained(cases),
        "slips": SLIPS.iter().map(|(s, i)| serde_json::json!({"slip": s, "instead": i})).collect::<Vec<_>>(),
    })
}

pub fn summary(cases: &[Case]) -> String {
    format!(
        "{} cases: {} within their tolerance, {} outside it with the evidence of why (explained), {} failed",
        cases.len(),
        cases.iter().filter(|c| c.status == Status::Pass).count(),
        explained(cases),
        failures(cases)
    )
}

/// The report as Markdown: one table a group (after `foam-fv`'s, the work-precision study
/// when it was made, [`work_precision::study`]), then the slips.
pub fn markdown(cases: &[Case], study: &[work_precision::Line]) -> String {
    let mut s = String::from("# blastlab verify: the seed's numbers reproduced\n\n");
    s.push_str(&format!("{}.\n\n", summary(cases)));
    for g in GROUPS {
        let rows: Vec<&Case> = cases.iter().filter(|c| c.group == *g).collect();
        if rows.is_empty() {
            continue;
        }
        let notes = evidence_notes(&rows);
        s.push_str(&format!("## {g}\n\n| quantity | source | reference | blastlab | difference | tolerance | unit | ok | why |\n|---|---|---|---|---|---|---|---|---|\n"));
        for c in rows {
            let tol = match c.tolerance {
                Tolerance::Abs(t) => format!("+- {t}"),
                Tolerance::Rel(t) => format!("+- {}%", 100.0 * t),
            };
            s.push_str(&format!(
                "| {} | {} | {} | {:.6} | {:+.2e} | {} | {} | {} | {} |\n",
                c.quantity,
                c.source,
                c.reference,
                c.value,
                c.difference(),
                tol,
                c.unit,
                match (c.status, note_of(c, &notes)) {
                    (Status::Fail, _) => "**NO**".to_string(),
                    (Status::Explained, Some(k)) => format!("explained [{k}]"),
                    (st, _) => st.label().to_string(),
                },
                c.why
            ));
        }
        s.push('\n');
        for (k, e) in &notes {
            s.push_str(&format!("[{k}] {e}\n\n"));
        }
        if *g == "foam-fv" && !study.is_empty() {
            s.push_str(&format!(
                "### Run time against error\n\n{}\n\n{}\n",
                work_precision::CAPTION,
                work_precision::markdown(study)
            ));
        }
    }
    s.push_str("## The seed's slips\n\n");
    for (slip, instead) in SLIPS {
        s.push_str(&format!("- {slip}: {instead}.\n"));
    }
    s
}

/// The report as one HTML page (no script): one table a group (after `foam-fv`'s, the
/// work-precision figure when it was drawn: `figure_svg`, an inline SVG), then the slips.
pub fn html(cases: &[Case], figure_svg: Option<&str>) -> String {
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let mut s = String::from("<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>blastlab verify</title><style>body{font-family:sans-serif;max-width:78em;margin:2em auto;padding:0 1em}table{border-collapse:collapse;margin-bottom:2em}td,th{border:1px solid #bbb;padding:.25em .5em;text-align:left}td.n{text-align:right;font-variant-numeric:tabular-nums}.no{background:#fdd;font-weight:bold}.ex{background:#ffe}.note{max-width:70em}</style></head><body><h1>blastlab verify: the seed's numbers reproduced</h1>");
    s.push_str(&format!("<p>{}.</p>", summary(cases)));
    for g in GROUPS {
        let rows: Vec<_> = cases.iter().filter(|c| c.group == *g).collect();
        if rows.is_empty() {
            continue;
        }
        let notes = evidence_notes(&rows);
        s.push_str(&format!("<h2>{g}</h2><table><tr><th>quantity</th><th>source</th><th>reference</th><th>blastlab</th><th>difference</th><th>tolerance</th><th>unit</th><th>ok</th><th>why</th></tr>"));
        for c in rows {
            let tol = match c.tolerance {
                Tolerance::Abs(t) => format!("&plusmn; {t}"),
                Tolerance::Rel(t) => format!("&plusmn; {}%", 100.0 * t),
            };
            s.push_str(&format!(
                "<tr{}><td>{}</td><td>{}</td><td class=n>{}</td><td class=n>{:.6}</td><td class=n>{:+.2e}</td><td class=n>{tol}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                match c.status {
                    Status::Pass => "",
                    Status::Explained => " class=ex",
                    Status::Fail => " class=no",
                },
                esc(&c.quantity),
                esc(c.source),
                c.reference,
                c.value,
                c.difference(),
                c.unit,
                match (c.status, note_of(c, &notes)) {
                    (Status::Explained, Some(k)) => format!("explained [{k}]"),
                    (st, _) => st.label().to_string(),
                },
                esc(c.why)
            ));
        }
        s.push_str("</table>");
        for (k, e) in &notes {
            s.push_str(&format!("<p class=note>[{k}] {}</p>", esc(e)));
        }
        if let (true, Some(svg)) = (*g == "foam-fv", figure_svg) {
            s.push_str(&format!(
                "<h3>Run time against error</h3><figure class=\"work-precision\">{svg}<figcaption>{}</figcaption></figure>",
                esc(work_precision::CAPTION)
            ));
        }
    }
    s.push_str("<h2>The seed's slips</h2><ul>");
    for (slip, instead) in SLIPS {
        s.push_str(&format!("<li>{}: {}.</li>", esc(slip), esc(instead)));
    }
    s.push_str("</ul></body></html>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seed's design tables (6.3 and 6.4) and the required length, row by row: every
    /// case of the design group within its tolerance (moved here from `physics::design`'s
    /// tests, which may not reach up to `verify`).
    #[test]
    fn the_design_tables_hold() {
        let cases = run(Some("design"));
        assert_eq!(cases.len(), 21);
        assert!(cases.iter().all(|c| c.pass), "{cases:#?}");
    }

    #[test]
    fn every_case_passes_and_every_group_has_cases() {
        let cases = run(None);
        for g in GROUPS {
            assert!(cases.iter().any(|c| c.group == *g), "{g}: no case");
        }
        let bad: Vec<_> = cases.iter().filter(|c| c.status == Status::Fail).collect();
        assert!(bad.is_empty(), "{bad:#?}");
        // which cases are explained rather than passed is itself held: a case that starts
        // to pass, or to need an explanation, shows here
        let explained: Vec<&str> = cases
            .iter()
            .filter(|c| c.status == Status::Explained)
            .map(|c| c.quantity.as_str())
            .collect();
        assert_eq!(
            explained,
            [
                "blast, 100 cells: peak on a rigid wall at the mass",
                "blast, 100 cells: from the peak to 1/e of it",
                "150 kg/m3, 100 cells: coupled L_cr",
                "150 kg/m3, 100 cells: uncoupled L_cr",
                "350 kg/m3, 100 cells: coupled L_cr",
                "150 kg/m3, 800 cells: coupled L_cr",
                "350 kg/m3, 800 cells: coupled L_cr",
                "350 kg/m3, 800 cells: uncoupled L_cr",
                "150 kg/m3: L_cr of exp(10 MPa, 0.32 ms)",
                "350 kg/m3: L_cr of exp(10 MPa, 0.32 ms)",
            ]
        );
        // the numbers the evidence states are the ones computed (to their printed digits)
        let value = |q: &str| cases.iter().find(|c| c.quantity == q).unwrap().value;
        assert!((value("blast, 100 cells: peak on a rigid wall at the mass") - 10.9).abs() < 0.05);
        assert!((value("blast, 100 cells: from the peak to 1/e of it") - 0.27).abs() < 0.005);
        assert!((value("150 kg/m3: L_cr of exp(10 MPa, 0.32 ms)") - 0.243).abs() < 5e-4);
        assert!((value("350 kg/m3: L_cr of exp(10 MPa, 0.32 ms)") - 0.0340).abs() < 5e-5);
        let rel = |q: &str, r: f64| value(q) / r - 1.0;
        for (q, r, lo, hi) in [
            ("150 kg/m3, 100 cells: coupled L_cr", 0.306, -0.15, -0.08),
            ("350 kg/m3, 100 cells: coupled L_cr", 0.0259, -0.15, -0.08),
            (
                "150 kg/m3, 100 cells: uncoupled L_cr",
                0.331,
                -0.065,
                -0.025,
            ),
            (
                "350 kg/m3, 100 cells: uncoupled L_cr",
                0.0311,
                -0.065,
                -0.025,
            ),
            ("150 kg/m3, 800 cells: coupled L_cr", 0.306, -0.065, -0.055),
            ("350 kg/m3, 800 cells: coupled L_cr", 0.0259, 0.105, 0.115),
            ("150 kg/m3, 800 cells: uncoupled L_cr", 0.331, 0.035, 0.045),
            ("350 kg/m3, 800 cells: uncoupled L_cr", 0.0311, 0.135, 0.145),
        ] {
            assert!((lo..=hi).contains(&rel(q, r)), "{q}: {:+.3}", rel(q, r));
        }
        // an exponential of 8.0 MPa and 0.56 ms gives both of the seed's uncoupled L_cr
        for (name, l) in [("al-foam-150", 0.331), ("al-foam-350", 0.0311)] {
            let m = crate::materials::resolve(name).unwrap();
            let c = m
                .rppl
                .compaction(&Load::Exponential {
                    p0: 8.0e6,
                    t0: 0.5618e-3,
                })
                .unwrap();
            assert!((c.l_cr_m / l - 1.0).abs() < 0.01, "{name}: {}", c.l_cr_m);
        }
    }

    #[test]
    fn a_case_outside_its_tolerance_fails() {
        let c = case("x", "q", "s", (1.0, 1.01), "", Tolerance::Rel(0.005), "w");
        assert!(!c.pass);
        let c = case("x", "q", "s", (1.0, f64::NAN), "", Tolerance::Abs(1.0), "w");
        assert!(!c.pass);
    }
}
