//! What the benchmarks share: the default testbed, and memories full of routes.
#![allow(dead_code)] // each benchmark binary uses its own subset

use std::sync::LazyLock;

use cooplearn::model::memory::{Chunk, Memory, Origin};
use cooplearn::model::mission::{mission_goals, DEFAULT_CHUNK_LIMIT};
use cooplearn::model::robot::Action;
use cooplearn::model::testbed::{Cell, CueId, Testbed};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The default testbed, parsed once: missions borrow it.
pub static KIRKE: LazyLock<Testbed> = LazyLock::new(Testbed::kirke1998);

/// `routes` random routes between the default testbed's cues, each of 1 to 149 moves,
/// as a robot that has learned and received many would hold.
pub fn random_routes(routes: usize, seed: u64) -> Vec<Chunk> {
    let cues = KIRKE.cues().len() as u32;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..routes)
        .map(|_| {
            let head = rng.random_range(0..cues);
            let tail = (head + rng.random_range(1..cues)) % cues;
            let len = rng.random_range(1..DEFAULT_CHUNK_LIMIT as u32) as usize;
            let mut steps: Vec<(Action, Cell)> = (0..len)
                .map(|_| (Action::ALL[rng.random_range(0..4u32) as usize], Cell::FREE))
                .collect();
            steps[len - 1].1 = Cell::cue(CueId(tail as u8));
            Chunk::route(CueId(head as u8), &steps, Origin::Experience)
        })
        .collect()
}

/// A memory holding [`random_routes`].
pub fn big_memory(routes: usize, seed: u64) -> Memory {
    let mut m = Memory::new(KIRKE.cues().len(), DEFAULT_CHUNK_LIMIT);
    for route in random_routes(routes, seed) {
        m.store(route);
    }
    m
}

pub const ROUTES: [usize; 2] = [200, 2_000];

pub fn goal_cues() -> Vec<CueId> {
    mission_goals(&KIRKE, 56).unwrap()
}
