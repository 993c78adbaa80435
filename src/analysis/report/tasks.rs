//! The report's section on §5.2's task co-operation (issue 23, item 1): by RTC rule, k and fault, the load balance (Gini of goals achieved), the transfers, the leader and its succession after a fault.

use std::fmt::{self, Write as _};

use super::numbers::{pct, thousands, two};
use super::RunData;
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
/// took its place.
pub(super) fn task_cooperation(w: &mut String, run: &RunData<'_>) -> fmt::Result {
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
    super::beyond::links(w, run)
}
