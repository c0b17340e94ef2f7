//! One drawing routine, two backends: every figure is drawn once into an RGB buffer (PNG) and
//! once into an SVG string, in memory, then written by the caller (temp file, rename).

use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::font;
use crate::error::Error;

/// What a drawing routine returns: plotters' error for the backend it draws on.
pub(crate) type DrawResult<DB> =
    Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A figure that can draw itself on any backend.
pub(crate) trait Figure {
    /// Width and height in pixels (the SVG uses the same user units).
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

/// A rendered plot, both formats, not yet written.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// PNG file bytes.
    pub png: Vec<u8>,
    /// SVG document.
    pub svg: String,
}

fn drawing_failed(e: impl std::fmt::Display) -> Error {
    Error::internal(format!("drawing a plot failed: {e}"))
}

pub(crate) fn render(fig: &impl Figure) -> Result<Rendered, Error> {
    font::ensure_registered()?;
    let (w, h) = fig.size();

    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        fig.draw(&root).map_err(drawing_failed)?;
        root.present().map_err(drawing_failed)?;
    }
    let mut png = Vec::new();
    // The fast deflate with one fixed filter: the adaptive filter (the encoder's default) tries
    // all five filters on every row, most of the encoding's cost, for files 3–9 % smaller.
    PngEncoder::new_with_quality(&mut png, CompressionType::Fast, FilterType::Paeth)
        .write_image(&rgb, w, h, image::ColorType::Rgb8)
        .map_err(drawing_failed)?;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        fig.draw(&root).map_err(drawing_failed)?;
        root.present().map_err(drawing_failed)?;
    }
    Ok(Rendered { png, svg })
}
