//! The message exchange on a 15-robot team (docs/PERFORMANCE.md), in a benchmark binary
//! of its own: a second caller of the mission's inner `take` changes how the compiler
//! lays out the step loop, so timing it beside the whole missions would slow those.
//!
//! Run it with `cargo bench --bench exchange`.

use cooplearn::model::mission::{Mission, MissionConfig};
use cooplearn::model::policy::{Policy, K};
use cooplearn::model::robot::{Action, Pose};
use cooplearn::model::testbed::CueId;
use divan::Bencher;

mod common;
use common::{goal_cues, random_routes, KIRKE, ROUTES};

fn main() {
    divan::main();
}

/// The message exchange on a 15-robot team (§3.3.4.1): robot 0 turns to face a cue,
/// has no route of its own, and broadcasts an RGC for its first goal, which each of the
/// 14 others, holding `routes` routes, decides on under k = 0.5 (counters all 0, so all
/// answer), answering with an rRGC per head; robot 0 credits them and takes the offered
/// heads as subgoals, with goal generation on them, or takes a route from here by CM.
/// This is a step's own path, through the scripting API (`learn`, `place`, `act_as`).
#[divan::bench(args = ROUTES)]
fn exchange(bencher: Bencher, routes: usize) {
    let config = MissionConfig {
        policy: Policy::Local { k: K::Finite(0.5) },
        ..MissionConfig::default()
    };
    let mut m = Mission::new(&KIRKE, config, 1).unwrap();
    for r in 1..15 {
        for route in random_routes(routes, 100 + r as u64) {
            m.learn(r, route);
        }
    }
    // One turn short of facing a cue that is not a mission goal.
    let goals = goal_cues();
    let cue = (0..KIRKE.cues().len() as u8)
        .map(CueId)
        .find(|c| !goals.contains(c))
        .unwrap();
    let (cell, facing) = KIRKE.approaches(cue)[0];
    m.place(
        0,
        Pose {
            cell,
            heading: facing.left(),
        },
    );
    bencher
        .with_inputs(|| m.clone())
        .bench_local_values(|mut m| {
            m.act_as(0, Action::Right);
            m
        });
}
