//! A configuration as a claim names it: the parameters it sets, any of the parameter table's, the others taken from the claims' base point and the folder's reading.

use crate::experiments::{Param, ParamValue, Point};
use crate::model::policy::{Credit, PolicyKind, K};

/// A configuration named by the parameters it sets; the others are the base point's.
/// It is a view of the one parameter table: `values` holds a value for every
/// parameter, and `given` says which of them the claim sets, in [`Param::ALL`] order.
#[derive(Clone, Debug)]
pub struct PointSpec {
    given: Vec<Param>,
    values: Point,
}

impl Default for PointSpec {
    fn default() -> PointSpec {
        PointSpec {
            given: Vec::new(),
            values: Point::unset(),
        }
    }
}

/// Two configurations are the same when they set the same parameters to the same
/// values; what they leave unset does not count.
impl PartialEq for PointSpec {
    fn eq(&self, other: &PointSpec) -> bool {
        self.given == other.given && self.given.iter().all(|&p| self.get(p) == other.get(p))
    }
}

impl PointSpec {
    /// The parameters `given` as `values` has them.
    pub fn of(values: Point, given: impl IntoIterator<Item = Param>) -> PointSpec {
        let mut spec = PointSpec {
            given: Vec::new(),
            values,
        };
        for p in given {
            spec.mark(p);
        }
        spec
    }

    /// The configuration that sets only k.
    pub fn k(k: K) -> PointSpec {
        let mut values = Point::unset();
        values.k = Some(k);
        PointSpec::of(values, [Param::K])
    }

    /// Whether it sets `p`.
    pub fn sets(&self, p: Param) -> bool {
        self.given.contains(&p)
    }

    /// The parameters it sets, in [`Param::ALL`] order.
    pub fn given(&self) -> &[Param] {
        &self.given
    }

    /// Every parameter's value: those it sets, and the unset point's for the rest.
    pub(crate) fn values(&self) -> &Point {
        &self.values
    }

    /// Its value of `p` (the unset point's, where it does not set `p`).
    pub fn get(&self, p: Param) -> ParamValue {
        self.values.get(p)
    }

    /// Its value of k, if it sets k.
    pub fn k_value(&self) -> Option<K> {
        self.values.k.filter(|_| self.sets(Param::K))
    }

    /// Whether it says there is no sharing.
    fn no_sharing(&self) -> bool {
        self.sets(Param::Sharing) && !self.values.sharing
    }

    /// Marks `p` as set, keeping [`Param::ALL`] order.
    fn mark(&mut self, p: Param) {
        if !self.sets(p) {
            self.given.push(p);
            self.given
                .sort_by_key(|q| Param::ALL.iter().position(|a| a == q));
        }
    }

    fn unmark(&mut self, p: Param) {
        self.given.retain(|&q| q != p);
    }

    /// The parameters it sets, as "name=value" in [`Param::ALL`] order: "robots=3,
    /// k=0.5"; no sharing as "no sharing", last.
    pub fn label(&self) -> String {
        let mut parts: Vec<String> = self
            .given
            .iter()
            .filter(|&&p| p != Param::Sharing)
            .map(|&p| format!("{}={}", p.name(), self.get(p)))
            .collect();
        if self.no_sharing() {
            parts.push("no sharing".to_string());
        }
        parts.join(", ")
    }

    /// This configuration with every parameter `over` sets replaced by its value. A k
    /// means sharing; no sharing has no k.
    pub fn merged(&self, over: &PointSpec) -> PointSpec {
        let mut m = self.clone();
        for &p in &over.given {
            m.values.take(&over.values, p);
            m.mark(p);
        }
        if over.sets(Param::K) && !over.sets(Param::Sharing) {
            m.values.sharing = true;
            m.mark(Param::Sharing);
        }
        if over.no_sharing() {
            m.unmark(Param::K);
        }
        m
    }

    /// Only the parameters whose values differ from `other`'s.
    pub fn differing(&self, other: &PointSpec) -> PointSpec {
        let mut d = self.clone();
        d.given
            .retain(|&p| !(other.sets(p) && other.get(p) == self.get(p)));
        d
    }

    /// Whether every parameter this sets has the same value in `other`.
    pub fn within(&self, other: &PointSpec) -> bool {
        self.given
            .iter()
            .all(|&p| other.sets(p) && other.get(p) == self.get(p))
    }

    /// Whether `p` has every value this sets (a k means sharing).
    pub fn matches(&self, p: &Point) -> bool {
        let sharing = self.sets(Param::K) && !self.sets(Param::Sharing);
        (!sharing || p.sharing) && self.given.iter().all(|&q| p.get(q) == self.get(q))
    }

    /// `base` with the values this sets. A finite k takes `policy` and `credit` (the
    /// option under test) unless this names its own.
    pub fn apply(&self, base: &Point, policy: PolicyKind, credit: Option<Credit>) -> Point {
        let mut p = base.clone();
        if let Some(k) = self.k_value() {
            p.sharing = true;
            p.k = Some(k);
            if k != K::Infinite {
                p.policy = policy;
                p.credit = credit;
            }
        }
        for &q in &self.given {
            if q != Param::K && q != Param::Sharing {
                p.take(&self.values, q);
            }
        }
        if self.no_sharing() {
            p.sharing = false;
        }
        p.normalised()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(set: impl Fn(&mut Point), given: &[Param]) -> PointSpec {
        let mut values = Point::unset();
        set(&mut values);
        PointSpec::of(values, given.iter().copied())
    }

    #[test]
    fn points_merge_match_and_label() {
        let p = spec(
            |v| {
                v.robots = 3;
                v.k = Some(K::Finite(0.5));
            },
            &[Param::K, Param::Robots],
        );
        let against = PointSpec::k(K::Finite(2.0));
        assert_eq!(p.merged(&against).label(), "robots=3, k=2");
        let none = spec(|v| v.sharing = false, &[Param::Sharing]);
        assert_eq!(p.merged(&none).label(), "robots=3, no sharing");
        assert_eq!(p.differing(&p.merged(&against)).label(), "k=0.5");
        assert!(against.within(&p.merged(&against)));
        assert!(!against.within(&p));
    }

    /// Any parameter of the table can be named, and is set, matched and labelled like
    /// the thesis's own.
    #[test]
    fn a_claim_may_name_any_option() {
        use crate::model::mission::CreditFor;
        let route = spec(
            |v| {
                v.credit_for = Some(CreditFor::Route);
                v.counter_prior = 1.0;
                v.k = Some(K::Finite(2.0));
            },
            &[Param::CounterPrior, Param::CreditFor, Param::K],
        );
        assert_eq!(route.label(), "credit_for=route, counter_prior=1, k=2");
        let base = Point::unset().normalised();
        let p = route.apply(&base, PolicyKind::Local, Some(Credit::Overheard));
        assert_eq!(
            (p.credit, p.credit_for, p.counter_prior, p.k),
            (
                Some(Credit::Overheard),
                Some(CreditFor::Route),
                1.0,
                Some(K::Finite(2.0))
            )
        );
        assert!(route.matches(&p));
        let mut other = p.clone();
        other.credit_for = Some(CreditFor::Offer);
        assert!(!route.matches(&other));
        // At k = ∞ the options that need counters are dropped, as the plan drops them.
        let inf = route.merged(&PointSpec::k(K::Infinite));
        let q = inf.apply(&base, PolicyKind::Local, Some(Credit::Overheard));
        assert_eq!((q.credit, q.counter_prior), (Some(Credit::Own), 0.0));
    }
}
