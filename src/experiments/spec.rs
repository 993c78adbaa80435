//! Spec files (§4.2's experiments as data): the raw serde structs a JSON spec is read into, and the validation that turns one into an [`Experiment`], naming the key at fault.
//!
//! Loading has two stages. A raw serde struct mirrors the JSON file (so a misspelt key
//! or a wrong type is reported at its line and column), and validation turns it into a
//! [`Plan`], naming the key at fault (`axes.k[2]`, `figures[1].metric`) in every message.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::experiments::catalog::built_in;
use crate::experiments::params::{mission_params, set_param, Param, Point};
use crate::experiments::plan::{unique, Baseline, Plan, PointIndex, DEFAULT_CONFIDENCE};
use crate::experiments::seeds::Seeding;
use crate::experiments::spec_json;
pub use crate::experiments::spec_json::SpecError;
use crate::model::policy::{check_counter_prior, check_tau, K};
use crate::model::testbed::{self, Testbed, TestbedError, KIRKE1998_NAME};
use crate::stats::TTest;

mod directed;
mod faults;
mod figure;
mod texts;
use figure::RawFigure;

/// The base seed of the built-in experiments.
pub const DEFAULT_SEED: u64 = 1998;
/// Trials per point, as in the thesis (§4.1).
pub const DEFAULT_TRIALS: u32 = 10;
/// The most trials per point a sweep may plan: far beyond any interval's need, and small
/// enough that the plan of every (point, trial) pair fits in memory.
pub const MAX_TRIALS: u32 = 100_000;

/// The most points a sweep's axes may make (their product, before the baselines): far
/// beyond any sweep's need, and refused before a point is made, since every point is
/// kept in memory as the plan is built (a product of 10^7 grew past 2.6 GB).
pub const MAX_POINTS: usize = 1_000_000;

/// A count with its thousands separated by commas, as the size error prints it.
fn grouped(n: u128) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() * 4 / 3);
    for (i, ch) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    out
}

/// A value of k in a spec: a number or the text "inf".
#[derive(Clone, Debug, PartialEq, Deserialize)]
// Named for what a spec writes, not serde's "untagged enum RawK".
#[serde(untagged, expecting = "k must be a number or \"inf\"")]
pub(crate) enum RawK {
    Number(f64),
    Text(String),
}

/// The spec's view of the parameter table: the raw `base`/`baseline` parameters and
/// axes, and how a spec value becomes a point's.
macro_rules! spec_view {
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
        /// Mission parameters as written in a spec's `base` and `baseline` (and in a
        /// claims file's points).
        #[derive(Clone, Debug, Default, PartialEq, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub(crate) struct RawParams {
            $( $field: Option<$raw>, )*
        }

        /// The axes of a sweep (and a claims file's grids): for each parameter, the
        /// values it takes.
        #[derive(Clone, Debug, Default, PartialEq, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub(crate) struct RawAxes {
            $( $field: Option<Vec<$raw>>, )*
        }

        impl RawAxes {
            /// The parameters it has an axis for, with how many values each lists.
            pub(crate) fn lengths(&self) -> Vec<(Param, usize)> {
                let mut lengths = Vec::new();
                $( if let Some(values) = &self.$field {
                    lengths.push((Param::$P, values.len()));
                } )*
                lengths
            }
        }

        impl RawParams {
            /// The parameters it gives a value.
            fn given(&self) -> Vec<Param> {
                let mut given = Vec::new();
                $( if self.$field.is_some() {
                    given.push(Param::$P);
                } )*
                given
            }
        }

        impl Validator<'_> {
            /// Sets the parameters `raw` gives on `point`, each checked by its rule under
            /// the key `section.name`.
            fn set(&mut self, section: &str, raw: &RawParams, point: &mut Point) -> Result<(), SpecError> {
                $( if let Some(v) = &raw.$field {
                    let key = format!("{section}.{}", stringify!($field));
                    set_param!(method self, &key, v, point, $field, $how $(($rule))?);
                } )*
                Ok(())
            }

            /// The points times the values of `param`'s axis, if the spec has one.
            fn axis(&mut self, param: Param, axes: &RawAxes, points: Vec<Point>) -> Result<Vec<Point>, SpecError> {
                match param {
                    $( Param::$P => match &axes.$field {
                        None => Ok(points),
                        Some(values) => self.product(stringify!($field), values, points, |v, key, raw, p| {
                            set_param!(method v, key, raw, p, $field, $how $(($rule))?);
                            Ok(())
                        }),
                    }, )*
                }
            }

            /// A copy of `point` for each value of `param`'s axis, set by the parameter's
            /// rule under the key `section.name[i]` (none if there is no such axis).
            fn axis_values(&mut self, section: &str, param: Param, axes: &RawAxes, point: &Point) -> Result<Vec<Point>, SpecError> {
                match param {
                    $( Param::$P => axes.$field.iter().flatten().enumerate().map(|(i, raw)| {
                        let mut p = point.clone();
                        let key = format!("{section}.{}[{i}]", stringify!($field));
                        set_param!(method self, &key, raw, &mut p, $field, $how $(($rule))?);
                        Ok(p)
                    }).collect(), )*
                }
            }

            /// The key a point's value of `param` came from: the baseline's, the value of
            /// its axis, or the base.
            fn locate(&mut self, param: Param, spec: &RawSpec, p: &Point) -> String {
                let name = param.name();
                let value = p.get(param);
                match param {
                    $( Param::$P => {
                        let made = |v: &mut Self, raw: &$raw| -> Result<bool, SpecError> {
                            let mut q = p.clone();
                            set_param!(method v, name, raw, &mut q, $field, $how $(($rule))?);
                            Ok(q.get(param) == value)
                        };
                        if let Some(raw) = spec.baseline.as_ref().and_then(|b| b.$field.as_ref()) {
                            if made(self, raw) == Ok(true) {
                                return format!("baseline.{name}");
                            }
                        }
                        for (i, raw) in spec.axes.$field.iter().flatten().enumerate() {
                            if made(self, raw) == Ok(true) {
                                return format!("axes.{name}[{i}]");
                            }
                        }
                    } )*
                }
                format!("base.{name}")
            }

            /// A baseline's values: for each parameter it gives, what the parameter's
            /// rule makes of it.
            fn baseline_values(&mut self, raw: &RawParams, base: &Point) -> Result<Baseline, SpecError> {
                let mut baseline = Baseline::default();
                $( if let Some(v) = &raw.$field {
                    let mut p = base.clone();
                    let key = concat!("baseline.", stringify!($field));
                    set_param!(method self, key, v, &mut p, $field, $how $(($rule))?);
                    baseline.$field = Some(p.$field);
                } )*
                Ok(baseline)
            }
        }
    };
}

mission_params!(spec_view);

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
        let raw: RawSpec = spec_json::read(origin, text)?;
        Validator {
            origin,
            dir,
            testbeds: HashMap::new(),
            testbed_flag: false,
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

/// A configuration as a claims file writes it: the keys of a spec's `base`, each read by
/// its parameter's rule under `section.name`, on a point where nothing else is set; with
/// the parameters it sets.
pub(crate) fn read_point(
    origin: &str,
    section: &str,
    raw: &RawParams,
) -> Result<(Point, Vec<Param>), SpecError> {
    let mut v = Validator::for_points(origin);
    let mut p = Point::unset();
    v.set(section, raw, &mut p)?;
    Ok((p, raw.given()))
}

/// A copy of `point` for each value of `param`'s axis in `axes`, each read by the
/// parameter's rule under `section.name[i]`: a claims file's grid, one axis at a time.
pub(crate) fn read_axis(
    origin: &str,
    section: &str,
    param: Param,
    axes: &RawAxes,
    point: &Point,
) -> Result<Vec<Point>, SpecError> {
    Validator::for_points(origin).axis_values(section, param, axes, point)
}

struct Validator<'a> {
    origin: &'a str,
    dir: &'a Path,
    /// Loaded testbeds by the text that named them.
    testbeds: HashMap<String, Testbed>,
    /// The testbed is `--testbed`'s, not the spec's: a fault in it is the flag's, so it
    /// is not reported under a spec key the user never wrote (or a built-in spec's
    /// path they may not have).
    testbed_flag: bool,
}

impl<'a> Validator<'a> {
    /// A validator of points outside a spec: testbed files are looked up from the
    /// working folder.
    fn for_points(origin: &'a str) -> Validator<'a> {
        Validator {
            origin,
            dir: Path::new("."),
            testbeds: HashMap::new(),
            testbed_flag: false,
        }
    }
}

/// A parameter's rule: checks a spec value under `key` and sets it on a point.
type Rule<R> = fn(&mut Validator<'_>, &str, &R, &mut Point) -> Result<(), SpecError>;

/// The rules of the parameters whose spec value is not simply the point's (see
/// `spec: ... => with(rule)` in the parameter table).
impl Validator<'_> {
    fn testbed(&mut self, key: &str, name: &String, p: &mut Point) -> Result<(), SpecError> {
        if !self.testbeds.contains_key(name) {
            let t = testbed::lookup_in(self.dir, name).map_err(|e| {
                let message = match e {
                    TestbedError::Read { path, source } => {
                        format!("cannot read testbed {}: {source}", path.display())
                    }
                    e => e.to_string(),
                };
                match self.testbed_flag {
                    true => SpecError {
                        origin: "--testbed".to_string(),
                        position: None,
                        key: None,
                        message,
                    },
                    false => self.err(key, message),
                }
            })?;
            self.testbeds.insert(name.to_string(), t);
        }
        let t = &self.testbeds[name];
        p.testbed = t.name().to_string();
        p.testbed_hash = hash_of(t);
        Ok(())
    }

    fn robots(&mut self, key: &str, v: &u64, p: &mut Point) -> Result<(), SpecError> {
        p.robots = self.size(key, *v)?;
        Ok(())
    }

    fn goals(&mut self, key: &str, v: &u64, p: &mut Point) -> Result<(), SpecError> {
        p.goals = self.size(key, *v)?;
        Ok(())
    }

    fn chunk_limit(&mut self, key: &str, v: &u64, p: &mut Point) -> Result<(), SpecError> {
        p.chunk_limit = self.size(key, *v)?;
        Ok(())
    }

    fn k(&mut self, key: &str, raw: &RawK, p: &mut Point) -> Result<(), SpecError> {
        p.k = Some(self.k_value(key, raw)?);
        Ok(())
    }

    fn tau(&mut self, key: &str, t: &f64, p: &mut Point) -> Result<(), SpecError> {
        p.tau = Some(check_tau(*t).map_err(|message| self.err(key, message))?);
        Ok(())
    }

    fn counter_prior(&mut self, key: &str, x: &f64, p: &mut Point) -> Result<(), SpecError> {
        p.counter_prior = check_counter_prior(*x).map_err(|message| self.err(key, message))?;
        Ok(())
    }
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

    fn k_value(&self, key: &str, raw: &RawK) -> Result<K, SpecError> {
        match raw {
            RawK::Number(x) if x.is_finite() => Ok(K::Finite(if *x == 0.0 { 0.0 } else { *x })),
            RawK::Number(_) => Err(self.err(
                key,
                "beyond the range of a number: write \"inf\" for k = inf",
            )),
            RawK::Text(t) => t
                .parse()
                .map_err(|e: crate::model::policy::KError| self.err(key, e.to_string())),
        }
    }

    /// A count as the mission holds it; whether it is in range is the mission's check.
    fn size(&self, key: &str, v: u64) -> Result<usize, SpecError> {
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

    /// Refuses axes whose product is more than [`MAX_POINTS`], before any point is made,
    /// naming each axis's length in nesting order and their product.
    fn check_size(&self, axes: &RawAxes) -> Result<(), SpecError> {
        let given = axes.lengths();
        let lens: Vec<usize> = Param::ALL
            .into_iter()
            .filter_map(|p| given.iter().find(|(q, _)| *q == p).map(|&(_, n)| n))
            .collect();
        let product = lens.iter().fold(1u128, |n, &l| n.saturating_mul(l as u128));
        if product <= MAX_POINTS as u128 {
            return Ok(());
        }
        let factors: Vec<String> = lens.iter().map(usize::to_string).collect();
        Err(self.err(
            "axes",
            format!(
                "{} = {} points, more than the {} a sweep may have",
                factors.join(" × "),
                grouped(product),
                grouped(MAX_POINTS as u128)
            ),
        ))
    }

    /// Each point times each of an axis's values, set by the parameter's rule, first
    /// point slowest.
    fn product<R>(
        &mut self,
        name: &str,
        values: &[R],
        points: Vec<Point>,
        rule: Rule<R>,
    ) -> Result<Vec<Point>, SpecError> {
        if values.is_empty() {
            return Err(self.err(
                format!("axes.{name}"),
                "empty axis: give at least one value, or leave the axis out",
            ));
        }
        let mut next = Vec::with_capacity(points.len() * values.len());
        for (n, p) in points.iter().enumerate() {
            for (i, v) in values.iter().enumerate() {
                let mut p = p.clone();
                rule(self, &format!("axes.{name}[{i}]"), v, &mut p)?;
                next.push(p);
            }
            // Two values that make one point (0.5 and "0.5", two names of one testbed)
            // would plan the same trials twice over. Each point's id is looked up once
            // (a search of the values before it made a long axis quadratic).
            if n == 0 {
                let mut first = HashMap::with_capacity(values.len());
                for (i, p) in next.iter().enumerate() {
                    if let Some(j) = first.insert(p.id(), i) {
                        return Err(self.err(
                            format!("axes.{name}[{i}]"),
                            format!("repeats axes.{name}[{j}]: each value of an axis must differ"),
                        ));
                    }
                }
            }
        }
        Ok(next)
    }

    /// The name and every text a picture may draw (see [`texts`]), by key.
    fn check_texts(&self, raw: &RawSpec) -> Result<(), SpecError> {
        if let Some(why) = texts::bad_name(&raw.name) {
            return Err(self.err("name", why));
        }
        let mut given = vec![("title".to_string(), raw.title.as_deref().unwrap_or(""))];
        for (i, f) in raw.figures.iter().enumerate() {
            given.extend(
                f.texts()
                    .map(|(key, text)| (format!("figures[{i}].{key}"), text)),
            );
        }
        match given
            .into_iter()
            .find_map(|(k, t)| texts::bad_text(t).map(|why| (k, why)))
        {
            Some((key, why)) => Err(self.err(key, why)),
            None => Ok(()),
        }
    }

    fn validate(mut self, mut raw: RawSpec, o: &Overrides) -> Result<Experiment, SpecError> {
        self.override_with(&mut raw, o);
        self.check_texts(&raw)?;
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
        let mut base = Point::unset();
        raw.base
            .testbed
            .get_or_insert_with(|| KIRKE1998_NAME.to_string());
        self.set("base", &raw.base, &mut base)?;

        // The axes' product, first axis slowest, then the baselines not in it.
        self.check_size(&raw.axes)?;
        let mut points = vec![base.clone()];
        for param in Param::ALL {
            points = self.axis(param, &raw.axes, points)?;
        }
        let mut points: Vec<Point> = points.into_iter().map(Point::normalised).collect();
        let baseline = match &raw.baseline {
            None => None,
            Some(rb) => Some(self.baseline(rb, &base)?),
        };
        if let Some(bl) = &baseline {
            let extra: Vec<Point> = points.iter().map(|p| bl.apply(p)).collect();
            if extra.iter().zip(&points).all(|(b, p)| b.id() == p.id()) {
                return Err(self.err(
                    "baseline",
                    "equals every point of the sweep: a baseline is what the points are \
                     compared with, so it must differ from them (such as k = inf against \
                     finite k)",
                ));
            }
            points.extend(extra);
        }
        let points = unique(points);
        self.check_missions(&raw, &points)?;
        let figures = self.figures(&raw.figures, confidence, &points, baseline.as_ref())?;

        let testbeds = self
            .testbeds
            .into_values()
            .map(|t| (hash_of(&t), t))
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
                points,
                baseline,
                figures,
                parts: Vec::new(),
                seeding: Seeding::Configuration,
                index: PointIndex::default(),
            },
            testbeds,
        })
    }

    /// Puts the command line's values in place of the spec's.
    fn override_with(&mut self, raw: &mut RawSpec, o: &Overrides) {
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
            self.testbed_flag = true;
        }
        if o.pooled {
            raw.test = Some(TTest::Pooled);
        }
    }

    fn baseline(&mut self, raw: &RawParams, base: &Point) -> Result<Baseline, SpecError> {
        if raw.given().into_iter().any(|p| !Baseline::may_change(p)) {
            let names: Vec<&str> = Param::ALL
                .into_iter()
                .filter(|&p| Baseline::may_change(p))
                .map(Param::name)
                .collect();
            let (last, rest) = names.split_last().expect("a baseline may change something");
            return Err(self.err(
                "baseline",
                format!("a baseline may change {} or {last} only", rest.join(", ")),
            ));
        }
        self.baseline_values(raw, base)
    }

    /// Every point must be a mission its testbed can hold: the mission's own check
    /// ([`MissionConfig::check`](crate::model::mission::MissionConfig::check)), its
    /// fault named by the key the value came from.
    fn check_missions(&mut self, spec: &RawSpec, points: &[Point]) -> Result<(), SpecError> {
        let failure = {
            let testbeds: HashMap<String, &Testbed> =
                self.testbeds.values().map(|t| (hash_of(t), t)).collect();
            let mut checked = HashSet::new();
            points.iter().find_map(|p| {
                let config = p.config();
                let mission = (
                    &p.testbed_hash,
                    config.robots,
                    config.goals,
                    config.chunk_limit,
                    config.max_steps,
                );
                if !checked.insert(mission) {
                    return None;
                }
                config
                    .check(testbeds[&p.testbed_hash])
                    .err()
                    .map(|e| (p, e))
            })
        };
        match failure {
            None => Ok(()),
            Some((p, e)) => {
                let param = Param::from_name(e.spec_key()).expect("a mission parameter");
                let key = self.locate(param, spec, p);
                Err(self.err(key, e.to_string()))
            }
        }?;
        self.check_changes(spec, points)
    }

    /// Every stage of every point's changing world must fit its testbed and step limit
    /// ([`World::new`](crate::model::testbed::World::new)), its fault named by the key
    /// of the change and rectangle (`base.changes[1].obstacle[0]`).
    fn check_changes(&mut self, spec: &RawSpec, points: &[Point]) -> Result<(), SpecError> {
        let testbeds: HashMap<String, &Testbed> =
            self.testbeds.values().map(|t| (hash_of(t), t)).collect();
        let failure = points
            .iter()
            .filter(|p| p.changes.is_some())
            .find_map(|p| p.world(testbeds[&p.testbed_hash]).err().map(|e| (p, e)));
        match failure {
            None => Ok(()),
            Some((p, e)) => {
                let key = self.locate(Param::Changes, spec, p);
                Err(self.err(format!("{key}[{}]{}", e.index, e.key), e.message))
            }
        }
    }
}

/// A testbed's hash as points name it.
fn hash_of(t: &Testbed) -> String {
    format!("{:016x}", t.content_hash())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::catalog::{BUILT_IN, EXTENSIONS};
    use crate::model::mission::{GoalOrder, DEFAULT_CHUNK_LIMIT, DEFAULT_MAX_STEPS};
    use crate::model::policy::{Credit, PolicyKind, DEFAULT_TAU};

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
            ..Point::unset()
        }
        .normalised();
        assert_eq!(
            all.points.iter().filter(|p| p.id() == shared.id()).count(),
            1
        );
        // Exp. 1: 14. Exp. 2: 9 finite k (its baseline is Exp. 1's 56-goal sharing
        // point). Exp. 3: 3 k x 7 goals, less the three 56-goal ones of Exp. 2 (its
        // baselines are Exp. 1's). Exp. 4: 3 k x 5 teams, less the three 15-robot ones,
        // and k = inf for 3 to 12 robots.
        assert_eq!(all.points.len(), 14 + 9 + (21 - 3) + (15 - 3) + 4);
    }

    /// The typed identity and the key text agree on every point of every built-in
    /// sweep and its baselines: equal ids exactly when equal keys.
    #[test]
    fn ids_agree_with_key_text() {
        let mut points = Vec::new();
        for b in BUILT_IN.iter().chain(EXTENSIONS.iter()) {
            let plan = Experiment::built_in(b.name, &Overrides::default())
                .unwrap()
                .plan;
            for p in &plan.points {
                points.push(p.clone());
                if let Some(b) = &plan.baseline {
                    points.push(b.apply(p));
                }
            }
        }
        let ids: HashSet<_> = points.iter().map(Point::id).collect();
        let keys: HashSet<_> = points.iter().map(Point::key).collect();
        assert_eq!(ids.len(), keys.len());
        assert!(ids.len() > 100, "{}", ids.len());
        let plan = Experiment::built_in("sweep-goals", &Overrides::default())
            .unwrap()
            .plan;
        for (i, p) in plan.points.iter().enumerate() {
            assert_eq!(plan.position(p), Some(i));
        }
    }

    /// A baseline is written as manifests always had it: the seven parameters it could
    /// change, in their order, null when unchanged.
    #[test]
    fn baselines_keep_their_manifest_form() {
        let plan = Experiment::built_in("sweep-k", &Overrides::default())
            .unwrap()
            .plan;
        let json = serde_json::to_string(&plan.baseline).unwrap();
        assert_eq!(
            json,
            r#"{"sharing":null,"policy":null,"credit":null,"k":"inf","robots":null,"goals":null,"chunk_limit":null}"#
        );
        let back: Baseline = serde_json::from_str(&json).unwrap();
        assert_eq!(Some(back), plan.baseline);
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
        let e = spec("\n  [{\"name\": \"x\"}]").unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.json:2:3: a spec must be a JSON object ({\"name\": ..., \"axes\": ...}), not an array"
        );
        assert!(spec("3").unwrap_err().to_string().ends_with("not a number"));
    }

    /// A byte-order mark before the JSON is how some editors save UTF-8: not a fault.
    #[test]
    fn a_byte_order_mark_is_skipped() {
        let plain = spec(r#"{"name":"x","axes":{"k":[0.5]}}"#).unwrap().plan;
        let bom = spec("\u{feff}{\"name\":\"x\",\"axes\":{\"k\":[0.5]}}")
            .unwrap()
            .plan;
        assert_eq!(bom.fingerprint(), plain.fingerprint());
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
                "axes.robots[1]: robots must be at least 1",
            ),
            (
                r#"{"name":"x","axes":{"robots":[16]}}"#,
                "axes.robots[0]: 16 robots but testbed 'kirke1998' has only 15",
            ),
            (
                r#"{"name":"x","axes":{"goals":[64]}}"#,
                "axes.goals[0]: 64 goals need cue [P,red]",
            ),
            (
                r#"{"name":"x","base":{"chunk_limit":1}}"#,
                "base.chunk_limit: chunk limit must be at least 2",
            ),
            (
                r#"{"name":"x","axes":{"robots":[3]},"baseline":{"robots":16}}"#,
                "baseline.robots: 16 robots but testbed 'kirke1998' has only 15",
            ),
            (
                r#"{"name":"x","base":{"max_steps":0}}"#,
                "base.max_steps: max steps must be at least 1",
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
            (
                r#"{"name":"x","axes":{"k":[0.5,2,"0.5"]}}"#,
                "axes.k[2]: repeats axes.k[0]: each value of an axis must differ",
            ),
            (
                r#"{"name":"x","axes":{"goals":[8,16,8]}}"#,
                "axes.goals[2]: repeats axes.goals[0]",
            ),
            (
                r#"{"name":"x","axes":{"k":[0.5,"1e999"]}}"#,
                "axes.k[1]: '1e999' is beyond the range of a number (about 1.8e308): write \
                 'inf' for k = inf",
            ),
            (
                r#"{"name":"x","base":{"k":"inf"},"baseline":{"k":"inf"}}"#,
                "baseline: equals every point of the sweep",
            ),
            (
                r#"{"name":"x","axes":{"k":[0.5,"inf"]},"baseline":{"k":"inf"},"figures":[{"id":"1","caption":"c","kind":"increase","x":"goals","metric":"mission_time","where":{"k":"inf"}}]}"#,
                "figures[0].kind: every point this figure selects is its own baseline",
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

    /// The options of issue 10 as a spec's base, axes and baseline: each axis value is
    /// its own point, the baseline is the option's default, and a default value is the
    /// same point as none given. A bad value names its key.
    #[test]
    fn options_are_axes_with_a_baseline() {
        use crate::model::memory::Mismatch;
        use crate::model::mission::{GoalSequence, StartCells};
        use crate::model::robot::Blocked;
        let e = spec(
            r#"{"name":"x","base":{"k":0.5,"robots":3,"goals":8},
                "axes":{"mismatch":["babble","follow"],"blocked":["retry","cease"],
                    "start_cells":["first","spread"],"goal_list":["letters","colours"],
                    "counter_prior":[0,1]},
                "baseline":{"mismatch":"babble","blocked":"retry","start_cells":"first",
                    "goal_list":"letters","counter_prior":0}}"#,
        )
        .unwrap()
        .plan;
        assert_eq!(e.points.len(), 32);
        let all = e
            .points
            .iter()
            .find(|p| p.mismatch == Mismatch::Follow && p.counter_prior == 1.0)
            .unwrap();
        let base = e.baseline_of(all).unwrap();
        assert_eq!(
            (
                base.mismatch,
                base.blocked,
                base.start_cells,
                base.goal_list,
                base.counter_prior
            ),
            (
                Mismatch::Babble,
                Blocked::Retry,
                StartCells::First,
                GoalSequence::Letters,
                0.0
            )
        );
        let plain = spec(r#"{"name":"x","base":{"k":0.5,"robots":3,"goals":8}}"#)
            .unwrap()
            .plan;
        assert_eq!(
            base.id(),
            plain.points[0].id(),
            "the defaults are no option at all"
        );
        let cases = [
            (
                r#"{"name":"x","base":{"counter_prior":-1}}"#,
                "base.counter_prior",
            ),
            (
                r#"{"name":"x","axes":{"counter_prior":[0,-2]}}"#,
                "axes.counter_prior[1]",
            ),
        ];
        for (text, key) in cases {
            let e = spec(text).unwrap_err();
            assert_eq!(e.key.as_deref(), Some(key), "{e}");
            assert!(e.to_string().contains("at least 0"), "{e}");
        }
        let e = spec(r#"{"name":"x","base":{"blocked":"stop"}}"#).unwrap_err();
        assert!(e.to_string().contains("unknown variant `stop`"), "{e}");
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
        for name in [".", "..", "a/b"] {
            let e = spec(&format!(r#"{{"name":"{name}"}}"#)).unwrap_err();
            assert!(
                e.to_string().contains("name: must be a plain name"),
                "{name}: {e}"
            );
        }
        let e = spec(r#"{"name":" "}"#).unwrap_err();
        assert!(e.to_string().contains("name: must not be empty"), "{e}");
        let e = spec(r#"{"name":"x","trials":100001}"#).unwrap_err();
        assert!(
            e.to_string().contains("trials: must be at most 100000"),
            "{e}"
        );
        // -0 and 0 are one point: one k, so an axis of both repeats a value.
        let zero =
            |k: &str| spec(&format!(r#"{{"name":"x","axes":{{"k":[{k}]}}}}"#)).map(|e| e.plan);
        assert_eq!(zero("-0.0").unwrap().points, zero("0").unwrap().points);
        assert_eq!(zero("\"-0\"").unwrap().points, zero("0").unwrap().points);
        assert_eq!(
            zero("0,\"-0\",-0.0").unwrap_err().to_string(),
            "t.json: axes.k[1]: repeats axes.k[0]: each value of an axis must differ"
        );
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
