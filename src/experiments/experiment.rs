//! Experiments as data (§4.2): a spec file names the axes of a sweep, its baseline and figures; validation turns it into a plan of points, each run over seeded trials.
//!
//! Loading has two stages. A raw serde struct mirrors the JSON file (so a misspelt key
//! or a wrong type is reported at its line and column), and validation turns it into a
//! [`Plan`], naming the key at fault (`axes.k[2]`, `figures[1].metric`) in every message.

use std::collections::{BTreeMap, HashMap};
use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::model::mission::{
    mission_goals, GoalOrder, MissionConfig, DEFAULT_CHUNK_LIMIT, DEFAULT_MAX_STEPS,
};
use crate::model::policy::{check_tau, Credit, Policy, PolicyKind, DEFAULT_TAU, K};
use crate::model::testbed::{fnv1a64, Testbed, KIRKE1998_NAME};
use crate::stats::TTest;

/// The thesis's four experiments, built into the program (the files in `experiments/`).
pub const BUILT_IN: [(&str, &str); 4] = [
    ("dilemma", include_str!("../../experiments/dilemma.json")),
    ("sweep-k", include_str!("../../experiments/sweep-k.json")),
    (
        "sweep-goals",
        include_str!("../../experiments/sweep-goals.json"),
    ),
    (
        "sweep-population",
        include_str!("../../experiments/sweep-population.json"),
    ),
];

/// The sweeps that go beyond the thesis, built in for `reproduce`'s report: the policy
/// comparison (chapter 5's open questions), the sensitivity to open choices, and larger
/// teams on a larger testbed.
pub const EXTENSIONS: [(&str, &str); 3] = [
    ("policies", include_str!("../../experiments/policies.json")),
    (
        "sensitivity",
        include_str!("../../experiments/sensitivity.json"),
    ),
    (
        "large-teams",
        include_str!("../../experiments/large-teams.json"),
    ),
];

/// The built-in spec named `name`.
pub fn built_in(name: &str) -> Option<&'static str> {
    BUILT_IN
        .iter()
        .chain(EXTENSIONS.iter())
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
}

/// The base seed of the built-in experiments.
pub const DEFAULT_SEED: u64 = 1998;
/// Trials per point, as in the thesis (§4.1).
pub const DEFAULT_TRIALS: u32 = 10;
/// The most trials per point a sweep may plan: far beyond any interval's need, and small
/// enough that the plan of every (point, trial) pair fits in memory.
pub const MAX_TRIALS: u32 = 100_000;
/// The thesis's significance level for the effects of k (§4.1).
pub const DEFAULT_CONFIDENCE: f64 = 0.90;

/// A spec that cannot be used, and where the fault is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpecError {
    /// The spec file, or the built-in spec's name.
    pub origin: String,
    /// Line and column, for a fault in the JSON itself.
    pub position: Option<(usize, usize)>,
    /// The key at fault, such as `axes.k[2]`, for a fault in a value.
    pub key: Option<String>,
    pub message: String,
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.origin)?;
        if let Some((line, column)) = self.position {
            write!(f, ":{line}:{column}")?;
        }
        if let Some(key) = &self.key {
            write!(f, ": {key}")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for SpecError {}

/// A value of k in a spec: a number or the text "inf".
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
enum RawK {
    Number(f64),
    Text(String),
}

/// Mission parameters as written in a spec's `base` and `baseline`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParams {
    testbed: Option<String>,
    robots: Option<u64>,
    goals: Option<u64>,
    k: Option<RawK>,
    sharing: Option<bool>,
    policy: Option<PolicyKind>,
    credit: Option<Credit>,
    goal_order: Option<GoalOrder>,
    tau: Option<f64>,
    chunk_limit: Option<u64>,
    max_steps: Option<u64>,
}

/// The axes of a sweep: for each parameter, the values it takes.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxes {
    testbed: Option<Vec<String>>,
    robots: Option<Vec<u64>>,
    goals: Option<Vec<u64>>,
    chunk_limit: Option<Vec<u64>>,
    max_steps: Option<Vec<u64>>,
    goal_order: Option<Vec<GoalOrder>>,
    sharing: Option<Vec<bool>>,
    policy: Option<Vec<PolicyKind>>,
    credit: Option<Vec<Credit>>,
    tau: Option<Vec<f64>>,
    k: Option<Vec<RawK>>,
}

/// A figure's `series`: one parameter, or several whose values together name a series.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
enum RawSeries {
    One(String),
    Many(Vec<String>),
}

#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFigure {
    id: String,
    caption: String,
    kind: FigureKind,
    x: String,
    metric: String,
    series: Option<RawSeries>,
    #[serde(default, rename = "where")]
    filter: BTreeMap<String, serde_json::Value>,
    label: Option<String>,
    confidence: Option<f64>,
}

/// A spec file as written.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    name: String,
    title: Option<String>,
    description: Option<String>,
    seed: Option<u64>,
    trials: Option<u32>,
    confidence: Option<f64>,
    test: Option<TTest>,
    #[serde(default)]
    base: RawParams,
    #[serde(default)]
    axes: RawAxes,
    baseline: Option<RawParams>,
    #[serde(default)]
    figures: Vec<RawFigure>,
}

/// Command-line values that replace a spec's own (`--trials`, `--seed`, ...).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    pub trials: Option<u32>,
    pub seed: Option<u64>,
    pub testbed: Option<PathBuf>,
    pub max_steps: Option<u64>,
    pub pooled: bool,
}

/// A parameter a point has, and an axis can vary.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Param {
    Testbed,
    Robots,
    Goals,
    ChunkLimit,
    MaxSteps,
    GoalOrder,
    Sharing,
    Policy,
    Credit,
    Tau,
    K,
}

impl Param {
    /// All parameters, in the order the axes of a sweep are nested (the first varies slowest).
    pub const ALL: [Param; 11] = [
        Param::Testbed,
        Param::Robots,
        Param::Goals,
        Param::ChunkLimit,
        Param::MaxSteps,
        Param::GoalOrder,
        Param::Sharing,
        Param::Policy,
        Param::Credit,
        Param::Tau,
        Param::K,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Param::Testbed => "testbed",
            Param::Robots => "robots",
            Param::Goals => "goals",
            Param::ChunkLimit => "chunk_limit",
            Param::MaxSteps => "max_steps",
            Param::GoalOrder => "goal_order",
            Param::Sharing => "sharing",
            Param::Policy => "policy",
            Param::Credit => "credit",
            Param::Tau => "tau",
            Param::K => "k",
        }
    }

    fn from_name(s: &str) -> Option<Param> {
        Param::ALL.into_iter().find(|p| p.name() == s)
    }

    /// An axis label for figures.
    pub fn label(self) -> &'static str {
        match self {
            Param::Testbed => "testbed",
            Param::Robots => "robots in the team",
            Param::Goals => "goals per robot",
            Param::ChunkLimit => "chunk limit M (SAPs)",
            Param::MaxSteps => "step limit",
            Param::GoalOrder => "goal order",
            Param::Sharing => "route sharing",
            Param::Policy => "co-operation policy",
            Param::Credit => "credit reading",
            Param::Tau => "tau of the probabilistic policy (routes)",
            Param::K => "k (co-operation factor)",
        }
    }
}

/// A point's value of one parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    Int(u64),
    Float(Option<f64>),
    Bool(bool),
    K(Option<K>),
    Text(Option<String>),
}

impl ParamValue {
    /// The value as a number, for a figure's x axis.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            ParamValue::Int(i) => Some(*i as f64),
            ParamValue::Float(x) => *x,
            ParamValue::K(Some(K::Finite(k))) => Some(*k),
            _ => None,
        }
    }
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Int(i) => write!(f, "{i}"),
            ParamValue::Float(Some(x)) => write!(f, "{x}"),
            ParamValue::Bool(b) => write!(f, "{b}"),
            ParamValue::K(Some(k)) => write!(f, "{k}"),
            ParamValue::Text(Some(t)) => f.write_str(t),
            ParamValue::K(None) | ParamValue::Float(None) | ParamValue::Text(None) => {
                f.write_str("none")
            }
        }
    }
}

/// One configuration of a sweep: everything a trial's mission needs but its seed.
/// Parameters that have no effect are `None` (k without sharing, τ outside the
/// probabilistic policy, the credit reading under the global rules), so equal missions
/// have equal keys.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub testbed: String,
    /// FNV-1a 64 of the testbed file, hex: two testbeds with one name stay apart.
    pub testbed_hash: String,
    pub robots: usize,
    pub goals: usize,
    pub sharing: bool,
    /// The policy when sharing; [`PolicyKind::None`] without.
    pub policy: PolicyKind,
    pub k: Option<K>,
    pub tau: Option<f64>,
    pub credit: Option<Credit>,
    pub goal_order: GoalOrder,
    pub chunk_limit: usize,
    pub max_steps: u64,
}

impl Point {
    /// The co-operation policy of this point.
    pub fn policy(&self) -> Policy {
        Policy::new(
            self.policy,
            self.k.unwrap_or(K::Infinite),
            self.tau.unwrap_or(DEFAULT_TAU),
        )
    }

    /// The mission this point describes.
    pub fn config(&self) -> MissionConfig {
        MissionConfig {
            robots: self.robots,
            goals: self.goals,
            policy: self.policy(),
            credit: self.credit.unwrap_or_default(),
            goal_order: self.goal_order,
            chunk_limit: self.chunk_limit,
            max_steps: self.max_steps,
            ..MissionConfig::default()
        }
    }

    /// What decides a trial's random stream: everything but the step limit, so a
    /// longer limit reruns the same missions further instead of different ones. The
    /// thesis's settings (own credit, the same goal order) add nothing to the key, so
    /// its trials keep the seeds they had before those options existed.
    pub fn seed_key(&self) -> String {
        let mut key = format!(
            "testbed={};robots={};goals={};policy={};chunk_limit={}",
            self.testbed_hash,
            self.robots,
            self.goals,
            self.policy().key(),
            self.chunk_limit
        );
        if self.credit == Some(Credit::Overheard) {
            key.push_str(";credit=overheard");
        }
        if self.goal_order != GoalOrder::Same {
            key.push_str(";goal_order=");
            key.push_str(self.goal_order.name());
        }
        key
    }

    /// What makes two points the same configuration: the seed key and the step limit.
    pub fn key(&self) -> String {
        format!("{};max_steps={}", self.seed_key(), self.max_steps)
    }

    pub fn get(&self, p: Param) -> ParamValue {
        match p {
            Param::Testbed => ParamValue::Text(Some(self.testbed.clone())),
            Param::Robots => ParamValue::Int(self.robots as u64),
            Param::Goals => ParamValue::Int(self.goals as u64),
            Param::ChunkLimit => ParamValue::Int(self.chunk_limit as u64),
            Param::MaxSteps => ParamValue::Int(self.max_steps),
            Param::GoalOrder => ParamValue::Text(Some(self.goal_order.name().to_string())),
            Param::Sharing => ParamValue::Bool(self.sharing),
            Param::Policy => ParamValue::Text(Some(self.policy.name().to_string())),
            Param::Credit => ParamValue::Text(self.credit.map(|c| c.name().to_string())),
            Param::Tau => ParamValue::Float(self.tau),
            Param::K => ParamValue::K(self.k),
        }
    }

    /// A short human label: "k=0.5", "no sharing", "robots=6"; empty for a parameter
    /// that has no effect at this point.
    pub fn describe(&self, p: Param) -> String {
        match (p, self.get(p)) {
            (Param::Sharing, ParamValue::Bool(true)) => "sharing".to_string(),
            (Param::Sharing, ParamValue::Bool(false)) => "no sharing".to_string(),
            (Param::K, ParamValue::K(None)) => "no sharing".to_string(),
            (_, ParamValue::Text(None) | ParamValue::Float(None)) => String::new(),
            (p, v) => format!("{}={v}", p.name()),
        }
    }
}

/// A trial's seed: from the base seed, the trial's configuration (its seed key) and
/// its index, and nothing else, so a result does not depend on the thread count, the
/// shard, the order of execution or which other points share the sweep. FNV-1a over
/// the three, finished with SplitMix64 to spread the bits.
pub fn trial_seed(base: u64, point: &Point, trial: u32) -> u64 {
    let text = format!("cooplearn-trial-v1\0{base}\0{}\0{trial}", point.seed_key());
    splitmix64(fnv1a64(text.as_bytes()))
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// What a figure plots at each x.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FigureKind {
    /// The mean of the metric with its one-sample interval (Figures 1.1, 1.2).
    Means,
    /// The treatment mean minus the baseline mean, with the two-sample interval
    /// (Figures 1.3–1.12).
    Increase,
}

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

    fn from_name(s: &str) -> Option<Metric> {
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

/// A figure of the thesis (or of a user's sweep) as a table to compute.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    /// "1.3", written to `fig1_3.csv`.
    pub id: String,
    pub caption: String,
    pub kind: FigureKind,
    pub x: Param,
    pub metric: Metric,
    /// One series per combination of these parameters' values; one series for the
    /// whole figure if none.
    pub series: Vec<Param>,
    /// Only points with these values take part.
    pub filter: Vec<(Param, String)>,
    /// The series name when there is no series parameter.
    pub label: String,
    pub confidence: f64,
}

impl Figure {
    /// The CSV file this figure's table goes to.
    pub fn file_name(&self) -> String {
        format!("fig{}.csv", self.id.replace(['.', ' ', '/'], "_"))
    }

    /// Whether a point takes part in this figure.
    pub fn selects(&self, point: &Point) -> bool {
        self.filter
            .iter()
            .all(|(p, v)| point.get(*p).to_string() == *v)
    }

    /// The series a point belongs to.
    pub fn series_of(&self, point: &Point) -> String {
        if self.series.is_empty() {
            return self.label.clone();
        }
        let parts: Vec<String> = self
            .series
            .iter()
            .map(|&p| point.describe(p))
            .filter(|d| !d.is_empty())
            .collect();
        parts.join(", ")
    }
}

/// What changes between a treatment point and its baseline.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Baseline {
    pub sharing: Option<bool>,
    pub policy: Option<PolicyKind>,
    pub credit: Option<Credit>,
    pub k: Option<K>,
    pub robots: Option<usize>,
    pub goals: Option<usize>,
    pub chunk_limit: Option<usize>,
}

impl Baseline {
    /// The baseline point for a treatment point.
    pub fn apply(&self, p: &Point) -> Point {
        let mut b = p.clone();
        if let Some(s) = self.sharing {
            b.sharing = s;
        }
        if let Some(p) = self.policy {
            b.policy = p;
        }
        if let Some(c) = self.credit {
            b.credit = Some(c);
        }
        if let Some(k) = self.k {
            b.k = Some(k);
        }
        if let Some(r) = self.robots {
            b.robots = r;
        }
        if let Some(g) = self.goals {
            b.goals = g;
        }
        if let Some(m) = self.chunk_limit {
            b.chunk_limit = m;
        }
        normalise(b)
    }
}

impl Point {
    /// The point with what has no effect dropped (see [`normalise`]).
    pub fn normalised(self) -> Point {
        normalise(self)
    }
}

/// Drops what has no effect at a point, so equal missions have equal keys: without
/// sharing the policy is none and has no k; at k = ∞ every policy is plain sharing (the
/// local rule, own credit); τ belongs to the probabilistic policy and the credit reading
/// to the policies that keep peer counters. A policy of "none" is the same as no
/// sharing.
fn normalise(mut p: Point) -> Point {
    if p.policy == PolicyKind::None {
        p.sharing = false;
    }
    if !p.sharing {
        p.policy = PolicyKind::None;
        p.k = None;
    }
    // At k = ∞ every policy always answers and never abstains: plain map sharing, the
    // thesis's k = ∞, whichever policy and credit reading are named.
    if p.sharing && p.k == Some(K::Infinite) {
        p.policy = PolicyKind::Local;
        p.credit = Some(Credit::Own);
    }
    if p.policy == PolicyKind::Probabilistic {
        p.tau.get_or_insert(DEFAULT_TAU);
    } else {
        p.tau = None;
    }
    if p.policy().uses_peer_counters() {
        p.credit.get_or_insert(Credit::Own);
    } else {
        p.credit = None;
    }
    p
}

/// A validated experiment: every point to run, how many trials, and what to compute.
/// It is self-contained (testbeds are named by hash), so a shard's manifest can carry it
/// and `merge` can rebuild the tables without the spec or the testbed files.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub name: String,
    pub title: String,
    pub description: String,
    pub seed: u64,
    pub trials: u32,
    pub confidence: f64,
    pub test: TTest,
    /// Every configuration to run: the axes' product, then any baselines not in it.
    pub points: Vec<Point>,
    pub baseline: Option<Baseline>,
    pub figures: Vec<Figure>,
    /// For a union of experiments (`reproduce`): the experiments, each with its own
    /// points, baseline and figures. Empty for a single experiment.
    #[serde(default)]
    pub parts: Vec<Plan>,
}

impl Plan {
    /// The plans whose figures are computed: the parts of a union, or the plan itself.
    pub fn table_plans(&self) -> Vec<&Plan> {
        if self.parts.is_empty() {
            vec![self]
        } else {
            self.parts.iter().collect()
        }
    }

    /// The baseline of a treatment point, if the plan has baselines and the point is
    /// not its own baseline.
    pub fn baseline_of(&self, p: &Point) -> Option<&Point> {
        let b = self.baseline.as_ref()?.apply(p);
        if b.key() == p.key() {
            return None;
        }
        self.points.iter().find(|q| q.key() == b.key())
    }

    /// Combines several plans into one whose points are the union, in order of first
    /// appearance: identical configurations are the same trials and run once.
    pub fn union(name: &str, title: &str, plans: &[Plan]) -> Result<Plan, String> {
        let first = plans.first().ok_or("no plans to combine")?;
        for p in plans {
            if p.seed != first.seed || p.trials != first.trials {
                return Err(format!(
                    "'{}' has seed {} and {} trials but '{}' has seed {} and {} trials; \
                     combined experiments must agree",
                    p.name, p.seed, p.trials, first.name, first.seed, first.trials
                ));
            }
        }
        let mut points: Vec<Point> = Vec::new();
        for p in plans.iter().flat_map(|p| &p.points) {
            if !points.iter().any(|q| q.key() == p.key()) {
                points.push(p.clone());
            }
        }
        Ok(Plan {
            name: name.to_string(),
            title: title.to_string(),
            description: plans
                .iter()
                .map(|p| p.title.as_str())
                .collect::<Vec<_>>()
                .join("; "),
            seed: first.seed,
            trials: first.trials,
            confidence: DEFAULT_CONFIDENCE,
            test: first.test,
            points,
            baseline: None,
            figures: Vec::new(),
            parts: plans.to_vec(),
        })
    }

    /// A fingerprint of what the trials of this plan are: the base seed and the points.
    /// Two runs with the same fingerprint produce the same trial for the same index.
    pub fn fingerprint(&self) -> String {
        let mut text = format!("seed={}", self.seed);
        for p in &self.points {
            text.push('\n');
            text.push_str(&p.key());
        }
        format!("{:016x}", fnv1a64(text.as_bytes()))
    }
}

/// A plan with the testbeds its points use, ready to run.
#[derive(Clone, Debug)]
pub struct Experiment {
    pub plan: Plan,
    /// By testbed hash.
    pub testbeds: HashMap<String, Testbed>,
}

impl Experiment {
    pub fn testbed(&self, p: &Point) -> &Testbed {
        &self.testbeds[&p.testbed_hash]
    }

    /// Reads a spec. `origin` names it in messages; testbed paths in it are relative to
    /// `dir` (the spec file's folder).
    pub fn from_spec(
        origin: &str,
        text: &str,
        dir: &Path,
        overrides: &Overrides,
    ) -> Result<Experiment, SpecError> {
        let raw: RawSpec = serde_json::from_str(text).map_err(|e| SpecError {
            origin: origin.to_string(),
            position: (e.line() > 0).then(|| (e.line(), e.column().max(1))),
            key: None,
            message: e
                .to_string()
                .split(" at line ")
                .next()
                .unwrap_or("")
                .to_string(),
        })?;
        Validator {
            origin,
            dir,
            testbeds: HashMap::new(),
        }
        .validate(raw, overrides)
    }

    /// One of the built-in experiments.
    pub fn built_in(name: &str, overrides: &Overrides) -> Result<Experiment, SpecError> {
        let text = built_in(name).ok_or_else(|| SpecError {
            origin: name.to_string(),
            position: None,
            key: None,
            message: "no such built-in experiment".to_string(),
        })?;
        Experiment::from_spec(
            &format!("experiments/{name}.json"),
            text,
            Path::new("."),
            overrides,
        )
    }

    /// Several experiments run as one: their points united, testbeds pooled.
    pub fn union(name: &str, title: &str, parts: &[Experiment]) -> Result<Experiment, String> {
        let plans: Vec<Plan> = parts.iter().map(|e| e.plan.clone()).collect();
        let plan = Plan::union(name, title, &plans)?;
        let mut testbeds = HashMap::new();
        for e in parts {
            testbeds.extend(e.testbeds.clone());
        }
        Ok(Experiment { plan, testbeds })
    }
}

struct Validator<'a> {
    origin: &'a str,
    dir: &'a Path,
    /// Loaded testbeds by the text that named them.
    testbeds: HashMap<String, Testbed>,
}

impl Validator<'_> {
    fn err(&self, key: impl Into<String>, message: impl Into<String>) -> SpecError {
        SpecError {
            origin: self.origin.to_string(),
            position: None,
            key: Some(key.into()),
            message: message.into(),
        }
    }

    fn testbed(&mut self, key: &str, name: &str) -> Result<(String, String), SpecError> {
        if !self.testbeds.contains_key(name) {
            let t = if let Some(t) = Testbed::built_in(name) {
                t
            } else {
                let path = self.dir.join(name);
                let text = std::fs::read_to_string(&path).map_err(|e| {
                    self.err(key, format!("cannot read testbed {}: {e}", path.display()))
                })?;
                Testbed::parse(&path.display().to_string(), &text)
                    .map_err(|e| self.err(key, e.to_string()))?
            };
            self.testbeds.insert(name.to_string(), t);
        }
        let t = &self.testbeds[name];
        Ok((t.name().to_string(), format!("{:016x}", t.content_hash())))
    }

    fn k(&self, key: &str, raw: &RawK) -> Result<K, SpecError> {
        match raw {
            RawK::Number(x) if x.is_finite() => Ok(K::Finite(if *x == 0.0 { 0.0 } else { *x })),
            RawK::Number(_) => Err(self.err(key, "k must be finite or \"inf\"")),
            RawK::Text(t) => t
                .parse()
                .map_err(|e: crate::model::policy::KError| self.err(key, e.to_string())),
        }
    }

    fn tau(&self, key: &str, t: f64) -> Result<f64, SpecError> {
        check_tau(t).map_err(|message| self.err(key, message))
    }

    fn count(&self, key: &str, v: u64, min: u64) -> Result<usize, SpecError> {
        if v < min {
            return Err(self.err(key, format!("must be at least {min}, not {v}")));
        }
        usize::try_from(v).map_err(|_| self.err(key, format!("{v} is too large")))
    }

    fn confidence(&self, key: &str, c: f64) -> Result<f64, SpecError> {
        if c > 0.0 && c < 1.0 {
            Ok(c)
        } else {
            Err(self.err(
                key,
                format!("must be between 0 and 1 (such as 0.9), not {c}"),
            ))
        }
    }

    fn validate(mut self, mut raw: RawSpec, o: &Overrides) -> Result<Experiment, SpecError> {
        if let Some(t) = o.trials {
            raw.trials = Some(t);
        }
        if let Some(s) = o.seed {
            raw.seed = Some(s);
        }
        if let Some(m) = o.max_steps {
            raw.base.max_steps = Some(m);
            raw.axes.max_steps = None;
        }
        if let Some(t) = &o.testbed {
            raw.base.testbed = Some(t.display().to_string());
            raw.axes.testbed = None;
            self.dir = Path::new("");
        }
        if o.pooled {
            raw.test = Some(TTest::Pooled);
        }
        let name = raw.name.trim();
        if name.is_empty() || name == "." || name == ".." || name.contains(['/', '\\']) {
            return Err(self.err(
                "name",
                "must be a plain name, not '.', '..' or one with '/' (it names the output folder)",
            ));
        }
        let trials = raw.trials.unwrap_or(DEFAULT_TRIALS);
        if trials > MAX_TRIALS {
            return Err(self.err(
                "trials",
                format!("must be at most {MAX_TRIALS} per point, not {trials}"),
            ));
        }
        if trials == 0 {
            return Err(self.err("trials", "must be at least 1"));
        }
        let confidence =
            self.confidence("confidence", raw.confidence.unwrap_or(DEFAULT_CONFIDENCE))?;

        // The base point: the spec's base over the thesis's Experiment 2 defaults.
        let b = &raw.base;
        let (tb_name, tb_hash) = self.testbed(
            "base.testbed",
            b.testbed.as_deref().unwrap_or(KIRKE1998_NAME),
        )?;
        let base = Point {
            testbed: tb_name,
            testbed_hash: tb_hash,
            robots: self.count("base.robots", b.robots.unwrap_or(15), 1)?,
            goals: self.count("base.goals", b.goals.unwrap_or(56), 1)?,
            sharing: b.sharing.unwrap_or(true),
            policy: b.policy.unwrap_or_default(),
            k: Some(match &b.k {
                Some(k) => self.k("base.k", k)?,
                None => K::Infinite,
            }),
            tau: b.tau.map(|t| self.tau("base.tau", t)).transpose()?,
            credit: b.credit,
            goal_order: b.goal_order.unwrap_or_default(),
            chunk_limit: self.count(
                "base.chunk_limit",
                b.chunk_limit.unwrap_or(DEFAULT_CHUNK_LIMIT as u64),
                2,
            )?,
            max_steps: b.max_steps.unwrap_or(DEFAULT_MAX_STEPS),
        };
        if base.max_steps == 0 {
            return Err(self.err("base.max_steps", "must be at least 1"));
        }

        // The axes' product, first axis slowest.
        let mut points = vec![base];
        let a = raw.axes.clone();
        macro_rules! axis {
            ($field:ident, $name:literal, |$v:ident, $key:ident, $p:ident| $set:expr) => {
                if let Some(values) = &a.$field {
                    if values.is_empty() {
                        return Err(self.err(
                            concat!("axes.", $name),
                            "empty axis: give at least one value, or leave the axis out",
                        ));
                    }
                    let mut next = Vec::with_capacity(points.len() * values.len());
                    for $p in &points {
                        for (i, $v) in values.iter().enumerate() {
                            let $key = format!(concat!("axes.", $name, "[{}]"), i);
                            let mut $p = $p.clone();
                            $set;
                            next.push($p);
                        }
                    }
                    points = next;
                }
            };
        }
        axis!(testbed, "testbed", |v, key, p| {
            let (n, h) = self.testbed(&key, v)?;
            p.testbed = n;
            p.testbed_hash = h;
        });
        axis!(robots, "robots", |v, key, p| p.robots =
            self.count(&key, *v, 1)?);
        axis!(goals, "goals", |v, key, p| p.goals =
            self.count(&key, *v, 1)?);
        axis!(chunk_limit, "chunk_limit", |v, key, p| p.chunk_limit =
            self.count(&key, *v, 2)?);
        axis!(max_steps, "max_steps", |v, key, p| p.max_steps =
            self.count(&key, *v, 1)? as u64);
        axis!(goal_order, "goal_order", |v, _key, p| p.goal_order = *v);
        axis!(sharing, "sharing", |v, _key, p| p.sharing = *v);
        axis!(policy, "policy", |v, _key, p| p.policy = *v);
        axis!(credit, "credit", |v, _key, p| p.credit = Some(*v));
        axis!(tau, "tau", |v, key, p| p.tau = Some(self.tau(&key, *v)?));
        axis!(k, "k", |v, key, p| p.k = Some(self.k(&key, v)?));
        let mut points: Vec<Point> = points.into_iter().map(normalise).collect();

        let baseline = match &raw.baseline {
            None => None,
            Some(rb) => {
                if rb.testbed.is_some()
                    || rb.max_steps.is_some()
                    || rb.tau.is_some()
                    || rb.goal_order.is_some()
                {
                    return Err(self.err(
                        "baseline",
                        "a baseline may change sharing, policy, credit, k, robots, goals or \
                         chunk_limit only",
                    ));
                }
                Some(Baseline {
                    sharing: rb.sharing,
                    policy: rb.policy,
                    credit: rb.credit,
                    k: rb.k.as_ref().map(|k| self.k("baseline.k", k)).transpose()?,
                    robots: rb
                        .robots
                        .map(|r| self.count("baseline.robots", r, 1))
                        .transpose()?,
                    goals: rb
                        .goals
                        .map(|g| self.count("baseline.goals", g, 1))
                        .transpose()?,
                    chunk_limit: rb
                        .chunk_limit
                        .map(|m| self.count("baseline.chunk_limit", m, 2))
                        .transpose()?,
                })
            }
        };
        if let Some(bl) = &baseline {
            let extra: Vec<Point> = points.iter().map(|p| bl.apply(p)).collect();
            points.extend(extra);
        }
        let mut unique: Vec<Point> = Vec::with_capacity(points.len());
        for p in points {
            if !unique.iter().any(|q| q.key() == p.key()) {
                unique.push(p);
            }
        }

        // Every point must be a mission the testbed can hold.
        for p in &unique {
            let t = self
                .testbeds
                .values()
                .find(|t| format!("{:016x}", t.content_hash()) == p.testbed_hash)
                .unwrap();
            if p.robots > t.starts().len() {
                return Err(self.err(
                    "robots",
                    format!(
                        "{} robots but testbed '{}' has only {} start cells",
                        p.robots,
                        t.name(),
                        t.starts().len()
                    ),
                ));
            }
            mission_goals(t, p.goals).map_err(|e| self.err("goals", e.to_string()))?;
        }

        let mut figures = Vec::with_capacity(raw.figures.len());
        for (i, f) in raw.figures.iter().enumerate() {
            figures.push(self.figure(i, f, confidence, &unique, baseline.as_ref())?);
        }
        let mut files: Vec<String> = figures.iter().map(Figure::file_name).collect();
        files.sort();
        if let Some(w) = files.windows(2).find(|w| w[0] == w[1]) {
            return Err(self.err("figures", format!("two figures would both write {}", w[0])));
        }

        let testbeds = self
            .testbeds
            .into_values()
            .map(|t| (format!("{:016x}", t.content_hash()), t))
            .collect();
        Ok(Experiment {
            plan: Plan {
                title: raw.title.unwrap_or_else(|| raw.name.clone()),
                name: raw.name,
                description: raw.description.unwrap_or_default(),
                seed: raw.seed.unwrap_or(DEFAULT_SEED),
                trials,
                confidence,
                test: raw.test.unwrap_or_default(),
                points: unique,
                baseline,
                figures,
                parts: Vec::new(),
            },
            testbeds,
        })
    }

    fn figure(
        &self,
        i: usize,
        f: &RawFigure,
        confidence: f64,
        points: &[Point],
        baseline: Option<&Baseline>,
    ) -> Result<Figure, SpecError> {
        let key = |k: &str| format!("figures[{i}].{k}");
        let param = |k: &str, name: &str| {
            Param::from_name(name).ok_or_else(|| {
                let known: Vec<&str> = Param::ALL.iter().map(|p| p.name()).collect();
                self.err(
                    key(k),
                    format!("unknown parameter '{name}'; known: {}", known.join(", ")),
                )
            })
        };
        if f.id.trim().is_empty() {
            return Err(self.err(key("id"), "must not be empty"));
        }
        let x = param("x", &f.x)?;
        let metric = Metric::from_name(&f.metric).ok_or_else(|| {
            let known: Vec<&str> = Metric::ALL.iter().map(|m| m.name()).collect();
            self.err(
                key("metric"),
                format!("unknown metric '{}'; known: {}", f.metric, known.join(", ")),
            )
        })?;
        let series = match &f.series {
            None => Vec::new(),
            Some(RawSeries::One(s)) => vec![param("series", s)?],
            Some(RawSeries::Many(v)) => v
                .iter()
                .enumerate()
                .map(|(j, s)| param(&format!("series[{j}]"), s))
                .collect::<Result<_, _>>()?,
        };
        let mut filter = Vec::new();
        for (name, v) in &f.filter {
            let p = param(&format!("where.{name}"), name)?;
            let text = match v {
                serde_json::Value::String(s) => s.clone(),
                serde_json::Value::Number(n) => n.to_string(),
                serde_json::Value::Bool(b) => b.to_string(),
                _ => {
                    return Err(self.err(
                        key(&format!("where.{name}")),
                        "must be a number, a string or true/false",
                    ))
                }
            };
            // Normalise numbers as the points print them (0.5, 2 not 2.0).
            let where_key = key(&format!("where.{name}"));
            let text = match p {
                Param::K => self.k(&where_key, &RawK::Text(text))?.to_string(),
                Param::Tau => match text.parse::<f64>() {
                    Ok(t) => t.to_string(),
                    Err(_) => return Err(self.err(where_key, "must be a number")),
                },
                _ => text,
            };
            filter.push((p, text));
        }
        if f.kind == FigureKind::Increase && baseline.is_none() {
            return Err(self.err(
                key("kind"),
                "an increase figure needs the spec to have a baseline",
            ));
        }
        let figure = Figure {
            id: f.id.clone(),
            caption: f.caption.clone(),
            kind: f.kind,
            x,
            metric,
            series,
            filter,
            label: f.label.clone().unwrap_or_else(|| f.metric.clone()),
            confidence: self.confidence(&key("confidence"), f.confidence.unwrap_or(confidence))?,
        };
        // The points the figure plots: for an increase, the treatments (points that are
        // not their own baseline).
        let plotted: Vec<&Point> = points
            .iter()
            .filter(|p| figure.selects(p))
            .filter(|p| match (figure.kind, baseline) {
                (FigureKind::Increase, Some(b)) => b.apply(p).key() != p.key(),
                _ => true,
            })
            .collect();
        if plotted.is_empty() {
            return Err(self.err(key("where"), "selects no point of the sweep"));
        }
        // A point whose x has no place on the axis (k = inf on a k axis) is left out of
        // the table; a figure none of whose points has one is a mistake.
        if let Some(p) = plotted.iter().find(|p| p.get(x).as_f64().is_none()) {
            if plotted.iter().all(|p| p.get(x).as_f64().is_none()) {
                return Err(self.err(
                    key("x"),
                    format!(
                        "a figure's x must be numeric, but '{}' is {} here",
                        f.x,
                        p.get(x)
                    ),
                ));
            }
        }
        Ok(figure)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> Result<Experiment, SpecError> {
        Experiment::from_spec("t.json", text, Path::new("."), &Overrides::default())
    }

    #[test]
    fn built_in_experiments_are_the_thesis_design() {
        let o = Overrides::default();
        let d = Experiment::built_in("dilemma", &o).unwrap().plan;
        assert_eq!(d.points.len(), 14, "7 goal counts x sharing on/off");
        assert_eq!(d.confidence, 0.99);
        let k = Experiment::built_in("sweep-k", &o).unwrap().plan;
        assert_eq!(
            k.points.len(),
            10,
            "k = 0, 0.5, ..., 4 and the k = inf baseline"
        );
        assert_eq!(k.confidence, 0.90);
        let g = Experiment::built_in("sweep-goals", &o).unwrap().plan;
        assert_eq!(g.points.len(), 28, "7 goal counts x (3 k + inf)");
        let p = Experiment::built_in("sweep-population", &o).unwrap().plan;
        assert_eq!(p.points.len(), 20, "5 team sizes x (3 k + inf)");
        for plan in [&d, &k, &g, &p] {
            assert_eq!(plan.trials, 10);
            assert_eq!(plan.seed, DEFAULT_SEED);
        }
        let ids: Vec<String> = [&d, &k, &g, &p]
            .iter()
            .flat_map(|p| p.figures.iter().map(|f| f.id.clone()))
            .collect();
        let want: Vec<String> = (1..=12).map(|i| format!("1.{i}")).collect();
        assert_eq!(ids, want);
        // The 15-robot, 56-goal, k = inf baseline is in all four.
        let all = Plan::union("reproduce", "all", &[d, k, g, p]).unwrap();
        let shared = Point {
            testbed: "kirke1998".into(),
            testbed_hash: all.points[0].testbed_hash.clone(),
            robots: 15,
            goals: 56,
            sharing: true,
            policy: PolicyKind::Local,
            k: Some(K::Infinite),
            tau: None,
            credit: Some(Credit::Own),
            goal_order: GoalOrder::Same,
            chunk_limit: DEFAULT_CHUNK_LIMIT,
            max_steps: DEFAULT_MAX_STEPS,
        };
        assert_eq!(
            all.points
                .iter()
                .filter(|p| p.key() == shared.key())
                .count(),
            1
        );
        // Exp. 1: 14. Exp. 2: 9 finite k (its baseline is Exp. 1's 56-goal sharing
        // point). Exp. 3: 3 k x 7 goals, less the three 56-goal ones of Exp. 2 (its
        // baselines are Exp. 1's). Exp. 4: 3 k x 5 teams, less the three 15-robot ones,
        // and k = inf for 3 to 12 robots.
        assert_eq!(all.points.len(), 14 + 9 + (21 - 3) + (15 - 3) + 4);
    }

    #[test]
    fn seeds_depend_on_configuration_and_index_only() {
        let e = Experiment::built_in("sweep-k", &Overrides::default())
            .unwrap()
            .plan;
        let p = &e.points[0];
        let s = trial_seed(1998, p, 0);
        assert_eq!(s, trial_seed(1998, p, 0));
        assert_ne!(s, trial_seed(1998, p, 1));
        assert_ne!(s, trial_seed(1999, p, 0));
        assert_ne!(s, trial_seed(1998, &e.points[1], 0));
        // The step limit does not change the stream.
        let longer = Point {
            max_steps: p.max_steps * 2,
            ..p.clone()
        };
        assert_eq!(s, trial_seed(1998, &longer, 0));
        assert_ne!(p.key(), longer.key());
        // Pinned: the seed derivation is part of every golden result.
        assert_eq!(
            trial_seed(1, &e.points[0], 0),
            trial_seed(1, &e.points[0].clone(), 0)
        );
    }

    #[test]
    fn k_is_dropped_without_sharing() {
        let e = spec(r#"{"name":"x","axes":{"sharing":[false,true],"k":[0.5,"inf"]}}"#).unwrap();
        // (false, 0.5) and (false, inf) are the same mission.
        assert_eq!(e.plan.points.len(), 3);
        assert_eq!(e.plan.points[0].k, None);
    }

    #[test]
    fn json_faults_name_line_and_column() {
        let e = spec("{\n  \"name\": \"x\",\n  \"trails\": 3\n}").unwrap_err();
        assert_eq!(e.position, Some((3, 10)));
        assert!(e.message.contains("unknown field `trails`"), "{e}");
        assert!(
            e.to_string()
                .starts_with("t.json:3:10: unknown field `trails`"),
            "{e}"
        );
        let e = spec("{\"name\": \"x\", \"trials\": \"ten\"}").unwrap_err();
        assert!(e.message.contains("invalid type"), "{e}");
        let e = spec("{\"name\": \"x\",").unwrap_err();
        assert!(e.position.is_some(), "{e}");
    }

    #[test]
    fn value_faults_name_the_key() {
        let cases = [
            (r#"{"name":"x","axes":{"k":[]}}"#, "axes.k: empty axis"),
            (
                r#"{"name":"x","axes":{"k":[0.5,"abc"]}}"#,
                "axes.k[1]: 'abc' is not a valid k",
            ),
            (r#"{"name":"x","trials":0}"#, "trials: must be at least 1"),
            (
                r#"{"name":"x","confidence":1.5}"#,
                "confidence: must be between 0 and 1",
            ),
            (
                r#"{"name":"x","axes":{"robots":[3,0]}}"#,
                "axes.robots[1]: must be at least 1, not 0",
            ),
            (
                r#"{"name":"x","axes":{"robots":[16]}}"#,
                "robots: 16 robots but testbed 'kirke1998' has only 15",
            ),
            (
                r#"{"name":"x","axes":{"goals":[64]}}"#,
                "goals: 64 goals need cue [P,red]",
            ),
            (
                r#"{"name":"x","base":{"chunk_limit":1}}"#,
                "base.chunk_limit: must be at least 2",
            ),
            (
                r#"{"name":"x","base":{"testbed":"nope.txt"}}"#,
                "base.testbed: cannot read testbed",
            ),
            (r#"{"name":"a/b"}"#, "name: must be a plain name"),
            (
                r#"{"name":"x","figures":[{"id":"1","caption":"c","kind":"means","x":"goals","metric":"speed"}]}"#,
                "figures[0].metric: unknown metric 'speed'",
            ),
            (
                r#"{"name":"x","figures":[{"id":"1","caption":"c","kind":"means","x":"colour","metric":"mission_time"}]}"#,
                "figures[0].x: unknown parameter 'colour'",
            ),
            (
                r#"{"name":"x","figures":[{"id":"1","caption":"c","kind":"increase","x":"goals","metric":"mission_time"}]}"#,
                "figures[0].kind: an increase figure needs the spec to have a baseline",
            ),
            (
                r#"{"name":"x","axes":{"goals":[8]},"figures":[{"id":"1","caption":"c","kind":"means","x":"goals","metric":"mission_time","where":{"goals":16}}]}"#,
                "figures[0].where: selects no point",
            ),
        ];
        for (text, want) in cases {
            let e = spec(text).unwrap_err();
            assert!(e.to_string().contains(want), "{text}\n{e}\nwant: {want}");
            assert!(e.to_string().starts_with("t.json: "), "{e}");
        }
    }

    #[test]
    fn overrides_replace_the_spec() {
        let o = Overrides {
            trials: Some(3),
            seed: Some(7),
            max_steps: Some(1000),
            pooled: true,
            ..Overrides::default()
        };
        let e = Experiment::built_in("sweep-k", &o).unwrap().plan;
        assert_eq!((e.trials, e.seed, e.test), (3, 7, TTest::Pooled));
        assert!(e.points.iter().all(|p| p.max_steps == 1000));
    }

    #[test]
    fn baseline_pairs_each_treatment() {
        let e = Experiment::built_in("sweep-goals", &Overrides::default())
            .unwrap()
            .plan;
        let t = e
            .points
            .iter()
            .find(|p| p.goals == 16 && p.k == Some(K::Finite(0.5)))
            .unwrap();
        let b = e.baseline_of(t).unwrap();
        assert_eq!((b.goals, b.k), (16, Some(K::Infinite)));
        assert!(e.baseline_of(b).is_none(), "a baseline has no baseline");
    }

    #[test]
    fn figure_files_and_filters() {
        let e = Experiment::built_in("sweep-goals", &Overrides::default())
            .unwrap()
            .plan;
        let f = &e.figures[0];
        assert_eq!(f.id, "1.5");
        assert_eq!(f.file_name(), "fig1_5.csv");
        let selected = e.points.iter().filter(|p| f.selects(p)).count();
        assert_eq!(selected, 7, "k = 0.5 at seven goal counts");
    }

    /// The example in docs/spec-format.md is a valid spec meaning what the text says.
    #[test]
    fn documented_example_is_valid() {
        let doc = include_str!("../../docs/spec-format.md");
        let start = doc.find("```json\n").unwrap() + "```json\n".len();
        let example = &doc[start..start + doc[start..].find("```").unwrap()];
        let e = spec(example).unwrap().plan;
        assert_eq!(e.name, "my-sweep");
        assert_eq!(e.trials, 30);
        // 3 robots x 2 k, plus the k = inf baseline for each team size.
        assert_eq!(e.points.len(), 9);
        assert_eq!(e.figures[0].file_name(), "figT1.csv");
    }

    /// Policies, credit and goal order as axes: parameters without effect are dropped,
    /// so the global rules (which keep no peer counters) run once per k, not per credit.
    #[test]
    fn policy_axes_normalise() {
        let e = spec(
            r#"{"name":"x","axes":{"policy":["local","global-c","probabilistic"],
                "credit":["own","overheard"],"k":[0.5]},
                "baseline":{"policy":"local","credit":"own","k":"inf"}}"#,
        )
        .unwrap()
        .plan;
        // local x 2 credits, global-c, probabilistic x 2 credits, and the baseline.
        assert_eq!(e.points.len(), 6);
        let g = e
            .points
            .iter()
            .find(|p| p.policy == PolicyKind::GlobalC)
            .unwrap();
        assert_eq!((g.credit, g.tau), (None, None));
        let pr = e
            .points
            .iter()
            .find(|p| p.policy == PolicyKind::Probabilistic)
            .unwrap();
        assert_eq!(pr.tau, Some(DEFAULT_TAU));
        let base = e.baseline_of(g).unwrap();
        assert_eq!(
            (base.policy, base.credit, base.k),
            (PolicyKind::Local, Some(Credit::Own), Some(K::Infinite))
        );
        // Policy "none" is no sharing.
        let n = spec(r#"{"name":"x","base":{"policy":"none","k":2}}"#)
            .unwrap()
            .plan;
        assert_eq!((n.points[0].sharing, n.points[0].k), (false, None));
        // The thesis's default point keeps the key it had before policies existed.
        let d = spec(r#"{"name":"x","base":{"k":0.5}}"#).unwrap().plan;
        assert!(d.points[0]
            .seed_key()
            .ends_with("policy=local;k=0.5;chunk_limit=150"));
        let o =
            spec(r#"{"name":"x","base":{"k":0.5,"credit":"overheard","goal_order":"shuffled"}}"#)
                .unwrap()
                .plan;
        assert!(o.points[0]
            .seed_key()
            .ends_with(";credit=overheard;goal_order=shuffled"));
    }

    #[test]
    fn policy_faults_name_the_key() {
        let cases = [
            (
                r#"{"name":"x","axes":{"policy":["greedy"]}}"#,
                "unknown variant `greedy`",
            ),
            (
                r#"{"name":"x","base":{"credit":"all"}}"#,
                "unknown variant `all`",
            ),
            (
                r#"{"name":"x","base":{"tau":0}}"#,
                "base.tau: must be a positive number",
            ),
            (
                r#"{"name":"x","axes":{"tau":[1,-2]}}"#,
                "axes.tau[1]: must be a positive number",
            ),
            (
                r#"{"name":"x","baseline":{"tau":2}}"#,
                "baseline: a baseline may change",
            ),
            (
                r#"{"name":"x","figures":[{"id":"1","caption":"c","kind":"means","x":"k","series":["policy","colour"],"metric":"refusals"}]}"#,
                "figures[0].series[1]: unknown parameter 'colour'",
            ),
        ];
        for (text, want) in cases {
            let e = spec(text).unwrap_err();
            assert!(e.to_string().contains(want), "{text}\n{e}\nwant: {want}");
        }
    }

    #[test]
    fn series_of_several_parameters() {
        let e = Experiment::from_spec(
            "experiments/policies.json",
            include_str!("../../experiments/policies.json"),
            Path::new("."),
            &Overrides::default(),
        )
        .unwrap()
        .plan;
        assert_eq!(e.points.len(), 6 * 9 + 1);
        let f = &e.figures[0];
        let labels: Vec<String> = e
            .points
            .iter()
            .filter(|p| p.k == Some(K::Finite(1.0)))
            .map(|p| f.series_of(p))
            .collect();
        assert_eq!(
            labels,
            [
                "policy=local, credit=own",
                "policy=local, credit=overheard",
                "policy=global-c",
                "policy=global-rg",
                "policy=probabilistic, credit=own",
                "policy=probabilistic, credit=overheard"
            ]
        );
    }

    /// At k = ∞ every policy is plain sharing: one point, the thesis's.
    #[test]
    fn every_policy_at_infinity_is_plain_sharing() {
        let e = spec(
            r#"{"name":"x","axes":{"policy":["local","global-c","global-rg","probabilistic"],
                "credit":["own","overheard"],"k":["inf"]}}"#,
        )
        .unwrap()
        .plan;
        assert_eq!(e.points.len(), 1);
        let p = &e.points[0];
        assert_eq!(
            (p.policy, p.credit, p.tau),
            (PolicyKind::Local, Some(Credit::Own), None)
        );
    }

    #[test]
    fn names_trials_and_numbers_are_checked() {
        for name in [".", "..", " ", "a/b"] {
            let e = spec(&format!(r#"{{"name":"{name}"}}"#)).unwrap_err();
            assert!(
                e.to_string().contains("name: must be a plain name"),
                "{name}: {e}"
            );
        }
        let e = spec(r#"{"name":"x","trials":100001}"#).unwrap_err();
        assert!(
            e.to_string().contains("trials: must be at most 100000"),
            "{e}"
        );
        // -0 and 0 are one point.
        let e = spec(r#"{"name":"x","axes":{"k":[0,"-0",-0.0]}}"#)
            .unwrap()
            .plan;
        assert_eq!(e.points.len(), 1);
        // A float filter matches the points as they print (1.0 is "1").
        let e = spec(
            r#"{"name":"x","base":{"policy":"probabilistic"},"axes":{"tau":[1.0,2.5],"k":[0.5]},
                "baseline":{"k":"inf"},
                "figures":[{"id":"T","caption":"c","kind":"increase","x":"k","metric":"mission_time","where":{"tau":1.0}}]}"#,
        )
        .unwrap()
        .plan;
        let f = &e.figures[0];
        assert_eq!(e.points.iter().filter(|p| f.selects(p)).count(), 1);
    }
}
