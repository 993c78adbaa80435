//! §5.2's directed search as claims (issue 23): "a clearer view of the effects of co-operative learning", read from a claims file's `directed_claims` and scored on a directed-search run's trials.

use serde::Deserialize;

use super::point::PointSpec;
use super::validator::{ClaimsError, Validator};
use super::Verdict;
use crate::experiments::spec::{RawAxes, RawParams};
use crate::experiments::tables::Samples;
use crate::experiments::{Metric, Point};
use crate::stats::{self, TTest};

/// The one expectation of a directed-search claim's test.
pub const CLEARER: &str = "clearer";

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDirectedTest {
    expect: String,
    metric: Metric,
    at: RawAxes,
    against: RawParams,
    under: RawParams,
    than: RawParams,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDirectedClaim {
    id: u32,
    section: String,
    summary: String,
    quote: String,
    confidence: f64,
    note: Option<String>,
    tests: Vec<RawDirectedTest>,
}

/// One test of a directed-search claim: the effects of `at` against `against` in
/// `metric` are clearer `under` one configuration (directed search) `than` another
/// (random search). Clearer: more of the effects are significant at the claim's
/// confidence, or as many and their mean |t| (effect over its standard error) is larger.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectedTest {
    pub metric: Metric,
    pub at: Vec<PointSpec>,
    pub against: PointSpec,
    pub under: PointSpec,
    pub than: PointSpec,
}

/// A §5.2 statement about directed search, as data.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectedClaim {
    pub id: u32,
    pub section: String,
    pub summary: String,
    pub quote: String,
    pub confidence: f64,
    pub note: Option<String>,
    pub tests: Vec<DirectedTest>,
}

impl Validator<'_> {
    pub(super) fn directed_claim(
        &self,
        key: &str,
        c: &RawDirectedClaim,
    ) -> Result<DirectedClaim, ClaimsError> {
        self.family_claim(key, c.confidence, c.tests.len())?;
        let mut tests = Vec::new();
        for (i, t) in c.tests.iter().enumerate() {
            let key = format!("{key}.tests[{i}]");
            if t.expect != CLEARER {
                return Err(self.err(
                    &format!("{key}.expect"),
                    format!(
                        "unknown expectation '{}'; a directed-search claim's is '{CLEARER}'",
                        t.expect
                    ),
                ));
            }
            let under = self.point(&format!("{key}.under"), &t.under)?;
            let than = self.point(&format!("{key}.than"), &t.than)?;
            if under == than {
                return Err(self.err(&format!("{key}.than"), "is the same as under"));
            }
            tests.push(DirectedTest {
                metric: t.metric,
                at: self.grid(&format!("{key}.at"), &t.at)?,
                against: self.point(&format!("{key}.against"), &t.against)?,
                under,
                than,
            });
        }
        Ok(DirectedClaim {
            id: c.id,
            section: c.section.clone(),
            summary: c.summary.clone(),
            quote: c.quote.clone(),
            confidence: c.confidence,
            note: c.note.clone(),
            tests,
        })
    }
}

/// How clearly one side shows the effects: at each point of the test that the run
/// holds with its baseline, the effect's |t| and whether it is significant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Clarity {
    /// The side, as its point spec's label ("search=directed").
    pub label: String,
    /// By point of `at` in order: (its label, |effect| over its standard error, whether
    /// significant); `None` for a point the run lacks or cannot compare.
    pub effects: Vec<(String, Option<(f64, bool)>)>,
}

impl Clarity {
    /// The effects significant at the claim's confidence.
    pub fn significant(&self) -> usize {
        self.effects
            .iter()
            .filter(|e| matches!(e.1, Some((_, true))))
            .count()
    }

    /// The mean |t| over the effects measured.
    pub fn mean_t(&self) -> Option<f64> {
        let ts: Vec<f64> = self
            .effects
            .iter()
            .filter_map(|e| e.1.map(|x| x.0))
            .collect();
        stats::mean(&ts)
    }

    /// Whether every point had its effect measured.
    fn complete(&self) -> bool {
        !self.effects.is_empty() && self.effects.iter().all(|e| e.1.is_some())
    }
}

/// One test scored: both sides, and the verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectedCheck {
    pub metric: Metric,
    pub under: Clarity,
    pub than: Clarity,
    /// Reproduced when `under` is clearer, not reproduced when it is not, no data when
    /// either side lacks a point.
    pub verdict: Verdict,
}

/// Whether `under` shows the effects more clearly than `than`: more significant, or as
/// many and a larger mean |t|.
pub fn clearer(under: &Clarity, than: &Clarity) -> Verdict {
    if !(under.complete() && than.complete()) {
        return Verdict::NoData;
    }
    let (a, b) = (under.significant(), than.significant());
    let t = under.mean_t().zip(than.mean_t());
    if a > b || (a == b && t.is_some_and(|(x, y)| x > y)) {
        Verdict::Reproduced
    } else {
        Verdict::NotReproduced
    }
}

/// The point of `points` that `spec` describes.
fn find<'p>(points: &'p [Point], spec: &PointSpec) -> Option<&'p Point> {
    points.iter().find(|p| spec.matches(p))
}

/// One side's effects: each point of `at` (with `side`) against `against` (with `side`).
fn side(
    test: &DirectedTest,
    side: &PointSpec,
    (points, samples): (&[Point], &Samples<'_>),
    (confidence, t_test): (f64, TTest),
) -> Clarity {
    let effects = test
        .at
        .iter()
        .map(|spec| {
            let treatment = find(points, &spec.merged(side));
            let baseline = find(points, &spec.merged(&test.against).merged(side));
            let effect = treatment.zip(baseline).and_then(|(t, b)| {
                let c = stats::compare(
                    &samples.values(b, test.metric).0,
                    &samples.values(t, test.metric).0,
                    confidence,
                    t_test,
                );
                let t = c.difference.zip(c.se).map(|(d, se)| d.abs() / se)?;
                t.is_finite().then(|| (t, c.significant() == Some(true)))
            });
            (spec.label(), effect)
        })
        .collect();
    Clarity {
        label: side.label(),
        effects,
    }
}

/// The checks of `claim` on a run: one per test, each side's effects compared by the
/// run's t-test (`t_test`) at the claim's confidence.
pub fn score(
    claim: &DirectedClaim,
    points: &[Point],
    samples: &Samples<'_>,
    t_test: TTest,
) -> Vec<DirectedCheck> {
    claim
        .tests
        .iter()
        .map(|test| {
            let run = (points, samples);
            let under = side(test, &test.under, run, (claim.confidence, t_test));
            let than = side(test, &test.than, run, (claim.confidence, t_test));
            DirectedCheck {
                metric: test.metric,
                verdict: clearer(&under, &than),
                under,
                than,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::claims::ClaimSet;
    use crate::experiments::trials::TrialRecord;
    use crate::model::policy::K;

    fn with(directed: &str) -> Result<ClaimSet, ClaimsError> {
        let text = format!(
            r#"{{"claims": [{{"id": 1, "experiment": 1, "section": "4.2", "summary": "s",
            "quote": "q", "confidence": 0.9, "tests": [{{"metric": "mission_time",
            "expect": "rise", "at": {{"k": [0.5]}}}}]}}], "directed_claims": [{directed}]}}"#
        );
        ClaimSet::parse("t.json", &text)
    }

    fn claim(test: &str) -> String {
        format!(
            r#"{{"id": 40, "section": "5.2", "summary": "s", "quote": "q", "confidence": 0.9,
            "tests": [{test}]}}"#
        )
    }

    const GOOD: &str = r#"{"expect": "clearer", "metric": "mission_time",
        "at": {"k": [0.5, 2]}, "against": {"k": "inf"}, "under": {"search": "directed"},
        "than": {"search": "random"}}"#;

    #[test]
    fn a_directed_claim_reads_and_its_faults_name_the_key() {
        let set = with(&claim(GOOD)).unwrap();
        let t = &set.directed_claims[0].tests[0];
        assert_eq!(
            (t.at.len(), t.under.label()),
            (2, "search=directed".to_string())
        );
        for (test, says) in [
            (
                GOOD.replace("clearer", "sharper"),
                "directed_claims[0].tests[0].expect: unknown expectation 'sharper'",
            ),
            (
                GOOD.replace("random", "directed"),
                "directed_claims[0].tests[0].than: is the same as under",
            ),
            (
                GOOD.replace("\"random\"", "\"walk\""),
                "t.json:6:33: unknown variant `walk`",
            ),
            (
                GOOD.replace("[0.5, 2]", "[]"),
                "directed_claims[0].tests[0].at.k: lists no values",
            ),
        ] {
            let e = with(&claim(&test)).unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
        let e = with(&format!("{},{}", claim(GOOD), claim(GOOD))).unwrap_err();
        assert!(e.to_string().contains("directed_claims[1].id"), "{e}");
    }

    /// Synthetic runs: random search's effects of k are large but noisy, directed
    /// search's smaller and steady; the verdict follows the significant count, then
    /// the mean |t|.
    fn run(random_noise: f64, directed_noise: f64) -> Vec<DirectedCheck> {
        let set = with(&claim(GOOD)).unwrap();
        let mut points = Vec::new();
        let mut records = Vec::new();
        for (search, noise, effect) in [
            ("random", random_noise, 20_000.0),
            ("directed", directed_noise, 5_000.0),
        ] {
            for (k, rise) in [
                (K::Finite(0.5), effect),
                (K::Finite(2.0), effect / 2.0),
                (K::Infinite, 0.0),
            ] {
                let p = Point {
                    search: Some(search.parse().unwrap()),
                    k: Some(k),
                    sharing: true,
                    ..Point::unset()
                }
                .normalised();
                for i in 0..10u32 {
                    let time = 100_000.0 + rise + noise * (f64::from(i) - 4.5);
                    records.push(TrialRecord {
                        mission_time: Some(time as u64),
                        steps_run: time as u64,
                        ..TrialRecord::blank(&p, i, 0)
                    });
                }
                points.push(p);
            }
        }
        let samples = Samples::new(&records, false);
        score(&set.directed_claims[0], &points, &samples, TTest::Welch)
    }

    #[test]
    fn directed_search_is_clearer_when_more_effects_are_significant() {
        // Random's sd about 30,000 hides both its effects; directed's 300 shows both.
        let c = &run(10_000.0, 100.0)[0];
        assert_eq!((c.than.significant(), c.under.significant()), (0, 2));
        assert_eq!(c.verdict, Verdict::Reproduced);
        // The other way round, random shows both and directed neither.
        let c = &run(100.0, 10_000.0)[0];
        assert_eq!((c.than.significant(), c.under.significant()), (2, 0));
        assert_eq!(c.verdict, Verdict::NotReproduced);
        // Both show both: the larger mean |t| decides (directed's effects are a quarter
        // of random's at the same noise).
        let c = &run(100.0, 100.0)[0];
        assert_eq!((c.than.significant(), c.under.significant()), (2, 2));
        assert!(c.under.mean_t().unwrap() < c.than.mean_t().unwrap());
        assert_eq!(c.verdict, Verdict::NotReproduced);
        let c = &run(100.0, 10.0)[0];
        assert!(c.under.mean_t().unwrap() > c.than.mean_t().unwrap());
        assert_eq!(c.verdict, Verdict::Reproduced);
    }

    #[test]
    fn a_missing_point_is_no_data() {
        let under = Clarity {
            label: "u".into(),
            effects: vec![("k=1".into(), Some((3.0, true))), ("k=2".into(), None)],
        };
        let than = Clarity {
            label: "t".into(),
            effects: vec![("k=1".into(), Some((1.0, false))); 2],
        };
        assert_eq!(clearer(&under, &than), Verdict::NoData);
        assert_eq!(
            clearer(&than, &than),
            Verdict::NotReproduced,
            "a tie is not clearer"
        );
    }
}
