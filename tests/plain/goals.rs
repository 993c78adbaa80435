//! §3.3.3, plainly: the ordered goal list with roots, goal generation and the removal
//! of redundant goals, on a vector searched from the front.

use cooplearn::model::testbed::CueId;

use super::memory::Memory;

/// A goal, its root (itself if auto-rooted), and who offered it in an rRGC.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Goal {
    pub cue: CueId,
    pub root: CueId,
    pub offered_by: Option<usize>,
}

impl Goal {
    pub fn auto_rooted(cue: CueId) -> Goal {
        Goal {
            cue,
            root: cue,
            offered_by: None,
        }
    }

    pub fn is_auto_rooted(&self) -> bool {
        self.cue == self.root
    }
}

pub fn contains(goals: &[Goal], cue: CueId) -> bool {
    goals.iter().any(|g| g.cue == cue)
}

pub fn find(goals: &[Goal], cue: CueId) -> Option<Goal> {
    goals.iter().copied().find(|g| g.cue == cue)
}

/// §3.3.3: "a goal cannot be added twice to the list, no matter what its root".
fn push(goals: &mut Vec<Goal>, goal: Goal) {
    if !contains(goals, goal.cue) {
        goals.push(goal);
    }
}

/// §3.3.3: the new goals go to the end, then goal generation runs on each goal added, in
/// list order, including those it adds: the heads of the routes ending in it become
/// goals rooted at it. Returns how many goals were added.
pub fn add_and_generate(goals: &mut Vec<Goal>, new: &[Goal], memory: &Memory) -> usize {
    let start = goals.len();
    for &g in new {
        push(goals, g);
    }
    generate_from(goals, start, memory);
    goals.len() - start
}

/// `regenerate: learn`: generation run again on `cue` if it is still a goal.
pub fn regenerate(goals: &mut Vec<Goal>, cue: CueId, memory: &Memory) -> usize {
    if !contains(goals, cue) {
        return 0;
    }
    let start = goals.len();
    add_heads(goals, cue, memory);
    generate_from(goals, start, memory);
    goals.len() - start
}

fn generate_from(goals: &mut Vec<Goal>, start: usize, memory: &Memory) {
    let mut i = start;
    while i < goals.len() {
        let root = goals[i].cue;
        add_heads(goals, root, memory);
        i += 1;
    }
}

fn add_heads(goals: &mut Vec<Goal>, root: CueId, memory: &Memory) {
    for (head, _) in memory.offers(root) {
        let subgoal = Goal {
            cue: head,
            root,
            offered_by: None,
        };
        push(goals, subgoal);
    }
}

/// §3.3.3: `cue` is reached. If it is a goal it is removed, then "goals whose roots are
/// no longer goals (i.e. which are redundant)" are removed, one at a time from the
/// front of the list, until none is left. Returns the achieved goal and the redundant
/// ones in the order removed.
pub fn achieve(goals: &mut Vec<Goal>, cue: CueId) -> Option<(Goal, Vec<Goal>)> {
    let at = goals.iter().position(|g| g.cue == cue)?;
    let achieved = goals.remove(at);
    let mut redundant = Vec::new();
    loop {
        let gone = goals
            .iter()
            .position(|g| !g.is_auto_rooted() && !contains(goals, g.root));
        match gone {
            Some(i) => redundant.push(goals.remove(i)),
            None => return Some((achieved, redundant)),
        }
    }
}
