//! Task co-operation (§5.2, beyond the thesis's experiments): the RTC by which a robot asks a peer to take on one of its goals, the helpful and hierarchy rules by which the peer accepts, and the leader the transfers make.
//!
//! §5.2: "Another possible request is RTC - request for task co-operation. In this case
//! robot 1 actually requests robot 2 to take on one of its goals, say A. If robot 2
//! accepts then robot 1 views itself as having achieved the goal, and robot 2 views
//! itself as having a new goal." The choices the thesis leaves open are written in
//! docs/MODEL.md, "Task co-operation"; each has its place here. Nothing here draws a
//! random number, so a mission with RTC draws what its twin without RTC draws until the
//! first transfer changes what a robot does.

use serde::Serialize;

use crate::model::bus::Message;
use crate::model::goals::Goal;
use crate::model::policy::{ignores, PeerCounters, K};
use crate::model::record::{Event, Recorder};
use crate::model::testbed::CueId;

use super::{Mission, Rtc};

/// The trailing window, in steps, over which the leader is the robot that took on the
/// most goals (docs/MODEL.md, "Task co-operation").
pub const LEADER_WINDOW: u64 = 5_000;

/// One transfer: at `step`, robot `to` took on a goal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Transfer {
    step: u64,
    to: usize,
}

/// The task co-operation of a running mission: what each robot's own utility is made
/// of, and the transfers so far.
#[derive(Clone, Debug)]
pub(super) struct Tasks {
    rule: Rtc,
    /// By robot: RTCs it accepted (requests successfully answered, with the routes it
    /// sent by SAS).
    taken: Vec<u64>,
    /// By robot: its RTCs a peer accepted (requests successfully made).
    given: Vec<u64>,
    transfers: Vec<Transfer>,
    /// Each time the lead passed to a robot: (step, new leader), oldest first. Once a
    /// goal has moved there is always a leader (the window holds the last transfer).
    lead: Vec<(u64, usize)>,
}

/// §5.2: "Robot 1's concept of its own utility may be calculated as a function of how
/// many requests it has successfully answered compared to how many it has successfully
/// requested": `answered / requested`. With nothing requested it is 1 if nothing was
/// answered either (no evidence: the team's relative average) and unbounded otherwise
/// (a robot that has only helped believes no peer better than itself).
pub fn own_utility(answered: u64, requested: u64) -> f64 {
    match (answered, requested) {
        (0, 0) => 1.0,
        (_, 0) => f64::INFINITY,
        (a, q) => a as f64 / q as f64,
    }
}

/// §5.2: robot `r` "believes that robot 2's utility is higher than its own": the peer it
/// rates highest (its largest counter c[r][j], the lowest index on a tie), if that
/// counter relative to r's mean E(c[r][·]) exceeds `own`. `None` while r's mean is 0
/// (it has credited nobody, so it believes nothing of anyone) or no peer is rated above
/// it.
pub fn peer_to_ask(counters: &PeerCounters, r: usize, robots: usize, own: f64) -> Option<usize> {
    let mean = counters.mean(r);
    if mean <= 0.0 {
        return None;
    }
    let best = (0..robots)
        .filter(|&j| j != r)
        .fold(None, |best: Option<usize>, j| match best {
            Some(b) if counters.value(r, b) >= counters.value(r, j) => Some(b),
            _ => Some(j),
        })?;
    (counters.value(r, best) / mean > own).then_some(best)
}

/// Whether robot `peer` accepts `requester`'s RTC under `rule`. `helpful`: "robot 2 may
/// still not take on the job unless robot 1 has been helpful to it in the past", read as
/// the co-operative-learning rule of §3.3.5 with the policy's k (k·c[peer][requester]
/// not below its mean; k = ∞ always accepts). `hierarchy`: "robot 2's route count for
/// robot 1 is *twice* the average route count", c ≥ 2·E(c), and more than 0, so that a
/// team where nobody stands out accepts nothing.
pub fn accepts(rule: Rtc, k: K, counters: &PeerCounters, peer: usize, requester: usize) -> bool {
    match rule {
        Rtc::Off => false,
        Rtc::Helpful => !ignores(k, counters, peer, requester),
        Rtc::Hierarchy => {
            let c = counters.value(peer, requester);
            c > 0.0 && c >= 2.0 * counters.mean(peer)
        }
    }
}

/// The robot that took on the most of `transfers` (each `(step, taker)`) made from step
/// `from` on, if any: on a tie `current` keeps the lead if it is among the
/// tied, otherwise the lowest index.
fn most_taken(
    transfers: impl Iterator<Item = (u64, usize)>,
    from: u64,
    robots: usize,
    current: Option<usize>,
) -> Option<usize> {
    let mut counts = vec![0u64; robots];
    for (step, to) in transfers {
        if step >= from {
            counts[to] += 1;
        }
    }
    let top = *counts.iter().max()?;
    if top == 0 {
        return None;
    }
    match current {
        Some(c) if counts[c] == top => Some(c),
        _ => counts.iter().position(|&n| n == top),
    }
}

/// Robot `leader`'s rank by its peers' rating (§5.2's utility, [`PeerCounters::utility`]):
/// how many robots have a utility strictly above its own, so 0 is the top (shared on a
/// tie).
pub fn leader_rank(counters: &PeerCounters, robots: usize, leader: usize) -> usize {
    let u = counters.utility(leader);
    (0..robots).filter(|&i| counters.utility(i) > u).count()
}

/// The first step of the trailing window that ends at `step`: the last
/// [`LEADER_WINDOW`] steps, `step` included.
fn window_start(step: u64) -> u64 {
    (step + 1).saturating_sub(LEADER_WINDOW)
}

impl Tasks {
    pub(super) fn new(rule: Rtc, robots: usize) -> Tasks {
        Tasks {
            rule,
            taken: vec![0; robots],
            given: vec![0; robots],
            transfers: Vec::new(),
            lead: Vec::new(),
        }
    }

    /// The leader after the last transfer.
    fn leader(&self) -> Option<usize> {
        self.lead.last().map(|&(_, robot)| robot)
    }
}

/// What task co-operation did in a mission: `run --json`'s `tasks`, and the trial's
/// RTC measures.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TaskOutcome {
    pub tasks_transferred: u64,
    /// By robot: goals it took on, and goals it handed over.
    pub taken: Vec<u64>,
    pub given: Vec<u64>,
    /// The robot that took on the most goals over the mission (the lowest index on a
    /// tie); `None` if no goal moved.
    pub leader: Option<usize>,
    /// §5.2's "a hierarchy ... with the most intelligent robots at the top": the
    /// leader's rank by its peers' rating at the mission's end, the number of robots
    /// whose utility u_i (the mean over peers j of c[j][i], [`PeerCounters::utility`])
    /// is strictly above the leader's (0: none is, the leader is at the top, tied or
    /// alone); `None` if no goal moved.
    pub leader_rank: Option<usize>,
    /// How often the trailing-window leader passed from one robot to another.
    pub leader_changes: u64,
    /// With a fault on some robot from step F (the mission's first fault): the leader at
    /// F (after the last transfer up to F), and, if that is the faulty robot, the steps
    /// from F to the first transfer after which another robot leads (`None` if none
    /// does).
    pub leader_at_fault: Option<usize>,
    pub succession_delay: Option<u64>,
}

impl<R: Recorder> Mission<'_, R> {
    /// §5.2: robot `r` has just achieved a mission goal. If it has goals left and
    /// believes the peer it rates highest better than itself ([`peer_to_ask`], by
    /// [`own_utility`]), it sends that peer RTC(r, R, A) for A, the last mission goal in
    /// its list (the one it would otherwise come to last); the peer answers by
    /// [`accepts`]. One RTC at most per goal achieved (docs/MODEL.md, "Task
    /// co-operation").
    pub(super) fn offer_task(&mut self, r: usize) {
        let Some(tasks) = self.tasks.as_deref() else {
            return;
        };
        let n = self.team.len();
        // A request of route co-operation succeeds when the route is sent: the SASes the
        // robot sent and received (docs/MODEL.md, "Task co-operation").
        let answered = self.bus.sent_by(r).sas + tasks.taken[r];
        let requested = self.team[r].tally.routes_received + tasks.given[r];
        let own = own_utility(answered, requested);
        let Some(goal) = self.team[r]
            .goals
            .iter()
            .filter(|g| g.is_auto_rooted())
            .last()
        else {
            return;
        };
        let goal = goal.cue;
        let Some(peer) = peer_to_ask(&self.counters, r, n, own) else {
            return;
        };
        if !self.transmits(r) {
            return;
        }
        self.bus.send(Message::Rtc {
            from: r,
            to: peer,
            goal,
        });
        self.tell(|m| Event::Rtc {
            robot: r,
            to: peer,
            goal: m.testbed.cue(goal),
        });
        if self.takes_on(peer, r) {
            self.transfer(r, peer, goal);
        }
    }

    /// Whether robot `peer` takes on a goal of `requester`'s: it must hear and transmit
    /// (a broken transmitter sends no rRTC), have goals of its own left (a robot that has
    /// achieved all its goals "remains still", §3.3.1), and accept by the rule.
    fn takes_on(&self, peer: usize, requester: usize) -> bool {
        let rule = self.tasks.as_ref().map_or(Rtc::Off, |t| t.rule);
        let k = self.config.policy.k().unwrap_or(K::Infinite);
        !self.team[peer].goals.is_empty()
            && self.hears(peer)
            && self.transmits(peer)
            && accepts(rule, k, &self.counters, peer, requester)
    }

    /// The rRTC and the transfer: `goal` leaves `from`'s list, with the subgoals rooted in
    /// it (§3.3.3's cascade), and is not counted as achieved by `from`; it joins the end
    /// of `to`'s list as an auto-rooted goal, with goal generation, unless it is already
    /// there (a cue is never a goal twice, §3.3.3).
    fn transfer(&mut self, from: usize, to: usize, goal: CueId) {
        self.bus.send(Message::RRtc {
            from: to,
            to: from,
            goal,
        });
        self.tell(|m| Event::RRtc {
            robot: to,
            to: from,
            goal: m.testbed.cue(goal),
        });
        let mut redundant = Vec::new();
        self.team[from]
            .goals
            .achieve_telling(goal, |g| redundant.push(*g));
        self.tell(|m| Event::Transfer {
            robot: from,
            to,
            goal: m.testbed.cue(goal),
        });
        for g in redundant {
            self.tell(|m| Event::Redundant {
                robot: from,
                cue: m.testbed.cue(g.cue),
                root: m.testbed.cue(g.root),
            });
        }
        let m = &mut self.team[to];
        let before = m.goals.len();
        let added = m
            .goals
            .add_and_generate([Goal::auto_rooted(goal)], &m.memory) as u64;
        m.tally.subgoals_added += added.saturating_sub(1);
        if added > 0 {
            // The goal itself is a mission goal; what generation adds after it are
            // subgoals, as `subgoals_added` counts them.
            self.tell(|m| Event::Goal {
                robot: to,
                cue: m.testbed.cue(goal),
                root: m.testbed.cue(goal),
                offered_by: None,
                subgoal: false,
            });
            self.tell_goals(to, before + 1, true);
        }
        self.note_transfer(from, to);
    }

    /// Counts the transfer and moves the lead if the trailing window says so.
    fn note_transfer(&mut self, from: usize, to: usize) {
        let step = self.time;
        let n = self.team.len();
        let t = self.tasks.as_deref_mut().expect("a transfer has its tasks");
        t.taken[to] += 1;
        t.given[from] += 1;
        t.transfers.push(Transfer { step, to });
        let window = t.transfers.iter().map(|x| (x.step, x.to));
        let leader = most_taken(window, window_start(step), n, t.leader());
        if let Some(robot) = leader.filter(|&l| t.leader() != Some(l)) {
            t.lead.push((step, robot));
            self.tell(|_| Event::Leader { robot });
        }
    }

    /// What task co-operation did, if the mission has it.
    pub fn task_outcome(&self) -> Option<TaskOutcome> {
        let t = self.tasks.as_deref()?;
        let n = self.team.len();
        let all = t.transfers.iter().map(|x| (x.step, x.to));
        let leader = most_taken(all, 0, n, None);
        let mut out = TaskOutcome {
            tasks_transferred: t.transfers.len() as u64,
            taken: t.taken.clone(),
            given: t.given.clone(),
            leader,
            leader_rank: leader.map(|l| leader_rank(&self.counters, n, l)),
            // The first lead is taken, not changed hands.
            leader_changes: t.lead.len().saturating_sub(1) as u64,
            ..TaskOutcome::default()
        };
        if let Some((robot, from)) = self.first_fault() {
            out.leader_at_fault = t.lead.iter().rev().find(|l| l.0 <= from).map(|l| l.1);
            if out.leader_at_fault == Some(robot) {
                // The lead changes only when it passes to another robot, so the first
                // change after the fault is the succession.
                out.succession_delay = t.lead.iter().find(|l| l.0 > from).map(|l| l.0 - from);
            }
        }
        Some(out)
    }

    /// The first fault of the mission (a broken motor on the leader is §5.2's "Should
    /// this robot malfunction"; any kind of fault is measured alike): its robot and step.
    fn first_fault(&self) -> Option<(usize, u64)> {
        let t = self.trouble.as_ref()?;
        t.malfunction.faults.first().map(|f| (f.robot, f.from))
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::config;
    use super::super::{Mission, MissionConfig};
    use super::*;
    use crate::model::policy::Policy;
    use crate::model::record::Recording;
    use crate::model::testbed::{Colour, Cue, Testbed};

    /// A corridor whose two mission goals are [A,red] (faced westwards from (2,3)) and
    /// [A,green] (eastwards from (6,3)), with [C,red] in the top wall.
    fn two_goals() -> (Testbed, CueId, CueId) {
        let text = "map:\n####C####\n#>..>..>#\n##.....##\n#A.....A#\n#########\n\
                    colours:\n....r....\n.........\n.........\n.r.....g.\n.........\n";
        let t = Testbed::parse("two-goals.txt", text).unwrap();
        let cue = |colour| {
            t.cue_id(Cue {
                letter: 'A',
                colour,
            })
            .unwrap()
        };
        let (a, b) = (cue(Colour::Red), cue(Colour::Green));
        (t, a, b)
    }

    /// Counters of a team of `n` with c[j][i] = `v` for each `(j, i, v)`.
    fn counters(n: usize, cells: &[(usize, usize, u32)]) -> PeerCounters {
        let mut c = PeerCounters::new(n);
        for &(j, i, v) in cells {
            c.set(j, i, v);
        }
        c
    }

    /// §5.2's own utility, answered over requested, with its zero cases.
    #[test]
    fn own_utility_is_answered_over_requested() {
        assert_eq!(own_utility(0, 0), 1.0, "no evidence: the average");
        assert_eq!(own_utility(3, 0), f64::INFINITY, "only helped");
        assert_eq!(own_utility(0, 4), 0.0);
        assert_eq!(own_utility(3, 6), 0.5);
    }

    /// A robot asks the peer it rates highest, and only if that peer's counter over its
    /// mean is above its own utility; with no counter credited it asks nobody.
    #[test]
    fn the_request_goes_to_the_best_peer_rated_above_oneself() {
        // Robot 0 of 4: c[0] = (_, 1, 5, 0), mean 2, so robot 2 stands at 2.5.
        let c = counters(4, &[(0, 1, 1), (0, 2, 5)]);
        assert_eq!(peer_to_ask(&c, 0, 4, 1.0), Some(2));
        assert_eq!(peer_to_ask(&c, 0, 4, 2.4), Some(2));
        assert_eq!(peer_to_ask(&c, 0, 4, 2.5), None, "not higher than its own");
        assert_eq!(peer_to_ask(&c, 0, 4, f64::INFINITY), None);
        assert_eq!(peer_to_ask(&PeerCounters::new(4), 0, 4, 0.0), None);
        // A tie goes to the lower index.
        let tie = counters(3, &[(0, 1, 2), (0, 2, 2)]);
        assert_eq!(peer_to_ask(&tie, 0, 3, 0.5), Some(1));
    }

    /// `helpful`: the co-operative-learning rule, k·c[peer][requester] against the
    /// peer's mean; k decides.
    #[test]
    fn helpful_accepts_or_refuses_by_k() {
        // Peer 1 of 3: c[1] = (2, _, 6), mean 4.
        let c = counters(3, &[(1, 0, 2), (1, 2, 6)]);
        let helpful = |k: f64| accepts(Rtc::Helpful, K::Finite(k), &c, 1, 0);
        assert!(!helpful(1.0), "2 < 4");
        assert!(!helpful(1.9));
        assert!(helpful(2.0), "4 reaches 4");
        assert!(accepts(Rtc::Helpful, K::Infinite, &c, 1, 0));
        assert!(!accepts(Rtc::Off, K::Infinite, &c, 1, 0));
    }

    /// `hierarchy`: the peer's count for the requester must be twice its mean, whatever
    /// k is, and more than 0.
    #[test]
    fn hierarchy_needs_twice_the_mean() {
        // Peer 0 of 4: c[0] = (_, 6, 3, 0), mean 3: robot 1 is at twice, robot 2 at once.
        let c = counters(4, &[(0, 1, 6), (0, 2, 3)]);
        for k in [K::Finite(0.5), K::Finite(10.0), K::Infinite] {
            assert!(accepts(Rtc::Hierarchy, k, &c, 0, 1));
            assert!(!accepts(Rtc::Hierarchy, k, &c, 0, 2));
            assert!(!accepts(Rtc::Hierarchy, k, &c, 0, 3));
        }
        assert!(!accepts(
            Rtc::Hierarchy,
            K::Infinite,
            &PeerCounters::new(4),
            0,
            1
        ));
        assert!(
            accepts(Rtc::Helpful, K::Finite(1.0), &c, 0, 2),
            "once is helpful"
        );
    }

    /// The leader is who took on the most in the trailing window; a tie keeps the
    /// current leader, else goes to the lower index.
    #[test]
    fn the_leader_took_on_the_most_in_the_window() {
        let t = [(10, 2), (20, 1), (30, 1), (40, 2)];
        assert_eq!(most_taken(t.into_iter(), 0, 3, None), Some(1));
        assert_eq!(most_taken(t.into_iter(), 0, 3, Some(2)), Some(2));
        assert_eq!(most_taken(t.into_iter(), 26, 3, None), Some(1));
        assert_eq!(most_taken(t.into_iter(), 31, 3, None), Some(2));
        assert_eq!(most_taken(t.into_iter(), 41, 3, Some(1)), None);
        assert_eq!(window_start(LEADER_WINDOW + 9), 10);
        assert_eq!(window_start(3), 0);
    }

    /// The leader's rank counts the robots its peers rate strictly above it: u_i is
    /// the mean over the peers j of c[j][i], and a tie at the top is the top.
    #[test]
    fn the_leader_rank_counts_robots_rated_above_it() {
        // u = (1, 3, 3, 0.5) over 3 peers each: robots 1 and 2 share the top.
        let c = counters(
            4,
            &[
                (1, 0, 3),
                (0, 1, 5),
                (2, 1, 4),
                (0, 2, 9),
                (3, 0, 0),
                (1, 3, 1),
                (2, 3, 1),
            ],
        );
        let u: Vec<f64> = (0..4).map(|i| c.utility(i)).collect();
        assert_eq!(u, [1.0, 3.0, 3.0, 2.0 / 3.0]);
        assert_eq!(leader_rank(&c, 4, 1), 0);
        assert_eq!(leader_rank(&c, 4, 2), 0, "a tie at the top is the top");
        assert_eq!(leader_rank(&c, 4, 0), 2);
        assert_eq!(leader_rank(&c, 4, 3), 3);
        assert_eq!(leader_rank(&PeerCounters::new(4), 4, 3), 0, "nobody rated");
    }

    /// A three-robot team with goals A and B: robot 0, having achieved A, sends an RTC
    /// for its last goal B, and the acceptance moves B to robot 1's list.
    #[test]
    fn an_accepted_rtc_moves_the_goal() {
        let (t, a, b) = two_goals();
        let c = MissionConfig {
            rtc: Rtc::Hierarchy,
            ..config(3, 2, Policy::Local { k: K::Finite(1.0) })
        };
        let mut m = Mission::new(&t, c, 5).unwrap();
        m.trace_messages();
        let goals = |m: &Mission, r: usize| -> Vec<CueId> {
            m.team()[r].goals().iter().map(|g| g.cue).collect()
        };
        assert_eq!(goals(&m, 0), [a, b]);
        // Robot 0 rates robot 1 above itself; robot 1 rates robot 0 at twice its mean.
        m.counters.set(0, 1, 3);
        m.counters.set(1, 0, 4);
        // Robot 1 has achieved B already, so B is new to it.
        m.team[1].goals.achieve(b);
        m.arrive(0, a);
        assert_eq!(
            m.bus().trace(),
            &[
                Message::Rtc {
                    from: 0,
                    to: 1,
                    goal: b
                },
                Message::RRtc {
                    from: 1,
                    to: 0,
                    goal: b
                }
            ]
        );
        assert!(goals(&m, 0).is_empty(), "robot 0 views B as achieved");
        assert_eq!(goals(&m, 1), [a, b], "robot 1 has a new goal");
        assert_eq!(m.team()[0].tally().goals_achieved, 1, "A only, not B");
        let out = m.task_outcome().unwrap();
        assert_eq!((out.tasks_transferred, out.leader), (1, Some(1)));
        // Robot 1 is rated 3/2 by its peers, robot 0 4/2: the leader is second.
        assert_eq!(out.leader_rank, Some(1));
        assert_eq!((out.taken[1], out.given[0]), (1, 1));
        assert_eq!(m.bus().total().rtc + m.bus().total().rrtc, 2);
    }

    /// A refused RTC is sent and counted, and nothing moves; a peer that has finished
    /// takes nothing on.
    #[test]
    fn a_refused_rtc_moves_nothing() {
        let (t, a, b) = two_goals();
        for finished in [false, true] {
            let c = MissionConfig {
                rtc: Rtc::Hierarchy,
                ..config(3, 2, Policy::Local { k: K::Finite(1.0) })
            };
            let mut m = Mission::new(&t, c, 5).unwrap();
            m.counters.set(0, 1, 3);
            // Twice the mean only when finished (then robot 1 has no goals).
            m.counters.set(1, 0, if finished { 4 } else { 1 });
            m.counters.set(1, 2, if finished { 0 } else { 3 });
            if finished {
                m.team[1].goals.achieve(a);
                m.team[1].goals.achieve(b);
            }
            m.arrive(0, a);
            assert_eq!(m.bus().total().rtc, 1);
            assert_eq!(m.bus().total().rrtc, 0);
            assert!(m.team()[0].goals().contains(b), "finished: {finished}");
            assert_eq!(m.task_outcome().unwrap().tasks_transferred, 0);
        }
    }

    /// RTC draws nothing: a mission under `helpful` tells the same events as its twin
    /// under `off` up to its first RTC, and `off` has no task outcome at all.
    #[test]
    fn off_is_the_mission_without_rtc_event_for_event() {
        let t = Testbed::kirke1998();
        let base = MissionConfig {
            goals: 16,
            policy: Policy::Local { k: K::Finite(1.0) },
            ..MissionConfig::default()
        };
        let run = |rtc| {
            let c = MissionConfig { rtc, ..base };
            Mission::recorded(&t, c, 7, Recording::new(true))
                .unwrap()
                .run_recorded()
        };
        let (off, off_rec) = run(Rtc::Off);
        let (on, on_rec) = run(Rtc::Helpful);
        assert!(off.tasks.is_none());
        assert_eq!(off, Mission::new(&t, base, 7).unwrap().run());
        let first = on_rec
            .events()
            .iter()
            .position(|e| matches!(e.1, Event::Rtc { .. }))
            .expect("the helpful team sends an RTC");
        assert!(first > 100, "well into the mission");
        assert_eq!(on_rec.events()[..first], off_rec.events()[..first]);
        assert!(on.tasks.unwrap().tasks_transferred > 0);
    }

    /// With the leader's motor broken at step 100, the succession delay runs to the
    /// first transfer after which another robot leads (a tie keeps the old leader).
    #[test]
    fn succession_delay_runs_until_another_robot_leads() {
        use super::super::{Fault, FaultKind, Malfunction};
        let (t, ..) = two_goals();
        let c = MissionConfig {
            rtc: Rtc::Helpful,
            ..config(3, 2, Policy::Local { k: K::Finite(1.0) })
        };
        let mut m = Mission::new(&t, c, 5).unwrap();
        let broken = |robot| Malfunction {
            faults: vec![Fault {
                robot,
                kind: FaultKind::BrokenMotor,
                severity: 1.0,
                from: 100,
            }],
            ..Malfunction::default()
        };
        // Robot 0 hands goals to robot 1 at steps 10 and 50, then to robot 2.
        for (step, to) in [(10, 1), (50, 1), (150, 2), (160, 2), (170, 2)] {
            m.time = step;
            m.note_transfer(0, to);
        }
        m.set_malfunction(broken(1)).unwrap();
        let out = m.task_outcome().unwrap();
        assert_eq!(out.leader_at_fault, Some(1));
        assert_eq!(out.succession_delay, Some(70));
        assert_eq!(out.leader, Some(2), "three against two over the mission");
        // A fault on a robot that did not lead has no succession.
        m.set_malfunction(broken(0)).unwrap();
        let out = m.task_outcome().unwrap();
        assert_eq!((out.leader_at_fault, out.succession_delay), (Some(1), None));
    }
}
