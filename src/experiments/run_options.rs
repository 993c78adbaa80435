//! How to run a plan: the folder, the threads, what to do with what is there, the shard.

use std::path::PathBuf;

use crate::experiments::progress::Stage;
use crate::experiments::run_error::RunError;
use crate::experiments::shard::Shard;

/// How to run: where to write, on how many threads, and what to do with an existing folder.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    pub out: PathBuf,
    /// Worker threads; all cores when `None`, at most [`max_threads`].
    pub threads: Option<usize>,
    /// Continue the trials already in the folder.
    pub resume: bool,
    /// Replace what is in the folder.
    pub force: bool,
    pub shard: Option<Shard>,
    /// Show progress on standard error: a bar on a terminal, otherwise a line every
    /// ten seconds.
    pub progress: bool,
    /// The stage of a longer pipeline this run is, for the progress shown.
    pub stage: Option<Stage>,
    /// Let censored trials into the means, with their step limit as mission time.
    pub include_censored: bool,
    /// Sample every robot every N steps of every trial into `series.csv` (§5.2, issue
    /// 22 item 5).
    pub series_every: Option<u64>,
}

/// How many worker threads per core a run may ask for: more only adds threads that wait.
pub const THREADS_PER_CORE: usize = 4;

/// The cores this process may use (its CPU affinity and quota, as the OS reports them).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The most worker threads a run may ask for: [`THREADS_PER_CORE`] × the cores.
pub fn max_threads() -> usize {
    THREADS_PER_CORE * cores()
}

/// Checks a number of worker threads asked for against [`max_threads`].
pub fn check_threads(asked: usize) -> Result<usize, String> {
    if asked > max_threads() {
        return Err(format!(
            "{asked} is more than {}, the most this machine allows ({THREADS_PER_CORE} × its {} \
             cores); more threads than cores only wait",
            max_threads(),
            cores()
        ));
    }
    Ok(asked)
}

/// The worker threads `opts` ask for, all cores if they do not say, checked against
/// [`max_threads`].
pub fn threads(opts: &RunOptions) -> Result<usize, RunError> {
    check_threads(opts.threads.unwrap_or_else(cores)).map_err(RunError::Threads)
}
