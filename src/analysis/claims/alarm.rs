//! §5.2's alarm as claims (issue 22 item 6): the expectation "detected within S steps in at least a share D of the faulty missions, at no more than F false alarms per mission", read from a claims file's `alarm_claims` and scored on a malfunction run's trials.

use serde::Deserialize;

use super::point::PointSpec;
use super::validator::{ClaimsError, Validator};
use crate::experiments::spec::RawAxes;
use crate::experiments::tables::Samples;
use crate::experiments::trials::TrialRecord;
use crate::experiments::Point;
use crate::stats;

/// The one expectation an alarm claim's test may have.
pub const DETECTED_WITHIN: &str = "detected within";

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAlarmTest {
    expect: String,
    within: u64,
    share: f64,
    false_alarms_at_most: f64,
    at: RawAxes,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAlarmClaim {
    id: u32,
    section: String,
    summary: String,
    quote: String,
    confidence: f64,
    note: Option<String>,
    tests: Vec<RawAlarmTest>,
}

/// One test of an alarm claim: at each point of `at`, the faulty robot is alarmed at
/// most `within` steps after its fault in at least a share `share` of the missions,
/// and the missions average at most `false_alarms` false alarms.
#[derive(Clone, Debug, PartialEq)]
pub struct AlarmTest {
    pub at: Vec<PointSpec>,
    pub within: u64,
    pub share: f64,
    pub false_alarms: f64,
}

/// A §5.2 statement about the alarm, as data.
#[derive(Clone, Debug, PartialEq)]
pub struct AlarmClaim {
    pub id: u32,
    pub section: String,
    pub summary: String,
    pub quote: String,
    pub confidence: f64,
    pub note: Option<String>,
    pub tests: Vec<AlarmTest>,
}

impl Validator<'_> {
    pub(super) fn alarm_claim(
        &self,
        key: &str,
        c: &RawAlarmClaim,
    ) -> Result<AlarmClaim, ClaimsError> {
        self.family_claim(key, c.confidence, c.tests.len())?;
        let mut tests = Vec::new();
        for (i, t) in c.tests.iter().enumerate() {
            let key = format!("{key}.tests[{i}]");
            if t.expect != DETECTED_WITHIN {
                return Err(self.err(
                    &format!("{key}.expect"),
                    format!(
                        "unknown expectation '{}'; an alarm claim's is '{DETECTED_WITHIN}'",
                        t.expect
                    ),
                ));
            }
            if !(0.0..=1.0).contains(&t.share) {
                return Err(self.err(&format!("{key}.share"), "must be between 0 and 1"));
            }
            if !(t.false_alarms_at_most >= 0.0 && t.false_alarms_at_most.is_finite()) {
                return Err(self.err(
                    &format!("{key}.false_alarms_at_most"),
                    "must be a number of at least 0",
                ));
            }
            tests.push(AlarmTest {
                at: self.grid(&format!("{key}.at"), &t.at)?,
                within: t.within,
                share: t.share,
                false_alarms: t.false_alarms_at_most,
            });
        }
        Ok(AlarmClaim {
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

/// One point of an alarm test, measured: its missions, the share of them whose faulty
/// robot was alarmed within the test's steps (with Wilson's interval, [`stats::wilson`]),
/// and their false alarms per mission (with the t interval), at the claim's confidence.
#[derive(Clone, Debug, PartialEq)]
pub struct AlarmCheck {
    pub label: String,
    /// The test's thresholds.
    pub within: u64,
    pub share_needed: f64,
    pub false_alarms_allowed: f64,
    pub missions: usize,
    pub detected: stats::Summary,
    pub false_alarms: stats::Summary,
}

impl AlarmCheck {
    /// Whether the means meet the test (the thesis's way of reading a figure); `None`
    /// without missions.
    pub fn holds(&self) -> Option<bool> {
        let (d, f) = (self.detected.mean?, self.false_alarms.mean?);
        Some(d >= self.share_needed && f <= self.false_alarms_allowed)
    }

    /// Whether the intervals do: the whole interval of the share at or above it, and
    /// of the false alarms at or below theirs; `None` without an interval.
    pub fn holds_strictly(&self) -> Option<bool> {
        let (d, f) = (self.detected.interval?, self.false_alarms.interval?);
        Some(d.low >= self.share_needed && f.high <= self.false_alarms_allowed)
    }
}

/// Whether a trial's faulty robot was alarmed at most `within` steps after its fault.
fn detected_within(t: &TrialRecord, within: u64) -> bool {
    matches!(t.detection_delay, Some(Some(d)) if d <= within)
}

/// The checks of `claim` on a run's `points` and `samples`: one per point of each test
/// that the run holds (a point the run lacks is left out).
pub fn score(claim: &AlarmClaim, points: &[Point], samples: &Samples<'_>) -> Vec<AlarmCheck> {
    let mut checks = Vec::new();
    for test in &claim.tests {
        for spec in &test.at {
            let Some(point) = points.iter().find(|p| spec.matches(p)) else {
                continue;
            };
            let trials = samples.trials(point);
            let detected: Vec<f64> = trials
                .iter()
                .map(|t| f64::from(u8::from(detected_within(t, test.within))))
                .collect();
            let false_alarms: Vec<f64> = trials
                .iter()
                .map(|t| t.false_alarms.unwrap_or(0) as f64)
                .collect();
            let hits = detected.iter().filter(|&&d| d > 0.0).count();
            let mut detected = stats::summarise(&detected, claim.confidence);
            detected.interval = stats::wilson(hits, trials.len(), claim.confidence);
            checks.push(AlarmCheck {
                label: spec.label(),
                within: test.within,
                share_needed: test.share,
                false_alarms_allowed: test.false_alarms,
                missions: trials.len(),
                detected,
                false_alarms: stats::summarise(&false_alarms, claim.confidence),
            });
        }
    }
    checks
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::claims::ClaimSet;

    fn with(alarm: &str) -> Result<ClaimSet, ClaimsError> {
        let text = format!(
            r#"{{"claims": [{{"id": 1, "experiment": 1, "section": "4.2", "summary": "s",
            "quote": "q", "confidence": 0.9, "tests": [{{"metric": "mission_time",
            "expect": "rise", "at": {{"k": [0.5]}}}}]}}], "alarm_claims": [{alarm}]}}"#
        );
        ClaimSet::parse("t.json", &text)
    }

    fn claim(test: &str) -> String {
        format!(
            r#"{{"id": 40, "section": "5.2", "summary": "s", "quote": "q", "confidence": 0.9,
            "tests": [{test}]}}"#
        )
    }

    const GOOD: &str = r#"{"expect": "detected within", "within": 5000, "share": 0.8,
        "false_alarms_at_most": 1, "at": {"faults": [[{"robot": 0, "kind": "broken-motor",
        "from": 100}]], "downgrade": [0, 1]}}"#;

    #[test]
    fn an_alarm_claim_reads_and_its_faults_name_the_key() {
        let set = with(&claim(GOOD)).unwrap();
        let c = &set.alarm_claims[0];
        assert_eq!(
            (c.id, c.tests[0].within, c.tests[0].at.len()),
            (40, 5000, 2)
        );
        for (test, says) in [
            (
                GOOD.replace("detected within", "detected"),
                "alarm_claims[0].tests[0].expect: unknown expectation 'detected'",
            ),
            (
                GOOD.replace("0.8", "1.8"),
                "alarm_claims[0].tests[0].share: must be between 0 and 1",
            ),
            (
                GOOD.replace(
                    "\"false_alarms_at_most\": 1",
                    "\"false_alarms_at_most\": -1",
                ),
                "alarm_claims[0].tests[0].false_alarms_at_most: must be a number of at least 0",
            ),
            (
                GOOD.replace("broken-motor", "broken"),
                "t.json:5:83: unknown variant `broken`",
            ),
        ] {
            let e = with(&claim(&test)).unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
        let e = with(&format!("{},{}", claim(GOOD), claim(GOOD))).unwrap_err();
        assert!(e.to_string().contains("alarm_claims[1].id"), "{e}");
    }

    /// A check holds when the share detected in time and the false alarms meet the
    /// test; a mission detected too late counts as missed.
    #[test]
    fn a_check_counts_detections_within_the_steps() {
        let set = with(&claim(GOOD)).unwrap();
        let c = &set.alarm_claims[0];
        let point = Point {
            faults: Some("0:broken-motor@100".parse().unwrap()),
            downgrade: Some(1),
            ..Point::unset()
        }
        .normalised();
        let trial = |i: u32, delay: Option<u64>, fa: u64| TrialRecord {
            false_alarms: Some(fa),
            detection_delay: Some(delay),
            ..TrialRecord::blank(&point, i, u64::from(i))
        };
        let records = [
            trial(0, Some(900), 0),
            trial(1, Some(4_000), 1),
            trial(2, Some(6_000), 2),
            trial(3, None, 1),
        ];
        let samples = Samples::new(&records, true);
        let checks = score(c, std::slice::from_ref(&point), &samples);
        assert_eq!(checks.len(), 1, "the run holds downgrade 1 only");
        let k = &checks[0];
        assert_eq!((k.missions, k.detected.mean), (4, Some(0.5)));
        assert_eq!(k.false_alarms.mean, Some(1.0));
        assert_eq!(k.holds(), Some(false));
        assert_eq!(k.holds_strictly(), Some(false));
    }
}
