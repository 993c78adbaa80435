//! Recording a mission as it runs: each robot's action per step and the events of §3.3 (arrivals, goals, routes, messages, refusals), for the watch page, `run --trace` and `run --series`, at no cost when nothing records.

use serde::{Serialize, Serializer};
use strum::{EnumDiscriminants, EnumIter, IntoStaticStr};

use crate::model::bus::MessageCounts;
use crate::model::mission::FaultKind;
use crate::model::robot::Action;
use crate::model::testbed::{Cue, Heading};

/// Something that happened in a mission, at one step, told from `robot`'s side: the
/// robot that acted, or that sent the message. Cues are named as in §3.3.2.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, EnumDiscriminants)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[strum_discriminants(name(EventKind), derive(EnumIter, IntoStaticStr))]
#[strum_discriminants(strum(serialize_all = "snake_case"))]
pub enum Event {
    /// §3.3.4.1: the robot came to face a cue, "any discriminable salient point".
    Arrive {
        robot: usize,
        #[serde(serialize_with = "named")]
        cue: Cue,
    },
    /// §3.3.3: the robot reached a goal of its list: a mission goal (auto-rooted), or a
    /// subgoal, which sends it on towards its root.
    Achieve {
        robot: usize,
        #[serde(serialize_with = "named")]
        cue: Cue,
        #[serde(serialize_with = "named")]
        root: Cue,
        subgoal: bool,
    },
    /// The robot achieved its last goal; §3.3.1: it "remains still" from now on.
    Finish { robot: usize },
    /// §3.3.3: a goal put at the end of the robot's list (at step 0 its mission goals),
    /// with its root and the robot that offered it in an rRGC, if one did; `subgoal`: one
    /// added during the mission (offered or generated), which the robot's
    /// `subgoals_added` counts.
    Goal {
        robot: usize,
        #[serde(serialize_with = "named")]
        cue: Cue,
        #[serde(serialize_with = "named")]
        root: Cue,
        offered_by: Option<usize>,
        subgoal: bool,
    },
    /// §3.3.3: a goal taken off the robot's list after an achievement because its root
    /// is no longer a goal ("which are redundant"), told by the removal itself
    /// ([`crate::model::goals::GoalList::achieve_telling`]). The achieved goal leaves
    /// the list with its `achieve` event.
    Redundant {
        robot: usize,
        #[serde(serialize_with = "named")]
        cue: Cue,
        #[serde(serialize_with = "named")]
        root: Cue,
    },
    /// §3.3.2.1: a route learned by experience, `len` sensory-action pairs from `head` to
    /// `tail`; whether its tail was then one of the robot's auto-rooted goals (map
    /// contribution, §4.1), one of its subgoals, and one of the mission's goals.
    Learn {
        robot: usize,
        #[serde(serialize_with = "named")]
        head: Cue,
        #[serde(serialize_with = "named")]
        tail: Cue,
        len: usize,
        map_contribution: bool,
        subgoal: bool,
        mission_goal: bool,
    },
    /// §3.3.4.1: RGC(r, Q), broadcast for the goal the `rgc_goal` option asks about
    /// (by default the robot's first goal).
    Rgc {
        robot: usize,
        #[serde(serialize_with = "named")]
        goal: Cue,
        subgoal: bool,
    },
    /// §3.3.4.1: rRGC(R, r, Q, q): the robot offers `to` its route from `head` to `goal`.
    /// `first`: the first rRGC of the robot's answer to this RGC, the one that counts the
    /// answer in its `rgc_answered` (§3.1's c_i). Who credits it, and for what, is told by
    /// the `counter` events that follow.
    #[strum_discriminants(strum(serialize = "rrgc"))]
    #[serde(rename = "rrgc")]
    RRgc {
        robot: usize,
        to: usize,
        #[serde(serialize_with = "named")]
        goal: Cue,
        #[serde(serialize_with = "named")]
        head: Cue,
        len: usize,
        first: bool,
    },
    /// §3.3.5: the robot's counter c[robot][peer] of a peer now holds `credits` credits
    /// and stands at `value`, the number the co-operation rule compares (the credits plus
    /// `counter_prior`). Told for every counter at step 0, and after every credit, from
    /// where the mission credits, so every reading of who credits and for what is told
    /// as it was applied.
    Counter {
        robot: usize,
        peer: usize,
        credits: u32,
        value: f64,
    },
    /// §3.3.5: the robot ignored `to`'s RGC while holding a route it could have offered;
    /// whether its counter of `to` was then 0, and whether it had finished its own goals.
    Refuse {
        robot: usize,
        to: usize,
        at_zero: bool,
        finished: bool,
    },
    /// §3.3.4.1: CM(R, r, Q, q): the robot, at `head`, asks `to` for the route to `goal`.
    Cm {
        robot: usize,
        to: usize,
        #[serde(serialize_with = "named")]
        goal: Cue,
        #[serde(serialize_with = "named")]
        head: Cue,
    },
    /// The SAS: the robot sends `to` its route from `head` to `goal`, `len` pairs.
    Sas {
        robot: usize,
        to: usize,
        #[serde(serialize_with = "named")]
        goal: Cue,
        #[serde(serialize_with = "named")]
        head: Cue,
        len: usize,
    },
    /// §3.1: a global rule made the robot hold back its RGC.
    Abstain { robot: usize },
    /// §3.1: under a global rule the robot broadcasts its new count.
    Count { robot: usize, value: u64 },
    /// §1.2.2, §5.1, "the world is constantly changing": before this step's actions the
    /// testbed became the world's stage `stage` (1 for its first change; docs/MODEL.md,
    /// "Worlds that change"). Told as robot 0's.
    Change { robot: usize, stage: usize },
    /// The change left the robot in a new obstacle, and it was moved to the nearest
    /// free cell, (`x`, `y`).
    Displace { robot: usize, x: usize, y: usize },
    /// §5.2, directed search: the robot, with nothing to recall, steps towards `goal`, the
    /// nearest of its goals in view (docs/MODEL.md, "Directed search").
    Seek {
        robot: usize,
        #[serde(serialize_with = "named")]
        goal: Cue,
    },
    /// §5.2: the robot has a fault of kind `fault` and `severity` from step `from` on;
    /// told while the mission is set up, for each fault it was given.
    Fault {
        robot: usize,
        fault: FaultKind,
        severity: f64,
        from: u64,
    },
    /// §5.2, a "slowed-down or broken-down motor": the action the robot took this step
    /// had no effect; it stands as it was.
    Stall { robot: usize },
    /// §5.2's utility, at one of the alarm's checks (every
    /// [`crate::model::mission::ALARM_CHECK_EVERY`] steps): the robot's utility (the mean
    /// of its peers' counters of it) over the team's mean. Told in a mission with a
    /// malfunction (a fault, an alarm or a downgrade), warm-up or not, when it differs
    /// from the value told last.
    Utility { robot: usize, relative: f64 },
    /// §5.2: "an operator is informed of a possible malfunction": the alarm is raised on
    /// the robot.
    Alarm { robot: usize },
    /// §5.2: RTC(r, R, A): the robot asks `to` to take on its goal `goal`.
    Rtc {
        robot: usize,
        to: usize,
        #[serde(serialize_with = "named")]
        goal: Cue,
    },
    /// §5.2: rRTC(R, r, A): the robot accepts `to`'s RTC for `goal`.
    #[strum_discriminants(strum(serialize = "rrtc"))]
    #[serde(rename = "rrtc")]
    RRtc {
        robot: usize,
        to: usize,
        #[serde(serialize_with = "named")]
        goal: Cue,
    },
    /// §5.2: "robot 1 views itself as having achieved the goal, and robot 2 views itself
    /// as having a new goal": `goal` leaves the robot's list (with the subgoals rooted in
    /// it, told as `redundant`) for `to`'s, where `goal` events follow if it is new there.
    Transfer {
        robot: usize,
        to: usize,
        #[serde(serialize_with = "named")]
        goal: Cue,
    },
    /// The robot now leads: it has taken on the most goals in the trailing window
    /// (docs/MODEL.md, "Task co-operation"); told when the leader changes.
    Leader { robot: usize },
    /// The mission is over and the robot stands at (`x`, `y`) facing `heading`.
    End {
        robot: usize,
        x: usize,
        y: usize,
        heading: Heading,
    },
}

fn named<S: Serializer>(cue: &Cue, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(cue)
}

impl Event {
    /// The robot that acted or sent.
    pub fn robot(&self) -> usize {
        match *self {
            Event::Arrive { robot, .. }
            | Event::Achieve { robot, .. }
            | Event::Finish { robot }
            | Event::Goal { robot, .. }
            | Event::Redundant { robot, .. }
            | Event::Learn { robot, .. }
            | Event::Rgc { robot, .. }
            | Event::RRgc { robot, .. }
            | Event::Counter { robot, .. }
            | Event::Refuse { robot, .. }
            | Event::Cm { robot, .. }
            | Event::Sas { robot, .. }
            | Event::Abstain { robot }
            | Event::Count { robot, .. }
            | Event::Seek { robot, .. }
            | Event::Change { robot, .. }
            | Event::Displace { robot, .. }
            | Event::Fault { robot, .. }
            | Event::Stall { robot }
            | Event::Utility { robot, .. }
            | Event::Alarm { robot }
            | Event::Rtc { robot, .. }
            | Event::RRtc { robot, .. }
            | Event::Transfer { robot, .. }
            | Event::Leader { robot }
            | Event::End { robot, .. } => robot,
        }
    }

    pub fn kind(&self) -> EventKind {
        EventKind::from(self)
    }
}

impl EventKind {
    /// The kinds only chapter 5's proposals beyond the thesis tell (§5.1's changing world;
    /// §5.2's directed search, faults and alarm, and task co-operation): a mission of the
    /// thesis's own model tells none of them.
    pub const BEYOND_THESIS: [EventKind; 11] = [
        EventKind::Change,
        EventKind::Displace,
        EventKind::Seek,
        EventKind::Fault,
        EventKind::Stall,
        EventKind::Utility,
        EventKind::Alarm,
        EventKind::Rtc,
        EventKind::RRtc,
        EventKind::Transfer,
        EventKind::Leader,
    ];

    pub fn name(self) -> &'static str {
        self.into()
    }

    /// Whether it is one of [`EventKind::BEYOND_THESIS`].
    pub fn is_beyond_thesis(self) -> bool {
        EventKind::BEYOND_THESIS.contains(&self)
    }
}

/// What a mission tells as it runs. The mission calls it at every action and event;
/// [`NoRecorder`] keeps nothing, and as `ON` is false the mission then builds no event
/// at all, so an unrecorded mission runs the code it ran before recording existed.
pub trait Recorder {
    /// Whether the recorder keeps anything.
    const ON: bool;
    /// Robot `robot` takes `action` in the current step.
    fn action(&mut self, robot: usize, action: Action);
    /// `event` happened at step `step` (0: while the mission was set up).
    fn event(&mut self, step: u64, event: Event);
}

/// The recorder of a mission nobody watches.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoRecorder;

impl Recorder for NoRecorder {
    const ON: bool = false;

    #[inline(always)]
    fn action(&mut self, _: usize, _: Action) {}

    #[inline(always)]
    fn event(&mut self, _: u64, _: Event) {}
}

/// The actions of a mission in the order taken (step by step, robots in index order),
/// two bits each, four to a byte, lowest bits first.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ActionLog {
    bytes: Vec<u8>,
    len: u64,
}

impl ActionLog {
    pub fn push(&mut self, action: Action) {
        let slot = (self.len & 3) as u32;
        if slot == 0 {
            self.bytes.push(0);
        }
        *self.bytes.last_mut().expect("a byte was pushed") |= (action as u8) << (2 * slot);
        self.len += 1;
    }

    /// The `i`th action taken.
    pub fn get(&self, i: u64) -> Action {
        let code = self.bytes[(i >> 2) as usize] >> (2 * (i & 3)) & 3;
        Action::ALL[code as usize]
    }

    /// Actions taken by the whole team.
    pub fn len(&self) -> u64 {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The packed bytes (the last one padded with forwards).
    pub fn bytes(&self) -> &[u8] {
        &self.bytes
    }
}

/// Everything a recorded mission told: its actions (unless left out) and its events, in
/// order.
#[derive(Clone, Debug, Default)]
pub struct Recording {
    actions: Option<ActionLog>,
    events: Vec<(u64, Event)>,
}

impl Recording {
    /// A recording of the events and, if `actions`, of every action.
    pub fn new(actions: bool) -> Recording {
        Recording {
            actions: actions.then(ActionLog::default),
            events: Vec::new(),
        }
    }

    pub fn actions(&self) -> Option<&ActionLog> {
        self.actions.as_ref()
    }

    /// The events with their steps, oldest first.
    pub fn events(&self) -> &[(u64, Event)] {
        &self.events
    }

    /// The step in which each of `robots` robots achieved its last goal, if it did.
    pub fn finished_at(&self, robots: usize) -> Vec<Option<u64>> {
        let mut at = vec![None; robots];
        for &(step, e) in &self.events {
            if let Event::Finish { robot } = e {
                at[robot] = Some(step);
            }
        }
        at
    }

    /// The team's poses after `steps` steps, replayed from the recorded actions on the
    /// testbed alone: every robot with goals takes its next action each step (§3.3.1),
    /// as the mission did, except where a `stall` event says a faulty motor undid it.
    /// `None` if the actions were not kept or do not fit. The tests' check that the
    /// recorded actions are the mission's.
    #[cfg(test)]
    pub(crate) fn replay_poses(
        &self,
        testbed: &crate::model::testbed::Testbed,
        start: &[crate::model::robot::Pose],
        steps: u64,
    ) -> Option<Vec<crate::model::robot::Pose>> {
        let log = self.actions.as_ref()?;
        let finished = self.finished_at(start.len());
        let stalls: std::collections::HashSet<(u64, usize)> = self
            .events
            .iter()
            .filter(|(_, e)| matches!(e, Event::Stall { .. }))
            .map(|&(step, e)| (step, e.robot()))
            .collect();
        let mut poses = start.to_vec();
        let mut next = 0;
        for step in 1..=steps {
            for (r, (pose, done)) in poses.iter_mut().zip(&finished).enumerate() {
                if done.is_none_or(|f| step <= f) {
                    if next == log.len() {
                        return None;
                    }
                    if !stalls.contains(&(step, r)) {
                        *pose = pose.after(testbed, log.get(next));
                    }
                    next += 1;
                }
            }
        }
        (next == log.len()).then_some(poses)
    }

    /// The team's measures over time: a row at step 0, every `every` steps, and at the
    /// last step, `steps`.
    pub fn series(&self, steps: u64, every: u64) -> Vec<SeriesRow> {
        let mut rows = Vec::new();
        let mut now = SeriesRow::default();
        let mut events = self.events.iter().peekable();
        let mut at = 0;
        loop {
            while let Some(&&(step, e)) = events.peek() {
                if step > at {
                    break;
                }
                now.count(e);
                events.next();
            }
            now.step = at;
            rows.push(now);
            match next_row(at, every, steps) {
                Some(next) => at = next,
                None => return rows,
            }
        }
    }
}

/// The step of the series row after the one at `at` in a mission of `steps` steps, if
/// any: rows fall at step 0, every `every` steps and at the last step, in `run --series`
/// and in a sweep's `series.csv` alike.
pub fn next_row(at: u64, every: u64, steps: u64) -> Option<u64> {
    (at < steps).then(|| (at + every.max(1)).min(steps))
}

impl Recorder for Recording {
    const ON: bool = true;

    fn action(&mut self, _: usize, action: Action) {
        if let Some(log) = &mut self.actions {
            log.push(action);
        }
    }

    fn event(&mut self, step: u64, event: Event) {
        self.events.push((step, event));
    }
}

/// The team's measures up to a step: a row of `run --series`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct SeriesRow {
    pub step: u64,
    /// Mission goals achieved, by all robots together.
    pub goals_achieved: u64,
    pub subgoals_achieved: u64,
    pub robots_finished: u64,
    pub cues_found: u64,
    pub routes_by_experience: u64,
    pub map_contribution: u64,
    pub routes_received: u64,
    pub rgc: u64,
    pub rrgc: u64,
    pub cm: u64,
    pub sas: u64,
    pub count: u64,
    pub refusals_at_zero: u64,
    pub refusals_above_zero: u64,
    pub refusals_when_finished: u64,
    pub abstentions: u64,
}

impl SeriesRow {
    fn count(&mut self, e: Event) {
        match e {
            Event::Arrive { .. } => self.cues_found += 1,
            Event::Achieve { subgoal: false, .. } => self.goals_achieved += 1,
            Event::Achieve { subgoal: true, .. } => self.subgoals_achieved += 1,
            Event::Finish { .. } => self.robots_finished += 1,
            Event::Goal { .. } | Event::Redundant { .. } | Event::Counter { .. } => {}
            Event::Learn {
                map_contribution, ..
            } => {
                self.routes_by_experience += 1;
                self.map_contribution += map_contribution as u64;
            }
            Event::Rgc { .. } => self.rgc += 1,
            Event::RRgc { .. } => self.rrgc += 1,
            Event::Refuse {
                at_zero, finished, ..
            } => {
                if at_zero {
                    self.refusals_at_zero += 1;
                } else {
                    self.refusals_above_zero += 1;
                }
                self.refusals_when_finished += finished as u64;
            }
            Event::Cm { .. } => self.cm += 1,
            Event::Sas { .. } => {
                self.sas += 1;
                self.routes_received += 1;
            }
            Event::Abstain { .. } => self.abstentions += 1,
            Event::Count { .. } => self.count += 1,
            // The end, and chapter 5's events, which have no columns: a series keeps the
            // columns it had before they existed.
            e => debug_assert!(matches!(e, Event::End { .. }) || e.kind().is_beyond_thesis()),
        }
    }

    /// The messages counted so far.
    pub fn messages(&self) -> MessageCounts {
        MessageCounts {
            rgc: self.rgc,
            rrgc: self.rrgc,
            cm: self.cm,
            sas: self.sas,
            count: self.count,
            ..MessageCounts::default()
        }
    }
}

/// One line of `run --trace`: the step, then the event's kind and fields.
#[derive(Serialize)]
struct TraceLine<'a> {
    step: u64,
    #[serde(flatten)]
    event: &'a Event,
}

/// The events as JSON lines, one object per event.
pub fn trace_lines(events: &[(u64, Event)]) -> String {
    let mut out = String::new();
    for (step, event) in events {
        let line = TraceLine { step: *step, event };
        out.push_str(&serde_json::to_string(&line).expect("an event serialises"));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mission::{GoalOrder, Mission, MissionConfig, MissionResult, Tally};
    use crate::model::policy::{Credit, Policy, K};
    use crate::model::robot::Pose;
    use crate::model::testbed::Testbed;
    use strum::IntoEnumIterator;

    /// A goal as the page lists it: its cue, its root and who offered it.
    type Listed = (Cue, Cue, Option<usize>);

    /// What the watch page holds once it has applied a whole recording, applied as
    /// watch.js's `apply` does: simple counts of the events it is given, the goal lists
    /// from `goal`, `achieve` and `redundant` events, the counters from `counter` events.
    struct Replayed {
        /// Each robot's tally and messages sent.
        tallies: Vec<(Tally, MessageCounts)>,
        goals: Vec<Vec<Listed>>,
        /// c[j][i] at `j * robots + i`: credits and value, `None` if never told.
        counters: Vec<Option<(u32, f64)>>,
    }

    fn replay(rec: &Recording, robots: usize) -> Replayed {
        let mut page = Replayed {
            tallies: vec![(Tally::default(), MessageCounts::default()); robots],
            goals: vec![Vec::new(); robots],
            counters: vec![None; robots * robots],
        };
        let remove = |list: &mut Vec<Listed>, cue: Cue| {
            let at = list.iter().position(|g| g.0 == cue);
            list.remove(at.expect("a goal removed was in the list"));
        };
        for &(step, e) in rec.events() {
            count(&mut page.tallies, step, e);
            match e {
                Event::Achieve { robot, cue, .. }
                | Event::Redundant { robot, cue, .. }
                | Event::Transfer {
                    robot, goal: cue, ..
                } => remove(&mut page.goals[robot], cue),
                Event::Goal {
                    robot,
                    cue,
                    root,
                    offered_by,
                    ..
                } => page.goals[robot].push((cue, root, offered_by)),
                Event::Counter {
                    robot,
                    peer,
                    credits,
                    value,
                } => page.counters[robot * robots + peer] = Some((credits, value)),
                _ => {}
            }
        }
        let finished = rec.finished_at(robots);
        let log = rec.actions().unwrap();
        let mut next = 0;
        for step in 1.. {
            if next == log.len() {
                break;
            }
            for (r, done) in finished.iter().enumerate() {
                if done.is_none_or(|f| step <= f) {
                    page.tallies[r].0.steps += 1;
                    next += 1;
                }
            }
        }
        page
    }

    /// What one event adds to the tallies and messages counted so far, as watch.js
    /// counts it: by its kind and flags alone.
    fn count(out: &mut [(Tally, MessageCounts)], step: u64, e: Event) {
        let (t, m) = &mut out[e.robot()];
        match e {
            Event::Arrive { .. } => t.cues_found += 1,
            Event::Achieve { subgoal: true, .. } => t.subgoals_achieved += 1,
            Event::Achieve { subgoal: false, .. } => t.goals_achieved += 1,
            Event::Goal { subgoal, .. } => t.subgoals_added += subgoal as u64,
            Event::Learn {
                map_contribution,
                subgoal,
                mission_goal,
                ..
            } => {
                t.routes_by_experience += 1;
                t.map_contribution += map_contribution as u64;
                t.subgoal_routes_by_experience += subgoal as u64;
                t.routes_to_mission_goals += mission_goal as u64;
            }
            Event::Rgc { subgoal, .. } => {
                m.rgc += 1;
                if subgoal {
                    t.rgc_subgoal += 1
                } else {
                    t.rgc_auto_rooted += 1
                }
            }
            Event::RRgc { first, .. } => {
                m.rrgc += 1;
                t.rgc_answered += first as u64;
            }
            Event::Refuse {
                at_zero, finished, ..
            } => {
                if at_zero {
                    t.refusals_at_zero += 1
                } else {
                    t.refusals_above_zero += 1
                }
                t.refusals_when_finished += finished as u64;
                t.first_refusal.get_or_insert(step);
            }
            Event::Cm { .. } => m.cm += 1,
            Event::Sas { to, .. } => {
                m.sas += 1;
                out[to].0.routes_received += 1;
            }
            Event::Abstain { .. } => t.abstentions += 1,
            Event::Count { .. } => m.count += 1,
            Event::Rtc { .. } => m.rtc += 1,
            Event::RRtc { .. } => m.rrtc += 1,
            Event::Transfer { .. } | Event::Leader { .. } => {}
            Event::Finish { .. } | Event::Redundant { .. } | Event::Counter { .. } => {}
            Event::Seek { .. }
            | Event::Change { .. }
            | Event::Displace { .. }
            | Event::Fault { .. }
            | Event::Stall { .. }
            | Event::Utility { .. }
            | Event::Alarm { .. }
            | Event::End { .. } => {}
        }
    }

    /// The engine's own state at the end of the mission, read through the library from a
    /// mission nobody records: each robot's goal list, and every counter c[j][i] (j ≠ i)
    /// as credits and value, `None` on the diagonal.
    type EngineEnd = (Vec<Vec<Listed>>, Vec<Option<(u32, f64)>>);

    fn engine_end(testbed: &Testbed, config: MissionConfig, seed: u64) -> EngineEnd {
        let mut m = Mission::new(testbed, config, seed).unwrap();
        while !m.is_over() {
            m.step();
        }
        let cue = |id| testbed.cue(id);
        let goals = m
            .team()
            .iter()
            .map(|x| {
                x.goals()
                    .iter()
                    .map(|g| (cue(g.cue), cue(g.root), g.offered_by))
                    .collect()
            })
            .collect();
        let n = config.robots;
        let c = m.counters();
        let counters = (0..n * n)
            .map(|at| {
                let (j, i) = (at / n, at % n);
                (j != i).then(|| (c.get(j, i), c.value(j, i)))
            })
            .collect();
        (goals, counters)
    }

    fn check(testbed: &Testbed, config: MissionConfig, seed: u64) -> (MissionResult, Recording) {
        let plain = Mission::new(testbed, config, seed).unwrap().run();
        let m = Mission::recorded(testbed, config, seed, Recording::new(true)).unwrap();
        let start: Vec<Pose> = m.team().iter().map(|x| x.pose()).collect();
        let mut m = m;
        while !m.is_over() {
            m.step();
        }
        let poses: Vec<Pose> = m.team().iter().map(|x| x.pose()).collect();
        let (result, rec) = m.run_recorded();
        assert_eq!(result, plain, "recording changed the mission");
        let replayed = rec.replay_poses(testbed, &start, result.steps_run).unwrap();
        assert_eq!(replayed, poses, "the actions replay to the final poses");
        let ends: Vec<(usize, usize, Heading)> = rec
            .events()
            .iter()
            .filter_map(|&(step, e)| match e {
                Event::End { x, y, heading, .. } if step == result.steps_run => {
                    Some((x, y, heading))
                }
                _ => None,
            })
            .collect();
        let at = |p: &Pose| {
            (
                testbed.coords(p.cell).0,
                testbed.coords(p.cell).1,
                p.heading,
            )
        };
        assert_eq!(ends, poses.iter().map(at).collect::<Vec<_>>());
        let page = replay(&rec, config.robots);
        for (x, (tally, sent)) in result.robots.iter().zip(&page.tallies) {
            assert_eq!(x.tally, *tally, "robot {}", x.robot);
            assert_eq!(x.messages_sent, *sent, "robot {}", x.robot);
        }
        let (goals, counters) = engine_end(testbed, config, seed);
        for (r, (page, engine)) in page.goals.iter().zip(&goals).enumerate() {
            assert_eq!(page, engine, "robot {r}'s goal list");
        }
        // Values by their bits: the page must show the number the rule compared.
        let n = config.robots;
        for (at, (page, engine)) in page.counters.iter().zip(&counters).enumerate() {
            let bits = |c: &Option<(u32, f64)>| c.map(|(k, v)| (k, v.to_bits()));
            assert_eq!(
                bits(page),
                bits(engine),
                "c[{}][{}]: the page has {page:?}, the engine {engine:?}",
                at / n,
                at % n
            );
        }
        assert_eq!(
            rec.finished_at(config.robots),
            result
                .robots
                .iter()
                .map(|x| x.finished_at)
                .collect::<Vec<_>>()
        );
        let last = *rec.series(result.steps_run, 1000).last().unwrap();
        assert_eq!(last.step, result.steps_run);
        assert_eq!(last.messages(), result.messages);
        (result, rec)
    }

    /// A case of [`every_option_value_replays_to_the_engine`]: its label, testbed and
    /// configuration.
    type Case<'t> = (String, &'t Testbed, MissionConfig);

    /// The base mission of [`every_option_value_replays_to_the_engine`], small, at k = 1,
    /// so that it credits and refuses.
    fn option_base() -> MissionConfig {
        MissionConfig {
            robots: 6,
            goals: 16,
            policy: Policy::Local { k: K::Finite(1.0) },
            max_steps: 400_000,
            ..MissionConfig::default()
        }
    }

    /// Every value of every two- or three-valued option, on the base: each taken from the
    /// option's own list of names, so a value added later is covered too. The mismatch
    /// option runs on the dotted testbed, where routes can mismatch at all.
    fn enum_cases<'t>(kirke: &'t Testbed, dotted: &'t Testbed) -> Vec<Case<'t>> {
        use crate::model::memory::Mismatch;
        use crate::model::mission::{
            CreditFor, FinishedAnswer, GoalSequence, KnownOffer, OwnRoute, Regenerate, RgcGoal,
            RgcWhen, StartCells,
        };
        use crate::model::robot::Blocked;
        use strum::VariantNames;

        let base = option_base();
        let mut cases: Vec<Case<'t>> = Vec::new();
        macro_rules! every {
            ($ty:ty, $name:literal, |$c:ident, $v:ident| $set:expr) => {
                for name in <$ty as VariantNames>::VARIANTS {
                    let $v: $ty = name.parse().unwrap();
                    let mut $c = base;
                    $set;
                    cases.push((format!("{} {name}", $name), kirke, $c));
                }
            };
        }
        every!(Credit, "credit", |c, v| c.credit = v);
        every!(CreditFor, "credit_for", |c, v| c.exchange.credit_for = v);
        every!(RgcGoal, "rgc_goal", |c, v| c.exchange.rgc_goal = v);
        every!(RgcWhen, "rgc_when", |c, v| c.exchange.rgc_when = v);
        every!(OwnRoute, "own_route", |c, v| c.exchange.own_route = v);
        every!(FinishedAnswer, "finished_answer", |c, v| c
            .exchange
            .finished_answer =
            v);
        every!(KnownOffer, "known_offer", |c, v| c.exchange.known_offer = v);
        every!(Regenerate, "regenerate", |c, v| c.exchange.regenerate = v);
        every!(Blocked, "blocked", |c, v| c.blocked = v);
        every!(StartCells, "start_cells", |c, v| c.start_cells = v);
        every!(GoalSequence, "goal_list", |c, v| c.goal_list = v);
        every!(GoalOrder, "goal_order", |c, v| c.goal_order = v);
        for name in <Mismatch as VariantNames>::VARIANTS {
            let mismatch = name.parse().unwrap();
            let c = MissionConfig { mismatch, ..base };
            cases.push((format!("mismatch {name} (dotted)"), dotted, c));
        }
        cases
    }

    /// The policies, k from ∞ to below 0, counter priors, and what decides the counters
    /// crossed: who credits, for what, under which rule, from which start.
    fn counter_cases(kirke: &Testbed) -> Vec<Case<'_>> {
        use crate::model::mission::CreditFor;
        use crate::model::policy::PolicyKind;

        let base = option_base();
        let mut cases: Vec<Case<'_>> = Vec::new();
        for &kind in PolicyKind::ALL {
            let policy = Policy::new(kind, K::Finite(1.0), 1.0);
            let c = MissionConfig { policy, ..base };
            cases.push((format!("policy {}", kind.name()), kirke, c));
        }
        for k in ["inf", "2", "0.5", "0", "-1"] {
            let k: K = k.parse().unwrap();
            for kind in [PolicyKind::Local, PolicyKind::Probabilistic] {
                let policy = Policy::new(kind, k, 1.0);
                let c = MissionConfig { policy, ..base };
                cases.push((format!("{} k {k}", kind.name()), kirke, c));
            }
        }
        for counter_prior in [1.0, 0.5, 2.5] {
            let c = MissionConfig {
                counter_prior,
                ..base
            };
            cases.push((format!("counter_prior {counter_prior}"), kirke, c));
        }
        for credit in [Credit::Own, Credit::Overheard] {
            for credit_for in [CreditFor::Answer, CreditFor::Route, CreditFor::Offer] {
                for kind in [PolicyKind::Local, PolicyKind::Probabilistic] {
                    for prior in [0.0, 1.0] {
                        let mut c = MissionConfig {
                            credit,
                            policy: Policy::new(kind, K::Finite(1.0), 1.0),
                            counter_prior: prior,
                            ..base
                        };
                        c.exchange.credit_for = credit_for;
                        let (credit, credit_for) = (credit.name(), credit_for.name());
                        let label = format!(
                            "{credit} credit, for {credit_for}, {}, prior {prior}",
                            kind.name()
                        );
                        cases.push((label, kirke, c));
                    }
                }
            }
        }
        cases
    }

    /// Every value of every option of the model (the readings, the policies, k and the
    /// counter prior), one at a time from a base that credits and refuses, and the
    /// options that decide the counters crossed: the counters, goal lists and tallies a
    /// page applies from the recording are the engine's (tests/watch.rs does the same
    /// through the page itself, in Chromium).
    #[test]
    fn every_option_value_replays_to_the_engine() {
        let kirke = Testbed::kirke1998();
        let dotted = Testbed::built_in("kirke1998-dotted").unwrap();
        let mut cases = enum_cases(&kirke, &dotted);
        cases.extend(counter_cases(&kirke));
        let mut ends = std::collections::HashMap::new();
        for (label, testbed, config) in &cases {
            let seed = 7;
            // Shown with a failure: which case it was.
            eprintln!("{label}, seed {seed}");
            let (result, _) = check(testbed, *config, seed);
            assert!(result.robot_steps > 0, "{label}");
            ends.insert(label.clone(), engine_end(testbed, *config, seed).1);
        }
        // The options that change the counters did change them here, so the comparison
        // above had something to catch.
        let base_counters = &ends["credit own"];
        for label in [
            "credit overheard",
            "credit_for route",
            "credit_for offer",
            "counter_prior 1",
            "policy probabilistic",
        ] {
            assert_ne!(&ends[label], base_counters, "{label} changed no counter");
        }
    }

    /// The recorded actions and events give back exactly what the mission reports,
    /// robot by robot, under the thesis's rule and under rules with refusals, counts and
    /// abstentions; and recording changes no draw.
    #[test]
    fn a_recording_replays_to_the_mission() {
        let t = Testbed::kirke1998();
        let base = MissionConfig {
            goals: 16,
            ..MissionConfig::default()
        };
        let (r, _) = check(&t, base, 3);
        assert!(r.messages.sas > 0);
        let (r, _) = check(
            &t,
            MissionConfig {
                policy: Policy::Local { k: K::Finite(2.0) },
                goal_order: GoalOrder::Shuffled,
                ..base
            },
            4,
        );
        assert!(r.robots.iter().any(|x| x.tally.refusals_at_zero > 0));
        let (r, _) = check(
            &t,
            MissionConfig {
                policy: Policy::new(
                    crate::model::policy::PolicyKind::GlobalRg,
                    K::Finite(1.0),
                    1.0,
                ),
                credit: Credit::Overheard,
                robots: 6,
                ..base
            },
            5,
        );
        assert!(r.messages.count > 0);
        check(
            &t,
            MissionConfig {
                max_steps: 500,
                ..base
            },
            6,
        );
        // Directed search (§5.2) tells each step towards a goal in view, of a goal the
        // robot has.
        let (r, rec) = check(
            &t,
            MissionConfig {
                exploration: crate::model::exploration::Exploration::Directed,
                sense_radius: 6,
                ..base
            },
            7,
        );
        let seeks = rec
            .events()
            .iter()
            .filter(|(_, e)| matches!(e, Event::Seek { .. }))
            .count() as u64;
        assert!(seeks > 0 && seeks < r.robot_steps, "{seeks} seeks");
    }

    #[test]
    fn actions_pack_four_to_a_byte() {
        let mut log = ActionLog::default();
        let actions = [
            Action::Back,
            Action::Forward,
            Action::Left,
            Action::Right,
            Action::Back,
        ];
        for a in actions {
            log.push(a);
        }
        assert_eq!(log.len(), 5);
        assert_eq!(log.bytes(), &[0b01_10_00_11, 0b11]);
        for (i, a) in actions.iter().enumerate() {
            assert_eq!(log.get(i as u64), *a);
        }
    }

    /// A small mission, 3 robots and 4 goals, recorded without its actions.
    fn small_recorded() -> (MissionResult, Recording) {
        let t = Testbed::kirke1998();
        let c = MissionConfig {
            goals: 4,
            robots: 3,
            ..MissionConfig::default()
        };
        Mission::recorded(&t, c, 2, Recording::new(false))
            .unwrap()
            .run_recorded()
    }

    #[test]
    fn series_rows_fall_every_n_steps_and_at_the_end() {
        let (result, rec) = small_recorded();
        assert!(rec.actions().is_none());
        let rows = rec.series(result.steps_run, 1000);
        let steps: Vec<u64> = rows.iter().map(|r| r.step).collect();
        let mut expected: Vec<u64> = (0..=result.steps_run).step_by(1000).collect();
        if *expected.last().unwrap() != result.steps_run {
            expected.push(result.steps_run);
        }
        assert_eq!(steps, expected);
        assert!(rows
            .windows(2)
            .all(|w| w[0].goals_achieved <= w[1].goals_achieved));
        assert_eq!(rows.last().unwrap().goals_achieved, 12);
        assert_eq!(rows.last().unwrap().robots_finished, 3);
        assert_eq!(rows[0].goals_achieved, 0);
    }

    #[test]
    fn trace_lines_are_one_json_object_per_event() {
        let (_, rec) = small_recorded();
        let text = trace_lines(rec.events());
        assert_eq!(text.lines().count(), rec.events().len());
        let first: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
        assert_eq!(
            first,
            serde_json::json!({"step": 0, "kind": "goal", "robot": 0, "cue": "[A,red]", "root": "[A,red]", "offered_by": null, "subgoal": false})
        );
        let rrgc = text.lines().find(|l| l.contains("\"rrgc\"")).unwrap();
        let v: serde_json::Value = serde_json::from_str(rrgc).unwrap();
        for key in ["step", "robot", "to", "goal", "head", "len", "first"] {
            assert!(v.get(key).is_some(), "{key} in {rrgc}");
        }
        // The counters' start, after the goals of step 0: 3 robots, 6 counters.
        let start: Vec<serde_json::Value> = text
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .filter(|v: &serde_json::Value| v["kind"] == "counter" && v["step"] == 0)
            .collect();
        assert_eq!(start.len(), 6);
        assert_eq!(
            start[0],
            serde_json::json!({"step": 0, "kind": "counter", "robot": 0, "peer": 1, "credits": 0, "value": 0.0})
        );
        let kinds: Vec<&str> = EventKind::iter().map(|k| k.name()).collect();
        assert!(
            kinds.contains(&"rrgc") && kinds.contains(&"refuse"),
            "{kinds:?}"
        );
    }
}
