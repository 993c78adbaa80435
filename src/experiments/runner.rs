//! Running a plan: every (point, trial) pair in parallel, each finished trial logged at once so a killed run resumes.

use std::collections::HashSet;
use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;

use crate::experiments::faults::{run_point, run_point_sampled};
use crate::experiments::folder::{self, io_at, Found, Manifest, TestbedInfo, MANIFEST, TRIALS};
use crate::experiments::inputs::{self};
use crate::experiments::lock::FolderLock;
use crate::experiments::outcome::Outcome;
use crate::experiments::progress::Progress;
use crate::experiments::run_error::RunError;
use crate::experiments::run_options::{threads, RunOptions};
use crate::experiments::series::{self, SeriesRecord, SERIES};
use crate::experiments::trials::{TrialLog, TrialRecord};
use crate::experiments::units::{units, Order, Unit};
use crate::experiments::{Experiment, Plan};

/// Runs `todo` on `threads` workers, appending each finished trial to `trials.csv` in
/// `opts.out` as it comes; returns the new trials in the order they finished.
fn run_units(
    exp: &Experiment,
    todo: &[Unit],
    threads: usize,
    opts: &RunOptions,
) -> Result<Vec<TrialRecord>, RunError> {
    let plan = &exp.plan;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| RunError::Threads(e.to_string()))?;
    let trials_path = opts.out.join(TRIALS);
    let series_path = opts.out.join(SERIES);
    let series_log = match opts.series_every {
        Some(_) => Some(TrialLog::<SeriesRecord>::open(&series_path)?),
        None => None,
    };
    // One lock for both logs: a trial's series rows are all written before its trial
    // row, so a trial `trials.csv` holds has its whole series.
    let log = Mutex::new((TrialLog::open(&trials_path)?, series_log));
    let progress = Progress::new(opts.progress, todo.len(), opts.stage.clone());
    let new: Mutex<Vec<TrialRecord>> = Mutex::new(Vec::with_capacity(todo.len()));
    pool.install(|| {
        todo.par_iter().with_max_len(1).try_for_each(|u| {
            let point = &plan.points[u.point];
            let seed = plan.trial_seed(point, u.trial);
            let testbed = exp.testbed(point);
            let (result, samples) = match opts.series_every {
                Some(every) => run_point_sampled(testbed, point, seed, every)?,
                None => (run_point(testbed, point, seed)?, Vec::new()),
            };
            let record = TrialRecord::new(point, u.trial, seed, &result);
            let rows: Vec<SeriesRecord> = samples
                .into_iter()
                .map(|s| SeriesRecord::new(u.point, u.trial, seed, s))
                .collect();
            let mut logs = log.lock().unwrap();
            if let Some(s) = &mut logs.1 {
                s.append_all(&rows).map_err(io_at(&series_path))?;
            }
            logs.0.append(&record).map_err(io_at(&trials_path))?;
            drop(logs);
            new.lock().unwrap().push(record);
            progress.inc();
            Ok::<(), RunError>(())
        })
    })?;
    progress.finish();
    Ok(new.into_inner().unwrap())
}

/// Runs an experiment into `opts.out`, holding the folder's lock throughout.
pub fn run(exp: &Experiment, opts: &RunOptions) -> Result<Outcome, RunError> {
    let threads = threads(opts)?;
    let lock = FolderLock::take(&opts.out)?;
    run_locked(exp, opts, threads, &lock)
}

/// Runs an experiment into `opts.out`, whose lock the caller holds, on at most `threads`
/// workers (never more than there are trials to run).
pub fn run_locked(
    exp: &Experiment,
    opts: &RunOptions,
    threads: usize,
    lock: &FolderLock,
) -> Result<Outcome, RunError> {
    debug_assert_eq!(lock.dir(), opts.out);
    let start = Instant::now();
    let plan = &exp.plan;
    let order = Order::of(plan);
    let found = folder::prepare(plan, &order, opts.shard, opts, true)?;
    let notes = rebuilt_note(exp, &order, &found, &opts.out)?
        .into_iter()
        .chain(extends_note(plan, &found, &opts.out))
        .collect();
    check_series(&found, opts)?;
    let kept = found.records;

    let all = units(plan, opts.shard);
    let done: HashSet<usize> = kept.iter().filter_map(|r| order.position(r)).collect();
    let todo: Vec<Unit> = all
        .iter()
        .copied()
        .filter(|u| !done.contains(&u.index(plan)))
        .collect();
    let workers = threads.min(todo.len()).max(1);
    let before = found.previous.as_ref();

    if opts.force {
        folder::clear(&opts.out)?;
    }
    rewrite_series(plan, opts, Some(&done))?;
    let mut m = Manifest::new(
        plan,
        TestbedInfo::of(exp),
        opts.shard,
        all.len(),
        opts.include_censored,
        match before {
            Some(b) if todo.is_empty() => b.threads,
            _ => workers,
        },
    );
    let earlier = before.map_or(0.0, |b| b.wall_seconds);
    m.series_every = opts.series_every;
    m.update(&kept, earlier);
    m.write(&opts.out)?;
    inputs::write(&opts.out, exp)?;

    let new = run_units(exp, &todo, workers, opts)?;
    let mut records = kept;
    records.extend(new);
    let records = order.sorted(records);
    folder::write_trials(&opts.out, &records)?;
    rewrite_series(plan, opts, None)?;
    let complete_sweep = opts.shard.is_none() && records.len() == all.len();
    let tables = if complete_sweep {
        folder::write_tables(plan, &records, &opts.out, opts.include_censored)?
    } else {
        Vec::new()
    };
    let seconds_now = start.elapsed().as_secs_f64();
    // The time it took to run the folder's trials: an invocation that ran none (a
    // complete folder resumed) adds none.
    m.update(
        &records,
        earlier + if todo.is_empty() { 0.0 } else { seconds_now },
    );
    m.write(&opts.out)?;
    Ok(Outcome {
        manifest: m,
        records,
        tables,
        ran: todo.len(),
        seconds_now,
        notes,
    })
}

/// Under `--series-every`, rewrites `series.csv` in plan order: before the trials run,
/// with only the trials of plan positions `done` (a kill may have left the series of
/// trials `trials.csv` does not hold); at the end, all of it.
fn rewrite_series(
    plan: &Plan,
    opts: &RunOptions,
    done: Option<&HashSet<usize>>,
) -> Result<(), RunError> {
    if opts.series_every.is_none() {
        return Ok(());
    }
    let path = opts.out.join(SERIES);
    let trials = plan.trials as usize;
    let held: Option<HashSet<(usize, u32)>> = done.map(|d| {
        d.iter()
            .map(|&i| (i / trials, (i % trials) as u32))
            .collect()
    });
    series::rewrite(&path, held.as_ref()).map_err(io_at(&path))
}

/// Refuses to resume a folder whose trials were sampled into `series.csv` under
/// another `--series-every` (or not at all), which would leave a series with trials
/// missing or sampled at two intervals.
fn check_series(found: &Found, opts: &RunOptions) -> Result<(), RunError> {
    let had = match (&found.previous, found.records.is_empty()) {
        (_, true) => return Ok(()),
        (Some(m), false) => m.series_every,
        (None, false) if opts.series_every.is_none() => return Ok(()),
        (None, false) => {
            return Err(RunError::Folder {
                path: opts.out.clone(),
                message: format!(
                    "--series-every: the trials kept here have no manifest to say they were \
                     sampled into {SERIES}; use --force to run them again with the series"
                ),
            })
        }
    };
    if had == opts.series_every {
        return Ok(());
    }
    let said = |n: Option<u64>| {
        n.map_or("no --series-every".to_string(), |n| {
            format!("--series-every {n}")
        })
    };
    Err(RunError::Folder {
        path: opts.out.clone(),
        message: format!(
            "--series-every: its trials ran with {}, this run asks for {}; resume with the same, \
             or use --force to replace them",
            said(had),
            said(opts.series_every)
        ),
    })
}

/// The note a run gives when it kept the trials of a folder that had no manifest, once
/// the first of them recomputes the same.
fn rebuilt_note(
    exp: &Experiment,
    order: &Order,
    found: &Found,
    out: &Path,
) -> Result<Option<String>, RunError> {
    let Some(first) = found.records.first().filter(|_| found.rebuilt) else {
        return Ok(None);
    };
    check_recomputed(exp, order, first, out)?;
    Ok(Some(format!(
        "{}: no {MANIFEST} beside {TRIALS}; rebuilt it from the spec, keeping the {} \
         trials there (each a trial this run plans, with its seed; the first recomputed \
         the same)",
        out.display(),
        found.records.len()
    )))
}

/// Says so when `--resume` asks for more trials per point than the folder's run had:
/// the folder is extended (its trials kept, the new ones run), which is useful but
/// would otherwise pass unnoticed (a mistyped `--trials`).
fn extends_note(plan: &Plan, found: &Found, out: &Path) -> Option<String> {
    let had = found.previous.as_ref()?.plan.trials;
    (had < plan.trials).then(|| {
        format!(
            "note: {} held {had} trials per point; --resume extends it to {} (its trials \
             kept, the new ones run)",
            out.display(),
            plan.trials
        )
    })
}

/// Runs the trial of `kept` again and checks this build computes the same row: with no
/// manifest to say which program wrote a folder's trials, one recomputed trial is the
/// check that they are this program's.
fn check_recomputed(
    exp: &Experiment,
    order: &Order,
    kept: &TrialRecord,
    out: &Path,
) -> Result<(), RunError> {
    let unit = order.position(kept).expect("checked against the plan");
    let point = &exp.plan.points[unit / exp.plan.trials as usize];
    let result = run_point(exp.testbed(point), point, kept.seed)?;
    if TrialRecord::new(point, kept.trial, kept.seed, &result) != *kept {
        return Err(RunError::Folder {
            path: out.to_path_buf(),
            message: format!(
                "has no {MANIFEST}, and trial {} at {} of its {TRIALS} is not what this build \
                 computes for it: its trials are of another program or were changed; use \
                 --force to replace them",
                kept.trial,
                point.key()
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    pub(crate) use crate::files::scratch;
    use std::path::{Path, PathBuf};

    use super::*;
    use crate::experiments::run_options::{check_threads, cores, max_threads};
    use crate::experiments::trials;
    use crate::experiments::Overrides;

    /// The small fixed-seed sweep of the integration tests (6 points, 2 trials each),
    /// with `seed` as its base seed.
    pub(crate) fn small(seed: u64) -> Experiment {
        let text = include_str!("../../tests/fixtures/specs/small.json");
        let o = Overrides {
            seed: Some(seed),
            ..Overrides::default()
        };
        Experiment::from_spec("small.json", text, Path::new(""), &o).unwrap()
    }

    pub(crate) fn options(out: &Path) -> RunOptions {
        RunOptions {
            out: out.to_path_buf(),
            threads: Some(2),
            ..RunOptions::default()
        }
    }

    #[test]
    fn resume_keeps_the_valid_rows_and_runs_only_the_missing_trials() {
        let dir = scratch("resume");
        let exp = small(7);
        let whole = run(&exp, &options(&dir.join("whole"))).unwrap();
        assert_eq!(whole.ran, 12);
        let full_csv = std::fs::read_to_string(dir.join("whole").join(TRIALS)).unwrap();

        // A run killed after five trials, half-way through writing a sixth.
        let cut = dir.join("cut");
        std::fs::create_dir_all(&cut).unwrap();
        std::fs::copy(
            dir.join("whole").join(folder::MANIFEST),
            cut.join(folder::MANIFEST),
        )
        .unwrap();
        let lines: Vec<&str> = full_csv.lines().collect();
        let mut partial = lines[..6].join("\n");
        partial.push('\n');
        partial.push_str(&lines[6][..20]);
        std::fs::write(cut.join(TRIALS), partial).unwrap();

        let resumed = run(
            &exp,
            &RunOptions {
                resume: true,
                ..options(&cut)
            },
        )
        .unwrap();
        assert_eq!(resumed.ran, 7, "only the trials not in the folder run");
        assert_eq!(resumed.records, whole.records);
        assert_eq!(std::fs::read_to_string(cut.join(TRIALS)).unwrap(), full_csv);
        assert!(resumed.manifest.complete);
        assert_eq!(resumed.tables, whole.tables);
    }

    #[test]
    fn resume_refuses_a_trial_with_another_seed_and_a_folder_needs_a_flag() {
        let dir = scratch("seed");
        let exp = small(7);
        let whole = run(&exp, &options(&dir)).unwrap();
        let again = run(&exp, &options(&dir)).err().unwrap().to_string();
        assert!(
            again.ends_with(
                "already holds results of this run; use --resume to continue them or --force \
                 to replace them"
            ),
            "{again}"
        );
        let mut records = whole.records.clone();
        records[3].seed += 1;
        trials::write_atomically(&dir.join(TRIALS), &records).unwrap();
        let resume = RunOptions {
            resume: true,
            ..options(&dir)
        };
        let e = run(&exp, &resume).err().unwrap().to_string();
        assert!(
            e.contains(&format!(
                "has trial {} at {} with seed {}, but its seed is {}",
                records[3].trial,
                records[3].point().key(),
                records[3].seed,
                whole.records[3].seed
            )),
            "{e}"
        );
        // --force starts over, and comes to the same trials.
        let forced = RunOptions {
            force: true,
            ..options(&dir)
        };
        assert_eq!(run(&exp, &forced).unwrap().records, whole.records);
    }

    /// The small sweep run whole into `dir/whole`, and `dir/cut` holding its first five
    /// trials and `manifest` (or none): a run killed part-way.
    fn whole_and_cut(dir: &Path, manifest: Option<&Manifest>) -> (Outcome, PathBuf) {
        let whole = run(&small(7), &options(&dir.join("whole"))).unwrap();
        let cut = dir.join("cut");
        std::fs::create_dir_all(&cut).unwrap();
        if let Some(m) = manifest {
            m.write(&cut).unwrap();
        }
        trials::write_atomically(&cut.join(TRIALS), &whole.records[..5]).unwrap();
        (whole, cut)
    }

    fn resume(out: &Path) -> RunOptions {
        RunOptions {
            resume: true,
            ..options(out)
        }
    }

    #[test]
    fn wall_time_adds_up_over_resumes() {
        let dir = scratch("wall");
        let mut earlier = Manifest::new(
            &small(7).plan,
            TestbedInfo::of(&small(7)),
            None,
            12,
            false,
            2,
        );
        earlier.wall_seconds = 100.0;
        let (_, cut) = whole_and_cut(&dir, Some(&earlier));
        let resumed = run(&small(7), &resume(&cut)).unwrap();
        assert_eq!(resumed.ran, 7);
        let m = folder::read_manifest(&cut.join(MANIFEST)).unwrap().unwrap();
        assert_eq!(m.wall_seconds, 100.0 + resumed.seconds_now);
        assert!(resumed.seconds_now > 0.0 && resumed.seconds_now < 100.0);
        // Resuming the complete folder runs nothing and adds no time.
        let again = run(&small(7), &resume(&cut)).unwrap();
        assert_eq!(again.ran, 0);
        assert_eq!(again.manifest.wall_seconds, m.wall_seconds);
        assert_eq!(again.manifest.threads, m.threads);
    }

    #[test]
    fn never_more_workers_than_trials_and_no_more_threads_than_allowed() {
        let dir = scratch("workers");
        let exp = small(7);
        let whole = run(&exp, &options(&dir.join("whole"))).unwrap();
        // One trial left to run on up to two threads: one worker.
        let cut = dir.join("cut");
        std::fs::create_dir_all(&cut).unwrap();
        whole.manifest.write(&cut).unwrap();
        trials::write_atomically(&cut.join(TRIALS), &whole.records[..11]).unwrap();
        let resumed = run(&exp, &resume(&cut)).unwrap();
        assert_eq!((resumed.ran, resumed.manifest.threads), (1, 1));
        assert_eq!(resumed.records, whole.records);

        let too_many = RunOptions {
            threads: Some(max_threads() + 1),
            ..options(&dir.join("many"))
        };
        let e = run(&exp, &too_many).err().unwrap().to_string();
        assert_eq!(
            e,
            format!(
                "cannot start worker threads: {} is more than {}, the most this machine \
                 allows (4 × its {} cores); more threads than cores only wait",
                max_threads() + 1,
                max_threads(),
                cores()
            )
        );
        assert!(!dir.join("many").exists(), "nothing written");
        assert!(check_threads(max_threads()).is_ok());
    }

    #[test]
    fn a_deleted_manifest_is_rebuilt_on_resume_from_valid_trials() {
        let dir = scratch("no-manifest");
        let (whole, cut) = whole_and_cut(&dir, None);
        // Without --resume the folder is left alone, and the message offers it.
        let e = run(&small(7), &options(&cut)).err().unwrap().to_string();
        assert!(e.ends_with("holds a trials.csv without a manifest.json; use --resume to keep its trials (each checked against this run) or --force to replace it"), "{e}");
        assert!(!cut.join(MANIFEST).exists());

        let resumed = run(&small(7), &resume(&cut)).unwrap();
        assert_eq!(resumed.ran, 7, "the five trials kept");
        assert_eq!(resumed.records, whole.records);
        assert_eq!(resumed.tables, whole.tables);
        assert_eq!(resumed.notes.len(), 1);
        assert!(
            resumed.notes[0].contains("rebuilt it from the spec, keeping the 5 trials there"),
            "{:?}",
            resumed.notes
        );
        let rebuilt = folder::read_manifest(&cut.join(MANIFEST)).unwrap().unwrap();
        let same_but_time = Manifest {
            wall_seconds: rebuilt.wall_seconds,
            ..whole.manifest.clone()
        };
        assert_eq!(rebuilt, same_but_time);
    }

    #[test]
    fn trials_without_a_manifest_are_refused_if_this_build_computes_them_otherwise() {
        let dir = scratch("no-manifest-changed");
        let (whole, cut) = whole_and_cut(&dir, None);
        let mut changed = whole.records[..5].to_vec();
        changed[0].mean_cues_found += 1.0;
        trials::write_atomically(&cut.join(TRIALS), &changed).unwrap();
        let before = std::fs::read(cut.join(TRIALS)).unwrap();
        let e = run(&small(7), &resume(&cut)).err().unwrap().to_string();
        assert_eq!(
            e,
            format!(
                "{}: has no manifest.json, and trial 0 at {} of its trials.csv is not what \
                 this build computes for it: its trials are of another program or were \
                 changed; use --force to replace them",
                cut.display(),
                changed[0].point().key()
            )
        );
        assert_eq!(std::fs::read(cut.join(TRIALS)).unwrap(), before);
        assert!(!cut.join(MANIFEST).exists());
    }

    #[test]
    fn a_folder_in_use_is_refused_and_left_as_it_was() {
        let dir = scratch("busy");
        let exp = small(7);
        let whole = run(&exp, &options(&dir)).unwrap();
        let before = std::fs::read(dir.join(TRIALS)).unwrap();
        let held = FolderLock::take(&dir).unwrap();
        let e = run(&exp, &resume(&dir)).err().unwrap();
        assert!(matches!(e, RunError::Busy { pid: Some(p), .. } if p == std::process::id()));
        assert_eq!(std::fs::read(dir.join(TRIALS)).unwrap(), before);
        drop(held);
        assert_eq!(run(&exp, &resume(&dir)).unwrap().records, whole.records);
    }

    #[test]
    fn records_sort_into_plan_order_once_each() {
        let exp = small(7);
        let order = Order::of(&exp.plan);
        let records: Vec<TrialRecord> = units(&exp.plan, None)
            .iter()
            .map(|u| TrialRecord::blank(&exp.plan.points[u.point], u.trial, 0))
            .collect();
        let mut shuffled: Vec<TrialRecord> = records.iter().rev().cloned().collect();
        shuffled.push(records[4].clone());
        assert_eq!(order.sorted(shuffled), records);
        for (i, r) in records.iter().enumerate() {
            assert_eq!(order.position(r), Some(i));
        }
    }
}
