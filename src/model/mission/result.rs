//! What a mission reports: each robot's running tally, and the outcome `run --json` prints.

use serde::Serialize;

use crate::model::bus::MessageCounts;
use crate::model::record::Recorder;

use super::{FaultOutcome, Mission, TaskOutcome};

/// Counts kept for each robot over a mission: what `run --json` reports per robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Tally {
    /// §4.1: "the number of goal-ending routes the robot has learned by its own
    /// experience": routes it learned itself whose tail was, when learned, one of its
    /// auto-rooted goals, i.e. the routes by which it found its own goals
    /// (docs/MODEL.md, "Map contribution").
    pub map_contribution: u64,
    /// The broader reading: routes learned by experience whose tail is any of the
    /// mission's goal cues, achieved or not.
    pub routes_to_mission_goals: u64,
    /// Every route (cue to a different cue) the robot learned by its own experience.
    pub routes_by_experience: u64,
    /// Routes received from other robots as an SAS.
    pub routes_received: u64,
    /// Routes learned by experience whose tail was then one of its subgoals.
    pub subgoal_routes_by_experience: u64,
    /// Mission goals achieved.
    pub goals_achieved: u64,
    /// Subgoals reached.
    pub subgoals_achieved: u64,
    /// Cues the robot came to face (arrivals, §3.3.4.1 "whenever it finds any
    /// discriminable salient point").
    pub cues_found: u64,
    /// Actions taken.
    pub steps: u64,
    /// RGCs from peers this robot answered with at least one rRGC.
    pub rgc_answered: u64,
    /// RGCs this robot ignored (§3.3.5) while holding a route it could have offered,
    /// where its counter of the requester was 0: the "initial 0 threshold" and
    /// deterministic lock-out of §4.2.1 and §2.7.9.
    pub refusals_at_zero: u64,
    /// The same where its counter of the requester was positive.
    pub refusals_above_zero: u64,
    /// RGCs this robot ignored after it had finished its own goals ("I'm alright Jack",
    /// §4.2.1).
    pub refusals_when_finished: u64,
    /// The step of this robot's first refusal of anyone: the end of its "for free"
    /// period (§4.2.1). `None` if it never refused.
    pub first_refusal: Option<u64>,
    /// RGCs sent for an auto-rooted goal and for a subgoal (§5.2's ratio).
    pub rgc_auto_rooted: u64,
    pub rgc_subgoal: u64,
    /// Subgoals added to the goal list (generated or offered).
    pub subgoals_added: u64,
    /// Times a global rule (§3.1) made this robot hold back its RGC.
    pub abstentions: u64,
}

impl<R: Recorder> Mission<'_, R> {
    /// The mission's outcome so far.
    pub fn result(&self) -> MissionResult {
        let robots: Vec<RobotResult> = self
            .team
            .iter()
            .enumerate()
            .map(|(i, m)| RobotResult {
                robot: i,
                finished_at: m.finished_at,
                goals_left: m.goals.len(),
                routes_stored: m.memory.routes().count(),
                mismatches: m.memory.mismatches(),
                tally: m.tally,
                messages_sent: self.bus.sent_by(i),
            })
            .collect();
        let n = robots.len() as f64;
        let sum = |f: fn(&Tally) -> u64| robots.iter().map(|x| f(&x.tally)).sum::<u64>();
        let contribution = sum(|t| t.map_contribution);
        let by_experience = sum(|t| t.routes_by_experience);
        let complete = self.is_complete();
        MissionResult {
            mission_time: complete.then_some(self.time),
            censored: !complete,
            steps_run: self.time,
            robot_steps: sum(|t| t.steps),
            mean_map_contribution: contribution as f64 / n,
            mean_routes_by_experience: by_experience as f64 / n,
            map_contribution_percent: (by_experience > 0)
                .then(|| 100.0 * contribution as f64 / by_experience as f64),
            mean_routes_received: sum(|t| t.routes_received) as f64 / n,
            messages: self.bus.total(),
            robots,
            faults: self.fault_outcome(),
            tasks: self.task_outcome(),
        }
    }
}

/// A robot's part of a mission's outcome.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotResult {
    pub robot: usize,
    pub finished_at: Option<u64>,
    pub goals_left: usize,
    pub routes_stored: usize,
    /// Replayed SAPs whose sense did not match (§3.3.2 novelty), as the robot's memory
    /// counts them.
    pub mismatches: u64,
    #[serde(flatten)]
    pub tally: Tally,
    pub messages_sent: MessageCounts,
}

/// How a mission went: what `cooplearn run --json` prints, after the configuration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MissionResult {
    /// The step at which the last robot achieved its last goal; `None` when censored.
    pub mission_time: Option<u64>,
    /// The mission hit the step limit with goals left: not a normal result.
    pub censored: bool,
    /// Steps simulated (the mission time, or the step limit when censored).
    pub steps_run: u64,
    /// Actions taken by all robots together.
    pub robot_steps: u64,
    /// Figure 1.1's measure: the team's mean map contribution per robot.
    pub mean_map_contribution: f64,
    /// The mean number of routes each robot learned by experience.
    pub mean_routes_by_experience: f64,
    /// Figure 1.2's measure: map contribution as a percentage of all routes learned by
    /// experience (team totals); `None` if no route was learned.
    pub map_contribution_percent: Option<f64>,
    pub mean_routes_received: f64,
    pub messages: MessageCounts,
    pub robots: Vec<RobotResult>,
    /// Faults, alarms and detection (§5.2), when the mission has a malfunction set.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub faults: Option<FaultOutcome>,
    /// Task co-operation (§5.2's RTC), when the mission has it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tasks: Option<TaskOutcome>,
}
