//! From a laid-out figure to file bytes: SVG as written by
//! [`crate::layout`], anti-aliased PNG at a chosen resolution (resvg), and
//! vector PDF (svg2pdf) with the font embedded.

use crate::chart::Figure;
use crate::error::{Error, Result};
use crate::layout::layout;
use crate::text::{OBLIQUE, REGULAR};
use resvg::{tiny_skia, usvg};
use std::path::Path;
use std::sync::{Arc, OnceLock};

/// Default PNG resolution (dots per inch).
pub const DEFAULT_DPI: f64 = 200.0;
/// Allowed PNG resolutions.
pub const DPI_RANGE: (f64, f64) = (36.0, 1200.0);

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// PNG bitmap (anti-aliased).
    Png,
    /// SVG vector image (text as text, font family DejaVu Sans).
    Svg,
    /// PDF vector image (font embedded).
    Pdf,
}

impl Format {
    /// Every format.
    pub const ALL: [Format; 3] = [Format::Png, Format::Svg, Format::Pdf];

    /// File extension.
    pub fn ext(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
            Format::Pdf => "pdf",
        }
    }

    /// `png`, `svg` or `pdf` (case-insensitive).
    pub fn from_name(s: &str) -> Option<Format> {
        match s.trim().to_ascii_lowercase().as_str() {
            "png" => Some(Format::Png),
            "svg" => Some(Format::Svg),
            "pdf" => Some(Format::Pdf),
            _ => None,
        }
    }

    /// The format of a file name, from its extension.
    ///
    /// # Errors
    /// Any other extension.
    pub fn from_path(path: &Path) -> Result<Format> {
        path.extension()
            .and_then(|e| e.to_str())
            .and_then(Format::from_name)
            .ok_or_else(|| Error::UnknownFormat {
                path: path.display().to_string(),
                allowed: ".png, .svg or .pdf",
            })
    }
}

/// Check a PNG resolution.
///
/// # Errors
/// Outside [`DPI_RANGE`] or not finite.
pub fn check_dpi(dpi: f64) -> Result<f64> {
    if dpi.is_finite() && dpi >= DPI_RANGE.0 && dpi <= DPI_RANGE.1 {
        Ok(dpi)
    } else {
        Err(Error::InvalidDpi {
            value: dpi,
            lo: DPI_RANGE.0,
            hi: DPI_RANGE.1,
        })
    }
}

fn options() -> &'static usvg::Options<'static> {
    static O: OnceLock<usvg::Options<'static>> = OnceLock::new();
    O.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(REGULAR.to_vec());
        db.load_font_data(OBLIQUE.to_vec());
        db.set_sans_serif_family(crate::text::FAMILY);
        usvg::Options {
            fontdb: Arc::new(db),
            font_family: crate::text::FAMILY.to_string(),
            ..usvg::Options::default()
        }
    })
}

/// Parse our SVG with the embedded fonts.
fn tree(svg: &str) -> Result<usvg::Tree> {
    usvg::Tree::from_str(svg, options()).map_err(|e| Error::Render(format!("parsing SVG: {e}")))
}

/// SVG text to PNG bytes at `dpi` (the SVG is sized in points).
///
/// # Errors
/// Rendering or encoding failures.
pub fn svg_to_png(svg: &str, dpi: f64) -> Result<Vec<u8>> {
    let dpi = check_dpi(dpi)?;
    let t = tree(svg)?;
    // usvg sizes the tree in CSS pixels (96 per inch).
    let scale = (dpi / 96.0) as f32;
    let size = t.size();
    let (w, h) = (
        (size.width() * scale).round().max(1.0) as u32,
        (size.height() * scale).round().max(1.0) as u32,
    );
    let mut pixmap = tiny_skia::Pixmap::new(w, h)
        .ok_or_else(|| Error::Render(format!("cannot allocate a {w}x{h} image")))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &t,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| Error::Render(format!("encoding PNG: {e}")))
}

/// SVG text to PDF bytes: one page the size of the figure, text embedded
/// with a subset of the font.
///
/// # Errors
/// Conversion failures.
pub fn svg_to_pdf(svg: &str) -> Result<Vec<u8>> {
    let t = tree(svg)?;
    // usvg's pixels are 1/96 in; a PDF point is 1/72 in.
    svg2pdf::to_pdf(
        &t,
        svg2pdf::ConversionOptions::default(),
        svg2pdf::PageOptions { dpi: 96.0 },
    )
    .map_err(|e| Error::Render(format!("writing PDF: {e}")))
}

/// Render a figure to bytes in `format`; `dpi` applies to PNG.
///
/// # Errors
/// Rendering failures, a resolution outside [`DPI_RANGE`].
pub fn render_at(fig: &Figure, format: Format, dpi: f64) -> Result<Vec<u8>> {
    svg_bytes(&layout(fig).svg, format, dpi)
}

/// SVG text to bytes in `format`.
///
/// # Errors
/// As [`render_at`].
pub fn svg_bytes(svg: &str, format: Format, dpi: f64) -> Result<Vec<u8>> {
    match format {
        Format::Svg => Ok(svg.as_bytes().to_vec()),
        Format::Png => svg_to_png(svg, dpi),
        Format::Pdf => svg_to_pdf(svg),
    }
}

/// Render at the default resolution.
///
/// # Errors
/// As [`render_at`].
pub fn render(fig: &Figure, format: Format) -> Result<Vec<u8>> {
    render_at(fig, format, DEFAULT_DPI)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension_and_name() {
        assert_eq!(
            Format::from_path(Path::new("a/b.PNG")).unwrap(),
            Format::Png
        );
        assert_eq!(Format::from_path(Path::new("b.svg")).unwrap(), Format::Svg);
        assert_eq!(Format::from_path(Path::new("b.pdf")).unwrap(), Format::Pdf);
        let e = Format::from_path(Path::new("b.bmp"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("b.bmp") && e.contains(".png, .svg or .pdf"),
            "{e}"
        );
        assert_eq!(Format::from_name(" PDF"), Some(Format::Pdf));
        assert!(
            check_dpi(0.0).is_err() && check_dpi(f64::NAN).is_err() && check_dpi(300.0).is_ok()
        );
    }

    /// The embedded fonts are found by the renderer: a text-only SVG
    /// renders dark pixels (no font, no glyphs, a blank image).
    #[test]
    fn embedded_font_draws_text() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="60pt" height="20pt" viewBox="0 0 60 20" font-family="DejaVu Sans"><text x="2" y="15" font-size="14"><tspan font-style="italic">Δ</tspan>X</text></svg>"#;
        let png = svg_to_png(svg, 144.0).unwrap();
        let pm = tiny_skia::Pixmap::decode_png(&png).unwrap();
        assert_eq!((pm.width(), pm.height()), (120, 40));
        let dark = pm.pixels().iter().filter(|p| p.red() < 100).count();
        assert!(dark > 50, "{dark}");
        let pdf = svg_to_pdf(svg).unwrap();
        assert!(pdf.starts_with(b"%PDF-"));
        assert!(pdf.windows(8).any(|w| w == b"FontFile"), "font embedded");
    }
}
