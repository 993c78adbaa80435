//! Worlds that change under the robots (§2, §5.1: "the world is constantly changing"; issue 22 item 4): the rectangles a change makes obstacle or free, the check of every stage of the world, and the stages a mission steps through.
//!
//! A change names a step and two lists of rectangles; at that step the cells of its
//! `obstacle` rectangles become obstacles, then the cells of its `free` rectangles
//! become free (so a `free` rectangle inside an `obstacle` one cuts a door in a new
//! wall). Cues never change: a rectangle over a cue is refused, since a buried cue could
//! never be faced and a freed one would silently drop a goal (docs/MODEL.md, "Worlds
//! that change"). The format is in docs/spec-format.md.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::{Cell, CuePlace, Testbed};

/// A rectangle of world cells: columns `x .. x + width`, rows `y .. y + height`, with
/// (0, 0) the top-left cell of the map as `testbed show` draws it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    pub x: usize,
    pub y: usize,
    pub width: usize,
    pub height: usize,
}

impl Rect {
    /// The world cells the rectangle covers, in reading order.
    pub fn cells(self) -> impl Iterator<Item = (usize, usize)> {
        (self.y..self.y + self.height)
            .flat_map(move |y| (self.x..self.x + self.width).map(move |x| (x, y)))
    }
}

/// `X,Y,WxH`, as a change's text writes it.
impl fmt::Display for Rect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{},{},{}x{}", self.x, self.y, self.width, self.height)
    }
}

/// One change of the world: at step `step`, `obstacle`'s cells become obstacles, then
/// `free`'s become free.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Change {
    pub step: u64,
    #[serde(default)]
    pub obstacle: Vec<Rect>,
    #[serde(default)]
    pub free: Vec<Rect>,
}

/// A mission's changes of the world, in step order, as one value, a sweep's parameter:
/// the spec key `changes` and the file `run --changes` reads hold its list.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Changes(pub Vec<Change>);

/// Written as its text, so that a `trials.csv` cell holds it.
impl Serialize for Changes {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Changes {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Changes, D::Error> {
        String::deserialize(d)?
            .parse()
            .map_err(serde::de::Error::custom)
    }
}

/// The changes as their column and key write them: each `@STEP`, then `+X,Y,WxH` for a
/// rectangle made obstacle and `-X,Y,WxH` for one made free, changes apart by a space;
/// `none` for none.
impl fmt::Display for Changes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return write!(f, "none");
        }
        for (i, c) in self.0.iter().enumerate() {
            write!(f, "{}@{}", if i == 0 { "" } else { " " }, c.step)?;
            for r in &c.obstacle {
                write!(f, "+{r}")?;
            }
            for r in &c.free {
                write!(f, "-{r}")?;
            }
        }
        Ok(())
    }
}

/// Reads the text [`Changes`] displays as, so a trials file's `changes` column reads
/// back as the point it was.
impl FromStr for Changes {
    type Err = String;
    fn from_str(s: &str) -> Result<Changes, String> {
        if s == "none" {
            return Ok(Changes::default());
        }
        let bad = |why: &str| format!("'{s}' is not a list of changes: {why}");
        let rect = |t: &str| -> Result<Rect, String> {
            let (xy, wh) = t
                .split_once(',')
                .and_then(|(x, rest)| {
                    let (y, wh) = rest.split_once(',')?;
                    Some(((x, y), wh))
                })
                .ok_or_else(|| bad("a rectangle is X,Y,WxH"))?;
            let (w, h) = wh.split_once('x').ok_or_else(|| bad("a size is WxH"))?;
            let n = |v: &str| v.parse::<usize>().map_err(|_| bad("not a number"));
            Ok(Rect {
                x: n(xy.0)?,
                y: n(xy.1)?,
                width: n(w)?,
                height: n(h)?,
            })
        };
        let mut changes = Vec::new();
        for part in s.split(' ') {
            let body = part
                .strip_prefix('@')
                .ok_or_else(|| bad("a change starts with @"))?;
            let end = body.find(['+', '-']).unwrap_or(body.len());
            let step = body[..end].parse().map_err(|_| bad("not a step"))?;
            let mut change = Change {
                step,
                obstacle: Vec::new(),
                free: Vec::new(),
            };
            let mut rest = &body[end..];
            while let Some(sign) = rest.chars().next() {
                let tail = &rest[1..];
                let len = tail.find(['+', '-']).unwrap_or(tail.len());
                let r = rect(&tail[..len])?;
                if sign == '+' {
                    change.obstacle.push(r)
                } else {
                    change.free.push(r)
                }
                rest = &tail[len..];
            }
            changes.push(change);
        }
        Ok(Changes(changes))
    }
}

/// A change that does not fit its testbed or mission: `index` names the change and
/// `key` its part (`.obstacle[0]`), so it reads `changes[1].obstacle[0]: ...`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("changes[{index}]{key}: {message}")]
pub struct ChangeError {
    pub index: usize,
    pub key: String,
    pub message: String,
}

/// The world from one change on: the step it begins, the change that made it, and the
/// testbed as it is then. The testbed keeps its name, text and hash (outputs name the
/// file the trials ran on; the changes are named beside it).
#[derive(Clone, Debug)]
pub struct Stage {
    pub step: u64,
    pub change: Change,
    pub testbed: Testbed,
}

/// The stages of a changing world after its first, in step order.
#[derive(Clone, Debug, Default)]
pub struct World {
    stages: Vec<Stage>,
}

impl World {
    /// Checks `changes` against `testbed` and a mission of `max_steps`, and builds each
    /// stage of the world (docs/MODEL.md, "Worlds that change"): each step at least 1,
    /// at most `max_steps`, and after the change before; each rectangle at least one cell
    /// wide and high, inside the grid, and over no cue.
    pub fn new(testbed: &Testbed, changes: &Changes, max_steps: u64) -> Result<World, ChangeError> {
        let mut stages: Vec<Stage> = Vec::with_capacity(changes.0.len());
        for (i, change) in changes.0.iter().enumerate() {
            let err = |key: String, message: String| ChangeError {
                index: i,
                key,
                message,
            };
            let step = change.step;
            if step == 0 {
                return Err(err(
                    ".step".into(),
                    "a change is at step 1 or later; the world at step 0 is the testbed file"
                        .into(),
                ));
            }
            if step > max_steps {
                return Err(err(
                    ".step".into(),
                    format!("step {step} is past the mission's max_steps {max_steps}"),
                ));
            }
            if let Some(before) = stages.last().filter(|s| s.step >= step) {
                return Err(err(
                    ".step".into(),
                    format!(
                        "step {step} is not after changes[{}]'s step {}",
                        i - 1,
                        before.step
                    ),
                ));
            }
            let from = stages.last().map_or(testbed, |s| &s.testbed);
            let next = from
                .changed(change)
                .map_err(|(key, message)| err(key, message))?;
            stages.push(Stage {
                step,
                change: change.clone(),
                testbed: next,
            });
        }
        Ok(World { stages })
    }

    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }

    /// The warnings of `testbed check` for every stage: by change, the cues that stage
    /// leaves with no free neighbour or none joined by free cells to a start cell, which
    /// a mission then cannot achieve as goals (not an error: the mission runs, and
    /// censors if one of them is a goal still to be achieved).
    pub fn cut_off(&self) -> Vec<(usize, CuePlace)> {
        let mut out = Vec::new();
        for (i, s) in self.stages.iter().enumerate() {
            let summary = s.testbed.summary();
            for place in summary.no_approach.iter().chain(&summary.unreachable) {
                out.push((i, *place));
            }
        }
        out
    }
}

impl Testbed {
    /// This testbed with `change` applied: obstacles first, then free cells, the
    /// regions each start cell reaches found anew. Fails, naming the rectangle's key
    /// (`.obstacle[0]`), on a rectangle that is empty, runs off the grid or covers a cue.
    fn changed(&self, change: &Change) -> Result<Testbed, (String, String)> {
        let mut next = self.clone();
        for (list, name, cell) in [
            (&change.obstacle, "obstacle", Cell::OBSTACLE),
            (&change.free, "free", Cell::FREE),
        ] {
            for (j, r) in list.iter().enumerate() {
                let key = format!(".{name}[{j}]");
                self.check_rect(*r).map_err(|m| (key.clone(), m))?;
                for (x, y) in r.cells() {
                    let i = self.index(x, y);
                    if let Some(id) = self.cell(i).as_cue() {
                        let cue = CuePlace {
                            cue: self.cue(id),
                            x,
                            y,
                        };
                        return Err((key, format!("rectangle {r} covers cue {cue}: a change cannot bury or remove a cue")));
                    }
                    next.cells[i] = cell;
                }
            }
        }
        next.regions = super::reach::Regions::of(&next);
        Ok(next)
    }

    /// Whether `r` is a rectangle of this testbed's world.
    fn check_rect(&self, r: Rect) -> Result<(), String> {
        if r.width == 0 || r.height == 0 {
            return Err(format!(
                "rectangle {r} is empty (width and height are at least 1)"
            ));
        }
        let end_x = r.x.saturating_add(r.width);
        if end_x > self.width {
            return Err(format!(
                "rectangle {}..{} runs past the testbed's width {}",
                r.x,
                end_x - 1,
                self.width
            ));
        }
        let end_y = r.y.saturating_add(r.height);
        if end_y > self.height {
            return Err(format!(
                "rectangle rows {}..{} run past the testbed's height {}",
                r.y,
                end_y - 1,
                self.height
            ));
        }
        Ok(())
    }

    /// The free cell nearest to `index` (docs/MODEL.md, "Worlds that change"): the
    /// least Manhattan distance, ties to the first in reading order (top row first,
    /// then leftmost); the cell itself if it is free. `None` in a world with no free
    /// cell.
    pub fn nearest_free(&self, index: usize) -> Option<usize> {
        let (x0, y0) = self.coords(index);
        (0..self.height)
            .flat_map(|y| (0..self.width).map(move |x| (x, y)))
            .filter(|&(x, y)| self.cell(self.index(x, y)).is_free())
            .min_by_key(|&(x, y)| (x.abs_diff(x0) + y.abs_diff(y0), y, x))
            .map(|(x, y)| self.index(x, y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x: usize, y: usize, width: usize, height: usize) -> Rect {
        Rect {
            x,
            y,
            width,
            height,
        }
    }

    fn change(step: u64, obstacle: Vec<Rect>, free: Vec<Rect>) -> Change {
        Change {
            step,
            obstacle,
            free,
        }
    }

    fn error(changes: Vec<Change>) -> String {
        let t = Testbed::kirke1998();
        World::new(&t, &Changes(changes), 1_000)
            .unwrap_err()
            .to_string()
    }

    /// Obstacles are laid first, then free cells, and only the stage's testbed changes.
    #[test]
    fn a_stage_lays_obstacles_then_frees_cells() {
        let t = Testbed::kirke1998();
        let wall = change(10, vec![rect(47, 4, 1, 28)], vec![rect(47, 10, 1, 2)]);
        let w = World::new(&t, &Changes(vec![wall]), 100).unwrap();
        let s = &w.stages()[0].testbed;
        assert!(!s.cell(s.index(47, 9)).is_free());
        assert!(s.cell(s.index(47, 10)).is_free() && s.cell(s.index(47, 11)).is_free());
        assert!(!s.cell(s.index(47, 12)).is_free());
        assert!(
            t.cell(t.index(47, 9)).is_free(),
            "the testbed itself is unchanged"
        );
        assert_eq!(s.content_hash(), t.content_hash());
    }

    /// Every stage is checked, each error naming the change and the rectangle.
    #[test]
    fn bad_changes_are_named_by_index_and_key() {
        assert_eq!(
            error(vec![
                change(5, vec![], vec![]),
                change(9, vec![rect(1, 1, 1, 1), rect(90, 4, 10, 1)], vec![])
            ]),
            "changes[1].obstacle[1]: rectangle 90..99 runs past the testbed's width 93"
        );
        assert_eq!(
            error(vec![change(5, vec![], vec![rect(1, 30, 1, 5)])]),
            "changes[0].free[0]: rectangle rows 30..34 run past the testbed's height 33"
        );
        assert_eq!(
            error(vec![change(5, vec![rect(0, 6, 2, 1)], vec![])]),
            "changes[0].obstacle[0]: rectangle 0,6,2x1 covers cue [B,blue] at (0, 6): a change \
             cannot bury or remove a cue"
        );
        assert_eq!(
            error(vec![change(5, vec![rect(1, 1, 0, 1)], vec![])]),
            "changes[0].obstacle[0]: rectangle 1,1,0x1 is empty (width and height are at least 1)"
        );
        assert_eq!(
            error(vec![change(0, vec![], vec![])]),
            "changes[0].step: a change is at step 1 or later; the world at step 0 is the testbed file"
        );
        assert_eq!(
            error(vec![change(1_001, vec![], vec![])]),
            "changes[0].step: step 1001 is past the mission's max_steps 1000"
        );
        assert_eq!(
            error(vec![change(7, vec![], vec![]), change(7, vec![], vec![])]),
            "changes[1].step: step 7 is not after changes[0]'s step 7"
        );
    }

    /// A change that cuts a cue off from every start cell is a warning, not an error.
    #[test]
    fn a_stage_that_cuts_a_cue_off_is_reported() {
        let t = Testbed::kirke1998();
        let w = World::new(
            &t,
            &Changes(vec![change(3, vec![rect(1, 6, 1, 1)], vec![])]),
            10,
        )
        .unwrap();
        let cut = w.cut_off();
        assert_eq!(cut.len(), 1);
        assert_eq!(
            (cut[0].0, cut[0].1.to_string()),
            (0, "[B,blue] at (0, 6)".to_string())
        );
        assert!(World::new(&t, &Changes::default(), 10)
            .unwrap()
            .cut_off()
            .is_empty());
    }

    /// The text of the `changes` column reads back as the changes it was written from.
    #[test]
    fn changes_read_back_from_their_text() {
        let c = Changes(vec![
            change(
                10,
                vec![rect(47, 4, 1, 28), rect(1, 2, 3, 4)],
                vec![rect(47, 10, 1, 2)],
            ),
            change(20, vec![], vec![rect(0, 0, 1, 1)]),
        ]);
        let text = c.to_string();
        assert_eq!(text, "@10+47,4,1x28+1,2,3x4-47,10,1x2 @20-0,0,1x1");
        assert_eq!(text.parse::<Changes>().unwrap(), c);
        assert_eq!("none".parse::<Changes>().unwrap(), Changes::default());
        assert!("@x".parse::<Changes>().is_err());
        assert!("10+1,2,3x4".parse::<Changes>().is_err());
    }

    /// The nearest free cell by Manhattan distance, ties to the top row, then the left.
    #[test]
    fn the_nearest_free_cell_breaks_ties_in_reading_order() {
        let t = Testbed::parse("box.txt", "map:\n#####\n#v..#\n#.#.#\n#...#\n#####\n").unwrap();
        assert_eq!(
            t.nearest_free(t.index(2, 2)),
            Some(t.index(2, 1)),
            "above before left"
        );
        assert_eq!(
            t.nearest_free(t.index(1, 1)),
            Some(t.index(1, 1)),
            "a free cell is its own"
        );
        assert_eq!(t.nearest_free(t.index(0, 2)), Some(t.index(1, 2)));
        let two = t.index(4, 4);
        assert_eq!(
            t.nearest_free(two),
            Some(t.index(3, 3)),
            "(3, 3) at distance 2"
        );
    }
}
