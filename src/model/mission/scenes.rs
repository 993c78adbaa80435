//! Scripted scenes for the options of §3.3.2, §4.1, §4.2.3, the counter prior and the credit rule: each shows at mission level that its option changes what its rule says happens.

use super::tests::{config, corridor, pose, red, route_b_to_a, FACING_B};
use super::*;
use crate::model::memory::{Mismatch, Origin};
use crate::model::policy::{Credit, K};
use crate::model::robot::Blocked;
use crate::model::testbed::{Cell, Heading};

/// Route B→A as robot 0 remembers it wrongly: its first SAP expects a free cell where
/// the wall is, so replaying it mismatches at once; the rest is right.
fn misremembered_b_to_a(t: &Testbed) -> Chunk {
    let right = route_b_to_a(t);
    let mut steps: Vec<(Action, Cell)> = right.saps()[1..]
        .iter()
        .map(|s| (s.action.unwrap(), s.sense))
        .collect();
    steps[0].1 = Cell::FREE;
    Chunk::route(red(t, 'B'), &steps, Origin::Experience)
}

/// §3.3.2, `--mismatch`: robot 0, facing B with goal A, follows its route B→A, whose
/// first SAP mismatches. Under `follow` it recalls the rest of the route, walks to A
/// and achieves it in the route's six steps, storing the relearned route as a map
/// contribution; under `babble` the step after the mismatch is a babble (no action is
/// recalled) and in six steps it has not arrived.
#[test]
fn mismatch_option_decides_what_follows_a_mismatch() {
    let t = corridor();
    let run = |mismatch: Mismatch| {
        let c = MissionConfig {
            mismatch,
            ..config(1, 1, Policy::NoSharing)
        };
        let mut m = Mission::new(&t, c, 4).unwrap();
        let id = m.learn(0, misremembered_b_to_a(&t));
        m.place(0, pose(&t, FACING_B));
        m.team[0].memory.follow(id);
        m.step();
        assert_eq!(m.team()[0].memory().mismatches(), 1);
        let recalled = m.team()[0].memory().recalled_action();
        for _ in 0..5 {
            m.step();
        }
        (recalled, m)
    };
    let (recalled, follow) = run(Mismatch::Follow);
    assert_eq!(recalled, Some(Action::Right));
    assert!(follow.is_complete(), "A reached by the rest of the route");
    let tally = follow.team()[0].tally();
    assert_eq!((tally.goals_achieved, tally.map_contribution), (1, 1));
    let mem = follow.team()[0].memory();
    let relearned = mem.best_route(red(&t, 'B'), red(&t, 'A')).unwrap();
    assert_eq!(mem.chunk(relearned).saps(), route_b_to_a(&t).saps());
    assert_eq!(mem.chunk(relearned).origin(), Origin::Relearned);

    let (recalled, babble) = run(Mismatch::Babble);
    assert_eq!(recalled, None);
    assert!(!babble.is_complete());
}

/// §3.3.2, `--blocked`: a robot put facing the west wall, stepped once, over 40 seeds.
/// Under `retry` it often draws forward and bumps (its pose unchanged); under `cease`
/// its pose changes every time.
#[test]
fn blocked_option_decides_whether_a_robot_bumps() {
    let t = corridor();
    let bumps = |blocked: Blocked| {
        (0..40)
            .filter(|&seed| {
                let c = MissionConfig {
                    blocked,
                    ..config(1, 1, Policy::NoSharing)
                };
                let mut m = Mission::new(&t, c, seed).unwrap();
                let at_wall = pose(&t, (1, 1, Heading::West));
                m.place(0, at_wall);
                m.step();
                m.team()[0].pose() == at_wall
            })
            .count()
    };
    assert!(bumps(Blocked::Retry) > 10, "{}", bumps(Blocked::Retry));
    assert_eq!(bumps(Blocked::Cease), 0);
}

/// §4.2.4, `--start-cells`: a team of 3 on the thesis's line of 15 stands on its first
/// three cells, or on cells 2, 7 and 12, the middles of three equal parts; a full team
/// is the whole line either way.
#[test]
fn start_cells_option_places_a_small_team() {
    let t = Testbed::kirke1998();
    let cells = |start_cells: StartCells, robots: usize| {
        let c = MissionConfig {
            robots,
            start_cells,
            goals: 8,
            ..MissionConfig::default()
        };
        let m = Mission::new(&t, c, 1).unwrap();
        m.team().iter().map(|r| r.pose()).collect::<Vec<_>>()
    };
    let line: Vec<Pose> = t.starts().iter().map(|&s| Pose::at_start(&t, s)).collect();
    assert_eq!(cells(StartCells::First, 3), line[..3]);
    assert_eq!(cells(StartCells::Spread, 3), [line[2], line[7], line[12]]);
    assert_eq!(cells(StartCells::Spread, 1), [line[7]]);
    assert_eq!(cells(StartCells::Spread, 15), line);
    assert_eq!(cells(StartCells::First, 15), line);
}

/// §4.2.3, `--goal-list`: the same 8 goals, listed letter by letter or colour by colour.
#[test]
fn goal_list_option_orders_the_goals() {
    let t = Testbed::kirke1998();
    let listed = |goal_list: GoalSequence| {
        let c = MissionConfig {
            goals: 8,
            goal_list,
            ..MissionConfig::default()
        };
        let m = Mission::new(&t, c, 1).unwrap();
        let names: Vec<String> = m.team()[3]
            .goals()
            .iter()
            .map(|g| t.cue(g.cue).to_string())
            .collect();
        names.join(" ")
    };
    assert_eq!(
        listed(GoalSequence::Letters),
        "[A,red] [A,green] [A,yellow] [A,blue] [B,red] [B,green] [B,yellow] [B,blue]"
    );
    assert_eq!(
        listed(GoalSequence::Colours),
        "[A,red] [B,red] [A,green] [B,green] [A,yellow] [B,yellow] [A,blue] [B,blue]"
    );
    assert_eq!(GoalSequence::Colours.name(), "colours");
    assert_eq!(
        "alpha".parse::<GoalSequence>().unwrap_err(),
        "'alpha' is not a goal list: expected 'letters' or 'colours'"
    );
}

/// Beyond the thesis, `--counter-prior`: a fresh team at k = 0.5. With the thesis's
/// counters at 0 robot 1 answers robot 0's RGC (0 < 0 is false: the "for free"
/// period); with every counter at 1 it refuses (0.5 < 1), and the refusal counts as one
/// at zero credits.
#[test]
fn counter_prior_decides_a_fresh_teams_answer() {
    let t = corridor();
    let exchange = |counter_prior: f64| {
        let c = MissionConfig {
            counter_prior,
            ..config(2, 1, Policy::Local { k: K::Finite(0.5) })
        };
        let mut m = Mission::new(&t, c, 5).unwrap();
        m.trace_messages();
        m.learn(1, route_b_to_a(&t));
        m.place(0, pose(&t, FACING_B));
        m.arrive(0, red(&t, 'B'));
        m
    };
    let fresh = exchange(0.0);
    assert!(fresh
        .bus()
        .trace()
        .iter()
        .any(|msg| matches!(msg, Message::Sas { .. })));
    assert_eq!(fresh.team()[0].tally().routes_received, 1);
    let primed = exchange(1.0);
    assert_eq!(primed.bus().trace().len(), 1, "the RGC alone");
    assert_eq!(primed.team()[0].tally().routes_received, 0);
    assert_eq!(primed.team()[1].tally().refusals_at_zero, 1);
    let e = Mission::new(
        &t,
        MissionConfig {
            counter_prior: -1.0,
            ..config(2, 1, Policy::NoSharing)
        },
        1,
    )
    .unwrap_err();
    assert_eq!(
        (e.to_string().as_str(), e.spec_key()),
        (
            "counter prior must be a number of at least 0, not -1",
            "counter_prior"
        )
    );
}

/// §4.1's cues "dotted around the space" (testbed `kirke1998-dotted`): a cue faced from
/// another approach cell than the one a route was learned from replays that route from
/// another pose, so missions there meet mismatches and relearn routes (§3.3.2), under
/// both rules of what follows. On kirke1998, where every cue has one approach
/// cell, the same mission never mismatches.
#[test]
fn dotted_cues_make_missions_relearn() {
    let dotted = crate::model::testbed::lookup("kirke1998-dotted").unwrap();
    let kirke = Testbed::kirke1998();
    for mismatch in [Mismatch::Babble, Mismatch::Follow] {
        let c = MissionConfig {
            robots: 3,
            goals: 8,
            mismatch,
            ..MissionConfig::default()
        };
        let mut m = Mission::new(&dotted, c, 1).unwrap();
        while !m.is_over() {
            m.step();
        }
        assert!(m.is_complete());
        let mismatches: u64 = m.team().iter().map(|r| r.memory().mismatches()).sum();
        let relearned = m
            .team()
            .iter()
            .flat_map(|r| r.memory().routes())
            .filter(|(_, c)| c.origin() == Origin::Relearned)
            .count();
        assert!(
            mismatches > 0 && relearned > 0,
            "{mismatch:?}: {mismatches}, {relearned}"
        );
        let plain = Mission::new(&kirke, c, 1).unwrap().run();
        assert!(plain.robots.iter().all(|r| r.mismatches == 0));
    }
}

/// docs/MODEL.md, "Long missions under overheard credit": under `credit: overheard`
/// every robot's counter of robot i holds a_i, the RGCs i has answered, so §3.3.5's
/// local rule becomes one rule of the team. Three robots at k = 2; robots 1 and 2 hold
/// B→A, robot 0 faces B and wants A. With the counters as overheard credit leaves them
/// after robot 0 answered one RGC and the others six each (c[j][i] = a_i, a = 1, 6, 6),
/// each holder weighs 2 · 1 against the mean of its counters, (1 + 6)/2, and refuses:
/// no rRGC, no route, two refusals. Under own credit, where robot 0 had answered robot
/// 1 once and robot 2 credited only robot 1, robot 2 refuses (2 · 0 against 3) but
/// robot 1 weighs 2 · 1 against (1 + 0)/2 and answers: no single count shuts robot 0
/// out of the team.
#[test]
fn overheard_credit_locks_a_robot_out_of_the_whole_team() {
    let t = corridor();
    let ask = |credit: Credit, counts: &dyn Fn(usize, usize) -> u32| {
        let c = MissionConfig {
            credit,
            ..config(3, 1, Policy::Local { k: K::Finite(2.0) })
        };
        let mut m = Mission::new(&t, c, 5).unwrap();
        m.trace_messages();
        for j in 0..3 {
            for i in (0..3).filter(|&i| i != j) {
                m.counters.set(j, i, counts(j, i));
            }
        }
        for holder in 1..3 {
            m.learn(holder, route_b_to_a(&t));
        }
        m.place(0, pose(&t, FACING_B));
        m.arrive(0, red(&t, 'B'));
        m
    };
    let answered = [1, 6, 6];
    let heard = ask(Credit::Overheard, &|_, i| answered[i]);
    assert_eq!(heard.bus().trace().len(), 1, "the RGC alone");
    assert_eq!(heard.team()[0].tally().routes_received, 0);
    let refusals: u64 = (1..3)
        .map(|j| heard.team()[j].tally().refusals_above_zero)
        .sum();
    assert_eq!(refusals, 2);
    let own = ask(Credit::Own, &|j, i| match (j, i) {
        (1, 0) => 1,
        (2, 1) => 6,
        _ => 0,
    });
    assert_eq!(own.team()[0].tally().routes_received, 1);
    assert_eq!(
        own.team()[2].tally().refusals_at_zero,
        1,
        "it never credited robot 0"
    );
}

/// §5.2, `--search directed`: robot 0, at (5, 3) facing east with goal A four cells
/// behind it along a free row, turns right twice, walks three cells and achieves A in
/// five steps, drawing nothing from the mission's generator. With a sense radius of 1 it
/// does not see A: while it sees no goal it babbles, one draw a step, exactly as a
/// random robot does from the same seed.
#[test]
fn directed_search_walks_to_a_goal_in_view() {
    use crate::model::exploration::{toward_goal, Exploration};
    use rand::Rng;
    let t = corridor();
    let mission = |exploration: Exploration, sense_radius: u32| {
        let c = MissionConfig {
            exploration,
            sense_radius,
            ..config(1, 1, Policy::NoSharing)
        };
        let mut m = Mission::new(&t, c, 11).unwrap();
        m.place(0, pose(&t, (5, 3, Heading::East)));
        m
    };
    let untouched = || MissionRng::seed_from_u64(11).next_u32();
    let mut directed = mission(Exploration::Directed, 10);
    for _ in 0..5 {
        directed.step();
    }
    assert!(directed.is_complete(), "A reached");
    assert_eq!(directed.team()[0].pose(), pose(&t, (2, 3, Heading::West)));
    assert_eq!(directed.team()[0].tally().goals_achieved, 1);
    assert_eq!(
        directed.team()[0].tally().cues_found,
        1,
        "an arrival as any other"
    );
    assert_eq!(directed.rng.next_u32(), untouched(), "no draw was made");

    let (mut short, mut random) = (
        mission(Exploration::Directed, 1),
        mission(Exploration::Random, 1),
    );
    let mut babbled = 0;
    for _ in 0..20 {
        let m = &short.team()[0];
        if short.is_over() || toward_goal(m.pose(), &t, 1, |c| m.goals().contains(c)).is_some() {
            break;
        }
        short.step();
        random.step();
        babbled += 1;
        assert_eq!(short.team()[0].pose(), random.team()[0].pose());
        assert_eq!(short.rng.clone().next_u32(), random.rng.clone().next_u32());
    }
    assert!(babbled >= 1);
    assert_ne!(short.rng.next_u32(), untouched(), "it babbled");
}
