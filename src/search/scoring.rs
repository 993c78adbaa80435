//! Which reading reproduces the thesis: each reading's claims scored, the screening's main effects, the robustness of the confirmed readings, and the tables that say so.
//!
//! The claims of Experiments 1 and 2 are the calibration set: the only ones a reading
//! is chosen on. Those of Experiments 3 and 4 are held out and only reported.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, Normal};

use super::choices::{Reading, CHOICES, SCREENED, SCREENED_M};
use super::design::Design;
use super::likelihood::{self, SetOdds};
use crate::analysis::claims::{Assessment, Claim, ClaimSet, Compared, Context, Expect, Verdict};
use crate::experiments::tables::Samples;
use crate::experiments::{Plan, Point};
use crate::stats::TTest;

/// Which set a claim belongs to in the search: the claims a reading is chosen on, or
/// those held out to test that choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, strum::Display)]
#[serde(rename_all = "snake_case")]
pub enum Held {
    /// Experiments 1 and 2: a reading is chosen on these.
    #[strum(to_string = "calibration")]
    Calibration,
    /// Experiments 3 and 4: never used to choose, only reported.
    #[strum(to_string = "validation")]
    Validation,
}

impl Held {
    pub fn of(claim: &Claim) -> Held {
        if claim.experiment <= 2 {
            Held::Calibration
        } else {
            Held::Validation
        }
    }
}

/// A reading's claims, assessed on the trials it ran.
#[derive(Clone, Debug)]
pub struct Scored {
    pub reading: Reading,
    /// The claims of the sets scored, in the claim file's order.
    pub assessments: Vec<(Held, Assessment)>,
    /// Censored trials among the reading's, which the means leave out.
    pub censored: usize,
    /// Each scored set's power at the thesis's design and its ceiling.
    pub odds: Vec<SetOdds>,
}

/// How many of a set's claims came out each way, family-wise.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    pub reproduced: usize,
    pub not_reproduced: usize,
    pub inconclusive: usize,
    pub no_data: usize,
}

impl Tally {
    pub fn total(&self) -> usize {
        self.reproduced + self.not_reproduced + self.inconclusive + self.no_data
    }
}

impl Scored {
    /// The family-wise verdicts of one set's claims, counted.
    pub fn tally(&self, held: Held) -> Tally {
        let mut t = Tally::default();
        for (h, a) in &self.assessments {
            if *h != held {
                continue;
            }
            match a.family {
                Verdict::Reproduced => t.reproduced += 1,
                Verdict::NotReproduced => t.not_reproduced += 1,
                Verdict::Inconclusive => t.inconclusive += 1,
                Verdict::NoData => t.no_data += 1,
            }
        }
        t
    }

    fn of(&self, claim: u32) -> Option<&Assessment> {
        self.assessments
            .iter()
            .map(|(_, a)| a)
            .find(|a| a.claim == claim)
    }
}

/// The points `reading` ran, in a plan whose parts are named `<reading>/<experiment>`.
pub fn points_of(reading: &Reading, plan: &Plan) -> Vec<Point> {
    let prefix = format!("{}/", reading.name);
    plan.parts
        .iter()
        .filter(|p| p.name.starts_with(&prefix))
        .flat_map(|p| p.points.iter().cloned())
        .collect()
}

/// Scores `reading` on the claims of the `sets` given, from the trials of a plan whose
/// parts are named `<reading>/<experiment>`.
pub fn score(
    reading: &Reading,
    plan: &Plan,
    samples: &Samples<'_>,
    claims: &ClaimSet,
    sets: &[Held],
    test: TTest,
) -> Scored {
    let points = points_of(reading, plan);
    let censored = points.iter().map(|p| samples.censored(p)).sum();
    let wanted = claims.claims.iter().filter(|c| sets.contains(&Held::of(c)));
    let mut odds = Vec::new();
    let assessments = match claims.base_point(&points) {
        Some(base) => {
            let cx = Context::new(samples, base.clone(), test).reading(reading.values());
            odds = likelihood::odds(&cx, claims, sets, plan.trials as usize, plan.seed);
            wanted.map(|c| (Held::of(c), cx.assess(c))).collect()
        }
        None => wanted
            .map(|c| {
                let a = Assessment {
                    claim: c.id,
                    confidence: c.confidence,
                    verdict: Verdict::NoData,
                    family: Verdict::NoData,
                    thesis: Verdict::NoData,
                    checks: Vec::new(),
                };
                (Held::of(c), a)
            })
            .collect(),
    };
    Scored {
        reading: reading.clone(),
        assessments,
        censored,
        odds,
    }
}

/// The order readings are chosen in, by their calibration claims alone: the highest
/// log-likelihood of the thesis's calibration pattern at its own design
/// ([`likelihood`]), then most reproduced family-wise, then fewest not reproduced, then
/// fewest censored trials, then the order they were run in. A reading without a
/// likelihood (its stage has no more than 10 trials a point) ranks after those with one.
pub const RANKING_RULE: &str = "the highest log-likelihood of the thesis's calibration \
     pattern at its own design (10 trials per point, its rule), then most calibration claims \
     reproduced family-wise, then fewest not reproduced, then fewest censored trials, then \
     the order the readings were run in";

pub fn ranked(scored: &[Scored]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..scored.len()).collect();
    let key = |i: usize| {
        let t = scored[i].tally(Held::Calibration);
        (t.reproduced, t.not_reproduced, scored[i].censored, i)
    };
    order.sort_by(|&a, &b| {
        let (la, lb) = (
            scored[a].log_likelihood(Held::Calibration),
            scored[b].log_likelihood(Held::Calibration),
        );
        let by_likelihood = match (la, lb) {
            (Some(x), Some(y)) => y.total_cmp(&x),
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (None, None) => std::cmp::Ordering::Equal,
        };
        let (ka, kb) = (key(a), key(b));
        by_likelihood
            .then(kb.0.cmp(&ka.0))
            .then(ka.1.cmp(&kb.1))
            .then(ka.2.cmp(&kb.2))
            .then(ka.3.cmp(&kb.3))
    });
    order
}

/// A claim's statistic: the mean over its checks of how far each estimate lies on the
/// claim's side, in units of the check's δ (rise: the estimate; fall: minus it; no rise:
/// minus it; no change: minus its size; at least v: its excess over v), with its
/// standard error, the checks taken as independent (they share baselines, so this is an
/// approximation). Positive is towards the claim.
pub fn statistic(a: &Assessment) -> Option<(f64, f64)> {
    let mut sum = 0.0;
    let mut var = 0.0;
    let mut m = 0usize;
    for c in &a.checks {
        let (Some(e), Some(se)) = (c.estimate, c.se) else {
            return None;
        };
        let d = if c.delta > 0.0 { c.delta } else { 1.0 };
        let toward = match c.judged {
            Expect::Rise => e,
            Expect::Fall | Expect::NoRise => -e,
            Expect::NoChange => -e.abs(),
            Expect::AtLeast(v) => e - v,
        };
        sum += toward / d;
        var += (se / d).powi(2);
        m += 1;
    }
    (m > 0).then(|| (sum / m as f64, var.sqrt() / m as f64))
}

/// The two-sided normal critical value at `confidence`.
fn z(confidence: f64) -> f64 {
    let n = Normal::new(0.0, 1.0).expect("the standard normal");
    -n.inverse_cdf((1.0 - confidence) / 2.0)
}

/// One screened option's main effect on one claim's statistic.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Effect {
    /// The option, or for an interaction of the follow-up the two joined by `×`.
    pub option: String,
    pub low: &'static str,
    pub high: &'static str,
    pub claim: u32,
    /// Mean statistic at the high level minus at the low level.
    pub effect: f64,
    pub ci_low: f64,
    pub ci_high: f64,
    /// The runs with a statistic for the claim, out of the design's.
    pub runs: usize,
}

/// The main effect of each screened factor on each calibration claim's statistic, with
/// a 95% interval: the mean statistic of the runs at the high level less that of the
/// runs at the low level (for M, at 100 and at 300 less at 150), with standard error
/// √(Σse²/n_high² + Σse²/n_low²). Over a whole design this is the balanced contrast
/// (2/n) Σ sign·s; a run with no statistic for the claim (all its trials of a point
/// censored) is left out, which unbalances the design, so such a claim's effects are
/// approximate and say over how many runs they are (see [`without_effects`]).
pub fn main_effects(design: &Design, runs: &[Scored], claims: &ClaimSet) -> Vec<Effect> {
    let mut effects = Vec::new();
    for c in calibration(claims) {
        let stats = run_statistics(runs, c.id);
        let mut push =
            |option, low, high, hi: &dyn Fn(usize) -> bool, lo: &dyn Fn(usize) -> bool| {
                effects.extend(contrast(&stats, hi, lo).map(|(effect, se)| {
                    Effect::new((option, low, high), c.id, (effect, se), stats.len())
                }));
            };
        for level in 1..3 {
            push(
                SCREENED_M.0.to_string(),
                SCREENED_M.1[0],
                SCREENED_M.1[level],
                &|r| design.level(r) == level,
                &|r| design.level(r) == 0,
            );
        }
        for (f, &(option, low, high)) in SCREENED.iter().enumerate() {
            push(
                option.to_string(),
                low,
                high,
                &|r| design.high(r, f),
                &|r| !design.high(r, f),
            );
        }
    }
    effects
}

/// The calibration claims of `claims`, the ones a design's effects are on.
pub(super) fn calibration(claims: &ClaimSet) -> impl Iterator<Item = &Claim> {
    claims
        .claims
        .iter()
        .filter(|c| Held::of(c) == Held::Calibration)
}

/// Each run's statistic for `claim` and its standard error, by run index; a run with
/// none is left out.
pub(super) fn run_statistics(runs: &[Scored], claim: u32) -> Vec<(usize, f64, f64)> {
    runs.iter()
        .enumerate()
        .filter_map(|(r, s)| s.of(claim).and_then(statistic).map(|(v, se)| (r, v, se)))
        .collect()
}

/// The mean statistic of the runs `hi` picks less that of the runs `lo` picks, with its
/// standard error √(Σse²/n_hi² + Σse²/n_lo²); `None` when either picks no run.
pub(super) fn contrast(
    stats: &[(usize, f64, f64)],
    hi: &dyn Fn(usize) -> bool,
    lo: &dyn Fn(usize) -> bool,
) -> Option<(f64, f64)> {
    let mean_of = |at: &dyn Fn(usize) -> bool| {
        let chosen: Vec<&(usize, f64, f64)> = stats.iter().filter(|(r, _, _)| at(*r)).collect();
        let n = chosen.len() as f64;
        (n > 0.0).then(|| {
            let mean = chosen.iter().map(|(_, v, _)| v).sum::<f64>() / n;
            let var = chosen.iter().map(|(_, _, se)| se * se).sum::<f64>() / (n * n);
            (mean, var)
        })
    };
    let ((mh, vh), (ml, vl)) = (mean_of(hi)?, mean_of(lo)?);
    Some((mh - ml, (vh + vl).sqrt()))
}

impl Effect {
    /// The effect of `option` from `low` to `high` on `claim`, with its 95% interval,
    /// over `runs` runs.
    pub(super) fn new(
        (option, low, high): (String, &'static str, &'static str),
        claim: u32,
        (effect, se): (f64, f64),
        runs: usize,
    ) -> Effect {
        let z = z(0.95);
        Effect {
            option,
            low,
            high,
            claim,
            effect,
            ci_low: effect - z * se,
            ci_high: effect + z * se,
            runs,
        }
    }
}

/// The calibration claims whose main effects leave out some run: it has no statistic
/// for them (every trial of one of its points censored, say).
pub fn without_effects(runs: &[Scored], claims: &ClaimSet) -> Vec<u32> {
    claims
        .claims
        .iter()
        .filter(|c| Held::of(c) == Held::Calibration)
        .filter(|c| {
            runs.iter()
                .any(|s| s.of(c.id).and_then(statistic).is_none())
        })
        .map(|c| c.id)
        .collect()
}

/// The header of `readings.csv`: the stage and reading, every option in [`CHOICES`]
/// order, then the claim and how it came out.
pub fn reading_columns() -> Vec<&'static str> {
    let mut h = vec!["stage", "reading"];
    h.extend(CHOICES.iter().map(|c| c.option));
    h.extend([
        "claim",
        "set",
        "checks",
        "statistic",
        "ci_low",
        "ci_high",
        "verdict",
        "family_verdict",
        "thesis_verdict",
        "p_thesis",
        "p_thesis_low",
        "p_thesis_high",
        "ceiling_at_thesis",
        "ceiling_here",
    ]);
    h
}

/// The rows of `readings.csv` as text fields in [`reading_columns`] order.
pub fn reading_records(stage: &'static str, scored: &[Scored]) -> Vec<Vec<String>> {
    let z = z(0.95);
    let mut rows = Vec::new();
    for s in scored {
        for (held, a) in &s.assessments {
            let mut r = vec![stage.to_string(), s.reading.name.clone()];
            r.extend(
                CHOICES
                    .iter()
                    .map(|c| s.reading.value(c.option).to_string()),
            );
            let st = statistic(a);
            let num = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.4}"));
            r.extend([
                a.claim.to_string(),
                held.to_string(),
                a.with_data().to_string(),
                num(st.map(|(v, _)| v)),
                num(st.map(|(v, se)| v - z * se)),
                num(st.map(|(v, se)| v + z * se)),
                a.verdict.to_string(),
                a.family.to_string(),
                a.thesis.to_string(),
            ]);
            let odds = s.odds_of(*held);
            let of = |o: Option<&crate::analysis::claims::power::Outcomes>| {
                o.and_then(|o| o.of(a.claim)).copied()
            };
            let power = of(odds.and_then(|o| o.power.as_ref()));
            r.extend([
                num(power.map(|p| p.thesis)),
                num(power.map(|p| p.thesis_interval().low)),
                num(power.map(|p| p.thesis_interval().high)),
                num(of(odds.and_then(|o| o.ceiling_thesis.as_ref())).map(|p| p.thesis)),
                num(of(odds.and_then(|o| o.ceiling_here.as_ref())).map(|p| p.thesis)),
            ]);
            rows.push(r);
        }
    }
    rows
}

/// How one claim fares across the confirmed readings.
#[derive(Clone, Debug, PartialEq)]
pub struct Robustness {
    pub claim: u32,
    pub held: Held,
    /// The readings under which it is reproduced (family-wise).
    pub holds_under: Vec<String>,
    pub of: usize,
    /// Options whose value alone tells the readings it holds under from the others.
    pub decided_by: Vec<String>,
}

/// For each claim, under which confirmed readings it holds, and which options (if any)
/// separate those readings exactly from the rest.
pub fn robustness(confirmed: &[Scored], claims: &ClaimSet) -> Vec<Robustness> {
    claims
        .claims
        .iter()
        .map(|c| {
            let holds: Vec<bool> = confirmed
                .iter()
                .map(|s| s.of(c.id).is_some_and(|a| a.family == Verdict::Reproduced))
                .collect();
            let mut decided_by = Vec::new();
            if holds.iter().any(|&h| h) && holds.iter().any(|&h| !h) {
                for choice in &CHOICES {
                    let value = |i: usize| confirmed[i].reading.value(choice.option);
                    let yes: Vec<&str> =
                        (0..holds.len()).filter(|&i| holds[i]).map(value).collect();
                    let no: Vec<&str> =
                        (0..holds.len()).filter(|&i| !holds[i]).map(value).collect();
                    if yes.iter().all(|v| *v == yes[0]) && !no.contains(&yes[0]) {
                        decided_by.push(format!("{}={}", choice.option, yes[0]));
                    }
                }
            }
            Robustness {
                claim: c.id,
                held: Held::of(c),
                holds_under: confirmed
                    .iter()
                    .zip(&holds)
                    .filter(|(_, &h)| h)
                    .map(|(s, _)| s.reading.name.clone())
                    .collect(),
                of: confirmed.len(),
                decided_by,
            }
        })
        .collect()
}

/// The held-out claims that compare a point some calibration claim compares too, in the
/// first confirmed reading's checks (every confirmed reading has the same points).
pub fn revisited(confirmed: &[Scored]) -> Vec<u32> {
    let Some(s) = confirmed.first() else {
        return Vec::new();
    };
    let points = |a: &Assessment| -> Vec<crate::experiments::PointId> {
        a.checks
            .iter()
            .flat_map(|c| match &c.compared {
                Compared::Difference { treatment, .. } => vec![treatment.id()],
                Compared::Growth { to, from } => vec![to.0.id(), from.0.id()],
            })
            .collect()
    };
    let calibration: std::collections::HashSet<_> = s
        .assessments
        .iter()
        .filter(|(h, _)| *h == Held::Calibration)
        .flat_map(|(_, a)| points(a))
        .collect();
    s.assessments
        .iter()
        .filter(|(h, a)| {
            *h == Held::Validation && points(a).iter().any(|p| calibration.contains(p))
        })
        .map(|(_, a)| a.claim)
        .collect()
}

/// "12 of 13 reproduced, 1 not, 0 inconclusive".
pub fn tally_text(t: Tally) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "{} of {} reproduced, {} not reproduced, {} inconclusive",
        t.reproduced,
        t.total(),
        t.not_reproduced,
        t.inconclusive
    );
    if t.no_data > 0 {
        let _ = write!(s, ", {} without data", t.no_data);
    }
    s
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::analysis::claims::Check;

    pub(crate) fn check(judged: Expect, estimate: f64, se: f64, delta: f64) -> Check {
        Check {
            label: String::new(),
            metric: crate::experiments::Metric::MissionTime,
            expect: judged.to_string(),
            judged,
            estimate: Some(estimate),
            interval: None,
            p_value: None,
            rank_p: None,
            se: Some(se),
            df: Some(10.0),
            delta,
            confidence: 0.9,
            n: (10, 10),
            verdict: Verdict::Inconclusive,
            thesis: Verdict::NotReproduced,
            at_half_delta: Verdict::Inconclusive,
            at_double_delta: Verdict::Inconclusive,
            holm: None,
            compared: crate::analysis::claims::Compared::Difference {
                treatment: Point::unset(),
                baseline: Point::unset(),
            },
        }
    }

    /// A literal reading's run whose one check on calibration claim `claim` has the
    /// estimate `s` (se 0.5, δ 1).
    pub(crate) fn scored(claim: u32, s: f64) -> Scored {
        let a = assessment(
            claim,
            Verdict::Reproduced,
            vec![check(Expect::Rise, s, 0.5, 1.0)],
        );
        Scored {
            reading: Reading::literal(),
            assessments: vec![(Held::Calibration, a)],
            censored: 0,
            odds: Vec::new(),
        }
    }

    pub(crate) fn assessment(claim: u32, family: Verdict, checks: Vec<Check>) -> Assessment {
        Assessment {
            claim,
            confidence: 0.9,
            verdict: family,
            family,
            thesis: family,
            checks,
        }
    }

    #[test]
    fn the_statistic_points_towards_the_claim_in_units_of_delta() {
        let a = assessment(
            1,
            Verdict::Reproduced,
            vec![
                check(Expect::Rise, 4.0, 1.0, 2.0),
                check(Expect::Fall, -2.0, 1.0, 2.0),
                check(Expect::NoChange, -6.0, 2.0, 2.0),
                check(Expect::AtLeast(1.0), 3.0, 0.0, 2.0),
            ],
        );
        let (s, se) = statistic(&a).unwrap();
        // (2 + 1 - 3 + 1) / 4 and √(0.25 + 0.25 + 1 + 0) / 4
        assert!((s - 0.25).abs() < 1e-12, "{s}");
        assert!((se - 1.5f64.sqrt() / 4.0).abs() < 1e-12, "{se}");
        assert_eq!(statistic(&assessment(2, Verdict::NoData, vec![])), None);
    }

    /// Planted effects come back exactly whatever the design's aliasing: +2 for one
    /// two-level option between its levels, +4 and −1 for M at 300 and at 100 against
    /// 150, and 0 for every other option.
    #[test]
    fn main_effects_recover_planted_effects() {
        let design = Design::mixed(SCREENED.len()).unwrap();
        let claims = ClaimSet::thesis();
        let target = claims
            .claims
            .iter()
            .find(|c| Held::of(c) == Held::Calibration)
            .unwrap()
            .id;
        let planted = 5;
        assert_eq!(SCREENED[planted].0, "rgc_goal");
        let runs: Vec<Scored> = (0..design.runs())
            .map(|r| {
                let m = [0.0, -1.0, 4.0][design.level(r)];
                let s = 1.0 + m + if design.high(r, planted) { 2.0 } else { 0.0 };
                scored(target, s)
            })
            .collect();
        let effects = main_effects(&design, &runs, &claims);
        assert_eq!(effects.len(), SCREENED.len() + 2);
        let z = 1.959963984540054;
        for e in &effects {
            let (want, se) = match (e.option.as_str(), e.high) {
                ("chunk_limit", "100") => {
                    (-1.0, (8.0 * 0.25 / 64.0 + 16.0 * 0.25 / 256.0f64).sqrt())
                }
                ("chunk_limit", "300") => {
                    (4.0, (8.0 * 0.25 / 64.0 + 16.0 * 0.25 / 256.0f64).sqrt())
                }
                (o, _) => (
                    if o == "rgc_goal" { 2.0 } else { 0.0 },
                    (0.25f64 * 32.0).sqrt() * 2.0 / 32.0,
                ),
            };
            assert!(
                (e.effect - want).abs() < 1e-12,
                "{} {}: {}",
                e.option,
                e.high,
                e.effect
            );
            assert!((e.ci_high - e.effect - z * se).abs() < 1e-9, "{}", e.option);
        }
        assert!(without_effects(&runs, &claims).iter().all(|&c| c != target));
        // A run without data is left out: the effects are over the other 31 runs, and
        // the planted one still comes back (no other factor moves the statistic).
        let mut short: Vec<Scored> = runs
            .iter()
            .enumerate()
            .map(|(r, s)| {
                let mut s = s.clone();
                let v = if design.high(r, planted) { 3.0 } else { 1.0 };
                s.assessments[0].1.checks = vec![check(Expect::Rise, v, 0.5, 1.0)];
                s
            })
            .collect();
        short[3].assessments[0].1.checks.clear();
        let effects = main_effects(&design, &short, &claims);
        assert_eq!(effects.len(), SCREENED.len() + 2);
        assert!(effects.iter().all(|e| e.runs == 31));
        let rgc = effects.iter().find(|e| e.option == "rgc_goal").unwrap();
        assert!((rgc.effect - 2.0).abs() < 1e-12);
        assert!(without_effects(&short, &claims).contains(&target));
    }

    #[test]
    fn ranking_prefers_more_reproduced_then_fewer_failures() {
        let s = |name: &str, verdicts: &[Verdict]| Scored {
            reading: Reading::new(name, &[]),
            assessments: verdicts
                .iter()
                .enumerate()
                .map(|(i, &v)| (Held::Calibration, assessment(i as u32, v, vec![])))
                .collect(),
            censored: 0,
            odds: Vec::new(),
        };
        use Verdict::*;
        let scored = [
            s("a", &[Reproduced, NotReproduced, NotReproduced]),
            s("b", &[Reproduced, Reproduced, NotReproduced]),
            s("c", &[Reproduced, Inconclusive, NotReproduced]),
        ];
        assert_eq!(ranked(&scored), vec![1, 2, 0]);
        assert_eq!(
            tally_text(scored[2].tally(Held::Calibration)),
            "1 of 3 reproduced, 1 not reproduced, 1 inconclusive"
        );
    }

    #[test]
    fn robustness_names_the_option_that_separates() {
        let claims = ClaimSet::thesis();
        let id = claims.claims[0].id;
        let s = |name: &str, set: &[(&'static str, &'static str)], v: Verdict| Scored {
            reading: Reading::new(name, set),
            assessments: vec![(Held::Calibration, assessment(id, v, vec![]))],
            censored: 0,
            odds: Vec::new(),
        };
        let confirmed = [
            s("literal", &[], Verdict::NotReproduced),
            s(
                "x",
                &[("rgc_goal", "newest"), ("blocked", "cease")],
                Verdict::Reproduced,
            ),
            s("y", &[("rgc_goal", "newest")], Verdict::Reproduced),
        ];
        let r = robustness(&confirmed, &claims);
        assert_eq!(r[0].holds_under, vec!["x", "y"]);
        assert_eq!(r[0].decided_by, vec!["rgc_goal=newest"]);
        assert!(r[1].holds_under.is_empty() && r[1].decided_by.is_empty());
    }
}
