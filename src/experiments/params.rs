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

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::model::mission::{GoalOrder, MissionConfig};
use crate::model::policy::{Credit, Policy, PolicyKind, DEFAULT_TAU, K};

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
                flag: /// Number of robots; they take the testbed's first start cells in reading order.
                    #[arg(long, default_value_t = 15, value_name = "N")]
                    robots: usize => into,
            }
            goals: usize {
                default: 56,
                param: Goals, "goals per robot", nest 30,
                spec: u64 => with(goals), baseline: yes,
                seed: fixed,
                flag: /// Number of goals: the first N of [A,red], [A,green], [A,yellow], [A,blue], [B,red], ...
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
                param: Credit, "credit reading", nest 90,
                spec: $crate::model::policy::Credit => into, baseline: yes,
                seed: option("credit"),
                flag: /// Who credits a robot that answers an RGC: own (the requester only) or overheard
                    /// (every robot that hears the rRGC).
                    #[arg(long, default_value = "own", value_name = "READING")]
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
        /// probabilistic policy, the credit reading under the global rules), so equal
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
            pub fn name(self) -> &'static str {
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
const fn by_nest<const N: usize>(mut a: [(Param, u32); N]) -> [Param; N] {
    let mut i = 0;
    while i < N {
        let mut j = i + 1;
        while j < N {
            if a[j].1 < a[i].1 {
                let t = a[i];
                a[i] = a[j];
                a[j] = t;
            }
            j += 1;
        }
        i += 1;
    }
    let mut out = [Param::Testbed; N];
    let mut i = 0;
    while i < N {
        out[i] = a[i].0;
        i += 1;
    }
    out
}

impl Param {
    /// The parameter named `s`.
    pub fn from_name(s: &str) -> Option<Param> {
        Param::ALL.into_iter().find(|p| p.name() == s)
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

/// The type of a point's field: its value as figures and filters see it, and its part
/// of [`PointId`].
pub trait ParamType {
    type Key: Clone + fmt::Debug + Eq + std::hash::Hash + Ord;
    fn value(&self) -> ParamValue;
    fn key(&self) -> Self::Key;
}

/// An option's test for its default, the value that adds nothing to the seed key.
pub trait IsDefault {
    fn is_default(&self) -> bool;
}

impl ParamType for String {
    type Key = String;
    fn value(&self) -> ParamValue {
        ParamValue::Text(Some(self.clone()))
    }
    fn key(&self) -> String {
        self.clone()
    }
}

impl ParamType for usize {
    type Key = usize;
    fn value(&self) -> ParamValue {
        ParamValue::Int(*self as u64)
    }
    fn key(&self) -> usize {
        *self
    }
}

impl ParamType for u64 {
    type Key = u64;
    fn value(&self) -> ParamValue {
        ParamValue::Int(*self)
    }
    fn key(&self) -> u64 {
        *self
    }
}

impl ParamType for bool {
    type Key = bool;
    fn value(&self) -> ParamValue {
        ParamValue::Bool(*self)
    }
    fn key(&self) -> bool {
        *self
    }
}

/// A number by its bits: -0 and 0 are made one by the spec's and the flags' parsers.
impl ParamType for f64 {
    type Key = u64;
    fn value(&self) -> ParamValue {
        ParamValue::Float(Some(*self))
    }
    fn key(&self) -> u64 {
        self.to_bits()
    }
}

impl IsDefault for f64 {
    fn is_default(&self) -> bool {
        *self == 0.0
    }
}

impl ParamType for Option<f64> {
    type Key = Option<u64>;
    fn value(&self) -> ParamValue {
        ParamValue::Float(*self)
    }
    fn key(&self) -> Option<u64> {
        self.map(f64::to_bits)
    }
}

impl ParamType for Option<K> {
    /// `None` for k = ∞, else the bits of the finite k.
    type Key = Option<Option<u64>>;
    fn value(&self) -> ParamValue {
        ParamValue::K(*self)
    }
    fn key(&self) -> Option<Option<u64>> {
        self.map(|k| match k {
            K::Finite(x) => Some(x.to_bits()),
            K::Infinite => None,
        })
    }
}

/// An option parameter's enum: shown and keyed by its name, default by `Default`.
macro_rules! enum_param {
    ($($t:ty),*) => {$(
        impl ParamType for $t {
            type Key = &'static str;
            fn value(&self) -> ParamValue {
                ParamValue::Text(Some(self.name().to_string()))
            }
            fn key(&self) -> &'static str {
                self.name()
            }
        }

        impl IsDefault for $t {
            fn is_default(&self) -> bool {
                *self == <$t>::default()
            }
        }

        /// `None` where the option has no effect.
        impl ParamType for Option<$t> {
            type Key = Option<&'static str>;
            fn value(&self) -> ParamValue {
                ParamValue::Text(self.map(|v| v.name().to_string()))
            }
            fn key(&self) -> Option<&'static str> {
                self.map(|v| v.name())
            }
        }

        /// Without effect is as good as the default: it adds nothing to the seed key.
        impl IsDefault for Option<$t> {
            fn is_default(&self) -> bool {
                self.unwrap_or_default() == <$t>::default()
            }
        }
    )*};
}

enum_param!(PolicyKind, Credit, GoalOrder);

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
        }
    }

    /// What makes two points the same configuration, as text: the seed key and the step
    /// limit. Plan fingerprints are made of it; [`Point::id`] is the same identity, typed.
    pub fn key(&self) -> String {
        format!("{};max_steps={}", self.seed_key(), self.max_steps)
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

    /// The point with what has no effect dropped, so equal missions have equal keys:
    /// without sharing the policy is none and has no k; at k = ∞ every policy is plain
    /// sharing (the local rule, own credit); τ belongs to the probabilistic policy and
    /// the credit reading to the policies that keep peer counters. A policy of "none" is
    /// the same as no sharing.
    pub fn normalised(mut self) -> Point {
        if self.policy == PolicyKind::None {
            self.sharing = false;
        }
        if !self.sharing {
            self.policy = PolicyKind::None;
            self.k = None;
        }
        // At k = ∞ every policy always answers and never abstains: plain map sharing, the
        // thesis's k = ∞, whichever policy and credit reading are named.
        if self.sharing && self.k == Some(K::Infinite) {
            self.policy = PolicyKind::Local;
            self.credit = Some(Credit::Own);
        }
        if self.policy == PolicyKind::Probabilistic {
            self.tau.get_or_insert(DEFAULT_TAU);
        } else {
            self.tau = None;
        }
        if self.policy().uses_peer_counters() {
            self.credit.get_or_insert(Credit::Own);
        } else {
            self.credit = None;
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
                "sharing",
                "policy",
                "credit",
                "tau",
                "k"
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
        // The point's fields, in the column order of trials.csv.
        let mut point = Point::unset();
        point.testbed_hash = "h".into();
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
    }
}
