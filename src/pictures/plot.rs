//! Pictures of results: each figure table drawn as an SVG and a PNG the way a paper shows it, and a testbed drawn as the thesis's Figure 1.0 showed it.
//!
//! Everything is drawn in memory first and written through temporary files and renames,
//! so a failed run never leaves half a set of pictures behind. Text is drawn with the
//! DejaVu Sans bytes of the `dejavu` crate, so no system font is needed and a figure
//! looks the same on every machine.

use std::collections::HashMap;
use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontDesc, FontFamily, FontStyle};
use plotters_backend::{BackendColor, BackendCoord, DrawingErrorKind};
use serde::{Deserialize, Serialize};

use crate::experiments::experiment::{Figure, FigureKind, Metric, Param};
use crate::experiments::runner::{Manifest, MANIFEST};
use crate::experiments::tables::FigureRow;
use crate::model::testbed::{Colour, Heading, Testbed};

/// A figure's size in SVG pixels. The PNG is [`PNG_SCALE`] times larger, so lines and
/// text stay smooth when it is printed or shrunk into a page.
pub const FIGURE_SIZE: (u32, u32) = (900, 620);
/// How many PNG pixels one SVG pixel becomes.
pub const PNG_SCALE: u32 = 2;
/// The `id` of the `<desc>` element that carries a figure's numbers as JSON.
pub const DATA_ID: &str = "cooplearn-data";

/// Registered under a CSS font list, so the SVG names both the bundled face (for
/// measuring) and a generic fallback for viewers without DejaVu Sans.
const FONT: &str = "DejaVu Sans, sans-serif";

/// A picture that could not be drawn or written, and the file at fault.
#[derive(Debug)]
pub struct PlotError {
    pub path: PathBuf,
    pub message: String,
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for PlotError {}

fn at(path: &Path, message: impl Into<String>) -> PlotError {
    PlotError {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// One plotted point as the SVG records it, so a figure can be checked against its
/// table without reading pixels. An empty mean is a point that was not drawn.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DataPoint {
    pub series: String,
    pub x: f64,
    pub mean: Option<f64>,
    pub ci_low: Option<f64>,
    pub ci_high: Option<f64>,
}

/// What a drawing needs beyond the rows: the words around the numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureInfo {
    pub id: String,
    pub title: String,
    pub kind: FigureKind,
    pub x_label: String,
    pub y_label: String,
}

fn y_label(kind: FigureKind, metric: &str) -> String {
    match kind {
        FigureKind::Means => metric.to_string(),
        FigureKind::Increase => format!("increase in {metric}"),
    }
}

impl FigureInfo {
    /// From the manifest's figure: the thesis's caption and the axes' names with units.
    pub fn from_figure(f: &Figure) -> FigureInfo {
        FigureInfo {
            id: f.id.clone(),
            title: f.caption.clone(),
            kind: f.kind,
            x_label: f.x.label().to_string(),
            y_label: y_label(f.kind, f.metric.label()),
        }
    }

    /// From the rows alone, for a table whose figure no manifest describes: the kind
    /// shows in the baseline columns, and the columns name the parameter and metric.
    pub fn from_rows(rows: &[FigureRow], fallback_id: &str) -> FigureInfo {
        let id = rows
            .first()
            .map_or(fallback_id.to_string(), |r| r.figure.clone());
        let kind = if rows
            .iter()
            .any(|r| r.test.is_some() || r.n_baseline.is_some())
        {
            FigureKind::Increase
        } else {
            FigureKind::Means
        };
        let named = |s: &str| serde_json::Value::String(s.to_string());
        let x_label = rows.first().map_or("x".to_string(), |r| {
            serde_json::from_value::<Param>(named(&r.x_name))
                .map_or(r.x_name.clone(), |p| p.label().to_string())
        });
        let metric = rows.first().map_or("value".to_string(), |r| {
            serde_json::from_value::<Metric>(named(&r.metric))
                .map_or(r.metric.clone(), |m| m.label().to_string())
        });
        FigureInfo {
            title: format!("Figure {id}"),
            id,
            kind,
            x_label,
            y_label: y_label(kind, &metric),
        }
    }
}

/// The numbers of the rows, checked: x must be a number and every value finite, so
/// what is drawn is exactly what the table says. Faults name the table line (the
/// header is line 1), as the CSV reader's own messages do.
pub fn data_points(rows: &[FigureRow]) -> Result<Vec<DataPoint>, String> {
    rows.iter()
        .enumerate()
        .map(|(i, r)| {
            let line = i + 2;
            let x: f64 =
                r.x.trim()
                    .parse()
                    .ok()
                    .filter(|x: &f64| x.is_finite())
                    .ok_or_else(|| format!("line {line}: x '{}' is not a number", r.x))?;
            for (name, v) in [
                ("mean", r.mean),
                ("ci_low", r.ci_low),
                ("ci_high", r.ci_high),
            ] {
                if v.is_some_and(|v| !v.is_finite()) {
                    return Err(format!("line {line}: {name} is not a finite number"));
                }
            }
            Ok(DataPoint {
                series: r.series.clone(),
                x,
                mean: r.mean,
                ci_low: r.ci_low,
                ci_high: r.ci_high,
            })
        })
        .collect()
}

fn register_fonts() -> Result<(), String> {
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

fn font(size: f64, bold: bool) -> FontDesc<'static> {
    let style = if bold {
        FontStyle::Bold
    } else {
        FontStyle::Normal
    };
    FontDesc::new(FontFamily::Name(FONT), size, style)
}

fn text_width(f: &FontDesc<'_>, text: &str) -> u32 {
    f.box_size(text).map_or(0, |(w, _)| w)
}

/// Breaks text into lines no wider than `width`, at spaces.
fn wrap(f: &FontDesc<'_>, text: &str, width: u32) -> Vec<String> {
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

fn err<E: fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Colour-blind-safe (Okabe and Ito), and distinct in greyscale print through the markers.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Marker {
    Circle,
    Square,
    TriangleUp,
    Diamond,
    TriangleDown,
    Pentagon,
}

const MARKERS: [Marker; 6] = [
    Marker::Circle,
    Marker::Square,
    Marker::TriangleUp,
    Marker::Diamond,
    Marker::TriangleDown,
    Marker::Pentagon,
];

fn polygon(centre: (i32, i32), r: f64, corners: &[(f64, f64)]) -> Vec<(i32, i32)> {
    corners
        .iter()
        .map(|(dx, dy)| {
            (
                centre.0 + (dx * r).round() as i32,
                centre.1 + (dy * r).round() as i32,
            )
        })
        .collect()
}

/// Draws a marker at a pixel position: filled in the series colour with a white rim,
/// so it stays visible where bars and lines cross it.
fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    marker: Marker,
    centre: (i32, i32),
    r: f64,
    colour: RGBColor,
    s: f64,
) -> Result<(), String> {
    let rim = ShapeStyle {
        color: WHITE.to_rgba(),
        filled: false,
        stroke_width: s.round().max(1.0) as u32,
    };
    let fill = colour.filled();
    let shape = |rr: f64| -> Vec<(i32, i32)> {
        let h = 0.866;
        match marker {
            Marker::Circle => Vec::new(),
            Marker::Square => polygon(
                centre,
                rr * 0.85,
                &[(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)],
            ),
            Marker::TriangleUp => polygon(centre, rr * 1.4, &[(0.0, -1.0), (h, 0.5), (-h, 0.5)]),
            Marker::TriangleDown => polygon(centre, rr * 1.4, &[(0.0, 1.0), (h, -0.5), (-h, -0.5)]),
            Marker::Diamond => polygon(
                centre,
                rr * 1.2,
                &[(0.0, -1.0), (0.8, 0.0), (0.0, 1.0), (-0.8, 0.0)],
            ),
            Marker::Pentagon => {
                let corners: Vec<(f64, f64)> = (0..5)
                    .map(|i| {
                        let a = -std::f64::consts::FRAC_PI_2
                            + i as f64 * 2.0 * std::f64::consts::PI / 5.0;
                        (a.cos(), a.sin())
                    })
                    .collect();
                polygon(centre, rr * 1.1, &corners)
            }
        }
    };
    if marker == Marker::Circle {
        area.draw(&Circle::new(centre, r.round() as i32, fill))
            .map_err(err)?;
        area.draw(&Circle::new(centre, r.round() as i32, rim))
            .map_err(err)?;
    } else {
        let pts = shape(r);
        area.draw(&Polygon::new(pts.clone(), fill)).map_err(err)?;
        let mut closed = pts;
        if let Some(&first) = closed.first() {
            closed.push(first);
        }
        area.draw(&PathElement::new(closed, rim)).map_err(err)?;
    }
    Ok(())
}

/// A tick step of 1, 2, 2.5 or 5 times a power of ten giving about `target` ticks.
fn nice_step(span: f64, target: f64) -> f64 {
    let raw = span / target;
    let magnitude = 10f64.powf(raw.log10().floor());
    let norm = raw / magnitude;
    let nice = if norm <= 1.0 {
        1.0
    } else if norm <= 2.0 {
        2.0
    } else if norm <= 2.5 {
        2.5
    } else if norm <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * magnitude
}

/// Decimals needed to print every multiple of `step` exactly.
fn decimals(step: f64) -> usize {
    (0..=9)
        .find(|&d| {
            let scaled = step * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.abs().max(1.0)
        })
        .unwrap_or(9)
}

/// A tick label: fixed decimals, thousands grouped, a true minus sign.
fn tick_label(v: f64, decimals: usize) -> String {
    let v = if v.abs() < 1e-12 { 0.0 } else { v };
    let text = format!("{:.*}", decimals, v.abs());
    let (int, frac) = match text.split_once('.') {
        Some((i, f)) => (i.to_string(), Some(f.to_string())),
        None => (text.clone(), None),
    };
    let mut grouped = String::new();
    if int.len() > 4 {
        for (i, c) in int.chars().enumerate() {
            if i > 0 && (int.len() - i) % 3 == 0 {
                grouped.push(',');
            }
            grouped.push(c);
        }
    } else {
        grouped = int;
    }
    let sign = if v < 0.0 { "\u{2212}" } else { "" };
    match frac {
        Some(f) => format!("{sign}{grouped}.{f}"),
        None => format!("{sign}{grouped}"),
    }
}

/// A number as a person writes it: 90 not 90.0, 97.5 not 97.500.
fn plain(v: f64) -> String {
    let text = format!("{v:.3}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    text.to_string()
}

/// The multiples of `step` from `first` to `last`, or none when rounding at the edge
/// of f64 made a step that would give absurdly many.
fn ticks_between(first: i64, last: i64, step: f64) -> Vec<f64> {
    if last.saturating_sub(first) > 100 {
        return Vec::new();
    }
    (first..=last).map(|i| i as f64 * step).collect()
}

/// An axis: its range, ticks and how to label them.
#[derive(Clone, Debug)]
struct Axis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    decimals: usize,
}

/// A linear axis ticked where we say: at the very values a sweep ran (k = 0, 0.5, ...)
/// rather than wherever plotters would put them. Labels come from our formatter.
impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = (v - self.lo) / (self.hi - self.lo);
        (limit.0 as f64 + t * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

fn x_axis(points: &[DataPoint]) -> Axis {
    let mut xs: Vec<f64> = points.iter().map(|p| p.x).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let (min, max) = match (xs.first(), xs.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => (0.0, 1.0),
    };
    let span = max - min;
    let pad = if span > 0.0 {
        span * 0.06
    } else {
        min.abs().max(1.0) * 0.5
    };
    // Few distinct values (the thesis's k, goals, team sizes): tick exactly those.
    let ticks: Vec<f64> = if !xs.is_empty() && xs.len() <= 15 {
        xs
    } else {
        let step = nice_step((max - min).max(f64::MIN_POSITIVE), 8.0);
        let first = (min / step).ceil() as i64;
        let last = (max / step).floor() as i64;
        ticks_between(first, last, step)
    };
    let decimals = ticks
        .iter()
        .map(|&t| decimals(t.abs().fract()))
        .max()
        .unwrap_or(0);
    Axis {
        lo: min - pad,
        hi: max + pad,
        ticks,
        decimals,
    }
}

fn y_axis(points: &[DataPoint], kind: FigureKind) -> Axis {
    let values: Vec<f64> = points
        .iter()
        .filter(|p| p.mean.is_some())
        .flat_map(|p| [p.mean, p.ci_low, p.ci_high])
        .flatten()
        .collect();
    let (mut lo, mut hi) = if values.is_empty() {
        (0.0, 1.0)
    } else {
        (
            values.iter().copied().fold(f64::INFINITY, f64::min),
            values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    };
    // An increase is read against zero, so zero is always on the axis. A mean's axis
    // starts at zero when zero is near enough not to squash the differences.
    let floor_at_zero = kind == FigureKind::Means && lo >= 0.0 && lo <= 0.5 * hi;
    if kind == FigureKind::Increase {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    if floor_at_zero {
        lo = 0.0;
    }
    if hi - lo <= 0.0 {
        let half = lo.abs().max(1.0) * 0.5;
        if floor_at_zero {
            hi = lo + 2.0 * half;
        } else {
            lo -= half;
            hi += half;
        }
    }
    // A margin inside the axis, so no marker or bar sits on its edge.
    let pad = (hi - lo) * 0.05;
    if !floor_at_zero {
        lo -= pad;
    }
    hi += pad;
    let step = nice_step(hi - lo, 6.0);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    Axis {
        lo,
        hi,
        ticks: ticks_between(first, last, step),
        decimals: decimals(step),
    }
}

/// The line under the title: what a point is and what its bar is, from the rows.
fn subtitle(info: &FigureInfo, rows: &[FigureRow]) -> Vec<String> {
    let mut parts = Vec::new();
    // A table no manifest describes is already titled "Figure X".
    if info.title != format!("Figure {}", info.id) {
        parts.push(format!("Figure {}", info.id));
    }
    parts.push(match info.kind {
        FigureKind::Means => "points: mean over the trials".to_string(),
        FigureKind::Increase => "points: treatment mean \u{2212} baseline mean".to_string(),
    });
    if let Some(first) = rows.first() {
        let level = format!("{}%", plain(first.confidence * 100.0));
        let test = rows
            .iter()
            .find_map(|r| r.test.as_deref())
            .map(|t| match t {
                "welch" => " (Welch)".to_string(),
                "pooled" => " (pooled variance)".to_string(),
                other => format!(" ({other})"),
            })
            .unwrap_or_default();
        let mixed = rows.iter().any(|r| r.confidence != first.confidence);
        parts.push(if mixed {
            "error bars: t intervals at the levels in the table".to_string()
        } else {
            format!("error bars: {level} t interval{test}")
        });
    }
    let drawn: Vec<&FigureRow> = rows.iter().filter(|r| r.mean.is_some()).collect();
    if let Some(first) = drawn.first() {
        if drawn
            .iter()
            .all(|r| r.n == first.n && r.n_baseline == first.n_baseline)
        {
            parts.push(match first.n_baseline {
                Some(b) => format!(
                    "n = {} treatment and {b} baseline trials per point",
                    first.n
                ),
                None => format!("n = {} trials per point", first.n),
            });
        }
    }
    if drawn
        .iter()
        .any(|r| r.ci_low.is_none() || r.ci_high.is_none())
    {
        parts.push("no bar: no interval (fewer than 2 trials)".to_string());
    }
    if rows.len() > drawn.len() {
        let missing = rows.len() - drawn.len();
        let points = if missing == 1 { "point" } else { "points" };
        parts.push(format!("not drawn: {missing} {points} without a mean"));
    }
    parts
}

/// Packs phrases into lines no wider than `width`, joined by a middle dot, so a line
/// breaks between phrases rather than inside one (unless a phrase alone is too wide).
fn pack(f: &FontDesc<'_>, phrases: &[String], width: u32) -> Vec<String> {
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

/// The series in the order the table lists them, with a colour and marker each.
fn series_of(points: &[DataPoint]) -> Vec<String> {
    let mut series: Vec<String> = Vec::new();
    for p in points {
        if !series.contains(&p.series) {
            series.push(p.series.clone());
        }
    }
    series
}

struct LegendItem {
    label: String,
    style: Option<(RGBColor, Marker)>,
}

/// Draws one figure on any backend, every length times `s`.
fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    info: &FigureInfo,
    rows: &[FigureRow],
    points: &[DataPoint],
    s: f64,
) -> Result<(), String> {
    let px = |v: f64| (v * s).round() as i32;
    let pxu = |v: f64| (v * s).round().max(1.0) as u32;
    let (width, height) = root.dim_in_pixel();
    root.fill(&WHITE).map_err(err)?;

    let margin = px(18.0);
    let text_width_max = width.saturating_sub(2 * margin as u32);
    let title_font = font(22.0 * s, true);
    let sub_font = font(15.0 * s, false);
    let tick_font = font(15.0 * s, false);
    let axis_font = font(17.0 * s, false);
    let legend_font = font(16.0 * s, false);
    let grey = RGBColor(90, 90, 90);

    // Title and subtitle, wrapped, centred.
    let mut y = margin;
    for line in wrap(&title_font, &info.title, text_width_max) {
        let style = title_font
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top));
        root.draw_text(&line, &style, (width as i32 / 2, y))
            .map_err(err)?;
        y += px(27.0);
    }
    y += px(2.0);
    for line in pack(&sub_font, &subtitle(info, rows), text_width_max) {
        let style = sub_font.color(&grey).pos(Pos::new(HPos::Center, VPos::Top));
        root.draw_text(&line, &style, (width as i32 / 2, y))
            .map_err(err)?;
        y += px(19.0);
    }
    let top = y + px(6.0);

    // The legend's rows, packed to the width, laid out before the chart takes the rest.
    let series = series_of(points);
    let mut items: Vec<LegendItem> = series
        .iter()
        .enumerate()
        .map(|(i, name)| LegendItem {
            label: name.clone(),
            style: Some((PALETTE[i % PALETTE.len()], MARKERS[i % MARKERS.len()])),
        })
        .collect();
    if info.kind == FigureKind::Increase {
        items.push(LegendItem {
            label: "no difference from the baseline".to_string(),
            style: None,
        });
    }
    let sample = px(34.0);
    let gap = px(28.0);
    let item_width =
        |it: &LegendItem| sample + px(8.0) + text_width(&legend_font, &it.label) as i32;
    let mut legend_rows: Vec<Vec<&LegendItem>> = Vec::new();
    let mut row_width = 0;
    for it in &items {
        let w = item_width(it);
        match legend_rows.last_mut() {
            Some(row) if row_width + gap + w <= text_width_max as i32 => {
                row.push(it);
                row_width += gap + w;
            }
            _ => {
                legend_rows.push(vec![it]);
                row_width = w;
            }
        }
    }
    let legend_row_h = px(24.0);
    let legend_h = legend_rows.len() as i32 * legend_row_h;
    let chart_bottom = height as i32 - margin - legend_h - px(8.0);

    let xa = x_axis(points);
    let ya = y_axis(points, info.kind);
    let y_labels: Vec<String> = ya
        .ticks
        .iter()
        .map(|&t| tick_label(t, ya.decimals))
        .collect();
    let y_label_w = y_labels
        .iter()
        .map(|l| text_width(&tick_font, l))
        .max()
        .unwrap_or(0) as i32;

    let chart_area = root
        .clone()
        .shrink((0, top), (width, (chart_bottom - top).max(px(50.0)) as u32));
    let x_decimals = xa.decimals;
    let y_decimals = ya.decimals;
    let x_fmt = move |v: &f64| tick_label(*v, x_decimals);
    let y_fmt = move |v: &f64| tick_label(*v, y_decimals);
    let mut chart = ChartBuilder::on(&chart_area)
        .margin_left(margin)
        .margin_right(px(28.0))
        .margin_top(px(6.0))
        .x_label_area_size(px(56.0))
        .y_label_area_size(y_label_w + px(44.0))
        .build_cartesian_2d(xa.clone(), ya.clone())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(info.x_label.as_str())
        .y_desc(info.y_label.as_str())
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .disable_x_mesh()
        .x_labels(xa.ticks.len())
        .y_labels(ya.ticks.len())
        .bold_line_style(RGBColor(228, 228, 228).stroke_width(pxu(1.0)))
        .light_line_style(TRANSPARENT)
        .axis_style(RGBColor(60, 60, 60).stroke_width(pxu(1.0)))
        .set_all_tick_mark_size(px(5.0))
        .label_style(tick_font.color(&BLACK))
        .axis_desc_style(axis_font.color(&BLACK))
        .draw()
        .map_err(err)?;

    let zero_style = RGBColor(70, 70, 70).stroke_width(pxu(1.5));
    if info.kind == FigureKind::Increase {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(xa.lo, 0.0), (xa.hi, 0.0)],
                zero_style,
            )))
            .map_err(err)?;
    }

    // Series side by side at each x, a few pixels apart, so their bars do not hide
    // one another; the ticks stay at the true x values.
    let mut xs: Vec<f64> = points.iter().map(|p| p.x).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let min_gap = xs
        .windows(2)
        .map(|w| chart.backend_coord(&(w[1], 0.0)).0 - chart.backend_coord(&(w[0], 0.0)).0)
        .min()
        .unwrap_or(i32::MAX);
    let n = series.len();
    let dodge = if n > 1 {
        (0.45 * min_gap as f64 / n as f64).min(7.0 * s)
    } else {
        0.0
    };
    let at = |i: usize, x: f64, y: f64| {
        let (px_x, px_y) = chart.backend_coord(&(x, y));
        let shift = (i as f64 - (n as f64 - 1.0) / 2.0) * dodge;
        (px_x + shift.round() as i32, px_y)
    };
    let mine = |name: &String| -> Vec<&DataPoint> {
        points.iter().filter(|p| &p.series == name).collect()
    };
    // Lines first, then bars, then markers, so every marker shows on top.
    for (i, name) in series.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        // Lines join neighbouring drawn points and break where a mean is missing.
        let mut runs: Vec<Vec<(i32, i32)>> = vec![Vec::new()];
        for p in mine(name) {
            match p.mean {
                Some(m) => runs.last_mut().map_or((), |r| r.push(at(i, p.x, m))),
                None => runs.push(Vec::new()),
            }
        }
        let line = colour.mix(0.8).stroke_width(pxu(2.0));
        for r in runs.into_iter().filter(|r| r.len() > 1) {
            root.draw(&PathElement::new(r, line)).map_err(err)?;
        }
    }
    for (i, name) in series.iter().enumerate() {
        let bar = PALETTE[i % PALETTE.len()].stroke_width(pxu(1.6));
        for p in mine(name) {
            let (Some(_), Some(lo), Some(hi)) = (p.mean, p.ci_low, p.ci_high) else {
                continue;
            };
            let a = at(i, p.x, lo);
            let b = at(i, p.x, hi);
            let cap = px(4.0);
            for (from, to) in [
                (a, b),
                ((a.0 - cap, a.1), (a.0 + cap, a.1)),
                ((b.0 - cap, b.1), (b.0 + cap, b.1)),
            ] {
                root.draw(&PathElement::new(vec![from, to], bar))
                    .map_err(err)?;
            }
        }
    }
    for (i, name) in series.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let marker = MARKERS[i % MARKERS.len()];
        for p in mine(name) {
            if let Some(m) = p.mean {
                draw_marker(root, marker, at(i, p.x, m), 5.0 * s, colour, s)?;
            }
        }
    }

    // The legend, each row centred under the chart.
    let mut ly = height as i32 - margin - legend_h + legend_row_h / 2;
    for row in legend_rows {
        let total: i32 =
            row.iter().map(|it| item_width(it)).sum::<i32>() + gap * (row.len() as i32 - 1);
        let mut lx = (width as i32 - total) / 2;
        for it in row {
            let mid = (lx + sample / 2, ly);
            match it.style {
                Some((colour, marker)) => {
                    root.draw(&PathElement::new(
                        vec![(lx, ly), (lx + sample, ly)],
                        colour.mix(0.85).stroke_width(pxu(2.0)),
                    ))
                    .map_err(err)?;
                    draw_marker(root, marker, mid, 5.0 * s, colour, s)?;
                }
                None => {
                    root.draw(&PathElement::new(
                        vec![(lx, ly), (lx + sample, ly)],
                        zero_style,
                    ))
                    .map_err(err)?;
                }
            }
            let style = legend_font
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Center));
            root.draw_text(&it.label, &style, (lx + sample + px(8.0), ly))
                .map_err(err)?;
            lx += item_width(it) + gap;
        }
        ly += legend_row_h;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// The faces the PNG text is drawn with, parsed once.
struct Faces {
    regular: ab_glyph::FontRef<'static>,
    bold: ab_glyph::FontRef<'static>,
}

fn faces() -> Result<&'static Faces, String> {
    static FACES: OnceLock<Result<Faces, String>> = OnceLock::new();
    FACES
        .get_or_init(|| {
            let load = |bytes: &'static [u8]| {
                ab_glyph::FontRef::try_from_slice(bytes)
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

/// The bitmap backend with text laid out here. plotters 0.3.7's ab_glyph path drops each
/// glyph's side bearing, which spaces letters unevenly ("in f" for "inf"), and sizes
/// text unlike its own SVG backend; this one places glyphs by their bearings and
/// kerning at the SVG's size and anchors, so the PNG matches the SVG. Every other call
/// goes to the bitmap backend unchanged.
struct PngBackend<'a> {
    inner: BitMapBackend<'a>,
    faces: &'static Faces,
}

/// DejaVu Sans's x-height in em, for the SVG backend's `dy="0.5ex"` centring.
const X_HEIGHT: f64 = 0.546;

type PngResult =
    Result<(), DrawingErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

impl PngBackend<'_> {
    /// The glyphs of a line of text on a baseline at y = 0, and the line's advance width.
    fn layout<S: plotters_backend::BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> (
        &'static ab_glyph::FontRef<'static>,
        Vec<ab_glyph::Glyph>,
        f64,
        f64,
    ) {
        use ab_glyph::{Font, ScaleFont};
        let face = match style.style() {
            FontStyle::Bold => &self.faces.bold,
            _ => &self.faces.regular,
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
        (face, glyphs, caret as f64, em)
    }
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
        self.inner.draw_path(path, style)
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
        let (_, _, width, em) = self.layout(text, style);
        Ok((width.ceil() as u32, em.round() as u32))
    }

    fn draw_text<S: plotters_backend::BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> PngResult {
        use ab_glyph::Font;
        let colour = style.color();
        if colour.alpha == 0.0 {
            return Ok(());
        }
        let (face, glyphs, width, em) = self.layout(text, style);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Right => -width,
            HPos::Center => -width / 2.0,
        };
        // Where the SVG backend puts the baseline for each anchor (dy 0.76em, 0.5ex, -0.5ex).
        let baseline = match style.anchor().v_pos {
            VPos::Top => 0.76 * em,
            VPos::Center => 0.5 * X_HEIGHT * em,
            VPos::Bottom => -0.5 * X_HEIGHT * em,
        };
        let transform = style.transform();
        let mut result = Ok(());
        for g in glyphs {
            let Some(outline) = face.outline_glyph(g) else {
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

/// Escapes element text; quotes need no escape there, which keeps the JSON readable.
fn xml_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            other => out.push(other),
        }
    }
    out
}

/// The `<desc>` payload: a JSON array with one point per line, easy to read and diff.
fn data_json(points: &[DataPoint]) -> Result<String, String> {
    let lines = points
        .iter()
        .map(serde_json::to_string)
        .collect::<Result<Vec<String>, _>>()
        .map_err(err)?;
    if lines.is_empty() {
        return Ok("[]".to_string());
    }
    Ok(format!("[\n{}\n]", lines.join(",\n")))
}

/// Puts a title and a `<desc>` right after the opening `<svg>` tag: the title names the
/// picture for screen readers and file browsers, the desc carries its numbers.
fn annotate_svg(svg: &str, title: &str, desc: &str) -> String {
    let insert = match svg
        .find("<svg")
        .and_then(|i| svg[i..].find('>').map(|j| i + j + 1))
    {
        Some(i) => i,
        None => return svg.to_string(),
    };
    format!(
        "{}\n<title>{}</title>\n<desc id=\"{DATA_ID}\">{}</desc>{}",
        &svg[..insert],
        xml_escape(title),
        xml_escape(desc),
        &svg[insert..]
    )
}

/// A figure as SVG text, its numbers in `<desc id="cooplearn-data">` as a JSON array of
/// [`DataPoint`]s, one per row.
pub fn figure_svg(info: &FigureInfo, rows: &[FigureRow]) -> Result<String, String> {
    register_fonts()?;
    let points = data_points(rows)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, FIGURE_SIZE).into_drawing_area();
        draw_figure(&root, info, rows, &points, 1.0)?;
    }
    let json = data_json(&points)?;
    Ok(annotate_svg(&svg, &info.title, &json))
}

/// A figure as PNG bytes, [`PNG_SCALE`] times [`FIGURE_SIZE`].
pub fn figure_png(info: &FigureInfo, rows: &[FigureRow]) -> Result<Vec<u8>, String> {
    register_fonts()?;
    let points = data_points(rows)?;
    let size = (FIGURE_SIZE.0 * PNG_SCALE, FIGURE_SIZE.1 * PNG_SCALE);
    let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let backend = PngBackend {
            inner: BitMapBackend::with_buffer(&mut buf, size),
            faces: faces()?,
        };
        let root = backend.into_drawing_area();
        draw_figure(&root, info, rows, &points, PNG_SCALE as f64)?;
    }
    encode_png(&buf, size)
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

/// Writes every file or none: each goes to a temporary file beside it first, and only
/// when all are written are they renamed into place.
pub fn write_all(files: &[(PathBuf, Vec<u8>)]) -> Result<(), PlotError> {
    let tmp_of = |p: &Path| {
        let mut name = p.file_name().unwrap_or_default().to_os_string();
        name.push(".tmp");
        p.with_file_name(name)
    };
    // A folder in a file's place would fail its rename after others had succeeded.
    if let Some((path, _)) = files.iter().find(|(p, _)| p.is_dir()) {
        return Err(at(path, "cannot write: is a folder"));
    }
    let mut written: Vec<PathBuf> = Vec::new();
    let cleanup = |written: &[PathBuf]| {
        for t in written {
            let _ = std::fs::remove_file(t);
        }
    };
    for (path, bytes) in files {
        let tmp = tmp_of(path);
        if let Err(e) = std::fs::write(&tmp, bytes) {
            cleanup(&written);
            return Err(at(path, format!("cannot write: {e}")));
        }
        written.push(tmp);
    }
    for (path, _) in files {
        if let Err(e) = std::fs::rename(tmp_of(path), path) {
            cleanup(&written);
            return Err(at(path, format!("cannot write: {e}")));
        }
    }
    Ok(())
}

/// Reads a figure table.
pub fn read_rows(path: &Path) -> Result<Vec<FigureRow>, PlotError> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| at(path, csv_message(e)))?;
    let headers = reader
        .headers()
        .map_err(|e| at(path, csv_message(e)))?
        .clone();
    for column in ["figure", "x", "series", "mean", "ci_low", "ci_high"] {
        if !headers.iter().any(|h| h == column) {
            return Err(at(
                path,
                format!("not a figure table: no '{column}' column"),
            ));
        }
    }
    reader
        .deserialize()
        .collect::<Result<Vec<FigureRow>, _>>()
        .map_err(|e| at(path, csv_message(e)))
}

fn csv_message(e: csv::Error) -> String {
    if let csv::ErrorKind::Io(io) = e.kind() {
        return format!("cannot read: {io}");
    }
    let position = e.position().map(|p| format!("line {}: ", p.line()));
    let text = match e.into_kind() {
        csv::ErrorKind::Deserialize { err, .. } => match err.field() {
            Some(f) => format!("column {}: {}", f + 1, err.kind()),
            None => err.kind().to_string(),
        },
        other => format!("{other:?}"),
    };
    format!("{}{text}", position.unwrap_or_default())
}

/// The figures a result folder's manifest describes, by table file name. A folder
/// without a manifest has none; a manifest that does not parse is an error, since
/// drawing without it would silently lose every caption.
fn manifest_figures(dir: &Path) -> Result<HashMap<String, Figure>, PlotError> {
    let path = dir.join(MANIFEST);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(HashMap::new()),
        Err(e) => return Err(at(&path, format!("cannot read: {e}"))),
    };
    let m: Manifest = serde_json::from_str(&text)
        .map_err(|e| at(&path, format!("not a cooplearn manifest: {e}")))?;
    let mut figures = HashMap::new();
    for plan in m.plan.table_plans() {
        for f in &plan.figures {
            figures.insert(f.file_name(), f.clone());
        }
    }
    Ok(figures)
}

/// The figure tables in a folder (`fig*.csv`), by name.
fn figure_tables(dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| at(dir, format!("cannot read folder: {e}")))?;
    let mut tables: Vec<PathBuf> = Vec::new();
    for e in entries {
        let e = e.map_err(|e| at(dir, format!("cannot read folder: {e}")))?;
        let name = e.file_name().to_string_lossy().to_string();
        if name.starts_with("fig") && name.ends_with(".csv") && e.path().is_file() {
            tables.push(e.path());
        }
    }
    tables.sort();
    Ok(tables)
}

/// Draws every figure table in `dir` as `figX.svg` and `figX.png` beside `figX.csv`,
/// with captions and axes from `dir/manifest.json` when it describes the figure.
/// Returns how many figures were drawn. Nothing is written unless all can be.
pub fn plot_dir(dir: &Path) -> Result<usize, PlotError> {
    let tables = figure_tables(dir)?;
    if tables.is_empty() {
        return Err(at(dir, "no figure tables (fig*.csv) to draw"));
    }
    let figures = manifest_figures(dir)?;
    let mut files: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    for table in &tables {
        let rows = read_rows(table)?;
        let name = table.file_name().unwrap_or_default().to_string_lossy();
        let stem = name.trim_end_matches(".csv").to_string();
        let info = match figures.get(name.as_ref()) {
            Some(f) => FigureInfo::from_figure(f),
            None => FigureInfo::from_rows(&rows, stem.trim_start_matches("fig")),
        };
        let svg = figure_svg(&info, &rows).map_err(|m| at(table, m))?;
        let png = figure_png(&info, &rows).map_err(|m| at(table, m))?;
        files.push((table.with_extension("svg"), svg.into_bytes()));
        files.push((table.with_extension("png"), png));
    }
    write_all(&files)?;
    Ok(tables.len())
}

// ---------------------------------------------------------------------------------
// Testbeds

/// The side of a cell in SVG pixels: big enough to letter a cue on the thesis's 93x33
/// testbed, small enough that a large testbed stays a sane picture.
fn cell_side(t: &Testbed) -> u32 {
    let longest = t.width().max(t.height()).max(1) as u32;
    (1488 / longest).clamp(2, 24)
}

/// Far above any testbed a picture helps with (the thesis's has 3,069 cells); beyond it
/// the PNG alone would take gigabytes.
const TESTBED_MAX_CELLS: usize = 1_000_000;

fn check_drawable(t: &Testbed) -> Result<(), String> {
    let cells = t.width() * t.height();
    if cells > TESTBED_MAX_CELLS {
        return Err(format!(
            "{} x {} cells is too large to draw (at most {TESTBED_MAX_CELLS} cells)",
            t.width(),
            t.height()
        ));
    }
    Ok(())
}

const TESTBED_MARGIN: u32 = 20;
const TESTBED_TITLE: u32 = 34;
const TESTBED_LEGEND: u32 = 40;
const TESTBED_MIN_WIDTH: u32 = 720;

/// A testbed picture's size in SVG pixels; the PNG is [`PNG_SCALE`] times larger.
pub fn testbed_size(t: &Testbed) -> (u32, u32) {
    let c = cell_side(t);
    let w = (t.width() as u32 * c + 2 * TESTBED_MARGIN).max(TESTBED_MIN_WIDTH);
    let h =
        TESTBED_MARGIN + TESTBED_TITLE + t.height() as u32 * c + TESTBED_LEGEND + TESTBED_MARGIN;
    (w, h)
}

/// Where a testbed picture's grid lies in its SVG: the top-left corner of cell (0, 0)
/// and the side of a cell, in SVG pixels (the watch page draws its robots there).
pub fn testbed_grid(t: &Testbed) -> (f64, f64, f64) {
    let c = cell_side(t);
    let (width, _) = testbed_size(t);
    let x0 = (width as i32 - t.width() as i32 * c as i32) / 2;
    (x0 as f64, (TESTBED_MARGIN + TESTBED_TITLE) as f64, c as f64)
}

fn cue_colour(c: Colour) -> RGBColor {
    match c {
        Colour::Red => RGBColor(214, 39, 40),
        Colour::Green => RGBColor(34, 139, 34),
        Colour::Yellow => RGBColor(240, 195, 0),
        Colour::Blue => RGBColor(31, 98, 196),
    }
}

/// Letters on a cue: white reads on red, green and blue; black on yellow.
fn letter_colour(c: Colour) -> RGBColor {
    match c {
        Colour::Yellow => BLACK,
        _ => WHITE,
    }
}

const OBSTACLE: RGBColor = RGBColor(52, 52, 56);
const FREE: RGBColor = RGBColor(246, 243, 236);
const GRID: RGBColor = RGBColor(226, 221, 210);
const START: RGBColor = RGBColor(20, 20, 20);

fn heading_arrow(h: Heading, x: i32, y: i32, c: i32) -> Vec<(i32, i32)> {
    let m = c as f64 / 2.0;
    let (cx, cy) = (x as f64 + m, y as f64 + m);
    let r = m * 0.72;
    // Tip, then the two back corners, for a robot facing north; turned for the others.
    let base = [(0.0, -r), (0.8 * r, 0.75 * r), (-0.8 * r, 0.75 * r)];
    let turn = |(dx, dy): (f64, f64)| match h {
        Heading::North => (dx, dy),
        Heading::East => (-dy, dx),
        Heading::South => (-dx, -dy),
        Heading::West => (dy, -dx),
    };
    base.iter()
        .map(|&p| {
            let (dx, dy) = turn(p);
            ((cx + dx).round() as i32, (cy + dy).round() as i32)
        })
        .collect()
}

fn draw_testbed<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &Testbed,
    s: u32,
) -> Result<(), String> {
    let (width, _) = root.dim_in_pixel();
    let c = (cell_side(t) * s) as i32;
    let si = s as i32;
    root.fill(&WHITE).map_err(err)?;
    let grid_w = t.width() as i32 * c;
    let grid_h = t.height() as i32 * c;
    let x0 = (width as i32 - grid_w) / 2;
    let y0 = ((TESTBED_MARGIN + TESTBED_TITLE) * s) as i32;

    let title = format!(
        "Testbed {}: {} \u{d7} {} cells, {} cues, {} start cells",
        t.name(),
        t.width(),
        t.height(),
        t.cues().len(),
        t.starts().len()
    );
    let title_font = font(20.0 * s as f64, true);
    root.draw_text(
        &title,
        &title_font
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top)),
        (width as i32 / 2, (TESTBED_MARGIN * s) as i32),
    )
    .map_err(err)?;

    root.draw(&Rectangle::new(
        [(x0, y0), (x0 + grid_w, y0 + grid_h)],
        FREE.filled(),
    ))
    .map_err(err)?;
    // A faint grid, so cells can be counted, under the obstacles.
    if c >= 6 {
        let line = GRID.stroke_width(1);
        for gx in 1..t.width() as i32 {
            root.draw(&PathElement::new(
                vec![(x0 + gx * c, y0), (x0 + gx * c, y0 + grid_h)],
                line,
            ))
            .map_err(err)?;
        }
        for gy in 1..t.height() as i32 {
            root.draw(&PathElement::new(
                vec![(x0, y0 + gy * c), (x0 + grid_w, y0 + gy * c)],
                line,
            ))
            .map_err(err)?;
        }
    }
    // Obstacles as one rectangle per horizontal run, which keeps the SVG small.
    for y in 0..t.height() {
        let mut x = 0;
        while x < t.width() {
            let cell = t.cell(t.index(x, y));
            if cell.is_free() || cell.as_cue().is_some() {
                x += 1;
                continue;
            }
            let start = x;
            while x < t.width() && {
                let c = t.cell(t.index(x, y));
                !c.is_free() && c.as_cue().is_none()
            } {
                x += 1;
            }
            let (ax, ay) = (x0 + start as i32 * c, y0 + y as i32 * c);
            root.draw(&Rectangle::new(
                [(ax, ay), (x0 + x as i32 * c, ay + c)],
                OBSTACLE.filled(),
            ))
            .map_err(err)?;
        }
    }
    // Anti-aliasing viewers leave a hairline between two abutting rectangles; cover the
    // edge between vertically adjacent obstacle cells so a block reads as one block.
    let obstacle = |x: usize, y: usize| {
        let cell = t.cell(t.index(x, y));
        !cell.is_free() && cell.as_cue().is_none()
    };
    for y in 1..t.height() {
        let mut x = 0;
        while x < t.width() {
            if !(obstacle(x, y - 1) && obstacle(x, y)) {
                x += 1;
                continue;
            }
            let start = x;
            while x < t.width() && obstacle(x, y - 1) && obstacle(x, y) {
                x += 1;
            }
            let ly = y0 + y as i32 * c;
            root.draw(&PathElement::new(
                vec![(x0 + start as i32 * c, ly), (x0 + x as i32 * c, ly)],
                OBSTACLE.stroke_width(s),
            ))
            .map_err(err)?;
        }
    }
    let letter_font = font((c as f64 * 0.82).max(1.0), true);
    for y in 0..t.height() {
        for x in 0..t.width() {
            let Some(id) = t.cell(t.index(x, y)).as_cue() else {
                continue;
            };
            let cue = t.cue(id);
            let (ax, ay) = (x0 + x as i32 * c, y0 + y as i32 * c);
            draw_cue(root, cue.letter, cue.colour, (ax, ay), c, &letter_font)?;
        }
    }
    for st in t.starts() {
        let (ax, ay) = (x0 + st.x as i32 * c, y0 + st.y as i32 * c);
        root.draw(&Polygon::new(
            heading_arrow(st.heading, ax, ay, c),
            START.filled(),
        ))
        .map_err(err)?;
    }
    root.draw(&Rectangle::new(
        [(x0, y0), (x0 + grid_w, y0 + grid_h)],
        OBSTACLE.stroke_width(s),
    ))
    .map_err(err)?;

    // Legend: what each kind of cell looks like, at the legend's own cell size.
    let lc = 16 * si;
    let legend_font = font(15.0 * s as f64, false);
    let small_letter = font(lc as f64 * 0.82, true);
    let ly = y0 + grid_h + 14 * si;
    let text_style = legend_font
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let labels = [
        "obstacle",
        "free cell",
        "cue: letter on its colour (red, green, yellow, blue)",
        "start cell and heading",
    ];
    let swatch_w = |i: usize| if i == 2 { 4 * lc + 3 * 3 * si } else { lc };
    let gap = 24 * si;
    let total: i32 = (0..4)
        .map(|i| swatch_w(i) + 6 * si + text_width(&legend_font, labels[i]) as i32)
        .sum::<i32>()
        + 3 * gap;
    let mut lx = (width as i32 - total) / 2;
    for (i, label) in labels.iter().enumerate() {
        match i {
            0 => root
                .draw(&Rectangle::new(
                    [(lx, ly), (lx + lc, ly + lc)],
                    OBSTACLE.filled(),
                ))
                .map_err(err)?,
            1 => {
                root.draw(&Rectangle::new(
                    [(lx, ly), (lx + lc, ly + lc)],
                    FREE.filled(),
                ))
                .map_err(err)?;
                root.draw(&Rectangle::new(
                    [(lx, ly), (lx + lc, ly + lc)],
                    GRID.stroke_width(s),
                ))
                .map_err(err)?;
            }
            2 => {
                for (j, (letter, colour)) in [
                    ('A', Colour::Red),
                    ('B', Colour::Green),
                    ('C', Colour::Yellow),
                    ('D', Colour::Blue),
                ]
                .into_iter()
                .enumerate()
                {
                    let ax = lx + j as i32 * (lc + 3 * si);
                    draw_cue(root, letter, colour, (ax, ly), lc, &small_letter)?;
                }
            }
            _ => {
                root.draw(&Rectangle::new(
                    [(lx, ly), (lx + lc, ly + lc)],
                    FREE.filled(),
                ))
                .map_err(err)?;
                root.draw(&Rectangle::new(
                    [(lx, ly), (lx + lc, ly + lc)],
                    GRID.stroke_width(s),
                ))
                .map_err(err)?;
                root.draw(&Polygon::new(
                    heading_arrow(Heading::East, lx, ly, lc),
                    START.filled(),
                ))
                .map_err(err)?;
            }
        }
        lx += swatch_w(i) + 6 * si;
        root.draw_text(label, &text_style, (lx, ly + lc / 2))
            .map_err(err)?;
        lx += text_width(&legend_font, label) as i32 + gap;
    }
    root.present().map_err(err)?;
    Ok(())
}

fn draw_cue<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    letter: char,
    colour: Colour,
    (ax, ay): (i32, i32),
    c: i32,
    letter_font: &FontDesc<'static>,
) -> Result<(), String> {
    root.draw(&Rectangle::new(
        [(ax, ay), (ax + c, ay + c)],
        cue_colour(colour).filled(),
    ))
    .map_err(err)?;
    if c >= 8 {
        let text = letter.to_string();
        let style = letter_font
            .color(&letter_colour(colour))
            .pos(Pos::new(HPos::Center, VPos::Center));
        root.draw_text(&text, &style, (ax + c / 2, ay + c / 2))
            .map_err(err)?;
    }
    Ok(())
}

/// A testbed as SVG text.
pub fn testbed_svg(t: &Testbed) -> Result<String, String> {
    check_drawable(t)?;
    register_fonts()?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, testbed_size(t)).into_drawing_area();
        draw_testbed(&root, t, 1)?;
    }
    let title = format!("Testbed {}", t.name());
    Ok(annotate_svg(&svg, &title, &t.render(false)))
}

/// A testbed as PNG bytes, [`PNG_SCALE`] times [`testbed_size`].
pub fn testbed_png(t: &Testbed) -> Result<Vec<u8>, String> {
    check_drawable(t)?;
    register_fonts()?;
    let (w, h) = testbed_size(t);
    let size = (w * PNG_SCALE, h * PNG_SCALE);
    let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let backend = PngBackend {
            inner: BitMapBackend::with_buffer(&mut buf, size),
            faces: faces()?,
        };
        let root = backend.into_drawing_area();
        draw_testbed(&root, t, PNG_SCALE)?;
    }
    encode_png(&buf, size)
}

/// Draws a testbed into the files asked for (either, both), all or none.
pub fn write_testbed(t: &Testbed, svg: Option<&Path>, png: Option<&Path>) -> Result<(), PlotError> {
    let mut files = Vec::new();
    let name = Path::new(t.name());
    if let Some(p) = svg {
        let text = testbed_svg(t).map_err(|m| at(name, m))?;
        files.push((p.to_path_buf(), text.into_bytes()));
    }
    if let Some(p) = png {
        let bytes = testbed_png(t).map_err(|m| at(name, m))?;
        files.push((p.to_path_buf(), bytes));
    }
    write_all(&files)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row as the runner writes it, with only what a drawing reads filled in.
    fn row(
        figure: &str,
        series: &str,
        x: &str,
        mean: Option<f64>,
        ci: Option<(f64, f64)>,
        increase: bool,
    ) -> FigureRow {
        FigureRow {
            figure: figure.to_string(),
            x_name: "goals".to_string(),
            x: x.to_string(),
            series: series.to_string(),
            metric: "mission_time".to_string(),
            mean,
            ci_low: ci.map(|c| c.0),
            ci_high: ci.map(|c| c.1),
            confidence: 0.9,
            n: 3,
            n_excluded: 0,
            sd: None,
            baseline_mean: increase.then_some(100.0),
            treatment_mean: None,
            n_baseline: increase.then_some(3),
            p_value: None,
            significant: None,
            test: increase.then(|| "welch".to_string()),
            note: String::new(),
        }
    }

    /// Two series, a point with a mean but no interval, and one with no mean at all.
    fn rows(figure: &str, increase: bool) -> Vec<FigureRow> {
        vec![
            row(
                figure,
                "k=0.5",
                "8",
                Some(-1500.5),
                Some((-4000.0, 999.25)),
                increase,
            ),
            row(figure, "k=0.5", "16", Some(250.0), None, increase),
            row(figure, "k=0.5", "24", None, None, increase),
            row(figure, "k=2", "8", Some(0.1), Some((-0.2, 0.4)), increase),
            row(
                figure,
                "k=2",
                "16",
                Some(3000.0),
                Some((2000.0, 4000.0)),
                increase,
            ),
            row(
                figure,
                "k=3.5",
                "8",
                Some(12.0),
                Some((11.0, 13.0)),
                increase,
            ),
        ]
    }

    fn info(kind: FigureKind) -> FigureInfo {
        FigureInfo {
            id: "T".to_string(),
            title: "A test figure & its <caption>".to_string(),
            kind,
            x_label: Param::Goals.label().to_string(),
            y_label: y_label(kind, Metric::MissionTime.label()),
        }
    }

    /// The `<desc>` JSON of an SVG, found by parsing the SVG as XML.
    fn desc_points(svg: &str) -> Vec<DataPoint> {
        let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
        let desc = doc
            .descendants()
            .find(|n| n.has_tag_name("desc") && n.attribute("id") == Some(DATA_ID))
            .expect("the SVG has the data desc");
        serde_json::from_str(desc.text().unwrap_or("")).expect("the desc is JSON")
    }

    #[test]
    fn svg_carries_exactly_the_rows_it_was_drawn_from() {
        for (kind, increase) in [(FigureKind::Means, false), (FigureKind::Increase, true)] {
            let rows = rows("T", increase);
            let svg = figure_svg(&info(kind), &rows).unwrap();
            let got = desc_points(&svg);
            assert_eq!(got.len(), rows.len());
            for (p, r) in got.iter().zip(&rows) {
                assert_eq!(p.series, r.series);
                assert_eq!(p.x, r.x.parse::<f64>().unwrap());
                assert_eq!((p.mean, p.ci_low, p.ci_high), (r.mean, r.ci_low, r.ci_high));
            }
            let doc = roxmltree::Document::parse(&svg).unwrap();
            let title = doc.descendants().find(|n| n.has_tag_name("title")).unwrap();
            assert_eq!(title.text(), Some("A test figure & its <caption>"));
            let text: String = doc
                .descendants()
                .filter(|n| n.has_tag_name("text"))
                .filter_map(|n| n.text())
                .collect();
            assert!(text.contains("error bars: 90% t interval"), "{text}");
            assert!(text.contains("goals per robot"), "{text}");
            assert!(text.contains("k=3.5"), "{text}");
            assert!(text.contains("no bar"), "{text}");
            match kind {
                FigureKind::Means => assert!(text.contains("mission time (steps)")),
                FigureKind::Increase => {
                    assert!(text.contains("increase in mission time (steps)"));
                    assert!(text.contains("(Welch)"));
                    assert!(text.contains("no difference from the baseline"));
                }
            }
        }
    }

    #[test]
    fn png_has_the_figure_size_and_decodes() {
        let png = figure_png(&info(FigureKind::Increase), &rows("T", true)).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let decoder = png::Decoder::new(std::io::Cursor::new(&png));
        let mut reader = decoder.read_info().unwrap();
        let info = reader.info();
        assert_eq!(
            (info.width, info.height),
            (FIGURE_SIZE.0 * PNG_SCALE, FIGURE_SIZE.1 * PNG_SCALE)
        );
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buf).unwrap();
        assert!(buf.iter().any(|&b| b < 128), "something dark was drawn");
        // The same rows give the same bytes.
        assert_eq!(
            png,
            figure_png(&super::tests::info(FigureKind::Increase), &rows("T", true)).unwrap()
        );
    }

    #[test]
    fn figures_without_a_manifest_are_described_by_their_rows() {
        let i = FigureInfo::from_rows(&rows("1.7", true), "x");
        assert_eq!(i.title, "Figure 1.7");
        assert_eq!(i.kind, FigureKind::Increase);
        assert_eq!(i.x_label, "goals per robot");
        assert_eq!(i.y_label, "increase in mission time (steps)");
        let i = FigureInfo::from_rows(&rows("B", false), "x");
        assert_eq!(i.kind, FigureKind::Means);
        assert_eq!(i.y_label, "mission time (steps)");
        // An empty table still draws, titled by its file.
        let i = FigureInfo::from_rows(&[], "Q");
        assert_eq!(i.title, "Figure Q");
        assert!(figure_svg(&i, &[])
            .unwrap()
            .contains("<desc id=\"cooplearn-data\">[]"));
    }

    #[test]
    fn bad_values_are_errors_not_panics() {
        let mut r = rows("T", false);
        r[1].x = "eight".to_string();
        let e = figure_svg(&info(FigureKind::Means), &r).unwrap_err();
        assert_eq!(e, "line 3: x 'eight' is not a number");
        let mut r = rows("T", false);
        r[0].ci_high = Some(f64::INFINITY);
        let e = figure_png(&info(FigureKind::Means), &r).unwrap_err();
        assert_eq!(e, "line 2: ci_high is not a finite number");
        // One series, one point, all values equal: still an axis to draw on.
        let one = vec![row("T", "s", "3", Some(5.0), Some((5.0, 5.0)), false)];
        assert!(figure_svg(&info(FigureKind::Means), &one).is_ok());
    }

    #[test]
    fn axes_have_round_ticks_and_zero_for_increases() {
        let pts = data_points(&rows("T", true)).unwrap();
        let y = y_axis(&pts, FigureKind::Increase);
        assert!(y.lo < -4000.0 && y.hi > 4000.0);
        assert!(y.ticks.contains(&0.0));
        assert!(y.ticks.iter().all(|t| *t >= y.lo && *t <= y.hi));
        let x = x_axis(&pts);
        assert_eq!(x.ticks, vec![8.0, 16.0, 24.0]);
        // A mean figure of positive values starts at zero.
        let pos = vec![DataPoint {
            series: "s".into(),
            x: 1.0,
            mean: Some(10.0),
            ci_low: Some(2.0),
            ci_high: Some(20.0),
        }];
        assert_eq!(y_axis(&pos, FigureKind::Means).lo, 0.0);
        assert_eq!(tick_label(-50000.0, 0), "\u{2212}50,000");
        assert_eq!(tick_label(2500.0, 0), "2500");
        assert_eq!(tick_label(0.5, 1), "0.5");
        assert_eq!(tick_label(-0.0, 1), "0.0");
        assert_eq!(plain(90.0), "90");
        assert_eq!(plain(97.5), "97.5");
        assert_eq!(decimals(0.25), 2);
        assert_eq!(nice_step(7.0, 6.0), 2.0);
    }

    #[test]
    fn testbed_pictures_have_their_size() {
        let t = Testbed::kirke1998();
        let (w, h) = testbed_size(&t);
        let png = testbed_png(&t).unwrap();
        let reader = png::Decoder::new(std::io::Cursor::new(&png))
            .read_info()
            .unwrap();
        assert_eq!(
            (reader.info().width, reader.info().height),
            (w * PNG_SCALE, h * PNG_SCALE)
        );
        let svg = testbed_svg(&t).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        assert_eq!(
            doc.root_element().attribute("width"),
            Some(w.to_string().as_str())
        );
        // The desc holds the map as text, the same drawing `testbed show` prints.
        let desc = doc.descendants().find(|n| n.has_tag_name("desc")).unwrap();
        assert_eq!(desc.text(), Some(t.render(false).as_str()));
    }

    #[test]
    fn crowded_or_extreme_figures_do_not_panic() {
        let mut many = Vec::new();
        for s in 0..60 {
            for x in 0..40 {
                let series = format!("a very long series name, number {s}, that goes on and on");
                let mean = Some(1e300 * (s as f64 - 30.0));
                let x = format!("{}", x as f64 * 1e6);
                many.push(row("S", &series, &x, mean, Some((-1e307, 1e307)), true));
            }
        }
        let crowded = FigureInfo {
            title: "word ".repeat(400),
            ..info(FigureKind::Increase)
        };
        let _ = figure_svg(&crowded, &many);
        let _ = figure_png(&crowded, &many[..10]);
        let tiny = vec![row("S", "s", "1", Some(1e-320), None, false)];
        assert!(figure_svg(&info(FigureKind::Means), &tiny).is_ok());
    }

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("cooplearn-plot-unit-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn write_csv(path: &Path, rows: &[FigureRow]) {
        crate::experiments::trials::write_atomically(path, rows).unwrap();
    }

    #[test]
    fn a_folder_is_drawn_whole_or_not_at_all() {
        let dir = scratch("whole");
        let e = plot_dir(&dir).unwrap_err();
        assert_eq!(e.path, dir);
        assert!(e.to_string().contains("no figure tables"), "{e}");

        write_csv(&dir.join("figA.csv"), &rows("A", true));
        std::fs::write(dir.join("figB.csv"), "figure,x\n1,2,3\n").unwrap();
        let e = plot_dir(&dir).unwrap_err();
        assert_eq!(e.path, dir.join("figB.csv"));
        assert!(!e.to_string().contains('\n'), "{e}");
        assert!(!dir.join("figA.svg").exists(), "nothing is written");

        write_csv(&dir.join("figB.csv"), &rows("B", false));
        std::fs::write(dir.join("figC.csv"), "").unwrap();
        let e = plot_dir(&dir).unwrap_err();
        assert_eq!(e.path, dir.join("figC.csv"));
        std::fs::remove_file(dir.join("figC.csv")).unwrap();

        // A folder where a picture goes: named, and nothing else is written either.
        std::fs::create_dir(dir.join("figB.png")).unwrap();
        let e = plot_dir(&dir).unwrap_err();
        assert_eq!(e.path, dir.join("figB.png"));
        assert!(!dir.join("figA.svg").exists());
        std::fs::remove_dir(dir.join("figB.png")).unwrap();

        assert_eq!(plot_dir(&dir).unwrap(), 2);
        for f in ["figA.svg", "figA.png", "figB.svg", "figB.png"] {
            assert!(dir.join(f).is_file(), "{f}");
        }
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
