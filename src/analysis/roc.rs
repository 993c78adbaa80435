//! §5.2's alarm at every threshold: the receiver-operating curve of a sweep (detection rate and false alarms per mission over θ), replayed from its `series.csv` rather than rerun (issue 22 item 5).
//!
//! §5.2: "an alarm system can be set up such that if a robot's average utility goes below
//! a certain value an operator is informed of a possible malfunction". Which value is
//! left open; the curve says what each one buys. Each trial's relative utilities, as the
//! series sampled them, are fed to the mission's own alarm ([`AlarmWatch`]) at each θ of
//! [`THETAS`], with the point's window and warm-up, and the alarms raised are judged as
//! the mission judges its own ([`FaultOutcome::of`]). With `--series-every` 100 (or a
//! divisor of 100) the replay checks exactly where the mission's alarm checks, so at the
//! sweep's own θ it raises the very alarms the mission raised; with a longer interval each
//! row is a check and the window is the same span of steps, rounded up to whole rows
//! (docs/MODEL.md, "The alarm's curve").

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use crate::analysis::utility::UtilityOverTime;
use crate::experiments::folder::io_at;
use crate::experiments::run_error::RunError;
use crate::experiments::series::{
    each_trial, roc_figures, utility_file_name, SeriesRecord, SERIES,
};
use crate::experiments::tables::{means_row, FigureRow};
use crate::experiments::trials::write_atomically;
use crate::experiments::{Figure, Plan, Point};
use crate::model::mission::{Alarm, AlarmRule, AlarmWatch, FaultOutcome, ALARM_CHECK_EVERY};

pub use crate::experiments::series::ROC;

/// The thresholds the curve is drawn at: relative utility 0.05 to 1 in steps of 0.05.
pub const THETAS: [f64; 20] = {
    let mut t = [0.0; 20];
    let mut i = 0;
    while i < 20 {
        t[i] = (i + 1) as f64 / 20.0;
        i += 1;
    }
    t
};

/// One point of the sweep at one θ: a row of `roc.csv`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RocRow {
    /// The point's place in plan order from 0 (its row of `points.csv` after the header).
    pub point: usize,
    pub faults: String,
    pub theta: f64,
    pub missions: usize,
    /// Missions with a faulty robot, those whose faulty robot was alarmed at or after
    /// its fault's step, and that share (empty without a faulty robot).
    pub faulty_missions: usize,
    pub detected: usize,
    pub detection_rate: Option<f64>,
    /// Alarms on a robot with no fault in force, in all, and per mission.
    pub false_alarms: usize,
    pub false_alarms_per_mission: f64,
    /// The mean steps from the fault to the first alarm, over the detected missions.
    pub mean_detection_delay: Option<f64>,
}

/// The steps between two checks of the replay, and its window in checks, for a series
/// sampled every `every` steps: the mission's own when `every` divides its check
/// interval, else every row, with the window's span of steps in whole rows.
pub fn replay_checks(rule: &AlarmRule, every: u64) -> (u64, u32) {
    if ALARM_CHECK_EVERY.is_multiple_of(every) {
        return (ALARM_CHECK_EVERY, rule.window);
    }
    let span = u64::from(rule.window) * ALARM_CHECK_EVERY;
    let rows = span.div_ceil(every).max(1);
    (every, u32::try_from(rows).unwrap_or(u32::MAX))
}

/// The alarms `rule` raises on one trial's series (its rows by step, then robot).
pub fn replay(rows: &[SeriesRecord], rule: &AlarmRule, every: u64) -> Vec<Alarm> {
    let robots = rows.iter().map(|r| r.robot + 1).max().unwrap_or(0);
    let (check_every, window) = replay_checks(rule, every);
    let mut watch = AlarmWatch::new(robots);
    let mut alarms = Vec::new();
    for at in rows.chunks(robots.max(1)) {
        let step = at[0].step;
        if !rule.checks_at(step, check_every) {
            continue;
        }
        let relative: Option<Vec<f64>> = at.iter().map(|r| r.relative_utility).collect();
        if let Some(relative) = relative {
            watch.check(rule.theta, window, step, &relative, &mut alarms);
        }
    }
    alarms
}

/// What one trial says at each θ of [`THETAS`]: its fault outcome.
fn trial_outcomes(point: &Point, rows: &[SeriesRecord], every: u64) -> Vec<FaultOutcome> {
    let faults = point.malfunction().faults;
    THETAS
        .iter()
        .map(|&theta| FaultOutcome::of(&faults, &replay(rows, &point.alarm_at(theta), every)))
        .collect()
}

/// At one θ, pooled over the points with one fault: detected (1 or 0) of each faulty
/// mission, and false alarms of each mission.
pub type Pooled = (Vec<f64>, Vec<f64>);

/// The curve of a sweep whose series is at `series` (sampled every `every` steps):
/// `roc.csv`'s rows by point and θ, and by each point's faults and θ, each mission's
/// detection (faulty missions only) and false alarms, for the figures.
pub struct Curve {
    pub rows: Vec<RocRow>,
    /// By faults (in plan order of first appearance), by θ: detected (1 or 0) of each
    /// faulty mission, and false alarms of each mission.
    pub by_faults: Vec<(String, Vec<Pooled>)>,
    /// The struck robot's relative utility over time, read in the same pass.
    pub utility: UtilityOverTime,
}

/// Replays the alarm on every trial of `series` (a complete sweep of `plan`, sampled
/// every `every` steps) at each θ of [`THETAS`].
pub fn curve(plan: &Plan, series: &Path, every: u64) -> Result<Curve, String> {
    let mut per_point: BTreeMap<usize, Vec<Vec<FaultOutcome>>> = BTreeMap::new();
    let mut utility = UtilityOverTime::new(plan, every);
    each_trial(series, |rows| {
        let point = rows[0].point;
        let p = plan
            .points
            .get(point)
            .ok_or_else(|| format!("point {point} of the series is not in the plan"))?;
        per_point
            .entry(point)
            .or_default()
            .push(trial_outcomes(p, rows, every));
        utility.add(p, rows);
        Ok(())
    })?;
    let mut rows = Vec::new();
    let mut by_faults: Vec<(String, Vec<Pooled>)> = Vec::new();
    for (point, outcomes) in per_point {
        let faults = plan.points[point]
            .faults
            .clone()
            .unwrap_or_default()
            .to_string();
        let slot = match by_faults.iter().position(|(f, _)| *f == faults) {
            Some(i) => i,
            None => {
                by_faults.push((faults.clone(), vec![(Vec::new(), Vec::new()); THETAS.len()]));
                by_faults.len() - 1
            }
        };
        for (t, &theta) in THETAS.iter().enumerate() {
            let at: Vec<&FaultOutcome> = outcomes.iter().map(|o| &o[t]).collect();
            let faulty: Vec<&&FaultOutcome> = at.iter().filter(|o| o.faulty_robots > 0).collect();
            let delays: Vec<f64> = faulty
                .iter()
                .filter_map(|o| o.detection_delay)
                .map(|d| d as f64)
                .collect();
            let false_alarms: usize = at.iter().map(|o| o.false_alarms).sum();
            let cell = &mut by_faults[slot].1[t];
            cell.0.extend(
                faulty
                    .iter()
                    .map(|o| f64::from(u8::from(o.detection_step.is_some()))),
            );
            cell.1.extend(at.iter().map(|o| o.false_alarms as f64));
            rows.push(RocRow {
                point,
                faults: faults.clone(),
                theta,
                missions: at.len(),
                faulty_missions: faulty.len(),
                detected: delays.len(),
                detection_rate: (!faulty.is_empty())
                    .then(|| delays.len() as f64 / faulty.len() as f64),
                false_alarms,
                false_alarms_per_mission: false_alarms as f64 / at.len() as f64,
                mean_detection_delay: crate::stats::mean(&delays),
            });
        }
    }
    Ok(Curve {
        rows,
        by_faults,
        utility,
    })
}

/// Writes `roc.csv`, the curve's two figure tables and the table of relative utility
/// over time (`figU1.csv`, [`crate::analysis::utility`]) of a complete sweep's series
/// (sampled every `every` steps) in `out`, and returns the curve's tables.
pub fn write(
    plan: &Plan,
    every: u64,
    out: &Path,
) -> Result<Vec<(Figure, Vec<FigureRow>)>, RunError> {
    let series = out.join(SERIES);
    let c = curve(plan, &series, every).map_err(|message| RunError::Folder {
        path: out.to_path_buf(),
        message,
    })?;
    let path = out.join(ROC);
    write_atomically(&path, &c.rows).map_err(io_at(&path))?;
    let mut tables = Vec::new();
    for (i, f) in roc_figures(plan).into_iter().enumerate() {
        let mut rows = Vec::new();
        for (faults, cells) in &c.by_faults {
            for (theta, cell) in THETAS.iter().zip(cells) {
                let values = if i == 0 { &cell.0 } else { &cell.1 };
                if i == 0 && values.is_empty() {
                    continue;
                }
                rows.push(means_row(&f, theta.to_string(), faults.clone(), values));
            }
        }
        let path = out.join(f.file_name());
        write_atomically(&path, &rows).map_err(io_at(&path))?;
        tables.push((f, rows));
    }
    let path = out.join(utility_file_name());
    write_atomically(&path, &c.utility.rows(plan.confidence)).map_err(io_at(&path))?;
    Ok(tables)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(relative: &[[f64; 2]], every: u64) -> Vec<SeriesRecord> {
        relative
            .iter()
            .enumerate()
            .flat_map(|(i, us)| {
                us.iter().enumerate().map(move |(robot, &u)| SeriesRecord {
                    point: 0,
                    trial: 0,
                    seed: 1,
                    step: i as u64 * every,
                    robot,
                    faulty: false,
                    utility: u,
                    relative_utility: Some(u),
                    credits_received: 0,
                    goals_left: 1,
                })
            })
            .collect()
    }

    fn rule(theta: f64, window: u32) -> AlarmRule {
        AlarmRule {
            theta,
            window,
            warmup: 100,
        }
    }

    /// The replay raises an alarm where the mission's rule would: after the warm-up,
    /// once `window` checks in a row are below θ, and at a series every 50 steps only
    /// at the mission's checks; a longer interval keeps the window's span of steps.
    #[test]
    fn the_replay_is_the_missions_alarm() {
        let us = [[1.0, 1.0], [0.1, 1.9], [0.1, 1.9], [0.1, 1.9], [1.0, 1.0]];
        let a = replay(&rows(&us, 100), &rule(0.5, 2), 100);
        assert_eq!(
            a,
            [Alarm {
                robot: 0,
                step: 200
            }]
        );
        assert!(replay(&rows(&us, 100), &rule(0.05, 2), 100).is_empty());
        assert!(replay(&rows(&us, 100), &rule(0.5, 4), 100).is_empty());
        // Every 50 steps: rows at 50, 150, ... are no checks.
        let a = replay(&rows(&us, 50), &rule(0.5, 1), 50);
        assert_eq!(
            a,
            [Alarm {
                robot: 0,
                step: 100
            }]
        );
        // Every 200 steps: a window of 2 checks (200 steps) is one row.
        assert_eq!(replay_checks(&rule(0.5, 2), 200), (200, 1));
        assert_eq!(replay_checks(&rule(0.5, 3), 200), (200, 2));
        assert_eq!(replay_checks(&rule(0.5, 3), 25), (100, 3));
    }

    #[test]
    fn the_thresholds_are_twentieths() {
        assert_eq!(THETAS[0], 0.05);
        assert_eq!(THETAS[2].to_string(), "0.15");
        assert_eq!(THETAS[19], 1.0);
    }
}
