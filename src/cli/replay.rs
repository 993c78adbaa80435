//! `replay` and `verify`: rows of a result folder's trials.csv run again from the folder alone and compared with what the row says, a check that its numbers are what the program gives.

use std::collections::HashMap;
use std::io::Write;
use std::path::Path;

use rayon::prelude::*;

use super::error::CliError;
use super::print::{print_run, RunRecord};
use crate::experiments::folder;
use crate::experiments::inputs;
use crate::experiments::replay::{self, Replayed};
use crate::experiments::run_error::RunError;
use crate::experiments::trials::{self, TrialRecord};
use crate::experiments::Seeding;
use crate::model::testbed::Testbed;

/// A folder's rows, the testbeds they ran on, and its base seed.
struct Folder {
    rows: Vec<TrialRecord>,
    testbeds: HashMap<String, Testbed>,
    seed: (u64, Seeding),
}

fn open(dir: &Path) -> Result<Folder, CliError> {
    let m = folder::read_manifest(&dir.join(folder::MANIFEST))?.ok_or_else(|| {
        CliError::Run(RunError::Folder {
            path: dir.to_path_buf(),
            message: format!("has no {}: not a cooplearn result folder", folder::MANIFEST),
        })
    })?;
    let rows = trials::read(&dir.join(folder::TRIALS)).map_err(RunError::from)?;
    let testbeds = inputs::read_testbeds(dir, &m.plan).map_err(RunError::from)?;
    Ok(Folder {
        rows,
        testbeds,
        seed: (m.plan.seed, m.plan.seeding),
    })
}

impl Folder {
    /// Replays row `index` (0-based).
    fn replay(&self, index: usize) -> Result<Replayed, CliError> {
        let row = &self.rows[index];
        let testbed = &self.testbeds[&row.testbed_hash];
        Ok(replay::replay(row, testbed, Some(self.seed))?)
    }
}

/// What differs in a replay, as one line.
fn differences(r: &Replayed) -> String {
    r.differences
        .iter()
        .map(|d| format!("{}: {} in the row, {} replayed", d.field, d.row, d.replay))
        .collect::<Vec<_>>()
        .join("; ")
}

/// `cooplearn replay DIR --row N`: the trial of row N (1-based) of `DIR/trials.csv`
/// run again and printed as `run` prints it, then that it agrees; an error naming every
/// differing field if any measure is not the row's.
pub fn replay(dir: &Path, row: usize, json: bool, out: &mut dyn Write) -> Result<(), CliError> {
    let folder = open(dir)?;
    if row == 0 || row > folder.rows.len() {
        return Err(CliError::Flag {
            flag: "row",
            message: format!(
                "{} has {} rows; give one from 1 to {}",
                folder::TRIALS,
                folder.rows.len(),
                folder.rows.len()
            ),
        });
    }
    let r = folder.replay(row - 1)?;
    let record = RunRecord::new(&r.point, r.seed, &r.result);
    if json {
        serde_json::to_writer(&mut *out, &record).map_err(std::io::Error::from)?;
        writeln!(out)?;
    } else {
        print_run(&record, out)?;
    }
    if r.differences.is_empty() {
        // JSON stays one object, as `run --json` prints it; the text says the outcome.
        if !json {
            writeln!(out, "row {row} agrees: every measure the same")?;
        }
        return Ok(());
    }
    Err(CliError::Disagrees(format!(
        "{} row {row} is not what its replay gives: {}",
        dir.join(folder::TRIALS).display(),
        differences(&r)
    )))
}

/// The rows `verify` replays without `--sample`: every row of a folder of up to this
/// many, a sample of this many beyond.
pub const VERIFY_ALL_UP_TO: usize = 1000;

/// `cooplearn verify DIR --sample K --seed S`: K rows chosen by S replayed, in
/// parallel (every row of a folder that has no more, or no more than
/// [`VERIFY_ALL_UP_TO`] without K); how many agree, and an error naming each row that
/// does not.
pub fn verify(
    dir: &Path,
    sample: Option<usize>,
    seed: u64,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let folder = open(dir)?;
    let chosen = replay::sample(folder.rows.len(), sample.unwrap_or(VERIFY_ALL_UP_TO), seed);
    let replays: Vec<Replayed> = chosen
        .par_iter()
        .map(|&i| folder.replay(i))
        .collect::<Result<_, _>>()?;
    let mut differing = 0;
    for (i, r) in chosen.iter().zip(&replays) {
        if !r.differences.is_empty() {
            differing += 1;
            writeln!(err, "row {}: {}", i + 1, differences(r))?;
        }
    }
    let path = dir.join(folder::TRIALS);
    let which = if chosen.len() == folder.rows.len() {
        "every row".to_string()
    } else {
        format!("{} rows in all, sample seed {seed}", folder.rows.len())
    };
    writeln!(
        out,
        "{}: {} of {} sampled rows agree with their replay ({which})",
        path.display(),
        chosen.len() - differing,
        chosen.len(),
    )?;
    if differing > 0 {
        return Err(CliError::Disagrees(format!(
            "{differing} of {} sampled rows of {} are not what the program gives",
            chosen.len(),
            path.display()
        )));
    }
    Ok(())
}
