//! The metric vocabulary: each per-trial measure a figure can plot, by its column name, with its axis label.

use serde::{Deserialize, Serialize};
use strum::{EnumMessage, IntoEnumIterator};

/// A per-trial measure, by its column name in `trials.csv` (strum's and serde's name,
/// snake case), with its axis label (strum's message).
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    Serialize,
    Deserialize,
    strum::IntoStaticStr,
    strum::EnumIter,
    strum::EnumMessage,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum Metric {
    #[strum(message = "mission time (steps)")]
    MissionTime,
    #[strum(message = "map contribution (routes per robot)")]
    MeanMapContribution,
    #[strum(message = "map contribution (% of routes learned by experience)")]
    MapContributionPercent,
    #[strum(message = "routes learned by experience (per robot)")]
    MeanRoutesByExperience,
    #[strum(message = "routes received (per robot)")]
    MeanRoutesReceived,
    #[strum(message = "routes to mission goals (per robot)")]
    MeanRoutesToMissionGoals,
    #[strum(message = "subgoal routes by experience (per robot)")]
    MeanSubgoalRoutesByExperience,
    #[strum(message = "robot steps")]
    RobotSteps,
    #[strum(message = "messages sent")]
    Messages,
    #[strum(message = "count broadcasts of the global rules")]
    CountMessages,
    #[strum(message = "RGCs refused (team total)")]
    Refusals,
    #[strum(message = "share of refusals where the refused robot's counter was 0")]
    RefusalShareAtZero,
    #[strum(message = "share of refusals by robots that had finished")]
    RefusalShareWhenFinished,
    #[strum(message = "step of a robot's first refusal (end of its free period)")]
    MeanFirstRefusal,
    #[strum(message = "robots that ever refused")]
    RobotsRefusing,
    #[strum(message = "share of RGCs asking for a subgoal")]
    RgcSubgoalShare,
    #[strum(message = "subgoals added per robot")]
    MeanSubgoalsAdded,
    #[strum(message = "RGCs held back under a global rule (team total)")]
    Abstentions,
    /// §5.2's alarm: 1 for a trial whose faulty robot was alarmed after its fault, else
    /// 0 (its mean is the detection rate); none where the point names no fault.
    #[strum(message = "share of trials whose faulty robot was alarmed")]
    Detected,
    #[strum(message = "detection delay (steps from the fault to the first alarm)")]
    DetectionDelay,
    #[strum(message = "false alarms per mission")]
    FalseAlarms,
    #[strum(message = "alarms per mission")]
    Alarms,
    /// Task co-operation (§5.2's RTC), only where the point names an RTC rule.
    #[strum(message = "RTCs sent per mission")]
    RtcMessages,
    #[strum(message = "goals transferred by RTC per mission")]
    TasksTransferred,
    #[strum(message = "Gini coefficient of the robots' goals achieved")]
    GoalGini,
    /// The leader's rank by its peers' utility at the mission's end (0 = the top).
    #[strum(message = "the leader's rank by its peers' utility (0 = the top)")]
    LeaderRank,
    #[strum(message = "changes of leader per mission")]
    LeaderChanges,
    #[strum(
        message = "succession delay (steps from the leader's fault until another robot leads)"
    )]
    SuccessionDelay,
}

impl Metric {
    /// Every metric, in declaration order.
    pub fn all() -> impl Iterator<Item = Metric> {
        Metric::iter()
    }

    pub fn name(self) -> &'static str {
        self.into()
    }

    pub fn from_name(s: &str) -> Option<Metric> {
        Metric::all().find(|m| m.name() == s)
    }

    /// Whether the metric is one of the alarm's (§5.2), which only a point naming faults,
    /// an alarm or a downgrade has: `points.csv` lists it only there.
    pub fn is_alarm_measure(self) -> bool {
        matches!(
            self,
            Metric::Detected | Metric::DetectionDelay | Metric::FalseAlarms | Metric::Alarms
        )
    }

    /// Whether the metric is one of task co-operation's (§5.2's RTC), which only a point
    /// naming an RTC rule has: `points.csv` lists it only there. Like the alarm's, they
    /// keep censored trials (a robot with a broken motor never finishes).
    pub fn is_rtc_measure(self) -> bool {
        matches!(
            self,
            Metric::RtcMessages
                | Metric::TasksTransferred
                | Metric::GoalGini
                | Metric::LeaderRank
                | Metric::LeaderChanges
                | Metric::SuccessionDelay
        )
    }

    /// An axis label with units.
    pub fn label(self) -> &'static str {
        self.get_message().expect("every metric has a label")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names are the serde names, which trials.csv's columns and specs use.
    #[test]
    fn names_are_serde_names_and_every_metric_has_a_label() {
        for m in Metric::all() {
            assert_eq!(
                serde_json::to_string(&m).unwrap(),
                format!("\"{}\"", m.name())
            );
            assert_eq!(Metric::from_name(m.name()), Some(m));
            assert!(!m.label().is_empty());
        }
        assert_eq!(Metric::MissionTime.name(), "mission_time");
        assert_eq!(
            Metric::MeanMapContribution.label(),
            "map contribution (routes per robot)"
        );
        assert_eq!(Metric::all().count(), 28);
    }
}
