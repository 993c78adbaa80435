//! A plan's units of work, (point, trial) pairs in plan order, a shard's part of them, and records sorted into that order.

use std::collections::HashMap;

use crate::experiments::shard::Shard;
use crate::experiments::trials::TrialRecord;
use crate::experiments::{Plan, PointId};

/// A (point, trial) pair: the unit of parallel work.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unit {
    pub point: usize,
    pub trial: u32,
}

impl Unit {
    /// The unit's position in plan order.
    pub fn index(&self, plan: &Plan) -> usize {
        self.point * plan.trials as usize + self.trial as usize
    }
}

/// The units of `plan` in plan order, those of `shard` only if given. A unit's shard
/// goes by its place in trial-major order (every point's trial 0, then every point's
/// trial 1, ...), which does not depend on the number of trials: a plan with more
/// trials per point keeps each of a shard's trials in that shard, so the recheck of a
/// sharded `reproduce` starts from its own shard's main trials.
pub fn units(plan: &Plan, shard: Option<Shard>) -> Vec<Unit> {
    let points = plan.points.len();
    (0..points)
        .flat_map(|point| (0..plan.trials).map(move |trial| Unit { point, trial }))
        .filter(|u| shard.is_none_or(|s| s.holds(u.trial as usize * points + u.point)))
        .collect()
}

/// The position of each point of a plan in plan order, by its typed key, to sort
/// records by.
pub struct Order {
    points: HashMap<PointId, usize>,
    trials: u32,
}

impl Order {
    pub fn of(plan: &Plan) -> Order {
        let mut points = HashMap::with_capacity(plan.points.len());
        for (i, p) in plan.points.iter().enumerate() {
            points.entry(p.id()).or_insert(i);
        }
        Order {
            points,
            trials: plan.trials,
        }
    }

    /// Where a record's trial comes in plan order, `None` if the plan has no such trial.
    pub fn position(&self, r: &TrialRecord) -> Option<usize> {
        if r.trial >= self.trials {
            return None;
        }
        let i = *self.points.get(&r.point().id())?;
        Some(i * self.trials as usize + r.trial as usize)
    }

    /// Sorts records into plan order and drops any repeat of a (point, trial).
    pub fn sorted(&self, mut records: Vec<TrialRecord>) -> Vec<TrialRecord> {
        let pos = |r: &TrialRecord| self.position(r).unwrap_or(usize::MAX);
        records.sort_by_key(pos);
        records.dedup_by(|a, b| pos(a) == pos(b));
        records
    }
}
