//! Trial seeds: the text that names a configuration's random stream (its seed key) and the seed of each of its trials.

use crate::experiments::params::Point;
use crate::model::testbed::fnv1a64;

impl Point {
    /// What decides a trial's random stream: everything but the step limit, so a
    /// longer limit reruns the same missions further instead of different ones. The
    /// prefix is frozen (every result ever written depends on it); an option adds
    /// `;name=value` only when it differs from its default, so the thesis's settings
    /// (own credit, the same goal order) and any option added later keep every trial's
    /// seed as it was before the option existed.
    pub fn seed_key(&self) -> String {
        let mut key = format!(
            "testbed={};robots={};goals={};policy={};chunk_limit={}",
            self.testbed_hash,
            self.robots,
            self.goals,
            self.policy().key(),
            self.chunk_limit
        );
        for p in self.options_set() {
            key.push_str(&format!(";{}={}", p.name(), self.get(p)));
        }
        key
    }
}

/// How a plan seeds its trials.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Seeding {
    /// By the whole configuration ([`Point::seed_key`]): every point its own stream.
    #[default]
    Configuration,
    /// Common random numbers ([`Point::common_seed_key`]): trial t of a point gets the
    /// same seed under every reading, so readings are compared on the same streams.
    Common,
}

impl Seeding {
    pub fn is_configuration(&self) -> bool {
        *self == Seeding::Configuration
    }

    /// The seed of trial `trial` of `point` from the base seed `base`.
    pub fn trial_seed(self, base: u64, point: &Point, trial: u32) -> u64 {
        match self {
            Seeding::Configuration => trial_seed(base, point, trial),
            Seeding::Common => {
                let text = format!(
                    "cooplearn-common-v1\0{base}\0{}\0{trial}",
                    point.common_seed_key()
                );
                splitmix64(fnv1a64(text.as_bytes()))
            }
        }
    }
}

impl Point {
    /// What decides a trial's random stream under common random numbers: the point of
    /// the experiment (team, goals and sharing rule with its k and τ) and none of the
    /// reading (testbed, M, the options), so every reading of a point meets the same
    /// streams.
    pub fn common_seed_key(&self) -> String {
        format!(
            "robots={};goals={};policy={}",
            self.robots,
            self.goals,
            self.policy().key()
        )
    }
}

/// A trial's seed: from the base seed, the trial's configuration (its seed key) and
/// its index, and nothing else, so a result does not depend on the thread count, the
/// shard, the order of execution or which other points share the sweep. FNV-1a over
/// the three, finished with SplitMix64 to spread the bits.
pub fn trial_seed(base: u64, point: &Point, trial: u32) -> u64 {
    let text = format!("cooplearn-trial-v1\0{base}\0{}\0{trial}", point.seed_key());
    splitmix64(fnv1a64(text.as_bytes()))
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mission::GoalOrder;
    use crate::model::policy::{Credit, PolicyKind, K};
    use crate::model::testbed::Testbed;

    /// A point of the thesis's testbed, as a spec of these parameters plans it.
    fn point(robots: usize, goals: usize, policy: PolicyKind, k: Option<K>) -> Point {
        let mut p = Point::unset();
        p.testbed = "kirke1998".into();
        p.testbed_hash = format!("{:016x}", Testbed::kirke1998().content_hash());
        p.robots = robots;
        p.goals = goals;
        p.policy = policy;
        p.k = k;
        p.normalised()
    }

    /// Pinned: these seeds were read from the trials.csv of runs before the parameter
    /// table existed (sweep-k, dilemma, policies, sensitivity and the small fixture);
    /// every golden result depends on them.
    /// Under common seeds a reading's options, M and testbed do not move a trial's
    /// seed; the point of the experiment does.
    #[test]
    fn common_seeds_ignore_the_reading() {
        let mut a = point(15, 56, PolicyKind::Local, Some(K::Finite(2.0)));
        let mut b = a.clone();
        b.chunk_limit = 100;
        b.testbed_hash = "0123456789abcdef".into();
        b.goal_order = GoalOrder::Shuffled;
        let common = |p: &Point, t| Seeding::Common.trial_seed(1998, p, t);
        assert_eq!(common(&a, 3), common(&b, 3));
        assert_ne!(trial_seed(1998, &a, 3), trial_seed(1998, &b, 3));
        assert_ne!(common(&a, 3), common(&a, 4));
        a.goals = 48;
        assert_ne!(common(&a, 3), common(&b, 3));
        let c = point(15, 56, PolicyKind::Local, Some(K::Finite(2.5)));
        assert_ne!(common(&c, 3), common(&b, 3));
        assert_eq!(
            Seeding::Configuration.trial_seed(1998, &b, 3),
            trial_seed(1998, &b, 3)
        );
    }

    #[test]
    fn seeds_are_pinned() {
        let local = |k| point(15, 56, PolicyKind::Local, Some(k));
        assert_eq!(
            trial_seed(1998, &local(K::Finite(0.0)), 0),
            14987237420915850308
        );
        assert_eq!(
            trial_seed(1998, &local(K::Finite(0.0)), 1),
            3573344792731975263
        );
        assert_eq!(
            trial_seed(1998, &local(K::Infinite), 0),
            8348995409220903495
        );
        let none = point(15, 8, PolicyKind::None, None);
        assert_eq!(trial_seed(1998, &none, 0), 1606722075415019521);
        let small = point(3, 8, PolicyKind::Local, Some(K::Finite(0.5)));
        assert_eq!(trial_seed(7, &small, 0), 13070571823631589597);
        let mut overheard = local(K::Finite(0.0));
        overheard.credit = Some(Credit::Overheard);
        assert_eq!(trial_seed(1998, &overheard, 0), 5841619889313279503);
        let mut prob = point(15, 56, PolicyKind::Probabilistic, Some(K::Finite(0.0)));
        prob.credit = Some(Credit::Overheard);
        assert_eq!(prob.tau, Some(1.0));
        assert_eq!(trial_seed(1998, &prob, 0), 12602763487278638102);
        let global = point(15, 56, PolicyKind::GlobalC, Some(K::Finite(0.0)));
        assert_eq!(trial_seed(1998, &global, 0), 7240999415442172101);
        let mut shuffled = local(K::Finite(0.5));
        shuffled.goal_order = GoalOrder::Shuffled;
        shuffled.chunk_limit = 100;
        assert_eq!(trial_seed(1998, &shuffled, 0), 10108527498813633422);
    }

    #[test]
    fn seeds_depend_on_configuration_and_index_only() {
        let p = point(15, 56, PolicyKind::Local, Some(K::Finite(0.5)));
        let s = trial_seed(1998, &p, 0);
        assert_ne!(s, trial_seed(1998, &p, 1));
        assert_ne!(s, trial_seed(1999, &p, 0));
        for q in [
            point(14, 56, PolicyKind::Local, Some(K::Finite(0.5))),
            point(15, 55, PolicyKind::Local, Some(K::Finite(0.5))),
            point(15, 56, PolicyKind::Local, Some(K::Finite(1.0))),
            point(15, 56, PolicyKind::GlobalRg, Some(K::Finite(0.5))),
        ] {
            assert_ne!(s, trial_seed(1998, &q, 0), "{}", q.seed_key());
        }
        // The step limit does not change the stream, but it is another configuration.
        let longer = Point {
            max_steps: p.max_steps * 2,
            ..p.clone()
        };
        assert_eq!(s, trial_seed(1998, &longer, 0));
        assert_ne!(p.key(), longer.key());
        assert_ne!(p.id(), longer.id());
        // The testbed enters by its hash, not its name.
        let renamed = Point {
            testbed: "other".into(),
            ..p.clone()
        };
        assert_eq!(s, trial_seed(1998, &renamed, 0));
    }

    /// The thesis's default point keeps the key it had before policies and options
    /// existed; an option away from its default is appended.
    #[test]
    fn seed_keys_are_the_frozen_text() {
        let mut p = point(15, 56, PolicyKind::Local, Some(K::Finite(0.5)));
        assert_eq!(
            p.seed_key(),
            "testbed=eff07ba4e2fff8cf;robots=15;goals=56;policy=local;k=0.5;chunk_limit=150"
        );
        p.credit = Some(Credit::Overheard);
        p.goal_order = GoalOrder::Shuffled;
        assert!(p
            .seed_key()
            .ends_with(";chunk_limit=150;credit=overheard;goal_order=shuffled"));
    }

    /// The options of issue 10 add nothing at their defaults (so every seed above
    /// stands) and `;name=value` each away from it, in column order.
    #[test]
    fn options_enter_the_seed_key_only_away_from_their_default() {
        use crate::model::memory::Mismatch;
        use crate::model::mission::{GoalSequence, StartCells};
        use crate::model::robot::Blocked;
        let base = point(15, 56, PolicyKind::Local, Some(K::Finite(0.5)));
        let frozen =
            "testbed=eff07ba4e2fff8cf;robots=15;goals=56;policy=local;k=0.5;chunk_limit=150";
        let mut p = base.clone();
        p.mismatch = Mismatch::Babble;
        p.blocked = Blocked::Retry;
        p.start_cells = StartCells::First;
        p.goal_list = GoalSequence::Letters;
        p.counter_prior = 0.0;
        assert_eq!(p.seed_key(), frozen);
        let mut seeds = vec![trial_seed(1998, &p, 0)];
        type Change = (&'static str, fn(&mut Point));
        let changes: [Change; 5] = [
            ("mismatch=follow", |p| p.mismatch = Mismatch::Follow),
            ("blocked=cease", |p| p.blocked = Blocked::Cease),
            ("start_cells=spread", |p| p.start_cells = StartCells::Spread),
            ("goal_list=colours", |p| p.goal_list = GoalSequence::Colours),
            ("counter_prior=0.5", |p| p.counter_prior = 0.5),
        ];
        for (text, change) in changes {
            let mut q = base.clone();
            change(&mut q);
            assert_eq!(q.seed_key(), format!("{frozen};{text}"));
            seeds.push(trial_seed(1998, &q, 0));
        }
        let mut all = base.clone();
        for (_, change) in changes {
            change(&mut all);
        }
        assert!(all.seed_key().ends_with(
            ";mismatch=follow;blocked=cease;start_cells=spread;goal_list=colours;counter_prior=0.5"
        ));
        seeds.sort();
        seeds.dedup();
        assert_eq!(seeds.len(), 6, "each option value its own stream");
    }
}
