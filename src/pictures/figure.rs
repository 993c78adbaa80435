//! A figure table drawn the way a paper shows it: title, subtitle, axes, each series'
//! points with their error bars, and a legend.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::{plain, tick_label, x_axis, y_axis, Axis};
use super::err;
use super::heading::Heading;
use super::legend::Legend;
use super::markers::{draw_marker, series_style};
use super::png::{draw_png, PNG_SCALE};
use super::style::{zero_style, DataPoint, Scale};
use super::svg::{annotate_svg, data_json, draw_svg};
use super::text::{font, text_width};
use crate::experiments::tables::FigureRow;
use crate::experiments::{Figure, FigureKind, Metric, Param};

/// A figure's size in SVG pixels. The PNG is [`PNG_SCALE`] times larger, so lines and
/// text stay smooth when it is printed or shrunk into a page.
pub const FIGURE_SIZE: (u32, u32) = (900, 620);

/// What a drawing needs beyond the rows: the words around the numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureInfo {
    pub id: String,
    pub title: String,
    pub kind: FigureKind,
    pub x_label: String,
    pub y_label: String,
    /// Dashed vertical lines across the chart, and what they mark.
    pub marks: Option<Marks>,
}

/// x values a figure marks with a dashed vertical line (the step a fault strikes), and
/// what they are, for the subtitle.
#[derive(Clone, Debug, PartialEq)]
pub struct Marks {
    pub at: Vec<f64>,
    pub meaning: String,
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
            marks: None,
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
            marks: None,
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
            // k = ∞ is the one x a table may hold that is not a number.
            let x: f64 = match r.x.trim() {
                "inf" => f64::INFINITY,
                text => text
                    .parse()
                    .ok()
                    .filter(|x: &f64| x.is_finite())
                    .ok_or_else(|| format!("line {line}: x '{}' is not a number", r.x))?,
            };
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
                trials: Vec::new(),
            })
        })
        .collect()
}

/// The trials behind each row, by series and x, as [`DataPoint::trials`]; a row with
/// none listed has none drawn.
pub type Trials = [(String, String, Vec<f64>)];

/// The points of the rows with their trials (see [`data_points`]).
fn points_with(rows: &[FigureRow], trials: &Trials) -> Result<Vec<DataPoint>, String> {
    let mut points = data_points(rows)?;
    for (p, r) in points.iter_mut().zip(rows) {
        if let Some((_, _, t)) = trials.iter().find(|(s, x, _)| *s == r.series && *x == r.x) {
            if let Some(bad) = t.iter().find(|v| !v.is_finite()) {
                return Err(format!("a trial of {} at x = {} is {bad}", r.series, r.x));
            }
            p.trials = t.clone();
        }
    }
    Ok(points)
}

/// The line under the title: what a point is and what its bar is, from the rows.
fn subtitle(info: &FigureInfo, rows: &[FigureRow], points: &[DataPoint]) -> Vec<String> {
    let mut parts = Vec::new();
    // A table no manifest describes is already titled "Figure X".
    if info.title != format!("Figure {}", info.id) {
        parts.push(format!("Figure {}", info.id));
    }
    parts.push(match info.kind {
        FigureKind::Means => "points: mean over the trials".to_string(),
        FigureKind::Increase => "points: treatment mean \u{2212} baseline mean".to_string(),
    });
    if let Some(m) = &info.marks {
        parts.push(format!("dashed red lines: {}", m.meaning));
    }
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
    if points.iter().any(|p| !p.trials.is_empty()) {
        parts.push(match info.kind {
            FigureKind::Means => "dots: the trials".to_string(),
            FigureKind::Increase => {
                "dots: the trials, each treatment trial minus the baseline mean".to_string()
            }
        });
    }
    if let Some(r) = drawn.iter().find(|r| r.x.trim() == "inf") {
        parts.push(format!(
            "dashed: {} = inf, which has no place on the axis",
            r.x_name
        ));
    }
    if rows.len() > drawn.len() {
        let missing = rows.len() - drawn.len();
        let points = if missing == 1 { "point" } else { "points" };
        parts.push(format!("not drawn: {missing} {points} without a mean"));
    }
    parts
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

/// Draws one figure on any backend, every length times `s`: the heading, the legend's
/// room kept at the bottom, the chart in between.
fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    info: &FigureInfo,
    rows: &[FigureRow],
    points: &[DataPoint],
    s: f64,
) -> Result<(), String> {
    let sc = Scale(s);
    let (width, height) = root.dim_in_pixel();
    root.fill(&WHITE).map_err(err)?;

    let margin = sc.px(18.0);
    let text_width_max = width.saturating_sub(2 * margin as u32);
    let heading = Heading::new(
        &info.title,
        &subtitle(info, rows, points),
        sc,
        text_width_max,
    );
    let top = heading.draw(root, margin, sc)?;

    // The legend's rows, packed to the width, laid out before the chart takes the rest.
    let series = series_of(points);
    let legend = Legend::new(info.kind, &series, sc, text_width_max);
    let legend_top = height as i32 - margin - legend.height();
    let chart_bottom = legend_top - sc.px(8.0);

    let chart_area = root.clone().shrink(
        (0, top),
        (width, (chart_bottom - top).max(sc.px(50.0)) as u32),
    );
    let xa = x_axis(points);
    let mut chart = draw_axes(&chart_area, info, xa.clone(), y_axis(points, info.kind), sc)?;
    if info.kind == FigureKind::Increase {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(xa.lo, 0.0), (xa.hi, 0.0)],
                zero_style(sc),
            )))
            .map_err(err)?;
    }
    if let Some(m) = &info.marks {
        for &x in m.at.iter().filter(|&&x| x >= xa.lo && x <= xa.hi) {
            draw_mark(root, &chart, x, sc)?;
        }
    }
    draw_series(root, &chart, points, &series, sc)?;
    legend.draw(root, legend_top)?;
    root.present().map_err(err)?;
    Ok(())
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// Builds the chart on its area and draws its axes, ticks, labels and grid.
fn draw_axes<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    info: &FigureInfo,
    xa: Axis,
    ya: Axis,
    sc: Scale,
) -> Result<Chart<'a, DB>, String> {
    let tick_font = font(15.0 * sc.0, false);
    let axis_font = font(17.0 * sc.0, false);
    let y_label_w = ya
        .ticks
        .iter()
        .map(|&t| text_width(&tick_font, &tick_label(t, ya.decimals)))
        .max()
        .unwrap_or(0) as i32;
    let (x_ticks, y_ticks) = (xa.ticks.len(), ya.ticks.len());
    let (x_decimals, y_decimals) = (xa.decimals, ya.decimals);
    let x_fmt = move |v: &f64| tick_label(*v, x_decimals);
    let y_fmt = move |v: &f64| tick_label(*v, y_decimals);
    let mut chart = ChartBuilder::on(area)
        .margin_left(sc.px(18.0))
        .margin_right(sc.px(28.0))
        .margin_top(sc.px(6.0))
        .x_label_area_size(sc.px(56.0))
        .y_label_area_size(y_label_w + sc.px(44.0))
        .build_cartesian_2d(xa, ya)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(info.x_label.as_str())
        .y_desc(info.y_label.as_str())
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .disable_x_mesh()
        .x_labels(x_ticks)
        .y_labels(y_ticks)
        .bold_line_style(RGBColor(228, 228, 228).stroke_width(sc.stroke(1.0)))
        .light_line_style(TRANSPARENT)
        .axis_style(RGBColor(60, 60, 60).stroke_width(sc.stroke(1.0)))
        .set_all_tick_mark_size(sc.px(5.0))
        .label_style(tick_font.color(&BLACK))
        .axis_desc_style(axis_font.color(&BLACK))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// Draws every series' points: lines first, then bars, then markers, so every marker
/// shows on top. Series sit side by side at each x, a few pixels apart, so their bars
/// do not hide one another; the ticks stay at the true x values.
fn draw_series<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart<'_, DB>,
    points: &[DataPoint],
    series: &[String],
    sc: Scale,
) -> Result<(), String> {
    let mut xs: Vec<f64> = points
        .iter()
        .map(|p| p.x)
        .filter(|x| x.is_finite())
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let min_gap = xs
        .windows(2)
        .map(|w| chart.backend_coord(&(w[1], 0.0)).0 - chart.backend_coord(&(w[0], 0.0)).0)
        .min()
        .unwrap_or(i32::MAX);
    let n = series.len();
    let dodge = if n > 1 {
        (0.45 * min_gap as f64 / n as f64).min(7.0 * sc.0)
    } else {
        0.0
    };
    let at = |i: usize, x: f64, y: f64| {
        let (px_x, px_y) = chart.backend_coord(&(x, y));
        let shift = (i as f64 - (n as f64 - 1.0) / 2.0) * dodge;
        (px_x + shift.round() as i32, px_y)
    };
    let mine = |name: &String| -> Vec<&DataPoint> {
        points
            .iter()
            .filter(|p| &p.series == name && p.x.is_finite())
            .collect()
    };
    for (i, name) in series.iter().enumerate() {
        let (colour, _) = series_style(i);
        draw_line(root, &mine(name), &xs, |x, y| at(i, x, y), colour, sc)?;
        for p in points
            .iter()
            .filter(|p| &p.series == name && p.x.is_infinite())
        {
            if let Some(m) = p.mean {
                draw_level(root, chart, m, colour, sc)?;
            }
        }
    }
    for (i, name) in series.iter().enumerate() {
        let (colour, _) = series_style(i);
        draw_bars(root, &mine(name), |x, y| at(i, x, y), colour, sc)?;
    }
    for (i, name) in series.iter().enumerate() {
        let (colour, marker) = series_style(i);
        for p in mine(name) {
            if let Some(m) = p.mean {
                draw_marker(root, marker, at(i, p.x, m), 5.0 * sc.0, colour, sc.0)?;
            }
        }
    }
    // The trials as small hollow dots just right of their point's bar.
    for (i, name) in series.iter().enumerate() {
        let (colour, _) = series_style(i);
        let dot = colour.mix(0.7).stroke_width(sc.stroke(1.0));
        for p in mine(name) {
            for &v in &p.trials {
                let (x, y) = at(i, p.x, v);
                root.draw(&Circle::new((x + sc.px(5.0), y), sc.px(2.2), dot))
                    .map_err(err)?;
            }
        }
    }
    Ok(())
}

/// The fewest x values a figure must have for its series to be drawn as lines.
pub const FEWEST_TO_JOIN: usize = 3;

/// A series' line. A line claims a trend between its points, so it joins only points at
/// neighbouring x values of the figure (`xs`, sorted), and only when the figure has at
/// least [`FEWEST_TO_JOIN`] of them: two levels of a factor (k = 0.5 and 2) are two
/// points, not a trend. It breaks where a mean is missing or the series skips an x.
fn draw_line<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    points: &[&DataPoint],
    xs: &[f64],
    at: impl Fn(f64, f64) -> (i32, i32),
    colour: RGBColor,
    sc: Scale,
) -> Result<(), String> {
    if xs.len() < FEWEST_TO_JOIN {
        return Ok(());
    }
    let grid = |x: f64| xs.iter().position(|&v| v == x);
    let mut runs: Vec<Vec<(i32, i32)>> = vec![Vec::new()];
    let mut last: Option<usize> = None;
    for p in points {
        let here = grid(p.x);
        let next_to_last = matches!((last, here), (Some(a), Some(b)) if b == a + 1);
        match p.mean {
            Some(m) => {
                if !next_to_last {
                    runs.push(Vec::new());
                }
                if let Some(run) = runs.last_mut() {
                    run.push(at(p.x, m));
                }
                last = here;
            }
            None => last = None,
        }
    }
    let line = colour.mix(0.8).stroke_width(sc.stroke(2.0));
    for r in runs.into_iter().filter(|r| r.len() > 1) {
        root.draw(&PathElement::new(r, line)).map_err(err)?;
    }
    Ok(())
}

/// A point with no place on the x axis (k = ∞) as a dashed level across the chart at
/// its mean, so a means figure over k still shows plain sharing.
fn draw_level<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart<'_, DB>,
    mean: f64,
    colour: RGBColor,
    sc: Scale,
) -> Result<(), String> {
    let range = chart.x_range();
    let (x0, x1) = (range.start, range.end);
    let (a, b) = (
        chart.backend_coord(&(x0, mean)),
        chart.backend_coord(&(x1, mean)),
    );
    let style = colour.mix(0.8).stroke_width(sc.stroke(1.5));
    draw_dashed(root, a, (b.0, a.1), style, sc)
}

/// A dashed line from `a` to `b` along one axis (right or down), the figures' one dash.
fn draw_dashed<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: (i32, i32),
    b: (i32, i32),
    style: ShapeStyle,
    sc: Scale,
) -> Result<(), String> {
    let (dx, dy) = ((b.0 - a.0).signum(), (b.1 - a.1).signum());
    let length = (b.0 - a.0).abs() + (b.1 - a.1).abs();
    let at = |t: i32| (a.0 + dx * t, a.1 + dy * t);
    let (dash, gap) = (sc.px(8.0), sc.px(5.0));
    let mut t = 0;
    while t < length {
        let end = (t + dash).min(length);
        root.draw(&PathElement::new(vec![at(t), at(end)], style))
            .map_err(err)?;
        t = end + gap;
    }
    Ok(())
}

/// A marked x (a fault's step) as a dashed red line from the chart's bottom to its top.
fn draw_mark<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart<'_, DB>,
    x: f64,
    sc: Scale,
) -> Result<(), String> {
    let range = chart.y_range();
    let (bottom, top) = (
        chart.backend_coord(&(x, range.start)),
        chart.backend_coord(&(x, range.end)),
    );
    let style = RGBColor(200, 40, 40).mix(0.8).stroke_width(sc.stroke(1.5));
    draw_dashed(root, top, (top.0, bottom.1), style, sc)
}

/// A series' error bars, capped, where a point has a mean and both interval ends.
fn draw_bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    points: &[&DataPoint],
    at: impl Fn(f64, f64) -> (i32, i32),
    colour: RGBColor,
    sc: Scale,
) -> Result<(), String> {
    let bar = colour.stroke_width(sc.stroke(1.6));
    for p in points {
        let (Some(_), Some(lo), Some(hi)) = (p.mean, p.ci_low, p.ci_high) else {
            continue;
        };
        let a = at(p.x, lo);
        let b = at(p.x, hi);
        let cap = sc.px(4.0);
        for (from, to) in [
            (a, b),
            ((a.0 - cap, a.1), (a.0 + cap, a.1)),
            ((b.0 - cap, b.1), (b.0 + cap, b.1)),
        ] {
            root.draw(&PathElement::new(vec![from, to], bar))
                .map_err(err)?;
        }
    }
    Ok(())
}

/// A figure as SVG text, its numbers in `<desc id="cooplearn-data">` as a JSON array of
/// [`DataPoint`]s, one per row.
pub fn figure_svg(info: &FigureInfo, rows: &[FigureRow]) -> Result<String, String> {
    figure_svg_with(info, rows, &[])
}

/// [`figure_svg`] with the trials behind each point drawn beside its bar.
pub fn figure_svg_with(
    info: &FigureInfo,
    rows: &[FigureRow],
    trials: &Trials,
) -> Result<String, String> {
    let points = points_with(rows, trials)?;
    let svg = draw_svg(FIGURE_SIZE, |root| {
        draw_figure(root, info, rows, &points, 1.0)
    })?;
    let json = data_json(&points)?;
    Ok(annotate_svg(&svg, &info.title, &json))
}

/// A figure as PNG bytes, [`PNG_SCALE`] times [`FIGURE_SIZE`].
pub fn figure_png(info: &FigureInfo, rows: &[FigureRow]) -> Result<Vec<u8>, String> {
    figure_png_with(info, rows, &[])
}

/// [`figure_png`] with the trials behind each point drawn beside its bar.
pub fn figure_png_with(
    info: &FigureInfo,
    rows: &[FigureRow],
    trials: &Trials,
) -> Result<Vec<u8>, String> {
    let points = points_with(rows, trials)?;
    let size = (FIGURE_SIZE.0 * PNG_SCALE, FIGURE_SIZE.1 * PNG_SCALE);
    draw_png(size, |root| {
        draw_figure(root, info, rows, &points, PNG_SCALE as f64)
    })
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// A row as the runner writes it, with only what a drawing reads filled in.
    pub fn row(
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
    pub fn rows(figure: &str, increase: bool) -> Vec<FigureRow> {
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
            marks: None,
        }
    }

    /// The series lines of an SVG: the polylines drawn at a line's opacity, each as its
    /// number of points.
    fn series_lines(svg: &str) -> Vec<usize> {
        svg.split("<polyline")
            .skip(1)
            .filter(|e| e.contains("opacity=\"0.8\""))
            .map(|e| {
                let points = e.split("points=\"").nth(1).unwrap();
                points[..points.find('"').unwrap()]
                    .split_whitespace()
                    .count()
            })
            .collect()
    }

    /// Lines join neighbouring x values of a figure with at least three; two levels of
    /// a factor are points, not a trend, and a series that skips an x breaks there.
    #[test]
    fn lines_join_only_neighbouring_x_values_of_enough_of_them() {
        let means = |xs: &[(&str, &str)]| {
            let rows: Vec<FigureRow> = xs
                .iter()
                .map(|(series, x)| row("T", series, x, Some(x.parse().unwrap()), None, false))
                .collect();
            series_lines(&figure_svg(&info(FigureKind::Means), &rows).unwrap())
        };
        assert_eq!(
            means(&[("a", "0.5"), ("a", "2"), ("b", "0.5"), ("b", "2")]),
            Vec::<usize>::new()
        );
        assert_eq!(means(&[("a", "8"), ("a", "16"), ("a", "24")]), vec![3]);
        // b has no point at 16: its 8 and 24 are not neighbours, so b draws no line.
        assert_eq!(
            means(&[
                ("a", "8"),
                ("a", "16"),
                ("a", "24"),
                ("b", "8"),
                ("b", "24")
            ]),
            vec![3]
        );
    }

    /// k = ∞ in a means figure over k is drawn as a dashed level, and the figure says so.
    #[test]
    fn k_inf_is_drawn_across_a_means_figure() {
        let mut rows: Vec<FigureRow> = ["0", "0.5", "1"]
            .iter()
            .map(|x| row("T", "local", x, Some(10.0), None, false))
            .collect();
        rows.push(row(
            "T",
            "local",
            "inf",
            Some(40.0),
            Some((38.0, 42.0)),
            false,
        ));
        for r in &mut rows {
            r.x_name = "k".to_string();
        }
        let points = data_points(&rows).unwrap();
        assert_eq!(points[3].x, f64::INFINITY);
        let svg = figure_svg(&info(FigureKind::Means), &rows).unwrap();
        assert!(
            svg.contains("dashed: k = inf, which has no place on the axis"),
            "{svg}"
        );
        let lines = series_lines(&svg);
        assert_eq!(lines[0], 3, "the finite points are joined");
        assert!(
            lines.len() > 5 && lines[1..].iter().all(|&n| n == 2),
            "dashes: {lines:?}"
        );
        // The data records it as "inf", and reads back.
        let desc = svg.split("<desc").nth(1).unwrap();
        assert!(desc.contains("\"x\":\"inf\""), "{desc}");
        let y = y_axis(&points, FigureKind::Means);
        assert!(y.hi >= 42.0, "the level is on the chart");
    }

    #[test]
    fn svg_is_titled_and_says_what_it_shows() {
        for (kind, increase) in [(FigureKind::Means, false), (FigureKind::Increase, true)] {
            let rows = rows("T", increase);
            let svg = figure_svg(&info(kind), &rows).unwrap();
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
}
