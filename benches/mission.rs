//! Benchmarks of the simulator (docs/PERFORMANCE.md): whole missions, the hot inner
//! step, goal generation, route lookup and the RGC exchange.
//!
//! Run them with `cargo bench --bench mission`; one group with
//! `cargo bench --bench mission -- mission`. Throughputs are in robot-steps (items) per
//! second, the unit of `../shared/bench/walk-limit`.

use std::hint::black_box;
use std::sync::LazyLock;

use cooplearn::bus::{Bus, Message};
use cooplearn::goals::{Goal, GoalList};
use cooplearn::memory::{Chunk, Memory, Origin};
use cooplearn::mission::{mission_goals, Mission, MissionConfig, DEFAULT_CHUNK_LIMIT};
use cooplearn::policy::{ignores, PeerCounters, Policy, K};
use cooplearn::robot::{Action, Pose};
use cooplearn::testbed::{Cell, CueId, Testbed};
use divan::counter::ItemsCount;
use divan::Bencher;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() {
    divan::main();
}

/// The default testbed, parsed once: missions borrow it.
static KIRKE: LazyLock<Testbed> = LazyLock::new(Testbed::kirke1998);

/// The three settings of the throughput target.
const SETTINGS: [&str; 3] = ["k=inf", "k=0.5", "no-sharing"];

fn policy(setting: &str) -> Policy {
    match setting {
        "k=inf" => Policy::Local { k: K::Infinite },
        "k=0.5" => Policy::Local { k: K::Finite(0.5) },
        "no-sharing" => Policy::NoSharing,
        _ => unreachable!("unknown setting {setting}"),
    }
}

/// The thesis's Experiment 2 mission (15 robots, 56 goals, M = 150) under `setting`.
fn config(setting: &str) -> MissionConfig {
    MissionConfig {
        policy: policy(setting),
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

/// A memory of `routes` random routes between the default testbed's cues, each of 1 to
/// 149 moves, as a robot that has learned and received many would hold.
fn big_memory(routes: usize, seed: u64) -> Memory {
    let cues = KIRKE.cues().len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut m = Memory::new(cues, DEFAULT_CHUNK_LIMIT);
    for _ in 0..routes {
        let head = rng.random_range(0..cues as u32);
        let tail = (head + rng.random_range(1..cues as u32)) % cues as u32;
        let len = rng.random_range(1..DEFAULT_CHUNK_LIMIT as u32) as usize;
        let mut steps: Vec<(Action, Cell)> = (0..len)
            .map(|_| (Action::ALL[rng.random_range(0..4u32) as usize], Cell::FREE))
            .collect();
        steps[len - 1].1 = Cell::cue(CueId(tail as u8));
        m.store(Chunk::route(CueId(head as u8), &steps, Origin::Experience));
    }
    m
}

const ROUTES: [usize; 2] = [200, 2_000];

fn goal_cues() -> Vec<CueId> {
    mission_goals(&KIRKE, 56).unwrap()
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

/// One RGC of robot 0 answered by the 14 others of a 15-robot team, each holding
/// `routes` routes, built from the public parts `Mission::request` uses: the
/// co-operation rule, `Memory::offers`, the credit, the rRGCs on the bus, and goal
/// generation on the offered heads (here never the requester's own cue, so no CM). It
/// mirrors `Mission::request`, which is private (docs/PERFORMANCE.md proposes a hook).
#[divan::bench(args = ROUTES)]
fn exchange(bencher: Bencher, routes: usize) {
    const TEAM: usize = 15;
    let cues = KIRKE.cues().len();
    let memories: Vec<Memory> = (0..TEAM)
        .map(|i| big_memory(routes, 100 + i as u64))
        .collect();
    let goals = goal_cues();
    let mut list = GoalList::new(cues);
    list.add_and_generate(goals.iter().map(|&g| Goal::auto_rooted(g)), &memories[0]);
    let goal = list.first().unwrap().cue;
    // k = 0.5 with every counter at 0: the rule is evaluated and everyone answers.
    let k = K::Finite(0.5);
    let counters = PeerCounters::new(TEAM);
    bencher
        .with_inputs(|| (list.clone(), counters.clone(), Bus::new(TEAM)))
        .bench_local_values(|(mut list, mut counters, mut bus)| {
            let r = 0;
            bus.send(Message::Rgc { from: r, goal });
            let mut offers: Vec<(usize, CueId, usize)> = Vec::new();
            let mut heads = Vec::new();
            for (other, memory) in memories.iter().enumerate() {
                if other == r || ignores(k, &counters, other, r) {
                    continue;
                }
                memory.offers(goal, &mut heads);
                if heads.is_empty() {
                    continue;
                }
                counters.credit(r, other);
                for &(head, len) in &heads {
                    bus.send(Message::RRgc {
                        from: other,
                        to: r,
                        goal,
                        head,
                        len,
                    });
                    offers.push((other, head, len));
                }
            }
            let mut new_goals: Vec<Goal> = Vec::new();
            for &(_, head, _) in &offers {
                if list.contains(head) || new_goals.iter().any(|g| g.cue == head) {
                    continue;
                }
                let best = offers
                    .iter()
                    .filter(|o| o.1 == head)
                    .min_by_key(|o| o.2)
                    .unwrap();
                new_goals.push(Goal {
                    cue: head,
                    root: goal,
                    offered_by: Some(best.0),
                });
            }
            list.add_and_generate(new_goals, &memories[r]);
            (list, counters, bus)
        });
}
