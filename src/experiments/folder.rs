//! The results folder: its file names and manifest, reading and writing them, and what `--force` and `--resume` find there.

use std::collections::HashSet;
use std::io;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::experiments::inputs;
use crate::experiments::run_error::RunError;
use crate::experiments::run_options::RunOptions;
use crate::experiments::shard::Shard;
use crate::experiments::tables::{self, FigureRow, Samples};
use crate::experiments::trials::{self, TrialRecord};
use crate::experiments::units::{units, Order};
use crate::experiments::{Experiment, Figure, Plan};
use crate::files;
use crate::stats::TTest;

/// The files a run writes into its output folder.
pub const MANIFEST: &str = "manifest.json";
pub const TRIALS: &str = "trials.csv";
pub const POINTS: &str = "points.csv";

/// The commit this program was built from, when the build could tell.
pub const GIT_COMMIT: Option<&str> = option_env!("COOPLEARN_GIT_COMMIT");

/// What a run's folder records about it, beside the trials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub program: String,
    pub version: String,
    pub git_commit: Option<String>,
    /// Identifies the trials: the base seed and the points. Same fingerprint, same trials.
    pub fingerprint: String,
    pub plan: Plan,
    pub testbeds: Vec<TestbedInfo>,
    pub shard: Option<Shard>,
    /// Shard folders this result was merged from.
    pub merged_from: Vec<String>,
    /// Trials this folder is to hold, and holds.
    pub trials_planned: usize,
    pub trials_done: usize,
    pub complete: bool,
    pub censored: usize,
    pub include_censored: bool,
    pub threads: usize,
    pub wall_seconds: f64,
    /// `--series-every N`: the folder's trials are sampled into `series.csv`. Absent
    /// when not asked for, so a manifest without it reads as it was.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub series_every: Option<u64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TestbedInfo {
    pub name: String,
    pub hash: String,
    pub width: usize,
    pub height: usize,
    pub cues: usize,
    pub start_cells: usize,
}

impl TestbedInfo {
    /// The testbeds of an experiment, in hash order.
    pub fn of(exp: &Experiment) -> Vec<TestbedInfo> {
        let mut testbeds: Vec<TestbedInfo> = exp
            .testbeds
            .iter()
            .map(|(hash, t)| TestbedInfo {
                name: t.name().to_string(),
                hash: hash.clone(),
                width: t.width(),
                height: t.height(),
                cues: t.cues().len(),
                start_cells: t.starts().len(),
            })
            .collect();
        testbeds.sort_by(|a, b| a.hash.cmp(&b.hash));
        testbeds
    }
}

impl Manifest {
    /// The manifest of a run that has done nothing yet.
    pub fn new(
        plan: &Plan,
        testbeds: Vec<TestbedInfo>,
        shard: Option<Shard>,
        planned: usize,
        include_censored: bool,
        threads: usize,
    ) -> Manifest {
        Manifest {
            program: "cooplearn".to_string(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            git_commit: GIT_COMMIT.map(str::to_string),
            fingerprint: plan.fingerprint(),
            plan: plan.clone(),
            testbeds,
            shard,
            merged_from: Vec::new(),
            trials_planned: planned,
            trials_done: 0,
            complete: false,
            censored: 0,
            include_censored,
            threads,
            wall_seconds: 0.0,
            series_every: None,
        }
    }

    /// Records the trials the folder now holds and the time taken.
    pub fn update(&mut self, records: &[TrialRecord], wall_seconds: f64) {
        self.trials_done = records.len();
        self.complete = records.len() == self.trials_planned;
        self.censored = records.iter().filter(|r| r.censored).count();
        self.wall_seconds = wall_seconds;
    }

    /// Writes the manifest into `dir` whole.
    pub fn write(&self, dir: &Path) -> Result<(), RunError> {
        let path = dir.join(MANIFEST);
        let mut text = serde_json::to_string_pretty(self).expect("manifests serialise");
        text.push('\n');
        files::write_atomically(&path, text.as_bytes()).map_err(io_at(&path))
    }
}

/// The error of an I/O failure at `path`.
pub(crate) fn io_at(path: &Path) -> impl FnOnce(io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Reads a result folder's manifest, `None` if it has none.
pub fn read_manifest(path: &Path) -> Result<Option<Manifest>, RunError> {
    match std::fs::read_to_string(path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| RunError::Folder {
                path: path.to_path_buf(),
                message: format!(
                    "not a cooplearn manifest ({e}); use --force to replace the folder's results"
                ),
            }),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(io_at(path)(e)),
    }
}

/// A whole run as a folder holds it: its manifest and its trials.
pub struct FinishedRun {
    pub manifest: Manifest,
    pub records: Vec<TrialRecord>,
}

/// The finished run in `dir`, `None` if it holds none: no manifest, an unfinished run,
/// or a shard (which holds part of a sweep; only `merge` makes it whole).
pub fn read_finished(dir: &Path) -> Result<Option<FinishedRun>, RunError> {
    let Some(manifest) = read_manifest(&dir.join(MANIFEST))? else {
        return Ok(None);
    };
    if !manifest.complete || manifest.shard.is_some() {
        return Ok(None);
    }
    let records = trials::read(&dir.join(TRIALS))?;
    Ok(Some(FinishedRun { manifest, records }))
}

/// Recomputes the figure tables of the finished run in `dir` with `test` (`plot
/// --pooled`), and says so in its manifest: the trials stay as they are.
pub fn retest(dir: &Path, test: TTest) -> Result<(), RunError> {
    let Some(FinishedRun {
        mut manifest,
        records,
    }) = read_finished(dir)?
    else {
        return Err(RunError::Folder {
            path: dir.to_path_buf(),
            message: "holds no finished run whose tables could be recomputed with another \
                      t-test (a shard's are made by merge: use merge --pooled)"
                .to_string(),
        });
    };
    manifest.plan.set_test(test);
    write_tables(&manifest.plan, &records, dir, manifest.include_censored)?;
    manifest.write(dir)
}

/// The files of a previous run, removed on `--force`: its tables and the figures drawn
/// from them. Other files in the folder are left alone.
fn result_files(out: &Path) -> Vec<PathBuf> {
    let mut files = vec![
        out.join(MANIFEST),
        out.join(TRIALS),
        out.join(POINTS),
        out.join(crate::experiments::series::SERIES),
        out.join(crate::experiments::series::ROC),
    ];
    if let Ok(entries) = std::fs::read_dir(out) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            let figure = [".csv", ".svg", ".png"].iter().any(|x| name.ends_with(x));
            if name.starts_with("fig") && figure {
                files.push(e.path());
            }
        }
    }
    // The inputs it kept, so that a replaced run keeps only its own testbeds.
    files.push(out.join(inputs::SPEC));
    if let Ok(entries) = std::fs::read_dir(out.join(inputs::TESTBEDS)) {
        files.extend(entries.flatten().map(|e| e.path()));
    }
    files
}

/// Removes the files of a previous run from `out`: its manifest, trials and tables, the
/// figures drawn from them, and the inputs it kept.
pub fn clear(out: &Path) -> Result<(), RunError> {
    for f in result_files(out) {
        match std::fs::remove_file(&f) {
            Ok(()) => {}
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(io_at(&f)(e)),
        }
    }
    Ok(())
}

/// Starts `dst` from the trials of the finished run in `src`: its results are replaced
/// by `src`'s manifest and `trials.csv`, so that running a plan with the same points and
/// more trials there with `resume` runs only the new trials. The seeded manifest's wall
/// time starts at zero: the trials it takes from `src` cost `src`'s time, which `src`'s
/// manifest already counts.
pub fn seed_from(src: &Path, dst: &Path) -> Result<(), RunError> {
    let mut m = read_manifest(&src.join(MANIFEST))?.ok_or_else(|| RunError::Folder {
        path: src.to_path_buf(),
        message: format!("has no {MANIFEST} to start from"),
    })?;
    std::fs::create_dir_all(dst).map_err(io_at(dst))?;
    clear(dst)?;
    let to = dst.join(TRIALS);
    std::fs::copy(src.join(TRIALS), &to).map_err(io_at(&to))?;
    let series = src.join(crate::experiments::series::SERIES);
    if m.series_every.is_some() && series.exists() {
        let to = dst.join(crate::experiments::series::SERIES);
        std::fs::copy(&series, &to).map_err(io_at(&to))?;
    }
    m.wall_seconds = 0.0;
    m.write(dst)
}

/// What a result folder holds for a run about to write it.
#[derive(Debug, Default)]
pub struct Found {
    /// The trials to keep.
    pub records: Vec<TrialRecord>,
    /// The manifest of the run that wrote them, if it is kept.
    pub previous: Option<Manifest>,
    /// Whether the trials were found without a manifest, which the run rebuilds.
    pub rebuilt: bool,
}

/// Checks what the output folder already holds against this run, before anything is
/// written (the caller holds the folder's lock). `resumable` is whether the command
/// offers `--resume`.
pub fn prepare(
    plan: &Plan,
    order: &Order,
    shard: Option<Shard>,
    opts: &RunOptions,
    resumable: bool,
) -> Result<Found, RunError> {
    let out = &opts.out;
    let manifest = if opts.force {
        None
    } else {
        read_manifest(&out.join(MANIFEST))?
    };
    let trials_path = out.join(TRIALS);
    let has_trials = !opts.force && trials_path.exists();
    let folder = |message: String| RunError::Folder {
        path: out.clone(),
        message,
    };
    let kept = |previous: Option<Manifest>| -> Result<Found, RunError> {
        let records = trials::read(&trials_path)?;
        check_resumed(plan, order, shard, &records).map_err(folder)?;
        Ok(Found {
            records,
            rebuilt: previous.is_none(),
            previous,
        })
    };
    if let Some(m) = &manifest {
        // A folder of another run is refused whatever the flags; resuming one of this
        // run is refused only if another build wrote it.
        let refused = mismatch(m, plan, shard).or_else(|| other_build(m).filter(|_| opts.resume));
        if let Some(why) = refused {
            return Err(folder(why));
        }
    }
    match (manifest, opts.resume) {
        (None, true) if has_trials => kept(None),
        (None, _) if has_trials && resumable => Err(folder(format!(
            "holds a {TRIALS} without a {MANIFEST}; use --resume to keep its trials (each \
             checked against this run) or --force to replace it"
        ))),
        (None, _) if has_trials => Err(folder(format!(
            "holds a {TRIALS} without a {MANIFEST}; use --force to replace it"
        ))),
        (None, _) => Ok(Found::default()),
        (Some(_), false) if resumable => Err(folder(
            "already holds results of this run; use --resume to continue them or --force to replace them"
                .to_string(),
        )),
        (Some(_), false) => Err(folder(
            "already holds results; use --force to replace them".to_string(),
        )),
        (Some(m), true) if !has_trials => Ok(Found {
            previous: Some(m),
            ..Found::default()
        }),
        (Some(m), true) => kept(Some(m)),
    }
}

/// Why the folder's run is not this one, if it is not: another configuration, another
/// shard, or more trials per point than this run asks for.
fn mismatch(m: &Manifest, plan: &Plan, shard: Option<Shard>) -> Option<String> {
    if m.fingerprint != plan.fingerprint() {
        return Some(format!(
            "holds results of a different configuration (experiment '{}', fingerprint {}; this \
             run is '{}', fingerprint {}); choose another --out or use --force to replace them",
            m.plan.name,
            m.fingerprint,
            plan.name,
            plan.fingerprint()
        ));
    }
    if m.shard != shard {
        return Some(format!(
            "holds shard {} but this run is {}; use --force to replace it",
            m.shard.map_or("none".to_string(), |s| s.to_string()),
            shard.map_or("not a shard".to_string(), |s| format!("shard {s}"))
        ));
    }
    if m.plan.trials > plan.trials {
        return Some(format!(
            "holds {} trials per point but this run asks for {}; use --force to replace them",
            m.plan.trials, plan.trials
        ));
    }
    None
}

/// Why resuming the folder's run would mix two programs' trials, if it would.
fn other_build(m: &Manifest) -> Option<String> {
    if m.version == env!("CARGO_PKG_VERSION") && m.git_commit.as_deref() == GIT_COMMIT {
        return None;
    }
    Some(format!(
        "was written by cooplearn {} ({}), and this is cooplearn {} ({}): resuming \
         would mix the trials of two programs; use --force to start over",
        m.version,
        m.git_commit.as_deref().unwrap_or("unknown commit"),
        env!("CARGO_PKG_VERSION"),
        GIT_COMMIT.unwrap_or("unknown commit")
    ))
}

/// Whether `dir` holds every trial of `plan` (of its `shard`, if one), as this build
/// wrote them: a finished run that running `plan` again would only redraw.
pub fn holds_complete(dir: &Path, plan: &Plan, shard: Option<Shard>) -> Result<bool, RunError> {
    Ok(read_manifest(&dir.join(MANIFEST))?.is_some_and(|m| {
        m.complete
            && m.shard == shard
            && m.fingerprint == plan.fingerprint()
            && m.plan.trials == plan.trials
            && m.version == env!("CARGO_PKG_VERSION")
            && m.git_commit.as_deref() == GIT_COMMIT
    }))
}

/// Checks that every trial a folder holds is one this run plans, with the seed it
/// derives; the message says which is not.
fn check_resumed(
    plan: &Plan,
    order: &Order,
    shard: Option<Shard>,
    records: &[TrialRecord],
) -> Result<(), String> {
    let wanted: HashSet<usize> = units(plan, shard).iter().map(|u| u.index(plan)).collect();
    for r in records {
        let point = r.point();
        if !order.position(r).is_some_and(|i| wanted.contains(&i)) {
            return Err(format!(
                "{TRIALS} has a trial (trial {} at {}) that this run does not plan; use --force \
                 to replace it",
                r.trial,
                point.key()
            ));
        }
        let seed = plan.trial_seed(&point, r.trial);
        if r.seed != seed {
            return Err(format!(
                "{TRIALS} has trial {} at {} with seed {}, but its seed is {seed}; use --force \
                 to replace the folder's results",
                r.trial,
                point.key(),
                r.seed
            ));
        }
    }
    Ok(())
}

/// Writes a run's `trials.csv` whole, in the order given.
pub fn write_trials(out: &Path, records: &[TrialRecord]) -> Result<(), RunError> {
    let path = out.join(TRIALS);
    trials::write_atomically(&path, records).map_err(io_at(&path))
}

/// Computes and writes the figure tables and `points.csv` of a complete set of trials.
pub fn write_tables(
    plan: &Plan,
    records: &[TrialRecord],
    out: &Path,
    include_censored: bool,
) -> Result<Vec<(Figure, Vec<FigureRow>)>, RunError> {
    let samples = Samples::new(records, include_censored);
    let mut tables = Vec::new();
    for part in plan.table_plans() {
        for f in &part.figures {
            let rows = tables::figure_rows(part, f, &samples);
            let path = out.join(f.file_name());
            trials::write_atomically(&path, &rows).map_err(io_at(&path))?;
            tables.push((f.clone(), rows));
        }
    }
    let path = out.join(POINTS);
    trials::write_atomically(&path, &tables::point_rows(plan, &samples)).map_err(io_at(&path))?;
    Ok(tables)
}
