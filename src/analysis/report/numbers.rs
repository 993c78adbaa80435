//! Numbers as the report prints them: thousands separated, true minus signs, estimates with their intervals.

use crate::analysis::claims::Check;
use crate::experiments::Metric;

/// A whole number with thousands separated by commas, and a true minus sign. It is
/// rounded as Rust's formatter rounds (`{:.0}`, half to even), so the terminal's tables
/// and the report print the same whole number for the same value.
pub(super) fn thousands(x: f64) -> String {
    let whole = format!("{x:.0}");
    let negative = whole.starts_with('-') && whole.trim_start_matches('-') != "0";
    let digits = whole.trim_start_matches('-').to_string();
    let mut out = String::new();
    for (i, ch) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    format!("{}{out}", if negative { "−" } else { "" })
}

/// `one` for a count of 1, `many` otherwise: "1 check", "2 checks".
pub(super) fn plural<'a>(n: usize, one: &'a str, many: &'a str) -> &'a str {
    if n == 1 {
        one
    } else {
        many
    }
}

/// A value of `metric` as the report prints it: steps whole, routes to two places.
pub(super) fn fmt_num(x: f64, metric: Metric) -> String {
    match metric {
        Metric::MissionTime | Metric::RobotSteps | Metric::Messages => thousands(x),
        _ => format!("{}{:.2}", if x < 0.0 { "−" } else { "" }, x.abs()),
    }
}

fn fmt_signed(x: f64, metric: Metric) -> String {
    if x >= 0.0 {
        format!("+{}", fmt_num(x, metric))
    } else {
        fmt_num(x, metric)
    }
}

pub(super) fn fmt_check(c: &Check) -> String {
    fmt_difference(c.estimate, c.interval, c.metric)
}

/// "+3.00 [+1.00, +5.00]": an estimate of `metric` with its interval.
pub(super) fn fmt_difference(
    estimate: Option<f64>,
    interval: Option<crate::stats::Interval>,
    metric: Metric,
) -> String {
    match (estimate, interval) {
        (Some(e), Some(i)) => format!(
            "{} [{}, {}]",
            fmt_signed(e, metric),
            fmt_signed(i.low, metric),
            fmt_signed(i.high, metric)
        ),
        (Some(e), None) => format!("{} (no interval)", fmt_signed(e, metric)),
        _ => "no trials".to_string(),
    }
}

pub(super) fn fmt_p(p: Option<f64>) -> String {
    match p {
        None => "–".to_string(),
        Some(p) if p < 0.0001 => "< 0.0001".to_string(),
        Some(p) => format!("{p:.4}"),
    }
}

/// "1.20 [0.40, 2.00]": a summary's mean with its interval, each number as `show`
/// prints it (`two`, `pct`), or the mean alone without an interval.
pub(super) fn mean_with_interval(
    s: &crate::stats::Summary,
    show: fn(Option<f64>) -> String,
) -> String {
    match s.interval {
        Some(i) => format!(
            "{} [{}, {}]",
            show(s.mean),
            show(Some(i.low)),
            show(Some(i.high))
        ),
        None => show(s.mean),
    }
}

pub(super) fn pct(x: Option<f64>) -> String {
    x.map_or("–".to_string(), |v| format!("{:.0}%", 100.0 * v))
}

pub(super) fn count(x: Option<f64>) -> String {
    x.map_or("–".to_string(), thousands)
}

pub(super) fn two(x: Option<f64>) -> String {
    x.map_or("–".to_string(), |v| format!("{v:.2}"))
}
