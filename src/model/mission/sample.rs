//! Beyond the thesis (§5.2, issue 22 item 5): each robot's utility to the team sampled as the mission runs, the rows of a sweep's `series.csv`.

use serde::{Deserialize, Serialize};

use crate::model::record::{next_row, Recorder};

use super::{Mission, MissionResult};

/// One robot at one step: what its peers' counters say of it (§5.2's "utility") and
/// how far it is from done.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotSample {
    pub step: u64,
    pub robot: usize,
    /// Whether a fault of the robot is in force at this step.
    pub faulty: bool,
    /// §5.2: u_i, the mean over its peers j of c[j][i] (the prior included).
    pub utility: f64,
    /// u_i over the team's mean utility; empty while that mean is 0.
    pub relative_utility: Option<f64>,
    /// Σ_j c[j][i]: the credits its peers hold for it.
    pub credits_received: u64,
    /// Goals still on its list.
    pub goals_left: usize,
}

impl<R: Recorder> Mission<'_, R> {
    /// Every robot now, in index order.
    pub fn samples(&self) -> Vec<RobotSample> {
        let relative = self.counters.relative_utilities();
        (0..self.team.len())
            .map(|i| RobotSample {
                step: self.time,
                robot: i,
                faulty: self.is_faulty(i),
                utility: self.counters.utility(i),
                relative_utility: relative.as_ref().map(|r| r[i]),
                credits_received: (0..self.team.len())
                    .filter(|&j| j != i)
                    .map(|j| u64::from(self.counters.get(j, i)))
                    .sum(),
                goals_left: self.team[i].goals.len(),
            })
            .collect()
    }

    /// Runs the mission to its end, handing `sampled` the team's samples at step 0,
    /// every `every` steps and at the last step, the steps `run --series` writes its
    /// rows at ([`next_row`]). Between two samples the mission runs the step loop it
    /// would run unsampled ([`Mission::run`]), so sampling changes nothing it does.
    pub fn run_sampled(
        mut self,
        every: u64,
        mut sampled: impl FnMut(Vec<RobotSample>),
    ) -> MissionResult {
        let last = self.config.max_steps;
        let mut at = 0;
        sampled(self.samples());
        while let Some(next) = next_row(at, every, last) {
            if self.is_over() {
                break;
            }
            self.run_through(next);
            at = next;
            sampled(self.samples());
        }
        self.result()
    }

    /// Steps until the mission is over or has taken `limit` steps, in the step loop
    /// [`Mission::run`] would choose.
    pub(super) fn run_until(&mut self, limit: u64) {
        by_kind!(self, run_as_until, limit)
    }

    #[inline(never)]
    fn run_as_until<const CEASE: bool, const TROUBLED: bool, const DIRECTED: bool>(
        &mut self,
        limit: u64,
    ) {
        while !self.is_over() && self.time < limit {
            self.step_as::<CEASE, TROUBLED, DIRECTED>();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::config;
    use super::*;
    use crate::model::mission::{AlarmRule, Fault, FaultKind, Malfunction};
    use crate::model::policy::{Policy, K};
    use crate::model::testbed::Testbed;

    fn mission(t: &Testbed) -> Mission<'_> {
        let mut m = Mission::new(t, config(6, 8, Policy::Local { k: K::Finite(0.5) }), 7).unwrap();
        m.set_malfunction(Malfunction {
            faults: vec![Fault {
                robot: 1,
                kind: FaultKind::BrokenTransmitter,
                severity: 1.0,
                from: 300,
            }],
            alarm: Some(AlarmRule {
                theta: 0.5,
                window: 2,
                warmup: 200,
            }),
            downgrade: 0,
        })
        .unwrap();
        m
    }

    /// Sampling leaves the mission as it was, and its rows fall where `run --series`
    /// puts its own: step 0, every N steps, the last step.
    #[test]
    fn sampling_changes_nothing_and_falls_every_n_steps() {
        let t = Testbed::kirke1998();
        let plain = mission(&t).run();
        let mut rows = Vec::new();
        let sampled = mission(&t).run_sampled(250, |s| rows.extend(s));
        assert_eq!(plain, sampled);
        let steps: Vec<u64> = rows.iter().map(|r| r.step).step_by(6).collect();
        let mut want: Vec<u64> = (0..=plain.steps_run).step_by(250).collect();
        if *want.last().unwrap() != plain.steps_run {
            want.push(plain.steps_run);
        }
        assert_eq!(steps, want);
        assert!(rows
            .iter()
            .all(|r| r.faulty == (r.robot == 1 && r.step >= 300)));
        let end = &rows[rows.len() - 6..];
        for (r, robot) in end.iter().zip(&plain.robots) {
            assert_eq!(r.goals_left, robot.goals_left);
        }
        let credited: u64 = end.iter().map(|r| r.credits_received).sum();
        assert!(credited > 0, "a sharing team credits someone");
        let mean: f64 = end.iter().map(|r| r.relative_utility.unwrap()).sum::<f64>() / 6.0;
        assert!(
            (mean - 1.0).abs() < 1e-9,
            "relative utilities average 1: {mean}"
        );
    }
}
