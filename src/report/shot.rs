//! The files of one reduced shot: the filtered record (`ID/filtered.h5`), the traces
//! (`ID/trace.csv`: time, applied, transmitted, the models), the plot (`ID/plot.svg`) and
//! the reduction itself (`ID/reduction.json`). Renders what [`crate::reduce`] computed.

use super::line_chart::{decimate, render, Line, Panel};
use crate::io::{OutputError, Staged};
use crate::reduce::ShotReduction;
use std::fmt::Write as _;

fn render_err(id: &str, e: impl std::fmt::Display) -> OutputError {
    OutputError::Render {
        path: id.into(),
        problem: e.to_string(),
    }
}

/// The trace table of a shot, every `step`-th sample.
pub fn trace_csv(r: &ShotReduction, step: usize) -> Option<String> {
    let t = r.traces.as_ref()?;
    let rppl = r.models.rppl_pa.as_ref();
    let fv = r.models.fv_pa.as_ref();
    let mut csv = String::from("t_s,applied_pa,transmitted_pa,rppl_pa,fv_pa\n");
    for i in (0..t.t_s.len()).step_by(step.max(1)) {
        let opt = |x: Option<&Vec<f64>>| {
            x.and_then(|v| v.get(i))
                .map_or(String::new(), |v| format!("{v:.1}"))
        };
        let _ = writeln!(
            csv,
            "{:.7},{},{:.1},{},{}",
            t.t_s[i],
            t.applied_pa
                .get(i)
                .map_or(String::new(), |v| format!("{v:.1}")),
            t.transmitted_pa.get(i).copied().unwrap_or(f64::NAN),
            opt(rppl),
            opt(fv)
        );
    }
    Some(csv)
}

/// The SVG plot of a shot: applied and transmitted, then the models (a foam shot), or the
/// rod's calibrated stress against P1 (a direct shot, Fig 5.11).
pub fn plot_svg(r: &ShotReduction) -> Result<Option<String>, OutputError> {
    let Some(t) = r.traces.as_ref() else {
        return Ok(None);
    };
    let id = &r.shot_id;
    let t_ms: Vec<f64> = t.t_s.iter().map(|v| v * 1e3).collect();
    let mpa = |x: &[f64]| x.iter().map(|v| v / 1e6).collect::<Vec<f64>>();
    let line = |label: &str, y: &[f64], color: usize, dashed: bool| Line {
        label: label.to_string(),
        points: decimate(&t_ms, &mpa(y), 2000),
        color,
        dashed,
    };
    let panels = if r.kind == "direct" {
        let mut lines = Vec::new();
        if !t.applied_pa.is_empty() {
            lines.push(line("P1 (rod face)", &t.applied_pa, 0, false));
        }
        lines.push(line(
            "gauges, unfiltered x factor",
            &t.raw_gauges_pa,
            5,
            false,
        ));
        lines.push(line(
            "gauges, filtered x factor",
            &t.transmitted_pa,
            1,
            false,
        ));
        vec![Panel {
            title: format!(
                "{id}: direct blast on the rod (Fig 5.11), window {:.1} us",
                r.filter_window_s * 1e6
            ),
            x_label: "time from trigger (ms)".into(),
            y_label: "stress (MPa)".into(),
            lines,
        }]
    } else {
        let spec = r.specimen.as_ref();
        let mut models = vec![line("transmitted (measured)", &t.transmitted_pa, 1, false)];
        if let Some(x) = &r.models.rppl_pa {
            models.push(line("RPPL", x, 2, true));
        }
        if let Some(x) = &r.models.fv_pa {
            models.push(line("finite volumes", x, 3, true));
        }
        vec![
            Panel {
                title: format!(
                    "{id}: {} L = {:.0} mm, applied and transmitted",
                    spec.map_or("", |s| s.material.as_str()),
                    spec.map_or(0.0, |s| s.length_m * 1e3)
                ),
                x_label: "time from trigger (ms)".into(),
                y_label: "stress (MPa)".into(),
                lines: vec![
                    line("applied (P1)", &t.applied_pa, 0, false),
                    line("transmitted (rod)", &t.transmitted_pa, 1, false),
                ],
            },
            Panel {
                title: format!(
                    "{id}: transmitted stress against the models ({})",
                    r.transmitted.as_ref().map_or("", |x| x.regime)
                ),
                x_label: "time from trigger (ms)".into(),
                y_label: "stress (MPa)".into(),
                lines: models,
            },
        ]
    };
    render(&panels).map(Some).map_err(|e| render_err(id, e))
}

/// Write the shot's files under `rel` (e.g. `F1/`) of a staged output.
pub fn write_into(stage: &Staged, rel: &str, r: &ShotReduction) -> Result<(), OutputError> {
    let json = serde_json::to_string_pretty(r).map_err(|e| render_err(&r.shot_id, e))?;
    stage.write(&format!("{rel}reduction.json"), &(json + "\n"))?;
    if let Some(f) = &r.filtered {
        let p = stage.path().join(format!("{rel}filtered.h5"));
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).map_err(|source| OutputError::Io {
                path: d.to_path_buf(),
                source,
            })?;
        }
        crate::record::write_record(f, &p).map_err(|e| render_err(&r.shot_id, e))?;
    }
    if let Some(csv) = trace_csv(r, 4) {
        stage.write(&format!("{rel}trace.csv"), &csv)?;
    }
    if let Some(svg) = plot_svg(r)? {
        stage.write(&format!("{rel}plot.svg"), &svg)?;
    }
    Ok(())
}
