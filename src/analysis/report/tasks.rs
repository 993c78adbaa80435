//! The report's section on §5.2's task co-operation (issue 23, item 1): by RTC rule, k and fault, the load balance (Gini of goals achieved), the transfers, the leader and its succession after a fault, and the RTC claims of the claims file scored on it.

use std::fmt::{self, Write as _};

use super::claimed::family_heading;
use super::malfunction::yes;
use super::numbers::{mean_with_interval, pct, thousands, two};
use super::RunData;
use crate::analysis::claims::rtc::{score, RtcCheck, RtcExpect};
use crate::analysis::claims::ClaimSet;
use crate::experiments::trials::TrialRecord;
use crate::experiments::Metric;
use crate::stats;

/// The mean of `metric` over `trials`, censored trials kept where the metric keeps them.
fn mean_of(trials: &[&TrialRecord], metric: Metric) -> Option<f64> {
    let xs: Vec<f64> = trials
        .iter()
        .filter_map(|r| r.metric(metric, false))
        .collect();
    stats::mean(&xs)
}

/// One row of the table: a point's trials summarised.
fn row(
    w: &mut String,
    label: [String; 3],
    fault_robot: Option<usize>,
    trials: &[&TrialRecord],
) -> fmt::Result {
    let n = trials.len();
    let time = mean_of(trials, Metric::MissionTime);
    let faulty = trials.iter().filter(|_| fault_robot.is_some());
    let (mut faults, mut led, mut succeeded) = (0usize, 0usize, 0usize);
    for r in faulty {
        faults += 1;
        if r.leader_at_fault.flatten() == fault_robot {
            led += 1;
            succeeded += usize::from(r.succession_delay.flatten().is_some());
        }
    }
    let share = |a: usize, b: usize| (b > 0).then(|| a as f64 / b as f64);
    writeln!(
        w,
        "| {} | {} | {} | {n} | {} | {} | {} | {} | {} | {} | {} |",
        label[0],
        label[1],
        label[2],
        trials.iter().filter(|r| r.censored).count(),
        time.map_or("–".to_string(), thousands),
        two(mean_of(trials, Metric::GoalGini)),
        two(mean_of(trials, Metric::TasksTransferred)),
        two(mean_of(trials, Metric::LeaderChanges)),
        if faults > 0 {
            pct(share(led, faults))
        } else {
            "–".to_string()
        },
        if led > 0 {
            format!(
                "{} of {led}; {}",
                succeeded,
                mean_of(trials, Metric::SuccessionDelay).map_or("–".to_string(), thousands)
            )
        } else {
            "–".to_string()
        }
    )
}

/// §5.2's RTC: each point of an `rtc` run as a row: mission time, the Gini of goals
/// achieved per robot, the transfers, the changes of leader, and under a fault how often
/// the faulty robot was leading at the fault and how often and how fast another robot
/// took its place; then each RTC claim of `set` with its checks.
pub(super) fn task_cooperation(w: &mut String, run: &RunData<'_>, set: &ClaimSet) -> fmt::Result {
    let plan = &run.manifest.plan;
    let samples = run.samples();
    writeln!(w, "## Task co-operation\n")?;
    writeln!(
        w,
        "§5.2: \"Another possible request is RTC - request for task co-operation. In this case \
         robot 1 actually requests robot 2 to take on one of its goals, say A.\" `{}` ({} \
         trials per point, folder `{}`; docs/MODEL.md, \"Task co-operation\"). Mission time is \
         the mean over finished missions (a broken motor never finishes); the other columns \
         keep censored missions. *Led at fault*: the share of faulty trials whose faulty robot \
         was the leader at its fault; *succeeded*: of those, how many saw another \
         robot lead, and the mean steps until it did.\n\n\
         | RTC | k | fault | trials | censored | mission time | goal Gini | goals transferred \
         | leader changes | led at fault | succeeded; delay |\n\
         |---|---|---|---|---|---|---|---|---|---|---|",
        plan.name, plan.trials, run.folder,
    )?;
    for p in &plan.points {
        let trials = samples.trials(p);
        let first = p.faults.as_ref().and_then(|f| f.0.first());
        let fault = first.map_or("none".to_string(), |f| {
            format!("robot {} {} @{}", f.robot, f.kind.name(), f.from)
        });
        let label = [
            p.rtc.map_or("off", |r| r.name()).to_string(),
            p.k.map_or("–".to_string(), |k| k.to_string()),
            fault,
        ];
        row(w, label, first.map(|f| f.robot), trials)?;
    }
    writeln!(w)?;
    for claim in &set.rtc_claims {
        family_heading(
            w,
            (claim.id, &claim.section, &claim.summary),
            &claim.quote,
            claim.note.as_deref(),
        )?;
        let checks = score(claim, &plan.points, &samples);
        if checks.is_empty() {
            writeln!(w, "This run holds none of the claim's points.\n")?;
            continue;
        }
        claim_table(w, &checks, claim.confidence)?;
    }
    super::beyond::links(w, run)
}

/// What a claim's checks say together: it holds when every check holds by the
/// intervals, by the means only when every check holds by its means.
pub(super) fn claim_verdict<T>(
    checks: &[T],
    holds: fn(&T) -> Option<bool>,
    strictly: fn(&T) -> Option<bool>,
) -> &'static str {
    let all = |f: fn(&T) -> Option<bool>| checks.iter().all(|k| f(k) == Some(true));
    if checks.iter().any(|k| holds(k).is_none()) {
        "cannot be judged (a check has no mission that counts)"
    } else if all(strictly) {
        "holds"
    } else if all(holds) {
        "holds by the means only"
    } else {
        "does not hold"
    }
}

/// An RTC claim's checks, one row each (the checks of one claim share an
/// expectation), and its verdict by the means and the intervals.
fn claim_table(w: &mut String, checks: &[RtcCheck], confidence: f64) -> fmt::Result {
    let first = &checks[0];
    let (counted, met) = match first.expect {
        RtcExpect::LeaderRatedHighest => ("with a leader", "leader rated highest"),
        RtcExpect::SucceededWithin(_) => ("faulty robot leading at its fault", "succeeded in time"),
    };
    writeln!(
        w,
        "| point | missions | {counted} | {met} (Wilson {c} interval) | means meet it | \
         intervals meet it |\n|---|---|---|---|---|---|",
        c = pct(Some(confidence))
    )?;
    for k in checks {
        writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} |",
            k.label,
            k.missions,
            k.counted,
            mean_with_interval(&k.share, pct),
            yes(k.holds()),
            yes(k.holds_strictly())
        )?;
    }
    let asks = match first.expect {
        RtcExpect::LeaderRatedHighest => format!(
            "the leader rated highest by its peers in at least {} of the missions with a \
             leader (a leader drawn at random: {})",
            pct(Some(first.share_needed)),
            pct(first.chance)
        ),
        RtcExpect::SucceededWithin(s) => format!(
            "another robot leading within {} steps of the fault in at least {} of the {} \
             missions whose faulty robot was leading at its fault (of {} faulty missions)",
            thousands(s as f64),
            pct(Some(first.share_needed)),
            checks.iter().map(|k| k.counted).sum::<usize>(),
            checks.iter().map(|k| k.missions).sum::<usize>()
        ),
    };
    let by =
        |f: fn(&RtcCheck) -> Option<bool>| checks.iter().filter(|k| f(k) == Some(true)).count();
    writeln!(
        w,
        "\nThe test asks for {asks}. It holds at {} of {} {} by the means and at {} by the \
         intervals: the claim **{}**.\n",
        by(RtcCheck::holds),
        checks.len(),
        super::numbers::plural(checks.len(), "check", "checks"),
        by(RtcCheck::holds_strictly),
        claim_verdict(checks, RtcCheck::holds, RtcCheck::holds_strictly)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A claim holds only when every check does by its intervals, by the means only
    /// when every check does by its means, and cannot be judged with a check missing.
    #[test]
    fn a_claim_verdict_needs_every_check() {
        let v = |checks: &[(Option<bool>, Option<bool>)]| claim_verdict(checks, |c| c.0, |c| c.1);
        assert_eq!(v(&[(Some(true), Some(true))]), "holds");
        assert_eq!(
            v(&[(Some(true), Some(true)), (Some(true), Some(false))]),
            "holds by the means only"
        );
        assert_eq!(
            v(&[(Some(true), Some(true)), (Some(false), Some(false))]),
            "does not hold"
        );
        assert!(v(&[(Some(true), Some(true)), (None, None)]).starts_with("cannot be judged"));
    }
}
