//! The design charts of seed Ch. 6: the p_sigma-i_L chart with the threats (Fig 6.7), the
//! p-i diagram with the transmitted pulses (Fig 6.8), and both in the original
//! pressure-impulse coordinates (Fig 6.9).

use crate::physics::design::{iso_damage, iso_l_cr, Assessment, Pulse, Structure};
use crate::physics::rppl::Rppl;
use plotters::prelude::*;

/// A chart failed to render.
#[derive(Debug, thiserror::Error)]
#[error("chart {name}: {problem}")]
pub struct ChartError {
    pub name: String,
    pub problem: String,
}

fn err(name: &str, e: impl std::fmt::Display) -> ChartError {
    ChartError {
        name: name.into(),
        problem: e.to_string(),
    }
}

fn logspace(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| a * (b / a).powf(k as f64 / (n - 1) as f64))
}

const COLORS: [RGBColor; 6] = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];

/// A named curve: label, points, colour, dashed.
type Curve = (String, Vec<(f64, f64)>, RGBColor, bool);
/// Named points: label, points, colour.
type Points = (String, Vec<(f64, f64)>, RGBColor);

/// One log-log chart with curves and points.
struct Chart<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    x: (f64, f64),
    y: (f64, f64),
    curves: Vec<Curve>,
    points: Vec<Points>,
}

impl Chart<'_> {
    fn render(&self) -> Result<String, ChartError> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (800, 600)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| err(self.title, e))?;
            let mut chart = ChartBuilder::on(&root)
                .caption(self.title, ("sans-serif", 22))
                .margin(16)
                .x_label_area_size(50)
                .y_label_area_size(70)
                .build_cartesian_2d(
                    (self.x.0..self.x.1).log_scale(),
                    (self.y.0..self.y.1).log_scale(),
                )
                .map_err(|e| err(self.title, e))?;
            chart
                .configure_mesh()
                .x_desc(self.x_label)
                .y_desc(self.y_label)
                .label_style(("sans-serif", 14))
                .draw()
                .map_err(|e| err(self.title, e))?;
            for (name, pts, color, dashed) in &self.curves {
                let style = color.stroke_width(if *dashed { 1 } else { 2 });
                chart
                    .draw_series(LineSeries::new(pts.iter().copied(), style))
                    .map_err(|e| err(self.title, e))?
                    .label(name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
            for (name, pts, color) in &self.points {
                let c = *color;
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 5, c.filled())))
                    .map_err(|e| err(self.title, e))?
                    .label(name.as_str())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .draw()
                .map_err(|e| err(self.title, e))?;
            root.present().map_err(|e| err(self.title, e))?;
        }
        Ok(svg)
    }
}

/// The three charts as (file name, SVG text).
pub fn design_charts(
    foam: &Rppl,
    structure: &Structure,
    blasts: &[(f64, f64)],
    rows: &[Assessment],
    required: f64,
) -> Result<Vec<(String, String)>, ChartError> {
    let mut lengths = vec![0.05, 0.1, 0.2, 0.5, 1.0];
    if required > 0.0 {
        lengths.push(required);
    }
    let iso = |l: f64| -> Vec<(f64, f64)> {
        logspace(1.0005, 100.0, 300)
            .filter_map(|ps| iso_l_cr(l, ps).map(|il| (il, ps)))
            .collect()
    };
    let il_max = rows
        .iter()
        .map(|r| r.i_l_m)
        .fold(0.0, f64::max)
        .max(required * 2.0)
        .max(0.1);
    let mut curves: Vec<_> = lengths
        .iter()
        .enumerate()
        .map(|(k, &l)| {
            let last = k + 1 == lengths.len() && required > 0.0;
            (
                if last {
                    format!("L_cr = {l:.3} m (required)")
                } else {
                    format!("L_cr = {l} m")
                },
                iso(l),
                COLORS[k % COLORS.len()],
                !last,
            )
        })
        .collect();
    curves.retain(|c| !c.1.is_empty());
    let threats: Vec<(f64, f64)> = rows.iter().map(|r| (r.i_l_m, r.p_sigma)).collect();
    let fig7 = Chart {
        title: "p_sigma - i_L chart: foam length needed (Fig 6.7)",
        x_label: "i_L = i0 / sqrt(rho eps_D sigma0)  (m)",
        y_label: "p_sigma = P0 / sigma0",
        x: (il_max / 30.0, il_max * 10.0),
        y: (1.0, 100.0),
        curves,
        points: vec![("threats".into(), threats, BLACK)],
    };
    let rect: Vec<(f64, f64)> = logspace(0.02, 200.0, 300)
        .map(|t| iso_damage(Pulse::Rectangular, t))
        .map(|q| (q.i, q.p))
        .collect();
    let pulses: Vec<(f64, f64)> = rows.iter().map(|r| (r.i, r.p)).collect();
    let fig8 = Chart {
        title: "p-i diagram: transmitted rectangular pulses (Fig 6.8)",
        x_label: "i = i0 / (y_c sqrt(m k))",
        y_label: "p = sigma / (y_c k)",
        x: (0.1, 100.0),
        y: (0.1, 100.0),
        curves: vec![(
            "iso-damage, rectangular pulse (y_max = y_c)".into(),
            rect.clone(),
            BLUE,
            false,
        )],
        points: vec![("transmitted pulses".into(), pulses, RED)],
    };
    // original coordinates, in MPa and kPa.s
    let ps_scale = foam.sigma0 / 1e6;
    let il_scale = (foam.rho * foam.eps_d * foam.sigma0).sqrt() / 1e3;
    let p_scale = structure.yc * structure.k / 1e6;
    let i_scale = structure.yc * (structure.m * structure.k).sqrt() / 1e3;
    let to_orig = |pts: &[(f64, f64)], is: f64, ps: f64| {
        pts.iter()
            .map(|&(i, p)| (i * is, p * ps))
            .collect::<Vec<_>>()
    };
    let tri: Vec<(f64, f64)> = logspace(0.02, 200.0, 300)
        .map(|t| iso_damage(Pulse::Triangular, t))
        .map(|q| (q.i, q.p))
        .collect();
    let mut combined = vec![
        (
            "p-i transmitted (rectangular)".to_string(),
            to_orig(&rect, i_scale, p_scale),
            BLUE,
            false,
        ),
        (
            "p-i applied blast (triangular)".to_string(),
            to_orig(&tri, i_scale, p_scale),
            GREEN,
            false,
        ),
    ];
    if required > 0.0 {
        combined.push((
            format!("foam L = {required:.3} m"),
            to_orig(&iso(required), il_scale, ps_scale),
            RED,
            false,
        ));
    }
    let allow = structure.sigma_as.unwrap_or(foam.sigma0) / 1e6;
    let threat_pts: Vec<(f64, f64)> = blasts.iter().map(|&(p, i)| (i / 1e3, p / 1e6)).collect();
    let imin = threat_pts
        .iter()
        .map(|p| p.0)
        .fold(f64::INFINITY, f64::min)
        .min(i_scale);
    let imax = threat_pts
        .iter()
        .map(|p| p.0)
        .fold(0.0, f64::max)
        .max(i_scale);
    let (xmin, xmax) = (imin / 5.0, imax * 20.0);
    combined.push((
        "allowable stress".into(),
        vec![(xmin, allow), (xmax, allow)],
        BLACK,
        true,
    ));
    let pmax = threat_pts.iter().map(|p| p.1).fold(allow, f64::max);
    let fig9 = Chart {
        title: "Pressure-impulse: with and without the foam (Fig 6.9)",
        x_label: "impulse (kPa.s)",
        y_label: "peak pressure (MPa)",
        x: (xmin, xmax),
        y: (allow.min(p_scale) / 4.0, pmax * 20.0),
        curves: combined,
        points: vec![("threats".into(), threat_pts, BLACK)],
    };
    Ok(vec![
        ("p_sigma_i_l.svg".into(), fig7.render()?),
        ("p_i_transmitted.svg".into(), fig8.render()?),
        ("p_i_combined.svg".into(), fig9.render()?),
    ])
}
