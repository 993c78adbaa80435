//! Tables from trials: each figure of the thesis as a tidy CSV (one row per plotted point), a per-point summary of every measure, and the summary printed after a sweep.

use std::collections::HashMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::experiments::params::mission_params;
use crate::experiments::trials::TrialRecord;
use crate::experiments::{Figure, FigureKind, Metric, Param, ParamValue, Plan, Point, PointId};
use crate::model::policy::K;
use crate::stats::{self, TTest};

/// One plotted point of a figure, as a row of `fig1_N.csv`. For a "means" figure
/// `mean` and the interval are the metric's; for an "increase" figure they are the
/// treatment mean minus the baseline mean and the two-sample interval of that
/// difference, and the baseline columns are filled in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FigureRow {
    pub figure: String,
    pub x_name: String,
    /// The x value as the parameter prints it (`8`, `0.5`).
    pub x: String,
    pub series: String,
    pub metric: String,
    pub mean: Option<f64>,
    pub ci_low: Option<f64>,
    pub ci_high: Option<f64>,
    pub confidence: f64,
    /// Trials that entered the mean (of the treatment, for an increase).
    pub n: usize,
    /// Trials left out because they were censored (or had no value of the metric).
    pub n_excluded: usize,
    pub sd: Option<f64>,
    pub baseline_mean: Option<f64>,
    pub treatment_mean: Option<f64>,
    pub n_baseline: Option<usize>,
    pub p_value: Option<f64>,
    pub significant: Option<bool>,
    /// "welch" or "pooled" for an increase.
    pub test: Option<String>,
    /// Why a cell is empty, or what was left out.
    pub note: String,
}

/// The `points.csv` row's view of the parameter table: the point's parameters (the
/// testbed by name only), then the measures of one metric.
macro_rules! point_row_view {
    (() $(
        $(#[$doc:meta])*
        $field:ident : $ty:ty $(, $comp:ident : $cty:ty)? {
            default: $default:expr,
            param: $P:ident, $label:literal, nest $nest:literal,
            spec: $raw:ty => $how:ident $(($rule:ident))?, baseline: $bl:ident,
            seed: $seed:ident $(($noun:literal))?,
            flag: $(#[$fattr:meta])* $flag:ident : $fty:ty => $fhow:ident $(($frule:ident))?,
        }
    )*) => {
        /// The measures of one point, as a row of `points.csv`.
        #[derive(Clone, Debug, PartialEq, Serialize)]
        pub struct PointRow {
            $( $(#[$doc])* pub $field: $ty, )*
            pub metric: String,
            pub n: usize,
            pub n_excluded: usize,
            pub n_censored: usize,
            pub mean: Option<f64>,
            pub sd: Option<f64>,
            pub ci_low: Option<f64>,
            pub ci_high: Option<f64>,
            pub confidence: f64,
        }

        impl PointRow {
            /// The row of `metric` at `p`, its measures still empty.
            fn blank(p: &Point, metric: Metric, confidence: f64) -> PointRow {
                PointRow {
                    $( $field: p.$field.clone(), )*
                    metric: metric.name().to_string(),
                    n: 0,
                    n_excluded: 0,
                    n_censored: 0,
                    mean: None,
                    sd: None,
                    ci_low: None,
                    ci_high: None,
                    confidence,
                }
            }
        }
    };
}

mission_params!(point_row_view);

/// The trials of each point, by point, in trial order.
pub struct Samples<'a> {
    by_key: HashMap<PointId, Vec<&'a TrialRecord>>,
    include_censored: bool,
}

impl<'a> Samples<'a> {
    pub fn new(records: &'a [TrialRecord], include_censored: bool) -> Samples<'a> {
        let mut by_key: HashMap<PointId, Vec<&TrialRecord>> = HashMap::new();
        for r in records {
            by_key.entry(r.point().id()).or_default().push(r);
        }
        for v in by_key.values_mut() {
            v.sort_by_key(|r| r.trial);
        }
        Samples {
            by_key,
            include_censored,
        }
    }

    /// The trials of a point.
    pub fn trials(&self, p: &Point) -> &[&'a TrialRecord] {
        self.by_key.get(&p.id()).map_or(&[], |v| v.as_slice())
    }

    /// The values of `metric` at a point, and how many trials gave none.
    pub fn values(&self, p: &Point, metric: Metric) -> (Vec<f64>, usize) {
        let values: Vec<f64> = self
            .indexed(p, metric)
            .into_iter()
            .map(|(_, v)| v)
            .collect();
        let excluded = self.trials(p).len() - values.len();
        (values, excluded)
    }

    /// The values of `metric` at a point with their trial indices, as [`Samples::values`]
    /// keeps them.
    pub fn indexed(&self, p: &Point, metric: Metric) -> Vec<(u32, f64)> {
        self.trials(p)
            .iter()
            // The alarm's and RTC's measures do not depend on the mission finishing: a
            // broken motor's missions are all censored, and their alarms and successions
            // count all the same.
            .filter(|r| {
                self.include_censored
                    || !r.censored
                    || metric.is_alarm_measure()
                    || metric.is_rtc_measure()
            })
            .filter_map(|r| Some((r.trial, r.metric(metric, self.include_censored)?)))
            .collect()
    }

    pub fn censored(&self, p: &Point) -> usize {
        self.trials(p).iter().filter(|r| r.censored).count()
    }
}

/// A derived statistic as the tables write it: rounded to 12 significant digits. The
/// trials themselves are exact, but t quantiles and p-values go through the platform's
/// `ln`/`exp`, which may differ in the last bit between platforms; 12 digits keep the
/// tables byte-identical everywhere and lose nothing a 10-trial mean can carry.
fn sig(x: Option<f64>) -> Option<f64> {
    x.map(|v| {
        format!("{v:.11e}")
            .parse()
            .expect("a formatted float parses")
    })
}

fn note(n: usize, excluded: usize, n_baseline: Option<usize>) -> String {
    let mut parts = Vec::new();
    if excluded > 0 {
        parts.push(format!(
            "{excluded} trial(s) excluded (censored or no value)"
        ));
    }
    if n < 2 || n_baseline.is_some_and(|b| b < 2) {
        parts.push("no interval: fewer than 2 trials".to_string());
    }
    parts.join("; ")
}

/// The trials behind each plotted point of a figure, by series and x (as its rows name
/// them): each trial's value, or for an increase figure each treatment trial minus the
/// baseline's mean, so the trials scatter around the plotted increase.
pub fn figure_trials(
    plan: &Plan,
    figure: &Figure,
    samples: &Samples<'_>,
) -> Vec<(String, String, Vec<f64>)> {
    let mut out = Vec::new();
    for p in plan.points.iter().filter(|p| figure.selects(p)) {
        let offset = match figure.kind {
            FigureKind::Means => 0.0,
            FigureKind::Increase => {
                let Some(b) = plan.baseline_of(p) else {
                    continue;
                };
                match stats::mean(&samples.values(b, figure.metric).0) {
                    Some(m) => m,
                    None => continue,
                }
            }
        };
        let value = p.get(figure.x);
        if value.as_f64().is_none() {
            continue;
        }
        let trials = samples
            .values(p, figure.metric)
            .0
            .into_iter()
            .map(|v| v - offset)
            .collect();
        out.push((figure.series_of(p), value.to_string(), trials));
    }
    out
}

/// The rows of one figure: one per plotted point, by series (in order of first
/// appearance) and then by x.
pub fn figure_rows(plan: &Plan, figure: &Figure, samples: &Samples<'_>) -> Vec<FigureRow> {
    let mut rows: Vec<(usize, f64, FigureRow)> = Vec::new();
    let mut series_order: Vec<String> = Vec::new();
    for p in plan.points.iter().filter(|p| figure.selects(p)) {
        let baseline = match figure.kind {
            FigureKind::Means => None,
            FigureKind::Increase => match plan.baseline_of(p) {
                Some(b) => Some(b),
                None => continue,
            },
        };
        let value = p.get(figure.x);
        // k = ∞ has no place on a k axis, but a means figure keeps it, last (`x` reads
        // "inf"), for the picture to draw across the chart rather than lose it.
        let x = match value {
            ParamValue::K(Some(K::Infinite)) if figure.kind == FigureKind::Means => f64::INFINITY,
            _ => match value.as_f64() {
                Some(x) => x,
                None => continue,
            },
        };
        let series = figure.series_of(p);
        let order = match series_order.iter().position(|s| *s == series) {
            Some(i) => i,
            None => {
                series_order.push(series.clone());
                series_order.len() - 1
            }
        };
        let (values, excluded) = samples.values(p, figure.metric);
        let mut row =
            FigureRow::unfilled(figure, value.to_string(), series, values.len(), excluded);
        fill_stats(&mut row, &values, baseline, samples, figure, plan.test);
        row.note = note(row.n, row.n_excluded, row.n_baseline);
        rows.push((order, x, row));
    }
    rows.sort_by(|(a, xa, _), (b, xb, _)| a.cmp(b).then(xa.total_cmp(xb)));
    rows.into_iter().map(|(_, _, r)| r).collect()
}

/// A figure row's statistics: the summary of `values` at a means figure's point, or at an
/// increase figure's its comparison with the point's baseline.
fn fill_stats(
    row: &mut FigureRow,
    values: &[f64],
    baseline: Option<&Point>,
    samples: &Samples<'_>,
    figure: &Figure,
    test: TTest,
) {
    match baseline {
        None => fill_means(row, values, figure.confidence),
        Some(b) => {
            let (base, base_excluded) = samples.values(b, figure.metric);
            let c = stats::compare(&base, values, figure.confidence, test);
            row.mean = sig(c.difference);
            row.sd = sig(stats::sample_sd(values));
            row.ci_low = sig(c.interval.map(|i| i.low));
            row.ci_high = sig(c.interval.map(|i| i.high));
            row.baseline_mean = sig(c.baseline_mean);
            row.treatment_mean = sig(c.treatment_mean);
            row.n_baseline = Some(base.len());
            row.p_value = sig(c.p_value);
            row.significant = c.significant();
            row.test = Some(test.to_string());
            row.n_excluded += base_excluded;
        }
    }
}

impl FigureRow {
    /// `figure`'s row at `x` in `series` over `n` values (`n_excluded` left out), its
    /// statistics not yet filled in.
    fn unfilled(
        figure: &Figure,
        x: String,
        series: String,
        n: usize,
        n_excluded: usize,
    ) -> FigureRow {
        FigureRow {
            x,
            series,
            n,
            n_excluded,
            ..FigureRow::blank(
                &figure.id,
                figure.x.name(),
                figure.metric.name(),
                figure.confidence,
            )
        }
    }

    /// A row of figure `id` of `metric` over `x_name` at `confidence`, with nothing in
    /// it yet.
    fn blank(id: &str, x_name: &str, metric: &str, confidence: f64) -> FigureRow {
        FigureRow {
            figure: id.to_string(),
            x_name: x_name.to_string(),
            x: String::new(),
            series: String::new(),
            metric: metric.to_string(),
            mean: None,
            ci_low: None,
            ci_high: None,
            confidence,
            n: 0,
            n_excluded: 0,
            sd: None,
            baseline_mean: None,
            treatment_mean: None,
            n_baseline: None,
            p_value: None,
            significant: None,
            test: None,
            note: String::new(),
        }
    }
}

/// A means row's statistics: the mean of `values`, their sd and t interval.
fn fill_means(row: &mut FigureRow, values: &[f64], confidence: f64) {
    let s = stats::summarise(values, confidence);
    row.mean = sig(s.mean);
    row.sd = sig(s.sd);
    row.ci_low = sig(s.interval.map(|i| i.low));
    row.ci_high = sig(s.interval.map(|i| i.high));
}

/// A means figure's row for values not drawn from a plan's points (a receiver-operating
/// curve's, `crate::analysis::roc`): `figure`'s point at `x` of `x_name` in `series`,
/// the mean of `values` of `metric` with its t interval at `confidence`.
pub fn means_row(figure: &Figure, x: String, series: String, values: &[f64]) -> FigureRow {
    let mut row = FigureRow::unfilled(figure, x, series, values.len(), 0);
    fill_means(&mut row, values, figure.confidence);
    row.note = note(row.n, 0, None);
    row
}

/// A means row of a figure that is no figure of the plan, over an x that is no
/// parameter (a series' step, `crate::analysis::utility`): figure `id`'s point at `x`
/// of `x_name` in `series`, the mean of `values` of `metric` with its t interval.
pub fn series_means_row(
    (id, confidence): (&str, f64),
    (x_name, x): (&str, String),
    (metric, series): (&str, String),
    values: &[f64],
) -> FigureRow {
    let mut row = FigureRow {
        x,
        series,
        n: values.len(),
        ..FigureRow::blank(id, x_name, metric, confidence)
    };
    fill_means(&mut row, values, confidence);
    row.note = note(row.n, 0, None);
    row
}

/// Every measure at every point, at the plan's confidence.
pub fn point_rows(plan: &Plan, samples: &Samples<'_>) -> Vec<PointRow> {
    let mut rows = Vec::new();
    for p in &plan.points {
        let has_alarm = p.has_fault_columns();
        let has_rtc = p.rtc.is_some();
        let listed =
            |m: &Metric| (has_alarm || !m.is_alarm_measure()) && (has_rtc || !m.is_rtc_measure());
        for metric in Metric::all().filter(listed) {
            let (values, excluded) = samples.values(p, metric);
            let s = stats::summarise(&values, plan.confidence);
            rows.push(PointRow {
                n: values.len(),
                n_excluded: excluded,
                n_censored: samples.censored(p),
                mean: sig(s.mean),
                sd: sig(s.sd),
                ci_low: sig(s.interval.map(|i| i.low)),
                ci_high: sig(s.interval.map(|i| i.high)),
                ..PointRow::blank(p, metric, plan.confidence)
            });
        }
    }
    rows
}

fn num(x: Option<f64>, signed: bool) -> String {
    match x {
        None => "-".to_string(),
        Some(v) if v.abs() >= 1000.0 => {
            if signed {
                format!("{v:+.0}")
            } else {
                format!("{v:.0}")
            }
        }
        Some(v) => {
            if signed {
                format!("{v:+.2}")
            } else {
                format!("{v:.2}")
            }
        }
    }
}

/// The summary printed after a sweep (or, with `shard`, one shard of it): each figure
/// as a table, and a loud warning for any censored trial.
pub fn summary(
    plan: &Plan,
    tables: &[(Figure, Vec<FigureRow>)],
    samples: &Samples<'_>,
    shard: bool,
) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{}", plan.title);
    let trials: usize = plan.points.iter().map(|p| samples.trials(p).len()).sum();
    let _ = writeln!(
        out,
        "{} points {} {} trials{}",
        plan.points.len(),
        // A shard holds a share of the plan's trials: "× 4 trials, this shard's 10",
        // not "x 4 trials = 10" (a product that is not one).
        if shard { "×" } else { "x" },
        plan.trials,
        if shard {
            format!(", this shard's {trials} trials")
        } else {
            format!(" = {trials} trials")
        }
    );
    for (figure, rows) in tables {
        let _ = writeln!(out);
        match figure.kind {
            FigureKind::Means => means_table(&mut out, figure, rows),
            FigureKind::Increase => increase_table(&mut out, figure, rows, plan.test),
        }
    }
    out
}

/// The width of a summary table's series column: its longest series, at least 6.
fn series_width(rows: &[FigureRow]) -> usize {
    rows.iter()
        .map(|r| r.series.chars().count())
        .max()
        .unwrap_or(0)
        .max(6)
}

/// A means figure's table in the summary: each point's mean and t interval.
fn means_table(out: &mut String, figure: &Figure, rows: &[FigureRow]) {
    let w = series_width(rows);
    let level = format!("{:.0}%", figure.confidence * 100.0);
    let _ = writeln!(
        out,
        "Figure {}: {} ({}, mean and {level} t interval)",
        figure.id,
        figure.caption,
        figure.metric.name()
    );
    let _ = writeln!(
        out,
        "  {:>8}  {:<w$} {:>10}  {:>23}  {:>5}",
        figure.x.name(),
        "series",
        "mean",
        "interval",
        "n"
    );
    for r in rows {
        let _ = writeln!(
            out,
            "  {:>8}  {:<w$} {:>10}  [{:>10}, {:>10}]  {:>5}",
            r.x,
            r.series,
            num(r.mean, false),
            num(r.ci_low, false),
            num(r.ci_high, false),
            r.n
        );
    }
}

/// An increase figure's table in the summary: each point's difference from its baseline,
/// with the interval, p and significance of `test`.
fn increase_table(out: &mut String, figure: &Figure, rows: &[FigureRow], test: TTest) {
    let w = series_width(rows);
    let level = format!("{:.0}%", figure.confidence * 100.0);
    let test = match test {
        TTest::Welch => "Welch",
        TTest::Pooled => "pooled",
    };
    let _ = writeln!(
        out,
        "Figure {}: {} ({}, treatment - baseline, {level} {test} interval)",
        figure.id,
        figure.caption,
        figure.metric.name()
    );
    let _ = writeln!(
        out,
        "  {:>8}  {:<w$} {:>10}  {:>23}  {:>8}  {:>4}  {:>7}",
        figure.x.name(),
        "series",
        "increase",
        "interval",
        "p",
        "sig",
        "n"
    );
    for r in rows {
        let sig = match r.significant {
            Some(true) => "yes",
            Some(false) => "no",
            None => "-",
        };
        let p = r.p_value.map_or("-".to_string(), |p| format!("{p:.4}"));
        let _ = writeln!(
            out,
            "  {:>8}  {:<w$} {:>10}  [{:>10}, {:>10}]  {:>8}  {:>4}  {:>3}/{:<3}",
            r.x,
            r.series,
            num(r.mean, true),
            num(r.ci_low, true),
            num(r.ci_high, true),
            p,
            sig,
            r.n,
            r.n_baseline.unwrap_or(0)
        );
    }
}

/// A loud warning naming every point with censored trials, or `None` if there are none.
pub fn censored_warning(plan: &Plan, samples: &Samples<'_>) -> Option<String> {
    let censored: Vec<(&Point, usize)> = plan
        .points
        .iter()
        .map(|p| (p, samples.censored(p)))
        .filter(|(_, c)| *c > 0)
        .collect();
    if censored.is_empty() {
        return None;
    }
    let total: usize = censored.iter().map(|(_, c)| c).sum();
    let mut out = format!(
        "WARNING: {total} censored trial(s) reached max_steps with goals left. They are excluded \
         from the means (unless --include-censored), which biases mission times downwards. \
         Raise --max-steps to finish them. Censored trials per point:\n"
    );
    // A search over readings can censor at hundreds of points; trials.csv has them all.
    let shown = censored.len().min(MAX_LISTED);
    let more = censored.len() - shown;
    let label = |p: &Point| {
        format!(
            "{} robots, {} goals, {}{}",
            p.robots,
            p.goals,
            p.describe(Param::K),
            p.describe_options()
        )
    };
    let labels: Vec<String> = censored.iter().map(|(p, _)| label(p)).collect();
    let telling = telling_params(&censored, &labels);
    for ((p, c), label) in censored.into_iter().zip(labels).take(shown) {
        let more: String = telling
            .iter()
            .map(|&q| format!(", {}", p.describe(q)))
            .collect();
        let _ = writeln!(out, "  {label}{more}: {c} of {}", samples.trials(p).len());
    }
    if more > 0 {
        let _ = writeln!(
            out,
            "  and {more} more points (trials.csv's `censored` column)"
        );
    }
    Some(out)
}

/// The parameters that tell apart censored points whose short labels are the same (a
/// sweep over max_steps or the testbed), so that no two lines of the warning read alike.
fn telling_params(censored: &[(&Point, usize)], labels: &[String]) -> Vec<Param> {
    Param::ALL
        .into_iter()
        .filter(|&q| {
            (0..censored.len()).any(|i| {
                (0..i).any(|j| {
                    labels[i] == labels[j] && censored[i].0.describe(q) != censored[j].0.describe(q)
                })
            })
        })
        .collect()
}

/// The most points [`censored_warning`] lists one by one.
const MAX_LISTED: usize = 12;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::{Experiment, Overrides};
    use crate::model::policy::{Credit, K};

    /// A synthetic record at a point with a chosen map contribution and mission time.
    fn rec(p: &Point, trial: u32, mc: f64, time: Option<u64>) -> TrialRecord {
        TrialRecord {
            censored: time.is_none(),
            mission_time: time,
            steps_run: time.unwrap_or(p.max_steps),
            mean_map_contribution: mc,
            map_contribution_percent: Some(mc),
            ..TrialRecord::blank(p, trial, trial as u64)
        }
    }

    fn sweep_k() -> Plan {
        let o = Overrides {
            trials: Some(3),
            ..Overrides::default()
        };
        Experiment::built_in("sweep-k", &o).unwrap().plan
    }

    fn at_k(plan: &Plan, k: K) -> Point {
        plan.points.iter().find(|p| p.k == Some(k)).unwrap().clone()
    }

    #[test]
    fn increase_rows_carry_the_comparison() {
        let plan = sweep_k();
        let (inf, half) = (at_k(&plan, K::Infinite), at_k(&plan, K::Finite(0.5)));
        let mut records = Vec::new();
        for (i, mc) in [10.0, 12.0, 14.0].into_iter().enumerate() {
            records.push(rec(&inf, i as u32, mc, Some(1000 + i as u64)));
        }
        for (i, mc) in [20.0, 21.0, 25.0].into_iter().enumerate() {
            records.push(rec(&half, i as u32, mc, Some(5000)));
        }
        let samples = Samples::new(&records, false);
        let fig = &plan.figures[0];
        let rows = figure_rows(&plan, fig, &samples);
        // Every finite k is a row, in axis order; only k = 0.5 has data here.
        assert_eq!(rows.len(), 9);
        let xs: Vec<&str> = rows.iter().map(|r| r.x.as_str()).collect();
        assert_eq!(xs, ["0", "0.5", "1", "1.5", "2", "2.5", "3", "3.5", "4"]);
        let r = rows.iter().find(|r| r.x == "0.5").unwrap();
        assert_eq!(r.figure, "1.3");
        assert_eq!(r.baseline_mean, Some(12.0));
        assert_eq!(r.treatment_mean, Some(22.0));
        assert_eq!(r.mean, Some(10.0));
        assert_eq!((r.n, r.n_baseline), (3, Some(3)));
        let c = stats::compare(&[10.0, 12.0, 14.0], &[20.0, 21.0, 25.0], 0.9, TTest::Welch);
        assert_eq!(r.ci_low, sig(c.interval.map(|i| i.low)));
        assert_eq!(r.p_value, sig(c.p_value));
        let (got, exact) = (r.ci_low.unwrap(), c.interval.unwrap().low);
        assert!((got - exact).abs() <= 1e-11 * exact.abs());
        assert_eq!(r.significant, Some(true));
        assert_eq!(r.test.as_deref(), Some("welch"));
        // A k with no trials: no mean, and the note says why there is no interval.
        let empty = rows.iter().find(|r| r.x == "0").unwrap();
        assert_eq!((empty.mean, empty.n), (None, 0));
        assert!(empty.note.contains("no interval"));
    }

    #[test]
    fn censored_trials_are_excluded_and_counted() {
        let plan = sweep_k();
        let (inf, half) = (at_k(&plan, K::Infinite), at_k(&plan, K::Finite(0.5)));
        let records = vec![
            rec(&inf, 0, 1.0, Some(100)),
            rec(&inf, 1, 1.0, Some(200)),
            rec(&half, 0, 1.0, Some(300)),
            rec(&half, 1, 1.0, None),
            rec(&half, 2, 1.0, Some(500)),
        ];
        let samples = Samples::new(&records, false);
        let time = &plan.figures[1];
        let rows = figure_rows(&plan, time, &samples);
        let r = rows.iter().find(|r| r.x == "0.5").unwrap();
        assert_eq!((r.n, r.n_excluded), (2, 1));
        assert_eq!(r.treatment_mean, Some(400.0));
        assert!(r.note.contains("1 trial(s) excluded"));
        let text = censored_warning(&plan, &samples).unwrap();
        assert!(text.contains("WARNING: 1 censored trial(s)"), "{text}");
        assert!(
            text.contains("15 robots, 56 goals, k=0.5: 1 of 3"),
            "{text}"
        );
        // Included on request, at the step limit.
        let with = Samples::new(&records, true);
        let rows = figure_rows(&plan, time, &with);
        let r = rows.iter().find(|r| r.x == "0.5").unwrap();
        assert_eq!(r.n, 3);
        // A point that differs only in an option is labelled by it.
        let mut plan = plan;
        let mut overheard = half.clone();
        overheard.credit = Some(Credit::Overheard);
        overheard.counter_prior = 1.0;
        plan.points.push(overheard.clone());
        let mut with_option = records.clone();
        with_option.push(rec(&overheard, 0, 1.0, None));
        let text = censored_warning(&plan, &Samples::new(&with_option, false)).unwrap();
        assert!(
            text.contains("\n  15 robots, 56 goals, k=0.5: 1 of 3\n"),
            "{text}"
        );
        assert!(
            text.contains(
                "\n  15 robots, 56 goals, k=0.5, overheard credit, 1 counter prior: 1 of 1\n"
            ),
            "{text}"
        );
        // Points alike but for a parameter the short label leaves out are told apart
        // by it, on every line, so no two lines read the same.
        let mut longer = half.clone();
        longer.max_steps = half.max_steps + 1;
        plan.points.push(longer.clone());
        let two = vec![rec(&half, 1, 1.0, None), rec(&longer, 0, 1.0, None)];
        let text = censored_warning(&plan, &Samples::new(&two, false)).unwrap();
        let lines: Vec<&str> = text.lines().skip(1).collect();
        assert_eq!(lines.len(), 2, "{text}");
        assert_ne!(lines[0], lines[1], "{text}");
        assert!(
            lines[1].contains(&format!("max_steps={}", longer.max_steps)),
            "{text}"
        );
        plan.points.pop();
        // Past a dozen points the list stops and says how many more there are.
        let mut many = Vec::new();
        for prior in 2..22 {
            let mut p = half.clone();
            p.counter_prior = prior as f64;
            plan.points.push(p.clone());
            many.push(rec(&p, 0, 1.0, None));
        }
        let text = censored_warning(&plan, &Samples::new(&many, false)).unwrap();
        assert!(text.starts_with("WARNING: 20 censored trial(s)"), "{text}");
        assert_eq!(
            text.lines()
                .filter(|l| l.starts_with("  15 robots"))
                .count(),
            12
        );
        assert!(
            text.ends_with("  and 8 more points (trials.csv's `censored` column)\n"),
            "{text}"
        );
    }

    #[test]
    fn means_rows_have_one_sample_intervals() {
        let plan = Experiment::built_in("dilemma", &Overrides::default())
            .unwrap()
            .plan;
        let p = plan
            .points
            .iter()
            .find(|p| p.goals == 8 && !p.sharing)
            .unwrap()
            .clone();
        let records = vec![rec(&p, 0, 3.0, Some(1)), rec(&p, 1, 5.0, Some(1))];
        let samples = Samples::new(&records, false);
        let rows = figure_rows(&plan, &plan.figures[0], &samples);
        assert_eq!(rows.len(), 14);
        let r = &rows[0];
        assert_eq!((r.series.as_str(), r.x.as_str()), ("no sharing", "8"));
        assert_eq!(r.mean, Some(4.0));
        let s = stats::summarise(&[3.0, 5.0], 0.99);
        assert_eq!(r.ci_low, sig(s.interval.map(|i| i.low)));
        assert_eq!(r.confidence, 0.99);
        assert_eq!(r.baseline_mean, None);
        // The series keep their order: all "no sharing" rows before "sharing".
        assert!(rows[..7].iter().all(|r| r.series == "no sharing"));
        assert!(rows[7..].iter().all(|r| r.series == "sharing"));
        // n = 1 gives a mean but no interval.
        let one = vec![rec(&p, 0, 3.0, Some(1))];
        let samples = Samples::new(&one, false);
        let r = &figure_rows(&plan, &plan.figures[0], &samples)[0];
        assert_eq!((r.mean, r.ci_low, r.sd), (Some(3.0), None, None));
        assert!(r.note.contains("no interval"));
    }
}
