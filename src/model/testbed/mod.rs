//! The world the robots live in: a grid of free cells, obstacles and cues ("salient points"), read from a plain-text file (§4.1).
//!
//! The format is described in `docs/testbed-format.md`. In short: a `map:` section draws
//! the world one character per cell (`#` obstacle, `.` free, `^ > v <` a start cell with
//! the robot's initial heading, `A`–`Z` a cue), and a `colours:` section of the same size
//! gives each cue its colour (`r`, `b`, `g`, `y`). Lines starting with `;` are comments.

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

use serde::Serialize;

mod changes;
mod lines;
mod parse;
mod reach;
mod render;

pub use changes::{Change, ChangeError, Changes, Rect, Stage, World};
pub use lines::{MAX_FILE_BYTES, MAX_LINE_BYTES};

pub use parse::{ParseError, Position};
pub use render::{CuePlace, Summary};

/// The thesis's testbed (§4.1, Figure 1.0), redrawn: 93×33, walled, 60 cues, 15 start cells.
pub const KIRKE1998: &str = include_str!("../../../testbeds/kirke1998.txt");
/// The name under which [`KIRKE1998`] is known in outputs and error messages.
pub const KIRKE1998_NAME: &str = "kirke1998";
/// The name of the built-in testbed with the thesis's cues dotted around the space.
pub const KIRKE1998_DOTTED_NAME: &str = "kirke1998-dotted";

/// The testbeds built into the program, by name: the thesis's; the same with its cues
/// "dotted around the space" as free-standing blocks of two to four approach cells
/// (§4.1, the second reading of Figure 1.0, where replayed routes can mismatch); and
/// one of four times its area (186×66, 104 cues, 62 start cells) for larger teams.
pub const BUILT_IN: [(&str, &str); 3] = [
    (KIRKE1998_NAME, KIRKE1998),
    (
        KIRKE1998_DOTTED_NAME,
        include_str!("../../../testbeds/kirke1998-dotted.txt"),
    ),
    (
        "kirke1998-x4",
        include_str!("../../../testbeds/kirke1998-x4.txt"),
    ),
];

/// The largest width or height accepted, far above the thesis's 93×33.
pub const MAX_SIDE: usize = 4096;

/// A cue's colour. The thesis uses red, blue, green and yellow (§4.1).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, strum::IntoStaticStr,
)]
#[serde(rename_all = "lowercase")]
#[strum(serialize_all = "lowercase")]
pub enum Colour {
    Red,
    Green,
    Yellow,
    Blue,
}

impl Colour {
    /// The order in which §4.2.1 lists the colours of the goals: red, green, yellow, blue.
    pub const GOAL_ORDER: [Colour; 4] = [Colour::Red, Colour::Green, Colour::Yellow, Colour::Blue];

    fn from_code(c: char) -> Option<Colour> {
        Colour::GOAL_ORDER
            .into_iter()
            .find(|colour| colour.code() == c)
    }

    /// The letter used for this colour in the `colours:` layer.
    pub fn code(self) -> char {
        match self {
            Colour::Red => 'r',
            Colour::Green => 'g',
            Colour::Yellow => 'y',
            Colour::Blue => 'b',
        }
    }

    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// A discriminable salient point, written `[A,red]` as in §3.3.2.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cue {
    pub letter: char,
    pub colour: Colour,
}

impl fmt::Display for Cue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{},{}]", self.letter, self.colour.name())
    }
}

/// The direction of no move for [`Testbed::offset`], after the four headings.
pub(crate) const STAY: u8 = 4;

/// Index of a cue in [`Testbed::cues`]. At most 26 letters × 4 colours exist, so a byte holds it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CueId(pub u8);

impl CueId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The four directions a robot can face (§3.3.1: it turns by 90°).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Heading {
    North,
    East,
    South,
    West,
}

impl Heading {
    const ALL: [Heading; 4] = [Heading::North, Heading::East, Heading::South, Heading::West];

    fn from_code(c: char) -> Option<Heading> {
        Heading::ALL.into_iter().find(|h| h.code() == c)
    }

    pub fn code(self) -> char {
        match self {
            Heading::North => '^',
            Heading::East => '>',
            Heading::South => 'v',
            Heading::West => '<',
        }
    }

    /// The heading `quarters` quarter turns clockwise from this one, without a branch.
    #[inline]
    pub(crate) const fn turned(self, quarters: u8) -> Heading {
        // A match rather than an index into `ALL`: the compiler turns this one into
        // plain arithmetic, where the index is a load.
        match (self as u8).wrapping_add(quarters) & 3 {
            0 => Heading::North,
            1 => Heading::East,
            2 => Heading::South,
            _ => Heading::West,
        }
    }

    /// Turned 90° clockwise.
    pub fn right(self) -> Heading {
        self.turned(1)
    }

    /// Turned 90° anticlockwise.
    pub fn left(self) -> Heading {
        self.turned(3)
    }

    pub fn reverse(self) -> Heading {
        self.turned(2)
    }
}

/// What occupies a cell, as stored in the grid and as sensed by a robot facing it.
///
/// Encoded in one byte: 0 free, 1 obstacle, `2 + id` a cue. The same byte is the sense
/// part of a sensory-action pair, so sensing is a single grid read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Cell(u8);

impl Cell {
    pub const FREE: Cell = Cell(0);
    pub const OBSTACLE: Cell = Cell(1);

    pub fn cue(id: CueId) -> Cell {
        Cell(id.0 + 2)
    }

    pub fn is_free(self) -> bool {
        self == Cell::FREE
    }

    /// The cue in this cell, if it holds one.
    pub fn as_cue(self) -> Option<CueId> {
        self.0.checked_sub(2).map(CueId)
    }
}

/// A cell where a robot starts, and the heading it starts with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Start {
    pub x: usize,
    pub y: usize,
    pub heading: Heading,
}

/// A testbed that could not be had: its file unreadable, or its text malformed.
#[derive(Debug, thiserror::Error)]
pub enum TestbedError {
    #[error("{}: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// A bare name (no folder, no extension) that is no file and no built-in testbed: most
    /// likely a misspelled built-in name, so the message lists them.
    #[error(
        "'{name}' is neither a file nor a built-in testbed ({})",
        BUILT_IN.map(|(n, _)| n).join(", ")
    )]
    Unknown { name: String },
    #[error(transparent)]
    Parse(#[from] ParseError),
}

/// Finds a testbed by what a user wrote: one rule for every command and spec.
///
/// A built-in name ([`BUILT_IN`]: `kirke1998`, `kirke1998-dotted`, `kirke1998-x4`, and any
/// added later)
/// always means the built-in testbed, even if a file of that name exists; anything else
/// is a file path. Write `./kirke1998` to load a file of that name.
pub fn lookup(name_or_path: impl AsRef<Path>) -> Result<Testbed, TestbedError> {
    lookup_in(Path::new(""), name_or_path)
}

/// [`lookup`], with file paths relative to `dir` (such as a spec's folder). A path that
/// is absolute stays as it is.
pub fn lookup_in(dir: &Path, name_or_path: impl AsRef<Path>) -> Result<Testbed, TestbedError> {
    let name_or_path = name_or_path.as_ref();
    if let Some(t) = name_or_path.to_str().and_then(Testbed::built_in) {
        return Ok(t);
    }
    let path = dir.join(name_or_path);
    let read_error = |source| TestbedError::Read {
        path: path.clone(),
        source,
    };
    let bare = name_or_path.components().count() == 1 && name_or_path.extension().is_none();
    let file = std::fs::File::open(&path).map_err(|source| match source.kind() {
        io::ErrorKind::NotFound if bare => TestbedError::Unknown {
            name: name_or_path.display().to_string(),
        },
        _ => read_error(source),
    })?;
    // A regular file's size is known before reading: one too large is refused at once.
    let size = file.metadata().map_err(read_error)?.len();
    if size > MAX_FILE_BYTES {
        return Err(TestbedError::Parse(ParseError {
            origin: path.display().to_string(),
            position: None,
            message: parse::too_large(),
        }));
    }
    parse::parse(&path.display().to_string(), io::BufReader::new(file))
}

/// A validated testbed. The grid is stored with a border of obstacles one cell wide
/// around the world, so a robot at the edge of a wall-less world meets an obstacle and
/// no motion needs a bounds check.
#[derive(Clone, Debug)]
pub struct Testbed {
    name: String,
    width: usize,
    height: usize,
    /// `(width + 2) × (height + 2)` cells, row-major, border included.
    cells: Vec<Cell>,
    /// The grid offset of one cell towards each [`Heading`] (north, east, south, west),
    /// as a wrapping `usize` (north and west are negative), then 0 for [`STAY`] and
    /// padding to 8, so that a neighbour is one table look-up and an add, with no branch
    /// on the heading.
    offsets: [usize; 8],
    cues: Vec<Cue>,
    /// Padded grid index of each cue, by [`CueId`].
    cue_cells: Vec<usize>,
    starts: Vec<Start>,
    /// FNV-1a 64 of the file text with each line ending read as `\n` and no byte-order
    /// mark, so outputs can name exactly which testbed they used, whatever the
    /// platform's line endings.
    content_hash: u64,
    /// The file's text, each line ending read as `\n` and no byte-order mark: what the
    /// hash is of, so a result folder can keep the very testbed its trials ran on.
    text: String,
    /// Which cues each start cell can reach (see [`reach`]).
    regions: reach::Regions,
}

impl Testbed {
    /// The thesis's testbed, embedded in the program.
    pub fn kirke1998() -> Testbed {
        Testbed::parse(KIRKE1998_NAME, KIRKE1998).expect("the embedded testbed is valid")
    }

    /// A testbed built into the program, by name (see [`BUILT_IN`]).
    pub fn built_in(name: &str) -> Option<Testbed> {
        BUILT_IN
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, text)| Testbed::parse(n, text).expect("the embedded testbeds are valid"))
    }

    /// Reads a testbed file (docs/testbed-format.md). `origin` names it in error
    /// messages and, without a `name:` line, names the testbed.
    pub fn parse(origin: &str, text: &str) -> Result<Testbed, TestbedError> {
        parse::parse(origin, text.as_bytes())
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    pub fn cues(&self) -> &[Cue] {
        &self.cues
    }

    pub fn starts(&self) -> &[Start] {
        &self.starts
    }

    /// The text the testbed was read from, line endings as `\n`.
    pub fn text(&self) -> &str {
        &self.text
    }

    pub fn content_hash(&self) -> u64 {
        self.content_hash
    }

    /// [`Testbed::content_hash`] as outputs and specs write it: 16 hex digits.
    pub fn content_hash_hex(&self) -> String {
        format!("{:016x}", self.content_hash)
    }

    /// The id of a cue, if the testbed has it.
    pub fn cue_id(&self, cue: Cue) -> Option<CueId> {
        self.cues
            .iter()
            .position(|&c| c == cue)
            .map(|i| CueId(i as u8))
    }

    pub fn cue(&self, id: CueId) -> Cue {
        self.cues[id.index()]
    }

    /// Row length of the padded grid: the offset between vertically adjacent cells.
    pub fn stride(&self) -> usize {
        self.width + 2
    }

    /// Padded grid index of world cell (x, y).
    pub fn index(&self, x: usize, y: usize) -> usize {
        (y + 1) * self.stride() + x + 1
    }

    /// World coordinates of a padded grid index inside the world.
    pub fn coords(&self, index: usize) -> (usize, usize) {
        (index % self.stride() - 1, index / self.stride() - 1)
    }

    /// The cell at a padded grid index (the border reads as obstacle).
    #[inline]
    pub fn cell(&self, index: usize) -> Cell {
        self.cells[index]
    }

    /// The padded grid index one cell from `index` towards `heading`.
    #[inline]
    pub fn neighbour(&self, index: usize, heading: Heading) -> usize {
        index.wrapping_add(self.offset(heading as u8))
    }

    /// The grid offset towards `direction`: a [`Heading`] as its number (0 north to 3
    /// west), or [`STAY`] for none.
    #[inline]
    pub(crate) fn offset(&self, direction: u8) -> usize {
        self.offsets[(direction & 7) as usize]
    }

    /// The cells from which a robot can face the cue: its free 4-neighbours, each with
    /// the heading that faces the cue.
    pub fn approaches(&self, id: CueId) -> Vec<(usize, Heading)> {
        let at = self.cue_cells[id.index()];
        Heading::ALL
            .iter()
            .map(|&h| (self.neighbour(at, h), h.reverse()))
            .filter(|&(n, _)| self.cell(n).is_free())
            .collect()
    }
}

/// FNV-1a, 64 bit: a small, fixed, portable hash for naming file contents.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(super) const SMALL: &str = "\
; a small world
name: small
map:
#####
#v.A#
#..B#
#####
colours:
.....
...r.
...g.
.....
";

    /// A built-in name means the built-in even beside a file of that name; a path to
    /// that file (`./kirke1998`) means the file.
    #[test]
    fn lookup_prefers_the_built_in_name() {
        let dir = crate::files::scratch("lookup");
        std::fs::write(dir.join(KIRKE1998_NAME), SMALL).unwrap();
        let built_in = lookup_in(&dir, KIRKE1998_NAME).unwrap();
        assert_eq!(built_in.content_hash(), Testbed::kirke1998().content_hash());
        let file = lookup_in(&dir, "./kirke1998").unwrap();
        assert_eq!(file.name(), "small");
        assert_eq!(lookup("kirke1998-x4").unwrap().starts().len(), 62);
        let e = lookup_in(&dir, "missing.txt").unwrap_err();
        assert!(matches!(e, TestbedError::Read { .. }), "{e:?}");
        // A bare name that is neither is most likely a built-in's, misspelled.
        assert_eq!(
            lookup_in(&dir, "kirke1998x4").unwrap_err().to_string(),
            "'kirke1998x4' is neither a file nor a built-in testbed (kirke1998, \
             kirke1998-dotted, kirke1998-x4)"
        );
        assert!(
            e.to_string()
                .starts_with(&format!("{}: ", dir.join("missing.txt").display())),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn parses_a_small_world() {
        let t = Testbed::parse("small.txt", SMALL).unwrap();
        assert_eq!(t.name(), "small");
        assert_eq!((t.width(), t.height()), (5, 4));
        assert_eq!(
            t.cues(),
            &[
                Cue {
                    letter: 'A',
                    colour: Colour::Red
                },
                Cue {
                    letter: 'B',
                    colour: Colour::Green
                }
            ]
        );
        assert_eq!(
            t.starts(),
            &[Start {
                x: 1,
                y: 1,
                heading: Heading::South
            }]
        );
        assert_eq!(t.cell(t.index(1, 1)), Cell::FREE);
        assert_eq!(t.cell(t.index(0, 0)), Cell::OBSTACLE);
        assert_eq!(t.cell(t.index(3, 1)), Cell::cue(CueId(0)));
        // The padding border reads as obstacle.
        assert_eq!(t.cell(0), Cell::OBSTACLE);
        let approaches = t.approaches(CueId(0));
        assert_eq!(approaches, vec![(t.index(2, 1), Heading::East)]);
    }

    #[test]
    fn default_testbed_is_the_thesis_testbed() {
        let t = Testbed::kirke1998();
        assert_eq!((t.width(), t.height()), (93, 33));
        assert_eq!(t.cues().len(), 60);
        assert_eq!(t.starts().len(), 15);
        // Letters A-O in each of the four colours.
        for colour in Colour::GOAL_ORDER {
            for letter in 'A'..='O' {
                assert!(
                    t.cue_id(Cue { letter, colour }).is_some(),
                    "{letter} {colour:?}"
                );
            }
        }
        // A wall all round (some cues are set into it).
        for x in 0..93 {
            assert!(!t.cell(t.index(x, 0)).is_free());
            assert!(!t.cell(t.index(x, 32)).is_free());
        }
        for y in 0..33 {
            assert!(!t.cell(t.index(0, y)).is_free());
            assert!(!t.cell(t.index(92, y)).is_free());
        }
        // Start cells in one line across the top.
        assert!(t.starts().iter().all(|s| s.y == t.starts()[0].y));
        let s = t.summary();
        assert!(s.unreachable.is_empty() && s.no_approach.is_empty());
        // Every cue has exactly one approach cell: facing it fixes the pose.
        assert!(s.multiple_approaches.is_empty());
        for id in 0..60 {
            assert_eq!(t.approaches(CueId(id)).len(), 1);
        }
        // About 2% of the cells are cues (§4.1).
        let share: f64 = 60.0 / (93.0 * 33.0);
        assert!((share - 0.02).abs() < 0.001);
    }

    /// `kirke1998-dotted` is kirke1998 with the cues moved: the same size, start line and
    /// 60 cues, every obstacle of kirke1998 still one (the cues' old cells too), and
    /// each cue a block standing free, off the outer wall, with two to four approach
    /// cells, all reachable; it has blocks of each kind.
    #[test]
    fn dotted_testbed_is_kirke1998_with_its_cues_dotted() {
        let d = Testbed::built_in("kirke1998-dotted").unwrap();
        let k = Testbed::kirke1998();
        assert_eq!((d.width(), d.height()), (93, 33));
        assert_eq!(d.starts(), k.starts());
        let mut cues = d.cues().to_vec();
        let mut want = k.cues().to_vec();
        cues.sort();
        want.sort();
        assert_eq!(cues, want);
        for y in 0..33 {
            for x in 0..93 {
                let (kc, dc) = (k.cell(k.index(x, y)), d.cell(d.index(x, y)));
                if !kc.is_free() {
                    assert_eq!(dc, Cell::OBSTACLE, "({x}, {y})");
                }
            }
        }
        let s = d.summary();
        assert!(s.unreachable.is_empty() && s.no_approach.is_empty());
        let mut kinds = [0; 5];
        for id in 0..60 {
            let id = CueId(id);
            let n = d.approaches(id).len();
            assert!((2..=4).contains(&n), "{}: {n}", d.cue(id));
            kinds[n] += 1;
            let (x, y) = d.coords(d.cue_cells[id.index()]);
            assert!(
                x > 1 && x < 91 && y > 1 && y < 31,
                "{} by the wall",
                d.cue(id)
            );
        }
        assert_eq!(kinds, [0, 0, 30, 15, 15]);
    }

    #[test]
    fn headings_turn() {
        assert_eq!(Heading::North.right(), Heading::East);
        assert_eq!(Heading::North.left(), Heading::West);
        assert_eq!(Heading::West.right(), Heading::North);
        assert_eq!(Heading::South.reverse(), Heading::North);
        assert_eq!(Heading::East.left(), Heading::North);
        for h in Heading::ALL {
            assert_eq!(h.right().left(), h);
            assert_eq!(h.right().right(), h.reverse());
            assert_eq!(h.turned(4), h);
        }
    }

    /// The example in docs/testbed-format.md parses and means what the text says.
    #[test]
    fn documented_example_parses() {
        let doc = include_str!("../../../docs/testbed-format.md");
        let start = doc.find("```text\n").unwrap() + "```text\n".len();
        let example = &doc[start..start + doc[start..].find("```").unwrap()];
        let t = Testbed::parse("example.txt", example).unwrap();
        assert_eq!(t.name(), "example");
        assert_eq!((t.width(), t.height()), (9, 7));
        assert_eq!(t.starts().len(), 2);
        let s = t.summary();
        assert_eq!(s.cues, 2);
        assert!(s.multiple_approaches.is_empty() && s.unreachable.is_empty());
    }
}
