//! The engine (`src/model`) against a second, plain implementation of docs/MODEL.md
//! (`tests/plain/`): the same testbed, team, goals, policy, options and seed must give
//! the same mission, draw for draw. Compared: every action taken (so every draw of the
//! generator that chose one), every recorded event with its step (arrivals,
//! achievements, goals added and removed, routes learned, RGCs, rRGCs, counters,
//! refusals, CMs, SASs, abstentions, count broadcasts, where each robot ends), and the
//! whole `MissionResult` (mission time, each robot's finishing step, every tally,
//! routes stored, mismatches, message counts by kind and sender).

mod plain;

use std::collections::{BTreeMap, BTreeSet};

use cooplearn::model::memory::Mismatch;
use cooplearn::model::mission::{
    CreditFor, ExchangeOptions, FinishedAnswer, GoalOrder, GoalSequence, KnownOffer, Mission,
    MissionConfig, OwnRoute, Regenerate, RgcGoal, RgcWhen, StartCells,
};
use cooplearn::model::policy::{Credit, Policy, K};
use cooplearn::model::record::Recording;
use cooplearn::model::robot::Blocked;
use cooplearn::model::testbed::Testbed;

use plain::mission::Plain;

/// Every cue in a wall with one approach cell, as on kirke1998: [A,red], [A,green] and
/// [A,yellow] in the top wall, [A,blue] and [B,green] on the right, [B,red] on the
/// left, [B,yellow], [B,blue] and [C,red] (no goal of any mission) at the bottom.
const ALCOVES: &str = "\
name: alcoves
map:
###A###A###A#
#v.v.v.v.v..#
#...........A
B...........#
#...........B
#...........#
##B###B###C##
colours:
...r...g...y.
.............
............b
r............
............g
.............
..y...b...r..
";

/// Free-standing cues with two to four approach cells each, as on kirke1998-dotted, so
/// a route replayed from another approach mismatches and is relearned (§3.3.2).
const DOTTED: &str = "\
name: dotted
map:
###########
#>.......<#
#.........#
#..A...A..#
#.........#
#..B...A..#
#.........#
#.A...B...#
#.........#
#..B...BC.#
#^.......^#
###########
colours:
...........
...........
...........
...r...g...
...........
...r...y...
...........
..b...g....
...........
...y...br..
...........
...........
";

/// A small deterministic hash: which value case `i` gives option `o`.
fn pick(i: usize, o: usize, n: usize) -> usize {
    let mut z = (i as u64) << 8 | o as u64;
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) % n as u64) as usize
}

const KS: [K; 6] = [
    K::Infinite,
    K::Finite(2.0),
    K::Finite(1.0),
    K::Finite(0.5),
    K::Finite(0.0),
    K::Finite(-1.0),
];

/// Case `i`'s policy: every policy at every k of [`KS`], τ 1 or 0.5.
fn policy(i: usize) -> Policy {
    let k = KS[pick(i, 1, KS.len())];
    match pick(i, 0, 5) {
        0 => Policy::NoSharing,
        1 => Policy::Local { k },
        2 => Policy::GlobalC { k },
        3 => Policy::GlobalRg { k },
        _ => Policy::Probabilistic {
            k,
            tau: [1.0, 0.5][pick(i, 2, 2)],
        },
    }
}

/// Case `i`'s reading of every open rule: each option's value by [`pick`].
fn exchange(i: usize) -> ExchangeOptions {
    ExchangeOptions {
        rgc_goal: [RgcGoal::First, RgcGoal::Newest, RgcGoal::Unknown][pick(i, 3, 3)],
        rgc_when: [RgcWhen::Every, RgcWhen::NewCue][pick(i, 4, 2)],
        own_route: [OwnRoute::Any, OwnRoute::Asked][pick(i, 5, 2)],
        credit_for: [CreditFor::Answer, CreditFor::Route, CreditFor::Offer][pick(i, 6, 3)],
        finished_answer: [FinishedAnswer::Yes, FinishedAnswer::No][pick(i, 7, 2)],
        known_offer: [KnownOffer::Drop, KnownOffer::Remember][pick(i, 8, 2)],
        regenerate: [Regenerate::Add, Regenerate::Learn][pick(i, 9, 2)],
    }
}

/// Case `i` on a testbed with `starts` start cells and `goals` goal cues at most.
fn config(i: usize, starts: usize, goals: usize, max_steps: u64) -> MissionConfig {
    MissionConfig {
        robots: 1 + pick(i, 10, starts),
        goals: 1 + pick(i, 11, goals),
        policy: policy(i),
        credit: [Credit::Own, Credit::Overheard][pick(i, 12, 2)],
        goal_order: [GoalOrder::Same, GoalOrder::Shuffled][pick(i, 13, 2)],
        exchange: exchange(i),
        chunk_limit: [2, 8, 20, 50, 150][pick(i, 14, 5)],
        max_steps,
        mismatch: [Mismatch::Babble, Mismatch::Follow][pick(i, 15, 2)],
        blocked: [Blocked::Retry, Blocked::Cease][pick(i, 16, 2)],
        start_cells: [StartCells::First, StartCells::Spread][pick(i, 17, 2)],
        goal_list: [GoalSequence::Letters, GoalSequence::Colours][pick(i, 18, 2)],
        counter_prior: [0.0, 0.5, 1.0, 2.0][pick(i, 19, 4)],
        // The plain engine babbles as the thesis's robots do (§3.3.2).
        ..MissionConfig::default()
    }
}

/// Every option value a config uses, as `name=value`, for the coverage check.
fn values(c: &MissionConfig) -> Vec<String> {
    let e = c.exchange;
    let k = c.policy.k().map_or("none".to_string(), |k| k.to_string());
    vec![
        format!("policy={}", c.policy.name()),
        format!("k={k}"),
        format!("policy×k={}×{k}", c.policy.name()),
        format!("credit={}", c.credit.name()),
        format!("credit×k={}×{k}", c.credit.name()),
        format!(
            "credit×credit_for={}×{}",
            c.credit.name(),
            e.credit_for.name()
        ),
        format!("credit_for={}", e.credit_for.name()),
        format!("rgc_goal={}", e.rgc_goal.name()),
        format!("rgc_when={}", e.rgc_when.name()),
        format!("own_route={}", e.own_route.name()),
        format!("finished_answer={}", e.finished_answer.name()),
        format!("known_offer={}", e.known_offer.name()),
        format!("regenerate={}", e.regenerate.name()),
        format!("goal_order={}", c.goal_order.name()),
        format!("mismatch={}", c.mismatch.name()),
        format!("blocked={}", c.blocked.name()),
        format!("start_cells={}", c.start_cells.name()),
        format!("goal_list={}", c.goal_list.name()),
        format!("counter_prior={}", c.counter_prior),
        format!("chunk_limit={}", c.chunk_limit),
    ]
}

/// What one mission gave, for the totals a test prints.
#[derive(Default)]
struct Seen {
    missions: usize,
    /// Events by kind, summed over the missions.
    kinds: BTreeMap<&'static str, usize>,
    /// The plain engine's rules by how often they fired.
    rules: BTreeMap<&'static str, u64>,
    events: usize,
    actions: u64,
    mismatches: u64,
    censored: usize,
}

/// Runs `config` with `seed` on both engines; `Err` names the first difference.
fn compare(t: &Testbed, config: MissionConfig, seed: u64, seen: &mut Seen) -> Result<(), String> {
    let mission = Mission::recorded(t, config, seed, Recording::new(true)).unwrap();
    let (result, recording) = mission.run_recorded();
    let plain = Plain::new(t, config, seed).run();
    let engine = recording.events();
    let first = engine.iter().zip(&plain.events).position(|(a, b)| a != b);
    if let Some(i) =
        first.or((engine.len() != plain.events.len()).then(|| engine.len().min(plain.events.len())))
    {
        return Err(format!(
            "event {i} of {} (plain {}): engine {:?}, plain {:?}; before: {:?}",
            engine.len(),
            plain.events.len(),
            engine.get(i),
            plain.events.get(i),
            &engine[i.saturating_sub(3)..i]
        ));
    }
    let log = recording.actions().expect("actions recorded");
    if log.len() != plain.actions.len() as u64 {
        return Err(format!(
            "{} actions, plain {}",
            log.len(),
            plain.actions.len()
        ));
    }
    if let Some(i) = (0..log.len()).find(|&i| log.get(i) != plain.actions[i as usize]) {
        return Err(format!(
            "action {i}: engine {:?}, plain {:?}",
            log.get(i),
            plain.actions[i as usize]
        ));
    }
    if result != plain.result() {
        return Err(format!("results differ:\n{result:?}\n{:?}", plain.result()));
    }
    // The engine unrecorded (what trials and golden files run) is the same mission.
    if Mission::new(t, config, seed).unwrap().run() != result {
        return Err("the unrecorded engine differs from the recorded one".to_string());
    }
    seen.missions += 1;
    for (_, e) in engine {
        *seen.kinds.entry(e.kind().name()).or_default() += 1;
    }
    for (rule, n) in plain.all_hits() {
        *seen.rules.entry(rule).or_default() += n;
    }
    seen.events += engine.len();
    seen.actions += log.len();
    seen.mismatches += result.robots.iter().map(|r| r.mismatches).sum::<u64>();
    seen.censored += usize::from(result.censored);
    Ok(())
}

/// Cases `cases` on `testbed`; returns what they covered, failing on the first
/// mission the engines disagree on.
fn run_cases(
    t: &Testbed,
    cases: std::ops::Range<usize>,
    goals: usize,
    max_steps: u64,
) -> (Seen, BTreeSet<String>) {
    let mut seen = Seen::default();
    let mut covered = BTreeSet::new();
    for i in cases {
        // One case in eight stops early, so censored missions are compared too.
        let steps = if pick(i, 20, 8) == 0 { 400 } else { max_steps };
        let c = config(i, t.starts().len(), goals, steps);
        let seed = 1000 + i as u64;
        if let Err(e) = compare(t, c, seed, &mut seen) {
            panic!("{}: case {i}, seed {seed}, {c:?}:\n{e}", t.name());
        }
        covered.extend(values(&c));
    }
    println!(
        "{}: {} missions, {} events, {} actions, {} mismatches, {} censored",
        t.name(),
        seen.missions,
        seen.events,
        seen.actions,
        seen.mismatches,
        seen.censored
    );
    println!("{}: events by kind {:?}", t.name(), seen.kinds);
    println!("{}: rules fired {:?}", t.name(), seen.rules);
    (seen, covered)
}

/// The case numbers of each world: together every option value, crossed as
/// [`every_option_value_is_run`] checks.
const ALCOVE_CASES: std::ops::Range<usize> = 0..200;
const DOTTED_CASES: std::ops::Range<usize> = 200..400;
const KIRKE_CASES: std::ops::Range<usize> = 400..424;
const KIRKE_DOTTED_CASES: std::ops::Range<usize> = 424..436;

/// The rules of the plain engine a small world must exercise, beyond the events every
/// mission there tells: without them a wrong rule could pass unseen.
const RULES: [&str; 11] = [
    "babble facing a block, forward left out",
    "chunk limit reset",
    "circular chunk reset",
    "headless chunk reset",
    "known offer remembered",
    "own route to a root",
    "own route to another goal after the exchange",
    "probabilistic draw",
    "regeneration added goals",
    "remembered offer followed",
    "tie between offers drawn",
];

/// Every kind of event the engine records is told, and compared, somewhere; but those of
/// chapter 5's proposals beyond the thesis (§5.2: faults and the alarm, directed search,
/// task co-operation; §5.1: a world that changes), off in every plain mission, which the
/// plain engine does not model: their rules are held by the unit tests of
/// `model::mission::faults`, `model::exploration`, `model::mission::tasks` and
/// `model::mission::changes`.
fn assert_every_kind(seen: &Seen) {
    use cooplearn::model::record::EventKind;
    use strum::IntoEnumIterator;
    for kind in EventKind::iter().filter(|k| !k.is_beyond_thesis()) {
        assert!(
            seen.kinds.contains_key(kind.name()),
            "no {} event",
            kind.name()
        );
    }
}

fn assert_rules(seen: &Seen, rules: &[&str]) {
    for rule in rules {
        assert!(
            seen.rules.get(rule).is_some_and(|&n| n > 0),
            "rule '{rule}' never fired"
        );
    }
}

#[test]
fn alcoves_agree() {
    let t = Testbed::parse("alcoves.txt", ALCOVES).unwrap();
    let (seen, _) = run_cases(&t, ALCOVE_CASES, 8, 20_000);
    assert_every_kind(&seen);
    assert_rules(&seen, &RULES);
}

/// The relearning of §3.3.2 under both `mismatch` readings, on free-standing cues.
#[test]
fn dotted_agree() {
    let t = Testbed::parse("dotted.txt", DOTTED).unwrap();
    let (seen, _) = run_cases(&t, DOTTED_CASES, 8, 20_000);
    assert_every_kind(&seen);
    assert_rules(&seen, &RULES);
    assert_rules(&seen, &["replay mismatch", "guide mismatch"]);
    assert!(seen.mismatches > 0);
}

/// The thesis's testbed (§4.1), up to 15 robots and 56 goals.
#[test]
fn kirke1998_agrees() {
    let t = Testbed::kirke1998();
    let (seen, _) = run_cases(&t, KIRKE_CASES, 56, 200_000);
    assert!(seen.kinds.get("sas").is_some_and(|&n| n > 0));
}

#[test]
fn kirke1998_dotted_agrees() {
    let t = Testbed::built_in("kirke1998-dotted").unwrap();
    let (seen, _) = run_cases(&t, KIRKE_DOTTED_CASES, 8, 200_000);
    assert!(seen.mismatches > 0);
}

/// The cases above run every value of every option of `MissionConfig` and
/// `ExchangeOptions`, every policy at every k of [`KS`], both credit rules at every k,
/// on at least 200 seeds.
#[test]
fn every_option_value_is_run() {
    let mut covered = BTreeSet::new();
    let mut seeds = 0;
    for (cases, starts) in [
        (ALCOVE_CASES, 5),
        (DOTTED_CASES, 4),
        (KIRKE_CASES, 15),
        (KIRKE_DOTTED_CASES, 15),
    ] {
        for i in cases {
            covered.extend(values(&config(i, starts, 8, 1)));
            seeds += 1;
        }
    }
    assert!(seeds >= 200);
    let mut expected = Vec::new();
    let names = |v: &[&'static str]| v.to_vec();
    use strum::VariantNames;
    for (option, variants) in [
        ("credit", names(Credit::VARIANTS)),
        ("credit_for", names(CreditFor::VARIANTS)),
        ("rgc_goal", names(RgcGoal::VARIANTS)),
        ("rgc_when", names(RgcWhen::VARIANTS)),
        ("own_route", names(OwnRoute::VARIANTS)),
        ("finished_answer", names(FinishedAnswer::VARIANTS)),
        ("known_offer", names(KnownOffer::VARIANTS)),
        ("regenerate", names(Regenerate::VARIANTS)),
        ("goal_order", names(GoalOrder::VARIANTS)),
        ("mismatch", names(Mismatch::VARIANTS)),
        ("blocked", names(Blocked::VARIANTS)),
        ("start_cells", names(StartCells::VARIANTS)),
        ("goal_list", names(GoalSequence::VARIANTS)),
    ] {
        for v in variants {
            expected.push(format!("{option}={v}"));
        }
    }
    for k in KS {
        for p in ["local", "global-c", "global-rg", "probabilistic"] {
            expected.push(format!("policy×k={p}×{k}"));
        }
        for c in ["own", "overheard"] {
            expected.push(format!("credit×k={c}×{k}"));
        }
    }
    for c in Credit::VARIANTS {
        for f in CreditFor::VARIANTS {
            expected.push(format!("credit×credit_for={c}×{f}"));
        }
    }
    expected.push("policy×k=none×none".to_string());
    for x in ["0", "0.5", "1", "2"] {
        expected.push(format!("counter_prior={x}"));
    }
    for m in [2, 8, 20, 50, 150] {
        expected.push(format!("chunk_limit={m}"));
    }
    let missing: Vec<&String> = expected.iter().filter(|e| !covered.contains(*e)).collect();
    assert!(missing.is_empty(), "never run: {missing:?}");
}

/// Experiment 2's own configuration (§4.2.1: 15 robots, 56 goals) at k = ∞ and at
/// k = 2 under overheard credit, seed 1: the long mission whose tail docs/MODEL.md
/// explains ("Long missions under overheard credit"), whole.
#[test]
fn kirke1998_experiment_2_agrees() {
    let t = Testbed::kirke1998();
    let mut seen = Seen::default();
    for (k, credit) in [
        (K::Infinite, Credit::Own),
        (K::Finite(2.0), Credit::Overheard),
    ] {
        let c = MissionConfig {
            policy: Policy::Local { k },
            credit,
            ..MissionConfig::default()
        };
        if let Err(e) = compare(&t, c, 1, &mut seen) {
            panic!("kirke1998, seed 1, {c:?}:\n{e}");
        }
    }
    println!(
        "experiment 2: {} events, {} actions",
        seen.events, seen.actions
    );
    assert_eq!(seen.missions, 2);
}
