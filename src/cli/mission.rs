//! `cooplearn run` and `watch`: one mission, its warnings, its printout and what it records.

use std::io::{self, Write};
use std::path::Path;

use super::error::CliError;
use super::options;
use super::print::{print_run, RunRecord};
use super::run_args::RunArgs;
use super::testbed::{cut_off_warning, load_testbed};
use super::watch;
use crate::model::policy::{check_tau, PolicyKind};

/// Runs one mission and prints it, writing the page to `page` and what `args` asks to
/// record.
pub(super) fn run_mission(
    args: &RunArgs,
    page: Option<&Path>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<(), CliError> {
    let testbed = load_testbed(args.testbed.as_deref())?;
    // The policy's own check (τ must be positive), which its flag parser cannot make;
    // made on the flags as given, before k = ∞ turns any policy into plain sharing.
    if !args.no_sharing && args.policy == PolicyKind::Probabilistic {
        check_tau(args.tau).map_err(|message| CliError::Flag {
            flag: "tau",
            message,
        })?;
    }
    let point = args.as_given(&testbed).normalised();
    for note in options::no_effect(args, &testbed)? {
        writeln!(err, "warning: {note}")?;
    }
    if let Ok(Some(world)) = point.world(&testbed) {
        for (i, place) in world.cut_off() {
            writeln!(
                err,
                "warning: --changes: {}",
                cut_off_warning(i, &world, place)
            )?;
        }
    }
    let (result, written) = watch::run(&testbed, &point, args, page)?;
    let record = RunRecord::new(&point, args.seed, &result);
    if args.json {
        serde_json::to_writer(&mut *out, &record).map_err(io::Error::from)?;
        writeln!(out)?;
        watch::tell_written(&written, err)?;
    } else {
        print_run(&record, out)?;
        watch::tell_written(&written, out)?;
    }
    Ok(())
}
