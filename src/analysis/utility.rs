//! §5.2's "its utility will get lower and lower" over a whole sweep: the relative utility of the robot a fault strikes, step by step, by fault, with intervals over trials, drawn from `series.csv` (issue 22 item 6, figure U1).
//!
//! The watch page draws one mission's relative utilities; this is the figure over many.
//! At each step of a grid, each trial gives one value: the relative utility of the
//! robot its point's faults name (their mean if they name several), or of robot 0 in a
//! point without faults, the robot that `experiments/malfunction.json` strikes, so the
//! healthy team's series is the faulty robot's control, drawn on the same trials up to
//! the fault (faults enter no seed). The grid is every [`GRID`] steps (rounded up to a
//! multiple of the series' interval) up to [`AFTER_FAULT`] steps past the latest fault;
//! a mission that has ended gives no more values, so late points average the missions
//! still running (docs/MODEL.md, "The alarm's curve").

use std::collections::BTreeMap;

use crate::experiments::series::{fault_steps, SeriesRecord, UTILITY};
use crate::experiments::tables::{series_means_row, FigureRow};
use crate::experiments::{Plan, Point};

/// The grid's spacing in steps, before rounding up to the series' interval.
pub const GRID: u64 = 2_500;

/// How far past the latest fault the figure runs, in steps: the longest detection
/// window any alarm claim names (`experiments/claims.json`).
pub const AFTER_FAULT: u64 = 50_000;

/// The x and the metric the figure's rows name.
const X_NAME: &str = "step";
const METRIC: &str = "relative_utility";

/// The figure's values as trials are added: by faults (in the order first met), by
/// step, one value per trial.
pub struct UtilityOverTime {
    grid: u64,
    until: u64,
    by_faults: Vec<(String, BTreeMap<u64, Vec<f64>>)>,
}

impl UtilityOverTime {
    /// An empty figure for `plan`'s series, sampled every `every` steps.
    pub fn new(plan: &Plan, every: u64) -> UtilityOverTime {
        let every = every.max(1);
        UtilityOverTime {
            grid: every * GRID.div_ceil(every),
            until: fault_steps(plan).last().copied().unwrap_or(0) + AFTER_FAULT,
            by_faults: Vec::new(),
        }
    }

    /// Adds one trial of `point`: its series rows, by step and then robot.
    pub fn add(&mut self, point: &Point, rows: &[SeriesRecord]) {
        let mut struck: Vec<usize> = point.malfunction().faults.iter().map(|f| f.robot).collect();
        struck.sort_unstable();
        struck.dedup();
        if struck.is_empty() {
            struck.push(0);
        }
        let faults = point.faults.clone().unwrap_or_default().to_string();
        let slot = match self.by_faults.iter().position(|(f, _)| *f == faults) {
            Some(i) => i,
            None => {
                self.by_faults.push((faults, BTreeMap::new()));
                self.by_faults.len() - 1
            }
        };
        let (grid, until) = (self.grid, self.until);
        for at in rows.chunk_by(|a, b| a.step == b.step) {
            let step = at[0].step;
            if step % grid != 0 || step > until {
                continue;
            }
            let values: Option<Vec<f64>> = struck
                .iter()
                .map(|&robot| at.iter().find(|r| r.robot == robot)?.relative_utility)
                .collect();
            if let Some(v) = values {
                let mean = v.iter().sum::<f64>() / v.len() as f64;
                self.by_faults[slot].1.entry(step).or_default().push(mean);
            }
        }
    }

    /// The figure's table: one row per fault and step, the mean over trials with its t
    /// interval at `confidence`.
    pub fn rows(&self, confidence: f64) -> Vec<FigureRow> {
        let mut rows = Vec::new();
        for (faults, steps) in &self.by_faults {
            for (step, values) in steps {
                rows.push(series_means_row(
                    (UTILITY, confidence),
                    (X_NAME, step.to_string()),
                    (METRIC, faults.clone()),
                    values,
                ));
            }
        }
        rows
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::spec::{Experiment, Overrides};
    use std::path::Path;

    fn plan(faults: &str) -> Plan {
        let text = format!(
            r#"{{"name": "u", "trials": 2, "base": {{"robots": 2, "goals": 4, "alarm": 0.2}},
            "axes": {{"faults": [[], {faults}]}}}}"#
        );
        Experiment::from_spec("u.json", &text, Path::new("."), &Overrides::default())
            .unwrap()
            .plan
    }

    fn sample(point: usize, step: u64, robot: usize, u: Option<f64>) -> SeriesRecord {
        SeriesRecord {
            point,
            trial: 0,
            seed: 1,
            step,
            robot,
            faulty: false,
            utility: u.unwrap_or(0.0),
            relative_utility: u,
            credits_received: 0,
            goals_left: 1,
        }
    }

    /// Each trial gives the struck robot's value at each step of the grid, robot 0
    /// in the healthy team; steps off the grid, past the window, or without a
    /// relative utility give nothing.
    #[test]
    fn a_trial_gives_the_struck_robots_value_on_the_grid() {
        let plan = plan(r#"[{"robot": 1, "kind": "broken-motor", "from": 5000}]"#);
        assert_eq!(fault_steps(&plan), [5000]);
        let mut u = UtilityOverTime::new(&plan, 1000);
        assert_eq!((u.grid, u.until), (3000, 55_000));
        let trial = |point, a: f64, b: f64| {
            let mut rows = Vec::new();
            for step in [0, 1000, 3000, 6000, 57_000] {
                let first = if step == 0 { None } else { Some(a) };
                rows.push(sample(point, step, 0, first));
                rows.push(sample(point, step, 1, Some(b)));
            }
            rows
        };
        u.add(&plan.points[0], &trial(0, 1.5, 0.5));
        u.add(&plan.points[0], &trial(0, 1.0, 1.0));
        u.add(&plan.points[1], &trial(1, 1.8, 0.2));
        let rows = u.rows(0.9);
        let got: Vec<(&str, &str, usize, Option<f64>)> = rows
            .iter()
            .map(|r| (r.series.as_str(), r.x.as_str(), r.n, r.mean))
            .collect();
        assert_eq!(
            got,
            [
                ("none", "3000", 2, Some(1.25)),
                ("none", "6000", 2, Some(1.25)),
                ("1:broken-motor:1@5000", "0", 1, Some(0.2)),
                ("1:broken-motor:1@5000", "3000", 1, Some(0.2)),
                ("1:broken-motor:1@5000", "6000", 1, Some(0.2)),
            ]
        );
        assert!(rows
            .iter()
            .all(|r| r.x_name == "step" && r.metric == "relative_utility" && r.figure == UTILITY));
        assert!(rows[0].ci_low.is_some() && rows[2].ci_low.is_none());
    }
}
