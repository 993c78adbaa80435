//! A point's faults, alarm and downgrade (§5.2, issue 22): the mission's [`Malfunction`], and the rule that a sweep naming any of them has all of their columns and one naming none has none.

use crate::experiments::run_error::RunError;
use crate::experiments::Point;
use crate::model::mission::{
    AlarmRule, FaultList, Malfunction, Mission, MissionResult, RobotSample, DEFAULT_ALARM_WARMUP,
    DEFAULT_ALARM_WINDOW,
};
use crate::model::testbed::Testbed;

/// The mission of `point` with `seed` on `testbed`, run to its end: its configuration,
/// its faults, alarm and downgrade, and its changes of the world.
pub fn run_point(testbed: &Testbed, point: &Point, seed: u64) -> Result<MissionResult, RunError> {
    let world = point.world(testbed)?;
    let mut mission = Mission::new(testbed, point.config(), seed).map_err(RunError::Config)?;
    mission.set_malfunction(point.malfunction())?;
    if let Some(w) = &world {
        mission.set_world(w);
    }
    Ok(mission.run())
}

/// [`run_point`], sampling every robot every `every` steps ([`Mission::run_sampled`]):
/// the same mission, and its samples in order.
pub fn run_point_sampled(
    testbed: &Testbed,
    point: &Point,
    seed: u64,
    every: u64,
) -> Result<(MissionResult, Vec<RobotSample>), RunError> {
    let world = point.world(testbed)?;
    let mut mission = Mission::new(testbed, point.config(), seed).map_err(RunError::Config)?;
    mission.set_malfunction(point.malfunction())?;
    if let Some(w) = &world {
        mission.set_world(w);
    }
    let mut samples = Vec::new();
    let result = mission.run_sampled(every, |s| samples.extend(s));
    Ok((result, samples))
}

/// `--alarm`'s parser: a relative utility, a number of at least 0.
pub fn alarm_flag(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x >= 0.0 && x.is_finite() => Ok(x),
        _ => Err(format!(
            "'{s}' is not a relative utility (a number of at least 0)"
        )),
    }
}

impl Point {
    /// Whether the point names faults, an alarm or a downgrade: then its trial rows have
    /// those columns and the fault measures (docs/MODEL.md, "Outputs kept as they were").
    pub fn has_fault_columns(&self) -> bool {
        self.faults.is_some()
    }

    /// A point that names any of the faults, the alarm, its window and warm-up or the
    /// downgrade names them all, the others at their defaults (no fault, no alarm, the
    /// default window and warm-up, no downgrade); one that names none is left as it is.
    /// Every point of a sweep names the same ones (its base's and its axes'), so a
    /// sweep's rows all have the same columns.
    pub(crate) fn fill_faults(&mut self) {
        let named = self.faults.is_some()
            || self.alarm.is_some()
            || self.alarm_window.is_some()
            || self.alarm_warmup.is_some()
            || self.downgrade.is_some();
        if named {
            self.faults.get_or_insert_with(FaultList::default);
            self.alarm.get_or_insert(0.0);
            self.alarm_window
                .get_or_insert(u64::from(DEFAULT_ALARM_WINDOW));
            self.alarm_warmup.get_or_insert(DEFAULT_ALARM_WARMUP);
            self.downgrade.get_or_insert(0);
        }
    }

    /// What the point's faults add to its key: nothing when it names none.
    pub(crate) fn fault_key(&self) -> String {
        match &self.faults {
            None => String::new(),
            Some(f) => format!(
                ";faults={f};alarm={};alarm_window={};alarm_warmup={};downgrade={}",
                self.alarm.unwrap_or(0.0),
                self.alarm_window.unwrap_or(u64::from(DEFAULT_ALARM_WINDOW)),
                self.alarm_warmup.unwrap_or(DEFAULT_ALARM_WARMUP),
                self.downgrade.unwrap_or(0)
            ),
        }
    }

    /// The point's alarm rule at threshold `theta`, its window and warm-up as the point
    /// names them (the defaults if it names none): the rule a receiver-operating curve
    /// replays at each θ (`crate::analysis::roc`).
    pub fn alarm_at(&self, theta: f64) -> AlarmRule {
        let window = self.alarm_window.unwrap_or(u64::from(DEFAULT_ALARM_WINDOW));
        AlarmRule {
            theta,
            window: u32::try_from(window).unwrap_or(u32::MAX),
            warmup: self.alarm_warmup.unwrap_or(DEFAULT_ALARM_WARMUP),
        }
    }

    /// The faults, alarm and downgrade of the point's missions: an alarm of 0 is none.
    pub fn malfunction(&self) -> Malfunction {
        Malfunction {
            faults: self.faults.clone().unwrap_or_default().0,
            alarm: self
                .alarm
                .filter(|&t| t > 0.0)
                .map(|theta| self.alarm_at(theta)),
            downgrade: u32::try_from(self.downgrade.unwrap_or(0)).unwrap_or(u32::MAX),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::trials::{columns, fault_columns, TrialRecord};
    use crate::model::mission::{Fault, FaultKind};

    /// A point that names no fault is keyed, and its row written, as before faults
    /// existed; one that names any names them all, and its key says so.
    #[test]
    fn a_point_without_faults_is_as_it_was() {
        let plain = Point::unset().normalised();
        assert!(!plain.has_fault_columns());
        assert!(!plain.key().contains("fault"));
        assert_eq!(plain.malfunction(), Malfunction::default());
        let alarmed = Point {
            alarm: Some(0.5),
            ..Point::unset()
        }
        .normalised();
        assert!(alarmed.has_fault_columns());
        assert_eq!(alarmed.faults, Some(FaultList::default()));
        assert_eq!(alarmed.downgrade, Some(0));
        assert!(alarmed
            .key()
            .ends_with(";faults=none;alarm=0.5;alarm_window=10;alarm_warmup=5000;downgrade=0"));
        assert_eq!(alarmed.seed_key(), plain.seed_key(), "faults draw no seed");
        let rule = alarmed.malfunction().alarm.unwrap();
        assert_eq!((rule.theta, rule.window, rule.warmup), (0.5, 10, 5000));
        let off = Point {
            alarm: Some(0.0),
            ..Point::unset()
        };
        assert_eq!(off.malfunction().alarm, None, "an alarm of 0 is none");
    }

    /// A broken motor's missions never finish; their alarms count all the same, while
    /// the measures of a finished mission still leave them out.
    #[test]
    fn alarm_metrics_keep_censored_trials() {
        use crate::experiments::tables::Samples;
        use crate::experiments::Metric;
        let point = Point {
            faults: Some("0:broken-motor@10000".parse().unwrap()),
            ..Point::unset()
        }
        .normalised();
        let trial = |i: u32, step: Option<u64>| TrialRecord {
            censored: true,
            faulty_robots: Some(1),
            alarms: Some(3),
            false_alarms: Some(2),
            detection_step: Some(step),
            detection_delay: Some(step.map(|s| s - 10_000)),
            ..TrialRecord::blank(&point, i, u64::from(i))
        };
        let records = [trial(0, Some(10_900)), trial(1, None)];
        let samples = Samples::new(&records, false);
        assert_eq!(
            samples.values(&point, Metric::DetectionDelay),
            (vec![900.0], 1)
        );
        assert_eq!(
            samples.values(&point, Metric::Detected),
            (vec![1.0, 0.0], 0)
        );
        assert_eq!(
            samples.values(&point, Metric::FalseAlarms),
            (vec![2.0, 2.0], 0)
        );
        assert_eq!(samples.values(&point, Metric::MissionTime), (vec![], 2));
    }

    /// The fault columns come after the parameters' and the measures', and a row with
    /// them reads back as it was written.
    #[test]
    fn fault_columns_extend_the_trial_row() {
        let base = columns();
        let all = fault_columns();
        let added: Vec<&str> = all
            .iter()
            .filter(|c| !base.contains(c))
            .map(String::as_str)
            .collect();
        assert_eq!(
            added,
            [
                "faults",
                "alarm",
                "alarm_window",
                "alarm_warmup",
                "downgrade",
                "faulty_robots",
                "alarms",
                "false_alarms",
                "detection_step",
                "detection_delay"
            ]
        );
        let point = Point {
            faults: Some(FaultList(vec![Fault {
                robot: 2,
                kind: FaultKind::DamagedSensor,
                severity: 0.25,
                from: 10_000,
            }])),
            ..Point::unset()
        }
        .normalised();
        let row = TrialRecord {
            faulty_robots: Some(1),
            alarms: Some(0),
            false_alarms: Some(0),
            detection_step: Some(None),
            detection_delay: Some(None),
            censored: true,
            ..TrialRecord::blank(&point, 3, 9)
        };
        let dir = crate::files::scratch("fault-row");
        let path = dir.join("trials.csv");
        crate::experiments::trials::write_atomically(&path, std::slice::from_ref(&row)).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains(",2:damaged-sensor:0.25@10000,0.0,10,5000,0,"),
            "{text}"
        );
        let back = crate::experiments::trials::read(&path).unwrap();
        assert_eq!(back, [row]);
    }
}
