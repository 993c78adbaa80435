//! A second, deliberately plain implementation of docs/MODEL.md's rules (§3.3): no
//! indexes, no caches, vectors scanned from the front, written from the document and
//! not from `src/model`. It takes the library's inputs (the testbed, the
//! `MissionConfig`, the seed) and gives what the library records (every action, every
//! event, the `MissionResult`), so `tests/plain_engine.rs` can hold the two engines
//! to the same missions, draw for draw.

pub mod exchange;
pub mod goals;
pub mod memory;
pub mod mission;
