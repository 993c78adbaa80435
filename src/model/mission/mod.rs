//! One mission (§3.3, §4.1): a team on a testbed, where every step each robot with goals takes one action, until all goals are achieved or the step limit is reached.
//!
//! The loop here follows §3.3 in order: [`Mission::step`] gives each robot with goals a
//! turn; it recalls or babbles an action (§3.3.2), moves (§3.3.1), records what it senses
//! into its chunk (§3.3.2, §3.3.2.1), and on arriving at a cue achieves a goal or heads
//! for a root (§3.3.3), takes a route of its own (§3.3.3) or asks the team (§3.3.4.1).
//! The asking is [`exchange`]; what a mission is and the check that it fits its testbed
//! is [`config`]; what it reports is [`result`].

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::model::bus::{Bus, Message};
use crate::model::exploration;
use crate::model::goals::{Goal, GoalList};
use crate::model::memory::{Chunk, ChunkId, Memory, Recorded};
use crate::model::policy::{PeerCounters, Policy};
use crate::model::record::{Event, NoRecorder, Recorder};
use crate::model::robot::{Action, Blocked, Pose};
use crate::model::testbed::{CueId, Testbed};

/// Calls `$self.$f::<CEASE, TROUBLED, DIRECTED>(args)` with the mission's `blocked`
/// rule, whether it has a malfunction and whether its search is directed: the one place
/// these are looked at ([`Mission::step`], the run loops). Defined before the
/// submodules so that they can use it.
macro_rules! by_kind {
    ($self:ident, $f:ident $(, $arg:expr)*) => {{
        use $crate::model::exploration::Exploration::{Directed, Random};
        use $crate::model::robot::Blocked::{Cease, Retry};
        match ($self.config.blocked, $self.trouble.is_some(), $self.config.exploration) {
            (Retry, false, Random) => $self.$f::<false, false, false>($($arg),*),
            (Retry, true, Random) => $self.$f::<false, true, false>($($arg),*),
            (Cease, false, Random) => $self.$f::<true, false, false>($($arg),*),
            (Cease, true, Random) => $self.$f::<true, true, false>($($arg),*),
            (Retry, false, Directed) => $self.$f::<false, false, true>($($arg),*),
            (Retry, true, Directed) => $self.$f::<false, true, true>($($arg),*),
            (Cease, false, Directed) => $self.$f::<true, false, true>($($arg),*),
            (Cease, true, Directed) => $self.$f::<true, true, true>($($arg),*),
        }
    }};
}

mod changes;
mod config;
mod exchange;
mod faults;
mod options;
mod result;
mod sample;
#[cfg(test)]
mod scenes;
mod tasks;

pub use config::{
    mission_goals, ConfigError, GoalOrder, GoalSequence, MissionConfig, StartCells,
    DEFAULT_CHUNK_LIMIT, DEFAULT_MAX_STEPS,
};
pub use faults::{
    check_severity, fault_rng, Alarm, AlarmRule, AlarmWatch, Fault, FaultKind, FaultList,
    FaultOutcome, Malfunction, MalfunctionError, ALARM_CHECK_EVERY, DEFAULT_ALARM_WARMUP,
    DEFAULT_ALARM_WINDOW,
};
pub use options::{
    CreditFor, ExchangeOptions, FinishedAnswer, KnownOffer, OwnRoute, Regenerate, RgcGoal, RgcWhen,
    Rtc,
};
pub use result::{MissionResult, RobotResult, Tally};
pub use sample::RobotSample;
pub use tasks::{accepts, own_utility, peer_to_ask, TaskOutcome, LEADER_WINDOW};

use exchange::Offer;
use faults::Trouble;
use tasks::Tasks;

/// The random generator of a mission: ChaCha with 8 rounds, portable and reproducible on
/// every platform, seeded with `seed_from_u64`.
pub type MissionRng = ChaCha8Rng;

/// One robot of the team: its body, its memory, its goals and its counts.
#[derive(Clone, Debug)]
pub struct Member {
    pose: Pose,
    memory: Memory,
    goals: GoalList,
    tally: Tally,
    finished_at: Option<u64>,
    /// The cue of its last arrival (for `rgc_when: new-cue`).
    last_arrival: Option<CueId>,
    /// Offers of heads that were already goals, kept under `known_offer: remember`: the
    /// head as `cue`, the goal asked about as `root`, and who offered it.
    remembered: Vec<Goal>,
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
    /// The seed every draw comes from (the faults' stream too, [`fault_rng`]).
    seed: u64,
    /// Faults, alarm and downgrade (§5.2), if any is set ([`Mission::set_malfunction`]).
    trouble: Option<Box<Trouble>>,
    /// The changes of the world still to come, if it changes ([`Mission::set_world`]).
    changing: Option<changes::Changing<'t>>,
    /// Task co-operation (§5.2's RTC), under `rtc: helpful|hierarchy` only.
    tasks: Option<Box<Tasks>>,
}

impl<'t> Mission<'t> {
    /// Places the team on the testbed's start cells (the first in reading order, or
    /// spread along the line: [`StartCells::cells`]) and gives every robot the mission
    /// goals, in the goal list's order. All randomness comes from `seed`. Fails where
    /// [`MissionConfig::check`] does.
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
        let goals = config.checked_goals(testbed)?;
        let cues = testbed.cues().len();
        let mut is_mission_goal = vec![false; cues];
        for g in &goals {
            is_mission_goal[g.index()] = true;
        }
        let mut rng = MissionRng::seed_from_u64(seed);
        let team = config
            .start_cells
            .cells(testbed.starts(), config.robots)
            .into_iter()
            .map(|start| {
                let memory = Memory::new(cues, config.chunk_limit).with_mismatch(config.mismatch);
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
                    last_arrival: None,
                    remembered: Vec::new(),
                }
            })
            .collect();
        let mut mission = Mission {
            testbed,
            config,
            is_mission_goal,
            team,
            counters: PeerCounters::with_prior(config.robots, config.counter_prior),
            bus: Bus::new(config.robots),
            rng,
            time: 0,
            active: config.robots,
            offers: Vec::new(),
            heads: Vec::new(),
            recorder,
            seed,
            trouble: None,
            changing: None,
            tasks: (config.rtc != Rtc::Off)
                .then(|| Box::new(Tasks::new(config.rtc, config.robots))),
        };
        for r in 0..mission.team.len() {
            mission.tell_goals(r, 0, false);
        }
        mission.tell_counters();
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

    /// Tells the recorder of robot `r`'s goals from position `from` of its list on (new
    /// goals go to the end, §3.3.3), as subgoals added during the mission if `subgoal`.
    fn tell_goals(&mut self, r: usize, from: usize, subgoal: bool) {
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
                    subgoal,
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
        self.run_to_end();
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
        if self.trouble.is_some() {
            self.take::<true>(r, action);
        } else {
            self.take::<false>(r, action);
        }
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
    /// step, and message delivery"). §3.3.1: "If the robot achieves all its goals ... it
    /// stops searching and remains still". A change of the world due at this step is
    /// applied first ([`Mission::set_world`]).
    pub fn step(&mut self) {
        self.apply_due_change();
        by_kind!(self, step_as)
    }

    /// Steps until the mission is over, and reports it.
    pub fn run(mut self) -> MissionResult {
        self.run_to_end();
        self.result()
    }

    /// Steps until the mission is over. The `blocked` option, whether the mission has
    /// a malfunction (§5.2) and its exploration (random or directed search, §5.2) are
    /// chosen here, once per mission, not at every babble or step: each combination gets
    /// a step loop of its own, carrying only the checks it needs, so a healthy mission
    /// tests no fault and a babbling one looks at no distant cue (docs/PERFORMANCE.md,
    /// "Options off the hot path").
    fn run_to_end(&mut self) {
        if self.changing.is_some() {
            return self.run_changing_until(u64::MAX);
        }
        by_kind!(self, run_as)
    }

    #[inline(never)]
    fn run_as<const CEASE: bool, const TROUBLED: bool, const DIRECTED: bool>(&mut self) {
        while !self.is_over() {
            self.step_as::<CEASE, TROUBLED, DIRECTED>();
        }
    }

    /// [`Mission::step`] under the `blocked` rule `CEASE` names (`cease` if true), with
    /// the malfunction's faults, alarm and downgrade if `TROUBLED`, and directed search
    /// if `DIRECTED`.
    #[inline(always)]
    fn step_as<const CEASE: bool, const TROUBLED: bool, const DIRECTED: bool>(&mut self) {
        self.time += 1;
        for r in 0..self.team.len() {
            if !self.team[r].goals.is_empty() {
                // `take` notes when the robot achieves its last goal: goals go only on
                // an arrival, so only an arrival needs the check.
                self.act::<CEASE, TROUBLED, DIRECTED>(r);
                debug_assert!(!self.team[r].goals.is_empty() || self.team[r].finished_at.is_some());
            }
        }
        if TROUBLED {
            self.check_alarm();
        }
    }

    /// §3.3.2: recall the next SAP, babbling ("motor babble") on a null action, and take
    /// the action. A babbling robot facing an obstacle draws as the `blocked` option
    /// says ([`Blocked::babble`]; `CEASE` is `cease`). Under directed search (§5.2,
    /// `DIRECTED`) a robot with nothing to recall first looks for a goal in view
    /// ([`Mission::directed`]); recalling comes first either way.
    #[inline(always)]
    fn act<const CEASE: bool, const TROUBLED: bool, const DIRECTED: bool>(&mut self, r: usize) {
        let action = match self.team[r].memory.recalled_action() {
            Some(a) if TROUBLED && self.has_fault(r) => self.recalled(r, a),
            Some(a) => a,
            None if DIRECTED => self.directed(r),
            None if CEASE => Blocked::Cease.babble(self.team[r].pose, self.testbed, &mut self.rng),
            None => Action::babble(&mut self.rng),
        };
        self.take::<TROUBLED>(r, action);
    }

    /// §5.2, "more deterministic search algorithms ... which can detect goals at a
    /// distance and move towards them": robot `r`, with nothing to recall, steps towards
    /// the nearest of its goals in view ([`exploration::toward_goal`], drawing nothing),
    /// or babbles as a random robot does, with the same one draw, if it sees none
    /// (docs/MODEL.md, "Directed search"). Out of line: only directed missions call it.
    /// A recorded mission is told of each step towards a goal in view (a `seek`).
    #[inline(never)]
    fn directed(&mut self, r: usize) -> Action {
        let m = &self.team[r];
        let radius = self.config.sense_radius;
        match exploration::goal_in_view(m.pose, self.testbed, radius, |c| m.goals.contains(c)) {
            Some((goal, action)) => {
                self.tell(|m| Event::Seek {
                    robot: r,
                    goal: m.testbed.cue(goal),
                });
                action
            }
            None => self
                .config
                .blocked
                .babble(m.pose, self.testbed, &mut self.rng),
        }
    }

    /// §3.3.1, §3.3.2: robot `r` takes `action`, senses the cell in front and records the
    /// SAP; on coming to face a cue (§3.3.2.1: the chunk ends, or is headed, there) it
    /// tallies any route this completed and handles the arrival. Inlined into the step
    /// loop: a call per robot-step cost more than the step's own work.
    #[inline(always)]
    fn take<const TROUBLED: bool>(&mut self, r: usize, action: Action) {
        let testbed = self.testbed;
        self.recorder.action(r, action);
        let before = self.team[r].pose;
        // Move and sense before storing anything, so the testbed is read once.
        let mut after = before.after(testbed, action);
        let sense = if TROUBLED && self.has_fault(r) {
            let moved = self.motor(r, before, after);
            if moved != after {
                self.tell(|_| Event::Stall { robot: r });
                after = moved;
            }
            self.sensed(r, after.sense(testbed))
        } else {
            after.sense(testbed)
        };
        let m = &mut self.team[r];
        m.pose = after;
        m.tally.steps += 1;
        let recorded = m.memory.record(action, sense);
        if TROUBLED && self.follows_given(r) && self.team[r].memory.replaying().is_none() {
            self.received_route_ended(r, recorded);
        }
        if let Recorded::AtCue { cue, learned, .. } = recorded {
            self.at_cue(r, before, cue, learned);
        }
    }

    /// Robot `r`, which was at `before`, now faces `cue`, having learned route `learned`
    /// if any: it tallies the route and handles the arrival. Out of line: one step in
    /// dozens comes here, and the step loop need not carry the exchange's code.
    #[inline(never)]
    fn at_cue(&mut self, r: usize, before: Pose, cue: CueId, learned: Option<ChunkId>) {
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

    /// Classifies a route robot `r` has just learned by experience (§4.1's map
    /// contribution, docs/MODEL.md "Map contribution").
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
    ///    depended on it); a subgoal sends the robot on towards its root, and so does a
    ///    remembered offer of `here` (`known_offer: remember`);
    /// 2. §3.3.1: a robot with no goals left stops;
    /// 3. §3.3.3: otherwise it tries its goals in order for a route of its own from here
    ///    (under `own_route: asked`, only to the goal it would ask about);
    /// 4. §3.3.4.1: failing that it broadcasts an RGC for the goal its `rgc_goal` option asks
    ///    about, unless the RGC timing or a global rule (§3.1) holds it back;
    /// 5. under `own_route: asked`, an exchange that gave it no route leaves it its own
    ///    route to any goal;
    /// 6. failing all, it goes on babbling into the chunk now headed `here`.
    fn arrive(&mut self, r: usize, here: CueId) {
        self.team[r].tally.cues_found += 1;
        self.tell(|m| Event::Arrive {
            robot: r,
            cue: m.testbed.cue(here),
        });
        let previous = self.team[r].last_arrival.replace(here);
        if self.achieve(r, here) || self.team[r].goals.is_empty() {
            return;
        }
        if self.follow_remembered_offer(r, here) {
            return;
        }
        let asked_only = self.config.exchange.own_route == OwnRoute::Asked;
        if !asked_only && self.follow_own_route(r, here) {
            return;
        }
        if let Some(goal) = self.goal_to_ask(r) {
            if asked_only && self.follow_route_to(r, here, goal.cue) {
                return;
            }
            if self.may_ask(here, previous)
                && self.transmits(r)
                && !self.holds_back(r)
                && self.config.policy.shares()
                && self.request(r, here, goal)
            {
                return;
            }
        }
        if asked_only {
            self.follow_own_route(r, here);
        }
    }

    /// §3.3.4.1: the goal robot `r`'s RGC asks about, by the `rgc_goal` option: "Q being
    /// the first goal in its goal list" (`first`); the newest goal still listed
    /// (`newest`); or the first for which it knows neither a route of its own ending
    /// there nor an offered head (`unknown`, `None` if it knows something for every goal).
    fn goal_to_ask(&self, r: usize) -> Option<Goal> {
        let m = &self.team[r];
        match self.config.exchange.rgc_goal {
            RgcGoal::First => m.goals.first().copied(),
            RgcGoal::Newest => m.goals.newest().copied(),
            RgcGoal::Unknown => m.goals.iter().copied().find(|g| {
                let offered = |o: &Goal| o.root == g.cue && o.offered_by.is_some();
                m.memory.ending_in(g.cue).is_empty()
                    && !m.goals.iter().any(offered)
                    && !m.remembered.iter().any(offered)
            }),
        }
    }

    /// §3.3.4.1, "whenever it finds any discriminable salient point": whether an arrival
    /// at `here`, after one at `previous`, may send an RGC under the `rgc_when` option:
    /// always (`every`), or only at a cue other than the last one (`new-cue`).
    fn may_ask(&self, here: CueId, previous: Option<CueId>) -> bool {
        match self.config.exchange.rgc_when {
            RgcWhen::Every => true,
            RgcWhen::NewCue => previous != Some(here),
        }
    }

    /// §3.3.4.1, "a robot will always check if it has the relevant chunks itself", read
    /// as `own_route: asked`: its own shortest route from `here` to `goal`, if it has
    /// one, which it then follows.
    fn follow_route_to(&mut self, r: usize, here: CueId, goal: CueId) -> bool {
        let id = self.team[r].memory.best_route(here, goal);
        self.follow(r, id)
    }

    /// §3.3.4.1 under `known_offer: remember`: "If it later finds itself at one of the q_i
    /// then ... it will broadcast a CM on Q": at `here`, the remembered offer whose goal Q
    /// comes first in the list sends the robot on to Q, by its own route or a CM to the
    /// offerer. Offers whose Q is no longer a goal are forgotten.
    fn follow_remembered_offer(&mut self, r: usize, here: CueId) -> bool {
        let m = &mut self.team[r];
        if m.remembered.is_empty() {
            return false;
        }
        let goals = &m.goals;
        m.remembered.retain(|o| goals.contains(o.root));
        let Some(i) = (0..m.remembered.len())
            .filter(|&i| m.remembered[i].cue == here)
            .min_by_key(|&i| goals.rank(m.remembered[i].root))
        else {
            return false;
        };
        let offer = m.remembered.remove(i);
        self.head_for_root(r, offer)
    }

    /// §3.3.3: if `here` is one of robot `r`'s goals it is achieved; a subgoal leads on
    /// to its root. Returns whether the robot now follows a route to that root.
    fn achieve(&mut self, r: usize, here: CueId) -> bool {
        // The goals the removal cascade takes with it, kept only for a recorder: a
        // mission nobody records makes the plain call.
        let mut redundant = Vec::new();
        let achieved = if R::ON {
            self.team[r]
                .goals
                .achieve_telling(here, |g| redundant.push(*g))
        } else {
            self.team[r].goals.achieve(here)
        };
        let Some(goal) = achieved else {
            return false;
        };
        self.tell(|m| Event::Achieve {
            robot: r,
            cue: m.testbed.cue(goal.cue),
            root: m.testbed.cue(goal.root),
            subgoal: !goal.is_auto_rooted(),
        });
        for g in redundant {
            self.tell(|m| Event::Redundant {
                robot: r,
                cue: m.testbed.cue(g.cue),
                root: m.testbed.cue(g.root),
            });
        }
        if goal.is_auto_rooted() {
            self.team[r].tally.goals_achieved += 1;
            if self.tasks.is_some() {
                self.offer_task(r);
            }
            false
        } else {
            self.team[r].tally.subgoals_achieved += 1;
            self.head_for_root(r, goal)
        }
    }

    /// §3.3.3: "it selects the first goal in the queue ... and searches its chunks to
    /// find if it has the chunk C->A", then the next goal. Returns whether it found one.
    fn follow_own_route(&mut self, r: usize, here: CueId) -> bool {
        let m = &self.team[r];
        let id = m.memory.route_to_first_goal(here, |c| m.goals.rank(c));
        self.follow(r, id)
    }

    /// Robot `r` starts following stored route `id`, if there is one; returns whether.
    fn follow(&mut self, r: usize, id: Option<ChunkId>) -> bool {
        if let Some(id) = id {
            self.team[r].memory.follow(id);
        }
        id.is_some()
    }

    /// §3.1: whether a global rule makes robot `r` hold back its RGC, counted if so.
    fn holds_back(&mut self, r: usize) -> bool {
        let team = &self.team;
        let counts = |j: usize| (team[j].tally.rgc_answered, team[j].tally.map_contribution);
        let abstains = self.config.policy.abstains(r, team.len(), counts);
        if abstains {
            self.team[r].tally.abstentions += 1;
            self.tell(|_| Event::Abstain { robot: r });
        }
        abstains
    }

    /// §3.3.3 and §3.3.4.1: robot `r` has reached subgoal `goal.cue`; "before it removes
    /// goal Z, it notes that Z has root D" and follows a route from here to the root: its
    /// own shortest, or, if it has none and the goal came in an rRGC, the one it asks
    /// the offering robot for with a CM. Returns whether it now follows a route.
    fn head_for_root(&mut self, r: usize, goal: Goal) -> bool {
        if self.follow_route_to(r, goal.cue, goal.root) {
            return true;
        }
        match goal.offered_by {
            Some(from) => self.cue_match(r, from, goal.cue, goal.root),
            None => false,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::memory::{Origin, Sap};
    use crate::model::policy::{Credit, K};
    use crate::model::testbed::{Cell, Colour, Cue, Heading};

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

    pub(super) fn corridor() -> Testbed {
        Testbed::parse("corridor.txt", CORRIDOR).unwrap()
    }

    pub(super) fn red(t: &Testbed, letter: char) -> CueId {
        t.cue_id(Cue {
            letter,
            colour: Colour::Red,
        })
        .unwrap()
    }

    pub(super) fn config(robots: usize, goals: usize, policy: Policy) -> MissionConfig {
        MissionConfig {
            robots,
            goals,
            policy,
            chunk_limit: 50,
            max_steps: 100_000,
            ..MissionConfig::default()
        }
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
    pub(super) fn route_b_to_a(t: &Testbed) -> Chunk {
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
    pub(super) fn pose(t: &Testbed, at: (usize, usize, Heading)) -> Pose {
        Pose {
            cell: t.index(at.0, at.1),
            heading: at.2,
        }
    }

    /// A route of two moves from `from` to `to`, for scenes that never replay it.
    pub(super) fn hop(from: CueId, to: CueId) -> Chunk {
        Chunk::route(
            from,
            &[(Action::Forward, Cell::FREE), (Action::Left, Cell::cue(to))],
            Origin::Experience,
        )
    }

    /// The steps a walk of `actions` from the pose `at` senses: a route that replays
    /// exactly on `t`.
    pub(super) fn route_steps(
        t: &Testbed,
        at: (usize, usize, Heading),
        actions: &[Action],
    ) -> Vec<(Action, Cell)> {
        let mut p = pose(t, at);
        actions
            .iter()
            .map(|&a| {
                p = p.after(t, a);
                (a, p.sense(t))
            })
            .collect()
    }

    /// Two robots with the one goal [A,red]; robot 1 already knows B→A, and robot 0 is
    /// put facing `at`.
    pub(super) fn scripted<'t>(
        t: &'t Testbed,
        policy: Policy,
        at: (usize, usize, Heading),
    ) -> Mission<'t> {
        let mut m = Mission::new(t, config(2, 1, policy), 5).unwrap();
        m.trace_messages();
        m.learn(1, route_b_to_a(t));
        m.place(0, pose(t, at));
        m
    }

    pub(super) const FACING_B: (usize, usize, Heading) = (6, 3, Heading::East);
    pub(super) const FACING_C: (usize, usize, Heading) = (4, 1, Heading::North);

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
        m.act_as(0, Action::Forward);
        assert_eq!(m.team()[0].pose().cell, m.team()[1].pose().cell);
        m.act_as(0, Action::Forward);
        assert_eq!(m.team()[0].pose().cell, t.index(4, 1));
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

    /// A bump into the cue a robot already faces is not a new arrival, so it sends no
    /// RGC; turning away and back is one.
    #[test]
    fn bumping_into_a_faced_cue_is_not_an_arrival() {
        let t = corridor();
        let c = red(&t, 'C');
        let mut m = scripted(&t, Policy::Local { k: K::Infinite }, FACING_C);
        m.team[0].memory.record(Action::Forward, Cell::cue(c)); // a chunk headed C
        m.act_as(0, Action::Forward);
        assert_eq!(m.team()[0].pose().heading, Heading::North);
        assert_eq!(m.team()[0].tally().cues_found, 0);
        assert!(m.bus().trace().is_empty());
        assert_eq!(
            m.team()[0].memory().working().unwrap().saps(),
            &[Sap::head(c)]
        );
        m.act_as(0, Action::Right);
        m.act_as(0, Action::Left);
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
        m.act_as(0, Right);
        m.act_as(0, Left);
        assert_eq!(m.team()[0].tally().cues_found, 1);
        // Walk from C to face B, which is not a goal.
        for a in [Right, Forward, Forward, Right, Forward, Forward, Left] {
            m.act_as(0, a);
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
            m.act_as(0, a);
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
            m.act_as(0, Left);
            m.act_as(0, Right); // an arrival at B heads the chunk
            let before = m.bus().total().count;
            for a in [Right, Right, Forward, Forward, Forward, Forward] {
                m.act_as(0, a);
            }
            assert_eq!(m.team()[0].tally().map_contribution, 1);
            assert_eq!(m.bus().total().count - before, broadcasts, "{policy:?}");
        }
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
    pub(super) fn route_c_to_a(t: &Testbed) -> Chunk {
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

    /// §3.3.3's example at mission level: with chunks D→A, E→B, F→B, X→D, Z→D and goals
    /// (A, B) (here [A,red] and [A,green]) the list is (A, B, D_A, E_B, F_B, X_D, Z_D). The robot also knows Z→B,
    /// learned after the list was made. Reaching Z it "notes that Z has root D" and
    /// follows Z→D, although B comes before D in the list; at D it follows D→A; at A the
    /// list is (B, E, F), X gone with D.
    #[test]
    fn thesis_chain_z_d_a_heads_for_the_root() {
        let t = Testbed::kirke1998();
        let cue = |letter, colour| t.cue_id(Cue { letter, colour }).unwrap();
        let (a, b) = (cue('A', Colour::Red), cue('A', Colour::Green));
        // X and Z are [K,blue] and [M,blue]: the testbed's letters stop at O.
        let [d, e, f, x, z] = ['D', 'E', 'F', 'K', 'M'].map(|l| cue(l, Colour::Blue));
        let mut m = Mission::new(&t, config(1, 2, Policy::NoSharing), 1).unwrap();
        let mut ids = Vec::new();
        for (from, to) in [(d, a), (e, b), (f, b), (x, d), (z, d)] {
            ids.push(m.learn(0, hop(from, to)));
        }
        let r0 = &mut m.team[0];
        r0.goals = GoalList::new(t.cues().len());
        r0.goals
            .add_and_generate([Goal::auto_rooted(a), Goal::auto_rooted(b)], &r0.memory);
        let list = [(a, a), (b, b), (d, a), (e, b), (f, b), (x, d), (z, d)];
        assert_eq!(m.team()[0].goals().pairs(), list);
        m.learn(0, hop(z, b));
        m.arrive(0, z);
        assert_eq!(m.team()[0].memory().replaying(), Some((ids[4], 1)), "Z→D");
        m.arrive(0, d);
        assert_eq!(m.team()[0].memory().replaying(), Some((ids[0], 1)), "D→A");
        m.arrive(0, a);
        assert_eq!(m.team()[0].goals().pairs(), [(b, b), (e, b), (f, b)]);
        assert_eq!(m.team()[0].tally().subgoals_achieved, 2);
        assert_eq!(m.team()[0].tally().goals_achieved, 1);
    }

    /// §3.3.4.1: an RGC asks about "the first goal in its goal list", here with a
    /// subgoal and a second goal after it.
    #[test]
    fn an_rgc_asks_about_the_first_goal() {
        let t = corridor();
        let (a, b, c) = (red(&t, 'A'), red(&t, 'B'), red(&t, 'C'));
        let mut m = scripted(&t, Policy::Local { k: K::Infinite }, FACING_C);
        m.team[1].memory = Memory::new(t.cues().len(), 50);
        let r0 = &mut m.team[0];
        r0.goals
            .add_and_generate([Goal::rooted_at(b, a)], &r0.memory);
        m.arrive(0, c);
        assert_eq!(m.bus().trace(), &[Message::Rgc { from: 0, goal: a }]);
    }
}
