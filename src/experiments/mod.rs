//! The experiments of chapter 4 and any sweep a user writes: specs, seeded trials run in
//! parallel into a results folder, shards merged, and the figures as tidy tables.

pub mod catalog;
pub mod changes;
pub mod directed;
pub mod faults;
pub mod folder;
pub mod inputs;
pub mod lock;
pub mod merge;
pub mod metrics;
pub mod normalise;
pub mod outcome;
pub mod params;
pub mod plan;
pub mod progress;
pub mod replay;
pub mod run_error;
pub mod run_options;
pub mod runner;
pub mod seeds;
pub mod series;
pub mod shard;
pub mod slurm;
pub mod spec;
pub mod spec_json;
pub mod tables;
pub mod trials;
pub mod units;
pub mod values;

pub use catalog::{built_in, BuiltIn, BUILT_IN, EXTENSIONS};
pub use metrics::Metric;
pub use params::{Param, ParamValue, Point, PointId};
pub use plan::{Baseline, Figure, FigureKind, Plan, DEFAULT_CONFIDENCE};
pub use seeds::{trial_seed, Seeding};
pub use spec::{Experiment, Overrides, SpecError, DEFAULT_SEED, DEFAULT_TRIALS, MAX_TRIALS};
