//! The campaign's texts that its summary, its page and the command's text share: a length's
//! band over the material's scatter, the RPPL's spread, the pressure-only shots' table.
//! [`super::campaign`] (the files) and [`super::html`] (the page) both read them here, so
//! neither needs the other's.

use crate::campaign::CampaignReport;

/// A bracket with the probability that it holds, when known.
pub(super) fn with_p(text: String, p: Option<f64>) -> String {
    match p {
        Some(p) => format!("{text} (P = {p:.3})"),
        None => text,
    }
}

/// A length's band over its material's scatter in words: "95%: 131-162 mm over 256 draws;
/// moved most by eps_p0 61%" (the parameters that stand out of the draws' scatter).
pub fn spread_text(b: &crate::physics::ensemble::Band) -> String {
    format!(
        "95%: {:.0}-{:.0} mm over {} draws{}{}",
        b.band[0] * 1e3,
        b.band[1] * 1e3,
        b.draws,
        if b.converged { "" } else { ", not settled" },
        movers_text(b)
    )
}

/// "; moved most by eps_p0 61%, e_pa 29%": the two parameters that move a band most, of
/// those that stand out of the draws' scatter (empty when none does).
fn movers_text(b: &crate::physics::ensemble::Band) -> String {
    let movers: Vec<String> = b
        .ranking
        .iter()
        .filter(|r| r.significant)
        .take(2)
        .map(|r| format!("{} {:.0}%", r.parameter, 100.0 * r.share))
        .collect();
    if movers.is_empty() {
        String::new()
    } else {
        format!("; moved most by {}", movers.join(", "))
    }
}

/// A shot's RPPL answers over its material's scatter in one line: "L_cr 119-186 mm, peak
/// 0.40-0.47 MPa, plateau 0.38-0.45 MPa (95% over the material's scatter, 128 draws; L_cr
/// moved most by eps_p0 67%, e_pa 29%)".
pub fn rppl_spread_text(s: &crate::compare::RpplSpread) -> String {
    let mpa = |b: &crate::physics::ensemble::Band| {
        format!("{:.3}-{:.3} MPa", b.band[0] / 1e6, b.band[1] / 1e6)
    };
    format!(
        "L_cr {:.0}-{:.0} mm{}, plateau {} (95% over the material's scatter, {} draws{}; L_cr{})",
        s.l_cr_m.band[0] * 1e3,
        s.l_cr_m.band[1] * 1e3,
        s.peak_pa
            .as_ref()
            .map_or(String::new(), |p| format!(", peak {}", mpa(p))),
        mpa(&s.plateau_pa),
        s.l_cr_m.draws,
        if s.l_cr_m.converged {
            ""
        } else {
            ", not settled"
        },
        movers_text(&s.l_cr_m)
            .strip_prefix(';')
            .unwrap_or(" moved by no parameter that stands out")
    )
}

/// A table as text: its title, its columns' heads, its rows.
pub type TextTable<const N: usize> = (&'static str, [&'static str; N], Vec<[String; N]>);

/// The pressure-only shots' table: its title, columns and rows as text (one table for the
/// summary and the page); None when the campaign has none.
pub fn pressure_table(r: &CampaignReport) -> Option<TextTable<7>> {
    if r.pressure_shots.is_empty() {
        return None;
    }
    let rows = r
        .pressure_shots
        .iter()
        .map(|s| {
            let a = s.applied.as_ref();
            let i = s.incident.as_ref();
            let lower = if s.positive_phase_to_end {
                " (to end)"
            } else {
                ""
            };
            [
                s.shot_id.clone(),
                a.map_or("-".into(), |a| format!("{:.4}", a.peak_pa / 1e6)),
                a.map_or("-".into(), |a| format!("{:.1}{lower}", a.impulse_pa_s)),
                a.map_or("-".into(), |a| {
                    format!("{:.3}{lower}", a.positive_duration_s * 1e3)
                }),
                i.and_then(|i| i.speed_m_s)
                    .map_or("-".into(), |u| format!("{u:.0}")),
                i.map_or("-".into(), |i| format!("{:.0}", i.ideal_speed_m_s)),
                i.map_or("-".into(), |i| {
                    format!(
                        "{} ({:.2})",
                        i.reflected_ratio.map_or("-".into(), |v| format!("{v:.2}")),
                        i.ideal_reflected_ratio
                    )
                }),
            ]
        })
        .collect();
    Some((
        "Pressure-only shots (no gauges: no transmitted stress), their applied pressure at P1 and the incident shock from P2 to P1, beside ideal air:",
        [
            "shot",
            "P1 peak (MPa)",
            "impulse (Pa.s)",
            "positive phase (ms)",
            "incident U (m/s)",
            "ideal U (m/s)",
            "reflected / incident (ideal)",
        ],
        rows,
    ))
}
