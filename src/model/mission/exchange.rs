//! The message exchange of §3.3.4.1 and §3.3.5: an RGC, the rRGCs that answer it (as the co-operation policy lets each peer), the CM and the SAS, and the peer counters they credit.

use rand::RngExt;

use crate::model::bus::Message;
use crate::model::goals::Goal;
use crate::model::policy::{Credit, Policy};
use crate::model::record::{Event, Recorder};
use crate::model::testbed::CueId;

use super::{CreditFor, FinishedAnswer, KnownOffer, Mission, Regenerate};

/// An rRGC as the requester sees it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Offer {
    from: usize,
    head: CueId,
    len: usize,
}

impl<R: Recorder> Mission<'_, R> {
    /// §3.3.4.1: robot `r`, at `here` with no route of its own to a goal, broadcasts
    /// RGC(r, Q) for `goal` (the one its `rgc_goal` option asks about). Each peer that
    /// the co-operation policy lets answer replies with an rRGC per route it has ending
    /// in Q (§3.3.5). If an offered route starts here, `r` takes the shortest (ties at
    /// random) by CM; otherwise every offered head becomes a goal rooted at Q, followed
    /// by goal generation on it. Returns whether `r` now follows a route.
    pub(super) fn request(&mut self, r: usize, here: CueId, goal: Goal) -> bool {
        self.bus.send(Message::Rgc {
            from: r,
            goal: goal.cue,
        });
        self.tell(|m| Event::Rgc {
            robot: r,
            goal: m.testbed.cue(goal.cue),
            subgoal: !goal.is_auto_rooted(),
        });
        if goal.is_auto_rooted() {
            self.team[r].tally.rgc_auto_rooted += 1;
        } else {
            self.team[r].tally.rgc_subgoal += 1;
        }
        self.collect_offers(r, goal.cue);
        self.send_offers(r, goal.cue);
        if let Some(offer) = self.shortest_offer(|o| o.head == here) {
            return self.cue_match(r, offer.from, here, goal.cue);
        }
        self.adopt_offered_heads(r, goal.cue);
        false
    }

    /// §3.3.4.1: "A robot R receiving the broadcast will search its chunks for those
    /// ending with Q", and answers if the co-operation policy lets it (§3.3.5). Every
    /// peer decides from the counters as they stood when the RGC was heard: nothing is
    /// credited until all have decided ([`Mission::send_offers`]), so no answer depends
    /// on which peers happen to decide first. The offers are kept in `self.offers`, in
    /// robot order.
    fn collect_offers(&mut self, r: usize, goal: CueId) {
        self.offers.clear();
        for other in 0..self.team.len() {
            if other == r || !self.hears(other) || !self.transmits(other) {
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
            self.offers
                .extend(self.heads.iter().map(|&(head, len)| Offer {
                    from: other,
                    head,
                    len,
                }));
        }
    }

    /// §3.3.1, §4.2.1, by the `finished_answer` option: whether robot `other` takes part
    /// in answering RGCs: always (`yes`: a robot that has achieved all its goals stands
    /// still but still listens), or only while it has goals (`no`).
    pub(super) fn hears(&self, other: usize) -> bool {
        match self.config.exchange.finished_answer {
            FinishedAnswer::Yes => true,
            FinishedAnswer::No => !self.team[other].goals.is_empty(),
        }
    }

    /// §3.3.4.1: each answering peer R "will then broadcast a series of replies
    /// rRGC(R,r,Q,q_i)", in robot order, and is credited by the `credit_for` option: once
    /// for the answer (`answer`) or once per rRGC (`offer`); under `route` the credit
    /// waits for the SAS ([`Mission::cue_match`]).
    fn send_offers(&mut self, r: usize, goal: CueId) {
        let credit_for = self.config.exchange.credit_for;
        for i in 0..self.offers.len() {
            let Offer { from, head, len } = self.offers[i];
            // The first rRGC of `from`'s answer: the answer is counted, and credited
            // under `answer`, once.
            let first = i == 0 || self.offers[i - 1].from != from;
            if first {
                self.count_answer(from);
            }
            self.bus.send(Message::RRgc {
                from,
                to: r,
                goal,
                head,
                len,
            });
            self.tell(|m| Event::RRgc {
                robot: from,
                to: r,
                goal: m.testbed.cue(goal),
                head: m.testbed.cue(head),
                len,
                first,
            });
            // Credited after its rRGC is sent, so that a recorder hears the answer, then
            // the counters it moved.
            let credited = match credit_for {
                CreditFor::Answer => first,
                CreditFor::Offer => true,
                CreditFor::Route => false,
            };
            if credited {
                self.credit(r, from);
            }
        }
    }

    /// §3.3.4.1: "If robot r is not at a q_i then it just adds the goals q_i (with root
    /// Q) to its goal list - generating more goals locally afterwards if appropriate",
    /// each remembering who offered the shortest route from it, for the CM. A head that
    /// is already a goal is not added again (§3.3.3); under `known_offer: remember` the
    /// offer is kept beside the goal list ([`Mission::follow_remembered_offer`]).
    fn adopt_offered_heads(&mut self, r: usize, goal: CueId) {
        let remember = self.config.exchange.known_offer == KnownOffer::Remember;
        let mut new_goals = Vec::new();
        for i in 0..self.offers.len() {
            let head = self.offers[i].head;
            if new_goals.iter().any(|g: &Goal| g.cue == head) {
                continue;
            }
            let known = self.team[r].goals.contains(head);
            if known {
                let kept = |o: &Goal| o.cue == head && o.root == goal;
                if !remember || self.team[r].remembered.iter().any(kept) {
                    continue;
                }
            }
            let offer = self.shortest_offer(|o| o.head == head).unwrap();
            let offered = Goal {
                cue: head,
                root: goal,
                offered_by: Some(offer.from),
            };
            if known {
                self.team[r].remembered.push(offered);
            } else {
                new_goals.push(offered);
            }
        }
        let m = &mut self.team[r];
        let before = m.goals.len();
        m.tally.subgoals_added += m.goals.add_and_generate(new_goals, &m.memory) as u64;
        self.tell_goals(r, before, true);
    }

    /// §3.3.4.1, §3.3.5: robot `r` at `head` sends CM(R, r, Q, head) to `from`, which
    /// always answers with its shortest route from `head` to `goal` ("my word is my
    /// bond") if it still has one; `r` stores the route and follows it. Under
    /// `credit_for: route` the SAS earns `from` its credit; under `regenerate: learn` goal
    /// generation runs again on `goal`, which the new route ends in.
    pub(super) fn cue_match(&mut self, r: usize, from: usize, head: CueId, goal: CueId) -> bool {
        if !self.transmits(r) {
            return false;
        }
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
        if !self.transmits(from) {
            return false;
        }
        let mut route = self.team[from].memory.chunk(id).received();
        if self.has_fault(from) {
            self.garbled(from, &mut route);
        }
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
        if self.config.exchange.credit_for == CreditFor::Route {
            self.credit(r, from);
        }
        let m = &mut self.team[r];
        let id = m.memory.store(route);
        m.memory.follow(id);
        m.tally.routes_received += 1;
        self.note_giver(r, from);
        self.regenerate_on(r, goal);
        true
    }

    /// §3.3.3 under `regenerate: learn`: robot `r` has a new route ending in `goal`, so
    /// goal generation runs on `goal` again. Under `add` (the thesis's "goal generation
    /// only happens when an auto-rooted goal is added") nothing happens. A route learned
    /// by experience never gets here: it ends where the robot stands, and the arrival
    /// achieves its tail at once (docs/MODEL.md, "Options of the exchange", `regenerate`).
    fn regenerate_on(&mut self, r: usize, goal: CueId) {
        if self.config.exchange.regenerate == Regenerate::Learn {
            let m = &mut self.team[r];
            let before = m.goals.len();
            m.tally.subgoals_added += m.goals.regenerate(goal, &m.memory) as u64;
            self.tell_goals(r, before, true);
        }
    }

    /// §3.3.5: robot `responder` has earned a credit from `requester` (what earns one is
    /// the `credit_for` option). Under the thesis's rule only the requester credits
    /// it; under the "overheard" rule every robot that hears the broadcast does.
    fn credit(&mut self, requester: usize, responder: usize) {
        match self.config.credit {
            Credit::Own => self.credit_counter(requester, responder),
            Credit::Overheard => {
                for j in (0..self.team.len()).filter(|&j| j != responder) {
                    self.credit_counter(j, responder);
                }
            }
        }
    }

    /// Robot `j` credits robot `i`: c[j][i] += 1, told with the value the counter now
    /// has, so what a recorder hears is what the rule will compare.
    fn credit_counter(&mut self, j: usize, i: usize) {
        self.counters.credit(j, i);
        self.tell_counter(j, i);
    }

    /// Tells the recorder where every counter c[j][i] (j ≠ i) stands at the start, so
    /// that a trace or the watch page has each counter's value from the mission, the
    /// prior included, and never adds the prior itself.
    pub(super) fn tell_counters(&mut self) {
        if R::ON {
            let n = self.team.len();
            for j in 0..n {
                for i in (0..n).filter(|&i| i != j) {
                    self.tell_counter(j, i);
                }
            }
        }
    }

    /// Tells the recorder where counter c[j][i] stands now: its credits, and its value
    /// as §3.3.5's rule compares it.
    fn tell_counter(&mut self, j: usize, i: usize) {
        self.tell(|m| Event::Counter {
            robot: j,
            peer: i,
            credits: m.counters.get(j, i),
            value: m.counters.value(j, i),
        });
    }

    /// Robot `responder` has answered an RGC with at least one rRGC: the team count c_i
    /// of §3.1 (its `rgc_answered`) goes up, announced by broadcast under the global-c
    /// rule.
    fn count_answer(&mut self, responder: usize) {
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
}

#[cfg(test)]
mod tests {
    use super::super::tests::{
        config, corridor, pose, red, route_b_to_a, route_c_to_a, route_steps, scripted, FACING_B,
        FACING_C,
    };
    use super::super::{Mission, MissionConfig};
    use crate::model::bus::Message;
    use crate::model::memory::{Chunk, Memory, Origin};
    use crate::model::policy::{Credit, Policy, K};
    use crate::model::robot::Action;
    use crate::model::testbed::{Cell, Testbed};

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
            m.act::<false, false, false>(0); // the scene's `blocked` is `retry`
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

    /// The credit rules: the requester alone credits its helper, or everyone who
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

    /// Every responder decides from the counters as they stood when the RGC was heard.
    /// Robots P and Q both hold a route ending in A on a 3-robot team at k = 1, and
    /// robot 0 asks: under either credit rule both answer, whichever of them decides
    /// first (P and Q swap robot numbers between the two runs). Crediting inside the
    /// loop made the second refuse under `overheard`: the first one's credit had already
    /// raised its mean above 1 · c = 0.
    #[test]
    fn every_responder_decides_before_any_credit() {
        let t = corridor();
        let b = red(&t, 'B');
        for credit in [Credit::Own, Credit::Overheard] {
            let mut seen = Vec::new();
            for (p, q) in [(1, 2), (2, 1)] {
                let mut m = three(&t, Policy::Local { k: K::Finite(1.0) }, credit);
                m.team[1].memory = Memory::new(t.cues().len(), 50);
                m.learn(p, route_b_to_a(&t));
                m.learn(q, route_c_to_a(&t));
                m.arrive(0, b);
                let answered = |who: usize| {
                    m.bus()
                        .trace()
                        .iter()
                        .any(|x| matches!(x, Message::RRgc { from, .. } if *from == who))
                };
                let by_role = (answered(p), answered(q));
                let c = m.counters();
                let counts = (c.get(0, p), c.get(0, q), c.get(p, q), c.get(q, p));
                let refusals =
                    m.team()[p].tally().refusals_at_zero + m.team()[q].tally().refusals_at_zero;
                seen.push((by_role, counts, refusals));
            }
            assert_eq!(
                seen[0], seen[1],
                "{credit:?}: the order of deciding matters"
            );
            assert_eq!(seen[0].0, (true, true), "{credit:?}: both answer");
            let overheard = u32::from(credit == Credit::Overheard);
            assert_eq!(seen[0].1, (1, 1, overheard, overheard), "{credit:?}");
        }
    }

    /// §3.3.4.1 "generating more goals locally afterwards": an offered head becomes a goal
    /// and goal generation runs on it against the robot's own memory. Robot 0 at B knows
    /// B→C; robot 1 offers C for A; so B becomes a subgoal rooted at C. Then the chain
    /// plays out as §3.3.3's Z → D → A: reaching B the robot follows its own B→C, and at C
    /// asks robot 1 for C→A by CM, and reaches A.
    #[test]
    fn offered_heads_generate_from_the_robots_own_memory() {
        use Action::*;
        let t = corridor();
        let (a, b, c) = (red(&t, 'A'), red(&t, 'B'), red(&t, 'C'));
        let mut m = scripted(&t, Policy::Local { k: K::Infinite }, FACING_B);
        m.team[1].memory = Memory::new(t.cues().len(), 50);
        m.learn(1, route_c_to_a(&t));
        let walk_b_to_c = [Left, Forward, Forward, Left, Forward, Forward, Right];
        m.learn(
            0,
            Chunk::route(
                b,
                &route_steps(&t, FACING_B, &walk_b_to_c),
                Origin::Experience,
            ),
        );
        m.arrive(0, b);
        assert_eq!(m.team()[0].goals().pairs(), [(a, a), (c, a), (b, c)]);
        m.act_as(0, Left);
        m.act_as(0, Right); // faces B again: B is reached, and leads on to C
        assert_eq!(m.team()[0].tally().subgoals_achieved, 1);
        for _ in 0..walk_b_to_c.len() {
            m.act::<false, false, false>(0); // the scene's `blocked` is `retry`
        }
        assert_eq!(m.team()[0].tally().subgoals_achieved, 2, "C reached");
        assert_eq!(m.bus().total().cm, 1);
        for _ in 0..route_c_to_a(&t).len() {
            m.act::<false, false, false>(0); // the scene's `blocked` is `retry`
        }
        assert!(m.team()[0].goals().is_empty(), "A reached");
        assert_eq!(m.team()[0].memory().mismatches(), 0);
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
}
