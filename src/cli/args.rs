//! The command line's words: the commands and their flags, as clap parses them.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use super::built_in::BuiltInSweep;
use super::run_args::{RunArgs, WatchArgs};
use super::sweep_args::{RaceArgs, ReadingsArgs, ReproduceArgs, SweepArgs};

/// cooplearn: learning and co-operation in a mobile multi-robot team, after Kirke (1998).
#[derive(Debug, Parser)]
#[command(name = "cooplearn", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one mission and print what happened.
    Run(RunArgs),
    /// Run one mission and write a page that replays it in a browser: the robots on the
    /// testbed, their messages, each robot's goals and counters, charts over time.
    Watch(WatchArgs),
    /// The thesis's four experiments, one command each, from the catalog.
    #[command(flatten)]
    BuiltIn(BuiltInSweep<false>),
    /// All four experiments into one folder (shared configurations run once), then a
    /// recheck with more trials, the policy comparison, the sensitivity sweep and larger
    /// teams in its subfolders, and REPORT.md holding each claim of the thesis against the
    /// results.
    Reproduce(ReproduceArgs),
    /// Which reading of the model reproduces the thesis: each open decision alone on
    /// Experiment 2, a resolution IV screening of 15 options on Experiments 1 and 2 (the
    /// claims chosen on), the best readings confirmed on all four, judged on the held-out
    /// claims of Experiments 3 and 4; READINGS.md, readings.csv, effects.csv, alone.csv.
    Readings(ReadingsArgs),
    /// An iterated race over every reading (in the manner of irace): readings sampled
    /// toward the best so far, raced on blocks of the thesis's design of Experiments 1
    /// and 2 with common random numbers, dropped by Friedman's test on the calibration
    /// claims; race.csv.
    Race(RaceArgs),
    /// Rewrite REPORT.md from a result folder: a reproduce folder (and its subfolders)
    /// or any sweep's, scoring the claims that folder has the trials for.
    Report {
        /// The result folder.
        #[arg(default_value = "results/reproduce", value_name = "DIR")]
        dir: PathBuf,
        /// Score the claims of this file (JSON, as experiments/claims.json) instead of
        /// the thesis's.
        #[arg(long, value_name = "FILE")]
        claims: Option<PathBuf>,
        /// End the report with the section of the readings search in this folder (its
        /// READINGS.md, from `cooplearn readings --out DIR`).
        #[arg(long, value_name = "DIR")]
        readings: Option<PathBuf>,
    },
    /// Any sweep written as a spec file (see experiments/ for the four of the thesis), or
    /// the sweep a result folder ran, again.
    Sweep {
        /// The spec file (JSON).
        #[arg(long, value_name = "FILE", required_unless_present = "rerun")]
        spec: Option<PathBuf>,
        /// Run the sweep of this result folder again, from the spec and testbeds it keeps
        /// (spec.json, testbeds/): the same bytes, anywhere.
        #[arg(long, value_name = "DIR", conflicts_with_all = ["spec", "trials", "seed", "testbed", "max_steps", "pooled"])]
        rerun: Option<PathBuf>,
        #[command(flatten)]
        args: SweepArgs,
    },
    /// Combine the folders of every shard of one sweep, or of reproduce, into the result a
    /// single run gives.
    Merge {
        /// The shard folders.
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// Where to write the merged result.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Replace results already in the output folder.
        #[arg(long)]
        force: bool,
        /// Let censored trials into the means, with the step limit as their mission time.
        #[arg(long)]
        include_censored: bool,
        /// Student's pooled-variance t-test instead of Welch's.
        #[arg(long)]
        pooled: bool,
        /// No summary table.
        #[arg(long)]
        quiet: bool,
    },
    /// Write a sweep or reproduce as a Slurm job array of its shards and a merge job
    /// after it (docs/CLUSTER.md); with --submit, submit both.
    Slurm(SlurmArgs),
    /// Run the trial of one row of a result folder's trials.csv again, with its exact
    /// parameters, testbed and seed; print what `run` prints, and fail naming every
    /// measure that differs from the row.
    Replay {
        /// The result folder.
        #[arg(value_name = "DIR")]
        dir: PathBuf,
        /// The row of trials.csv, 1 for the first trial.
        #[arg(long, value_name = "N")]
        row: usize,
        /// Print the result as one JSON object, as `run --json` does.
        #[arg(long)]
        json: bool,
    },
    /// Replay a sample of a result folder's rows and report how many agree: a cheap
    /// audit of a folder someone sent you.
    Verify {
        /// The result folder.
        #[arg(value_name = "DIR")]
        dir: PathBuf,
        /// Rows to replay, chosen by --seed (all of them if the folder has fewer; without
        /// it, every row of a folder of up to 1,000 rows and 1,000 of a larger one).
        #[arg(
            long,
            value_name = "K",
            value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..)
        )]
        sample: Option<usize>,
        /// Seed of the choice of rows.
        #[arg(long, default_value_t = 1, value_name = "S")]
        seed: u64,
    },
    /// Draw every figure table (fig*.csv) in a result folder as figX.svg and figX.png,
    /// captions and axes from its manifest.json.
    Plot {
        /// The result folder.
        #[arg(value_name = "DIR")]
        dir: PathBuf,
        /// Draw each point's trials (from trials.csv) beside its interval.
        #[arg(long)]
        trials: bool,
        /// Recompute the tables of a finished run with Student's pooled-variance t-test
        /// instead of Welch's (its manifest then says so), then draw them.
        #[arg(long)]
        pooled: bool,
    },
    /// Check or draw a testbed file.
    #[command(subcommand)]
    Testbed(TestbedCommand),
}

#[derive(Debug, Subcommand)]
pub enum TestbedCommand {
    /// Validate a testbed and summarise it: size, cues, start cells, and cues robots
    /// cannot reach or can face from more than one cell.
    Check {
        /// The testbed file, or a built-in name (kirke1998, kirke1998-dotted, kirke1998-x4).
        file: PathBuf,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
        /// Also check every stage of a world that changes: a JSON file of changes, as
        /// `run --changes` takes (docs/spec-format.md, "Changes of the world").
        #[arg(long, value_name = "FILE",
              value_parser = crate::experiments::changes::changes_file)]
        changes: Option<crate::model::testbed::Changes>,
    },
    /// Draw a testbed in the terminal, cues in their colours (the default testbed if no
    /// file is given), or as a picture with --png or --svg.
    Show {
        /// The testbed file, or a built-in name (default: kirke1998, the thesis's).
        file: Option<PathBuf>,
        /// When to colour the cues.
        #[arg(long, value_enum, default_value_t = ColourChoice::Auto)]
        color: ColourChoice,
        /// Write a PNG picture of the testbed here instead of drawing text.
        #[arg(long, value_name = "OUT.png")]
        png: Option<PathBuf>,
        /// Write an SVG picture of the testbed here instead of drawing text.
        #[arg(long, value_name = "OUT.svg")]
        svg: Option<PathBuf>,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ColourChoice {
    Auto,
    Always,
    Never,
}

/// The options of `cooplearn slurm`, and the command to run on the cluster.
#[derive(Debug, Args)]
pub struct SlurmArgs {
    #[command(subcommand)]
    pub job: SlurmCommand,
    /// Array tasks: the run is split into this many shards, one a task.
    #[arg(long, global = true, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub tasks: Option<u32>,
    /// The Slurm partition to run in (default: the cluster's).
    #[arg(long, global = true, value_name = "P")]
    pub partition: Option<String>,
    /// Each task's time limit, as Slurm reads it: minutes, HH:MM:SS or D-HH:MM:SS
    /// (default: the partition's).
    #[arg(long, global = true, value_name = "T")]
    pub time: Option<String>,
    /// CPUs per task; each task runs that many threads.
    #[arg(long, global = true, default_value_t = 1, value_name = "C", value_parser = clap::value_parser!(u32).range(1..))]
    pub cpus_per_task: u32,
    /// Submit the jobs with sbatch and print their ids, instead of only writing them.
    #[arg(long, global = true)]
    pub submit: bool,
}

/// What `cooplearn slurm` can run.
#[derive(Debug, Subcommand)]
pub enum SlurmCommand {
    /// A sweep written as a spec file.
    Sweep {
        /// The spec file (JSON).
        #[arg(long, value_name = "FILE")]
        spec: PathBuf,
        #[command(flatten)]
        args: SweepArgs,
    },
    /// The whole reproduction, every stage sharded, and the report after the merge.
    Reproduce(ReproduceArgs),
    /// The readings search, stage by stage: each stage an array job and a merge, then a
    /// job that writes READINGS.md.
    Readings(ReadingsArgs),
    /// The thesis's four experiments, one command each, from the catalog.
    #[command(flatten)]
    BuiltIn(BuiltInSweep<true>),
}
