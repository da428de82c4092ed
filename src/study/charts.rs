//! A study's charts (SVG): each threat's required length against its impulse, with the band
//! of the foam's scatter; and with a substrate, the p-i diagram (Fig 6.8) with each threat's
//! transmitted rectangular pulse and the band of its amplitude.

use super::Answer;
use crate::physics::design::{iso_damage, Pulse};
use crate::report::figure::{render, Axis, Chart, Series, Style};

/// Points sorted by x.
fn sorted(mut p: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    p.retain(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0);
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    p
}

/// The charts as (file name, SVG text).
pub fn charts(a: &Answer) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut c = Chart::new(
        "The length each threat needs (L_cr) and its 95% band",
        Axis::log("reflected impulse (kPa s)"),
        Axis::log("L_cr (mm)"),
    );
    for (k, f) in a.foams.iter().enumerate() {
        let pts = |pick: &dyn Fn(&super::Figure) -> Option<f64>| {
            sorted(
                f.threats
                    .iter()
                    .zip(&a.threats)
                    .filter_map(|(t, c)| Some((c.impulse_pa_s / 1e3, pick(&t.l_cr_m)? * 1e3)))
                    .collect(),
            )
        };
        c.series.push(Series::new(
            f.material.clone(),
            pts(&|x| x.nominal),
            Style::points(k),
        ));
        for (end, name) in [(0, "2.5%"), (1, "97.5%")] {
            let p = pts(&|x| x.spread.as_ref().map(|b| b.band[end]));
            if !p.is_empty() {
                let mut st = Style::nth(k);
                st.dash = 1;
                st.width = 1.0;
                c.series
                    .push(Series::new(format!("{} {name}", f.material), p, st));
            }
        }
    }
    out.push(("required_length.svg".to_string(), render(&[c])));
    if let Some(st) = &a.substrate {
        let rect: Vec<(f64, f64)> = (0..300)
            .map(|k| 1e-3 * (1e6f64).powf(k as f64 / 299.0))
            .map(|t| iso_damage(Pulse::Rectangular, t))
            .map(|q| (q.i, q.p))
            .collect();
        // the axes hold every pulse (a cement foam's p is a few hundredths on a wall
        // panel) and the iso-damage curve's knee
        let (mut i_lo, mut i_hi, mut p_lo, mut p_hi) = (0.3f64, 30.0f64, 0.3f64, 30.0f64);
        for f in &a.foams {
            for s in [f.sigma0_pa.nominal]
                .into_iter()
                .chain(f.sigma0_pa.spread.iter().flat_map(|b| b.band.map(Some)))
                .flatten()
            {
                p_lo = p_lo.min(st.p(s));
                p_hi = p_hi.max(st.p(s));
            }
        }
        for c in &a.threats {
            i_lo = i_lo.min(st.i(c.impulse_pa_s));
            i_hi = i_hi.max(st.i(c.impulse_pa_s));
        }
        let mut c = Chart::new(
            "p-i diagram: the transmitted rectangular pulses and their 95% band (Fig 6.8)",
            Axis::log("i = i0 / (y_c sqrt(m k)) (-)").with_range(i_lo / 3.0, i_hi * 3.0),
            Axis::log("p = sigma0 / (y_c k) (-)").with_range(p_lo / 3.0, p_hi * 3.0),
        );
        let mut iso = Style::nth(0);
        iso.width = 2.0;
        c.series.push(Series::new(
            "iso-damage, rectangular pulse (y_max = y_c)",
            rect,
            iso,
        ));
        for (k, f) in a.foams.iter().enumerate() {
            // p of every threat is the foam's sigma0 over y_c k; i is the threat's own
            let pulses = |s: Option<f64>| -> Vec<(f64, f64)> {
                s.map_or(Vec::new(), |s| {
                    sorted(
                        a.threats
                            .iter()
                            .map(|c| (st.i(c.impulse_pa_s), st.p(s)))
                            .collect(),
                    )
                })
            };
            let sigma = Some(&f.sigma0_pa);
            c.series.push(Series::new(
                format!("{} (nominal)", f.material),
                pulses(sigma.and_then(|s| s.nominal)),
                Style::points(k + 1),
            ));
            for end in [0, 1] {
                let p = pulses(sigma.and_then(|s| s.spread.as_ref().map(|b| b.band[end])));
                if !p.is_empty() {
                    let mut s = Style::nth(k + 1);
                    s.dash = 1;
                    s.width = 1.0;
                    c.series.push(Series::new(
                        format!("{} 95% band of sigma0", f.material),
                        p,
                        s,
                    ));
                }
            }
        }
        out.push(("p_i.svg".to_string(), render(&[c])));
    }
    out
}
