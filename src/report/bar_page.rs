//! The page of a split-Hopkinson bar shot (issue 50): the three waves at the specimen's
//! faces, the faces' balance, the stress-strain curve beside its Eq 4.1 fit, the strain rate,
//! and the shot's figures and warnings. It computes nothing the [`BarShot`] does not hold.

use super::figure::{decimate, esc, render, Axis, Band, Chart, Series, Style};
use super::page::{figure, page, shot_file, warnings};
use crate::shpb::BarShot;
use std::fmt::Write;

const POINTS: usize = 1200;

fn us(t: &[f64]) -> Vec<f64> {
    t.iter().map(|v| v * 1e6).collect()
}

/// The charts of the page, each as one SVG: waves, transmitted, balance, curve, rate.
pub fn bar_charts(s: &BarShot) -> Vec<(String, String)> {
    let t = us(&s.t_s);
    let micro = |x: &[f64]| x.iter().map(|v| v * 1e6).collect::<Vec<f64>>();
    let waves = Chart::new(
        "The waves at the specimen's faces",
        Axis::linear("time from the incident wave's arrival (us)"),
        Axis::linear("strain (1e-6, compression positive)"),
    )
    .with(Series::new(
        "incident",
        decimate(&t, &micro(&s.waves.incident), POINTS),
        Style::nth(0),
    ))
    .with(Series::new(
        "reflected",
        decimate(&t, &micro(&s.waves.reflected), POINTS),
        Style::nth(1),
    ));
    // a foam's transmitted wave is a hundredth of the others: its own chart
    let transmitted = Chart::new(
        "The transmitted wave at the specimen's back face",
        Axis::linear("time from the incident wave's arrival (us)"),
        Axis::linear("strain (1e-6, compression positive)"),
    )
    .with(Series::new(
        "transmitted",
        decimate(&t, &micro(&s.waves.transmitted), POINTS),
        Style::nth(2),
    ));
    let ratio: Vec<(f64, f64)> = t
        .iter()
        .zip(&s.balance.ratio)
        .filter_map(|(t, r)| r.map(|r| (*t, 100.0 * r)))
        .collect();
    let mut balance = Chart::new(
        "The faces' balance 2 (F1 - F2) / (F1 + F2)",
        Axis::linear("time (us)"),
        Axis::linear("imbalance (%)"),
    )
    .with(Series::new("balance", ratio, Style::nth(0)));
    if let (Some(a), Some(b)) = (s.balance.from_s, s.balance.to_s) {
        balance.bands.push(Band {
            x0: a * 1e6,
            x1: b * 1e6,
            label: format!("within {:.0}%", 100.0 * s.balance.tolerance),
            color: 2,
        });
    }
    let mpa = |x: &[f64]| x.iter().map(|v| v / 1e6).collect::<Vec<f64>>();
    let mut curve = Chart::new(
        format!("Stress and strain ({})", s.method.as_str()),
        Axis::linear("engineering strain"),
        Axis::linear("engineering stress (MPa)"),
    )
    .with(Series::new(
        "measured",
        decimate(&s.strain, &mpa(&s.stress_pa), POINTS),
        Style::nth(0),
    ));
    if let Some(fit) = s.foam.as_ref().and_then(|f| f.fit) {
        let top = s.peak_strain.clamp(0.0, 0.99);
        let pts: Vec<(f64, f64)> = (0..=200)
            .map(|k| {
                let e = top * k as f64 / 200.0;
                (e, fit.envelope.stress(e) / 1e6)
            })
            .collect();
        curve = curve.with(Series::new("Eq 4.1 fitted", pts, Style::nth(1)));
    }
    let rate = Chart::new(
        "Strain rate",
        Axis::linear("time (us)"),
        Axis::linear("strain rate (1/s)"),
    )
    .with(Series::new(
        "strain rate",
        decimate(&t, &s.strain_rate_per_s, POINTS),
        Style::nth(0),
    ));
    vec![
        ("waves".into(), render(&[waves])),
        ("transmitted".into(), render(&[transmitted])),
        ("balance".into(), render(&[balance])),
        ("curve".into(), render(&[curve])),
        ("rate".into(), render(&[rate])),
    ]
}

/// The bar shot's page (`shpb --report`).
pub fn bar_page(s: &BarShot) -> String {
    bar_page_in(s, None)
}

/// The bar shot's page, linking back to the campaign's page `campaign` when it is one of a
/// campaign's shots.
pub fn bar_page_in(s: &BarShot, campaign: Option<&str>) -> String {
    let mut b = String::new();
    let _ = writeln!(
        b,
        "<h1>Bar shot {}</h1>\n<p>bar {}, specimen {:.2} mm long, {:.2} mm across; {} analysis{}; incident {}, transmitted {}{}</p>",
        esc(&s.shot_id),
        esc(&s.bar),
        s.specimen.length_m * 1e3,
        s.specimen.diameter_m * 1e3,
        s.method.as_str(),
        s.dispersion.map(|d| format!(", {d} dispersion")).unwrap_or_default(),
        esc(&s.incident_channels.join("+")),
        esc(&s.transmitted_channels.join("+")),
        campaign.map_or(String::new(), |c| format!(
            ". <a href=\"{}\">the campaign</a>",
            esc(c)
        )),
    );
    b += &warnings(&s.warnings);
    let row = |k: &str, v: String| format!("<tr><th>{}</th><td>{}</td></tr>\n", esc(k), esc(&v));
    b += "<table>\n";
    b += &row("peak stress", format!("{:.3} MPa", s.peak_stress_pa / 1e6));
    b += &row("peak strain", format!("{:.4}", s.peak_strain));
    b += &row(
        "peak strain rate",
        format!("{:.0} /s", s.peak_strain_rate_per_s),
    );
    b += &row(
        "incident pulse",
        format!("{:.1} us", s.timing.incident_duration_s * 1e6),
    );
    b += &row(
        "balance within 5%",
        match (s.balance.from_s, s.balance.to_s) {
            (Some(a), Some(z)) => format!(
                "{:.1} to {:.1} us ({:.0}% of the loaded time)",
                a * 1e6,
                z * 1e6,
                100.0 * s.balance.share_within
            ),
            _ => "never".into(),
        },
    );
    b += &row(
        "window ends",
        format!(
            "{:.1} us: {}",
            s.timing.window_end_s * 1e6,
            s.timing.window_end
        ),
    );
    if let Some(f) = &s.foam {
        let opt = |v: Option<f64>, k: f64, unit: &str| {
            v.map_or("not reached".into(), |v| format!("{:.4}{unit}", v * k))
        };
        b += &row("plateau stress", opt(f.plateau_stress_pa, 1e-6, " MPa"));
        b += &row("densification strain", opt(f.densification_strain, 1.0, ""));
        b += &row(
            "energy absorbed",
            format!("{:.3} MJ/m3", f.energy_per_volume_j_m3 / 1e6),
        );
        if let Some(fit) = f.fit {
            let e = fit.envelope;
            b += &row(
                "Eq 4.1 fit",
                format!(
                    "E {:.4e} Pa, A {:.5}, alpha {:.4}, eps_p0 {:.5}; residual {:.2}% at {:.0} /s",
                    e.e_pa,
                    e.a,
                    e.alpha,
                    e.eps_p0,
                    100.0 * fit.residual_rel,
                    f.strain_rate_per_s
                ),
            );
        }
    }
    b += "</table>\n";
    let captions = [
        "The incident and reflected waves carried to the specimen's front face.",
        "The transmitted wave carried to the specimen's back face.",
        "The faces' imbalance; the band is the longest stretch within 5%.",
        "The specimen's curve and the seed's Eq 4.1 law fitted to its loading part.",
        "The specimen's strain rate.",
    ];
    for ((_, svg), cap) in bar_charts(s).iter().zip(captions) {
        b += &figure(svg, cap);
    }
    page(&format!("Bar shot {}", s.shot_id), &b)
}

/// An Eq 4.1 law in a table's cell: `E (MPa), A, alpha, eps_p0`, or `-`.
pub fn law_text(e: Option<crate::physics::material::Envelope>) -> String {
    e.map_or("-".into(), |e| {
        format!(
            "{:.1}, {:.4}, {:.3}, {:.4}",
            e.e_pa / 1e6,
            e.a,
            e.alpha,
            e.eps_p0
        )
    })
}

/// The campaign page's table of bar shots: each fitted law beside the library's (empty when
/// the campaign has none).
pub fn campaign_table(rows: &[crate::campaign::bars::BarShotRow]) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let mut b = String::from(
        "<h2>Split-Hopkinson bar shots</h2>\n<p>One-wave analysis; the seed's Eq 4.1 law fitted to each shot, beside the material library's law.</p>\n<table>\n<tr><th>shot</th><th>material</th><th>bar</th><th>rate (1/s)</th><th>plateau (MPa)</th><th>fitted E (MPa), A, alpha, eps_p0</th><th>library E (MPa), A, alpha, eps_p0</th><th>balanced</th></tr>\n",
    );
    for r in rows {
        let _ = writeln!(
            b,
            "<tr><td><a href=\"{}\">{}</a></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.0}%</td></tr>",
            esc(&shot_file(&r.shot_id)),
            esc(&r.shot_id),
            esc(r.material.as_deref().unwrap_or("-")),
            esc(&r.bar),
            r.strain_rate_per_s.map_or("-".into(), |v| format!("{v:.0}")),
            r.plateau_stress_pa.map_or("-".into(), |v| format!("{:.3}", v / 1e6)),
            law_text(r.fitted),
            law_text(r.library),
            100.0 * r.balance_share
        );
    }
    b + "</table>\n"
}
