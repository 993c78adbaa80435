//! The experiments of chapter 4 and any sweep a user writes: specs, seeded trials run in
//! parallel into a results folder, shards merged, and the figures as tidy tables.

pub mod experiment;
pub mod folder;
pub mod inputs;
pub mod merge;
pub mod replay;
pub mod runner;
pub mod slurm;
pub mod tables;
pub mod trials;
