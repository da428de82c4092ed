//! The files of a campaign: `summary.md` (a person's table), `summary.json` (the
//! [`CampaignReport`]), `calibration/ROD.toml` (each rod calibrated on the campaign's direct
//! shots, as `blastlab calibrate --save` would store it) and each shot's folder
//! ([`super::shot`]). Renders what [`crate::campaign`] computed.

use super::campaign_text::{pressure_table, with_p};
pub use super::campaign_text::{rppl_spread_text, spread_text};
use crate::campaign::CampaignReport;
use crate::io::{OutputError, Staged};
use crate::reduce::uncertainty::two_significant as sig;
use crate::reduce::ShotReduction;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn mpa(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{:.3}", x / 1e6))
}
fn mm(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{:.0}", x * 1e3))
}

/// A bracket as a person reads it: `200 mm < L_cr < 300 mm`, or the one side known.
fn bracket_text(b: &crate::analysis::pulse::Bracket, name: &str) -> String {
    let side = |v: f64| format!("{:.0} mm", v * 1e3);
    let text = match (b.lower_m, b.upper_m) {
        (Some(lo), Some(hi)) => format!("{} < {name} < {}", side(lo), side(hi)),
        (None, Some(hi)) => format!("{name} < {} (no shorter specimen)", side(hi)),
        (Some(lo), None) => format!("{name} > {} (no longer specimen)", side(lo)),
        (None, None) => format!("{name} not bracketed"),
    };
    if b.consistent {
        text
    } else {
        format!("{text} (inconsistent series)")
    }
}

/// A figure and its expanded uncertainty, `value +- U`.
fn pm(value: String, u: Option<String>) -> String {
    match u {
        Some(u) => format!("{value} +- {u}"),
        None => value,
    }
}

/// One line of the shot table (each measured figure `+- U`, k = 2).
fn shot_row(s: &ShotReduction) -> Option<String> {
    let a = s.applied.as_ref()?;
    let t = s.transmitted.as_ref()?;
    let sp = s.specimen.as_ref()?;
    let m = &s.models;
    let fv = m.fv.as_ref().map(|f| &f.nominal.figures);
    Some(format!(
        "| {} | {} | {:.0} | {} | {} | {} | {} | {} | {} | {} | {} / {} | {} / {} |",
        s.shot_id,
        sp.material,
        sp.length_m * 1e3,
        pm(
            mpa(Some(a.peak_pa)),
            a.peak_uncertainty_pa.map(|u| sig(u, 1e6))
        ),
        pm(
            format!("{:.0}", a.impulse_pa_s),
            a.impulse_uncertainty_pa_s.map(|u| sig(u, 1.0))
        ),
        pm(
            mpa(t.plateau_pa),
            t.plateau_uncertainty_pa.map(|u| sig(u, 1e6))
        ),
        pm(
            mpa(Some(t.peak_pa)),
            t.peak_uncertainty_pa.map(|u| sig(u, 1e6))
        ),
        pm(
            format!("{:.0}", t.impulse_pa_s),
            t.impulse_uncertainty_pa_s.map(|u| sig(u, 1.0))
        ),
        t.enhancement_ratio
            .map_or("-".into(), |r| format!("{r:.2}")),
        t.regime,
        mpa(m.rppl.as_ref().map(|r| r.sigma0_pa)),
        mm(m.rppl.as_ref().map(|r| r.l_cr_m)),
        mpa(fv.and_then(|f| f.plateau_pa)),
        mpa(fv.and_then(|f| f.peak_pa)),
    ))
}

/// A shot's instrument findings that are faults or were acted on, a line each.
fn fault_lines(s: &ShotReduction) -> Vec<String> {
    s.instruments
        .iter()
        .filter(|f| f.is_fault() || f.action != crate::dsp::health::Action::None)
        .map(|f| f.line())
        .collect()
}

/// A shot in one line, as `campaign --watch` prints it when the shot comes in: its figures,
/// regime and instruments, then the models' figures when they were run.
pub fn shot_line(s: &ShotReduction) -> String {
    let mut out = s.shot_id.clone();
    if let Some(sp) = &s.specimen {
        let _ = write!(out, " ({}, {:.0} mm)", sp.material, sp.length_m * 1e3);
    } else {
        let _ = write!(out, " ({})", s.kind.as_str());
    }
    if let Some(a) = &s.applied {
        let _ = write!(
            out,
            ": applied {} MPa, {:.0} Pa s",
            mpa(Some(a.peak_pa)),
            a.impulse_pa_s
        );
    }
    if let Some(t) = &s.transmitted {
        let _ = write!(
            out,
            "; plateau {} MPa, transmitted peak {} MPa, {:.0} Pa s; {}",
            mpa(t.plateau_pa),
            mpa(Some(t.peak_pa)),
            t.impulse_pa_s,
            t.regime
        );
    }
    let faults = fault_lines(s);
    if faults.is_empty() {
        out += "; instruments ok";
    } else {
        let _ = write!(out, "; instruments: {}", faults.join("; "));
    }
    let m = &s.models;
    if let Some(r) = &m.rppl {
        let _ = write!(out, "; RPPL L_cr {} mm", mm(Some(r.l_cr_m)));
    }
    if let Some(f) = &m.fv {
        let f = &f.nominal.figures;
        let _ = write!(
            out,
            "; FV plateau {} MPa, peak {} MPa",
            mpa(f.plateau_pa),
            mpa(f.peak_pa)
        );
    }
    out
}

/// The campaign as Markdown.
pub fn markdown(r: &CampaignReport) -> String {
    let mut m = String::new();
    let _ = writeln!(
        m,
        "# blastlab campaign: {}\n",
        r.folder.as_deref().unwrap_or("(files)")
    );
    // a folder of bar shots (or pressure-only ones) has no rod shot: no empty tables
    if !r.shots.is_empty() || !r.rods.is_empty() {
        md_rods(&mut m, r);
        md_shots(&mut m, r);
        md_instruments(&mut m, r);
        md_direct(&mut m, r);
        md_groups(&mut m, r);
    }
    md_truth(&mut m, r);
    md_bars(&mut m, r);
    md_pressures(&mut m, r);
    md_notes(&mut m, r);
    m
}

/// The rods calibrated on the campaign's direct shots, or the calibration each shot used.
fn md_rods(m: &mut String, r: &CampaignReport) {
    for rod in &r.rods {
        let f = &rod.fit;
        let _ = writeln!(
            m,
            "Rod {}: {:.5e} Pa/V +- {:.2}% against {} from {} direct shot(s) (ring period {}){}",
            rod.rod_id,
            f.combined.factor_pa_per_v,
            100.0 * f.combined.uncertainty_rel,
            f.reference,
            f.shots.len(),
            f.ring_period_s
                .map_or("-".into(), |p| format!("{:.2} us", p * 1e6)),
            if f.consistent { "" } else { ", INCONSISTENT" }
        );
        if let Some(p1) = rod.against_p1_factor_pa_per_v {
            let _ = writeln!(
                m,
                "(against P1, at the rod's face: {p1:.5e} Pa/V, {:+.2}%)",
                100.0 * (p1 / f.combined.factor_pa_per_v - 1.0)
            );
        }
    }
    if r.rods.is_empty() {
        let used: Vec<String> = r
            .shots
            .iter()
            .map(|s| s.calibration.source.clone())
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        let _ = writeln!(m, "Calibration: {}", used.join("; "));
    }
}

/// The table of shots, one row a shot.
fn md_shots(m: &mut String, r: &CampaignReport) {
    let _ = writeln!(m, "\n| shot | foam | L (mm) | applied peak (MPa) | applied impulse (Pa s) | plateau (MPa) | transmitted peak (MPa) | transmitted impulse (Pa s) | peak after plateau / plateau | regime | RPPL sigma0 (MPa) / L_cr (mm) | FV plateau / peak (MPa) |");
    let _ = writeln!(m, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for s in &r.shots {
        if let Some(row) = shot_row(s) {
            let _ = writeln!(m, "{row}");
        }
    }
}

/// Each shot's instruments ([`crate::dsp::health`]): the faults found and what was done.
fn md_instruments(m: &mut String, r: &CampaignReport) {
    let faulty: Vec<String> = r
        .shots
        .iter()
        .filter_map(|s| {
            let f = fault_lines(s);
            (!f.is_empty()).then(|| format!("- {}: {}", s.shot_id, f.join("; ")))
        })
        .collect();
    if faulty.is_empty() {
        let _ = writeln!(
            m,
            "
Instruments: every channel of the {} shot(s) ok.",
            r.shots.len()
        );
    } else {
        let _ = writeln!(
            m,
            "
Instruments (faults found, and what was done):
"
        );
        for l in faulty {
            let _ = writeln!(m, "{l}");
        }
    }
}

/// The direct shots' drift check against the calibration used.
fn md_direct(m: &mut String, r: &CampaignReport) {
    let direct: Vec<&ShotReduction> = r
        .shots
        .iter()
        .filter(|s| s.kind == crate::record::ShotKind::Direct)
        .collect();
    if !direct.is_empty() {
        let _ = writeln!(
            m,
            "\nDirect shots (drift check against the calibration used):\n"
        );
        for s in direct {
            let d = s.direct.as_ref();
            let _ = writeln!(
                m,
                "- {}: rod peak {} MPa; implied factor {}",
                s.shot_id,
                mpa(d.map(|d| d.rod_peak_pa)),
                d.and_then(|d| d.against_reference.as_ref())
                    .map_or("-".into(), |i| format!(
                        "{:.5e} Pa/V against {} ({:+.2}%)",
                        i.factor_pa_per_v,
                        i.reference,
                        100.0 * i.drift_rel
                    ))
            );
        }
    }
}

/// L_cr and L_th by group, with the models' L_cr.
fn md_groups(m: &mut String, r: &CampaignReport) {
    let _ = writeln!(
        m,
        "\nCritical length L_cr (longest enhanced < L_cr < shortest not) and threshold length L_th (longest above the applied peak < L_th < shortest not), by group:\n"
    );
    for g in &r.groups {
        let _ = writeln!(m, "- {}", group_line(g));
        for (shot, what) in &g.degraded_shots {
            let _ = writeln!(
                m,
                "  - the brackets rest on {shot}, whose instruments were degraded: {what}"
            );
        }
    }
}

/// A group in one line: its blast and shots, its brackets, the models' L_cr.
pub fn group_line(g: &crate::campaign::groups::Group) -> String {
    format!(
        "{} at {} MPa ({} shot(s): {}): {}; {}; models: RPPL L_cr {} mm{}, FV L_cr {} mm{}{}{}",
        g.material,
        mpa(Some(g.applied_peak_pa)),
        g.shots.len(),
        g.shots.join(", "),
        with_p(bracket_text(&g.l_cr, "L_cr"), g.l_cr_probability),
        with_p(bracket_text(&g.l_th, "L_th"), g.l_th_probability),
        mm(g.model_l_cr_m.rppl),
        g.model_l_cr_m
            .rppl_spread
            .as_ref()
            .map_or(String::new(), |b| format!(" ({})", spread_text(b))),
        mm(g.model_l_cr_m.fv),
        match (
            g.model_l_cr_m.fv,
            &g.model_l_cr_m.fv_refinement,
            g.model_l_cr_m.fv_cells,
        ) {
            (Some(_), Some(d), _) => format!(" ({})", d.describe("L_cr")),
            (Some(_), None, Some(c)) => format!(" at {c} cells"),
            _ => String::new(),
        },
        g.model_l_cr_m
            .fv_note
            .as_ref()
            .map_or(String::new(), |n| format!(" ({n})")),
        fv_spread_text(&g.model_l_cr_m),
    )
}

/// The finite volumes' band in the group's line, when it was asked for: " (95%: ... at 100
/// cells, carried to the L_cr)", or why it is missing.
fn fv_spread_text(m: &crate::campaign::groups::ModelLcr) -> String {
    match (&m.fv_spread, &m.fv_spread_note) {
        (Some(b), _) => format!(
            " ({}; drawn at {} cells, carried to the L_cr)",
            spread_text(b),
            m.fv_spread_cells.unwrap_or(0)
        ),
        (None, Some(n)) => format!(" (no band: {n})"),
        (None, None) => String::new(),
    }
}

/// The figures against the twin's truth, when the campaign was computed.
fn md_truth(m: &mut String, r: &CampaignReport) {
    if !r.truth.is_empty() {
        let _ = writeln!(
            m,
            "\nAgainst the digital twin's truth (the campaign was computed, not fired): recovered / true - 1\n"
        );
        let _ = writeln!(m, "| shot | figures | regime (true -> recovered) |");
        let _ = writeln!(m, "|---|---|---|");
        for t in &r.truth {
            let figs: Vec<String> = t
                .figures
                .iter()
                .map(|f| format!("{} {:+.2}%", f.figure, 100.0 * f.rel))
                .collect();
            let _ = writeln!(
                m,
                "| {} | {} | {} |",
                t.shot_id,
                figs.join("; "),
                t.regime.as_ref().map_or("-".into(), |(a, b)| {
                    if a == b {
                        a.clone()
                    } else {
                        format!("{a} -> {b} DIFFERS")
                    }
                })
            );
        }
    }
}

/// The split-Hopkinson bar shots, each fitted law beside the library's for its material.
fn md_bars(m: &mut String, r: &CampaignReport) {
    if r.bar_shots.is_empty() {
        return;
    }
    let _ = writeln!(
        m,
        "\nSplit-Hopkinson bar shots (one-wave), the Eq 4.1 law fitted to each beside the material library's:\n"
    );
    let _ = writeln!(
        m,
        "| shot | material | bar | rate (1/s) | plateau (MPa) | fitted E (MPa), A, alpha, eps_p0 | library E (MPa), A, alpha, eps_p0 | balanced |"
    );
    let _ = writeln!(m, "|---|---|---|---|---|---|---|---|");
    for b in &r.bar_shots {
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} | {} | {} | {} | {:.0}% |",
            b.shot_id,
            b.material.as_deref().unwrap_or("-"),
            b.bar,
            b.strain_rate_per_s
                .map_or("-".into(), |v| format!("{v:.0}")),
            b.plateau_stress_pa
                .map_or("-".into(), |v| format!("{:.3}", v / 1e6)),
            super::bar_page::law_text(b.fitted),
            super::bar_page::law_text(b.library),
            100.0 * b.balance_share
        );
    }
}

fn md_pressures(m: &mut String, r: &CampaignReport) {
    let Some((title, head, rows)) = pressure_table(r) else {
        return;
    };
    let _ = writeln!(m, "\n{title}\n");
    let _ = writeln!(m, "| {} |", head.join(" | "));
    let _ = writeln!(m, "|{}", "---|".repeat(head.len()));
    for row in rows {
        let _ = writeln!(m, "| {} |", row.join(" | "));
    }
}

/// The warnings and the files not reduced.
fn md_notes(m: &mut String, r: &CampaignReport) {
    if !r.warnings.is_empty() {
        let _ = writeln!(m, "\nWarnings:\n");
        for w in &r.warnings {
            let _ = writeln!(m, "- {w}");
        }
    }
    if !r.skipped.is_empty() {
        let _ = writeln!(m, "\nNot reduced:\n");
        for (f, why) in &r.skipped {
            let _ = writeln!(m, "- {f}: {why}");
        }
    }
}

/// The links of the written files (the end of `summary.md`).
fn links(r: &CampaignReport) -> String {
    let mut m = String::from("\n## Files\n\n");
    let _ = writeln!(m, "- the report: [report/index.html](report/index.html)");
    for s in &r.shots {
        let id = &s.shot_id;
        let _ = write!(
            m,
            "- {id}: [reduction]({id}/reduction.json), [filtered record]({id}/filtered.h5), [traces]({id}/trace.csv), [plot]({id}/plot.svg)"
        );
        let _ = writeln!(m, ", [page](report/{})", super::html::shot_file(id));
    }
    m
}

/// Write the campaign's files into `out`, whole or not at all, the HTML report with them
/// (`out/report/index.html` and a page per shot and bar shot).
pub fn write(r: &CampaignReport, out: &Path) -> Result<PathBuf, OutputError> {
    let stage = Staged::new(out)?;
    stage.write("report/index.html", &super::html::campaign_page(r))?;
    for (file, html) in super::html::campaign_pages(r) {
        stage.write(&format!("report/{file}"), &html)?;
    }
    write_summary(&stage, r)?;
    write_calibrations(&stage, r)?;
    write_shots(&stage, r)?;
    stage.commit()
}

/// `summary.json` (the report) and `summary.md`.
pub fn write_summary(stage: &Staged, r: &CampaignReport) -> Result<(), OutputError> {
    let json = serde_json::to_string_pretty(r).map_err(|e| OutputError::Render {
        path: stage.path().join("summary.json"),
        source: e.into(),
    })?;
    stage.write("summary.json", &(json + "\n"))?;
    stage.write("summary.md", &(markdown(r) + &links(r)))?;
    Ok(())
}

/// `calibration/ROD.toml` for each rod calibrated on the campaign's direct shots.
pub fn write_calibrations(stage: &Staged, r: &CampaignReport) -> Result<(), OutputError> {
    for rod in &r.rods {
        let text = toml::to_string_pretty(&rod.calibration).map_err(|e| OutputError::Render {
            path: stage.path().join("calibration"),
            source: e.into(),
        })?;
        stage.write(&format!("calibration/{}.toml", rod.rod_id), &text)?;
    }
    Ok(())
}

/// A folder per shot (filtered record, traces, plot, reduction).
pub fn write_shots(stage: &Staged, r: &CampaignReport) -> Result<(), OutputError> {
    for s in &r.shots {
        super::shot::write_into(stage, &format!("{}/", s.shot_id), s)?;
    }
    Ok(())
}

/// Each blast shot's applied and transmitted figures as CSV (SI units; empty where a shot
/// has none): `shot_id,kind,material,length_m,applied_peak_pa,applied_impulse_pa_s,
/// transmitted_peak_pa,transmitted_impulse_pa_s,plateau_pa,impulse_ratio`.
pub fn impulses_csv(r: &CampaignReport) -> String {
    let f = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:e}"));
    let mut s = String::from("shot_id,kind,material,length_m,applied_peak_pa,applied_impulse_pa_s,transmitted_peak_pa,transmitted_impulse_pa_s,plateau_pa,impulse_ratio\n");
    for x in &r.shots {
        let kind = serde_json::to_value(x.kind)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        s += &format!(
            "{},{kind},{},{},{},{},{},{},{},{}\n",
            x.shot_id,
            x.specimen
                .as_ref()
                .map_or(String::new(), |p| p.material.clone()),
            f(x.specimen.as_ref().map(|p| p.length_m)),
            f(x.applied.as_ref().map(|a| a.peak_pa)),
            f(x.applied.as_ref().map(|a| a.impulse_pa_s)),
            f(x.transmitted.as_ref().map(|t| t.peak_pa)),
            f(x.transmitted.as_ref().map(|t| t.impulse_pa_s)),
            f(x.transmitted.as_ref().and_then(|t| t.plateau_pa)),
            f(x.impulse_ratio),
        );
    }
    s
}
