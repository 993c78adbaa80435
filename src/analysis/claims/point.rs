//! A configuration as a claim names it: the parameters it sets, the others taken from the claims' base point.

use crate::experiments::Point;
use crate::model::mission::GoalOrder;
use crate::model::policy::{Credit, PolicyKind, K};

/// A configuration named by the parameters it sets; the others are the base point's.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointSpec {
    pub robots: Option<usize>,
    pub goals: Option<usize>,
    pub chunk_limit: Option<usize>,
    pub goal_order: Option<GoalOrder>,
    pub policy: Option<PolicyKind>,
    pub credit: Option<Credit>,
    pub tau: Option<f64>,
    /// `Some(false)`: no sharing.
    pub sharing: Option<bool>,
    pub k: Option<K>,
}

impl PointSpec {
    /// The parameters it sets, as "name=value" in a fixed order: "robots=3, k=0.5".
    pub fn label(&self) -> String {
        let mut parts: Vec<String> = Vec::new();
        let mut put = |name: &str, v: Option<String>| {
            if let Some(v) = v {
                parts.push(format!("{name}={v}"));
            }
        };
        put("robots", self.robots.map(|v| v.to_string()));
        put("goals", self.goals.map(|v| v.to_string()));
        put("chunk_limit", self.chunk_limit.map(|v| v.to_string()));
        put("goal_order", self.goal_order.map(|v| v.name().to_string()));
        put("policy", self.policy.map(|v| v.name().to_string()));
        put("credit", self.credit.map(|v| v.name().to_string()));
        put("tau", self.tau.map(|v| v.to_string()));
        put("k", self.k.map(|v| v.to_string()));
        if self.sharing == Some(false) {
            parts.push("no sharing".to_string());
        }
        parts.join(", ")
    }

    /// This configuration with every parameter `over` sets replaced by its value.
    pub fn merged(&self, over: &PointSpec) -> PointSpec {
        PointSpec {
            robots: over.robots.or(self.robots),
            goals: over.goals.or(self.goals),
            chunk_limit: over.chunk_limit.or(self.chunk_limit),
            goal_order: over.goal_order.or(self.goal_order),
            policy: over.policy.or(self.policy),
            credit: over.credit.or(self.credit),
            tau: over.tau.or(self.tau),
            sharing: over.sharing.or(if over.k.is_some() {
                Some(true)
            } else {
                self.sharing
            }),
            // No sharing has no k.
            k: if over.sharing == Some(false) {
                None
            } else {
                over.k.or(self.k)
            },
        }
    }

    /// Only the parameters whose values differ from `other`'s.
    pub fn differing(&self, other: &PointSpec) -> PointSpec {
        fn keep<T: PartialEq + Copy>(a: Option<T>, b: Option<T>) -> Option<T> {
            if a == b {
                None
            } else {
                a
            }
        }
        PointSpec {
            robots: keep(self.robots, other.robots),
            goals: keep(self.goals, other.goals),
            chunk_limit: keep(self.chunk_limit, other.chunk_limit),
            goal_order: keep(self.goal_order, other.goal_order),
            policy: keep(self.policy, other.policy),
            credit: keep(self.credit, other.credit),
            tau: keep(self.tau, other.tau),
            sharing: keep(self.sharing, other.sharing),
            k: keep(self.k, other.k),
        }
    }

    /// Whether every parameter this sets has the same value in `other`.
    pub fn within(&self, other: &PointSpec) -> bool {
        fn same<T: PartialEq>(a: &Option<T>, b: &Option<T>) -> bool {
            a.is_none() || a == b
        }
        same(&self.robots, &other.robots)
            && same(&self.goals, &other.goals)
            && same(&self.chunk_limit, &other.chunk_limit)
            && same(&self.goal_order, &other.goal_order)
            && same(&self.policy, &other.policy)
            && same(&self.credit, &other.credit)
            && same(&self.tau, &other.tau)
            && same(&self.sharing, &other.sharing)
            && same(&self.k, &other.k)
    }

    /// Whether `p` has every value this sets.
    pub fn matches(&self, p: &Point) -> bool {
        let sharing = self.sharing.or(self.k.map(|_| true));
        self.robots.is_none_or(|v| v == p.robots)
            && self.goals.is_none_or(|v| v == p.goals)
            && self.chunk_limit.is_none_or(|v| v == p.chunk_limit)
            && self.goal_order.is_none_or(|v| v == p.goal_order)
            && self.policy.is_none_or(|v| v == p.policy)
            && self.credit.is_none_or(|v| Some(v) == p.credit)
            && self.tau.is_none_or(|v| Some(v) == p.tau)
            && sharing.is_none_or(|v| v == p.sharing)
            && self.k.is_none_or(|v| Some(v) == p.k)
    }

    /// `base` with the values this sets. A finite k takes `policy` and `credit` (the
    /// option under test) unless this names its own.
    pub fn apply(&self, base: &Point, policy: PolicyKind, credit: Option<Credit>) -> Point {
        let mut p = base.clone();
        p.robots = self.robots.unwrap_or(p.robots);
        p.goals = self.goals.unwrap_or(p.goals);
        p.chunk_limit = self.chunk_limit.unwrap_or(p.chunk_limit);
        p.goal_order = self.goal_order.unwrap_or(p.goal_order);
        if let Some(k) = self.k {
            p.sharing = true;
            p.k = Some(k);
            if k != K::Infinite {
                p.policy = policy;
                p.credit = credit;
            }
        }
        if let Some(policy) = self.policy {
            p.policy = policy;
        }
        if self.credit.is_some() {
            p.credit = self.credit;
        }
        if self.tau.is_some() {
            p.tau = self.tau;
        }
        if self.sharing == Some(false) {
            p.sharing = false;
        }
        p.normalised()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_merge_match_and_label() {
        let p = PointSpec {
            robots: Some(3),
            k: Some(K::Finite(0.5)),
            ..PointSpec::default()
        };
        let against = PointSpec {
            k: Some(K::Finite(2.0)),
            ..PointSpec::default()
        };
        assert_eq!(p.merged(&against).label(), "robots=3, k=2");
        let none = PointSpec {
            sharing: Some(false),
            ..PointSpec::default()
        };
        assert_eq!(p.merged(&none).label(), "robots=3, no sharing");
        assert_eq!(p.differing(&p.merged(&against)).label(), "k=0.5");
        assert!(against.within(&p.merged(&against)));
        assert!(!against.within(&p));
    }
}
