//! Text in pictures: the bundled DejaVu Sans faces, measuring and wrapping lines, and
//! laying out a line glyph by glyph (ab_glyph) for the PNG backend.

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, Glyph, ScaleFont};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontFamily, FontStyle};
use plotters_backend::BackendTextStyle;

/// Registered under a CSS font list, so the SVG names both the bundled face (for
/// measuring) and a generic fallback for viewers without DejaVu Sans.
const FONT: &str = "DejaVu Sans, sans-serif";

/// DejaVu Sans's x-height in em, for the SVG backend's `dy="0.5ex"` centring.
const X_HEIGHT: f64 = 0.546;

/// Makes the bundled faces known to plotters, once; every drawing calls it first.
pub(crate) fn register_fonts() -> Result<(), String> {
    static FONTS: OnceLock<Result<(), String>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            for (style, bytes) in [
                (FontStyle::Normal, dejavu::sans::regular()),
                (FontStyle::Bold, dejavu::sans::bold()),
            ] {
                plotters::style::register_font(FONT, style, bytes)
                    .map_err(|_| "the bundled DejaVu Sans font does not load".to_string())?;
            }
            Ok(())
        })
        .clone()
}

pub(crate) fn font(size: f64, bold: bool) -> FontDesc<'static> {
    let style = if bold {
        FontStyle::Bold
    } else {
        FontStyle::Normal
    };
    FontDesc::new(FontFamily::Name(FONT), size, style)
}

pub(crate) fn text_width(f: &FontDesc<'_>, text: &str) -> u32 {
    f.box_size(text).map_or(0, |(w, _)| w)
}

/// Breaks text into lines no wider than `width`, at spaces.
pub(crate) fn wrap(f: &FontDesc<'_>, text: &str, width: u32) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let candidate = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if !line.is_empty() && text_width(f, &candidate) > width {
            lines.push(std::mem::replace(&mut line, word.to_string()));
        } else {
            line = candidate;
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Packs phrases into lines no wider than `width`, joined by a middle dot, so a line
/// breaks between phrases rather than inside one (unless a phrase alone is too wide).
pub(crate) fn pack(f: &FontDesc<'_>, phrases: &[String], width: u32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for phrase in phrases {
        let candidate = if line.is_empty() {
            phrase.clone()
        } else {
            format!("{line} \u{b7} {phrase}")
        };
        if text_width(f, &candidate) <= width {
            line = candidate;
            continue;
        }
        if !line.is_empty() {
            lines.push(std::mem::take(&mut line));
        }
        let mut pieces = wrap(f, phrase, width);
        line = pieces.pop().unwrap_or_default();
        lines.extend(pieces);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// The faces the PNG text is drawn with, parsed once.
pub(crate) struct Faces {
    regular: FontRef<'static>,
    bold: FontRef<'static>,
}

pub(crate) fn faces() -> Result<&'static Faces, String> {
    static FACES: OnceLock<Result<Faces, String>> = OnceLock::new();
    FACES
        .get_or_init(|| {
            let load = |bytes: &'static [u8]| {
                FontRef::try_from_slice(bytes)
                    .map_err(|_| "the bundled DejaVu Sans font does not load".to_string())
            };
            Ok(Faces {
                regular: load(dejavu::sans::regular())?,
                bold: load(dejavu::sans::bold())?,
            })
        })
        .as_ref()
        .map_err(Clone::clone)
}

/// A line of text laid out glyph by glyph, by each glyph's side bearing and kerning, at
/// the size the SVG backend gives the same style.
pub(crate) struct Line {
    pub face: &'static FontRef<'static>,
    /// On a baseline at y = 0, starting at x = 0.
    pub glyphs: Vec<Glyph>,
    /// The line's advance width in pixels.
    pub width: f64,
    /// The font size in pixels.
    pub em: f64,
}

impl Line {
    pub fn layout<S: BackendTextStyle>(faces: &'static Faces, text: &str, style: &S) -> Line {
        let face = match style.style() {
            FontStyle::Bold => &faces.bold,
            _ => &faces.regular,
        };
        // The SVG backend writes font-size = size / 1.24; ab_glyph scales by the height
        // from descender to ascender, so convert.
        let em = style.size() / 1.24;
        let upem = face.units_per_em().unwrap_or(2048.0) as f64;
        let height = (face.ascent_unscaled() - face.descent_unscaled()) as f64 / upem;
        let scale = ab_glyph::PxScale::from((em * height) as f32);
        let scaled = face.as_scaled(scale);
        let mut caret = 0f32;
        let mut previous = None;
        let mut glyphs = Vec::new();
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                caret += scaled.kern(p, id);
            }
            glyphs.push(id.with_scale_and_position(scale, ab_glyph::point(caret, 0.0)));
            caret += scaled.h_advance(id);
            previous = Some(id);
        }
        Line {
            face,
            glyphs,
            width: caret as f64,
            em,
        }
    }

    /// Where the line's origin goes relative to its anchor point, as the SVG backend
    /// places it: across by the horizontal anchor, down to the baseline by the vertical
    /// one (its `dy` of 0.76em, 0.5ex or -0.5ex).
    pub fn offset(&self, anchor: Pos) -> (f64, f64) {
        let dx = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Right => -self.width,
            HPos::Center => -self.width / 2.0,
        };
        let baseline = match anchor.v_pos {
            VPos::Top => 0.76 * self.em,
            VPos::Center => 0.5 * X_HEIGHT * self.em,
            VPos::Bottom => -0.5 * X_HEIGHT * self.em,
        };
        (dx, baseline)
    }
}
