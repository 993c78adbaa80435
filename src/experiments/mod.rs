//! The experiments of chapter 4 and any sweep a user writes: specs, seeded trials run in
//! parallel, and the figures as tidy tables.

pub mod experiment;
pub mod inputs;
pub mod replay;
pub mod runner;
pub mod slurm;
pub mod tables;
pub mod trials;
