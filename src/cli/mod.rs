//! The command line: the commands and their flags ([`args`]), and the dispatch of a parsed command line to the code that runs it.
//!
//! Each command lives in a file of its own and imports only the files below it; this
//! file only routes. Nothing in the library imports the command line.

use std::io::Write;

use crate::reproduce::{self, Merging};
use crate::search;
use crate::stats::TTest;

mod args;
mod built_in;
mod error;
mod mission;
mod options;
mod print;
mod replay;
mod run_args;
mod slurm;
mod sweep;
mod sweep_args;
mod testbed;
mod watch;

pub use args::{Cli, ColourChoice, Command, SlurmArgs, SlurmCommand, TestbedCommand};
pub use error::CliError;
pub use print::{print_run, RunRecord};
pub use run_args::{RecordArgs, RunArgs, WatchArgs};
pub use sweep_args::{RaceArgs, ReadingsArgs, ReproduceArgs, SweepArgs};
pub use testbed::load_testbed;

/// Runs a parsed command line, writing results to `out` and warnings to `err`.
pub fn run(cli: Cli, out: &mut dyn Write, err: &mut dyn Write) -> Result<(), CliError> {
    match cli.command {
        Command::Run(args) => mission::run_mission(&args, None, out, err),
        Command::Watch(a) => mission::run_mission(&a.run, Some(&a.out), out, err),
        Command::BuiltIn(b) => sweep::built_in_sweep(b.experiment.name, &b.args, out, err),
        Command::Reproduce(a) => Ok(reproduce::reproduce(&a.reproduce()?, out, err)?),
        Command::Readings(a) => Ok(search::readings(&a.search()?, out, err)?),
        Command::Race(a) => {
            search::race::race(&a.race()?, out)?;
            Ok(())
        }
        Command::Report {
            dir,
            claims,
            readings,
        } => sweep::report(&dir, claims.as_deref(), readings.as_deref(), out),
        Command::Sweep { spec, rerun, args } => {
            sweep::spec_sweep(spec.as_deref(), rerun.as_deref(), &args, out, err)
        }
        Command::Replay { dir, row, json } => replay::replay(&dir, row, json, out),
        Command::Verify { dir, sample, seed } => replay::verify(&dir, sample, seed, out, err),
        Command::Slurm(a) => slurm::slurm(&a, out, err),
        Command::Merge {
            dirs,
            out: dir,
            force,
            include_censored,
            pooled,
            quiet,
        } => {
            let merging = Merging {
                force,
                include_censored,
                test: pooled.then_some(TTest::Pooled),
                quiet,
            };
            sweep::merge_shards(&dirs, &dir, merging, out, err)
        }
        Command::Plot {
            dir,
            trials,
            pooled,
        } => sweep::plot(&dir, trials, pooled, out),
        Command::Testbed(c) => testbed::testbed(c, out, err),
    }
}
