//! The thesis's claims (§4.2–§4.4) held against what was measured: each claim a test on the trials with a stated rule for its verdict.
//!
//! A claim is tested on the raw trials, not on rounded tables, with the thesis's own
//! confidence levels (99% for Experiment 1, 90% for the effects of k). The verdict rules:
//!
//! - a claimed **rise** (or fall) is *reproduced* when the interval excludes 0 on the
//!   claimed side; *not reproduced* when it excludes 0 on the other side, or lies within
//!   ±δ (any effect is smaller than the smallest that matters); otherwise *inconclusive*;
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

use std::fmt;
use std::fmt::Write as _;

use serde::Serialize;

use crate::experiment::{Metric, Plan, Point, PolicyKind};
use crate::policy::{Credit, K};
use crate::report::Samples;
use crate::runner::Manifest;
use crate::stats::{self, Interval, TTest};
use crate::trials::TrialRecord;

/// How a claim came out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Reproduced,
    NotReproduced,
    Inconclusive,
    /// The trials the claim needs are not in this run.
    NoData,
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Verdict::Reproduced => "reproduced",
            Verdict::NotReproduced => "not reproduced",
            Verdict::Inconclusive => "inconclusive",
            Verdict::NoData => "no data",
        })
    }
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
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Expect {
    Rise,
    Fall,
    NoChange,
    NoRise,
    AtLeast(f64),
}

impl fmt::Display for Expect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expect::Rise => f.write_str("rise"),
            Expect::Fall => f.write_str("fall"),
            Expect::NoChange => f.write_str("no change"),
            Expect::NoRise => f.write_str("no rise"),
            Expect::AtLeast(v) => write!(f, "rise of at least {v}"),
        }
    }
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
const K_CONFIDENCE: f64 = 0.90;

fn kf(k: f64) -> K {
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

    /// The base point with some parameters changed, under the context's policy.
    fn point(&self, robots: usize, goals: usize, k: Option<K>) -> Point {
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
    fn increase(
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
const MC: Metric = Metric::MeanMapContribution;
const TIME: Metric = Metric::MissionTime;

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
    },
    Claim {
        id: 2,
        experiment: 1,
        text: "The goal-ending share of routes learned by experience is lower with sharing too (99%).",
        thesis: "\"to confirm the direct effect of map sharing on exploration, the percentage effects on average map contribution are shown in figure 1.2\" (§4.2)",
        figures: &["1.2"],
        moved_by: "Map contribution (the numerator); what counts as a route learned by experience (the denominator); M.",
        evaluate: |cx| exp1(cx, Metric::MapContributionPercent),
    },
    Claim {
        id: 3,
        experiment: 2,
        text: "k below about 1.3 raises mean map contribution over k = ∞ (90%).",
        thesis: "\"for values of k less than about 1.3 there will be an increase in the average map-contribution\" (§4.2.1)",
        figures: &["1.3"],
        moved_by: "Who credits an answer; what an RGC asks for and how often it is sent; the goal order.",
        evaluate: |cx| exp2(cx, &LOW_K, MC, Expect::Rise),
    },
    Claim {
        id: 4,
        experiment: 2,
        text: "k of 2 and above gives no significant change in map contribution.",
        thesis: "\"changing k just in the range 1 to 4 will not lead to any significant change\" (§4.2.1)",
        figures: &["1.3"],
        moved_by: "Who credits an answer (the zero-counter lock-out), how often RGCs are sent, the goal order.",
        evaluate: |cx| exp2(cx, &HIGH_K, MC, Expect::NoChange),
    },
    Claim {
        id: 5,
        experiment: 2,
        text: "k below about 1.9 raises mission time over k = ∞.",
        thesis: "\"for values of k less than about 1.9 there will be an increase in average mission time\" (§4.2.1)",
        figures: &["1.4"],
        moved_by: "Who credits an answer; how often RGCs are sent.",
        evaluate: |cx| exp2(cx, &[0.0, 0.5, 1.0, 1.5], TIME, Expect::Rise),
    },
    Claim {
        id: 6,
        experiment: 2,
        text: "k from 2 to 4 gives no significant change in mission time.",
        thesis: "\"adjusting k in the range 4 to 1.5 has no significant effect\" (§4.2.1)",
        figures: &["1.4"],
        moved_by: "Who credits an answer (the zero-counter lock-out), how often RGCs are sent, the goal order.",
        evaluate: |cx| exp2(cx, &HIGH_K, TIME, Expect::NoChange),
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
    },
    Claim {
        id: 10,
        experiment: 3,
        text: "With k = 0.5 mission time rises by at least 35,000 steps at every goal count.",
        thesis: "\"when k=0.5 there will be an increase in mission time of at least 35,000 steps\" (§4.2.3)",
        figures: &["1.8"],
        moved_by: "The testbed layout and M (which set how long missions take at all).",
        evaluate: |cx| exp3(cx, &GOALS, 0.5, TIME, Expect::AtLeast(35_000.0)),
    },
    Claim {
        id: 11,
        experiment: 3,
        text: "With k = 2 mission time rises at every goal count.",
        thesis: "\"When k=2, figure 1.9 shows that for all numbers of goals there is a decrease in exploitation\" (§4.2.3)",
        figures: &["1.9"],
        moved_by: "Who credits an answer.",
        evaluate: |cx| exp3(cx, &GOALS, 2.0, TIME, Expect::Rise),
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

/// A finished run the report draws on: its manifest, trials and folder (relative to
/// the report, for links to figures).
pub struct RunData<'a> {
    pub manifest: &'a Manifest,
    pub records: &'a [TrialRecord],
    pub folder: &'a str,
}

/// Everything `REPORT.md` is written from: the thesis's design, and optionally the same
/// design with more trials and the policy comparison.
pub struct ReportInput<'a> {
    pub thesis: RunData<'a>,
    pub recheck: Option<RunData<'a>>,
    pub policies: Option<RunData<'a>>,
    pub sensitivity: Option<RunData<'a>>,
    pub large_teams: Option<RunData<'a>>,
    /// Figure pictures that exist, as paths relative to the report.
    pub pictures: Vec<String>,
}

fn fmt_num(x: f64, metric: Metric) -> String {
    let big = matches!(
        metric,
        Metric::MissionTime | Metric::RobotSteps | Metric::Messages
    );
    if big {
        let r = x.round() as i64;
        let digits = r.unsigned_abs().to_string();
        let mut out = String::new();
        for (i, ch) in digits.chars().enumerate() {
            if i > 0 && (digits.len() - i) % 3 == 0 {
                out.push(',');
            }
            out.push(ch);
        }
        format!("{}{out}", if r < 0 { "−" } else { "" })
    } else {
        let v = format!("{:.2}", x.abs());
        format!("{}{v}", if x < 0.0 { "−" } else { "" })
    }
}

fn fmt_signed(x: f64, metric: Metric) -> String {
    if x >= 0.0 {
        format!("+{}", fmt_num(x, metric))
    } else {
        fmt_num(x, metric)
    }
}

fn fmt_check(c: &Check) -> String {
    match (c.estimate, c.interval) {
        (Some(e), Some(i)) => format!(
            "{} [{}, {}]",
            fmt_signed(e, c.metric),
            fmt_signed(i.low, c.metric),
            fmt_signed(i.high, c.metric)
        ),
        (Some(e), None) => format!("{} (no interval)", fmt_signed(e, c.metric)),
        _ => "no trials".to_string(),
    }
}

fn fmt_p(p: Option<f64>) -> String {
    match p {
        None => "–".to_string(),
        Some(p) if p < 0.0001 => "< 0.0001".to_string(),
        Some(p) => format!("{p:.4}"),
    }
}

/// One line for a claim's verdict: how many checks held, and the one that decided it.
fn measured(a: &Assessment) -> String {
    let held = a
        .checks
        .iter()
        .filter(|c| c.verdict == Verdict::Reproduced)
        .count();
    let decisive = a
        .checks
        .iter()
        .find(|c| c.verdict == Verdict::NotReproduced)
        .or_else(|| a.checks.iter().find(|c| c.verdict != Verdict::Reproduced))
        .or_else(|| a.checks.first());
    match decisive {
        None => "–".to_string(),
        Some(c) if a.checks.len() == 1 => format!("{}: {}", c.label, fmt_check(c)),
        Some(c) => format!(
            "{held} of {} checks hold; {}: {}",
            a.checks.len(),
            c.label,
            fmt_check(c)
        ),
    }
}

/// The measures of the thesis's explanations at one point.
struct Explanations {
    refusals: Option<f64>,
    at_zero: Option<f64>,
    when_finished: Option<f64>,
    first_refusal: Option<f64>,
    subgoal_rgc: Option<f64>,
    subgoals_added: Option<f64>,
}

fn explanations(samples: &Samples<'_>, p: &Point) -> Explanations {
    let m = |metric| stats::mean(&samples.values(p, metric).0);
    Explanations {
        refusals: m(Metric::Refusals),
        at_zero: m(Metric::RefusalShareAtZero),
        when_finished: m(Metric::RefusalShareWhenFinished),
        first_refusal: m(Metric::MeanFirstRefusal),
        subgoal_rgc: m(Metric::RgcSubgoalShare),
        subgoals_added: m(Metric::MeanSubgoalsAdded),
    }
}

fn pct(x: Option<f64>) -> String {
    x.map_or("–".to_string(), |v| format!("{:.0}%", 100.0 * v))
}

fn opt(x: Option<f64>, metric: Metric) -> String {
    x.map_or("–".to_string(), |v| fmt_num(v, metric))
}

/// Why a claim that did not come out may differ, from the measured trials.
fn reason(claim: &Claim, cx: &Context<'_>) -> String {
    let at = |k: f64| explanations(cx.samples, &cx.point(15, 56, Some(kf(k))));
    match claim.id {
        1 | 2 => "The thesis reports these effects without numbers, and its figures are lost. The \
                  measure itself is a reading of §4.1 (docs/MODEL.md, \"Map contribution\"); the \
                  broader reading, every route learned by experience that ends at a mission goal \
                  (`mean_routes_to_mission_goals` in trials.csv), is the other candidate."
            .to_string(),
        3..=9 | 11..=14 => {
            let e = at(2.0);
            format!(
                "Under the literal rule (§3.3.5) a responder ignores every peer whose counter is 0 \
                 as soon as any of its own counters is above 0, whatever finite k is: k · 0 < E(c). \
                 Because every robot asks at every cue it finds, the first robots to learn a route \
                 to the team's common first goal are credited by everyone, and the others are \
                 locked out early. At k = 2, {} of the {} refusals per mission were of peers with a \
                 zero counter, and the first refusal came at step {} on average. So finite k cuts \
                 sharing in much the same way whatever its value, and the graded effects of k the \
                 thesis describes do not appear. The reading of who credits an answer changes this \
                 (see \"Co-operation policies\" below), and so may the goal order.",
                pct(e.at_zero),
                opt(e.refusals, Metric::Messages),
                opt(e.first_refusal, Metric::MissionTime)
            )
        }
        10 => "Absolute mission times depend on the testbed's layout (the thesis's Figure 1.0 \
               is lost and ours is redrawn) and on the chunk limit M, neither of which the thesis \
               gives."
            .to_string(),
        _ => String::new(),
    }
}

fn thesis_context<'a>(run: &'a RunData<'a>, samples: &'a Samples<'a>) -> Option<Context<'a>> {
    let plan = &run.manifest.plan;
    let base = base_point(plan)?;
    Some(Context::new(samples, base, plan.test))
}

/// `REPORT.md`: each claim of chapter 4 against what was measured, with the figures,
/// the measures of the thesis's explanations, and (when run) more trials and the policy
/// comparison.
pub fn markdown(input: &ReportInput<'_>) -> String {
    let mut out = String::new();
    let w = &mut out;
    let run = &input.thesis;
    let m = run.manifest;
    let samples = Samples::new(run.records, m.include_censored);
    let _ = writeln!(w, "# Does cooplearn reproduce Kirke (1998)?\n");
    let _ = writeln!(
        w,
        "This report holds each claim of chapter 4 of A. J. Kirke, *Learning and Co-operation \
         in Mobile Multi-Robot Systems* (University of Plymouth, 1998), against what \
         `cooplearn` measured. `cooplearn reproduce` wrote it from the trials in this folder, \
         and every number in it comes from the `trials.csv` files of this folder and its \
         subfolders.\n"
    );
    let testbeds: Vec<String> = m
        .testbeds
        .iter()
        .map(|t| format!("{} ({}x{}, hash {})", t.name, t.width, t.height, t.hash))
        .collect();
    let _ = writeln!(
        w,
        "**Run:** {} trials ({} configurations x {} trials per point, as in the thesis), base \
         seed {}, {} threads, {:.1} s wall time; cooplearn {}{}; testbed {}.{}\n",
        m.trials_done,
        m.plan.points.len(),
        m.plan.trials,
        m.plan.seed,
        m.threads,
        m.wall_seconds,
        m.version,
        m.git_commit
            .as_deref()
            .map_or(String::new(), |c| format!(" (commit {c})")),
        testbeds.join(", "),
        if m.censored > 0 {
            format!(" **{} trials were censored** (hit the step limit) and are excluded from every mean.", m.censored)
        } else {
            " No trial was censored.".to_string()
        }
    );
    let Some(cx) = thesis_context(run, &samples) else {
        let _ = writeln!(w, "This run does not hold the thesis's base configuration (15 robots, 56 goals, k = ∞), so the claims cannot be tested.");
        return out;
    };
    let assessments = assess_all(&cx);
    let recheck_samples = input
        .recheck
        .as_ref()
        .map(|r| Samples::new(r.records, r.manifest.include_censored));
    let recheck: Option<Vec<Assessment>> = match (&input.recheck, &recheck_samples) {
        (Some(r), Some(s)) => thesis_context(r, s).map(|c| assess_all(&c)),
        _ => None,
    };

    // Verdicts.
    let count = |v: Verdict, a: &[Assessment]| a.iter().filter(|x| x.verdict == v).count();
    let _ = writeln!(w, "## Verdicts\n");
    let _ = writeln!(
        w,
        "Of the 14 claims, with the thesis's {} trials per point: **{} reproduced, {} not \
         reproduced, {} inconclusive**.{}\n",
        m.plan.trials,
        count(Verdict::Reproduced, &assessments),
        count(Verdict::NotReproduced, &assessments),
        count(Verdict::Inconclusive, &assessments),
        match (&recheck, &input.recheck) {
            (Some(a), Some(r)) => format!(
                " With {} trials per point: {} reproduced, {} not reproduced, {} inconclusive.",
                r.manifest.plan.trials,
                count(Verdict::Reproduced, a),
                count(Verdict::NotReproduced, a),
                count(Verdict::Inconclusive, a)
            ),
            _ => String::new(),
        }
    );
    let ids = |v: Verdict, a: &[Assessment]| -> String {
        let list: Vec<String> = a
            .iter()
            .filter(|x| x.verdict == v)
            .map(|x| x.claim.to_string())
            .collect();
        if list.is_empty() {
            "none".to_string()
        } else {
            list.join(", ")
        }
    };
    let _ = writeln!(
        w,
        "In short: reproduced, claims {}; not reproduced, claims {}; inconclusive, claims {}.{}\n",
        ids(Verdict::Reproduced, &assessments),
        ids(Verdict::NotReproduced, &assessments),
        ids(Verdict::Inconclusive, &assessments),
        match (&recheck, &input.recheck) {
            (Some(a), Some(r)) => {
                let changed: Vec<String> = assessments
                    .iter()
                    .zip(a)
                    .filter(|(x, y)| x.verdict != y.verdict)
                    .map(|(x, y)| format!("claim {} is {}", x.claim, y.verdict))
                    .collect();
                if changed.is_empty() {
                    format!(
                        " With {} trials per point no verdict changes.",
                        r.manifest.plan.trials
                    )
                } else {
                    format!(
                        " With {} trials per point {}.",
                        r.manifest.plan.trials,
                        changed.join(", ")
                    )
                }
            }
            _ => String::new(),
        }
    );
    let e2 = explanations(&samples, &cx.point(15, 56, Some(kf(2.0))));
    let _ = writeln!(
        w,
        "At k = 2, {} of the refusals were of peers whose counter was still 0. That share \
         is what separates the thesis's rule from the readings and policies compared further \
         down.\n",
        pct(e2.at_zero)
    );
    let more = input.recheck.as_ref().map(|r| r.manifest.plan.trials);
    let _ = write!(
        w,
        "| # | Claim | Figure | Measured (treatment − baseline, {:.0}% interval) | Verdict |",
        100.0 * K_CONFIDENCE
    );
    if let Some(n) = more {
        let _ = write!(w, " {n} trials |");
    }
    let _ = writeln!(w);
    let _ = write!(w, "|---|---|---|---|---|");
    if more.is_some() {
        let _ = write!(w, "---|");
    }
    let _ = writeln!(w);
    for (i, a) in assessments.iter().enumerate() {
        let c = &CLAIMS[i];
        let _ = write!(
            w,
            "| {} | {} | {} | {} | **{}** |",
            c.id,
            c.text,
            c.figures.join(", "),
            measured(a),
            a.verdict
        );
        if let Some(r) = &recheck {
            let _ = write!(w, " {} |", r[i].verdict);
        }
        let _ = writeln!(w);
    }
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "Claims 1 and 2 compare sharing with no sharing at 99%; the others compare each k with \
         k = ∞ at 90%, Welch's two-sample t interval (unless the run used `--pooled`).\n"
    );

    let _ = writeln!(w, "## How the verdicts are reached\n");
    let _ = writeln!(
        w,
        "Each claim is tested on the raw trials at the thesis's confidence level.\n\n\
         - A claimed **rise** (or fall) is *reproduced* when the interval excludes 0 on the \
         claimed side. It is *not reproduced* when the interval excludes 0 on the other side, \
         or lies within ±δ (any effect is smaller than the smallest that matters). Otherwise it \
         is *inconclusive*.\n\
         - A claimed **absence of change** is *reproduced* when the interval holds 0 and lies \
         within ±δ. It is *not reproduced* when the change is significant, and *inconclusive* \
         when the interval is too wide to tell.\n\
         - A claimed **absence of rise** is reproduced when the interval's top is below δ and \
         not reproduced when the rise is significant.\n\
         - A claimed **rise of at least v** is reproduced when the interval's bottom is at least \
         v, and not reproduced when its top is below v.\n\
         - A claim made at several points (every goal count, every team) holds when it holds at \
         all of them. It fails when it fails at any of them.\n\
         - \"The rise grows\" compares two increases: (T₁ − B₁) − (T₂ − B₂), with a Welch \
         interval over the four samples.\n\n\
         δ, the smallest effect of interest, is a third of the smallest effect the thesis \
         itself reports: 1 route per robot for map contribution (it reports rises \"by at \
         least 3\"), 10,000 steps for mission time (rises \"of at least 35,000\"), and 2 \
         percentage points for Figure 1.2's percentage.\n"
    );

    if !input.pictures.is_empty() {
        let _ = writeln!(w, "## Figures\n");
        if input.pictures.iter().any(|p| p == "testbed.png") {
            let _ = writeln!(
                w,
                "The testbed (§4.1, Figure 1.0, redrawn: the thesis's picture is lost): \
                 93 × 33 cells, 60 cues, 15 start cells across the top.\n\n\
                 ![The testbed](testbed.png)\n"
            );
        }
        for part in m.plan.table_plans() {
            for f in &part.figures {
                let png = picture(f);
                if input.pictures.contains(&png) {
                    let _ = writeln!(w, "![Figure {}: {}]({png})\n", f.id, f.caption);
                }
            }
        }
    }

    let _ = writeln!(w, "## Claim by claim\n");
    for (i, a) in assessments.iter().enumerate() {
        let c = &CLAIMS[i];
        let _ = writeln!(w, "### Claim {}: {}\n", c.id, c.text);
        let _ = writeln!(w, "> {}\n", c.thesis);
        let _ = writeln!(
            w,
            "| where | measure | expected | estimate [interval] | p | n | verdict |"
        );
        let _ = writeln!(w, "|---|---|---|---|---|---|---|");
        for ch in &a.checks {
            let _ = writeln!(
                w,
                "| {} | {} | {} | {} | {} | {}/{} | {} |",
                ch.label,
                ch.metric.name(),
                ch.expect,
                fmt_check(ch),
                fmt_p(ch.p_value),
                ch.n.0,
                ch.n.1,
                ch.verdict
            );
        }
        let _ = writeln!(w);
        let _ = write!(w, "**Verdict: {}.**", a.verdict);
        if let Some(r) = &recheck {
            let _ = write!(
                w,
                " With {} trials per point: {}.",
                more.unwrap_or(0),
                r[i].verdict
            );
        }
        let _ = writeln!(w);
        if a.verdict != Verdict::Reproduced {
            let why = reason(c, &cx);
            if !why.is_empty() {
                let _ = writeln!(w, "\n*Why it may differ:* {why}");
            }
        }
        let _ = writeln!(w, "\n*Model choices that could move it:* {}\n", c.moved_by);
    }

    // The thesis's explanations.
    let _ = writeln!(w, "## The thesis's explanations, measured\n");
    let _ = writeln!(
        w,
        "The thesis explains the effects of k with hypotheses it calls untested (§4.2.1, \
         §5.2). Every trial records what they turn on. At 15 robots and 56 goals (Experiment \
         2, means over its trials):\n"
    );
    let _ = writeln!(w, "| k | refusals per mission | of peers with counter 0 | by robots that had finished | first refusal (step) | RGCs for subgoals | subgoals added per robot |");
    let _ = writeln!(w, "|---|---|---|---|---|---|---|");
    for k in [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0] {
        let e = explanations(&samples, &cx.point(15, 56, Some(kf(k))));
        let _ = writeln!(
            w,
            "| {k} | {} | {} | {} | {} | {} | {} |",
            opt(e.refusals, Metric::Messages),
            pct(e.at_zero),
            pct(e.when_finished),
            opt(e.first_refusal, Metric::MissionTime),
            pct(e.subgoal_rgc),
            opt(e.subgoals_added, Metric::MeanSubgoalsAdded)
        );
    }
    let _ = writeln!(
        w,
        "\n- **The initial 0 threshold and lock-out** (§4.2.1, §2.7.9): the share of refusals \
         aimed at peers whose counter was 0 measures how much of the refusing is the zero \
         threshold rather than k.\n\
         - **The \"for free\" period** (§4.2.1) ends at a robot's first refusal; the step it \
         comes at is the length of the free period.\n\
         - **\"I'm alright Jack\"** (§4.2.1): refusals by robots that had finished their own \
         goals.\n\
         - **Requests for subgoals** (§5.2): the thesis explains the [1.5, 2] asymmetry by \
         \"robots spending the majority of the mission time requesting subgoals\". Under the \
         literal rule an RGC always asks for the robot's first goal, which is always \
         auto-rooted (docs/MODEL.md, \"What an RGC asks for\"). So RGCs for subgoals are 0 by \
         construction, and routes from subgoals are asked for by CM instead. The hypothesis \
         cannot hold in the literal model.\n"
    );

    if let Some(pr) = &input.policies {
        policy_section(w, pr);
    }
    if let Some(sr) = &input.sensitivity {
        sensitivity_section(w, sr);
    }
    if let Some(lr) = &input.large_teams {
        large_teams_section(w, lr);
    }

    let _ = writeln!(w, "## Choices that could move the results\n");
    let _ = writeln!(
        w,
        "Every decision the thesis leaves open is in `docs/MODEL.md` with its reason. These \
         are the ones the results above turn on:\n\n\
         - **Who credits an answer** (\"Who credits an answer\"): the literal reading, where \
         only the requester credits, against \"overheard\", where every robot that hears the \
         rRGC does. The policy comparison measures both.\n\
         - **What an RGC asks for, and when** (\"What an RGC asks for, and when\"): an RGC \
         asks for the first goal at every arrival, so helpful robots are credited again and \
         again.\n\
         - **The goal order** (\"The goal list\", \"Goal order\"): every robot has the same \
         order, so the whole team asks for the same first goal at the same time.\n\
         - **Map contribution** (\"Map contribution\"): which routes count.\n\
         - **The chunk limit M** and **the testbed** (\"The chunk limit M\", \
         `docs/testbed-format.md`): they set how many walks become routes and how long \
         missions take.\n"
    );
    let _ = writeln!(w, "## Reproduce this report\n");
    let _ = writeln!(
        w,
        "```sh\n\
         cargo run --release -- reproduce                # this folder, its subfolders and this report\n\
         cargo run --release -- reproduce --thesis-only  # the thesis's design alone\n\
         cargo run --release -- report results/reproduce # rewrite this report from the folder\n\
         ```\n\n\
         The subfolders are `recheck/` (the thesis's design with more trials, the first {} of \
         each point being the very trials above), `policies/` (`experiments/policies.json`), \
         `sensitivity/` (`experiments/sensitivity.json`) and `large-teams/` \
         (`experiments/large-teams.json`). Each is an ordinary result folder with its own \
         tables, figures and manifest.\n",
        m.plan.trials
    );
    out
}

/// The PNG a figure is drawn to, beside its table.
pub fn picture(f: &crate::experiment::Figure) -> String {
    f.file_name().replace(".csv", ".png")
}

/// How the effects of k at 0.5 and 2 move with the chunk limit and the goal order.
fn sensitivity_section(w: &mut String, sr: &RunData<'_>) {
    let samples = Samples::new(sr.records, sr.manifest.include_censored);
    let plan = &sr.manifest.plan;
    let Some(base) = plan
        .points
        .iter()
        .find(|p| p.sharing && p.k == Some(K::Infinite))
    else {
        return;
    };
    let mut variants: Vec<(usize, crate::mission::GoalOrder)> = Vec::new();
    for p in &plan.points {
        if !variants.contains(&(p.chunk_limit, p.goal_order)) {
            variants.push((p.chunk_limit, p.goal_order));
        }
    }
    let _ = writeln!(w, "## Sensitivity to the chunk limit and the goal order\n");
    let _ = writeln!(
        w,
        "`experiments/sensitivity.json` ({} trials per point, folder `{}`) repeats \
         Experiment 2's comparison at k = 0.5 and k = 2 for other values of two choices the \
         thesis leaves open: the chunk limit M, and whether every robot lists its goals in \
         the same order. The increase over k = ∞ at each, with its 90% interval:\n",
        plan.trials, sr.folder
    );
    let _ = writeln!(w, "| M | goal order | map contribution, k = 0.5 | map contribution, k = 2 | mission time, k = 0.5 | mission time, k = 2 |");
    let _ = writeln!(w, "|---|---|---|---|---|---|");
    for (m, order) in variants {
        let mut b = base.clone();
        b.chunk_limit = m;
        b.goal_order = order;
        let cx = Context::new(&samples, b, plan.test);
        let cell = |k: f64, metric| fmt_check(&cx.increase(15, 56, k, metric, Expect::Rise));
        let _ = writeln!(
            w,
            "| {m} | {} | {} | {} | {} | {} |",
            order.name(),
            cell(0.5, MC),
            cell(2.0, MC),
            cell(0.5, TIME),
            cell(2.0, TIME)
        );
    }
    let _ = writeln!(
        w,
        "\nWhere k = 2 raises both measures about as much as k = 0.5, the zero-counter \
         lock-out, not k, sets the effect; where k = 2's increases vanish, the thesis's graded \
         effect of k appears.\n"
    );
    for f in &plan.figures {
        let _ = writeln!(
            w,
            "![Figure {}: {}]({}/{})\n",
            f.id,
            f.caption,
            sr.folder,
            picture(f)
        );
    }
}

/// Experiment 4's question at team sizes the thesis could not run.
fn large_teams_section(w: &mut String, lr: &RunData<'_>) {
    let samples = Samples::new(lr.records, lr.manifest.include_censored);
    let plan = &lr.manifest.plan;
    let Some(base) = plan
        .points
        .iter()
        .find(|p| p.sharing && p.k == Some(K::Infinite))
    else {
        return;
    };
    let mut robots: Vec<usize> = plan.points.iter().map(|p| p.robots).collect();
    robots.sort_unstable();
    robots.dedup();
    let testbed = lr.manifest.testbeds.first().map_or(String::new(), |t| {
        format!("{} ({} x {})", t.name, t.width, t.height)
    });
    let _ = writeln!(w, "## Larger teams on a larger testbed\n");
    let _ = writeln!(
        w,
        "`experiments/large-teams.json` ({} trials per point, folder `{}`) asks \
         Experiment 4's question at team sizes the thesis could not run, on testbed {}. The \
         increase over k = ∞ with its 90% interval:\n",
        plan.trials, lr.folder, testbed
    );
    let _ = writeln!(w, "| robots | map contribution, k = 0.5 | map contribution, k = 2 | mission time, k = 0.5 | mission time, k = 2 |");
    let _ = writeln!(w, "|---|---|---|---|---|");
    let cx = Context::new(&samples, base.clone(), plan.test);
    for r in robots {
        let cell = |k: f64, metric| fmt_check(&cx.increase(r, base.goals, k, metric, Expect::Rise));
        let _ = writeln!(
            w,
            "| {r} | {} | {} | {} | {} |",
            cell(0.5, MC),
            cell(2.0, MC),
            cell(0.5, TIME),
            cell(2.0, TIME)
        );
    }
    let _ = writeln!(w);
    for f in &plan.figures {
        let _ = writeln!(
            w,
            "![Figure {}: {}]({}/{})\n",
            f.id,
            f.caption,
            lr.folder,
            picture(f)
        );
    }
}

fn policy_section(w: &mut String, pr: &RunData<'_>) {
    let samples = Samples::new(pr.records, pr.manifest.include_censored);
    let plan = &pr.manifest.plan;
    let Some(base) = base_point(plan) else {
        return;
    };
    let mut variants: Vec<(PolicyKind, Option<Credit>)> = Vec::new();
    for p in &plan.points {
        if p.sharing && p.k != Some(K::Infinite) && !variants.contains(&(p.policy, p.credit)) {
            variants.push((p.policy, p.credit));
        }
    }
    let _ = writeln!(w, "## Co-operation policies\n");
    let _ = writeln!(
        w,
        "Chapter 5 asks how the local approximation compares with the global rules it \
         approximates (§3.1), and proposes a probabilistic decision (§5.2). Neither was tried \
         in the thesis. `experiments/policies.json` runs Experiment 2's k sweep under each \
         ({} trials per point, folder `{}`), against plain sharing. The Experiment 2 claims \
         under each policy and credit reading:\n",
        plan.trials, pr.folder
    );
    let _ = write!(w, "| policy | credit |");
    for c in k_claims() {
        let _ = write!(w, " claim {} |", c.id);
    }
    let _ = writeln!(w);
    let _ = write!(w, "|---|---|");
    for _ in k_claims() {
        let _ = write!(w, "---|");
    }
    let _ = writeln!(w);
    for &(policy, credit) in &variants {
        let cx = Context::new(&samples, base.clone(), plan.test).under(policy, credit);
        let _ = write!(
            w,
            "| {}{} | {} |",
            policy.name(),
            if policy == PolicyKind::Local && credit == Some(Credit::Own) {
                " (the thesis's)"
            } else {
                ""
            },
            credit.map_or("–", |c| c.name())
        );
        for c in k_claims() {
            let _ = write!(w, " {} |", c.assess(&cx).verdict);
        }
        let _ = writeln!(w);
    }
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "The measures of the thesis's explanations at k = 0.5 and k = 2 under each:\n"
    );
    let _ = writeln!(w, "| policy | credit | k | refusals per mission | of peers with counter 0 | by finished robots | first refusal (step) |");
    let _ = writeln!(w, "|---|---|---|---|---|---|---|");
    for &(policy, credit) in &variants {
        let cx = Context::new(&samples, base.clone(), plan.test).under(policy, credit);
        for k in [0.5, 2.0] {
            let e = explanations(&samples, &cx.point(15, 56, Some(kf(k))));
            let _ = writeln!(
                w,
                "| {} | {} | {k} | {} | {} | {} | {} |",
                policy.name(),
                credit.map_or("–", |c| c.name()),
                opt(e.refusals, Metric::Messages),
                pct(e.at_zero),
                pct(e.when_finished),
                opt(e.first_refusal, Metric::MissionTime)
            );
        }
    }
    let _ = writeln!(w);
    for f in &plan.figures {
        let _ = writeln!(
            w,
            "![Figure {}: {}]({}/{})\n",
            f.id,
            f.caption,
            pr.folder,
            picture(f)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::{Experiment, Overrides};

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
        let parts: Vec<Experiment> = crate::experiment::BUILT_IN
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
