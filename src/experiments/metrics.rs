//! The metric vocabulary: each per-trial measure a figure can plot, by its column name, with its axis label.

use serde::{Deserialize, Serialize};

/// A per-trial measure, by its column name in `trials.csv`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    MissionTime,
    MeanMapContribution,
    MapContributionPercent,
    MeanRoutesByExperience,
    MeanRoutesReceived,
    MeanRoutesToMissionGoals,
    MeanSubgoalRoutesByExperience,
    RobotSteps,
    Messages,
    CountMessages,
    Refusals,
    RefusalShareAtZero,
    RefusalShareWhenFinished,
    MeanFirstRefusal,
    RobotsRefusing,
    RgcSubgoalShare,
    MeanSubgoalsAdded,
    Abstentions,
}

impl Metric {
    pub const ALL: [Metric; 18] = [
        Metric::MissionTime,
        Metric::MeanMapContribution,
        Metric::MapContributionPercent,
        Metric::MeanRoutesByExperience,
        Metric::MeanRoutesReceived,
        Metric::MeanRoutesToMissionGoals,
        Metric::MeanSubgoalRoutesByExperience,
        Metric::RobotSteps,
        Metric::Messages,
        Metric::CountMessages,
        Metric::Refusals,
        Metric::RefusalShareAtZero,
        Metric::RefusalShareWhenFinished,
        Metric::MeanFirstRefusal,
        Metric::RobotsRefusing,
        Metric::RgcSubgoalShare,
        Metric::MeanSubgoalsAdded,
        Metric::Abstentions,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Metric::MissionTime => "mission_time",
            Metric::MeanMapContribution => "mean_map_contribution",
            Metric::MapContributionPercent => "map_contribution_percent",
            Metric::MeanRoutesByExperience => "mean_routes_by_experience",
            Metric::MeanRoutesReceived => "mean_routes_received",
            Metric::MeanRoutesToMissionGoals => "mean_routes_to_mission_goals",
            Metric::MeanSubgoalRoutesByExperience => "mean_subgoal_routes_by_experience",
            Metric::RobotSteps => "robot_steps",
            Metric::Messages => "messages",
            Metric::CountMessages => "count_messages",
            Metric::Refusals => "refusals",
            Metric::RefusalShareAtZero => "refusal_share_at_zero",
            Metric::RefusalShareWhenFinished => "refusal_share_when_finished",
            Metric::MeanFirstRefusal => "mean_first_refusal",
            Metric::RobotsRefusing => "robots_refusing",
            Metric::RgcSubgoalShare => "rgc_subgoal_share",
            Metric::MeanSubgoalsAdded => "mean_subgoals_added",
            Metric::Abstentions => "abstentions",
        }
    }

    pub fn from_name(s: &str) -> Option<Metric> {
        Metric::ALL.into_iter().find(|m| m.name() == s)
    }

    /// An axis label with units.
    pub fn label(self) -> &'static str {
        match self {
            Metric::MissionTime => "mission time (steps)",
            Metric::MeanMapContribution => "map contribution (routes per robot)",
            Metric::MapContributionPercent => {
                "map contribution (% of routes learned by experience)"
            }
            Metric::MeanRoutesByExperience => "routes learned by experience (per robot)",
            Metric::MeanRoutesReceived => "routes received (per robot)",
            Metric::MeanRoutesToMissionGoals => "routes to mission goals (per robot)",
            Metric::MeanSubgoalRoutesByExperience => "subgoal routes by experience (per robot)",
            Metric::RobotSteps => "robot steps",
            Metric::Messages => "messages sent",
            Metric::CountMessages => "count broadcasts of the global rules",
            Metric::Refusals => "RGCs refused (team total)",
            Metric::RefusalShareAtZero => {
                "share of refusals where the refused robot's counter was 0"
            }
            Metric::RefusalShareWhenFinished => "share of refusals by robots that had finished",
            Metric::MeanFirstRefusal => "step of a robot's first refusal (end of its free period)",
            Metric::RobotsRefusing => "robots that ever refused",
            Metric::RgcSubgoalShare => "share of RGCs asking for a subgoal",
            Metric::MeanSubgoalsAdded => "subgoals added per robot",
            Metric::Abstentions => "RGCs held back under a global rule (team total)",
        }
    }
}
