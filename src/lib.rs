//! `cooplearn`: the learning, route-sharing robot team of Kirke (1998), "Learning and
//! Co-operation in Mobile Multi-Robot Systems", rule for rule, and the experiments of its
//! chapter 4.
//!
//! The modules follow the thesis's model (§3.3) in the order data flows:
//! [`testbed`] (the world, §4.1) → [`robot`] (the body and its walk, §3.3.1) →
//! [`memory`] (SAPs and chunks, §3.3.2) → [`goals`] (the goal list with roots, §3.3.3) →
//! [`bus`] (messages, §3.3.4) → [`policy`] (co-operative learning, §3.1, §3.3.5) →
//! [`mission`] (one mission, §4.1).
//!
//! The experiments of chapter 4 build on it: [`experiment`] (sweeps as spec files) →
//! [`runner`] (seeded trials in parallel) → [`trials`] (one row per trial) → [`stats`]
//! (t intervals) → [`tables`] (the figures as tidy tables) → [`claims`] (the thesis's
//! claims as tests) → [`report`] (REPORT.md) and [`plot`] (the figures drawn), with
//! [`cli`] the command line.
//!
//! ```
//! use cooplearn::mission::{Mission, MissionConfig};
//! use cooplearn::testbed::Testbed;
//!
//! let testbed = Testbed::kirke1998();
//! let config = MissionConfig { goals: 8, ..MissionConfig::default() };
//! let result = Mission::new(&testbed, config, 1).unwrap().run();
//! assert!(!result.censored);
//! ```

pub mod bus;
pub mod claims;
pub mod cli;
pub mod experiment;
pub mod goals;
pub mod memory;
pub mod mission;
pub mod plot;
pub mod policy;
pub mod report;
pub mod robot;
pub mod runner;
pub mod stats;
pub mod tables;
pub mod testbed;
pub mod trials;
