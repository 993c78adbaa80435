//! The thesis's claims (§4.2–§4.4) as tests on the trials, each with a stated rule for its verdict.
//!
//! A claim is tested on the raw trials, not on rounded tables, with the thesis's own
//! confidence levels (99% for Experiment 1, 90% for the effects of k). The verdict rules:
//!
//! - a claimed **rise** (or fall) is *reproduced* when the interval excludes 0 on the
//!   claimed side; *not reproduced* when it excludes 0 on the other side, or holds 0 and
//!   lies within ±δ (any effect is smaller than the smallest that matters); otherwise
//!   *inconclusive*;
//! - a claimed **absence of change** is *reproduced* when the interval holds 0 and lies
//!   within ±δ; *not reproduced* when the change is significant; otherwise
//!   *inconclusive* (the interval is too wide to tell);
//! - a claimed **absence of rise** is *reproduced* when the interval's top is below δ,
//!   *not reproduced* when the rise is significant, otherwise *inconclusive*;
//! - a claimed **rise of at least v** is *reproduced* when the interval's bottom is at
//!   least v, *not reproduced* when its top is below v, otherwise *inconclusive*.
//!
//! A claim made at several points (every goal count, every team) is reproduced when it
//! holds at all of them, not reproduced when it fails at any, and inconclusive otherwise.
//! δ, the smallest effect of interest, is a third of the smallest effect the thesis itself
//! reports: 1 route per robot for map contribution (it reports rises "by at least 3"),
//! 10,000 steps for mission time (rises "of at least 35,000"), and 2 percentage points for
//! Figure 1.2's percentage.

use serde::Serialize;

use crate::experiments::tables::Samples;
use crate::experiments::{Metric, Plan, Point};
use crate::model::policy::{Credit, PolicyKind, K};
use crate::stats::{self, Interval, TTest};

/// How a claim came out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, strum::Display)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    #[strum(to_string = "reproduced")]
    Reproduced,
    #[strum(to_string = "not reproduced")]
    NotReproduced,
    #[strum(to_string = "inconclusive")]
    Inconclusive,
    /// The trials the claim needs are not in this run.
    #[strum(to_string = "no data")]
    NoData,
}

impl Verdict {
    /// The verdict of a claim made at several points.
    fn all(checks: &[Check]) -> Verdict {
        if checks.is_empty() || checks.iter().all(|c| c.verdict == Verdict::NoData) {
            Verdict::NoData
        } else if checks.iter().any(|c| c.verdict == Verdict::NotReproduced) {
            Verdict::NotReproduced
        } else if checks.iter().all(|c| c.verdict == Verdict::Reproduced) {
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

/// The verdict of one estimate and its interval, by the rules at the top of this module.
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
        Expect::NoChange if low > 0.0 || high < 0.0 => Verdict::NotReproduced,
        Expect::NoChange if small => Verdict::Reproduced,
        Expect::NoRise if low > 0.0 => Verdict::NotReproduced,
        Expect::NoRise if high <= delta => Verdict::Reproduced,
        Expect::AtLeast(v) if low >= v => Verdict::Reproduced,
        Expect::AtLeast(v) if high < v => Verdict::NotReproduced,
        _ => Verdict::Inconclusive,
    }
}

/// The smallest effect of interest for a metric (see the module documentation).
pub fn delta(metric: Metric) -> f64 {
    match metric {
        Metric::MissionTime => 10_000.0,
        Metric::MapContributionPercent => 2.0,
        _ => 1.0,
    }
}

/// One estimate behind a claim.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// Where: "k=0.5", "goals=16, k=0.5", ...
    pub label: String,
    pub metric: Metric,
    pub expect: String,
    pub estimate: Option<f64>,
    pub interval: Option<Interval>,
    pub p_value: Option<f64>,
    /// Trials of the treatment and of the baseline (or of each side of a contrast).
    pub n: (usize, usize),
    pub verdict: Verdict,
}

/// A claim's verdict and the checks it rests on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Assessment {
    pub claim: u8,
    pub verdict: Verdict,
    pub checks: Vec<Check>,
}

/// One of the fourteen claims.
pub struct Claim {
    pub id: u8,
    pub experiment: u8,
    pub text: &'static str,
    /// The thesis's words, with the section.
    pub thesis: &'static str,
    pub figures: &'static [&'static str],
    /// The choices of docs/MODEL.md that could move this result.
    pub moved_by: &'static str,
    evaluate: fn(&Context<'_>) -> Vec<Check>,
    /// Another reading of the thesis's words, with its own checks: reported beside the
    /// verdict, not part of it.
    pub alternative: Option<Alternative>,
}

/// A second reading of a claim (see [`Claim::alternative`]).
pub struct Alternative {
    pub reading: &'static str,
    evaluate: fn(&Context<'_>) -> Vec<Check>,
}

impl Alternative {
    pub fn assess(&self, cx: &Context<'_>) -> Assessment {
        let checks = (self.evaluate)(cx);
        Assessment {
            claim: 0,
            verdict: Verdict::all(&checks),
            checks,
        }
    }
}

impl Claim {
    pub fn assess(&self, cx: &Context<'_>) -> Assessment {
        let checks = (self.evaluate)(cx);
        Assessment {
            claim: self.id,
            verdict: Verdict::all(&checks),
            checks,
        }
    }
}

/// The trials claims are tested on, and the configuration they vary: a base point (the
/// thesis's 15 robots, 56 goals, default testbed and chunk limit), with a policy and
/// credit reading under test.
pub struct Context<'a> {
    samples: &'a Samples<'a>,
    base: Point,
    /// The policy and credit reading the claims about k are tested under.
    policy: PolicyKind,
    credit: Option<Credit>,
    test: TTest,
}

/// The confidence levels of the thesis: 99% for Experiment 1 (§4.2), 90% for the effects of k (§4.1).
const EXP1_CONFIDENCE: f64 = 0.99;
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
        }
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
        let mut p = self.base.clone();
        p.robots = robots;
        p.goals = goals;
        match k {
            None => p.sharing = false,
            Some(k) => {
                p.sharing = true;
                p.k = Some(k);
                if k != K::Infinite {
                    p.policy = self.policy;
                    p.credit = self.credit;
                }
            }
        }
        p.normalised()
    }

    fn values(&self, p: &Point, metric: Metric) -> Vec<f64> {
        self.samples.values(p, metric).0
    }

    /// A two-sample check of `treatment` against `baseline`.
    fn compare(
        &self,
        label: String,
        treatment: &Point,
        baseline: &Point,
        metric: Metric,
        expect: Expect,
        confidence: f64,
    ) -> Check {
        let t = self.values(treatment, metric);
        let b = self.values(baseline, metric);
        let c = stats::compare(&b, &t, confidence, self.test);
        Check {
            label,
            metric,
            expect: expect.to_string(),
            estimate: c.difference,
            interval: c.interval,
            p_value: c.p_value,
            n: (t.len(), b.len()),
            verdict: judge(expect, c.interval, delta(metric)),
        }
    }

    /// The increase over k = ∞ at (robots, goals, k).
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
        self.compare(label, &t, &b, metric, expect, K_CONFIDENCE)
    }

    /// Two finite values of k against each other, at the base point: does moving from
    /// `from` to `to` change `metric`?
    fn between(&self, to: f64, from: f64, metric: Metric) -> Check {
        let t = self.point(self.base.robots, self.base.goals, Some(kf(to)));
        let b = self.point(self.base.robots, self.base.goals, Some(kf(from)));
        let label = format!("k={to} − k={from}");
        self.compare(label, &t, &b, metric, Expect::NoChange, K_CONFIDENCE)
    }

    /// Whether the increase at `more` exceeds the increase at `less`: a contrast of four
    /// samples, (T_more − B_more) − (T_less − B_less).
    fn growth(
        &self,
        label: String,
        more: (usize, usize, f64),
        less: (usize, usize, f64),
        metric: Metric,
    ) -> Check {
        let get = |(r, g, _): (usize, usize, f64), k: Option<K>| {
            self.values(&self.point(r, g, k), metric)
        };
        let tm = get(more, Some(kf(more.2)));
        let bm = get(more, Some(K::Infinite));
        let tl = get(less, Some(kf(less.2)));
        let bl = get(less, Some(K::Infinite));
        let c = stats::contrast(
            &[(1.0, &tm), (-1.0, &bm), (-1.0, &tl), (1.0, &bl)],
            K_CONFIDENCE,
        );
        Check {
            label,
            metric,
            expect: Expect::Rise.to_string(),
            estimate: c.estimate,
            interval: c.interval,
            p_value: c.p_value,
            n: (tm.len().min(bm.len()), tl.len().min(bl.len())),
            verdict: judge(Expect::Rise, c.interval, delta(metric)),
        }
    }
}

const GOALS: [usize; 7] = [8, 16, 24, 32, 40, 48, 56];
const ROBOTS: [usize; 5] = [3, 6, 9, 12, 15];

fn exp1(cx: &Context<'_>, metric: Metric) -> Vec<Check> {
    GOALS
        .iter()
        .map(|&g| {
            let sharing = cx.point(15, g, Some(K::Infinite));
            let none = cx.point(15, g, None);
            cx.compare(
                format!("goals={g}"),
                &sharing,
                &none,
                metric,
                Expect::Fall,
                EXP1_CONFIDENCE,
            )
        })
        .collect()
}

fn exp2(cx: &Context<'_>, ks: &[f64], metric: Metric, expect: Expect) -> Vec<Check> {
    ks.iter()
        .map(|&k| {
            let mut c = cx.increase(15, 56, k, metric, expect);
            c.label = format!("k={k}");
            c
        })
        .collect()
}

fn exp3(cx: &Context<'_>, goals: &[usize], k: f64, metric: Metric, expect: Expect) -> Vec<Check> {
    goals
        .iter()
        .map(|&g| {
            let mut c = cx.increase(15, g, k, metric, expect);
            c.label = format!("goals={g}, k={k}");
            c
        })
        .collect()
}

fn exp4(cx: &Context<'_>, robots: &[usize], k: f64, metric: Metric, expect: Expect) -> Vec<Check> {
    robots
        .iter()
        .map(|&r| {
            let mut c = cx.increase(r, 56, k, metric, expect);
            c.label = format!("robots={r}, k={k}");
            c
        })
        .collect()
}

const LOW_K: [f64; 3] = [0.0, 0.5, 1.0];
const HIGH_K: [f64; 5] = [2.0, 2.5, 3.0, 3.5, 4.0];
pub(crate) const MC: Metric = Metric::MeanMapContribution;
pub(crate) const TIME: Metric = Metric::MissionTime;

/// The fourteen claims of §4.2–§4.4, in the words of the issue that lists them.
pub const CLAIMS: [Claim; 14] = [
    Claim {
        id: 1,
        experiment: 1,
        text: "Plain sharing lowers the mean map contribution below no sharing, at every goal count (99%).",
        thesis: "\"Figure 1.1 shows that the introduction of map sharing (i.e. increased exploitation) reduces the average map-contribution\" (§4.2)",
        figures: &["1.1"],
        moved_by: "Map contribution (which routes count); the chunk limit M (how many walks become routes).",
        evaluate: |cx| exp1(cx, MC),
        alternative: None,
    },
    Claim {
        id: 2,
        experiment: 1,
        text: "The goal-ending share of routes learned by experience is lower with sharing too (99%).",
        thesis: "\"to confirm the direct effect of map sharing on exploration, the percentage effects on average map contribution are shown in figure 1.2\" (§4.2)",
        figures: &["1.2"],
        moved_by: "Map contribution (the numerator); what counts as a route learned by experience (the denominator); M.",
        evaluate: |cx| exp1(cx, Metric::MapContributionPercent),
        alternative: None,
    },
    Claim {
        id: 3,
        experiment: 2,
        text: "k below about 1.3 raises mean map contribution over k = ∞ (90%).",
        thesis: "\"for values of k less than about 1.3 there will be an increase in the average map-contribution\" (§4.2.1)",
        figures: &["1.3"],
        moved_by: "Who credits an answer; what an RGC asks for and how often it is sent; the goal order.",
        evaluate: |cx| exp2(cx, &LOW_K, MC, Expect::Rise),
        alternative: None,
    },
    Claim {
        id: 4,
        experiment: 2,
        text: "k of 2 and above gives no significant change in map contribution.",
        thesis: "\"For k in the [0,4] range, k can be divided into 3 parts: [0,1.5], [1.5,2], and [2,4] in which both exploration and exploitation change, only exploitation changes, and neither change, respectively\" (§4.2.2)",
        figures: &["1.3"],
        moved_by: "Who credits an answer (the zero-counter lock-out), how often RGCs are sent, the goal order.",
        evaluate: |cx| exp2(cx, &HIGH_K, MC, Expect::NoChange),
        alternative: Some(Alternative {
            reading: "§4.2.1 also says \"changing k just in the range 1 to 4 will not lead to any significant change\": read as a change *within* the range, map contribution at k = 4 against k = 1.",
            evaluate: |cx| vec![cx.between(4.0, 1.0, MC)],
        }),
    },
    Claim {
        id: 5,
        experiment: 2,
        text: "k below about 1.9 raises mission time over k = ∞.",
        thesis: "\"for values of k less than about 1.9 there will be an increase in average mission time\" (§4.2.1)",
        figures: &["1.4"],
        moved_by: "Who credits an answer; how often RGCs are sent.",
        evaluate: |cx| exp2(cx, &[0.0, 0.5, 1.0, 1.5], TIME, Expect::Rise),
        alternative: None,
    },
    Claim {
        id: 6,
        experiment: 2,
        text: "k from 2 to 4 gives no significant change in mission time.",
        thesis: "\"For k in the [0,4] range, k can be divided into 3 parts: [0,1.5], [1.5,2], and [2,4] in which both exploration and exploitation change, only exploitation changes, and neither change, respectively\" (§4.2.2)",
        figures: &["1.4"],
        moved_by: "Who credits an answer (the zero-counter lock-out), how often RGCs are sent, the goal order.",
        evaluate: |cx| exp2(cx, &HIGH_K, TIME, Expect::NoChange),
        alternative: Some(Alternative {
            reading: "§4.2.1 also says \"just adjusting k in the range 4 to 1.5 has no significant effect\": read as a change *within* the range, mission time at k = 4 against k = 1.5.",
            evaluate: |cx| vec![cx.between(4.0, 1.5, TIME)],
        }),
    },
    Claim {
        id: 7,
        experiment: 2,
        text: "The effect is asymmetric: for k in [1.5, 2] mission time rises while map contribution does not.",
        thesis: "\"[1.5,2] Decreasing k can lead to a decrease in exploitation but no increase in exploration\" (§4.2.1)",
        figures: &["1.3", "1.4"],
        moved_by: "Who credits an answer; what an RGC asks for (the thesis's explanation needs requests for subgoals).",
        evaluate: |cx| {
            let mut checks = exp2(cx, &[1.5], TIME, Expect::Rise);
            checks.extend(exp2(cx, &[1.5], MC, Expect::NoRise));
            checks
        },
        alternative: None,
    },
    Claim {
        id: 8,
        experiment: 3,
        text: "With k = 0.5 map contribution rises for 16 goals and above, and the rise grows with the goal count (8 → 32, 16 → 56).",
        thesis: "\"Co-operative learning causes an increase in average map-contribution for 16 goals and above. Also an increase in goals from 8 to 32 and 16 to 56 will lead to an increase in the effects\" (§4.2.3)",
        figures: &["1.5"],
        moved_by: "Map contribution (bounded by the goal count); who credits an answer; the goal order.",
        evaluate: |cx| {
            let mut checks = exp3(cx, &GOALS[1..], 0.5, MC, Expect::Rise);
            checks.push(cx.growth("rise at 32 goals − rise at 8".into(), (15, 32, 0.5), (15, 8, 0.5), MC));
            checks.push(cx.growth("rise at 56 goals − rise at 16".into(), (15, 56, 0.5), (15, 16, 0.5), MC));
            checks
        },
        alternative: None,
    },
    Claim {
        id: 9,
        experiment: 3,
        text: "With k = 2 and k = 3.5, no significant rise in map contribution at any goal count.",
        thesis: "\"Neither is there any significant increase in map-contributions due to co-operative learning when k=2 and k=3.5\" (§4.2.3)",
        figures: &["1.6", "1.7"],
        moved_by: "Who credits an answer (the zero-counter lock-out), the goal order.",
        evaluate: |cx| {
            let mut checks = exp3(cx, &GOALS, 2.0, MC, Expect::NoRise);
            checks.extend(exp3(cx, &GOALS, 3.5, MC, Expect::NoRise));
            checks
        },
        alternative: None,
    },
    Claim {
        id: 10,
        experiment: 3,
        text: "With k = 0.5 mission time rises by at least 35,000 steps at every goal count.",
        thesis: "\"when k=0.5 there will be an increase in mission time of at least 35,000 steps\" (§4.2.3)",
        figures: &["1.8"],
        moved_by: "The testbed layout and M (which set how long missions take at all).",
        evaluate: |cx| exp3(cx, &GOALS, 0.5, TIME, Expect::AtLeast(35_000.0)),
        alternative: None,
    },
    Claim {
        id: 11,
        experiment: 3,
        text: "With k = 2 mission time rises at every goal count.",
        thesis: "\"When k=2, figure 1.9 shows that for all numbers of goals there is a decrease in exploitation\" (§4.2.3)",
        figures: &["1.9"],
        moved_by: "Who credits an answer.",
        evaluate: |cx| exp3(cx, &GOALS, 2.0, TIME, Expect::Rise),
        alternative: None,
    },
    Claim {
        id: 12,
        experiment: 4,
        text: "With k = 0.5 map contribution rises for every population, by at least 3 routes per robot for 6 robots and more, significantly more than with k = 2 and k = 3.5.",
        thesis: "\"For populations 6 and upwards, co-operative learning with k=0.5 increases the number of goal-ending routes learned by experience per robot by at least 3, and these effects are significantly greater than the k=2 and k=3.5 scenarios\" (§4.2.4)",
        figures: &["1.11"],
        moved_by: "Map contribution; who credits an answer; the goal order.",
        evaluate: |cx| {
            let mut checks = exp4(cx, &ROBOTS[..1], 0.5, MC, Expect::Rise);
            checks.extend(exp4(cx, &ROBOTS[1..], 0.5, MC, Expect::AtLeast(3.0)));
            for &r in &ROBOTS[1..] {
                for k in [2.0, 3.5] {
                    let t = cx.point(r, 56, Some(kf(0.5)));
                    let other = cx.point(r, 56, Some(kf(k)));
                    let label = format!("robots={r}: k=0.5 − k={k}");
                    checks.push(cx.compare(label, &t, &other, MC, Expect::Rise, K_CONFIDENCE));
                }
            }
            checks
        },
        alternative: None,
    },
    Claim {
        id: 13,
        experiment: 4,
        text: "With k = 2 and k = 3.5, no significant rise in map contribution for any population.",
        thesis: "\"When k=2 and k=3.5 there is no significant increase in map-contribution for any population size\" (§4.2.4)",
        figures: &["1.11"],
        moved_by: "Who credits an answer (the zero-counter lock-out), the goal order.",
        evaluate: |cx| {
            let mut checks = exp4(cx, &ROBOTS, 2.0, MC, Expect::NoRise);
            checks.extend(exp4(cx, &ROBOTS, 3.5, MC, Expect::NoRise));
            checks
        },
        alternative: None,
    },
    Claim {
        id: 14,
        experiment: 4,
        text: "With k = 0.5 mission time rises for every population, more for larger teams (3 → 9 → 15).",
        thesis: "\"When k=0.5 all populations experience an increase in mission time due to co-operative learning, with further increases in mission time moving from populations 3 to 9 to 15\" (§4.2.4)",
        figures: &["1.12"],
        moved_by: "Who credits an answer; the testbed's start cells (where small teams start).",
        evaluate: |cx| {
            let mut checks = exp4(cx, &ROBOTS, 0.5, TIME, Expect::Rise);
            checks.push(cx.growth("rise with 9 robots − rise with 3".into(), (9, 56, 0.5), (3, 56, 0.5), TIME));
            checks.push(cx.growth("rise with 15 robots − rise with 9".into(), (15, 56, 0.5), (9, 56, 0.5), TIME));
            checks
        },
        alternative: None,
    },
];

/// The claims about k alone (Experiment 2), which a policy comparison can test.
pub fn k_claims() -> impl Iterator<Item = &'static Claim> {
    CLAIMS.iter().filter(|c| c.experiment == 2)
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

/// Every claim, assessed.
pub fn assess_all(cx: &Context<'_>) -> Vec<Assessment> {
    CLAIMS.iter().map(|c| c.assess(cx)).collect()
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
            NotReproduced,
            "significant"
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
        assert_eq!(judge(Expect::NoRise, iv(0.2, 3.0), 1.0), NotReproduced);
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
    fn verdicts_combine() {
        let c = |v| Check {
            label: String::new(),
            metric: MC,
            expect: String::new(),
            estimate: None,
            interval: None,
            p_value: None,
            n: (0, 0),
            verdict: v,
        };
        use Verdict::*;
        assert_eq!(Verdict::all(&[c(Reproduced), c(Reproduced)]), Reproduced);
        assert_eq!(
            Verdict::all(&[c(Reproduced), c(Inconclusive)]),
            Inconclusive
        );
        assert_eq!(
            Verdict::all(&[c(Inconclusive), c(NotReproduced)]),
            NotReproduced
        );
        assert_eq!(Verdict::all(&[c(NoData), c(NoData)]), NoData);
        assert_eq!(Verdict::all(&[c(NoData), c(Reproduced)]), Inconclusive);
        assert_eq!(Verdict::all(&[]), NoData);
    }

    /// Synthetic trials where every finite k adds `rise` routes and `time` steps, and
    /// sharing halves the map contribution: the claims come out as that data says.
    fn synthetic(
        rise_mc: impl Fn(f64) -> f64,
        rise_time: impl Fn(f64) -> f64,
    ) -> (Plan, Vec<TrialRecord>) {
        let parts: Vec<Experiment> = crate::experiments::BUILT_IN
            .iter()
            .map(|(n, _)| Experiment::built_in(n, &Overrides::default()).unwrap())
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

    fn verdicts(plan: &Plan, records: &[TrialRecord]) -> Vec<Verdict> {
        let samples = Samples::new(records, false);
        let cx = Context::new(&samples, base_point(plan).unwrap(), TTest::Welch);
        assess_all(&cx).into_iter().map(|a| a.verdict).collect()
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
