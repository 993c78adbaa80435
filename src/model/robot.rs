//! The robot's body (§3.3.1): its pose, its four actions drawn from the thesis's distribution, motion and sensing of the cell in front.

use rand::Rng;
use serde::Serialize;

use crate::model::testbed::{Cell, Heading, Start, Testbed, STAY};

/// One of the robot's four movements (§3.3.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, strum::Display)]
#[serde(rename_all = "lowercase")]
#[strum(serialize_all = "lowercase")]
pub enum Action {
    Forward,
    Right,
    Left,
    Back,
}

/// §3.3.1: "(0.66,0.16,0.16,0.02) for (Forwards, Right 90, Left 90, Backwards)", as
/// cumulative thresholds on a 2^32 scale: a uniform `u32` below `FORWARD` is forward,
/// below `RIGHT` is right, below `LEFT` is left, and the rest (0.02) is back.
/// Each threshold is the probability times 2^32, rounded down.
const FORWARD: u32 = 2_834_678_415; // 0.66
const RIGHT: u32 = FORWARD + 687_194_767; // + 0.16
const LEFT: u32 = RIGHT + 687_194_767; // + 0.16

/// Per action, in the order of [`Action::ALL`] (forward, right, left, back): the
/// quarter turns clockwise it makes, the quarter turns from the heading of the cell it
/// moves towards, and whether it moves at all.
const TURN: [u8; 4] = [0, 1, 3, 0];
const MOVE_TURN: [u8; 4] = [0, 0, 0, 2];
const MOVES: [bool; 4] = [true, false, false, true];

/// What an action does from a heading: the direction it moves towards
/// ([`STAY`] for a turn) and the heading it leaves.
#[derive(Clone, Copy)]
struct Motion {
    towards: u8,
    heading: Heading,
}

/// [`Motion`] for every heading and action, at `heading × 4 + action`, from the tables above.
const MOTION: [Motion; 16] = {
    let mut table = [Motion {
        towards: STAY,
        heading: Heading::North,
    }; 16];
    let mut i = 0;
    while i < 16 {
        let (h, a) = (Heading::North.turned(i as u8 >> 2), i & 3);
        table[i] = Motion {
            towards: if MOVES[a] {
                h.turned(MOVE_TURN[a]) as u8
            } else {
                STAY
            },
            heading: h.turned(TURN[a]),
        };
        i += 1;
    }
    table
};

impl Action {
    pub const ALL: [Action; 4] = [Action::Forward, Action::Right, Action::Left, Action::Back];

    /// The thesis's probabilities, in the order of [`Action::ALL`].
    pub const PROBABILITIES: [f64; 4] = [0.66, 0.16, 0.16, 0.02];

    /// §3.3.2 "motor babble": an action drawn from the §3.3.1 distribution, with one
    /// `u32` from the generator.
    #[inline]
    pub fn babble<R: Rng + ?Sized>(rng: &mut R) -> Action {
        Action::from_u32(rng.next_u32())
    }

    /// §3.3.2: "A robot can detect an obstacle by contact, and will then cease trying to
    /// move into the obstacle": the §3.3.1 distribution without forward, renormalised
    /// (right, left and back with 0.16, 0.16 and 0.02 out of 0.34). One `u32`, as
    /// [`Action::babble`] draws, scaled onto the part of the scale above `FORWARD`, so
    /// the three keep their thresholds' proportions exactly.
    #[inline]
    pub fn babble_except_forward<R: Rng + ?Sized>(rng: &mut R) -> Action {
        Action::babble_facing(true, rng)
    }

    /// §3.3.2: [`Action::babble_except_forward`] if `blocked`, else [`Action::babble`],
    /// from the one `u32` both draw. Whether a babbling robot is blocked is as random as
    /// its walk, so the choice is a conditional move, not a branch mispredicted on every
    /// few babbles under `--blocked cease`.
    #[inline]
    pub fn babble_facing<R: Rng + ?Sized>(blocked: bool, rng: &mut R) -> Action {
        const ABOVE_FORWARD: u64 = (1 << 32) - FORWARD as u64;
        let u = rng.next_u32();
        let except_forward = FORWARD + ((u64::from(u) * ABOVE_FORWARD) >> 32) as u32;
        Action::from_u32(std::hint::select_unpredictable(blocked, except_forward, u))
    }

    #[inline]
    fn from_u32(u: u32) -> Action {
        // A match rather than an index into `ALL`, which the compiler turns into plain
        // arithmetic.
        match (u >= FORWARD) as u8 + (u >= RIGHT) as u8 + (u >= LEFT) as u8 {
            0 => Action::Forward,
            1 => Action::Right,
            2 => Action::Left,
            _ => Action::Back,
        }
    }
}

model_option! {
    /// What a babbling robot does when the cell in front is an obstacle or a cue (the
    /// `--blocked` option; §3.3.2 says only that it "will then cease trying to move into the
    /// obstacle"; docs/MODEL.md, "Options of the robot and the set-up", `blocked`).
    Blocked, "a blocked-robot rule", not_a_blocked {
        /// It draws from the §3.3.1 distribution as anywhere: forward, with probability
        /// 0.66, bumps and leaves it where it is.
        Retry,
        /// Until its pose changes it draws among the other three actions
        /// ([`Action::babble_except_forward`]).
        Cease,
    }
}

impl Blocked {
    /// §3.3.2, "will then cease trying to move into the obstacle": the action a robot
    /// at `pose` babbles. Under `retry` this is [`Action::babble`] and reads nothing
    /// else; under `cease` a robot facing anything but a free cell does not draw
    /// forward. Either way one `u32` is drawn.
    #[inline]
    pub fn babble<R: Rng + ?Sized>(self, pose: Pose, testbed: &Testbed, rng: &mut R) -> Action {
        match self {
            Blocked::Retry => Action::babble(rng),
            Blocked::Cease => Action::babble_facing(!pose.sense(testbed).is_free(), rng),
        }
    }
}

/// Where a robot is and which way it faces. `cell` is a padded grid index of the testbed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Pose {
    pub cell: usize,
    pub heading: Heading,
}

impl Pose {
    /// The pose of a robot placed on a start cell.
    pub fn at_start(testbed: &Testbed, start: Start) -> Pose {
        Pose {
            cell: testbed.index(start.x, start.y),
            heading: start.heading,
        }
    }

    /// §3.3.1: the pose after taking `action`. Forward and back move one cell along the
    /// heading (back keeps the heading); right and left turn on the spot by 90°. A move
    /// into an obstacle or a cue leaves the robot where it is: the thesis's robot detects
    /// an obstacle by contact and "will then cease trying to move into" it (§3.3.2), and a
    /// cue is a robot-sized block. Other robots are no obstacle: they pass through each
    /// other "like ghosts" (§3.3.1), so the testbed alone decides.
    ///
    /// The action is random, so a branch on it is mispredicted about a third of the
    /// time; this is written as table look-ups and a select instead (docs/PERFORMANCE.md).
    #[inline]
    pub fn after(self, testbed: &Testbed, action: Action) -> Pose {
        let m = MOTION[(self.heading as usize) << 2 | action as usize];
        // A turn "moves" to the robot's own cell, which is free.
        let next = self.cell.wrapping_add(testbed.offset(m.towards));
        // Whether the move is blocked is as random as the action: a plain `if` here was
        // compiled as a branch once the step loop's inlining changed, and mispredicted
        // a fifth of the steps; `select_unpredictable` keeps it a conditional move.
        Pose {
            cell: std::hint::select_unpredictable(testbed.cell(next).is_free(), next, self.cell),
            heading: m.heading,
        }
    }

    /// §3.3.2: the robot "can only see objects directly in front of it": the cell ahead,
    /// free, obstacle or a cue.
    #[inline]
    pub fn sense(self, testbed: &Testbed) -> Cell {
        testbed.cell(testbed.neighbour(self.cell, self.heading))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::testbed::CueId;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn actions_print_their_names() {
        let names: Vec<String> = Action::ALL.iter().map(|a| a.to_string()).collect();
        assert_eq!(names, ["forward", "right", "left", "back"]);
    }

    const ROOM: &str = "\
map:
#####
#...#
#.>A#
#...#
#####
colours:
.....
.....
...r.
.....
.....
";

    fn room() -> Testbed {
        Testbed::parse("room.txt", ROOM).unwrap()
    }

    #[test]
    fn thresholds_are_the_thesis_probabilities() {
        let scale = 2f64.powi(32);
        let widths = [FORWARD, RIGHT - FORWARD, LEFT - RIGHT];
        for (w, p) in widths.iter().zip(Action::PROBABILITIES) {
            assert!((*w as f64 / scale - p).abs() < 1e-9, "{w} vs {p}");
        }
        let back = scale - LEFT as f64;
        assert!((back / scale - 0.02).abs() < 1e-9);
        assert_eq!(Action::from_u32(0), Action::Forward);
        assert_eq!(Action::from_u32(FORWARD - 1), Action::Forward);
        assert_eq!(Action::from_u32(FORWARD), Action::Right);
        assert_eq!(Action::from_u32(RIGHT), Action::Left);
        assert_eq!(Action::from_u32(LEFT), Action::Back);
        assert_eq!(Action::from_u32(u32::MAX), Action::Back);
    }

    /// The drawn frequencies match (0.66, 0.16, 0.16, 0.02) within 5 standard errors.
    #[test]
    fn babble_frequencies() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 200_000;
        let mut counts = [0usize; 4];
        for _ in 0..n {
            counts[Action::babble(&mut rng) as usize] += 1;
        }
        for (c, p) in counts.iter().zip(Action::PROBABILITIES) {
            let se = (p * (1.0 - p) / n as f64).sqrt();
            let f = *c as f64 / n as f64;
            assert!((f - p).abs() < 5.0 * se, "frequency {f} vs {p}");
        }
    }

    /// Without forward the other three keep their proportions: 0.16, 0.16 and 0.02 out
    /// of 0.34, within 5 standard errors, from one `u32` a draw.
    #[test]
    fn babble_except_forward_renormalises() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 200_000;
        let mut counts = [0usize; 4];
        for _ in 0..n {
            counts[Action::babble_except_forward(&mut rng) as usize] += 1;
        }
        assert_eq!(counts[Action::Forward as usize], 0);
        for (c, p) in counts[1..].iter().zip([0.16, 0.16, 0.02]) {
            let p = p / 0.34;
            let se = (p * (1.0 - p) / n as f64).sqrt();
            let f = *c as f64 / n as f64;
            assert!((f - p).abs() < 5.0 * se, "frequency {f} vs {p}");
        }
        let mut a = ChaCha8Rng::seed_from_u64(1);
        let mut b = a.clone();
        Action::babble_except_forward(&mut a);
        b.next_u32();
        assert_eq!(a.next_u32(), b.next_u32(), "one u32 a draw");
    }

    /// §3.3.2 "cease trying to move into the obstacle": facing the wall, `cease` never
    /// draws forward and `retry` does; where the way ahead is free both draw exactly as
    /// `Action::babble` does, from the same stream.
    #[test]
    fn blocked_option_decides_the_draw_facing_a_wall() {
        let t = room();
        let at_wall = Pose {
            cell: t.index(1, 1),
            heading: Heading::West,
        };
        let open = Pose {
            heading: Heading::East,
            ..at_wall
        };
        let draws = |blocked: Blocked, pose: Pose| {
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            (0..2_000)
                .map(|_| blocked.babble(pose, &t, &mut rng))
                .collect::<Vec<_>>()
        };
        let plain: Vec<Action> = {
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            (0..2_000).map(|_| Action::babble(&mut rng)).collect()
        };
        assert_eq!(draws(Blocked::Retry, at_wall), plain);
        assert_eq!(draws(Blocked::Retry, open), plain);
        assert_eq!(draws(Blocked::Cease, open), plain);
        let ceased = draws(Blocked::Cease, at_wall);
        assert!(plain.contains(&Action::Forward));
        assert!(!ceased.contains(&Action::Forward));
        // Facing the cue is being blocked too.
        let at_cue = Pose::at_start(&t, t.starts()[0]);
        assert!(!draws(Blocked::Cease, at_cue).contains(&Action::Forward));
        assert_eq!(
            (Blocked::Retry.name(), "cease".parse::<Blocked>()),
            ("retry", Ok(Blocked::Cease))
        );
        assert_eq!(
            "stop".parse::<Blocked>().unwrap_err(),
            "'stop' is not a blocked-robot rule: expected 'retry' or 'cease'"
        );
    }

    #[test]
    fn forward_and_back_move_turns_turn() {
        let t = room();
        let p = Pose {
            cell: t.index(1, 1),
            heading: Heading::East,
        };
        let f = p.after(&t, Action::Forward);
        assert_eq!((f.cell, f.heading), (t.index(2, 1), Heading::East));
        let b = f.after(&t, Action::Back);
        assert_eq!((b.cell, b.heading), (t.index(1, 1), Heading::East));
        assert_eq!(p.after(&t, Action::Right).heading, Heading::South);
        assert_eq!(p.after(&t, Action::Left).heading, Heading::North);
        assert_eq!(p.after(&t, Action::Right).cell, p.cell);
    }

    /// The table-driven `Pose::after` agrees with the rule written out case by case, for
    /// every free cell of the default testbed, every heading and every action.
    #[test]
    fn after_follows_the_rule_everywhere() {
        let t = Testbed::kirke1998();
        let headings = [Heading::North, Heading::East, Heading::South, Heading::West];
        for y in 0..t.height() {
            for x in 0..t.width() {
                let cell = t.index(x, y);
                if !t.cell(cell).is_free() {
                    continue;
                }
                let s = t.stride();
                let around = [cell - s, cell + 1, cell + s, cell - 1];
                for (h, n) in headings.into_iter().zip(around) {
                    assert_eq!(t.neighbour(cell, h), n);
                }
                for heading in headings {
                    let p = Pose { cell, heading };
                    for a in Action::ALL {
                        let expected = match a {
                            Action::Right => Pose {
                                heading: heading.right(),
                                ..p
                            },
                            Action::Left => Pose {
                                heading: heading.left(),
                                ..p
                            },
                            Action::Forward | Action::Back => {
                                let towards = if a == Action::Forward {
                                    heading
                                } else {
                                    heading.reverse()
                                };
                                let next = t.neighbour(cell, towards);
                                if t.cell(next).is_free() {
                                    Pose { cell: next, ..p }
                                } else {
                                    p
                                }
                            }
                        };
                        assert_eq!(p.after(&t, a), expected, "{p:?} {a:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn obstacles_and_cues_block() {
        let t = room();
        // Facing the west wall.
        let p = Pose {
            cell: t.index(1, 1),
            heading: Heading::West,
        };
        assert_eq!(p.after(&t, Action::Forward), p);
        // Back into the wall behind (facing east, wall to the west).
        let q = Pose {
            heading: Heading::East,
            ..p
        };
        assert_eq!(q.after(&t, Action::Back), q);
        // Facing the cue: forward leaves the robot in place, still facing it.
        let s = Pose::at_start(&t, t.starts()[0]);
        assert_eq!(s.sense(&t), Cell::cue(CueId(0)));
        assert_eq!(s.after(&t, Action::Forward), s);
    }

    #[test]
    fn senses_only_the_cell_in_front() {
        let t = room();
        let p = Pose {
            cell: t.index(2, 2),
            heading: Heading::North,
        };
        assert_eq!(p.sense(&t), Cell::FREE);
        let p = Pose {
            cell: t.index(2, 1),
            heading: Heading::North,
        };
        assert_eq!(p.sense(&t), Cell::OBSTACLE);
        let p = Pose {
            cell: t.index(2, 2),
            heading: Heading::East,
        };
        assert_eq!(p.sense(&t), Cell::cue(CueId(0)));
    }
}
