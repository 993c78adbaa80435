//! What can stop a picture being drawn or written, each naming the file at fault.

use std::io;
use std::path::{Path, PathBuf};

use thiserror::Error;

/// A picture that could not be drawn or written, and the file at fault.
#[derive(Debug, Error)]
pub enum PlotError {
    #[error("{}: cannot read: {source}", path.display())]
    Read { path: PathBuf, source: io::Error },
    #[error("{}: cannot read folder: {source}", path.display())]
    ReadFolder { path: PathBuf, source: io::Error },
    #[error("{}: cannot write: {source}", path.display())]
    Write { path: PathBuf, source: io::Error },
    #[error("{}: not a cooplearn manifest: {source}", path.display())]
    Manifest {
        path: PathBuf,
        source: serde_json::Error,
    },
    #[error("{}: not a figure table: no '{column}' column", path.display())]
    NotATable { path: PathBuf, column: &'static str },
    #[error("{}: no figure tables (fig*.csv) to draw", path.display())]
    NoTables { path: PathBuf },
    /// A table whose rows do not read, at the line the message names.
    #[error("{}: {message}", path.display())]
    Table { path: PathBuf, message: String },
    /// Trials asked for that the folder cannot give.
    #[error("{}: {message}", path.display())]
    Trials { path: PathBuf, message: String },
    /// A picture that cannot be drawn from what it was given.
    #[error("{}: {message}", path.display())]
    Draw { path: PathBuf, message: String },
}

impl PlotError {
    /// The file (or folder, or testbed) at fault.
    pub fn path(&self) -> &Path {
        match self {
            PlotError::Read { path, .. }
            | PlotError::ReadFolder { path, .. }
            | PlotError::Write { path, .. }
            | PlotError::Manifest { path, .. }
            | PlotError::NotATable { path, .. }
            | PlotError::NoTables { path }
            | PlotError::Table { path, .. }
            | PlotError::Trials { path, .. }
            | PlotError::Draw { path, .. } => path,
        }
    }

    /// A drawing of `path` that failed with `message`.
    pub(crate) fn draw(path: &Path, message: String) -> PlotError {
        PlotError::Draw {
            path: path.to_path_buf(),
            message,
        }
    }
}
