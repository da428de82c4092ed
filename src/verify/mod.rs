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

use crate::physics::fv::exact::step_response;
use crate::physics::fv::{self, Distal, Drive, Foam, Limiter, Problem, Scheme};
use crate::physics::gas::riemann::{star, Prim};
use crate::physics::load::Load;
use crate::physics::material::FIG_4_1;
use serde::Serialize;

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
}

impl Case {
    /// value - reference.
    pub fn difference(&self) -> f64 {
        self.value - self.reference
    }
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
    }
}

const PRINTED: &str = "printed to this many digits: half a unit of the last";

/// The groups, in order.
pub const GROUPS: &[&str] = &[
    "riemann",
    "foam-exact",
    "foam-fv",
    "cement",
    "plateau",
    "rod",
    "design",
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
/// output time (3.543e-4 s), against cell averages of the exact solution, over p.
fn fv_error(cells: usize, scheme: Scheme) -> Option<f64> {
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
    Some(e / 0.2 / 3.5e6)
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
            (eq56, env.reflected_precursor_tangent() / 1e6),
            "MPa",
            Tolerance::Abs(5e-4),
            PRINTED,
        ));
        out.push(case(
            g,
            format!("{name}: plateau, exact root of Eq 5.4"),
            "Sec 5.6.1, Eq 5.4 (the seed's FV plateau)",
            (fv, env.reflected_precursor() / 1e6),
            "MPa",
            Tolerance::Rel(0.01),
            "the seed quotes its finite-volume plateau to two or three digits: 1%",
        ));
    }
    if let Some(env) = crate::materials::resolve("cement-384")
        .ok()
        .and_then(|m| m.envelope)
    {
        let (s3, _) = env.reflect_at_wall(1.0e6, 0.55, 23.5, 384.0);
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
    use crate::physics::twin::rod::{Rod, Segment};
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

/// Every case of `only` (a group name) or of every group.
pub fn run(only: Option<&str>) -> Vec<Case> {
    let want = |g: &str| only.is_none_or(|o| o == g);
    let mut out = Vec::new();
    for (g, f) in [
        ("riemann", riemann as fn() -> Vec<Case>),
        ("foam-exact", foam_exact),
        ("foam-fv", foam_fv),
        ("cement", cement),
        ("plateau", plateau),
        ("rod", rod),
        ("design", design),
    ] {
        if want(g) {
            out.extend(f());
        }
    }
    out
}

/// The report as Markdown: one table a group, then the slips.
pub fn markdown(cases: &[Case]) -> String {
    let mut s = String::from("# blastlab verify: the seed's numbers reproduced\n\n");
    let failed = cases.iter().filter(|c| !c.pass).count();
    s.push_str(&format!(
        "{} cases, {} outside their tolerance.\n\n",
        cases.len(),
        failed
    ));
    for g in GROUPS {
        let rows: Vec<&Case> = cases.iter().filter(|c| c.group == *g).collect();
        if rows.is_empty() {
            continue;
        }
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
                if c.pass { "yes" } else { "**NO**" },
                c.why
            ));
        }
        s.push('\n');
    }
    s.push_str("## The seed's slips\n\n");
    for (slip, instead) in SLIPS {
        s.push_str(&format!("- {slip}: {instead}.\n"));
    }
    s
}

/// The report as one HTML page (no script): one table a group, then the slips.
pub fn html(cases: &[Case]) -> String {
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let mut s = String::from("<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>blastlab verify</title><style>body{font-family:sans-serif;max-width:78em;margin:2em auto;padding:0 1em}table{border-collapse:collapse;margin-bottom:2em}td,th{border:1px solid #bbb;padding:.25em .5em;text-align:left}td.n{text-align:right;font-variant-numeric:tabular-nums}.no{background:#fdd;font-weight:bold}</style></head><body><h1>blastlab verify: the seed's numbers reproduced</h1>");
    let failed = cases.iter().filter(|c| !c.pass).count();
    s.push_str(&format!(
        "<p>{} cases, {failed} outside their tolerance.</p>",
        cases.len()
    ));
    for g in GROUPS {
        let rows: Vec<_> = cases.iter().filter(|c| c.group == *g).collect();
        if rows.is_empty() {
            continue;
        }
        s.push_str(&format!("<h2>{g}</h2><table><tr><th>quantity</th><th>source</th><th>reference</th><th>blastlab</th><th>difference</th><th>tolerance</th><th>unit</th><th>ok</th><th>why</th></tr>"));
        for c in rows {
            let tol = match c.tolerance {
                Tolerance::Abs(t) => format!("&plusmn; {t}"),
                Tolerance::Rel(t) => format!("&plusmn; {}%", 100.0 * t),
            };
            s.push_str(&format!(
                "<tr{}><td>{}</td><td>{}</td><td class=n>{}</td><td class=n>{:.6}</td><td class=n>{:+.2e}</td><td class=n>{tol}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                if c.pass { "" } else { " class=no" },
                esc(&c.quantity),
                esc(c.source),
                c.reference,
                c.value,
                c.difference(),
                c.unit,
                if c.pass { "yes" } else { "NO" },
                esc(c.why)
            ));
        }
        s.push_str("</table>");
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

    #[test]
    fn every_case_passes_and_every_group_has_cases() {
        let cases = run(None);
        for g in GROUPS {
            assert!(cases.iter().any(|c| c.group == *g), "{g}: no case");
        }
        let bad: Vec<_> = cases.iter().filter(|c| !c.pass).collect();
        assert!(bad.is_empty(), "{bad:#?}");
    }

    #[test]
    fn a_case_outside_its_tolerance_fails() {
        let c = case("x", "q", "s", (1.0, 1.01), "", Tolerance::Rel(0.005), "w");
        assert!(!c.pass);
        let c = case("x", "q", "s", (1.0, f64::NAN), "", Tolerance::Abs(1.0), "w");
        assert!(!c.pass);
    }
}
