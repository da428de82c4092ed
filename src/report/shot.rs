//! The files of one reduced shot: the filtered record (`ID/filtered.h5`), the traces
//! (`ID/trace.csv`: time, applied, transmitted, the models), the plot (`ID/plot.svg`) and
//! the reduction itself (`ID/reduction.json`). Renders what [`crate::reduce`] computed.

use super::figure::{decimate, render, Axis, Band, Chart, Mark, Series, Style};
use crate::io::{OutputError, Staged};
use crate::reduce::ShotReduction;
use std::fmt::Write as _;

fn render_err(id: &str, e: impl Into<crate::error::Cause>) -> OutputError {
    OutputError::Render {
        path: id.into(),
        source: e.into(),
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

/// Milliseconds and MPa of a history, decimated to 2000 points (peaks kept).
fn ms_mpa(t_s: &[f64], y_pa: &[f64]) -> Vec<(f64, f64)> {
    let t: Vec<f64> = t_s.iter().map(|v| v * 1e3).collect();
    let y: Vec<f64> = y_pa.iter().map(|v| v / 1e6).collect();
    decimate(&t, &y, 2000)
}

/// The charts of a shot: applied and transmitted (Fig 5.13 a), then the measured
/// transmitted stress against the models with the plateau window and the peak marked
/// (Figs 5.20, 5.21, 5.26) for a foam shot; the rod's calibrated stress against P1 for a
/// direct shot (Fig 5.11).
pub fn charts(r: &ShotReduction) -> Vec<Chart> {
    let Some(t) = r.traces.as_ref() else {
        return Vec::new();
    };
    let id = &r.shot_id;
    let time = || Axis::linear("time from trigger (ms)");
    let stress = || Axis::linear("stress (MPa)");
    if r.kind == crate::record::ShotKind::Direct {
        let mut c = Chart::new(
            format!(
                "{id}: direct blast on the rod (Fig 5.11), window {:.1} us",
                r.filter_window_s * 1e6
            ),
            time(),
            stress(),
        );
        c.series.push(Series::new(
            "gauges, filtered x factor",
            ms_mpa(&t.t_s, &t.transmitted_pa),
            Style::nth(0),
        ));
        if !t.applied_pa.is_empty() {
            c.series.push(Series::new(
                "P1 (rod face)",
                ms_mpa(&t.t_s, &t.applied_pa),
                Style::nth(1),
            ));
        }
        let mut raw = Style::nth(5);
        raw.width = 0.8;
        c.series.push(Series::new(
            "gauges, unfiltered x factor",
            ms_mpa(&t.t_s, &t.raw_gauges_pa),
            raw,
        ));
        return vec![c];
    }
    let spec = r.specimen.as_ref();
    let title = format!(
        "{id}: {} L = {:.0} mm",
        spec.map_or("", |s| s.material.as_str()),
        spec.map_or(0.0, |s| s.length_m * 1e3)
    );
    let a = Chart::new(
        format!("{title}, applied and transmitted (Fig 5.13 a)"),
        time(),
        stress(),
    )
    .with(Series::new(
        "transmitted (rod)",
        ms_mpa(&t.t_s, &t.transmitted_pa),
        Style::nth(0),
    ))
    .with(Series::new(
        "applied (P1)",
        ms_mpa(&t.t_s, &t.applied_pa),
        Style::nth(1),
    ));
    let mut a = a;
    if let (Some(th), Some(k0)) = (&r.threat, t.applied_arrival) {
        // the threat's reflected pulse from the applied pressure's arrival, on the record's
        // samples over its positive phase
        let t0 = t.t_s.get(k0).copied().unwrap_or(0.0);
        let (ts, ps): (Vec<f64>, Vec<f64>) = t
            .t_s
            .iter()
            .skip(k0)
            .take_while(|&&x| x - t0 <= th.duration_s)
            .map(|&x| (x, th.at(x - t0)))
            .unzip();
        a.series.push(Series::new(
            format!("threat: {} (reflected)", th.description),
            ms_mpa(&ts, &ps),
            Style::nth(4),
        ));
    }
    let mut b = Chart::new(
        format!(
            "{title}: transmitted stress against the models ({})",
            r.transmitted.as_ref().map_or("", |x| x.regime.as_str())
        ),
        time(),
        stress(),
    )
    .with(Series::new(
        "transmitted (measured)",
        ms_mpa(&t.t_s, &t.transmitted_pa),
        Style::nth(0),
    ));
    if let Some(x) = &r.models.fv_pa {
        b.series.push(Series::new(
            "finite volumes",
            ms_mpa(&t.t_s, x),
            Style::nth(2),
        ));
    }
    if let Some(x) = &r.models.rppl_pa {
        b.series
            .push(Series::new("RPPL", ms_mpa(&t.t_s, x), Style::nth(3)));
    }
    if let Some(tr) = &r.transmitted {
        if let (Some(s), Some(d)) = (tr.plateau_start_s, tr.plateau_duration_s) {
            b.bands.push(Band {
                x0: s * 1e3,
                x1: (s + d) * 1e3,
                label: "plateau".into(),
                color: 2,
            });
        }
        b.marks.push(Mark {
            x: tr.peak_time_s * 1e3,
            y: tr.peak_pa / 1e6,
            label: format!("peak {:.3} MPa", tr.peak_pa / 1e6),
        });
    }
    vec![a, b]
}

/// The SVG plot of a shot ([`charts`]); None without traces.
pub fn plot_svg(r: &ShotReduction) -> Option<String> {
    let c = charts(r);
    (!c.is_empty()).then(|| render(&c))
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
        crate::record::write_record_packed(f, &p, crate::record::Packing::Derived)
            .map_err(|e| render_err(&r.shot_id, e))?;
    }
    if let Some(csv) = trace_csv(r, 4) {
        stage.write(&format!("{rel}trace.csv"), &csv)?;
    }
    if let Some(svg) = plot_svg(r) {
        stage.write(&format!("{rel}plot.svg"), &svg)?;
    }
    Ok(())
}
