//! The report's sections on the runs beyond the thesis's design: the co-operation policies, the sensitivity sweep and the larger teams.

use std::fmt::{self, Write as _};

use super::explained::explanations;
use super::numbers::{count, fmt_check, pct};
use super::{picture, RunData};
use crate::analysis::claims::{base_point, k_claims, kf, ClaimSet, Context, Expect};
use crate::experiments::{Metric, Point};
use crate::model::mission::GoalOrder;
use crate::model::policy::{Credit, PolicyKind, K};

/// The distinct (policy, credit) variants of a plan's points with finite k.
fn variants(points: &[Point]) -> Vec<(PolicyKind, Option<Credit>)> {
    let mut out = Vec::new();
    for p in points {
        if p.sharing && p.k != Some(K::Infinite) && !out.contains(&(p.policy, p.credit)) {
            out.push((p.policy, p.credit));
        }
    }
    out
}

pub(super) fn links(w: &mut String, run: &RunData<'_>) -> fmt::Result {
    for f in &run.manifest.plan.figures {
        writeln!(
            w,
            "![Figure {}: {}]({}/{})\n",
            f.id,
            f.caption,
            run.folder,
            picture(f)
        )?;
    }
    Ok(())
}

const MC: Metric = Metric::MeanMapContribution;
const TIME: Metric = Metric::MissionTime;

pub(super) fn policies(w: &mut String, pr: &RunData<'_>, set: &ClaimSet) -> fmt::Result {
    let samples = pr.samples();
    let plan = &pr.manifest.plan;
    let Some(base) = base_point(plan) else {
        return Ok(());
    };
    let variants = variants(&plan.points);
    writeln!(w, "## Co-operation policies\n")?;
    writeln!(
        w,
        "Chapter 5 asks how the local approximation compares with the global rules it \
         approximates (§3.1), and proposes a probabilistic decision (§5.2). Neither was tried \
         in the thesis. `experiments/policies.json` runs Experiment 2's k sweep under each \
         ({} trials per point, folder `{}`), against plain sharing. The Experiment 2 claims \
         under each policy and credit rule:\n",
        plan.trials, pr.folder
    )?;
    write!(w, "| policy | credit |")?;
    for c in k_claims(set) {
        write!(w, " claim {} |", c.id)?;
    }
    write!(w, "\n|---|---|")?;
    for _ in k_claims(set) {
        write!(w, "---|")?;
    }
    writeln!(w)?;
    for &(policy, credit) in &variants {
        let cx = Context::new(&samples, base.clone(), plan.test).under(policy, credit);
        let thesis = policy == PolicyKind::Local && credit == Some(Credit::Own);
        write!(
            w,
            "| {}{} | {} |",
            policy.name(),
            if thesis { " (the thesis's)" } else { "" },
            credit.map_or("–", |c| c.name())
        )?;
        for c in k_claims(set) {
            write!(w, " {} |", cx.assess(c).verdict)?;
        }
        writeln!(w)?;
    }
    writeln!(
        w,
        "\nThe measures of the thesis's explanations at k = 0.5 and k = 2 under each:\n\n\
         | policy | credit | k | refusals per mission | abstentions per mission | of peers \
         with counter 0 | by finished robots | first refusal (step) |\n\
         |---|---|---|---|---|---|---|---|"
    )?;
    for &(policy, credit) in &variants {
        let cx = Context::new(&samples, base.clone(), plan.test).under(policy, credit);
        for k in [0.5, 2.0] {
            let e = explanations(&samples, &cx.point(15, 56, Some(kf(k))));
            writeln!(
                w,
                "| {} | {} | {k} | {} | {} | {} | {} | {} |",
                policy.name(),
                credit.map_or("–", |c| c.name()),
                count(e.refusals),
                count(e.abstentions),
                pct(e.at_zero),
                pct(e.when_finished),
                count(e.first_refusal)
            )?;
        }
    }
    writeln!(
        w,
        "\nUnder the global rules of §3.1 no robot refuses a request: a robot whose count is \
         below k times the team mean abstains from asking. Their refusals are 0, and their \
         abstentions carry the effect of k.\n"
    )?;
    links(w, pr)?;
    Ok(())
}

/// The increase over k = ∞ at k = 0.5 and k = 2, in both measures, for one base point.
fn increases_row(cx: &Context<'_>, p: &Point) -> String {
    let cell = |k: f64, metric| fmt_check(&cx.increase(p.robots, p.goals, k, metric, Expect::Rise));
    format!(
        "{} | {} | {} | {}",
        cell(0.5, MC),
        cell(2.0, MC),
        cell(0.5, TIME),
        cell(2.0, TIME)
    )
}

pub(super) fn sensitivity(w: &mut String, sr: &RunData<'_>) -> fmt::Result {
    let samples = sr.samples();
    let plan = &sr.manifest.plan;
    let Some(base) = sr.plain_sharing() else {
        return Ok(());
    };
    let mut seen: Vec<(usize, GoalOrder)> = Vec::new();
    for p in &plan.points {
        if !seen.contains(&(p.chunk_limit, p.goal_order)) {
            seen.push((p.chunk_limit, p.goal_order));
        }
    }
    writeln!(w, "## Sensitivity to the chunk limit and the goal order\n")?;
    writeln!(
        w,
        "`experiments/sensitivity.json` ({} trials per point, folder `{}`) repeats \
         Experiment 2's comparison at k = 0.5 and k = 2 for other values of two choices the \
         thesis leaves open: the chunk limit M, and whether every robot lists its goals in \
         the same order. The increase over k = ∞ at each, with its 90% interval:\n\n\
         | M | goal order | map contribution, k = 0.5 | map contribution, k = 2 | mission \
         time, k = 0.5 | mission time, k = 2 |\n|---|---|---|---|---|---|",
        plan.trials, sr.folder
    )?;
    for (m, order) in seen {
        let mut b = base.clone();
        b.chunk_limit = m;
        b.goal_order = order;
        let cx = Context::new(&samples, b.clone(), plan.test);
        writeln!(w, "| {m} | {} | {} |", order.name(), increases_row(&cx, &b))?;
    }
    writeln!(
        w,
        "\nWhere k = 2 raises both measures about as much as k = 0.5, the zero-counter \
         lock-out, not k, sets the effect. Where k = 2's increases vanish, the thesis's graded \
         effect of k appears.\n"
    )?;
    links(w, sr)?;
    Ok(())
}

pub(super) fn large_teams(w: &mut String, lr: &RunData<'_>) -> fmt::Result {
    let samples = lr.samples();
    let plan = &lr.manifest.plan;
    let Some(base) = lr.plain_sharing() else {
        return Ok(());
    };
    let mut robots: Vec<usize> = plan.points.iter().map(|p| p.robots).collect();
    robots.sort_unstable();
    robots.dedup();
    let testbed = lr.manifest.testbeds.first().map_or(String::new(), |t| {
        format!(
            "{} ({} × {} cells, {} cues)",
            t.name, t.width, t.height, t.cues
        )
    });
    writeln!(w, "## Larger teams on a larger testbed\n")?;
    writeln!(
        w,
        "`experiments/large-teams.json` ({} trials per point, folder `{}`) asks \
         Experiment 4's question at team sizes the thesis could not run, on testbed {}. The \
         increase over k = ∞ with its 90% interval:\n\n\
         | robots | map contribution, k = 0.5 | map contribution, k = 2 | mission time, \
         k = 0.5 | mission time, k = 2 |\n|---|---|---|---|---|",
        plan.trials, lr.folder, testbed
    )?;
    let cx = Context::new(&samples, base.clone(), plan.test);
    for r in robots {
        let p = Point {
            robots: r,
            ..base.clone()
        };
        writeln!(w, "| {r} | {} |", increases_row(&cx, &p))?;
    }
    writeln!(w)?;
    links(w, lr)?;
    Ok(())
}
