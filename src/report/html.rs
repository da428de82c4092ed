//! The test-versus-model report (seed Figs 5.13-5.26): one self-contained HTML page per
//! shot and one per campaign, inline SVG and CSS, no script, no font or file fetched from
//! anywhere (the page opens offline and prints). It renders the typed results of
//! [`crate::reduce`] and [`crate::campaign`]; it computes nothing itself.
//!
//! A shot's page: warnings in a box at the top; the figures and the model errors in a
//! table; the applied pressure and the transmitted stress (Fig 5.13 a); their running
//! impulses (5.13 b); the measured transmitted stress against the RPPL and the finite
//! volumes with the plateau window and the peak marked (5.20, 5.21, 5.26); the finite
//! volumes' x-t maps of stress and strain (5.23, 5.24); the permanent strain along the
//! specimen against the ruler marks when the metadata has them (5.22); the calibration
//! used; the provenance. A campaign's page: the rods' calibrations with their per-shot
//! factors, the table of every shot with links to their pages, the brackets beside the
//! models' L_cr, and the transmitted peak and plateau against length per group (Fig 5.18).

use super::campaign_text::with_p;
use super::figure::{esc, render, render_heat, Axis, Band, Chart, HeatMap, Series, Style};
pub use super::page::shot_file;
use super::page::{figure, mpa, ms, page, pct, warnings};
use crate::campaign::CampaignReport;
use crate::compare::{FvField, ModelErrors, ModelFigures};
use crate::reduce::ShotReduction;
use std::fmt::Write as _;

fn model_row(name: &str, f: &ModelFigures, e: &ModelErrors) -> String {
    format!(
        "<tr><td class=\"l\">{name}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.3}</td></tr>\n",
        mpa(f.plateau_pa),
        ms(f.plateau_duration_s),
        mpa(f.peak_pa),
        ms(f.arrival_s),
        f.regime.map_or("-", |r| r.as_str()),
        pct(e.plateau_rel),
        pct(e.plateau_duration_rel),
        pct(e.peak_rel),
        e.arrival_s.map_or("-".into(), |a| format!("{:+.3}", a * 1e3)),
        e.nrmse
    )
}

/// The threat a shot is compared with (`reduce --threat`), as a row of the applied table.
fn threat_row(r: &ShotReduction) -> String {
    let Some(t) = &r.threat else {
        return String::new();
    };
    let ratio = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:.3}"));
    format!(
        "\n<tr><td class=\"l\">threat: {} (reflected)</td><td>-</td><td>{}</td><td>-</td><td>{:.1}</td><td>{}</td><td>Friedlander P {} MPa, Td {} ms, b {:.2}; measured / threat: peak {}, impulse {}</td></tr>",
        esc(&t.description),
        mpa(Some(t.peak_pa)),
        t.impulse_pa_s,
        ms(Some(t.duration_s)),
        mpa(Some(t.peak_pa)),
        ms(Some(t.duration_s)),
        t.b,
        ratio(t.peak_ratio),
        ratio(t.impulse_ratio)
    )
}

/// The figures table of a foam shot, with the models' errors.
/// Each figure with its expanded uncertainty and the sources that make it (the shares of
/// its variance), and the sources the records did not state.
fn budget_table(b: &crate::reduce::uncertainty::Budget) -> String {
    let mut s = format!(
        "<h2>Uncertainty (k = {})</h2>\n<p class=\"small\">{}.</p>\n<table><tr><th class=\"l\">figure</th><th>value</th><th>U</th><th>U / value</th><th class=\"l\">sources (share of the variance)</th><th class=\"l\">not stated</th></tr>\n",
        b.k,
        esc(&b.method)
    );
    for f in &b.figures {
        let mut terms: Vec<_> = f.terms.iter().filter(|t| t.share >= 0.005).collect();
        terms.sort_by(|a, b| b.share.total_cmp(&a.share));
        let sources = terms
            .iter()
            .map(|t| format!("{} {:.0}%", esc(&t.source), 100.0 * t.share))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            s,
            "<tr><td class=\"l\">{}</td><td>{:.5e}</td><td>{:.3e}</td><td>{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td></tr>",
            esc(&f.figure),
            f.value,
            f.expanded,
            if f.value != 0.0 {
                format!("{:.2}%", 100.0 * f.expanded / f.value.abs())
            } else {
                "-".into()
            },
            if sources.is_empty() { "-".into() } else { sources },
            esc(&f.missing.join("; "))
        );
    }
    s += "</table>\n";
    s
}

fn figures_table(r: &ShotReduction) -> String {
    let mut s = String::new();
    if let Some(a) = &r.applied {
        let _ = writeln!(
            s,
            "<table><tr><th class=\"l\">applied (P1)</th><th>arrival (ms)</th><th>peak (MPa)</th><th>raw max (MPa)</th><th>impulse (Pa s)</th><th>positive duration (ms)</th><th>Friedlander fit</th></tr>\n<tr><td class=\"l\">measured</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1}</td><td>{}</td><td>{}</td></tr>{}</table>",
            ms(Some(a.arrival_s)),
            mpa(Some(a.peak_pa)),
            mpa(Some(a.raw_max_pa)),
            a.impulse_pa_s,
            ms(Some(a.positive_duration_s)),
            a.friedlander.map_or("-".into(), |f| format!(
                "P {} MPa, Td {} ms, b {:.2}, residual {:.1}%",
                mpa(Some(f.peak_pa)),
                ms(Some(f.duration_s)),
                f.decay,
                100.0 * f.residual_rel
            )),
            threat_row(r)
        );
    }
    if let Some(t) = &r.transmitted {
        let _ = writeln!(
            s,
            "<table><tr><th class=\"l\">transmitted</th><th>plateau (MPa)</th><th>plateau duration (ms)</th><th>peak (MPa)</th><th>arrival (ms)</th><th class=\"l\">regime</th><th>plateau error</th><th>duration error</th><th>peak error</th><th>arrival error (ms)</th><th>NRMSE</th></tr>"
        );
        let _ = writeln!(
            s,
            "<tr><td class=\"l\">measured</td><td>{}{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td><td colspan=\"5\" class=\"l\">impulse {:.1} Pa s (ratio to applied {}), peak after plateau / plateau {}{}</td></tr>",
            mpa(t.plateau_pa),
            t.plateau_uncertainty_pa.map_or(String::new(), |u| format!(
                " &plusmn; {}",
                crate::reduce::uncertainty::two_significant(u, 1e6)
            )),
            ms(t.plateau_duration_s),
            mpa(Some(t.peak_pa)),
            ms(Some(t.arrival_s)),
            t.regime,
            t.impulse_pa_s,
            r.impulse_ratio.map_or("-".into(), |x| format!("{x:.3}")),
            t.enhancement_ratio.map_or("-".into(), |x| format!("{x:.2}")),
            t.no_plateau
                .as_deref()
                .map_or(String::new(), |w| format!("; no plateau: {}", esc(w)))
        );
        if let Some(m) = &r.models.rppl {
            s += &model_row(
                &format!(
                    "RPPL (sigma0 {} MPa, eps_D {:.2}, L_cr {:.0} mm)",
                    mpa(Some(m.sigma0_pa)),
                    m.eps_d,
                    m.l_cr_m * 1e3
                ),
                &m.figures,
                &m.errors,
            );
        }
        if let Some(f) = &r.models.fv {
            s += &model_row(
                &format!("finite volumes ({} cells)", f.nominal.cells),
                &f.nominal.figures,
                &f.nominal.errors,
            );
            for w in &f.sweep {
                s += &model_row(
                    &format!(
                        "FV at {:.1} L = {:.0} mm",
                        w.length_factor,
                        w.length_m * 1e3
                    ),
                    &w.figures,
                    &w.errors,
                );
            }
        }
        s += "</table>\n";
        if let Some(b) = r.models.rppl.as_ref().and_then(|m| m.spread.as_ref()) {
            let _ = writeln!(
                s,
                "<p class=\"small\">The RPPL's answers over the material's stated scatter: {}.</p>",
                esc(&super::campaign_text::rppl_spread_text(b))
            );
        }
        if let Some(i) = r.models.rppl.as_ref().and_then(|m| m.implied.as_ref()) {
            let _ = writeln!(
                s,
                "<p class=\"small\">The RPPL parameters this shot implies: sigma0 {} MPa{}, eps_D {} (library: {} MPa, {:.2}); {}.</p>",
                mpa(Some(i.sigma0_pa)),
                i.sigma0_from_duration_pa
                    .map_or(String::new(), |x| format!(" ({} MPa from the duration, Eq 3.11)", mpa(Some(x)))),
                match (i.eps_d, i.eps_d_min) {
                    (Some(e), _) => format!("{e:.3}"),
                    (None, Some(e)) => format!("&gt; {e:.3}"),
                    _ => "-".into(),
                },
                mpa(Some(i.library_sigma0_pa)),
                i.library_eps_d,
                esc(&i.basis)
            );
        }
    }
    s
}

/// The running impulses (Fig 5.13 b).
fn impulse_chart(r: &ShotReduction) -> Option<Chart> {
    let t = r.traces.as_ref()?;
    if t.applied_impulse_pa_s.is_empty() {
        return None;
    }
    let pts = |y: &[f64]| {
        let x: Vec<f64> = t.t_s.iter().map(|v| v * 1e3).collect();
        super::figure::decimate(&x, y, 1500)
    };
    Some(
        Chart::new(
            format!("{}: impulse against time (Fig 5.13 b)", r.shot_id),
            Axis::linear("time from trigger (ms)"),
            Axis::linear("impulse (Pa s)"),
        )
        .with(Series::new(
            "transmitted",
            pts(&t.transmitted_impulse_pa_s),
            Style::nth(0),
        ))
        .with(Series::new(
            "applied (from the reflected arrival)",
            pts(&t.applied_impulse_pa_s),
            Style::nth(1),
        )),
    )
}

/// The x-t maps (Figs 5.23, 5.24).
fn heat_maps(id: &str, f: &FvField) -> Vec<String> {
    // at most 80 columns: the page stays light, the waves stay visible
    let stride = f.x_m.len().div_ceil(80).max(1);
    let cols = |row: &Vec<f64>| row.iter().step_by(stride).copied().collect::<Vec<f64>>();
    let xs: Vec<f64> = f.x_m.iter().step_by(stride).map(|x| x * 1e3).collect();
    let ys: Vec<f64> = f.t_s.iter().map(|t| t * 1e3).collect();
    // each opening from its opening to its closing (or the map's end), at its place
    let end = ys.last().copied().unwrap_or(0.0);
    let marks: Vec<_> = f
        .openings
        .iter()
        .map(|s| {
            let x = s.x_m * 1e3;
            (
                (x, s.opened_s * 1e3),
                (x, s.closed_s.map_or(end, |c| c * 1e3)),
            )
        })
        .collect();
    let map = |title: String, z: Vec<Vec<f64>>, label: &str| {
        render_heat(&HeatMap {
            title,
            x: Axis::linear("X along the undeformed specimen (mm)"),
            y: Axis::linear("time from trigger (ms)"),
            z_label: label.into(),
            xs: xs.clone(),
            ys: ys.clone(),
            z,
            marks: marks.clone(),
        })
    };
    vec![
        map(
            format!("{id}: stress in the specimen, finite volumes (Fig 5.23 a / 5.24 a)"),
            f.sigma_pa
                .iter()
                .map(|r| cols(r).iter().map(|v| v / 1e6).collect())
                .collect(),
            "stress (MPa)",
        ),
        map(
            format!("{id}: strain in the specimen, finite volumes (Fig 5.23 b / 5.24 b)"),
            f.eps.iter().map(cols).collect(),
            "strain (-)",
        ),
    ]
}

/// When the finite volumes' specimen came apart (issue 29): a table of its openings at the
/// rod and its widest cracks, times from the trigger; nothing when it held together.
fn separations_table(f: &FvField) -> String {
    if f.openings.is_empty() {
        return String::new();
    }
    let length = f.cell_x_m.last().copied().unwrap_or(0.0)
        + 0.5 * f.cell_x_m.windows(2).next().map_or(0.0, |w| w[1] - w[0]);
    let mut t = String::from(
        "<p>The finite volumes' specimen came apart (its tension is cut off at the material's tensile strength, its glued end at the bond's):</p>\n<table class=\"separations\"><tr><th>where</th><th>opens (ms)</th><th>closes (ms)</th><th>widest gap (mm)</th></tr>\n",
    );
    for s in &f.openings {
        let place = s.place(length, "the rod");
        let closes = s
            .closed_s
            .map_or("still open".to_string(), |c| format!("{:.3}", c * 1e3));
        t += &format!(
            "<tr><td>{}</td><td>{:.3}</td><td>{}</td><td>{:.3}</td></tr>\n",
            esc(&place),
            s.opened_s * 1e3,
            closes,
            s.max_gap_m * 1e3
        );
    }
    t + "</table>\n"
}

/// The permanent strain along the specimen (Fig 5.22): the model's and, when the metadata
/// has them, the strains measured between ruler marks.
fn strain_chart(r: &ShotReduction, marks: Option<(&[f64], f64)>) -> Option<Chart> {
    let f = r.models.fv_field.as_ref()?;
    let mut c = Chart::new(
        format!(
            "{}: permanent strain along the specimen (Fig 5.22)",
            r.shot_id
        ),
        Axis::linear("X from the loaded end (mm)"),
        Axis::linear("permanent strain (-)"),
    )
    .with(Series::new(
        "finite volumes",
        f.cell_x_m
            .iter()
            .zip(&f.permanent_strain)
            .map(|(x, e)| (x * 1e3, *e))
            .collect(),
        Style::nth(2),
    ));
    if let Some((strains, spacing_mm)) = marks {
        c.series.push(Series::new(
            "measured between ruler marks",
            strains
                .iter()
                .enumerate()
                .map(|(k, e)| ((k as f64 + 0.5) * spacing_mm, *e))
                .collect(),
            Style::points(0),
        ));
    }
    Some(c)
}

/// A shot's page; `campaign`: the link back to the campaign page.
pub fn shot_page(r: &ShotReduction, campaign: Option<&str>) -> String {
    let mut b = String::new();
    let spec = r.specimen.as_ref();
    let _ = writeln!(
        b,
        "<h1>Shot {} ({})</h1>\n<p>{}{}</p>",
        esc(&r.shot_id),
        esc(r.kind.as_str()),
        spec.map_or(String::new(), |s| format!(
            "{} ({:.0} kg/m3), L = {:.1} mm. ",
            esc(&s.material),
            s.density_kg_m3,
            s.length_m * 1e3
        )),
        campaign.map_or(String::new(), |c| format!(
            "<a href=\"{}\">the campaign</a>",
            esc(c)
        ))
    );
    b += &warnings(&r.warnings);
    b += "<h2>Figures</h2>\n";
    b += &figures_table(r);
    if let Some(u) = &r.uncertainty {
        b += &budget_table(u);
    }
    if let Some(d) = &r.direct {
        let _ = writeln!(
            b,
            "<table><tr><th class=\"l\">direct shot</th><th>rod peak (MPa)</th><th>P1 peak (MPa)</th><th>reference peak (MPa)</th></tr><tr><td class=\"l\">measured</td><td>{}</td><td>{}</td><td>{}</td></tr></table>",
            mpa(Some(d.rod_peak_pa)),
            mpa(d.p1_peak_pa),
            mpa(d.reference_peak_pa)
        );
        for i in [&d.against_reference, &d.against_p1].into_iter().flatten() {
            let _ = writeln!(
                b,
                "<p>Against {}: the shot implies {:.5e} Pa/V, {:+.2}% from the calibration used (fit residual {:.1}%).</p>",
                esc(&i.reference),
                i.factor_pa_per_v,
                100.0 * i.drift_rel,
                100.0 * i.residual_rel
            );
        }
    }
    let charts = super::shot::charts(r);
    if let Some(c) = charts.first() {
        b += &figure(
            &render(std::slice::from_ref(c)),
            "The applied pressure (P1) and the stress transmitted to the rod, filtered over the rod's ring period and calibrated.",
        );
    }
    if let Some(c) = impulse_chart(r) {
        b += &figure(
            &render(&[c]),
            "The running impulses (momentum per unit area) of the applied pressure from its reflected arrival and of the transmitted stress; Sec 5.4.3: the foam passes the applied impulse on.",
        );
    }
    if let Some(c) = charts.get(1) {
        b += &figure(
            &render(std::slice::from_ref(c)),
            "The measured transmitted stress against the models driven by the measured P1; the shaded span is the measured plateau, the triangle its peak.",
        );
    }
    if let Some(f) = &r.models.fv_field {
        let gaps = if f.openings.is_empty() {
            ""
        } else {
            " Dashed: where the specimen was apart (a crack, or the foam off the rod at its end), from opening to closing."
        };
        for svg in heat_maps(&r.shot_id, f) {
            b += &figure(
                &svg,
                &format!("The finite volumes' nominal run, X in the undeformed specimen.{gaps}"),
            );
        }
        b += &separations_table(f);
    }
    let marks = spec.and_then(|s| match (&s.residual_strain, s.mark_spacing_m) {
        (Some(e), Some(d)) => Some((e.as_slice(), d * 1e3)),
        _ => None,
    });
    if let Some(c) = strain_chart(r, marks) {
        b += &figure(
            &render(&[c]),
            "The strain left in the specimen after the test.",
        );
    }
    b += "<h2>Calibration used</h2>\n";
    let c = &r.calibration;
    let _ = writeln!(
        b,
        "<table><tr><th class=\"l\">source</th><th>date</th><th>factor (Pa/V)</th><th>uncertainty</th><th>filter window (us)</th></tr><tr><td class=\"l\">{}</td><td>{}</td><td>{:.5e}</td><td>{}</td><td>{:.2}</td></tr></table>",
        esc(&c.source),
        esc(c.date.as_deref().unwrap_or("-")),
        c.factor_pa_per_v,
        c.uncertainty_rel.map_or("-".into(), |u| format!("{:.2}%", 100.0 * u)),
        r.filter_window_s * 1e6
    );
    b += "<h2>Provenance</h2>\n<p class=\"small\">";
    if let Some(s) = &r.source {
        let _ = write!(
            b,
            "Record <code>{}</code>, SHA-256 <code>{}</code>; ",
            esc(&s.file),
            esc(&s.sha256)
        );
    }
    let _ = writeln!(
        b,
        "blastlab {}; window {} ({:.2} us), ring {}; date {}.</p>",
        crate::VERSION,
        esc(&r.window_source),
        r.filter_window_s * 1e6,
        r.ring_period_s
            .map_or("-".into(), |p| format!("{:.2} us", p * 1e6)),
        esc(r.date.as_deref().unwrap_or("-"))
    );
    page(&format!("blastlab: shot {}", r.shot_id), &b)
}

/// The transmitted peak and plateau against length, a group per colour (Fig 5.18).
fn length_chart(r: &CampaignReport) -> Option<Chart> {
    let mut c = Chart::new(
        "Transmitted peak and plateau against length (Fig 5.18)",
        Axis::linear("specimen length (mm)"),
        Axis::linear("stress (MPa)"),
    );
    for (k, g) in r.groups.iter().filter(|g| g.shots.len() > 1).enumerate() {
        let find = |id: &String| r.shots.iter().find(|s| &s.shot_id == id);
        let pts = |f: &dyn Fn(&ShotReduction) -> Option<f64>| -> Vec<(f64, f64)> {
            g.shots
                .iter()
                .zip(&g.lengths_m)
                .filter_map(|(id, l)| find(id).and_then(f).map(|v| (l * 1e3, v / 1e6)))
                .collect()
        };
        let name = format!("{} at {} MPa", g.material, mpa(Some(g.applied_peak_pa)));
        c.series.push(Series::new(
            format!("{name}: peak"),
            pts(&|s| s.transmitted.as_ref().map(|t| t.peak_pa)),
            Style::nth(2 * k),
        ));
        c.series.push(Series::new(
            format!("{name}: plateau"),
            pts(&|s| s.transmitted.as_ref().and_then(|t| t.plateau_pa)),
            Style::nth(2 * k + 1),
        ));
        if let Some([lo, hi]) = g.l_cr_bracket_m {
            c.bands.push(Band {
                x0: lo * 1e3,
                x1: hi * 1e3,
                label: format!("{name}: L_cr bracket"),
                color: 2 * k,
            });
        }
    }
    (!c.series.is_empty()).then_some(c)
}

/// The campaign page's rod calibration, its shots and its critical lengths.
fn rod_shot_sections(r: &CampaignReport) -> String {
    let mut b = String::new();
    b += "<h2>Rod calibration</h2>\n";
    for rod in &r.rods {
        let f = &rod.fit;
        let _ = writeln!(
            b,
            "<p>Rod {}: {:.5e} Pa/V &plusmn; {:.2}% against {} from {} direct shot(s), ring period {}{}.</p>\n<table><tr><th class=\"l\">shot</th><th>factor (Pa/V)</th><th>lag (us)</th><th>residual</th><th class=\"l\">agrees</th></tr>",
            esc(&rod.rod_id),
            f.combined.factor_pa_per_v,
            100.0 * f.combined.uncertainty_rel,
            esc(&f.reference),
            f.shots.len(),
            f.ring_period_s.map_or("-".into(), |p| format!("{:.2} us", p * 1e6)),
            rod.against_p1_factor_pa_per_v.map_or(String::new(), |p| format!(
                "; against P1 {:.5e} Pa/V ({:+.2}%)",
                p,
                100.0 * (p / f.combined.factor_pa_per_v - 1.0)
            ))
        );
        for s in &f.shots {
            let _ = writeln!(
                b,
                "<tr><td class=\"l\"><a href=\"{}\">{}</a></td><td>{:.5e}</td><td>{:.2}</td><td>{:.2}%</td><td class=\"l\">{}</td></tr>",
                esc(&shot_file(&s.shot_id)),
                esc(&s.shot_id),
                s.factor_pa_per_v,
                s.lag_s * 1e6,
                100.0 * s.residual_rel,
                if s.agrees { "yes" } else { "NO" }
            );
        }
        b += "</table>\n";
    }
    if r.rods.is_empty() {
        b += "<p>No direct shots: each shot's calibration is named on its page.</p>\n";
    }
    b += "<h2>Shots</h2>\n<table><tr><th class=\"l\">shot</th><th class=\"l\">foam</th><th>L (mm)</th><th>applied peak (MPa)</th><th>applied impulse (Pa s)</th><th>plateau (MPa)</th><th>peak (MPa)</th><th>transmitted impulse (Pa s)</th><th class=\"l\">regime</th><th>FV plateau / peak (MPa)</th><th>FV nrmse</th></tr>\n";
    for s in r
        .shots
        .iter()
        .filter(|s| s.kind == crate::record::ShotKind::Foam)
    {
        let (Some(a), Some(t), Some(sp)) = (&s.applied, &s.transmitted, &s.specimen) else {
            continue;
        };
        let fv = s.models.fv.as_ref().map(|f| &f.nominal);
        let _ = writeln!(
            b,
            "<tr><td class=\"l\"><a href=\"{}\">{}</a></td><td class=\"l\">{}</td><td>{:.0}</td><td>{}</td><td>{:.0}</td><td>{}</td><td>{}</td><td>{:.0}</td><td class=\"l\">{}</td><td>{} / {}</td><td>{}</td></tr>",
            esc(&shot_file(&s.shot_id)),
            esc(&s.shot_id),
            esc(&sp.material),
            sp.length_m * 1e3,
            mpa(Some(a.peak_pa)),
            a.impulse_pa_s,
            mpa(t.plateau_pa),
            mpa(Some(t.peak_pa)),
            t.impulse_pa_s,
            t.regime,
            mpa(fv.and_then(|f| f.figures.plateau_pa)),
            mpa(fv.and_then(|f| f.figures.peak_pa)),
            fv.map_or("-".into(), |f| format!("{:.3}", f.errors.nrmse))
        );
    }
    b += "</table>\n<h2>Critical and threshold lengths</h2>\n<table><tr><th class=\"l\">group</th><th class=\"l\">shots</th><th>L_cr bracket (mm)</th><th>L_th bracket (mm)</th><th>RPPL L_cr (mm)</th><th>FV L_cr (mm)</th></tr>\n";
    let pair = |p: Option<[f64; 2]>| {
        p.map_or("-".into(), |[a, z]| {
            format!("{:.0} - {:.0}", a * 1e3, z * 1e3)
        })
    };
    for g in &r.groups {
        let _ = writeln!(
            b,
            "<tr><td class=\"l\">{} at {} MPa</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&g.material),
            mpa(Some(g.applied_peak_pa)),
            esc(&g.shots.join(", ")),
            with_p(pair(g.l_cr_bracket_m), g.l_cr_probability),
            with_p(pair(g.l_th_bracket_m), g.l_th_probability),
            g.model_l_cr_m.rppl.map_or("-".into(), |l| match &g.model_l_cr_m.rppl_spread {
                Some(b) => format!(
                    "{:.0} ({})",
                    l * 1e3,
                    esc(&super::campaign_text::spread_text(b))
                ),
                None => format!("{:.0}", l * 1e3),
            }),
            g.model_l_cr_m.fv.map_or(
                g.model_l_cr_m.fv_note.clone().map_or("-".into(), |n| esc(&n)),
                |l| {
                    let cells = g
                        .model_l_cr_m
                        .fv_cells
                        .map_or(String::new(), |c| format!("{c} cells"));
                    match &g.model_l_cr_m.fv_spread {
                        Some(b) => format!(
                            "{:.0} ({cells}; {}, drawn at {} cells)",
                            l * 1e3,
                            esc(&super::campaign_text::spread_text(b)),
                            g.model_l_cr_m.fv_spread_cells.unwrap_or(0)
                        ),
                        None if cells.is_empty() => format!("{:.0}", l * 1e3),
                        None => format!("{:.0} ({cells})", l * 1e3),
                    }
                }
            )
        );
    }
    b += "</table>\n";
    if let Some(c) = length_chart(r) {
        b += &figure(
            &render(&[c]),
            "Each group's transmitted peak and plateau against the specimen's length; the shaded span is the group's L_cr bracket.",
        );
    }
    b
}

/// A campaign's page, linking the shot pages named by [`shot_file`].
pub fn campaign_page(r: &CampaignReport) -> String {
    let mut b = String::new();
    let _ = writeln!(
        b,
        "<h1>Campaign {}</h1>\n<p>{} records, {} rod shots reduced{}; blastlab {}.</p>",
        esc(r.folder.as_deref().unwrap_or("(files)")),
        r.inputs.len(),
        r.shots.len(),
        if r.bar_shots.is_empty() {
            String::new()
        } else {
            format!(", {} bar shots", r.bar_shots.len())
        },
        crate::VERSION
    );
    b += &warnings(&r.warnings);
    // a folder of bar shots (or pressure-only ones) has no rod shot: no empty tables
    if !r.shots.is_empty() || !r.rods.is_empty() {
        b += &rod_shot_sections(r);
    }
    b += &super::bar_page::campaign_table(&r.bar_shots);
    if let Some((title, head, rows)) = super::campaign_text::pressure_table(r) {
        let _ = write!(
            b,
            "<h2>Pressure-only shots</h2>\n<p>{}</p>\n<table>\n<tr>",
            esc(title)
        );
        for h in head {
            let _ = write!(b, "<th>{}</th>", esc(h));
        }
        b += "</tr>\n";
        for row in rows {
            b += "<tr>";
            for c in row {
                let _ = write!(b, "<td>{}</td>", esc(&c));
            }
            b += "</tr>\n";
        }
        b += "</table>\n";
    }
    page(
        &format!(
            "blastlab: campaign {}",
            r.folder.as_deref().unwrap_or("(files)")
        ),
        &b,
    )
}

/// Which figure files to write beside the pages (the pages inline their SVG either way).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Formats {
    pub svg: bool,
    pub png: bool,
}

impl Formats {
    /// `svg`, `png`, `svg,png` (or empty: none).
    pub fn parse(text: &str) -> Option<Formats> {
        let mut f = Formats::default();
        for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            match part {
                "svg" => f.svg = true,
                "png" => f.png = true,
                _ => return None,
            }
        }
        Some(f)
    }
}

/// The figures of a shot as SVG documents with file stems (for `--format`).
pub fn shot_figures(r: &ShotReduction) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let id = &r.shot_id;
    let charts = super::shot::charts(r);
    for (k, c) in charts.iter().enumerate() {
        out.push((
            format!("{id}-{}", ["histories", "models"][k.min(1)]),
            render(std::slice::from_ref(c)),
        ));
    }
    if let Some(c) = impulse_chart(r) {
        out.push((format!("{id}-impulse"), render(&[c])));
    }
    if let Some(f) = &r.models.fv_field {
        for (k, svg) in heat_maps(id, f).into_iter().enumerate() {
            out.push((format!("{id}-xt-{}", ["stress", "strain"][k]), svg));
        }
    }
    out
}

/// Write the figure files of `figs` into `stage` under `figures/`.
pub fn write_figures(
    stage: &crate::io::Staged,
    figs: &[(String, String)],
    formats: Formats,
) -> Result<(), crate::io::OutputError> {
    for (stem, svg) in figs {
        if formats.svg {
            stage.write(&format!("figures/{stem}.svg"), svg)?;
        }
        if formats.png {
            let png =
                super::png::svg_to_png(svg, 2.0).map_err(|e| crate::io::OutputError::Render {
                    path: format!("figures/{stem}.png").into(),
                    source: e.into(),
                })?;
            let p = stage.path().join(format!("figures/{stem}.png"));
            if let Some(d) = p.parent() {
                std::fs::create_dir_all(d).map_err(|source| crate::io::OutputError::Io {
                    path: d.to_path_buf(),
                    source,
                })?;
            }
            std::fs::write(&p, png)
                .map_err(|source| crate::io::OutputError::Io { path: p, source })?;
        }
    }
    Ok(())
}

/// A report of shots (`reduce --report`): a page each and an index linking them.
pub fn write_shots(
    shots: &[ShotReduction],
    dir: &std::path::Path,
    formats: Formats,
) -> Result<std::path::PathBuf, crate::io::OutputError> {
    let stage = crate::io::Staged::new(dir)?;
    let mut index = String::from("<h1>Reduced shots</h1>\n<ul>\n");
    for s in shots {
        stage.write(&shot_file(&s.shot_id), &shot_page(s, Some("index.html")))?;
        write_figures(&stage, &shot_figures(s), formats)?;
        let _ = writeln!(
            index,
            "<li><a href=\"{}\">{}</a> ({}{})</li>",
            esc(&shot_file(&s.shot_id)),
            esc(&s.shot_id),
            esc(s.kind.as_str()),
            s.transmitted
                .as_ref()
                .map_or(String::new(), |t| format!(", {}", t.regime))
        );
    }
    index += "</ul>\n";
    stage.write("index.html", &page("blastlab: reduced shots", &index))?;
    stage.commit()
}

/// The pages of a campaign's report beside its index, each linking back to it: every shot's
/// and every bar shot's (its waves, balance and curves, as `shpb --report` writes it), by
/// file name ([`shot_file`]).
pub fn campaign_pages(r: &CampaignReport) -> Vec<(String, String)> {
    let shots = r
        .shots
        .iter()
        .map(|s| (shot_file(&s.shot_id), shot_page(s, Some("index.html"))));
    let bars = r.bar_shots.iter().map(|b| {
        (
            shot_file(&b.shot_id),
            super::bar_page::bar_page_in(&b.reduced, Some("index.html")),
        )
    });
    shots.chain(bars).collect()
}

/// A campaign's report: `index.html` and a page per shot.
pub fn write_campaign(
    r: &CampaignReport,
    dir: &std::path::Path,
    formats: Formats,
) -> Result<std::path::PathBuf, crate::io::OutputError> {
    let stage = crate::io::Staged::new(dir)?;
    stage.write("index.html", &campaign_page(r))?;
    let mut figs = Vec::new();
    if let Some(c) = length_chart(r) {
        figs.push(("campaign-lengths".to_string(), render(&[c])));
    }
    for (file, html) in campaign_pages(r) {
        stage.write(&file, &html)?;
    }
    for s in &r.shots {
        figs.extend(shot_figures(s));
    }
    for b in &r.bar_shots {
        figs.extend(
            super::bar_page::bar_charts(&b.reduced)
                .into_iter()
                .map(|(stem, svg)| (format!("{}-{stem}", b.shot_id), svg)),
        );
    }
    write_figures(&stage, &figs, formats)?;
    stage.commit()
}
