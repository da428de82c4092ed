//! Linear x-y line charts as SVG (time histories: pressures, displacements, energies).

use plotters::prelude::*;

/// A chart failed to render.
#[derive(Debug, thiserror::Error)]
#[error("chart {title}: {problem}")]
pub struct LineChartError {
    pub title: String,
    pub problem: String,
}

/// The colours of successive curves.
pub const COLORS: [RGBColor; 6] = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];

/// A curve: label, points, colour index, dashed.
#[derive(Debug, Clone)]
pub struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: usize,
    pub dashed: bool,
}

/// One panel.
#[derive(Debug, Clone)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub lines: Vec<Line>,
}

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= 1e-300 {
        return (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0));
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Panels stacked vertically in one SVG document.
pub fn render(panels: &[Panel]) -> Result<String, LineChartError> {
    let mut svg = String::new();
    let height = 360 * panels.len().max(1) as u32;
    let fail = |t: &str, e: &dyn std::fmt::Display| LineChartError {
        title: t.to_string(),
        problem: e.to_string(),
    };
    {
        let root = SVGBackend::with_string(&mut svg, (800, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail("figure", &e))?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (panel, area) in panels.iter().zip(areas.iter()) {
            let all = || panel.lines.iter().flat_map(|l| l.points.iter());
            let x = range(all().map(|p| p.0));
            let y = range(all().map(|p| p.1));
            let mut chart = ChartBuilder::on(area)
                .caption(&panel.title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(x.0..x.1, y.0..y.1)
                .map_err(|e| fail(&panel.title, &e))?;
            chart
                .configure_mesh()
                .x_desc(panel.x_label.as_str())
                .y_desc(panel.y_label.as_str())
                .draw()
                .map_err(|e| fail(&panel.title, &e))?;
            for l in &panel.lines {
                let c = COLORS[l.color % COLORS.len()];
                let style = ShapeStyle::from(&c).stroke_width(2);
                let series = if l.dashed {
                    // dashes: every other run of 8 points
                    let pts: Vec<(f64, f64)> = l.points.clone();
                    chart.draw_series(
                        pts.chunks(8)
                            .step_by(2)
                            .map(|w| PathElement::new(w.to_vec(), style)),
                    )
                } else {
                    chart.draw_series(LineSeries::new(l.points.iter().copied(), style))
                };
                series
                    .map_err(|e| fail(&panel.title, &e))?
                    .label(l.label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|e| fail(&panel.title, &e))?;
        }
        root.present().map_err(|e| fail("figure", &e))?;
    }
    Ok(svg)
}

/// At most n points of a history, evenly decimated (an SVG of 10^5 segments helps no one).
pub fn decimate(x: &[f64], y: &[f64], n: usize) -> Vec<(f64, f64)> {
    let len = x.len().min(y.len());
    let stride = len.div_ceil(n.max(1)).max(1);
    let mut out: Vec<(f64, f64)> = (0..len).step_by(stride).map(|k| (x[k], y[k])).collect();
    if len > 0 && (len - 1) % stride != 0 {
        out.push((x[len - 1], y[len - 1]));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_labelled_panels_and_decimates() {
        let x: Vec<f64> = (0..1000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = x.iter().map(|t| t.sin()).collect();
        let pts = decimate(&x, &y, 100);
        assert!(pts.len() <= 101 && pts.len() >= 100);
        assert_eq!(*pts.last().unwrap(), (x[999], y[999]));
        let svg = render(&[Panel {
            title: "sine".into(),
            x_label: "t (s)".into(),
            y_label: "y".into(),
            lines: vec![
                Line {
                    label: "solid".into(),
                    points: pts.clone(),
                    color: 0,
                    dashed: false,
                },
                Line {
                    label: "dashed".into(),
                    points: pts,
                    color: 1,
                    dashed: true,
                },
            ],
        }])
        .unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("solid") && svg.contains("dashed"));
    }
}
