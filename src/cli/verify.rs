//! `blastlab verify`: one call of [`blastlab::verify::run`], printed as one table a group.

use blastlab::error::{Failure, Result};
use blastlab::verify::{self, Status, Tolerance, GROUPS, SLIPS};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// One group only (riemann, shock-tube, foam-exact, foam-fv, cement, plateau, rod, fsi,
    /// design, sdof, blast). `--only`, the old name, is taken too (a pipeline's `--only`
    /// names outputs, not groups).
    #[arg(long = "group", alias = "only", value_name = "GROUP")]
    only: Option<String>,
    /// Also write the report as verify.md and verify.html into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<()> {
    if let Some(g) = &a.only {
        if !GROUPS.contains(&g.as_str()) {
            return Err(super::BadInput(format!(
                "--group {g:?}: expected one of {}",
                GROUPS.join(", ")
            ))
            .into());
        }
    }
    let cases = verify::run(a.only.as_deref());
    if let Some(dir) = &a.out {
        let staged = blastlab::io::Staged::new(dir)?;
        // the work-precision study beside foam-fv's cases (a measurement of this machine)
        let study = if a.only.as_deref().is_none_or(|g| g == "foam-fv") {
            verify::work_precision::study()
        } else {
            Vec::new()
        };
        let svg =
            (!study.is_empty()).then(|| blastlab::report::verify_charts::work_precision(&study));
        blastlab::io::write_atomic(
            &staged.path().join("verify.md"),
            &verify::markdown(&cases, &study),
        )?;
        blastlab::io::write_atomic(
            &staged.path().join("verify.html"),
            &verify::html(&cases, svg.as_deref()),
        )?;
        staged.commit()?;
    }
    let failed = verify::failures(&cases);
    if a.json {
        super::print_json(&verify::to_json(&cases))?;
    } else {
        for g in GROUPS {
            let rows: Vec<_> = cases.iter().filter(|c| c.group == *g).collect();
            if rows.is_empty() {
                continue;
            }
            let notes = verify::evidence_notes(&rows);
            println!("{g}");
            println!(
                "  {:<52} {:>12} {:>14} {:>10} {:>10}  source",
                "quantity", "reference", "blastlab", "diff", "tol"
            );
            for c in rows {
                let tol = match c.tolerance {
                    Tolerance::Abs(t) => format!("{t:.1e}"),
                    Tolerance::Rel(t) if t < 1e-4 => format!("{t:.0e} rel"),
                    Tolerance::Rel(t) => format!("{:.2}%", 100.0 * t),
                };
                println!(
                    "  {:<52} {:>12} {:>14.6} {:>+10.1e} {:>10}  {}{}",
                    format!(
                        "{} ({})",
                        c.quantity,
                        if c.unit.is_empty() { "-" } else { c.unit }
                    ),
                    blastlab::record::text::Brief(c.reference).to_string(),
                    c.value,
                    c.difference(),
                    tol,
                    c.source,
                    match (c.status, verify::note_of(c, &notes)) {
                        (Status::Pass, _) => String::new(),
                        (Status::Explained, Some(k)) => format!("  EXPLAINED [{k}]"),
                        _ => "  OUTSIDE".to_string(),
                    }
                );
            }
            for (k, e) in &notes {
                println!("  [{k}] {e}");
            }
        }
        println!("the seed's slips:");
        for (slip, instead) in SLIPS {
            println!("  - {slip}: {instead}");
        }
        println!("{}", verify::summary(&cases));
    }
    if failed > 0 {
        return Err(Failure::failed(format!(
            "{failed} case(s) outside their tolerance"
        )));
    }
    Ok(())
}
