//! A point with what has no effect dropped ([`Point::normalised`]), so that equal missions have equal keys.

use crate::experiments::Point;
use crate::model::mission::{CreditFor, OwnRoute, RgcGoal};
use crate::model::policy::{Credit, PolicyKind, DEFAULT_TAU, K};

impl Point {
    /// The point with what has no effect dropped, so equal missions have equal keys:
    /// without sharing the policy is none and has no k; at k = ∞ every policy is plain
    /// sharing (the local rule, own credit); τ belongs to the probabilistic policy and
    /// the credit option to the policies that keep peer counters, and the counter
    /// prior to those at finite k. A policy of "none" is the same as no sharing.
    pub fn normalised(mut self) -> Point {
        self.fill_faults();
        self.fill_search();
        if self.policy == PolicyKind::None {
            self.sharing = false;
        }
        if !self.sharing {
            self.policy = PolicyKind::None;
            self.k = None;
        }
        // At k = ∞ every policy always answers and never abstains: plain map sharing, the
        // thesis's k = ∞, whichever policy and credit rule are named.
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
        self.normalise_options();
        // The counters start at the prior; only a finite k compares them.
        if !self.policy().uses_peer_counters() || self.k == Some(K::Infinite) {
            self.counter_prior = 0.0;
        }
        self
    }

    /// The options of the exchange where they have an effect (docs/MODEL.md, "Options
    /// of the exchange"). What earns a credit matters where the credit option does (at
    /// k = ∞ a credit is never looked at). Without sharing there is no RGC, rRGC or SAS,
    /// so only the pick among a robot's own routes is left: `own_route: asked` prefers
    /// the route to the goal it would ask about, which is the route `any` takes unless
    /// that goal is the newest, so the two matter only as `newest` with `asked`.
    fn normalise_options(&mut self) {
        if self.sharing && self.k == Some(K::Infinite) {
            self.credit_for = Some(CreditFor::Answer);
        }
        if self.credit.is_some() {
            self.credit_for.get_or_insert_default();
        } else {
            self.credit_for = None;
        }
        if self.sharing {
            self.rgc_goal.get_or_insert_default();
            self.rgc_when.get_or_insert_default();
            self.own_route.get_or_insert_default();
            self.finished_answer.get_or_insert_default();
            self.known_offer.get_or_insert_default();
            self.regenerate.get_or_insert_default();
            return;
        }
        self.rgc_when = None;
        self.finished_answer = None;
        self.known_offer = None;
        self.regenerate = None;
        let own_pick = (self.rgc_goal, self.own_route);
        if own_pick != (Some(RgcGoal::Newest), Some(OwnRoute::Asked)) {
            self.rgc_goal = None;
            self.own_route = None;
        }
    }
}
