//! The figures and the testbed, drawn as SVG and PNG.
//!
//! Each figure table is drawn the way a paper shows it ([`figure`], on the [`axes`]
//! and series [`markers`] chosen here), and a testbed the way the thesis's Figure 1.0
//! showed it ([`testbed`]), and a recorded mission as a page that replays it on that
//! picture ([`watch`]). One drawing serves both formats: [`svg`] draws it as text
//! and annotates it with its numbers, [`png`] draws it as a bitmap [`PNG_SCALE`] times
//! larger. Text is laid out with the DejaVu Sans bytes of the `dejavu` crate ([`text`]),
//! so no system font is needed and a picture looks the same on every machine.
//!
//! Everything is drawn in memory first and written through `crate::files`, so a failed
//! run never leaves half a set of pictures behind ([`folder`] draws a result folder).

use std::fmt;
use std::path::PathBuf;

pub(crate) mod axes;
mod error;
mod figure;
mod folder;
pub(crate) mod heading;
mod legend;
mod markers;
pub(crate) mod png;
mod stroke;
pub(crate) mod style;
pub(crate) mod svg;
mod testbed;
pub(crate) mod text;
pub mod watch;

pub use error::PlotError;
pub use figure::{
    data_points, figure_png, figure_png_with, figure_svg, figure_svg_with, FigureInfo, Trials,
    FIGURE_SIZE,
};
pub use folder::{plot_dir, plot_dir_with_trials, read_rows};
pub use png::PNG_SCALE;
pub use style::DataPoint;
pub use svg::DATA_ID;
pub use testbed::{testbed_grid, testbed_png, testbed_size, testbed_svg, write_testbed};

/// A drawing backend's error, or any other fault while drawing, as its message.
pub(crate) fn err<E: fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Writes every picture or none, naming the file that could not be written.
pub(crate) fn write_pictures(files: &[(PathBuf, Vec<u8>)]) -> Result<(), PlotError> {
    crate::files::write_all_atomically(files)
        .map_err(|(path, source)| PlotError::Write { path, source })
}
