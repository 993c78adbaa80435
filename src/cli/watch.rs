//! `cooplearn watch` and `run --trace` / `run --series`: one mission run with a recorder, and the page, events and time series written from what it recorded.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::experiments::run_error::RunError;
use crate::experiments::Point;
use crate::files;
use crate::model::mission::{Mission, MissionResult};
use crate::model::record::{trace_lines, Recording};
use crate::model::testbed::Testbed;
use crate::pictures::watch::{self, MapPicture, Watched};
use crate::pictures::{testbed_grid, testbed_size, testbed_svg};

use super::error::CliError;
use super::run_args::RunArgs;

/// The testbed as its picture draws it, for the page.
fn map_picture(testbed: &Testbed) -> Result<MapPicture, CliError> {
    let svg = testbed_svg(testbed).map_err(|message| CliError::Flag {
        flag: "testbed",
        message,
    })?;
    let (width, height) = testbed_size(testbed);
    let (x0, y0, cell) = testbed_grid(testbed);
    Ok(MapPicture {
        svg,
        width,
        height,
        x0,
        y0,
        cell,
    })
}

/// Runs the mission of `point`, recording it if anything asks for a record, and writes
/// the trace, the series and the page (to `page`) all or none.
pub fn run(
    testbed: &Testbed,
    point: &Point,
    args: &RunArgs,
    page: Option<&Path>,
) -> Result<(MissionResult, Vec<PathBuf>), CliError> {
    let rec = &args.record;
    let outputs = [
        ("trace", rec.trace.as_deref()),
        ("series", rec.series.as_deref()),
        ("out", page),
    ];
    check_distinct(&outputs)?;
    let config = point.config();
    let malfunction = point.malfunction();
    let world = point.world(testbed).map_err(|e| CliError::Flag {
        flag: "changes",
        message: e.to_string(),
    })?;
    if page.is_none() && rec.trace.is_none() && rec.series.is_none() {
        let mut mission = Mission::new(testbed, config, args.seed)?;
        mission.set_malfunction(malfunction)?;
        if let Some(w) = &world {
            mission.set_world(w);
        }
        return Ok((mission.run(), Vec::new()));
    }
    // The page's map is drawn before the mission runs, so a testbed too large to draw
    // is refused at once rather than after the whole mission.
    let picture = page.map(|_| map_picture(testbed)).transpose()?;
    let recorder = Recording::new(page.is_some());
    let mut mission = Mission::recorded(testbed, config, args.seed, recorder)?;
    mission.set_malfunction(malfunction)?;
    if let Some(w) = &world {
        mission.set_world(w);
    }
    let (result, recording) = mission.run_recorded();
    let mut out: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    if let Some(path) = &rec.trace {
        out.push((path.clone(), trace_lines(recording.events()).into_bytes()));
    }
    if let Some(path) = &rec.series {
        let mut w = csv::Writer::from_writer(Vec::new());
        for row in recording.series(result.steps_run, rec.every) {
            w.serialize(row).map_err(|e| CliError::Write(e.into()))?;
        }
        let bytes = w
            .into_inner()
            .map_err(|e| CliError::Write(e.into_error()))?;
        out.push((path.clone(), bytes));
    }
    if let (Some(path), Some(picture)) = (page, &picture) {
        let watched = Watched {
            testbed,
            config: point,
            seed: args.seed,
            result: &result,
            recording: &recording,
            world: world.as_ref(),
        };
        let html = watch::page(&watched, picture).map_err(|e| CliError::Flag {
            flag: "out",
            message: e.to_string(),
        })?;
        out.push((path.to_path_buf(), html.into_bytes()));
    }
    files::write_all_atomically(&out)
        .map_err(|(path, source)| CliError::Run(RunError::Io { path, source }))?;
    Ok((result, out.into_iter().map(|(p, _)| p).collect()))
}

/// Refuses two outputs on one path, which would keep only the last written: compared as
/// absolute paths, and as the files they name where they exist (a link, `./x`, `a/../x`).
/// A path that cannot be written (a folder, a link: see [`files::check_output`]) is
/// refused here too, before the mission runs rather than after.
fn check_distinct(outputs: &[(&'static str, Option<&Path>)]) -> Result<(), CliError> {
    let given: Vec<(&'static str, &Path)> = outputs
        .iter()
        .filter_map(|&(flag, p)| p.map(|p| (flag, p)))
        .collect();
    for (i, &(flag, path)) in given.iter().enumerate() {
        files::check_output(path).map_err(|e| CliError::Flag {
            flag,
            message: format!("{}: {e}", path.display()),
        })?;
        if let Some(&(earlier, _)) = given[..i].iter().find(|(_, q)| files::same_path(q, path)) {
            return Err(CliError::Flag {
                flag,
                message: format!(
                    "{} is also the --{earlier} output; give each output a path of its own",
                    path.display()
                ),
            });
        }
    }
    Ok(())
}

/// Says what was written: to `out` after a text summary, or to `err` beside JSON.
pub fn tell_written(paths: &[PathBuf], to: &mut dyn Write) -> std::io::Result<()> {
    for p in paths {
        // A device or FIFO written to has no size of its own to tell.
        match std::fs::metadata(p) {
            Ok(m) if m.is_file() => {
                writeln!(to, "wrote {} ({} kB)", p.display(), m.len().div_ceil(1000))?
            }
            _ => writeln!(to, "wrote {}", p.display())?,
        }
    }
    Ok(())
}
