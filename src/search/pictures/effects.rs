//! The screening's main effects as a grid of intervals: options down, claims across, each column on its own scale.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::pictures::axes::{decimals, nice_step, tick_label};
use crate::pictures::err;
use crate::pictures::heading::Heading;
use crate::pictures::png::{draw_png, PNG_SCALE};
use crate::pictures::style::{zero_style, Scale};
use crate::pictures::svg::{annotate_svg, data_json, draw_svg};
use crate::pictures::text::{font, register_fonts, text_width};

use super::common::*;

/// The main-effects chart's column width and row height: ~20 claims across and ~15
/// options down come to about 1,500 by 330 pixels of grid.
pub(super) const COLUMN: i32 = 72;
pub(super) const ROW: i32 = 22;
/// Kept clear inside a column at either end of its scale.
pub(super) const INNER: i32 = 6;
/// Far beyond the search (~15 options by ~20 claims), short of an enormous PNG.
pub(super) const MAX_EFFECT_SIDE: usize = 100;

/// One column's scale: round ends with zero between them, and the decimals to name them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct ColumnScale {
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
pub(super) struct EffectGrid<'a> {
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
pub(super) fn side_of_zero(e: &MainEffect) -> RGBColor {
    if e.low > 0.0 {
        ABOVE
    } else if e.high < 0.0 {
        BELOW
    } else {
        ACROSS
    }
}

/// Where a main-effects chart's parts sit, in SVG pixels (see [`HeatLayout`]).
pub(super) struct EffectLayout {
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
pub(super) fn draw_effects<DB: DrawingBackend>(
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
