//! The options of the exchange (§3.3.3 to §3.3.5): which goal an RGC asks about and when, what an own route spares, what earns a credit, who answers, and what offers and new routes do to the goal list; each default is the literal reading.
//!
//! The rules themselves live where the exchange happens (`Mission::arrive`,
//! `Mission::goal_to_ask`, `Mission::credit`, ...); this module names the choices, and
//! docs/MODEL.md quotes the thesis's words on each side.

model_option! {
    /// Which goal an RGC asks about (§3.3.4.1, §4.2.1).
    RgcGoal, "an RGC goal", not_an_rgc_goal {
        /// §3.3.4.1: "Q being the first goal in its goal list".
        First,
        /// The most recently added goal still in the list, so that a robot that has been
        /// offered heads asks about them (§4.2.1: "requesting for routes to these
        /// subgoals").
        Newest,
        /// The first goal in list order for which the robot knows neither a route of its
        /// own ending in it nor an offered head; with none such, no RGC.
        Unknown,
    }
}

model_option! {
    /// At which arrivals a robot may send an RGC (§3.3.4.1: "whenever it finds any
    /// discriminable salient point").
    RgcWhen, "an RGC timing", not_an_rgc_when {
        /// At every arrival at a cue.
        Every,
        /// Only on arriving at a cue other than the one it last arrived at.
        NewCue,
    }
}

model_option! {
    /// Which own route spares a robot the RGC (§3.3.4.1: "a robot will always check if it
    /// has the relevant chunks itself before it bothers broadcasting").
    OwnRoute, "an own-route rule", not_an_own_route {
        /// A route of its own from here to any of its goals (§3.3.3's goals in order):
        /// it follows that and does not ask.
        Any,
        /// Only a route from here to the goal it would ask about; otherwise it asks, and
        /// follows a route of its own to another goal only if the exchange gave it none.
        Asked,
    }
}

model_option! {
    /// What earns robot i a credit c[j][i] += 1 (§3.3.5, §3.1, §4.2.1, §5.2).
    CreditFor, "a credit basis", not_a_credit_for {
        /// An RGC of j's that i answers with at least one rRGC (§3.3.5: "whenever robot 1
        /// responds to an RGC positively").
        Answer,
        /// A route j actually receives from i: the SAS after j's CM (§3.1: "useful routes
        /// c_{2,1} it personally has received").
        Route,
        /// Each rRGC i sends j.
        Offer,
    }
}

model_option! {
    /// Whether robots that have achieved all their goals still answer RGCs (§3.3.1,
    /// §4.2.1).
    FinishedAnswer, "a finished-robot rule", not_a_finished_answer {
        /// They stand still but still hear and answer (the stationary team of the "I'm
        /// alright Jack" discussion, §4.2.1).
        Yes,
        /// They stay silent: neither answer nor refuse.
        No,
    }
}

model_option! {
    /// What becomes of an offered head that is already one of the requester's goals
    /// (§3.3.4.1).
    KnownOffer, "a known-offer rule", not_a_known_offer {
        /// It is dropped, and the offer with it: a cue is never a goal twice (§3.3.3).
        Drop,
        /// The goal stays as it is, and the offer is remembered with its offerer, so that
        /// reaching the head sends the CM (§3.3.4.1: "If it later finds itself at one of
        /// the q_i ... it will broadcast a CM on Q").
        Remember,
    }
}

model_option! {
    /// When goal generation runs (§3.3.3).
    Regenerate, "a regeneration rule", not_a_regenerate {
        /// Only when a goal is added: an auto-rooted goal, or one provided by another
        /// robot (§3.3.3: "goal generation only happens when an auto-rooted goal is
        /// added").
        Add,
        /// Also when the robot learns or receives a route that ends in one of its goals:
        /// generation runs again on that goal.
        Learn,
    }
}

model_option! {
    /// Whether and how robots hand each other goals (§5.2's RTC, "request for task
    /// co-operation"; the rule is `Mission::offer_task`, docs/MODEL.md "Task co-operation").
    Rtc, "an RTC rule", not_an_rtc {
        /// No RTC: the thesis's model, where every robot keeps its own goals.
        Off,
        /// A peer takes on a goal when the requester "has been helpful to it in the past":
        /// k·c[peer][requester] reaches the peer's mean, the co-operative-learning rule.
        Helpful,
        /// A peer takes on a goal only if its route count for the requester is "*twice*
        /// the average route count" (the emerging hierarchies of §5.2).
        Hierarchy,
    }
}

/// The options of the exchange a mission runs under. The default is the literal
/// reading of every rule.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ExchangeOptions {
    pub rgc_goal: RgcGoal,
    pub rgc_when: RgcWhen,
    pub own_route: OwnRoute,
    pub credit_for: CreditFor,
    pub finished_answer: FinishedAnswer,
    pub known_offer: KnownOffer,
    pub regenerate: Regenerate,
}

#[cfg(test)]
mod tests {
    use super::super::tests::{
        config, corridor, hop, pose, red, route_b_to_a, route_c_to_a, FACING_B,
    };
    use super::super::{Mission, MissionConfig};
    use super::*;
    use crate::model::bus::Message;
    use crate::model::goals::Goal;
    use crate::model::policy::{Policy, K};
    use crate::model::robot::Action;
    use crate::model::testbed::{Colour, Cue, CueId, Heading, Testbed};

    /// The corridor with a fourth cue: [A,red] faced westwards from (2,3), [A,green]
    /// eastwards from (6,3), [C,red] northwards from (4,1) and [D,red] southwards from
    /// (4,3). A two-goal mission's goals are [A,red] and [A,green].
    fn four_cues() -> Testbed {
        let text = "map:\n####C####\n#>..>..>#\n##.....##\n#A.....A#\n####D####\n\
                    colours:\n....r....\n.........\n.........\n.r.....g.\n....r....\n";
        Testbed::parse("four-cues.txt", text).unwrap()
    }

    fn cue(t: &Testbed, letter: char, colour: Colour) -> CueId {
        t.cue_id(Cue { letter, colour }).unwrap()
    }

    /// A `robots`-robot team with `goals` goals under `policy` and `exchange`, tracing its
    /// messages.
    fn scene(
        t: &Testbed,
        robots: usize,
        goals: usize,
        policy: Policy,
        exchange: ExchangeOptions,
    ) -> Mission<'_> {
        let c = MissionConfig {
            exchange,
            ..config(robots, goals, policy)
        };
        let mut m = Mission::new(t, c, 5).unwrap();
        m.trace_messages();
        m
    }

    const SHARE: Policy = Policy::Local { k: K::Infinite };

    fn rgcs(m: &Mission) -> Vec<CueId> {
        let rgc = |x: &Message| match *x {
            Message::Rgc { goal, .. } => Some(goal),
            _ => None,
        };
        m.bus().trace().iter().filter_map(rgc).collect()
    }

    /// `rgc_goal`: with goals ([A,red], [A,green], C) where C was offered for [A,red],
    /// robot 0 at D asks about [A,red] (`first`), C (`newest`, a subgoal) or [A,green]
    /// (`unknown`: [A,red] has an offered head, [A,green] nothing).
    #[test]
    fn rgc_goal_chooses_the_goal_asked_about() {
        let t = four_cues();
        let (ar, ag, c, d) = (
            cue(&t, 'A', Colour::Red),
            cue(&t, 'A', Colour::Green),
            red(&t, 'C'),
            red(&t, 'D'),
        );
        for (rgc_goal, asked) in [
            (RgcGoal::First, ar),
            (RgcGoal::Newest, c),
            (RgcGoal::Unknown, ag),
        ] {
            let options = ExchangeOptions {
                rgc_goal,
                ..ExchangeOptions::default()
            };
            let mut m = scene(&t, 2, 2, SHARE, options);
            let offered = Goal {
                cue: c,
                root: ar,
                offered_by: Some(1),
            };
            let r0 = &mut m.team[0];
            r0.goals.add_and_generate([offered], &r0.memory);
            m.arrive(0, d);
            assert_eq!(rgcs(&m), [asked], "{rgc_goal:?}");
            let subgoal = u64::from(asked == c);
            assert_eq!(m.team()[0].tally().rgc_subgoal, subgoal);
        }
        // `unknown` counts a route of the robot's own as known too, and asks nothing when
        // it knows something for every goal.
        let options = ExchangeOptions {
            rgc_goal: RgcGoal::Unknown,
            ..ExchangeOptions::default()
        };
        let mut m = scene(&t, 2, 2, SHARE, options);
        m.learn(0, hop(c, ar));
        m.arrive(0, d);
        assert_eq!(rgcs(&m), [ag]);
        m.learn(0, hop(c, ag));
        m.arrive(0, d);
        assert_eq!(rgcs(&m), [ag], "no second RGC");
    }

    /// `rgc_when`: turning away from D and back is a second arrival at D: a second RGC
    /// under `every`, none under `new-cue`; an arrival at C and then at D again asks at
    /// both under either rule.
    #[test]
    fn rgc_when_new_cue_skips_a_repeated_arrival() {
        use Action::*;
        let t = four_cues();
        for (rgc_when, sent) in [(RgcWhen::Every, 4), (RgcWhen::NewCue, 3)] {
            let options = ExchangeOptions {
                rgc_when,
                ..ExchangeOptions::default()
            };
            let mut m = scene(&t, 2, 2, SHARE, options);
            m.place(0, pose(&t, (4, 3, Heading::East)));
            m.act_as(0, Right); // faces D
            m.act_as(0, Left);
            m.act_as(0, Right); // faces D again
                                // To C and back to D: arrivals at a new cue each.
            m.place(0, pose(&t, (4, 1, Heading::East)));
            m.act_as(0, Left); // faces C
            m.place(0, pose(&t, (4, 3, Heading::East)));
            m.act_as(0, Right); // faces D
            assert_eq!(m.team()[0].tally().cues_found, 4);
            assert_eq!(rgcs(&m).len(), sent, "{rgc_when:?}");
        }
    }

    /// `own_route`: robot 0 at D has its own route to [A,green] but asks about [A,red],
    /// and robot 1 holds D→[A,red]. Under `any` it follows its own route and asks
    /// nothing; under `asked` it asks, and takes robot 1's route from here; with nobody to
    /// offer one, it asks and then follows its own route after all.
    #[test]
    fn own_route_asked_asks_unless_it_has_the_asked_route() {
        let t = four_cues();
        let (ar, ag, d) = (
            cue(&t, 'A', Colour::Red),
            cue(&t, 'A', Colour::Green),
            red(&t, 'D'),
        );
        let setup = |own_route, helper: bool| {
            let options = ExchangeOptions {
                own_route,
                ..ExchangeOptions::default()
            };
            let mut m = scene(&t, 2, 2, SHARE, options);
            let own = m.learn(0, hop(d, ag));
            if helper {
                m.learn(1, hop(d, ar));
            }
            m.arrive(0, d);
            (own, m)
        };
        let (own, any) = setup(OwnRoute::Any, true);
        assert!(any.bus().trace().is_empty());
        assert_eq!(any.team()[0].memory().replaying(), Some((own, 1)));
        let (own, asked) = setup(OwnRoute::Asked, true);
        assert_eq!(rgcs(&asked), [ar]);
        assert_eq!(asked.team()[0].tally().routes_received, 1);
        assert_ne!(asked.team()[0].memory().replaying(), Some((own, 1)));
        let (own, alone) = setup(OwnRoute::Asked, false);
        assert_eq!(rgcs(&alone), [ar]);
        assert_eq!(alone.team()[0].memory().replaying(), Some((own, 1)));
        // With its own route to the goal asked about it does not ask.
        let (_, mut m) = setup(OwnRoute::Asked, false);
        let to_ar = m.learn(0, hop(d, ar));
        m.arrive(0, d);
        assert_eq!(rgcs(&m).len(), 1, "no RGC this time");
        assert_eq!(m.team()[0].memory().replaying(), Some((to_ar, 1)));
    }

    /// `credit_for`: robot 1 offers heads B and C for A. At B robot 0 takes the route
    /// from B: one answer, two rRGCs, one route. At C, offered only B: one answer, one
    /// rRGC, no route until robot 0 reaches B and its CM brings the SAS.
    #[test]
    fn credit_for_counts_answers_offers_or_routes() {
        let t = corridor();
        let (b, c) = (red(&t, 'B'), red(&t, 'C'));
        for (credit_for, at_b, at_c, then_b) in [
            (CreditFor::Answer, 1, 1, 1),
            (CreditFor::Offer, 2, 1, 1),
            (CreditFor::Route, 1, 0, 1),
        ] {
            let options = ExchangeOptions {
                credit_for,
                ..ExchangeOptions::default()
            };
            let mut m = scene(&t, 2, 1, SHARE, options);
            m.learn(1, route_b_to_a(&t));
            m.learn(1, route_c_to_a(&t));
            m.arrive(0, b);
            assert_eq!(m.counters().get(0, 1), at_b, "{credit_for:?} at B");
            let mut m = scene(&t, 2, 1, SHARE, options);
            m.learn(1, route_b_to_a(&t));
            m.arrive(0, c);
            assert_eq!(m.counters().get(0, 1), at_c, "{credit_for:?} at C");
            m.place(0, pose(&t, FACING_B));
            m.arrive(0, b);
            assert_eq!(m.counters().get(0, 1), then_b, "{credit_for:?} then at B");
            assert_eq!(m.team()[0].tally().routes_received, 1);
            assert_eq!(m.team()[1].tally().rgc_answered, 1, "the team count c_i");
        }
    }

    /// `finished_answer`: robot 1 has achieved its goal and holds B→A. Under `yes` it
    /// answers robot 0; under `no` it is silent, and is not counted as refusing.
    #[test]
    fn finished_answer_no_silences_finished_robots() {
        let t = corridor();
        for (finished_answer, messages) in [(FinishedAnswer::Yes, 4), (FinishedAnswer::No, 1)] {
            let options = ExchangeOptions {
                finished_answer,
                ..ExchangeOptions::default()
            };
            let mut m = scene(&t, 2, 1, Policy::Local { k: K::Finite(1.0) }, options);
            m.learn(1, route_b_to_a(&t));
            m.team[1].goals.achieve(red(&t, 'A'));
            m.arrive(0, red(&t, 'B'));
            assert_eq!(m.bus().trace().len(), messages, "{finished_answer:?}");
            let t1 = *m.team()[1].tally();
            assert_eq!(t1.refusals_at_zero + t1.refusals_above_zero, 0);
        }
    }

    /// `known_offer`: robot 1 offers head [A,green] for [A,red], but [A,green] is already
    /// one of robot 0's goals. Robot 1 then stops answering robot 0's RGCs. On reaching
    /// [A,green], under `drop` robot 0 can only ask again, and is refused; under
    /// `remember` it sends the CM the remembered offer allows, which is always answered.
    #[test]
    fn known_offer_remember_sends_the_cm_on_reaching_the_head() {
        let t = four_cues();
        let (ar, ag, d) = (
            cue(&t, 'A', Colour::Red),
            cue(&t, 'A', Colour::Green),
            red(&t, 'D'),
        );
        for known_offer in [KnownOffer::Drop, KnownOffer::Remember] {
            let options = ExchangeOptions {
                known_offer,
                ..ExchangeOptions::default()
            };
            let mut m = scene(&t, 2, 2, Policy::Local { k: K::Finite(0.5) }, options);
            m.learn(1, hop(ag, ar));
            m.arrive(0, d);
            assert_eq!(m.team()[0].goals().pairs(), [(ar, ar), (ag, ag)]);
            let kept = usize::from(known_offer == KnownOffer::Remember);
            assert_eq!(m.team[0].remembered.len(), kept);
            m.counters.set(1, 0, 1); // robot 1 now ignores robot 0: 0.5 · 1 < 1
            let before = m.bus().trace().len();
            m.arrive(0, ag);
            let after: Vec<Message> = m.bus().trace()[before..].to_vec();
            match known_offer {
                KnownOffer::Drop => {
                    assert_eq!(after, [Message::Rgc { from: 0, goal: ar }]);
                    assert_eq!(m.team()[0].tally().routes_received, 0);
                }
                KnownOffer::Remember => {
                    assert_eq!(
                        after[0],
                        Message::Cm {
                            from: 0,
                            to: 1,
                            goal: ar,
                            head: ag
                        }
                    );
                    assert!(matches!(after[1], Message::Sas { .. }));
                    assert_eq!(m.team()[0].tally().routes_received, 1);
                    assert!(m.team[0].remembered.is_empty(), "used up");
                }
            }
        }
    }

    /// `regenerate`: robot 0 at B receives B→A by CM, and already has a route C→B of its
    /// own. Under `learn` generation runs again on A: B becomes a subgoal rooted at A, and
    /// C one rooted at B; under `add` the goal list stays (A).
    #[test]
    fn regenerate_learn_generates_on_a_received_route() {
        let t = corridor();
        let (a, b, c) = (red(&t, 'A'), red(&t, 'B'), red(&t, 'C'));
        for (regenerate, want) in [
            (Regenerate::Add, vec![(a, a)]),
            (Regenerate::Learn, vec![(a, a), (b, a), (c, b)]),
        ] {
            let options = ExchangeOptions {
                regenerate,
                ..ExchangeOptions::default()
            };
            let mut m = scene(&t, 2, 1, SHARE, options);
            m.learn(0, hop(c, b));
            m.learn(1, route_b_to_a(&t));
            m.place(0, pose(&t, FACING_B));
            m.arrive(0, b);
            assert_eq!(m.team()[0].tally().routes_received, 1);
            assert_eq!(m.team()[0].goals().pairs(), want, "{regenerate:?}");
            assert_eq!(m.team()[0].tally().subgoals_added, want.len() as u64 - 1);
        }
    }

    #[test]
    fn names_parse_back_and_errors_list_the_choices() {
        assert_eq!(RgcWhen::NewCue.name(), "new-cue");
        assert_eq!("new-cue".parse::<RgcWhen>(), Ok(RgcWhen::NewCue));
        assert_eq!(
            serde_json::to_string(&RgcWhen::NewCue).unwrap(),
            "\"new-cue\""
        );
        assert_eq!(
            "last".parse::<RgcGoal>().unwrap_err(),
            "'last' is not an RGC goal: expected 'first', 'newest' or 'unknown'"
        );
        assert_eq!(
            "x".parse::<KnownOffer>().unwrap_err(),
            "'x' is not a known-offer rule: expected 'drop' or 'remember'"
        );
        let d = ExchangeOptions::default();
        assert_eq!(
            [
                d.rgc_goal.name(),
                d.rgc_when.name(),
                d.own_route.name(),
                d.credit_for.name(),
                d.finished_answer.name(),
                d.known_offer.name(),
                d.regenerate.name()
            ],
            ["first", "every", "any", "answer", "yes", "drop", "add"]
        );
    }
}
