//! The thesis's explanations of its effects of k, measured in the trials, and why a claim that did not come out may differ.

use std::fmt::{self, Write as _};

use super::numbers::{count, fmt_check, pct, two};
use crate::analysis::claims::{kf, Assessment, Claim, Context, Expect, Verdict, MC, TIME};
use crate::experiments::tables::Samples;
use crate::experiments::{Metric, Point};
use crate::model::policy::K;
use crate::stats;

/// The measures of the thesis's explanations at one point.
pub(super) struct Explanations {
    pub(super) refusals: Option<f64>,
    pub(super) at_zero: Option<f64>,
    pub(super) when_finished: Option<f64>,
    pub(super) first_refusal: Option<f64>,
    pub(super) subgoal_rgc: Option<f64>,
    pub(super) subgoals_added: Option<f64>,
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
    }
}

/// The lock-out explanation of a claim about k that did not come out, stated only when
/// the trials bear it out: k = 2 still raises `metric` significantly, and most of its
/// refusals are of peers whose counter is still 0.
fn lock_out(cx: &Context<'_>, metric: Metric) -> Option<String> {
    let base = cx.point(15, 56, Some(K::Infinite));
    let at2 = cx.increase(base.robots, base.goals, 2.0, metric, Expect::Rise);
    let at05 = cx.increase(base.robots, base.goals, 0.5, metric, Expect::Rise);
    let share = explanations(
        cx.samples(),
        &cx.point(base.robots, base.goals, Some(kf(2.0))),
    )
    .at_zero?;
    let rises = at2.interval.is_some_and(|i| i.low > 0.0);
    (rises && share >= 0.5).then(|| {
        format!(
            "At k = 2 the increase in {} is {}, against {} at k = 0.5, and {} of the \
             refusals that withheld a route at k = 2 were of peers whose counter was still 0. \
             Under the literal rule (§3.3.5) such a peer is ignored by every finite k as soon \
             as the responder has itself been helped (k · 0 < E(c)). So k = 2 withholds routes \
             from most peers, much as k = 0.5 does.",
            metric.label(),
            fmt_check(&at2),
            fmt_check(&at05),
            pct(Some(share))
        )
    })
}

/// Why a claim that did not come out may differ: what failed, in numbers, and what the
/// trials say about the likeliest cause.
pub(super) fn reason(claim: &Claim, a: &Assessment, cx: &Context<'_>) -> String {
    let failing: Vec<String> = a
        .checks
        .iter()
        .filter(|c| c.verdict != Verdict::Reproduced)
        .take(3)
        .map(|c| format!("{} {} ({})", c.label, fmt_check(c), c.verdict))
        .collect();
    let mut why = format!(
        "{} of {} checks do not hold, e.g. {}.",
        a.checks
            .iter()
            .filter(|c| c.verdict != Verdict::Reproduced)
            .count(),
        a.checks.len(),
        failing.join("; ")
    );
    let samples = cx.samples();
    let extra = match claim.id {
        2 => {
            let none = cx.point(15, 56, None);
            let shared = cx.point(15, 56, Some(K::Infinite));
            let m = |p: &Point, metric| stats::mean(&samples.values(p, metric).0);
            let (mc_n, mc_s) = (m(&none, MC), m(&shared, MC));
            let (r_n, r_s) = (
                m(&none, Metric::MeanRoutesByExperience),
                m(&shared, Metric::MeanRoutesByExperience),
            );
            let relative = mc_n.zip(mc_s).map(|(n, s)| (s - n) / n);
            Some(format!(
                "At 56 goals sharing cuts the routes each robot learns by experience from {} to \
                 {}, more than it cuts the routes by which robots find their goals ({} to {}), \
                 so the share of goal-ending routes rises. Read instead as the relative change \
                 in map contribution, sharing lowers it by {} at 56 goals. Which of the two the \
                 thesis's Figure 1.2 plotted, its text does not say.",
                two(r_n),
                two(r_s),
                two(mc_n),
                two(mc_s),
                relative.map_or("–".to_string(), |x| format!("{:.0}%", -100.0 * x))
            ))
        }
        4 | 9 | 12 | 13 => lock_out(cx, MC),
        6 | 7 | 11 => lock_out(cx, TIME),
        10 => {
            let b = stats::mean(&samples.values(&cx.point(15, 8, Some(K::Infinite)), TIME).0);
            Some(format!(
                "The claim turns on absolute steps, which depend on the testbed's layout and on \
                 the chunk limit M, neither of which the thesis gives (our testbed is redrawn). \
                 The k = ∞ missions here take {} steps at 8 goals.",
                count(b)
            ))
        }
        _ => None,
    };
    if let Some(extra) = extra {
        why.push(' ');
        why.push_str(&extra);
    }
    why
}

pub(super) fn explained(w: &mut String, cx: &Context<'_>) -> fmt::Result {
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
    for k in [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0] {
        let e = explanations(cx.samples(), &cx.point(15, 56, Some(kf(k))));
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
         (docs/MODEL.md, \"What an RGC asks for\"), so RGCs for subgoals are 0 by \
         construction: routes from subgoals are asked for by CM instead. The literal model \
         cannot test this hypothesis as the thesis states it.\n"
    )?;
    Ok(())
}
