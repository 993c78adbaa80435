//! The readings of the thesis's model a search compares: each open decision an option with its literal value and alternatives, a reading a choice among them, and the experiments run under a reading.

use serde_json::{Map, Value};

use super::design::Design;
use crate::experiments::plan::{Baseline, Plan};
use crate::experiments::Param;
use crate::experiments::{Experiment, Overrides, Point, SpecError};
use crate::model::memory::Mismatch;
use crate::model::mission::{
    CreditFor, FinishedAnswer, GoalOrder, GoalSequence, KnownOffer, OwnRoute, Regenerate, RgcGoal,
    RgcWhen, StartCells,
};
use crate::model::policy::{Credit, K};
use crate::model::robot::Blocked;
use crate::model::testbed::{KIRKE1998_DOTTED_NAME, KIRKE1998_NAME};
use strum::VariantNames;

/// One open decision and the values it may take, the literal reading's first. The names
/// are the spec keys and `trials.csv` columns (docs/MODEL.md gives the thesis's words on
/// each side).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Choice {
    pub option: &'static str,
    pub levels: &'static [&'static str],
}

impl Choice {
    pub fn literal(&self) -> &'static str {
        self.levels[0]
    }
}

/// An option whose levels are its enum's values, in declaration order (the default,
/// the literal rule, first): the names come from the enum itself, never retyped.
macro_rules! enum_choice {
    ($param:ident, $ty:ty) => {
        Choice {
            option: Param::$param.name(),
            levels: <$ty as VariantNames>::VARIANTS,
        }
    };
}

/// Every option a reading may set, in `readings.csv`'s column order: the testbed and the
/// chunk limit M (the two things the thesis states least exactly), then the model's open
/// decisions from the robot up to the exchange and the counters.
pub const CHOICES: [Choice; 16] = [
    Choice {
        option: Param::Testbed.name(),
        levels: &[KIRKE1998_NAME, KIRKE1998_DOTTED_NAME],
    },
    Choice {
        option: Param::ChunkLimit.name(),
        levels: &["150", "100", "300"],
    },
    enum_choice!(Mismatch, Mismatch),
    enum_choice!(Blocked, Blocked),
    enum_choice!(StartCells, StartCells),
    enum_choice!(GoalList, GoalSequence),
    enum_choice!(GoalOrder, GoalOrder),
    enum_choice!(RgcGoal, RgcGoal),
    enum_choice!(RgcWhen, RgcWhen),
    enum_choice!(OwnRoute, OwnRoute),
    enum_choice!(FinishedAnswer, FinishedAnswer),
    enum_choice!(KnownOffer, KnownOffer),
    enum_choice!(Regenerate, Regenerate),
    enum_choice!(Credit, Credit),
    enum_choice!(CreditFor, CreditFor),
    Choice {
        option: Param::CounterPrior.name(),
        levels: &["0", "1"],
    },
];

/// The choice named `option`.
pub fn choice(option: &str) -> Option<&'static Choice> {
    CHOICES.iter().find(|c| c.option == option)
}

/// The chunk limit M's three levels in the screening, the literal 150 first: the
/// design's three-level factor (issue 14: M ∈ {100, 150, 300}).
pub const SCREENED_M: (&str, [&str; 3]) = (Param::ChunkLimit.name(), ["150", "100", "300"]);

/// An option screened at two levels: its default (the literal rule) and `high`.
macro_rules! screened {
    ($param:ident, $low:expr, $high:expr) => {
        (Param::$param.name(), $low.name(), $high.name())
    };
}

/// The two levels each other option takes in the screening, low first: the literal
/// value and the alternative the thesis's own words favour most (docs/MODEL.md).
/// `start_cells` is left out: the calibration experiments run the full team of 15, for
/// whom both readings are the whole start line. The third levels (`rgc_goal` unknown,
/// `credit_for` offer) are measured alone.
pub const SCREENED: [(&str, &str, &str); 14] = [
    (Param::Testbed.name(), KIRKE1998_NAME, KIRKE1998_DOTTED_NAME),
    screened!(Mismatch, Mismatch::Babble, Mismatch::Follow),
    screened!(Blocked, Blocked::Retry, Blocked::Cease),
    screened!(GoalList, GoalSequence::Letters, GoalSequence::Colours),
    screened!(GoalOrder, GoalOrder::Same, GoalOrder::Shuffled),
    screened!(RgcGoal, RgcGoal::First, RgcGoal::Newest),
    screened!(RgcWhen, RgcWhen::Every, RgcWhen::NewCue),
    screened!(OwnRoute, OwnRoute::Any, OwnRoute::Asked),
    screened!(FinishedAnswer, FinishedAnswer::Yes, FinishedAnswer::No),
    screened!(KnownOffer, KnownOffer::Drop, KnownOffer::Remember),
    screened!(Regenerate, Regenerate::Add, Regenerate::Learn),
    screened!(Credit, Credit::Own, Credit::Overheard),
    screened!(CreditFor, CreditFor::Answer, CreditFor::Route),
    (Param::CounterPrior.name(), "0", "1"),
];

// The screening's 32 runs hold M's three levels and 14 two-level options at resolution
// IV; a 15th option needs 64 runs (`Design::mixed`), twice the search's time, so adding
// one must be a decision: raise this bound and say so in README's search section.
const _: () = assert!(
    SCREENED.len() <= 14,
    "a 15th screened option doubles the screening to 64 runs"
);

/// A reading of the model: the value of each option that is not the literal one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reading {
    /// Names it in folders, tables and figures: `literal`, `s07`, `rgc_goal=newest`.
    pub name: String,
    /// (option, value) off the literal reading, in [`CHOICES`] order.
    pub set: Vec<(&'static str, &'static str)>,
}

impl Reading {
    /// The thesis's rules read literally: every option at its first level.
    pub fn literal() -> Reading {
        Reading {
            name: "literal".to_string(),
            set: Vec::new(),
        }
    }

    /// A reading of the given values; those equal to the literal one are left out.
    pub fn new(name: impl Into<String>, values: &[(&'static str, &'static str)]) -> Reading {
        let mut set: Vec<(&'static str, &'static str)> = CHOICES
            .iter()
            .filter_map(|c| {
                let v = values.iter().find(|(o, _)| *o == c.option)?.1;
                (v != c.literal()).then_some((c.option, v))
            })
            .collect();
        set.dedup();
        Reading {
            name: name.into(),
            set,
        }
    }

    /// The value this reading gives `option`.
    pub fn value(&self, option: &str) -> &'static str {
        self.set
            .iter()
            .find(|(o, _)| *o == option)
            .map(|(_, v)| *v)
            .or_else(|| choice(option).map(Choice::literal))
            .unwrap_or("")
    }

    /// "rgc_goal=newest, credit_for=route", or "the literal reading".
    pub fn describe(&self) -> String {
        if self.set.is_empty() {
            return "the literal reading".to_string();
        }
        let parts: Vec<String> = self.set.iter().map(|(o, v)| format!("{o}={v}")).collect();
        parts.join(", ")
    }

    /// The values this reading sets on a point, as a spec's baseline would set them (the
    /// testbed is set by name when the experiment is read, see [`Reading::experiment`]).
    pub fn values(&self) -> Baseline {
        let mut m = Map::new();
        for (o, v) in &self.set {
            if *o == "testbed" {
                continue;
            }
            let value = match v.parse::<f64>() {
                Ok(x) if x.fract() == 0.0 && *o == "chunk_limit" => Value::from(x as u64),
                Ok(x) => Value::from(x),
                Err(_) => Value::from(*v),
            };
            m.insert(o.to_string(), value);
        }
        serde_json::from_value(Value::Object(m))
            .expect("every level in CHOICES is a valid value of its parameter")
    }

    /// A built-in experiment run under this reading: every point with the reading's
    /// values set, and only the points `keep` keeps; named `<reading>/<experiment>`
    /// and without figures (a search draws its own).
    pub fn experiment(
        &self,
        name: &str,
        overrides: &Overrides,
        keep: impl Fn(&Point) -> bool,
    ) -> Result<Experiment, SpecError> {
        let mut o = overrides.clone();
        if let Some(t) = self.set.iter().find(|(o, _)| *o == "testbed") {
            o.testbed = Some(t.1.into());
        }
        let mut e = Experiment::built_in(name, &o)?;
        let values = self.values();
        e.plan = e.plan.map_points(|p| {
            keep(p).then(|| {
                let mut q = p.clone();
                values.set(&mut q);
                q.normalised()
            })
        });
        e.plan.name = format!("{}/{name}", self.name);
        e.plan.figures.clear();
        Ok(e)
    }
}

/// The runs of a screening: the design's runs, each a reading named `s01`, `s02`, ...:
/// M at the design's three-level factor, the options [`SCREENED`] at its two-level
/// ones in order. Run 1 has everything at its first level: the literal reading.
pub fn screening(design: &Design) -> Vec<Reading> {
    (0..design.runs())
        .map(|run| {
            let mut values: Vec<(&str, &str)> =
                vec![(SCREENED_M.0, SCREENED_M.1[design.level(run)])];
            values.extend(
                SCREENED
                    .iter()
                    .enumerate()
                    .map(|(f, &(o, low, high))| (o, if design.high(run, f) { high } else { low })),
            );
            Reading::new(format!("s{:02}", run + 1), &values)
        })
        .collect()
}

/// The literal reading and every other value of every option, each alone.
pub fn one_at_a_time() -> Vec<Reading> {
    let mut all = vec![Reading::literal()];
    for c in &CHOICES {
        for v in &c.levels[1..] {
            all.push(Reading::new(format!("{}={v}", c.option), &[(c.option, v)]));
        }
    }
    all
}

/// The k values of the one-at-a-time table: Experiment 2 at k = 0.5, 2 and ∞.
pub fn one_at_a_time_point(p: &Point) -> bool {
    matches!(p.k, Some(K::Infinite)) || matches!(p.k, Some(K::Finite(k)) if k == 0.5 || k == 2.0)
}

/// Several readings of several built-in experiments as one plan, each (reading,
/// experiment) a part; points the readings share (the k = ∞ baseline where only a
/// counter reading differs, say) are run once.
pub fn union(
    name: &str,
    readings: &[Reading],
    experiments: &[&str],
    overrides: &Overrides,
    keep: impl Fn(&Point) -> bool + Copy,
) -> Result<Experiment, SpecError> {
    let mut parts = Vec::new();
    let mut testbeds = std::collections::HashMap::new();
    for r in readings {
        for e in experiments {
            let exp = r.experiment(e, overrides, keep)?;
            testbeds.extend(exp.testbeds);
            parts.push(exp.plan);
        }
    }
    let title = format!("{} readings of {}", readings.len(), experiments.join(", "));
    let plan = Plan::union(name, &title, &parts).map_err(|message| SpecError {
        origin: name.to_string(),
        position: None,
        key: None,
        message,
    })?;
    Ok(Experiment { plan, testbeds })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mission::{CreditFor, RgcGoal};

    #[test]
    fn every_level_is_a_value_of_its_parameter() {
        for r in one_at_a_time() {
            let b = r.values();
            // The testbed is set by name, not through the values.
            assert_eq!(b.testbed, None, "{}", r.name);
        }
        let r = Reading::new(
            "x",
            &[
                ("rgc_goal", "newest"),
                ("credit_for", "route"),
                ("chunk_limit", "300"),
            ],
        );
        let b = r.values();
        assert_eq!(b.rgc_goal, Some(Some(RgcGoal::Newest)));
        assert_eq!(b.credit_for, Some(Some(CreditFor::Route)));
        assert_eq!(b.chunk_limit, Some(300));
        assert_eq!(
            r.describe(),
            "chunk_limit=300, rgc_goal=newest, credit_for=route"
        );
        assert_eq!(r.value("mismatch"), "babble");
        assert_eq!(
            Reading::new("l", &[("rgc_goal", "first")]),
            Reading::new("l", &[])
        );
    }

    #[test]
    fn screening_runs_are_the_design_and_the_first_is_literal() {
        let d = Design::mixed(SCREENED.len()).unwrap();
        let runs = screening(&d);
        assert_eq!(runs.len(), 32);
        assert!(runs[0].set.is_empty());
        for (m, n) in [("150", 16), ("100", 8), ("300", 8)] {
            assert_eq!(
                runs.iter().filter(|r| r.value("chunk_limit") == m).count(),
                n,
                "M = {m}"
            );
        }
        for (f, &(o, low, high)) in SCREENED.iter().enumerate() {
            let highs = runs.iter().filter(|r| r.value(o) == high).count();
            assert_eq!(highs, 16, "{o}");
            assert!(
                runs.iter().all(|r| [low, high].contains(&r.value(o))),
                "{o}"
            );
            assert!(choice(o).unwrap().levels.contains(&high), "{o} {f}");
        }
    }

    /// A reading set on Experiment 2 changes its points where the option has an effect
    /// and keeps the k = ∞ baseline shared with the literal reading when the option is
    /// one of the counters'.
    #[test]
    fn a_reading_sets_its_values_on_the_experiment() {
        let o = Overrides::default();
        let literal = Reading::literal()
            .experiment("sweep-k", &o, one_at_a_time_point)
            .unwrap();
        assert_eq!(literal.plan.points.len(), 3);
        let route = Reading::new("r", &[("credit_for", "route")])
            .experiment("sweep-k", &o, one_at_a_time_point)
            .unwrap();
        assert_eq!(route.plan.name, "r/sweep-k");
        let ids = |e: &Experiment| e.plan.points.iter().map(Point::id).collect::<Vec<_>>();
        let (a, b) = (ids(&literal), ids(&route));
        assert_eq!(
            a.iter().filter(|i| b.contains(i)).count(),
            1,
            "only k = inf is shared"
        );
        assert!(route
            .plan
            .points
            .iter()
            .all(|p| p.k == Some(K::Infinite) || p.credit_for == Some(CreditFor::Route)));
        let dotted = Reading::new("d", &[("testbed", "kirke1998-dotted")])
            .experiment("sweep-k", &o, one_at_a_time_point)
            .unwrap();
        assert!(dotted
            .plan
            .points
            .iter()
            .all(|p| p.testbed == "kirke1998-dotted"));
        let all = union(
            "u",
            &[
                Reading::literal(),
                Reading::new("r", &[("credit_for", "route")]),
            ],
            &["sweep-k"],
            &o,
            one_at_a_time_point,
        )
        .unwrap();
        assert_eq!(all.plan.points.len(), 5);
        assert_eq!(all.plan.parts.len(), 2);
    }
}
