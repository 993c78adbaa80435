//! The PNG backend: plotters' bitmap backend with text laid out glyph by glyph, and the
//! bitmap encoded as PNG.

use ab_glyph::Font;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_backend::{BackendColor, BackendCoord, DrawingErrorKind};

use super::err;
use super::stroke::stroke_pixels;
use super::text::{faces, register_fonts, Faces, Line};

/// How many PNG pixels one SVG pixel becomes.
pub const PNG_SCALE: u32 = 2;

/// The bitmap backend with text laid out here and thick lines drawn by [`stroke_pixels`].
/// plotters 0.3.7's ab_glyph path drops each glyph's side bearing, which spaces letters
/// unevenly ("in f" for "inf"), and sizes text unlike its own SVG backend; this one
/// places glyphs by their bearings and kerning at the SVG's size and anchors, so the PNG
/// matches the SVG. A path wider than a pixel keeps one width along its length, as the
/// SVG's polyline does. Every other call goes to the bitmap backend unchanged.
pub(crate) struct PngBackend<'a> {
    inner: BitMapBackend<'a>,
    faces: &'static Faces,
}

type PngResult =
    Result<(), DrawingErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

/// A picture `size` pixels large (already [`PNG_SCALE`]d) as PNG bytes, drawn by `draw`.
pub(crate) fn draw_png(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<PngBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<Vec<u8>, String> {
    encode_png(&draw_rgb(size, draw)?, size)
}

/// The picture `draw_png` encodes, as rows of RGB bytes.
pub(crate) fn draw_rgb(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<PngBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<Vec<u8>, String> {
    register_fonts()?;
    let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let backend = PngBackend {
            inner: BitMapBackend::with_buffer(&mut buf, size),
            faces: faces()?,
        };
        let root = backend.into_drawing_area();
        draw(&root)?;
    }
    Ok(buf)
}

fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(err)?;
        writer.write_image_data(rgb).map_err(err)?;
        writer.finish().map_err(err)?;
    }
    Ok(out)
}

impl DrawingBackend for PngBackend<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> PngResult {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> PngResult {
        self.inner.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> PngResult {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: plotters_backend::BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> PngResult {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: plotters_backend::BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> PngResult {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> PngResult {
        let colour = style.color();
        if style.stroke_width() <= 1 || colour.alpha == 0.0 {
            return self.inner.draw_path(path, style);
        }
        // plotters' own thick path changes width from segment to segment (see `stroke`).
        let points: Vec<BackendCoord> = path.into_iter().collect();
        let size = self.inner.get_size();
        for (p, share) in stroke_pixels(&points, style.stroke_width(), size) {
            let c = BackendColor {
                alpha: colour.alpha * share,
                rgb: colour.rgb,
            };
            self.inner.draw_pixel(p, c)?;
        }
        Ok(())
    }

    fn draw_circle<S: plotters_backend::BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> PngResult {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> PngResult {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]) -> PngResult {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<S: plotters_backend::BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let line = Line::layout(self.faces, text, style);
        Ok((line.width.ceil() as u32, line.em.round() as u32))
    }

    fn draw_text<S: plotters_backend::BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> PngResult {
        let colour = style.color();
        if colour.alpha == 0.0 {
            return Ok(());
        }
        let line = Line::layout(self.faces, text, style);
        let (dx, baseline) = line.offset(style.anchor());
        let transform = style.transform();
        let mut result = Ok(());
        for g in line.glyphs {
            let Some(outline) = line.face.outline_glyph(g) else {
                continue;
            };
            let bounds = outline.px_bounds();
            outline.draw(|gx, gy, coverage| {
                if result.is_err() || coverage <= 0.0 {
                    return;
                }
                let x = (bounds.min.x as f64 + gx as f64 + dx).round() as i32;
                let y = (bounds.min.y as f64 + gy as f64 + baseline).round() as i32;
                let (tx, ty) = transform.transform(x, y);
                let c = BackendColor {
                    alpha: colour.alpha * coverage.min(1.0) as f64,
                    rgb: colour.rgb,
                };
                result = self.inner.draw_pixel((pos.0 + tx, pos.1 + ty), c);
            });
        }
        result
    }
}
