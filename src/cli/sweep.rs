//! The sweep commands: a built-in experiment, a spec file, a folder's sweep again, shards merged, a folder's report and pictures.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::error::CliError;
use super::sweep_args::SweepArgs;
use crate::analysis::claims::ClaimSet;
use crate::experiments::folder;
use crate::experiments::inputs;
use crate::experiments::merge;
use crate::experiments::run_error::RunError;
use crate::experiments::Experiment;
use crate::files;
use crate::pictures as plot;
use crate::reproduce::{self, Print};
use crate::stats::TTest;

/// Reads a spec file, with the command line's overrides.
pub fn read_spec(spec: &Path, args: &SweepArgs) -> Result<Experiment, CliError> {
    let max = files::MAX_SPEC_BYTES;
    let text = files::read_bounded(spec, max, max as usize, "spec file").map_err(|source| {
        CliError::Read {
            path: spec.to_path_buf(),
            source,
        }
    })?;
    let dir = spec.parent().unwrap_or(Path::new(""));
    Ok(Experiment::from_spec(
        &spec.display().to_string(),
        &text,
        dir,
        &args.overrides(),
    )?)
}

pub fn built_in_sweep(
    name: &str,
    args: &SweepArgs,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let exp = Experiment::built_in(name, &args.overrides())?;
    sweep(&exp, args, out, err)
}

fn sweep(
    exp: &Experiment,
    args: &SweepArgs,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let print = if args.quiet {
        Print::Quiet
    } else {
        Print::Full
    };
    let opts = args.options(&exp.plan.name)?;
    Ok(reproduce::sweep(exp, &opts, print, out, err)?)
}

/// `cooplearn sweep`: the sweep of a spec file, or the one a result folder ran, again.
pub fn spec_sweep(
    spec: Option<&Path>,
    rerun: Option<&Path>,
    args: &SweepArgs,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let exp = match (spec, rerun) {
        (_, Some(dir)) => rerun_of(dir)?,
        (Some(spec), None) => read_spec(spec, args)?,
        (None, None) => unreachable!("clap requires --spec or --rerun"),
    };
    sweep(&exp, args, out, err)
}

/// The experiment a folder ran, from its `spec.json`, refused if that is no longer the
/// plan its manifest records (an edited spec would rerun as if the folder had run it).
fn rerun_of(dir: &Path) -> Result<Experiment, CliError> {
    let exp = inputs::read(dir).map_err(RunError::from)?;
    if let Some(m) = folder::read_manifest(&dir.join(folder::MANIFEST))? {
        inputs::check_ran(dir, &exp, &m.plan).map_err(RunError::from)?;
    }
    Ok(exp)
}

/// `cooplearn report`: REPORT.md rewritten from a folder, scoring the thesis's claims or
/// those of a file, with a readings search's section if asked.
pub fn report(
    dir: &Path,
    claims: Option<&Path>,
    readings: Option<&Path>,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let claims = match claims {
        None => ClaimSet::thesis(),
        Some(path) => {
            let max = files::MAX_CLAIMS_BYTES;
            let text =
                files::read_bounded(path, max, max as usize, "claims file").map_err(|source| {
                    CliError::Read {
                        path: path.to_path_buf(),
                        source,
                    }
                })?;
            ClaimSet::parse(&path.display().to_string(), &text)?
        }
    };
    let path = reproduce::report(dir, &claims, readings)?;
    writeln!(out, "wrote {}", path.display())?;
    Ok(())
}

/// `cooplearn merge`: the shards' folders into the result one run gives; the shards
/// of `reproduce` stage by stage, ending with its report.
pub fn merge_shards(
    dirs: &[PathBuf],
    dir: &Path,
    merging: reproduce::Merging,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    if dirs.first().map(|d| reproduce::is_shard(d)).transpose()? == Some(true) {
        return Ok(reproduce::merge_shards(dirs, dir, merging, out, err)?);
    }
    let outcome = merge::merge(
        dirs,
        dir,
        merging.force,
        merging.include_censored,
        merging.test,
    )?;
    let print = if merging.quiet {
        Print::Quiet
    } else {
        Print::Full
    };
    Ok(reproduce::finish(&outcome, dir, print, out, err)?)
}

/// `cooplearn plot`: every figure table of a folder drawn, its tables first recomputed
/// with the pooled test if asked.
pub fn plot(dir: &Path, trials: bool, pooled: bool, out: &mut dyn Write) -> Result<(), CliError> {
    if pooled {
        folder::retest(dir, TTest::Pooled)?;
    }
    let n = if trials {
        plot::plot_dir_with_trials(dir)?
    } else {
        plot::plot_dir(dir)?
    };
    writeln!(out, "{}", reproduce::drew(n, dir))?;
    Ok(())
}
