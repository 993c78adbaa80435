//! The readings search drawn: its verdicts as a heat map, its main effects as a grid of intervals.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontTransform};
use serde::{Deserialize, Serialize};

use super::scoring::Held;
use crate::analysis::claims::Verdict;
use crate::pictures::axes::{decimals, nice_step, tick_label};
use crate::pictures::heading::Heading;
use crate::pictures::png::{draw_png, PNG_SCALE};
use crate::pictures::style::{zero_style, Scale};
use crate::pictures::svg::{annotate_svg, data_json, draw_svg};
use crate::pictures::text::{font, register_fonts, text_width};
use crate::pictures::{err, write_pictures, PlotError};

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
const VERDICTS: [Verdict; 4] = [
    Verdict::Reproduced,
    Verdict::NotReproduced,
    Verdict::Inconclusive,
    Verdict::NoData,
];

/// A verdict in a picture's data as the claims report names it (`"not_reproduced"`),
/// read back by matching that very name, so the two cannot drift apart.
mod verdict_name {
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
const REPRODUCED: RGBColor = RGBColor(0, 158, 115);
const NOT_REPRODUCED: RGBColor = RGBColor(213, 94, 0);
/// Grey, not a hue: an inconclusive verdict says nothing either way.
const INCONCLUSIVE: RGBColor = RGBColor(190, 190, 190);
/// A cell with no data is white, outlined so it still shows as a cell.
const NO_DATA_EDGE: RGBColor = RGBColor(175, 175, 175);
/// An interval wholly above zero, wholly below, or across it.
const ABOVE: RGBColor = RGBColor(0, 114, 178);
const BELOW: RGBColor = NOT_REPRODUCED;
const ACROSS: RGBColor = RGBColor(150, 150, 150);
const SEPARATOR: RGBColor = RGBColor(70, 70, 70);
const RULE: RGBColor = RGBColor(222, 222, 222);
const BAND: RGBColor = RGBColor(245, 245, 245);

fn verdict_fill(v: Verdict) -> RGBColor {
    match v {
        Verdict::Reproduced => REPRODUCED,
        Verdict::NotReproduced => NOT_REPRODUCED,
        Verdict::Inconclusive => INCONCLUSIVE,
        Verdict::NoData => WHITE,
    }
}

/// Around every picture, in SVG pixels.
const MARGIN: i32 = 18;
/// No narrower than a figure's legend and heading need.
const MIN_WIDTH: i32 = 720;
/// Row and column labels; small, since there are dozens of each.
const LABEL_SIZE: f64 = 13.0;
/// Longest a row label or a column heading may be before it is cut short with "…".
const ROW_LABEL_MAX: u32 = 320;
const COLUMN_LABEL_MAX: u32 = 260;
/// The legend's row under the grid.
const LEGEND_GAP: i32 = 16;
const LEGEND_HEIGHT: i32 = 18;
const SWATCH: i32 = 14;

/// A heat map's cell pitch and the square drawn in it: ~40 readings by ~35 claims comes
/// to about 700 by 650 pixels of grid, every label still a readable 13 pixels.
const PITCH: i32 = 18;
const SQUARE: i32 = 16;
/// The space between the calibration and the held-out columns, the separator in it.
const GROUP_GAP: i32 = 14;
const GROUP_HEIGHT: i32 = 22;
/// Far beyond the readings search (~40 by ~35), short of a PNG of hundreds of megabytes.
const MAX_SIDE: usize = 200;

/// The names in the order they first appear.
fn first_appearance<'a>(names: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut seen: Vec<&str> = Vec::new();
    for n in names {
        if !seen.contains(&n) {
            seen.push(n);
        }
    }
    seen
}

/// `text`, cut short with an ellipsis to be no wider than `width`.
fn fit(f: &FontDesc<'_>, text: &str, width: u32) -> String {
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
fn widest(f: &FontDesc<'_>, labels: &[String], max: u32) -> i32 {
    labels
        .iter()
        .map(|l| text_width(f, l))
        .max()
        .unwrap_or(0)
        .min(max) as i32
}

/// Checks a grid's side against [`MAX_SIDE`].
fn check_side(n: usize, what: &str) -> Result<(), String> {
    if n > MAX_SIDE {
        return Err(format!(
            "{n} {what} are too many to draw (at most {MAX_SIDE})"
        ));
    }
    Ok(())
}

/// The verdicts as a grid: readings down, claims across with the calibration claims
/// first, each group in the order its claims first appear.
struct VerdictGrid<'a> {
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
struct HeatLayout {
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
fn draw_heat_map<DB: DrawingBackend>(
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
fn draw_groups<DB: DrawingBackend>(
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

/// Column headings written upwards from just above the grid's top `y0`, each centred
/// on its column (at `centre_x`, in SVG pixels).
fn draw_column_labels<DB: DrawingBackend>(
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
fn draw_row_labels<DB: DrawingBackend>(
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

/// A verdict's square, `side` pixels, its top left corner at `corner`.
fn draw_square<DB: DrawingBackend>(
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

/// What a legend item shows beside its label.
#[derive(Clone, Copy, Debug)]
enum Sample {
    Square(Verdict),
    /// An interval's bar and dot in its colour.
    Interval(RGBColor),
    /// The zero line, upright as it is drawn in the chart.
    Zero,
}

/// A legend of one centred row from `top` down (in the backend's pixels).
fn draw_legend<DB: DrawingBackend>(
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

/// The main-effects chart's column width and row height: ~20 claims across and ~15
/// options down come to about 1,500 by 330 pixels of grid.
const COLUMN: i32 = 72;
const ROW: i32 = 22;
/// Kept clear inside a column at either end of its scale.
const INNER: i32 = 6;
/// Far beyond the search (~15 options by ~20 claims), short of an enormous PNG.
const MAX_EFFECT_SIDE: usize = 100;

/// One column's scale: round ends with zero between them, and the decimals to name them.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ColumnScale {
    lo: f64,
    hi: f64,
    decimals: usize,
}

impl ColumnScale {
    /// The scale that holds every effect and interval end of `values`, and zero.
    fn of(values: impl Iterator<Item = f64>) -> ColumnScale {
        let (lo, hi) = values.fold((0f64, 0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let (lo, hi) = if hi > lo { (lo, hi) } else { (-1.0, 1.0) };
        let step = nice_step(hi - lo, 4.0);
        ColumnScale {
            lo: (lo / step).floor() * step,
            hi: (hi / step).ceil() * step,
            decimals: decimals(step),
        }
    }

    /// Where `v` sits across a column whose left edge is `x`, in SVG pixels.
    fn x(&self, x: i32, v: f64) -> f64 {
        let t = (v - self.lo) / (self.hi - self.lo);
        x as f64 + INNER as f64 + t * (COLUMN - 2 * INNER) as f64
    }
}

/// The effects as a grid: options down, claims across, each in first-appearance order.
struct EffectGrid<'a> {
    options: Vec<&'a str>,
    claims: Vec<&'a str>,
    scales: Vec<ColumnScale>,
    /// Each effect with its row and column.
    placed: Vec<(usize, usize, &'a MainEffect)>,
}

impl<'a> EffectGrid<'a> {
    fn of(effects: &'a [MainEffect]) -> Result<EffectGrid<'a>, String> {
        if effects.is_empty() {
            return Err("no main effects to draw: the chart needs at least one effect".to_string());
        }
        for e in effects {
            let name = || format!("the effect of '{}' on claim '{}'", e.option, e.claim);
            if ![e.effect, e.low, e.high].iter().all(|v| v.is_finite()) {
                return Err(format!("{} is not a finite number", name()));
            }
            if e.low > e.high {
                return Err(format!(
                    "{} has its interval backwards ({} > {})",
                    name(),
                    e.low,
                    e.high
                ));
            }
        }
        let options = first_appearance(effects.iter().map(|e| e.option.as_str()));
        let claims = first_appearance(effects.iter().map(|e| e.claim.as_str()));
        for (n, what) in [(options.len(), "options"), (claims.len(), "claims")] {
            if n > MAX_EFFECT_SIDE {
                return Err(format!(
                    "{n} {what} are too many to draw (at most {MAX_EFFECT_SIDE})"
                ));
            }
        }
        let mut placed: Vec<(usize, usize, &MainEffect)> = Vec::new();
        for e in effects {
            let i = options.iter().position(|o| *o == e.option).unwrap_or(0);
            let j = claims.iter().position(|c| *c == e.claim).unwrap_or(0);
            if placed.iter().any(|&(a, b, _)| (a, b) == (i, j)) {
                return Err(format!(
                    "option '{}' has two effects on claim '{}'",
                    e.option, e.claim
                ));
            }
            placed.push((i, j, e));
        }
        let scales = (0..claims.len())
            .map(|j| {
                ColumnScale::of(
                    placed
                        .iter()
                        .filter(|p| p.1 == j)
                        .flat_map(|p| [p.2.effect, p.2.low, p.2.high]),
                )
            })
            .collect();
        Ok(EffectGrid {
            options,
            claims,
            scales,
            placed,
        })
    }
}

/// An interval's colour: which side of zero it lies on, if it excludes zero.
fn side_of_zero(e: &MainEffect) -> RGBColor {
    if e.low > 0.0 {
        ABOVE
    } else if e.high < 0.0 {
        BELOW
    } else {
        ACROSS
    }
}

/// Where a main-effects chart's parts sit, in SVG pixels (see [`HeatLayout`]).
struct EffectLayout {
    size: (u32, u32),
    heading: Heading,
    option_labels: Vec<String>,
    claim_labels: Vec<String>,
    x0: i32,
    y0: i32,
}

impl EffectLayout {
    fn of(title: &str, g: &EffectGrid<'_>) -> Result<EffectLayout, String> {
        register_fonts()?;
        let label_font = font(LABEL_SIZE, false);
        let option_labels: Vec<String> = g
            .options
            .iter()
            .map(|o| fit(&label_font, o, ROW_LABEL_MAX))
            .collect();
        // Each heading names its column's scale, since every column has its own.
        let claim_labels: Vec<String> = g
            .claims
            .iter()
            .zip(&g.scales)
            .map(|(c, s)| {
                let range = format!(
                    "  ({} to {})",
                    tick_label(s.lo, s.decimals),
                    tick_label(s.hi, s.decimals)
                );
                let room = COLUMN_LABEL_MAX.saturating_sub(text_width(&label_font, &range));
                format!("{}{range}", fit(&label_font, c, room))
            })
            .collect();
        let label_w = widest(&label_font, &option_labels, ROW_LABEL_MAX);
        let header_h = widest(&label_font, &claim_labels, COLUMN_LABEL_MAX) + 8;
        let content_w = label_w + 8 + g.claims.len() as i32 * COLUMN;
        let width = (content_w + 2 * MARGIN).max(MIN_WIDTH);
        let subtitle = vec![
            format!(
                "{} options (rows) \u{d7} {} claims (columns)",
                g.options.len(),
                g.claims.len()
            ),
            "dot: an option's main effect on the claim's statistic; bar: its interval".to_string(),
            "each column on its own scale, named in its heading".to_string(),
        ];
        let heading = Heading::new(title, &subtitle, Scale(1.0), (width - 2 * MARGIN) as u32);
        let y0 = MARGIN + heading.height(Scale(1.0)) + header_h;
        let height = y0 + g.options.len() as i32 * ROW + LEGEND_GAP + LEGEND_HEIGHT + MARGIN;
        Ok(EffectLayout {
            size: (width as u32, height as u32),
            heading,
            option_labels,
            claim_labels,
            x0: (width - content_w) / 2 + label_w + 8,
            y0,
        })
    }

    fn col_x(&self, j: usize) -> i32 {
        self.x0 + j as i32 * COLUMN
    }

    fn row_y(&self, i: usize) -> i32 {
        self.y0 + i as i32 * ROW
    }
}

/// Draws the main-effects chart on any backend, every length times `sc`: banded rows,
/// ruled columns, each column's zero line, then every interval with its dot.
fn draw_effects<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    g: &EffectGrid<'_>,
    lay: &EffectLayout,
    sc: Scale,
) -> Result<(), String> {
    let at = |v: i32| sc.px(v as f64);
    let atf = |v: f64| (v * sc.0).round() as i32;
    root.fill(&WHITE).map_err(err)?;
    lay.heading.draw(root, at(MARGIN), sc)?;
    let (right, bottom) = (lay.col_x(g.claims.len()), lay.row_y(g.options.len()));
    for i in (1..g.options.len()).step_by(2) {
        root.draw(&Rectangle::new(
            [
                (at(lay.x0), at(lay.row_y(i))),
                (at(right), at(lay.row_y(i + 1))),
            ],
            BAND.filled(),
        ))
        .map_err(err)?;
    }
    for j in 0..=g.claims.len() {
        let x = at(lay.col_x(j));
        root.draw(&PathElement::new(
            vec![(x, at(lay.y0)), (x, at(bottom))],
            RULE.stroke_width(sc.stroke(1.0)),
        ))
        .map_err(err)?;
    }
    for (j, s) in g.scales.iter().enumerate() {
        let x = atf(s.x(lay.col_x(j), 0.0));
        root.draw(&PathElement::new(
            vec![(x, at(lay.y0)), (x, at(bottom))],
            zero_style(sc),
        ))
        .map_err(err)?;
    }
    draw_column_labels(
        root,
        &lay.claim_labels,
        |j| lay.col_x(j) + COLUMN / 2,
        lay.y0,
        sc,
    )?;
    draw_row_labels(
        root,
        &lay.option_labels,
        |i| lay.row_y(i) + ROW / 2,
        lay.x0,
        sc,
    )?;
    for &(i, j, e) in &g.placed {
        let (s, x) = (g.scales[j], lay.col_x(j));
        let y = at(lay.row_y(i)) + at(ROW) / 2;
        let colour = side_of_zero(e);
        root.draw(&PathElement::new(
            vec![(atf(s.x(x, e.low)), y), (atf(s.x(x, e.high)), y)],
            colour.stroke_width(sc.stroke(2.0)),
        ))
        .map_err(err)?;
        root.draw(&Circle::new(
            (atf(s.x(x, e.effect)), y),
            sc.px(3.5),
            colour.filled(),
        ))
        .map_err(err)?;
    }
    let items = [
        (Sample::Interval(ABOVE), "interval above 0".to_string()),
        (Sample::Interval(BELOW), "interval below 0".to_string()),
        (Sample::Interval(ACROSS), "interval includes 0".to_string()),
        (Sample::Zero, "zero".to_string()),
    ];
    draw_legend(root, &items, at(bottom + LEGEND_GAP), sc)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The options' main effects as SVG text; its `<desc>` holds them as a JSON array of
/// [`MainEffect`]s, in the order given.
///
/// A grid of intervals (options down, claims across, a dot and its bar in each cell)
/// rather than a matrix coloured by effect over half-width: the claims' statistics have
/// different units, so each column keeps its own scale and zero line, and within it an
/// effect's size and its uncertainty stay two lengths to read, where one colour would
/// fold them together. Its colour only says on which side of zero an interval lies,
/// so the effects that matter still stand out across ~15 options by ~20 claims.
pub fn effects_svg(title: &str, effects: &[MainEffect]) -> Result<String, String> {
    let g = EffectGrid::of(effects)?;
    let lay = EffectLayout::of(title, &g)?;
    let svg = draw_svg(lay.size, |root| draw_effects(root, &g, &lay, Scale(1.0)))?;
    Ok(annotate_svg(&svg, title, &data_json(effects)?))
}

/// The main-effects chart as PNG bytes, [`PNG_SCALE`] times its SVG.
pub fn effects_png(title: &str, effects: &[MainEffect]) -> Result<Vec<u8>, String> {
    let g = EffectGrid::of(effects)?;
    let lay = EffectLayout::of(title, &g)?;
    let (w, h) = lay.size;
    draw_png((w * PNG_SCALE, h * PNG_SCALE), |root| {
        draw_effects(root, &g, &lay, Scale(PNG_SCALE as f64))
    })
}

/// Draws both figures of the readings search into `dir` as `readings.svg`,
/// `readings.png`, `effects.svg` and `effects.png`, all or none; either input empty is
/// an error, naming the file it would have drawn.
pub fn write_readings_pictures(
    dir: &Path,
    cells: &[VerdictCell],
    effects: &[MainEffect],
) -> Result<Vec<PathBuf>, PlotError> {
    const HEAT_TITLE: &str = "Readings: each reading's verdict on every claim";
    const EFFECTS_TITLE: &str = "Readings: each option's main effect on every claim";
    let drawn = |name: &str, bytes: Result<Vec<u8>, String>| {
        let path = dir.join(name);
        bytes
            .map(|b| (path.clone(), b))
            .map_err(|m| PlotError::draw(&path, m))
    };
    let files = vec![
        drawn(
            "readings.svg",
            heat_map_svg(HEAT_TITLE, cells).map(String::into_bytes),
        )?,
        drawn("readings.png", heat_map_png(HEAT_TITLE, cells))?,
        drawn(
            "effects.svg",
            effects_svg(EFFECTS_TITLE, effects).map(String::into_bytes),
        )?,
        drawn("effects.png", effects_png(EFFECTS_TITLE, effects))?,
    ];
    write_pictures(&files)?;
    Ok(files.into_iter().map(|(p, _)| p).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(reading: &str, claim: &str, held: Held, verdict: Verdict) -> VerdictCell {
        VerdictCell {
            reading: reading.to_string(),
            claim: claim.to_string(),
            held,
            verdict,
        }
    }

    /// Three readings by four claims, given with the held-out claims first and
    /// interleaved, so a drawing that kept the given order would put them first.
    fn cells() -> Vec<VerdictCell> {
        use Held::{Calibration as C, Validation as V};
        use Verdict::{Inconclusive as I, NoData as D, NotReproduced as N, Reproduced as R};
        let verdicts = [[R, N, I, D], [N, N, R, R], [D, I, N, R]];
        let claims = [("v1", V), ("c1", C), ("v2", V), ("c2", C)];
        let mut out = Vec::new();
        for (r, row) in verdicts.iter().enumerate() {
            for ((claim, held), v) in claims.iter().zip(row) {
                out.push(cell(&format!("reading {r}"), claim, *held, *v));
            }
        }
        out
    }

    fn hex(c: RGBColor) -> String {
        format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
    }

    fn number(n: roxmltree::Node<'_, '_>, name: &str) -> f64 {
        n.attribute(name).unwrap().parse().unwrap()
    }

    /// The filled squares of a heat map's grid as (x, y, fill): every rect of a
    /// cell's size (the legend's swatches are smaller).
    fn squares(svg: &str) -> Vec<(f64, f64, String)> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("rect"))
            .filter(|n| n.attribute("fill") != Some("none"))
            .filter(|n| number(*n, "width") == SQUARE as f64)
            .map(|n| {
                let fill = n.attribute("fill").unwrap().to_uppercase();
                (number(n, "x"), number(n, "y"), fill)
            })
            .collect()
    }

    /// The x of each text element with the given content.
    fn text_x(svg: &str, text: &str) -> Vec<f64> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some(text))
            .map(|n| number(n, "x"))
            .collect()
    }

    fn desc(svg: &str) -> String {
        let doc = roxmltree::Document::parse(svg).unwrap();
        let d = doc
            .descendants()
            .find(|n| n.has_tag_name("desc") && n.attribute("id") == Some(crate::pictures::DATA_ID))
            .unwrap();
        d.text().unwrap().to_string()
    }

    /// One square per cell, in the verdict's colour, readings down in their order and
    /// the calibration claims (c1, c2) left of the held-out ones (v1, v2).
    #[test]
    fn heat_map_draws_a_square_per_cell_calibration_first() {
        let svg = heat_map_svg("T", &cells()).unwrap();
        let mut sq = squares(&svg);
        assert_eq!(sq.len(), 12, "{sq:?}");
        sq.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.total_cmp(&b.0)));
        let drawn: Vec<Vec<String>> = sq
            .chunks(4)
            .map(|r| r.iter().map(|s| s.2.clone()).collect())
            .collect();
        // Columns c1, c2, v1, v2, from the given [v1, c1, v2, c2].
        let (r, n, i, d) = (
            hex(REPRODUCED),
            hex(NOT_REPRODUCED),
            hex(INCONCLUSIVE),
            hex(WHITE),
        );
        let want = vec![
            vec![n.clone(), d.clone(), r.clone(), i.clone()],
            vec![n.clone(), r.clone(), n.clone(), r.clone()],
            vec![i.clone(), r.clone(), d.clone(), n.clone()],
        ];
        assert_eq!(drawn, want);
        // Each row's squares share a y, rows going down.
        for row in sq.chunks(4) {
            assert!(row.iter().all(|s| s.1 == row[0].1));
        }
        assert!(sq[0].1 < sq[4].1 && sq[4].1 < sq[8].1);
        // The column labels say the same order, and the groups are named.
        let x = |t: &str| text_x(&svg, t)[0];
        assert!(x("c1") < x("c2") && x("c2") < x("v1") && x("v1") < x("v2"));
        assert!(x("calibration") < x("held out"));
        let y = |t: &str| {
            let doc = roxmltree::Document::parse(&svg).unwrap();
            let n = doc
                .descendants()
                .find(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some(t))
                .unwrap();
            number(n, "y")
        };
        assert!(y("reading 0") < y("reading 1") && y("reading 1") < y("reading 2"));
        // The separator runs between c2's column and v1's.
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let seps: Vec<f64> = doc
            .descendants()
            .filter(|n| {
                n.has_tag_name("polyline") && n.attribute("stroke") == Some(&*hex(SEPARATOR))
            })
            .map(|n| {
                let p = n.attribute("points").unwrap();
                p.split([',', ' ']).next().unwrap().parse().unwrap()
            })
            .collect();
        assert_eq!(seps.len(), 1, "{seps:?}");
        let (c2_right, v1_left) = (sq[1].0 + SQUARE as f64, sq[2].0);
        assert!(c2_right < seps[0] && seps[0] < v1_left, "{seps:?}");
        // The legend names every verdict.
        for v in VERDICTS {
            assert_eq!(text_x(&svg, &v.to_string()).len(), 1, "{v}");
        }
    }

    #[test]
    fn no_data_cells_are_outlined_and_missing_cells_left_blank() {
        let mut c = cells();
        c.remove(5); // reading 1 on c1
        let svg = heat_map_svg("T", &c).unwrap();
        assert_eq!(squares(&svg).len(), 11);
        assert!(svg.contains("blank: not judged"), "{svg}");
        let outlines = svg
            .split("<rect")
            .filter(|r| r.contains(&format!("stroke=\"{}\"", hex(NO_DATA_EDGE))))
            .count();
        // Two no-data cells and the legend's swatch.
        assert_eq!(outlines, 3);
    }

    #[test]
    fn the_desc_carries_the_cells_as_given() {
        let c = cells();
        let svg = heat_map_svg("Readings & <verdicts>", &c).unwrap();
        let back: Vec<VerdictCell> = serde_json::from_str(&desc(&svg)).unwrap();
        assert_eq!(back, c);
        assert!(desc(&svg).contains("\"verdict\":\"not_reproduced\""));
        assert!(desc(&svg).contains("\"held\":\"validation\""));
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let title = doc.descendants().find(|n| n.has_tag_name("title")).unwrap();
        assert_eq!(title.text(), Some("Readings & <verdicts>"));
    }

    /// A PNG of the same size as the SVG, scaled, with the verdicts' colours in it,
    /// and the same bytes every time.
    fn png_pixels(png: &[u8]) -> ((u32, u32), Vec<u8>) {
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let mut reader = png::Decoder::new(std::io::Cursor::new(png))
            .read_info()
            .unwrap();
        let size = (reader.info().width, reader.info().height);
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buf).unwrap();
        (size, buf)
    }

    fn has_colour(rgb: &[u8], c: RGBColor) -> bool {
        rgb.chunks(3).any(|p| p == [c.0, c.1, c.2])
    }

    fn svg_size(svg: &str) -> (u32, u32) {
        let doc = roxmltree::Document::parse(svg).unwrap();
        let root = doc.root_element();
        (number(root, "width") as u32, number(root, "height") as u32)
    }

    #[test]
    fn heat_map_png_decodes_and_both_are_the_same_each_time() {
        let c = cells();
        let png = heat_map_png("T", &c).unwrap();
        let ((w, h), rgb) = png_pixels(&png);
        let (sw, sh) = svg_size(&heat_map_svg("T", &c).unwrap());
        assert_eq!((w, h), (sw * PNG_SCALE, sh * PNG_SCALE));
        for colour in [REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE] {
            assert!(has_colour(&rgb, colour), "{colour:?}");
        }
        assert!(rgb.iter().any(|&b| b < 64), "text was drawn");
        assert_eq!(png, heat_map_png("T", &c).unwrap());
        assert_eq!(
            heat_map_svg("T", &c).unwrap(),
            heat_map_svg("T", &c).unwrap()
        );
    }

    #[test]
    fn the_picture_grows_with_the_readings_and_claims() {
        let mut many = Vec::new();
        for r in 0..40 {
            for k in 0..35 {
                let held = if k < 20 {
                    Held::Calibration
                } else {
                    Held::Validation
                };
                let reading = format!("rgc_goal=first credit_for=answers #{r}");
                many.push(cell(
                    &reading,
                    &format!("claim {k}"),
                    held,
                    VERDICTS[(r + k) % 4],
                ));
            }
        }
        let big = svg_size(&heat_map_svg("T", &many).unwrap());
        let small = svg_size(&heat_map_svg("T", &cells()).unwrap());
        assert!(
            big.0 >= 35 * PITCH as u32 && big.1 >= 40 * PITCH as u32,
            "{big:?}"
        );
        assert!(big.0 > small.0 && big.1 > small.1);
        assert_eq!(squares(&heat_map_svg("T", &many).unwrap()).len(), 40 * 35);
    }

    #[test]
    fn bad_heat_maps_are_errors_not_panics() {
        assert!(heat_map_svg("T", &[]).unwrap_err().contains("no verdicts"));
        assert!(heat_map_png("T", &[]).unwrap_err().contains("no verdicts"));
        let mut c = cells();
        c.push(cell("reading 0", "c1", Held::Validation, Verdict::NoData));
        assert_eq!(
            heat_map_svg("T", &c).unwrap_err(),
            "claim 'c1' is both a calibration and a held-out claim"
        );
        let mut c = cells();
        c.push(c[1].clone());
        assert_eq!(
            heat_map_svg("T", &c).unwrap_err(),
            "reading 'reading 0' has two verdicts on claim 'c1'"
        );
        // One group only, one cell, a name far too long: still drawn, no separator.
        let one = vec![cell(
            &"x".repeat(300),
            "c",
            Held::Validation,
            Verdict::Reproduced,
        )];
        let svg = heat_map_svg("T", &one).unwrap();
        assert!(!svg.contains(&hex(SEPARATOR)));
        assert_eq!(text_x(&svg, "held out").len(), 1);
        assert!(text_x(&svg, "calibration").is_empty());
    }

    fn effect(option: &str, claim: &str, effect: f64, low: f64, high: f64) -> MainEffect {
        MainEffect {
            option: option.to_string(),
            claim: claim.to_string(),
            effect,
            low,
            high,
        }
    }

    /// Claim A: one interval above zero, one across it; claim B: one below.
    fn effects() -> Vec<MainEffect> {
        vec![
            effect("rgc-goal", "A", 2.0, 1.0, 3.0),
            effect("credit-for", "A", 0.5, -1.0, 2.0),
            effect("rgc-goal", "B", -20.0, -30.0, -10.0),
        ]
    }

    /// The polylines of `colour` as (x0, y0, x1, y1).
    fn lines(svg: &str, colour: RGBColor) -> Vec<(f64, f64, f64, f64)> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(&*hex(colour)))
            .map(|n| {
                let v: Vec<f64> = n
                    .attribute("points")
                    .unwrap()
                    .split([',', ' '])
                    .filter(|s| !s.is_empty())
                    .map(|s| s.parse().unwrap())
                    .collect();
                (v[0], v[1], v[2], v[3])
            })
            .collect()
    }

    #[test]
    fn effects_draw_one_interval_each_and_a_zero_line_per_claim() {
        let svg = effects_svg("E", &effects()).unwrap();
        // Each colour has one sample in the legend too, the last drawn.
        let bars = |c| {
            let mut l = lines(&svg, c);
            l.pop();
            l
        };
        let (above, across, below) = (bars(ABOVE), bars(ACROSS), bars(BELOW));
        assert_eq!((above.len(), across.len(), below.len()), (1, 1, 1));
        // Two rows: rgc-goal above credit-for.
        assert_eq!(above[0].1, below[0].1);
        assert!(above[0].1 < across[0].1);
        // The zero lines: upright, one per claim, in their column.
        let zero: Vec<_> = lines(&svg, RGBColor(70, 70, 70))
            .into_iter()
            .filter(|l| l.0 == l.2 && l.1 != l.3)
            .collect();
        let legend_zero = 1;
        assert_eq!(zero.len(), 2 + legend_zero, "{zero:?}");
        let (za, zb) = (zero[0].0, zero[1].0);
        assert!(za < above[0].0, "A's zero is left of an interval above it");
        assert!(
            across[0].0 < za && za < across[0].2,
            "and inside one across it"
        );
        assert!(zb > below[0].2, "B's zero is right of an interval below it");
        // A's bar is twice as long for the interval twice as wide.
        let len = |l: &(f64, f64, f64, f64)| l.2 - l.0;
        assert!((len(&across[0]) - 1.5 * len(&above[0])).abs() <= 1.0);
        // Each dot sits on its bar, at its effect.
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let dots: Vec<(f64, f64)> = doc
            .descendants()
            .filter(|n| n.has_tag_name("circle"))
            .map(|n| (number(n, "cx"), number(n, "cy")))
            .collect();
        assert_eq!(dots.len(), 3 + 3, "three effects and three legend samples");
        let mid = (above[0].0 + above[0].2) / 2.0;
        assert!(dots
            .iter()
            .any(|&(x, y)| (x - mid).abs() <= 1.0 && y == above[0].1));
        // Each heading names its column's scale.
        let text: String = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .filter_map(|n| n.text())
            .collect();
        assert!(text.contains("A  (\u{2212}1 to 3)"), "{text}");
        assert!(text.contains("B  (\u{2212}30 to 0)"), "{text}");
    }

    #[test]
    fn effects_carry_their_data_and_draw_the_same_each_time() {
        let e = effects();
        let svg = effects_svg("E", &e).unwrap();
        let back: Vec<MainEffect> = serde_json::from_str(&desc(&svg)).unwrap();
        assert_eq!(back, e);
        assert_eq!(svg, effects_svg("E", &e).unwrap());
        let png = effects_png("E", &e).unwrap();
        let ((w, h), rgb) = png_pixels(&png);
        let (sw, sh) = svg_size(&svg);
        assert_eq!((w, h), (sw * PNG_SCALE, sh * PNG_SCALE));
        for colour in [ABOVE, BELOW, ACROSS] {
            assert!(has_colour(&rgb, colour), "{colour:?}");
        }
        assert_eq!(png, effects_png("E", &e).unwrap());
    }

    #[test]
    fn bad_effects_are_errors_not_panics() {
        assert!(effects_svg("E", &[])
            .unwrap_err()
            .contains("no main effects"));
        assert!(effects_png("E", &[])
            .unwrap_err()
            .contains("no main effects"));
        let e = [effect("o", "c", f64::NAN, 0.0, 1.0)];
        assert_eq!(
            effects_svg("E", &e).unwrap_err(),
            "the effect of 'o' on claim 'c' is not a finite number"
        );
        let e = [effect("o", "c", 0.0, 1.0, -1.0)];
        assert!(effects_svg("E", &e).unwrap_err().contains("backwards"));
        let mut e = effects();
        e.push(e[0].clone());
        assert_eq!(
            effects_svg("E", &e).unwrap_err(),
            "option 'rgc-goal' has two effects on claim 'A'"
        );
        // All zero, or far apart in size: still drawn.
        assert!(effects_svg("E", &[effect("o", "c", 0.0, 0.0, 0.0)]).is_ok());
        let wide = [
            effect("o", "c", 1e300, -1e300, 1e301),
            effect("p", "c", 1e-300, 0.0, 1e-299),
        ];
        assert!(effects_png("E", &wide).is_ok());
    }

    #[test]
    fn column_scales_are_round_and_hold_zero() {
        let s = ColumnScale::of([1.0, 3.0, 2.0].into_iter());
        assert_eq!((s.lo, s.hi), (0.0, 3.0));
        let s = ColumnScale::of([-0.23, 0.41].into_iter());
        assert!(
            s.lo <= -0.23 && s.hi >= 0.41 && s.lo > -0.5 && s.hi < 0.75,
            "{s:?}"
        );
        assert_eq!(
            ColumnScale::of(std::iter::empty()),
            ColumnScale::of([0.0].into_iter())
        );
        assert_eq!(s.x(100, s.lo), (100 + INNER) as f64);
        assert_eq!(s.x(100, s.hi), (100 + COLUMN - INNER) as f64);
    }

    #[test]
    fn the_four_pictures_are_written_together_or_not_at_all() {
        let dir =
            std::env::temp_dir().join(format!("cooplearn-readings-unit-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let written = write_readings_pictures(&dir, &cells(), &effects()).unwrap();
        let names: Vec<String> = written
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            ["readings.svg", "readings.png", "effects.svg", "effects.png"]
        );
        assert!(written.iter().all(|p| p.parent() == Some(dir.as_path())));
        assert_eq!(
            std::fs::read_to_string(&written[0]).unwrap(),
            heat_map_svg("Readings: each reading's verdict on every claim", &cells()).unwrap()
        );
        png_pixels(&std::fs::read(&written[3]).unwrap());
        // No effects: an error naming the picture, and nothing new written.
        let other = dir.join("again");
        std::fs::create_dir_all(&other).unwrap();
        let e = write_readings_pictures(&other, &cells(), &[]).unwrap_err();
        assert_eq!(e.path(), other.join("effects.svg"));
        assert_eq!(std::fs::read_dir(&other).unwrap().count(), 0);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
