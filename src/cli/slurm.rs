//! `cooplearn slurm`: a sweep's or `reproduce`'s command line turned into a Slurm array job of its shards and the merge job after it, and submitted on request.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::args::{SlurmArgs, SlurmCommand};
use super::error::CliError;
use super::sweep::read_spec;
use super::sweep_args::{ReadingsArgs, SweepArgs};
use crate::analysis::report::STAGES;
use crate::experiments::folder::MANIFEST;
use crate::experiments::slurm::{self, SlurmJob, StagedJob};
use crate::experiments::Experiment;
use crate::reproduce;
use crate::search;

/// `path` made absolute against the working folder, as a job that starts elsewhere
/// needs it.
fn absolute(path: &Path) -> Result<PathBuf, CliError> {
    std::path::absolute(path).map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// The flags of `a` that every shard passes on, paths absolute. The flags each task
/// sets itself are refused: Slurm decides them.
fn sweep_flags(a: &SweepArgs) -> Result<Vec<String>, CliError> {
    let refuse = |flag: &'static str, why: &str| {
        Err(CliError::Flag {
            flag,
            message: format!("cooplearn slurm sets it: {why}"),
        })
    };
    if a.shard.is_some() {
        return refuse("shard", "each array task runs one shard of --tasks");
    }
    if a.threads.is_some() {
        return refuse("threads", "each task runs --cpus-per-task threads");
    }
    if a.series_every.is_some() {
        return Err(CliError::Flag {
            flag: "series-every",
            message: "a series is not sharded (merge has no series.csv to join): run the \
                      sweep itself, not as a Slurm array"
                .to_string(),
        });
    }
    let mut flags = Vec::new();
    let mut value = |flag: &str, v: Option<String>| {
        if let Some(v) = v {
            flags.push(flag.to_string());
            flags.push(v);
        }
    };
    value("--trials", a.trials.map(|t| t.to_string()));
    value("--seed", a.seed.map(|s| s.to_string()));
    value("--max-steps", a.max_steps.map(|s| s.to_string()));
    // A built-in testbed's name stays a name; a file becomes its absolute path.
    let testbed = match &a.testbed {
        Some(t) if t.exists() => Some(absolute(t)?.display().to_string()),
        t => t.as_ref().map(|t| t.display().to_string()),
    };
    value("--testbed", testbed);
    for (on, flag) in [
        (a.pooled, "--pooled"),
        (a.include_censored, "--include-censored"),
        (a.quiet, "--quiet"),
    ] {
        if on {
            flags.push(flag.to_string());
        }
    }
    Ok(flags)
}

/// The command each task runs (without the per-task flags), the experiment it runs
/// (read now, so a bad spec is reported before anything is queued) and its sweep flags.
fn command(job: &SlurmCommand) -> Result<(Vec<String>, Experiment, &SweepArgs), CliError> {
    fn built_in<'a>(
        name: &str,
        a: &'a SweepArgs,
    ) -> Result<(Vec<String>, Experiment, &'a SweepArgs), CliError> {
        let exp = Experiment::built_in(name, &a.overrides())?;
        let mut words = vec![name.to_string()];
        words.extend(sweep_flags(a)?);
        Ok((words, exp, a))
    }
    match job {
        SlurmCommand::Sweep { spec, args } => {
            let exp = read_spec(spec, args)?;
            let mut words = vec![
                "sweep".to_string(),
                "--spec".to_string(),
                absolute(spec)?.display().to_string(),
            ];
            words.extend(sweep_flags(args)?);
            Ok((words, exp, args))
        }
        SlurmCommand::Reproduce(r) => {
            if r.readings.is_some() {
                // The report is written by the merge job, after the array.
                return Err(CliError::Flag {
                    flag: "readings",
                    message: "the merge job writes the report without it; add the section \
                              after the merge with `cooplearn report DIR --readings R`"
                        .to_string(),
                });
            }
            let exp = reproduce::thesis_design(&r.sweep.overrides())?;
            let mut words = vec![reproduce::NAME.to_string()];
            words.extend(sweep_flags(&r.sweep)?);
            for (stage, n) in STAGES.iter().zip(r.stage_trials()) {
                words.extend([stage.trials_flag.to_string(), n.to_string()]);
            }
            if r.thesis_only {
                words.push("--thesis-only".to_string());
            }
            Ok((words, exp, &r.sweep))
        }
        SlurmCommand::BuiltIn(b) => built_in(b.experiment.name, &b.args),
        SlurmCommand::Readings(_) => {
            unreachable!("`slurm` writes the readings search as a staged job")
        }
    }
}

/// `cooplearn slurm readings`: the search's stages as a chain of array and merge jobs,
/// then the job that writes READINGS.md.
fn readings(
    a: &SlurmArgs,
    r: &ReadingsArgs,
    tasks: u32,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    if r.shard.is_some() {
        return Err(CliError::Flag {
            flag: "shard",
            message: "cooplearn slurm sets it: each array task runs one shard of --tasks"
                .to_string(),
        });
    }
    if r.threads.is_some() {
        return Err(CliError::Flag {
            flag: "threads",
            message: "cooplearn slurm sets it: each task runs --cpus-per-task threads".to_string(),
        });
    }
    let search = r.search()?;
    check_tasks(tasks, &search::first_stage(&search)?, err)?;
    let words = readings_words(r);
    let dir = absolute(&r.out)?;
    let program = std::env::current_exe().map_err(|source| CliError::Read {
        path: PathBuf::from("the cooplearn binary"),
        source,
    })?;
    let job = StagedJob {
        job: SlurmJob {
            name: search::NAME.to_string(),
            program,
            command: words,
            merge_flags: Vec::new(),
            tasks,
            out: dir.clone(),
            partition: a.partition.clone(),
            time: a.time.clone(),
            cpus_per_task: a.cpus_per_task,
        },
        stages: search::STAGES
            .iter()
            .copied()
            .chain(r.interactions.then_some(search::FOLLOW_UP))
            .map(String::from)
            .collect(),
    };
    job.job.check()?;
    clear_stages(&job, r.force)?;
    let scripts = job.write()?;
    writeln!(
        out,
        "wrote {} ({tasks} array tasks, submitted once per stage), a merge job for each of \
         the {} stages, {} and {} in {}",
        slurm::ARRAY_SCRIPT,
        job.stages.len(),
        slurm::FINISH_SCRIPT,
        slurm::SUBMIT_SCRIPT,
        job.job.slurm_dir().display()
    )?;
    if a.submit {
        let ids = slurm::submit_staged(&scripts)?;
        writeln!(
            out,
            "submitted jobs {} (each after the one before succeeds); the search goes to {}",
            ids.join(", "),
            dir.display()
        )?;
    } else {
        writeln!(out, "submit them with: bash {}", scripts.submit.display())?;
    }
    Ok(())
}

/// The readings search's command line, as each job passes it on.
fn readings_words(r: &ReadingsArgs) -> Vec<String> {
    let mut words = vec![
        search::NAME.to_string(),
        "--trials".to_string(),
        r.trials.to_string(),
        "--seed".to_string(),
        r.seed.to_string(),
        "--confirm".to_string(),
        r.confirm.to_string(),
    ];
    if let Some(m) = r.max_steps {
        words.extend(["--max-steps".to_string(), m.to_string()]);
    }
    for (on, flag) in [
        (r.common_seeds, "--common-seeds"),
        (r.interactions, "--interactions"),
        (r.quiet, "--quiet"),
    ] {
        if on {
            words.push(flag.to_string());
        }
    }
    words
}

/// Refuses a search folder that already holds a stage, unless `force`, which removes
/// every stage and shard folder so the job starts over.
fn clear_stages(job: &StagedJob, force: bool) -> Result<(), CliError> {
    let dir = &job.job.out;
    let mut folders: Vec<PathBuf> = Vec::new();
    for stage in &job.stages {
        folders.push(dir.join(stage));
        folders.extend(
            (1..=job.job.tasks)
                .map(|i| dir.join(format!("{stage}.shard-{i}-of-{}", job.job.tasks))),
        );
    }
    let held = folders.iter().find(|f| f.join(MANIFEST).exists());
    match held {
        Some(f) if !force => Err(CliError::Flag {
            flag: "out",
            message: format!(
                "{} already holds results; use --force to replace them (and start the \
                 stages over)",
                f.display()
            ),
        }),
        _ if force => {
            for f in folders {
                match std::fs::remove_dir_all(&f) {
                    Ok(()) => {}
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                    Err(source) => return Err(CliError::Read { path: f, source }),
                }
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// Refuses an output folder that already holds results, unless `force`, which also removes
/// the shard folders of an earlier job so its shards start over.
fn clear_old(job: &SlurmJob, dir: &Path, force: bool) -> Result<(), CliError> {
    if dir.join(MANIFEST).exists() && !force {
        return Err(CliError::Flag {
            flag: "out",
            message: format!(
                "{} already holds results; use --force to replace them (and start the \
                 shards over)",
                dir.display()
            ),
        });
    }
    if force {
        for i in 1..=job.tasks {
            let shard = job.shard_dir(i);
            match std::fs::remove_dir_all(&shard) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(source) => {
                    return Err(CliError::Read {
                        path: shard,
                        source,
                    })
                }
            }
        }
    }
    Ok(())
}

/// The largest job array Slurm accepts unless a cluster raises it (`MaxArraySize`'s
/// default, 1001: indices 0 to 1000).
const DEFAULT_MAX_ARRAY_SIZE: u32 = 1001;

/// Refuses more array tasks than the run has trials (a task with none would only start,
/// find nothing to do and leave an empty shard), and warns above Slurm's default largest
/// array. For `reproduce`, the trials of the thesis's design, the first stage.
fn check_tasks(tasks: u32, exp: &Experiment, err: &mut dyn Write) -> Result<(), CliError> {
    let trials = exp.plan.points.len() as u64 * u64::from(exp.plan.trials);
    if u64::from(tasks) > trials {
        return Err(CliError::Flag {
            flag: "tasks",
            message: format!(
                "{tasks} tasks for {trials} trials: at most one task per trial, so at most {trials}"
            ),
        });
    }
    if tasks > DEFAULT_MAX_ARRAY_SIZE {
        writeln!(
            err,
            "warning: --tasks {tasks} is above {DEFAULT_MAX_ARRAY_SIZE}, the largest job array \
             Slurm accepts by default (MaxArraySize); sbatch refuses it unless your cluster \
             raised that limit"
        )?;
    }
    Ok(())
}

/// Writes the job's scripts under its output folder and, with `--submit`, submits them.
pub fn slurm(a: &SlurmArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<(), CliError> {
    let tasks = a.tasks.ok_or_else(|| CliError::Flag {
        flag: "tasks",
        message: "how many array tasks (shards) to split the run into is required".to_string(),
    })?;
    if let SlurmCommand::Readings(r) = &a.job {
        return readings(a, r, tasks, out, err);
    }
    let (words, exp, args) = command(&a.job)?;
    check_tasks(tasks, &exp, err)?;
    let dir = absolute(
        &args
            .out
            .clone()
            .unwrap_or_else(|| Path::new("results").join(&exp.plan.name)),
    )?;
    let program = std::env::current_exe().map_err(|source| CliError::Read {
        path: PathBuf::from("the cooplearn binary"),
        source,
    })?;
    let job = SlurmJob {
        name: exp.plan.name.clone(),
        program,
        command: words,
        merge_flags: if args.include_censored {
            vec!["--include-censored".to_string()]
        } else {
            Vec::new()
        },
        tasks,
        out: dir.clone(),
        partition: a.partition.clone(),
        time: a.time.clone(),
        cpus_per_task: a.cpus_per_task,
    };
    job.check()?;
    clear_old(&job, &dir, args.force)?;
    let scripts = job.write()?;
    writeln!(
        out,
        "wrote {} ({tasks} array tasks), {} and {} in {}",
        slurm::ARRAY_SCRIPT,
        slurm::MERGE_SCRIPT,
        slurm::SUBMIT_SCRIPT,
        job.slurm_dir().display()
    )?;
    if a.submit {
        let ids = slurm::submit(&scripts)?;
        writeln!(
            out,
            "submitted array job {} ({tasks} tasks) and merge job {} (after the array \
             succeeds); the result goes to {}",
            ids.array,
            ids.merge,
            dir.display()
        )?;
    } else {
        writeln!(out, "submit both with: bash {}", scripts.submit.display())?;
    }
    Ok(())
}
