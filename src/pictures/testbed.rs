//! A testbed drawn as the thesis's Figure 1.0 showed it: obstacles, free cells, the
//! lettered cues in their colours, and the start cells with their headings.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontDesc;

use super::png::{draw_png, PNG_SCALE};
use super::svg::{annotate_svg, draw_svg};
use super::text::{font, text_width};
use super::{err, write_pictures, PlotError};
use crate::model::testbed::{Colour, Heading, Testbed};

/// The side of a cell in SVG pixels: big enough to letter a cue on the thesis's 93x33
/// testbed, small enough that a large testbed stays a sane picture.
fn cell_side(t: &Testbed) -> u32 {
    let longest = t.width().max(t.height()).max(1) as u32;
    (1488 / longest).clamp(2, 24)
}

/// Far above any testbed a picture helps with (the thesis's has 3,069 cells); beyond it
/// the PNG alone would take gigabytes.
const TESTBED_MAX_CELLS: usize = 1_000_000;

fn check_drawable(t: &Testbed) -> Result<(), String> {
    let cells = t.width() * t.height();
    if cells > TESTBED_MAX_CELLS {
        return Err(format!(
            "{} x {} cells is too large to draw (at most {TESTBED_MAX_CELLS} cells)",
            t.width(),
            t.height()
        ));
    }
    Ok(())
}

const TESTBED_MARGIN: u32 = 20;
const TESTBED_TITLE: u32 = 34;
const TESTBED_LEGEND: u32 = 40;
const TESTBED_MIN_WIDTH: u32 = 720;

/// A testbed picture's size in SVG pixels; the PNG is [`PNG_SCALE`] times larger.
pub fn testbed_size(t: &Testbed) -> (u32, u32) {
    let c = cell_side(t);
    let w = (t.width() as u32 * c + 2 * TESTBED_MARGIN).max(TESTBED_MIN_WIDTH);
    let h =
        TESTBED_MARGIN + TESTBED_TITLE + t.height() as u32 * c + TESTBED_LEGEND + TESTBED_MARGIN;
    (w, h)
}

/// Where a testbed picture's grid lies in its SVG: the top-left corner of cell (0, 0)
/// and the side of a cell, in SVG pixels (the watch page draws its robots there).
pub fn testbed_grid(t: &Testbed) -> (f64, f64, f64) {
    let g = Grid::of(t, testbed_size(t).0, 1);
    (g.x0 as f64, g.y0 as f64, g.c as f64)
}

fn cue_colour(c: Colour) -> RGBColor {
    match c {
        Colour::Red => RGBColor(214, 39, 40),
        Colour::Green => RGBColor(34, 139, 34),
        Colour::Yellow => RGBColor(240, 195, 0),
        Colour::Blue => RGBColor(31, 98, 196),
    }
}

/// Letters on a cue: white reads on red, green and blue; black on yellow.
fn letter_colour(c: Colour) -> RGBColor {
    match c {
        Colour::Yellow => BLACK,
        _ => WHITE,
    }
}

const OBSTACLE: RGBColor = RGBColor(52, 52, 56);
const FREE: RGBColor = RGBColor(246, 243, 236);
const GRID: RGBColor = RGBColor(226, 221, 210);
const START: RGBColor = RGBColor(20, 20, 20);

fn heading_arrow(h: Heading, x: i32, y: i32, c: i32) -> Vec<(i32, i32)> {
    let m = c as f64 / 2.0;
    let (cx, cy) = (x as f64 + m, y as f64 + m);
    let r = m * 0.72;
    // Tip, then the two back corners, for a robot facing north; turned for the others.
    let base = [(0.0, -r), (0.8 * r, 0.75 * r), (-0.8 * r, 0.75 * r)];
    let turn = |(dx, dy): (f64, f64)| match h {
        Heading::North => (dx, dy),
        Heading::East => (-dy, dx),
        Heading::South => (-dx, -dy),
        Heading::West => (dy, -dx),
    };
    base.iter()
        .map(|&p| {
            let (dx, dy) = turn(p);
            ((cx + dx).round() as i32, (cy + dy).round() as i32)
        })
        .collect()
}

/// Whether a cell is drawn as obstacle: neither free nor a cue.
fn is_obstacle(t: &Testbed, x: usize, y: usize) -> bool {
    let cell = t.cell(t.index(x, y));
    !cell.is_free() && cell.as_cue().is_none()
}

/// Where the testbed's cells sit in the picture, in the backend's pixels.
#[derive(Clone, Copy, Debug)]
struct Grid {
    x0: i32,
    y0: i32,
    /// The side of a cell.
    c: i32,
    w: i32,
    h: i32,
}

impl Grid {
    /// The cells of `t` in a picture `width` pixels wide, every length times `s`.
    fn of(t: &Testbed, width: u32, s: u32) -> Grid {
        let c = (cell_side(t) * s) as i32;
        let (w, h) = (t.width() as i32 * c, t.height() as i32 * c);
        Grid {
            x0: (width as i32 - w) / 2,
            y0: ((TESTBED_MARGIN + TESTBED_TITLE) * s) as i32,
            c,
            w,
            h,
        }
    }

    /// The top left corner of cell (x, y).
    fn corner(&self, x: usize, y: usize) -> (i32, i32) {
        (self.x0 + x as i32 * self.c, self.y0 + y as i32 * self.c)
    }
}

/// Draws a testbed on any backend, every length times `s`: title, cells, legend.
fn draw_testbed<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &Testbed,
    s: u32,
) -> Result<(), String> {
    let (width, _) = root.dim_in_pixel();
    let g = Grid::of(t, width, s);
    let (c, w, h) = (g.c, g.w, g.h);
    root.fill(&WHITE).map_err(err)?;
    draw_title(root, t, s)?;
    draw_floor(root, t, g)?;
    draw_obstacles(root, t, g, s)?;
    let letter_font = font((c as f64 * 0.82).max(1.0), true);
    for y in 0..t.height() {
        for x in 0..t.width() {
            if let Some(id) = t.cell(t.index(x, y)).as_cue() {
                let cue = t.cue(id);
                draw_cue(
                    root,
                    cue.letter,
                    cue.colour,
                    g.corner(x, y),
                    c,
                    &letter_font,
                )?;
            }
        }
    }
    for st in t.starts() {
        let (ax, ay) = g.corner(st.x, st.y);
        root.draw(&Polygon::new(
            heading_arrow(st.heading, ax, ay, c),
            START.filled(),
        ))
        .map_err(err)?;
    }
    root.draw(&Rectangle::new(
        [(g.x0, g.y0), (g.x0 + w, g.y0 + h)],
        OBSTACLE.stroke_width(s),
    ))
    .map_err(err)?;
    draw_legend(root, g.y0 + h + 14 * s as i32, s)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The title across the top: the testbed's name, size, cues and start cells.
fn draw_title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &Testbed,
    s: u32,
) -> Result<(), String> {
    let title = format!(
        "Testbed {}: {} \u{d7} {} cells, {} cues, {} start cells",
        t.name(),
        t.width(),
        t.height(),
        t.cues().len(),
        t.starts().len()
    );
    let title_font = font(20.0 * s as f64, true);
    root.draw_text(
        &title,
        &title_font
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top)),
        (
            root.dim_in_pixel().0 as i32 / 2,
            (TESTBED_MARGIN * s) as i32,
        ),
    )
    .map_err(err)
}

/// The free floor under everything, with a faint grid so cells can be counted.
fn draw_floor<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &Testbed,
    g: Grid,
) -> Result<(), String> {
    let Grid { x0, y0, c, w, h } = g;
    root.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], FREE.filled()))
        .map_err(err)?;
    if c >= 6 {
        let line = GRID.stroke_width(1);
        for gx in 1..t.width() as i32 {
            root.draw(&PathElement::new(
                vec![(x0 + gx * c, y0), (x0 + gx * c, y0 + h)],
                line,
            ))
            .map_err(err)?;
        }
        for gy in 1..t.height() as i32 {
            root.draw(&PathElement::new(
                vec![(x0, y0 + gy * c), (x0 + w, y0 + gy * c)],
                line,
            ))
            .map_err(err)?;
        }
    }
    Ok(())
}

/// Obstacles as one rectangle per horizontal run, which keeps the SVG small, then the
/// seams between runs covered.
fn draw_obstacles<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &Testbed,
    g: Grid,
    s: u32,
) -> Result<(), String> {
    for y in 0..t.height() {
        let mut x = 0;
        while x < t.width() {
            if !is_obstacle(t, x, y) {
                x += 1;
                continue;
            }
            let start = x;
            while x < t.width() && is_obstacle(t, x, y) {
                x += 1;
            }
            let (ax, ay) = g.corner(start, y);
            root.draw(&Rectangle::new(
                [(ax, ay), (g.corner(x, y).0, ay + g.c)],
                OBSTACLE.filled(),
            ))
            .map_err(err)?;
        }
    }
    // Anti-aliasing viewers leave a hairline between two abutting rectangles; cover the
    // edge between vertically adjacent obstacle cells so a block reads as one block.
    let joined = |x: usize, y: usize| is_obstacle(t, x, y - 1) && is_obstacle(t, x, y);
    for y in 1..t.height() {
        let mut x = 0;
        while x < t.width() {
            if !joined(x, y) {
                x += 1;
                continue;
            }
            let start = x;
            while x < t.width() && joined(x, y) {
                x += 1;
            }
            root.draw(&PathElement::new(
                vec![g.corner(start, y), g.corner(x, y)],
                OBSTACLE.stroke_width(s),
            ))
            .map_err(err)?;
        }
    }
    Ok(())
}

/// A kind of cell as the legend shows it.
#[derive(Clone, Copy, Debug)]
enum Swatch {
    Obstacle,
    Free,
    Cues,
    Start,
}

const LEGEND: [(Swatch, &str); 4] = [
    (Swatch::Obstacle, "obstacle"),
    (Swatch::Free, "free cell"),
    (
        Swatch::Cues,
        "cue: letter on its colour (red, green, yellow, blue)",
    ),
    (Swatch::Start, "start cell and heading"),
];

/// The legend under the grid: what each kind of cell looks like, at the legend's own
/// cell size, centred in a row from `ly` down.
fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    ly: i32,
    s: u32,
) -> Result<(), String> {
    let si = s as i32;
    let lc = 16 * si;
    let legend_font = font(15.0 * s as f64, false);
    let text_style = legend_font
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let swatch_w = |swatch: Swatch| match swatch {
        Swatch::Cues => 4 * lc + 3 * 3 * si,
        _ => lc,
    };
    let gap = 24 * si;
    let total: i32 = LEGEND
        .iter()
        .map(|&(sw, label)| swatch_w(sw) + 6 * si + text_width(&legend_font, label) as i32)
        .sum::<i32>()
        + (LEGEND.len() as i32 - 1) * gap;
    let mut lx = (root.dim_in_pixel().0 as i32 - total) / 2;
    for (swatch, label) in LEGEND {
        draw_swatch(root, swatch, (lx, ly), lc, s)?;
        lx += swatch_w(swatch) + 6 * si;
        root.draw_text(label, &text_style, (lx, ly + lc / 2))
            .map_err(err)?;
        lx += text_width(&legend_font, label) as i32 + gap;
    }
    Ok(())
}

/// One legend swatch of side `lc` with its top left corner at `(lx, ly)`.
fn draw_swatch<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    swatch: Swatch,
    (lx, ly): (i32, i32),
    lc: i32,
    s: u32,
) -> Result<(), String> {
    let cell = [(lx, ly), (lx + lc, ly + lc)];
    match swatch {
        Swatch::Obstacle => root
            .draw(&Rectangle::new(cell, OBSTACLE.filled()))
            .map_err(err)?,
        Swatch::Free | Swatch::Start => {
            root.draw(&Rectangle::new(cell, FREE.filled()))
                .map_err(err)?;
            root.draw(&Rectangle::new(cell, GRID.stroke_width(s)))
                .map_err(err)?;
            if let Swatch::Start = swatch {
                root.draw(&Polygon::new(
                    heading_arrow(Heading::East, lx, ly, lc),
                    START.filled(),
                ))
                .map_err(err)?;
            }
        }
        Swatch::Cues => {
            let small_letter = font(lc as f64 * 0.82, true);
            let cues = [
                ('A', Colour::Red),
                ('B', Colour::Green),
                ('C', Colour::Yellow),
                ('D', Colour::Blue),
            ];
            for (j, (letter, colour)) in cues.into_iter().enumerate() {
                let ax = lx + j as i32 * (lc + 3 * s as i32);
                draw_cue(root, letter, colour, (ax, ly), lc, &small_letter)?;
            }
        }
    }
    Ok(())
}

fn draw_cue<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    letter: char,
    colour: Colour,
    (ax, ay): (i32, i32),
    c: i32,
    letter_font: &FontDesc<'static>,
) -> Result<(), String> {
    root.draw(&Rectangle::new(
        [(ax, ay), (ax + c, ay + c)],
        cue_colour(colour).filled(),
    ))
    .map_err(err)?;
    if c >= 8 {
        let text = letter.to_string();
        let style = letter_font
            .color(&letter_colour(colour))
            .pos(Pos::new(HPos::Center, VPos::Center));
        root.draw_text(&text, &style, (ax + c / 2, ay + c / 2))
            .map_err(err)?;
    }
    Ok(())
}

/// A testbed as SVG text.
pub fn testbed_svg(t: &Testbed) -> Result<String, String> {
    check_drawable(t)?;
    let svg = draw_svg(testbed_size(t), |root| draw_testbed(root, t, 1))?;
    let title = format!("Testbed {}", t.name());
    Ok(annotate_svg(&svg, &title, &t.render(false)))
}

/// A testbed as PNG bytes, [`PNG_SCALE`] times [`testbed_size`].
pub fn testbed_png(t: &Testbed) -> Result<Vec<u8>, String> {
    check_drawable(t)?;
    let (w, h) = testbed_size(t);
    draw_png((w * PNG_SCALE, h * PNG_SCALE), |root| {
        draw_testbed(root, t, PNG_SCALE)
    })
}

/// Draws a testbed into the files asked for (either, both), all or none.
pub fn write_testbed(t: &Testbed, svg: Option<&Path>, png: Option<&Path>) -> Result<(), PlotError> {
    let mut files = Vec::new();
    let name = Path::new(t.name());
    if let Some(p) = svg {
        let text = testbed_svg(t).map_err(|m| PlotError::draw(name, m))?;
        files.push((p.to_path_buf(), text.into_bytes()));
    }
    if let Some(p) = png {
        let bytes = testbed_png(t).map_err(|m| PlotError::draw(name, m))?;
        files.push((p.to_path_buf(), bytes));
    }
    write_pictures(&files)
}
