//! Benchmarks of the simulator (docs/PERFORMANCE.md): whole missions, the hot inner
//! step, the walk, goal generation and route lookup (the RGC exchange is in
//! `benches/exchange.rs`).
//!
//! Run them with `cargo bench --bench mission`; one group with
//! `cargo bench --bench mission -- mission`. Throughputs are in robot-steps (items) per
//! second, the unit of `../shared/bench/walk-limit`.

use std::hint::black_box;

use cooplearn::model::goals::{Goal, GoalList};
use cooplearn::model::memory::Memory;
use cooplearn::model::mission::{
    CreditFor, ExchangeOptions, FinishedAnswer, KnownOffer, Mission, MissionConfig, OwnRoute,
    Regenerate, RgcGoal, RgcWhen, DEFAULT_CHUNK_LIMIT,
};
use cooplearn::model::policy::{Policy, K};
use cooplearn::model::robot::{Action, Pose};
use cooplearn::model::testbed::CueId;
use divan::counter::ItemsCount;
use divan::Bencher;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

mod common;
use common::{big_memory, goal_cues, KIRKE, ROUTES};

fn main() {
    divan::main();
}

/// The three settings of the throughput target, and k = 0.5 under a reading with every
/// option of the exchange off its default (the options must cost no more per
/// robot-step than the literal reading does).
const SETTINGS: [&str; 4] = ["k=inf", "k=0.5", "no-sharing", "k=0.5,options"];

fn policy(setting: &str) -> Policy {
    match setting {
        "k=inf" => Policy::Local { k: K::Infinite },
        "k=0.5" | "k=0.5,options" => Policy::Local { k: K::Finite(0.5) },
        "no-sharing" => Policy::NoSharing,
        _ => unreachable!("unknown setting {setting}"),
    }
}

/// Every option of the exchange at a value other than its default.
const OFF_DEFAULT: ExchangeOptions = ExchangeOptions {
    rgc_goal: RgcGoal::Newest,
    rgc_when: RgcWhen::NewCue,
    own_route: OwnRoute::Asked,
    credit_for: CreditFor::Route,
    finished_answer: FinishedAnswer::No,
    known_offer: KnownOffer::Remember,
    regenerate: Regenerate::Learn,
};

/// The thesis's Experiment 2 mission (15 robots, 56 goals, M = 150) under `setting`.
fn config(setting: &str) -> MissionConfig {
    let exchange = match setting {
        "k=0.5,options" => OFF_DEFAULT,
        _ => ExchangeOptions::default(),
    };
    MissionConfig {
        policy: policy(setting),
        exchange,
        ..MissionConfig::default()
    }
}

/// Seeds of the whole-mission benchmark: several, so one lucky seed does not decide.
const SEEDS: [u64; 3] = [1, 2, 3];

/// Whole missions, start to finish, one per seed of [`SEEDS`] per iteration. The
/// counter is the robot-steps they take (known in advance: missions are deterministic).
#[divan::bench(args = SETTINGS, sample_count = 10, sample_size = 1)]
fn mission(bencher: Bencher, setting: &str) {
    let t = &*KIRKE;
    let c = config(setting);
    let steps: u64 = SEEDS
        .iter()
        .map(|&s| Mission::new(t, c, s).unwrap().run().robot_steps)
        .sum();
    bencher.counter(ItemsCount::new(steps)).bench(|| {
        for &s in &SEEDS {
            black_box(Mission::new(t, c, s).unwrap().run());
        }
    });
}

/// Steps timed per iteration of [`step`].
const STEPS: usize = 1_000;

/// The hot inner step: `Mission::step` on a mission in progress (a snapshot taken after
/// 5,000 steps, when every robot still has goals and has learned routes), 1,000 steps
/// per iteration: each robot recalls or babbles, acts, senses, records, and handles any
/// arrival and exchange.
#[divan::bench(args = SETTINGS, sample_count = 50)]
fn step(bencher: Bencher, setting: &str) {
    let t = &*KIRKE;
    let mut snapshot = Mission::new(t, config(setting), 1).unwrap();
    for _ in 0..5_000 {
        snapshot.step();
    }
    let robot_steps = |m: &Mission| m.team().iter().map(|r| r.tally().steps).sum::<u64>();
    let mut probe = snapshot.clone();
    for _ in 0..STEPS {
        probe.step();
    }
    let steps = robot_steps(&probe) - robot_steps(&snapshot);
    bencher
        .counter(ItemsCount::new(steps))
        .with_inputs(|| snapshot.clone())
        .bench_local_refs(|m| {
            for _ in 0..STEPS {
                m.step();
            }
        });
}

/// The walk alone through the public API, the analogue of walk-limit: 15 robots from
/// the start cells, each step babble, `Pose::after`, `Pose::sense`, `Memory::record`
/// (no goals, no messages, routes stored as met). 4,000 steps per iteration.
#[divan::bench(sample_count = 50)]
fn walk(bencher: Bencher) {
    let t = &*KIRKE;
    const ROBOTS: usize = 15;
    const WALK: usize = 4_000;
    let fresh = || {
        let poses: Vec<Pose> = t.starts()[..ROBOTS]
            .iter()
            .map(|&s| Pose::at_start(t, s))
            .collect();
        let memories = vec![Memory::new(t.cues().len(), DEFAULT_CHUNK_LIMIT); ROBOTS];
        (ChaCha8Rng::seed_from_u64(1), poses, memories)
    };
    bencher
        .counter(ItemsCount::new((ROBOTS * WALK) as u64))
        .with_inputs(fresh)
        .bench_local_refs(|(rng, poses, memories)| {
            for _ in 0..WALK {
                for (pose, memory) in poses.iter_mut().zip(memories.iter_mut()) {
                    let action = match memory.recalled_action() {
                        Some(a) => a,
                        None => Action::babble(rng),
                    };
                    *pose = pose.after(t, action);
                    black_box(memory.record(action, pose.sense(t)));
                }
            }
        });
}

/// §3.3.3 goal generation: the 56 mission goals given to a robot whose memory holds
/// `routes` routes, all subgoals in one go.
#[divan::bench(args = ROUTES)]
fn add_and_generate(bencher: Bencher, routes: usize) {
    let memory = big_memory(routes, 7);
    let goals = goal_cues();
    let cues = KIRKE.cues().len();
    bencher.bench_local(|| {
        let mut list = GoalList::new(cues);
        black_box(list.add_and_generate(goals.iter().map(|&g| Goal::auto_rooted(g)), &memory));
        list
    });
}

/// §3.3.3 at a cue: the route from here to the earliest goal that has one, for every
/// cue in turn (60 lookups per iteration), with the full goal list of 56.
#[divan::bench(args = ROUTES)]
fn route_to_first_goal(bencher: Bencher, routes: usize) {
    let memory = big_memory(routes, 7);
    let goals = goal_cues();
    let mut list = GoalList::new(KIRKE.cues().len());
    list.add_and_generate(
        goals.iter().map(|&g| Goal::auto_rooted(g)),
        &Memory::new(KIRKE.cues().len(), 2),
    );
    let cues: Vec<CueId> = (0..KIRKE.cues().len() as u8).map(CueId).collect();
    bencher
        .counter(ItemsCount::new(cues.len()))
        .bench_local(|| {
            for &here in &cues {
                black_box(memory.route_to_first_goal(here, |c| list.rank(c)));
            }
        });
}

/// §3.3.4.1: the rRGCs a memory offers for an RGC, for every cue in turn as the goal
/// (60 per iteration).
#[divan::bench(args = ROUTES)]
fn offers(bencher: Bencher, routes: usize) {
    let memory = big_memory(routes, 7);
    let cues: Vec<CueId> = (0..KIRKE.cues().len() as u8).map(CueId).collect();
    let mut out = Vec::new();
    bencher
        .counter(ItemsCount::new(cues.len()))
        .bench_local(|| {
            for &goal in &cues {
                memory.offers(goal, &mut out);
                black_box(&out);
            }
        });
}
