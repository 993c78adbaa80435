//! How a robot with nothing to recall explores (§3.3.2 motor babble, §5.2 directed search): at random, or towards a goal it sees at a distance.
//!
//! The thesis's robots babble: "motor babble" draws each action from the §3.3.1
//! distribution (§3.3.2). §5.2 proposes "more deterministic search algorithms ... which
//! can detect goals at a distance and move towards them", which "would give a clearer
//! view of the effects of co-operative learning, instead of the 'blurred' view given by
//! a totally random algorithm". [`Exploration::Directed`] is that reading
//! (docs/MODEL.md, "Directed search"). The command line and specs call the option
//! `--search` / `search`, as issue 23 names it; in the model it is the robot's
//! *exploration*, since `search` is the search over readings (`crate::search`).

use crate::model::robot::{Action, Pose};
use crate::model::testbed::{CueId, Heading, Testbed};

model_option! {
    /// How a robot moves when it has no SAP to recall (the `--search` option, spec key
    /// `search`; docs/MODEL.md, "Directed search").
    Exploration, "a search", not_a_search {
        /// §3.3.2 "motor babble": every action drawn from the §3.3.1 distribution, as the
        /// thesis's robots do.
        Random,
        /// §5.2: a robot that sees one of its goals within the sense radius along a free
        /// line of sight moves towards it ([`toward_goal`]); otherwise it babbles.
        Directed,
    }
}

/// The sense radius a directed robot has when none is given, in cells: a third of the
/// thesis's testbed's height (33 cells), so a robot sees across most of a room but not
/// the whole testbed (docs/MODEL.md, "Directed search").
pub const DEFAULT_SENSE_RADIUS: u32 = 10;

/// The four lines of sight from a robot, in the order ties between goals at the same
/// distance are broken: ahead, right, left, behind (fewest turns first, right before
/// left), each with the action that starts towards a cue seen along it. A cue behind is
/// turned to by the right, as `Back` would move towards it without ever facing it.
const RAYS: [(u8, Action); 4] = [
    (0, Action::Forward),
    (1, Action::Right),
    (3, Action::Left),
    (2, Action::Right),
];

/// §5.2, "detect goals at a distance and move towards them": the action that takes a
/// robot at `pose` towards the nearest cue for which `is_goal` holds among those it
/// sees, or `None` if it sees none.
///
/// The robot sees along the four lines its body can face (ahead, right, left, behind),
/// up to `radius` cells: a line goes on through free cells (other robots pass through
/// each other, §3.3.1, so they hide nothing) and ends at the first obstacle or cue, which
/// hides what is beyond. A cue is reached only by facing it from a neighbouring cell
/// (§3.3.2.1), so a cue in line with the robot is one it can walk straight to: it turns
/// to face the line (right for a cue behind), then goes forward until it faces the cue.
/// The nearest goal wins; at equal distances, the first line in the order ahead, right,
/// left, behind. A goal the robot already faces from the next cell is not one it can
/// arrive at by moving (a bump is no arrival, docs/MODEL.md "Arriving at a cue"), so it
/// is not counted as in view. Nothing is drawn from any generator.
pub fn toward_goal(
    pose: Pose,
    testbed: &Testbed,
    radius: u32,
    is_goal: impl Fn(CueId) -> bool,
) -> Option<Action> {
    goal_in_view(pose, testbed, radius, is_goal).map(|(_, action)| action)
}

/// [`toward_goal`], with the goal it steps towards: the nearest goal in view and the
/// action that takes the robot towards it.
pub fn goal_in_view(
    pose: Pose,
    testbed: &Testbed,
    radius: u32,
    is_goal: impl Fn(CueId) -> bool,
) -> Option<(CueId, Action)> {
    let mut best: Option<(u32, CueId, Action)> = None;
    for (quarters, action) in RAYS {
        let heading: Heading = pose.heading.turned(quarters);
        let mut cell = pose.cell;
        for distance in 1..=radius {
            if best.is_some_and(|(d, ..)| distance >= d) {
                break;
            }
            cell = testbed.neighbour(cell, heading);
            let seen = testbed.cell(cell);
            if seen.is_free() {
                continue;
            }
            let facing_it = quarters == 0 && distance == 1;
            if let Some(cue) = seen.as_cue() {
                if is_goal(cue) && !facing_it {
                    best = Some((distance, cue, action));
                }
            }
            break;
        }
    }
    best.map(|(_, cue, action)| (cue, action))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::testbed::{Cell, Colour, Cue};

    /// A room with [A,red] on the east side of row 2 and [B,red] at the bottom of
    /// column 1, a wall cell at (3, 3).
    const ROOM: &str = "\
map:
#########
#>.....A#
#.......#
#..#....#
#.......#
#B......#
#########
colours:
.........
.......r.
.........
.........
.........
.r.......
.........
";

    fn room() -> Testbed {
        Testbed::parse("room.txt", ROOM).unwrap()
    }

    fn cue(t: &Testbed, letter: char) -> CueId {
        t.cue_id(Cue {
            letter,
            colour: Colour::Red,
        })
        .unwrap()
    }

    fn at(t: &Testbed, x: usize, y: usize, heading: Heading) -> Pose {
        Pose {
            cell: t.index(x, y),
            heading,
        }
    }

    /// A goal straight ahead within the radius: forward; out of the radius: nothing.
    #[test]
    fn a_goal_ahead_draws_the_robot_forward() {
        let t = room();
        let a = cue(&t, 'A');
        let pose = at(&t, 2, 1, Heading::East);
        assert_eq!(toward_goal(pose, &t, 10, |c| c == a), Some(Action::Forward));
        assert_eq!(toward_goal(pose, &t, 4, |c| c == a), None, "5 cells away");
        assert_eq!(toward_goal(pose, &t, 5, |c| c == a), Some(Action::Forward));
        assert_eq!(toward_goal(pose, &t, 10, |_| false), None, "not a goal");
    }

    /// A goal to the side or behind: the robot turns towards its line first (right for
    /// one behind).
    #[test]
    fn a_goal_to_the_side_or_behind_turns_the_robot() {
        let t = room();
        let a = cue(&t, 'A');
        let goal = |c: CueId| c == a;
        assert_eq!(
            toward_goal(at(&t, 3, 1, Heading::North), &t, 10, goal),
            Some(Action::Right)
        );
        assert_eq!(
            toward_goal(at(&t, 3, 1, Heading::South), &t, 10, goal),
            Some(Action::Left)
        );
        assert_eq!(
            toward_goal(at(&t, 3, 1, Heading::West), &t, 10, goal),
            Some(Action::Right)
        );
    }

    /// An obstacle on the line hides the cue beyond it, and so does another cue.
    #[test]
    fn a_wall_blocks_the_line_of_sight() {
        let t = room();
        let b = cue(&t, 'B');
        // From (3, 1) facing south, (3, 3) is a wall between the robot and row 5.
        let above_wall = at(&t, 3, 1, Heading::South);
        assert_eq!(t.cell(t.index(3, 3)), Cell::OBSTACLE);
        assert_eq!(toward_goal(above_wall, &t, 10, |c| c == b), None);
        // From (1, 1) facing south the column down to B is free.
        assert_eq!(
            toward_goal(at(&t, 1, 1, Heading::South), &t, 10, |c| c == b),
            Some(Action::Forward)
        );
        // Along row 5 nothing stands between (4, 5) and B.
        assert_eq!(
            toward_goal(at(&t, 4, 5, Heading::West), &t, 10, |c| c == b),
            Some(Action::Forward)
        );
    }

    /// The nearest goal wins; at equal distances ahead comes before right, right before
    /// left.
    #[test]
    fn the_nearest_goal_wins_and_ties_go_ahead_then_right() {
        let t = room();
        let (a, b) = (cue(&t, 'A'), cue(&t, 'B'));
        let both = |c: CueId| c == a || c == b;
        // At (1, 1) facing east: A is 6 cells ahead, B 4 cells to the right (south).
        assert_eq!(
            toward_goal(at(&t, 1, 1, Heading::East), &t, 10, both),
            Some(Action::Right)
        );
        // At (1, 4) facing north, B is 1 cell behind: turn right (then right again).
        assert_eq!(
            toward_goal(at(&t, 1, 4, Heading::North), &t, 10, both),
            Some(Action::Right)
        );
        // A tie: a corridor with a goal one cell either side of the robot.
        let text = "map:\n#####\n#A>A#\n#####\ncolours:\n.....\n.r.g.\n.....\n";
        let two = Testbed::parse("two.txt", text).unwrap();
        let middle = |h| at(&two, 2, 1, h);
        let any = |_: CueId| true;
        assert_eq!(
            toward_goal(middle(Heading::North), &two, 10, any),
            Some(Action::Right),
            "east (right) before west (left)"
        );
        assert_eq!(
            toward_goal(middle(Heading::South), &two, 10, any),
            Some(Action::Right),
            "west is now right"
        );
    }

    /// A goal the robot already faces from the next cell is not in view: moving cannot
    /// arrive there.
    #[test]
    fn a_goal_already_faced_is_not_in_view() {
        let t = room();
        let a = cue(&t, 'A');
        assert_eq!(
            toward_goal(at(&t, 6, 1, Heading::East), &t, 10, |c| c == a),
            None
        );
        // Facing away from it, one cell off, it is one turn behind: right.
        assert_eq!(
            toward_goal(at(&t, 6, 1, Heading::West), &t, 10, |c| c == a),
            Some(Action::Right)
        );
    }
}
