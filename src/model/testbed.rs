//! The world the robots live in: a grid of free cells, obstacles and cues ("salient points"), read from a plain-text file (§4.1).
//!
//! The format is described in `docs/testbed-format.md`. In short: a `map:` section draws
//! the world one character per cell (`#` obstacle, `.` free, `^ > v <` a start cell with
//! the robot's initial heading, `A`–`Z` a cue), and a `colours:` section of the same size
//! gives each cue its colour (`r`, `b`, `g`, `y`). Lines starting with `;` are comments.

use std::collections::VecDeque;
use std::fmt;

use serde::Serialize;

/// The thesis's testbed (§4.1, Figure 1.0), redrawn: 93×33, walled, 60 cues, 15 start cells.
pub const KIRKE1998: &str = include_str!("../../testbeds/kirke1998.txt");
/// The name under which [`KIRKE1998`] is known in outputs and error messages.
pub const KIRKE1998_NAME: &str = "kirke1998";

/// The testbeds built into the program, by name: the thesis's, and one of four times its
/// area (186×66, 104 cues, 62 start cells) for larger teams.
pub const BUILT_IN: [(&str, &str); 2] = [
    (KIRKE1998_NAME, KIRKE1998),
    (
        "kirke1998-x4",
        include_str!("../../testbeds/kirke1998-x4.txt"),
    ),
];

/// The largest width or height accepted, far above the thesis's 93×33.
pub const MAX_SIDE: usize = 4096;

/// A cue's colour. The thesis uses red, blue, green and yellow (§4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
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
        match c {
            'r' => Some(Colour::Red),
            'g' => Some(Colour::Green),
            'y' => Some(Colour::Yellow),
            'b' => Some(Colour::Blue),
            _ => None,
        }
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
        match self {
            Colour::Red => "red",
            Colour::Green => "green",
            Colour::Yellow => "yellow",
            Colour::Blue => "blue",
        }
    }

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
        match c {
            '^' => Some(Heading::North),
            '>' => Some(Heading::East),
            'v' => Some(Heading::South),
            '<' => Some(Heading::West),
            _ => None,
        }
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

/// A place in a testbed file: 1-based line and column (characters, not bytes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Position {
    pub line: usize,
    pub column: Option<usize>,
}

/// A malformed testbed: what is wrong and where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TestbedError {
    /// The file name, or the built-in testbed's name.
    pub origin: String,
    /// Where in the file, when the problem has a place.
    pub position: Option<Position>,
    pub message: String,
}

impl fmt::Display for TestbedError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.position {
            Some(Position {
                line,
                column: Some(c),
            }) => write!(f, "{}:{}:{}: {}", self.origin, line, c, self.message),
            Some(Position { line, column: None }) => {
                write!(f, "{}:{}: {}", self.origin, line, self.message)
            }
            None => write!(f, "{}: {}", self.origin, self.message),
        }
    }
}

impl std::error::Error for TestbedError {}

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
    /// FNV-1a 64 of the file text with `\r\n` read as `\n`, so outputs can name exactly
    /// which testbed they used, whatever the platform's line endings.
    content_hash: u64,
    /// The file's text, `\r\n` read as `\n`: what the hash is of, so a result folder
    /// can keep the very testbed its trials ran on.
    text: String,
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

    /// Reads a testbed file. `origin` names it in error messages.
    pub fn parse(origin: &str, text: &str) -> Result<Testbed, TestbedError> {
        Parser::new(origin).parse(text)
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

    /// Free cells reachable from any start cell by moving between free 4-neighbours.
    fn reachable(&self) -> Vec<bool> {
        let mut seen = vec![false; self.cells.len()];
        let mut queue: VecDeque<usize> = VecDeque::new();
        for s in &self.starts {
            let i = self.index(s.x, s.y);
            if !seen[i] {
                seen[i] = true;
                queue.push_back(i);
            }
        }
        while let Some(i) = queue.pop_front() {
            for h in Heading::ALL {
                let n = self.neighbour(i, h);
                if !seen[n] && self.cell(n).is_free() {
                    seen[n] = true;
                    queue.push_back(n);
                }
            }
        }
        seen
    }

    /// What `cooplearn testbed check` reports.
    pub fn summary(&self) -> Summary {
        let reachable = self.reachable();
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
            } else if !approaches.iter().any(|&(n, _)| reachable[n]) {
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

/// FNV-1a, 64 bit: a small, fixed, portable hash for naming file contents.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Section {
    Header,
    Map,
    Colours,
}

/// One row of a grid section, with the file line it came from.
struct Row {
    line: usize,
    chars: Vec<char>,
}

struct Parser<'a> {
    origin: &'a str,
}

impl<'a> Parser<'a> {
    fn new(origin: &'a str) -> Parser<'a> {
        Parser { origin }
    }

    fn error(
        &self,
        line: usize,
        column: Option<usize>,
        message: impl Into<String>,
    ) -> TestbedError {
        TestbedError {
            origin: self.origin.to_string(),
            position: (line > 0).then_some(Position { line, column }),
            message: message.into(),
        }
    }

    fn parse(&self, text: &str) -> Result<Testbed, TestbedError> {
        let mut name: Option<String> = None;
        let mut section = Section::Header;
        let mut map: Vec<Row> = Vec::new();
        let mut colours: Vec<Row> = Vec::new();
        let mut map_line = 0;
        let mut colours_line = 0;
        let mut last_line = 0;

        for (n, raw) in text.lines().enumerate() {
            let line = n + 1;
            last_line = line;
            let trimmed = raw.trim_end();
            if trimmed.is_empty() || trimmed.starts_with(';') {
                continue;
            }
            match trimmed {
                "map:" => {
                    if section != Section::Header {
                        return Err(self.error(line, Some(1), "a second 'map:' section"));
                    }
                    section = Section::Map;
                    map_line = line;
                    continue;
                }
                "colours:" | "colors:" => {
                    match section {
                        Section::Header => {
                            return Err(self.error(
                                line,
                                Some(1),
                                "'colours:' before 'map:'; the map comes first",
                            ))
                        }
                        Section::Colours => {
                            return Err(self.error(line, Some(1), "a second 'colours:' section"))
                        }
                        Section::Map => {}
                    }
                    section = Section::Colours;
                    colours_line = line;
                    continue;
                }
                _ => {}
            }
            match section {
                Section::Header => {
                    let Some((key, value)) = trimmed.split_once(':') else {
                        return Err(self.error(
                            line,
                            Some(1),
                            format!(
                                "expected 'name: ...', 'map:' or a comment starting with ';', found '{}'",
                                trimmed
                            ),
                        ));
                    };
                    match key.trim() {
                        "name" => name = Some(value.trim().to_string()),
                        other => {
                            return Err(self.error(
                                line,
                                Some(1),
                                format!("unknown header key '{other}' (the only key is 'name')"),
                            ))
                        }
                    }
                }
                Section::Map => map.push(Row {
                    line,
                    chars: trimmed.chars().collect(),
                }),
                Section::Colours => colours.push(Row {
                    line,
                    chars: trimmed.chars().collect(),
                }),
            }
        }

        if section == Section::Header {
            return Err(self.error(
                0,
                None,
                "no 'map:' section: the grid must follow a line reading 'map:'",
            ));
        }
        let Some(first) = map.first() else {
            return Err(self.error(map_line, None, "the 'map:' section has no rows"));
        };
        let width = first.chars.len();
        let height = map.len();
        if width > MAX_SIDE || height > MAX_SIDE {
            return Err(self.error(
                map_line,
                None,
                format!("the map is {width} x {height}; the largest accepted side is {MAX_SIDE}"),
            ));
        }
        for row in &map {
            if row.chars.len() != width {
                return Err(self.error(
                    row.line,
                    Some(row.chars.len().min(width) + 1),
                    format!(
                        "this row has {} cells but the first row (line {}) has {}",
                        row.chars.len(),
                        first.line,
                        width
                    ),
                ));
            }
        }

        let stride = width + 2;
        let mut cells = vec![Cell::OBSTACLE; stride * (height + 2)];
        let mut letters: Vec<(usize, usize, char)> = Vec::new();
        let mut starts = Vec::new();
        for (y, row) in map.iter().enumerate() {
            for (x, &c) in row.chars.iter().enumerate() {
                let i = (y + 1) * stride + x + 1;
                cells[i] = match c {
                    '#' => Cell::OBSTACLE,
                    '.' => Cell::FREE,
                    'A'..='Z' => {
                        letters.push((x, y, c));
                        Cell::OBSTACLE // replaced by the cue once its colour is known
                    }
                    _ => match Heading::from_code(c) {
                        Some(heading) => {
                            starts.push(Start { x, y, heading });
                            Cell::FREE
                        }
                        None => {
                            return Err(self.error(
                                row.line,
                                Some(x + 1),
                                format!(
                                "unknown cell '{}': expected '#' (obstacle), '.' (free), a start \
                                     cell '^', '>', 'v' or '<', or a cue letter 'A'-'Z'",
                                c.escape_debug()
                            ),
                            ))
                        }
                    },
                };
            }
        }

        let mut cues: Vec<Cue> = Vec::new();
        let mut cue_cells = Vec::new();
        let mut cue_rows: Vec<(usize, usize)> = Vec::new(); // (line, column) of each cue in the map
        if !letters.is_empty() || section == Section::Colours {
            if section != Section::Colours {
                let (x, y, c) = letters[0];
                return Err(self.error(
                    map[y].line,
                    Some(x + 1),
                    format!(
                        "cue '{c}' has no colour: the map has cues, so a 'colours:' section of the \
                         same size must follow it"
                    ),
                ));
            }
            if colours.len() != height {
                let line = colours.last().map_or(colours_line, |r| r.line);
                return Err(self.error(
                    line,
                    None,
                    format!(
                        "the 'colours:' section has {} rows but the map has {}",
                        colours.len(),
                        height
                    ),
                ));
            }
            for (y, row) in colours.iter().enumerate() {
                if row.chars.len() != width {
                    return Err(self.error(
                        row.line,
                        Some(row.chars.len().min(width) + 1),
                        format!(
                            "this colour row has {} cells but the map rows have {}",
                            row.chars.len(),
                            width
                        ),
                    ));
                }
                for (x, &c) in row.chars.iter().enumerate() {
                    let is_cue = map[y].chars[x].is_ascii_uppercase();
                    match (is_cue, Colour::from_code(c)) {
                        (true, Some(colour)) => {
                            let letter = map[y].chars[x];
                            let cue = Cue { letter, colour };
                            if let Some(j) = cues.iter().position(|&k| k == cue) {
                                let (l, col) = cue_rows[j];
                                return Err(self.error(
                                    map[y].line,
                                    Some(x + 1),
                                    format!(
                                        "cue {cue} appears twice (also at line {l}, column {col}); \
                                         each cue must be discriminable"
                                    ),
                                ));
                            }
                            let i = (y + 1) * stride + x + 1;
                            let id = CueId(cues.len() as u8);
                            cells[i] = Cell::cue(id);
                            cues.push(cue);
                            cue_cells.push(i);
                            cue_rows.push((map[y].line, x + 1));
                        }
                        (true, None) => {
                            return Err(self.error(
                                row.line,
                                Some(x + 1),
                                format!(
                                    "expected the colour of cue '{}' (line {}, column {}): 'r', \
                                     'g', 'y' or 'b', found '{}'",
                                    map[y].chars[x],
                                    map[y].line,
                                    x + 1,
                                    c.escape_debug()
                                ),
                            ))
                        }
                        (false, Some(_)) => {
                            return Err(self.error(
                                row.line,
                                Some(x + 1),
                                format!(
                                    "colour '{}' where the map (line {}, column {}) has no cue",
                                    c,
                                    map[y].line,
                                    x + 1
                                ),
                            ))
                        }
                        (false, None) => {}
                    }
                }
            }
        }
        debug_assert_eq!(cues.len(), letters.len(), "every cue letter has a colour");
        if starts.is_empty() {
            return Err(self.error(
                last_line.max(map_line),
                None,
                "no start cell: mark where robots start with '^', '>', 'v' or '<'",
            ));
        }

        // North and west as wrapping offsets: adding one subtracts.
        let (north, west) = (stride.wrapping_neg(), 1usize.wrapping_neg());
        let text = text.replace("\r\n", "\n");
        Ok(Testbed {
            name: name.unwrap_or_else(|| default_name(self.origin)),
            width,
            height,
            cells,
            offsets: [north, 1, stride, west, 0, 0, 0, 0],
            cues,
            cue_cells,
            starts,
            content_hash: fnv1a64(text.as_bytes()),
            text,
        })
    }
}

/// A testbed without a `name:` line is named after its file, without folders or extension.
fn default_name(origin: &str) -> String {
    let base = origin.rsplit(['/', '\\']).next().unwrap_or(origin);
    base.split('.').next().unwrap_or(base).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "\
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

    fn parse_err(text: &str) -> TestbedError {
        Testbed::parse("t.txt", text).unwrap_err()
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

    #[test]
    fn unknown_cell_names_line_and_column() {
        let e = parse_err("map:\n####\n#v?#\n####\n");
        assert_eq!(
            e.position,
            Some(Position {
                line: 3,
                column: Some(3)
            })
        );
        assert!(e.message.contains("unknown cell '?'"), "{e}");
        assert!(
            e.to_string().starts_with("t.txt:3:3: unknown cell '?'"),
            "{e}"
        );
    }

    #[test]
    fn ragged_rows_are_rejected() {
        let e = parse_err("map:\n####\n#v.\n####\n");
        assert_eq!(
            e.position,
            Some(Position {
                line: 3,
                column: Some(4)
            })
        );
        assert!(e.message.contains("has 3 cells"), "{e}");
    }

    #[test]
    fn cue_without_colour_layer_is_rejected() {
        let e = parse_err("map:\n####\n#vA#\n####\n");
        assert_eq!(
            e.position,
            Some(Position {
                line: 3,
                column: Some(3)
            })
        );
        assert!(e.message.contains("no colour"), "{e}");
    }

    #[test]
    fn bad_colour_is_rejected() {
        let e = parse_err("map:\n####\n#vA#\n####\ncolours:\n....\n..x.\n....\n");
        assert_eq!(
            e.position,
            Some(Position {
                line: 7,
                column: Some(3)
            })
        );
        assert!(e.message.contains("found 'x'"), "{e}");
    }

    #[test]
    fn colour_without_cue_is_rejected() {
        let e = parse_err("map:\n####\n#vA#\n####\ncolours:\n.r..\n..r.\n....\n");
        assert_eq!(
            e.position,
            Some(Position {
                line: 6,
                column: Some(2)
            })
        );
        assert!(e.message.contains("has no cue"), "{e}");
    }

    #[test]
    fn colour_layer_must_match_the_map() {
        let e = parse_err("map:\n####\n#vA#\n####\ncolours:\n....\n..r.\n");
        assert!(e.message.contains("has 2 rows but the map has 3"), "{e}");
        let e = parse_err("map:\n####\n#vA#\n####\ncolours:\n....\n..r\n....\n");
        assert_eq!(
            e.position,
            Some(Position {
                line: 7,
                column: Some(4)
            })
        );
    }

    #[test]
    fn duplicate_cue_is_rejected() {
        let e = parse_err("map:\n#####\n#vAA#\n#####\ncolours:\n.....\n..rr.\n.....\n");
        assert_eq!(
            e.position,
            Some(Position {
                line: 3,
                column: Some(4)
            })
        );
        assert!(
            e.message
                .contains("appears twice (also at line 3, column 3)"),
            "{e}"
        );
    }

    #[test]
    fn missing_map_and_start_are_rejected() {
        let e = parse_err("; nothing here\n");
        assert!(e.message.contains("no 'map:' section"), "{e}");
        let e = parse_err("map:\n");
        assert!(e.message.contains("has no rows"), "{e}");
        let e = parse_err("map:\n###\n#.#\n###\n");
        assert!(e.message.contains("no start cell"), "{e}");
        let e = parse_err("size: 3\nmap:\n#v#\n");
        assert_eq!(
            e.position,
            Some(Position {
                line: 1,
                column: Some(1)
            })
        );
        assert!(e.message.contains("unknown header key 'size'"), "{e}");
    }

    #[test]
    fn comments_blank_lines_and_crlf_are_ignored() {
        let text = SMALL
            .replace('\n', "\r\n")
            .replace("map:\r\n", "map:\r\n; inside\r\n\r\n");
        let t = Testbed::parse("crlf.txt", &text).unwrap();
        assert_eq!((t.width(), t.height()), (5, 4));
        let lf = text.replace("\r\n", "\n");
        assert_eq!(
            t.content_hash(),
            Testbed::parse("lf.txt", &lf).unwrap().content_hash(),
            "line endings do not change the hash"
        );
    }

    #[test]
    fn name_defaults_to_the_file_stem() {
        let t = Testbed::parse("dir/maze.v2.txt", "map:\n#v#\n").unwrap();
        assert_eq!(t.name(), "maze");
    }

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

    #[test]
    fn large_worlds_parse() {
        let side = 1000;
        let mut text = String::from("map:\n");
        for y in 0..side {
            let row: String = (0..side)
                .map(|x| if x == 0 && y == 0 { 'v' } else { '.' })
                .collect();
            text.push_str(&row);
            text.push('\n');
        }
        let t = Testbed::parse("big.txt", &text).unwrap();
        assert_eq!((t.width(), t.height()), (side, side));
    }

    /// The example in docs/testbed-format.md parses and means what the text says.
    #[test]
    fn documented_example_parses() {
        let doc = include_str!("../../docs/testbed-format.md");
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
