//! The testbed as text: the drawing `testbed show` prints and the summary `testbed check` prints.

use std::fmt;

use serde::Serialize;

use super::{Colour, Cue, CueId, Testbed};

impl Testbed {
    /// What `cooplearn testbed check` reports.
    pub fn summary(&self) -> Summary {
        let mut unreachable = Vec::new();
        let mut multiple_approaches = Vec::new();
        let mut no_approach = Vec::new();
        for (i, &cue) in self.cues.iter().enumerate() {
            let id = CueId(i as u8);
            let approaches = self.approaches(id);
            let (x, y) = self.coords(self.cue_cells[i]);
            let place = CuePlace { cue, x, y };
            if approaches.is_empty() {
                no_approach.push(place);
            } else if !self.reachable_cue(id) {
                unreachable.push(place);
            }
            if approaches.len() > 1 {
                multiple_approaches.push(place);
            }
        }
        let free = self.cells.iter().filter(|c| c.is_free()).count();
        let obstacles = self.width * self.height - free - self.cues.len();
        Summary {
            name: self.name.clone(),
            width: self.width,
            height: self.height,
            free_cells: free,
            obstacle_cells: obstacles,
            cues: self.cues.len(),
            start_cells: self.starts.len(),
            unreachable,
            no_approach,
            multiple_approaches,
        }
    }

    /// Draws the testbed as text, one character per cell like the file, with cues in
    /// their colours when `colour` is set (ANSI escapes).
    pub fn render(&self, colour: bool) -> String {
        let mut out = String::with_capacity((self.width + 1) * self.height * 2);
        for y in 0..self.height {
            for x in 0..self.width {
                let i = self.index(x, y);
                let cell = self.cell(i);
                if let Some(id) = cell.as_cue() {
                    let cue = self.cue(id);
                    if colour {
                        out.push_str(&format!(
                            "\x1b[1;{}m{}\x1b[0m",
                            cue.colour.ansi(),
                            cue.letter
                        ));
                    } else {
                        out.push(cue.letter);
                    }
                } else if let Some(s) = self.starts.iter().find(|s| s.x == x && s.y == y) {
                    out.push(s.heading.code());
                } else if cell.is_free() {
                    out.push('.');
                } else {
                    out.push('#');
                }
            }
            out.push('\n');
        }
        out
    }
}

/// A cue and where it is, for reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct CuePlace {
    #[serde(serialize_with = "serialize_cue")]
    pub cue: Cue,
    pub x: usize,
    pub y: usize,
}

fn serialize_cue<S: serde::Serializer>(cue: &Cue, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(cue)
}

impl fmt::Display for CuePlace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} at ({}, {})", self.cue, self.x, self.y)
    }
}

/// The facts `cooplearn testbed check` prints about a testbed.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub name: String,
    pub width: usize,
    pub height: usize,
    pub free_cells: usize,
    pub obstacle_cells: usize,
    pub cues: usize,
    pub start_cells: usize,
    /// Cues with free neighbours, none of which a robot can reach from a start cell.
    pub unreachable: Vec<CuePlace>,
    /// Cues with no free neighbour at all: no robot can ever face them.
    pub no_approach: Vec<CuePlace>,
    /// Cues that can be faced from more than one cell: a route learned from one approach
    /// replays wrongly from another, which novelty detection (§3.3.2) must then repair.
    pub multiple_approaches: Vec<CuePlace>,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let cells = self.width * self.height;
        writeln!(f, "testbed:      {}", self.name)?;
        writeln!(
            f,
            "size:         {} x {} ({} cells)",
            self.width, self.height, cells
        )?;
        writeln!(f, "free cells:   {}", self.free_cells)?;
        writeln!(f, "obstacles:    {}", self.obstacle_cells)?;
        writeln!(
            f,
            "cues:         {} ({:.1}% of the cells)",
            self.cues,
            100.0 * self.cues as f64 / cells as f64
        )?;
        writeln!(f, "start cells:  {}", self.start_cells)?;
        let list = |f: &mut fmt::Formatter<'_>, title: &str, places: &[CuePlace]| {
            if places.is_empty() {
                writeln!(f, "{title}: none")
            } else {
                writeln!(f, "{title}: {}", places.len())?;
                for p in places {
                    writeln!(f, "  {p}")?;
                }
                Ok(())
            }
        };
        list(
            f,
            "cues unreachable from every start cell",
            &self.unreachable,
        )?;
        list(f, "cues with no free neighbour", &self.no_approach)?;
        list(
            f,
            "cues with more than one approach cell",
            &self.multiple_approaches,
        )
    }
}

impl Colour {
    /// ANSI foreground colour code for drawing in a terminal.
    fn ansi(self) -> u8 {
        match self {
            Colour::Red => 31,
            Colour::Green => 32,
            Colour::Yellow => 33,
            Colour::Blue => 34,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::SMALL;
    use super::*;

    #[test]
    fn summary_reports_unreachable_and_multi_approach_cues() {
        let text = "\
map:
#######
#v.A..#
#######
#.B...#
#######
colours:
.......
...r...
.......
..b....
.......
";
        let t = Testbed::parse("t.txt", text).unwrap();
        let s = t.summary();
        assert_eq!(s.unreachable.len(), 1);
        assert_eq!(s.unreachable[0].cue.letter, 'B');
        // A has free cells on both sides; B too.
        assert_eq!(s.multiple_approaches.len(), 2);
        assert!(s
            .to_string()
            .contains("cues unreachable from every start cell: 1"));
    }

    #[test]
    fn render_matches_the_file_layout() {
        let t = Testbed::parse("small.txt", SMALL).unwrap();
        assert_eq!(t.render(false), "#####\n#v.A#\n#..B#\n#####\n");
        assert!(t.render(true).contains("\x1b[1;31mA\x1b[0m"));
    }
}
