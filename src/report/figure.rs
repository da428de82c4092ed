//! Figures a lab would publish, as SVG written here (no plotting library): every chart of
//! blastlab (a shot's histories, the campaign's length series, `fsi --plot`, `design --svg`)
//! is drawn by this one module.
//!
//! What every figure keeps to:
//! - axes carry a label with its unit (MPa, ms, mm, kPa.s, ...): the caller scales the data
//!   into the unit it names;
//! - tick labels at 1-2-5 steps with as many decimals as the step needs (never `-0.0` nor
//!   `500000.0`); log axes at decades;
//! - the legend stands below the plot area, outside the data, each swatch drawn as its line
//!   (dashed as the curve is);
//! - the Okabe-Ito palette (safe for colour-blind readers) with a dash pattern per series,
//!   so curves stay apart in grey; the first series (the measurement) is drawn widest and
//!   first, models on top of it thinner, so curves lying on each other both stay visible;
//! - heat maps (x-t fields) with a colour bar and its label.
//!
//! The SVG marks what a test checks: `class="plot-area"`, `class="series"` with
//! `data-label`, `class="legend-box"`, `class="legend-entry"` with `data-label`,
//! `class="axis-label"`.

use std::fmt::Write as _;

/// The Okabe-Ito colours in the order used (yellow, hard to read on white, last).
pub const PALETTE: [&str; 8] = [
    "#0072B2", "#D55E00", "#009E73", "#E69F00", "#CC79A7", "#56B4E9", "#000000", "#F0E442",
];
/// A dash pattern per style index ("" = solid).
pub const DASHES: [&str; 6] = ["", "7 4", "2 3", "10 3 2 3", "4 2", "1 2"];

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    /// Index into [`PALETTE`].
    pub color: usize,
    /// Index into [`DASHES`].
    pub dash: usize,
    pub width: f64,
    /// Draw a marker at each point instead of a line.
    pub markers: bool,
}

impl Style {
    /// The k-th style: colour k, dash k (solid for the first), the first one widest.
    pub fn nth(k: usize) -> Style {
        Style {
            color: k % PALETTE.len(),
            dash: k % DASHES.len(),
            width: if k == 0 { 2.4 } else { 1.6 },
            markers: false,
        }
    }
    pub fn points(k: usize) -> Style {
        Style {
            markers: true,
            ..Style::nth(k)
        }
    }
}

/// A named curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
}

impl Series {
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Series {
        Series {
            label: label.into(),
            points,
            style,
        }
    }
}

/// An axis: its label (with the unit), linear or decades.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub label: String,
    pub log: bool,
    /// Fixed range; None: the data's, widened to whole ticks.
    pub range: Option<(f64, f64)>,
}

impl Axis {
    pub fn linear(label: impl Into<String>) -> Axis {
        Axis {
            label: label.into(),
            log: false,
            range: None,
        }
    }
    pub fn log(label: impl Into<String>) -> Axis {
        Axis {
            label: label.into(),
            log: true,
            range: None,
        }
    }
    pub fn with_range(mut self, lo: f64, hi: f64) -> Axis {
        self.range = Some((lo, hi));
        self
    }
}

/// A shaded span of x (a plateau window) with its name.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    pub x0: f64,
    pub x1: f64,
    pub label: String,
    /// Index into [`PALETTE`] of its tint.
    pub color: usize,
}

/// A marked point (a peak) with its name.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    pub x: f64,
    pub y: f64,
    pub label: String,
}

/// One chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
    pub bands: Vec<Band>,
    pub marks: Vec<Mark>,
}

impl Chart {
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Chart {
        Chart {
            title: title.into(),
            x,
            y,
            series: Vec::new(),
            bands: Vec::new(),
            marks: Vec::new(),
        }
    }
    pub fn with(mut self, s: Series) -> Chart {
        self.series.push(s);
        self
    }
}

/// A field over (x, y) drawn in colour, with a colour bar.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    /// Label of the colour bar, with its unit.
    pub z_label: String,
    /// Cell centres along x and y.
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    /// `z[iy][ix]`.
    pub z: Vec<Vec<f64>>,
    /// Segments drawn over the map (data coordinates, `((x0, y0), (x1, y1))`), dashed: where
    /// the specimen was apart (issue 29).
    pub marks: Vec<((f64, f64), (f64, f64))>,
}

const WIDTH: f64 = 860.0;
const PLOT_H: f64 = 300.0;
const LEFT: f64 = 78.0;
const RIGHT: f64 = 24.0;
const TOP: f64 = 36.0;
const BELOW_PLOT: f64 = 50.0;
const CHAR_W: f64 = 6.6;
const ROW_H: f64 = 20.0;

/// FNV-1a of a text (ids that stay the same from run to run).
fn fnv(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Escape text for SVG/HTML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A 1-2-5 step for about `n` intervals over `span`.
fn nice_step(span: f64, n: f64) -> f64 {
    let raw = span / n;
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let k = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    k * p
}

/// A tick label for `v` on a grid of `step`: as many decimals as the step needs, no "-0".
pub fn tick_label(v: f64, step: f64) -> String {
    let decimals = (-(step.abs().log10().floor())).max(0.0) as usize;
    let s = format!("{:.*}", decimals.min(12), v);
    let zero = s
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.');
    if zero {
        "0".to_string()
    } else {
        s
    }
}

/// The axis range and ticks (values, labels) for data in `[lo, hi]`.
fn ticks(axis: &Axis, lo: f64, hi: f64) -> ((f64, f64), Vec<(f64, String)>) {
    let (mut lo, mut hi) = axis.range.unwrap_or((lo, hi));
    if axis.log {
        lo = lo.max(1e-300);
        hi = hi.max(lo * 10.0);
        let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        let (a, b) = if axis.range.is_some() {
            (lo.log10().ceil() as i32, hi.log10().floor() as i32)
        } else {
            (a, b)
        };
        let t = (a..=b)
            .map(|e| {
                let v = 10f64.powi(e);
                (v, tick_label(v, v))
            })
            .collect();
        let range = if axis.range.is_some() {
            (lo, hi)
        } else {
            (10f64.powi(a), 10f64.powi(b))
        };
        return (range, t);
    }
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        lo -= d;
        hi += d;
    }
    let step = nice_step(hi - lo, 6.0);
    if axis.range.is_none() {
        lo = (lo / step).floor() * step;
        hi = (hi / step).ceil() * step;
    }
    let first = (lo / step).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let t = (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            (v, tick_label(v, step))
        })
        .collect();
    ((lo, hi), t)
}

struct Frame {
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    xr: (f64, f64),
    yr: (f64, f64),
    xlog: bool,
    ylog: bool,
}

impl Frame {
    fn px(&self, x: f64) -> f64 {
        let (a, b, v) = if self.xlog {
            (self.xr.0.log10(), self.xr.1.log10(), x.max(1e-300).log10())
        } else {
            (self.xr.0, self.xr.1, x)
        };
        self.x0 + (v - a) / (b - a) * self.w
    }
    fn py(&self, y: f64) -> f64 {
        let (a, b, v) = if self.ylog {
            (self.yr.0.log10(), self.yr.1.log10(), y.max(1e-300).log10())
        } else {
            (self.yr.0, self.yr.1, y)
        };
        self.y0 + self.h - (v - a) / (b - a) * self.h
    }
}

fn data_range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        (0.0, 1.0)
    } else {
        (lo, hi)
    }
}

/// Legend rows: entries laid left to right, wrapping at the plot's width.
fn legend_rows(labels: &[String], width: f64) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
    let mut used = 0.0;
    for (k, l) in labels.iter().enumerate() {
        let w = 40.0 + CHAR_W * l.chars().count() as f64 + 18.0;
        if used + w > width && !rows.last().is_some_and(|r| r.is_empty()) {
            rows.push(Vec::new());
            used = 0.0;
        }
        rows.last_mut().expect("a row").push(k);
        used += w;
    }
    rows
}

fn dash_attr(style: &Style) -> String {
    let d = DASHES[style.dash % DASHES.len()];
    if d.is_empty() {
        String::new()
    } else {
        format!(" stroke-dasharray=\"{d}\"")
    }
}

/// A tick: its value and label.
type Tick = (f64, String);

/// Ticks (with grid lines when `grid`), their labels and the axis labels of a frame.
fn axes_into(
    svg: &mut String,
    f: &Frame,
    (xt, yt): (&[Tick], &[Tick]),
    (xl, yl): (&str, &str),
    grid: bool,
) {
    for (v, l) in xt {
        let x = f.px(*v);
        if grid {
            let _ = write!(
                svg,
                "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#ddd\"/>",
                f.y0,
                f.y0 + f.h
            );
        }
        let _ = writeln!(
            svg,
            "<text x=\"{x:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">{}</text>",
            f.y0 + f.h + 16.0,
            esc(l)
        );
    }
    for (v, l) in yt {
        let y = f.py(*v);
        if grid {
            let _ = write!(
                svg,
                "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"#ddd\"/>",
                f.x0,
                f.x0 + f.w
            );
        }
        let _ = writeln!(
            svg,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"end\">{}</text>",
            f.x0 - 6.0,
            y + 4.0,
            esc(l)
        );
    }
    let _ = writeln!(
        svg,
        "<text class=\"axis-label\" data-axis=\"x\" x=\"{:.1}\" y=\"{:.1}\" font-size=\"13\" text-anchor=\"middle\">{}</text>",
        f.x0 + 0.5 * f.w,
        f.y0 + f.h + 36.0,
        esc(xl)
    );
    let (ly, lx) = (f.y0 + 0.5 * f.h, 18.0);
    let _ = writeln!(
        svg,
        "<text class=\"axis-label\" data-axis=\"y\" x=\"{lx:.1}\" y=\"{ly:.1}\" font-size=\"13\" text-anchor=\"middle\" transform=\"rotate(-90 {lx:.1} {ly:.1})\">{}</text>",
        esc(yl)
    );
}

/// Draw one chart at vertical offset `top`; returns its height.
fn chart_into(svg: &mut String, c: &Chart, top: f64) -> f64 {
    let (f, xt, yt) = frame_of(c, top);
    let _ = writeln!(
        svg,
        "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"15\" font-weight=\"bold\">{}</text>",
        LEFT,
        top + 22.0,
        esc(&c.title)
    );
    // the plot area, grid and ticks
    let _ = writeln!(
        svg,
        "<rect class=\"plot-area\" x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"white\" stroke=\"#444\"/>",
        f.x0, f.y0, f.w, f.h
    );
    axes_into(svg, &f, (&xt, &yt), (&c.x.label, &c.y.label), true);
    // clip the data to the plot area
    // an id unique within a page that inlines several figures, the same on every run
    let clip = format!("clip-{:016x}-{}", fnv(&c.title), top as i64);
    let _ = writeln!(
        svg,
        "<clipPath id=\"{clip}\"><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\"/></clipPath>",
        f.x0, f.y0, f.w, f.h
    );
    let _ = writeln!(svg, "<g clip-path=\"url(#{clip})\">");
    data_into(svg, c, &f);
    let _ = writeln!(svg, "</g>");
    legend_into(svg, c, &f)
}

/// The chart's plot area at `top`: its data ranges and their ticks.
fn frame_of(c: &Chart, top: f64) -> (Frame, Vec<Tick>, Vec<Tick>) {
    let xs = data_range(
        c.series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .chain(c.bands.iter().flat_map(|b| [b.x0, b.x1])),
        c.x.log,
    );
    let ys = data_range(
        c.series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .chain(c.marks.iter().map(|m| m.y)),
        c.y.log,
    );
    let (xr, xt) = ticks(&c.x, xs.0, xs.1);
    let (yr, yt) = ticks(&c.y, ys.0, ys.1);
    let f = Frame {
        x0: LEFT,
        y0: top + TOP,
        w: WIDTH - LEFT - RIGHT,
        h: PLOT_H,
        xr,
        yr,
        xlog: c.x.log,
        ylog: c.y.log,
    };
    (f, xt, yt)
}

/// The bands, the series (lines or markers) and the marks, in the plot area's coordinates.
fn data_into(svg: &mut String, c: &Chart, f: &Frame) {
    for b in &c.bands {
        let (a, z) = (f.px(b.x0), f.px(b.x1));
        let _ = writeln!(
            svg,
            "<rect class=\"band\" data-label=\"{}\" x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{}\" fill-opacity=\"0.12\"/>",
            esc(&b.label),
            a.min(z),
            f.y0,
            (z - a).abs(),
            f.h,
            PALETTE[b.color % PALETTE.len()]
        );
    }
    for s in &c.series {
        let color = PALETTE[s.style.color % PALETTE.len()];
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .map(|p| (f.px(p.0), f.py(p.1)))
            .collect();
        if s.style.markers {
            let _ = write!(
                svg,
                "<g class=\"series\" data-label=\"{}\" fill=\"{color}\">",
                esc(&s.label)
            );
            for (x, y) in &pts {
                let _ = write!(svg, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"4\"/>");
            }
            let _ = writeln!(svg, "</g>");
        } else {
            let mut p = String::new();
            for (x, y) in &pts {
                let _ = write!(p, "{x:.1},{y:.1} ");
            }
            let _ = writeln!(
                svg,
                "<polyline class=\"series\" data-label=\"{}\" points=\"{}\" fill=\"none\" stroke=\"{color}\" stroke-width=\"{}\"{} stroke-linejoin=\"round\"/>",
                esc(&s.label),
                p.trim_end(),
                s.style.width,
                dash_attr(&s.style)
            );
        }
    }
    for m in &c.marks {
        let (x, y) = (f.px(m.x), f.py(m.y));
        let _ = writeln!(
            svg,
            "<g class=\"mark\" data-label=\"{}\"><path d=\"M{:.1},{:.1} l5,-9 l-10,0 z\" fill=\"#000\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">{}</text></g>",
            esc(&m.label),
            x,
            y - 3.0,
            x,
            y - 15.0,
            esc(&m.label)
        );
    }
}

/// The legend below the plot area, a row per line of entries; returns the chart's height.
fn legend_into(svg: &mut String, c: &Chart, f: &Frame) -> f64 {
    let mut labels: Vec<String> = c.series.iter().map(|s| s.label.clone()).collect();
    labels.extend(c.bands.iter().map(|b| b.label.clone()));
    if labels.is_empty() {
        return TOP + PLOT_H + BELOW_PLOT;
    }
    let rows = legend_rows(&labels, f.w);
    let ly0 = f.y0 + f.h + BELOW_PLOT - 4.0;
    let lh = rows.len() as f64 * ROW_H + 8.0;
    let _ = writeln!(
        svg,
        "<rect class=\"legend-box\" x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"#fafafa\" stroke=\"#bbb\"/>",
        f.x0, ly0, f.w, lh
    );
    for (r, row) in rows.iter().enumerate() {
        let mut x = f.x0 + 10.0;
        let y = ly0 + 4.0 + ROW_H * (r as f64 + 0.5);
        for &k in row {
            let l = &labels[k];
            let _ = write!(svg, "<g class=\"legend-entry\" data-label=\"{}\">", esc(l));
            if let Some(s) = c.series.get(k) {
                let color = PALETTE[s.style.color % PALETTE.len()];
                if s.style.markers {
                    let _ = write!(
                        svg,
                        "<circle cx=\"{:.1}\" cy=\"{y:.1}\" r=\"4\" fill=\"{color}\"/>",
                        x + 15.0
                    );
                } else {
                    let _ = write!(
                        svg,
                        "<line x1=\"{x:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"{color}\" stroke-width=\"{}\"{}/>",
                        x + 30.0,
                        s.style.width,
                        dash_attr(&s.style)
                    );
                }
            } else {
                let color = c
                    .bands
                    .get(k - c.series.len())
                    .map_or(PALETTE[2], |b| PALETTE[b.color % PALETTE.len()]);
                let _ = write!(
                    svg,
                    "<rect x=\"{x:.1}\" y=\"{:.1}\" width=\"30\" height=\"10\" fill=\"{color}\" fill-opacity=\"0.25\"/>",
                    y - 5.0
                );
            }
            let _ = write!(
                svg,
                "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\">{}</text></g>",
                x + 36.0,
                y + 4.0,
                esc(l)
            );
            x += 40.0 + CHAR_W * l.chars().count() as f64 + 18.0;
        }
        let _ = writeln!(svg);
    }
    TOP + PLOT_H + BELOW_PLOT + lh + 8.0
}

fn svg_open(h: f64) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {WIDTH:.0} {h:.0}\" font-family=\"DejaVu Sans, Verdana, sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    )
}

/// The charts stacked into one SVG.
pub fn render(charts: &[Chart]) -> String {
    let mut body = String::new();
    let mut top = 0.0;
    for c in charts {
        top += chart_into(&mut body, c, top);
    }
    let mut svg = svg_open(top + 8.0);
    svg += &body;
    svg += "</svg>\n";
    svg
}

/// A perceptually ordered colour map (dark blue, teal, yellow: viridis-like), t in [0, 1].
pub fn colormap(t: f64) -> (u8, u8, u8) {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let k = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A heat map with its colour bar.
pub fn render_heat(h: &HeatMap) -> String {
    let bar_w = 90.0;
    let f = Frame {
        x0: LEFT,
        y0: TOP,
        w: WIDTH - LEFT - RIGHT - bar_w,
        h: PLOT_H,
        xr: ticks(&h.x, first(&h.xs), last(&h.xs)).0,
        yr: ticks(&h.y, first(&h.ys), last(&h.ys)).0,
        xlog: false,
        ylog: false,
    };
    let (_, xt) = ticks(&h.x, f.xr.0, f.xr.1);
    let (_, yt) = ticks(&h.y, f.yr.0, f.yr.1);
    let zs = data_range(h.z.iter().flatten().copied(), false);
    let (zr, zt) = ticks(&Axis::linear(""), zs.0, zs.1);
    let height = TOP + PLOT_H + BELOW_PLOT + 10.0;
    let mut svg = svg_open(height);
    let _ = writeln!(
        svg,
        "<text x=\"{LEFT:.1}\" y=\"22\" font-size=\"15\" font-weight=\"bold\">{}</text>",
        esc(&h.title)
    );
    heat_cells_into(&mut svg, h, &f, zr);
    heat_marks_into(&mut svg, h, &f);
    let _ = writeln!(
        svg,
        "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#444\"/>",
        f.x0, f.y0, f.w, f.h
    );
    axes_into(&mut svg, &f, (&xt, &yt), (&h.x.label, &h.y.label), false);
    colour_bar_into(&mut svg, &f, zr, &zt, &h.z_label);
    svg += "</svg>\n";
    svg
}

/// The edges of cells centred on `c`: each spans half-way to its neighbours.
fn cell_edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    let mut e = Vec::with_capacity(n + 1);
    for i in 0..=n {
        let v = if n == 1 {
            c[0] + if i == 0 { -0.5 } else { 0.5 }
        } else if i == 0 {
            c[0] - 0.5 * (c[1] - c[0])
        } else if i == n {
            c[n - 1] + 0.5 * (c[n - 1] - c[n - 2])
        } else {
            0.5 * (c[i - 1] + c[i])
        };
        e.push(v);
    }
    e
}

/// The map's cells, colours quantised to LEVELS steps over the z range `zr`.
fn heat_cells_into(svg: &mut String, h: &HeatMap, f: &Frame, zr: (f64, f64)) {
    let (ex, ey) = (cell_edges(&h.xs), cell_edges(&h.ys));
    let _ = writeln!(
        svg,
        "<g class=\"plot-area heat\" shape-rendering=\"crispEdges\">"
    );
    // colours quantised to LEVELS steps, and runs of one colour along a row drawn as one
    // rectangle (a page inlines several maps: they must stay small)
    const LEVELS: f64 = 48.0;
    let level = |v: f64| {
        ((v - zr.0) / (zr.1 - zr.0) * LEVELS)
            .floor()
            .clamp(0.0, LEVELS - 1.0)
    };
    // rows beyond the times, or cells beyond the positions, have no place: not drawn
    for (iy, row) in h.z.iter().enumerate().take(h.ys.len()) {
        let row = &row[..row.len().min(h.xs.len())];
        let mut ix = 0;
        while ix < row.len() {
            let q = level(row[ix]);
            let mut end = ix + 1;
            while end < row.len() && level(row[end]) == q {
                end += 1;
            }
            let (r, g, b) = colormap((q + 0.5) / LEVELS);
            let (x0, x1) = (f.px(ex[ix]), f.px(ex[end]));
            let (y0, y1) = (f.py(ey[iy + 1]), f.py(ey[iy]));
            let _ = write!(
                svg,
                "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"rgb({r},{g},{b})\"/>",
                x0.min(x1),
                y0.min(y1),
                (x1 - x0).abs() + 0.3,
                (y1 - y0).abs() + 0.3
            );
            ix = end;
        }
        svg.push('\n');
    }
    let _ = writeln!(svg, "</g>");
}

/// The marks (gaps in the bar), clipped to the frame: a white dash over a black one, seen
/// on any colour.
fn heat_marks_into(svg: &mut String, h: &HeatMap, f: &Frame) {
    let (xlo, xhi) = (f.xr.0.min(f.xr.1), f.xr.0.max(f.xr.1));
    let (ylo, yhi) = (f.yr.0.min(f.yr.1), f.yr.0.max(f.yr.1));
    for &((x0, y0), (x1, y1)) in &h.marks {
        let (x0, x1) = (x0.clamp(xlo, xhi), x1.clamp(xlo, xhi));
        let (y0, y1) = (y0.clamp(ylo, yhi), y1.clamp(ylo, yhi));
        if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite()) {
            continue;
        }
        let (a, b, c, d) = (f.px(x0), f.py(y0), f.px(x1), f.py(y1));
        let _ = writeln!(
            svg,
            "<g class=\"gap\"><line x1=\"{a:.1}\" y1=\"{b:.1}\" x2=\"{c:.1}\" y2=\"{d:.1}\" stroke=\"#000\" stroke-width=\"3\"/><line x1=\"{a:.1}\" y1=\"{b:.1}\" x2=\"{c:.1}\" y2=\"{d:.1}\" stroke=\"#fff\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/></g>"
        );
    }
}

/// The colour bar right of the frame, its ticks `zt` over the z range `zr`, and its label.
fn colour_bar_into(svg: &mut String, f: &Frame, zr: (f64, f64), zt: &[Tick], label: &str) {
    // the colour bar
    let bx = f.x0 + f.w + 18.0;
    let steps = 60;
    for k in 0..steps {
        let t = (k as f64 + 0.5) / steps as f64;
        let (r, g, b) = colormap(t);
        let y = f.y0 + f.h * (1.0 - (k + 1) as f64 / steps as f64);
        let _ = write!(
            svg,
            "<rect x=\"{bx:.1}\" y=\"{y:.1}\" width=\"16\" height=\"{:.2}\" fill=\"rgb({r},{g},{b})\"/>",
            f.h / steps as f64 + 0.3
        );
    }
    for (v, l) in zt {
        let y = f.y0 + f.h * (1.0 - (v - zr.0) / (zr.1 - zr.0));
        let _ = write!(
            svg,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\">{}</text>",
            bx + 20.0,
            y + 4.0,
            esc(l)
        );
    }
    let (cx, cy) = (bx + 78.0, f.y0 + 0.5 * f.h);
    let _ = writeln!(
        svg,
        "\n<text class=\"axis-label\" data-axis=\"z\" x=\"{cx:.1}\" y=\"{cy:.1}\" font-size=\"13\" text-anchor=\"middle\" transform=\"rotate(-90 {cx:.1} {cy:.1})\">{}</text>",
        esc(label)
    );
}

fn first(v: &[f64]) -> f64 {
    v.first().copied().unwrap_or(0.0)
}
fn last(v: &[f64]) -> f64 {
    v.last().copied().unwrap_or(1.0)
}

/// Keep at most `n` points of a long history, each kept point the extreme of its stretch
/// (min and max alternately), so peaks survive the decimation.
pub fn decimate(x: &[f64], y: &[f64], n: usize) -> Vec<(f64, f64)> {
    let len = x.len().min(y.len());
    if len <= n || n < 4 {
        return (0..len).map(|i| (x[i], y[i])).collect();
    }
    let per = len.div_ceil(n / 2);
    let mut out = Vec::with_capacity(n + 2);
    for start in (0..len).step_by(per) {
        let end = (start + per).min(len);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if y[i] < y[lo] {
                lo = i;
            }
            if y[i] > y[hi] {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((x[a], y[a]));
        if b != a {
            out.push((x[b], y[b]));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_clean() {
        assert_eq!(tick_label(-0.0, 0.5), "0");
        assert_eq!(tick_label(-1e-17, 0.2), "0");
        assert_eq!(tick_label(500000.0, 100000.0), "500000");
        assert_eq!(tick_label(0.5, 0.1), "0.5");
        assert_eq!(tick_label(1.25, 0.05), "1.25");
        assert_eq!(tick_label(2.0, 1.0), "2");
        let (_, t) = ticks(&Axis::linear("x"), -0.013, 1.07);
        // no negative zero; "-0.2" is a number, not a negative zero
        assert!(
            t.iter()
                .all(|(_, l)| !(l.starts_with('-') && l.parse::<f64>().unwrap() == 0.0)),
            "{t:?}"
        );
        assert!(t.iter().any(|(_, l)| l == "0") && t.iter().any(|(_, l)| l == "-0.2"));
        let (r, t) = ticks(&Axis::log("p"), 0.03, 150.0);
        assert_eq!(r, (0.01, 1000.0));
        assert_eq!(t.len(), 6);
    }

    #[test]
    fn decimation_keeps_the_peak() {
        let x: Vec<f64> = (0..10000).map(|i| i as f64).collect();
        let mut y = vec![0.0; 10000];
        y[4321] = 5.0;
        let d = decimate(&x, &y, 200);
        assert!(d.len() <= 202);
        assert!(d.contains(&(4321.0, 5.0)));
    }

    #[test]
    fn colormap_runs_dark_to_light() {
        let lum = |(r, g, b): (u8, u8, u8)| 0.3 * r as f64 + 0.59 * g as f64 + 0.11 * b as f64;
        let mut prev = -1.0;
        for k in 0..=10 {
            let l = lum(colormap(k as f64 / 10.0));
            assert!(l > prev);
            prev = l;
        }
    }
}
