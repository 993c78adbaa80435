//! The command line: argument definitions and the commands they run, printing to standard output.

use std::fmt;
use std::io::{self, IsTerminal, Write};
use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand, ValueEnum};
use serde::Serialize;

use crate::analysis::report;
use crate::audit;
use crate::experiments::experiment::{Experiment, Overrides, Point, SpecError, MAX_TRIALS};
use crate::experiments::inputs;
use crate::experiments::runner::{self, Outcome, RunError, RunOptions, Shard};
use crate::experiments::slurm::SlurmError;
use crate::experiments::tables;
use crate::model::mission::{
    ConfigError, GoalOrder, Mission, MissionResult, DEFAULT_CHUNK_LIMIT, DEFAULT_MAX_STEPS,
};
use crate::model::policy::{check_tau, Credit, PolicyKind, DEFAULT_TAU, K};
use crate::model::testbed::{Testbed, TestbedError};
use crate::pictures::{self as plot, PlotError};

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
    /// Rewrite REPORT.md from a reproduce folder (and its subfolders).
    Report {
        /// The folder `reproduce` wrote.
        #[arg(default_value = "results/reproduce", value_name = "DIR")]
        dir: PathBuf,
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
    /// Write a sweep or reproduce as a Slurm job array of its shards and a merge job
    /// after it (docs/CLUSTER.md); with --submit, submit both.
    Slurm(crate::cluster::SlurmArgs),
    /// Combine the folders of every shard of one sweep into the result a single run gives.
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
    },
    /// Draw every figure table (fig*.csv) in a result folder as figX.svg and figX.png,
    /// captions and axes from its manifest.json.
    Plot {
        /// The result folder.
        #[arg(value_name = "DIR")]
        dir: PathBuf,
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
        /// The testbed file.
        file: PathBuf,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Draw a testbed in the terminal, cues in their colours (the default testbed if no
    /// file is given), or as a picture with --png or --svg.
    Show {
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

/// The parameters of one mission. Defaults are the thesis's Experiment 2.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Testbed file (default: the thesis's 93x33 testbed, built in).
    #[arg(long, value_name = "FILE")]
    pub testbed: Option<PathBuf>,
    /// Number of robots; they take the testbed's first start cells in reading order.
    #[arg(long, default_value_t = 15, value_name = "N")]
    pub robots: usize,
    /// Number of goals: the first N of [A,red], [A,green], [A,yellow], [A,blue], [B,red], ...
    #[arg(long, default_value_t = 56, value_name = "N")]
    pub goals: usize,
    /// The co-operation factor k: any number, or 'inf' to always share (§3.3.5).
    #[arg(
        long,
        default_value = "inf",
        value_name = "K|inf",
        allow_hyphen_values = true
    )]
    pub k: K,
    /// Turn all route exchange off (Experiment 1's baseline); the same as --policy none.
    #[arg(long, conflicts_with_all = ["k", "policy", "credit", "tau"])]
    pub no_sharing: bool,
    /// The co-operation policy: local (the thesis's, §3.3.5), global-c or global-rg
    /// (§3.1's global rules), probabilistic (§5.2), or none.
    #[arg(long, default_value = "local", value_name = "NAME")]
    pub policy: PolicyKind,
    /// Who credits a robot that answers an RGC: own (the requester only) or overheard
    /// (every robot that hears the rRGC).
    #[arg(long, default_value = "own", value_name = "READING")]
    pub credit: Credit,
    /// τ of the probabilistic policy, in routes: how sharply its help rises with k·c.
    #[arg(long, default_value_t = DEFAULT_TAU, value_name = "T")]
    pub tau: f64,
    /// Each robot's goal order: same (every robot alike) or shuffled (each its own).
    #[arg(long, default_value = "same", value_name = "ORDER")]
    pub goal_order: GoalOrder,
    /// Seed of the mission's random generator (ChaCha8).
    #[arg(long, default_value_t = 1, value_name = "S")]
    pub seed: u64,
    /// M, the most sensory-action pairs a chunk holds, head included (§3.3.2.1).
    #[arg(long, default_value_t = DEFAULT_CHUNK_LIMIT, value_name = "M")]
    pub chunk_limit: usize,
    /// Stop after this many steps and report the mission as censored.
    #[arg(long, default_value_t = DEFAULT_MAX_STEPS, value_name = "N")]
    pub max_steps: u64,
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// The options every sweep command shares.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Trials per point (default: the spec's, 10 for the thesis's experiments).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=MAX_TRIALS as i64))]
    pub trials: Option<u32>,
    /// Base seed; each trial's seed derives from it, its configuration and its index.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores).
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

    fn options(&self, name: &str) -> RunOptions {
        RunOptions {
            out: self
                .out
                .clone()
                .unwrap_or_else(|| Path::new("results").join(name)),
            threads: self.threads.map(|t| t as usize),
            resume: self.resume,
            force: self.force,
            shard: self.shard,
            progress: !self.quiet,
            include_censored: self.include_censored,
        }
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

/// The subfolders of a reproduce folder.
pub const RECHECK: &str = "recheck";
pub const POLICIES: &str = "policies";
pub const SENSITIVITY: &str = "sensitivity";
pub const LARGE_TEAMS: &str = "large-teams";

/// Everything that can stop a command, each saying what and where.
#[derive(Debug)]
pub enum CliError {
    Testbed(TestbedError),
    Config(ConfigError),
    Spec(SpecError),
    Run(RunError),
    /// A flag whose value is wrong in a way its parser cannot see.
    Flag {
        flag: &'static str,
        message: String,
    },
    Read {
        path: PathBuf,
        source: io::Error,
    },
    Write(io::Error),
    /// A figure or testbed picture that could not be drawn or written.
    Plot(PlotError),
    Slurm(SlurmError),
    /// A replayed trial is not what its row says.
    Disagrees(String),
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Testbed(e) => e.fmt(f),
            CliError::Config(e) => write!(f, "--{}: {e}", e.parameter()),
            CliError::Spec(e) => e.fmt(f),
            CliError::Flag { flag, message } => write!(f, "--{flag}: {message}"),
            CliError::Run(e) => e.fmt(f),
            CliError::Read { path, source } => write!(f, "{}: {}", path.display(), source),
            CliError::Write(e) => write!(f, "writing output: {e}"),
            CliError::Plot(e) => e.fmt(f),
            CliError::Slurm(e) => e.fmt(f),
            CliError::Disagrees(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for CliError {}

impl From<TestbedError> for CliError {
    fn from(e: TestbedError) -> CliError {
        CliError::Testbed(e)
    }
}

impl From<ConfigError> for CliError {
    fn from(e: ConfigError) -> CliError {
        CliError::Config(e)
    }
}

impl From<SpecError> for CliError {
    fn from(e: SpecError) -> CliError {
        CliError::Spec(e)
    }
}

impl From<RunError> for CliError {
    fn from(e: RunError) -> CliError {
        CliError::Run(e)
    }
}

impl From<io::Error> for CliError {
    fn from(e: io::Error) -> CliError {
        CliError::Write(e)
    }
}

impl From<SlurmError> for CliError {
    fn from(e: SlurmError) -> CliError {
        CliError::Slurm(e)
    }
}

impl From<PlotError> for CliError {
    fn from(e: PlotError) -> CliError {
        CliError::Plot(e)
    }
}

/// Reads a testbed file, or the built-in one when `path` is `None` or names a built-in
/// testbed (`kirke1998`, `kirke1998-x4`) rather than an existing file.
pub fn load_testbed(path: Option<&Path>) -> Result<Testbed, CliError> {
    match path {
        None => Ok(Testbed::kirke1998()),
        Some(p) if !p.exists() && Testbed::built_in(&p.to_string_lossy()).is_some() => {
            Ok(Testbed::built_in(&p.to_string_lossy()).expect("checked"))
        }
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|source| CliError::Read {
                path: p.to_path_buf(),
                source,
            })?;
            Ok(Testbed::parse(&p.display().to_string(), &text)?)
        }
    }
}

/// Runs a parsed command line, writing results to `out` and warnings to `err`.
pub fn run(cli: Cli, out: &mut dyn Write, err: &mut dyn Write) -> Result<(), CliError> {
    match cli.command {
        Command::Run(args) => run_mission(&args, out),
        Command::Dilemma(a) => built_in_sweep("dilemma", &a, out, err),
        Command::SweepK(a) => built_in_sweep("sweep-k", &a, out, err),
        Command::SweepGoals(a) => built_in_sweep("sweep-goals", &a, out, err),
        Command::SweepPopulation(a) => built_in_sweep("sweep-population", &a, out, err),
        Command::Reproduce(a) => reproduce(&a, out, err),
        Command::Report { dir } => {
            let path = write_report(&dir)?;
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
        } => {
            let outcome = runner::merge(&dirs, &dir, force, include_censored)?;
            finish(&outcome, &dir, Print::Full, out, err)
        }
        Command::Plot { dir } => {
            let n = plot::plot_dir(&dir)?;
            writeln!(out, "{}", drew(n, &dir))?;
            Ok(())
        }
        Command::Testbed(TestbedCommand::Check { file, json }) => {
            let summary = load_testbed(Some(&file))?.summary();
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
        }) => {
            let testbed = load_testbed(file.as_deref())?;
            if png.is_some() || svg.is_some() {
                plot::write_testbed(&testbed, svg.as_deref(), png.as_deref())?;
                let names: Vec<String> = [&svg, &png]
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

/// The thesis's four experiments as one plan, with `o` applied.
pub fn thesis_design(o: &Overrides) -> Result<Experiment, CliError> {
    let parts = crate::experiments::experiment::BUILT_IN
        .iter()
        .map(|(name, _)| Experiment::built_in(name, o))
        .collect::<Result<Vec<_>, _>>()?;
    Experiment::union(
        "reproduce",
        "Kirke (1998), chapter 4: Experiments 1-4",
        &parts,
    )
    .map_err(|message| {
        CliError::Spec(SpecError {
            origin: "experiments".to_string(),
            position: None,
            key: None,
            message,
        })
    })
}

fn reproduce(a: &ReproduceArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<(), CliError> {
    if a.sweep.shard.is_some() {
        return Err(CliError::Flag {
            flag: "shard",
            message: "reproduce runs several sweeps and reports on them all, so it cannot be \
                      sharded; shard one sweep instead (cooplearn sweep --spec FILE --shard I/N, \
                      or sweep-k ... --shard I/N) and merge the shards"
                .to_string(),
        });
    }
    let o = a.sweep.overrides();
    let exp = thesis_design(&o)?;
    sweep(&exp, &a.sweep, out, err)?;
    let main = a.sweep.options(&exp.plan.name);
    let dir = main.out.clone();
    // The testbed the experiments ran on, as the thesis's Figure 1.0 shows it.
    if let Some(testbed) = exp.plan.points.first().map(|p| exp.testbed(p)) {
        plot::write_testbed(
            testbed,
            Some(&dir.join("testbed.svg")),
            Some(&dir.join("testbed.png")),
        )?;
        if !a.sweep.quiet {
            writeln!(
                out,
                "drew testbed {} as testbed.svg and testbed.png in {}",
                testbed.name(),
                dir.display()
            )?;
        }
    }
    if !a.thesis_only {
        if a.recheck_trials > exp.plan.trials {
            let recheck = thesis_design(&Overrides {
                trials: Some(a.recheck_trials),
                ..o.clone()
            })?;
            let opts = RunOptions {
                out: dir.join(RECHECK),
                ..main.clone()
            };
            // The recheck starts from the main run's trials: seeds depend on the trial
            // index, so its first trials are these, and only the rest need running.
            if opts.force || !opts.out.join(runner::MANIFEST).exists() {
                runner::seed_from(&dir, &opts.out)?;
            }
            let opts = RunOptions {
                resume: true,
                force: false,
                ..opts
            };
            let outcome = runner::run(&recheck, &opts)?;
            finish(&outcome, &opts.out, brief(a, "recheck"), out, err)?;
        }
        for (name, folder, trials) in [
            ("policies", POLICIES, a.policy_trials),
            ("sensitivity", SENSITIVITY, a.sensitivity_trials),
            ("large-teams", LARGE_TEAMS, a.large_team_trials),
        ] {
            if trials == 0 {
                continue;
            }
            let exp = Experiment::built_in(
                name,
                &Overrides {
                    trials: Some(trials),
                    ..o.clone()
                },
            )?;
            let opts = RunOptions {
                out: dir.join(folder),
                ..main.clone()
            };
            let outcome = runner::run(&exp, &opts)?;
            finish(&outcome, &opts.out, brief(a, name), out, err)?;
        }
    }
    let path = write_report(&dir)?;
    if !a.sweep.quiet {
        writeln!(out, "wrote {}", path.display())?;
    }
    Ok(())
}

/// How a run inside `reproduce` is printed.
fn brief(a: &ReproduceArgs, what: &'static str) -> Print {
    if a.sweep.quiet {
        Print::Quiet
    } else {
        Print::Brief(what)
    }
}

/// Writes `REPORT.md` in a reproduce folder from its trials and those of whichever
/// subfolders (recheck, policies, sensitivity) hold a complete run.
pub fn write_report(dir: &Path) -> Result<PathBuf, CliError> {
    let load = |d: &Path| -> Result<
        Option<(
            runner::Manifest,
            Vec<crate::experiments::trials::TrialRecord>,
        )>,
        CliError,
    > {
        let Some(m) = runner::read_manifest(&d.join(runner::MANIFEST))? else {
            return Ok(None);
        };
        // A shard holds part of a sweep; only `merge` makes it whole.
        if !m.complete || m.shard.is_some() {
            return Ok(None);
        }
        let records =
            crate::experiments::trials::read(&d.join(runner::TRIALS)).map_err(RunError::from)?;
        Ok(Some((m, records)))
    };
    let main = load(dir)?.ok_or_else(|| {
        CliError::Run(RunError::Folder {
            path: dir.to_path_buf(),
            message: "holds no finished run to report on (run `cooplearn reproduce` first)"
                .to_string(),
        })
    })?;
    // A subfolder is reported only if it belongs to this run: the same program, build
    // and base seed, and for the recheck the same points with more trials. Anything else
    // (left from an earlier run with other flags) is named in the report and left out.
    let mut left_out = Vec::new();
    let mut belongs = |folder: &str,
                       sub: Option<(
        runner::Manifest,
        Vec<crate::experiments::trials::TrialRecord>,
    )>| {
        let (m, r) = sub?;
        let main_m = &main.0;
        let why = if m.version != main_m.version || m.git_commit != main_m.git_commit {
            Some(format!(
                "was written by another build ({} {})",
                m.version,
                m.git_commit.as_deref().unwrap_or("unknown commit")
            ))
        } else if m.plan.seed != main_m.plan.seed {
            Some(format!(
                "has base seed {}, this run {}",
                m.plan.seed, main_m.plan.seed
            ))
        } else if folder == RECHECK
            && (m.fingerprint != main_m.fingerprint || m.plan.trials <= main_m.plan.trials)
        {
            Some("does not extend this run's trials".to_string())
        } else {
            None
        };
        match why {
            Some(why) => {
                left_out.push(format!("`{folder}/` {why}"));
                None
            }
            None => Some((m, r)),
        }
    };
    let recheck = belongs(RECHECK, load(&dir.join(RECHECK))?);
    let policies = belongs(POLICIES, load(&dir.join(POLICIES))?);
    let sensitivity = belongs(SENSITIVITY, load(&dir.join(SENSITIVITY))?);
    let large_teams = belongs(LARGE_TEAMS, load(&dir.join(LARGE_TEAMS))?);
    let mut pictures: Vec<String> = std::fs::read_dir(dir)
        .map_err(|source| CliError::Read {
            path: dir.to_path_buf(),
            source,
        })?
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".png"))
        .collect();
    pictures.sort();
    fn data<'a>(
        x: &'a Option<(
            runner::Manifest,
            Vec<crate::experiments::trials::TrialRecord>,
        )>,
        folder: &'static str,
    ) -> Option<report::RunData<'a>> {
        x.as_ref().map(|(m, r)| report::RunData {
            manifest: m,
            records: r,
            folder,
        })
    }
    let input = report::ReportInput {
        thesis: report::RunData {
            manifest: &main.0,
            records: &main.1,
            folder: ".",
        },
        recheck: data(&recheck, RECHECK),
        policies: data(&policies, POLICIES),
        sensitivity: data(&sensitivity, SENSITIVITY),
        large_teams: data(&large_teams, LARGE_TEAMS),
        pictures,
        left_out,
    };
    let text = report::markdown(&input);
    let path = dir.join("REPORT.md");
    let tmp = dir.join("REPORT.md.tmp");
    std::fs::write(&tmp, text).map_err(|e| {
        CliError::Run(RunError::Io {
            path: tmp.clone(),
            source: e,
        })
    })?;
    std::fs::rename(&tmp, &path).map_err(|e| {
        CliError::Run(RunError::Io {
            path: path.clone(),
            source: e,
        })
    })?;
    Ok(path)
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
    let opts = args.options(&exp.plan.name);
    let outcome = runner::run(exp, &opts)?;
    let print = if args.quiet {
        Print::Quiet
    } else {
        Print::Full
    };
    finish(&outcome, &opts.out, print, out, err)
}

/// The line that says what `plot` and a finished sweep drew.
fn drew(n: usize, dir: &Path) -> String {
    let figures = if n == 1 { "figure" } else { "figures" };
    format!("drew {n} {figures} (SVG and PNG) in {}", dir.display())
}

/// How much [`finish`] prints of a finished run.
#[derive(Clone, Copy)]
enum Print {
    /// Nothing but warnings.
    Quiet,
    /// One line, for a run inside `reproduce`, named.
    Brief(&'static str),
    /// The summary tables and where the files went.
    Full,
}

/// Finishes a run: prints what `print` asks, draws its figures (a shard has no tables
/// yet; its figures are drawn when the shards are merged), and warns loudly on standard
/// error of any censored trial.
fn finish(
    outcome: &Outcome,
    dir: &Path,
    print: Print,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let m = &outcome.manifest;
    if let Print::Full = print {
        write!(out, "{}", outcome.summary())?;
        writeln!(out)?;
        let what = if outcome.tables.is_empty() {
            format!(
                "shard {}: trials.csv and manifest.json (merge the shards for the tables)",
                m.shard.map_or("-".to_string(), |s| s.to_string())
            )
        } else {
            format!(
                "{} figure tables, points.csv, trials.csv and manifest.json",
                outcome.tables.len()
            )
        };
        writeln!(
            out,
            "wrote {what} to {}: {} trials ({} run now) in {:.1} s on {} threads",
            dir.display(),
            m.trials_done,
            outcome.ran,
            m.wall_seconds,
            m.threads
        )?;
    }
    let drawn = if outcome.tables.is_empty() {
        0
    } else {
        plot::plot_dir(dir)?
    };
    match print {
        Print::Full if drawn > 0 => writeln!(out, "{}", drew(drawn, dir))?,
        Print::Brief(what) => writeln!(
            out,
            "{what}: {} trials ({} run now) in {:.1} s on {} threads; {}",
            m.trials_done,
            outcome.ran,
            m.wall_seconds,
            m.threads,
            drew(drawn, dir)
        )?,
        _ => {}
    }
    if let Some(w) = tables::censored_warning(&m.plan, &outcome.samples()) {
        if let Print::Brief(what) = print {
            write!(err, "{what}: ")?;
        }
        write!(err, "{w}")?;
    }
    Ok(())
}

/// The configuration and outcome of one `run`, as `--json` prints it: the mission as a
/// sweep's point (the same fields as a row of `trials.csv`), its seed, then the outcome.
#[derive(Debug, Serialize)]
pub struct RunRecord<'a> {
    pub config: &'a Point,
    pub seed: u64,
    #[serde(flatten)]
    pub result: &'a MissionResult,
}

fn run_mission(args: &RunArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let testbed = load_testbed(args.testbed.as_deref())?;
    // The policy's own check (τ must be positive), which its flag parser cannot make;
    // made on the flags as given, before k = ∞ turns any policy into plain sharing.
    if !args.no_sharing && args.policy == PolicyKind::Probabilistic {
        check_tau(args.tau).map_err(|message| CliError::Flag {
            flag: "tau",
            message,
        })?;
    }
    let point = Point {
        testbed: testbed.name().to_string(),
        testbed_hash: format!("{:016x}", testbed.content_hash()),
        robots: args.robots,
        goals: args.goals,
        sharing: !args.no_sharing,
        policy: if args.no_sharing {
            PolicyKind::None
        } else {
            args.policy
        },
        k: Some(args.k),
        tau: Some(args.tau),
        credit: Some(args.credit),
        goal_order: args.goal_order,
        chunk_limit: args.chunk_limit,
        max_steps: args.max_steps,
    }
    .normalised();
    let result = Mission::new(&testbed, point.config(), args.seed)?.run();
    let record = RunRecord {
        config: &point,
        seed: args.seed,
        result: &result,
    };
    if args.json {
        serde_json::to_writer(&mut *out, &record).map_err(io::Error::from)?;
        writeln!(out)?;
    } else {
        print_run(&record, out)?;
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
    if c.credit == Some(Credit::Overheard) {
        sharing.push_str(", overheard credit");
    }
    if c.goal_order == GoalOrder::Shuffled {
        sharing.push_str(", shuffled goal order");
    }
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
