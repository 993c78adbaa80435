//! The SVG output: a picture drawn as text, then titled and given its data in a `<desc>`.

use plotters::coord::Shift;
use plotters::prelude::*;

use serde::Serialize;

use super::err;
use super::text::register_fonts;

/// The `id` of the `<desc>` element that carries a figure's numbers as JSON.
pub const DATA_ID: &str = "cooplearn-data";

/// A picture `size` pixels large as SVG text, drawn by `draw`.
pub(crate) fn draw_svg(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<String, String> {
    register_fonts()?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(&root)?;
    }
    Ok(svg)
}

/// Escapes element text, of SVG and of HTML alike; quotes need no escape there, which
/// keeps the JSON readable.
pub(crate) fn escape_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            other => out.push(other),
        }
    }
    out
}

/// Puts a title and a `<desc>` right after the opening `<svg>` tag: the title names the
/// picture for screen readers and file browsers, the desc carries its numbers.
pub(crate) fn annotate_svg(svg: &str, title: &str, desc: &str) -> String {
    let insert = match svg
        .find("<svg")
        .and_then(|i| svg[i..].find('>').map(|j| i + j + 1))
    {
        Some(i) => i,
        None => return svg.to_string(),
    };
    format!(
        "{}\n<title>{}</title>\n<desc id=\"{DATA_ID}\">{}</desc>{}",
        &svg[..insert],
        escape_text(title),
        escape_text(desc),
        &svg[insert..]
    )
}
/// The `<desc>` payload: a JSON array with one item per line, easy to read and diff.
pub(crate) fn data_json<T: Serialize>(points: &[T]) -> Result<String, String> {
    let lines = points
        .iter()
        .map(serde_json::to_string)
        .collect::<Result<Vec<String>, _>>()
        .map_err(err)?;
    if lines.is_empty() {
        return Ok("[]".to_string());
    }
    Ok(format!("[\n{}\n]", lines.join(",\n")))
}
