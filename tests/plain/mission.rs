//! §3.3 as a loop, plainly: the team, one step after another, each robot with goals
//! taking one action, and what an arrival at a cue does (docs/MODEL.md, "Order within a
//! step, and message delivery", "Arriving at a cue", "Randomness").

use std::collections::BTreeMap;

use cooplearn::model::bus::MessageCounts;
use cooplearn::model::memory::Mismatch;
use cooplearn::model::mission::{
    GoalOrder, GoalSequence, MissionConfig, MissionResult, OwnRoute, RgcGoal, RgcWhen, RobotResult,
    StartCells, Tally,
};
use cooplearn::model::policy::{Policy, K};
use cooplearn::model::record::Event;
use cooplearn::model::robot::{Action, Blocked};
use cooplearn::model::testbed::{Cell, Colour, Cue, CueId, Heading, Testbed};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::goals::{self, Goal};
use super::memory::{Memory, Recorded};

/// One robot: where it is, what it remembers, what it wants, what it counted.
pub struct Robot {
    pub x: usize,
    pub y: usize,
    pub heading: Heading,
    pub memory: Memory,
    pub goals: Vec<Goal>,
    pub tally: Tally,
    pub finished_at: Option<u64>,
    /// The cue of its last arrival (`rgc_when: new-cue`).
    pub last_arrival: Option<CueId>,
    /// `known_offer: remember`: offers of heads that were already goals.
    pub remembered: Vec<Goal>,
    pub sent: MessageCounts,
}

/// A mission of the plain engine, with everything it told, as the engine's
/// `Recording` keeps it: every action, and every event with its step.
pub struct Plain<'t> {
    pub testbed: &'t Testbed,
    pub config: MissionConfig,
    pub mission_goals: Vec<CueId>,
    pub team: Vec<Robot>,
    /// c[j][i]: how many times robot j has credited robot i (§3.3.5).
    pub credits: Vec<Vec<u32>>,
    pub rng: ChaCha8Rng,
    pub time: u64,
    pub actions: Vec<Action>,
    pub events: Vec<(u64, Event)>,
    /// How often each rule fired (the memory's rules are kept in each memory).
    pub hits: BTreeMap<&'static str, u64>,
}

/// §3.3.1's probabilities, each times 2³² rounded down; the thresholds are their sums.
fn thresholds() -> [u32; 3] {
    let scale = |p: f64| (p * 4_294_967_296.0) as u32;
    let forward = scale(0.66);
    let right = forward + scale(0.16);
    [forward, right, right + scale(0.16)]
}

/// §4.2.3: the first n of [A,red], [A,green], [A,yellow], [A,blue], [B,red], ...;
/// `colours` lists them colour by colour, letters in order within each colour.
fn goal_cues(testbed: &Testbed, config: &MissionConfig) -> Vec<CueId> {
    let mut cues: Vec<Cue> = (0..config.goals)
        .map(|i| Cue {
            letter: (b'A' + (i / 4) as u8) as char,
            colour: Colour::GOAL_ORDER[i % 4],
        })
        .collect();
    if config.goal_list == GoalSequence::Colours {
        let rank = |c: &Cue| Colour::GOAL_ORDER.iter().position(|&o| o == c.colour);
        cues.sort_by_key(|c| (rank(c), c.letter));
    }
    cues.iter()
        .map(|&c| testbed.cue_id(c).expect("a goal cue"))
        .collect()
}

/// §4.1: robot i takes the i-th start cell, or under `spread` cell ⌊(2i + 1)·N / 2P⌋.
fn start_cell(config: &MissionConfig, n: usize, i: usize) -> usize {
    match config.start_cells {
        StartCells::First => i,
        StartCells::Spread => (2 * i + 1) * n / (2 * config.robots),
    }
}

impl<'t> Plain<'t> {
    pub fn new(testbed: &'t Testbed, config: MissionConfig, seed: u64) -> Plain<'t> {
        let mission_goals = goal_cues(testbed, &config);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut team = Vec::new();
        for i in 0..config.robots {
            let start = testbed.starts()[start_cell(&config, testbed.starts().len(), i)];
            let mut order = mission_goals.clone();
            if config.goal_order == GoalOrder::Shuffled {
                // "Goal order": Fisher–Yates from the end, j drawn in 0..=i as a u32.
                for i in (1..order.len()).rev() {
                    let j = rng.random_range(0..=i as u32) as usize;
                    order.swap(i, j);
                }
            }
            team.push(Robot {
                x: start.x,
                y: start.y,
                heading: start.heading,
                memory: Memory::new(config.chunk_limit, config.mismatch == Mismatch::Follow),
                goals: order.into_iter().map(Goal::auto_rooted).collect(),
                tally: Tally::default(),
                finished_at: None,
                last_arrival: None,
                remembered: Vec::new(),
                sent: MessageCounts::default(),
            });
        }
        let n = config.robots;
        let mut plain = Plain {
            testbed,
            config,
            mission_goals,
            team,
            credits: vec![vec![0; n]; n],
            rng,
            time: 0,
            actions: Vec::new(),
            events: Vec::new(),
            hits: BTreeMap::new(),
        };
        for r in 0..n {
            plain.tell_goals(r, 0, false);
        }
        for j in 0..n {
            for i in (0..n).filter(|&i| i != j) {
                plain.tell_counter(j, i);
            }
        }
        plain
    }

    pub fn hit(&mut self, rule: &'static str) {
        *self.hits.entry(rule).or_default() += 1;
    }

    /// Every rule's count, the memories' included.
    pub fn all_hits(&self) -> BTreeMap<&'static str, u64> {
        let mut all = self.hits.clone();
        for m in &self.team {
            for (&rule, &n) in &m.memory.hits {
                *all.entry(rule).or_default() += n;
            }
        }
        all
    }

    pub fn tell(&mut self, event: Event) {
        self.events.push((self.time, event));
    }

    pub fn cue(&self, id: CueId) -> Cue {
        self.testbed.cue(id)
    }

    /// Robot `r`'s goals from place `from` on, as added.
    pub fn tell_goals(&mut self, r: usize, from: usize, subgoal: bool) {
        for g in self.team[r].goals.clone().into_iter().skip(from) {
            self.tell(Event::Goal {
                robot: r,
                cue: self.cue(g.cue),
                root: self.cue(g.root),
                offered_by: g.offered_by,
                subgoal,
            });
        }
    }

    pub fn tell_counter(&mut self, j: usize, i: usize) {
        let credits = self.credits[j][i];
        let value = self.counter(j, i);
        self.tell(Event::Counter {
            robot: j,
            peer: i,
            credits,
            value,
        });
    }

    /// c[j][i] as §3.3.5's rule compares it: its credits plus `counter_prior`.
    pub fn counter(&self, j: usize, i: usize) -> f64 {
        f64::from(self.credits[j][i]) + self.config.counter_prior
    }

    /// E(c[j][·]) over the P − 1 others: the mean of the credits, plus the prior.
    pub fn mean(&self, j: usize) -> f64 {
        let p = self.team.len();
        if p < 2 {
            return self.config.counter_prior;
        }
        let sum: u64 = self.credits[j].iter().map(|&c| u64::from(c)).sum();
        sum as f64 / (p - 1) as f64 + self.config.counter_prior
    }

    /// What is in cell (x, y); outside the map everything is obstacle.
    pub fn what(&self, x: usize, y: usize) -> Cell {
        if x >= self.testbed.width() || y >= self.testbed.height() {
            return Cell::OBSTACLE;
        }
        self.testbed.cell(self.testbed.index(x, y))
    }

    /// The cell one step from (x, y) towards `h` (wrapping below 0 reads as outside).
    fn ahead(x: usize, y: usize, h: Heading) -> (usize, usize) {
        match h {
            Heading::North => (x, y.wrapping_sub(1)),
            Heading::East => (x + 1, y),
            Heading::South => (x, y + 1),
            Heading::West => (x.wrapping_sub(1), y),
        }
    }

    /// §3.3.2: what robot `r` senses, the cell in front.
    pub fn sense(&self, r: usize) -> Cell {
        let m = &self.team[r];
        let (x, y) = Plain::ahead(m.x, m.y, m.heading);
        self.what(x, y)
    }

    pub fn is_over(&self) -> bool {
        self.team.iter().all(|m| m.goals.is_empty()) || self.time >= self.config.max_steps
    }

    /// Runs the mission to its end and tells where every robot stands.
    pub fn run(mut self) -> Plain<'t> {
        while !self.is_over() {
            self.time += 1;
            for r in 0..self.team.len() {
                // §3.3.1: a robot without goals "remains still".
                if !self.team[r].goals.is_empty() {
                    self.act(r);
                }
            }
        }
        for r in 0..self.team.len() {
            let m = &self.team[r];
            let (x, y, heading) = (m.x, m.y, m.heading);
            self.tell(Event::End {
                robot: r,
                x,
                y,
                heading,
            });
        }
        self
    }

    /// §3.3.2 motor babble: one u32 against the thresholds. Under `blocked: cease`, a
    /// robot facing anything but a free cell maps its u32 onto the part of the scale
    /// above forward's threshold, u' = F + ⌊u · (2³² − F) / 2³²⌋.
    fn babble(&mut self, r: usize) -> Action {
        let [forward, right, left] = thresholds();
        let mut u = self.rng.next_u32();
        if self.config.blocked == Blocked::Cease && !self.sense(r).is_free() {
            self.hit("babble facing a block, forward left out");
            let above = (1u64 << 32) - u64::from(forward);
            u = forward + ((u64::from(u) * above) >> 32) as u32;
        }
        if u < forward {
            Action::Forward
        } else if u < right {
            Action::Right
        } else if u < left {
            Action::Left
        } else {
            Action::Back
        }
    }

    /// §3.3.1: robot `r` takes `action`: forward and back move one cell if it is free,
    /// right and left turn by 90°.
    fn moved(&self, r: usize, action: Action) -> (usize, usize, Heading) {
        let m = &self.team[r];
        let (towards, heading) = match action {
            Action::Forward => (Some(m.heading), m.heading),
            Action::Back => (Some(m.heading.reverse()), m.heading),
            Action::Right => (None, m.heading.right()),
            Action::Left => (None, m.heading.left()),
        };
        let (mut x, mut y) = (m.x, m.y);
        if let Some(h) = towards {
            let (nx, ny) = Plain::ahead(x, y, h);
            if self.what(nx, ny).is_free() {
                (x, y) = (nx, ny);
            }
        }
        (x, y, heading)
    }

    /// One action of robot `r`: recall or babble, move, sense, record the SAP; on
    /// facing a cue, tally a completed route and, if its pose changed, arrive.
    fn act(&mut self, r: usize) {
        let action = match self.team[r].memory.recalled_action() {
            Some(a) => a,
            None => self.babble(r),
        };
        self.actions.push(action);
        let before = (self.team[r].x, self.team[r].y, self.team[r].heading);
        let after = self.moved(r, action);
        let m = &mut self.team[r];
        (m.x, m.y, m.heading) = after;
        m.tally.steps += 1;
        let sense = self.sense(r);
        let recorded = self.team[r].memory.record(action, sense);
        if let Recorded::AtCue { cue, learned } = recorded {
            if let Some(id) = learned {
                self.tally_route(r, id);
            }
            // "Arriving at a cue": bumping into the cue it faces is no arrival.
            if after != before {
                self.arrive(r, cue);
                if self.team[r].goals.is_empty() {
                    self.team[r].finished_at = Some(self.time);
                    self.tell(Event::Finish { robot: r });
                }
            }
        }
    }

    /// "Map contribution": a route learned by experience, classified by what its tail
    /// was to the robot when it was completed.
    fn tally_route(&mut self, r: usize, id: usize) {
        let route = self.team[r].memory.routes[id].clone();
        let tail = route.tail();
        let goal = goals::find(&self.team[r].goals, tail);
        let auto = goal.is_some_and(|g| g.is_auto_rooted());
        let mission_goal = self.mission_goals.contains(&tail);
        self.tell(Event::Learn {
            robot: r,
            head: self.cue(route.head()),
            tail: self.cue(tail),
            len: route.len(),
            map_contribution: auto,
            subgoal: goal.is_some() && !auto,
            mission_goal,
        });
        let t = &mut self.team[r].tally;
        t.routes_by_experience += 1;
        t.routes_to_mission_goals += u64::from(mission_goal);
        if auto {
            t.map_contribution += 1;
            if let Policy::GlobalRg { .. } = self.config.policy {
                let value = t.map_contribution;
                self.team[r].sent.count += 1;
                self.tell(Event::Count { robot: r, value });
            }
        } else if goal.is_some() {
            t.subgoal_routes_by_experience += 1;
        }
    }

    /// Robot `r` has come to face `here`: achieve it if it is a goal (a subgoal sends
    /// the robot on to its root), then a remembered offer, its own route to its first
    /// goal that has one, the RGC, and (under `own_route: asked`) its own route again.
    fn arrive(&mut self, r: usize, here: CueId) {
        self.team[r].tally.cues_found += 1;
        self.tell(Event::Arrive {
            robot: r,
            cue: self.cue(here),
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
            let may_ask = match self.config.exchange.rgc_when {
                RgcWhen::Every => true,
                RgcWhen::NewCue => previous != Some(here),
            };
            if may_ask
                && !self.holds_back(r)
                && self.config.policy != Policy::NoSharing
                && self.request(r, here, goal)
            {
                return;
            }
        }
        if asked_only && self.follow_own_route(r, here) {
            self.hit("own route to another goal after the exchange");
        }
    }

    /// §3.3.3: "it checks to see if it can reach any of its goals from this point":
    /// the goals in list order, the first with a route from here.
    fn follow_own_route(&mut self, r: usize, here: CueId) -> bool {
        let goals = self.team[r].goals.clone();
        for g in goals {
            if self.follow_route_to(r, here, g.cue) {
                return true;
            }
        }
        false
    }

    pub fn follow_route_to(&mut self, r: usize, from: CueId, to: CueId) -> bool {
        match self.team[r].memory.best_route(from, to) {
            Some(id) => {
                self.team[r].memory.follow(id);
                true
            }
            None => false,
        }
    }

    /// §3.3.3: `here` reached. Returns whether the robot now follows a route to a root.
    fn achieve(&mut self, r: usize, here: CueId) -> bool {
        let Some((goal, redundant)) = goals::achieve(&mut self.team[r].goals, here) else {
            return false;
        };
        self.tell(Event::Achieve {
            robot: r,
            cue: self.cue(goal.cue),
            root: self.cue(goal.root),
            subgoal: !goal.is_auto_rooted(),
        });
        for g in redundant {
            self.tell(Event::Redundant {
                robot: r,
                cue: self.cue(g.cue),
                root: self.cue(g.root),
            });
        }
        if goal.is_auto_rooted() {
            self.team[r].tally.goals_achieved += 1;
            false
        } else {
            self.team[r].tally.subgoals_achieved += 1;
            self.head_for_root(r, goal)
        }
    }

    /// "On reaching a subgoal the robot heads for its root": its own shortest route, or
    /// the CM to the robot that offered the goal.
    pub fn head_for_root(&mut self, r: usize, goal: Goal) -> bool {
        if self.follow_route_to(r, goal.cue, goal.root) {
            self.hit("own route to a root");
            return true;
        }
        match goal.offered_by {
            Some(from) => self.cue_match(r, from, goal.cue, goal.root),
            None => false,
        }
    }

    /// `known_offer: remember`: offers whose Q is no longer a goal are forgotten; the
    /// one at `here` whose Q comes first in the list sends the robot on to Q.
    fn follow_remembered_offer(&mut self, r: usize, here: CueId) -> bool {
        let m = &mut self.team[r];
        if m.remembered.is_empty() {
            return false;
        }
        let list = m.goals.clone();
        m.remembered.retain(|o| goals::contains(&list, o.root));
        let place = |o: &Goal| list.iter().position(|g| g.cue == o.root);
        let mut chosen: Option<usize> = None;
        for i in 0..m.remembered.len() {
            let o = m.remembered[i];
            let earlier = chosen.is_none_or(|c| place(&o) < place(&m.remembered[c]));
            if o.cue == here && earlier {
                chosen = Some(i);
            }
        }
        let Some(i) = chosen else {
            return false;
        };
        let offer = m.remembered.remove(i);
        self.hit("remembered offer followed");
        self.head_for_root(r, offer)
    }

    /// `rgc_goal`: the first goal, the newest, or the first the robot knows nothing of.
    fn goal_to_ask(&self, r: usize) -> Option<Goal> {
        let m = &self.team[r];
        match self.config.exchange.rgc_goal {
            RgcGoal::First => m.goals.first().copied(),
            RgcGoal::Newest => m.goals.last().copied(),
            RgcGoal::Unknown => m.goals.iter().copied().find(|g| {
                let offered = |o: &Goal| o.root == g.cue && o.offered_by.is_some();
                !m.memory.has_route_ending_in(g.cue)
                    && !m.goals.iter().any(offered)
                    && !m.remembered.iter().any(offered)
            }),
        }
    }

    /// §3.1's global rules: robot `r` holds back its RGC when k·x_r < E(x), x being
    /// each robot's answers (global-c) or map contribution (global-rg), over all P.
    fn holds_back(&mut self, r: usize) -> bool {
        let (k, on_c) = match self.config.policy {
            Policy::GlobalC { k: K::Finite(k) } => (k, true),
            Policy::GlobalRg { k: K::Finite(k) } => (k, false),
            _ => return false,
        };
        let x = |m: &Robot| {
            let t = m.tally;
            (if on_c {
                t.rgc_answered
            } else {
                t.map_contribution
            }) as f64
        };
        let mean = self.team.iter().map(x).sum::<f64>() / self.team.len() as f64;
        let abstains = k * x(&self.team[r]) < mean;
        if abstains {
            self.team[r].tally.abstentions += 1;
            self.tell(Event::Abstain { robot: r });
        }
        abstains
    }

    /// The mission's outcome, as `run --json` reports it.
    pub fn result(&self) -> MissionResult {
        let robots: Vec<RobotResult> = self
            .team
            .iter()
            .enumerate()
            .map(|(i, m)| RobotResult {
                robot: i,
                finished_at: m.finished_at,
                goals_left: m.goals.len(),
                routes_stored: m.memory.stored().count(),
                mismatches: m.memory.mismatches,
                tally: m.tally,
                messages_sent: m.sent,
            })
            .collect();
        let n = robots.len() as f64;
        let sum = |f: fn(&Tally) -> u64| robots.iter().map(|x| f(&x.tally)).sum::<u64>();
        let contribution = sum(|t| t.map_contribution);
        let by_experience = sum(|t| t.routes_by_experience);
        let mut messages = MessageCounts::default();
        for m in &self.team {
            messages += m.sent;
        }
        let complete = self.team.iter().all(|m| m.goals.is_empty());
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
            messages,
            robots,
            // The plain engine is the thesis's model and has no faults (§5.2's are
            // beyond it); a mission without faults records none.
            faults: None,
            // Nor task co-operation (§5.2's RTC), which is off in every plain mission.
            tasks: None,
        }
    }
}
