//! What the search's two pictures share: their data as the SVGs record it, the palette, the label fitting and the legend.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontTransform};
use serde::{Deserialize, Serialize};

use crate::analysis::claims::Verdict;
use crate::pictures::err;
use crate::pictures::style::{zero_style, Scale};
use crate::pictures::text::{font, text_width};
use crate::search::scoring::Held;

/// One cell of the heat map: a reading's verdict on a claim.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VerdictCell {
    pub reading: String,
    pub claim: String,
    pub held: Held,
    #[serde(with = "verdict_name")]
    pub verdict: Verdict,
}

/// One option's main effect on one claim's statistic, with its interval.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MainEffect {
    pub option: String,
    pub claim: String,
    pub effect: f64,
    pub low: f64,
    pub high: f64,
}

/// Every verdict, in the legend's order.
pub(super) const VERDICTS: [Verdict; 4] = [
    Verdict::Reproduced,
    Verdict::NotReproduced,
    Verdict::Inconclusive,
    Verdict::NoData,
];

/// A verdict in a picture's data as the claims report names it (`"not_reproduced"`),
/// read back by matching that very name, so the two cannot drift apart.
pub(super) mod verdict_name {
    use serde::{de::Error, Deserialize, Deserializer, Serialize, Serializer};

    use super::{Verdict, VERDICTS};

    pub fn serialize<S: Serializer>(v: &Verdict, s: S) -> Result<S::Ok, S::Error> {
        v.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Verdict, D::Error> {
        let name = String::deserialize(d)?;
        VERDICTS
            .into_iter()
            .find(|v| serde_json::to_value(v).is_ok_and(|j| j == name.as_str()))
            .ok_or_else(|| D::Error::custom(format!("'{name}' is not a verdict")))
    }
}

/// Okabe and Ito's bluish green and vermillion, as the figures' palette has them: green
/// against red that still tells apart for red-green colour-blind readers.
pub(super) const REPRODUCED: RGBColor = RGBColor(0, 158, 115);
pub(super) const NOT_REPRODUCED: RGBColor = RGBColor(213, 94, 0);
/// Grey, not a hue: an inconclusive verdict says nothing either way.
pub(super) const INCONCLUSIVE: RGBColor = RGBColor(190, 190, 190);
/// A cell with no data is white, outlined so it still shows as a cell.
pub(super) const NO_DATA_EDGE: RGBColor = RGBColor(175, 175, 175);
/// An interval wholly above zero, wholly below, or across it.
pub(super) const ABOVE: RGBColor = RGBColor(0, 114, 178);
pub(super) const BELOW: RGBColor = NOT_REPRODUCED;
pub(super) const ACROSS: RGBColor = RGBColor(150, 150, 150);
pub(super) const SEPARATOR: RGBColor = RGBColor(70, 70, 70);
pub(super) const RULE: RGBColor = RGBColor(222, 222, 222);
pub(super) const BAND: RGBColor = RGBColor(245, 245, 245);

pub(super) fn verdict_fill(v: Verdict) -> RGBColor {
    match v {
        Verdict::Reproduced => REPRODUCED,
        Verdict::NotReproduced => NOT_REPRODUCED,
        Verdict::Inconclusive => INCONCLUSIVE,
        Verdict::NoData => WHITE,
    }
}

/// Around every picture, in SVG pixels.
pub(super) const MARGIN: i32 = 18;
/// No narrower than a figure's legend and heading need.
pub(super) const MIN_WIDTH: i32 = 720;
/// Row and column labels; small, since there are dozens of each.
pub(super) const LABEL_SIZE: f64 = 13.0;
/// Longest a row label or a column heading may be before it is cut short with "…".
pub(super) const ROW_LABEL_MAX: u32 = 320;
pub(super) const COLUMN_LABEL_MAX: u32 = 260;
/// The legend's row under the grid.
pub(super) const LEGEND_GAP: i32 = 16;
pub(super) const LEGEND_HEIGHT: i32 = 18;
pub(super) const SWATCH: i32 = 14;

/// The names in the order they first appear.
pub(super) fn first_appearance<'a>(names: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut seen: Vec<&str> = Vec::new();
    for n in names {
        if !seen.contains(&n) {
            seen.push(n);
        }
    }
    seen
}

/// `text`, cut short with an ellipsis to be no wider than `width`.
pub(super) fn fit(f: &FontDesc<'_>, text: &str, width: u32) -> String {
    if text_width(f, text) <= width {
        return text.to_string();
    }
    let mut chars: Vec<char> = text.chars().collect();
    while chars.pop().is_some() {
        let cut = format!("{}\u{2026}", chars.iter().collect::<String>().trim_end());
        if text_width(f, &cut) <= width {
            return cut;
        }
    }
    "\u{2026}".to_string()
}

/// The widest of `labels` at `f`, no wider than `max`.
pub(super) fn widest(f: &FontDesc<'_>, labels: &[String], max: u32) -> i32 {
    labels
        .iter()
        .map(|l| text_width(f, l))
        .max()
        .unwrap_or(0)
        .min(max) as i32
}

/// Checks a grid's side against [`MAX_SIDE`].
pub(super) fn check_side(n: usize, what: &str) -> Result<(), String> {
    if n > MAX_SIDE {
        return Err(format!(
            "{n} {what} are too many to draw (at most {MAX_SIDE})"
        ));
    }
    Ok(())
}

/// What a legend item shows beside its label.
#[derive(Clone, Copy, Debug)]
pub(super) enum Sample {
    Square(Verdict),
    /// An interval's bar and dot in its colour.
    Interval(RGBColor),
    /// The zero line, upright as it is drawn in the chart.
    Zero,
}

/// A legend of one centred row from `top` down (in the backend's pixels).
pub(super) fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    items: &[(Sample, String)],
    top: i32,
    sc: Scale,
) -> Result<(), String> {
    let legend_font = font(15.0 * sc.0, false);
    let text_style = legend_font
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let sample_w = |s: Sample| match s {
        Sample::Square(_) | Sample::Zero => sc.px(SWATCH as f64),
        Sample::Interval(_) => sc.px(28.0),
    };
    let (pad, gap) = (sc.px(6.0), sc.px(24.0));
    let item_w =
        |(s, label): &(Sample, String)| sample_w(*s) + pad + text_width(&legend_font, label) as i32;
    let total = items.iter().map(item_w).sum::<i32>() + gap * (items.len() as i32 - 1).max(0);
    let mut x = (root.dim_in_pixel().0 as i32 - total) / 2;
    let mid = top + sc.px(LEGEND_HEIGHT as f64) / 2;
    for item in items {
        let (sample, label) = item;
        let w = sample_w(*sample);
        match *sample {
            Sample::Square(v) => {
                let side = sc.px(SWATCH as f64);
                draw_square(root, (x, mid - side / 2), side, v, sc)?;
            }
            Sample::Interval(colour) => {
                root.draw(&PathElement::new(
                    vec![(x, mid), (x + w, mid)],
                    colour.stroke_width(sc.stroke(2.0)),
                ))
                .map_err(err)?;
                root.draw(&Circle::new((x + w / 2, mid), sc.px(3.5), colour.filled()))
                    .map_err(err)?;
            }
            Sample::Zero => {
                let half = sc.px(SWATCH as f64) / 2;
                root.draw(&PathElement::new(
                    vec![(x + half, mid - half), (x + half, mid + half)],
                    zero_style(sc),
                ))
                .map_err(err)?;
            }
        }
        root.draw_text(label, &text_style, (x + w + pad, mid))
            .map_err(err)?;
        x += item_w(item) + gap;
    }
    Ok(())
}

/// Far beyond the readings search (~40 by ~35), short of a PNG of hundreds of megabytes.
pub(super) const MAX_SIDE: usize = 200;

/// A verdict's square, `side` pixels, its top left corner at `corner`.
pub(super) fn draw_square<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    side: i32,
    v: Verdict,
    sc: Scale,
) -> Result<(), String> {
    let square = [(x, y), (x + side, y + side)];
    root.draw(&Rectangle::new(square, verdict_fill(v).filled()))
        .map_err(err)?;
    if v == Verdict::NoData {
        root.draw(&Rectangle::new(
            square,
            NO_DATA_EDGE.stroke_width(sc.stroke(1.0)),
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// Column headings written upwards from just above the grid's top `y0`, each centred
/// on its column (at `centre_x`, in SVG pixels).
pub(super) fn draw_column_labels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    labels: &[String],
    centre_x: impl Fn(usize) -> i32,
    y0: i32,
    sc: Scale,
) -> Result<(), String> {
    let at = |v: i32| sc.px(v as f64);
    let style = font(LABEL_SIZE * sc.0, false)
        .transform(FontTransform::Rotate270)
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (j, label) in labels.iter().enumerate() {
        root.draw_text(label, &style, (at(centre_x(j)), at(y0 - 6)))
            .map_err(err)?;
    }
    Ok(())
}

/// Row labels right-aligned just left of the grid's left edge `x0`, each centred on its
/// row (at `centre_y`, in SVG pixels).
pub(super) fn draw_row_labels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    labels: &[String],
    centre_y: impl Fn(usize) -> i32,
    x0: i32,
    sc: Scale,
) -> Result<(), String> {
    let at = |v: i32| sc.px(v as f64);
    let style = font(LABEL_SIZE * sc.0, false)
        .color(&BLACK)
        .pos(Pos::new(HPos::Right, VPos::Center));
    for (i, label) in labels.iter().enumerate() {
        root.draw_text(label, &style, (at(x0 - 8), at(centre_y(i))))
            .map_err(err)?;
    }
    Ok(())
}
