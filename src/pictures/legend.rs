//! The legend under a figure: each series' line and marker beside its name.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontDesc;

use super::err;
use super::markers::{draw_marker, series_style, Marker};
use super::style::{zero_style, Scale};
use super::text::{font, text_width};
use crate::experiments::FigureKind;

struct LegendItem {
    label: String,
    /// The series' colour and marker; none for the zero line of an increase.
    style: Option<(RGBColor, Marker)>,
}

/// A figure's legend, its items packed into centred rows no wider than the text.
pub(super) struct Legend {
    rows: Vec<Vec<LegendItem>>,
    font: FontDesc<'static>,
    sc: Scale,
    /// The width of the line drawn as an item's sample.
    sample: i32,
    /// The space between two items of a row.
    gap: i32,
    row_height: i32,
}

impl Legend {
    /// One item per series, and for an increase one for the zero line, in rows no wider
    /// than `width`.
    pub fn new(kind: FigureKind, series: &[String], sc: Scale, width: u32) -> Legend {
        let mut items: Vec<LegendItem> = series
            .iter()
            .enumerate()
            .map(|(i, name)| LegendItem {
                label: name.clone(),
                style: Some(series_style(i)),
            })
            .collect();
        if kind == FigureKind::Increase {
            items.push(LegendItem {
                label: "no difference from the baseline".to_string(),
                style: None,
            });
        }
        let mut legend = Legend {
            rows: Vec::new(),
            font: font(16.0 * sc.0, false),
            sc,
            sample: sc.px(34.0),
            gap: sc.px(28.0),
            row_height: sc.px(24.0),
        };
        let mut row_width = 0;
        for it in items {
            let w = legend.item_width(&it);
            match legend.rows.last_mut() {
                Some(row) if row_width + legend.gap + w <= width as i32 => {
                    row.push(it);
                    row_width += legend.gap + w;
                }
                _ => {
                    legend.rows.push(vec![it]);
                    row_width = w;
                }
            }
        }
        legend
    }

    fn item_width(&self, it: &LegendItem) -> i32 {
        self.sample + self.sc.px(8.0) + text_width(&self.font, &it.label) as i32
    }

    pub fn height(&self) -> i32 {
        self.rows.len() as i32 * self.row_height
    }

    /// Draws the rows from `top` down, each centred across the picture.
    pub fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        top: i32,
    ) -> Result<(), String> {
        let width = root.dim_in_pixel().0 as i32;
        let mut ly = top + self.row_height / 2;
        for row in &self.rows {
            let total: i32 = row.iter().map(|it| self.item_width(it)).sum::<i32>()
                + self.gap * (row.len() as i32 - 1);
            let mut lx = (width - total) / 2;
            for it in row {
                self.draw_item(root, it, (lx, ly))?;
                lx += self.item_width(it) + self.gap;
            }
            ly += self.row_height;
        }
        Ok(())
    }

    /// An item's sample (the series' line and marker, or the zero line), then its label.
    fn draw_item<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        it: &LegendItem,
        (lx, ly): (i32, i32),
    ) -> Result<(), String> {
        let (sample, sc) = (self.sample, self.sc);
        match it.style {
            Some((colour, marker)) => {
                root.draw(&PathElement::new(
                    vec![(lx, ly), (lx + sample, ly)],
                    colour.mix(0.85).stroke_width(sc.stroke(2.0)),
                ))
                .map_err(err)?;
                let mid = (lx + sample / 2, ly);
                draw_marker(root, marker, mid, 5.0 * sc.0, colour, sc.0)?;
            }
            None => {
                root.draw(&PathElement::new(
                    vec![(lx, ly), (lx + sample, ly)],
                    zero_style(sc),
                ))
                .map_err(err)?;
            }
        }
        let style = self
            .font
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center));
        root.draw_text(&it.label, &style, (lx + sample + sc.px(8.0), ly))
            .map_err(err)?;
        Ok(())
    }
}
