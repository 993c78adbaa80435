//! `cooplearn testbed check` and `testbed show`, and the testbed a `--testbed` names.

use std::io::{self, IsTerminal, Write};
use std::path::Path;

use super::args::{ColourChoice, TestbedCommand};
use super::error::CliError;
use crate::model::testbed::{self, Changes, CuePlace, Testbed, World};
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
        TestbedCommand::Check {
            file,
            json,
            changes,
        } => check_testbed(&file, json, changes.as_ref(), out, err),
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
    changes: Option<&Changes>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let testbed = load_testbed(Some(file))?;
    let summary = testbed.summary();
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
    if let Some(changes) = changes {
        check_stages(&testbed, changes, json, out, err)?;
    }
    Ok(())
}

/// Checks every stage of the world `changes` make of `testbed` (with no step limit:
/// that is the mission's), warns of cues a stage cuts off, and, unless `json`, says
/// what each stage holds.
fn check_stages(
    testbed: &Testbed,
    changes: &Changes,
    json: bool,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let world = World::new(testbed, changes, u64::MAX).map_err(|e| CliError::Flag {
        flag: "changes",
        message: e.to_string(),
    })?;
    for (i, place) in world.cut_off() {
        let why = cut_off_warning(i, &world, place);
        writeln!(err, "warning: --changes: {why}")?;
    }
    if !json {
        for (i, stage) in world.stages().iter().enumerate() {
            let s = stage.testbed.summary();
            writeln!(
                out,
                "changes[{i}] at step {}: {} free cells, {} obstacle cells",
                stage.step, s.free_cells, s.obstacle_cells
            )?;
        }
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

/// The warning for a cue that change `i` of `world` cuts off ([`World::cut_off`]).
pub(super) fn cut_off_warning(i: usize, world: &World, place: CuePlace) -> String {
    format!(
        "changes[{i}] (step {}) leaves cue {place} with no free path from a start cell to a \
         cell beside it; a mission with it among its goals then cannot finish",
        world.stages()[i].step
    )
}
