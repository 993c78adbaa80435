//! The report's sections on chapter 5's questions that need no new model: the local approximation on Experiments 3 and 4, the subgoal ratio, and directed search with its claims.

use std::fmt::{self, Write as _};

use super::claimed::family_heading;
use super::numbers::{fmt_difference, pct, thousands, two};
use super::RunData;
use crate::analysis::claims::directed::{self, score};
use crate::analysis::claims::ClaimSet;
use crate::experiments::tables::Samples;
use crate::experiments::{Metric, Param, Plan, Point};
use crate::model::policy::{PolicyKind, K};
use crate::stats;

const TIME: Metric = Metric::MissionTime;
const MC: Metric = Metric::MeanMapContribution;

/// The values of `param` among the points, in plan order, each once.
fn distinct<T: PartialEq>(points: &[Point], value: impl Fn(&Point) -> T) -> Vec<T> {
    let mut out = Vec::new();
    for p in points {
        let v = value(p);
        if !out.contains(&v) {
            out.push(v);
        }
    }
    out
}

/// "+1,234 [+100, +2,000]": `treatment` minus `baseline` in `metric`, with the plan's
/// interval.
fn difference(
    plan: &Plan,
    samples: &Samples<'_>,
    (baseline, treatment): (&Point, &Point),
    metric: Metric,
) -> String {
    let c = stats::compare(
        &samples.values(baseline, metric).0,
        &samples.values(treatment, metric).0,
        plan.confidence,
        plan.test,
    );
    fmt_difference(c.difference, c.interval, metric)
}

/// §5.2's "Experiments 2, 3 and 4 ... could be run using the full global algorithm":
/// each global rule minus the local rule at the same configuration, with the run's
/// confidence interval (a `global-goals` or `global-population` run).
pub(super) fn local_approximation(w: &mut String, run: &RunData<'_>) -> fmt::Result {
    let plan = &run.manifest.plan;
    let samples = run.samples();
    let axis = if distinct(&plan.points, |p| p.robots).len() > 1 {
        Param::Robots
    } else {
        Param::Goals
    };
    let globals = distinct(&plan.points, |p| p.policy);
    let globals: Vec<PolicyKind> = globals
        .into_iter()
        .filter(|&p| p != PolicyKind::Local)
        .collect();
    writeln!(
        w,
        "## The local approximation on Experiment {}\n",
        if axis == Param::Robots { 4 } else { 3 }
    )?;
    writeln!(
        w,
        "§5.2: \"Experiments 2, 3 and 4 in chapter 4 could be run using the full global \
         algorithm described at the beginning of chapter 3. This would quantify the actual \
         effect of the local approximation.\" `{}` ({} trials per point, folder `{}`): each \
         global rule minus the local rule at the same {} and k, with its {} interval \
         (Experiment 2 is in \"Co-operation policies\").\n",
        plan.name,
        plan.trials,
        run.folder,
        axis.name(),
        pct(Some(plan.confidence))
    )?;
    write!(w, "| {} | k |", axis.name())?;
    for g in &globals {
        write!(
            w,
            " {g} − local, mission time | {g} − local, map contribution |",
            g = g.name()
        )?;
    }
    write!(w, "\n|---|---|")?;
    for _ in &globals {
        write!(w, "---|---|")?;
    }
    writeln!(w)?;
    for p in plan.points.iter().filter(|p| p.policy == PolicyKind::Local) {
        write!(
            w,
            "| {} | {} |",
            p.get(axis),
            p.k.map_or("–".to_string(), |k| k.to_string())
        )?;
        for &g in &globals {
            // The global rules take no credit option, so a global point differs from its
            // local baseline in more than the policy: match on what the axes vary.
            let q = plan.points.iter().find(|q| {
                q.policy == g && q.k == p.k && q.goals == p.goals && q.robots == p.robots
            });
            for metric in [TIME, MC] {
                let cell = q.map_or("–".to_string(), |q| {
                    difference(plan, &samples, (p, q), metric)
                });
                write!(w, " {cell} |")?;
            }
        }
        writeln!(w)?;
    }
    writeln!(w)?;
    super::beyond::links(w, run)
}

/// §5.2's subgoal ratio: the share of RGCs asking for a subgoal at each k under each
/// reading of which goal an RGC asks about, beside the mission-time increase over k = ∞
/// (a `subgoals` run).
pub(super) fn subgoal_ratio(w: &mut String, run: &RunData<'_>) -> fmt::Result {
    let plan = &run.manifest.plan;
    let samples = run.samples();
    writeln!(w, "## The subgoal ratio\n")?;
    writeln!(
        w,
        "§5.2: \"It was suggested that the asymmetric effect of k on exploration and \
         exploitation was due to robots spending the majority of the mission time requesting \
         subgoals. Experiments could be done examining the ratios of goals to subgoals for \
         different values of k.\" `{}` ({} trials per point, folder `{}`): the share of RGCs \
         that ask for a subgoal, and the increase in mission time over k = ∞ with its {} \
         interval, under each reading of which goal an RGC asks about (`rgc_goal`).\n\n\
         | rgc_goal | k | subgoal share of RGCs | mission time − k = ∞ |\n|---|---|---|---|",
        plan.name,
        plan.trials,
        run.folder,
        pct(Some(plan.confidence))
    )?;
    for p in plan.points.iter().filter(|p| p.k != Some(K::Infinite)) {
        let base = plan
            .points
            .iter()
            .find(|q| q.k == Some(K::Infinite) && q.rgc_goal == p.rgc_goal);
        let share = stats::mean(&samples.values(p, Metric::RgcSubgoalShare).0);
        let rise = base.map_or("–".to_string(), |b| {
            difference(plan, &samples, (b, p), TIME)
        });
        writeln!(
            w,
            "| {} | {} | {} | {rise} |",
            p.get(Param::RgcGoal),
            p.k.map_or("–".to_string(), |k| k.to_string()),
            pct(share)
        )?;
    }
    writeln!(w)?;
    subgoal_verdict(w, plan, &samples)?;
    super::beyond::links(w, run)
}

/// §5.2's question of the subgoal ratio, answered from the table above: for each reading,
/// the share of RGCs asking for a subgoal at the smallest k, at k = 1.5 and 2 (the
/// asymmetry's two sides) and at the largest k, whether it grows as k falls, and its
/// correlation across the finite k with the mission-time increase over k = ∞.
fn subgoal_verdict(w: &mut String, plan: &Plan, samples: &Samples<'_>) -> fmt::Result {
    writeln!(
        w,
        "Would the subgoal share explain the asymmetry? It would grow as k falls, and rise \
         with the increase in mission time over k = ∞ (a correlation near +1 across the \
         finite k). Means over the trials; the correlation is Pearson's over the points.\n\n\
         | rgc_goal | share at the smallest k | at k = 1.5 | at k = 2 | at the largest k | as k \
         falls | correlation with the mission-time increase |\n|---|---|---|---|---|---|---|"
    )?;
    for reading in distinct(&plan.points, |p| p.rgc_goal) {
        // (k, mean share, mean increase) at each finite k, in plan order.
        let rows: Vec<(f64, Option<f64>, Option<f64>)> = plan
            .points
            .iter()
            .filter(|p| p.rgc_goal == reading)
            .filter_map(|p| match p.k {
                Some(K::Finite(k)) => Some((k, p)),
                _ => None,
            })
            .map(|(k, p)| {
                let share = stats::mean(&samples.values(p, Metric::RgcSubgoalShare).0);
                let base = plan
                    .points
                    .iter()
                    .find(|q| q.k == Some(K::Infinite) && q.rgc_goal == reading);
                let rise = base.and_then(|b| {
                    let (bt, t) = (samples.values(b, TIME).0, samples.values(p, TIME).0);
                    stats::compare(&bt, &t, plan.confidence, plan.test).difference
                });
                (k, share, rise)
            })
            .collect();
        let at = |k: f64| rows.iter().find(|r| r.0 == k).and_then(|r| r.1);
        let smallest = rows.iter().min_by(|a, b| a.0.total_cmp(&b.0));
        let largest = rows.iter().max_by(|a, b| a.0.total_cmp(&b.0));
        let (low, high) = (smallest.and_then(|r| r.1), largest.and_then(|r| r.1));
        let trend = match (low, high) {
            (Some(l), Some(h)) if (l - h).abs() < 0.005 => "about the same",
            (Some(l), Some(h)) if l > h => "grows",
            (Some(_), Some(_)) => "falls",
            _ => "–",
        };
        let pairs: Vec<(f64, f64)> = rows.iter().filter_map(|r| r.1.zip(r.2)).collect();
        writeln!(
            w,
            "| {} | {} | {} | {} | {} | {trend} | {} |",
            reading.map_or("first", |r| r.name()),
            pct(low),
            pct(at(1.5)),
            pct(at(2.0)),
            pct(high),
            stats::correlation(&pairs).map_or("–".to_string(), |r| {
                format!("{}{:.2}", if r < 0.0 { "−" } else { "" }, r.abs())
            })
        )?;
    }
    writeln!(w)
}

/// What one search's points show about the effect of k on mission time: the mean
/// coefficient of variation (spread), the mean standardised increase over k = ∞ (the
/// increase over the root mean square of the two standard deviations) and how many
/// increases are significant.
#[derive(Default)]
struct Clarity {
    spread: Vec<f64>,
    effects: Vec<f64>,
    significant: usize,
    points: usize,
}

/// One row of the directed-search table: point `p` against the k = ∞ point of its
/// search, its numbers added to its search's `clarity`.
fn directed_row(
    w: &mut String,
    (plan, samples): (&Plan, &Samples<'_>),
    p: &Point,
    c: &mut Clarity,
) -> fmt::Result {
    let base = plan
        .points
        .iter()
        .find(|q| q.k == Some(K::Infinite) && q.search == p.search);
    let times = samples.values(p, TIME).0;
    let mean = stats::mean(&times);
    let cv = mean.zip(stats::sample_sd(&times)).map(|(m, sd)| sd / m);
    c.points += 1;
    c.spread.extend(cv);
    if let Some(b) = base {
        let base_times = samples.values(b, TIME).0;
        let cmp = stats::compare(&base_times, &times, plan.confidence, plan.test);
        let rms = stats::sample_sd(&base_times)
            .zip(stats::sample_sd(&times))
            .map(|(x, y)| ((x * x + y * y) / 2.0).sqrt())
            .filter(|&r| r > 0.0);
        c.effects
            .extend(cmp.difference.zip(rms).map(|(d, r)| d.abs() / r));
        c.significant += usize::from(cmp.significant() == Some(true));
    }
    let cell = |metric| {
        base.map_or("–".to_string(), |b| {
            difference(plan, samples, (b, p), metric)
        })
    };
    writeln!(
        w,
        "| {} | {} | {} | {} | {} | {} |",
        p.get(Param::Search),
        p.k.map_or("–".to_string(), |k| k.to_string()),
        mean.map_or("–".to_string(), thousands),
        two(cv),
        cell(TIME),
        cell(MC)
    )
}

/// §5.2's directed search: Experiment 2's k sweep under random and directed search,
/// with the spread of mission time and the increase over k = ∞ at each k, and for each
/// search how clear the effect of k is (a `directed` run); then each directed-search
/// claim of `set` with its verdict.
pub(super) fn directed_search(w: &mut String, run: &RunData<'_>, set: &ClaimSet) -> fmt::Result {
    let plan = &run.manifest.plan;
    let samples = run.samples();
    writeln!(w, "## Directed search\n")?;
    writeln!(
        w,
        "§5.2: \"It would be helpful to test the effectiveness of co-operative learning with \
         more deterministic search algorithms. … which can detect goals at a distance and move \
         towards them. Such algorithms would give a clearer view of the effects of co-operative \
         learning, instead of the “blurred” view given by a totally random algorithm.\" `{}` \
         ({} trials per point, folder `{}`): Experiment 2 under random search (the thesis's \
         motor babble) and directed search (docs/MODEL.md, \"Directed search\"). For each k: \
         mean mission time, its coefficient of variation (sd over mean: the spread), and the \
         increase over k = ∞ with its {} interval.\n\n\
         | search | k | mission time | CV | mission time − k = ∞ | map contribution − k = ∞ |\n\
         |---|---|---|---|---|---|",
        plan.name,
        plan.trials,
        run.folder,
        pct(Some(plan.confidence))
    )?;
    let searches = distinct(&plan.points, |p| p.search);
    let mut clarity: Vec<Clarity> = searches.iter().map(|_| Clarity::default()).collect();
    // Search by search, each over k in plan order.
    for (s, &search) in searches.iter().enumerate() {
        for p in plan.points.iter().filter(|p| p.search == search) {
            if p.k != Some(K::Infinite) {
                directed_row(w, (plan, &samples), p, &mut clarity[s])?;
            }
        }
    }
    writeln!(
        w,
        "\nHow clear the effect of k on mission time is, by search: the mean CV over the \
         finite k (smaller is a less blurred view), the mean standardised increase over k = ∞ \
         (|increase| over the root mean square of the two sds; larger is a clearer effect) and \
         the k whose increase is significant.\n\n\
         | search | mean CV | mean standardised increase | significant increases |\n\
         |---|---|---|---|"
    )?;
    for (s, c) in searches.iter().zip(&clarity) {
        writeln!(
            w,
            "| {} | {} | {} | {} of {} |",
            s.map_or("random", |s| s.name()),
            two(stats::mean(&c.spread)),
            two(stats::mean(&c.effects)),
            c.significant,
            c.points
        )?;
    }
    writeln!(w)?;
    claims(w, run, set)?;
    super::beyond::links(w, run)
}

/// Each directed-search claim of `set`, scored on the run: the significant effects and
/// mean |t| of each search, and the verdict.
fn claims(w: &mut String, run: &RunData<'_>, set: &ClaimSet) -> fmt::Result {
    let plan = &run.manifest.plan;
    let samples = run.samples();
    for claim in &set.directed_claims {
        family_heading(
            w,
            (claim.id, &claim.section, &claim.summary),
            &claim.quote,
            claim.note.as_deref(),
        )?;
        for check in score(claim, &plan.points, &samples, plan.test) {
            writeln!(
                w,
                "| search | {} − k = ∞: significant at {} | mean \\|t\\| |\n|---|---|---|",
                check.metric.name(),
                pct(Some(claim.confidence))
            )?;
            for side in [&check.than, &check.under] {
                clarity_row(w, side)?;
            }
            writeln!(
                w,
                "\nThe test asks for more significant increases under {} than under {}, or as \
                 many and a larger mean |t|: the claim is **{}**.\n",
                check.under.label, check.than.label, check.verdict
            )?;
        }
    }
    Ok(())
}

/// One search's row of a directed-search claim: its significant effects of the points
/// measured, and their mean |t|.
fn clarity_row(w: &mut String, c: &directed::Clarity) -> fmt::Result {
    let measured = c.effects.iter().filter(|e| e.1.is_some()).count();
    writeln!(
        w,
        "| {} | {} of {measured} | {} |",
        c.label,
        c.significant(),
        two(c.mean_t())
    )
}
