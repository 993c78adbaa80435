//! Descriptive statistics and Student's t confidence intervals for experiment tables (the thesis averages 10 trials per point and gives t-test intervals, §4.1).
//!
//! Every public function returns only finite numbers for finite inputs: a quantity that
//! cannot be computed, or that overflows `f64` (possible only for data far beyond any
//! step or route count), is `None` rather than NaN or infinity.
//!
//! ```
//! use cooplearn::stats::{compare, summarise, TTest};
//!
//! let s = summarise(&[3.0, 4.0, 5.0], 0.95);
//! assert_eq!(s.mean, Some(4.0));
//! assert!(s.interval.unwrap().contains(4.0));
//!
//! let c = compare(&[3.0, 4.0, 5.0], &[6.0, 7.0, 8.0], 0.95, TTest::Welch);
//! assert_eq!(c.difference, Some(3.0));
//! assert_eq!(c.significant(), Some(true));
//! ```

use std::fmt;

use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, StudentsT};

mod critical;
pub use critical::Criticals;

/// A closed interval [low, high].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Interval {
    pub low: f64,
    pub high: f64,
}

impl Interval {
    /// Whether `low <= x <= high` (both ends included; false for NaN).
    pub fn contains(&self, x: f64) -> bool {
        self.low <= x && x <= self.high
    }
}

/// Which two-sample t-test.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TTest {
    /// Welch's unequal-variance test, with Welch–Satterthwaite degrees of freedom (the default).
    #[default]
    Welch,
    /// Student's pooled-variance test, with `n1 + n2 - 2` degrees of freedom.
    Pooled,
}

impl fmt::Display for TTest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            TTest::Welch => "welch",
            TTest::Pooled => "pooled",
        })
    }
}

/// Mean, spread and one-sample interval of one sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Sample size.
    pub n: usize,
    /// The mean; `None` when `n == 0`.
    pub mean: Option<f64>,
    /// Sample standard deviation (`n - 1` denominator); `None` when `n < 2` (or when it
    /// would overflow, see [`sample_sd`]).
    pub sd: Option<f64>,
    /// Two-sided t interval for the mean at `confidence`; `None` when `n < 2` (or when an
    /// end would overflow).
    pub interval: Option<Interval>,
    /// The confidence level the interval was computed at, in (0, 1).
    pub confidence: f64,
}

/// The arithmetic mean; `None` for an empty slice (or on overflow).
///
/// Rounding can put a sum's quotient just outside the sample's range (ten copies of 0.1
/// sum to 0.9999999999999999), so the mean is clamped to `[min, max]`: a constant sample
/// then has exactly its value as mean and exactly zero spread.
pub fn mean(xs: &[f64]) -> Option<f64> {
    let (first, rest) = xs.split_first()?;
    let (lo, hi) = rest
        .iter()
        .fold((*first, *first), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    finite(xs.iter().sum::<f64>() / xs.len() as f64).map(|m| m.clamp(lo, hi))
}

/// The Gini coefficient of `xs` (counts of at least 0): Σ_i Σ_j |x_i − x_j| over
/// 2·n²·mean, 0 when every count is equal (all zero included), towards 1 when one holds
/// everything. `None` for no counts.
pub fn gini(xs: &[u64]) -> Option<f64> {
    let n = xs.len() as f64;
    let total: u64 = xs.iter().sum();
    if xs.is_empty() {
        return None;
    }
    if total == 0 {
        return Some(0.0);
    }
    let diffs: u64 = xs
        .iter()
        .flat_map(|&a| xs.iter().map(move |&b| a.abs_diff(b)))
        .sum();
    Some(diffs as f64 / (2.0 * n * total as f64))
}

/// The sample standard deviation, with the `n - 1` denominator; `None` when `n < 2` (or
/// on overflow).
pub fn sample_sd(xs: &[f64]) -> Option<f64> {
    if xs.len() < 2 {
        return None;
    }
    sd_about(xs, mean(xs)?)
}

/// The sample standard deviation of `xs` (at least 2 values) about their mean `m`.
fn sd_about(xs: &[f64], m: f64) -> Option<f64> {
    let ss: f64 = xs.iter().map(|x| (x - m).powi(2)).sum();
    finite((ss / (xs.len() - 1) as f64).sqrt())
}

/// A sample's size, [`mean`] and [`sample_sd`]: all that a difference or a contrast of
/// means asks of it, so a bootstrap comparing one point's drawn trials in many checks
/// computes them once per draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moments {
    pub n: usize,
    pub mean: Option<f64>,
    pub sd: Option<f64>,
}

impl Moments {
    /// The moments of `xs`.
    pub fn of(xs: &[f64]) -> Moments {
        let mean = mean(xs);
        let sd = mean.filter(|_| xs.len() >= 2).and_then(|m| sd_about(xs, m));
        Moments {
            n: xs.len(),
            mean,
            sd,
        }
    }
}

/// Pearson's correlation of the pairs `(x, y)`; `None` with fewer than 3 pairs or when
/// either coordinate is constant.
pub fn correlation(pairs: &[(f64, f64)]) -> Option<f64> {
    if pairs.len() < 3 {
        return None;
    }
    let xs: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    let ys: Vec<f64> = pairs.iter().map(|p| p.1).collect();
    let (mx, my) = (mean(&xs)?, mean(&ys)?);
    let sxy: f64 = pairs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let syy: f64 = ys.iter().map(|y| (y - my).powi(2)).sum();
    (sxx > 0.0 && syy > 0.0)
        .then(|| finite(sxy / (sxx * syy).sqrt()))
        .flatten()
        .map(|r| r.clamp(-1.0, 1.0))
}

/// Mean, standard deviation and two-sided Student's t interval for the mean.
///
/// The interval is `mean ± t_{1-(1-c)/2, n-1} · sd/√n`. With `n == 0` everything is
/// `None`; with `n == 1` only the mean is given (no interval, never NaN); a constant sample
/// (`n ≥ 2`) has `sd == 0` and the interval `[mean, mean]`.
///
/// # Panics
///
/// If `confidence` is not strictly between 0 and 1 (callers validate user input first).
pub fn summarise(xs: &[f64], confidence: f64) -> Summary {
    assert_confidence(confidence);
    let n = xs.len();
    let mean = mean(xs);
    let sd = sample_sd(xs);
    let interval = match (mean, sd) {
        (Some(m), Some(s)) => {
            let se = s / (n as f64).sqrt();
            interval_around(m, se, (n - 1) as f64, confidence)
        }
        _ => None,
    };
    Summary {
        n,
        mean,
        sd,
        interval,
        confidence,
    }
}

/// A two-sample comparison: treatment minus baseline.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// The test used.
    pub test: TTest,
    /// The confidence level of `interval`, and `1 - confidence` the significance level.
    pub confidence: f64,
    pub n_baseline: usize,
    pub n_treatment: usize,
    /// `None` when the baseline is empty.
    pub baseline_mean: Option<f64>,
    /// `None` when the treatment is empty.
    pub treatment_mean: Option<f64>,
    /// `treatment_mean - baseline_mean`; `None` if either sample is empty.
    pub difference: Option<f64>,
    /// Degrees of freedom used; `None` when either sample has fewer than 2 values.
    pub df: Option<f64>,
    /// Standard error of the difference; `None` with `df`.
    pub se: Option<f64>,
    /// Two-sided interval for the difference; `None` when it cannot be computed.
    pub interval: Option<Interval>,
    /// Two-sided p-value for "the means are equal"; `None` when it cannot be computed.
    pub p_value: Option<f64>,
}

impl Comparison {
    /// Whether `p_value < 1 - confidence`; `None` when there is no p-value.
    ///
    /// Up to rounding at the boundary, this is true exactly when `interval` excludes 0.
    pub fn significant(&self) -> Option<bool> {
        self.p_value.map(|p| p < 1.0 - self.confidence)
    }
}

/// Two-sample t-test and interval for `mean(treatment) - mean(baseline)`.
///
/// With sample standard deviations `s1`, `s2` and sizes `n1`, `n2`:
/// - [`TTest::Welch`]: `se = √(s1²/n1 + s2²/n2)`, Welch–Satterthwaite degrees of freedom.
///   If one variance is zero this reduces to `n - 1` of the other sample.
/// - [`TTest::Pooled`]: `sp² = ((n1-1)s1² + (n2-1)s2²)/(n1+n2-2)`,
///   `se = sp·√(1/n1 + 1/n2)`, `df = n1 + n2 - 2`.
///
/// The interval is `d ± t_{1-(1-c)/2, df} · se` and the p-value is `2·P(T_df > |d/se|)`.
///
/// Edge cases:
/// - Both samples need `n ≥ 2` for `df`, `interval` and `p_value` (for either test, even
///   though the pooled test could in principle get by with one sample of 1); otherwise those
///   are `None`, while the means and difference are still given where the samples are
///   non-empty.
/// - Both variances zero (`se = 0`): `interval = [d, d]`, `p_value` is 1 if `d == 0` and 0
///   otherwise, and `df = n1 + n2 - 2` for both tests (Welch's formula would be 0/0).
///
/// # Panics
///
/// If `confidence` is not strictly between 0 and 1 (callers validate user input first).
pub fn compare(baseline: &[f64], treatment: &[f64], confidence: f64, test: TTest) -> Comparison {
    assert_confidence(confidence);
    let e = difference(baseline, treatment, test);
    Comparison {
        test,
        confidence,
        n_baseline: baseline.len(),
        n_treatment: treatment.len(),
        baseline_mean: mean(baseline),
        treatment_mean: mean(treatment),
        difference: e.estimate,
        df: e.df,
        se: e.se,
        interval: e.interval(confidence),
        p_value: e.p_value(),
    }
}

/// An estimate with its standard error and degrees of freedom: what [`compare`] and
/// [`contrast`] compute before they give a p-value and an interval (a bootstrap judging
/// thousands of intervals needs no p-value, see [`Criticals`]). `se` and `df` are both
/// given or both `None`, and only beside an estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    pub estimate: Option<f64>,
    pub se: Option<f64>,
    pub df: Option<f64>,
}

impl Estimate {
    const NONE: Estimate = Estimate {
        estimate: None,
        se: None,
        df: None,
    };

    /// (estimate, se, df) when all three are known.
    pub fn parts(&self) -> Option<(f64, f64, f64)> {
        Some((self.estimate?, self.se?, self.df?))
    }

    /// The two-sided p-value of "the true value is 0" (see [`p_at`]).
    pub fn p_value(&self) -> Option<f64> {
        self.parts().map(|(e, se, df)| p_at(e, se, df, 0.0))
    }

    /// `estimate ± t_{1-(1-c)/2, df} · se`; the point itself when `se == 0` (every
    /// variance zero); `None` when an end overflows.
    pub fn interval(&self, confidence: f64) -> Option<Interval> {
        let (e, se, df) = self.parts()?;
        if se == 0.0 {
            return Some(Interval { low: e, high: e });
        }
        interval_around(e, se, df, confidence)
    }
}

/// `mean(treatment) - mean(baseline)` with the standard error and degrees of freedom of
/// `test`, as [`compare`] documents them (a zero `se` when both variances are zero).
pub fn difference(baseline: &[f64], treatment: &[f64], test: TTest) -> Estimate {
    difference_of(&Moments::of(baseline), &Moments::of(treatment), test)
}

/// [`difference`] of two samples' moments.
pub fn difference_of(baseline: &Moments, treatment: &Moments, test: TTest) -> Estimate {
    let (Some(m1), Some(m2)) = (baseline.mean, treatment.mean) else {
        return Estimate::NONE;
    };
    let mut e = Estimate {
        estimate: finite(m2 - m1),
        ..Estimate::NONE
    };
    let (Some(s1), Some(s2), Some(_)) = (baseline.sd, treatment.sd, e.estimate) else {
        return e;
    };
    let (n1, n2) = (baseline.n as f64, treatment.n as f64);
    if s1 == 0.0 && s2 == 0.0 {
        e.df = Some(n1 + n2 - 2.0);
        e.se = Some(0.0);
        return e;
    }
    let (v1, v2) = (s1 * s1 / n1, s2 * s2 / n2);
    let (df, se) = match test {
        TTest::Welch => {
            let df = (v1 + v2).powi(2) / (v1 * v1 / (n1 - 1.0) + v2 * v2 / (n2 - 1.0));
            (df, (v1 + v2).sqrt())
        }
        TTest::Pooled => {
            let df = n1 + n2 - 2.0;
            let sp2 = ((n1 - 1.0) * s1 * s1 + (n2 - 1.0) * s2 * s2) / df;
            (df, (sp2 * (1.0 / n1 + 1.0 / n2)).sqrt())
        }
    };
    if let (Some(df), Some(se)) = (finite(df), finite(se)) {
        e.df = Some(df);
        e.se = Some(se);
    }
    e
}

/// An estimate of a linear contrast of sample means, with its Welch interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Contrast {
    pub estimate: Option<f64>,
    pub df: Option<f64>,
    /// Standard error of the estimate; `None` with `df`.
    pub se: Option<f64>,
    pub interval: Option<Interval>,
    pub p_value: Option<f64>,
    pub confidence: f64,
}

impl Contrast {
    /// Whether `p_value < 1 - confidence`; `None` when there is no p-value.
    pub fn significant(&self) -> Option<bool> {
        self.p_value.map(|p| p < 1.0 - self.confidence)
    }
}

/// The Welch interval and two-sided p-value of `Σ cᵢ · mean(xᵢ)` over independent
/// samples, with Welch–Satterthwaite degrees of freedom. This compares two increases,
/// as "the rise grows from 8 to 32 goals" asks: (T₃₂ − B₃₂) − (T₈ − B₈) is the
/// contrast with coefficients (1, −1, −1, 1). Every sample needs n ≥ 2 for an interval;
/// with all variances zero the interval is the point and p is 0 or 1, as in [`compare`].
///
/// # Panics
///
/// If `confidence` is not strictly between 0 and 1.
pub fn contrast(terms: &[(f64, &[f64])], confidence: f64) -> Contrast {
    assert_confidence(confidence);
    let e = contrast_estimate(terms);
    Contrast {
        estimate: e.estimate,
        df: e.df,
        se: e.se,
        interval: e.interval(confidence),
        p_value: e.p_value(),
        confidence,
    }
}

/// `Σ cᵢ · mean(xᵢ)` with its Welch standard error and degrees of freedom, as
/// [`contrast`] documents them (a zero `se`, and `Σ(nᵢ − 1)` degrees of freedom, when
/// every variance is zero).
pub fn contrast_estimate(terms: &[(f64, &[f64])]) -> Estimate {
    let moments: Vec<(f64, Moments)> = terms.iter().map(|(k, xs)| (*k, Moments::of(xs))).collect();
    contrast_of(&moments)
}

/// [`contrast_estimate`] of the samples' moments.
pub fn contrast_of(terms: &[(f64, Moments)]) -> Estimate {
    let mut estimate = 0.0;
    for (coef, xs) in terms {
        let Some(m) = xs.mean else {
            return Estimate::NONE;
        };
        estimate += coef * m;
    }
    let mut e = Estimate {
        estimate: finite(estimate),
        ..Estimate::NONE
    };
    if e.estimate.is_none() {
        return e;
    }
    let mut var = 0.0;
    let mut denom = 0.0;
    for (coef, xs) in terms {
        let Some(sd) = xs.sd else { return e };
        let n = xs.n as f64;
        let v = coef * coef * sd * sd / n;
        var += v;
        denom += v * v / (n - 1.0);
    }
    if var == 0.0 {
        e.df = Some(terms.iter().map(|(_, xs)| xs.n as f64 - 1.0).sum());
        e.se = Some(0.0);
        return e;
    }
    if let (Some(df), Some(se)) = (finite(var * var / denom), finite(var.sqrt())) {
        e.df = Some(df);
        e.se = Some(se);
    }
    e
}

/// The two-sided p-value of "the true value is `bound`" for an estimate with standard
/// error `se` and `df` degrees of freedom: `2·P(T_df > |estimate − bound|/se)`. The
/// two-sided interval at confidence c excludes `bound` exactly when this is below 1 − c.
/// With `se == 0` it is 1 at the bound and 0 elsewhere.
pub fn p_at(estimate: f64, se: f64, df: f64, bound: f64) -> f64 {
    if se == 0.0 {
        return if estimate == bound { 1.0 } else { 0.0 };
    }
    (2.0 * t_dist(df).sf(((estimate - bound) / se).abs())).clamp(0.0, 1.0)
}

/// Holm's step-down adjustment of a family of p-values, in their own order: the i-th
/// smallest becomes `max over j ≤ i of min(1, (m − j + 1)·p_(j))`. Rejecting every
/// adjusted p below α holds the chance of any false rejection in the family to α.
pub fn holm(ps: &[f64]) -> Vec<f64> {
    let m = ps.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| ps[a].total_cmp(&ps[b]));
    let mut adjusted = vec![0.0; m];
    let mut running: f64 = 0.0;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * ps[i]).min(1.0));
        adjusted[i] = running;
    }
    adjusted
}

/// The two-sided p-value of the Wilcoxon–Mann–Whitney rank-sum test of two samples,
/// by the normal approximation with the tie correction and a continuity correction of
/// 1/2 (`None` when either sample is empty, or every value is tied). A rank test does not
/// assume normal errors, so beside a t interval it shows whether a heavy tail (a few
/// very long missions) carries a difference: the long missions under overheard credit at
/// k = 2 (docs/MODEL.md, "Long missions under overheard credit") are such a tail.
pub fn rank_sum_p(baseline: &[f64], treatment: &[f64]) -> Option<f64> {
    let (n1, n2) = (baseline.len(), treatment.len());
    if n1 == 0 || n2 == 0 {
        return None;
    }
    let mut all: Vec<(f64, bool)> = baseline
        .iter()
        .map(|&x| (x, false))
        .chain(treatment.iter().map(|&x| (x, true)))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = all.len();
    // Mid-ranks of tied runs, and Σ(t³ − t) over them for the variance.
    let (mut rank_sum, mut ties, mut i) = (0.0, 0.0, 0);
    while i < n {
        let mut j = i;
        while j + 1 < n && all[j + 1].0 == all[i].0 {
            j += 1;
        }
        let mid = (i + j) as f64 / 2.0 + 1.0;
        rank_sum += all[i..=j].iter().filter(|x| x.1).count() as f64 * mid;
        let t = (j - i + 1) as f64;
        ties += t * t * t - t;
        i = j + 1;
    }
    let (n1, n2, n) = (n1 as f64, n2 as f64, n as f64);
    let u = rank_sum - n2 * (n2 + 1.0) / 2.0;
    let mean = n1 * n2 / 2.0;
    let var = n1 * n2 / 12.0 * ((n + 1.0) - ties / (n * (n - 1.0)));
    if var <= 0.0 {
        return None;
    }
    let z = ((u - mean).abs() - 0.5).max(0.0) / var.sqrt();
    let normal = statrs::distribution::Normal::new(0.0, 1.0).expect("the standard normal");
    Some((2.0 * normal.sf(z)).clamp(0.0, 1.0))
}

/// Friedman's test of `k` treatments over `n` blocks, with the post-hoc comparison
/// Conover gives (as irace uses them to race configurations).
#[derive(Clone, Debug, PartialEq)]
pub struct Friedman {
    /// Each treatment's sum of within-block ranks (mid-ranks for ties; rank 1 the lowest).
    pub rank_sums: Vec<f64>,
    /// The p-value of T = (k−1)·Σ(R_j − n(k+1)/2)² / (A − C) on χ² with k−1 degrees of
    /// freedom (A = ΣR_ij², C = nk(k+1)²/4).
    pub p: f64,
    /// Conover's least significant difference of rank sums at level α:
    /// t_{1−α/2, (n−1)(k−1)} · √(2(nA − ΣR_j²) / ((n−1)(k−1))).
    pub critical: f64,
}

/// Friedman's test on `costs[j][i]`, treatment j's cost in block i (every treatment
/// has every block); `None` with fewer than 2 treatments or blocks, or when every
/// block ties every treatment.
pub fn friedman(costs: &[Vec<f64>], alpha: f64) -> Option<Friedman> {
    let k = costs.len();
    let n = costs.first().map_or(0, Vec::len);
    if k < 2 || n < 2 || costs.iter().any(|c| c.len() != n) {
        return None;
    }
    let mut rank_sums = vec![0.0; k];
    let mut a = 0.0;
    for i in 0..n {
        let block: Vec<f64> = costs.iter().map(|c| c[i]).collect();
        let mut order: Vec<usize> = (0..k).collect();
        order.sort_by(|&x, &y| block[x].total_cmp(&block[y]));
        let mut at = 0;
        while at < k {
            let mut end = at;
            while end + 1 < k && block[order[end + 1]] == block[order[at]] {
                end += 1;
            }
            let mid = (at + end) as f64 / 2.0 + 1.0;
            for &j in &order[at..=end] {
                rank_sums[j] += mid;
                a += mid * mid;
            }
            at = end + 1;
        }
    }
    let (kf, nf) = (k as f64, n as f64);
    let c = nf * kf * (kf + 1.0).powi(2) / 4.0;
    if a - c <= 0.0 {
        return None;
    }
    let centre = nf * (kf + 1.0) / 2.0;
    let t = (kf - 1.0) * rank_sums.iter().map(|r| (r - centre).powi(2)).sum::<f64>() / (a - c);
    let chi = statrs::distribution::ChiSquared::new(kf - 1.0).expect("k ≥ 2");
    let df = (nf - 1.0) * (kf - 1.0);
    let spread = 2.0 * (nf * a - rank_sums.iter().map(|r| r * r).sum::<f64>()) / df;
    let critical = -t_dist(df).inverse_cdf(alpha / 2.0) * spread.max(0.0).sqrt();
    Some(Friedman {
        rank_sums,
        p: chi.sf(t).clamp(0.0, 1.0),
        critical,
    })
}

/// The Student's t distribution with location 0, scale 1 and `df > 0` degrees of freedom.
fn t_dist(df: f64) -> StudentsT {
    StudentsT::new(0.0, 1.0, df).expect("degrees of freedom are positive and finite")
}

/// The two-sided critical value `t_{1-(1-c)/2, df}`.
fn t_quantile(df: f64, confidence: f64) -> f64 {
    // Ask for the lower tail directly: 1 - (1-c)/2 would round once more.
    -t_dist(df).inverse_cdf((1.0 - confidence) / 2.0)
}

/// Wilson's score interval for a share of `successes` in `n` trials: within [0, 1] at
/// any n, unlike a t interval of 0s and 1s (which at n = 2 runs far past both ends).
/// `None` without trials.
pub fn wilson(successes: usize, n: usize, confidence: f64) -> Option<Interval> {
    assert_confidence(confidence);
    if n == 0 {
        return None;
    }
    let normal = statrs::distribution::Normal::new(0.0, 1.0).expect("a standard normal");
    let z = normal.inverse_cdf(1.0 - (1.0 - confidence) / 2.0);
    let (n, p) = (n as f64, successes as f64 / n as f64);
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Some(Interval {
        low: (centre - half).max(0.0),
        high: (centre + half).min(1.0),
    })
}

/// `centre ± t_{1-(1-c)/2, df} · se`, or `None` if an end overflows.
fn interval_around(centre: f64, se: f64, df: f64, confidence: f64) -> Option<Interval> {
    around(centre, se, t_quantile(df, confidence))
}

/// `centre ± t · se`, or `None` if an end overflows. For `se ≥ 0` each end moves
/// monotonically with `t` (rounding is monotone), so a larger `t` gives an interval
/// holding the smaller one.
fn around(centre: f64, se: f64, t: f64) -> Option<Interval> {
    let half = t * se;
    let (low, high) = (finite(centre - half)?, finite(centre + half)?);
    Some(Interval { low, high })
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn assert_confidence(confidence: f64) {
    assert!(
        confidence > 0.0 && confidence < 1.0,
        "confidence must be in (0, 1), got {confidence}"
    );
}

#[cfg(test)]
mod tests {
    #[test]
    fn rank_sum_against_a_reference() {
        use super::rank_sum_p;
        // By hand: U = 25 against a mean of 12.5 and a variance of 25·11/12, so
        // z = (12.5 − 0.5)/4.7871 = 2.5067 and p = 2·(1 − Φ(z)) = 0.012186 (as R's
        // wilcox.test(1:5, 6:10, exact = FALSE) gives it).
        let p = rank_sum_p(&[1.0, 2.0, 3.0, 4.0, 5.0], &[6.0, 7.0, 8.0, 9.0, 10.0]).unwrap();
        assert!((p - 0.012_186).abs() < 2e-6, "{p}");
        // With ties: mid-ranks 1, 3, 3, 3, 5.5, 5.5, 7, 8 give the second sample 23.5, so
        // U = 13.5 against 8; Σ(t³ − t) = 24 + 6 = 30, variance 16/12·(9 − 30/56) =
        // 11.286, z = 5/3.3594 = 1.4884, p = 0.13665.
        let p = rank_sum_p(&[1.0, 2.0, 2.0, 3.0], &[2.0, 3.0, 4.0, 5.0]).unwrap();
        assert!((p - 0.136_65).abs() < 5e-5, "{p}");
        // One long mission moves a mean, not a rank test.
        let a = [10.0, 11.0, 12.0, 13.0, 14.0];
        let b = [10.5, 11.5, 12.5, 13.5, 1000.0];
        assert!(rank_sum_p(&a, &b).unwrap() > 0.5);
        assert_eq!(rank_sum_p(&[], &b), None);
        assert_eq!(rank_sum_p(&[1.0, 1.0], &[1.0]), None);
    }

    use super::*;

    /// Three treatments over three blocks, ranks as the costs: R = (3, 7, 8), so
    /// T = 12/(nk(k+1))·ΣR² − 3n(k+1) = 4⅔, p = exp(−T/2) on χ²(2), and Conover's
    /// difference t_{0.975, 4}·√(2(3·42 − 122)/4) = 2.7764·√2.
    #[test]
    fn friedman_matches_the_hand_computation() {
        let costs = vec![
            vec![1.0, 1.0, 1.0],
            vec![2.0, 2.0, 3.0],
            vec![3.0, 3.0, 2.0],
        ];
        let f = friedman(&costs, 0.05).unwrap();
        assert_eq!(f.rank_sums, vec![3.0, 7.0, 8.0]);
        assert!((f.p - (-14.0f64 / 6.0).exp()).abs() < 1e-9, "{}", f.p);
        assert!(
            (f.critical - 2.776_445 * 2f64.sqrt()).abs() < 1e-4,
            "{}",
            f.critical
        );
        // Ties take mid-ranks; a block where all tie adds nothing to the statistic.
        let tied = vec![vec![1.0, 5.0], vec![1.0, 6.0]];
        assert_eq!(friedman(&tied, 0.05).unwrap().rank_sums, vec![2.5, 3.5]);
        assert!(friedman(&[vec![1.0, 1.0], vec![1.0, 1.0]], 0.05).is_none());
        assert!(friedman(&[vec![1.0, 2.0]], 0.05).is_none());
    }

    /// `|actual - expected| <= tol · max(1, |expected|)`.
    fn close(actual: f64, expected: f64, tol: f64) {
        assert!(
            (actual - expected).abs() <= tol * expected.abs().max(1.0),
            "{actual} != {expected} (tolerance {tol})"
        );
    }

    fn close_interval(actual: Option<Interval>, low: f64, high: f64, tol: f64) {
        let i = actual.expect("an interval");
        close(i.low, low, tol);
        close(i.high, high, tol);
    }

    /// Tolerance for means and standard deviations.
    const EXACT: f64 = 1e-9;
    /// Tolerance for t quantiles, intervals and p-values.
    const TAIL: f64 = 1e-6;

    /// Ten trials (the thesis's count per point).
    const A: [f64; 10] = [12.1, 14.3, 11.8, 15.2, 13.7, 12.9, 16.4, 13.1, 14.8, 12.5];
    /// Seven trials with a much larger spread.
    const B: [f64; 7] = [18.2, 11.4, 21.7, 15.9, 9.8, 19.3, 16.6];

    // Reference values: scipy 1.17.1 (numpy 2.4.6), Python 3.11:
    //   numpy.mean(A), numpy.std(A, ddof=1)
    //   scipy.stats.t.ppf(0.95, 9), scipy.stats.t.ppf(0.995, 9)
    //   scipy.stats.t.interval(c, 9, loc=numpy.mean(A), scale=scipy.stats.sem(A)), c = 0.90, 0.99
    #[test]
    fn summary_of_ten_values_at_90_and_99_percent() {
        let s = summarise(&A, 0.90);
        assert_eq!(s.n, 10);
        assert_eq!(s.confidence, 0.90);
        close(s.mean.unwrap(), 13.680000000000001, EXACT);
        close(s.sd.unwrap(), 1.4800900873482887, EXACT);
        close(t_quantile(9.0, 0.90), 1.833112932656237, TAIL);
        close_interval(s.interval, 12.822019590882485, 14.537980409117518, TAIL);

        let s = summarise(&A, 0.99);
        close(t_quantile(9.0, 0.99), 3.249835541592126, TAIL);
        close_interval(s.interval, 12.158928833097299, 15.201071166902704, TAIL);
    }

    // Reference values: scipy 1.17.1: scipy.stats.t.ppf(p, df) for p = 0.975, 0.9995.
    #[test]
    fn t_quantiles_for_whole_and_fractional_df() {
        let cases = [
            (1.0, 12.706204736174694, 636.6192487687897),
            (2.5, 3.5746548420036817, 18.277893528131457),
            (7.345, 2.3422939484277725, 5.265729209273106),
            (30.0, 2.0422724563012378, 3.6459586350420627),
            (1000.0, 1.9623390808264083, 3.300282648423944),
        ];
        for (df, q95, q999) in cases {
            close(t_quantile(df, 0.95), q95, TAIL);
            close(t_quantile(df, 0.999), q999, TAIL);
        }
    }

    // Reference values: scipy 1.17.1:
    //   r = scipy.stats.ttest_ind(B, A, equal_var=False)   # treatment B, baseline A
    //   r.pvalue, r.df, r.confidence_interval(0.95), r.confidence_interval(0.99)
    //   numpy.mean(B), numpy.std(B, ddof=1)
    #[test]
    fn welch_with_unequal_sizes_and_variances() {
        let c = compare(&A, &B, 0.95, TTest::Welch);
        assert_eq!((c.n_baseline, c.n_treatment), (10, 7));
        assert_eq!(c.test, TTest::Welch);
        close(c.baseline_mean.unwrap(), 13.680000000000001, EXACT);
        close(c.treatment_mean.unwrap(), 16.12857142857143, EXACT);
        close(sample_sd(&B).unwrap(), 4.244099545531531, EXACT);
        close(
            c.difference.unwrap(),
            16.12857142857143 - 13.680000000000001,
            EXACT,
        );
        close(c.df.unwrap(), 7.031121779626898, TAIL);
        close(c.p_value.unwrap(), 0.18606817913767532, TAIL);
        close_interval(c.interval, -1.4991892348887674, 6.396332092031624, TAIL);

        let c = compare(&A, &B, 0.99, TTest::Welch);
        close_interval(c.interval, -3.390282215988698, 8.287425073131555, TAIL);
    }

    // Reference values: scipy 1.17.1:
    //   r = scipy.stats.ttest_ind(B, A, equal_var=True)
    //   r.pvalue, r.df, r.confidence_interval(0.95), r.confidence_interval(0.99)
    #[test]
    fn pooled_on_the_same_data() {
        let c = compare(&A, &B, 0.95, TTest::Pooled);
        assert_eq!(c.test, TTest::Pooled);
        assert_eq!(c.df, Some(15.0));
        close(c.p_value.unwrap(), 0.10932767700406812, TAIL);
        close_interval(c.interval, -0.6172989430733464, 5.514441800216203, TAIL);

        let c = compare(&A, &B, 0.99, TTest::Pooled);
        close_interval(c.interval, -1.7899711829629394, 6.687114040105796, TAIL);
    }

    // Reference values: scipy 1.17.1, with Z = [14.0] * 5:
    //   r = scipy.stats.ttest_ind(B, Z, equal_var=False); r.pvalue, r.df, r.confidence_interval(0.95)
    //   r = scipy.stats.ttest_ind(B, Z, equal_var=True);  r.pvalue, r.df, r.confidence_interval(0.95)
    #[test]
    fn zero_variance_on_one_side() {
        let z = [14.0; 5];
        let c = compare(&z, &B, 0.95, TTest::Welch);
        close(c.df.unwrap(), 6.0, TAIL);
        close(c.p_value.unwrap(), 0.23278988708428283, TAIL);
        close_interval(c.interval, -1.7965659915519514, 6.053708848694811, TAIL);

        // The same with the samples swapped: the difference and interval flip sign.
        let c = compare(&B, &z, 0.95, TTest::Welch);
        close(c.df.unwrap(), 6.0, TAIL);
        close(c.p_value.unwrap(), 0.23278988708428283, TAIL);
        close_interval(c.interval, -6.053708848694811, 1.7965659915519514, TAIL);

        let c = compare(&z, &B, 0.95, TTest::Pooled);
        assert_eq!(c.df, Some(10.0));
        close(c.p_value.unwrap(), 0.29471258237089215, TAIL);
        close_interval(c.interval, -2.1604680058829144, 6.417610863025774, TAIL);
    }

    // Reference value: scipy 1.17.1, with A5 = [x + 5.0 for x in A]:
    //   scipy.stats.ttest_ind(A5, A, equal_var=False).pvalue   (df = 18.0)
    // Checked to 1e-6 relative, since an absolute 1e-6 would say nothing about p ~ 5e-7.
    #[test]
    fn small_p_value_is_accurate_in_the_tail() {
        let shifted: Vec<f64> = A.iter().map(|x| x + 5.0).collect();
        let c = compare(&A, &shifted, 0.95, TTest::Welch);
        close(c.df.unwrap(), 18.0, TAIL);
        let p = c.p_value.unwrap();
        let expected = 5.494800043141873e-07;
        assert!((p - expected).abs() <= TAIL * expected, "{p} != {expected}");
    }

    #[test]
    fn zero_variance_on_both_sides() {
        for test in [TTest::Welch, TTest::Pooled] {
            let c = compare(&[2.0; 4], &[3.5; 3], 0.95, test);
            assert_eq!(c.difference, Some(1.5));
            assert_eq!(c.df, Some(5.0));
            assert_eq!(
                c.interval,
                Some(Interval {
                    low: 1.5,
                    high: 1.5
                })
            );
            assert_eq!(c.p_value, Some(0.0));
            assert_eq!(c.significant(), Some(true));

            let c = compare(&[0.1; 4], &[0.1; 3], 0.95, test);
            assert_eq!(c.difference, Some(0.0));
            assert_eq!(c.df, Some(5.0));
            assert_eq!(
                c.interval,
                Some(Interval {
                    low: 0.0,
                    high: 0.0
                })
            );
            assert_eq!(c.p_value, Some(1.0));
            assert_eq!(c.significant(), Some(false));
        }
    }

    #[test]
    fn constant_sample_has_zero_sd_and_a_point_interval() {
        // 0.1 summed ten times is not exactly 1.0; the mean must still be exactly 0.1.
        let s = summarise(&[0.1; 10], 0.95);
        assert_eq!(s.mean, Some(0.1));
        assert_eq!(s.sd, Some(0.0));
        assert_eq!(
            s.interval,
            Some(Interval {
                low: 0.1,
                high: 0.1
            })
        );
    }

    #[test]
    fn identical_samples_give_p_one_and_zero_difference() {
        for test in [TTest::Welch, TTest::Pooled] {
            let c = compare(&A, &A, 0.95, test);
            assert_eq!(c.difference, Some(0.0));
            assert_eq!(c.p_value, Some(1.0));
            assert_eq!(c.significant(), Some(false));
            let i = c.interval.unwrap();
            assert_eq!(i.low, -i.high);
            assert!(i.contains(0.0));
        }
    }

    #[test]
    fn one_value_has_a_mean_but_no_interval() {
        let s = summarise(&[4.2], 0.95);
        assert_eq!(s.n, 1);
        assert_eq!(s.mean, Some(4.2));
        assert_eq!(s.sd, None);
        assert_eq!(s.interval, None);
        assert_eq!(sample_sd(&[4.2]), None);

        for test in [TTest::Welch, TTest::Pooled] {
            for c in [
                compare(&[4.2], &A, 0.95, test),
                compare(&A, &[4.2], 0.95, test),
            ] {
                assert!(c.baseline_mean.is_some() && c.treatment_mean.is_some());
                assert!(c.difference.is_some());
                assert_eq!((c.df, c.interval, c.p_value), (None, None, None));
                assert_eq!(c.significant(), None);
            }
        }
    }

    #[test]
    fn empty_samples_give_nothing() {
        let s = summarise(&[], 0.95);
        assert_eq!(
            s,
            Summary {
                n: 0,
                mean: None,
                sd: None,
                interval: None,
                confidence: 0.95
            }
        );
        assert_eq!(mean(&[]), None);
        assert_eq!(sample_sd(&[]), None);

        let c = compare(&[], &A, 0.95, TTest::Welch);
        assert_eq!(c.baseline_mean, None);
        assert!(c.treatment_mean.is_some());
        assert_eq!(
            (c.difference, c.df, c.interval, c.p_value),
            (None, None, None, None)
        );
        let c = compare(&A, &[], 0.95, TTest::Pooled);
        assert!(c.baseline_mean.is_some());
        assert_eq!((c.treatment_mean, c.difference), (None, None));
        let c = compare(&[], &[], 0.95, TTest::Welch);
        assert_eq!(
            (c.baseline_mean, c.treatment_mean, c.difference),
            (None, None, None)
        );
    }

    #[test]
    fn correlation_of_lines_and_of_nothing() {
        let up = [(1.0, 2.0), (2.0, 4.0), (3.0, 6.0)];
        assert!((correlation(&up).unwrap() - 1.0).abs() < 1e-12);
        let down = [(1.0, 3.0), (2.0, 2.0), (3.0, 1.0)];
        assert!((correlation(&down).unwrap() + 1.0).abs() < 1e-12);
        // x = 1, 2, 3, 4 against y = 1, 3, 2, 4: r = 0.8 by hand (sxy 4, sxx 5, syy 5).
        let some = [(1.0, 1.0), (2.0, 3.0), (3.0, 2.0), (4.0, 4.0)];
        assert!((correlation(&some).unwrap() - 0.8).abs() < 1e-12);
        assert_eq!(correlation(&up[..2]), None);
        assert_eq!(correlation(&[(1.0, 1.0), (1.0, 2.0), (1.0, 3.0)]), None);
    }

    #[test]
    fn significant_both_ways() {
        let shifted: Vec<f64> = A.iter().map(|x| x + 5.0).collect();
        let c = compare(&A, &shifted, 0.95, TTest::Welch);
        assert!(c.p_value.unwrap() < 0.05);
        assert_eq!(c.significant(), Some(true));
        assert!(!c.interval.unwrap().contains(0.0));

        // p = 0.186 (Welch) and 0.109 (pooled) for A vs B: not significant at 95% or 90%.
        for test in [TTest::Welch, TTest::Pooled] {
            assert_eq!(compare(&A, &B, 0.95, test).significant(), Some(false));
            assert_eq!(compare(&A, &B, 0.90, test).significant(), Some(false));
        }
        // At 85% (alpha = 0.15) the two tests disagree: pooled p = 0.109 is significant,
        // Welch p = 0.186 is not; at 80% (alpha = 0.2) both are.
        assert_eq!(
            compare(&A, &B, 0.85, TTest::Pooled).significant(),
            Some(true)
        );
        assert_eq!(
            compare(&A, &B, 0.85, TTest::Welch).significant(),
            Some(false)
        );
        assert_eq!(
            compare(&A, &B, 0.80, TTest::Welch).significant(),
            Some(true)
        );
    }

    #[test]
    fn interval_contains_zero_exactly_when_not_significant() {
        // A small deterministic generator so the samples are varied but reproducible.
        let mut state: u64 = 0x2545_F491_4F6C_DD1D;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut seen = [0usize; 2];
        for round in 0..200 {
            let n1 = 2 + round % 9;
            let n2 = 2 + (round * 7) % 11;
            let shift = (round % 13) as f64 * 0.15;
            let spread = 1.0 + (round % 5) as f64;
            let base: Vec<f64> = (0..n1).map(|_| next()).collect();
            let treat: Vec<f64> = (0..n2).map(|_| shift + spread * next()).collect();
            for test in [TTest::Welch, TTest::Pooled] {
                for confidence in [0.8, 0.9, 0.95, 0.99] {
                    let c = compare(&base, &treat, confidence, test);
                    let p = c.p_value.unwrap();
                    let contains = c.interval.unwrap().contains(0.0);
                    assert_eq!(contains, p >= 1.0 - confidence, "{c:?}");
                    assert_eq!(c.significant(), Some(!contains));
                    seen[usize::from(contains)] += 1;
                }
            }
        }
        // Both outcomes occur, so the check is not vacuous.
        assert!(seen[0] > 100 && seen[1] > 100, "{seen:?}");
    }

    fn assert_all_finite_summary(s: &Summary) {
        let values = [
            s.mean,
            s.sd,
            s.interval.map(|i| i.low),
            s.interval.map(|i| i.high),
        ];
        assert!(values.iter().flatten().all(|v| v.is_finite()), "{s:?}");
    }

    fn assert_all_finite_comparison(c: &Comparison) {
        let values = [
            c.baseline_mean,
            c.treatment_mean,
            c.difference,
            c.df,
            c.interval.map(|i| i.low),
            c.interval.map(|i| i.high),
            c.p_value,
        ];
        assert!(values.iter().flatten().all(|v| v.is_finite()), "{c:?}");
        if let Some(p) = c.p_value {
            assert!((0.0..=1.0).contains(&p), "{c:?}");
        }
    }

    #[test]
    fn no_nan_or_infinity_for_finite_inputs() {
        let max = f64::MAX;
        let tiny = f64::MIN_POSITIVE * f64::EPSILON; // the smallest subnormal
        let samples: Vec<Vec<f64>> = vec![
            vec![],
            vec![1.0],
            vec![max],
            vec![max, max],
            vec![max, -max],
            vec![max, max, -max],
            vec![max, max * 0.5],
            vec![-max, -max * 0.99, -max * 0.98],
            vec![tiny, 0.0],
            vec![tiny, tiny, 0.0],
            vec![1e-300, 2e-300, 3e-300],
            vec![1e300, 2e300, 3e300],
            vec![1.0, 1.0 + f64::EPSILON],
            vec![0.0; 3],
            A.to_vec(),
            B.to_vec(),
        ];
        for confidence in [1e-12, 0.5, 0.95, 1.0 - 1e-12] {
            for xs in &samples {
                let s = summarise(xs, confidence);
                assert_all_finite_summary(&s);
                if xs.len() >= 2 && xs.iter().all(|x| x.abs() <= 1e300) {
                    assert!(s.interval.is_some(), "{s:?}");
                }
                for ys in &samples {
                    for test in [TTest::Welch, TTest::Pooled] {
                        let c = compare(xs, ys, confidence, test);
                        assert_all_finite_comparison(&c);
                        if sample_sd(xs).is_some() && sample_sd(ys).is_some() {
                            assert!(c.p_value.is_some() && c.df.is_some(), "{c:?}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn overflow_gives_none_not_infinity() {
        let max = f64::MAX;
        assert_eq!(mean(&[max, max]), None, "the sum overflows");
        assert_eq!(mean(&[max]), Some(max));
        // sd of [MAX, -MAX] is MAX·√2, which does not fit in an f64.
        assert_eq!(sample_sd(&[max, -max]), None);
        let c = compare(&[max, -max], &[1.0, 2.0], 0.9, TTest::Welch);
        assert_eq!((c.interval, c.p_value, c.df), (None, None, None));
    }

    #[test]
    #[should_panic(expected = "confidence must be in (0, 1)")]
    fn summarise_rejects_confidence_of_one() {
        summarise(&A, 1.0);
    }

    #[test]
    #[should_panic(expected = "confidence must be in (0, 1)")]
    fn compare_rejects_confidence_of_zero() {
        compare(&A, &B, 0.0, TTest::Welch);
    }

    #[test]
    #[should_panic(expected = "confidence must be in (0, 1)")]
    fn compare_rejects_nan_confidence() {
        compare(&A, &B, f64::NAN, TTest::Pooled);
    }

    #[test]
    fn interval_contains_its_ends() {
        let i = Interval {
            low: -1.0,
            high: 2.0,
        };
        assert!(i.contains(-1.0) && i.contains(0.0) && i.contains(2.0));
        assert!(!i.contains(-1.5) && !i.contains(2.5) && !i.contains(f64::NAN));
    }

    #[test]
    fn ttest_default_display_and_serde() {
        assert_eq!(TTest::default(), TTest::Welch);
        assert_eq!(TTest::Welch.to_string(), "welch");
        assert_eq!(TTest::Pooled.to_string(), "pooled");
        assert_eq!(serde_json::to_string(&TTest::Pooled).unwrap(), "\"pooled\"");
        let t: TTest = serde_json::from_str("\"welch\"").unwrap();
        assert_eq!(t, TTest::Welch);
        assert!(serde_json::from_str::<TTest>("\"Welch\"").is_err());
    }

    #[test]
    fn results_serialise() {
        let json = serde_json::to_value(summarise(&[1.0], 0.9)).unwrap();
        assert_eq!(json["mean"], 1.0);
        assert!(json["interval"].is_null());
        let json = serde_json::to_value(compare(&A, &B, 0.95, TTest::Pooled)).unwrap();
        assert_eq!(json["test"], "pooled");
        assert_eq!(json["df"], 15.0);
    }

    /// A two-term contrast (1, −1) is Welch's two-sample comparison.
    #[test]
    fn contrast_of_two_is_welch() {
        let c = contrast(&[(1.0, &B[..]), (-1.0, &A[..])], 0.9);
        let w = compare(&A, &B, 0.9, TTest::Welch);
        close(c.estimate.unwrap(), w.difference.unwrap(), EXACT);
        close(c.df.unwrap(), w.df.unwrap(), EXACT);
        close(c.p_value.unwrap(), w.p_value.unwrap(), EXACT);
        close(c.interval.unwrap().low, w.interval.unwrap().low, EXACT);
        assert_eq!(c.significant(), w.significant());
    }

    // Reference: the difference of two increases, (D - C) - (B - A), by hand:
    //   estimate = (mean(D) - mean(C)) - (mean(B) - mean(A)),
    //   se² = Σ s²/n, df = (Σ s²/n)² / Σ ((s²/n)² / (n - 1)),
    //   p = 2 * scipy.stats.t.sf(|estimate| / se, df).
    #[test]
    fn contrast_of_four_samples() {
        let a = [1.0, 2.0, 3.0];
        let b = [2.0, 4.0, 6.0, 8.0];
        let c = [0.0, 1.0];
        let d = [10.0, 12.0, 14.0];
        let k = contrast(
            &[(1.0, &d[..]), (-1.0, &c[..]), (-1.0, &b[..]), (1.0, &a[..])],
            0.95,
        );
        let est = (12.0 - 0.5) - (5.0 - 2.0);
        close(k.estimate.unwrap(), est, EXACT);
        let v = [4.0 / 3.0, 0.5 / 2.0, (20.0 / 3.0) / 4.0, 1.0 / 3.0];
        let var: f64 = v.iter().sum();
        let dfs = [2.0, 1.0, 3.0, 2.0];
        let df = var * var / v.iter().zip(dfs).map(|(x, n)| x * x / n).sum::<f64>();
        close(k.df.unwrap(), df, EXACT);
        let half = t_quantile(df, 0.95) * var.sqrt();
        close_interval(k.interval, est - half, est + half, EXACT);
        assert!(k.significant().unwrap());
        // A sample of one: an estimate but no interval.
        let one = contrast(&[(1.0, &[3.0][..]), (-1.0, &a[..])], 0.9);
        assert_eq!(
            (one.estimate, one.interval, one.p_value),
            (Some(1.0), None, None)
        );
        // All variances zero.
        let z = contrast(&[(1.0, &[2.0, 2.0][..]), (-1.0, &[2.0, 2.0][..])], 0.9);
        assert_eq!((z.estimate, z.p_value), (Some(0.0), Some(1.0)));
    }

    /// Holm's adjustment by hand: p = (0.01, 0.04, 0.03, 0.20), m = 4. Sorted 0.01, 0.03,
    /// 0.04, 0.20 become 4·0.01 = 0.04, max(0.04, 3·0.03) = 0.09, max(0.09, 2·0.04) =
    /// 0.09, max(0.09, 1·0.20) = 0.20, given back in the input's order.
    #[test]
    fn holm_adjusts_by_hand() {
        let adjusted = holm(&[0.01, 0.04, 0.03, 0.20]);
        for (a, e) in adjusted.iter().zip([0.04, 0.09, 0.09, 0.20]) {
            close(*a, e, EXACT);
        }
        // Capped at 1, and monotone in the sorted order: 2·0.6 = 1.2 → 1, then max(1, 0.7).
        assert_eq!(holm(&[0.6, 0.7]), vec![1.0, 1.0]);
        // One p-value is its own adjustment; none is none.
        assert_eq!(holm(&[0.03]), vec![0.03]);
        assert!(holm(&[]).is_empty());
        // m = 3, ties: 3·0.02 = 0.06 for both of the two smallest, then max(0.06, 0.5).
        let t = holm(&[0.5, 0.02, 0.02]);
        for (a, e) in t.iter().zip([0.5, 0.06, 0.06]) {
            close(*a, e, EXACT);
        }
    }

    /// p_at is the test the interval inverts: at 0 it is the comparison's own p-value,
    /// and at either end of the interval it is exactly 1 − confidence.
    #[test]
    fn p_at_is_dual_to_the_interval() {
        let c = compare(&A, &B, 0.95, TTest::Welch);
        let (d, se, df) = (c.difference.unwrap(), c.se.unwrap(), c.df.unwrap());
        close(p_at(d, se, df, 0.0), c.p_value.unwrap(), TAIL);
        let i = c.interval.unwrap();
        close(p_at(d, se, df, i.low), 0.05, TAIL);
        close(p_at(d, se, df, i.high), 0.05, TAIL);
        close(p_at(d, se, df, d), 1.0, EXACT);
        let k = contrast(&[(1.0, &A[..]), (-1.0, &B[..])], 0.90);
        let ki = k.interval.unwrap();
        close(
            p_at(k.estimate.unwrap(), k.se.unwrap(), k.df.unwrap(), ki.high),
            0.10,
            TAIL,
        );
        assert_eq!(p_at(2.0, 0.0, 9.0, 2.0), 1.0);
        assert_eq!(p_at(2.0, 0.0, 9.0, 0.0), 0.0);
    }

    #[test]
    fn wilson_stays_within_zero_and_one() {
        assert_eq!(wilson(0, 0, 0.9), None);
        let all = wilson(2, 2, 0.9).unwrap();
        assert_eq!(all.high, 1.0);
        assert!(all.low > 0.3 && all.low < 0.7, "{all:?}");
        let none = wilson(0, 30, 0.9).unwrap();
        assert_eq!(none.low, 0.0);
        assert!(none.high < 0.1, "{none:?}");
        // 15 of 30 at 95%: 0.5 ± about 0.17.
        let half = wilson(15, 30, 0.95).unwrap();
        assert!(
            (half.low - 0.3315).abs() < 1e-3 && (half.high - 0.6685).abs() < 1e-3,
            "{half:?}"
        );
    }

    /// Gini: equal counts give 0, one robot holding all of n gives (n−1)/n, and a known
    /// case: (1, 2, 3, 4) gives Σ|xi−xj| = 20 over 2·16·2.5 = 0.25.
    #[test]
    fn gini_of_counts() {
        assert_eq!(gini(&[]), None);
        assert_eq!(gini(&[0, 0, 0]), Some(0.0));
        assert_eq!(gini(&[56; 15]), Some(0.0));
        assert!((gini(&[0, 0, 0, 9]).unwrap() - 0.75).abs() < 1e-12);
        assert!((gini(&[1, 2, 3, 4]).unwrap() - 0.25).abs() < 1e-12);
    }

    /// [`compare`] and [`contrast`] are [`difference`] and [`contrast_estimate`] with a
    /// p-value and an interval.
    #[test]
    fn estimates_are_the_comparisons_parts() {
        for test in [TTest::Welch, TTest::Pooled] {
            let c = compare(&A, &B, 0.9, test);
            let e = difference(&A, &B, test);
            assert_eq!((e.estimate, e.se, e.df), (c.difference, c.se, c.df));
            assert_eq!((e.interval(0.9), e.p_value()), (c.interval, c.p_value));
        }
        let terms = [
            (1.0, &A[..]),
            (-1.0, &B[..]),
            (-1.0, &A[1..]),
            (1.0, &B[2..]),
        ];
        let c = contrast(&terms, 0.95);
        let e = contrast_estimate(&terms);
        assert_eq!((e.estimate, e.se, e.df), (c.estimate, c.se, c.df));
        assert_eq!((e.interval(0.95), e.p_value()), (c.interval, c.p_value));
    }
}
