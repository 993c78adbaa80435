//! A picture's title and the line under it, wrapped once and drawn at any scale.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::err;
use super::style::Scale;
use super::text::{font, pack, wrap};

/// A picture's title and the line under it, wrapped and centred. The lines are broken
/// once, so a picture whose size follows its heading can be sized before it is drawn,
/// and drawn at any scale with the same breaks.
pub(crate) struct Heading {
    title: Vec<String>,
    subtitle: Vec<String>,
}

impl Heading {
    /// The title wrapped, and the subtitle's phrases packed, to `width` pixels at `sc`.
    pub fn new(title: &str, phrases: &[String], sc: Scale, width: u32) -> Heading {
        Heading {
            title: wrap(&font(22.0 * sc.0, true), title, width),
            subtitle: pack(&font(15.0 * sc.0, false), phrases, width),
        }
    }

    /// From the heading's top to where a chart may begin, at `sc`.
    pub fn height(&self, sc: Scale) -> i32 {
        self.title.len() as i32 * sc.px(27.0)
            + sc.px(2.0)
            + self.subtitle.len() as i32 * sc.px(19.0)
            + sc.px(6.0)
    }

    /// Draws the heading from `top` down at `sc`; returns where the chart may begin.
    pub fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        top: i32,
        sc: Scale,
    ) -> Result<i32, String> {
        let centre = root.dim_in_pixel().0 as i32 / 2;
        let title_font = font(22.0 * sc.0, true);
        let sub_font = font(15.0 * sc.0, false);
        let grey = RGBColor(90, 90, 90);
        let mut y = top;
        for line in &self.title {
            let style = title_font
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top));
            root.draw_text(line, &style, (centre, y)).map_err(err)?;
            y += sc.px(27.0);
        }
        y += sc.px(2.0);
        for line in &self.subtitle {
            let style = sub_font.color(&grey).pos(Pos::new(HPos::Center, VPos::Top));
            root.draw_text(line, &style, (centre, y)).map_err(err)?;
            y += sc.px(19.0);
        }
        Ok(y + sc.px(6.0))
    }
}
