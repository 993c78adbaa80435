//! `cooplearn testbed check` and `testbed show`, and the testbed a `--testbed` names.

use std::io::{self, IsTerminal, Write};
use std::path::Path;

use super::args::{ColourChoice, TestbedCommand};
use super::error::CliError;
use crate::model::testbed::{self, Testbed};
use crate::pictures as plot;

/// The testbed a `--testbed` names, by the one lookup every command and spec uses (a
/// built-in name always means the built-in; anything else is a file), or the thesis's
/// when none is named.
pub fn load_testbed(path: Option<&Path>) -> Result<Testbed, CliError> {
    match path {
        None => Ok(Testbed::kirke1998()),
        Some(p) => Ok(testbed::lookup(p)?),
    }
}

/// `cooplearn testbed check` or `testbed show`.
pub fn testbed(
    command: TestbedCommand,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    match command {
        TestbedCommand::Check { file, json } => check_testbed(&file, json, out, err),
        TestbedCommand::Show {
            file,
            color,
            png,
            svg,
        } => show_testbed(file.as_deref(), color, png.as_deref(), svg.as_deref(), out),
    }
}

/// Validates a testbed, warns of cues no mission can use, and summarises it.
fn check_testbed(
    file: &Path,
    json: bool,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let summary = load_testbed(Some(file))?.summary();
    // §3.3.2: a goal is achieved by facing its cue, so a mission with such a
    // cue among its goals cannot finish (`run` and specs refuse one).
    for (places, why) in [
        (&summary.no_approach, "it has no free neighbour"),
        (
            &summary.unreachable,
            "no start cell has a free path to a cell beside it",
        ),
    ] {
        for p in places.iter() {
            writeln!(
                err,
                "warning: {}: cue {p} can never be faced: {why}; a mission with it \
                 among its goals cannot finish",
                file.display()
            )?;
        }
    }
    if json {
        serde_json::to_writer_pretty(&mut *out, &summary).map_err(io::Error::from)?;
        writeln!(out)?;
    } else {
        write!(out, "{summary}")?;
    }
    Ok(())
}

/// Draws a testbed as pictures, if asked for any, or as text.
fn show_testbed(
    file: Option<&Path>,
    color: ColourChoice,
    png: Option<&Path>,
    svg: Option<&Path>,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let testbed = load_testbed(file)?;
    if png.is_some() || svg.is_some() {
        plot::write_testbed(&testbed, svg, png)?;
        let names: Vec<String> = [svg, png]
            .into_iter()
            .flatten()
            .map(|p| p.display().to_string())
            .collect();
        writeln!(
            out,
            "drew testbed {} to {}",
            testbed.name(),
            names.join(" and ")
        )?;
        return Ok(());
    }
    let colour = match color {
        ColourChoice::Always => true,
        ColourChoice::Never => false,
        ColourChoice::Auto => io::stdout().is_terminal(),
    };
    write!(out, "{}", testbed.render(colour))?;
    Ok(())
}
