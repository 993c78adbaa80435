//! One mission (§3.3, §4.1): a team on a testbed, where every step each robot with goals takes one action, until all goals are achieved or the step limit is reached.

use std::fmt;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::model::bus::{Bus, Message, MessageCounts};
use crate::model::goals::{Goal, GoalList};
use crate::model::memory::{Chunk, ChunkId, Memory, Recorded};
use crate::model::policy::{Credit, PeerCounters, Policy, K};
use crate::model::record::{Event, NoRecorder, Recorder};
use crate::model::robot::{Action, Pose};
use crate::model::testbed::{Colour, Cue, CueId, Testbed};

/// The default chunk limit M. The reason for the value is in docs/MODEL.md, "The chunk limit M".
pub const DEFAULT_CHUNK_LIMIT: usize = 150;
/// The default step limit, after which a mission is reported as censored.
pub const DEFAULT_MAX_STEPS: u64 = 2_000_000;

/// The random generator of a mission: ChaCha with 8 rounds, portable and reproducible on
/// every platform, seeded with `seed_from_u64`.
pub type MissionRng = ChaCha8Rng;

/// What a mission is: the team, its goals, how it shares, and its limits. The defaults
/// are the thesis's Experiment 2 (§4.2.1): 15 robots, 56 goals, k = ∞.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MissionConfig {
    pub robots: usize,
    pub goals: usize,
    pub policy: Policy,
    /// Who credits a robot that answers an RGC (for the policies that use peer counters).
    pub credit: Credit,
    pub goal_order: GoalOrder,
    pub chunk_limit: usize,
    pub max_steps: u64,
}

impl Default for MissionConfig {
    fn default() -> MissionConfig {
        MissionConfig {
            robots: 15,
            goals: 56,
            policy: Policy::Local { k: K::Infinite },
            credit: Credit::Own,
            goal_order: GoalOrder::Same,
            chunk_limit: DEFAULT_CHUNK_LIMIT,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

/// The order of each robot's goal list (§4.2.3 gives the goals, not their order).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GoalOrder {
    /// Every robot lists the goals in the same order (docs/MODEL.md, "The goal list").
    #[default]
    Same,
    /// Each robot lists them in its own random order, drawn at the start of the mission.
    Shuffled,
}

impl GoalOrder {
    pub fn name(self) -> &'static str {
        match self {
            GoalOrder::Same => "same",
            GoalOrder::Shuffled => "shuffled",
        }
    }
}

impl std::str::FromStr for GoalOrder {
    type Err = String;

    fn from_str(s: &str) -> Result<GoalOrder, String> {
        match s {
            "same" => Ok(GoalOrder::Same),
            "shuffled" => Ok(GoalOrder::Shuffled),
            _ => Err(format!(
                "'{s}' is not a goal order: expected 'same' or 'shuffled'"
            )),
        }
    }
}

/// A mission that cannot be set up on the given testbed.
#[derive(Clone, Debug, PartialEq)]
pub enum ConfigError {
    NoRobots,
    TooManyRobots {
        robots: usize,
        starts: usize,
        testbed: String,
    },
    NoGoals,
    MissingGoal {
        goals: usize,
        index: usize,
        cue: Cue,
        testbed: String,
    },
    ChunkLimit(usize),
    NoSteps,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::NoRobots => f.write_str("robots must be at least 1"),
            ConfigError::TooManyRobots {
                robots,
                starts,
                testbed,
            } => write!(
                f,
                "{robots} robots but testbed '{testbed}' has only {starts} start cells"
            ),
            ConfigError::NoGoals => f.write_str("goals must be at least 1"),
            ConfigError::MissingGoal {
                goals,
                index,
                cue,
                testbed,
            } => write!(
                f,
                "{goals} goals need cue {cue} (goal {} of {goals}: the first goals are A in red, \
                 green, yellow, blue, then B, ...), but testbed '{testbed}' has no such cue",
                index + 1
            ),
            ConfigError::ChunkLimit(m) => write!(
                f,
                "chunk limit must be at least 2 (a head and one move), not {m}"
            ),
            ConfigError::NoSteps => f.write_str("max steps must be at least 1"),
        }
    }
}

impl std::error::Error for ConfigError {}

impl ConfigError {
    /// The parameter at fault, as a command-line flag or spec key names it.
    pub fn parameter(&self) -> &'static str {
        match self {
            ConfigError::NoRobots | ConfigError::TooManyRobots { .. } => "robots",
            ConfigError::NoGoals | ConfigError::MissingGoal { .. } => "goals",
            ConfigError::ChunkLimit(_) => "chunk-limit",
            ConfigError::NoSteps => "max-steps",
        }
    }
}

/// §4.2.3: "Each robot's n goals were the first n letters of the alphabet in red, green,
/// yellow and blue", i.e. the first n/4 letters in each colour, the same for every
/// robot. They are listed letter by letter, colours in that order: [A,red], [A,green],
/// [A,yellow], [A,blue], [B,red], ... so any n takes the first n of this sequence.
pub fn mission_goals(testbed: &Testbed, n: usize) -> Result<Vec<CueId>, ConfigError> {
    if n == 0 {
        return Err(ConfigError::NoGoals);
    }
    let mut goals = Vec::with_capacity(n);
    for index in 0..n {
        let letter = (b'A' + (index / 4).min(25) as u8) as char;
        let colour = Colour::GOAL_ORDER[index % 4];
        let cue = Cue { letter, colour };
        match testbed.cue_id(cue) {
            Some(id) if index / 4 < 26 => goals.push(id),
            _ => {
                return Err(ConfigError::MissingGoal {
                    goals: n,
                    index,
                    cue,
                    testbed: testbed.name().to_string(),
                })
            }
        }
    }
    Ok(goals)
}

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

/// One robot of the team: its body, its memory, its goals and its counts.
#[derive(Clone, Debug)]
pub struct Member {
    pose: Pose,
    memory: Memory,
    goals: GoalList,
    tally: Tally,
    finished_at: Option<u64>,
}

impl Member {
    pub fn pose(&self) -> Pose {
        self.pose
    }

    pub fn memory(&self) -> &Memory {
        &self.memory
    }

    pub fn goals(&self) -> &GoalList {
        &self.goals
    }

    pub fn tally(&self) -> &Tally {
        &self.tally
    }

    /// The step at which the robot achieved its last goal.
    pub fn finished_at(&self) -> Option<u64> {
        self.finished_at
    }
}

/// An rRGC as the requester sees it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Offer {
    from: usize,
    head: CueId,
    len: usize,
}

/// A mission in progress: a plain value to build, step and inspect. `R` hears every
/// action and event ([`crate::model::record`]); by default nothing does.
#[derive(Clone, Debug)]
pub struct Mission<'t, R: Recorder = NoRecorder> {
    testbed: &'t Testbed,
    config: MissionConfig,
    /// By cue: whether it is one of the mission goals every robot was given.
    is_mission_goal: Vec<bool>,
    team: Vec<Member>,
    counters: PeerCounters,
    /// The team-wide counts the global rules assume (kept under every policy; broadcast,
    /// and so counted as messages, only under the rule that uses them).
    bus: Bus,
    rng: MissionRng,
    time: u64,
    /// Robots that still have goals.
    active: usize,
    /// Scratch buffers for one exchange, kept to avoid allocating in the loop.
    offers: Vec<Offer>,
    heads: Vec<(CueId, usize)>,
    recorder: R,
}

impl<'t> Mission<'t> {
    /// Places the team on the testbed's first start cells (in reading order) and gives
    /// every robot the mission goals. All randomness comes from `seed`.
    pub fn new(
        testbed: &'t Testbed,
        config: MissionConfig,
        seed: u64,
    ) -> Result<Mission<'t>, ConfigError> {
        Mission::recorded(testbed, config, seed, NoRecorder)
    }
}

impl<'t, R: Recorder> Mission<'t, R> {
    /// [`Mission::new`], telling `recorder` everything from the goals given at step 0
    /// on. The recorder draws nothing from the generator, so the mission is the same.
    pub fn recorded(
        testbed: &'t Testbed,
        config: MissionConfig,
        seed: u64,
        recorder: R,
    ) -> Result<Mission<'t, R>, ConfigError> {
        if config.robots == 0 {
            return Err(ConfigError::NoRobots);
        }
        if config.robots > testbed.starts().len() {
            return Err(ConfigError::TooManyRobots {
                robots: config.robots,
                starts: testbed.starts().len(),
                testbed: testbed.name().to_string(),
            });
        }
        if config.chunk_limit < 2 {
            return Err(ConfigError::ChunkLimit(config.chunk_limit));
        }
        if config.max_steps == 0 {
            return Err(ConfigError::NoSteps);
        }
        let goals = mission_goals(testbed, config.goals)?;
        let cues = testbed.cues().len();
        let mut is_mission_goal = vec![false; cues];
        for g in &goals {
            is_mission_goal[g.index()] = true;
        }
        let mut rng = MissionRng::seed_from_u64(seed);
        let team = testbed.starts()[..config.robots]
            .iter()
            .map(|&start| {
                let memory = Memory::new(cues, config.chunk_limit);
                let mut order = goals.clone();
                if config.goal_order == GoalOrder::Shuffled {
                    shuffle(&mut order, &mut rng);
                }
                let mut list = GoalList::new(cues);
                list.add_and_generate(order.iter().map(|&g| Goal::auto_rooted(g)), &memory);
                Member {
                    pose: Pose::at_start(testbed, start),
                    memory,
                    goals: list,
                    tally: Tally::default(),
                    finished_at: None,
                }
            })
            .collect();
        let mut mission = Mission {
            testbed,
            config,
            is_mission_goal,
            team,
            counters: PeerCounters::new(config.robots),
            bus: Bus::new(config.robots),
            rng,
            time: 0,
            active: config.robots,
            offers: Vec::new(),
            heads: Vec::new(),
            recorder,
        };
        for r in 0..mission.team.len() {
            mission.tell_goals(r, 0);
        }
        Ok(mission)
    }

    /// Tells the recorder of the event `event` builds, if anything records.
    #[inline(always)]
    fn tell(&mut self, event: impl FnOnce(&Self) -> Event) {
        if R::ON {
            let e = event(self);
            self.recorder.event(self.time, e);
        }
    }

    /// Tells the recorder of robot `r`'s goals from position `from` of its list on.
    fn tell_goals(&mut self, r: usize, from: usize) {
        if R::ON {
            let cue = |id: CueId| self.testbed.cue(id);
            let added: Vec<Event> = self.team[r]
                .goals
                .iter()
                .skip(from)
                .map(|g| Event::Goal {
                    robot: r,
                    cue: cue(g.cue),
                    root: cue(g.root),
                    offered_by: g.offered_by,
                })
                .collect();
            for e in added {
                self.recorder.event(self.time, e);
            }
        }
    }

    pub fn recorder(&self) -> &R {
        &self.recorder
    }

    /// Steps until the mission is over, tells the recorder where every robot ended,
    /// and reports the mission with what the recorder kept.
    pub fn run_recorded(mut self) -> (MissionResult, R) {
        while !self.is_over() {
            self.step();
        }
        for r in 0..self.team.len() {
            self.tell(|m| {
                let pose = m.team[r].pose;
                let (x, y) = m.testbed.coords(pose.cell);
                Event::End {
                    robot: r,
                    x,
                    y,
                    heading: pose.heading,
                }
            });
        }
        (self.result(), self.recorder)
    }

    pub fn config(&self) -> &MissionConfig {
        &self.config
    }

    pub fn testbed(&self) -> &Testbed {
        self.testbed
    }

    /// Steps taken so far.
    pub fn time(&self) -> u64 {
        self.time
    }

    pub fn team(&self) -> &[Member] {
        &self.team
    }

    pub fn counters(&self) -> &PeerCounters {
        &self.counters
    }

    pub fn bus(&self) -> &Bus {
        &self.bus
    }

    /// Keeps every message sent from now on, readable with `bus().trace()`.
    pub fn trace_messages(&mut self) {
        self.bus.record_trace();
    }

    /// Puts robot `r` at `pose`, for a scripted scenario. What it learns goes on from
    /// there as if it had walked there: arriving at a cue from the new pose heads a chunk.
    pub fn place(&mut self, r: usize, pose: Pose) {
        self.team[r].pose = pose;
    }

    /// Robot `r` takes `action` now, for a scripted scenario: as if it had recalled or
    /// babbled it, with everything that follows (learning, arrival, exchange).
    pub fn act_as(&mut self, r: usize, action: Action) {
        self.take(r, action);
    }

    /// Stores `route` in robot `r`'s memory, for a scripted scenario: as if the robot had
    /// learned it (or received it, by the route's origin).
    pub fn learn(&mut self, r: usize, route: Chunk) -> ChunkId {
        self.team[r].memory.store(route)
    }

    /// Whether every robot has achieved all its goals.
    pub fn is_complete(&self) -> bool {
        self.active == 0
    }

    /// Whether the mission has ended: complete, or out of steps (censored).
    pub fn is_over(&self) -> bool {
        self.is_complete() || self.time >= self.config.max_steps
    }

    /// One time step: each robot that has goals, in index order, takes one action, and
    /// any exchange it starts completes within its turn (docs/MODEL.md, "Order within a
    /// step"). §3.3.1: "If the robot achieves all its goals ... it stops searching and
    /// remains still".
    pub fn step(&mut self) {
        self.time += 1;
        for r in 0..self.team.len() {
            if !self.team[r].goals.is_empty() {
                // `take` notes when the robot achieves its last goal: goals go only on
                // an arrival, so only an arrival needs the check.
                self.act(r);
                debug_assert!(!self.team[r].goals.is_empty() || self.team[r].finished_at.is_some());
            }
        }
    }

    /// Steps until the mission is over, and reports it.
    pub fn run(mut self) -> MissionResult {
        while !self.is_over() {
            self.step();
        }
        self.result()
    }

    /// §3.3.2: recall the next SAP, babbling on a null action, and take the action.
    fn act(&mut self, r: usize) {
        let action = match self.team[r].memory.recalled_action() {
            Some(a) => a,
            None => Action::babble(&mut self.rng),
        };
        self.take(r, action);
    }

    /// Robot `r` takes `action`, senses the cell in front and records the SAP; on coming
    /// to face a cue it tallies any route this completed and handles the arrival.
    fn take(&mut self, r: usize, action: Action) {
        let testbed = self.testbed;
        self.recorder.action(r, action);
        let m = &mut self.team[r];
        let before = m.pose;
        // Move and sense before storing anything, so the testbed is read once.
        let after = before.after(testbed, action);
        let sense = after.sense(testbed);
        m.pose = after;
        m.tally.steps += 1;
        if let Recorded::AtCue { cue, learned, .. } = m.memory.record(action, sense) {
            if let Some(id) = learned {
                self.tally_route(r, id);
            }
            // A robot that bumps into the cue it already faces has not found it anew
            // (docs/MODEL.md, "Arriving at a cue").
            if self.team[r].pose != before {
                let had_goals = !self.team[r].goals.is_empty();
                self.arrive(r, cue);
                if had_goals && self.team[r].goals.is_empty() {
                    self.team[r].finished_at = Some(self.time);
                    self.active -= 1;
                    self.tell(|_| Event::Finish { robot: r });
                }
            }
        }
    }

    /// Classifies a route robot `r` has just learned by experience.
    fn tally_route(&mut self, r: usize, id: ChunkId) {
        self.tell(|m| {
            let route = m.team[r].memory.chunk(id);
            let tail = route.tail().expect("a route has a tail");
            let goal = m.team[r].goals.get(tail);
            Event::Learn {
                robot: r,
                head: m.testbed.cue(route.head().expect("a route has a head")),
                tail: m.testbed.cue(tail),
                len: route.len(),
                map_contribution: goal.is_some_and(|g| g.is_auto_rooted()),
                subgoal: goal.is_some_and(|g| !g.is_auto_rooted()),
                mission_goal: m.is_mission_goal[tail.index()],
            }
        });
        let m = &mut self.team[r];
        let tail = m.memory.chunk(id).tail().expect("a route has a tail");
        m.tally.routes_by_experience += 1;
        if self.is_mission_goal[tail.index()] {
            m.tally.routes_to_mission_goals += 1;
        }
        if let Some(goal) = m.goals.get(tail) {
            if goal.is_auto_rooted() {
                m.tally.map_contribution += 1;
                if let Policy::GlobalRg { .. } = self.config.policy {
                    let value = m.tally.map_contribution;
                    self.bus.send(Message::Count { from: r, value });
                    self.tell(|_| Event::Count { robot: r, value });
                }
            } else {
                m.tally.subgoal_routes_by_experience += 1;
            }
        }
    }

    /// Robot `r` has come to face cue `here`. In the thesis's order:
    /// 1. §3.3.3: if `here` is a goal it is achieved and removed (with the goals that
    ///    depended on it); a subgoal sends the robot on towards its root, by its own
    ///    route or, for a goal another robot offered, by a CM to that robot;
    /// 2. §3.3.3: otherwise it tries its goals in order for a route of its own from here;
    /// 3. §3.3.4.1: failing that it broadcasts an RGC for its first goal;
    /// 4. failing all, it goes on babbling into the chunk now headed `here`.
    fn arrive(&mut self, r: usize, here: CueId) {
        self.team[r].tally.cues_found += 1;
        self.tell(|m| Event::Arrive {
            robot: r,
            cue: m.testbed.cue(here),
        });
        if let Some(goal) = self.team[r].goals.achieve(here) {
            self.tell(|m| Event::Achieve {
                robot: r,
                cue: m.testbed.cue(goal.cue),
                root: m.testbed.cue(goal.root),
                subgoal: !goal.is_auto_rooted(),
            });
            if goal.is_auto_rooted() {
                self.team[r].tally.goals_achieved += 1;
            } else {
                self.team[r].tally.subgoals_achieved += 1;
                if self.head_for_root(r, goal) {
                    return;
                }
            }
        }
        let m = &mut self.team[r];
        if m.goals.is_empty() {
            return;
        }
        let goals = &m.goals;
        if let Some(id) = m.memory.route_to_first_goal(here, |c| goals.rank(c)) {
            m.memory.follow(id);
            return;
        }
        let team = &self.team;
        let counts = |j: usize| (team[j].tally.rgc_answered, team[j].tally.map_contribution);
        if self.config.policy.abstains(r, team.len(), counts) {
            self.team[r].tally.abstentions += 1;
            self.tell(|_| Event::Abstain { robot: r });
            return;
        }
        if self.config.policy.shares() {
            self.request(r, here);
        }
    }

    /// §3.3.3 and §3.3.4.1: robot `r` has reached subgoal `goal.cue`; "before it removes
    /// goal Z, it notes that Z has root D" and follows a route from here to the root: its
    /// own shortest, or, if it has none and the goal came in an rRGC, the one it asks
    /// the offering robot for with a CM. Returns whether it now follows a route.
    fn head_for_root(&mut self, r: usize, goal: Goal) -> bool {
        if let Some(id) = self.team[r].memory.best_route(goal.cue, goal.root) {
            self.team[r].memory.follow(id);
            return true;
        }
        match goal.offered_by {
            Some(from) => self.cue_match(r, from, goal.cue, goal.root),
            None => false,
        }
    }

    /// §3.3.4.1, §3.3.5: robot `r` at `head` sends CM(R, r, Q, head) to `from`, which
    /// always answers with its shortest route from `head` to `goal` ("my word is my
    /// bond") if it still has one; `r` stores the route and follows it.
    fn cue_match(&mut self, r: usize, from: usize, head: CueId, goal: CueId) -> bool {
        self.bus.send(Message::Cm {
            from: r,
            to: from,
            goal,
            head,
        });
        self.tell(|m| Event::Cm {
            robot: r,
            to: from,
            goal: m.testbed.cue(goal),
            head: m.testbed.cue(head),
        });
        let Some(id) = self.team[from].memory.best_route(head, goal) else {
            return false;
        };
        let route = self.team[from].memory.chunk(id).received();
        self.bus.send(Message::Sas {
            from,
            to: r,
            goal,
            head,
            len: route.len(),
        });
        self.tell(|m| Event::Sas {
            robot: from,
            to: r,
            goal: m.testbed.cue(goal),
            head: m.testbed.cue(head),
            len: route.len(),
        });
        let m = &mut self.team[r];
        let id = m.memory.store(route);
        m.memory.follow(id);
        m.tally.routes_received += 1;
        true
    }

    /// §3.3.4.1: robot `r`, at `here` with no route of its own to a goal, broadcasts
    /// RGC(r, Q) for its first goal Q. Each peer that the co-operation policy lets answer
    /// replies with an rRGC per route it has ending in Q, and is credited for it (§3.3.5;
    /// by `r` alone, or by every robot that hears it, as the credit reading says). If an
    /// offered route starts here, `r` takes the shortest (ties at random) by CM;
    /// otherwise every offered head becomes a goal rooted at Q, followed by goal
    /// generation on it.
    fn request(&mut self, r: usize, here: CueId) {
        let first = *self.team[r].goals.first().expect("r has goals");
        let goal = first.cue;
        self.bus.send(Message::Rgc { from: r, goal });
        self.tell(|m| Event::Rgc {
            robot: r,
            goal: m.testbed.cue(goal),
            subgoal: !first.is_auto_rooted(),
        });
        if first.is_auto_rooted() {
            self.team[r].tally.rgc_auto_rooted += 1;
        } else {
            self.team[r].tally.rgc_subgoal += 1;
        }
        self.offers.clear();
        for other in 0..self.team.len() {
            if other == r {
                continue;
            }
            // A peer with no route ending in Q has nothing to give or to withhold: the
            // rule decides only for the others, and only their refusals are counted.
            self.team[other].memory.offers(goal, &mut self.heads);
            if self.heads.is_empty() {
                continue;
            }
            if !self
                .config
                .policy
                .answers(&self.counters, other, r, &mut self.rng)
            {
                self.tally_refusal(other, r);
                continue;
            }
            self.credit(r, other);
            for i in 0..self.heads.len() {
                let (head, len) = self.heads[i];
                self.bus.send(Message::RRgc {
                    from: other,
                    to: r,
                    goal,
                    head,
                    len,
                });
                self.tell(|m| Event::RRgc {
                    robot: other,
                    to: r,
                    goal: m.testbed.cue(goal),
                    head: m.testbed.cue(head),
                    len,
                });
                self.offers.push(Offer {
                    from: other,
                    head,
                    len,
                });
            }
        }
        if let Some(offer) = self.shortest_offer(|o| o.head == here) {
            self.cue_match(r, offer.from, here, goal);
            return;
        }
        let mut new_goals = Vec::new();
        for i in 0..self.offers.len() {
            let head = self.offers[i].head;
            if self.team[r].goals.contains(head) || new_goals.iter().any(|g: &Goal| g.cue == head) {
                continue;
            }
            let offer = self.shortest_offer(|o| o.head == head).unwrap();
            new_goals.push(Goal {
                cue: head,
                root: goal,
                offered_by: Some(offer.from),
            });
        }
        let m = &mut self.team[r];
        let before = m.goals.len();
        m.tally.subgoals_added += m.goals.add_and_generate(new_goals, &m.memory) as u64;
        self.tell_goals(r, before);
    }

    /// Robot `responder` has ignored an RGC from `requester`: the measures of the
    /// thesis's explanations (§4.2.1) are counted here.
    fn tally_refusal(&mut self, responder: usize, requester: usize) {
        let zero = self.counters.get(responder, requester) == 0;
        let time = self.time;
        let m = &mut self.team[responder];
        if zero {
            m.tally.refusals_at_zero += 1;
        } else {
            m.tally.refusals_above_zero += 1;
        }
        if m.goals.is_empty() {
            m.tally.refusals_when_finished += 1;
        }
        m.tally.first_refusal.get_or_insert(time);
        let finished = m.goals.is_empty();
        self.tell(|_| Event::Refuse {
            robot: responder,
            to: requester,
            at_zero: zero,
            finished,
        });
    }

    /// §3.3.5: robot `responder` has answered `requester`'s RGC positively. Under the
    /// thesis's reading only the requester credits it; under the "overheard" reading
    /// every robot that hears the broadcast rRGC does. The team count c_i of §3.1 (the
    /// responder's `rgc_answered`) goes up too, announced by broadcast under the
    /// global-c rule.
    fn credit(&mut self, requester: usize, responder: usize) {
        match self.config.credit {
            Credit::Own => self.counters.credit(requester, responder),
            Credit::Overheard => {
                for j in (0..self.team.len()).filter(|&j| j != responder) {
                    self.counters.credit(j, responder);
                }
            }
        }
        let answered = &mut self.team[responder].tally.rgc_answered;
        *answered += 1;
        if let Policy::GlobalC { .. } = self.config.policy {
            let value = *answered;
            self.bus.send(Message::Count {
                from: responder,
                value,
            });
            self.tell(|_| Event::Count {
                robot: responder,
                value,
            });
        }
    }

    /// The shortest of the offers matching `pred`, ties broken uniformly at random
    /// (§3.3.4.1: "randomly selecting from the shortest ones").
    fn shortest_offer(&mut self, pred: impl Fn(&Offer) -> bool) -> Option<Offer> {
        let best = self
            .offers
            .iter()
            .filter(|o| pred(o))
            .map(|o| o.len)
            .min()?;
        let ties = self
            .offers
            .iter()
            .filter(|o| pred(o) && o.len == best)
            .count() as u32;
        let pick = if ties > 1 {
            self.rng.random_range(0..ties) as usize
        } else {
            0
        };
        self.offers
            .iter()
            .filter(|o| pred(o) && o.len == best)
            .nth(pick)
            .copied()
    }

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
        }
    }
}

/// Fisher–Yates, drawing `u32` bounds so 32- and 64-bit platforms agree.
fn shuffle<T>(xs: &mut [T], rng: &mut MissionRng) {
    for i in (1..xs.len()).rev() {
        let j = rng.random_range(0..=i as u32) as usize;
        xs.swap(i, j);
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::memory::{Origin, Sap};
    use crate::model::testbed::{Cell, Heading};

    /// A corridor with three red cues, each with one approach cell: A at the west end
    /// (faced westwards from (2,3)), B at the east end (faced eastwards from (6,3)) and C
    /// in the top wall (faced northwards from (4,1)). Three start cells face east.
    const CORRIDOR: &str = "\
map:
####C####
#>..>..>#
##.....##
#A.....B#
#########
colours:
....r....
.........
.........
.r.....r.
.........
";

    fn corridor() -> Testbed {
        Testbed::parse("corridor.txt", CORRIDOR).unwrap()
    }

    fn red(t: &Testbed, letter: char) -> CueId {
        t.cue_id(Cue {
            letter,
            colour: Colour::Red,
        })
        .unwrap()
    }

    fn config(robots: usize, goals: usize, policy: Policy) -> MissionConfig {
        MissionConfig {
            robots,
            goals,
            policy,
            chunk_limit: 50,
            max_steps: 100_000,
            ..MissionConfig::default()
        }
    }

    #[test]
    fn mission_goals_follow_the_thesis_order() {
        let t = Testbed::kirke1998();
        let goals = mission_goals(&t, 8).unwrap();
        let names: Vec<String> = goals.iter().map(|&g| t.cue(g).to_string()).collect();
        assert_eq!(
            names,
            [
                "[A,red]",
                "[A,green]",
                "[A,yellow]",
                "[A,blue]",
                "[B,red]",
                "[B,green]",
                "[B,yellow]",
                "[B,blue]"
            ]
        );
        assert_eq!(mission_goals(&t, 60).unwrap().len(), 60);
        let e = mission_goals(&t, 64).unwrap_err();
        assert!(e.to_string().contains("need cue [P,red]"), "{e}");
        assert_eq!(mission_goals(&t, 0).unwrap_err(), ConfigError::NoGoals);
    }

    #[test]
    fn bad_configurations_are_errors() {
        let t = Testbed::kirke1998();
        let e = |c: MissionConfig| Mission::new(&t, c, 1).unwrap_err().to_string();
        let base = MissionConfig::default();
        assert!(e(MissionConfig { robots: 0, ..base }).contains("at least 1"));
        assert!(e(MissionConfig { robots: 16, ..base }).contains("only 15 start cells"));
        assert!(e(MissionConfig {
            chunk_limit: 0,
            ..base
        })
        .contains("at least 2"));
        assert!(e(MissionConfig {
            chunk_limit: 1,
            ..base
        })
        .contains("at least 2"));
        assert!(e(MissionConfig { goals: 0, ..base }).contains("goals must be"));
        assert!(e(MissionConfig {
            max_steps: 0,
            ..base
        })
        .contains("max steps"));
    }

    /// A robot with no goals stands still; robots act until their goals are done.
    #[test]
    fn robots_without_goals_stand_still() {
        let t = corridor();
        let mut m = Mission::new(&t, config(2, 1, Policy::NoSharing), 3).unwrap();
        // Goal 1 is [A,red]. Run until robot 0 finishes, then check it stays put.
        while m.team()[0].finished_at().is_none() {
            m.step();
        }
        let pose = m.team()[0].pose();
        let steps = m.team()[0].tally().steps;
        for _ in 0..50 {
            if m.is_over() {
                break;
            }
            m.step();
        }
        assert_eq!(m.team()[0].pose(), pose);
        assert_eq!(m.team()[0].tally().steps, steps);
        // A robot achieves a goal by facing it.
        let t0 = &m.team()[0];
        assert_eq!(t0.tally().goals_achieved, 1);
    }

    /// §3.3.1: the robot has achieved its goal when it faces the cue.
    #[test]
    fn goal_is_achieved_on_facing_the_cue() {
        let t = corridor();
        let mut m = Mission::new(&t, config(1, 1, Policy::NoSharing), 11).unwrap();
        while !m.is_over() {
            m.step();
            let r = &m.team()[0];
            if r.goals().is_empty() {
                let sense = r.pose().sense(&t);
                assert_eq!(
                    sense.as_cue(),
                    t.cue_id(Cue {
                        letter: 'A',
                        colour: Colour::Red
                    })
                );
            }
        }
        assert!(m.is_complete());
        let res = m.result();
        assert_eq!(res.mission_time, Some(res.steps_run));
        assert!(!res.censored);
        assert_eq!(res.robot_steps, m.team()[0].tally().steps);
    }

    /// A mission that runs out of steps is censored and has no mission time.
    #[test]
    fn step_limit_censors() {
        let t = Testbed::kirke1998();
        let c = MissionConfig {
            max_steps: 10,
            ..MissionConfig::default()
        };
        let res = Mission::new(&t, c, 1).unwrap().run();
        assert!(res.censored);
        assert_eq!(res.mission_time, None);
        assert_eq!(res.steps_run, 10);
        assert_eq!(res.robot_steps, 150);
    }

    #[test]
    fn same_seed_same_mission() {
        let t = Testbed::kirke1998();
        let c = MissionConfig {
            goals: 8,
            ..MissionConfig::default()
        };
        let a = Mission::new(&t, c, 42).unwrap().run();
        let b = Mission::new(&t, c, 42).unwrap().run();
        assert_eq!(a, b);
        let d = Mission::new(&t, c, 43).unwrap().run();
        assert_ne!(a.robot_steps, d.robot_steps);
    }

    /// The route B→A on the corridor: from facing B, turn round and walk west to face A.
    fn route_b_to_a(t: &Testbed) -> Chunk {
        Chunk::route(
            red(t, 'B'),
            &[
                (Action::Right, Cell::OBSTACLE),
                (Action::Right, Cell::FREE),
                (Action::Forward, Cell::FREE),
                (Action::Forward, Cell::FREE),
                (Action::Forward, Cell::FREE),
                (Action::Forward, Cell::cue(red(t, 'A'))),
            ],
            Origin::Experience,
        )
    }

    /// The pose at (x, y) with heading h.
    fn pose(t: &Testbed, at: (usize, usize, Heading)) -> Pose {
        Pose {
            cell: t.index(at.0, at.1),
            heading: at.2,
        }
    }

    /// Two robots with the one goal [A,red]; robot 1 already knows B→A, and robot 0 is
    /// put facing `at`.
    fn scripted<'t>(t: &'t Testbed, policy: Policy, at: (usize, usize, Heading)) -> Mission<'t> {
        let mut m = Mission::new(t, config(2, 1, policy), 5).unwrap();
        m.trace_messages();
        m.learn(1, route_b_to_a(t));
        m.place(0, pose(t, at));
        m
    }

    const FACING_B: (usize, usize, Heading) = (6, 3, Heading::East);
    const FACING_C: (usize, usize, Heading) = (4, 1, Heading::North);

    /// §3.3.4.1: RGC, rRGC with the route's length, CM from where the robot stands, the
    /// SAS; the requester credits the responder (§3.3.5), stores the route as received
    /// and replays it to the goal.
    #[test]
    fn scripted_exchange_takes_the_route_from_here() {
        let t = corridor();
        let (a, b) = (red(&t, 'A'), red(&t, 'B'));
        let mut m = scripted(&t, Policy::Local { k: K::Infinite }, FACING_B);
        m.arrive(0, b);
        assert_eq!(
            m.bus().trace(),
            &[
                Message::Rgc { from: 0, goal: a },
                Message::RRgc {
                    from: 1,
                    to: 0,
                    goal: a,
                    head: b,
                    len: 6
                },
                Message::Cm {
                    from: 0,
                    to: 1,
                    goal: a,
                    head: b
                },
                Message::Sas {
                    from: 1,
                    to: 0,
                    goal: a,
                    head: b,
                    len: 6
                },
            ]
        );
        assert_eq!(m.counters().get(0, 1), 1, "robot 0 credits robot 1");
        assert_eq!(m.counters().get(1, 0), 0);
        assert_eq!(m.team()[1].tally().rgc_answered, 1);
        assert_eq!(m.team()[0].tally().routes_received, 1);
        assert!(m.team()[0].memory().replaying().is_some());
        for _ in 0..6 {
            m.act(0);
        }
        assert!(
            m.team()[0].goals().is_empty(),
            "the received route reached A"
        );
        assert_eq!(m.team()[0].tally().goals_achieved, 1);
        assert_eq!(m.team()[0].tally().routes_by_experience, 0);
        assert_eq!(m.team()[0].tally().map_contribution, 0);
        assert_eq!(m.team()[0].memory().mismatches(), 0);
    }

    /// §3.3.5: an ignored RGC draws no rRGC and earns the responder no credit.
    #[test]
    fn ignored_rgc_gets_no_offer_and_no_credit() {
        let t = corridor();
        let mut m = scripted(&t, Policy::Local { k: K::Finite(0.5) }, FACING_B);
        // With one peer, robot 1's mean is c[1][0] itself: 0.5 · 1 < 1 ignores robot 0.
        m.counters.set(1, 0, 1);
        m.arrive(0, red(&t, 'B'));
        assert_eq!(m.bus().trace().len(), 1, "only the RGC");
        assert_eq!(m.team()[1].tally().refusals_above_zero, 1);
        assert_eq!(m.counters().get(0, 1), 0);
        assert!(m.team()[0].memory().replaying().is_none());
    }

    /// §3.3.4.1: an offered head that is not where the robot stands becomes a goal
    /// rooted at Q, remembering who offered it; reaching it later sends the CM to that
    /// robot, which answers, and the robot follows the route to Q.
    #[test]
    fn offered_heads_become_goals_and_reaching_one_sends_a_cm() {
        let t = corridor();
        let (a, b, c) = (red(&t, 'A'), red(&t, 'B'), red(&t, 'C'));
        let mut m = scripted(&t, Policy::Local { k: K::Infinite }, FACING_C);
        m.arrive(0, c);
        let g = m.team()[0].goals().get(b).copied().unwrap();
        assert_eq!((g.cue, g.root, g.offered_by), (b, a, Some(1)));
        assert_eq!(m.bus().trace().len(), 2, "RGC and rRGC, no CM yet");
        m.place(0, pose(&t, FACING_B));
        m.arrive(0, b);
        let trace = m.bus().trace();
        assert_eq!(
            trace.len(),
            4,
            "no second RGC: the subgoal leads on to its root"
        );
        assert_eq!(
            trace[2],
            Message::Cm {
                from: 0,
                to: 1,
                goal: a,
                head: b
            }
        );
        assert_eq!(
            trace[3],
            Message::Sas {
                from: 1,
                to: 0,
                goal: a,
                head: b,
                len: 6
            }
        );
        assert!(!m.team()[0].goals().contains(b));
        assert_eq!(m.team()[0].tally().subgoals_achieved, 1);
        assert!(m.team()[0].memory().replaying().is_some());
    }

    /// §3.3.1: robots pass through each other "like ghosts": another robot neither
    /// blocks a move nor is sensed.
    #[test]
    fn robots_pass_through_each_other() {
        let t = corridor();
        let mut m = scripted(&t, Policy::NoSharing, (2, 1, Heading::East));
        m.place(
            1,
            Pose {
                cell: t.index(3, 1),
                heading: Heading::West,
            },
        );
        assert_eq!(m.team()[0].pose().sense(&t), Cell::FREE);
        m.take(0, Action::Forward);
        assert_eq!(m.team()[0].pose().cell, m.team()[1].pose().cell);
        m.take(0, Action::Forward);
        assert_eq!(m.team()[0].pose().cell, t.index(4, 1));
    }

    /// §3.3.5, "my word is my bond": a robot always answers a CM, even from a robot whose
    /// RGC it would now ignore.
    #[test]
    fn cm_is_answered_even_when_an_rgc_would_be_ignored() {
        let t = corridor();
        let (a, b, c) = (red(&t, 'A'), red(&t, 'B'), red(&t, 'C'));
        let mut m = scripted(&t, Policy::Local { k: K::Finite(0.5) }, FACING_C);
        m.arrive(0, c); // counters all 0: robot 1 answers and B_A becomes a goal
        assert!(m.team()[0].goals().contains(b));
        m.counters.set(1, 0, 1); // from now on robot 1 ignores robot 0's RGCs
        assert!(!m
            .config
            .policy
            .answers(&m.counters, 1, 0, &mut m.rng.clone()));
        m.place(0, pose(&t, FACING_B));
        m.arrive(0, b);
        let trace = m.bus().trace();
        assert_eq!(
            trace[trace.len() - 1],
            Message::Sas {
                from: 1,
                to: 0,
                goal: a,
                head: b,
                len: 6
            }
        );
        assert!(m.team()[0].memory().replaying().is_some());
    }

    /// §3.3.4.1: "a robot will always check if it has the relevant chunks itself before
    /// it bothers broadcasting".
    #[test]
    fn own_route_is_used_before_asking() {
        let t = corridor();
        let mut m = scripted(&t, Policy::Local { k: K::Infinite }, FACING_B);
        m.learn(0, route_b_to_a(&t));
        m.arrive(0, red(&t, 'B'));
        assert!(m.bus().trace().is_empty());
        assert!(m.team()[0].memory().replaying().is_some());
    }

    /// With no sharing nobody broadcasts.
    #[test]
    fn no_sharing_sends_nothing() {
        let t = corridor();
        let mut m = scripted(&t, Policy::NoSharing, FACING_B);
        m.arrive(0, red(&t, 'B'));
        assert!(m.bus().trace().is_empty());
        let res = Mission::new(&t, config(2, 1, Policy::NoSharing), 9)
            .unwrap()
            .run();
        assert_eq!(res.messages.total(), 0);
        assert!(!res.censored);
    }

    /// Ties between equally short offers from where the robot stands are broken at
    /// random, and both sides come up.
    #[test]
    fn ties_between_offers_are_random() {
        let t = corridor();
        let mut seen = [false; 2];
        for seed in 0..40 {
            let mut m =
                Mission::new(&t, config(3, 1, Policy::Local { k: K::Infinite }), seed).unwrap();
            m.trace_messages();
            m.learn(1, route_b_to_a(&t));
            m.learn(2, route_b_to_a(&t));
            m.place(0, pose(&t, FACING_B));
            m.arrive(0, red(&t, 'B'));
            let cm = m.bus().trace().iter().find_map(|x| match x {
                Message::Cm { to, .. } => Some(*to),
                _ => None,
            });
            seen[cm.unwrap() - 1] = true;
        }
        assert_eq!(seen, [true, true]);
    }

    /// A bump into the cue a robot already faces is not a new arrival, so it sends no
    /// RGC; turning away and back is one.
    #[test]
    fn bumping_into_a_faced_cue_is_not_an_arrival() {
        let t = corridor();
        let c = red(&t, 'C');
        let mut m = scripted(&t, Policy::Local { k: K::Infinite }, FACING_C);
        m.team[0].memory.record(Action::Forward, Cell::cue(c)); // a chunk headed C
        m.take(0, Action::Forward);
        assert_eq!(m.team()[0].pose().heading, Heading::North);
        assert_eq!(m.team()[0].tally().cues_found, 0);
        assert!(m.bus().trace().is_empty());
        assert_eq!(
            m.team()[0].memory().working().unwrap().saps(),
            &[Sap::head(c)]
        );
        m.take(0, Action::Right);
        m.take(0, Action::Left);
        assert_eq!(m.team()[0].tally().cues_found, 1);
        assert_eq!(
            m.bus().trace()[0],
            Message::Rgc {
                from: 0,
                goal: red(&t, 'A')
            }
        );
    }

    /// §4.1: map contribution counts the routes a robot learns by its own experience
    /// that end in one of its auto-rooted goals; a route to an ordinary cue is a route
    /// by experience but no contribution.
    #[test]
    fn map_contribution_counts_own_routes_to_own_goals() {
        use Action::*;
        let t = corridor();
        let mut m = scripted(&t, Policy::NoSharing, FACING_C);
        // Turn away from C and back: an arrival at C heads the chunk.
        m.take(0, Right);
        m.take(0, Left);
        assert_eq!(m.team()[0].tally().cues_found, 1);
        // Walk from C to face B, which is not a goal.
        for a in [Right, Forward, Forward, Right, Forward, Forward, Left] {
            m.take(0, a);
        }
        let tally = *m.team()[0].tally();
        assert_eq!(tally.cues_found, 2);
        assert_eq!(
            (
                tally.routes_by_experience,
                tally.map_contribution,
                tally.routes_to_mission_goals
            ),
            (1, 0, 0)
        );
        // From B to A, the goal: a contribution.
        for a in [Right, Right, Forward, Forward, Forward, Forward] {
            m.take(0, a);
        }
        let tally = *m.team()[0].tally();
        assert_eq!(
            (
                tally.routes_by_experience,
                tally.map_contribution,
                tally.routes_to_mission_goals
            ),
            (2, 1, 1)
        );
        assert_eq!(tally.goals_achieved, 1);
        assert!(m.team()[0].goals().is_empty());
        let b_to_a = m.team()[0]
            .memory()
            .best_route(red(&t, 'B'), red(&t, 'A'))
            .unwrap();
        assert_eq!(
            m.team()[0].memory().chunk(b_to_a).saps(),
            route_b_to_a(&t).saps()
        );
    }

    /// A three-robot corridor mission where robot 1 knows B→A and robot 0 faces B.
    fn three<'t>(t: &'t Testbed, policy: Policy, credit: Credit) -> Mission<'t> {
        let c = MissionConfig {
            credit,
            ..config(3, 1, policy)
        };
        let mut m = Mission::new(t, c, 5).unwrap();
        m.trace_messages();
        m.learn(1, route_b_to_a(t));
        m.place(0, pose(t, FACING_B));
        m
    }

    /// The credit readings: the requester alone credits its helper, or everyone who
    /// hears the rRGC does.
    #[test]
    fn credit_own_and_overheard() {
        let t = corridor();
        let b = red(&t, 'B');
        let mut own = three(&t, Policy::Local { k: K::Infinite }, Credit::Own);
        own.arrive(0, b);
        assert_eq!((own.counters().get(0, 1), own.counters().get(2, 1)), (1, 0));
        let mut heard = three(&t, Policy::Local { k: K::Infinite }, Credit::Overheard);
        heard.arrive(0, b);
        assert_eq!(
            (heard.counters().get(0, 1), heard.counters().get(2, 1)),
            (1, 1)
        );
        assert_eq!(heard.counters().get(1, 1), 0, "no robot credits itself");
        // Robot 2 had nothing to offer: nobody credits it.
        assert_eq!(heard.counters().get(0, 2) + heard.counters().get(1, 2), 0);
    }

    /// §3.1 global-c: each answer raises the helper's team count, announced by one
    /// broadcast; a robot below k times the team mean holds back its RGC.
    #[test]
    fn global_c_counts_answers_and_abstains() {
        let t = corridor();
        let b = red(&t, 'B');
        let mut m = three(&t, Policy::GlobalC { k: K::Finite(1.0) }, Credit::Own);
        m.arrive(0, b);
        let trace = m.bus().trace();
        assert_eq!(
            trace[0],
            Message::Rgc {
                from: 0,
                goal: red(&t, 'A')
            }
        );
        assert!(trace.contains(&Message::Count { from: 1, value: 1 }));
        assert_eq!(m.bus().total().count, 1);
        let answered: Vec<u64> = m.team().iter().map(|r| r.tally().rgc_answered).collect();
        assert_eq!(answered, [0, 1, 0]);
        // Robot 0 has answered nothing while the team mean is 1/3: it abstains now.
        let mut m = three(&t, Policy::GlobalC { k: K::Finite(1.0) }, Credit::Own);
        m.team[1].tally.rgc_answered = 1;
        m.arrive(0, b);
        assert!(m.bus().trace().is_empty(), "no RGC sent");
        assert_eq!(m.team()[0].tally().abstentions, 1);
        // k = inf never abstains.
        let mut m = three(&t, Policy::GlobalC { k: K::Infinite }, Credit::Own);
        m.team[1].tally.rgc_answered = 9;
        m.team[2].tally.rgc_answered = 9;
        m.arrive(0, b);
        assert_eq!(m.bus().total().rgc, 1);
    }

    /// §3.1 global-rg: a route by which a robot finds its own goal is map contribution,
    /// announced by broadcast; other policies keep the count but send nothing.
    #[test]
    fn global_rg_announces_map_contribution() {
        use Action::*;
        let t = corridor();
        for (policy, broadcasts) in [
            (Policy::GlobalRg { k: K::Finite(1.0) }, 1),
            (Policy::Local { k: K::Finite(1.0) }, 0),
        ] {
            let mut m = scripted(&t, policy, FACING_B);
            m.team[1].memory = Memory::new(t.cues().len(), 50); // nobody to ask
            m.take(0, Left);
            m.take(0, Right); // an arrival at B heads the chunk
            let before = m.bus().total().count;
            for a in [Right, Right, Forward, Forward, Forward, Forward] {
                m.take(0, a);
            }
            assert_eq!(m.team()[0].tally().map_contribution, 1);
            assert_eq!(m.bus().total().count - before, broadcasts, "{policy:?}");
        }
    }

    /// Refusals are split by the refused robot's counter, counted when the refuser had
    /// finished, and the first one dates the end of the refuser's "for free" period.
    #[test]
    fn refusal_measures() {
        let t = corridor();
        let b = red(&t, 'B');
        let mut m = three(&t, Policy::Local { k: K::Finite(1.0) }, Credit::Own);
        m.time = 42;
        // Robot 1: mean 1 over its two peers, c[1][0] = 0: refuses robot 0 at zero.
        // Robot 2: c[2][0] = 1, c[2][1] = 5, mean 3: refuses robot 0 above zero, and
        // has finished its goals.
        m.learn(2, route_b_to_a(&t)); // so robot 2 has something to withhold
        m.counters.set(1, 2, 2);
        m.counters.set(2, 0, 1);
        m.counters.set(2, 1, 5);
        let a = red(&t, 'A');
        m.team[2].goals.achieve(a);
        m.arrive(0, b);
        let (t1, t2) = (*m.team()[1].tally(), *m.team()[2].tally());
        assert_eq!((t1.refusals_at_zero, t1.refusals_above_zero), (1, 0));
        assert_eq!((t2.refusals_at_zero, t2.refusals_above_zero), (0, 1));
        assert_eq!(
            (t1.refusals_when_finished, t2.refusals_when_finished),
            (0, 1)
        );
        assert_eq!((t1.first_refusal, t2.first_refusal), (Some(42), Some(42)));
        assert_eq!(t1.refusals_at_zero + t2.refusals_above_zero, 2);
        assert_eq!(m.team()[0].tally().rgc_auto_rooted, 1);
        assert_eq!(m.team()[0].tally().rgc_subgoal, 0);
        // A later refusal does not move the first.
        m.time = 50;
        m.team[0].memory = Memory::new(t.cues().len(), 50);
        m.arrive(0, b);
        assert_eq!(m.team()[1].tally().first_refusal, Some(42));
    }

    /// A peer with no route ending in the goal asked about has nothing to give or to
    /// withhold: whatever the rule would say, it neither answers nor counts as refusing.
    #[test]
    fn a_peer_with_nothing_to_offer_does_not_refuse() {
        let t = corridor();
        let mut m = three(&t, Policy::Local { k: K::Finite(0.5) }, Credit::Own);
        m.counters.set(2, 1, 4); // robot 2 would ignore robot 0 (k·0 < mean)
        m.arrive(0, red(&t, 'B'));
        let t2 = *m.team()[2].tally();
        assert_eq!(
            (t2.refusals_at_zero, t2.refusals_above_zero, t2.rgc_answered),
            (0, 0, 0)
        );
        assert_eq!(t2.first_refusal, None);
        // Robot 1, with the route and all counters 0, answers.
        assert_eq!(m.team()[1].tally().rgc_answered, 1);
    }

    /// With a shuffled goal order each robot lists the same goals in its own order,
    /// drawn from the mission's seed.
    #[test]
    fn shuffled_goal_order() {
        let t = Testbed::kirke1998();
        let c = MissionConfig {
            goals: 16,
            goal_order: GoalOrder::Shuffled,
            ..MissionConfig::default()
        };
        let m = Mission::new(&t, c, 3).unwrap();
        let lists: Vec<Vec<CueId>> = m
            .team()
            .iter()
            .map(|r| r.goals().iter().map(|g| g.cue).collect())
            .collect();
        let mut want = mission_goals(&t, 16).unwrap();
        want.sort();
        for l in &lists {
            let mut sorted = l.clone();
            sorted.sort();
            assert_eq!(sorted, want, "a permutation of the mission goals");
        }
        assert!(
            lists.iter().any(|l| l != &lists[0]),
            "orders differ between robots"
        );
        let again = Mission::new(&t, c, 3).unwrap();
        let first: Vec<CueId> = again.team()[0].goals().iter().map(|g| g.cue).collect();
        assert_eq!(first, lists[0], "same seed, same order");
        let same = Mission::new(
            &t,
            MissionConfig {
                goal_order: GoalOrder::Same,
                ..c
            },
            3,
        )
        .unwrap();
        let ordered: Vec<CueId> = same.team()[0].goals().iter().map(|g| g.cue).collect();
        assert_eq!(ordered, mission_goals(&t, 16).unwrap());
    }

    /// Every policy runs a whole mission to the end, deterministically.
    #[test]
    fn every_policy_completes_a_mission() {
        let t = Testbed::kirke1998();
        for policy in [
            Policy::GlobalC { k: K::Finite(0.5) },
            Policy::GlobalRg { k: K::Finite(0.5) },
            Policy::Probabilistic {
                k: K::Finite(0.5),
                tau: 1.0,
            },
        ] {
            for credit in [Credit::Own, Credit::Overheard] {
                let c = MissionConfig {
                    goals: 16,
                    policy,
                    credit,
                    ..MissionConfig::default()
                };
                let a = Mission::new(&t, c, 9).unwrap().run();
                assert!(!a.censored, "{policy:?}");
                assert_eq!(a, Mission::new(&t, c, 9).unwrap().run());
            }
        }
    }

    /// The route C→A on the corridor: from facing C, west along the top row, down the
    /// second column, and turn to face A.
    fn route_c_to_a(t: &Testbed) -> Chunk {
        use Action::*;
        Chunk::route(
            red(t, 'C'),
            &[
                (Left, Cell::FREE),
                (Forward, Cell::FREE),
                (Forward, Cell::FREE),
                (Left, Cell::FREE),
                (Forward, Cell::FREE),
                (Forward, Cell::OBSTACLE),
                (Right, Cell::cue(red(t, 'A'))),
            ],
            Origin::Experience,
        )
    }

    /// §3.3.5: a responder with several routes ending in Q sends an rRGC for each head,
    /// but is credited once for the answer; and when one offer starts where the requester
    /// stands, it takes that route and drops the other offers (§3.3.4.1 "if robot r is
    /// not at a q_i then it just adds the goals q_i").
    #[test]
    fn one_credit_per_answer_and_other_offers_dropped() {
        let t = corridor();
        let mut m = scripted(&t, Policy::Local { k: K::Infinite }, FACING_B);
        m.learn(1, route_c_to_a(&t)); // robot 1 now offers heads B and C
        m.arrive(0, red(&t, 'B'));
        let rrgcs = m
            .bus()
            .trace()
            .iter()
            .filter(|x| matches!(x, Message::RRgc { .. }))
            .count();
        assert_eq!(rrgcs, 2);
        assert_eq!(m.counters().get(0, 1), 1, "one credit for one answer");
        assert!(
            m.team()[0].memory().replaying().is_some(),
            "took the route from B"
        );
        assert!(!m.team()[0].goals().contains(red(&t, 'C')), "C was dropped");
    }

    /// §3.3.4.1: an offered head becomes a goal that remembers the robot offering the
    /// shortest route from it.
    #[test]
    fn an_offered_subgoal_remembers_the_shortest_offer() {
        let t = corridor();
        let c = MissionConfig {
            credit: Credit::Own,
            ..config(3, 1, Policy::Local { k: K::Infinite })
        };
        let mut m = Mission::new(&t, c, 5).unwrap();
        let short = route_c_to_a(&t);
        let mut long_steps: Vec<(Action, Cell)> = vec![(Action::Right, Cell::FREE); 12];
        long_steps.push((Action::Right, Cell::cue(red(&t, 'A'))));
        m.learn(
            1,
            Chunk::route(red(&t, 'C'), &long_steps, Origin::Experience),
        );
        m.learn(2, short);
        m.place(0, pose(&t, FACING_B));
        m.arrive(0, red(&t, 'B'));
        let g = m.team()[0].goals().get(red(&t, 'C')).copied().unwrap();
        assert_eq!((g.root, g.offered_by), (red(&t, 'A'), Some(2)));
    }

    /// §3.3.1, §4.2.1: a robot that has finished its goals stands still but still hears
    /// and answers RGCs (the stationary team of the "I'm alright Jack" discussion).
    #[test]
    fn finished_robots_still_answer() {
        let t = corridor();
        let mut m = scripted(&t, Policy::Local { k: K::Infinite }, FACING_B);
        m.team[1].goals.achieve(red(&t, 'A'));
        assert!(m.team()[1].goals().is_empty());
        m.arrive(0, red(&t, 'B'));
        assert_eq!(m.team()[1].tally().rgc_answered, 1);
        assert!(m.team()[0].memory().replaying().is_some());
    }

    /// A robot that starts facing a cue has not arrived there: no goal is achieved before
    /// its first action, and its first chunk has no head.
    #[test]
    fn starting_in_front_of_a_cue_is_no_arrival() {
        let text = "map:\n#####\n#>A.#\n#####\ncolours:\n.....\n..r..\n.....\n";
        let t = Testbed::parse("facing.txt", text).unwrap();
        let m = Mission::new(&t, config(1, 1, Policy::NoSharing), 1).unwrap();
        assert_eq!(m.team()[0].pose().sense(&t), Cell::cue(red(&t, 'A')));
        assert!(m.team()[0].goals().contains(red(&t, 'A')));
        assert_eq!(m.team()[0].tally().cues_found, 0);
        assert_eq!(m.team()[0].memory().working().unwrap().head(), None);
    }

    /// §4.1: a route to a goal the robot has already achieved is a route to an ordinary
    /// cue for it now, so it is no map contribution, though it ends at a mission goal.
    #[test]
    fn a_route_to_an_achieved_goal_is_no_contribution() {
        use Action::*;
        let text = "map:\n####C####\n#>..>..>#\n##.....##\n#A.....A#\n#########\n\
                    colours:\n....r....\n.........\n.........\n.r.....g.\n.........\n";
        let t = Testbed::parse("two-goals.txt", text).unwrap();
        let mut m = Mission::new(&t, config(1, 2, Policy::NoSharing), 1).unwrap();
        m.place(
            0,
            Pose {
                cell: t.index(4, 1),
                heading: Heading::East,
            },
        );
        let to_c = [Right, Forward, Forward, Right, Forward, Forward, Left];
        let to_a = [Left, Forward, Forward, Left, Forward, Forward, Right];
        m.act_as(0, Left); // faces C: the chunk is headed C
        for a in to_a {
            m.act_as(0, a);
        }
        let first = *m.team()[0].tally();
        assert_eq!((first.routes_by_experience, first.map_contribution), (1, 1));
        assert_eq!(first.goals_achieved, 1, "[A,red] achieved; [A,green] left");
        for a in to_c.iter().chain(&to_a) {
            m.act_as(0, *a);
        }
        let again = *m.team()[0].tally();
        assert_eq!(again.routes_by_experience, 3, "A→C and C→A again");
        assert_eq!(again.map_contribution, 1, "A is no longer a goal");
        assert_eq!(again.routes_to_mission_goals, 2, "but still a mission goal");
    }

    /// A route learned by experience that ends in one of the robot's subgoals is counted
    /// as such (and is no map contribution).
    #[test]
    fn routes_to_subgoals_are_classified() {
        use Action::*;
        let t = corridor();
        let mut m = scripted(&t, Policy::Local { k: K::Infinite }, (6, 3, Heading::North));
        m.team[1].memory = Memory::new(t.cues().len(), 50);
        m.learn(1, route_c_to_a(&t));
        m.act_as(0, Right); // faces B: RGC, robot 1 offers C, which becomes a subgoal
        assert!(m.team()[0].goals().contains(red(&t, 'C')));
        for a in [Left, Forward, Forward, Left, Forward, Forward, Right] {
            m.act_as(0, a);
        }
        let tally = *m.team()[0].tally();
        assert_eq!(tally.routes_by_experience, 1, "B→C");
        assert_eq!(tally.subgoal_routes_by_experience, 1);
        assert_eq!(tally.map_contribution, 0);
        assert_eq!(
            tally.subgoals_achieved, 1,
            "and C, reached, led on to A by CM"
        );
    }
}
