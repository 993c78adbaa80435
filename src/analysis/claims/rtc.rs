//! §5.2's emerging hierarchy as claims (issue 23): "the most intelligent robots at the top" and "another robot ... will take its place", read from a claims file's `rtc_claims` and scored on a task co-operation run's trials.

use serde::Deserialize;

use super::point::PointSpec;
use super::validator::{ClaimsError, Validator};
use crate::experiments::spec::RawAxes;
use crate::experiments::tables::Samples;
use crate::experiments::trials::TrialRecord;
use crate::experiments::Point;
use crate::stats;

/// §5.2's "a hierarchy to emerge with the most intelligent robots at the top": the
/// mission's leader is the robot its peers rate highest (`leader_rank` 0).
pub const LEADER_RATED_HIGHEST: &str = "leader rated highest";
/// §5.2's "another robot ... will take its place": after the leader's fault, another
/// robot leads within the test's steps.
pub const SUCCEEDED_WITHIN: &str = "succeeded within";

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRtcTest {
    expect: String,
    within: Option<u64>,
    share: f64,
    at: RawAxes,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRtcClaim {
    id: u32,
    section: String,
    summary: String,
    quote: String,
    confidence: f64,
    note: Option<String>,
    tests: Vec<RawRtcTest>,
}

/// What an RTC test expects of its missions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RtcExpect {
    /// At each point, of the missions with a leader, the leader is rated highest by its
    /// peers (`leader_rank` 0) in at least the test's share.
    LeaderRatedHighest,
    /// Pooled over the points, of the faulty missions whose faulty robot led at its
    /// fault, another robot leads at most this many steps after the fault in at least
    /// the test's share.
    SucceededWithin(u64),
}

/// One test of an RTC claim.
#[derive(Clone, Debug, PartialEq)]
pub struct RtcTest {
    pub expect: RtcExpect,
    pub at: Vec<PointSpec>,
    pub share: f64,
}

/// A §5.2 statement about the hierarchy RTC makes, as data.
#[derive(Clone, Debug, PartialEq)]
pub struct RtcClaim {
    pub id: u32,
    pub section: String,
    pub summary: String,
    pub quote: String,
    pub confidence: f64,
    pub note: Option<String>,
    pub tests: Vec<RtcTest>,
}

impl Validator<'_> {
    pub(super) fn rtc_claim(&self, key: &str, c: &RawRtcClaim) -> Result<RtcClaim, ClaimsError> {
        self.family_claim(key, c.confidence, c.tests.len())?;
        let mut tests = Vec::new();
        for (i, t) in c.tests.iter().enumerate() {
            let key = format!("{key}.tests[{i}]");
            let expect = match (t.expect.as_str(), t.within) {
                (LEADER_RATED_HIGHEST, None) => RtcExpect::LeaderRatedHighest,
                (LEADER_RATED_HIGHEST, Some(_)) => {
                    return Err(self.err(
                        &format!("{key}.within"),
                        format!("'{LEADER_RATED_HIGHEST}' takes no steps"),
                    ))
                }
                (SUCCEEDED_WITHIN, Some(s)) => RtcExpect::SucceededWithin(s),
                (SUCCEEDED_WITHIN, None) => {
                    return Err(self.err(
                        &format!("{key}.within"),
                        format!("'{SUCCEEDED_WITHIN}' needs the steps it is within"),
                    ))
                }
                (other, _) => {
                    return Err(self.err(
                        &format!("{key}.expect"),
                        format!(
                            "unknown expectation '{other}'; an RTC claim's is \
                             '{LEADER_RATED_HIGHEST}' or '{SUCCEEDED_WITHIN}'"
                        ),
                    ))
                }
            };
            if !(0.0..=1.0).contains(&t.share) {
                return Err(self.err(&format!("{key}.share"), "must be between 0 and 1"));
            }
            tests.push(RtcTest {
                expect,
                at: self.grid(&format!("{key}.at"), &t.at)?,
                share: t.share,
            });
        }
        Ok(RtcClaim {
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

/// One check of an RTC test, measured: the missions it looked at, those that count
/// (with a leader; or led by the faulty robot at its fault), and the share of those
/// meeting the expectation with Wilson's interval at the claim's confidence.
#[derive(Clone, Debug, PartialEq)]
pub struct RtcCheck {
    /// The point, or "pooled over N points".
    pub label: String,
    pub expect: RtcExpect,
    pub share_needed: f64,
    /// What a leader drawn at random would score: 1 over the team (the first robots
    /// of the points); `None` for a succession.
    pub chance: Option<f64>,
    pub missions: usize,
    pub counted: usize,
    pub share: stats::Summary,
}

impl RtcCheck {
    /// Whether the share meets the test; `None` without missions that count.
    pub fn holds(&self) -> Option<bool> {
        Some(self.share.mean? >= self.share_needed)
    }

    /// Whether the whole Wilson interval of the share is at or above it.
    pub fn holds_strictly(&self) -> Option<bool> {
        Some(self.share.interval?.low >= self.share_needed)
    }
}

/// The robot a trial's first fault is on, if its point names one.
fn faulty_robot(t: &TrialRecord) -> Option<usize> {
    t.faults.as_ref().and_then(|f| f.0.first()).map(|f| f.robot)
}

/// Whether a trial counts for `expect`, and if so whether it meets it.
fn outcome(t: &TrialRecord, expect: RtcExpect) -> Option<bool> {
    match expect {
        RtcExpect::LeaderRatedHighest => t.leader_rank.flatten().map(|r| r == 0),
        RtcExpect::SucceededWithin(s) => {
            let led = faulty_robot(t).is_some() && t.leader_at_fault.flatten() == faulty_robot(t);
            led.then_some(matches!(t.succession_delay, Some(Some(d)) if d <= s))
        }
    }
}

/// A check of `trials` (from the points `points`) against `test`.
fn check(
    label: String,
    test: &RtcTest,
    points: &[&Point],
    trials: &[&TrialRecord],
    confidence: f64,
) -> RtcCheck {
    let counted: Vec<f64> = trials
        .iter()
        .filter_map(|t| outcome(t, test.expect))
        .map(|met| f64::from(u8::from(met)))
        .collect();
    let hits = counted.iter().filter(|&&m| m > 0.0).count();
    let mut share = stats::summarise(&counted, confidence);
    share.interval = stats::wilson(hits, counted.len(), confidence);
    let chance = (test.expect == RtcExpect::LeaderRatedHighest)
        .then(|| points.first().map(|p| 1.0 / p.robots.max(1) as f64))
        .flatten();
    RtcCheck {
        label,
        expect: test.expect,
        share_needed: test.share,
        chance,
        missions: trials.len(),
        counted: counted.len(),
        share,
    }
}

/// The checks of `claim` on a run's `points` and `samples`: a "leader rated highest"
/// test has one per point the run holds (a point it lacks is left out); a "succeeded
/// within" test one, pooling the points the run holds (none if it holds none).
pub fn score(claim: &RtcClaim, points: &[Point], samples: &Samples<'_>) -> Vec<RtcCheck> {
    let mut checks = Vec::new();
    for test in &claim.tests {
        let held: Vec<(&PointSpec, &Point)> = test
            .at
            .iter()
            .filter_map(|s| points.iter().find(|p| s.matches(p)).map(|p| (s, p)))
            .collect();
        match test.expect {
            RtcExpect::LeaderRatedHighest => {
                for (spec, p) in held {
                    let trials = samples.trials(p);
                    checks.push(check(spec.label(), test, &[p], trials, claim.confidence));
                }
            }
            RtcExpect::SucceededWithin(_) if !held.is_empty() => {
                let ps: Vec<&Point> = held.iter().map(|h| h.1).collect();
                let trials: Vec<&TrialRecord> = ps
                    .iter()
                    .flat_map(|p| samples.trials(p).iter().copied())
                    .collect();
                let label = match ps.len() {
                    1 => held[0].0.label(),
                    n => format!("pooled over {n} points"),
                };
                checks.push(check(label, test, &ps, &trials, claim.confidence));
            }
            RtcExpect::SucceededWithin(_) => {}
        }
    }
    checks
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::claims::ClaimSet;

    fn with(rtc: &str) -> Result<ClaimSet, ClaimsError> {
        let text = format!(
            r#"{{"claims": [{{"id": 1, "experiment": 1, "section": "4.2", "summary": "s",
            "quote": "q", "confidence": 0.9, "tests": [{{"metric": "mission_time",
            "expect": "rise", "at": {{"k": [0.5]}}}}]}}], "rtc_claims": [{rtc}]}}"#
        );
        ClaimSet::parse("t.json", &text)
    }

    fn claim(test: &str) -> String {
        format!(
            r#"{{"id": 38, "section": "5.2", "summary": "s", "quote": "q", "confidence": 0.9,
            "tests": [{test}]}}"#
        )
    }

    const HIGHEST: &str = r#"{"expect": "leader rated highest", "share": 0.5,
        "at": {"rtc": ["hierarchy"], "k": [0.5, 2]}}"#;
    const SUCCEEDED: &str = r#"{"expect": "succeeded within", "within": 20000, "share": 0.8,
        "at": {"rtc": ["hierarchy"], "faults": [[{"robot": 0, "kind": "broken-motor",
        "from": 100}]]}}"#;

    #[test]
    fn an_rtc_claim_reads_and_its_faults_name_the_key() {
        let set = with(&claim(&format!("{HIGHEST}, {SUCCEEDED}"))).unwrap();
        let c = &set.rtc_claims[0];
        assert_eq!(c.tests[0].expect, RtcExpect::LeaderRatedHighest);
        assert_eq!(c.tests[0].at.len(), 2);
        assert_eq!(c.tests[1].expect, RtcExpect::SucceededWithin(20_000));
        for (test, says) in [
            (
                HIGHEST.replace("rated highest", "rated"),
                "rtc_claims[0].tests[0].expect: unknown expectation 'leader rated'",
            ),
            (
                HIGHEST.replace("0.5,", "1.5,"),
                "rtc_claims[0].tests[0].share: must be between 0 and 1",
            ),
            (
                HIGHEST.replace("\"share\"", "\"within\": 5, \"share\""),
                "rtc_claims[0].tests[0].within: 'leader rated highest' takes no steps",
            ),
            (
                SUCCEEDED.replace("\"within\": 20000,", ""),
                "rtc_claims[0].tests[0].within: 'succeeded within' needs the steps",
            ),
            (
                HIGHEST.replace("hierarchy", "boss"),
                "t.json:5:29: unknown variant `boss`",
            ),
        ] {
            let e = with(&claim(&test)).unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
        let e = with(&claim(HIGHEST).replace("0.9", "0")).unwrap_err();
        assert!(e.to_string().contains("rtc_claims[0].confidence"), "{e}");
        let e = with(&format!("{},{}", claim(HIGHEST), claim(HIGHEST))).unwrap_err();
        assert!(e.to_string().contains("rtc_claims[1].id"), "{e}");
    }

    fn point(faults: Option<&str>) -> Point {
        Point {
            rtc: Some("hierarchy".parse().unwrap()),
            k: Some(crate::model::policy::K::Finite(0.5)),
            sharing: true,
            faults: faults.map(|f| f.parse().unwrap()),
            ..Point::unset()
        }
        .normalised()
    }

    /// The leader's share at the top counts only missions with a leader, and a
    /// leader ranked below the top counts against.
    #[test]
    fn a_hierarchy_check_counts_leaders_at_the_top() {
        let set = with(&claim(HIGHEST)).unwrap();
        let p = point(None);
        let trial = |i: u32, rank: Option<usize>| TrialRecord {
            leader_rank: Some(rank),
            ..TrialRecord::blank(&p, i, u64::from(i))
        };
        let records = [
            trial(0, Some(0)),
            trial(1, Some(0)),
            trial(2, Some(3)),
            trial(3, None),
        ];
        let samples = Samples::new(&records, true);
        let checks = score(&set.rtc_claims[0], std::slice::from_ref(&p), &samples);
        assert_eq!(checks.len(), 1, "the run holds k = 0.5 only");
        let k = &checks[0];
        assert_eq!((k.missions, k.counted), (4, 3));
        assert!((k.share.mean.unwrap() - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(k.chance, Some(1.0 / 15.0));
        assert_eq!(k.holds(), Some(true));
        assert_eq!(k.holds_strictly(), Some(false), "three missions are few");
    }

    /// A succession counts only missions whose faulty robot led at its fault, and one
    /// later than the steps, or none, counts as missed.
    #[test]
    fn a_succession_check_counts_the_missions_the_faulty_robot_led() {
        let set = with(&claim(SUCCEEDED)).unwrap();
        let p = point(Some("0:broken-motor@100"));
        let trial = |i: u32, led: Option<usize>, delay: Option<u64>| TrialRecord {
            leader_at_fault: Some(led),
            succession_delay: Some(delay),
            ..TrialRecord::blank(&p, i, u64::from(i))
        };
        let records = [
            trial(0, Some(0), Some(900)),
            trial(1, Some(0), Some(25_000)),
            trial(2, Some(0), None),
            trial(3, Some(4), None),
            trial(4, None, None),
            trial(5, Some(0), Some(20_000)),
        ];
        let samples = Samples::new(&records, true);
        let checks = score(&set.rtc_claims[0], std::slice::from_ref(&p), &samples);
        let k = &checks[0];
        assert_eq!(k.label, "faults=0:broken-motor:1@100, rtc=hierarchy");
        assert_eq!((k.missions, k.counted, k.share.mean), (6, 4, Some(0.5)));
        assert_eq!(k.chance, None);
        assert_eq!(k.holds(), Some(false));
        assert!(score(&set.rtc_claims[0], &[point(None)], &samples).is_empty());
    }
}
