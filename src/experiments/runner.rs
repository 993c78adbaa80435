//! Running a plan: every (point, trial) pair in parallel, each finished trial logged at once, resumable after a kill, splittable into shards and mergeable back.

use std::collections::{HashMap, HashSet};
use std::fmt;
use std::io::{self, IsTerminal};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Mutex;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::experiments::experiment::{trial_seed, Experiment, Figure, Plan};
use crate::experiments::inputs::{self, InputsError};
use crate::experiments::tables::{self, FigureRow, Samples};
use crate::experiments::trials::{self, TrialLog, TrialRecord, TrialsError};
use crate::model::mission::{ConfigError, Mission};

/// The files a run writes into its output folder.
pub const MANIFEST: &str = "manifest.json";
pub const TRIALS: &str = "trials.csv";
pub const POINTS: &str = "points.csv";

/// The commit this program was built from, when the build could tell.
pub const GIT_COMMIT: Option<&str> = option_env!("COOPLEARN_GIT_COMMIT");

/// One part of a sweep split across machines: `--shard 2/4` runs the second quarter.
/// Unit i (in plan order) belongs to shard `i mod count`, so shards get even shares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based.
    pub index: u32,
    pub count: u32,
}

impl Shard {
    fn holds(&self, unit: usize) -> bool {
        unit % self.count as usize == (self.index - 1) as usize
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("'{s}' is not a shard: expected I/N with 1 <= I <= N, such as 1/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u32 = i.trim().parse().map_err(|_| bad())?;
        let count: u32 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// How to run: where to write, on how many threads, and what to do with an existing folder.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    pub out: PathBuf,
    /// Worker threads; all cores when `None`.
    pub threads: Option<usize>,
    /// Continue the trials already in the folder.
    pub resume: bool,
    /// Replace what is in the folder.
    pub force: bool,
    pub shard: Option<Shard>,
    /// Show a progress bar on standard error (only drawn when it is a terminal).
    pub progress: bool,
    /// Let censored trials into the means, with their step limit as mission time.
    pub include_censored: bool,
}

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

/// Why a run or merge could not be done.
#[derive(Debug)]
pub enum RunError {
    /// The output folder holds something this run must not overwrite or cannot use.
    Folder {
        path: PathBuf,
        message: String,
    },
    Io {
        path: PathBuf,
        source: io::Error,
    },
    Trials(TrialsError),
    Config(ConfigError),
    Threads(String),
    Inputs(InputsError),
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::Folder { path, message } => write!(f, "{}: {message}", path.display()),
            RunError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            RunError::Trials(e) => e.fmt(f),
            RunError::Config(e) => e.fmt(f),
            RunError::Threads(e) => write!(f, "cannot start worker threads: {e}"),
            RunError::Inputs(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for RunError {}

impl From<InputsError> for RunError {
    fn from(e: InputsError) -> RunError {
        RunError::Inputs(e)
    }
}

impl From<TrialsError> for RunError {
    fn from(e: TrialsError) -> RunError {
        RunError::Trials(e)
    }
}

fn io_at(path: &Path) -> impl FnOnce(io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// What a finished run produced.
pub struct Outcome {
    pub manifest: Manifest,
    pub records: Vec<TrialRecord>,
    /// Each figure with its rows; empty for a shard, whose tables wait for `merge`.
    pub tables: Vec<(Figure, Vec<FigureRow>)>,
    /// Trials run now (not already in the folder).
    pub ran: usize,
}

impl Outcome {
    /// The trials by point, censored ones let in as the manifest says.
    pub fn samples(&self) -> Samples<'_> {
        Samples::new(&self.records, self.manifest.include_censored)
    }

    /// The summary to print: the figures' tables and any warning about censoring.
    pub fn summary(&self) -> String {
        tables::summary(&self.manifest.plan, &self.tables, &self.samples())
    }
}

/// A (point, trial) pair: the unit of parallel work.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Unit {
    point: usize,
    trial: u32,
}

/// The units of `plan` in plan order, those of `shard` only if given. A unit's shard
/// goes by its place in trial-major order (every point's trial 0, then every point's
/// trial 1, ...), which does not depend on the number of trials: a plan with more
/// trials per point puts each of a shard's trials in the same shard, so the recheck of
/// a sharded `reproduce` starts from its shard's own main trials.
fn units(plan: &Plan, shard: Option<Shard>) -> Vec<Unit> {
    let points = plan.points.len();
    (0..points)
        .flat_map(|point| (0..plan.trials).map(move |trial| Unit { point, trial }))
        .filter(|u| shard.is_none_or(|s| s.holds(u.trial as usize * points + u.point)))
        .collect()
}

/// The position of each (point key, trial) in plan order, to sort records by.
fn order(plan: &Plan) -> HashMap<(String, u32), usize> {
    let mut map = HashMap::new();
    for (i, p) in plan.points.iter().enumerate() {
        for t in 0..plan.trials {
            map.insert((p.key(), t), i * plan.trials as usize + t as usize);
        }
    }
    map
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

fn write_json_atomically<T: Serialize>(path: &Path, value: &T) -> Result<(), RunError> {
    let tmp = path.with_extension("json.tmp");
    let mut text = serde_json::to_string_pretty(value).expect("manifests serialise");
    text.push('\n');
    std::fs::write(&tmp, text).map_err(io_at(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io_at(path))
}

/// The files of a previous run, removed on `--force`: its tables and the figures drawn
/// from them. Other files in the folder are left alone.
fn result_files(out: &Path) -> Vec<PathBuf> {
    let mut files = vec![out.join(MANIFEST), out.join(TRIALS), out.join(POINTS)];
    if let Ok(entries) = std::fs::read_dir(out) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            let figure = [".csv", ".svg", ".png"].iter().any(|x| name.ends_with(x));
            if name.starts_with("fig") && figure {
                files.push(e.path());
            }
        }
    }
    files
}

/// Checks what the output folder already holds against this run, before anything is
/// written. Returns the trials to keep.
/// `order` is [`order`] of `plan`; `resumable` whether the command offers `--resume`.
fn prepare(
    plan: &Plan,
    order: &HashMap<(String, u32), usize>,
    shard: Option<Shard>,
    opts: &RunOptions,
    resumable: bool,
) -> Result<Vec<TrialRecord>, RunError> {
    let out = &opts.out;
    if out.exists() && !out.is_dir() {
        return Err(RunError::Folder {
            path: out.clone(),
            message: "exists and is not a folder".to_string(),
        });
    }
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
    match (&manifest, opts.resume) {
        (None, _) if has_trials => Err(folder(format!(
            "holds a {TRIALS} without a {MANIFEST}; use --force to replace it"
        ))),
        (None, _) => Ok(Vec::new()),
        (Some(m), _) if m.fingerprint != plan.fingerprint() => Err(folder(format!(
            "holds results of a different configuration (experiment '{}', fingerprint {}; this \
             run is '{}', fingerprint {}); choose another --out or use --force to replace them",
            m.plan.name,
            m.fingerprint,
            plan.name,
            plan.fingerprint()
        ))),
        (Some(m), _) if m.shard != shard => Err(folder(format!(
            "holds shard {} but this run is {}; use --force to replace it",
            m.shard.map_or("none".to_string(), |s| s.to_string()),
            shard.map_or("not a shard".to_string(), |s| format!("shard {s}"))
        ))),
        (Some(m), _) if m.plan.trials > plan.trials => Err(folder(format!(
            "holds {} trials per point but this run asks for {}; use --force to replace them",
            m.plan.trials, plan.trials
        ))),
        (Some(_), false) if resumable => Err(folder(
            "already holds results of this run; use --resume to continue them or --force to replace them"
                .to_string(),
        )),
        (Some(_), false) => Err(folder(
            "already holds results; use --force to replace them".to_string(),
        )),
        (Some(m), true)
            if m.version != env!("CARGO_PKG_VERSION")
                || m.git_commit.as_deref() != GIT_COMMIT =>
        {
            Err(folder(format!(
                "was written by cooplearn {} ({}), and this is cooplearn {} ({}): resuming \
                 would mix the trials of two programs; use --force to start over",
                m.version,
                m.git_commit.as_deref().unwrap_or("unknown commit"),
                env!("CARGO_PKG_VERSION"),
                GIT_COMMIT.unwrap_or("unknown commit")
            )))
        }
        (Some(_), true) if !has_trials => Ok(Vec::new()),
        (Some(_), true) => {
            let records = trials::read(&trials_path)?;
            let wanted: HashSet<usize> = units(plan, shard)
                .iter()
                .map(|u| u.point * plan.trials as usize + u.trial as usize)
                .collect();
            for r in &records {
                let point = r.point();
                match order.get(&(point.key(), r.trial)) {
                    Some(i) if wanted.contains(i) => {}
                    _ => {
                        return Err(folder(format!(
                            "{TRIALS} has a trial (trial {} at {}) that this run does not plan; \
                             use --force to replace it",
                            r.trial,
                            point.key()
                        )))
                    }
                }
                let seed = trial_seed(plan.seed, &point, r.trial);
                if r.seed != seed {
                    return Err(folder(format!(
                        "{TRIALS} has trial {} at {} with seed {}, but its seed is {seed}; use \
                         --force to replace the folder's results",
                        r.trial,
                        point.key(),
                        r.seed
                    )));
                }
            }
            Ok(records)
        }
    }
}

impl Manifest {
    /// The manifest of a run that has done nothing yet.
    fn new(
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
        }
    }

    /// Records the trials the folder now holds and the time taken.
    fn update(&mut self, records: &[TrialRecord], wall_seconds: f64) {
        self.trials_done = records.len();
        self.complete = records.len() == self.trials_planned;
        self.censored = records.iter().filter(|r| r.censored).count();
        self.wall_seconds = wall_seconds;
    }
}

/// Sorts records into plan order and drops any repeat of a (point, trial).
fn sorted(
    order: &HashMap<(String, u32), usize>,
    mut records: Vec<TrialRecord>,
) -> Vec<TrialRecord> {
    let pos = |r: &TrialRecord| {
        order
            .get(&(r.point().key(), r.trial))
            .copied()
            .unwrap_or(usize::MAX)
    };
    records.sort_by_key(pos);
    records.dedup_by(|a, b| pos(a) == pos(b));
    records
}

/// Computes and writes the figure tables and `points.csv` of a complete set of trials.
fn write_tables(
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

/// Runs an experiment into `opts.out`.
pub fn run(exp: &Experiment, opts: &RunOptions) -> Result<Outcome, RunError> {
    let start = Instant::now();
    let plan = &exp.plan;
    let order = order(plan);
    let kept = prepare(plan, &order, opts.shard, opts, true)?;
    let threads = opts
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| RunError::Threads(e.to_string()))?;

    let all = units(plan, opts.shard);
    let done: HashSet<usize> = kept
        .iter()
        .filter_map(|r| order.get(&(r.point().key(), r.trial)).copied())
        .collect();
    let todo: Vec<Unit> = all
        .iter()
        .copied()
        .filter(|u| !done.contains(&(u.point * plan.trials as usize + u.trial as usize)))
        .collect();

    std::fs::create_dir_all(&opts.out).map_err(io_at(&opts.out))?;
    if opts.force {
        for f in result_files(&opts.out) {
            match std::fs::remove_file(&f) {
                Ok(()) => {}
                Err(e) if e.kind() == io::ErrorKind::NotFound => {}
                Err(e) => return Err(io_at(&f)(e)),
            }
        }
    }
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
    let manifest_path = opts.out.join(MANIFEST);
    let mut m = Manifest::new(
        plan,
        testbeds,
        opts.shard,
        all.len(),
        opts.include_censored,
        threads,
    );
    m.update(&kept, 0.0);
    write_json_atomically(&manifest_path, &m)?;
    inputs::write(&opts.out, exp)?;

    let trials_path = opts.out.join(TRIALS);
    let log = Mutex::new(TrialLog::open(&trials_path)?);
    let progress = if opts.progress && io::stderr().is_terminal() {
        let bar = ProgressBar::new(todo.len() as u64);
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:40} {pos}/{len} trials  {per_sec}  elapsed {elapsed}  eta {eta}",
            )
            .expect("the template is valid"),
        );
        bar
    } else {
        ProgressBar::hidden()
    };
    let new: Mutex<Vec<TrialRecord>> = Mutex::new(Vec::with_capacity(todo.len()));
    pool.install(|| {
        todo.par_iter().with_max_len(1).try_for_each(|u| {
            let point = &plan.points[u.point];
            let seed = trial_seed(plan.seed, point, u.trial);
            let result = Mission::new(exp.testbed(point), point.config(), seed)
                .map_err(RunError::Config)?
                .run();
            let record = TrialRecord::new(point, u.trial, seed, &result);
            log.lock()
                .unwrap()
                .append(&record)
                .map_err(io_at(&trials_path))?;
            new.lock().unwrap().push(record);
            progress.inc(1);
            Ok::<(), RunError>(())
        })
    })?;
    progress.finish_and_clear();
    drop(log);

    let ran = todo.len();
    let mut records = kept;
    records.extend(new.into_inner().unwrap());
    let records = sorted(&order, records);
    trials::write_atomically(&trials_path, &records).map_err(io_at(&trials_path))?;
    let complete_sweep = opts.shard.is_none() && records.len() == all.len();
    let tables = if complete_sweep {
        write_tables(plan, &records, &opts.out, opts.include_censored)?
    } else {
        Vec::new()
    };
    m.update(&records, start.elapsed().as_secs_f64());
    write_json_atomically(&manifest_path, &m)?;
    Ok(Outcome {
        manifest: m,
        records,
        tables,
        ran,
    })
}

/// Starts `dst` from the trials of the finished run in `src`: its results are replaced
/// by `src`'s manifest and `trials.csv`, so that running a plan with the same points and
/// more trials there with `resume` runs only the new trials.
pub fn seed_from(src: &Path, dst: &Path) -> Result<(), RunError> {
    std::fs::create_dir_all(dst).map_err(io_at(dst))?;
    for f in result_files(dst) {
        match std::fs::remove_file(&f) {
            Ok(()) => {}
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(io_at(&f)(e)),
        }
    }
    for name in [MANIFEST, TRIALS] {
        let to = dst.join(name);
        std::fs::copy(src.join(name), &to).map_err(io_at(&to))?;
    }
    Ok(())
}

/// Combines the folders of every shard of one sweep into `out`: the same `trials.csv`
/// and tables a single run would have written.
pub fn merge(
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
    include_censored: bool,
) -> Result<Outcome, RunError> {
    let folder = |path: &Path, message: String| RunError::Folder {
        path: path.to_path_buf(),
        message,
    };
    let mut parts = Vec::new();
    for d in dirs {
        let m = read_manifest(&d.join(MANIFEST))?.ok_or_else(|| {
            folder(
                d,
                format!("has no {MANIFEST}: not a cooplearn result folder"),
            )
        })?;
        parts.push((d, m));
    }
    let (first_dir, first) = parts
        .first()
        .ok_or_else(|| folder(out, "nothing to merge".to_string()))?;
    let count = first
        .shard
        .ok_or_else(|| {
            folder(
                first_dir,
                "is not a shard (run with --shard I/N)".to_string(),
            )
        })?
        .count;
    let mut seen = vec![None; count as usize];
    for (d, m) in &parts {
        if m.version != first.version || m.git_commit != first.git_commit {
            return Err(folder(
                d,
                format!(
                    "was written by another build than {} (cooplearn {} {} against {} {})",
                    first_dir.display(),
                    m.version,
                    m.git_commit.as_deref().unwrap_or("unknown commit"),
                    first.version,
                    first.git_commit.as_deref().unwrap_or("unknown commit")
                ),
            ));
        }
        if m.fingerprint != first.fingerprint || m.plan != first.plan {
            return Err(folder(
                d,
                format!("is from a different sweep than {}", first_dir.display()),
            ));
        }
        let s = m
            .shard
            .ok_or_else(|| folder(d, "is not a shard".to_string()))?;
        if s.count != count {
            return Err(folder(
                d,
                format!("is shard {s} but {} is of {count}", first_dir.display()),
            ));
        }
        if let Some(other) = seen[(s.index - 1) as usize].replace(d.display().to_string()) {
            return Err(folder(d, format!("is shard {s}, as is {other}")));
        }
        if !m.complete {
            return Err(folder(
                d,
                format!(
                    "shard {s} is unfinished ({} of {} trials); resume it first",
                    m.trials_done, m.trials_planned
                ),
            ));
        }
    }
    if let Some(i) = seen.iter().position(Option::is_none) {
        return Err(folder(out, format!("shard {}/{count} is missing", i + 1)));
    }
    let plan = first.plan.clone();
    let opts = RunOptions {
        out: out.to_path_buf(),
        force,
        include_censored,
        ..RunOptions::default()
    };
    let order = order(&plan);
    prepare(&plan, &order, None, &opts, false)?;
    let mut records = Vec::new();
    for (d, _) in &parts {
        records.extend(trials::read(&d.join(TRIALS))?);
    }
    let records = sorted(&order, records);
    let planned = units(&plan, None).len();
    if records.len() != planned {
        return Err(folder(
            out,
            format!(
                "the shards hold {} of the sweep's {planned} trials",
                records.len()
            ),
        ));
    }
    std::fs::create_dir_all(out).map_err(io_at(out))?;
    if force {
        for f in result_files(out) {
            let _ = std::fs::remove_file(f);
        }
    }
    let trials_path = out.join(TRIALS);
    trials::write_atomically(&trials_path, &records).map_err(io_at(&trials_path))?;
    let tables = write_tables(&plan, &records, out, include_censored)?;
    // The merged folder keeps the inputs as a single run's does, from the first shard.
    let testbeds = inputs::read_testbeds(first_dir, &plan)?;
    inputs::write(
        out,
        &Experiment {
            plan: plan.clone(),
            testbeds,
        },
    )?;
    let threads = parts.iter().map(|(_, p)| p.threads).max().unwrap_or(0);
    let mut m = Manifest::new(
        &plan,
        first.testbeds.clone(),
        None,
        planned,
        include_censored,
        threads,
    );
    // The shards' own wall times add up to the work done; merging itself is quick.
    m.update(&records, parts.iter().map(|(_, p)| p.wall_seconds).sum());
    m.merged_from = parts.iter().map(|(d, _)| d.display().to_string()).collect();
    write_json_atomically(&out.join(MANIFEST), &m)?;
    Ok(Outcome {
        manifest: m,
        records,
        tables,
        ran: 0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_split_evenly() {
        let s: Shard = "2/4".parse().unwrap();
        assert_eq!(s, Shard { index: 2, count: 4 });
        for bad in ["0/4", "5/4", "1/0", "a/b", "3", "1/2/3", ""] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.contains("is not a shard"), "{e}");
        }
        let held: Vec<usize> = (0..10).filter(|&i| s.holds(i)).collect();
        assert_eq!(held, vec![1, 5, 9]);
        // Every unit is in exactly one shard.
        for i in 0..100 {
            let n = (1..=4)
                .filter(|&k| Shard { index: k, count: 4 }.holds(i))
                .count();
            assert_eq!(n, 1);
        }
    }
}
