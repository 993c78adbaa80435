//! A sweep's `series.csv` (`--series-every N`, issue 22 item 5): every robot of every trial sampled every N steps, logged as trials finish and put in plan order at the end, so a killed and resumed sweep writes the same bytes.

use std::collections::{BTreeMap, HashSet};
use std::fs::File;
use std::io::{self, BufRead, BufReader, Read, Seek, SeekFrom, Write};
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::experiments::{Figure, FigureKind, Metric, Param, Plan};
use crate::model::mission::RobotSample;

/// The file a sweep run with `--series-every` writes beside `trials.csv`.
pub const SERIES: &str = "series.csv";

/// The alarm's receiver-operating curve drawn from the series (`crate::analysis::roc`).
pub const ROC: &str = "roc.csv";

/// The alarm curve's two figures (`crate::analysis::roc`): detection rate, and false alarms per mission, over θ, one
/// series per fault, pooled over the sweep's other parameters.
pub fn roc_figures(plan: &Plan) -> [Figure; 2] {
    let figure = |id: &str, caption: &str, metric| Figure {
        id: id.to_string(),
        caption: caption.to_string(),
        kind: FigureKind::Means,
        x: Param::Alarm,
        metric,
        series: vec![Param::Faults],
        filter: Vec::new(),
        label: String::new(),
        confidence: plan.confidence,
    };
    [
        figure(
            "ROC1",
            "Share of faulty missions alarmed after the fault, over the alarm threshold (from series.csv)",
            Metric::Detected,
        ),
        figure(
            "ROC2",
            "False alarms per mission over the alarm threshold (from series.csv)",
            Metric::FalseAlarms,
        ),
    ]
}

/// The figure of relative utility over time drawn from the series
/// (`crate::analysis::utility`): its id (its table is `figU1.csv`) and caption.
pub const UTILITY: &str = "U1";
pub const UTILITY_CAPTION: &str = "Relative utility over time of the robot each fault \
     strikes (robot 0 in a healthy team), mean over trials (from series.csv)";

/// The utility figure's table in a result folder.
pub fn utility_file_name() -> String {
    format!("fig{UTILITY}.csv")
}

/// Every step at which a fault of `plan` strikes, once each, in order: the utility
/// figure's marks.
pub fn fault_steps(plan: &Plan) -> Vec<u64> {
    let mut steps: Vec<u64> = plan
        .points
        .iter()
        .flat_map(|p| p.malfunction().faults)
        .map(|f| f.from)
        .collect();
    steps.sort_unstable();
    steps.dedup();
    steps
}

/// One robot of one trial at one step: a row of `series.csv`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeriesRecord {
    /// The trial's point, by its place in plan order from 0 (its row of `points.csv`
    /// per metric), and the trial's index there: together its place in plan order,
    /// which more trials per point (`--resume --trials`) leave as it was.
    pub point: usize,
    pub trial: u32,
    pub seed: u64,
    pub step: u64,
    pub robot: usize,
    pub faulty: bool,
    pub utility: f64,
    pub relative_utility: Option<f64>,
    pub credits_received: u64,
    pub goals_left: usize,
}

impl SeriesRecord {
    pub fn new(point: usize, trial: u32, seed: u64, s: RobotSample) -> SeriesRecord {
        SeriesRecord {
            point,
            trial,
            seed,
            step: s.step,
            robot: s.robot,
            faulty: s.faulty,
            utility: s.utility,
            relative_utility: s.relative_utility,
            credits_received: s.credits_received,
            goals_left: s.goals_left,
        }
    }
}

/// The header line of `series.csv`, newline included.
fn header() -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let blank = SeriesRecord::new(
        0,
        0,
        0,
        RobotSample {
            step: 0,
            robot: 0,
            faulty: false,
            utility: 0.0,
            relative_utility: None,
            credits_received: 0,
            goals_left: 0,
        },
    );
    w.serialize(blank).expect("a row serialises");
    let bytes = w.into_inner().expect("a Vec takes any bytes");
    let text = String::from_utf8(bytes).expect("CSV of numbers is UTF-8");
    text.lines()
        .next()
        .expect("a header was written")
        .to_string()
        + "\n"
}

/// A trial as a series file names it: its point and its index there.
pub type TrialKey = (usize, u32);

/// The trial a series line belongs to: its first two fields.
fn key_of(line: &[u8]) -> Option<TrialKey> {
    let mut fields = line.split(|&b| b == b',');
    let mut next = || std::str::from_utf8(fields.next()?).ok();
    Some((next()?.parse().ok()?, next()?.parse().ok()?))
}

/// Where each trial's rows are in a series file: by trial, the byte range of its block
/// (a trial's rows are appended together). A last line cut short by a kill ends no
/// block; a trial logged twice keeps its first block.
fn blocks(file: &mut File) -> io::Result<BTreeMap<TrialKey, (u64, u64)>> {
    let mut reader = BufReader::new(file);
    let mut line = Vec::new();
    let mut at = reader.read_until(b'\n', &mut line)? as u64;
    let mut out: BTreeMap<TrialKey, (u64, u64)> = BTreeMap::new();
    let mut current: Option<(TrialKey, u64)> = None;
    loop {
        line.clear();
        let n = reader.read_until(b'\n', &mut line)? as u64;
        if n == 0 || line.last() != Some(&b'\n') {
            break;
        }
        let row = key_of(&line).ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::InvalidData,
                format!("byte {at}: not a series row"),
            )
        })?;
        match current {
            Some((r, _)) if r == row => {}
            _ => {
                if let Some((r, start)) = current {
                    out.entry(r).or_insert((start, at));
                }
                current = Some((row, at));
            }
        }
        at += n;
    }
    if let Some((r, start)) = current {
        out.entry(r).or_insert((start, at));
    }
    Ok(out)
}

/// Rewrites the series file at `path` in plan order, keeping the trials `keep` holds
/// (all if `None`): after a kill, before the resumed sweep appends, only the trials
/// `trials.csv` kept (whose rows were all written before their trial row was); at the
/// end, every trial, in order. A missing file is written with its header alone.
pub fn rewrite(path: &Path, keep: Option<&HashSet<TrialKey>>) -> io::Result<()> {
    let mut file = match File::open(path) {
        Ok(f) => Some(f),
        Err(e) if e.kind() == io::ErrorKind::NotFound => None,
        Err(e) => return Err(e),
    };
    let ranges = match &mut file {
        Some(f) => blocks(f)?,
        None => BTreeMap::new(),
    };
    crate::files::stream_atomically(path, |out| {
        out.write_all(header().as_bytes())?;
        let Some(f) = &mut file else {
            return Ok(());
        };
        for (row, (start, end)) in ranges {
            if keep.is_some_and(|k| !k.contains(&row)) {
                continue;
            }
            f.seek(SeekFrom::Start(start))?;
            io::copy(&mut (&mut *f).take(end - start), out)?;
        }
        Ok(())
    })
}

/// Reads a series file's rows, trial by trial in file order, handing each trial's to
/// `trial`.
pub fn each_trial(
    path: &Path,
    mut trial: impl FnMut(&[SeriesRecord]) -> Result<(), String>,
) -> Result<(), String> {
    let name = path.display();
    let mut reader = csv::Reader::from_path(path).map_err(|e| format!("{name}: {e}"))?;
    let mut rows: Vec<SeriesRecord> = Vec::new();
    for r in reader.deserialize::<SeriesRecord>() {
        let r = r.map_err(|e| format!("{name}: not a series row: {e}"))?;
        if rows
            .last()
            .is_some_and(|l| (l.point, l.trial) != (r.point, r.trial))
        {
            trial(&rows)?;
            rows.clear();
        }
        rows.push(r);
    }
    if !rows.is_empty() {
        trial(&rows)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::trials::TrialLog;

    fn row(point: usize, step: u64, robot: usize) -> SeriesRecord {
        SeriesRecord {
            point,
            trial: 1,
            seed: 7,
            step,
            robot,
            faulty: false,
            utility: 0.5,
            relative_utility: Some(1.25),
            credits_received: 3,
            goals_left: 2,
        }
    }

    fn block(point: usize) -> Vec<SeriesRecord> {
        (0..2)
            .flat_map(|step| (0..2).map(move |robot| row(point, step * 100, robot)))
            .collect()
    }

    /// Blocks logged out of order, one cut short by a kill, come back in plan order,
    /// the kept ones only, the same bytes as one uninterrupted log.
    #[test]
    fn a_killed_log_is_rewritten_in_plan_order() {
        let dir = crate::files::scratch("series-log");
        let path = dir.join(SERIES);
        let mut log = TrialLog::<SeriesRecord>::open(&path).unwrap();
        for t in [2, 0, 1] {
            log.append_all(&block(t)).unwrap();
        }
        drop(log);
        let mut text = std::fs::read_to_string(&path).unwrap();
        text.push_str("3,1,7,0,0,fal");
        std::fs::write(&path, &text).unwrap();
        rewrite(&path, Some(&HashSet::from([(0, 1), (2, 1)]))).unwrap();
        let mut log = TrialLog::<SeriesRecord>::open(&path).unwrap();
        log.append_all(&block(1)).unwrap();
        drop(log);
        rewrite(&path, None).unwrap();

        let whole = dir.join("whole.csv");
        let mut log = TrialLog::<SeriesRecord>::open(&whole).unwrap();
        for t in 0..3 {
            log.append_all(&block(t)).unwrap();
        }
        drop(log);
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            std::fs::read_to_string(&whole).unwrap()
        );
        assert!(std::fs::read_to_string(&whole)
            .unwrap()
            .starts_with(&header()));
        let mut seen = Vec::new();
        each_trial(&path, |rows| {
            seen.push((rows[0].point, rows.len()));
            Ok(())
        })
        .unwrap();
        assert_eq!(seen, [(0, 4), (1, 4), (2, 4)]);
    }
}
