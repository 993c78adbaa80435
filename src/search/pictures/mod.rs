//! The readings search drawn: its verdicts as a heat map, its main effects as a grid of intervals.

use std::path::{Path, PathBuf};

use crate::pictures::{write_pictures, PlotError};

mod common;
mod effects;
mod heat_map;

pub use common::{MainEffect, VerdictCell};
pub use effects::{effects_png, effects_svg};
pub use heat_map::{heat_map_png, heat_map_svg};

/// Draws both figures of the readings search into `dir` as `readings.svg`,
/// `readings.png`, `effects.svg` and `effects.png`, all or none; either input empty is
/// an error, naming the file it would have drawn.
pub fn write_readings_pictures(
    dir: &Path,
    cells: &[VerdictCell],
    effects: &[MainEffect],
) -> Result<Vec<PathBuf>, PlotError> {
    const HEAT_TITLE: &str = "Readings: each reading's verdict on every claim";
    const EFFECTS_TITLE: &str = "Readings: each option's main effect on every claim";
    let drawn = |name: &str, bytes: Result<Vec<u8>, String>| {
        let path = dir.join(name);
        bytes
            .map(|b| (path.clone(), b))
            .map_err(|m| PlotError::draw(&path, m))
    };
    let files = vec![
        drawn(
            "readings.svg",
            heat_map_svg(HEAT_TITLE, cells).map(String::into_bytes),
        )?,
        drawn("readings.png", heat_map_png(HEAT_TITLE, cells))?,
        drawn(
            "effects.svg",
            effects_svg(EFFECTS_TITLE, effects).map(String::into_bytes),
        )?,
        drawn("effects.png", effects_png(EFFECTS_TITLE, effects))?,
    ];
    write_pictures(&files)?;
    Ok(files.into_iter().map(|(p, _)| p).collect())
}

#[cfg(test)]
mod tests {
    use super::common::*;
    use super::effects::*;
    use super::heat_map::*;
    use super::*;
    use crate::analysis::claims::Verdict;
    use crate::pictures::png::PNG_SCALE;
    use crate::search::scoring::Held;
    use plotters::prelude::*;

    fn cell(reading: &str, claim: &str, held: Held, verdict: Verdict) -> VerdictCell {
        VerdictCell {
            reading: reading.to_string(),
            claim: claim.to_string(),
            held,
            verdict,
        }
    }

    /// Three readings by four claims, given with the held-out claims first and
    /// interleaved, so a drawing that kept the given order would put them first.
    fn cells() -> Vec<VerdictCell> {
        use Held::{Calibration as C, Validation as V};
        use Verdict::{Inconclusive as I, NoData as D, NotReproduced as N, Reproduced as R};
        let verdicts = [[R, N, I, D], [N, N, R, R], [D, I, N, R]];
        let claims = [("v1", V), ("c1", C), ("v2", V), ("c2", C)];
        let mut out = Vec::new();
        for (r, row) in verdicts.iter().enumerate() {
            for ((claim, held), v) in claims.iter().zip(row) {
                out.push(cell(&format!("reading {r}"), claim, *held, *v));
            }
        }
        out
    }

    fn hex(c: RGBColor) -> String {
        format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
    }

    fn number(n: roxmltree::Node<'_, '_>, name: &str) -> f64 {
        n.attribute(name).unwrap().parse().unwrap()
    }

    /// The filled squares of a heat map's grid as (x, y, fill): every rect of a
    /// cell's size (the legend's swatches are smaller).
    fn squares(svg: &str) -> Vec<(f64, f64, String)> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("rect"))
            .filter(|n| n.attribute("fill") != Some("none"))
            .filter(|n| number(*n, "width") == SQUARE as f64)
            .map(|n| {
                let fill = n.attribute("fill").unwrap().to_uppercase();
                (number(n, "x"), number(n, "y"), fill)
            })
            .collect()
    }

    /// The x of each text element with the given content.
    fn text_x(svg: &str, text: &str) -> Vec<f64> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some(text))
            .map(|n| number(n, "x"))
            .collect()
    }

    fn desc(svg: &str) -> String {
        let doc = roxmltree::Document::parse(svg).unwrap();
        let d = doc
            .descendants()
            .find(|n| n.has_tag_name("desc") && n.attribute("id") == Some(crate::pictures::DATA_ID))
            .unwrap();
        d.text().unwrap().to_string()
    }

    /// One square per cell, in the verdict's colour, readings down in their order and
    /// the calibration claims (c1, c2) left of the held-out ones (v1, v2).
    #[test]
    fn heat_map_draws_a_square_per_cell_calibration_first() {
        let svg = heat_map_svg("T", &cells()).unwrap();
        let mut sq = squares(&svg);
        assert_eq!(sq.len(), 12, "{sq:?}");
        sq.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.total_cmp(&b.0)));
        let drawn: Vec<Vec<String>> = sq
            .chunks(4)
            .map(|r| r.iter().map(|s| s.2.clone()).collect())
            .collect();
        // Columns c1, c2, v1, v2, from the given [v1, c1, v2, c2].
        let (r, n, i, d) = (
            hex(REPRODUCED),
            hex(NOT_REPRODUCED),
            hex(INCONCLUSIVE),
            hex(WHITE),
        );
        let want = vec![
            vec![n.clone(), d.clone(), r.clone(), i.clone()],
            vec![n.clone(), r.clone(), n.clone(), r.clone()],
            vec![i.clone(), r.clone(), d.clone(), n.clone()],
        ];
        assert_eq!(drawn, want);
        // Each row's squares share a y, rows going down.
        for row in sq.chunks(4) {
            assert!(row.iter().all(|s| s.1 == row[0].1));
        }
        assert!(sq[0].1 < sq[4].1 && sq[4].1 < sq[8].1);
        // The column labels say the same order, and the groups are named.
        let x = |t: &str| text_x(&svg, t)[0];
        assert!(x("c1") < x("c2") && x("c2") < x("v1") && x("v1") < x("v2"));
        assert!(x("calibration") < x("held out"));
        let y = |t: &str| {
            let doc = roxmltree::Document::parse(&svg).unwrap();
            let n = doc
                .descendants()
                .find(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some(t))
                .unwrap();
            number(n, "y")
        };
        assert!(y("reading 0") < y("reading 1") && y("reading 1") < y("reading 2"));
        // The separator runs between c2's column and v1's.
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let seps: Vec<f64> = doc
            .descendants()
            .filter(|n| {
                n.has_tag_name("polyline") && n.attribute("stroke") == Some(&*hex(SEPARATOR))
            })
            .map(|n| {
                let p = n.attribute("points").unwrap();
                p.split([',', ' ']).next().unwrap().parse().unwrap()
            })
            .collect();
        assert_eq!(seps.len(), 1, "{seps:?}");
        let (c2_right, v1_left) = (sq[1].0 + SQUARE as f64, sq[2].0);
        assert!(c2_right < seps[0] && seps[0] < v1_left, "{seps:?}");
        // The legend names every verdict.
        for v in VERDICTS {
            assert_eq!(text_x(&svg, &v.to_string()).len(), 1, "{v}");
        }
    }

    #[test]
    fn no_data_cells_are_outlined_and_missing_cells_left_blank() {
        let mut c = cells();
        c.remove(5); // reading 1 on c1
        let svg = heat_map_svg("T", &c).unwrap();
        assert_eq!(squares(&svg).len(), 11);
        assert!(svg.contains("blank: not judged"), "{svg}");
        let outlines = svg
            .split("<rect")
            .filter(|r| r.contains(&format!("stroke=\"{}\"", hex(NO_DATA_EDGE))))
            .count();
        // Two no-data cells and the legend's swatch.
        assert_eq!(outlines, 3);
    }

    #[test]
    fn the_desc_carries_the_cells_as_given() {
        let c = cells();
        let svg = heat_map_svg("Readings & <verdicts>", &c).unwrap();
        let back: Vec<VerdictCell> = serde_json::from_str(&desc(&svg)).unwrap();
        assert_eq!(back, c);
        assert!(desc(&svg).contains("\"verdict\":\"not_reproduced\""));
        assert!(desc(&svg).contains("\"held\":\"validation\""));
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let title = doc.descendants().find(|n| n.has_tag_name("title")).unwrap();
        assert_eq!(title.text(), Some("Readings & <verdicts>"));
    }

    /// A PNG of the same size as the SVG, scaled, with the verdicts' colours in it,
    /// and the same bytes every time.
    fn png_pixels(png: &[u8]) -> ((u32, u32), Vec<u8>) {
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let mut reader = png::Decoder::new(std::io::Cursor::new(png))
            .read_info()
            .unwrap();
        let size = (reader.info().width, reader.info().height);
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buf).unwrap();
        (size, buf)
    }

    fn has_colour(rgb: &[u8], c: RGBColor) -> bool {
        rgb.chunks(3).any(|p| p == [c.0, c.1, c.2])
    }

    fn svg_size(svg: &str) -> (u32, u32) {
        let doc = roxmltree::Document::parse(svg).unwrap();
        let root = doc.root_element();
        (number(root, "width") as u32, number(root, "height") as u32)
    }

    #[test]
    fn heat_map_png_decodes_and_both_are_the_same_each_time() {
        let c = cells();
        let png = heat_map_png("T", &c).unwrap();
        let ((w, h), rgb) = png_pixels(&png);
        let (sw, sh) = svg_size(&heat_map_svg("T", &c).unwrap());
        assert_eq!((w, h), (sw * PNG_SCALE, sh * PNG_SCALE));
        for colour in [REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE] {
            assert!(has_colour(&rgb, colour), "{colour:?}");
        }
        assert!(rgb.iter().any(|&b| b < 64), "text was drawn");
        assert_eq!(png, heat_map_png("T", &c).unwrap());
        assert_eq!(
            heat_map_svg("T", &c).unwrap(),
            heat_map_svg("T", &c).unwrap()
        );
    }

    #[test]
    fn the_picture_grows_with_the_readings_and_claims() {
        let mut many = Vec::new();
        for r in 0..40 {
            for k in 0..35 {
                let held = if k < 20 {
                    Held::Calibration
                } else {
                    Held::Validation
                };
                let reading = format!("rgc_goal=first credit_for=answers #{r}");
                many.push(cell(
                    &reading,
                    &format!("claim {k}"),
                    held,
                    VERDICTS[(r + k) % 4],
                ));
            }
        }
        let big = svg_size(&heat_map_svg("T", &many).unwrap());
        let small = svg_size(&heat_map_svg("T", &cells()).unwrap());
        assert!(
            big.0 >= 35 * PITCH as u32 && big.1 >= 40 * PITCH as u32,
            "{big:?}"
        );
        assert!(big.0 > small.0 && big.1 > small.1);
        assert_eq!(squares(&heat_map_svg("T", &many).unwrap()).len(), 40 * 35);
    }

    #[test]
    fn bad_heat_maps_are_errors_not_panics() {
        assert!(heat_map_svg("T", &[]).unwrap_err().contains("no verdicts"));
        assert!(heat_map_png("T", &[]).unwrap_err().contains("no verdicts"));
        let mut c = cells();
        c.push(cell("reading 0", "c1", Held::Validation, Verdict::NoData));
        assert_eq!(
            heat_map_svg("T", &c).unwrap_err(),
            "claim 'c1' is both a calibration and a held-out claim"
        );
        let mut c = cells();
        c.push(c[1].clone());
        assert_eq!(
            heat_map_svg("T", &c).unwrap_err(),
            "reading 'reading 0' has two verdicts on claim 'c1'"
        );
        // One group only, one cell, a name far too long: still drawn, no separator.
        let one = vec![cell(
            &"x".repeat(300),
            "c",
            Held::Validation,
            Verdict::Reproduced,
        )];
        let svg = heat_map_svg("T", &one).unwrap();
        assert!(!svg.contains(&hex(SEPARATOR)));
        assert_eq!(text_x(&svg, "held out").len(), 1);
        assert!(text_x(&svg, "calibration").is_empty());
    }

    fn effect(option: &str, claim: &str, effect: f64, low: f64, high: f64) -> MainEffect {
        MainEffect {
            option: option.to_string(),
            claim: claim.to_string(),
            effect,
            low,
            high,
        }
    }

    /// Claim A: one interval above zero, one across it; claim B: one below.
    fn effects() -> Vec<MainEffect> {
        vec![
            effect("rgc-goal", "A", 2.0, 1.0, 3.0),
            effect("credit-for", "A", 0.5, -1.0, 2.0),
            effect("rgc-goal", "B", -20.0, -30.0, -10.0),
        ]
    }

    /// The polylines of `colour` as (x0, y0, x1, y1).
    fn lines(svg: &str, colour: RGBColor) -> Vec<(f64, f64, f64, f64)> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(&*hex(colour)))
            .map(|n| {
                let v: Vec<f64> = n
                    .attribute("points")
                    .unwrap()
                    .split([',', ' '])
                    .filter(|s| !s.is_empty())
                    .map(|s| s.parse().unwrap())
                    .collect();
                (v[0], v[1], v[2], v[3])
            })
            .collect()
    }

    #[test]
    fn effects_draw_one_interval_each_and_a_zero_line_per_claim() {
        let svg = effects_svg("E", &effects()).unwrap();
        // Each colour has one sample in the legend too, the last drawn.
        let bars = |c| {
            let mut l = lines(&svg, c);
            l.pop();
            l
        };
        let (above, across, below) = (bars(ABOVE), bars(ACROSS), bars(BELOW));
        assert_eq!((above.len(), across.len(), below.len()), (1, 1, 1));
        // Two rows: rgc-goal above credit-for.
        assert_eq!(above[0].1, below[0].1);
        assert!(above[0].1 < across[0].1);
        // The zero lines: upright, one per claim, in their column.
        let zero: Vec<_> = lines(&svg, RGBColor(70, 70, 70))
            .into_iter()
            .filter(|l| l.0 == l.2 && l.1 != l.3)
            .collect();
        let legend_zero = 1;
        assert_eq!(zero.len(), 2 + legend_zero, "{zero:?}");
        let (za, zb) = (zero[0].0, zero[1].0);
        assert!(za < above[0].0, "A's zero is left of an interval above it");
        assert!(
            across[0].0 < za && za < across[0].2,
            "and inside one across it"
        );
        assert!(zb > below[0].2, "B's zero is right of an interval below it");
        // A's bar is twice as long for the interval twice as wide.
        let len = |l: &(f64, f64, f64, f64)| l.2 - l.0;
        assert!((len(&across[0]) - 1.5 * len(&above[0])).abs() <= 1.0);
        // Each dot sits on its bar, at its effect.
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let dots: Vec<(f64, f64)> = doc
            .descendants()
            .filter(|n| n.has_tag_name("circle"))
            .map(|n| (number(n, "cx"), number(n, "cy")))
            .collect();
        assert_eq!(dots.len(), 3 + 3, "three effects and three legend samples");
        let mid = (above[0].0 + above[0].2) / 2.0;
        assert!(dots
            .iter()
            .any(|&(x, y)| (x - mid).abs() <= 1.0 && y == above[0].1));
        // Each heading names its column's scale.
        let text: String = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .filter_map(|n| n.text())
            .collect();
        assert!(text.contains("A  (\u{2212}1 to 3)"), "{text}");
        assert!(text.contains("B  (\u{2212}30 to 0)"), "{text}");
    }

    #[test]
    fn effects_carry_their_data_and_draw_the_same_each_time() {
        let e = effects();
        let svg = effects_svg("E", &e).unwrap();
        let back: Vec<MainEffect> = serde_json::from_str(&desc(&svg)).unwrap();
        assert_eq!(back, e);
        assert_eq!(svg, effects_svg("E", &e).unwrap());
        let png = effects_png("E", &e).unwrap();
        let ((w, h), rgb) = png_pixels(&png);
        let (sw, sh) = svg_size(&svg);
        assert_eq!((w, h), (sw * PNG_SCALE, sh * PNG_SCALE));
        for colour in [ABOVE, BELOW, ACROSS] {
            assert!(has_colour(&rgb, colour), "{colour:?}");
        }
        assert_eq!(png, effects_png("E", &e).unwrap());
    }

    #[test]
    fn bad_effects_are_errors_not_panics() {
        assert!(effects_svg("E", &[])
            .unwrap_err()
            .contains("no main effects"));
        assert!(effects_png("E", &[])
            .unwrap_err()
            .contains("no main effects"));
        let e = [effect("o", "c", f64::NAN, 0.0, 1.0)];
        assert_eq!(
            effects_svg("E", &e).unwrap_err(),
            "the effect of 'o' on claim 'c' is not a finite number"
        );
        let e = [effect("o", "c", 0.0, 1.0, -1.0)];
        assert!(effects_svg("E", &e).unwrap_err().contains("backwards"));
        let mut e = effects();
        e.push(e[0].clone());
        assert_eq!(
            effects_svg("E", &e).unwrap_err(),
            "option 'rgc-goal' has two effects on claim 'A'"
        );
        // All zero, or far apart in size: still drawn.
        assert!(effects_svg("E", &[effect("o", "c", 0.0, 0.0, 0.0)]).is_ok());
        let wide = [
            effect("o", "c", 1e300, -1e300, 1e301),
            effect("p", "c", 1e-300, 0.0, 1e-299),
        ];
        assert!(effects_png("E", &wide).is_ok());
    }

    #[test]
    fn the_four_pictures_are_written_together_or_not_at_all() {
        let dir = crate::files::scratch("readings-pictures");
        let written = write_readings_pictures(&dir, &cells(), &effects()).unwrap();
        let names: Vec<String> = written
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            ["readings.svg", "readings.png", "effects.svg", "effects.png"]
        );
        assert!(written.iter().all(|p| p.parent() == Some(&*dir)));
        assert_eq!(
            std::fs::read_to_string(&written[0]).unwrap(),
            heat_map_svg("Readings: each reading's verdict on every claim", &cells()).unwrap()
        );
        png_pixels(&std::fs::read(&written[3]).unwrap());
        // No effects: an error naming the picture, and nothing new written.
        let other = dir.join("again");
        std::fs::create_dir_all(&other).unwrap();
        let e = write_readings_pictures(&other, &cells(), &[]).unwrap_err();
        assert_eq!(e.path(), other.join("effects.svg"));
        assert_eq!(std::fs::read_dir(&other).unwrap().count(), 0);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
