//! Beyond the thesis (§5.2): faults injected into robots, the utility alarm that watches the peers' counters, and the downgrade of a peer whose route proves incorrect.
//!
//! §5.2: "If a robot has a slowed-down or broken-down motor or transmitter, then its
//! utility will get lower and lower until the team ignores it. So an alarm system can be
//! set up such that if a robot's average utility goes below a certain value an operator
//! is informed of a possible malfunction." And: "If robot 2 finds that the route was
//! incorrect, it could downgrade its route count of robot 1 appropriately. Thus if robot 1
//! has a damaged memory or sensory system it can be eventually detected due to other
//! robots low utilities for it." Every draw a fault makes comes from the mission's fault
//! stream ([`fault_rng`]), never from the mission's own generator, so a mission with no
//! fault is the mission it was before faults existed, step for step.

use std::fmt;
use std::str::FromStr;

use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::model::memory::Recorded;
use crate::model::record::{Event, Recorder};
use crate::model::robot::{Action, Pose};
use crate::model::testbed::{Cell, CueId};

use super::{Mission, MissionRng};

/// The steps between two checks of the alarm (docs/MODEL.md, "The utility alarm").
pub const ALARM_CHECK_EVERY: u64 = 100;

/// The default warm-up of the alarm, in steps: no check counts before it.
pub const DEFAULT_ALARM_WARMUP: u64 = 5_000;

/// The default window of the alarm, in checks.
pub const DEFAULT_ALARM_WINDOW: u32 = 10;

/// The fault stream of a mission seeded `seed`: the same ChaCha8 key as the mission's
/// own generator, on stream 1 where the mission draws from stream 0, so the two never
/// share a number and the fault stream needs no seed of its own.
pub fn fault_rng(seed: u64) -> MissionRng {
    let mut rng = MissionRng::seed_from_u64(seed);
    rng.set_stream(1);
    rng
}

/// What is broken in a robot (§5.2's "slowed-down or broken-down motor or transmitter"
/// and "damaged memory or sensory system").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaultKind {
    /// A slowed-down motor: each action fails (the robot stays as it was) with
    /// probability SEVERITY.
    SlowMotor,
    /// A broken-down motor: no action moves or turns the robot.
    BrokenMotor,
    /// A broken transmitter: it sends no RGC, rRGC, CM or SAS; it still hears.
    BrokenTransmitter,
    /// A damaged memory: each recalled SAP's action, and each action of a route it gives,
    /// is replaced by a babbled one with probability SEVERITY.
    DamagedMemory,
    /// A damaged sensor: each sensed cell is misread with probability SEVERITY.
    DamagedSensor,
}

impl FaultKind {
    pub const ALL: [FaultKind; 5] = [
        FaultKind::SlowMotor,
        FaultKind::BrokenMotor,
        FaultKind::BrokenTransmitter,
        FaultKind::DamagedMemory,
        FaultKind::DamagedSensor,
    ];

    /// The name the command line, specs and outputs use.
    pub fn name(self) -> &'static str {
        match self {
            FaultKind::SlowMotor => "slow-motor",
            FaultKind::BrokenMotor => "broken-motor",
            FaultKind::BrokenTransmitter => "broken-transmitter",
            FaultKind::DamagedMemory => "damaged-memory",
            FaultKind::DamagedSensor => "damaged-sensor",
        }
    }
}

impl FromStr for FaultKind {
    type Err = String;
    fn from_str(s: &str) -> Result<FaultKind, String> {
        let names = FaultKind::ALL.map(FaultKind::name);
        FaultKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| crate::model::not_one_of(s, "a fault kind", &names))
    }
}

/// One fault: robot `robot` has fault `kind` of `severity` (a probability, 1 for the
/// kinds that have no degree) from step `from` on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fault {
    pub robot: usize,
    pub kind: FaultKind,
    #[serde(default = "full")]
    pub severity: f64,
    #[serde(default)]
    pub from: u64,
}

fn full() -> f64 {
    1.0
}

/// `ROBOT:KIND[:SEVERITY][@STEP]`, as `--fault` takes it.
impl FromStr for Fault {
    type Err = String;
    fn from_str(s: &str) -> Result<Fault, String> {
        let bad = |why: String| format!("'{s}' is not a fault ROBOT:KIND[:SEVERITY][@STEP]: {why}");
        let (body, from) = match s.split_once('@') {
            Some((b, step)) => {
                let from = step
                    .parse()
                    .map_err(|_| bad(format!("'{step}' is not a step")))?;
                (b, from)
            }
            None => (s, 0),
        };
        let mut parts = body.split(':');
        let robot = parts.next().unwrap_or_default();
        let robot = robot
            .parse()
            .map_err(|_| bad(format!("'{robot}' is not a robot number")))?;
        let kind = parts.next().ok_or_else(|| bad("no kind".to_string()))?;
        let kind = kind.parse().map_err(bad)?;
        let severity = match parts.next() {
            Some(x) => x
                .parse()
                .map_err(|_| bad(format!("'{x}' is not a severity")))?,
            None => 1.0,
        };
        if parts.next().is_some() {
            return Err(bad("too many ':'".to_string()));
        }
        let fault = Fault {
            robot,
            kind,
            severity,
            from,
        };
        check_severity(fault.severity).map_err(bad)?;
        Ok(fault)
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}@{}",
            self.robot,
            self.kind.name(),
            self.severity,
            self.from
        )
    }
}

/// The faults of a mission as one value, a sweep's parameter: each fault as `--fault`
/// writes it, joined by spaces, `none` for no fault.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaultList(pub Vec<Fault>);

impl fmt::Display for FaultList {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("none");
        }
        let text: Vec<String> = self.0.iter().map(Fault::to_string).collect();
        f.write_str(&text.join(" "))
    }
}

impl FromStr for FaultList {
    type Err = String;
    fn from_str(s: &str) -> Result<FaultList, String> {
        if s.trim() == "none" {
            return Ok(FaultList::default());
        }
        s.split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map(FaultList)
    }
}

/// Written as its text, so that a `trials.csv` cell holds it.
impl Serialize for FaultList {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for FaultList {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<FaultList, D::Error> {
        String::deserialize(d)?
            .parse()
            .map_err(serde::de::Error::custom)
    }
}

/// A severity is a probability.
pub fn check_severity(x: f64) -> Result<f64, String> {
    if (0.0..=1.0).contains(&x) {
        Ok(x)
    } else {
        Err(format!("severity {x} is not between 0 and 1"))
    }
}

/// The alarm of §5.2: robot i is reported once its relative utility has stayed below
/// `theta` for `window` checks in a row, counting only checks after `warmup` steps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AlarmRule {
    pub theta: f64,
    pub window: u32,
    pub warmup: u64,
}

/// An alarm raised: on robot `robot` at step `step`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Alarm {
    pub robot: usize,
    pub step: u64,
}

/// What a mission is told beyond its configuration: faults, the alarm and the downgrade.
/// The default is the thesis's mission: no fault, no alarm, no downgrade.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Malfunction {
    pub faults: Vec<Fault>,
    pub alarm: Option<AlarmRule>,
    /// How much a robot lowers its count of a peer whose route proved incorrect.
    pub downgrade: u32,
}

/// Why a [`Malfunction`] does not fit a mission.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MalfunctionError {
    #[error("fault '{fault}': robot {robot} is not in a team of {robots} (robots are 0 to {last})", last = .robots - 1)]
    NoSuchRobot {
        fault: String,
        robot: usize,
        robots: usize,
    },
    #[error("fault '{fault}': {message}")]
    Severity { fault: String, message: String },
    #[error("alarm {0} is not a number of at least 0")]
    Theta(f64),
    #[error("alarm window must be at least 1 check")]
    Window,
}

impl MalfunctionError {
    /// The `run` flag at fault.
    pub fn flag(&self) -> &'static str {
        match self {
            MalfunctionError::NoSuchRobot { .. } | MalfunctionError::Severity { .. } => "fault",
            MalfunctionError::Theta(_) => "alarm",
            MalfunctionError::Window => "alarm-window",
        }
    }
}

impl Malfunction {
    /// Whether this is the thesis's mission (nothing to add).
    pub fn is_none(&self) -> bool {
        self.faults.is_empty() && self.alarm.is_none() && self.downgrade == 0
    }

    /// Whether it fits a team of `robots`.
    pub fn check(&self, robots: usize) -> Result<(), MalfunctionError> {
        for f in &self.faults {
            if f.robot >= robots {
                return Err(MalfunctionError::NoSuchRobot {
                    fault: f.to_string(),
                    robot: f.robot,
                    robots,
                });
            }
            if let Err(message) = check_severity(f.severity) {
                return Err(MalfunctionError::Severity {
                    fault: f.to_string(),
                    message,
                });
            }
        }
        if let Some(a) = self.alarm {
            if !(a.theta >= 0.0 && a.theta.is_finite()) {
                return Err(MalfunctionError::Theta(a.theta));
            }
            if a.window == 0 {
                return Err(MalfunctionError::Window);
            }
        }
        Ok(())
    }
}

/// The faults, alarm and downgrade of a running mission.
#[derive(Clone, Debug)]
pub(super) struct Trouble {
    pub(super) malfunction: Malfunction,
    rng: MissionRng,
    /// By robot: its faults, none for a healthy robot.
    faults: Vec<Vec<Fault>>,
    /// By robot: the peer whose route it is following, kept only under a downgrade.
    given_by: Vec<Option<usize>>,
    watch: AlarmWatch,
    pub(super) alarms: Vec<Alarm>,
    /// By robot: the relative utility last told to the recorder (NaN before the first),
    /// so a recorded mission tells a utility only when it has changed.
    told: Vec<f64>,
}

impl Trouble {
    pub(super) fn new(malfunction: Malfunction, robots: usize, seed: u64) -> Trouble {
        let mut faults = vec![Vec::new(); robots];
        for f in &malfunction.faults {
            faults[f.robot].push(*f);
        }
        Trouble {
            malfunction,
            rng: fault_rng(seed),
            faults,
            given_by: vec![None; robots],
            watch: AlarmWatch::new(robots),
            alarms: Vec::new(),
            told: vec![f64::NAN; robots],
        }
    }
}

/// How a mission with faults went: what `run --json` and `trials.csv` add.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FaultOutcome {
    pub faults: Vec<Fault>,
    pub alarm_log: Vec<Alarm>,
    /// Robots with at least one fault.
    pub faulty_robots: usize,
    /// Alarms raised.
    pub alarms: usize,
    /// Alarms on a robot that had no fault at the time (a healthy robot, or a faulty
    /// one before its fault's step).
    pub false_alarms: usize,
    /// The step of the first alarm on a robot at or after its fault's step.
    pub detection_step: Option<u64>,
    /// That step less the fault's.
    pub detection_delay: Option<u64>,
}

impl FaultOutcome {
    /// What `alarms` say of a mission with `faults`: which were false, and when the
    /// first faulty robot was detected.
    pub fn of(faults: &[Fault], alarms: &[Alarm]) -> FaultOutcome {
        let fault_of = |r: usize| faults.iter().filter(|f| f.robot == r).map(|f| f.from).min();
        let mut robots: Vec<usize> = faults.iter().map(|f| f.robot).collect();
        robots.sort_unstable();
        robots.dedup();
        let detected = alarms.iter().find_map(|a| {
            fault_of(a.robot)
                .filter(|&from| a.step >= from)
                .map(|from| (a.step, from))
        });
        FaultOutcome {
            faults: faults.to_vec(),
            alarm_log: alarms.to_vec(),
            faulty_robots: robots.len(),
            alarms: alarms.len(),
            false_alarms: alarms
                .iter()
                .filter(|a| fault_of(a.robot).is_none_or(|from| a.step < from))
                .count(),
            detection_step: detected.map(|d| d.0),
            detection_delay: detected.map(|(step, from)| step - from),
        }
    }
}

impl<R: Recorder> Mission<'_, R> {
    /// Gives the mission its faults, alarm and downgrade, before its first step.
    pub fn set_malfunction(&mut self, m: Malfunction) -> Result<(), MalfunctionError> {
        m.check(self.team.len())?;
        for f in &m.faults {
            self.tell(|_| Event::Fault {
                robot: f.robot,
                fault: f.kind,
                severity: f.severity,
                from: f.from,
            });
        }
        self.trouble =
            (!m.is_none()).then(|| Box::new(Trouble::new(m, self.team.len(), self.seed)));
        Ok(())
    }

    /// The faults, alarms and detection of the mission, if it has a malfunction set.
    pub fn fault_outcome(&self) -> Option<FaultOutcome> {
        let t = self.trouble.as_ref()?;
        Some(FaultOutcome::of(&t.malfunction.faults, &t.alarms))
    }

    /// Robot `r`'s faults, none for a healthy robot or mission.
    fn faults_of(&self, r: usize) -> &[Fault] {
        self.trouble.as_ref().map_or(&[], |t| &t.faults[r])
    }

    /// Whether robot `r` has a fault, in force now or from a later step.
    pub(super) fn has_fault(&self, r: usize) -> bool {
        !self.faults_of(r).is_empty()
    }

    /// Whether robot `r` has a fault in force now.
    pub fn is_faulty(&self, r: usize) -> bool {
        self.faults_of(r).iter().any(|f| self.time >= f.from)
    }

    /// The severity of robot `r`'s fault of `kind`, if it has one in force now.
    fn fault(&self, r: usize, kind: FaultKind) -> Option<f64> {
        self.faults_of(r)
            .iter()
            .find(|f| f.kind == kind && self.time >= f.from)
            .map(|f| f.severity)
    }

    /// A draw from the fault stream: true with probability `p`.
    fn chance(&mut self, p: f64) -> bool {
        let t = self
            .trouble
            .as_mut()
            .expect("a robot with a fault has its trouble");
        p >= 1.0 || t.rng.random::<f64>() < p
    }

    /// §5.2, a "slowed-down or broken-down motor": a broken motor never moves; a slow
    /// one fails each action with probability SEVERITY. A failed action leaves the
    /// robot at `before`. `after` is where the action would take it.
    pub(super) fn motor(&mut self, r: usize, before: Pose, after: Pose) -> Pose {
        if self.fault(r, FaultKind::BrokenMotor).is_some() {
            return before;
        }
        match self.fault(r, FaultKind::SlowMotor) {
            Some(p) if self.chance(p) => before,
            _ => after,
        }
    }

    /// §5.2, a "damaged ... sensory system": robot `r` reads `sense` wrong with
    /// probability SEVERITY: a free cell as an obstacle and an obstacle as free, a cue as
    /// a cue drawn from the testbed's (perhaps the same one).
    pub(super) fn sensed(&mut self, r: usize, sense: Cell) -> Cell {
        let Some(p) = self.fault(r, FaultKind::DamagedSensor) else {
            return sense;
        };
        if !self.chance(p) {
            return sense;
        }
        match sense.as_cue() {
            None if sense.is_free() => Cell::OBSTACLE,
            None => Cell::FREE,
            Some(_) => {
                let cues = self.testbed.cues().len() as u32;
                let t = self.trouble.as_mut().expect("checked above");
                Cell::cue(CueId(t.rng.random_range(0..cues) as u8))
            }
        }
    }

    /// §5.2, a "damaged memory": robot `r`'s recalled action `action` is replaced by a
    /// babbled one with probability SEVERITY.
    pub(super) fn recalled(&mut self, r: usize, action: Action) -> Action {
        match self.fault(r, FaultKind::DamagedMemory) {
            Some(p) if self.chance(p) => {
                let t = self.trouble.as_mut().expect("checked above");
                Action::babble(&mut t.rng)
            }
            _ => action,
        }
    }

    /// Whether robot `r` can send now: not with a broken transmitter (§5.2).
    pub(super) fn transmits(&self, r: usize) -> bool {
        self.fault(r, FaultKind::BrokenTransmitter).is_none()
    }

    /// §5.2, a "damaged memory" giving a route: each SAP's action of the route robot
    /// `from` sends is replaced by a babbled one with probability SEVERITY, its senses
    /// kept, so the receiver's replay meets a mismatch where the action differs.
    pub(super) fn garbled(&mut self, from: usize, route: &mut crate::model::memory::Chunk) {
        let Some(p) = self.fault(from, FaultKind::DamagedMemory) else {
            return;
        };
        let t = self
            .trouble
            .as_mut()
            .expect("a robot with a fault has its trouble");
        route.garble(|| (t.rng.random::<f64>() < p).then(|| Action::babble(&mut t.rng)));
    }

    /// §5.2: "If robot 2 finds that the route was incorrect, it could downgrade its
    /// route count of robot 1 appropriately": robot `r` lowers c[r][from] by the
    /// downgrade D, never below 0 (docs/MODEL.md, "Downgrade").
    pub(super) fn downgrade(&mut self, r: usize, from: usize) {
        let d = self.trouble.as_ref().map_or(0, |t| t.malfunction.downgrade);
        let c = self.counters.get(r, from);
        self.counters.set(r, from, c.saturating_sub(d));
    }

    /// Under a downgrade, notes that robot `r` now follows the route robot `from` gave
    /// it ([`Mission::cue_match`]), so that the route's end can judge it.
    pub(super) fn note_giver(&mut self, r: usize, from: usize) {
        if let Some(t) = self.trouble.as_mut() {
            if t.malfunction.downgrade > 0 {
                t.given_by[r] = Some(from);
            }
        }
    }

    /// Whether robot `r` follows a route a peer gave it, under a downgrade.
    #[inline(always)]
    pub(super) fn follows_given(&self, r: usize) -> bool {
        self.trouble
            .as_ref()
            .is_some_and(|t| t.given_by[r].is_some())
    }

    /// §5.2 under a downgrade: the route robot `r` received and was following has ended,
    /// at its tail (the route was correct) or at a mismatch, where it "finds that the
    /// route was incorrect" and downgrades the peer that gave it.
    #[inline(never)]
    pub(super) fn received_route_ended(&mut self, r: usize, recorded: Recorded) {
        let from = self
            .trouble
            .as_mut()
            .and_then(|t| t.given_by[r].take())
            .expect("checked by the caller");
        if !matches!(recorded, Recorded::AtCue { replayed: true, .. }) {
            self.downgrade(r, from);
        }
    }

    /// §5.2's alarm, checked every [`ALARM_CHECK_EVERY`] steps after the warm-up
    /// ([`AlarmWatch::check`]). A recorded mission is told the team's relative
    /// utilities at every such step, warm-up or not and alarm or not, and each alarm
    /// as it is raised, for the watch page's chart.
    pub(super) fn check_alarm(&mut self) {
        let time = self.time;
        if !time.is_multiple_of(ALARM_CHECK_EVERY) {
            return;
        }
        let Some(t) = self.trouble.as_ref() else {
            return;
        };
        let rule = t
            .malfunction
            .alarm
            .filter(|rule| rule.checks_at(time, ALARM_CHECK_EVERY));
        if rule.is_none() && !R::ON {
            return;
        }
        let Some(relative) = self.counters.relative_utilities() else {
            return;
        };
        let t = self.trouble.as_mut().expect("checked above");
        if R::ON {
            for (robot, &u) in relative.iter().enumerate() {
                if t.told[robot].to_bits() != u.to_bits() {
                    t.told[robot] = u;
                    self.recorder
                        .event(time, Event::Utility { robot, relative: u });
                }
            }
        }
        let Some(rule) = rule else {
            return;
        };
        let before = t.alarms.len();
        t.watch
            .check(rule.theta, rule.window, time, &relative, &mut t.alarms);
        if R::ON {
            let raised: Vec<usize> = t.alarms[before..].iter().map(|a| a.robot).collect();
            for robot in raised {
                self.tell(|_| Event::Alarm { robot });
            }
        }
    }
}

impl AlarmRule {
    /// Whether the alarm checks at step `time` when it checks every `every` steps:
    /// at each multiple of `every` from the warm-up on.
    pub fn checks_at(&self, time: u64, every: u64) -> bool {
        time.is_multiple_of(every) && time >= self.warmup
    }
}

/// §5.2's alarm as it watches a team, check by check: by robot, the checks in a row
/// its relative utility has been below θ, and whether an alarm on it stands. The
/// mission's alarm and the receiver-operating curve replayed from a sweep's series
/// (`crate::analysis::roc`) are this one rule.
#[derive(Clone, Debug, PartialEq)]
pub struct AlarmWatch {
    below: Vec<u32>,
    raised: Vec<bool>,
}

impl AlarmWatch {
    pub fn new(robots: usize) -> AlarmWatch {
        AlarmWatch {
            below: vec![0; robots],
            raised: vec![false; robots],
        }
    }

    /// One check at step `time` of the team's relative utilities (its utility over the
    /// team's mean, [`crate::model::policy::PeerCounters::relative_utilities`]): a robot
    /// below `theta` at `window` checks in a row is reported in `alarms`, once until it
    /// comes back to `theta` or above.
    pub fn check(
        &mut self,
        theta: f64,
        window: u32,
        time: u64,
        relative: &[f64],
        alarms: &mut Vec<Alarm>,
    ) {
        for (i, &u) in relative.iter().enumerate() {
            if u >= theta {
                self.below[i] = 0;
                self.raised[i] = false;
                continue;
            }
            self.below[i] += 1;
            if self.below[i] >= window && !self.raised[i] {
                self.raised[i] = true;
                alarms.push(Alarm {
                    robot: i,
                    step: time,
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{config, corridor, red, route_b_to_a, scripted, FACING_B};
    use super::super::MissionConfig;
    use super::*;
    use crate::model::policy::{Policy, K};
    use crate::model::testbed::Testbed;

    fn fault(robot: usize, kind: FaultKind, severity: f64, from: u64) -> Fault {
        Fault {
            robot,
            kind,
            severity,
            from,
        }
    }

    fn with_faults(faults: Vec<Fault>) -> Malfunction {
        Malfunction {
            faults,
            ..Malfunction::default()
        }
    }

    fn sixteen_goals() -> MissionConfig {
        MissionConfig {
            goals: 16,
            ..MissionConfig::default()
        }
    }

    /// A mission's result without its fault outcome, to compare with one that has none.
    fn plain(mut r: crate::model::mission::MissionResult) -> crate::model::mission::MissionResult {
        r.faults = None;
        r
    }

    #[test]
    fn faults_parse_from_the_flag() {
        let f: Fault = "3:slow-motor:0.25@10000".parse().unwrap();
        assert_eq!(f, fault(3, FaultKind::SlowMotor, 0.25, 10000));
        assert_eq!(f.to_string(), "3:slow-motor:0.25@10000");
        let g: Fault = "0:broken-motor".parse().unwrap();
        assert_eq!(g, fault(0, FaultKind::BrokenMotor, 1.0, 0));
        for (bad, says) in [
            ("x:slow-motor", "'x' is not a robot number"),
            (
                "1:slow",
                "'slow' is not a fault kind: expected 'slow-motor'",
            ),
            ("1:slow-motor:1.5", "severity 1.5 is not between 0 and 1"),
            ("1:slow-motor:-0.1", "not between 0 and 1"),
            ("1:slow-motor:0.5@soon", "'soon' is not a step"),
            ("1", "no kind"),
            ("1:slow-motor:0.5:2", "too many ':'"),
        ] {
            let e = bad.parse::<Fault>().unwrap_err();
            assert!(e.contains(says) && e.contains(bad), "{bad}: {e}");
        }
    }

    #[test]
    fn a_fault_on_a_robot_outside_the_team_is_refused() {
        let t = Testbed::kirke1998();
        let mut m = Mission::new(&t, sixteen_goals(), 1).unwrap();
        let e = m
            .set_malfunction(with_faults(vec![fault(99, FaultKind::SlowMotor, 0.5, 0)]))
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "fault '99:slow-motor:0.5@0': robot 99 is not in a team of 15 (robots are 0 to 14)"
        );
        let alarm = Malfunction {
            alarm: Some(AlarmRule {
                theta: 0.5,
                window: 0,
                warmup: 0,
            }),
            ..Malfunction::default()
        };
        assert_eq!(m.set_malfunction(alarm), Err(MalfunctionError::Window));
    }

    /// Faults draw from their own stream: a fault that starts after the mission has
    /// ended, or a slow motor that never fails, leaves the mission exactly as it was.
    #[test]
    fn a_fault_that_never_acts_changes_nothing() {
        let t = Testbed::kirke1998();
        let c = sixteen_goals();
        let before = Mission::new(&t, c, 7).unwrap().run();
        for f in [
            fault(2, FaultKind::BrokenMotor, 1.0, 10_000_000),
            fault(2, FaultKind::SlowMotor, 0.0, 0),
            fault(2, FaultKind::DamagedMemory, 0.0, 0),
            fault(2, FaultKind::DamagedSensor, 0.0, 0),
        ] {
            let mut m = Mission::new(&t, c, 7).unwrap();
            m.set_malfunction(with_faults(vec![f])).unwrap();
            let after = m.run();
            assert_eq!(after.faults.as_ref().unwrap().faulty_robots, 1);
            assert_eq!(plain(after), before, "{f}");
        }
    }

    /// A mission with faults is as reproducible as one without, and a fault that acts
    /// changes it.
    #[test]
    fn faults_are_deterministic() {
        let t = Testbed::kirke1998();
        let c = MissionConfig {
            max_steps: 20_000,
            ..sixteen_goals()
        };
        let run = || {
            let mut m = Mission::new(&t, c, 3).unwrap();
            m.set_malfunction(with_faults(vec![fault(1, FaultKind::SlowMotor, 0.5, 100)]))
                .unwrap();
            m.run()
        };
        let a = run();
        assert_eq!(a, run());
        assert_ne!(plain(a), Mission::new(&t, c, 3).unwrap().run());
    }

    /// §5.2, a "broken-down motor": from its step on the robot never moves or turns,
    /// though it goes on acting.
    #[test]
    fn a_broken_motor_never_moves_after_its_step() {
        let t = Testbed::kirke1998();
        let c = MissionConfig {
            max_steps: 3_000,
            ..sixteen_goals()
        };
        let mut m = Mission::new(&t, c, 5).unwrap();
        m.set_malfunction(with_faults(vec![fault(
            4,
            FaultKind::BrokenMotor,
            1.0,
            500,
        )]))
        .unwrap();
        while m.time() < 500 {
            m.step();
        }
        let pose = m.team()[4].pose();
        let steps = m.team()[4].tally().steps;
        let others: Vec<Pose> = m.team().iter().map(|x| x.pose()).collect();
        while !m.is_over() {
            m.step();
            assert_eq!(m.team()[4].pose(), pose);
        }
        assert!(m.team()[4].tally().steps > steps, "it still acts");
        let moved = m
            .team()
            .iter()
            .zip(&others)
            .filter(|(x, p)| x.pose() != **p);
        assert!(moved.count() >= 10, "the healthy robots walk on");
    }

    /// §5.2, a "broken-down ... transmitter": from its step the robot sends nothing,
    /// though it still asks for nothing and others still ask.
    #[test]
    fn a_broken_transmitter_sends_nothing_after_its_step() {
        let t = Testbed::kirke1998();
        let c = MissionConfig {
            max_steps: 30_000,
            ..sixteen_goals()
        };
        let mut m = Mission::new(&t, c, 5).unwrap();
        m.set_malfunction(with_faults(vec![fault(
            6,
            FaultKind::BrokenTransmitter,
            1.0,
            2_000,
        )]))
        .unwrap();
        while m.time() < 2_000 {
            m.step();
        }
        let sent = m.bus().sent_by(6);
        let team = m.bus().total();
        while !m.is_over() {
            m.step();
        }
        assert_eq!(m.bus().sent_by(6), sent);
        assert!(m.bus().total().rgc > team.rgc, "the others go on asking");
    }

    /// A damaged sensor of severity 1 misreads every cell: free as an obstacle.
    #[test]
    fn a_damaged_sensor_misreads() {
        let t = corridor();
        let mut m = Mission::new(&t, config(1, 1, Policy::NoSharing), 1).unwrap();
        m.set_malfunction(with_faults(vec![fault(
            0,
            FaultKind::DamagedSensor,
            1.0,
            0,
        )]))
        .unwrap();
        assert_eq!(m.sensed(0, Cell::FREE), Cell::OBSTACLE);
        assert_eq!(m.sensed(0, Cell::OBSTACLE), Cell::FREE);
        assert!(m.sensed(0, Cell::cue(red(&t, 'A'))).as_cue().is_some());
    }

    /// §5.2's downgrade: robot 1, its memory damaged, gives robot 0 the route B→A with
    /// every action babbled; robot 0 replays it, meets a mismatch and lowers its count of
    /// robot 1 by D, never below 0. Without a downgrade the count stands.
    #[test]
    fn an_incorrect_route_downgrades_its_giver() {
        let t = corridor();
        for (downgrade, credits, left) in [(0, 3, 4), (1, 3, 3), (5, 3, 0)] {
            let mut m = scripted(&t, Policy::Local { k: K::Infinite }, FACING_B);
            m.counters.set(0, 1, credits);
            let mut trouble = with_faults(vec![fault(1, FaultKind::DamagedMemory, 1.0, 0)]);
            trouble.downgrade = downgrade;
            m.set_malfunction(trouble).unwrap();
            let garbled = |m: &Mission<'_>| m.team()[0].memory().routes().count();
            m.arrive(0, red(&t, 'B'));
            assert_eq!(garbled(&m), 1, "the route is received");
            assert_eq!(m.counters().get(0, 1), credits + 1, "and credited");
            let route = route_b_to_a(&t);
            let received = m.team()[0].memory().routes().next().unwrap().1.clone();
            assert_eq!(received.len(), route.len());
            for _ in 0..route.len() {
                if m.team()[0].memory().replaying().is_none() {
                    break;
                }
                m.act::<false, true, false>(0);
            }
            assert_eq!(
                m.team()[0].memory().mismatches(),
                1,
                "the route proves wrong"
            );
            assert_eq!(m.counters().get(0, 1), left, "downgrade {downgrade}");
        }
    }

    /// Downgrading a count of 0 leaves it at 0.
    #[test]
    fn a_downgrade_never_goes_below_zero() {
        let t = corridor();
        let mut m = scripted(&t, Policy::Local { k: K::Finite(1.0) }, FACING_B);
        m.set_malfunction(Malfunction {
            downgrade: 3,
            ..Malfunction::default()
        })
        .unwrap();
        m.counters.set(0, 1, 2);
        m.downgrade(0, 1);
        assert_eq!(m.counters().get(0, 1), 0);
        m.downgrade(0, 1);
        assert_eq!(m.counters().get(0, 1), 0);
    }

    /// §5.2's alarm: robot 2, whose peers' counters of it are low, is reported after
    /// `window` checks past the warm-up, once; the others are not.
    #[test]
    fn the_alarm_fires_on_a_robot_its_peers_rate_low() {
        let t = Testbed::kirke1998();
        let c = MissionConfig {
            robots: 4,
            ..sixteen_goals()
        };
        let mut m = Mission::new(&t, c, 1).unwrap();
        m.set_malfunction(Malfunction {
            alarm: Some(AlarmRule {
                theta: 0.5,
                window: 3,
                warmup: 200,
            }),
            ..Malfunction::default()
        })
        .unwrap();
        for j in 0..4 {
            for i in (0..4).filter(|&i| i != j) {
                m.counters.set(j, i, if i == 2 { 1 } else { 10 });
            }
        }
        // Relative utility of robot 2: 1 / ((10·3 + 1) / 4) ≈ 0.13.
        for time in [100, 200, 300, 400, 450, 500, 600] {
            m.time = time;
            m.check_alarm();
        }
        let alarms = &m.trouble.as_ref().unwrap().alarms;
        assert_eq!(
            alarms,
            &[Alarm {
                robot: 2,
                step: 400
            }],
            "checks at 200, 300, 400"
        );
        let out = m.fault_outcome().unwrap();
        assert_eq!(
            (out.alarms, out.false_alarms),
            (1, 1),
            "robot 2 has no fault"
        );
        assert_eq!((out.detection_step, out.detection_delay), (None, None));
    }

    /// A recorded mission with a malfunction tells it as it was: its faults at set-up,
    /// a stall for every action a faulty motor undid (so the recorded poses replay to
    /// where the robots ended), the utilities as they changed, and an alarm event for
    /// every alarm the mission logged; and the recording changes nothing.
    #[test]
    fn a_recorded_malfunction_tells_its_faults_stalls_utilities_and_alarms() {
        use crate::model::record::{Event, Recording};
        let t = Testbed::kirke1998();
        let c = MissionConfig {
            robots: 6,
            ..sixteen_goals()
        };
        let m = Malfunction {
            faults: vec![
                fault(1, FaultKind::SlowMotor, 0.4, 500),
                fault(3, FaultKind::BrokenTransmitter, 1.0, 0),
            ],
            alarm: Some(AlarmRule {
                theta: 0.5,
                window: 3,
                warmup: 1_000,
            }),
            downgrade: 0,
        };
        let mut plain_run = Mission::new(&t, c, 5).unwrap();
        plain_run.set_malfunction(m.clone()).unwrap();
        let unrecorded = plain_run.run();
        let mut rec = Mission::recorded(&t, c, 5, Recording::new(true)).unwrap();
        rec.set_malfunction(m).unwrap();
        let start: Vec<_> = rec.team().iter().map(|x| x.pose).collect();
        while !rec.is_over() {
            rec.step();
        }
        let ends: Vec<_> = rec.team().iter().map(|x| x.pose).collect();
        let (result, recording) = rec.run_recorded();
        assert_eq!(result, unrecorded, "recording changes nothing");
        let events = recording.events();
        let told = |f: &dyn Fn(&Event) -> bool| events.iter().filter(|(_, e)| f(e)).count();
        assert_eq!(told(&|e| matches!(e, Event::Fault { .. })), 2);
        assert!(events.iter().any(|(s, e)| *s == 0
            && *e
                == Event::Fault {
                    robot: 1,
                    fault: FaultKind::SlowMotor,
                    severity: 0.4,
                    from: 500
                }));
        let stalls: Vec<u64> = events
            .iter()
            .filter(|(_, e)| matches!(e, Event::Stall { .. }))
            .map(|(s, e)| {
                assert_eq!(e.robot(), 1, "only the slow motor stalls");
                *s
            })
            .collect();
        assert!(
            !stalls.is_empty() && stalls[0] >= 500,
            "stalls from step 500"
        );
        let alarms: Vec<Alarm> = events
            .iter()
            .filter_map(|&(step, e)| match e {
                Event::Alarm { robot } => Some(Alarm { robot, step }),
                _ => None,
            })
            .collect();
        let logged = result.faults.as_ref().unwrap().alarm_log.clone();
        assert!(!logged.is_empty(), "the broken transmitter is alarmed");
        assert_eq!(alarms, logged);
        // Utilities fall on the checks, and each differs from the robot's last one.
        let mut last = [f64::NAN; 6];
        for &(step, e) in events {
            if let Event::Utility { robot, relative } = e {
                assert!(step % ALARM_CHECK_EVERY == 0);
                assert_ne!(relative.to_bits(), last[robot].to_bits());
                last[robot] = relative;
            }
        }
        assert_eq!(last[3], 0.0, "no peer credits a robot that cannot answer");
        // The actions and the stalls replay to where the robots ended.
        let replayed = recording.replay_poses(&t, &start, result.steps_run);
        assert_eq!(replayed, Some(ends));
    }

    /// A fault's detection: the first alarm on a faulty robot at or after its fault's
    /// step, its delay from that step; an alarm before it is a false one.
    #[test]
    fn detection_is_the_first_alarm_after_the_fault() {
        let m = with_faults(vec![fault(2, FaultKind::SlowMotor, 0.5, 1_000)]);
        let alarms = [
            Alarm {
                robot: 2,
                step: 500,
            },
            Alarm {
                robot: 0,
                step: 900,
            },
            Alarm {
                robot: 2,
                step: 1_700,
            },
        ];
        let out = FaultOutcome::of(&m.faults, &alarms);
        assert_eq!((out.alarms, out.false_alarms), (3, 2));
        assert_eq!(out.detection_step, Some(1_700));
        assert_eq!(out.detection_delay, Some(700));
    }
}
