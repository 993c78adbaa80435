//! Figure axes: their ranges, round ticks at the values a sweep ran, and tick labels.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;

use super::style::DataPoint;
use crate::experiments::FigureKind;

/// A tick step of 1, 2, 2.5 or 5 times a power of ten giving about `target` ticks.
pub(crate) fn nice_step(span: f64, target: f64) -> f64 {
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
pub(crate) fn decimals(step: f64) -> usize {
    (0..=9)
        .find(|&d| {
            let scaled = step * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.abs().max(1.0)
        })
        .unwrap_or(9)
}

/// A tick label: fixed decimals, thousands grouped, a true minus sign.
pub(crate) fn tick_label(v: f64, decimals: usize) -> String {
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
pub(crate) fn plain(v: f64) -> String {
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
pub(crate) struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub ticks: Vec<f64>,
    pub decimals: usize,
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

pub(crate) fn x_axis(points: &[DataPoint]) -> Axis {
    // k = ∞ has no place on the axis; it is drawn across it.
    let mut xs: Vec<f64> = points
        .iter()
        .map(|p| p.x)
        .filter(|x| x.is_finite())
        .collect();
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

pub(crate) fn y_axis(points: &[DataPoint], kind: FigureKind) -> Axis {
    let values: Vec<f64> = points
        .iter()
        .filter(|p| p.mean.is_some())
        .flat_map(|p| {
            [p.mean, p.ci_low, p.ci_high]
                .into_iter()
                .flatten()
                .chain(p.trials.iter().copied())
        })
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

#[cfg(test)]
mod tests {
    use super::*;

    fn point(x: f64, mean: Option<f64>, ci: Option<(f64, f64)>) -> DataPoint {
        DataPoint {
            series: "s".into(),
            x,
            mean,
            ci_low: ci.map(|c| c.0),
            ci_high: ci.map(|c| c.1),
            trials: Vec::new(),
        }
    }

    #[test]
    fn axes_have_round_ticks_and_zero_for_increases() {
        let pts = vec![
            point(8.0, Some(-1500.5), Some((-4000.0, 999.25))),
            point(16.0, Some(250.0), None),
            point(24.0, None, None),
            point(8.0, Some(0.1), Some((-0.2, 0.4))),
            point(16.0, Some(3000.0), Some((2000.0, 4000.0))),
        ];
        let y = y_axis(&pts, FigureKind::Increase);
        assert!(y.lo < -4000.0 && y.hi > 4000.0);
        assert!(y.ticks.contains(&0.0));
        assert!(y.ticks.iter().all(|t| *t >= y.lo && *t <= y.hi));
        let x = x_axis(&pts);
        assert_eq!(x.ticks, vec![8.0, 16.0, 24.0]);
        // A mean figure of positive values starts at zero.
        let pos = vec![point(1.0, Some(10.0), Some((2.0, 20.0)))];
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
}
