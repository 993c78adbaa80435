//! What a finished run produced: its manifest, its trials, its figures' tables.

use crate::experiments::folder::Manifest;
use crate::experiments::tables::{self, FigureRow, Samples};
use crate::experiments::trials::TrialRecord;
use crate::experiments::Figure;

/// What a finished run produced.
pub struct Outcome {
    pub manifest: Manifest,
    pub records: Vec<TrialRecord>,
    /// Each figure with its rows; empty for a shard, whose tables wait for `merge`.
    pub tables: Vec<(Figure, Vec<FigureRow>)>,
    /// Trials run now (not already in the folder).
    pub ran: usize,
    /// Seconds this invocation took (the manifest's `wall_seconds` adds up those of every
    /// invocation that ran some of the folder's trials).
    pub seconds_now: f64,
    /// What the run found and did about it, to tell the user (a manifest rebuilt, a
    /// folder already complete).
    pub notes: Vec<String>,
}

impl Outcome {
    /// The trials by point, censored ones let in as the manifest says.
    pub fn samples(&self) -> Samples<'_> {
        Samples::new(&self.records, self.manifest.include_censored)
    }

    /// The summary to print: the figures' tables and any warning about censoring.
    pub fn summary(&self) -> String {
        tables::summary(
            &self.manifest.plan,
            &self.tables,
            &self.samples(),
            self.manifest.shard.is_some(),
        )
    }
}
