//! How a figure tells its series apart: a colour and a marker shape each.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::err;

/// Colour-blind-safe (Okabe and Ito), and distinct in greyscale print through the markers.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Marker {
    Circle,
    Square,
    TriangleUp,
    Diamond,
    TriangleDown,
    Pentagon,
}

const MARKERS: [Marker; 6] = [
    Marker::Circle,
    Marker::Square,
    Marker::TriangleUp,
    Marker::Diamond,
    Marker::TriangleDown,
    Marker::Pentagon,
];

/// The colour and marker of the `i`-th series, repeating when there are more series.
pub(super) fn series_style(i: usize) -> (RGBColor, Marker) {
    (PALETTE[i % PALETTE.len()], MARKERS[i % MARKERS.len()])
}

fn polygon(centre: (i32, i32), r: f64, corners: &[(f64, f64)]) -> Vec<(i32, i32)> {
    corners
        .iter()
        .map(|(dx, dy)| {
            (
                centre.0 + (dx * r).round() as i32,
                centre.1 + (dy * r).round() as i32,
            )
        })
        .collect()
}

/// Draws a marker at a pixel position: filled in the series colour with a white rim,
/// so it stays visible where bars and lines cross it.
pub(super) fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    marker: Marker,
    centre: (i32, i32),
    r: f64,
    colour: RGBColor,
    s: f64,
) -> Result<(), String> {
    let rim = ShapeStyle {
        color: WHITE.to_rgba(),
        filled: false,
        stroke_width: s.round().max(1.0) as u32,
    };
    let fill = colour.filled();
    let shape = |rr: f64| -> Vec<(i32, i32)> {
        let h = 0.866;
        match marker {
            Marker::Circle => Vec::new(),
            Marker::Square => polygon(
                centre,
                rr * 0.85,
                &[(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)],
            ),
            Marker::TriangleUp => polygon(centre, rr * 1.4, &[(0.0, -1.0), (h, 0.5), (-h, 0.5)]),
            Marker::TriangleDown => polygon(centre, rr * 1.4, &[(0.0, 1.0), (h, -0.5), (-h, -0.5)]),
            Marker::Diamond => polygon(
                centre,
                rr * 1.2,
                &[(0.0, -1.0), (0.8, 0.0), (0.0, 1.0), (-0.8, 0.0)],
            ),
            Marker::Pentagon => {
                let corners: Vec<(f64, f64)> = (0..5)
                    .map(|i| {
                        let a = -std::f64::consts::FRAC_PI_2
                            + i as f64 * 2.0 * std::f64::consts::PI / 5.0;
                        (a.cos(), a.sin())
                    })
                    .collect();
                polygon(centre, rr * 1.1, &corners)
            }
        }
    };
    if marker == Marker::Circle {
        area.draw(&Circle::new(centre, r.round() as i32, fill))
            .map_err(err)?;
        area.draw(&Circle::new(centre, r.round() as i32, rim))
            .map_err(err)?;
    } else {
        let pts = shape(r);
        area.draw(&Polygon::new(pts.clone(), fill)).map_err(err)?;
        let mut closed = pts;
        if let Some(&first) = closed.first() {
            closed.push(first);
        }
        area.draw(&PathElement::new(closed, rim)).map_err(err)?;
    }
    Ok(())
}
