//! The readings' verdicts as a heat map: readings down, claims across, the calibration claims apart from the held-out ones.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::analysis::claims::Verdict;
use crate::pictures::err;
use crate::pictures::heading::Heading;
use crate::pictures::png::{draw_png, PNG_SCALE};
use crate::pictures::style::Scale;
use crate::pictures::svg::{annotate_svg, data_json, draw_svg};
use crate::pictures::text::{font, register_fonts, text_width};
use crate::search::scoring::Held;

use super::common::*;

/// A heat map's cell pitch and the square drawn in it: ~40 readings by ~35 claims comes
/// to about 700 by 650 pixels of grid, every label still a readable 13 pixels.
pub(super) const PITCH: i32 = 18;
pub(super) const SQUARE: i32 = 16;
/// The space between the calibration and the held-out columns, the separator in it.
pub(super) const GROUP_GAP: i32 = 14;
pub(super) const GROUP_HEIGHT: i32 = 22;

/// The verdicts as a grid: readings down, claims across with the calibration claims
/// first, each group in the order its claims first appear.
pub(super) struct VerdictGrid<'a> {
    readings: Vec<&'a str>,
    claims: Vec<&'a str>,
    /// How many of `claims`, from the first, are calibration claims.
    calibration: usize,
    /// By reading, then claim; none where a reading was not judged on a claim.
    verdicts: Vec<Vec<Option<Verdict>>>,
}

impl<'a> VerdictGrid<'a> {
    fn of(cells: &'a [VerdictCell]) -> Result<VerdictGrid<'a>, String> {
        if cells.is_empty() {
            return Err("no verdicts to draw: the heat map needs at least one cell".to_string());
        }
        let readings = first_appearance(cells.iter().map(|c| c.reading.as_str()));
        let group = |held: Held| {
            first_appearance(
                cells
                    .iter()
                    .filter(move |c| c.held == held)
                    .map(|c| c.claim.as_str()),
            )
        };
        let mut claims = group(Held::Calibration);
        let calibration = claims.len();
        let held_out = group(Held::Validation);
        if let Some(both) = held_out.iter().find(|c| claims.contains(c)) {
            return Err(format!(
                "claim '{both}' is both a calibration and a held-out claim"
            ));
        }
        claims.extend(held_out);
        check_side(readings.len(), "readings")?;
        check_side(claims.len(), "claims")?;
        let mut verdicts = vec![vec![None; claims.len()]; readings.len()];
        for c in cells {
            let i = readings.iter().position(|r| *r == c.reading);
            let j = claims.iter().position(|k| *k == c.claim);
            if let (Some(i), Some(j)) = (i, j) {
                if verdicts[i][j].replace(c.verdict).is_some() {
                    return Err(format!(
                        "reading '{}' has two verdicts on claim '{}'",
                        c.reading, c.claim
                    ));
                }
            }
        }
        Ok(VerdictGrid {
            readings,
            claims,
            calibration,
            verdicts,
        })
    }

    fn subtitle(&self) -> Vec<String> {
        let held_out = self.claims.len() - self.calibration;
        let mut parts = vec![
            format!(
                "{} readings (rows) \u{d7} {} claims (columns)",
                self.readings.len(),
                self.claims.len()
            ),
            format!(
                "{} calibration claims, {held_out} held out",
                self.calibration
            ),
        ];
        if self.verdicts.iter().flatten().any(Option::is_none) {
            parts.push("blank: not judged".to_string());
        }
        parts
    }
}

/// Where a heat map's parts sit, in SVG pixels; drawn at any scale with the same
/// line breaks and cut labels, so the PNG is the SVG enlarged.
pub(super) struct HeatLayout {
    size: (u32, u32),
    heading: Heading,
    reading_labels: Vec<String>,
    claim_labels: Vec<String>,
    calibration: usize,
    /// The grid's top left corner.
    x0: i32,
    y0: i32,
    /// The top of the group labels' row.
    groups_y: i32,
}

impl HeatLayout {
    fn of(title: &str, g: &VerdictGrid<'_>) -> Result<HeatLayout, String> {
        register_fonts()?;
        let label_font = font(LABEL_SIZE, false);
        let reading_labels: Vec<String> = g
            .readings
            .iter()
            .map(|r| fit(&label_font, r, ROW_LABEL_MAX))
            .collect();
        let claim_labels: Vec<String> = g
            .claims
            .iter()
            .map(|c| fit(&label_font, c, COLUMN_LABEL_MAX))
            .collect();
        let label_w = widest(&label_font, &reading_labels, ROW_LABEL_MAX);
        let header_h = widest(&label_font, &claim_labels, COLUMN_LABEL_MAX) + 8;
        let both = g.calibration > 0 && g.calibration < g.claims.len();
        let grid_w = g.claims.len() as i32 * PITCH + if both { GROUP_GAP } else { 0 };
        let content_w = label_w + 8 + grid_w;
        let width = (content_w + 2 * MARGIN).max(MIN_WIDTH);
        let heading = Heading::new(
            title,
            &g.subtitle(),
            Scale(1.0),
            (width - 2 * MARGIN) as u32,
        );
        let groups_y = MARGIN + heading.height(Scale(1.0));
        let y0 = groups_y + GROUP_HEIGHT + header_h;
        let height = y0 + g.readings.len() as i32 * PITCH + LEGEND_GAP + LEGEND_HEIGHT + MARGIN;
        Ok(HeatLayout {
            size: (width as u32, height as u32),
            heading,
            reading_labels,
            claim_labels,
            calibration: g.calibration,
            x0: (width - content_w) / 2 + label_w + 8,
            y0,
            groups_y,
        })
    }

    /// The left edge of column `j`: past the separator for a held-out claim.
    fn col_x(&self, j: usize) -> i32 {
        let gap = if j >= self.calibration && self.calibration > 0 {
            GROUP_GAP
        } else {
            0
        };
        self.x0 + j as i32 * PITCH + gap
    }

    fn row_y(&self, i: usize) -> i32 {
        self.y0 + i as i32 * PITCH
    }

    fn bottom(&self) -> i32 {
        self.row_y(self.reading_labels.len())
    }
}

/// Draws the heat map on any backend, every length times `sc`.
pub(super) fn draw_heat_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    g: &VerdictGrid<'_>,
    lay: &HeatLayout,
    sc: Scale,
) -> Result<(), String> {
    let at = |v: i32| sc.px(v as f64);
    root.fill(&WHITE).map_err(err)?;
    lay.heading.draw(root, at(MARGIN), sc)?;
    draw_groups(root, lay, sc)?;
    let centre_x = |j| lay.col_x(j) + PITCH / 2;
    draw_column_labels(root, &lay.claim_labels, centre_x, lay.y0, sc)?;
    let centre_y = |i| lay.row_y(i) + PITCH / 2;
    draw_row_labels(root, &lay.reading_labels, centre_y, lay.x0, sc)?;
    let inset = (PITCH - SQUARE) / 2;
    for (i, row) in g.verdicts.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            if let Some(v) = v {
                let corner = (at(lay.col_x(j) + inset), at(lay.row_y(i) + inset));
                draw_square(root, corner, at(SQUARE), *v, sc)?;
            }
        }
    }
    let items: Vec<(Sample, String)> = VERDICTS
        .into_iter()
        .map(|v| (Sample::Square(v), v.to_string()))
        .collect();
    draw_legend(root, &items, at(lay.bottom() + LEGEND_GAP), sc)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The separator between the calibration and the held-out columns, and each group's
/// name over its columns, kept clear of the other's.
pub(super) fn draw_groups<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lay: &HeatLayout,
    sc: Scale,
) -> Result<(), String> {
    let at = |v: i32| sc.px(v as f64);
    let n = lay.claim_labels.len();
    let width = lay.size.0 as i32;
    let group_font = font(14.0, true);
    let label_w = |s: &str| text_width(&group_font, s) as i32;
    let centre = |from: usize, to: usize| (lay.col_x(from) + lay.col_x(to - 1) + PITCH) / 2;
    let mut labels: Vec<(&str, i32)> = Vec::new();
    let split = lay.calibration;
    if split > 0 && split < n {
        let sep = lay.col_x(split) - GROUP_GAP / 2;
        root.draw(&PathElement::new(
            vec![(at(sep), at(lay.groups_y)), (at(sep), at(lay.bottom()))],
            SEPARATOR.stroke_width(sc.stroke(1.5)),
        ))
        .map_err(err)?;
        let (cal, held) = ("calibration", "held out");
        let left = (centre(0, split) - label_w(cal) / 2)
            .min(sep - 4 - label_w(cal))
            .max(MARGIN);
        labels.push((cal, left));
        let left = (centre(split, n) - label_w(held) / 2)
            .max(sep + 4)
            .min(width - MARGIN - label_w(held));
        labels.push((held, left));
    } else {
        let name = if split > 0 { "calibration" } else { "held out" };
        labels.push((name, centre(0, n) - label_w(name) / 2));
    }
    let style = font(14.0 * sc.0, true)
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Top));
    for (text, left) in labels {
        root.draw_text(text, &style, (at(left), at(lay.groups_y)))
            .map_err(err)?;
    }
    Ok(())
}

/// The heat map of the readings' verdicts as SVG text; its `<desc>` holds the cells as
/// a JSON array of [`VerdictCell`]s, in the order given.
pub fn heat_map_svg(title: &str, cells: &[VerdictCell]) -> Result<String, String> {
    let g = VerdictGrid::of(cells)?;
    let lay = HeatLayout::of(title, &g)?;
    let svg = draw_svg(lay.size, |root| draw_heat_map(root, &g, &lay, Scale(1.0)))?;
    Ok(annotate_svg(&svg, title, &data_json(cells)?))
}

/// The heat map as PNG bytes, [`PNG_SCALE`] times its SVG.
pub fn heat_map_png(title: &str, cells: &[VerdictCell]) -> Result<Vec<u8>, String> {
    let g = VerdictGrid::of(cells)?;
    let lay = HeatLayout::of(title, &g)?;
    let (w, h) = lay.size;
    draw_png((w * PNG_SCALE, h * PNG_SCALE), |root| {
        draw_heat_map(root, &g, &lay, Scale(PNG_SCALE as f64))
    })
}
