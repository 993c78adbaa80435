//! The command line: argument definitions and the commands they run, printing to standard output.

use std::io::{self, IsTerminal, Write};
use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand, ValueEnum};
use serde::Serialize;

use crate::analysis::claims::{ClaimSet, ClaimsError};
use crate::audit;
use crate::experiments::folder;
use crate::experiments::inputs;
use crate::experiments::merge;
use crate::experiments::params::{mission_params, set_param};
use crate::experiments::run_error::RunError;
use crate::experiments::run_options::{self, RunOptions};
use crate::experiments::shard::Shard;
use crate::experiments::slurm::SlurmError;
use crate::experiments::trials::TeamMeasures;
use crate::experiments::{Experiment, Overrides, Point, SpecError, MAX_TRIALS};
use crate::model::bus::MessageCounts;
use crate::model::mission::{ConfigError, MissionResult, RobotResult};
use crate::model::policy::{check_tau, PolicyKind};
use crate::model::testbed::{self, Testbed, TestbedError};
use crate::pictures::{self as plot, PlotError};
use crate::readings::{self, Search};
use crate::reproduce::{self, Beyond, Print, Reproduce, ReproduceError};
use crate::stats::TTest;

mod options;
mod watch;
pub use watch::{RecordArgs, WatchArgs};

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
    /// Experiment 1 (§4.2): no sharing vs plain sharing, 8 to 56 goals (Figures 1.1, 1.2).
    Dilemma(SweepArgs),
    /// Experiment 2 (§4.2.1): k = 0, 0.5, ..., 4 against k = inf (Figures 1.3, 1.4).
    SweepK(SweepArgs),
    /// Experiment 3 (§4.2.3): 8 to 56 goals for k = 0.5, 2, 3.5 against k = inf (Figures 1.5-1.10).
    SweepGoals(SweepArgs),
    /// Experiment 4 (§4.2.4): 3 to 15 robots for k = 0.5, 2, 3.5 against k = inf (Figures 1.11, 1.12).
    SweepPopulation(SweepArgs),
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
    Slurm(crate::cluster::SlurmArgs),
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
        /// Rows to replay (all of them if the folder has fewer).
        #[arg(long, default_value_t = 20, value_name = "K")]
        sample: usize,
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

/// `run`'s view of the parameter table: a flag for each parameter, and the point they
/// make.
macro_rules! run_args_view {
    (() $(
        $(#[$doc:meta])*
        $field:ident : $ty:ty $(, $comp:ident : $cty:ty)? {
            default: $default:expr,
            param: $P:ident, $label:literal, nest $nest:literal,
            spec: $raw:ty => $how:ident $(($rule:ident))?, baseline: $bl:ident,
            seed: $seed:ident $(($noun:literal))?,
            flag: $(#[$fattr:meta])* $flag:ident : $fty:ty => $fhow:ident $(($frule:ident))?,
        }
    )*) => {
        /// The parameters of one mission. Defaults are the thesis's Experiment 2.
        #[derive(Debug, Args)]
        pub struct RunArgs {
            $( $(#[$fattr])* pub $flag: $fty, )*
            /// Seed of the mission's random generator (ChaCha8).
            #[arg(long, default_value_t = 1, value_name = "S")]
            pub seed: u64,
            /// Print the result as one JSON object.
            #[arg(long)]
            pub json: bool,
            #[command(flatten)]
            pub record: RecordArgs,
        }

        impl RunArgs {
            /// The mission the flags describe, on `testbed` (the one `--testbed` names),
            /// before what has no effect is dropped ([`Point::normalised`]).
            fn as_given(&self, testbed: &Testbed) -> Point {
                let mut p = Point::unset();
                let flags = (self, testbed);
                $( set_param!(function flags, &self.$flag, &mut p, $field, $fhow $(($frule))?); )*
                p
            }
        }
    };
}

mission_params!(run_args_view);

/// The rules of the flags that are not simply their parameter (see `flag: ... =>
/// with(rule)` in the parameter table).
type Flags<'a> = (&'a RunArgs, &'a Testbed);

fn testbed((_, t): Flags<'_>, _: &Option<PathBuf>, p: &mut Point) {
    p.testbed = t.name().to_string();
    p.testbed_hash = format!("{:016x}", t.content_hash());
}

fn sharing(_: Flags<'_>, no_sharing: &bool, p: &mut Point) {
    p.sharing = !no_sharing;
}

/// `--no-sharing` is the policy none.
fn policy((a, _): Flags<'_>, policy: &PolicyKind, p: &mut Point) {
    p.policy = if a.no_sharing {
        PolicyKind::None
    } else {
        *policy
    };
}

/// The options every sweep command shares.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Trials per point (default: the spec's, 10 for the thesis's experiments).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=MAX_TRIALS as i64))]
    pub trials: Option<u32>,
    /// Base seed; each trial's seed derives from it, its configuration and its index
    /// (default: the spec's, 1998 for the thesis's experiments).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores; at most 4 × the cores, and never more than
    /// there are trials to run).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub threads: Option<u64>,
    /// Output folder (default: results/<experiment>/).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Continue the trials already in the output folder.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Replace results already in the output folder.
    #[arg(long)]
    pub force: bool,
    /// Run only part I of N of the trials (merge the parts with `cooplearn merge`).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// No progress bar and no summary table.
    #[arg(long)]
    pub quiet: bool,
    /// Student's pooled-variance t-test instead of Welch's.
    #[arg(long)]
    pub pooled: bool,
    /// Run on this testbed instead of the spec's.
    #[arg(long, value_name = "FILE")]
    pub testbed: Option<PathBuf>,
    /// Step limit per mission (default: the spec's, 2,000,000).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub max_steps: Option<u64>,
    /// Let censored trials into the means, with the step limit as their mission time.
    #[arg(long)]
    pub include_censored: bool,
}

impl SweepArgs {
    pub fn overrides(&self) -> Overrides {
        Overrides {
            trials: self.trials,
            seed: self.seed,
            testbed: self.testbed.clone(),
            max_steps: self.max_steps,
            pooled: self.pooled,
        }
    }

    fn options(&self, name: &str) -> Result<RunOptions, CliError> {
        let threads = threads_flag(self.threads)?;
        Ok(RunOptions {
            out: self
                .out
                .clone()
                .unwrap_or_else(|| Path::new("results").join(name)),
            threads,
            resume: self.resume,
            force: self.force,
            shard: self.shard,
            progress: !self.quiet,
            stage: None,
            include_censored: self.include_censored,
        })
    }
}

/// The options of `reproduce`: a sweep's, and how far beyond the thesis's design to go.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    #[command(flatten)]
    pub sweep: SweepArgs,
    /// Trials per point of the recheck of the thesis's design (its first trials are the
    /// very ones of the main run); 0 to skip.
    #[arg(long, default_value_t = 50, value_name = "N")]
    pub recheck_trials: u32,
    /// Trials per point of the policy comparison (experiments/policies.json); 0 to skip.
    #[arg(long, default_value_t = 30, value_name = "N")]
    pub policy_trials: u32,
    /// Trials per point of the sensitivity sweep (experiments/sensitivity.json); 0 to skip.
    #[arg(long, default_value_t = 30, value_name = "N")]
    pub sensitivity_trials: u32,
    /// Trials per point of the larger teams on a larger testbed
    /// (experiments/large-teams.json); 0 to skip.
    #[arg(long, default_value_t = 10, value_name = "N")]
    pub large_team_trials: u32,
    /// The thesis's design only: no recheck, policy comparison, sensitivity sweep or
    /// larger teams.
    #[arg(long)]
    pub thesis_only: bool,
}

impl ReproduceArgs {
    /// What `reproduce` is to do, or why these flags cannot ask it.
    fn reproduce(&self) -> Result<Reproduce, CliError> {
        Ok(Reproduce {
            overrides: self.sweep.overrides(),
            run: self.sweep.options(reproduce::NAME)?,
            quiet: self.sweep.quiet,
            beyond: (!self.thesis_only).then_some(Beyond {
                recheck: self.recheck_trials,
                policies: self.policy_trials,
                sensitivity: self.sensitivity_trials,
                large_teams: self.large_team_trials,
            }),
        })
    }
}

/// The options of `readings`: those of a sweep that make sense for a search whose
/// testbed, t-test and treatment of censored trials are its own, and how many readings
/// it confirms.
#[derive(Debug, Args)]
pub struct ReadingsArgs {
    /// Trials per point of every stage.
    #[arg(long, default_value_t = 30, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=MAX_TRIALS as i64))]
    pub trials: u32,
    /// Base seed; each trial's seed derives from it, its configuration and its index.
    #[arg(long, default_value_t = crate::experiments::DEFAULT_SEED, value_name = "S")]
    pub seed: u64,
    /// Worker threads (default: all cores; at most 4 × the cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub threads: Option<u64>,
    /// The search's folder, each stage a subfolder of it.
    #[arg(long, value_name = "DIR", default_value = "results/readings")]
    pub out: PathBuf,
    /// Continue a stage whose trials are partly there (after a kill, say).
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Replace results already in the stages' folders.
    #[arg(long)]
    pub force: bool,
    /// Run part I of N of each stage, into DIR/<stage>.shard-I-of-N; merge a stage's
    /// shards into DIR/<stage> with `cooplearn merge` before the next stage.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// No progress and no summary lines.
    #[arg(long)]
    pub quiet: bool,
    /// Step limit per mission (default: the experiments', 2,000,000).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub max_steps: Option<u64>,
    /// How many of the best screened readings (by the calibration claims) are confirmed
    /// on all four experiments beside the literal reading.
    #[arg(long, default_value_t = 5, value_name = "N")]
    pub confirm: usize,
}

impl ReadingsArgs {
    fn search(&self) -> Result<Search, CliError> {
        let threads = threads_flag(self.threads)?;
        Ok(Search {
            overrides: Overrides {
                trials: Some(self.trials),
                seed: Some(self.seed),
                max_steps: self.max_steps,
                ..Overrides::default()
            },
            run: RunOptions {
                out: self.out.clone(),
                threads,
                resume: self.resume,
                force: self.force,
                shard: self.shard,
                progress: !self.quiet,
                stage: None,
                include_censored: false,
            },
            confirm: self.confirm,
            quiet: self.quiet,
        })
    }
}

/// `--threads`, checked against the most a run may use.
fn threads_flag(threads: Option<u64>) -> Result<Option<usize>, CliError> {
    threads
        .map(|t| run_options::check_threads(usize::try_from(t).unwrap_or(usize::MAX)))
        .transpose()
        .map_err(|message| CliError::Flag {
            flag: "threads",
            message,
        })
}

/// Everything that can stop a command, each saying what and where.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error(transparent)]
    Testbed(#[from] TestbedError),
    #[error("--{}: {}", .0.parameter(), .0)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    Spec(#[from] SpecError),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Reproduce(#[from] ReproduceError),
    #[error(transparent)]
    Claims(#[from] ClaimsError),
    /// A flag whose value is wrong in a way its parser cannot see.
    #[error("--{flag}: {message}")]
    Flag { flag: &'static str, message: String },
    #[error("{}: {source}", path.display())]
    Read { path: PathBuf, source: io::Error },
    #[error("writing output: {0}")]
    Write(#[from] io::Error),
    /// A figure or testbed picture that could not be drawn or written.
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error(transparent)]
    Slurm(#[from] SlurmError),
    /// A replayed trial is not what its row says.
    #[error("{0}")]
    Disagrees(String),
}

impl CliError {
    /// Whether the command stopped only because its reader went away (`cooplearn ... |
    /// head`), which is no failure.
    pub fn is_broken_pipe(&self) -> bool {
        match self {
            CliError::Write(e) | CliError::Reproduce(ReproduceError::Write(e)) => {
                e.kind() == io::ErrorKind::BrokenPipe
            }
            _ => false,
        }
    }
}

/// The testbed a `--testbed` names, by the one lookup every command and spec uses (a
/// built-in name always means the built-in; anything else is a file), or the thesis's
/// when none is named.
pub fn load_testbed(path: Option<&Path>) -> Result<Testbed, CliError> {
    match path {
        None => Ok(Testbed::kirke1998()),
        Some(p) => Ok(testbed::lookup(p)?),
    }
}

/// Runs a parsed command line, writing results to `out` and warnings to `err`.
pub fn run(cli: Cli, out: &mut dyn Write, err: &mut dyn Write) -> Result<(), CliError> {
    match cli.command {
        Command::Run(args) => run_mission(&args, None, out, err),
        Command::Watch(a) => run_mission(&a.run, Some(&a.out), out, err),
        Command::Dilemma(a) => built_in_sweep("dilemma", &a, out, err),
        Command::SweepK(a) => built_in_sweep("sweep-k", &a, out, err),
        Command::SweepGoals(a) => built_in_sweep("sweep-goals", &a, out, err),
        Command::SweepPopulation(a) => built_in_sweep("sweep-population", &a, out, err),
        Command::Reproduce(a) => Ok(reproduce::reproduce(&a.reproduce()?, out, err)?),
        Command::Readings(a) => Ok(readings::readings(&a.search()?, out, err)?),
        Command::Report { dir, claims } => {
            let claims = match claims {
                None => ClaimSet::thesis(),
                Some(path) => {
                    let text = std::fs::read_to_string(&path).map_err(|source| CliError::Read {
                        path: path.clone(),
                        source,
                    })?;
                    ClaimSet::parse(&path.display().to_string(), &text)?
                }
            };
            let path = reproduce::report(&dir, &claims)?;
            writeln!(out, "wrote {}", path.display())?;
            Ok(())
        }
        Command::Sweep { spec, rerun, args } => {
            let exp = match (&spec, &rerun) {
                (_, Some(dir)) => inputs::read(dir).map_err(RunError::from)?,
                (Some(spec), None) => read_spec(spec, &args)?,
                (None, None) => unreachable!("clap requires --spec or --rerun"),
            };
            sweep(&exp, &args, out, err)
        }
        Command::Replay { dir, row, json } => audit::replay(&dir, row, json, out),
        Command::Verify { dir, sample, seed } => audit::verify(&dir, sample, seed, out, err),
        Command::Slurm(a) => crate::cluster::slurm(&a, out),
        Command::Merge {
            dirs,
            out: dir,
            force,
            include_censored,
            pooled,
            quiet,
        } => {
            let merging = reproduce::Merging {
                force,
                include_censored,
                test: pooled.then_some(TTest::Pooled),
                quiet,
            };
            // The shards of `reproduce` merge stage by stage, and end with its report.
            if dirs.first().map(|d| reproduce::is_shard(d)).transpose()? == Some(true) {
                return Ok(reproduce::merge_shards(&dirs, &dir, merging, out, err)?);
            }
            let outcome = merge::merge(&dirs, &dir, force, include_censored, merging.test)?;
            let print = if quiet { Print::Quiet } else { Print::Full };
            Ok(reproduce::finish(&outcome, &dir, print, out, err)?)
        }
        Command::Plot {
            dir,
            trials,
            pooled,
        } => {
            if pooled {
                folder::retest(&dir, TTest::Pooled)?;
            }
            let n = if trials {
                plot::plot_dir_with_trials(&dir)?
            } else {
                plot::plot_dir(&dir)?
            };
            writeln!(out, "{}", reproduce::drew(n, &dir))?;
            Ok(())
        }
        Command::Testbed(TestbedCommand::Check { file, json }) => {
            let summary = load_testbed(Some(&file))?.summary();
            // §3.3.2: a goal is achieved by facing its cue, so a mission with such a
            // cue among its goals cannot finish (`run` and specs refuse one).
            for (places, why) in [
                (&summary.no_approach, "it has no free neighbour"),
                (
                    &summary.unreachable,
                    "no start cell has a free path to a cell beside it",
                ),
            ] {
                for p in places.iter() {
                    writeln!(
                        err,
                        "warning: {}: cue {p} can never be faced: {why}; a mission with it \
                         among its goals cannot finish",
                        file.display()
                    )?;
                }
            }
            if json {
                serde_json::to_writer_pretty(&mut *out, &summary).map_err(io::Error::from)?;
                writeln!(out)?;
            } else {
                write!(out, "{summary}")?;
            }
            Ok(())
        }
        Command::Testbed(TestbedCommand::Show {
            file,
            color,
            png,
            svg,
        }) => show_testbed(file.as_deref(), color, png.as_deref(), svg.as_deref(), out),
    }
}

/// Reads a spec file, with the command line's overrides.
pub fn read_spec(spec: &Path, args: &SweepArgs) -> Result<Experiment, CliError> {
    let text = std::fs::read_to_string(spec).map_err(|source| CliError::Read {
        path: spec.to_path_buf(),
        source,
    })?;
    let dir = spec.parent().unwrap_or(Path::new(""));
    Ok(Experiment::from_spec(
        &spec.display().to_string(),
        &text,
        dir,
        &args.overrides(),
    )?)
}

/// Draws a testbed as pictures, if asked for any, or as text.
fn show_testbed(
    file: Option<&Path>,
    color: ColourChoice,
    png: Option<&Path>,
    svg: Option<&Path>,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let testbed = load_testbed(file)?;
    if png.is_some() || svg.is_some() {
        plot::write_testbed(&testbed, svg, png)?;
        let names: Vec<String> = [svg, png]
            .into_iter()
            .flatten()
            .map(|p| p.display().to_string())
            .collect();
        writeln!(
            out,
            "drew testbed {} to {}",
            testbed.name(),
            names.join(" and ")
        )?;
        return Ok(());
    }
    let colour = match color {
        ColourChoice::Always => true,
        ColourChoice::Never => false,
        ColourChoice::Auto => io::stdout().is_terminal(),
    };
    write!(out, "{}", testbed.render(colour))?;
    Ok(())
}

fn built_in_sweep(
    name: &str,
    args: &SweepArgs,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let exp = Experiment::built_in(name, &args.overrides())?;
    sweep(&exp, args, out, err)
}

fn sweep(
    exp: &Experiment,
    args: &SweepArgs,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let print = if args.quiet {
        Print::Quiet
    } else {
        Print::Full
    };
    let opts = args.options(&exp.plan.name)?;
    Ok(reproduce::sweep(exp, &opts, print, out, err)?)
}

/// The configuration and outcome of one `run`, as `--json` prints it: the mission as a
/// sweep's point (the same fields as a row of `trials.csv`), its seed, the team-level
/// measures (the rest of that row, by the same names), then the messages by kind and
/// each robot's part.
#[derive(Debug, Serialize)]
pub struct RunRecord<'a> {
    pub config: &'a Point,
    pub seed: u64,
    #[serde(flatten)]
    pub team: TeamMeasures,
    pub messages: MessageCounts,
    pub robots: &'a [RobotResult],
    #[serde(skip)]
    pub result: &'a MissionResult,
}

impl<'a> RunRecord<'a> {
    /// The record of a mission at `config` with `seed` that gave `result`.
    pub fn new(config: &'a Point, seed: u64, result: &'a MissionResult) -> RunRecord<'a> {
        RunRecord {
            config,
            seed,
            team: TeamMeasures::of(result),
            messages: result.messages,
            robots: &result.robots,
            result,
        }
    }
}

/// Runs one mission and prints it, writing the page to `page` and what `args` asks to
/// record.
fn run_mission(
    args: &RunArgs,
    page: Option<&Path>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let testbed = load_testbed(args.testbed.as_deref())?;
    // The policy's own check (τ must be positive), which its flag parser cannot make;
    // made on the flags as given, before k = ∞ turns any policy into plain sharing.
    if !args.no_sharing && args.policy == PolicyKind::Probabilistic {
        check_tau(args.tau).map_err(|message| CliError::Flag {
            flag: "tau",
            message,
        })?;
    }
    let point = args.as_given(&testbed).normalised();
    for note in options::no_effect(args, &testbed)? {
        writeln!(err, "warning: {note}")?;
    }
    let (result, written) = watch::run(&testbed, &point, args, page)?;
    let record = RunRecord::new(&point, args.seed, &result);
    if args.json {
        serde_json::to_writer(&mut *out, &record).map_err(io::Error::from)?;
        writeln!(out)?;
        watch::tell_written(&written, err)?;
    } else {
        print_run(&record, out)?;
        watch::tell_written(&written, out)?;
    }
    Ok(())
}

pub fn print_run(r: &RunRecord<'_>, out: &mut dyn Write) -> io::Result<()> {
    let c = r.config;
    let mut sharing = match c.k {
        Some(k) if c.sharing => format!("{} policy, k = {k}", c.policy.name()),
        _ => "no sharing".to_string(),
    };
    if let Some(tau) = c.tau {
        sharing.push_str(&format!(", tau = {tau}"));
    }
    sharing.push_str(&c.describe_options());
    writeln!(
        out,
        "{} robots, {} goals, {}, chunk limit {}, seed {}, testbed {}",
        c.robots, c.goals, sharing, c.chunk_limit, r.seed, c.testbed
    )?;
    let res = r.result;
    match res.mission_time {
        Some(t) => writeln!(out, "mission time:          {t} steps")?,
        None => writeln!(
            out,
            "mission time:          CENSORED: goals left after the {}-step limit",
            res.steps_run
        )?,
    }
    writeln!(out, "robot steps:           {}", res.robot_steps)?;
    let percent = res
        .map_contribution_percent
        .map_or("no routes learned".to_string(), |p| {
            format!("{p:.1}% of routes learned by experience")
        });
    writeln!(
        out,
        "map contribution:      {:.2} routes per robot ({percent})",
        res.mean_map_contribution
    )?;
    writeln!(
        out,
        "routes by experience:  {:.2} per robot",
        res.mean_routes_by_experience
    )?;
    writeln!(
        out,
        "routes received:       {:.2} per robot",
        res.mean_routes_received
    )?;
    let m = res.messages;
    writeln!(
        out,
        "messages:              {} RGC, {} rRGC, {} CM, {} SAS",
        m.rgc, m.rrgc, m.cm, m.sas
    )
}
