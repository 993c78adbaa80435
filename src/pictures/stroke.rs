//! Thick lines for the PNG backend, one width along the whole line.
//!
//! plotters 0.3.7 draws a path wider than a pixel as a polygon whose vertices are
//! offset from the line and then rounded, or truncated (`as i32`) where three points are
//! collinear, so the drawn width changes by a pixel or more from segment to segment
//! (fig1_4 between k 3.0 and 3.5), though the SVG draws one polyline. Here a place is
//! covered when it lies within half the width of the line, measured in floating point,
//! 4 × 4 places are tested in each pixel, and the pixel is inked by the share covered
//! (as an SVG viewer antialiases): every segment is then as wide as every other, at any
//! slope, where a line inked all or nothing is a pixel narrower at some slopes and
//! phases than at others. Joins are round (a place near a vertex is covered by either
//! segment), ends are butt as in the SVG, and each pixel is listed once, so a
//! translucent line is blended once, not darker where two segments overlap.

use plotters_backend::BackendCoord;

/// How many places along each side of a pixel are tested (so 16 in a pixel).
const SUB: usize = 4;

/// The pixels inside an image of `size` that a `width`-pixel line along `points`
/// covers, each once, row by row, with the share of it covered (0 to 1].
pub(crate) fn stroke_pixels(
    points: &[BackendCoord],
    width: u32,
    size: (u32, u32),
) -> Vec<(BackendCoord, f64)> {
    let mut pts: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for &(x, y) in points {
        let p = (f64::from(x), f64::from(y));
        if pts.last() != Some(&p) {
            pts.push(p);
        }
    }
    let half = f64::from(width) / 2.0;
    // A line of even width has its centre on a pixel boundary and one of odd width on a
    // pixel's centre, so a level line covers exactly `width` whole rows either way.
    let centre = if width.is_multiple_of(2) { 0.5 } else { 0.0 };
    let Some(bounds) = Bounds::of(&pts, half, size) else {
        return Vec::new();
    };
    // One bit for each place tested in a pixel, so overlapping segments count it once.
    let mut mask = vec![0u16; bounds.w * bounds.h];
    let last = pts.len().saturating_sub(2);
    for (i, seg) in pts.windows(2).enumerate() {
        let s = Segment::new(seg[0], seg[1], i == 0, i == last);
        let Some(b) = Bounds::of(seg, half, size) else {
            continue;
        };
        for y in b.y0..b.y1 {
            for x in b.x0..b.x1 {
                let corner = (x as f64 + centre - 0.5, y as f64 + centre - 0.5);
                mask[(y - bounds.y0) * bounds.w + (x - bounds.x0)] |= s.covered(corner, half);
            }
        }
    }
    let mut out = Vec::new();
    for (i, m) in mask.iter().enumerate().filter(|(_, &m)| m != 0) {
        let p = (
            (bounds.x0 + i % bounds.w) as i32,
            (bounds.y0 + i / bounds.w) as i32,
        );
        out.push((p, f64::from(m.count_ones()) / (SUB * SUB) as f64));
    }
    out
}

/// A straight piece of the line; a butt end does not reach past its end point.
struct Segment {
    a: (f64, f64),
    dir: (f64, f64),
    len: f64,
    butt_start: bool,
    butt_end: bool,
}

impl Segment {
    fn new(a: (f64, f64), b: (f64, f64), butt_start: bool, butt_end: bool) -> Self {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = dx.hypot(dy);
        let dir = if len > 0.0 {
            (dx / len, dy / len)
        } else {
            (0.0, 0.0)
        };
        Segment {
            a,
            dir,
            len,
            butt_start,
            butt_end,
        }
    }

    /// The places of the pixel whose top left corner is `corner` that lie within the
    /// line, one bit each.
    fn covered(&self, corner: (f64, f64), half: f64) -> u16 {
        let mut bits = 0u16;
        for j in 0..SUB {
            for i in 0..SUB {
                let p = (
                    corner.0 + (i as f64 + 0.5) / SUB as f64,
                    corner.1 + (j as f64 + 0.5) / SUB as f64,
                );
                if self.within(p, half) {
                    bits |= 1 << (j * SUB + i);
                }
            }
        }
        bits
    }

    /// Whether `p` lies closer than `half` to the segment (past a butt end: never).
    fn within(&self, p: (f64, f64), half: f64) -> bool {
        let (vx, vy) = (p.0 - self.a.0, p.1 - self.a.1);
        let t = vx * self.dir.0 + vy * self.dir.1;
        if (self.butt_start && t < 0.0) || (self.butt_end && t > self.len) {
            return false;
        }
        let t = t.clamp(0.0, self.len);
        let (qx, qy) = (vx - t * self.dir.0, vy - t * self.dir.1);
        qx.hypot(qy) < half
    }
}

/// A box of pixels, clipped to the image.
struct Bounds {
    x0: usize,
    y0: usize,
    x1: usize,
    y1: usize,
    w: usize,
    h: usize,
}

impl Bounds {
    fn of(pts: &[(f64, f64)], half: f64, (width, height): (u32, u32)) -> Option<Bounds> {
        let clip = |v: f64, max: u32| v.clamp(0.0, f64::from(max)) as usize;
        let (mut lo, mut hi) = ((f64::MAX, f64::MAX), (f64::MIN, f64::MIN));
        for &(x, y) in pts {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
        let (x0, x1) = (
            clip((lo.0 - half - 1.0).floor(), width),
            clip((hi.0 + half + 2.0).ceil(), width),
        );
        let (y0, y1) = (
            clip((lo.1 - half - 1.0).floor(), height),
            clip((hi.1 + half + 2.0).ceil(), height),
        );
        (x1 > x0 && y1 > y0).then(|| Bounds {
            x0,
            y0,
            x1,
            y1,
            w: x1 - x0,
            h: y1 - y0,
        })
    }
}

#[cfg(test)]
mod tests {
    use plotters::prelude::*;

    use super::super::png::draw_rgb;
    use super::*;

    const SIZE: (u32, u32) = (420, 420);

    /// A polyline of shallow, collinear, steep and falling segments, as a chart's are.
    const LINE: [BackendCoord; 7] = [
        (20, 300),
        (100, 300),
        (181, 259),
        (263, 218),
        (297, 97),
        (383, 88),
        (395, 380),
    ];

    /// The line drawn `width` pixels wide through the PNG backend, in black on white.
    fn drawn(width: u32) -> Vec<u8> {
        draw_rgb(SIZE, |root| {
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            let style = BLACK.stroke_width(width);
            root.draw(&PathElement::new(LINE.to_vec(), style))
                .map_err(|e| e.to_string())
        })
        .unwrap()
    }

    /// How much of the pixel at (x, y) is inked, 0 to 1.
    fn ink(rgb: &[u8], x: i64, y: i64) -> f64 {
        let w = i64::from(SIZE.0);
        1.0 - f64::from(rgb[((y * w + x) * 3) as usize]) / 255.0
    }

    /// Each segment's mean width across it: the ink of each column through the middle
    /// 60 % of the segment (each row, for a steep one), times the cosine (sine) of its
    /// slope, which turns a vertical (horizontal) thickness into a perpendicular one.
    fn widths(rgb: &[u8]) -> Vec<f64> {
        let mut out = Vec::new();
        for seg in LINE.windows(2) {
            let (a, b) = (seg[0], seg[1]);
            let (dx, dy) = (i64::from(b.0 - a.0), i64::from(b.1 - a.1));
            let len = (dx as f64).hypot(dy as f64);
            let steep = dy.abs() > dx.abs();
            let (along, across) = if steep { (dy, dx) } else { (dx, dy) };
            let (start, far) = if steep { (a.1, a.0) } else { (a.0, a.1) };
            let mut sum = 0.0;
            let n = along.abs();
            let picks: Vec<i64> = (0..n).filter(|i| i * 5 >= n && i * 5 < n * 4).collect();
            for &i in &picks {
                let u = i64::from(start) + i * along.signum();
                // The line's other coordinate there; a window of ±20 holds its width.
                let mid = i64::from(far) + i * across / along.abs();
                let thickness: f64 = (mid - 20..=mid + 20)
                    .map(|v| {
                        if steep {
                            ink(rgb, v, u)
                        } else {
                            ink(rgb, u, v)
                        }
                    })
                    .sum();
                sum += thickness;
            }
            out.push(sum / picks.len() as f64 * along.abs() as f64 / len);
        }
        out
    }

    #[test]
    fn a_thick_line_is_one_width_along_every_segment() {
        for width in [3, 4, 6] {
            let ws = widths(&drawn(width));
            for (i, w) in ws.iter().enumerate() {
                assert!(
                    (w - f64::from(width)).abs() < 0.15,
                    "width {width}: segment {i} is {w:.2} px wide ({ws:.2?})"
                );
            }
        }
    }

    #[test]
    fn a_translucent_line_is_blended_once_where_segments_meet() {
        let pixels = stroke_pixels(&LINE, 6, SIZE);
        let mut sorted: Vec<BackendCoord> = pixels.iter().map(|p| p.0).collect();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), pixels.len(), "a pixel is listed twice");
    }

    #[test]
    fn ends_are_butt_and_a_level_line_covers_its_width_in_rows() {
        for width in [2u32, 3, 4] {
            let pixels = stroke_pixels(&[(10, 20), (30, 20)], width, (50, 50));
            // No soft rows above or below: a level line is as crisp as plotters' own.
            let rows: std::collections::BTreeSet<i32> = pixels.iter().map(|p| p.0 .1).collect();
            let cols: std::collections::BTreeSet<i32> = pixels.iter().map(|p| p.0 .0).collect();
            let middle = pixels.iter().filter(|p| (12..28).contains(&p.0 .0));
            assert!(
                middle.clone().all(|p| p.1 == 1.0),
                "width {width}: a soft middle"
            );
            assert_eq!(rows.len(), width as usize, "width {width}: rows {rows:?}");
            assert!(
                cols.len() <= 21,
                "width {width}: the ends reach past the line: {cols:?}"
            );
        }
    }
}
