//! The design charts of seed Ch. 6: the p_sigma-i_L chart with the threats (Fig 6.7), the
//! p-i diagram with the transmitted pulses (Fig 6.8), and both in the original
//! pressure-impulse coordinates (Fig 6.9).

use super::figure::{render, Axis, Chart as Figure, Series, Style};
use crate::physics::design::{iso_damage, iso_l_cr, Assessment, Pulse, Structure};
use crate::physics::rppl::Rppl;

fn logspace(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| a * (b / a).powf(k as f64 / (n - 1) as f64))
}

/// A named curve: label, points, style index, dashed.
type Curve = (String, Vec<(f64, f64)>, usize, bool);
/// Named points: label, points, style index.
type Points = (String, Vec<(f64, f64)>, usize);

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
    fn render(&self) -> String {
        let mut f = Figure::new(
            self.title,
            Axis::log(self.x_label).with_range(self.x.0, self.x.1),
            Axis::log(self.y_label).with_range(self.y.0, self.y.1),
        );
        for (name, pts, k, dashed) in &self.curves {
            let mut st = Style::nth(*k);
            st.dash = if *dashed { 1 + k % 4 } else { 0 };
            st.width = 2.0;
            f.series.push(Series::new(name.clone(), pts.clone(), st));
        }
        for (name, pts, k) in &self.points {
            f.series
                .push(Series::new(name.clone(), pts.clone(), Style::points(*k)));
        }
        render(&[f])
    }
}

/// The three charts as (file name, SVG text).
pub fn design_charts(
    foam: &Rppl,
    structure: &Structure,
    blasts: &[(f64, f64)],
    rows: &[Assessment],
    required: f64,
) -> Vec<(String, String)> {
    let rect: Vec<(f64, f64)> = logspace(0.02, 200.0, 300)
        .map(|t| iso_damage(Pulse::Rectangular, t))
        .map(|q| (q.i, q.p))
        .collect();
    let fig7 = fig_6_7(rows, required);
    let fig8 = fig_6_8(rows, &rect);
    let fig9 = fig_6_9(foam, structure, blasts, required, &rect);
    vec![
        ("p_sigma_i_l.svg".into(), fig7.render()),
        ("p_i_transmitted.svg".into(), fig8.render()),
        ("p_i_combined.svg".into(), fig9.render()),
    ]
}

/// The iso-L_cr curve of foam length `l` on the p_sigma-i_L chart (Eq 6.9): (i_L, p_sigma),
/// p_sigma from just above 1 to 100.
fn iso_curve(l: f64) -> Vec<(f64, f64)> {
    logspace(1.0005, 100.0, 300)
        .filter_map(|ps| iso_l_cr(l, ps).map(|il| (il, ps)))
        .collect()
}

/// Fig 6.7: the p_sigma-i_L chart, the iso-L_cr curves (the required length's among them)
/// and the threats.
fn fig_6_7(rows: &[Assessment], required: f64) -> Chart<'static> {
    let mut lengths = vec![0.05, 0.1, 0.2, 0.5, 1.0];
    if required > 0.0 {
        lengths.push(required);
    }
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
                iso_curve(l),
                k,
                !last,
            )
        })
        .collect();
    curves.retain(|c| !c.1.is_empty());
    let threats: Vec<(f64, f64)> = rows.iter().map(|r| (r.i_l_m, r.p_sigma)).collect();
    Chart {
        title: "p_sigma - i_L chart: foam length needed (Fig 6.7)",
        x_label: "i_L = i0 / sqrt(rho eps_D sigma0)  (m)",
        y_label: "p_sigma = P0 / sigma0 (-)",
        x: (il_max / 30.0, il_max * 10.0),
        y: (1.0, 100.0),
        curves,
        points: vec![("threats".into(), threats, 6)],
    }
}

/// Fig 6.8: the p-i diagram, the rectangular pulse's iso-damage curve `rect` and the
/// transmitted pulses.
fn fig_6_8(rows: &[Assessment], rect: &[(f64, f64)]) -> Chart<'static> {
    let pulses: Vec<(f64, f64)> = rows.iter().map(|r| (r.i, r.p)).collect();
    Chart {
        title: "p-i diagram: transmitted rectangular pulses (Fig 6.8)",
        x_label: "i = i0 / (y_c sqrt(m k)) (-)",
        y_label: "p = sigma / (y_c k) (-)",
        x: (0.1, 100.0),
        y: (0.1, 100.0),
        curves: vec![(
            "iso-damage, rectangular pulse (y_max = y_c)".into(),
            rect.to_vec(),
            0,
            false,
        )],
        points: vec![("transmitted pulses".into(), pulses, 1)],
    }
}

/// Fig 6.9: both in the original pressure-impulse coordinates (MPa, kPa.s): the structure's
/// iso-damage curves with and without the foam, the foam of the required length, the
/// allowable stress and the threats.
fn fig_6_9(
    foam: &Rppl,
    structure: &Structure,
    blasts: &[(f64, f64)],
    required: f64,
    rect: &[(f64, f64)],
) -> Chart<'static> {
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
            to_orig(rect, i_scale, p_scale),
            0,
            false,
        ),
        (
            "p-i applied blast (triangular)".to_string(),
            to_orig(&tri, i_scale, p_scale),
            2,
            false,
        ),
    ];
    if required > 0.0 {
        combined.push((
            format!("foam L = {required:.3} m"),
            to_orig(&iso_curve(required), il_scale, ps_scale),
            1,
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
        6,
        true,
    ));
    let pmax = threat_pts.iter().map(|p| p.1).fold(allow, f64::max);
    Chart {
        title: "Pressure-impulse: with and without the foam (Fig 6.9)",
        x_label: "impulse (kPa.s)",
        y_label: "peak pressure (MPa)",
        x: (xmin, xmax),
        y: (allow.min(p_scale) / 4.0, pmax * 20.0),
        curves: combined,
        points: vec![("threats".into(), threat_pts, 6)],
    }
}
