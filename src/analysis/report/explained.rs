//! The thesis's explanations of its effects of k, measured in the trials, and why a claim that did not come out may differ.

use std::fmt::{self, Write as _};

use super::numbers::{count, fmt_check, fmt_num, pct, plural, thousands, two};
use crate::analysis::claims::{kf, Assessment, Check, Compared, Context, Expect, Verdict};
use crate::experiments::tables::Samples;
use crate::experiments::{Metric, Point};
use crate::model::policy::K;
use crate::stats;

const MC: Metric = Metric::MeanMapContribution;
const TIME: Metric = Metric::MissionTime;

/// The measures of the thesis's explanations at one point.
pub(super) struct Explanations {
    pub(super) refusals: Option<f64>,
    pub(super) at_zero: Option<f64>,
    pub(super) when_finished: Option<f64>,
    pub(super) first_refusal: Option<f64>,
    pub(super) subgoal_rgc: Option<f64>,
    pub(super) subgoals_added: Option<f64>,
    /// RGCs held back under a global rule, which refuses nothing but abstains.
    pub(super) abstentions: Option<f64>,
}

pub(super) fn explanations(samples: &Samples<'_>, p: &Point) -> Explanations {
    let m = |metric| stats::mean(&samples.values(p, metric).0);
    Explanations {
        refusals: m(Metric::Refusals),
        at_zero: m(Metric::RefusalShareAtZero),
        when_finished: m(Metric::RefusalShareWhenFinished),
        first_refusal: m(Metric::MeanFirstRefusal),
        subgoal_rgc: m(Metric::RgcSubgoalShare),
        subgoals_added: m(Metric::MeanSubgoalsAdded),
        abstentions: m(Metric::Abstentions),
    }
}

/// The finite k of a point, if it has one.
fn finite_k(p: &Point) -> Option<f64> {
    match p.k {
        Some(K::Finite(k)) if p.sharing => Some(k),
        _ => None,
    }
}

/// The point of a failed check at which the zero-counter lock-out is suspected: the one
/// with the larger finite k (for an increase over k = ∞, the treatment; for a growth,
/// the point it grows to), if the failure shows that point doing more than claimed: a
/// rise where none was claimed, or a higher k doing as much as a lower one.
fn suspect(c: &Check) -> Option<&Point> {
    let (points, applies): (Vec<&Point>, bool) = match &c.compared {
        Compared::Difference {
            treatment,
            baseline,
        } if finite_k(baseline).is_some() => (vec![treatment, baseline], c.judged == Expect::Rise),
        Compared::Difference { treatment, .. } => (vec![treatment], more_than_none(c)),
        Compared::Growth { to, from } => (vec![&from.0, &to.0], more_than_none(c)),
    };
    if !applies {
        return None;
    }
    // `max_by` keeps the last of equals: the growth's `to`.
    points
        .into_iter()
        .filter(|p| finite_k(p).is_some())
        .max_by(|a, b| {
            finite_k(a)
                .unwrap_or(0.0)
                .total_cmp(&finite_k(b).unwrap_or(0.0))
        })
}

/// A rise where the claim expects none.
fn more_than_none(c: &Check) -> bool {
    matches!(c.judged, Expect::NoChange | Expect::NoRise) && c.estimate.is_some_and(|e| e > 0.0)
}

/// The lock-out explanation of a failed check, stated only when the trials bear it out:
/// at the suspect point (k of 1.5 or more, where the thesis expects little effect) k
/// still raises the check's measure significantly over k = ∞, and most of its refusals
/// are of peers whose counter is still 0.
fn lock_out(cx: &Context<'_>, c: &Check) -> Option<String> {
    let p = suspect(c)?;
    let k = finite_k(p).filter(|&k| k >= 1.5)?;
    let at_k = cx.increase(p.robots, p.goals, k, c.metric, Expect::Rise);
    let at05 = cx.increase(p.robots, p.goals, 0.5, c.metric, Expect::Rise);
    let share = explanations(cx.samples(), p).at_zero?;
    let rises = at_k.interval.is_some_and(|i| i.low > 0.0);
    (rises && share >= 0.5).then(|| {
        format!(
            "With {} robots, {} goals and k = {k} the increase in {} over k = ∞ is {}, against \
             {} at k = 0.5, and {} of the refusals that withheld a route there were of peers \
             whose counter was still 0. Under the literal rule (§3.3.5) such a peer is ignored \
             by every finite k as soon as the responder has itself been helped (k · 0 < E(c)). \
             So k = {k} withholds routes from most peers, much as k = 0.5 does.",
            p.robots,
            p.goals,
            c.metric.label(),
            fmt_check(&at_k),
            fmt_check(&at05),
            pct(Some(share))
        )
    })
}

/// The percentage of Figure 1.2 against its parts, at the failed check's goal count.
fn percentage(cx: &Context<'_>, c: &Check) -> Option<String> {
    let Compared::Difference { treatment, .. } = &c.compared else {
        return None;
    };
    let goals = treatment.goals;
    let none = cx.point(treatment.robots, goals, None);
    let shared = cx.point(treatment.robots, goals, Some(K::Infinite));
    let samples = cx.samples();
    let m = |p: &Point, metric| stats::mean(&samples.values(p, metric).0);
    let (mc_n, mc_s) = (m(&none, MC), m(&shared, MC));
    let (r_n, r_s) = (
        m(&none, Metric::MeanRoutesByExperience),
        m(&shared, Metric::MeanRoutesByExperience),
    );
    let relative = mc_n.zip(mc_s).map(|(n, s)| (s - n) / n);
    Some(format!(
        "At {goals} goals sharing cuts the routes each robot learns by experience from {} to \
         {}, more than it cuts the routes by which robots find their goals ({} to {}), so the \
         share of goal-ending routes rises. Read instead as the relative change in map \
         contribution, sharing lowers it by {} at {goals} goals. Which of the two the thesis's \
         Figure 1.2 plotted, its text does not say.",
        two(r_n),
        two(r_s),
        two(mc_n),
        two(mc_s),
        relative.map_or("–".to_string(), |x| format!("{:.0}%", -100.0 * x))
    ))
}

/// Why a claim of absolute steps may differ, with the failed check's own baseline.
fn absolute(cx: &Context<'_>, c: &Check, v: f64) -> Option<String> {
    let Compared::Difference { baseline, .. } = &c.compared else {
        return None;
    };
    let b = stats::mean(&cx.samples().values(baseline, TIME).0);
    Some(format!(
        "The claim turns on absolute steps ({} at least), which depend on the testbed's layout \
         and on the chunk limit M, neither of which the thesis gives (our testbed is redrawn). \
         At {} the baseline missions take {} steps and the increase is {}.",
        thousands(v),
        c.label,
        count(b),
        fmt_check(c)
    ))
}

/// What the failed check says on its own (its numbers are listed just before): the
/// effect the other way, too small, or significant where none was claimed; or, for an
/// inconclusive one, an interval too wide to tell.
fn plainly(c: &Check) -> String {
    let delta = fmt_num(c.delta, c.metric);
    let n = if c.n.0 == c.n.1 {
        format!("{} trials a side", c.n.0)
    } else {
        format!("{} and {} trials", c.n.0, c.n.1)
    };
    let Some(i) = c.interval else {
        return format!("{}: too few trials for an interval.", c.label);
    };
    let small = i.low >= -c.delta && i.high <= c.delta;
    let what = match (c.verdict, c.judged) {
        (Verdict::NotReproduced, Expect::Rise | Expect::Fall) if small => format!(
            "the change lies within ±δ = {delta}, smaller than the smallest effect that \
             matters here"
        ),
        (Verdict::NotReproduced, Expect::Rise | Expect::Fall) => {
            "the change goes the other way".to_string()
        }
        (Verdict::NotReproduced, Expect::AtLeast(v)) => {
            format!(
                "the increase is below {} throughout its interval",
                fmt_num(v, c.metric)
            )
        }
        (Verdict::NotReproduced, Expect::NoRise) => format!(
            "the rise exceeds δ = {delta} throughout its interval, where the claim expects {}",
            c.expect
        ),
        (Verdict::NotReproduced, _) => format!(
            "the change lies beyond ±δ = {delta} throughout its interval, where the claim \
             expects {}",
            c.expect
        ),
        (_, Expect::AtLeast(v)) => format!(
            "the interval holds {}, so it is too wide to tell with {n}",
            fmt_num(v, c.metric)
        ),
        (_, Expect::NoRise) => format!(
            "the interval reaches above δ = {delta} without lying above it, so it is too wide \
             to tell with {n}"
        ),
        (_, Expect::NoChange) => format!(
            "the interval reaches beyond ±δ = {delta} without lying beyond it, so it is too \
             wide to tell with {n}"
        ),
        _ => format!(
            "the interval holds 0 and reaches beyond ±δ = {delta}, so it is too wide to tell \
             with {n}"
        ),
    };
    match c.compared {
        Compared::Growth { .. } => format!("For {}, {what}.", c.label),
        Compared::Difference { .. } => format!("At {}, {what}.", c.label),
    }
}

/// Why a claim that did not come out may differ: the checks that failed, in numbers,
/// and what the trials say about the likeliest cause of the one that decided it.
pub(super) fn reason(a: &Assessment, cx: &Context<'_>) -> String {
    let failing: Vec<&Check> = a
        .checks
        .iter()
        .filter(|c| c.verdict != Verdict::Reproduced)
        .collect();
    let listed: Vec<String> = failing
        .iter()
        .take(3)
        .map(|c| format!("{} {} ({})", c.label, fmt_check(c), c.verdict))
        .collect();
    let m = a.checks.len();
    let mut why = format!(
        "{} of {m} {} {}: {}{}.",
        failing.len(),
        plural(m, "check", "checks"),
        plural(failing.len(), "does not hold", "do not hold"),
        if failing.len() > 3 { "e.g. " } else { "" },
        listed.join("; ")
    );
    let decisive = failing
        .iter()
        .find(|c| c.verdict == Verdict::NotReproduced)
        .or_else(|| failing.first());
    if let Some(c) = decisive {
        let specific = match (c.verdict, c.judged) {
            (Verdict::NotReproduced, Expect::Fall)
                if c.metric == Metric::MapContributionPercent =>
            {
                percentage(cx, c)
            }
            (Verdict::NotReproduced, Expect::AtLeast(v)) if c.metric == TIME => absolute(cx, c, v),
            (Verdict::NotReproduced, _) => lock_out(cx, c),
            _ => None,
        };
        why.push(' ');
        why.push_str(&specific.unwrap_or_else(|| plainly(c)));
    }
    why
}

pub(super) fn explained(w: &mut String, cx: &Context<'_>) -> fmt::Result {
    let points: Vec<(f64, Point)> = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0]
        .into_iter()
        .map(|k| (k, cx.point(15, 56, Some(kf(k)))))
        .filter(|(_, p)| !cx.samples().trials(p).is_empty())
        .collect();
    if points.is_empty() {
        return Ok(());
    }
    writeln!(w, "## The thesis's explanations, measured\n")?;
    writeln!(
        w,
        "The thesis explains the effects of k with hypotheses it calls untested (§4.2.1, \
         §5.2). Every trial records what they turn on. At 15 robots and 56 goals (Experiment \
         2, means over its trials):\n"
    )?;
    writeln!(
        w,
        "| k | refusals per mission | of peers with counter 0 | by robots that had finished | \
         first refusal (step) | RGCs for subgoals | subgoals added per robot |\n\
         |---|---|---|---|---|---|---|"
    )?;
    for (k, p) in &points {
        let e = explanations(cx.samples(), p);
        writeln!(
            w,
            "| {k} | {} | {} | {} | {} | {} | {} |",
            count(e.refusals),
            pct(e.at_zero),
            pct(e.when_finished),
            count(e.first_refusal),
            pct(e.subgoal_rgc),
            two(e.subgoals_added)
        )?;
    }
    writeln!(
        w,
        "\nA refusal is an RGC a peer ignored while it held a route it could have offered.\n\n\
         - **The initial 0 threshold and lock-out** (§4.2.1, §2.7.9): the share of refusals \
         aimed at peers whose counter was 0 measures how much of the refusing is the zero \
         threshold rather than k.\n\
         - **The \"for free\" period** (§4.2.1) ends at a robot's first refusal; the step it \
         comes at is the length of the free period.\n\
         - **\"I'm alright Jack\"** (§4.2.1): refusals by robots that had finished their own \
         goals.\n\
         - **Requests for subgoals** (§5.2): the thesis explains the [1.5, 2] asymmetry by \
         \"robots spending the majority of the mission time requesting subgoals\". Under the \
         literal rule an RGC asks for the robot's first goal, which is always auto-rooted \
         (docs/MODEL.md, \"What an RGC asks for, and when\"), so RGCs for subgoals are 0 by \
         construction: routes from subgoals are asked for by CM instead. The literal model \
         cannot test this hypothesis as the thesis states it.\n"
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::claims::ClaimSet;
    use crate::analysis::report::tests::thesis_plan;
    use crate::experiments::trials::TrialRecord;
    use crate::stats::TTest;

    /// Ten trials at each of k = ∞, 0.5 and 2 (15 robots, 56 goals): map contribution
    /// 10, 14 and 13 on average, each with the same spread; at k = 2, 9 of every 10
    /// refusals are of peers whose counter is 0.
    fn records() -> Vec<TrialRecord> {
        let set = ClaimSet::thesis();
        let plan = thesis_plan();
        let base = set.base_point(&plan.points).unwrap().clone();
        let samples = crate::experiments::tables::Samples::new(&[], false);
        let cx = Context::new(&samples, base, TTest::Welch);
        let mut out = Vec::new();
        for (k, mc) in [(None, 10.0), (Some(0.5), 14.0), (Some(2.0), 13.0)] {
            let p = cx.point(15, 56, Some(k.map_or(K::Infinite, kf)));
            for trial in 0..10u32 {
                let noise = 0.3 * (trial as f64 - 4.5);
                out.push(TrialRecord {
                    mean_map_contribution: mc + noise,
                    mission_time: Some(50_000),
                    refusals_at_zero: if k == Some(2.0) { 9 } else { 0 },
                    refusals_above_zero: 1,
                    ..TrialRecord::blank(&p, trial, 0)
                });
            }
        }
        out
    }

    /// The reason for `claims` (a claims file's `claims` array) on [`records`].
    fn reason_of(claims: &str) -> String {
        let set = ClaimSet::parse(
            "t.json",
            &format!(
                r#"{{"base": {{"robots": 15, "goals": 56, "k": "inf"}}, "claims": [{claims}]}}"#
            ),
        )
        .unwrap();
        let records = records();
        let samples = crate::experiments::tables::Samples::new(&records, false);
        let plan = thesis_plan();
        let base = set.base_point(&plan.points).unwrap().clone();
        let cx = Context::new(&samples, base, TTest::Welch);
        let a = cx.assess(&set.claims[0]);
        assert_ne!(a.verdict, Verdict::Reproduced, "{:?}", a.checks);
        reason(&a, &cx)
    }

    fn claim(tests: &str) -> String {
        format!(
            r#"{{"id": 1, "experiment": 2, "section": "4.2.1", "summary": "s", "quote": "q",
            "confidence": 0.9, "tests": [{tests}]}}"#
        )
    }

    #[test]
    fn the_lock_out_is_named_at_the_failing_point() {
        let text = reason_of(&claim(
            r#"{"metric": "mean_map_contribution", "expect": "no change", "at": {"k": [2]}}"#,
        ));
        assert_eq!(
            text,
            "1 of 1 check does not hold: k=2 +3.00 [+2.30, +3.70] (not reproduced). With 15 \
             robots, 56 goals and k = 2 the increase in map contribution (routes per robot) over \
             k = ∞ is +3.00 [+2.30, +3.70], against +4.00 [+3.30, +4.70] at k = 0.5, and 90% of \
             the refusals that withheld a route there were of peers whose counter was still 0. \
             Under the literal rule (§3.3.5) such a peer is ignored by every finite k as soon as \
             the responder has itself been helped (k · 0 < E(c)). So k = 2 withholds routes from \
             most peers, much as k = 0.5 does."
        );
    }

    #[test]
    fn a_difference_the_lock_out_cannot_explain_is_stated_plainly() {
        // k = 0.5 above k = 2 is a graded effect of k, not k = 2 acting like k = 0.5.
        let text = reason_of(&claim(
            r#"{"metric": "mean_map_contribution", "expect": "no change", "at": {"k": [0.5]},
            "against": {"k": [2]}}"#,
        ));
        assert_eq!(
            text,
            "1 of 1 check does not hold: k=0.5 − k=2 +1.00 [+0.30, +1.70] (inconclusive). At \
             k=0.5 − k=2, the interval reaches beyond ±δ = 1.00 without lying beyond it, so it \
             is too wide to tell with 10 trials a side."
        );
        // Two checks, one holding: singular verbs, and the failing one named.
        let text = reason_of(&claim(
            r#"{"metric": "mean_map_contribution", "expect": "rise", "at": {"k": [0.5]}},
            {"metric": "mean_map_contribution", "expect": "rise of at least", "value": 5,
            "at": {"k": [0.5]}}"#,
        ));
        assert_eq!(
            text,
            "1 of 2 checks does not hold: k=0.5 +4.00 [+3.30, +4.70] (not reproduced). At \
             k=0.5, the increase is below 5.00 throughout its interval."
        );
        // A growth too wide to tell at 95%: +1.00 with p = 0.09.
        let text = reason_of(
            &claim(
                r#"{"metric": "mean_map_contribution", "expect": "grows", "steps": [
                {"from": {"k": 2}, "to": {"k": 0.5}}]}"#,
            )
            .replace("0.9,", "0.95,"),
        );
        assert!(
            text.ends_with(
                "For k=2 → k=0.5, the interval holds 0 and reaches beyond ±δ = 1.00, so it is \
                 too wide to tell with 10 trials a side."
            ),
            "{text}"
        );
    }
}
