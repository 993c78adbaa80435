//! The stages of `reproduce` beyond the thesis's design, in one table: each stage's subfolder, the experiment it runs, the flag of its trials and its part of the report.

use std::fmt;

use super::beyond::{large_teams, policies, sensitivity};
use super::changing::changing_world;
use super::chapter5::{directed_search, local_approximation, subgoal_ratio};
use super::malfunction::malfunction;
use super::tasks::task_cooperation;
use super::RunData;
use crate::analysis::claims::ClaimSet;

/// A stage of `reproduce` after the thesis's design, in the order they run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Recheck,
    Policies,
    Sensitivity,
    LargeTeams,
    GlobalGoals,
    GlobalPopulation,
    Subgoals,
    Directed,
    Malfunction,
    Changing,
    Rtc,
}

/// A report section of its own, drawn from one stage's run.
pub type Section = fn(&mut String, &RunData<'_>, &ClaimSet) -> fmt::Result;

/// What a stage is: where it runs, what, how many trials its flag asks for, and how the
/// report shows it.
#[derive(Clone, Copy)]
pub struct StageInfo {
    pub stage: Stage,
    /// Its subfolder of the reproduce folder, and its name in progress lines.
    pub folder: &'static str,
    /// The built-in experiment it runs, or `None` for the thesis's design again with more
    /// trials (the recheck, which rescores the claims rather than having a section).
    pub experiment: Option<&'static str>,
    /// The flag of `reproduce` that sets its trials per point.
    pub trials_flag: &'static str,
    /// What the report says the subfolder holds.
    pub holds: &'static str,
    /// Its section of the report, if it has one.
    pub section: Option<Section>,
}

/// Every stage beyond the thesis's design, in the order they run and are reported.
pub const STAGES: [StageInfo; 11] = [
    StageInfo {
        stage: Stage::Recheck,
        folder: "recheck",
        experiment: None,
        trials_flag: "--recheck-trials",
        holds: "the thesis's design with more trials; each point's first trials are the very \
                trials above, since a trial's seed depends on its index",
        section: None,
    },
    StageInfo {
        stage: Stage::Policies,
        folder: "policies",
        experiment: Some("policies"),
        trials_flag: "--policy-trials",
        holds: "`experiments/policies.json`",
        section: Some(policies),
    },
    StageInfo {
        stage: Stage::Sensitivity,
        folder: "sensitivity",
        experiment: Some("sensitivity"),
        trials_flag: "--sensitivity-trials",
        holds: "`experiments/sensitivity.json`",
        section: Some(|w, run, _| sensitivity(w, run)),
    },
    StageInfo {
        stage: Stage::LargeTeams,
        folder: "large-teams",
        experiment: Some("large-teams"),
        trials_flag: "--large-team-trials",
        holds: "`experiments/large-teams.json`",
        section: Some(|w, run, _| large_teams(w, run)),
    },
    StageInfo {
        stage: Stage::GlobalGoals,
        folder: "global-goals",
        experiment: Some("global-goals"),
        trials_flag: "--global-goals-trials",
        holds: "`experiments/global-goals.json`",
        section: Some(|w, run, _| local_approximation(w, run)),
    },
    StageInfo {
        stage: Stage::GlobalPopulation,
        folder: "global-population",
        experiment: Some("global-population"),
        trials_flag: "--global-population-trials",
        holds: "`experiments/global-population.json`",
        section: Some(|w, run, _| local_approximation(w, run)),
    },
    StageInfo {
        stage: Stage::Subgoals,
        folder: "subgoals",
        experiment: Some("subgoals"),
        trials_flag: "--subgoal-trials",
        holds: "`experiments/subgoals.json`",
        section: Some(|w, run, _| subgoal_ratio(w, run)),
    },
    StageInfo {
        stage: Stage::Directed,
        folder: "directed",
        experiment: Some("directed"),
        trials_flag: "--directed-trials",
        holds: "`experiments/directed.json`",
        section: Some(directed_search),
    },
    StageInfo {
        stage: Stage::Malfunction,
        folder: "malfunction",
        experiment: Some("malfunction"),
        trials_flag: "--malfunction-trials",
        holds: "`experiments/malfunction.json`",
        section: Some(malfunction),
    },
    StageInfo {
        stage: Stage::Changing,
        folder: "changing",
        experiment: Some("changing"),
        trials_flag: "--changing-trials",
        holds: "`experiments/changing.json`",
        section: Some(|w, run, _| changing_world(w, run)),
    },
    StageInfo {
        stage: Stage::Rtc,
        folder: "rtc",
        experiment: Some("rtc"),
        trials_flag: "--rtc-trials",
        holds: "`experiments/rtc.json`",
        section: Some(task_cooperation),
    },
];

impl Stage {
    /// The stage's entry of [`STAGES`].
    pub fn info(self) -> &'static StageInfo {
        &STAGES[self as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_stage_is_its_own_entry() {
        for (i, s) in STAGES.iter().enumerate() {
            assert_eq!(s.stage as usize, i);
            assert_eq!(s.stage.info().folder, s.folder);
        }
    }

    /// Every stage that runs a built-in experiment names one the catalog has.
    #[test]
    fn stages_run_built_in_experiments() {
        for s in STAGES.iter().filter_map(|s| s.experiment) {
            assert!(crate::experiments::built_in(s).is_some(), "{s}");
        }
    }
}
