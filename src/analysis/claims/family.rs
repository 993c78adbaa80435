//! Many checks, one claim: how many failures chance alone would give at the claim's confidence, and the family-wise verdict by Holm's correction.
//!
//! A claim made at 14 points at 90% has 14 intervals, each missing the true value with
//! probability 10%: about 1.4 of them miss by chance alone, and at least one does three
//! times in four. A check fails when its interval falls on the wrong side of a bound
//! (0, ±δ or v, by its rule); the p-value of that failure is the significance level at
//! which its interval would just touch the bound. Holm's step-down correction over the
//! claim's checks says which failures are more than chance: the family-wise verdict
//! counts a failure only if its adjusted p-value is below 1 − confidence.

use super::{Check, Expect, Verdict};
use crate::stats;

/// The p-value of a check's failure by the rule of its expectation: the smallest
/// significance level at which its interval would fail the claim (1 when the check holds,
/// or when its estimate lies on the claim's side of every bound); `None` without data.
pub fn failure_p(c: &Check) -> Option<f64> {
    let (e, se, df) = (c.estimate?, c.se?, c.df?);
    if c.verdict == Verdict::Reproduced {
        return Some(1.0);
    }
    let p = |bound: f64| stats::p_at(e, se, df, bound);
    // Evidence that the true value lies below `bound` (above it, for `over`).
    let under = |bound: f64| if e < bound { p(bound) } else { 1.0 };
    let over = |bound: f64| if e > bound { p(bound) } else { 1.0 };
    let small = under(c.delta).max(over(-c.delta));
    Some(match c.judged {
        Expect::Rise => under(0.0).min(small),
        Expect::Fall => over(0.0).min(small),
        Expect::NoChange => p(0.0),
        Expect::NoRise => over(0.0),
        Expect::AtLeast(v) => under(v),
    })
}

/// Sets each check's Holm-adjusted failure p-value, among the checks with data, and
/// returns the family-wise verdict: a failure whose adjusted p-value is not below
/// 1 − `confidence` counts as inconclusive, not as a failure.
pub fn holm(checks: &mut [Check], confidence: f64) -> Verdict {
    let alpha = 1.0 - confidence;
    let (index, ps): (Vec<usize>, Vec<f64>) = checks
        .iter()
        .enumerate()
        .filter_map(|(i, c)| failure_p(c).map(|p| (i, p)))
        .unzip();
    for (i, adjusted) in index.into_iter().zip(stats::holm(&ps)) {
        checks[i].holm = Some(adjusted);
    }
    Verdict::all(checks.iter().map(|c| match (c.verdict, c.holm) {
        (Verdict::NotReproduced, Some(h)) if h >= alpha => Verdict::Inconclusive,
        (v, _) => v,
    }))
}

/// Of `m` intervals at `confidence`, how many miss the true value by chance alone on
/// average, and the chance that at least one does (were they independent).
pub fn chance(m: usize, confidence: f64) -> (f64, f64) {
    let m = m as f64;
    (m * (1.0 - confidence), 1.0 - confidence.powf(m))
}
