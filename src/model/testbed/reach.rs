//! Which cues a robot can ever face from its start cell: the free regions the start cells lie in, found once when the testbed is read.

use std::collections::VecDeque;

use super::{CueId, Heading, Testbed};

/// The connected free regions that hold a start cell: the region of each start cell,
/// and of each cue the regions of its approach cells (§3.3.2: a cue is achieved by
/// facing it from a free neighbour).
#[derive(Clone, Debug, Default)]
pub(super) struct Regions {
    /// By start cell, in reading order.
    pub(super) start: Vec<u32>,
    /// By [`CueId`]: the regions from which the cue can be faced (at most four).
    pub(super) cue: Vec<Vec<u32>>,
}

impl Regions {
    /// Labels the free cells reachable from each start cell by moving between free
    /// 4-neighbours; cells no start reaches stay unlabelled.
    pub(super) fn of(t: &Testbed) -> Regions {
        const NONE: u32 = u32::MAX;
        let mut label = vec![NONE; t.cells.len()];
        let mut next = 0;
        let mut start = Vec::with_capacity(t.starts.len());
        let mut queue = VecDeque::new();
        for s in &t.starts {
            let i = t.index(s.x, s.y);
            if label[i] == NONE {
                label[i] = next;
                queue.push_back(i);
                while let Some(c) = queue.pop_front() {
                    for h in Heading::ALL {
                        let n = t.neighbour(c, h);
                        if label[n] == NONE && t.cell(n).is_free() {
                            label[n] = next;
                            queue.push_back(n);
                        }
                    }
                }
                next += 1;
            }
            start.push(label[i]);
        }
        let cue = (0..t.cues.len())
            .map(|id| {
                let mut regions: Vec<u32> = t
                    .approaches(CueId(id as u8))
                    .into_iter()
                    .map(|(n, _)| label[n])
                    .filter(|&r| r != NONE)
                    .collect();
                regions.sort_unstable();
                regions.dedup();
                regions
            })
            .collect();
        Regions { start, cue }
    }
}

impl Testbed {
    /// Whether a robot starting at start cell `start` (reading order) can ever face
    /// `cue`: some cell beside the cue is free and joined to the start by free cells.
    pub fn can_face(&self, start: usize, cue: CueId) -> bool {
        let region = self.regions.start[start];
        self.regions.cue[cue.index()].contains(&region)
    }

    /// Whether any start cell can reach a cell from which `cue` is faced.
    pub fn reachable_cue(&self, cue: CueId) -> bool {
        !self.regions.cue[cue.index()].is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::super::Testbed;
    use super::*;

    /// Cues are obstacles too: B stands between robot 1 and the cell beside D.
    #[test]
    fn each_start_faces_only_the_cues_of_its_region() {
        let text = "\
map:
#######
#v.A..#
#######
#>.B..#
#####D#
colours:
.......
...r...
.......
...b...
.....y.
";
        let t = Testbed::parse("t.txt", text).unwrap();
        let id = |l: char| CueId(t.cues().iter().position(|c| c.letter == l).unwrap() as u8);
        assert!(t.can_face(0, id('A')) && !t.can_face(0, id('B')));
        assert!(t.can_face(1, id('B')) && !t.can_face(1, id('A')));
        assert!(
            !t.can_face(1, id('D')),
            "B blocks the way to D's free neighbour"
        );
        assert!(t.reachable_cue(id('A')) && !t.reachable_cue(id('D')));
        assert_eq!(t.summary().unreachable.len(), 1);
        assert!(t.summary().no_approach.is_empty());
    }
}
