//! PNG figures: the SVG of [`super::figure`] rasterised in Rust (resvg), with the font
//! embedded in the binary (DejaVu Sans, `data/fonts/`; its licence beside it), so no system
//! font is needed at run time and the picture is the same on every machine.

/// The embedded font.
pub const FONT: &[u8] = include_bytes!("../../data/fonts/DejaVuSans.ttf");

/// Why a figure cannot be rasterised.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    /// The SVG parser's error.
    #[error("the figure's SVG does not parse: {0}")]
    Svg(#[source] crate::error::Cause),
    #[error("the figure is too large to rasterise ({0} x {1} px)")]
    Size(u32, u32),
    /// The PNG encoder's error.
    #[error("cannot encode the PNG: {0}")]
    Encode(#[source] crate::error::Cause),
}

impl crate::error::Blame for PngError {
    /// The figure is blastlab's own: rasterising it failed.
    fn is_bad_input(&self) -> bool {
        false
    }
}

/// Rasterise `svg` at `scale` (2 = twice the SVG's pixel size, for slides and papers).
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>, PngError> {
    let mut opt = resvg::usvg::Options::default();
    opt.fontdb_mut().load_font_data(FONT.to_vec());
    opt.font_family = "DejaVu Sans".into();
    let tree = resvg::usvg::Tree::from_str(svg, &opt).map_err(|e| PngError::Svg(e.into()))?;
    let size = tree.size();
    let (w, h) = (
        (size.width() * scale).ceil() as u32,
        (size.height() * scale).ceil() as u32,
    );
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w, h).ok_or(PngError::Size(w, h))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| PngError::Encode(e.into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chart rasterises to a PNG of twice its size whose pixels are not all white (the
    /// text and the curve are drawn with the embedded font).
    #[test]
    fn a_chart_rasterises() {
        use crate::report::figure::{render, Axis, Chart, Series, Style};
        let c = Chart::new("t", Axis::linear("time (ms)"), Axis::linear("stress (MPa)")).with(
            Series::new("a", vec![(0.0, 0.0), (1.0, 1.0)], Style::nth(0)),
        );
        let png = svg_to_png(&render(&[c]), 2.0).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let pix = resvg::tiny_skia::Pixmap::decode_png(&png).unwrap();
        assert_eq!(pix.width(), 1720);
        let dark = pix
            .pixels()
            .iter()
            .filter(|p| p.red() < 128 && p.green() < 128)
            .count();
        assert!(dark > 1000, "{dark} dark pixels");
    }
}
