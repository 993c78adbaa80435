//! What a mission is (§4.1, §4.2.3): its team, goals, co-operation and limits, and the one check that it fits its testbed.

use crate::model::exploration::Exploration;
use crate::model::memory::Mismatch;
use crate::model::policy::{check_counter_prior, Credit, Policy, K};
use crate::model::robot::Blocked;
use crate::model::testbed::{Colour, Cue, CueId, Start, Testbed};

use super::options::{ExchangeOptions, Rtc};

/// The default chunk limit M. The reason for the value is in docs/MODEL.md, "The chunk limit M".
pub const DEFAULT_CHUNK_LIMIT: usize = 150;
/// The default step limit, after which a mission is reported as censored.
pub const DEFAULT_MAX_STEPS: u64 = 2_000_000;

/// What a mission is: the team, its goals, how it shares, and its limits. The defaults
/// are the thesis's Experiment 2 (§4.2.1): 15 robots, 56 goals, k = ∞.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MissionConfig {
    pub robots: usize,
    pub goals: usize,
    pub policy: Policy,
    /// Who credits a robot that answers an RGC (for the policies that use peer counters).
    pub credit: Credit,
    pub goal_order: GoalOrder,
    /// How the open rules of the exchange are read (docs/MODEL.md, "Options of the exchange").
    pub exchange: ExchangeOptions,
    pub chunk_limit: usize,
    pub max_steps: u64,
    /// What a replaying robot does after a mismatch (§3.3.2).
    pub mismatch: Mismatch,
    /// What a babbling robot does facing an obstacle or a cue (§3.3.2).
    pub blocked: Blocked,
    /// Which start cells a team smaller than the start line takes (§4.1, §4.2.4).
    pub start_cells: StartCells,
    /// The order the mission goals are listed in (§4.2.3).
    pub goal_list: GoalSequence,
    /// The value every peer counter c[j][i] starts at (§3.3.5: 0); beyond the thesis.
    pub counter_prior: f64,
    /// How a robot with nothing to recall moves: babbling (§3.3.2) or directed (§5.2).
    pub exploration: Exploration,
    /// How far, in cells, a directed robot sees (unused by random search).
    pub sense_radius: u32,
    /// Task co-operation (§5.2's RTC): off, as in the thesis, or by which rule a peer
    /// takes on a goal.
    pub rtc: Rtc,
}

impl Default for MissionConfig {
    fn default() -> MissionConfig {
        MissionConfig {
            robots: 15,
            goals: 56,
            policy: Policy::Local { k: K::Infinite },
            credit: Credit::Own,
            goal_order: GoalOrder::Same,
            exchange: ExchangeOptions::default(),
            chunk_limit: DEFAULT_CHUNK_LIMIT,
            max_steps: DEFAULT_MAX_STEPS,
            mismatch: Mismatch::Babble,
            blocked: Blocked::Retry,
            start_cells: StartCells::First,
            goal_list: GoalSequence::Letters,
            counter_prior: 0.0,
            exploration: Exploration::Random,
            sense_radius: 0,
            rtc: Rtc::Off,
        }
    }
}

model_option! {
    /// The order of each robot's goal list (§4.2.3 gives the goals, not their order).
    GoalOrder, "a goal order", not_a_goal_order {
        /// Every robot lists the goals in the same order (docs/MODEL.md, "The goal list").
        Same,
        /// Each robot lists them in its own random order, drawn at the start of the mission.
        Shuffled,
    }
}

model_option! {
    /// Which start cells a team smaller than the testbed's start line takes (the
    /// `--start-cells` option; docs/MODEL.md, "Start cells and initial heading").
    StartCells, "a start-cells rule", not_start_cells {
        /// The first P start cells in reading order.
        First,
        /// P cells spread evenly along the start line.
        Spread,
    }
}

impl StartCells {
    /// §4.1 and §4.2.4: the cells a team of `robots` starts on, from the testbed's
    /// `line` of start cells in reading order. §4.2.4 runs teams of 3 to 15 and §4.1
    /// puts the team "in a line across the top", leaving open where a smaller team
    /// stands on that line: `first` takes its first `robots` cells; `spread` cuts the
    /// line into `robots` equal parts and takes the cell at the middle of each
    /// (cell ⌊(2i+1)·N/2P⌋ for robot i of P on N cells), so a full team is the whole
    /// line either way.
    pub fn cells(self, line: &[Start], robots: usize) -> Vec<Start> {
        self.indices(line.len(), robots)
            .into_iter()
            .map(|i| line[i])
            .collect()
    }

    /// The places on a line of `n` start cells (reading order) of a team of `robots`,
    /// as [`StartCells::cells`] takes them.
    pub fn indices(self, n: usize, robots: usize) -> Vec<usize> {
        match self {
            StartCells::First => (0..robots).collect(),
            StartCells::Spread => (0..robots)
                .map(|i| (2 * i + 1) * n / (2 * robots))
                .collect(),
        }
    }
}

model_option! {
    /// The order the mission goals are listed in (the `--goal-list` option; §4.2.3 names
    /// the goals, not their order: docs/MODEL.md "The goal list").
    GoalSequence, "a goal list", not_a_goal_sequence {
        /// Letter by letter: [A,red], [A,green], [A,yellow], [A,blue], [B,red], ...
        Letters,
        /// Colour by colour: [A,red], [B,red], ..., then green, yellow and blue.
        Colours,
    }
}

impl GoalSequence {
    /// §4.2.3: "Each robot's n goals where the first n letters of the alphabet in red,
    /// green, yellow and blue." `goals` are [`mission_goals`], letter by letter;
    /// `colours` lists the same goals colour by colour (red, green, yellow, blue, as
    /// the sentence names them), letters in order within each colour. The goals are
    /// the same either way: only the order the robot gives them attention changes.
    pub fn arrange(self, goals: &mut [CueId], testbed: &Testbed) {
        if self == GoalSequence::Colours {
            let colour_rank = |c: Colour| Colour::GOAL_ORDER.iter().position(|&o| o == c);
            goals.sort_by_key(|&g| {
                let cue = testbed.cue(g);
                (colour_rank(cue.colour), cue.letter)
            });
        }
    }
}

/// A mission that cannot be set up on the given testbed. Each message names the value
/// at fault and why; [`ConfigError::parameter`] and [`ConfigError::spec_key`] name where it
/// was given, so the command line and a spec report the same rule in their own terms.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConfigError {
    #[error("robots must be at least 1")]
    NoRobots,
    #[error("{robots} robots but testbed '{testbed}' has only {starts} start cells")]
    TooManyRobots {
        robots: usize,
        starts: usize,
        testbed: String,
    },
    #[error("goals must be at least 1")]
    NoGoals,
    #[error(
        "{goals} goals need cue {cue} (goal {} of {goals}: the first goals are A in red, \
         green, yellow, blue, then B, ...), but testbed '{testbed}' has no such cue",
        index + 1
    )]
    MissingGoal {
        goals: usize,
        index: usize,
        cue: Cue,
        testbed: String,
    },
    /// §3.3.2: a goal is achieved by facing its cue from a free neighbouring cell; a
    /// robot whose start cell no free path joins to one would search until the step
    /// limit.
    #[error(
        "goal {cue} (goal {} of {goals}) can never be faced by robot {robot}, which starts \
         at ({x}, {y}) on testbed '{testbed}': no free path leads from there to a cell \
         beside the cue",
        index + 1
    )]
    UnreachableGoal {
        goals: usize,
        index: usize,
        cue: Cue,
        robot: usize,
        x: usize,
        y: usize,
        testbed: String,
    },
    #[error("chunk limit must be at least 2 (a head and one move), not {0}")]
    ChunkLimit(usize),
    #[error("max steps must be at least 1")]
    NoSteps,
    #[error("counter prior {0}")]
    CounterPrior(String),
}

impl ConfigError {
    /// The parameter at fault, as a command-line flag names it.
    pub fn parameter(&self) -> &'static str {
        match self {
            ConfigError::NoRobots | ConfigError::TooManyRobots { .. } => "robots",
            ConfigError::NoGoals | ConfigError::MissingGoal { .. } => "goals",
            ConfigError::UnreachableGoal { .. } => "testbed",
            ConfigError::ChunkLimit(_) => "chunk-limit",
            ConfigError::NoSteps => "max-steps",
            ConfigError::CounterPrior(_) => "counter-prior",
        }
    }

    /// The parameter at fault, as a spec's `base`, `axes` and `baseline` keys name it.
    pub fn spec_key(&self) -> &'static str {
        match self {
            ConfigError::ChunkLimit(_) => "chunk_limit",
            ConfigError::NoSteps => "max_steps",
            ConfigError::CounterPrior(_) => "counter_prior",
            _ => self.parameter(),
        }
    }
}

impl MissionConfig {
    /// Whether this mission can be set up on `testbed`: at least one robot and no more
    /// than the testbed has start cells, a chunk limit of at least 2, a step limit of at
    /// least 1, a counter prior that is a number of at least 0, and goals the testbed
    /// has cues for ([`mission_goals`]), each of which every robot can reach from its
    /// start cell. The one place
    /// these rules live: [`Mission::new`] and spec validation both ask it, so a spec
    /// that validates is a mission that starts.
    pub fn check(&self, testbed: &Testbed) -> Result<(), ConfigError> {
        self.checked_goals(testbed).map(drop)
    }

    /// [`MissionConfig::check`], giving the mission goals, in the order of the goal
    /// list, when it passes.
    pub(super) fn checked_goals(&self, testbed: &Testbed) -> Result<Vec<CueId>, ConfigError> {
        if self.robots == 0 {
            return Err(ConfigError::NoRobots);
        }
        if self.robots > testbed.starts().len() {
            return Err(ConfigError::TooManyRobots {
                robots: self.robots,
                starts: testbed.starts().len(),
                testbed: testbed.name().to_string(),
            });
        }
        if self.chunk_limit < 2 {
            return Err(ConfigError::ChunkLimit(self.chunk_limit));
        }
        if self.max_steps == 0 {
            return Err(ConfigError::NoSteps);
        }
        if let Err(message) = check_counter_prior(self.counter_prior) {
            return Err(ConfigError::CounterPrior(message));
        }
        let mut goals = mission_goals(testbed, self.goals)?;
        self.goal_list.arrange(&mut goals, testbed);
        let line = testbed.starts();
        for (robot, start) in self
            .start_cells
            .indices(line.len(), self.robots)
            .into_iter()
            .enumerate()
        {
            if let Some(index) = goals.iter().position(|&g| !testbed.can_face(start, g)) {
                return Err(ConfigError::UnreachableGoal {
                    goals: self.goals,
                    index,
                    cue: testbed.cue(goals[index]),
                    robot,
                    x: line[start].x,
                    y: line[start].y,
                    testbed: testbed.name().to_string(),
                });
            }
        }
        Ok(goals)
    }
}

/// §4.2.3: "Each robot's n goals were the first n letters of the alphabet in red, green,
/// yellow and blue", i.e. the first n/4 letters in each colour, the same for every
/// robot. They are listed letter by letter, colours in that order: [A,red], [A,green],
/// [A,yellow], [A,blue], [B,red], ... so any n takes the first n of this sequence.
pub fn mission_goals(testbed: &Testbed, n: usize) -> Result<Vec<CueId>, ConfigError> {
    if n == 0 {
        return Err(ConfigError::NoGoals);
    }
    let mut goals = Vec::with_capacity(n);
    for index in 0..n {
        let letter = (b'A' + (index / 4).min(25) as u8) as char;
        let colour = Colour::GOAL_ORDER[index % 4];
        let cue = Cue { letter, colour };
        match testbed.cue_id(cue) {
            Some(id) if index / 4 < 26 => goals.push(id),
            _ => {
                return Err(ConfigError::MissingGoal {
                    goals: n,
                    index,
                    cue,
                    testbed: testbed.name().to_string(),
                })
            }
        }
    }
    Ok(goals)
}

#[cfg(test)]
mod tests {
    use super::super::Mission;
    use super::*;

    #[test]
    fn mission_goals_follow_the_thesis_order() {
        let t = Testbed::kirke1998();
        let goals = mission_goals(&t, 8).unwrap();
        let names: Vec<String> = goals.iter().map(|&g| t.cue(g).to_string()).collect();
        assert_eq!(
            names,
            [
                "[A,red]",
                "[A,green]",
                "[A,yellow]",
                "[A,blue]",
                "[B,red]",
                "[B,green]",
                "[B,yellow]",
                "[B,blue]"
            ]
        );
        assert_eq!(mission_goals(&t, 60).unwrap().len(), 60);
        let e = mission_goals(&t, 64).unwrap_err();
        assert!(e.to_string().contains("need cue [P,red]"), "{e}");
        assert_eq!(mission_goals(&t, 0).unwrap_err(), ConfigError::NoGoals);
    }

    #[test]
    fn goal_order_names() {
        assert_eq!(
            (GoalOrder::Same.name(), GoalOrder::Shuffled.name()),
            ("same", "shuffled")
        );
        assert_eq!("shuffled".parse::<GoalOrder>(), Ok(GoalOrder::Shuffled));
        assert_eq!(
            "random".parse::<GoalOrder>().unwrap_err(),
            "'random' is not a goal order: expected 'same' or 'shuffled'"
        );
    }

    #[test]
    fn bad_configurations_are_errors() {
        let t = Testbed::kirke1998();
        let e = |c: MissionConfig| Mission::new(&t, c, 1).unwrap_err().to_string();
        let base = MissionConfig::default();
        assert!(e(MissionConfig { robots: 0, ..base }).contains("at least 1"));
        assert!(e(MissionConfig { robots: 16, ..base }).contains("only 15 start cells"));
        assert!(e(MissionConfig {
            chunk_limit: 0,
            ..base
        })
        .contains("at least 2"));
        assert!(e(MissionConfig {
            chunk_limit: 1,
            ..base
        })
        .contains("at least 2"));
        assert!(e(MissionConfig { goals: 0, ..base }).contains("goals must be"));
        assert!(e(MissionConfig {
            max_steps: 0,
            ..base
        })
        .contains("max steps"));
    }

    /// `check` is the rule `Mission::new` applies: the same verdict, and a key that
    /// names the spec field at fault.
    #[test]
    fn check_is_what_new_applies() {
        let t = Testbed::kirke1998();
        let base = MissionConfig::default();
        let cases = [
            (MissionConfig { robots: 0, ..base }, "robots"),
            (MissionConfig { robots: 16, ..base }, "robots"),
            (MissionConfig { goals: 0, ..base }, "goals"),
            (MissionConfig { goals: 61, ..base }, "goals"),
            (
                MissionConfig {
                    chunk_limit: 1,
                    ..base
                },
                "chunk_limit",
            ),
            (
                MissionConfig {
                    max_steps: 0,
                    ..base
                },
                "max_steps",
            ),
        ];
        for (c, key) in cases {
            let e = c.check(&t).unwrap_err();
            assert_eq!(Mission::new(&t, c, 1).unwrap_err(), e);
            assert_eq!(e.spec_key(), key, "{e}");
        }
        assert_eq!(base.check(&t), Ok(()));
        assert!(MissionConfig { goals: 60, ..base }.check(&t).is_ok());
    }

    /// A goal a robot can never face is refused before the mission runs to its step
    /// limit: here robot 1 is walled off from [A,red].
    #[test]
    fn a_goal_no_path_reaches_is_an_error() {
        // The bad-spec fixture's testbed: three walled rooms.
        let text = include_str!("../../../tests/fixtures/bad-specs/walled.testbed");
        let t = Testbed::parse("walled.txt", text).unwrap();
        let one = MissionConfig {
            robots: 1,
            goals: 1,
            ..MissionConfig::default()
        };
        assert_eq!(one.check(&t), Ok(()), "robot 0 reaches [A,red]");
        let e = MissionConfig { robots: 2, ..one }.check(&t).unwrap_err();
        assert_eq!(
            e.to_string(),
            "goal [A,red] (goal 1 of 1) can never be faced by robot 1, which starts at (1, 3) \
             on testbed 'walled': no free path leads from there to a cell beside the cue"
        );
        assert_eq!((e.parameter(), e.spec_key()), ("testbed", "testbed"));
        assert_eq!(
            Mission::new(&t, MissionConfig { robots: 2, ..one }, 1).unwrap_err(),
            e
        );
    }
}
