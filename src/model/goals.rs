//! The ordered goal list with roots (§3.3.3): goal generation from chunks ending in a goal, and removal of achieved and redundant goals.

use crate::model::memory::Memory;
use crate::model::testbed::CueId;

/// A goal: a cue to reach, with its root, the goal it exists for (§3.3.3). An
/// auto-rooted goal is its own root. A goal offered by another robot in an rRGC also
/// remembers who offered it, so that reaching it can ask that robot for the route with a
/// CM (§3.3.4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Goal {
    pub cue: CueId,
    pub root: CueId,
    pub offered_by: Option<usize>,
}

impl Goal {
    /// A goal that "exists for its own sake" (§3.3.3).
    pub fn auto_rooted(cue: CueId) -> Goal {
        Goal {
            cue,
            root: cue,
            offered_by: None,
        }
    }

    /// A subgoal: reaching `cue` lets the robot reach `root`.
    pub fn rooted_at(cue: CueId, root: CueId) -> Goal {
        Goal {
            cue,
            root,
            offered_by: None,
        }
    }

    pub fn is_auto_rooted(&self) -> bool {
        self.cue == self.root
    }
}

/// §3.3.3: "A robot's goals are held in an ordered list, with goals at the beginning of
/// the list getting first attention." New goals go to the end, and a cue is never in the
/// list twice, "no matter what its root". Because a goal is only ever added while its
/// root is in the list, every goal's root stands before it.
#[derive(Clone, Debug)]
pub struct GoalList {
    goals: Vec<Goal>,
    /// For each cue, its insertion number while it is in the list: list order is
    /// insertion order, so this ranks goals without a search.
    rank: Vec<Option<u32>>,
    next_rank: u32,
}

impl GoalList {
    /// An empty list for a testbed with `cues` cues.
    pub fn new(cues: usize) -> GoalList {
        GoalList {
            goals: Vec::new(),
            rank: vec![None; cues],
            next_rank: 0,
        }
    }

    pub fn len(&self) -> usize {
        self.goals.len()
    }

    pub fn is_empty(&self) -> bool {
        self.goals.is_empty()
    }

    /// The goal at the head of the list, the one an RGC asks about (§3.3.4.1).
    pub fn first(&self) -> Option<&Goal> {
        self.goals.first()
    }

    /// The most recently added goal still in the list (list order is insertion order).
    pub fn newest(&self) -> Option<&Goal> {
        self.goals.last()
    }

    pub fn iter(&self) -> impl Iterator<Item = &Goal> {
        self.goals.iter()
    }

    pub fn contains(&self, cue: CueId) -> bool {
        self.rank[cue.index()].is_some()
    }

    /// Where `cue` stands in the list relative to the other goals (smaller is earlier),
    /// or `None` if it is not a goal.
    #[inline]
    pub fn rank(&self, cue: CueId) -> Option<u32> {
        self.rank[cue.index()]
    }

    pub fn get(&self, cue: CueId) -> Option<&Goal> {
        self.contains(cue)
            .then(|| self.goals.iter().find(|g| g.cue == cue))
            .flatten()
    }

    /// Appends a goal unless its cue is already a goal (§3.3.3). Returns whether it was added.
    fn push(&mut self, goal: Goal) -> bool {
        if self.contains(goal.cue) {
            return false;
        }
        debug_assert!(goal.is_auto_rooted() || self.contains(goal.root));
        self.rank[goal.cue.index()] = Some(self.next_rank);
        self.next_rank += 1;
        self.goals.push(goal);
        true
    }

    /// Adds goals and runs goal generation (§3.3.3) on them: "When a robot is given a new
    /// goal it searches for all chunks *ending* in that goal ... and add[s] the heads of
    /// these chunks as goals at the end of the list", then does the same for each goal so
    /// added, in list order, until no new goal comes: all subgoals in one go. The thesis
    /// calls this only for auto-rooted goals and goals received from another robot, never
    /// for a subgoal on its own (that could recurse without end). Returns how many goals
    /// were added, subgoals included.
    pub fn add_and_generate(
        &mut self,
        goals: impl IntoIterator<Item = Goal>,
        memory: &Memory,
    ) -> usize {
        let start = self.goals.len();
        for g in goals {
            self.push(g);
        }
        self.generate_from(start, memory);
        self.goals.len() - start
    }

    /// Goal generation run again on `cue`, already a goal, as if it had just been added:
    /// the heads of the routes now ending in it become goals rooted at it, and generation
    /// goes on from those (the `regenerate: learn` option, docs/MODEL.md). Returns how
    /// many goals were added.
    pub fn regenerate(&mut self, cue: CueId, memory: &Memory) -> usize {
        if !self.contains(cue) {
            return 0;
        }
        let start = self.goals.len();
        self.add_heads(cue, memory);
        self.generate_from(start, memory);
        self.goals.len() - start
    }

    /// Generation on every goal from index `start` on, in list order, including those it
    /// adds: everything from `start` on is new, in the order the thesis expands it.
    fn generate_from(&mut self, start: usize, memory: &Memory) {
        let mut i = start;
        while i < self.goals.len() {
            self.add_heads(self.goals[i].cue, memory);
            i += 1;
        }
    }

    /// The heads of the routes ending in `root`, as goals rooted at it.
    fn add_heads(&mut self, root: CueId, memory: &Memory) {
        for head in memory.heads_ending_in(root) {
            self.push(Goal::rooted_at(head, root));
        }
    }

    /// §3.3.3: the robot has reached `cue`. If it is a goal, it is removed, and then so
    /// are the goals "whose roots are no longer goals (i.e. which are redundant)", until
    /// none is left. Returns the achieved goal, whose root tells the robot where to head
    /// next.
    ///
    /// One pass in list order suffices for "until none": every root stands before its
    /// subgoals, so by the time a goal is checked its root's fate is already settled.
    pub fn achieve(&mut self, cue: CueId) -> Option<Goal> {
        self.achieve_telling(cue, |_| {})
    }

    /// [`GoalList::achieve`], handing `redundant` each goal the cascade removes, in list
    /// order, so that a recorder hears the list's changes from the rule itself rather
    /// than working the cascade out again (the watch page replays these).
    pub fn achieve_telling(
        &mut self,
        cue: CueId,
        mut redundant: impl FnMut(&Goal),
    ) -> Option<Goal> {
        self.rank[cue.index()]?;
        let pos = self.goals.iter().position(|g| g.cue == cue).unwrap();
        let achieved = self.goals.remove(pos);
        self.rank[cue.index()] = None;
        let rank = &mut self.rank;
        self.goals.retain(|g| {
            let keep = g.is_auto_rooted() || rank[g.root.index()].is_some();
            if !keep {
                rank[g.cue.index()] = None;
                redundant(g);
            }
            keep
        });
        Some(achieved)
    }

    /// The goals as (cue, root) pairs, for tests and traces.
    pub fn pairs(&self) -> Vec<(CueId, CueId)> {
        self.goals.iter().map(|g| (g.cue, g.root)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::memory::{Chunk, Origin};
    use crate::model::robot::Action;
    use crate::model::testbed::Cell;

    // Cue ids named as in the thesis's example.
    const A: CueId = CueId(0);
    const B: CueId = CueId(1);
    const D: CueId = CueId(3);
    const E: CueId = CueId(4);
    const F: CueId = CueId(5);
    const X: CueId = CueId(6);
    const Z: CueId = CueId(7);
    const CUES: usize = 8;

    fn route(m: &mut Memory, from: CueId, to: CueId) {
        m.store(Chunk::route(
            from,
            &[(Action::Forward, Cell::FREE), (Action::Left, Cell::cue(to))],
            Origin::Experience,
        ));
    }

    /// The memory of §3.3.3's example: chunks D→A, E→B, F→B, X→D, Z→D.
    fn thesis_memory() -> Memory {
        let mut m = Memory::new(CUES, 10);
        route(&mut m, D, A);
        route(&mut m, E, B);
        route(&mut m, F, B);
        route(&mut m, X, D);
        route(&mut m, Z, D);
        m
    }

    /// §3.3.3: given goals (A,B) the list becomes (A_A, B_B, D_A, E_B, F_B, X_D, Z_D).
    #[test]
    fn thesis_goal_generation() {
        let m = thesis_memory();
        let mut g = GoalList::new(CUES);
        let added = g.add_and_generate([Goal::auto_rooted(A), Goal::auto_rooted(B)], &m);
        assert_eq!(added, 7);
        assert_eq!(
            g.pairs(),
            vec![(A, A), (B, B), (D, A), (E, B), (F, B), (X, D), (Z, D)]
        );
    }

    /// §3.3.3: reaching Z, then D, then A leaves (B_B, E_B, F_B): X_D goes with D.
    #[test]
    fn thesis_goal_removal() {
        let m = thesis_memory();
        let mut g = GoalList::new(CUES);
        g.add_and_generate([Goal::auto_rooted(A), Goal::auto_rooted(B)], &m);

        let z = g.achieve(Z).unwrap();
        assert_eq!(z.root, D, "Z tells the robot to head for its root D");
        assert_eq!(
            g.pairs(),
            vec![(A, A), (B, B), (D, A), (E, B), (F, B), (X, D)]
        );
        let d = g.achieve(D).unwrap();
        assert_eq!(d.root, A);
        assert_eq!(g.pairs(), vec![(A, A), (B, B), (E, B), (F, B)]);
        let a = g.achieve(A).unwrap();
        assert!(a.is_auto_rooted());
        assert_eq!(g.pairs(), vec![(B, B), (E, B), (F, B)]);
    }

    /// The cascade tells each goal it removes, in list order, and only those: what is
    /// left is the list before, less the achieved goal and the told ones.
    #[test]
    fn the_cascade_tells_what_it_removes() {
        let m = thesis_memory();
        let mut g = GoalList::new(CUES);
        g.add_and_generate([Goal::auto_rooted(A), Goal::auto_rooted(B)], &m);
        let mut told = Vec::new();
        let d = g.achieve_telling(D, |x| told.push((x.cue, x.root)));
        assert_eq!(d.map(|x| x.cue), Some(D));
        assert_eq!(told, [(X, D), (Z, D)]);
        told.clear();
        g.achieve_telling(A, |x| told.push((x.cue, x.root)));
        assert!(told.is_empty(), "A's subgoal D is gone already: {told:?}");
        assert_eq!(g.pairs(), vec![(B, B), (E, B), (F, B)]);
        g.achieve_telling(B, |x| told.push((x.cue, x.root)));
        assert_eq!(told, [(E, B), (F, B)]);
        assert!(g.is_empty());
        assert_eq!(g.achieve_telling(B, |_| panic!("nothing to remove")), None);
    }

    /// Removing a goal deletes its subgoals and their subgoals in turn.
    #[test]
    fn removal_cascades() {
        let m = thesis_memory();
        let mut g = GoalList::new(CUES);
        g.add_and_generate([Goal::auto_rooted(A), Goal::auto_rooted(B)], &m);
        g.achieve(A);
        assert_eq!(g.pairs(), vec![(B, B), (E, B), (F, B)]);
        assert!(!g.contains(X) && !g.contains(Z) && !g.contains(D));
        assert_eq!(g.rank(X), None);
        g.achieve(B);
        assert!(g.is_empty());
    }

    #[test]
    fn reaching_a_non_goal_changes_nothing() {
        let m = thesis_memory();
        let mut g = GoalList::new(CUES);
        g.add_and_generate([Goal::auto_rooted(A)], &m);
        assert_eq!(g.achieve(B), None);
        assert_eq!(g.pairs(), vec![(A, A), (D, A), (X, D), (Z, D)]);
    }

    /// "A goal cannot be added twice to the list, no matter what its root", which stops
    /// loops such as (B_B, E_B, F_B, E_F).
    #[test]
    fn no_goal_twice() {
        let mut m = Memory::new(CUES, 10);
        route(&mut m, E, B);
        route(&mut m, F, B);
        route(&mut m, E, F); // would give E_F
        route(&mut m, B, E); // would give B_E: a loop back to the top
        let mut g = GoalList::new(CUES);
        g.add_and_generate([Goal::auto_rooted(B)], &m);
        assert_eq!(g.pairs(), vec![(B, B), (E, B), (F, B)]);
        // Adding an existing goal again adds nothing and generates nothing.
        assert_eq!(g.add_and_generate([Goal::auto_rooted(E)], &m), 0);
    }

    /// Goal generation runs on a goal received from another robot too, rooted where the
    /// offer said.
    #[test]
    fn generation_from_a_received_goal() {
        let m = thesis_memory();
        let mut g = GoalList::new(CUES);
        g.add_and_generate([Goal::auto_rooted(B)], &m);
        let offered = Goal {
            cue: D,
            root: B,
            offered_by: Some(3),
        };
        assert_eq!(g.add_and_generate([offered], &m), 3);
        assert_eq!(
            g.pairs(),
            vec![(B, B), (E, B), (F, B), (D, B), (X, D), (Z, D)]
        );
        assert_eq!(g.get(D).unwrap().offered_by, Some(3));
        assert_eq!(g.first().unwrap().cue, B);
    }

    /// Generation run again on a goal already listed (`regenerate: learn`): the heads of
    /// the routes now ending in it join as its subgoals, and generation goes on from
    /// them; on a cue that is no goal, or with nothing new, it adds nothing.
    #[test]
    fn regeneration_runs_on_an_existing_goal() {
        let mut g = GoalList::new(CUES);
        let empty = Memory::new(CUES, 10);
        g.add_and_generate([Goal::auto_rooted(A), Goal::auto_rooted(B)], &empty);
        assert_eq!(g.pairs(), vec![(A, A), (B, B)]);
        let m = thesis_memory();
        assert_eq!(g.regenerate(A, &m), 3);
        assert_eq!(g.pairs(), vec![(A, A), (B, B), (D, A), (X, D), (Z, D)]);
        assert_eq!(g.regenerate(E, &m), 0, "E is no goal");
        assert_eq!(g.regenerate(A, &m), 0, "nothing new");
    }

    #[test]
    fn ranks_follow_list_order() {
        let m = thesis_memory();
        let mut g = GoalList::new(CUES);
        g.add_and_generate([Goal::auto_rooted(A), Goal::auto_rooted(B)], &m);
        let order: Vec<_> = g.iter().map(|x| g.rank(x.cue).unwrap()).collect();
        assert!(order.windows(2).all(|w| w[0] < w[1]));
        g.achieve(D);
        let order: Vec<_> = g.iter().map(|x| g.rank(x.cue).unwrap()).collect();
        assert!(order.windows(2).all(|w| w[0] < w[1]));
    }
}
