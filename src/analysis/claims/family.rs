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
    Some(failure_p_of(
        c.judged,
        c.verdict,
        (c.estimate?, c.se?, c.df?),
        c.delta,
    ))
}

/// [`failure_p`] of an estimate, its standard error and degrees of freedom, judged
/// `verdict` by the rule of `judged` with smallest effect `delta`.
pub fn failure_p_of(
    judged: Expect,
    verdict: Verdict,
    (e, se, df): (f64, f64, f64),
    delta: f64,
) -> f64 {
    if verdict == Verdict::Reproduced {
        return 1.0;
    }
    let p = |bound: f64| stats::p_at(e, se, df, bound);
    // Evidence that the true value lies below `bound` (above it, for `over`).
    let under = |bound: f64| if e < bound { p(bound) } else { 1.0 };
    let over = |bound: f64| if e > bound { p(bound) } else { 1.0 };
    let small = under(delta).max(over(-delta));
    match judged {
        Expect::Rise => under(0.0).min(small),
        Expect::Fall => over(0.0).min(small),
        Expect::NoChange => over(delta).min(under(-delta)),
        Expect::NoRise => over(delta),
        Expect::AtLeast(v) => under(v),
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::claims::{judge, Compared};
    use crate::experiments::{Metric, Point};
    use crate::stats::Interval;

    /// A check of `expect` with estimate `e`, standard error `se` and 9 degrees of
    /// freedom, judged at `confidence` as the claims module judges it.
    pub(crate) fn check(expect: Expect, e: f64, se: f64, confidence: f64) -> Check {
        let half = -se * {
            use statrs::distribution::{ContinuousCDF, StudentsT};
            StudentsT::new(0.0, 1.0, 9.0)
                .unwrap()
                .inverse_cdf((1.0 - confidence) / 2.0)
        };
        let interval = Some(Interval {
            low: e - half,
            high: e + half,
        });
        let point: Point = crate::analysis::report::tests::thesis_plan().points[0].clone();
        Check {
            label: format!("e={e}"),
            metric: Metric::MeanMapContribution,
            expect: expect.to_string(),
            judged: expect,
            estimate: Some(e),
            interval,
            p_value: Some(stats::p_at(e, se, 9.0, 0.0)),
            rank_p: None,
            se: Some(se),
            df: Some(9.0),
            delta: 1.0,
            confidence,
            n: (10, 10),
            verdict: judge(expect, interval, 1.0),
            thesis: crate::analysis::claims::judge_thesis(expect, Some(e), interval),
            at_half_delta: judge(expect, interval, 0.5),
            at_double_delta: judge(expect, interval, 2.0),
            holm: None,
            compared: Compared::Difference {
                treatment: point.clone(),
                baseline: point,
            },
        }
    }

    /// A check fails exactly when its failure p-value is below 1 − confidence, for every
    /// rule and on both sides of every bound.
    #[test]
    fn a_failure_p_below_alpha_is_a_failure() {
        let rules = [
            Expect::Rise,
            Expect::Fall,
            Expect::NoChange,
            Expect::NoRise,
            Expect::AtLeast(3.0),
        ];
        for expect in rules {
            for i in -40..=40 {
                let e = i as f64 * 0.137;
                for se in [0.05, 0.3, 1.1] {
                    let c = check(expect, e, se, 0.9);
                    let p = failure_p(&c).unwrap();
                    assert_eq!(
                        c.verdict == Verdict::NotReproduced,
                        p < 0.1,
                        "{expect} e={e} se={se}: {:?} p={p}",
                        c.verdict
                    );
                }
            }
        }
    }

    #[test]
    fn a_failure_within_chance_is_inconclusive_family_wise() {
        // Ten claimed absences of change at 90% (δ = 1); one lies beyond δ with p = 0.05 by
        // itself, which Holm's correction over ten checks (0.5) does not sustain.
        let se = 0.2;
        let e = 1.0 + se * 2.262_157_162_8; // t_{0.975, 9}: p = 0.05 exactly
        let mut checks: Vec<Check> = (0..9)
            .map(|_| check(Expect::NoChange, 0.0, se, 0.9))
            .collect();
        checks.push(check(Expect::NoChange, e, se, 0.9));
        assert_eq!(checks[9].verdict, Verdict::NotReproduced);
        let family = holm(&mut checks, 0.9);
        assert_eq!(family, Verdict::Inconclusive);
        assert!(
            (checks[9].holm.unwrap() - 0.5).abs() < 1e-6,
            "{:?}",
            checks[9].holm
        );
        // A failure with p = 0.001 survives: 10 · 0.001 = 0.01 < 0.1.
        let e = 1.0 + se * 4.780_912_585_9; // t_{0.9995, 9}
        checks[9] = check(Expect::NoChange, e, se, 0.9);
        assert_eq!(holm(&mut checks, 0.9), Verdict::NotReproduced);
        assert!((checks[9].holm.unwrap() - 0.01).abs() < 1e-6);
        // Checks that hold count in m but are never rejected.
        assert_eq!(checks[0].holm, Some(1.0));
    }

    #[test]
    fn chance_alone() {
        let (misses, any) = chance(14, 0.9);
        assert!((misses - 1.4).abs() < 1e-12);
        assert!((any - (1.0 - 0.9f64.powi(14))).abs() < 1e-12);
        assert!((any - 0.771_232_075_45).abs() < 1e-9);
    }
}
