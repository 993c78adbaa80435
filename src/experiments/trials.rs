//! One row per trial: the record of a finished mission as `trials.csv` holds it, appended as trials finish and read back to resume.

use std::fs::{File, OpenOptions};
use std::io::{self, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::experiments::params::mission_params;
use crate::experiments::{Metric, Point};
use crate::model::mission::{MissionResult, Tally};

/// The team-level measures of a trial, declared once: the columns of `trials.csv` after
/// the point's, and what `cooplearn run --json` prints after its configuration, by the
/// same names. `team_measures!(view)` expands to `mission_params!(view { measures })`.
macro_rules! team_measures {
    ($view:ident) => {
        mission_params! { $view {
            censored: bool,
            /// Empty when censored.
            mission_time: Option<u64>,
            steps_run: u64,
            robot_steps: u64,
            mean_map_contribution: f64,
            /// Empty when no route was learned.
            map_contribution_percent: Option<f64>,
            mean_routes_by_experience: f64,
            mean_routes_to_mission_goals: f64,
            mean_subgoal_routes_by_experience: f64,
            mean_routes_received: f64,
            mean_goals_achieved: f64,
            mean_subgoals_achieved: f64,
            mean_cues_found: f64,
            mean_rgc_answered: f64,
            mismatches: u64,
            rgc: u64,
            rrgc: u64,
            cm: u64,
            sas: u64,
            /// Count broadcasts of the global rules.
            count_messages: u64,
            /// Refusals (team totals) where the refused robot's counter was 0, was positive, and
            /// by robots that had finished their goals.
            refusals_at_zero: u64,
            refusals_above_zero: u64,
            refusals_when_finished: u64,
            /// Robots that refused anyone at least once, and the mean step of their first
            /// refusal (the end of the "for free" period); empty if none refused.
            robots_refusing: usize,
            mean_first_refusal: Option<f64>,
            rgc_auto_rooted: u64,
            rgc_subgoal: u64,
            mean_subgoals_added: f64,
            abstentions: u64,
            /// Faults and the alarm (§5.2), only where the point names them: robots with a
            /// fault, alarms raised, false ones, and the first detection's step and delay
            /// (empty when no faulty robot was alarmed).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            faulty_robots: Option<u64>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            alarms: Option<u64>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            false_alarms: Option<u64>,
            #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
            detection_step: Option<Option<u64>>,
            #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
            detection_delay: Option<Option<u64>>,
            /// Task co-operation (§5.2's RTC), only where the point names an RTC rule: RTCs
            /// and rRTCs sent, goals transferred, the Gini of the robots' goals achieved,
            /// the robot that took on most (empty if none did) and its rank by its peers'
            /// utility at the end (0 the top), how often the lead changed
            /// hands, and with a fault (the first) the leader at the fault and the steps until
            /// another robot led (empty unless the faulty robot led and was succeeded).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            rtc_messages: Option<u64>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            rrtc_messages: Option<u64>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            tasks_transferred: Option<u64>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            goal_gini: Option<f64>,
            #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
            leader: Option<Option<usize>>,
            #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
            leader_rank: Option<Option<usize>>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            leader_changes: Option<u64>,
            #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
            leader_at_fault: Option<Option<usize>>,
            #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "present")]
            succession_delay: Option<Option<u64>>,
        } }
    };
}

/// The trial record's view of the parameter table and the measures: its point's
/// columns first, in the table's order, then the trial's own, then the measures.
macro_rules! trial_record_view {
    (({ $( $(#[$mdoc:meta])* $measure:ident : $mty:ty ),* $(,)? }) $(
        $(#[$doc:meta])*
        $field:ident : $ty:ty $(, $comp:ident : $cty:ty)? {
            default: $default:expr,
            param: $P:ident, $label:literal, nest $nest:literal,
            spec: $raw:ty => $how:ident $(($rule:ident))?, baseline: $bl:ident,
            seed: $seed:ident $(($noun:literal))?,
            flag: $(#[$fattr:meta])* $flag:ident : $fty:ty => $fhow:ident $(($frule:ident))?,
        }
    )*) => {
        /// A finished trial: its configuration, seed, and every team-level measure of the
        /// mission (what `cooplearn run --json` reports, with per-robot counts as team means).
        #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
        pub struct TrialRecord {
            $( $(#[$doc])* pub $field: $ty, $( pub $comp: $cty, )? )*
            pub trial: u32,
            pub seed: u64,
            $( $(#[$mdoc])* pub $measure: $mty, )*
        }

        /// A mission's team-level measures: a trial row without its point, trial and
        /// seed (see [`team_measures!`]).
        #[derive(Clone, Debug, Default, PartialEq, Serialize)]
        pub struct TeamMeasures {
            $( $(#[$mdoc])* pub $measure: $mty, )*
        }

        impl TrialRecord {
            /// A record of trial `trial` at `point` with every measure still zero.
            pub fn blank(point: &Point, trial: u32, seed: u64) -> TrialRecord {
                TrialRecord {
                    $( $field: point.$field.clone(), $( $comp: point.$comp.clone(), )? )*
                    trial,
                    seed,
                    ..TrialRecord::default()
                }
            }

            /// The point this trial belongs to.
            pub fn point(&self) -> Point {
                Point {
                    $( $field: self.$field.clone(), $( $comp: self.$comp.clone(), )? )*
                }
            }

            /// The record of a trial at `point` whose mission gave `r`.
            pub fn new(point: &Point, trial: u32, seed: u64, r: &MissionResult) -> TrialRecord {
                let m = TeamMeasures::of(r)
                    .with_fault_columns(point.has_fault_columns())
                    .with_rtc_columns(point.rtc.is_some());
                TrialRecord {
                    $( $measure: m.$measure, )*
                    ..TrialRecord::blank(point, trial, seed)
                }
            }

            /// The trial's measures, as `run --json` prints them.
            pub fn measures(&self) -> TeamMeasures {
                TeamMeasures { $( $measure: self.$measure, )* }
            }
        }
    };
}

team_measures!(trial_record_view);

impl TeamMeasures {
    /// The team-level measures of a mission's outcome: its totals, and per-robot counts
    /// as team means.
    pub fn of(r: &MissionResult) -> TeamMeasures {
        let n = r.robots.len() as f64;
        let total = |f: fn(&Tally) -> u64| r.robots.iter().map(|x| f(&x.tally)).sum::<u64>();
        let mean = |f: fn(&Tally) -> u64| total(f) as f64 / n;
        let achieved: Vec<u64> = r.robots.iter().map(|x| x.tally.goals_achieved).collect();
        let firsts: Vec<u64> = r
            .robots
            .iter()
            .filter_map(|x| x.tally.first_refusal)
            .collect();
        TeamMeasures {
            censored: r.censored,
            mission_time: r.mission_time,
            steps_run: r.steps_run,
            robot_steps: r.robot_steps,
            mean_map_contribution: r.mean_map_contribution,
            map_contribution_percent: r.map_contribution_percent,
            mean_routes_by_experience: r.mean_routes_by_experience,
            mean_routes_to_mission_goals: mean(|t| t.routes_to_mission_goals),
            mean_subgoal_routes_by_experience: mean(|t| t.subgoal_routes_by_experience),
            mean_routes_received: r.mean_routes_received,
            mean_goals_achieved: mean(|t| t.goals_achieved),
            mean_subgoals_achieved: mean(|t| t.subgoals_achieved),
            mean_cues_found: mean(|t| t.cues_found),
            mean_rgc_answered: mean(|t| t.rgc_answered),
            mismatches: r.robots.iter().map(|x| x.mismatches).sum(),
            rgc: r.messages.rgc,
            rrgc: r.messages.rrgc,
            cm: r.messages.cm,
            sas: r.messages.sas,
            count_messages: r.messages.count,
            refusals_at_zero: total(|t| t.refusals_at_zero),
            refusals_above_zero: total(|t| t.refusals_above_zero),
            refusals_when_finished: total(|t| t.refusals_when_finished),
            robots_refusing: firsts.len(),
            mean_first_refusal: (!firsts.is_empty())
                .then(|| firsts.iter().sum::<u64>() as f64 / firsts.len() as f64),
            rgc_auto_rooted: total(|t| t.rgc_auto_rooted),
            rgc_subgoal: total(|t| t.rgc_subgoal),
            mean_subgoals_added: mean(|t| t.subgoals_added),
            abstentions: total(|t| t.abstentions),
            faulty_robots: r.faults.as_ref().map(|f| f.faulty_robots as u64),
            alarms: r.faults.as_ref().map(|f| f.alarms as u64),
            false_alarms: r.faults.as_ref().map(|f| f.false_alarms as u64),
            detection_step: r.faults.as_ref().map(|f| f.detection_step),
            detection_delay: r.faults.as_ref().map(|f| f.detection_delay),
            rtc_messages: r.tasks.as_ref().map(|_| r.messages.rtc),
            rrtc_messages: r.tasks.as_ref().map(|_| r.messages.rrtc),
            tasks_transferred: r.tasks.as_ref().map(|t| t.tasks_transferred),
            goal_gini: crate::stats::gini(&achieved),
            leader: r.tasks.as_ref().map(|t| t.leader),
            leader_rank: r.tasks.as_ref().map(|t| t.leader_rank),
            leader_changes: r.tasks.as_ref().map(|t| t.leader_changes),
            leader_at_fault: r.tasks.as_ref().map(|t| t.leader_at_fault),
            succession_delay: r.tasks.as_ref().map(|t| t.succession_delay),
        }
    }

    /// The measures with the RTC columns (§5.2) if `on` (a mission under `rtc: off` has
    /// no message and no transfer to count, and the Gini of its goals achieved as any
    /// mission has), without them otherwise.
    pub fn with_rtc_columns(mut self, on: bool) -> TeamMeasures {
        if on {
            self.rtc_messages.get_or_insert(0);
            self.rrtc_messages.get_or_insert(0);
            self.tasks_transferred.get_or_insert(0);
            self.goal_gini.get_or_insert(0.0);
            self.leader.get_or_insert(None);
            self.leader_rank.get_or_insert(None);
            self.leader_changes.get_or_insert(0);
            self.leader_at_fault.get_or_insert(None);
            self.succession_delay.get_or_insert(None);
        } else {
            self.rtc_messages = None;
            self.rrtc_messages = None;
            self.tasks_transferred = None;
            self.goal_gini = None;
            self.leader = None;
            self.leader_rank = None;
            self.leader_changes = None;
            self.leader_at_fault = None;
            self.succession_delay = None;
        }
        self
    }

    /// The measures with the fault columns (§5.2) if `on` (zero where the mission had
    /// nothing to count: a point naming no fault, no alarm and no downgrade), without
    /// them otherwise.
    pub fn with_fault_columns(mut self, on: bool) -> TeamMeasures {
        if on {
            self.faulty_robots.get_or_insert(0);
            self.alarms.get_or_insert(0);
            self.false_alarms.get_or_insert(0);
            self.detection_step.get_or_insert(None);
            self.detection_delay.get_or_insert(None);
        } else {
            self.faulty_robots = None;
            self.alarms = None;
            self.false_alarms = None;
            self.detection_step = None;
            self.detection_delay = None;
        }
        self
    }
}

/// A column that is there, read as `Some` even when its cell is empty: the fault
/// measures' `detection_step` and `detection_delay`, whose empty cell means "none".
fn present<'de, D, T>(d: D) -> Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    T::deserialize(d).map(Some)
}

impl TrialRecord {
    /// The trial's value of `metric`, if it has one. A censored trial has no mission
    /// time; with `include_censored` its steps run stand in, a lower bound.
    pub fn metric(&self, metric: Metric, include_censored: bool) -> Option<f64> {
        Some(match metric {
            Metric::MissionTime => match self.mission_time {
                Some(t) => t as f64,
                None if include_censored => self.steps_run as f64,
                None => return None,
            },
            Metric::MeanMapContribution => self.mean_map_contribution,
            Metric::MapContributionPercent => self.map_contribution_percent?,
            Metric::MeanRoutesByExperience => self.mean_routes_by_experience,
            Metric::MeanRoutesReceived => self.mean_routes_received,
            Metric::MeanRoutesToMissionGoals => self.mean_routes_to_mission_goals,
            Metric::MeanSubgoalRoutesByExperience => self.mean_subgoal_routes_by_experience,
            Metric::RobotSteps => self.robot_steps as f64,
            Metric::Messages => {
                (self.rgc + self.rrgc + self.cm + self.sas + self.count_messages) as f64
            }
            Metric::CountMessages => self.count_messages as f64,
            Metric::Refusals => self.refusals() as f64,
            Metric::RefusalShareAtZero => share(self.refusals_at_zero, self.refusals())?,
            Metric::RefusalShareWhenFinished => {
                share(self.refusals_when_finished, self.refusals())?
            }
            Metric::MeanFirstRefusal => self.mean_first_refusal?,
            Metric::RobotsRefusing => self.robots_refusing as f64,
            Metric::RgcSubgoalShare => share(self.rgc_subgoal, self.rgc)?,
            Metric::MeanSubgoalsAdded => self.mean_subgoals_added,
            Metric::Abstentions => self.abstentions as f64,
            Metric::Detected => match (self.faulty_robots?, self.detection_step?) {
                (0, _) => return None,
                (_, step) => f64::from(u8::from(step.is_some())),
            },
            Metric::DetectionDelay => self.detection_delay?? as f64,
            Metric::FalseAlarms => self.false_alarms? as f64,
            Metric::Alarms => self.alarms? as f64,
            Metric::RtcMessages => self.rtc_messages? as f64,
            Metric::TasksTransferred => self.tasks_transferred? as f64,
            Metric::GoalGini => self.goal_gini?,
            Metric::LeaderRank => self.leader_rank?? as f64,
            Metric::LeaderChanges => self.leader_changes? as f64,
            Metric::SuccessionDelay => self.succession_delay?? as f64,
        })
    }

    /// RGCs refused by anyone in the trial.
    pub fn refusals(&self) -> u64 {
        self.refusals_at_zero + self.refusals_above_zero
    }
}

/// `part / whole`, or `None` when there is no whole.
fn share(part: u64, whole: u64) -> Option<f64> {
    (whole > 0).then(|| part as f64 / whole as f64)
}

/// A fault in a trials file, with the file and line.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {message}", .path.display(), .line.map_or(String::new(), |l| format!(":{l}")))]
pub struct TrialsError {
    pub path: PathBuf,
    pub line: Option<u64>,
    pub message: String,
}

fn io_error(path: &Path, e: impl std::fmt::Display) -> TrialsError {
    TrialsError {
        path: path.to_path_buf(),
        line: None,
        message: e.to_string(),
    }
}

/// Reads every complete row of a trials file. A last line cut short by a kill (no
/// final newline) is not a row and is ignored. The header must be [`columns`] exactly,
/// since rows are read by it: a renamed column would read as empty, swapped ones as each
/// other's data. Each row must agree with itself: a mission time exactly when the trial
/// is not censored.
pub fn read(path: &Path) -> Result<Vec<TrialRecord>, TrialsError> {
    // No bound on the file (a sweep's rows are as many as its plan's trials), but one on
    // each row, so a file of one endless line is refused in milliseconds.
    let max = crate::files::MAX_TRIALS_ROW_BYTES;
    let text = crate::files::read_bounded(path, u64::MAX - 1, max, "trials file")
        .map_err(|e| io_error(path, e))?;
    let complete = match text.rfind('\n') {
        Some(i) => &text[..=i],
        None => return Ok(Vec::new()),
    };
    let at = |line: Option<u64>, message: String| TrialsError {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut reader = csv::Reader::from_reader(complete.as_bytes());
    let header = reader
        .headers()
        .map_err(|e| at(Some(1), format!("not a trials header: {e}")))?
        .clone();
    check_header(&header).map_err(|m| at(Some(1), m))?;
    let mut out = Vec::new();
    for row in reader.records() {
        let row = row.map_err(|e| {
            at(
                e.position().map(|p| p.line()),
                format!("not a trial row: {e}"),
            )
        })?;
        let line = row.position().map(|p| p.line());
        let record: TrialRecord = row
            .deserialize(Some(&header))
            .map_err(|e| at(line, format!("not a trial row: {e}")))?;
        check_row(&record).map_err(|m| at(line, m))?;
        out.push(record);
    }
    Ok(out)
}

/// The columns of `trials.csv` in order: the header a [`TrialLog`] writes.
pub fn columns() -> Vec<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(TrialRecord::default())
        .expect("a record serialises");
    let bytes = w.into_inner().expect("writing to memory cannot fail");
    let mut r = csv::Reader::from_reader(bytes.as_slice());
    r.headers()
        .expect("the header just written")
        .iter()
        .map(str::to_string)
        .collect()
}

/// The columns of `trials.csv` in a sweep that names faults, an alarm or a downgrade:
/// [`columns`] with the points' and the measures' fault columns.
pub fn fault_columns() -> Vec<String> {
    columns_of(true, false, false, false)
}

/// The columns of `trials.csv` in a sweep that names faults (or an alarm or a
/// downgrade) if `faults`, a search or a sense radius if `search`, an RTC rule if `rtc`
/// and changes of the world if `changes`: [`columns`] with those parameters' columns, the
/// fault measures with the faults and the RTC measures with the RTC rule.
pub fn columns_of(faults: bool, search: bool, rtc: bool, changes: bool) -> Vec<String> {
    let point = Point {
        faults: faults.then(Default::default),
        search: search.then(Default::default),
        rtc: rtc.then(Default::default),
        changes: changes.then(Default::default),
        ..Point::unset()
    }
    .normalised();
    let m = TeamMeasures::default()
        .with_fault_columns(faults)
        .with_rtc_columns(rtc);
    let record = TrialRecord {
        faulty_robots: m.faulty_robots,
        alarms: m.alarms,
        false_alarms: m.false_alarms,
        detection_step: m.detection_step,
        detection_delay: m.detection_delay,
        rtc_messages: m.rtc_messages,
        rrtc_messages: m.rrtc_messages,
        tasks_transferred: m.tasks_transferred,
        goal_gini: m.goal_gini,
        leader: m.leader,
        leader_rank: m.leader_rank,
        leader_changes: m.leader_changes,
        leader_at_fault: m.leader_at_fault,
        succession_delay: m.succession_delay,
        ..TrialRecord::blank(&point, 0, 0)
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(record).expect("a record serialises");
    let bytes = w.into_inner().expect("writing to memory cannot fail");
    let mut r = csv::Reader::from_reader(bytes.as_slice());
    let header = r.headers().expect("the header just written");
    header.iter().map(str::to_string).collect()
}

/// Checks a trials file's header against [`columns_of`] the parameters it names (a
/// `faults` column for faults, a `search` column for a search); the message names the
/// first column that is not where it belongs.
fn check_header(header: &csv::StringRecord) -> Result<(), String> {
    let names = |c: &str| header.iter().any(|h| h == c);
    let columns = columns_of(
        names("faults"),
        names("search"),
        names("rtc"),
        names("changes"),
    );
    let want: Vec<&str> = columns.iter().map(String::as_str).collect();
    let got: Vec<&str> = header.iter().collect();
    let Some(i) = (0..want.len().max(got.len())).find(|&i| got.get(i) != want.get(i)) else {
        return Ok(());
    };
    let column = i + 1;
    Err(match (got.get(i), want.get(i)) {
        (Some(g), Some(w)) if !want.contains(g) => {
            format!("unknown column '{g}' (column {column}, where '{w}' belongs)")
        }
        (Some(g), None) if !want.contains(g) => {
            format!("unknown column '{g}' (column {column}, after the last one)")
        }
        (_, Some(w)) if !got.contains(w) => {
            format!("no '{w}' column (column {column} should be it)")
        }
        (Some(g), Some(w)) => {
            format!("column {column} is '{g}', where '{w}' belongs: the columns are out of order")
        }
        (Some(g), None) => format!("column '{g}' a second time (column {column})"),
        (None, _) => unreachable!("a missing column is named above"),
    })
}

/// Checks that a row agrees with itself: the mission time is empty exactly when the
/// trial is censored (it ran out of steps before its goals were done).
fn check_row(r: &TrialRecord) -> Result<(), String> {
    match (r.censored, r.mission_time) {
        (false, None) => Err("mission_time is empty, but the trial is not censored".to_string()),
        (true, Some(t)) => Err(format!(
            "mission_time is {t}, but the trial is censored (a censored trial has none)"
        )),
        _ => Ok(()),
    }
}

/// Writes records to a CSV file through a temporary file and a rename, so a reader
/// never sees a half-written table.
pub fn write_atomically<T: Serialize>(path: &Path, rows: &[T]) -> io::Result<()> {
    crate::files::stream_atomically(path, |out| {
        let mut w = csv::Writer::from_writer(out);
        for r in rows {
            w.serialize(r)?;
        }
        w.flush()
    })
}

/// `trials.csv` while a sweep runs: each finished trial is appended and flushed at once,
/// so a kill loses at most the trials still running. A sweep's `series.csv` is logged
/// the same way, its rows `T`.
pub struct TrialLog<T = TrialRecord> {
    writer: csv::Writer<File>,
    rows: std::marker::PhantomData<T>,
}

impl<T: Serialize> TrialLog<T> {
    /// Opens the log for appending. A new or empty file gets the header; a file whose
    /// last row was cut short by a kill is cut back to its last complete row.
    pub fn open(path: &Path) -> Result<TrialLog<T>, TrialsError> {
        let mut file = OpenOptions::new()
            .read(true)
            .append(true)
            .create(true)
            .open(path)
            .map_err(|e| io_error(path, e))?;
        let len = file.metadata().map_err(|e| io_error(path, e))?.len();
        if len > 0 {
            let mut text = Vec::new();
            file.seek(SeekFrom::Start(0))
                .map_err(|e| io_error(path, e))?;
            file.read_to_end(&mut text).map_err(|e| io_error(path, e))?;
            let keep = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            if keep < text.len() {
                file.set_len(keep as u64).map_err(|e| io_error(path, e))?;
            }
        }
        let has_header = file.metadata().map_err(|e| io_error(path, e))?.len() > 0;
        let writer = csv::WriterBuilder::new()
            .has_headers(!has_header)
            .from_writer(file);
        Ok(TrialLog {
            writer,
            rows: std::marker::PhantomData,
        })
    }

    /// Appends one record and flushes it to the file (csv's flush passes through to
    /// the file).
    pub fn append(&mut self, r: &T) -> io::Result<()> {
        self.writer.serialize(r)?;
        self.writer.flush()
    }

    /// Appends several rows and flushes them together.
    pub fn append_all(&mut self, rows: &[T]) -> io::Result<()> {
        for r in rows {
            self.writer.serialize(r)?;
        }
        self.writer.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::{scratch, Scratch};
    use crate::model::mission::{GoalOrder, Mission, MissionConfig};
    use crate::model::policy::{Credit, PolicyKind, K};
    use crate::model::testbed::Testbed;
    use std::io::Write;

    fn record(trial: u32) -> TrialRecord {
        let t = Testbed::kirke1998();
        let point = Point {
            testbed: t.name().to_string(),
            testbed_hash: format!("{:016x}", t.content_hash()),
            robots: 3,
            goals: 4,
            sharing: true,
            policy: PolicyKind::Local,
            k: Some(K::Finite(0.5)),
            tau: None,
            credit: Some(Credit::Own),
            goal_order: GoalOrder::Same,
            chunk_limit: 150,
            max_steps: 100_000,
            ..Point::unset()
        }
        .normalised();
        let config: MissionConfig = point.config();
        let r = Mission::new(&t, config, trial as u64).unwrap().run();
        TrialRecord::new(&point, trial, trial as u64, &r)
    }

    #[test]
    fn rows_round_trip_exactly() {
        let dir = scratch("trials-roundtrip");
        let path = dir.join("trials.csv");
        let _ = std::fs::remove_file(&path);
        let rows = vec![record(0), record(1)];
        let mut log = TrialLog::open(&path).unwrap();
        for r in &rows {
            log.append(r).unwrap();
        }
        drop(log);
        assert_eq!(read(&path).unwrap(), rows);
        // Reopening appends without a second header.
        let mut log = TrialLog::open(&path).unwrap();
        log.append(&record(2)).unwrap();
        drop(log);
        assert_eq!(read(&path).unwrap().len(), 3);
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.matches("testbed,testbed_hash").count(), 1);
    }

    #[test]
    fn a_row_cut_short_by_a_kill_is_dropped() {
        let dir = scratch("trials-cut");
        let path = dir.join("trials.csv");
        let _ = std::fs::remove_file(&path);
        let mut log = TrialLog::open(&path).unwrap();
        log.append(&record(0)).unwrap();
        log.append(&record(1)).unwrap();
        drop(log);
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, &text[..text.len() - 10]).unwrap();
        assert_eq!(read(&path).unwrap().len(), 1);
        let mut log = TrialLog::open(&path).unwrap();
        log.append(&record(1)).unwrap();
        drop(log);
        assert_eq!(read(&path).unwrap(), vec![record(0), record(1)]);
    }

    #[test]
    fn a_row_beyond_the_bound_is_refused_naming_its_line_and_the_limit() {
        let dir = scratch("trials-long");
        let path = dir.join("trials.csv");
        write_atomically(&path, &[record(0)]).unwrap();
        let mut text = std::fs::read_to_string(&path).unwrap();
        text.push_str(&"9".repeat(crate::files::MAX_TRIALS_ROW_BYTES + 1));
        std::fs::write(&path, text).unwrap();
        let err = read(&path).unwrap_err().to_string();
        assert_eq!(
            err,
            format!(
                "{}: line 3 is longer than 64 KiB, the most a line of a trials file may be",
                path.display()
            )
        );
    }

    #[test]
    fn a_malformed_row_names_its_line() {
        let dir = scratch("trials-bad");
        let path = dir.join("trials.csv");
        let _ = std::fs::remove_file(&path);
        let mut log = TrialLog::open(&path).unwrap();
        log.append(&record(0)).unwrap();
        drop(log);
        let mut f = OpenOptions::new().append(true).open(&path).unwrap();
        writeln!(f, "kirke1998,nonsense").unwrap();
        let e = read(&path).unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.to_string().contains("not a trial row"), "{e}");
    }

    /// A trials file of two rows, with `edit` applied to its text.
    /// The scratch folder holding it goes with the first of the pair.
    fn tampered(name: &str, edit: impl Fn(&str) -> String) -> (Scratch, PathBuf) {
        let dir = scratch(&format!("trials-{name}"));
        let path = dir.join("trials.csv");
        write_atomically(&path, &[record(0), record(1)]).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, edit(&text)).unwrap();
        (dir, path)
    }

    /// Swaps two cells of every line, the header's included.
    fn swap_cells(text: &str, a: usize, b: usize) -> String {
        let mut out = String::new();
        for line in text.lines() {
            let mut cells: Vec<&str> = line.split(',').collect();
            cells.swap(a, b);
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }

    #[test]
    fn a_header_that_is_not_the_trials_columns_is_refused_naming_the_column() {
        let cols = columns();
        let time = cols.iter().position(|c| c == "mission_time").unwrap();
        let steps = time + 1;
        assert_eq!(cols[steps], "steps_run");
        let text = {
            let (_dir, path) = tampered("original", str::to_string);
            std::fs::read_to_string(path).unwrap()
        };
        let mut dropped = String::new();
        for line in text.lines() {
            let mut cells: Vec<&str> = line.split(',').collect();
            cells.remove(time);
            dropped.push_str(&cells.join(","));
            dropped.push('\n');
        }
        let cases = [
            (
                "renamed",
                text.replacen(",mission_time,", ",mission_tim,", 1),
                format!(
                    "unknown column 'mission_tim' (column {}, where 'mission_time' belongs)",
                    time + 1
                ),
            ),
            (
                "swapped",
                swap_cells(&text, time, steps),
                format!(
                    "column {} is 'steps_run', where 'mission_time' belongs: the columns are \
                     out of order",
                    time + 1
                ),
            ),
            (
                "dropped",
                dropped,
                format!(
                    "no 'mission_time' column (column {} should be it)",
                    time + 1
                ),
            ),
            (
                "extra",
                text.replace('\n', ",x\n"),
                format!(
                    "unknown column 'x' (column {}, after the last one)",
                    cols.len() + 1
                ),
            ),
        ];
        for (name, edited, want) in cases {
            let (_dir, path) = tampered(name, |_| edited.clone());
            let e = read(&path).unwrap_err();
            assert_eq!(
                e.to_string(),
                format!("{}:1: {want}", path.display()),
                "{name}"
            );
        }
    }

    #[test]
    fn a_row_whose_mission_time_disagrees_with_censored_is_refused_naming_its_line() {
        let time = columns().iter().position(|c| c == "mission_time").unwrap();
        let censored = columns().iter().position(|c| c == "censored").unwrap();
        let edit = |cell: usize, value: &'static str| {
            move |t: &str| {
                let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
                let mut cells: Vec<&str> = lines[2].split(',').collect();
                cells[cell] = value;
                lines[2] = cells.join(",");
                lines.join("\n") + "\n"
            }
        };
        let (_dir, path) = tampered("empty-time", edit(time, ""));
        assert_eq!(
            read(&path).unwrap_err().to_string(),
            format!(
                "{}:3: mission_time is empty, but the trial is not censored",
                path.display()
            )
        );
        let (_dir, path) = tampered("censored-time", edit(censored, "true"));
        let t = record(1).mission_time.unwrap();
        assert_eq!(
            read(&path).unwrap_err().to_string(),
            format!(
                "{}:3: mission_time is {t}, but the trial is censored (a censored trial has \
                 none)",
                path.display()
            )
        );
        // A censored trial with no mission time is a row like any other.
        let (_dir, path) = tampered("censored", |t: &str| {
            edit(time, "")(&edit(censored, "true")(t))
        });
        let rows = read(&path).unwrap();
        assert!(rows[1].censored && rows[1].mission_time.is_none());
    }

    #[test]
    fn a_file_cut_before_its_header_ended_holds_no_trials() {
        let (_dir, path) = tampered("no-header", |t: &str| t[..20].to_string());
        assert_eq!(read(&path).unwrap(), Vec::new());
    }

    #[test]
    fn censored_trials_have_no_mission_time_unless_asked() {
        let mut r = record(0);
        r.censored = true;
        r.mission_time = None;
        assert_eq!(r.metric(Metric::MissionTime, false), None);
        assert_eq!(
            r.metric(Metric::MissionTime, true),
            Some(r.steps_run as f64)
        );
        assert_eq!(r.point().id(), record(0).point().id());
        assert_eq!(r.point(), record(0).point());
    }
}
