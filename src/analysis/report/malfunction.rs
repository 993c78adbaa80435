//! The report's section on §5.2's alarm (issue 22): the malfunction stage's detections and false alarms by fault, and the alarm claims of the claims file scored on it.

use std::fmt::{self, Write as _};

use super::claimed::family_heading;
use super::numbers::{count, mean_with_interval, pct, thousands, two};
use super::RunData;
use crate::analysis::claims::alarm::{score, AlarmCheck};
use crate::analysis::claims::ClaimSet;
use crate::experiments::tables::Samples;
use crate::experiments::{Plan, Point};

/// A check's yes or no, or a dash without one.
pub(super) fn yes(x: Option<bool>) -> &'static str {
    match x {
        Some(true) => "yes",
        Some(false) => "no",
        None => "–",
    }
}

/// A row of the section's table: a point's faults, downgrade and changes of the world.
type Key = (String, Option<u64>, String);

fn key(p: &Point) -> Key {
    (
        p.faults.clone().unwrap_or_default().to_string(),
        p.downgrade,
        p.changes.clone().unwrap_or_default().to_string(),
    )
}

/// The points of `plan` with this key, pooled: (missions, detected, the detection
/// delays, false alarms per mission).
fn pooled(plan: &Plan, samples: &Samples<'_>, k: &Key) -> (usize, usize, Vec<f64>, f64) {
    let mut missions = 0;
    let mut delays = Vec::new();
    let mut false_alarms = 0;
    let of = |p: &&Point| key(p) == *k;
    for p in plan.points.iter().filter(of) {
        for t in samples.trials(p) {
            missions += 1;
            false_alarms += t.false_alarms.unwrap_or(0);
            if let Some(Some(d)) = t.detection_delay {
                delays.push(d as f64);
            }
        }
    }
    let per = false_alarms as f64 / missions.max(1) as f64;
    (missions, delays.len(), delays, per)
}

/// §5.2's alarm on the run of `experiments/malfunction.json`: detection and false
/// alarms by fault and downgrade, then each alarm claim with its checks.
pub(super) fn malfunction(w: &mut String, run: &RunData<'_>, set: &ClaimSet) -> fmt::Result {
    let plan = &run.manifest.plan;
    let samples = run.samples();
    writeln!(w, "## §5.2's alarm: detecting a broken robot\n")?;
    writeln!(
        w,
        "§5.2 proposes an alarm on each robot's utility, its peers' counters of it, and a \
         downgrade of a peer whose route proves incorrect, and never tries either \
         (docs/MODEL.md, \"Faults, the utility alarm and the downgrade\"). `{}` ({} trials \
         per point, folder `{}`): by fault, downgrade and world (`none`: the testbed as it \
         is; else each change's step and rectangles, docs/MODEL.md \"Worlds that \
         change\"), pooled over the credit rule and k, the missions, the share whose faulty \
         robot was alarmed at or after its fault, the median steps from the fault to that \
         alarm, and the false alarms per mission (alarms on a robot with no fault in \
         force).\n",
        plan.name, plan.trials, run.folder
    )?;
    writeln!(
        w,
        "| faults | downgrade | world changes | missions | detected | median delay | false \
         alarms per mission |\n|---|---|---|---|---|---|---|"
    )?;
    let mut seen: Vec<Key> = Vec::new();
    for p in &plan.points {
        let key = key(p);
        if seen.contains(&key) {
            continue;
        }
        let (missions, detected, mut delays, per) = pooled(plan, &samples, &key);
        delays.sort_by(f64::total_cmp);
        let median = (!delays.is_empty()).then(|| delays[delays.len() / 2]);
        let faulty = key.0 != "none";
        writeln!(
            w,
            "| {} | {} | {} | {missions} | {} | {} | {} |",
            key.0,
            key.1.map_or("–".to_string(), |d| d.to_string()),
            key.2,
            if faulty {
                format!(
                    "{detected} ({})",
                    pct(Some(detected as f64 / missions.max(1) as f64))
                )
            } else {
                "–".to_string()
            },
            if faulty {
                count(median)
            } else {
                "–".to_string()
            },
            two(Some(per)),
        )?;
        seen.push(key);
    }
    writeln!(w)?;
    for claim in &set.alarm_claims {
        let checks = score(claim, &plan.points, &samples);
        family_heading(
            w,
            (claim.id, &claim.section, &claim.summary),
            &claim.quote,
            claim.note.as_deref(),
        )?;
        if checks.is_empty() {
            writeln!(w, "This run holds none of the claim's points.\n")?;
            continue;
        }
        claim_table(w, &checks, claim.confidence)?;
    }
    super::beyond::links(w, run)
}

/// An alarm claim's checks, one row each, and its verdict by both rules.
fn claim_table(w: &mut String, checks: &[AlarmCheck], confidence: f64) -> fmt::Result {
    writeln!(
        w,
        "| point | missions | detected within the steps (Wilson {c} interval) | false alarms \
         per mission ({c} t interval) | means meet it | intervals meet it |\n\
         |---|---|---|---|---|---|",
        c = pct(Some(confidence))
    )?;
    for k in checks {
        writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} |",
            k.label,
            k.missions,
            mean_with_interval(&k.detected, pct),
            mean_with_interval(&k.false_alarms, two),
            yes(k.holds()),
            yes(k.holds_strictly())
        )?;
    }
    let by =
        |f: fn(&AlarmCheck) -> Option<bool>| checks.iter().filter(|k| f(k) == Some(true)).count();
    let first = &checks[0];
    writeln!(
        w,
        "\nThe test asks for detection within {} steps in at least {} of missions, at no more \
         than {} false {} per mission. It holds at {} of {} points by the means and at \
         {} by the intervals: the claim **{}**.\n",
        thousands(first.within as f64),
        pct(Some(first.share_needed)),
        first.false_alarms_allowed,
        if first.false_alarms_allowed == 1.0 {
            "alarm"
        } else {
            "alarms"
        },
        by(AlarmCheck::holds),
        checks.len(),
        by(AlarmCheck::holds_strictly),
        if by(AlarmCheck::holds_strictly) == checks.len() {
            "holds"
        } else if by(AlarmCheck::holds) == checks.len() {
            "holds by the means only"
        } else {
            "does not hold"
        }
    )
}
