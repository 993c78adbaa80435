//! `cooplearn`: the learning, route-sharing robot team of Kirke (1998), "Learning and
//! Co-operation in Mobile Multi-Robot Systems", rule for rule, and the experiments of its
//! chapter 4.
//!
//! The crate is built in layers, data flowing down them:
//! - [`model`]: the thesis's robot model (§3.3) on its testbed (§4.1), one mission at a
//!   time;
//! - [`experiments`]: sweeps as spec files, seeded trials run in parallel into a results
//!   folder (resumable, shardable, mergeable), tables of the figures;
//! - [`analysis`]: the thesis's claims against the results, and the report;
//! - [`pictures`]: the figures and the testbed drawn;
//! - [`search`]: the readings search: which combination of the model's options
//!   reproduces the thesis, chosen on calibration claims and judged on held-out ones;
//! - [`reproduce`]: the pipeline above them: a run finished with its figures, the whole
//!   `reproduce` from the thesis's design to `REPORT.md`, and the report rewritten;
//! - [`cli`]: the command line, one file per command, which nothing else imports;
//! - [`stats`]: t intervals, the dependency-free bottom, and [`files`]: writing files
//!   whole or not at all.
//!
//! ```
//! use cooplearn::model::mission::{Mission, MissionConfig};
//! use cooplearn::model::testbed::Testbed;
//!
//! let testbed = Testbed::kirke1998();
//! let config = MissionConfig { goals: 8, ..MissionConfig::default() };
//! let result = Mission::new(&testbed, config, 1).unwrap().run();
//! assert!(!result.censored);
//! ```

pub mod analysis;
pub mod cli;
pub mod experiments;
pub mod files;
pub mod model;
pub mod pictures;
pub mod reproduce;
pub mod search;
pub mod stats;
