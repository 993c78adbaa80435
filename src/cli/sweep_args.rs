//! The flags every sweep command shares, and those of `reproduce` and `readings`, turned into what the library runs.

use std::path::{Path, PathBuf};

use clap::Args;

use super::error::CliError;
use crate::analysis::report::STAGES;
use crate::experiments::run_options::{self, RunOptions};
use crate::experiments::shard::Shard;
use crate::experiments::{Overrides, MAX_TRIALS};
use crate::reproduce::{self, Beyond, Reproduce};
use crate::search::race::Race;
use crate::search::Search;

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
    /// Write series.csv (every robot's relative utility, credits and goals left every N steps of every trial) and the alarm's ROC from it (roc.csv).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..), conflicts_with = "shard")]
    pub series_every: Option<u64>,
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

    pub(super) fn options(&self, name: &str) -> Result<RunOptions, CliError> {
        let threads = threads_flag(self.threads)?;
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| Path::new("results").join(name));
        check_resumable(self.resume, &out)?;
        Ok(RunOptions {
            out,
            threads,
            resume: self.resume,
            force: self.force,
            shard: self.shard,
            progress: !self.quiet,
            stage: None,
            include_censored: self.include_censored,
            series_every: self.series_every,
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
    /// Trials per point of Experiment 3 under the global rules
    /// (experiments/global-goals.json); 0 to skip.
    #[arg(long, default_value_t = 10, value_name = "N")]
    pub global_goals_trials: u32,
    /// Trials per point of Experiment 4 under the global rules
    /// (experiments/global-population.json); 0 to skip.
    #[arg(long, default_value_t = 10, value_name = "N")]
    pub global_population_trials: u32,
    /// Trials per point of the subgoal ratio across k (experiments/subgoals.json); 0 to
    /// skip.
    #[arg(long, default_value_t = 30, value_name = "N")]
    pub subgoal_trials: u32,
    /// Trials per point of Experiment 2 under random and directed search
    /// (experiments/directed.json); 0 to skip.
    #[arg(long, default_value_t = 10, value_name = "N")]
    pub directed_trials: u32,
    /// Trials per point of §5.2's alarm on a faulty robot (experiments/malfunction.json,
    /// 180 points); 0 to skip.
    #[arg(long, default_value_t = 2, value_name = "N")]
    pub malfunction_trials: u32,
    /// Trials per point of the alarm in a world that changes under the robots
    /// (experiments/changing.json, 16 points); 0 to skip.
    #[arg(long, default_value_t = 2, value_name = "N")]
    pub changing_trials: u32,
    /// Trials per point of §5.2's task co-operation (experiments/rtc.json, 27 points); 0
    /// to skip.
    #[arg(long, default_value_t = 10, value_name = "N")]
    pub rtc_trials: u32,
    /// The thesis's design only: no recheck, policy comparison, sensitivity sweep,
    /// larger teams, global rules, subgoal ratio, directed search, malfunction, changing
    /// world or task co-operation.
    #[arg(long)]
    pub thesis_only: bool,
    /// End REPORT.md with the section of the readings search in this folder (its
    /// READINGS.md, from `cooplearn readings --out DIR`).
    #[arg(long, value_name = "DIR")]
    pub readings: Option<PathBuf>,
}

impl ReproduceArgs {
    /// The trials per point of each stage beyond the thesis's design, in the order of
    /// [`STAGES`] (whose `trials_flag` names each flag; a test holds them together).
    pub(super) fn stage_trials(&self) -> [u32; STAGES.len()] {
        [
            self.recheck_trials,
            self.policy_trials,
            self.sensitivity_trials,
            self.large_team_trials,
            self.global_goals_trials,
            self.global_population_trials,
            self.subgoal_trials,
            self.directed_trials,
            self.malfunction_trials,
            self.changing_trials,
            self.rtc_trials,
        ]
    }

    /// What `reproduce` is to do, or why these flags cannot ask it.
    pub(super) fn reproduce(&self) -> Result<Reproduce, CliError> {
        Ok(Reproduce {
            overrides: self.sweep.overrides(),
            run: self.sweep.options(reproduce::NAME)?,
            quiet: self.sweep.quiet,
            beyond: (!self.thesis_only).then_some(Beyond(self.stage_trials())),
            readings: self.readings.clone(),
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
    /// Common random numbers: trial t of a point gets the same seed under every reading
    /// (from the team, goals and sharing rule only), so readings are compared on the
    /// same random streams.
    #[arg(long)]
    pub common_seeds: bool,
    /// After the confirmation, a fourth stage: seven options (credit, credit_for,
    /// counter_prior, rgc_goal, rgc_when, regenerate, M) in a 64-run design of
    /// resolution VI on Experiments 1 and 2, for their two-factor interactions
    /// (interactions.csv, figI1, figI2 and a READINGS.md section).
    #[arg(long)]
    pub interactions: bool,
}

/// `cooplearn race`'s flags.
#[derive(Debug, Args)]
pub struct RaceArgs {
    /// The race's total number of trials (a reading's block of Experiments 1 and 2 at
    /// 10 trials a point is 230).
    #[arg(long, default_value_t = 60_000, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
    pub budget: u64,
    /// Base seed of the blocks and of the race's own draws.
    #[arg(long, default_value_t = crate::experiments::DEFAULT_SEED, value_name = "S")]
    pub seed: u64,
    /// Worker threads (default: all cores; at most 4 × the cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub threads: Option<u64>,
    /// The race's folder: race.csv, and each block a subfolder of race/.
    #[arg(long, value_name = "DIR", default_value = "results/race")]
    pub out: PathBuf,
    /// Continue a block whose trials are partly there (after a kill, say).
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Replace results already in the blocks' folders.
    #[arg(long)]
    pub force: bool,
    /// No progress and no summary lines.
    #[arg(long)]
    pub quiet: bool,
    /// Step limit per mission (default: the experiments', 2,000,000).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub max_steps: Option<u64>,
}

impl RaceArgs {
    pub(super) fn race(&self) -> Result<Race, CliError> {
        let threads = threads_flag(self.threads)?;
        check_resumable(self.resume, &self.out)?;
        Ok(Race {
            budget: self.budget as usize,
            seed: self.seed,
            max_steps: self.max_steps,
            run: RunOptions {
                out: self.out.clone(),
                threads,
                resume: self.resume,
                force: self.force,
                shard: None,
                progress: !self.quiet,
                stage: None,
                include_censored: false,
                series_every: None,
            },
            quiet: self.quiet,
        })
    }
}

impl ReadingsArgs {
    pub(super) fn search(&self) -> Result<Search, CliError> {
        let threads = threads_flag(self.threads)?;
        check_resumable(self.resume, &self.out)?;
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
                series_every: None,
            },
            confirm: self.confirm,
            common_seeds: self.common_seeds,
            interactions: self.interactions,
            quiet: self.quiet,
        })
    }
}

/// Refuses `--resume` into a folder that does not exist: a mistyped path would
/// otherwise start a fresh run unnoticed. (Slurm's array tasks make their shard's
/// folder before they resume it: see `experiments::slurm`.)
fn check_resumable(resume: bool, out: &Path) -> Result<(), CliError> {
    if resume && !out.is_dir() {
        return Err(CliError::Flag {
            flag: "resume",
            message: format!(
                "nothing to resume in {}: no such folder (check the path, or leave out \
                 --resume to start a run there)",
                out.display()
            ),
        });
    }
    Ok(())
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

#[cfg(test)]
mod tests {
    use clap::Parser;

    use super::super::args::{Cli, Command};
    use crate::analysis::report::STAGES;

    /// Each stage's flag in the table is the flag that sets that stage's trials.
    #[test]
    fn each_stage_flag_sets_its_stage() {
        for (i, stage) in STAGES.iter().enumerate() {
            let cli = Cli::try_parse_from(["cooplearn", "reproduce", stage.trials_flag, "7"])
                .unwrap_or_else(|e| panic!("{}: {e}", stage.trials_flag));
            let Command::Reproduce(r) = cli.command else {
                panic!("reproduce parsed as another command")
            };
            let trials = r.stage_trials();
            assert_eq!(trials[i], 7, "{}", stage.trials_flag);
            assert!(trials.iter().enumerate().all(|(j, &t)| j == i || t != 7));
        }
    }
}
