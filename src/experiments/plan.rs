//! The plan of a sweep: its points, the baseline each treatment is compared with, and the figures to compute from its trials.

use std::collections::{HashMap, HashSet};
use std::sync::OnceLock;

use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize, Serializer};

use crate::experiments::metrics::Metric;
use crate::experiments::params::{mission_params, Param, Point, PointId};
use crate::experiments::seeds::Seeding;
use crate::model::testbed::fnv1a64;
use crate::stats::TTest;

/// The significance level of a union of experiments (the thesis's for the effects of k,
/// §4.1).
pub const DEFAULT_CONFIDENCE: f64 = 0.90;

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

/// The baseline's view of the parameter table: what a spec's `baseline` may change.
macro_rules! baseline_view {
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
        /// What changes between a treatment point and its baseline: for each parameter,
        /// the value it takes there, if the baseline changes it.
        #[derive(Clone, Debug, Default, PartialEq, Deserialize)]
        pub struct Baseline {
            $( pub $field: Option<$ty>, )*
        }

        impl Baseline {
            /// The baseline point for a treatment point.
            pub fn apply(&self, p: &Point) -> Point {
                let mut b = p.clone();
                self.set(&mut b);
                b.normalised()
            }

            /// Sets the values this baseline changes, leaving the point as it is otherwise
            /// (not normalised: a reading set on a k = ∞ point keeps what matters only
            /// at finite k).
            pub fn set(&self, p: &mut Point) {
                $( if let Some(v) = &self.$field {
                    p.$field = v.clone();
                } )*
            }

            /// Sets this baseline's value of `p` to `from`'s.
            pub fn take(&mut self, p: Param, from: &Point) {
                match p { $( Param::$P => self.$field = Some(from.$field.clone()), )* }
            }

            /// Whether a spec's baseline may change `p` (the entry's `baseline: yes`).
            pub fn may_change(p: Param) -> bool {
                match p { $( Param::$P => yes!($bl), )* }
            }

            fn changes(&self, p: Param) -> bool {
                match p { $( Param::$P => self.$field.is_some(), )* }
            }

            fn write<M: SerializeMap>(&self, p: Param, m: &mut M) -> Result<(), M::Error> {
                match p { $( Param::$P => m.serialize_entry(stringify!($field), &self.$field), )* }
            }
        }
    };
}

macro_rules! yes {
    (yes) => {
        true
    };
    (no) => {
        false
    };
}

mission_params!(baseline_view);

/// The parameters every manifest's baseline has listed since manifests exist, in that
/// order, `null` when unchanged. Any other is written only when the baseline changes it,
/// so adding a parameter leaves every manifest as it was.
const LISTED: [Param; 7] = [
    Param::Sharing,
    Param::Policy,
    Param::Credit,
    Param::K,
    Param::Robots,
    Param::Goals,
    Param::ChunkLimit,
];

impl Serialize for Baseline {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        for p in LISTED {
            self.write(p, &mut m)?;
        }
        for p in Param::ALL {
            if !LISTED.contains(&p) && self.changes(p) {
                self.write(p, &mut m)?;
            }
        }
        m.end()
    }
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
    /// How its trials are seeded; by configuration unless a race asks for common
    /// random numbers (written to the manifest only then).
    #[serde(default, skip_serializing_if = "Seeding::is_configuration")]
    pub seeding: Seeding,
    /// Where each point is, by its identity.
    #[serde(skip)]
    pub(crate) index: PointIndex,
}

impl Plan {
    /// The reading the plan's points ran under: each option (see
    /// [`Point::is_option`]) that every point where it takes effect has at one value.
    /// An option takes effect at a point when any value the plan gives it elsewhere
    /// survives [`Point::normalised`] there (the credit rule, say, has none at k = ∞).
    /// A claim's unnamed parameters take these values, so claims are scored on a
    /// folder of any reading.
    pub fn reading(&self) -> Baseline {
        let mut reading = Baseline::default();
        for p in Param::ALL.into_iter().filter(|&p| Point::is_option(p)) {
            // One point for each distinct value of `p`, in plan order.
            let mut distinct: Vec<&Point> = Vec::new();
            for point in &self.points {
                if !distinct.iter().any(|d| d.get(p) == point.get(p)) {
                    distinct.push(point);
                }
            }
            let takes_effect = |point: &Point| {
                distinct.iter().all(|d| {
                    let mut q = point.clone();
                    q.take(d, p);
                    q.normalised().get(p) == d.get(p)
                })
            };
            let mut values = self.points.iter().filter(|&q| takes_effect(q));
            if let Some(first) = values.next() {
                if values.all(|q| q.get(p) == first.get(p)) {
                    reading.take(p, first);
                }
            }
        }
        reading
    }

    /// The plans whose figures are computed: the parts of a union, or the plan itself.
    pub fn table_plans(&self) -> Vec<&Plan> {
        if self.parts.is_empty() {
            vec![self]
        } else {
            self.parts.iter().collect()
        }
    }

    /// Uses `test` for every comparison of the plan and of its parts (`--pooled`, after
    /// the fact); the trials are the same, so the fingerprint is too.
    pub fn set_test(&mut self, test: TTest) {
        self.test = test;
        for part in &mut self.parts {
            part.set_test(test);
        }
    }

    /// The baseline of a treatment point, if the plan has baselines and the point is
    /// not its own baseline.
    pub fn baseline_of(&self, p: &Point) -> Option<&Point> {
        let b = self.baseline.as_ref()?.apply(p).id();
        if b == p.id() {
            return None;
        }
        self.index().get(&b).map(|&i| &self.points[i])
    }

    /// Where a point is in the plan, if it is one of its points.
    pub fn position(&self, p: &Point) -> Option<usize> {
        self.index().get(&p.id()).copied()
    }

    fn index(&self) -> &HashMap<PointId, usize> {
        self.index.0.get_or_init(|| {
            let mut index = HashMap::with_capacity(self.points.len());
            for (i, p) in self.points.iter().enumerate() {
                index.entry(p.id()).or_insert(i);
            }
            index
        })
    }

    /// The plan with each point replaced by `f`'s (a reading set on it, say) or dropped
    /// where `f` gives none, each configuration once.
    pub fn map_points(mut self, f: impl Fn(&Point) -> Option<Point>) -> Plan {
        self.points = unique(self.points.iter().filter_map(f));
        self.index = PointIndex::default();
        self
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
        let points = unique(plans.iter().flat_map(|p| p.points.iter().cloned()));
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
            seeding: first.seeding,
            index: PointIndex::default(),
        })
    }

    /// The seed of trial `trial` of `point`, by the plan's base seed and seeding.
    pub fn trial_seed(&self, point: &Point, trial: u32) -> u64 {
        self.seeding.trial_seed(self.seed, point, trial)
    }

    /// A fingerprint of what the trials of this plan are: the base seed and the points.
    /// Two runs with the same fingerprint produce the same trial for the same index.
    pub fn fingerprint(&self) -> String {
        let mut text = format!("seed={}", self.seed);
        if !self.seeding.is_configuration() {
            text.push_str(";seeding=common");
        }
        for p in &self.points {
            text.push('\n');
            text.push_str(&p.key());
        }
        format!("{:016x}", fnv1a64(text.as_bytes()))
    }
}

/// Where each point of a plan is, by its identity. Built on first use, so a plan read
/// back from a manifest has one too; a plan's points do not change once it is made.
#[derive(Clone, Debug, Default)]
pub(crate) struct PointIndex(OnceLock<HashMap<PointId, usize>>);

/// An index is derived from the points, so it never makes two plans differ.
impl PartialEq for PointIndex {
    fn eq(&self, _: &PointIndex) -> bool {
        true
    }
}

/// The points in order of first appearance, each configuration once.
pub(crate) fn unique(points: impl IntoIterator<Item = Point>) -> Vec<Point> {
    let mut seen = HashSet::new();
    points.into_iter().filter(|p| seen.insert(p.id())).collect()
}
