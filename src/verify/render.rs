//! The cases as `verify` prints them: JSON, the one-line summary, Markdown and the HTML page.

use super::case::{evidence_notes, explained, failures, note_of, Case, Status, Tolerance};
use super::{work_precision, GROUPS, SLIPS};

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

/// "N cases: P within their tolerance, E outside it with the evidence of why, F failed".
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
