//! The mission's parameters, declared once: the table every view of a point (the point, a trial row, a `points.csv` row, a spec's keys and axes, a baseline, the `run` flags) is generated from.
//!
//! [`mission_params!`] holds one entry per parameter, in the column order of
//! `trials.csv`. It passes the whole table to a macro of the caller's (a "view"), which
//! writes its struct or its code from it. An entry says:
//!
//! - the field of [`Point`] and its type (with a companion field, for the testbed's
//!   hash), its doc and serde attributes, and its value when nothing sets it;
//! - `param`: its [`Param`] variant, its axis label and `nest`, its place in the nesting
//!   of a sweep's axes (lower varies slower);
//! - `spec`: the type a spec writes it as and how the value becomes the point's: `into`
//!   (as it is), or `with(rule)`, a check of the spec validator's that names the key;
//!   `baseline`: whether a spec's `baseline` may change it;
//! - `seed`: how it enters a trial's seed key: `fixed` (the thesis's parameters, in the
//!   frozen prefix of [`Point::seed_key`]), `unseeded` (the step limit), or
//!   `option("noun")`: `;name=value` only when it differs from its default, so adding
//!   an option keeps every existing seed; the noun names it when `run` prints it;
//! - `flag`: the `run` flag (its help, clap attributes, name and type) and how its value
//!   becomes the point's: `into` or `with(rule)`, a function of the command line's.

use serde::{Deserialize, Serialize};

pub use crate::experiments::values::{IsDefault, ParamType, ParamValue};

use crate::model::mission::{ExchangeOptions, MissionConfig};
use crate::model::policy::{check_counter_prior, Policy, DEFAULT_TAU, K};

/// The table of the mission's parameters (see the module's documentation). `mission_params!(view
/// args)` expands to `view! { (args) entries }`.
macro_rules! mission_params {
    ($view:ident $($args:tt)*) => {
        $view! { ($($args)*)
            /// The testbed, by its name.
            testbed: String, testbed_hash: String {
                default: String::new(),
                param: Testbed, "testbed", nest 10,
                spec: String => with(testbed), baseline: no,
                seed: fixed,
                flag: /// Testbed file (default: the thesis's 93x33 testbed, built in).
                    #[arg(long, value_name = "FILE")]
                    testbed: Option<std::path::PathBuf> => with(testbed),
            }
            robots: usize {
                default: 15,
                param: Robots, "robots in the team", nest 20,
                spec: u64 => with(robots), baseline: yes,
                seed: fixed,
                flag: /// Number of robots; they take the testbed's start cells as --start-cells says.
                    #[arg(long, default_value_t = 15, value_name = "N")]
                    robots: usize => into,
            }
            goals: usize {
                default: 56,
                param: Goals, "goals per robot", nest 30,
                spec: u64 => with(goals), baseline: yes,
                seed: fixed,
                flag: /// Number of goals: the first N of the goal list (see --goal-list).
                    #[arg(long, default_value_t = 56, value_name = "N")]
                    goals: usize => into,
            }
            sharing: bool {
                default: true,
                param: Sharing, "route sharing", nest 70,
                spec: bool => into, baseline: yes,
                seed: fixed,
                flag: /// Turn all route exchange off (Experiment 1's baseline); the same as --policy none.
                    #[arg(long, conflicts_with_all = ["k", "policy", "credit", "tau"])]
                    no_sharing: bool => with(sharing),
            }
            /// The policy when sharing; `none` without.
            policy: $crate::model::policy::PolicyKind {
                default: $crate::model::policy::PolicyKind::Local,
                param: Policy, "co-operation policy", nest 80,
                spec: $crate::model::policy::PolicyKind => into, baseline: yes,
                seed: fixed,
                flag: /// The co-operation policy: local (the thesis's, §3.3.5), global-c or global-rg
                    /// (§3.1's global rules), probabilistic (§5.2), or none.
                    #[arg(long, default_value = "local", value_name = "NAME")]
                    policy: $crate::model::policy::PolicyKind => with(policy),
            }
            k: Option<$crate::model::policy::K> {
                default: Some($crate::model::policy::K::Infinite),
                param: K, "k (co-operation factor)", nest 110,
                spec: $crate::experiments::spec::RawK => with(k), baseline: yes,
                seed: fixed,
                flag: /// The co-operation factor k: any number, or 'inf' to always share (§3.3.5).
                    #[arg(long, default_value = "inf", value_name = "K|inf", allow_hyphen_values = true)]
                    k: $crate::model::policy::K => into,
            }
            tau: Option<f64> {
                default: None,
                param: Tau, "tau of the probabilistic policy (routes)", nest 100,
                spec: f64 => with(tau), baseline: no,
                seed: fixed,
                flag: /// τ of the probabilistic policy, in routes: how sharply its help rises with k·c.
                    #[arg(long, default_value_t = $crate::model::policy::DEFAULT_TAU, value_name = "T")]
                    tau: f64 => into,
            }
            credit: Option<$crate::model::policy::Credit> {
                default: None,
                param: Credit, "credit rule", nest 90,
                spec: $crate::model::policy::Credit => into, baseline: yes,
                seed: option("credit"),
                flag: /// Who credits a robot that answers an RGC: own (the requester only) or overheard
                    /// (every robot that hears the rRGC).
                    #[arg(long, default_value = "own", value_name = "RULE")]
                    credit: $crate::model::policy::Credit => into,
            }
            goal_order: $crate::model::mission::GoalOrder {
                default: $crate::model::mission::GoalOrder::Same,
                param: GoalOrder, "goal order", nest 60,
                spec: $crate::model::mission::GoalOrder => into, baseline: no,
                seed: option("goal order"),
                flag: /// Each robot's goal order: same (every robot alike) or shuffled (each its own).
                    #[arg(long, default_value = "same", value_name = "ORDER")]
                    goal_order: $crate::model::mission::GoalOrder => into,
            }
            chunk_limit: usize {
                default: $crate::model::mission::DEFAULT_CHUNK_LIMIT,
                param: ChunkLimit, "chunk limit M (SAPs)", nest 40,
                spec: u64 => with(chunk_limit), baseline: yes,
                seed: fixed,
                flag: /// M, the most sensory-action pairs a chunk holds, head included (§3.3.2.1).
                    #[arg(long, default_value_t = $crate::model::mission::DEFAULT_CHUNK_LIMIT, value_name = "M")]
                    chunk_limit: usize => into,
            }
            max_steps: u64 {
                default: $crate::model::mission::DEFAULT_MAX_STEPS,
                param: MaxSteps, "step limit", nest 50,
                spec: u64 => into, baseline: no,
                seed: unseeded,
                flag: /// Stop after this many steps and report the mission as censored.
                    #[arg(long, default_value_t = $crate::model::mission::DEFAULT_MAX_STEPS, value_name = "N")]
                    max_steps: u64 => into,
            }
            // The options of the exchange (§3.3.3 to §3.3.5, issue 10): each default the
            // literal rule, `None` where it has no effect (see `Point::normalised`).
            /// Which goal an RGC asks about.
            #[serde(default)]
            rgc_goal: Option<$crate::model::mission::RgcGoal> {
                default: None,
                param: RgcGoal, "goal an RGC asks about", nest 71,
                spec: $crate::model::mission::RgcGoal => into, baseline: yes,
                seed: option("RGC goal"),
                flag: /// Which goal an RGC asks about: first (the first in the list, §3.3.4.1), newest
                    /// (the latest still listed) or unknown (the first with no route or offered head known).
                    #[arg(long, default_value = "first", value_name = "RULE")]
                    rgc_goal: $crate::model::mission::RgcGoal => into,
            }
            /// At which arrivals an RGC may be sent.
            #[serde(default)]
            rgc_when: Option<$crate::model::mission::RgcWhen> {
                default: None,
                param: RgcWhen, "when an RGC is sent", nest 72,
                spec: $crate::model::mission::RgcWhen => into, baseline: yes,
                seed: option("RGC timing"),
                flag: /// When a robot sends an RGC: at every arrival at a cue (every) or only at a cue
                    /// other than the one it last arrived at (new-cue).
                    #[arg(long, default_value = "every", value_name = "RULE")]
                    rgc_when: $crate::model::mission::RgcWhen => into,
            }
            /// Which own route spares the RGC.
            #[serde(default)]
            own_route: Option<$crate::model::mission::OwnRoute> {
                default: None,
                param: OwnRoute, "own route that spares an RGC", nest 73,
                spec: $crate::model::mission::OwnRoute => into, baseline: yes,
                seed: option("own route"),
                flag: /// A robot does not ask when it has its own route from here to any goal (any), or
                    /// only to the goal it would ask about (asked, §3.3.4.1's "relevant chunks").
                    #[arg(long, default_value = "any", value_name = "RULE")]
                    own_route: $crate::model::mission::OwnRoute => into,
            }
            /// What earns a peer a credit.
            #[serde(default)]
            credit_for: Option<$crate::model::mission::CreditFor> {
                default: None,
                param: CreditFor, "what earns a credit", nest 91,
                spec: $crate::model::mission::CreditFor => into, baseline: yes,
                seed: option("credit basis"),
                flag: /// What earns c[j][i] += 1: an RGC of j's that i answers (answer, §3.3.5), a route j
                    /// receives from i (route, §3.1), or each rRGC (offer).
                    #[arg(long, default_value = "answer", value_name = "RULE")]
                    credit_for: $crate::model::mission::CreditFor => into,
            }
            /// Whether robots that have finished their goals answer RGCs.
            #[serde(default)]
            finished_answer: Option<$crate::model::mission::FinishedAnswer> {
                default: None,
                param: FinishedAnswer, "finished robots answer", nest 74,
                spec: $crate::model::mission::FinishedAnswer => into, baseline: yes,
                seed: option("answering when finished"),
                flag: /// Whether robots that have achieved all their goals still answer RGCs (yes) or stay
                    /// silent (no).
                    #[arg(long, default_value = "yes", value_name = "RULE")]
                    finished_answer: $crate::model::mission::FinishedAnswer => into,
            }
            /// What becomes of an offered head that is already a goal.
            #[serde(default)]
            known_offer: Option<$crate::model::mission::KnownOffer> {
                default: None,
                param: KnownOffer, "offered head already a goal", nest 75,
                spec: $crate::model::mission::KnownOffer => into, baseline: yes,
                seed: option("known offers"),
                flag: /// An offered head that is already a goal is dropped (drop), or remembered with its
                    /// offerer so that reaching it sends the CM (remember, §3.3.4.1).
                    #[arg(long, default_value = "drop", value_name = "RULE")]
                    known_offer: $crate::model::mission::KnownOffer => into,
            }
            /// When goal generation runs.
            #[serde(default)]
            regenerate: Option<$crate::model::mission::Regenerate> {
                default: None,
                param: Regenerate, "when goal generation runs", nest 76,
                spec: $crate::model::mission::Regenerate => into, baseline: yes,
                seed: option("goal regeneration"),
                flag: /// Goal generation only when a goal is added (add, §3.3.3), or also when a robot
                    /// learns or receives a route ending in one of its goals (learn).
                    #[arg(long, default_value = "add", value_name = "RULE")]
                    regenerate: $crate::model::mission::Regenerate => into,
            }
            // The options of §3.3.2, §4.1 and §4.2.3 (issue 10), each default today's rule.
            /// After a mismatch: babble (§3.3.2's rule) or follow (its worked example).
            #[serde(default)]
            mismatch: $crate::model::memory::Mismatch {
                default: $crate::model::memory::Mismatch::Babble,
                param: Mismatch, "after a mismatch", nest 61,
                spec: $crate::model::memory::Mismatch => into, baseline: yes,
                seed: option("on mismatch"),
                flag: /// After a mismatch a replaying robot babbles for the rest of the chunk (babble,
                    /// §3.3.2's rule) or goes on recalling the stored actions (follow, its worked example).
                    #[arg(long, default_value = "babble", value_name = "RULE")]
                    mismatch: $crate::model::memory::Mismatch => into,
            }
            /// Facing an obstacle or a cue: retry (forward still drawn) or cease.
            #[serde(default)]
            blocked: $crate::model::robot::Blocked {
                default: $crate::model::robot::Blocked::Retry,
                param: Blocked, "facing an obstacle", nest 63,
                spec: $crate::model::robot::Blocked => into, baseline: yes,
                seed: option("when blocked"),
                flag: /// A babbling robot facing an obstacle or a cue still draws forward (retry) or
                    /// draws among the other actions until its pose changes (cease, §3.3.2).
                    #[arg(long, default_value = "retry", value_name = "RULE")]
                    blocked: $crate::model::robot::Blocked => into,
            }
            /// A smaller team's start cells: the first in reading order, or spread.
            #[serde(default)]
            start_cells: $crate::model::mission::StartCells {
                default: $crate::model::mission::StartCells::First,
                param: StartCells, "start cells", nest 65,
                spec: $crate::model::mission::StartCells => into, baseline: yes,
                seed: option("start cells"),
                flag: /// A team smaller than the start line takes its first cells in reading order
                    /// (first) or cells spread evenly along it (spread).
                    #[arg(long, default_value = "first", value_name = "RULE")]
                    start_cells: $crate::model::mission::StartCells => into,
            }
            /// The goals' order: letter by letter, or colour by colour.
            #[serde(default)]
            goal_list: $crate::model::mission::GoalSequence {
                default: $crate::model::mission::GoalSequence::Letters,
                param: GoalList, "goal list", nest 67,
                spec: $crate::model::mission::GoalSequence => into, baseline: yes,
                seed: option("goal list"),
                flag: /// The goals listed letter by letter, [A,red], [A,green], ... (letters), or colour
                    /// by colour, [A,red], [B,red], ... (colours, §4.2.3).
                    #[arg(long, default_value = "letters", value_name = "RULE")]
                    goal_list: $crate::model::mission::GoalSequence => into,
            }
            /// The value every peer counter starts at (beyond the thesis); 0 where no
            /// counter decides (without peer counters, or at k = ∞).
            #[serde(default)]
            counter_prior: f64 {
                default: 0.0,
                param: CounterPrior, "counter prior (routes)", nest 93,
                spec: f64 => with(counter_prior), baseline: yes,
                seed: option("counter prior"),
                flag: /// The value every peer counter c[j][i] starts at (§3.3.5: 0); beyond the thesis.
                    #[arg(long, default_value_t = 0.0, value_name = "X", allow_hyphen_values = true,
                          value_parser = $crate::experiments::params::counter_prior_flag)]
                    counter_prior: f64 => into,
            }
            // Faults, the alarm and the downgrade (§5.2, issue 22; docs/MODEL.md, "Faults,
            // the utility alarm and the downgrade"): unseeded, so a fault leaves the
            // mission's own draws as they were; `None` in a sweep that names none of
            // them, whose files then have none of their columns.
            /// The faults, each ROBOT:KIND:SEVERITY@STEP; `none` for none.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            faults: Option<$crate::model::mission::FaultList> {
                default: None,
                param: Faults, "faults", nest 120,
                spec: Vec<$crate::model::mission::Fault> => with(faults), baseline: no,
                seed: unseeded,
                flag: /// A fault, ROBOT:KIND[:SEVERITY][@STEP]: robot ROBOT (from 0) has KIND (slow-motor, broken-motor,
                    /// broken-transmitter, damaged-memory or damaged-sensor) of SEVERITY (a probability, default 1)
                    /// from step STEP on (default 0). Repeatable.
                    #[arg(long = "fault", value_name = "ROBOT:KIND[:SEVERITY][@STEP]")]
                    fault: Vec<$crate::model::mission::Fault> => with(fault_flags),
            }
            /// The alarm's θ on relative utility; 0, no alarm.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            alarm: Option<f64> {
                default: None,
                param: Alarm, "alarm threshold (relative utility)", nest 121,
                spec: f64 => with(alarm), baseline: no,
                seed: unseeded,
                flag: /// Alarm on a robot whose relative utility (its peers' mean counter of it over the team's mean, §5.2)
                    /// stays below THETA for --alarm-window checks; 0, no alarm.
                    #[arg(long, value_name = "THETA", allow_hyphen_values = true,
                          value_parser = $crate::experiments::faults::alarm_flag)]
                    alarm: Option<f64> => into,
            }
            /// Checks in a row below θ that raise an alarm.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            alarm_window: Option<u64> {
                default: None,
                param: AlarmWindow, "alarm window (checks)", nest 122,
                spec: u64 => with(alarm_window), baseline: no,
                seed: unseeded,
                flag: /// Checks in a row (one every 100 steps) below THETA that raise an alarm [default: 10].
                    #[arg(long, value_name = "W", value_parser = clap::value_parser!(u64).range(1..u64::from(u32::MAX)))]
                    alarm_window: Option<u64> => into,
            }
            /// Steps before the alarm's checks count.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            alarm_warmup: Option<u64> {
                default: None,
                param: AlarmWarmup, "alarm warm-up (steps)", nest 123,
                spec: u64 => into, baseline: no,
                seed: unseeded,
                flag: /// Steps before the alarm's first check counts [default: 5000].
                    #[arg(long, value_name = "STEPS")]
                    alarm_warmup: Option<u64> => into,
            }
            /// Credits a robot takes off a peer whose route proved incorrect.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            downgrade: Option<u64> {
                default: None,
                param: Downgrade, "downgrade D (credits)", nest 124,
                spec: u64 => with(downgrade), baseline: no,
                seed: unseeded,
                flag: /// Credits a robot takes off its count of a peer whose route proved incorrect (a mismatch on
                    /// replaying it), never below 0; 0, the thesis's rule [default: 0].
                    #[arg(long, value_name = "D", value_parser = clap::value_parser!(u64).range(..u64::from(u32::MAX)))]
                    downgrade: Option<u64> => into,
            }
            // Directed search (§5.2, issue 23; docs/MODEL.md, "Directed search"):
            // unseeded, so a directed point runs its random twin's seeds; `None` in a
            // sweep that names neither, whose files then have neither column.
            /// How a robot with nothing to recall moves: random (motor babble) or directed.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            search: Option<$crate::model::exploration::Exploration> {
                default: None,
                param: Search, "search", nest 130,
                spec: $crate::model::exploration::Exploration => into, baseline: no,
                seed: unseeded,
                flag: /// How a robot with nothing to recall moves: random (motor babble, §3.3.2) or
                    /// directed (towards a goal in view within --sense-radius, §5.2) [default: random].
                    #[arg(long, value_name = "SEARCH")]
                    search: Option<$crate::model::exploration::Exploration> => into,
            }
            /// How far a directed robot sees, in cells; 0 under random search.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            sense_radius: Option<u64> {
                default: None,
                param: SenseRadius, "sense radius (cells)", nest 131,
                spec: u64 => with(sense_radius), baseline: no,
                seed: unseeded,
                flag: /// How far, in cells, a directed robot sees along its four lines of sight (at
                    /// least 1) [default: 10].
                    #[arg(long, value_name = "R", requires = "search",
                          value_parser = $crate::experiments::directed::sense_radius_flag)]
                    sense_radius: Option<u64> => into,
            }
            // Task co-operation (§5.2's RTC, issue 23; docs/MODEL.md, "Task co-operation"):
            // unseeded, so an RTC point runs its twin's seeds; `None` in a sweep that
            // names no RTC rule, whose files then have no RTC column.
            /// Whether robots hand each other goals by RTC, and by which rule a peer accepts.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            rtc: Option<$crate::model::mission::Rtc> {
                default: None,
                param: Rtc, "RTC rule", nest 132,
                spec: $crate::model::mission::Rtc => into, baseline: yes,
                seed: unseeded,
                flag: /// Task co-operation (§5.2's RTC): off, helpful (a peer takes on a goal when
                    /// k·c reaches its mean) or hierarchy (when c is twice its mean) [default: off].
                    #[arg(long, value_name = "RULE")]
                    rtc: Option<$crate::model::mission::Rtc> => into,
            }
            // Worlds that change (§2, §5.1, issue 22 item 4; docs/MODEL.md, "Worlds that
            // change"): unseeded, as a change draws nothing, so a point with changes runs
            // its unchanged twin's seeds; `None` in a sweep that names none, whose files
            // then have no `changes` column.
            /// The changes of the world, each @STEP then +X,Y,WxH made obstacle and -X,Y,WxH made free.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            changes: Option<$crate::model::testbed::Changes> {
                default: None,
                param: Changes, "changes of the world", nest 140,
                spec: Vec<$crate::model::testbed::Change> => with(changes), baseline: no,
                seed: unseeded,
                flag: /// A JSON file holding the changes of the world: a list of {step, obstacle, free}, each
                    /// rectangle {x, y, width, height} (docs/spec-format.md, "Changes of the world").
                    #[arg(long, value_name = "FILE",
                          value_parser = $crate::experiments::changes::changes_file)]
                    changes: Option<$crate::model::testbed::Changes> => into,
            }
        }
    };
}
pub(crate) use mission_params;

/// Sets `$p.$field` from a value by an entry's `into` or `with(rule)`: `into` takes the
/// value as it is; `with(rule)` calls `$ctx.rule(key, value, point)` (the spec's
/// validator, which returns a `Result`) or `rule(ctx, value, point)` (a flag's).
macro_rules! set_param {
    (method $ctx:expr, $key:expr, $v:expr, $p:expr, $field:ident, into) => {{
        // A value taken as it is needs neither the validator nor its key.
        let _ = (&$ctx, $key);
        #[allow(clippy::useless_conversion)]
        let value = ::std::convert::From::from($v.clone());
        $p.$field = value;
    }};
    (method $ctx:expr, $key:expr, $v:expr, $p:expr, $field:ident, with($rule:ident)) => {
        $ctx.$rule($key, $v, $p)?
    };
    (function $ctx:expr, $v:expr, $p:expr, $field:ident, into) => {{
        #[allow(clippy::useless_conversion)]
        let value = ::std::convert::From::from($v.clone());
        $p.$field = value;
    }};
    (function $ctx:expr, $v:expr, $p:expr, $field:ident, with($rule:ident)) => {
        $rule($ctx, $v, $p)
    };
}
pub(crate) use set_param;

/// The point's own view of the table: [`Point`], [`Param`], [`PointId`] and the
/// options.
macro_rules! point_view {
    (() $(
        $(#[$doc:meta])*
        $field:ident : $ty:ty $(, $comp:ident : $cty:ty)? {
            default: $default:expr,
            param: $P:ident, $label:literal, nest $nest:literal,
            spec: $raw:ty => $how:ident $(($rule:ident))?, baseline: $bl:ident,
            seed: $seed:ident $(($noun:literal))?,
            flag: $(#[$fattr:meta])* $flag:ident : $fty:ty => $fhow:ident $(($frule:ident))?,
        }
    )*) => {
        /// One configuration of a sweep: everything a trial's mission needs but its seed.
        /// Parameters that have no effect are `None` (k without sharing, τ outside the
        /// probabilistic policy, the credit option under the global rules), so equal
        /// missions have equal keys.
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub struct Point {
            $( $(#[$doc])* pub $field: $ty, $(
                /// FNV-1a 64 of the testbed file, hex: two testbeds with one name stay apart.
                pub $comp: $cty,
            )? )*
        }

        /// A parameter a point has, and an axis can vary.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
        #[serde(rename_all = "snake_case")]
        pub enum Param {
            $( $P, )*
        }

        impl Param {
            /// All parameters, in the order the axes of a sweep are nested (the first
            /// varies slowest).
            pub const ALL: [Param; [$(Param::$P),*].len()] = by_nest([$((Param::$P, $nest)),*]);

            /// The parameter's name: its spec key, its column and its point's field.
            pub const fn name(self) -> &'static str {
                match self { $( Param::$P => stringify!($field), )* }
            }

            /// An axis label for figures.
            pub fn label(self) -> &'static str {
                match self { $( Param::$P => $label, )* }
            }

            /// For an option, the noun `run` names it by ("credit" in "overheard
            /// credit").
            fn noun(self) -> Option<&'static str> {
                match self { $( Param::$P => noun!($seed $(($noun))?), )* }
            }
        }

        /// What makes two points the same configuration, typed and hashable: every
        /// parameter (the testbed by its hash, floats by their bits). On normalised
        /// points it is equal exactly when [`Point::key`] is.
        #[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct PointId {
            $( $field: key_type!($ty $(, $cty)?), )*
        }

        impl Point {
            /// The point's value of one parameter.
            pub fn get(&self, p: Param) -> ParamValue {
                match p { $( Param::$P => ParamType::value(&self.$field), )* }
            }

            /// The point's identity (see [`PointId`]).
            pub fn id(&self) -> PointId {
                PointId { $( $field: key_value!(self, $field $(, $comp)?), )* }
            }

            /// Every parameter at the value it has when nothing sets it: the thesis's
            /// Experiment 2, its testbed still to be set (a spec and `run` both set it).
            pub(crate) fn unset() -> Point {
                Point { $( $field: $default, $( $comp: <$cty>::default(), )? )* }
            }

            /// Sets this point's value of `p` to `from`'s.
            pub fn take(&mut self, from: &Point, p: Param) {
                match p { $( Param::$P => {
                    self.$field = from.$field.clone();
                    $( self.$comp = from.$comp.clone(); )?
                } )* }
            }

            /// Whether `p` is an option of the model (its seed key names it only off its
            /// default), as opposed to a parameter of the thesis's own design.
            pub fn is_option(p: Param) -> bool {
                match p { $( Param::$P => is_option!($seed), )* }
            }

            /// The options (see [`mission_params!`]) that differ from their default, in
            /// column order.
            pub fn options_set(&self) -> Vec<Param> {
                let mut set = Vec::new();
                $( option_set!(set, self, $field, $P, $seed); )*
                set
            }
        }
    };
}

/// The type of a parameter's part of [`PointId`]: its companion's, if it has one.
macro_rules! key_type {
    ($ty:ty) => {
        <$ty as ParamType>::Key
    };
    ($ty:ty, $cty:ty) => {
        <$cty as ParamType>::Key
    };
}

/// A parameter's part of [`PointId`].
macro_rules! key_value {
    ($p:ident, $field:ident) => {
        ParamType::key(&$p.$field)
    };
    ($p:ident, $field:ident, $comp:ident) => {
        ParamType::key(&$p.$comp)
    };
}

macro_rules! noun {
    (option($noun:literal)) => {
        Some($noun)
    };
    ($seed:ident) => {
        None
    };
}

macro_rules! is_option {
    (option) => {
        true
    };
    ($seed:ident) => {
        false
    };
}

macro_rules! option_set {
    ($set:ident, $p:ident, $field:ident, $P:ident, option) => {
        if !IsDefault::is_default(&$p.$field) {
            $set.push(Param::$P);
        }
    };
    ($set:ident, $p:ident, $field:ident, $P:ident, $seed:ident) => {};
}

mission_params!(point_view);

/// The parameters sorted by their `nest`, at compile time.
const fn by_nest<const N: usize>(a: [(Param, u32); N]) -> [Param; N] {
    crate::experiments::values::by_rank(a, Param::Testbed)
}

impl Param {
    /// The parameter named `s`.
    pub fn from_name(s: &str) -> Option<Param> {
        Param::ALL.into_iter().find(|p| p.name() == s)
    }
}

/// `--counter-prior`'s parser: the rule of [`check_counter_prior`], named by clap.
pub fn counter_prior_flag(s: &str) -> Result<f64, String> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number"))?;
    check_counter_prior(x)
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
            exchange: ExchangeOptions {
                rgc_goal: self.rgc_goal.unwrap_or_default(),
                rgc_when: self.rgc_when.unwrap_or_default(),
                own_route: self.own_route.unwrap_or_default(),
                credit_for: self.credit_for.unwrap_or_default(),
                finished_answer: self.finished_answer.unwrap_or_default(),
                known_offer: self.known_offer.unwrap_or_default(),
                regenerate: self.regenerate.unwrap_or_default(),
            },
            chunk_limit: self.chunk_limit,
            max_steps: self.max_steps,
            mismatch: self.mismatch,
            blocked: self.blocked,
            start_cells: self.start_cells,
            goal_list: self.goal_list,
            counter_prior: self.counter_prior,
            exploration: self.search.unwrap_or_default(),
            sense_radius: self.sense_radius.map_or(0, |r| r as u32),
            rtc: self.rtc.unwrap_or_default(),
        }
    }

    /// What makes two points the same configuration, as text: the seed key and the step
    /// limit. Plan fingerprints are made of it; [`Point::id`] is the same identity, typed.
    pub fn key(&self) -> String {
        format!(
            "{};max_steps={}{}{}{}{}",
            self.seed_key(),
            self.max_steps,
            self.fault_key(),
            self.search_key(),
            self.changes_key(),
            self.rtc
                .map_or(String::new(), |r| format!(";rtc={}", r.name()))
        )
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

    /// The options that differ from their default as `run` prints them: ", overheard
    /// credit".
    pub fn describe_options(&self) -> String {
        self.options_set()
            .into_iter()
            .map(|p| format!(", {} {}", self.get(p), p.noun().unwrap_or(p.name())))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::memory::Mismatch;
    use crate::model::mission::{
        CreditFor, GoalOrder, GoalSequence, OwnRoute, RgcGoal, RgcWhen, StartCells,
    };
    use crate::model::policy::{Credit, PolicyKind};
    use crate::model::robot::Blocked;

    #[test]
    fn params_are_named_as_their_fields_and_serde_names() {
        let names: Vec<&str> = Param::ALL.iter().map(|p| p.name()).collect();
        assert_eq!(
            names,
            [
                "testbed",
                "robots",
                "goals",
                "chunk_limit",
                "max_steps",
                "goal_order",
                "mismatch",
                "blocked",
                "start_cells",
                "goal_list",
                "sharing",
                "rgc_goal",
                "rgc_when",
                "own_route",
                "finished_answer",
                "known_offer",
                "regenerate",
                "policy",
                "credit",
                "credit_for",
                "counter_prior",
                "tau",
                "k",
                "faults",
                "alarm",
                "alarm_window",
                "alarm_warmup",
                "downgrade",
                "search",
                "sense_radius",
                "rtc",
                "changes"
            ],
            "the nesting of a sweep's axes, slowest first"
        );
        for p in Param::ALL {
            assert_eq!(
                serde_json::to_string(&p).unwrap(),
                format!("\"{}\"", p.name())
            );
            assert_eq!(Param::from_name(p.name()), Some(p));
        }
        // The point's fields, in the column order of trials.csv (the faults' only where
        // a point names them).
        let mut point = Point::unset();
        point.testbed_hash = "h".into();
        point.faults = Some(Default::default());
        point.fill_faults();
        point.search = Some(Default::default());
        point.fill_search();
        point.changes = Some(Default::default());
        point.rtc = Some(Default::default());
        let json = serde_json::to_value(&point).unwrap();
        let fields: Vec<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(|s| s.as_str())
            .collect();
        assert_eq!(fields.len(), Param::ALL.len() + 1);
        for p in Param::ALL {
            assert!(fields.contains(&p.name()), "{}", p.name());
        }
    }

    #[test]
    fn options_print_only_when_not_their_default() {
        let mut p = Point::unset().normalised();
        assert_eq!(p.describe_options(), "");
        p.credit = Some(Credit::Own);
        assert_eq!(p.describe_options(), "");
        p.credit = Some(Credit::Overheard);
        p.goal_order = GoalOrder::Shuffled;
        assert_eq!(
            p.describe_options(),
            ", overheard credit, shuffled goal order"
        );
        p.rgc_when = Some(RgcWhen::NewCue);
        p.credit_for = Some(CreditFor::Route);
        assert!(p
            .describe_options()
            .ends_with(", new-cue RGC timing, route credit basis"));
    }

    /// The options of the exchange are `None` where they change nothing, and the
    /// default where they do, so equal missions have equal keys.
    #[test]
    fn options_are_none_where_they_have_no_effect() {
        let mut p = Point::unset();
        p.k = Some(K::Finite(0.5));
        let shared = p.clone().normalised();
        assert_eq!(shared.config().exchange, ExchangeOptions::default());
        assert_eq!(
            (shared.rgc_goal, shared.credit_for),
            (Some(RgcGoal::First), Some(CreditFor::Answer))
        );
        assert_eq!(shared.options_set(), []);
        // Under a global rule no peer counter is credited.
        p.policy = PolicyKind::GlobalC;
        p.credit_for = Some(CreditFor::Route);
        assert_eq!(p.clone().normalised().credit_for, None);
        // At k = inf a credit is never looked at.
        p.policy = PolicyKind::Local;
        p.k = Some(K::Infinite);
        assert_eq!(p.clone().normalised().credit_for, Some(CreditFor::Answer));
        // Without sharing only `newest` with `asked` changes which own route is taken.
        let mut alone = Point::unset();
        alone.sharing = false;
        alone.rgc_when = Some(RgcWhen::NewCue);
        alone.rgc_goal = Some(RgcGoal::Newest);
        let n = alone.clone().normalised();
        assert_eq!((n.rgc_when, n.rgc_goal, n.own_route), (None, None, None));
        alone.own_route = Some(OwnRoute::Asked);
        let n = alone.normalised();
        assert_eq!(
            (n.rgc_goal, n.own_route),
            (Some(RgcGoal::Newest), Some(OwnRoute::Asked))
        );
        assert_eq!(n.options_set(), [Param::RgcGoal, Param::OwnRoute]);
    }

    /// The options of issue 10 print, like any other, only away from their default,
    /// in column order.
    #[test]
    fn issue_10_options_print_only_when_not_their_default() {
        let mut p = Point::unset();
        p.k = Some(K::Finite(0.5));
        let mut p = p.normalised();
        p.mismatch = Mismatch::Babble;
        p.counter_prior = 0.0;
        assert_eq!(p.describe_options(), "");
        p.mismatch = Mismatch::Follow;
        p.blocked = Blocked::Cease;
        p.start_cells = StartCells::Spread;
        p.goal_list = GoalSequence::Colours;
        p.counter_prior = 2.5;
        assert_eq!(
            p.describe_options(),
            ", follow on mismatch, cease when blocked, spread start cells, colours goal list, \
             2.5 counter prior"
        );
    }

    /// The counter prior is dropped where no counter decides: without sharing, under a
    /// global rule, and at k = ∞; it stays for the local and probabilistic rules at
    /// finite k.
    #[test]
    fn counter_prior_is_kept_only_where_counters_decide() {
        let with = |policy: PolicyKind, k: Option<K>| {
            let mut p = Point::unset();
            p.policy = policy;
            p.k = k;
            p.counter_prior = 1.0;
            p.normalised().counter_prior
        };
        let half = Some(K::Finite(0.5));
        assert_eq!(with(PolicyKind::Local, half), 1.0);
        assert_eq!(with(PolicyKind::Probabilistic, half), 1.0);
        assert_eq!(with(PolicyKind::Local, Some(K::Infinite)), 0.0);
        assert_eq!(with(PolicyKind::GlobalC, half), 0.0);
        assert_eq!(with(PolicyKind::None, half), 0.0);
        assert_eq!(counter_prior_flag("1.5"), Ok(1.5));
        assert_eq!(
            counter_prior_flag("-1"),
            Err("must be a number of at least 0, not -1".to_string())
        );
        assert!(counter_prior_flag("x")
            .unwrap_err()
            .contains("not a number"));
        assert_eq!(counter_prior_flag("-0").unwrap().to_bits(), 0f64.to_bits());
    }
}
