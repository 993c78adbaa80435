//! Reading a testbed file (docs/testbed-format.md): its lines into sections, the map into cells, the colour layer into cues.

use std::fmt;
use std::io::BufRead;

use super::lines::{LineError, Lines, MAX_FILE_BYTES, MAX_LINE_BYTES};
use super::{fnv1a64, Cell, Colour, Cue, CueId, Heading, Start, Testbed, TestbedError, MAX_SIDE};

/// A place in a testbed file: 1-based line and column (characters, not bytes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Position {
    pub line: usize,
    pub column: Option<usize>,
}

/// `LINE:COLUMN`, or `LINE` when the problem is a whole line.
impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.column {
            Some(c) => write!(f, "{}:{c}", self.line),
            None => write!(f, "{}", self.line),
        }
    }
}

/// A testbed text that is not a valid testbed: what is wrong and where.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{origin}{}: {message}", position.map(|p| format!(":{p}")).unwrap_or_default())]
pub struct ParseError {
    /// The file name, or the built-in testbed's name.
    pub origin: String,
    /// Where in the file, when the problem has a place.
    pub position: Option<Position>,
    pub message: String,
}

/// The message for a file past [`MAX_FILE_BYTES`].
pub(super) fn too_large() -> String {
    format!(
        "the file is larger than {} MiB, the largest testbed file accepted",
        MAX_FILE_BYTES >> 20
    )
}

/// Reads a testbed text as it streams (never whole: see [`Lines`]); `origin` names it
/// in error messages and, without a `name:` line, names the testbed.
pub(super) fn parse(origin: &str, text: impl BufRead) -> Result<Testbed, TestbedError> {
    let parser = Parser { origin };
    let mut lines = Lines::new(text);
    let sections = parser.sections(&mut lines)?;
    let width = parser.width(&sections)?;
    let mut grid = parser.grid(&sections.map, width)?;
    let (cues, cue_cells) = parser.colour_cues(&sections, &mut grid)?;
    if grid.starts.is_empty() {
        return Err(parser.error(
            sections.last_line.max(sections.map_line),
            None,
            "no start cell: mark where robots start with '^', '>', 'v' or '<'",
        ));
    }

    let stride = width + 2;
    // North and west as wrapping offsets: adding one subtracts.
    let (north, west) = (stride.wrapping_neg(), 1usize.wrapping_neg());
    let mut testbed = Testbed {
        name: sections
            .name
            .map_or_else(|| default_name(origin), |(name, _)| name),
        width,
        height: sections.map.len(),
        cells: grid.cells,
        offsets: [north, 1, stride, west, 0, 0, 0, 0],
        cues,
        cue_cells,
        starts: grid.starts,
        content_hash: 0,
        text: String::new(),
        regions: Default::default(),
    };
    testbed.text = lines.into_text();
    testbed.content_hash = fnv1a64(testbed.text.as_bytes());
    testbed.regions = super::reach::Regions::of(&testbed);
    Ok(testbed)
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

/// The file's lines sorted into sections, before any cell is read.
struct Sections {
    /// The name and the line it was given on.
    name: Option<(String, usize)>,
    /// The last section begun: `Header` if the file has no `map:`.
    reached: Section,
    map: Vec<Row>,
    colours: Vec<Row>,
    /// The lines of the `map:` and `colours:` headings (0 if absent).
    map_line: usize,
    colours_line: usize,
    /// The file's last line.
    last_line: usize,
}

/// The map read cell by cell. Cue cells are obstacles until the colour layer says
/// which cue each is.
struct Grid {
    /// Padded like [`Testbed`]'s cells.
    cells: Vec<Cell>,
    /// Each cue letter and where it is (x, y), in reading order.
    letters: Vec<(usize, usize, char)>,
    starts: Vec<Start>,
}

struct Parser<'a> {
    origin: &'a str,
}

impl Parser<'_> {
    fn error(
        &self,
        line: usize,
        column: Option<usize>,
        message: impl Into<String>,
    ) -> TestbedError {
        TestbedError::Parse(ParseError {
            origin: self.origin.to_string(),
            position: (line > 0).then_some(Position { line, column }),
            message: message.into(),
        })
    }

    /// What went wrong reading a line, as a parse error at that line.
    fn line_error(&self, e: LineError) -> TestbedError {
        match e {
            LineError::Io(source) => TestbedError::Read {
                path: self.origin.into(),
                source,
            },
            LineError::TooLong { line } => self.error(
                line,
                None,
                format!(
                    "line longer than {MAX_LINE_BYTES} bytes: no testbed line is (a map row has \
                     at most {MAX_SIDE} cells)"
                ),
            ),
            LineError::TooLarge { line } => self.error(line, None, too_large()),
            LineError::NotUtf8 { line, column } => self.error(
                line,
                Some(column),
                "not UTF-8 text: save the file as UTF-8 (a map needs only ASCII)",
            ),
        }
    }

    /// Sorts the lines into header, map and colour rows, skipping comments and blank
    /// lines, and reads the header. Stops at the first row past [`MAX_SIDE`] cells and
    /// at the first grid of more than [`MAX_SIDE`] rows, before reading on.
    fn sections<R: BufRead>(&self, lines: &mut Lines<R>) -> Result<Sections, TestbedError> {
        let mut s = Sections {
            name: None,
            reached: Section::Header,
            map: Vec::new(),
            colours: Vec::new(),
            map_line: 0,
            colours_line: 0,
            last_line: 0,
        };
        while let Some((line, raw)) = lines.next_line().map_err(|e| self.line_error(e))? {
            s.last_line = line;
            let trimmed = raw.trim_end();
            if trimmed.is_empty() || trimmed.starts_with(';') {
                continue;
            }
            match (trimmed, s.reached) {
                ("map:", Section::Header) => {
                    s.reached = Section::Map;
                    s.map_line = line;
                }
                ("map:", _) => return Err(self.error(line, Some(1), "a second 'map:' section")),
                ("colours:" | "colors:", Section::Header) => {
                    return Err(self.error(
                        line,
                        Some(1),
                        "'colours:' before 'map:'; the map comes first",
                    ))
                }
                ("colours:" | "colors:", Section::Colours) => {
                    return Err(self.error(line, Some(1), "a second 'colours:' section"))
                }
                ("colours:" | "colors:", Section::Map) => {
                    s.reached = Section::Colours;
                    s.colours_line = line;
                }
                (_, Section::Header) => {
                    let name = self.header(line, trimmed)?;
                    if let Some((_, first)) = &s.name {
                        return Err(self.error(
                            line,
                            Some(1),
                            format!("a second 'name:' (the first is on line {first})"),
                        ));
                    }
                    s.name = Some((name, line));
                }
                (_, section) => {
                    let rows = if section == Section::Map {
                        &mut s.map
                    } else {
                        &mut s.colours
                    };
                    rows.push(self.row(line, trimmed, rows.len())?);
                }
            }
        }
        Ok(s)
    }

    /// A row of the map or the colour layer, the `index`th of its section, refused at
    /// once if it would make a side larger than [`MAX_SIDE`].
    fn row(&self, line: usize, text: &str, index: usize) -> Result<Row, TestbedError> {
        let chars: Vec<char> = text.chars().collect();
        if chars.len() > MAX_SIDE {
            return Err(self.error(
                line,
                Some(MAX_SIDE + 1),
                format!(
                    "this row has {} cells; the largest accepted side is {MAX_SIDE}",
                    chars.len()
                ),
            ));
        }
        if index == MAX_SIDE {
            return Err(self.error(
                line,
                None,
                format!(
                    "row {} of a grid; the largest accepted side is {MAX_SIDE}",
                    index + 1
                ),
            ));
        }
        Ok(Row { line, chars })
    }

    /// A header line: `name: TEXT`, the only key; gives the name.
    fn header(&self, line: usize, text: &str) -> Result<String, TestbedError> {
        let Some((key, value)) = text.split_once(':') else {
            return Err(self.error(
                line,
                Some(1),
                format!(
                    "expected 'name: ...', 'map:' or a comment starting with ';', found '{text}'"
                ),
            ));
        };
        match key.trim() {
            "name" if value.trim().is_empty() => Err(self.error(
                line,
                Some(text.len() + 1),
                "empty name: write 'name: TEXT', or leave the line out to name the testbed \
                 after its file",
            )),
            "name" => Ok(value.trim().to_string()),
            other => Err(self.error(
                line,
                Some(1),
                format!("unknown header key '{other}' (the only key is 'name')"),
            )),
        }
    }

    /// The map's width: there is a map, it has rows, and all are as long as the first
    /// (each no longer than [`MAX_SIDE`], as [`Parser::row`] made sure).
    fn width(&self, s: &Sections) -> Result<usize, TestbedError> {
        if s.reached == Section::Header {
            return Err(self.error(
                0,
                None,
                "no 'map:' section: the grid must follow a line reading 'map:'",
            ));
        }
        let Some(first) = s.map.first() else {
            return Err(self.error(s.map_line, None, "the 'map:' section has no rows"));
        };
        let width = first.chars.len();
        debug_assert!(
            width <= MAX_SIDE && s.map.len() <= MAX_SIDE,
            "rows are bounded as read"
        );
        for row in &s.map {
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
        Ok(width)
    }

    /// Reads the map's cells into the padded grid, noting start cells and cue letters.
    fn grid(&self, map: &[Row], width: usize) -> Result<Grid, TestbedError> {
        let stride = width + 2;
        let mut grid = Grid {
            cells: vec![Cell::OBSTACLE; stride * (map.len() + 2)],
            letters: Vec::new(),
            starts: Vec::new(),
        };
        for (y, row) in map.iter().enumerate() {
            for (x, &c) in row.chars.iter().enumerate() {
                grid.cells[(y + 1) * stride + x + 1] = match c {
                    '#' => Cell::OBSTACLE,
                    '.' => Cell::FREE,
                    'A'..='Z' => {
                        grid.letters.push((x, y, c));
                        Cell::OBSTACLE // replaced by the cue once its colour is known
                    }
                    _ => match Heading::from_code(c) {
                        Some(heading) => {
                            grid.starts.push(Start { x, y, heading });
                            Cell::FREE
                        }
                        None => {
                            return Err(self.error(
                                row.line,
                                Some(x + 1),
                                format!(
                                    "unknown cell '{}': expected '#' (obstacle), '.' (free), a \
                                     start cell '^', '>', 'v' or '<', or a cue letter 'A'-'Z'",
                                    c.escape_debug()
                                ),
                            ))
                        }
                    },
                };
            }
        }
        Ok(grid)
    }

    /// §3.3.2: reads the colour layer, making each cue letter a discriminable cue in
    /// the grid. Gives the cues in reading order and their padded grid cells.
    fn colour_cues(
        &self,
        s: &Sections,
        grid: &mut Grid,
    ) -> Result<(Vec<Cue>, Vec<usize>), TestbedError> {
        let mut cues: Vec<Cue> = Vec::new();
        let mut cue_cells = Vec::new();
        if grid.letters.is_empty() && s.reached != Section::Colours {
            return Ok((cues, cue_cells));
        }
        if s.reached != Section::Colours {
            let (x, y, c) = grid.letters[0];
            return Err(self.error(
                s.map[y].line,
                Some(x + 1),
                format!(
                    "cue '{c}' has no colour: the map has cues, so a 'colours:' section of the \
                     same size must follow it"
                ),
            ));
        }
        let (map, width) = (&s.map, s.map[0].chars.len());
        if s.colours.len() != map.len() {
            let line = s.colours.last().map_or(s.colours_line, |r| r.line);
            return Err(self.error(
                line,
                None,
                format!(
                    "the 'colours:' section has {} rows but the map has {}",
                    s.colours.len(),
                    map.len()
                ),
            ));
        }
        for (y, row) in s.colours.iter().enumerate() {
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
                let Some(cue) = self.colour_cell(row, &map[y], x, c)? else {
                    continue;
                };
                // Cues are found in reading order, as the letters were: cue j is letter j.
                if let Some(j) = cues.iter().position(|&k| k == cue) {
                    let (first_x, first_y, _) = grid.letters[j];
                    return Err(self.error(
                        map[y].line,
                        Some(x + 1),
                        format!(
                            "cue {cue} appears twice (also at line {}, column {}); each cue \
                             must be discriminable",
                            map[first_y].line,
                            first_x + 1
                        ),
                    ));
                }
                let i = (y + 1) * (width + 2) + x + 1;
                grid.cells[i] = Cell::cue(CueId(cues.len() as u8));
                cues.push(cue);
                cue_cells.push(i);
            }
        }
        debug_assert_eq!(
            cues.len(),
            grid.letters.len(),
            "every cue letter has a colour"
        );
        Ok((cues, cue_cells))
    }

    /// One cell of the colour layer against the map cell at the same place (column
    /// `x + 1`): the cue there, `None` where the map has no cue, or the mismatch.
    fn colour_cell(
        &self,
        row: &Row,
        map_row: &Row,
        x: usize,
        c: char,
    ) -> Result<Option<Cue>, TestbedError> {
        let letter = map_row.chars[x];
        match (letter.is_ascii_uppercase(), Colour::from_code(c)) {
            (true, Some(colour)) => Ok(Some(Cue { letter, colour })),
            (true, None) => Err(self.error(
                row.line,
                Some(x + 1),
                format!(
                    "expected the colour of cue '{letter}' (line {}, column {}): 'r', 'g', 'y' \
                     or 'b', found '{}'",
                    map_row.line,
                    x + 1,
                    c.escape_debug()
                ),
            )),
            (false, Some(_)) => Err(self.error(
                row.line,
                Some(x + 1),
                format!(
                    "colour '{c}' where the map (line {}, column {}) has no cue",
                    map_row.line,
                    x + 1
                ),
            )),
            (false, None) => Ok(None),
        }
    }
}

/// A testbed without a `name:` line is named after its file, without folders or extension.
fn default_name(origin: &str) -> String {
    let base = origin.rsplit(['/', '\\']).next().unwrap_or(origin);
    base.split('.').next().unwrap_or(base).to_string()
}

#[cfg(test)]
mod tests {
    use super::super::tests::SMALL;
    use super::super::Testbed;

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
}
