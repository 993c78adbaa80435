//! Why a run or merge could not be done, each reason naming the folder or file.

use std::io;
use std::path::PathBuf;

use crate::experiments::inputs::InputsError;
use crate::experiments::trials::TrialsError;
use crate::model::mission::{ConfigError, MalfunctionError};

/// Why a run or merge could not be done.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The output folder holds something this run must not overwrite or cannot use.
    #[error("{}: {message}", path.display())]
    Folder { path: PathBuf, message: String },
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: io::Error },
    #[error(transparent)]
    Trials(#[from] TrialsError),
    #[error(transparent)]
    Config(ConfigError),
    /// A point's faults do not fit its mission.
    #[error(transparent)]
    Malfunction(#[from] MalfunctionError),
    /// A point's changes of the world do not fit its testbed or mission.
    #[error(transparent)]
    Change(#[from] crate::model::testbed::ChangeError),
    #[error("cannot start worker threads: {0}")]
    Threads(String),
    #[error(transparent)]
    Inputs(#[from] InputsError),
    /// Shards of a sweep that `merge` was not given, named.
    #[error("{0}")]
    MissingShards(String),
    /// Another run holds the folder's lock.
    #[error(
        "{} is in use by {}; wait for that run to end, or choose another folder",
        dir.display(),
        pid.map_or("another process".to_string(), |p| format!("process {p}"))
    )]
    Busy { dir: PathBuf, pid: Option<u32> },
}
