//! §3.3.4.1 and §3.3.5, plainly: the RGC, every peer's decision, the rRGCs, the CM and
//! the SAS, and the peer counters they credit (docs/MODEL.md, "Replies and offers",
//! "The co-operation counters", "Who credits an answer", "Options of the exchange").

use cooplearn::model::mission::{CreditFor, FinishedAnswer, KnownOffer, Regenerate};
use cooplearn::model::policy::{Credit, Policy, K};
use cooplearn::model::record::Event;
use rand::{Rng, RngExt};

use cooplearn::model::testbed::CueId;

use super::goals::{self, Goal};
use super::mission::Plain;

/// An rRGC as the requester hears it.
#[derive(Clone, Copy, Debug)]
pub struct Offer {
    from: usize,
    head: CueId,
    len: usize,
}

impl Plain<'_> {
    /// §3.3.4.1: robot `r` at `here` broadcasts RGC(r, Q). Returns whether it now
    /// follows a route.
    pub fn request(&mut self, r: usize, here: CueId, goal: Goal) -> bool {
        self.team[r].sent.rgc += 1;
        self.tell(Event::Rgc {
            robot: r,
            goal: self.cue(goal.cue),
            subgoal: !goal.is_auto_rooted(),
        });
        if goal.is_auto_rooted() {
            self.team[r].tally.rgc_auto_rooted += 1;
        } else {
            self.team[r].tally.rgc_subgoal += 1;
        }
        // "Every peer that hears an RGC decides from the counters as they stood when
        // the RGC was sent. Nobody is credited until all have decided."
        let offers = self.decide(r, goal.cue);
        self.send_offers(r, goal.cue, &offers);
        if let Some(o) = self.shortest(&offers, here) {
            return self.cue_match(r, o.from, here, goal.cue);
        }
        self.adopt_offered_heads(r, goal.cue, &offers);
        false
    }

    /// Each peer in robot order: a holder of a route ending in Q answers or refuses as
    /// the policy says; a peer with nothing to offer neither answers nor refuses.
    fn decide(&mut self, r: usize, goal: CueId) -> Vec<Offer> {
        let mut offers = Vec::new();
        for other in 0..self.team.len() {
            let silent = self.config.exchange.finished_answer == FinishedAnswer::No
                && self.team[other].goals.is_empty();
            if other == r || silent {
                continue;
            }
            let heads = self.team[other].memory.offers(goal);
            if heads.is_empty() {
                continue;
            }
            if !self.answers(other, r) {
                self.refuse(other, r);
                continue;
            }
            for (head, len) in heads {
                offers.push(Offer {
                    from: other,
                    head,
                    len,
                });
            }
        }
        offers
    }

    /// §3.3.5: j ignores i when k·c[j][i] < E(c[j][·]); the probabilistic rule helps
    /// with probability ½ + ½·x/(1 + |x|), x = (k·c − E)/τ, decided by one u32.
    fn answers(&mut self, j: usize, i: usize) -> bool {
        match self.config.policy {
            Policy::NoSharing => false,
            Policy::Local { k: K::Infinite } => true,
            Policy::Local { k: K::Finite(k) } => k * self.counter(j, i) >= self.mean(j),
            Policy::GlobalC { .. } | Policy::GlobalRg { .. } => true,
            Policy::Probabilistic { k: K::Infinite, .. } => true,
            Policy::Probabilistic {
                k: K::Finite(k),
                tau,
            } => {
                let x = (k * self.counter(j, i) - self.mean(j)) / tau;
                let p = 0.5 + 0.5 * x / (1.0 + x.abs());
                self.hit("probabilistic draw");
                (self.rng.next_u32() as f64) < p * 4_294_967_296.0
            }
        }
    }

    /// "Measures of the thesis's explanations": a refusal, split by whether the
    /// refused robot had been credited at all.
    fn refuse(&mut self, j: usize, to: usize) {
        let at_zero = self.credits[j][to] == 0;
        let finished = self.team[j].goals.is_empty();
        let time = self.time;
        let t = &mut self.team[j].tally;
        if at_zero {
            t.refusals_at_zero += 1;
        } else {
            t.refusals_above_zero += 1;
        }
        t.refusals_when_finished += u64::from(finished);
        t.first_refusal.get_or_insert(time);
        self.tell(Event::Refuse {
            robot: j,
            to,
            at_zero,
            finished,
        });
    }

    /// The rRGCs, in robot order; the first of each answer counts the answer (§3.1's
    /// c_i) and, under `credit_for: answer`, earns the credit; under `offer` each does.
    fn send_offers(&mut self, r: usize, goal: CueId, offers: &[Offer]) {
        for (i, o) in offers.iter().enumerate() {
            let first = i == 0 || offers[i - 1].from != o.from;
            if first {
                self.team[o.from].tally.rgc_answered += 1;
                if let Policy::GlobalC { .. } = self.config.policy {
                    let value = self.team[o.from].tally.rgc_answered;
                    self.team[o.from].sent.count += 1;
                    self.tell(Event::Count {
                        robot: o.from,
                        value,
                    });
                }
            }
            self.team[o.from].sent.rrgc += 1;
            self.tell(Event::RRgc {
                robot: o.from,
                to: r,
                goal: self.cue(goal),
                head: self.cue(o.head),
                len: o.len,
                first,
            });
            let credited = match self.config.exchange.credit_for {
                CreditFor::Answer => first,
                CreditFor::Offer => true,
                CreditFor::Route => false,
            };
            if credited {
                self.credit(r, o.from);
            }
        }
    }

    /// §3.3.5: under `own` the requester credits; under `overheard` every robot but
    /// the responder, in robot order.
    fn credit(&mut self, requester: usize, responder: usize) {
        let creditors: Vec<usize> = match self.config.credit {
            Credit::Own => vec![requester],
            Credit::Overheard => (0..self.team.len()).filter(|&j| j != responder).collect(),
        };
        for j in creditors {
            self.credits[j][responder] += 1;
            self.tell_counter(j, responder);
        }
    }

    /// "Take the shortest offer from here, ties at random": the shortest of the offers
    /// with head `head`, one u32 drawn in 0..ties only when there is a tie.
    fn shortest(&mut self, offers: &[Offer], head: CueId) -> Option<Offer> {
        let here: Vec<Offer> = offers.iter().copied().filter(|o| o.head == head).collect();
        let best = here.iter().map(|o| o.len).min()?;
        let ties: Vec<Offer> = here.into_iter().filter(|o| o.len == best).collect();
        let pick = if ties.len() > 1 {
            self.hit("tie between offers drawn");
            self.rng.random_range(0..ties.len() as u32) as usize
        } else {
            0
        };
        Some(ties[pick])
    }

    /// "Otherwise each offered head that is not already a goal becomes a goal rooted at
    /// Q", remembering who offered its shortest route; then goal generation.
    fn adopt_offered_heads(&mut self, r: usize, goal: CueId, offers: &[Offer]) {
        let remember = self.config.exchange.known_offer == KnownOffer::Remember;
        let mut new_goals: Vec<Goal> = Vec::new();
        for o in offers {
            if new_goals.iter().any(|g| g.cue == o.head) {
                continue;
            }
            let known = goals::contains(&self.team[r].goals, o.head);
            let kept = self.team[r]
                .remembered
                .iter()
                .any(|k| k.cue == o.head && k.root == goal);
            if known && (!remember || kept) {
                continue;
            }
            let best = self
                .shortest(offers, o.head)
                .expect("this head was offered");
            let offered = Goal {
                cue: o.head,
                root: goal,
                offered_by: Some(best.from),
            };
            if known {
                self.hit("known offer remembered");
                self.team[r].remembered.push(offered);
            } else {
                new_goals.push(offered);
            }
        }
        let before = self.team[r].goals.len();
        let m = &mut self.team[r];
        m.tally.subgoals_added +=
            goals::add_and_generate(&mut m.goals, &new_goals, &m.memory) as u64;
        self.tell_goals(r, before, true);
    }

    /// CM(R, r, Q, head) to `from`, always answered with its shortest route from there
    /// ("my word is my bond") while it has one; `r` stores and follows it.
    pub fn cue_match(&mut self, r: usize, from: usize, head: CueId, goal: CueId) -> bool {
        self.team[r].sent.cm += 1;
        self.tell(Event::Cm {
            robot: r,
            to: from,
            goal: self.cue(goal),
            head: self.cue(head),
        });
        let Some(id) = self.team[from].memory.best_route(head, goal) else {
            self.hit("CM without a route to send");
            return false;
        };
        let saps = self.team[from].memory.routes[id].saps.clone();
        let len = saps.len() - 1;
        self.team[from].sent.sas += 1;
        self.tell(Event::Sas {
            robot: from,
            to: r,
            goal: self.cue(goal),
            head: self.cue(head),
            len,
        });
        if self.config.exchange.credit_for == CreditFor::Route {
            self.credit(r, from);
        }
        let m = &mut self.team[r];
        let id = m.memory.store(saps);
        m.memory.follow(id);
        m.tally.routes_received += 1;
        if self.config.exchange.regenerate == Regenerate::Learn {
            let before = m.goals.len();
            let added = goals::regenerate(&mut m.goals, goal, &m.memory);
            m.tally.subgoals_added += added as u64;
            if added > 0 {
                self.hit("regeneration added goals");
            }
            self.tell_goals(r, before, true);
        }
        true
    }
}
