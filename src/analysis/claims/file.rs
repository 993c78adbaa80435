//! The claims file (`experiments/claims.json`): the thesis's stated results as data, read in two stages like a spec.
//!
//! A raw serde struct mirrors the JSON (a misspelt key or a wrong type is reported at its
//! line and column), and validation turns it into a [`ClaimSet`], naming the key at
//! fault (`claims[3].tests[0].at.k[1]`) in every message.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::alarm::{AlarmClaim, RawAlarmClaim};
use super::directed::{DirectedClaim, RawDirectedClaim};
pub use super::point::PointSpec;
use super::rtc::{RawRtcClaim, RtcClaim};
pub use super::validator::ClaimsError;
use super::validator::Validator;
use crate::experiments::spec::{RawAxes, RawParams};
use crate::experiments::spec_json::{not_an_object_at, serde_message};
use crate::experiments::{Metric, Point};
use crate::model::policy::K;

/// Where the built-in claims come from, as messages name them.
pub const DEFAULT_ORIGIN: &str = "experiments/claims.json";
/// The built-in claims: every measured result of the thesis's §4.2–§4.4.
pub const DEFAULT_TEXT: &str = include_str!("../../../experiments/claims.json");

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStep {
    from: RawParams,
    to: RawParams,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTest {
    metric: Metric,
    expect: String,
    value: Option<f64>,
    only: Option<Vec<RawParams>>,
    at: Option<RawAxes>,
    against: Option<RawAxes>,
    steps: Option<Vec<RawStep>>,
    delta: Option<f64>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawClaim {
    id: u32,
    experiment: u8,
    section: String,
    #[serde(default)]
    figures: Vec<String>,
    summary: String,
    quote: String,
    moved_by: Option<String>,
    confidence: f64,
    #[serde(default)]
    see_also: Vec<u32>,
    #[serde(default)]
    conflicts: Vec<u32>,
    note: Option<String>,
    tests: Vec<RawTest>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLeftOut {
    section: String,
    quote: String,
    why: String,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    title: Option<String>,
    selection: Option<String>,
    base: Option<RawParams>,
    claims: Vec<RawClaim>,
    #[serde(default)]
    left_out: Vec<RawLeftOut>,
    #[serde(default)]
    alarm_claims: Vec<RawAlarmClaim>,
    #[serde(default)]
    rtc_claims: Vec<RawRtcClaim>,
    #[serde(default)]
    directed_claims: Vec<RawDirectedClaim>,
}

/// What a test expects of its estimates.
#[derive(Clone, Debug, PartialEq)]
pub enum Expectation {
    Rise,
    Fall,
    NoChange,
    NoRise,
    AtLeast(f64),
    /// Steps only: the effect at `to` exceeds the effect at `from`.
    Grows,
    /// A rise at the points these match, and no rise at the others.
    RiseOnlyAt(Vec<PointSpec>),
}

/// The points a test speaks of.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Each point against each baseline: treatment − baseline. `named` says the
    /// baselines were written out (and so belong in each check's label).
    Points {
        at: Vec<PointSpec>,
        against: Vec<PointSpec>,
        named: bool,
    },
    /// Whether the effect (a point against `against`) changes from `from` to `to`.
    Steps {
        steps: Vec<(PointSpec, PointSpec)>,
        /// Boxed: a point of the parameter table is large.
        against: Box<PointSpec>,
    },
}

/// One statistical statement of a claim: a measure, the points, what is expected there.
#[derive(Clone, Debug, PartialEq)]
pub struct Test {
    pub metric: Metric,
    pub expect: Expectation,
    /// The smallest effect of interest (see [`super::delta`]).
    pub delta: f64,
    pub shape: Shape,
}

/// One claim of the thesis, with its words and the tests that decide it.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    pub id: u32,
    /// Which of the thesis's four experiments holds its trials.
    pub experiment: u8,
    /// "4.2.3".
    pub section: String,
    pub figures: Vec<String>,
    /// The claim in a line, as the report's tables give it.
    pub summary: String,
    /// The thesis's words, verbatim.
    pub quote: String,
    /// The choices of docs/MODEL.md that could move this result.
    pub moved_by: Option<String>,
    pub confidence: f64,
    /// Claims that read the same passage another way.
    pub see_also: Vec<u32>,
    /// Claims that speak of the same configuration in the opposite direction, so that
    /// on shared trials at most one of them can hold (listed on either side; the set
    /// makes it mutual).
    pub conflicts: Vec<u32>,
    /// What a reader should know about how the claim was drawn from the text, or why it
    /// cannot hold beside others.
    pub note: Option<String>,
    pub tests: Vec<Test>,
}

/// A sentence of the thesis deliberately not made a claim, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct LeftOut {
    pub section: String,
    pub quote: String,
    pub why: String,
}

/// §5.2's families of claims, as a file holds them: alarm, RTC, directed search.
type Section52 = (Vec<AlarmClaim>, Vec<RtcClaim>, Vec<DirectedClaim>);

/// A validated claims file.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimSet {
    /// The file, as messages and the report name it.
    pub origin: String,
    pub title: Option<String>,
    /// How the claims were chosen.
    pub selection: Option<String>,
    /// The configuration every claim's points start from.
    pub base: PointSpec,
    pub claims: Vec<Claim>,
    pub left_out: Vec<LeftOut>,
    /// §5.2's statements about the alarm (issue 22), scored on a malfunction run
    /// (`super::alarm`).
    pub alarm_claims: Vec<AlarmClaim>,
    /// §5.2's statements about the hierarchy RTC makes (issue 23), scored on a task
    /// co-operation run (`super::rtc`).
    pub rtc_claims: Vec<RtcClaim>,
    /// §5.2's statement about directed search (issue 23), scored on a directed-search
    /// run (`super::directed`).
    pub directed_claims: Vec<DirectedClaim>,
}

impl ClaimSet {
    /// The built-in claims.
    pub fn thesis() -> ClaimSet {
        ClaimSet::parse(DEFAULT_ORIGIN, DEFAULT_TEXT).expect("the built-in claims are valid")
    }

    /// Reads a claims file; `origin` names it in messages.
    pub fn parse(origin: &str, text: &str) -> Result<ClaimSet, ClaimsError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        if let Some(((line, column), what)) = not_an_object_at(text) {
            return Err(ClaimsError {
                origin: origin.to_string(),
                place: format!(":{line}:{column}"),
                message: format!(
                    "a claims file must be a JSON object ({{\"claims\": [...], ...}}), not {what}"
                ),
            });
        }
        let raw: RawFile = serde_json::from_str(text).map_err(|e| ClaimsError {
            origin: origin.to_string(),
            place: format!(":{}:{}", e.line(), e.column().max(1)),
            message: serde_message(&e),
        })?;
        Validator::new(origin).file(raw)
    }

    /// The claims that exclude each other on shared trials, each with the later ones it
    /// conflicts with: "3 with 19; 6 with 11, 16, 21, 29, 33"; `None` when there are none.
    pub fn conflicts(&self) -> Option<String> {
        let groups: Vec<String> = self
            .claims
            .iter()
            .filter_map(|c| {
                let later: Vec<String> = c
                    .conflicts
                    .iter()
                    .filter(|&&o| o > c.id)
                    .map(u32::to_string)
                    .collect();
                (!later.is_empty()).then(|| format!("{} with {}", c.id, later.join(", ")))
            })
            .collect();
        (!groups.is_empty()).then(|| groups.join("; "))
    }

    /// The claim with this id.
    pub fn claim(&self, id: u32) -> Option<&Claim> {
        self.claims.iter().find(|c| c.id == id)
    }

    /// The base point in a plan's points: the first with every value the base sets.
    pub fn base_point<'p>(&self, points: &'p [Point]) -> Option<&'p Point> {
        points.iter().find(|p| self.base.matches(p))
    }
}

impl Validator<'_> {
    fn expectation(&self, key: &str, raw: &RawTest) -> Result<Expectation, ClaimsError> {
        let words = [
            "rise",
            "fall",
            "no change",
            "no rise",
            "rise of at least",
            "grows",
            "rise only at",
        ];
        let e = match raw.expect.as_str() {
            "rise" => Expectation::Rise,
            "fall" => Expectation::Fall,
            "no change" => Expectation::NoChange,
            "no rise" => Expectation::NoRise,
            "grows" => Expectation::Grows,
            "rise of at least" => match raw.value {
                Some(v) if v.is_finite() => Expectation::AtLeast(v),
                Some(_) => return Err(self.err(&format!("{key}.value"), "must be a finite number")),
                None => {
                    return Err(self.err(
                        &format!("{key}.value"),
                        "\"rise of at least\" needs the value it is at least",
                    ))
                }
            },
            "rise only at" => {
                let only = raw.only.as_ref().ok_or_else(|| {
                    self.err(
                        &format!("{key}.only"),
                        "\"rise only at\" needs the points it rises at",
                    )
                })?;
                let points = only
                    .iter()
                    .enumerate()
                    .map(|(i, p)| self.point(&format!("{key}.only[{i}]"), p))
                    .collect::<Result<Vec<_>, _>>()?;
                Expectation::RiseOnlyAt(points)
            }
            other => {
                return Err(self.err(
                    &format!("{key}.expect"),
                    format!(
                        "unknown expectation '{other}'; expected one of: {}",
                        words.join(", ")
                    ),
                ))
            }
        };
        if raw.value.is_some() && !matches!(e, Expectation::AtLeast(_)) {
            return Err(self.err(
                &format!("{key}.value"),
                "only \"rise of at least\" takes a value",
            ));
        }
        if raw.only.is_some() && !matches!(e, Expectation::RiseOnlyAt(_)) {
            return Err(self.err(&format!("{key}.only"), "only \"rise only at\" takes points"));
        }
        Ok(e)
    }

    fn test(&self, key: &str, raw: &RawTest) -> Result<Test, ClaimsError> {
        let expect = self.expectation(key, raw)?;
        let against_key = format!("{key}.against");
        let against = match &raw.against {
            Some(g) => Some(self.grid(&against_key, g)?),
            None => None,
        };
        let shape = match (&raw.at, &raw.steps) {
            (Some(_), Some(_)) | (None, None) => {
                return Err(self.err(key, "give either at (points) or steps (pairs of points)"))
            }
            (Some(at), None) => self.points_shape(key, at, &expect, against)?,
            (None, Some(steps)) => self.steps_shape(key, steps, &expect, against)?,
        };
        let delta = match raw.delta {
            None => super::delta(raw.metric),
            Some(d) if d.is_finite() && d > 0.0 => d,
            Some(d) => {
                return Err(self.err(
                    &format!("{key}.delta"),
                    format!("must be a positive number, not {d}"),
                ))
            }
        };
        Ok(Test {
            metric: raw.metric,
            expect,
            delta,
            shape,
        })
    }

    /// A test at points: its `at` grid, each compared with the baseline `against` names
    /// (k = ∞ if none).
    fn points_shape(
        &self,
        key: &str,
        at: &RawAxes,
        expect: &Expectation,
        against: Option<Vec<PointSpec>>,
    ) -> Result<Shape, ClaimsError> {
        let at = self.grid(&format!("{key}.at"), at)?;
        if matches!(expect, Expectation::Grows) {
            return Err(self.err(
                &format!("{key}.expect"),
                "\"grows\" compares the effects at two points: give steps",
            ));
        }
        if let Expectation::RiseOnlyAt(only) = expect {
            for (i, o) in only.iter().enumerate() {
                if !at.iter().any(|p| o.within(p)) {
                    return Err(self.err(&format!("{key}.only[{i}]"), "matches no point of at"));
                }
            }
        }
        let named = against.is_some();
        let against = against.unwrap_or_else(|| vec![PointSpec::k(K::Infinite)]);
        // A baseline every parameter of which the point already has is the point itself:
        // such a check would compare a sample with itself.
        for p in &at {
            if let Some(j) = against.iter().position(|b| b.within(p)) {
                let place = if named {
                    format!("{key}.against[{j}]")
                } else {
                    format!("{key}.at")
                };
                return Err(self.err(
                    &place,
                    format!(
                        "compares {} with itself: the baseline (k = inf unless `against` \
                         names one) must differ from each point of at",
                        p.label()
                    ),
                ));
            }
        }
        Ok(Shape::Points { at, named, against })
    }

    /// A test of steps: pairs of points whose effects against one baseline are compared.
    fn steps_shape(
        &self,
        key: &str,
        steps: &[RawStep],
        expect: &Expectation,
        against: Option<Vec<PointSpec>>,
    ) -> Result<Shape, ClaimsError> {
        let against_key = format!("{key}.against");
        if !matches!(
            expect,
            Expectation::Grows | Expectation::NoChange | Expectation::NoRise
        ) {
            return Err(self.err(
                &format!("{key}.expect"),
                "steps compare two effects: expect grows, no change or no rise",
            ));
        }
        if steps.is_empty() {
            return Err(self.err(&format!("{key}.steps"), "lists no steps"));
        }
        let mut pairs = Vec::new();
        for (i, s) in steps.iter().enumerate() {
            let from = self.point(&format!("{key}.steps[{i}].from"), &s.from)?;
            let to = self.point(&format!("{key}.steps[{i}].to"), &s.to)?;
            if from == to {
                return Err(self.err(
                    &format!("{key}.steps[{i}]"),
                    "from and to are the same point",
                ));
            }
            pairs.push((from, to));
        }
        let against = match against {
            None => PointSpec::k(K::Infinite),
            Some(mut one) if one.len() == 1 => one.remove(0),
            Some(_) => return Err(self.err(&against_key, "steps take one baseline, not several")),
        };
        Ok(Shape::Steps {
            steps: pairs,
            against: Box::new(against),
        })
    }

    fn claim(&self, key: &str, raw: &RawClaim) -> Result<Claim, ClaimsError> {
        if !(raw.confidence > 0.0 && raw.confidence < 1.0) {
            return Err(self.err(
                &format!("{key}.confidence"),
                format!(
                    "must be between 0 and 1 (such as 0.9), not {}",
                    raw.confidence
                ),
            ));
        }
        for (name, text) in [
            ("section", &raw.section),
            ("summary", &raw.summary),
            ("quote", &raw.quote),
        ] {
            if text.trim().is_empty() {
                return Err(self.err(&format!("{key}.{name}"), "is empty"));
            }
        }
        if raw.tests.is_empty() {
            return Err(self.err(&format!("{key}.tests"), "lists no tests"));
        }
        let tests = raw
            .tests
            .iter()
            .enumerate()
            .map(|(i, t)| self.test(&format!("{key}.tests[{i}]"), t))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Claim {
            id: raw.id,
            experiment: raw.experiment,
            section: raw.section.clone(),
            figures: raw.figures.clone(),
            summary: raw.summary.clone(),
            quote: raw.quote.clone(),
            moved_by: raw.moved_by.clone(),
            confidence: raw.confidence,
            see_also: raw.see_also.clone(),
            conflicts: raw.conflicts.clone(),
            note: raw.note.clone(),
            tests,
        })
    }

    /// §5.2's families of claims (alarm, RTC, directed search), their ids unique among
    /// the chapter-4 claims' (`seen`) and each other's.
    fn section_5_2(
        &self,
        raw: &RawFile,
        seen: &mut BTreeMap<u32, usize>,
    ) -> Result<Section52, ClaimsError> {
        let unique = |seen: &mut BTreeMap<u32, usize>, key: &str, id: u32| match seen
            .insert(id, usize::MAX)
        {
            Some(_) => Err(self.err(
                &format!("{key}.id"),
                format!("{id} is the id of another claim too"),
            )),
            None => Ok(()),
        };
        let mut alarm_claims = Vec::new();
        for (i, c) in raw.alarm_claims.iter().enumerate() {
            let key = format!("alarm_claims[{i}]");
            alarm_claims.push(self.alarm_claim(&key, c)?);
            unique(seen, &key, alarm_claims[i].id)?;
        }
        let mut rtc_claims = Vec::new();
        for (i, c) in raw.rtc_claims.iter().enumerate() {
            let key = format!("rtc_claims[{i}]");
            rtc_claims.push(self.rtc_claim(&key, c)?);
            unique(seen, &key, rtc_claims[i].id)?;
        }
        let mut directed_claims = Vec::new();
        for (i, c) in raw.directed_claims.iter().enumerate() {
            let key = format!("directed_claims[{i}]");
            directed_claims.push(self.directed_claim(&key, c)?);
            unique(seen, &key, directed_claims[i].id)?;
        }
        Ok((alarm_claims, rtc_claims, directed_claims))
    }

    fn file(&self, raw: RawFile) -> Result<ClaimSet, ClaimsError> {
        if raw.claims.is_empty() {
            return Err(self.err("claims", "lists no claims"));
        }
        let base = match &raw.base {
            Some(b) => self.point("base", b)?,
            None => PointSpec::default(),
        };
        let mut seen: BTreeMap<u32, usize> = BTreeMap::new();
        let mut claims = Vec::new();
        for (i, c) in raw.claims.iter().enumerate() {
            let key = format!("claims[{i}]");
            if let Some(first) = seen.insert(c.id, i) {
                return Err(self.err(
                    &format!("{key}.id"),
                    format!("{} is the id of claims[{first}] too", c.id),
                ));
            }
            claims.push(self.claim(&key, c)?);
        }
        for (i, c) in raw.claims.iter().enumerate() {
            for (list, ids) in [("see_also", &c.see_also), ("conflicts", &c.conflicts)] {
                for (j, id) in ids.iter().enumerate() {
                    let key = format!("claims[{i}].{list}[{j}]");
                    if !seen.contains_key(id) {
                        return Err(self.err(&key, format!("no claim has id {id}")));
                    }
                    if *id == c.id {
                        return Err(self.err(&key, "names the claim itself"));
                    }
                }
            }
        }
        // A conflict is mutual: each side lists the other.
        let pairs: Vec<(u32, u32)> = claims
            .iter()
            .flat_map(|c: &Claim| c.conflicts.iter().map(move |&o| (o, c.id)))
            .collect();
        for (at, other) in pairs {
            let c = claims
                .iter_mut()
                .find(|c| c.id == at)
                .expect("checked above");
            if !c.conflicts.contains(&other) {
                c.conflicts.push(other);
                c.conflicts.sort_unstable();
            }
        }
        let (alarm_claims, rtc_claims, directed_claims) = self.section_5_2(&raw, &mut seen)?;
        let left_out = raw
            .left_out
            .into_iter()
            .map(|l| LeftOut {
                section: l.section,
                quote: l.quote,
                why: l.why,
            })
            .collect();
        Ok(ClaimSet {
            origin: self.origin.to_string(),
            title: raw.title,
            selection: raw.selection,
            base,
            claims,
            left_out,
            alarm_claims,
            rtc_claims,
            directed_claims,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A claims file with one claim whose single test is `test` (JSON).
    fn one(test: &str) -> Result<ClaimSet, ClaimsError> {
        ClaimSet::parse(
            "t.json",
            &format!(
                r#"{{"claims": [{{"id": 1, "experiment": 2, "section": "4.2.1",
                "summary": "s", "quote": "q", "confidence": 0.9, "tests": [{test}]}}]}}"#
            ),
        )
    }

    fn fault(test: &str) -> String {
        one(test).unwrap_err().to_string()
    }

    #[test]
    fn the_thesis_claims_load_with_their_ids_in_order() {
        let set = ClaimSet::thesis();
        let ids: Vec<u32> = set.claims.iter().map(|c| c.id).collect();
        assert_eq!(ids, (1..=35).collect::<Vec<u32>>());
        assert_eq!(set.base.label(), "robots=15, goals=56, k=inf");
        assert!(!set.left_out.is_empty());
        // Claim 9 is made at every goal count for each k, k outermost.
        let Shape::Points { at, named, .. } = &set.claim(9).unwrap().tests[0].shape else {
            panic!("claim 9 is made at points");
        };
        assert!(!named);
        let labels: Vec<String> = at.iter().map(PointSpec::label).collect();
        assert_eq!(labels.len(), 14);
        assert_eq!(labels[0], "goals=8, k=2");
        assert_eq!(labels[7], "goals=8, k=3.5");
        // Defaults: δ by metric, baselines at k = ∞.
        let t = &set.claim(10).unwrap().tests[0];
        assert_eq!(t.delta, 10_000.0);
        assert_eq!(t.expect, Expectation::AtLeast(35_000.0));
        assert_eq!(set.claim(22).unwrap().confidence, 0.70);
    }

    /// No claim is paraphrased into existence: each quote, and each sentence left out,
    /// occurs in the thesis (whitespace normalised). The thesis lies in `shared/` beside
    /// the repository (`COOPLEARN_THESIS` names it elsewhere); without it the test says
    /// so and passes.
    #[test]
    fn every_quote_is_the_thesis_verbatim() {
        let path = std::env::var_os("COOPLEARN_THESIS")
            .map(std::path::PathBuf::from)
            .unwrap_or_else(|| {
                std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("../shared/seeds/000_01a8060d80ad580a.txt")
            });
        let Ok(thesis) = std::fs::read_to_string(&path) else {
            eprintln!(
                "SKIPPED every_quote_is_the_thesis_verbatim: no thesis text at {} (set \
                 COOPLEARN_THESIS to its path)",
                path.display()
            );
            return;
        };
        let normal = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
        let thesis = normal(&thesis);
        let set = ClaimSet::thesis();
        let quotes = set
            .claims
            .iter()
            .map(|c| (format!("claim {}", c.id), &c.quote))
            .chain(
                set.left_out
                    .iter()
                    .map(|l| (format!("left out from §{}", l.section), &l.quote)),
            )
            .chain(
                set.alarm_claims
                    .iter()
                    .map(|c| (format!("alarm claim {}", c.id), &c.quote)),
            )
            .chain(
                set.rtc_claims
                    .iter()
                    .map(|c| (format!("RTC claim {}", c.id), &c.quote)),
            )
            .chain(
                set.directed_claims
                    .iter()
                    .map(|c| (format!("directed-search claim {}", c.id), &c.quote)),
            );
        for (what, quote) in quotes {
            assert!(
                thesis.contains(&normal(quote)),
                "{what}: not in the thesis: {quote}"
            );
        }
    }

    #[test]
    fn faults_name_the_key() {
        let ok = r#"{"metric": "mission_time", "expect": "rise", "at": {"k": [0.5]}}"#;
        assert!(one(ok).is_ok());
        assert_eq!(
            fault(r#"{"metric": "mission_time", "expect": "rises", "at": {"k": [0.5]}}"#),
            "t.json: claims[0].tests[0].expect: unknown expectation 'rises'; expected one of: \
             rise, fall, no change, no rise, rise of at least, grows, rise only at"
        );
        assert_eq!(
            fault(r#"{"metric": "mission_time", "expect": "rise", "at": {"k": [0.5, "x"]}}"#),
            "t.json: claims[0].tests[0].at.k[1]: 'x' is not a valid k: expected a number such \
             as 0.5 or -1, or 'inf'"
        );
        assert_eq!(
            fault(r#"{"metric": "mission_time", "expect": "rise", "at": {"robots": [3, 0]}}"#),
            "t.json: claims[0].tests[0].at.robots[1]: must be at least 1"
        );
        assert_eq!(
            fault(r#"{"metric": "mission_time", "expect": "rise", "at": {"goals": []}}"#),
            "t.json: claims[0].tests[0].at.goals: lists no values"
        );
        assert_eq!(
            fault(r#"{"metric": "mission_time", "expect": "rise of at least", "at": {"k": [1]}}"#),
            "t.json: claims[0].tests[0].value: \"rise of at least\" needs the value it is at least"
        );
        assert_eq!(
            fault(r#"{"metric": "mission_time", "expect": "grows", "at": {"k": [1]}}"#),
            "t.json: claims[0].tests[0].expect: \"grows\" compares the effects at two points: \
             give steps"
        );
        assert_eq!(
            fault(
                r#"{"metric": "mission_time", "expect": "rise only at", "only": [{"goals": 9}],
                "at": {"goals": [8, 16], "k": [2]}}"#
            ),
            "t.json: claims[0].tests[0].only[0]: matches no point of at"
        );
        assert_eq!(
            fault(
                r#"{"metric": "mission_time", "expect": "fall",
                "steps": [{"from": {"goals": 8}, "to": {"goals": 16}}]}"#
            ),
            "t.json: claims[0].tests[0].expect: steps compare two effects: expect grows, no \
             change or no rise"
        );
        assert_eq!(
            fault(
                r#"{"metric": "mission_time", "expect": "grows",
                "steps": [{"from": {"goals": 8}, "to": {"goals": 8}}]}"#
            ),
            "t.json: claims[0].tests[0].steps[0]: from and to are the same point"
        );
        assert_eq!(
            fault(r#"{"metric": "mission_time", "expect": "rise"}"#),
            "t.json: claims[0].tests[0]: give either at (points) or steps (pairs of points)"
        );
        assert_eq!(
            fault(r#"{"metric": "mission_time", "expect": "rise", "at": {"k": [1]}, "delta": -1}"#),
            "t.json: claims[0].tests[0].delta: must be a positive number, not -1"
        );
        assert_eq!(
            fault(
                r#"{"metric": "mission_time", "expect": "rise", "at": {"k": [1], "sharing": [false]}}"#
            ),
            "t.json: claims[0].tests[0].at: k has no effect without sharing: give one or the other"
        );
        // A misspelt key or an unknown metric is the JSON's fault: line and column.
        let e = fault(r#"{"metric": "mission_tim", "expect": "rise", "at": {"k": [1]}}"#);
        assert!(e.starts_with("t.json:2:"), "{e}");
        assert!(e.contains("unknown variant `mission_tim`"), "{e}");
        let e = fault(r#"{"metric": "mission_time", "expect": "rise", "at": {"kk": [1]}}"#);
        assert!(e.contains("unknown field `kk`"), "{e}");
    }

    #[test]
    fn claim_level_faults_name_the_key() {
        let claim = |id: u32, extra: &str| {
            format!(
                r#"{{"id": {id}, "experiment": 2, "section": "4.2.1", "summary": "s",
                "quote": "q", "confidence": 0.9{extra}, "tests": [{{"metric": "mission_time",
                "expect": "rise", "at": {{"k": [1]}}}}]}}"#
            )
        };
        let file = |claims: &[String]| {
            ClaimSet::parse(
                "t.json",
                &format!(r#"{{"claims": [{}]}}"#, claims.join(",")),
            )
            .unwrap_err()
            .to_string()
        };
        assert_eq!(
            file(&[claim(1, ""), claim(1, "")]),
            "t.json: claims[1].id: 1 is the id of claims[0] too"
        );
        assert_eq!(
            file(&[claim(1, r#", "conflicts": [9]"#)]),
            "t.json: claims[0].conflicts[0]: no claim has id 9"
        );
        assert_eq!(
            file(&[claim(1, r#", "conflicts": [1]"#)]),
            "t.json: claims[0].conflicts[0]: names the claim itself"
        );
        assert_eq!(
            file(&[claim(1, r#", "see_also": [7]"#)]),
            "t.json: claims[0].see_also[0]: no claim has id 7"
        );
        assert_eq!(
            file(&[claim(1, "").replace("0.9", "1.5")]),
            "t.json: claims[0].confidence: must be between 0 and 1 (such as 0.9), not 1.5"
        );
        assert_eq!(
            file(&[claim(1, "").replace(r#""quote": "q""#, r#""quote": " ""#)]),
            "t.json: claims[0].quote: is empty"
        );
        assert_eq!(file(&[]), "t.json: claims: lists no claims");
        // Listed on one side, a conflict holds on both.
        let text = format!(
            r#"{{"claims": [{}, {}, {}]}}"#,
            claim(1, r#", "conflicts": [3]"#),
            claim(2, r#", "conflicts": [3], "note": "n""#),
            claim(3, "")
        );
        let set = ClaimSet::parse("t.json", &text).unwrap();
        assert_eq!(set.claim(3).unwrap().conflicts, [1, 2]);
        assert_eq!(set.claim(1).unwrap().conflicts, [3]);
        assert_eq!(set.claim(2).unwrap().note.as_deref(), Some("n"));
        assert_eq!(set.conflicts().as_deref(), Some("1 with 3; 2 with 3"));
    }

    #[test]
    fn a_point_compared_with_itself_is_refused() {
        let test = |t: &str| {
            ClaimSet::parse(
                "t.json",
                &format!(
                    r#"{{"claims": [{{"id": 1, "experiment": 2, "section": "4.2.1",
                    "summary": "s", "quote": "q", "confidence": 0.9, "tests": [{t}]}}]}}"#
                ),
            )
            .map(|_| ())
            .map_err(|e| e.to_string())
        };
        let err = test(
            r#"{"metric": "mission_time", "expect": "rise", "at": {"k": [2]},
            "against": {"k": [2]}}"#,
        )
        .unwrap_err();
        assert!(
            err.starts_with("t.json: claims[0].tests[0].against[0]: compares k=2 with itself"),
            "{err}"
        );
        let err = test(r#"{"metric": "mission_time", "expect": "rise", "at": {"k": ["inf"]}}"#)
            .unwrap_err();
        assert!(
            err.starts_with("t.json: claims[0].tests[0].at: compares"),
            "{err}"
        );
        // A baseline that differs in one parameter is a comparison.
        test(r#"{"metric": "mission_time", "expect": "rise", "at": {"k": [2], "goals": [8]}, "against": {"k": [3.5]}}"#)
            .unwrap();
    }

    #[test]
    fn the_thesis_claims_that_exclude_each_other_say_so() {
        let set = ClaimSet::thesis();
        assert_eq!(set.claim(6).unwrap().conflicts, [11, 16, 21, 29, 33]);
        for id in [2, 19, 21] {
            assert!(set.claim(id).unwrap().note.is_some(), "claim {id}");
        }
    }
}
