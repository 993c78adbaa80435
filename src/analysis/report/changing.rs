//! The report's section on a world that changes under the robots (§1.2.2, §5.1; issue 22 item 4): the changing stage's false alarms and detections, in a fixed and in a changing world, with and without downgrade.

use std::fmt::{self, Write as _};

use super::numbers::{mean_with_interval, two};
use super::RunData;
use crate::experiments::tables::Samples;
use crate::experiments::{Metric, Point};
use crate::stats;

/// "1.20 [0.40, 2.00]": the mean of `metric` at `p` with the plan's interval, or "–".
fn mean_of(samples: &Samples<'_>, p: &Point, metric: Metric, confidence: f64) -> String {
    let (values, _) = samples.values(p, metric);
    if values.is_empty() {
        return "–".to_string();
    }
    mean_with_interval(&stats::summarise(&values, confidence), two)
}

/// The run of `experiments/changing.json`: for each point, the world (fixed or
/// changing), the team (healthy or with its fault), k and downgrade, and the false
/// alarms and detections per mission with their intervals.
pub(super) fn changing_world(w: &mut String, run: &RunData<'_>) -> fmt::Result {
    let plan = &run.manifest.plan;
    let samples = run.samples();
    writeln!(w, "## A world that changes under the robots\n")?;
    writeln!(
        w,
        "§1.2.2: \"the world is constantly changing\". `{}` ({} trials per point, folder \
         `{}`): a wall that breaks learnt routes rises during the mission (docs/MODEL.md, \
         \"Worlds that change\"); does the alarm of §5.2 take the broken routes for a broken \
         robot, and does downgrading them help? False alarms per mission and the share of \
         missions whose faulty robot was alarmed after its fault, with {} intervals.\n\n\
         | world | faults | k | downgrade | false alarms per mission | detected |\n\
         |---|---|---|---|---|---|",
        plan.name,
        plan.trials,
        run.folder,
        super::numbers::pct(Some(plan.confidence))
    )?;
    for p in &plan.points {
        let world = match &p.changes {
            Some(c) if !c.0.is_empty() => format!("changing ({c})"),
            _ => "fixed".to_string(),
        };
        let faults = p.faults.clone().unwrap_or_default();
        let detected = match faults.0.is_empty() {
            true => "–".to_string(),
            false => mean_of(&samples, p, Metric::Detected, plan.confidence),
        };
        writeln!(
            w,
            "| {world} | {faults} | {} | {} | {} | {detected} |",
            p.k.map_or("–".to_string(), |k| k.to_string()),
            p.downgrade.unwrap_or(0),
            mean_of(&samples, p, Metric::FalseAlarms, plan.confidence),
        )?;
    }
    writeln!(w)?;
    super::beyond::links(w, run)
}
