//! Everything that can stop a command, each saying what and where.

use std::io;
use std::path::PathBuf;

use crate::analysis::claims::ClaimsError;
use crate::experiments::run_error::RunError;
use crate::experiments::slurm::SlurmError;
use crate::experiments::SpecError;
use crate::model::mission::{ConfigError, MalfunctionError};
use crate::model::testbed::TestbedError;
use crate::pictures::PlotError;
use crate::reproduce::ReproduceError;

/// Everything that can stop a command, each saying what and where.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error(transparent)]
    Testbed(#[from] TestbedError),
    #[error("--{}: {}", .0.parameter(), .0)]
    Config(#[from] ConfigError),
    /// A fault, alarm or downgrade that does not fit the mission.
    #[error("--{}: {}", .0.flag(), .0)]
    Malfunction(#[from] MalfunctionError),
    #[error(transparent)]
    Spec(#[from] SpecError),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Reproduce(#[from] ReproduceError),
    #[error(transparent)]
    Claims(#[from] ClaimsError),
    /// A flag whose value is wrong in a way its parser cannot see.
    #[error("--{flag}: {message}")]
    Flag { flag: &'static str, message: String },
    #[error("{}: {source}", path.display())]
    Read { path: PathBuf, source: io::Error },
    #[error("writing output: {0}")]
    Write(#[from] io::Error),
    /// A figure or testbed picture that could not be drawn or written.
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error(transparent)]
    Slurm(#[from] SlurmError),
    /// A replayed trial is not what its row says.
    #[error("{0}")]
    Disagrees(String),
}

impl CliError {
    /// Whether the command stopped only because its reader went away (`cooplearn ... |
    /// head`), which is no failure.
    pub fn is_broken_pipe(&self) -> bool {
        match self {
            CliError::Write(e) | CliError::Reproduce(ReproduceError::Write(e)) => {
                e.kind() == io::ErrorKind::BrokenPipe
            }
            _ => false,
        }
    }
}
