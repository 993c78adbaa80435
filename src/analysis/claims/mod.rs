//! The thesis's claims (§4.2–§4.4) as tests on the trials, each with a stated rule for its verdict.
//!
//! The claims are data ([`file`], `experiments/claims.json`); this module tests them on
//! the raw trials, not on rounded tables, each at its own confidence level (99% for
//! Experiment 1, 90% for the effects of k, as the thesis). Every check is judged by two
//! rules ([`Rule`]).
//!
//! **The thesis's rule**, as Kirke read his figures (§4.1: a t-test at the figure's
//! confidence): a claimed change is *reproduced* when the difference is significant on the
//! claimed side; a claimed **absence of change** (or of rise) when the difference is not
//! significant (or not a significant rise); a **rise of at least v** when the rise is
//! significant and its estimate is at least v; anything else is *not reproduced*. There
//! is no "inconclusive": at the thesis's 10 trials an effect may simply not show.
//!
//! **The strict rule** asks the interval to settle the question against δ, the smallest
//! effect of interest:
//!
//! - a claimed **rise** (or fall) is *reproduced* when the interval excludes 0 on the
//!   claimed side; *not reproduced* when it excludes 0 on the other side, or lies within
//!   ±δ (any effect is smaller than the smallest that matters); otherwise *inconclusive*;
//! - a claimed **absence of change** is *reproduced* when the interval lies within ±δ, as
//!   an equivalence test (a significant but negligible change is no change); *not
//!   reproduced* when the interval lies wholly beyond δ or −δ; otherwise *inconclusive*
//!   (the interval is too wide to tell);
//! - a claimed **absence of rise** is *reproduced* when the interval's top is at most δ,
//!   *not reproduced* when its bottom is above δ, otherwise *inconclusive*;
//! - a claimed **rise of at least v** is *reproduced* when the interval's bottom is at
//!   least v, *not reproduced* when its top is below v, otherwise *inconclusive*.
//!
//! Under both, a claimed **growth** from one point to another is a rise of the contrast
//! (T₂ − B₂) − (T₁ − B₁), and a **rise only at** some points is a rise there and no rise
//! at the others.
//!
//! A claim made at several points (every goal count, every team) is reproduced when it
//! holds at all of them, not reproduced when it fails at any, and inconclusive otherwise;
//! a claim any of whose checks lacks trials has no verdict. Beside it, [`family`] gives the
//! strict rule's family-wise verdict, where a failure counts only if it survives Holm's
//! correction for the claim's number of checks. δ, the smallest effect of interest, is by
//! default a third of the smallest effect the thesis itself reports: 1 route per robot for
//! map contribution (it reports rises "by at least 3"), 10,000 steps for mission time
//! (rises "of at least 35,000"), and 2 percentage points for Figure 1.2's percentage.
//! Every check also carries its strict verdicts at δ/2 and 2δ, to show how much hangs on
//! that choice. [`power`] says how often each verdict comes out at the thesis's own sample
//! size, and in a world exactly as the claims say.

use crate::experiments::tables::Samples;
use crate::experiments::{Baseline, Metric, Param, Plan, Point};
use crate::model::policy::{Credit, PolicyKind, K};
use crate::stats::{self, Interval, TTest};

pub mod alarm;
pub mod directed;
pub mod family;
pub mod file;
mod point;
pub mod power;
pub mod rtc;
mod validator;

pub use file::{Claim, ClaimSet, ClaimsError, Expectation, LeftOut, PointSpec, Shape, Test};

/// How a claim came out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, strum::Display)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    #[strum(to_string = "reproduced")]
    Reproduced,
    #[strum(to_string = "not reproduced")]
    NotReproduced,
    #[strum(to_string = "inconclusive")]
    Inconclusive,
    /// The trials the claim needs are not all in this run.
    #[strum(to_string = "no data")]
    NoData,
}

impl Verdict {
    /// The verdict of a claim made at several points, from theirs.
    pub fn all(verdicts: impl IntoIterator<Item = Verdict>) -> Verdict {
        let v: Vec<Verdict> = verdicts.into_iter().collect();
        if v.is_empty() || v.contains(&Verdict::NoData) {
            Verdict::NoData
        } else if v.contains(&Verdict::NotReproduced) {
            Verdict::NotReproduced
        } else if v.iter().all(|&x| x == Verdict::Reproduced) {
            Verdict::Reproduced
        } else {
            Verdict::Inconclusive
        }
    }
}

/// What a check expects of an estimate.
#[derive(Clone, Copy, Debug, PartialEq, strum::Display)]
pub enum Expect {
    #[strum(to_string = "rise")]
    Rise,
    #[strum(to_string = "fall")]
    Fall,
    #[strum(to_string = "no change")]
    NoChange,
    #[strum(to_string = "no rise")]
    NoRise,
    #[strum(to_string = "rise of at least {0}")]
    AtLeast(f64),
}

/// The two rules a check is judged by (see the module's documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, strum::Display)]
#[serde(rename_all = "snake_case")]
pub enum Rule {
    /// Significance at the figure's confidence, as Kirke read his figures.
    #[strum(to_string = "the thesis's rule")]
    Thesis,
    /// The interval against ±δ.
    #[strum(to_string = "the strict rule")]
    Strict,
}

/// The verdict of one estimate and its interval by the strict rule (the module's
/// documentation).
pub fn judge(expect: Expect, interval: Option<Interval>, delta: f64) -> Verdict {
    let Some(Interval { low, high }) = interval else {
        return Verdict::NoData;
    };
    let small = low >= -delta && high <= delta;
    match expect {
        Expect::Rise if low > 0.0 => Verdict::Reproduced,
        Expect::Rise if high < 0.0 || small => Verdict::NotReproduced,
        Expect::Fall if high < 0.0 => Verdict::Reproduced,
        Expect::Fall if low > 0.0 || small => Verdict::NotReproduced,
        Expect::NoChange if small => Verdict::Reproduced,
        Expect::NoChange if low > delta || high < -delta => Verdict::NotReproduced,
        Expect::NoRise if high <= delta => Verdict::Reproduced,
        Expect::NoRise if low > delta => Verdict::NotReproduced,
        Expect::AtLeast(v) if low >= v => Verdict::Reproduced,
        Expect::AtLeast(v) if high < v => Verdict::NotReproduced,
        _ => Verdict::Inconclusive,
    }
}

/// The verdict of one estimate and its interval by the thesis's rule: significance at
/// the interval's confidence, and for "at least v" an estimate of at least v.
pub fn judge_thesis(expect: Expect, estimate: Option<f64>, interval: Option<Interval>) -> Verdict {
    let (Some(e), Some(Interval { low, high })) = (estimate, interval) else {
        return Verdict::NoData;
    };
    let held = match expect {
        Expect::Rise => low > 0.0,
        Expect::Fall => high < 0.0,
        Expect::NoChange => low <= 0.0 && high >= 0.0,
        Expect::NoRise => low <= 0.0,
        Expect::AtLeast(v) => low > 0.0 && e >= v,
    };
    if held {
        Verdict::Reproduced
    } else {
        Verdict::NotReproduced
    }
}

/// The default smallest effect of interest for a metric (see the module documentation).
pub fn delta(metric: Metric) -> f64 {
    match metric {
        Metric::MissionTime => 10_000.0,
        Metric::MapContributionPercent => 2.0,
        _ => 1.0,
    }
}

/// The configurations a check compares.
#[derive(Clone, Debug, PartialEq)]
pub enum Compared {
    /// Treatment − baseline.
    Difference { treatment: Point, baseline: Point },
    /// (to − its baseline) − (from − its baseline): does the effect grow?
    Growth {
        to: (Point, Point),
        /// Boxed, so a growth takes little more room than a difference.
        from: Box<(Point, Point)>,
    },
}

/// One estimate behind a claim.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// Where: "k=0.5", "goals=16, k=0.5", "robots=6, k=0.5 − k=2", ...
    pub label: String,
    pub metric: Metric,
    /// What the claim expects here, as the report says it ("grows" for a growth).
    pub expect: String,
    /// The rule the estimate is judged by.
    pub judged: Expect,
    pub estimate: Option<f64>,
    pub interval: Option<Interval>,
    pub p_value: Option<f64>,
    /// The two-sided p-value of the rank-sum test of the same two samples (none for a
    /// growth's contrast): a heavy tail shows where it and the t-test disagree.
    pub rank_p: Option<f64>,
    /// The estimate's standard error and degrees of freedom.
    pub se: Option<f64>,
    pub df: Option<f64>,
    pub delta: f64,
    pub confidence: f64,
    /// Trials of the treatment and of the baseline (or of each side of a contrast).
    pub n: (usize, usize),
    /// By the strict rule.
    pub verdict: Verdict,
    /// By the thesis's rule.
    pub thesis: Verdict,
    /// By the strict rule with δ halved, and doubled.
    pub at_half_delta: Verdict,
    pub at_double_delta: Verdict,
    /// The Holm-adjusted p-value of this check's failure, among its claim's checks.
    pub holm: Option<f64>,
    pub compared: Compared,
}

/// A claim's verdict and the checks it rests on.
#[derive(Clone, Debug, PartialEq)]
pub struct Assessment {
    pub claim: u32,
    pub confidence: f64,
    /// Per point, by the strict rule: the claim fails if any check fails.
    pub verdict: Verdict,
    /// Family-wise, by the strict rule: a failure counts only if it survives Holm's
    /// correction.
    pub family: Verdict,
    /// Per point, by the thesis's rule.
    pub thesis: Verdict,
    pub checks: Vec<Check>,
}

impl Assessment {
    /// How many of its checks have the trials they need.
    pub fn with_data(&self) -> usize {
        self.checks
            .iter()
            .filter(|c| c.verdict != Verdict::NoData)
            .count()
    }
}

/// The trials claims are tested on, and the configuration they vary: a base point (the
/// thesis's 15 robots, 56 goals, default testbed and chunk limit), with a policy and
/// credit option under test.
pub struct Context<'a> {
    samples: &'a Samples<'a>,
    base: Point,
    /// The policy and credit option the claims about k are tested under.
    policy: PolicyKind,
    credit: Option<Credit>,
    test: TTest,
    /// The reading of the model the trials ran under, set on every point looked up.
    reading: Option<Baseline>,
}

/// The thesis's confidence level for the effects of k (§4.1).
pub(crate) const K_CONFIDENCE: f64 = 0.90;

pub(crate) fn kf(k: f64) -> K {
    K::Finite(k)
}

impl<'a> Context<'a> {
    /// A context over `samples` around `base`, testing claims under the thesis's own
    /// rule (local, own credit).
    pub fn new(samples: &'a Samples<'a>, base: Point, test: TTest) -> Context<'a> {
        Context {
            samples,
            base,
            policy: PolicyKind::Local,
            credit: Some(Credit::Own),
            test,
            reading: None,
        }
    }

    /// The same context, looking up every point under a reading of the model (its
    /// values set before the claim's own, so a claim about M still sets M).
    pub fn reading(mut self, values: Baseline) -> Context<'a> {
        // The credit option is the context's own for every finite k it looks up.
        if let Some(credit) = values.credit {
            self.credit = credit;
        }
        self.reading = Some(values);
        self
    }

    /// The same context, with the claims about k tested under another policy.
    pub fn under(mut self, policy: PolicyKind, credit: Option<Credit>) -> Context<'a> {
        self.policy = policy;
        self.credit = credit;
        self
    }

    /// The trials the claims are tested on.
    pub fn samples(&self) -> &Samples<'a> {
        self.samples
    }

    /// The base point with some parameters changed, under the context's policy: `k`
    /// `None` is no sharing.
    pub fn point(&self, robots: usize, goals: usize, k: Option<K>) -> Point {
        let mut values = Point::unset();
        (values.robots, values.goals, values.sharing, values.k) = (robots, goals, k.is_some(), k);
        let given = [Param::Robots, Param::Goals, Param::Sharing];
        let spec = PointSpec::of(values, given.into_iter().chain(k.map(|_| Param::K)));
        self.at(&spec)
    }

    /// The base point with the values `spec` sets, under the context's policy.
    pub fn at(&self, spec: &PointSpec) -> Point {
        match &self.reading {
            None => spec.apply(&self.base, self.policy, self.credit),
            Some(values) => {
                let mut base = self.base.clone();
                values.set(&mut base);
                spec.apply(&base, self.policy, self.credit)
            }
        }
    }

    fn values(&self, p: &Point, metric: Metric) -> Vec<f64> {
        self.samples.values(p, metric).0
    }

    /// A two-sample check of `treatment` against `baseline`.
    #[allow(clippy::too_many_arguments)]
    fn compare(
        &self,
        label: String,
        treatment: &Point,
        baseline: &Point,
        metric: Metric,
        expect: Expect,
        confidence: f64,
        delta: f64,
    ) -> Check {
        let t = self.values(treatment, metric);
        let b = self.values(baseline, metric);
        let c = stats::compare(&b, &t, confidence, self.test);
        Check {
            label,
            metric,
            expect: expect.to_string(),
            judged: expect,
            estimate: c.difference,
            interval: c.interval,
            p_value: c.p_value,
            rank_p: stats::rank_sum_p(&b, &t),
            se: c.se,
            df: c.df,
            delta,
            confidence,
            n: (t.len(), b.len()),
            verdict: judge(expect, c.interval, delta),
            thesis: judge_thesis(expect, c.difference, c.interval),
            at_half_delta: judge(expect, c.interval, delta / 2.0),
            at_double_delta: judge(expect, c.interval, delta * 2.0),
            holm: None,
            compared: Compared::Difference {
                treatment: treatment.clone(),
                baseline: baseline.clone(),
            },
        }
    }

    /// The increase over k = ∞ at (robots, goals, k), at the thesis's 90%.
    pub fn increase(
        &self,
        robots: usize,
        goals: usize,
        k: f64,
        metric: Metric,
        expect: Expect,
    ) -> Check {
        let label = format!("robots={robots}, goals={goals}, k={k}");
        let t = self.point(robots, goals, Some(kf(k)));
        let b = self.point(robots, goals, Some(K::Infinite));
        self.compare(label, &t, &b, metric, expect, K_CONFIDENCE, delta(metric))
    }

    /// Whether the effect at `to` differs from the effect at `from`, each against its
    /// own baseline: a contrast of four samples, (T_to − B_to) − (T_from − B_from).
    #[allow(clippy::too_many_arguments)]
    fn growth(
        &self,
        label: String,
        to: (Point, Point),
        from: (Point, Point),
        metric: Metric,
        expect: Expect,
        shown: &str,
        confidence: f64,
        delta: f64,
    ) -> Check {
        let tm = self.values(&to.0, metric);
        let bm = self.values(&to.1, metric);
        let tl = self.values(&from.0, metric);
        let bl = self.values(&from.1, metric);
        let c = stats::contrast(
            &[(1.0, &tm), (-1.0, &bm), (-1.0, &tl), (1.0, &bl)],
            confidence,
        );
        Check {
            label,
            metric,
            expect: shown.to_string(),
            judged: expect,
            estimate: c.estimate,
            interval: c.interval,
            p_value: c.p_value,
            rank_p: None,
            se: c.se,
            df: c.df,
            delta,
            confidence,
            n: (tm.len().min(bm.len()), tl.len().min(bl.len())),
            verdict: judge(expect, c.interval, delta),
            thesis: judge_thesis(expect, c.estimate, c.interval),
            at_half_delta: judge(expect, c.interval, delta / 2.0),
            at_double_delta: judge(expect, c.interval, delta * 2.0),
            holm: None,
            compared: Compared::Growth {
                to,
                from: Box::new(from),
            },
        }
    }

    /// The checks of one test of a claim made at `confidence`.
    pub fn evaluate(&self, test: &Test, confidence: f64) -> Vec<Check> {
        let (metric, delta) = (test.metric, test.delta);
        let mut checks = Vec::new();
        match &test.shape {
            Shape::Points { at, against, named } => {
                for p in at {
                    let expect = match &test.expect {
                        Expectation::Rise | Expectation::Grows => Expect::Rise,
                        Expectation::Fall => Expect::Fall,
                        Expectation::NoChange => Expect::NoChange,
                        Expectation::NoRise => Expect::NoRise,
                        Expectation::AtLeast(v) => Expect::AtLeast(*v),
                        Expectation::RiseOnlyAt(only) if only.iter().any(|o| o.within(p)) => {
                            Expect::Rise
                        }
                        Expectation::RiseOnlyAt(_) => Expect::NoRise,
                    };
                    for b in against {
                        let label = if *named {
                            format!("{} − {}", p.label(), b.label())
                        } else {
                            p.label()
                        };
                        let (t, base) = (self.at(p), self.at(&p.merged(b)));
                        checks.push(
                            self.compare(label, &t, &base, metric, expect, confidence, delta),
                        );
                    }
                }
            }
            Shape::Steps { steps, against } => {
                let (expect, shown) = match test.expect {
                    Expectation::NoChange => (Expect::NoChange, "no change"),
                    Expectation::NoRise => (Expect::NoRise, "no growth"),
                    _ => (Expect::Rise, "grows"),
                };
                for (from, to) in steps {
                    let shared = to.differing(&to.differing(from)).label();
                    let label = format!(
                        "{} → {}{}",
                        from.differing(to).label(),
                        to.differing(from).label(),
                        if shared.is_empty() {
                            String::new()
                        } else {
                            format!(" ({shared})")
                        }
                    );
                    let pair = |p: &PointSpec| (self.at(p), self.at(&p.merged(against)));
                    checks.push(self.growth(
                        label,
                        pair(to),
                        pair(from),
                        metric,
                        expect,
                        shown,
                        confidence,
                        delta,
                    ));
                }
            }
        }
        checks
    }

    /// A claim's checks and verdicts, per point and family-wise.
    pub fn assess(&self, claim: &Claim) -> Assessment {
        let mut checks: Vec<Check> = claim
            .tests
            .iter()
            .flat_map(|t| self.evaluate(t, claim.confidence))
            .collect();
        let family = family::holm(&mut checks, claim.confidence);
        Assessment {
            claim: claim.id,
            confidence: claim.confidence,
            verdict: Verdict::all(checks.iter().map(|c| c.verdict)),
            family,
            thesis: Verdict::all(checks.iter().map(|c| c.thesis)),
            checks,
        }
    }
}

/// The claims about k alone (Experiment 2), which a policy comparison can test.
pub fn k_claims(set: &ClaimSet) -> impl Iterator<Item = &Claim> {
    set.claims.iter().filter(|c| c.experiment == 2)
}

/// The thesis's base point in a plan: 15 robots, 56 goals, plain sharing (k = ∞) under
/// the local rule, if the plan has it.
pub fn base_point(plan: &Plan) -> Option<Point> {
    plan.points
        .iter()
        .find(|p| {
            p.robots == 15
                && p.goals == 56
                && p.sharing
                && p.k == Some(K::Infinite)
                && p.policy == PolicyKind::Local
        })
        .cloned()
}

/// Every claim of `set`, assessed.
pub fn assess_all(cx: &Context<'_>, set: &ClaimSet) -> Vec<Assessment> {
    set.claims.iter().map(|c| cx.assess(c)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::trials::TrialRecord;
    use crate::experiments::{Experiment, Overrides};

    #[test]
    fn judging_rules() {
        let iv = |low, high| Some(Interval { low, high });
        use Verdict::*;
        assert_eq!(judge(Expect::Rise, iv(0.5, 2.0), 1.0), Reproduced);
        assert_eq!(judge(Expect::Rise, iv(-2.0, -0.5), 1.0), NotReproduced);
        assert_eq!(
            judge(Expect::Rise, iv(-0.5, 0.8), 1.0),
            NotReproduced,
            "too small to matter"
        );
        assert_eq!(judge(Expect::Rise, iv(-0.5, 3.0), 1.0), Inconclusive);
        assert_eq!(
            judge(Expect::Rise, iv(0.1, 0.5), 1.0),
            Reproduced,
            "small but a rise"
        );
        assert_eq!(judge(Expect::Fall, iv(-3.0, -1.0), 1.0), Reproduced);
        assert_eq!(judge(Expect::Fall, iv(1.0, 3.0), 1.0), NotReproduced);
        assert_eq!(judge(Expect::NoChange, iv(-0.5, 0.5), 1.0), Reproduced);
        assert_eq!(
            judge(Expect::NoChange, iv(0.1, 0.5), 1.0),
            Reproduced,
            "significant but negligible"
        );
        assert_eq!(
            judge(Expect::NoChange, iv(1.5, 3.0), 1.0),
            NotReproduced,
            "a change that matters"
        );
        assert_eq!(
            judge(Expect::NoChange, iv(0.5, 3.0), 1.0),
            Inconclusive,
            "significant, but maybe negligible"
        );
        assert_eq!(
            judge(Expect::NoChange, iv(-3.0, 3.0), 1.0),
            Inconclusive,
            "too wide"
        );
        assert_eq!(judge(Expect::NoRise, iv(-3.0, 0.9), 1.0), Reproduced);
        assert_eq!(
            judge(Expect::NoRise, iv(-3.0, -1.0), 1.0),
            Reproduced,
            "a fall is no rise"
        );
        assert_eq!(judge(Expect::NoRise, iv(1.2, 3.0), 1.0), NotReproduced);
        assert_eq!(
            judge(Expect::NoRise, iv(0.2, 3.0), 1.0),
            Inconclusive,
            "a rise, but maybe negligible"
        );
        assert_eq!(judge(Expect::NoRise, iv(-1.0, 3.0), 1.0), Inconclusive);
        assert_eq!(judge(Expect::AtLeast(5.0), iv(5.0, 9.0), 1.0), Reproduced);
        assert_eq!(
            judge(Expect::AtLeast(5.0), iv(1.0, 4.9), 1.0),
            NotReproduced
        );
        assert_eq!(judge(Expect::AtLeast(5.0), iv(4.0, 6.0), 1.0), Inconclusive);
        assert_eq!(judge(Expect::Rise, None, 1.0), NoData);
    }

    #[test]
    fn the_thesis_rule_is_significance() {
        let iv = |low, high| Some(Interval { low, high });
        let t = |expect, e: f64, low, high| judge_thesis(expect, Some(e), iv(low, high));
        use Verdict::*;
        assert_eq!(t(Expect::Rise, 1.0, 0.1, 2.0), Reproduced);
        assert_eq!(
            t(Expect::Rise, 1.0, -0.1, 2.0),
            NotReproduced,
            "not significant"
        );
        assert_eq!(t(Expect::Fall, -1.0, -2.0, -0.1), Reproduced);
        assert_eq!(t(Expect::Fall, 1.0, 0.1, 2.0), NotReproduced);
        assert_eq!(
            t(Expect::NoChange, 1.0, -3.0, 5.0),
            Reproduced,
            "however wide"
        );
        assert_eq!(
            t(Expect::NoChange, 0.3, 0.1, 0.5),
            NotReproduced,
            "however small"
        );
        assert_eq!(t(Expect::NoRise, -1.0, -2.0, -0.1), Reproduced, "a fall");
        assert_eq!(t(Expect::NoRise, 1.0, 0.1, 2.0), NotReproduced);
        assert_eq!(t(Expect::AtLeast(3.0), 3.5, 0.5, 6.5), Reproduced);
        assert_eq!(
            t(Expect::AtLeast(3.0), 2.5, 0.5, 4.5),
            NotReproduced,
            "too small"
        );
        assert_eq!(
            t(Expect::AtLeast(3.0), 3.5, -0.5, 7.5),
            NotReproduced,
            "not significant"
        );
        assert_eq!(judge_thesis(Expect::Rise, None, None), NoData);
        for expect in [Expect::Rise, Expect::NoChange, Expect::AtLeast(1.0)] {
            assert_ne!(t(expect, 0.5, 0.1, 0.9), Inconclusive);
        }
    }

    #[test]
    fn verdicts_combine() {
        use Verdict::*;
        assert_eq!(Verdict::all([Reproduced, Reproduced]), Reproduced);
        assert_eq!(Verdict::all([Reproduced, Inconclusive]), Inconclusive);
        assert_eq!(Verdict::all([Inconclusive, NotReproduced]), NotReproduced);
        assert_eq!(Verdict::all([NoData, NoData]), NoData);
        // A claim missing some of its trials is not scored, even where others fail.
        assert_eq!(Verdict::all([NoData, Reproduced]), NoData);
        assert_eq!(Verdict::all([NoData, NotReproduced]), NoData);
        assert_eq!(Verdict::all([]), NoData);
    }

    /// Synthetic trials where every finite k adds `rise` routes and `time` steps, and
    /// sharing halves the map contribution: the claims come out as that data says.
    fn synthetic(
        rise_mc: impl Fn(f64) -> f64,
        rise_time: impl Fn(f64) -> f64,
    ) -> (Plan, Vec<TrialRecord>) {
        let parts: Vec<Experiment> = crate::experiments::BUILT_IN
            .iter()
            .map(|b| Experiment::built_in(b.name, &Overrides::default()).unwrap())
            .collect();
        let plan = Experiment::union("reproduce", "t", &parts).unwrap().plan;
        let mut records = Vec::new();
        for p in &plan.points {
            for trial in 0..10u32 {
                let noise = 0.3 * (trial as f64 - 4.5); // sd about 0.9, as measured
                let (mc, time) = match p.k {
                    None => (20.0 + noise, 100_000.0 + 1000.0 * noise),
                    Some(K::Infinite) => (10.0 + noise, 50_000.0 + 1000.0 * noise),
                    Some(K::Finite(k)) => (
                        10.0 + rise_mc(k) + noise,
                        50_000.0 + rise_time(k) + 1000.0 * noise,
                    ),
                };
                records.push(TrialRecord {
                    mission_time: Some(time as u64),
                    steps_run: time as u64,
                    mean_map_contribution: mc,
                    map_contribution_percent: Some(mc),
                    ..TrialRecord::blank(p, trial, 0)
                });
            }
        }
        (plan, records)
    }

    /// The verdict of each claim of the thesis, by id (index 0 is claim 1).
    fn verdicts(plan: &Plan, records: &[TrialRecord]) -> Vec<Verdict> {
        let samples = Samples::new(records, false);
        let cx = Context::new(&samples, base_point(plan).unwrap(), TTest::Welch);
        let set = ClaimSet::thesis();
        let all = assess_all(&cx, &set);
        for (i, a) in all.iter().enumerate() {
            assert_eq!(a.claim as usize, i + 1, "the claims are numbered in order");
        }
        all.into_iter().map(|a| a.verdict).collect()
    }

    #[test]
    fn a_world_like_the_thesis_reproduces_its_claims() {
        // Rises only below k = 1.3 in map contribution and below 1.9 in mission time.
        let (plan, records) = synthetic(
            |k| if k < 1.3 { 8.0 } else { 0.0 },
            |k| if k < 1.9 { 60_000.0 } else { 0.0 },
        );
        let v = verdicts(&plan, &records);
        use Verdict::*;
        // Claims 1-7, 9, 10, 12 and 13 hold in this world; 8 and 14 need rises that grow,
        // and 11 a rise at k = 2, which it does not have.
        assert_eq!(&v[..7], &[Reproduced; 7]);
        assert_eq!(v[7], NotReproduced, "8: no growth with the goal count");
        assert_eq!(v[8], Reproduced, "9");
        assert_eq!(v[9], Reproduced, "10: a 60,000-step rise");
        assert_eq!(v[10], NotReproduced, "11: no rise at k = 2");
        assert_eq!(v[11], Reproduced, "12: 8 routes, and none at k = 2 or 3.5");
        assert_eq!(v[12], Reproduced, "13");
        assert_eq!(v[13], NotReproduced, "14: no growth with the team");
        assert_eq!(v[18], NotReproduced, "19: k = 4 is 8 routes below k = 1");
        assert_eq!(
            v[20], NotReproduced,
            "21: k = 4 is 60,000 steps below k = 1.5"
        );
        assert_eq!(v[16], NotReproduced, "17: a rise at 8 goals too");
    }

    #[test]
    fn a_world_where_every_k_acts_alike_fails_the_threshold_claims() {
        let (plan, records) = synthetic(|_| 4.0, |_| 50_000.0);
        let v = verdicts(&plan, &records);
        use Verdict::*;
        assert_eq!(v[2], Reproduced, "3: low k raises map contribution");
        assert_eq!(v[3], NotReproduced, "4: high k does too");
        assert_eq!(v[5], NotReproduced, "6: high k raises mission time");
        assert_eq!(v[6], NotReproduced, "7: no asymmetry");
        assert_eq!(v[8], NotReproduced, "9");
        assert_eq!(v[10], Reproduced, "11");
    }

    #[test]
    fn missing_trials_are_no_data() {
        let (plan, _) = synthetic(|_| 0.0, |_| 0.0);
        let v = verdicts(&plan, &[]);
        assert!(v.iter().all(|&x| x == Verdict::NoData));
    }
}
