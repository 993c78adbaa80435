//! The pipeline above the layers: a run finished (figures drawn, summary printed), `reproduce` from the thesis's design to REPORT.md (whole, or sharded and merged), and the report rewritten from a folder.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::analysis::claims::ClaimSet;
use crate::analysis::report::{self, ReportInput, RunData, STAGES};
use crate::experiments::folder::{self, FinishedRun, MANIFEST};
use crate::experiments::inputs;
use crate::experiments::lock::FolderLock;
use crate::experiments::merge;
use crate::experiments::outcome::Outcome;
use crate::experiments::progress::Stage;
use crate::experiments::run_error::RunError;
use crate::experiments::run_options::{self, RunOptions};
use crate::experiments::runner;
use crate::experiments::tables;
use crate::experiments::units;
use crate::experiments::{Experiment, Overrides, SpecError, BUILT_IN};
use crate::files;
use crate::pictures::{self, PlotError};
use crate::stats::TTest;

/// The name of the thesis's four experiments run as one plan, and of its folder.
pub const NAME: &str = "reproduce";

/// The report `reproduce` writes into its folder.
pub const REPORT: &str = "REPORT.md";

/// The section a readings search writes into its folder, which a report may include
/// (`--readings DIR`).
pub const READINGS: &str = "READINGS.md";

/// Why the pipeline stopped, saying what and where.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    #[error(transparent)]
    Spec(#[from] SpecError),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("{}: holds no finished run to report on (run `cooplearn reproduce`, or a sweep, first)", .0.display())]
    NothingToReport(PathBuf),
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: io::Error },
    /// `--readings DIR` names a folder without a finished search's section.
    #[error("--readings {}: holds no {READINGS} (run `cooplearn readings --out {}` to the end first)", .0.display(), .0.display())]
    NoReadings(PathBuf),
    /// Standard output or error could not be written.
    #[error("writing output: {0}")]
    Write(#[from] io::Error),
}

/// How much [`finish`] prints of a finished run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Print {
    /// Nothing but warnings.
    Quiet,
    /// One line, for a run inside `reproduce`, named.
    Brief(&'static str),
    /// The summary tables and where the files went.
    Full,
}

/// The line that says what `plot` and a finished sweep drew.
pub fn drew(n: usize, dir: &Path) -> String {
    let figures = if n == 1 { "figure" } else { "figures" };
    format!("drew {n} {figures} (SVG and PNG) in {}", dir.display())
}

/// Runs `exp` into `opts.out` and finishes it as `print` asks.
pub fn sweep(
    exp: &Experiment,
    opts: &RunOptions,
    print: Print,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), ReproduceError> {
    let outcome = runner::run(exp, opts)?;
    finish(&outcome, &opts.out, print, out, err)
}

/// `opts` for running `exp` inside `reproduce`: a folder that already holds every trial
/// of `exp` is resumed, which runs nothing and rewrites what is drawn from the trials, so
/// reproducing again over a finished folder reports it complete. The second value says
/// whether it was.
pub(crate) fn again(
    exp: &Experiment,
    opts: &RunOptions,
) -> Result<(RunOptions, bool), ReproduceError> {
    let complete =
        !opts.force && !opts.resume && folder::holds_complete(&opts.out, &exp.plan, opts.shard)?;
    let opts = RunOptions {
        resume: opts.resume || complete,
        ..opts.clone()
    };
    Ok((opts, complete))
}

/// "1 thread", "2 threads".
fn threads(n: usize) -> String {
    if n == 1 {
        "1 thread".to_string()
    } else {
        format!("{n} threads")
    }
}

/// The line that says a folder already held every trial of its run.
fn complete_line(dir: &Path, outcome: &Outcome) -> String {
    format!(
        "{} already holds all {} trials of this run: nothing to run; its tables and figures \
         are rewritten from them",
        dir.display(),
        outcome.manifest.trials_done
    )
}

/// "12.3 s", or "12.3 s (0.4 s now)" when earlier invocations ran some of the trials
/// and this one ran the rest.
fn seconds(outcome: &Outcome) -> String {
    let total = outcome.manifest.wall_seconds;
    if outcome.ran > 0 && total - outcome.seconds_now >= 0.05 {
        format!("{total:.1} s ({:.1} s now)", outcome.seconds_now)
    } else {
        format!("{total:.1} s")
    }
}

/// Finishes a run: prints what `print` asks, draws its figures (a shard has no tables
/// yet; its figures are drawn when the shards are merged), and warns loudly on standard
/// error of any censored trial.
pub fn finish(
    outcome: &Outcome,
    dir: &Path,
    print: Print,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), ReproduceError> {
    let m = &outcome.manifest;
    for note in &outcome.notes {
        writeln!(err, "{note}")?;
    }
    if let Print::Full = print {
        write!(out, "{}", outcome.summary())?;
        writeln!(out)?;
        let what = if let Some(shard) = m.shard {
            format!("shard {shard}: trials.csv and manifest.json (merge the shards for the tables)")
        } else if outcome.tables.is_empty() {
            "points.csv, trials.csv and manifest.json (the plan has no figures)".to_string()
        } else {
            format!(
                "{} figure tables, points.csv, trials.csv and manifest.json",
                outcome.tables.len()
            )
        };
        writeln!(
            out,
            "wrote {what} to {}: {} trials ({} run now) in {} on {}",
            dir.display(),
            m.trials_done,
            outcome.ran,
            seconds(outcome),
            threads(m.threads)
        )?;
    }
    // A complete sweep with a series has its curve's tables to draw (roc.csv's two
    // figures), even when its plan has none.
    let roc = match m.series_every {
        Some(every) if m.complete && m.shard.is_none() => {
            crate::analysis::roc::write(&m.plan, every, dir)?;
            true
        }
        _ => false,
    };
    let drawn = if outcome.tables.is_empty() && !roc {
        0
    } else {
        pictures::plot_dir(dir)?
    };
    // A run without figures (a readings stage) says nothing of drawing.
    let drawing = if drawn > 0 {
        format!("; {}", drew(drawn, dir))
    } else {
        String::new()
    };
    match print {
        Print::Full if drawn > 0 => writeln!(out, "{}", drew(drawn, dir))?,
        Print::Brief(what) if outcome.ran == 0 && m.complete => writeln!(
            out,
            "{what}: complete, all {} trials already there (run in {}), nothing run{drawing}",
            m.trials_done,
            seconds(outcome),
        )?,
        Print::Brief(what) => writeln!(
            out,
            "{what}: {} trials ({} run now) in {} on {}{drawing}",
            m.trials_done,
            outcome.ran,
            seconds(outcome),
            threads(m.threads),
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

/// The thesis's four experiments as one plan, with `o` applied.
pub fn thesis_design(o: &Overrides) -> Result<Experiment, SpecError> {
    let parts = BUILT_IN
        .iter()
        .map(|b| Experiment::built_in(b.name, o))
        .collect::<Result<Vec<_>, _>>()?;
    Experiment::union(NAME, "Kirke (1998), chapter 4: Experiments 1-4", &parts).map_err(|message| {
        SpecError {
            origin: "experiments".to_string(),
            position: None,
            key: None,
            message,
        }
    })
}

/// Trials per point of each stage beyond the thesis's design, in the order of
/// [`STAGES`]; 0 skips a stage, and the recheck runs only with more trials than the main
/// run.
#[derive(Clone, Copy, Debug)]
pub struct Beyond(pub [u32; STAGES.len()]);

/// What `reproduce` is asked to do.
#[derive(Clone, Debug)]
pub struct Reproduce {
    /// Applied to every plan.
    pub overrides: Overrides,
    /// The main run's options; its folder holds the others as subfolders.
    pub run: RunOptions,
    /// Print nothing but warnings.
    pub quiet: bool,
    /// The runs beyond the thesis's design; `None` for the design alone.
    pub beyond: Option<Beyond>,
    /// A readings search's folder, whose section the report includes.
    pub readings: Option<PathBuf>,
}

impl Reproduce {
    /// How a run inside `reproduce` is printed.
    fn brief(&self, what: &'static str) -> Print {
        if self.quiet {
            Print::Quiet
        } else {
            Print::Brief(what)
        }
    }
}

/// All four experiments into one folder (shared configurations run once), the testbed
/// drawn, the runs beyond the thesis in its subfolders, and REPORT.md.
pub fn reproduce(
    r: &Reproduce,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), ReproduceError> {
    let exp = thesis_design(&r.overrides)?;
    // Read now, so that a wrong folder is named before anything runs.
    let readings = r.readings.as_deref().map(readings_section).transpose()?;
    let mut stages = vec![Run {
        name: "thesis design",
        exp,
        opts: r.run.clone(),
        trials: None,
    }];
    if let Some(beyond) = r.beyond {
        stages.extend(beyond_runs(r, beyond, stages[0].exp.plan.trials)?);
    }
    // What each stage is to run, for the time left overall: a recheck runs only the
    // trials beyond the main run's, and a resumed stage fewer still.
    let sizes: Vec<usize> = stages
        .iter()
        .map(|s| {
            let all = units::units(&s.exp.plan, s.opts.shard).len();
            s.trials.map_or(all, |(main, more)| {
                all / more as usize * (more - main) as usize
            })
        })
        .collect();
    let count = stages.len();
    for (i, run) in stages.iter_mut().enumerate() {
        run.opts.stage = (count > 1).then(|| Stage {
            index: i + 1,
            count,
            name: run.name.to_string(),
            trials_after: sizes[i + 1..].iter().sum(),
        });
    }
    let mut stages = stages.into_iter();
    let main = stages.next().expect("the thesis's design is a stage");
    let print = if r.quiet { Print::Quiet } else { Print::Full };
    let threads = run_options::threads(&main.opts)?;
    let dir = &r.run.out;
    // Held to the end: the subfolders and the report are this run's too.
    let lock = FolderLock::take(dir)?;
    let (opts, complete) = again(&main.exp, &main.opts)?;
    let outcome = runner::run_locked(&main.exp, &opts, threads, &lock)?;
    if complete && !r.quiet {
        writeln!(out, "{}", complete_line(dir, &outcome))?;
    }
    finish(&outcome, dir, print, out, err)?;
    let sharded = r.run.shard.is_some();
    if !sharded {
        draw_testbed(&main.exp, dir, r.quiet, out)?;
    }
    for run in stages {
        if run.trials.is_some() {
            // The recheck starts from the main run's trials: seeds depend on the trial
            // index, so its first trials are these, and only the rest need running.
            if r.run.force || !run.opts.out.join(MANIFEST).exists() {
                folder::seed_from(dir, &run.opts.out)?;
            }
        }
        let (opts, _) = again(&run.exp, &run.opts)?;
        sweep(&run.exp, &opts, r.brief(run.name), out, err)?;
    }
    // A shard holds part of every stage; the testbed and the report come with `merge`.
    if sharded {
        return Ok(());
    }
    let path = write_report(dir, &ClaimSet::thesis(), readings.as_deref())?;
    if !r.quiet {
        writeln!(out, "wrote {}", path.display())?;
    }
    Ok(())
}

/// The testbed the experiments ran on, as the thesis's Figure 1.0 shows it.
fn draw_testbed(
    exp: &Experiment,
    dir: &Path,
    quiet: bool,
    out: &mut dyn Write,
) -> Result<(), ReproduceError> {
    if let Some(testbed) = exp.plan.points.first().map(|p| exp.testbed(p)) {
        pictures::write_testbed(
            testbed,
            Some(&dir.join("testbed.svg")),
            Some(&dir.join("testbed.png")),
        )?;
        if !quiet {
            writeln!(
                out,
                "drew testbed {} as testbed.svg and testbed.png in {}",
                testbed.name(),
                dir.display()
            )?;
        }
    }
    Ok(())
}

/// Whether `dir` holds a shard of `reproduce` (rather than of one sweep).
pub fn is_shard(dir: &Path) -> Result<bool, ReproduceError> {
    Ok(folder::read_manifest(&dir.join(MANIFEST))?
        .is_some_and(|m| m.shard.is_some() && m.plan.name == NAME))
}

/// Merges the shard folders of a sharded `reproduce` into `dir`: every stage as `merge`
/// merges one sweep (with `test` in place of the plans' t-test if given), then the
/// testbed and `REPORT.md`, so that `dir` is what one `reproduce` writes.
pub fn merge_shards(
    dirs: &[PathBuf],
    dir: &Path,
    merging: Merging,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), ReproduceError> {
    let Merging {
        force,
        include_censored,
        test,
        quiet,
    } = merging;
    let outcome = merge::merge(dirs, dir, force, include_censored, test)?;
    let print = |name| match (quiet, name) {
        (true, _) => Print::Quiet,
        (false, None) => Print::Full,
        (false, Some(name)) => Print::Brief(name),
    };
    finish(&outcome, dir, print(None), out, err)?;
    for name in STAGES.map(|s| s.folder) {
        let parts: Vec<PathBuf> = dirs.iter().map(|d| d.join(name)).collect();
        if !parts.iter().any(|p| p.join(MANIFEST).exists()) {
            continue;
        }
        let sub = dir.join(name);
        let outcome = merge::merge(&parts, &sub, force, include_censored, test)?;
        finish(&outcome, &sub, print(Some(name)), out, err)?;
    }
    draw_testbed(&inputs::read(dir).map_err(RunError::from)?, dir, quiet, out)?;
    let path = write_report(dir, &ClaimSet::thesis(), None)?;
    if !quiet {
        writeln!(out, "wrote {}", path.display())?;
    }
    Ok(())
}

/// How `merge` is asked to combine shards: its flags.
#[derive(Clone, Copy, Debug, Default)]
pub struct Merging {
    pub force: bool,
    pub include_censored: bool,
    /// In place of the plan's t-test (`--pooled`).
    pub test: Option<TTest>,
    pub quiet: bool,
}

/// One run of `reproduce`: its name, experiment and options.
struct Run {
    name: &'static str,
    exp: Experiment,
    opts: RunOptions,
    /// For the recheck, the main run's trials per point and its own.
    trials: Option<(u32, u32)>,
}

/// The runs beyond the thesis's design, each in its subfolder of the main run's.
fn beyond_runs(
    r: &Reproduce,
    beyond: Beyond,
    main_trials: u32,
) -> Result<Vec<Run>, ReproduceError> {
    let mut runs = Vec::new();
    for (stage, trials) in STAGES.iter().zip(beyond.0) {
        let overrides = Overrides {
            trials: Some(trials),
            ..r.overrides.clone()
        };
        let opts = RunOptions {
            out: r.run.out.join(stage.folder),
            ..r.run.clone()
        };
        let run = match stage.experiment {
            // The recheck always resumes from the main run's trials (seeded into it), so
            // it runs only with more of them.
            None if trials > main_trials => Run {
                name: stage.folder,
                exp: thesis_design(&overrides)?,
                opts: RunOptions {
                    resume: true,
                    force: false,
                    ..opts
                },
                trials: Some((main_trials, trials)),
            },
            Some(name) if trials > 0 => Run {
                name: stage.folder,
                exp: Experiment::built_in(name, &overrides)?,
                opts,
                trials: None,
            },
            _ => continue,
        };
        runs.push(run);
    }
    Ok(runs)
}

/// The runs of a reproduce folder that its report draws on.
struct Runs {
    thesis: FinishedRun,
    /// The stages' runs, in the order of [`STAGES`].
    beyond: Vec<Option<FinishedRun>>,
    pictures: Vec<String>,
    left_out: Vec<String>,
}

impl Runs {
    /// Reads the finished runs of `dir` and of whichever of its subfolders hold a
    /// finished run of the same `reproduce`; the others are named in `left_out`.
    fn load(dir: &Path) -> Result<Runs, ReproduceError> {
        let thesis = folder::read_finished(dir)?
            .ok_or_else(|| ReproduceError::NothingToReport(dir.to_path_buf()))?;
        let mut left_out = Vec::new();
        let recheck = report::Stage::Recheck.info().folder;
        let mut sub = |name: &str| -> Result<Option<FinishedRun>, ReproduceError> {
            let Some(run) = folder::read_finished(&dir.join(name))? else {
                return Ok(None);
            };
            let why = report::foreign(&thesis.manifest, &run.manifest, name == recheck);
            Ok(match why {
                Some(why) => {
                    left_out.push(format!("`{name}/` {why}"));
                    None
                }
                None => Some(run),
            })
        };
        let beyond = STAGES
            .iter()
            .map(|stage| sub(stage.folder))
            .collect::<Result<_, _>>()?;
        let io = |source| ReproduceError::Io {
            path: dir.to_path_buf(),
            source,
        };
        let mut pictures: Vec<String> = std::fs::read_dir(dir)
            .map_err(io)?
            .flatten()
            .map(|e| e.file_name().to_string_lossy().to_string())
            .filter(|n| n.ends_with(".png"))
            .collect();
        pictures.sort();
        Ok(Runs {
            thesis,
            beyond,
            pictures,
            left_out,
        })
    }

    fn input<'a>(&'a self, claims: &'a ClaimSet) -> ReportInput<'a> {
        ReportInput {
            claims,
            reproduce_folder: self.thesis.manifest.plan.name == NAME,
            thesis: RunData {
                manifest: &self.thesis.manifest,
                records: &self.thesis.records,
                folder: ".",
            },
            beyond: std::array::from_fn(|i| {
                self.beyond[i].as_ref().map(|r| RunData {
                    manifest: &r.manifest,
                    records: &r.records,
                    folder: STAGES[i].folder,
                })
            }),
            pictures: self.pictures.clone(),
            left_out: self.left_out.clone(),
        }
    }
}

/// `cooplearn report`: rewrites `REPORT.md` in a result folder, scoring `claims`,
/// holding the folder's lock so that no run is writing the trials it reads, with the
/// section of the readings search in `readings` if given.
pub fn report(
    dir: &Path,
    claims: &ClaimSet,
    readings: Option<&Path>,
) -> Result<PathBuf, ReproduceError> {
    if !dir.is_dir() {
        return Err(ReproduceError::NothingToReport(dir.to_path_buf()));
    }
    let readings = readings.map(readings_section).transpose()?;
    let _lock = FolderLock::take(dir)?;
    write_report(dir, claims, readings.as_deref())
}

/// The section of the readings search in `dir`, under its own heading with a line
/// that names the folder it came from.
pub fn readings_section(dir: &Path) -> Result<String, ReproduceError> {
    let text = std::fs::read_to_string(dir.join(READINGS))
        .map_err(|_| ReproduceError::NoReadings(dir.to_path_buf()))?;
    let (heading, rest) = text.split_once('\n').unwrap_or((&text, ""));
    Ok(format!(
        "{heading}\n\nFrom the readings search in `{}` (its {READINGS}).\n{rest}",
        dir.display()
    ))
}

/// Writes `REPORT.md` in a result folder, scoring `claims` on its trials and on those
/// of whichever subfolders (recheck, policies, sensitivity, large teams) hold a finished
/// run of the same `reproduce`, and ending with the `readings` section if given.
pub fn write_report(
    dir: &Path,
    claims: &ClaimSet,
    readings: Option<&str>,
) -> Result<PathBuf, ReproduceError> {
    let runs = Runs::load(dir)?;
    let mut text = report::markdown(&runs.input(claims));
    if let Some(section) = readings {
        text.push('\n');
        text.push_str(section);
    }
    let path = dir.join(REPORT);
    files::write_atomically(&path, text.as_bytes()).map_err(|source| ReproduceError::Io {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}
