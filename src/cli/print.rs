//! What `run` prints: the mission's configuration and outcome, as text or as one JSON object.

use std::io::{self, Write};

use serde::Serialize;

use crate::experiments::trials::TeamMeasures;
use crate::experiments::Point;
use crate::model::bus::MessageCounts;
use crate::model::mission::{Alarm, FaultOutcome, MissionResult, RobotResult};

/// The configuration and outcome of one `run`, as `--json` prints it: the mission as a
/// sweep's point (the same fields as a row of `trials.csv`), its seed, the team-level
/// measures (the rest of that row, by the same names), then the messages by kind and
/// each robot's part.
#[derive(Debug, Serialize)]
pub struct RunRecord<'a> {
    pub config: &'a Point,
    pub seed: u64,
    #[serde(flatten)]
    pub team: TeamMeasures,
    pub messages: MessageCounts,
    pub robots: &'a [RobotResult],
    /// The alarms raised (§5.2), only when the run names faults, an alarm or a
    /// downgrade.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alarm_log: Option<&'a [Alarm]>,
    /// What task co-operation did (§5.2's RTC), only when the run names an RTC rule other
    /// than off: each robot's goals taken on and handed over.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tasks: Option<&'a crate::model::mission::TaskOutcome>,
    #[serde(skip)]
    pub result: &'a MissionResult,
}

impl<'a> RunRecord<'a> {
    /// The record of a mission at `config` with `seed` that gave `result`.
    pub fn new(config: &'a Point, seed: u64, result: &'a MissionResult) -> RunRecord<'a> {
        RunRecord {
            config,
            seed,
            team: TeamMeasures::of(result)
                .with_fault_columns(config.has_fault_columns())
                .with_rtc_columns(config.rtc.is_some()),
            messages: result.messages,
            robots: &result.robots,
            alarm_log: result.faults.as_ref().map(|f| f.alarm_log.as_slice()),
            tasks: result.tasks.as_ref(),
            result,
        }
    }
}

pub fn print_run(r: &RunRecord<'_>, out: &mut dyn Write) -> io::Result<()> {
    let c = r.config;
    let mut sharing = match c.k {
        Some(k) if c.sharing => format!("{} policy, k = {k}", c.policy.name()),
        _ => "no sharing".to_string(),
    };
    if let Some(tau) = c.tau {
        sharing.push_str(&format!(", tau = {tau}"));
    }
    sharing.push_str(&c.describe_options());
    if let Some(changes) = c.changes.as_ref().filter(|c| !c.0.is_empty()) {
        sharing.push_str(&format!(", the world changing {changes}"));
    }
    if let Some(rule) = c.rtc.filter(|&r| r != crate::model::mission::Rtc::Off) {
        sharing.push_str(&format!(", RTC {}", rule.name()));
    }
    if c.search == Some(crate::model::exploration::Exploration::Directed) {
        let radius = c.sense_radius.unwrap_or(0);
        sharing.push_str(&format!(", directed search (sense radius {radius})"));
    }
    writeln!(
        out,
        "{} robots, {} goals, {}, chunk limit {}, seed {}, testbed {}",
        c.robots, c.goals, sharing, c.chunk_limit, r.seed, c.testbed
    )?;
    let res = r.result;
    match res.mission_time {
        Some(t) => writeln!(out, "mission time:          {t} steps")?,
        None => writeln!(
            out,
            "mission time:          CENSORED: goals left after the {}-step limit",
            res.steps_run
        )?,
    }
    writeln!(out, "robot steps:           {}", res.robot_steps)?;
    let percent = res
        .map_contribution_percent
        .map_or("no routes learned".to_string(), |p| {
            format!("{p:.1}% of routes learned by experience")
        });
    writeln!(
        out,
        "map contribution:      {:.2} routes per robot ({percent})",
        res.mean_map_contribution
    )?;
    writeln!(
        out,
        "routes by experience:  {:.2} per robot",
        res.mean_routes_by_experience
    )?;
    writeln!(
        out,
        "routes received:       {:.2} per robot",
        res.mean_routes_received
    )?;
    let m = res.messages;
    writeln!(
        out,
        "messages:              {} RGC, {} rRGC, {} CM, {} SAS",
        m.rgc, m.rrgc, m.cm, m.sas
    )?;
    match &res.faults {
        Some(f) => print_faults(f, out),
        None => Ok(()),
    }
}

/// The faults' lines of a run's printout: which, the alarms, and the detection.
fn print_faults(f: &FaultOutcome, out: &mut dyn Write) -> io::Result<()> {
    let faults: Vec<String> = f.faults.iter().map(|x| x.to_string()).collect();
    let faults = if faults.is_empty() {
        "none".to_string()
    } else {
        faults.join(", ")
    };
    writeln!(out, "faults:                {faults}")?;
    let detected = match (f.detection_step, f.detection_delay) {
        (Some(step), Some(delay)) => {
            format!("detected at step {step}, {delay} steps after the fault")
        }
        _ => "no faulty robot alarmed".to_string(),
    };
    writeln!(
        out,
        "alarms:                {} ({} false), {detected}",
        f.alarms, f.false_alarms
    )
}
