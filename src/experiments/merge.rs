//! Shards: a sweep's trials split across machines, and the shards' folders merged back into the result one run gives.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::experiments::folder::{self, Manifest, MANIFEST, TRIALS};
use crate::experiments::inputs;
use crate::experiments::lock::FolderLock;
use crate::experiments::outcome::Outcome;
use crate::experiments::run_error::RunError;
use crate::experiments::run_options::RunOptions;
use crate::experiments::trials;
use crate::experiments::units::{units, Order};
use crate::experiments::Experiment;
use crate::stats::TTest;

fn folder_error(path: &Path, message: String) -> RunError {
    RunError::Folder {
        path: path.to_path_buf(),
        message,
    }
}

/// Reads the manifest of every shard folder and checks they are all the shards of one
/// sweep, each once, each finished, from one build.
fn check_shards<'a>(
    dirs: &'a [PathBuf],
    out: &Path,
) -> Result<Vec<(&'a Path, Manifest)>, RunError> {
    let parts = read_manifests(dirs)?;
    let (first_dir, first) = parts
        .first()
        .ok_or_else(|| folder_error(out, "nothing to merge".to_string()))?;
    let count = first
        .shard
        .ok_or_else(|| {
            folder_error(
                first_dir,
                "is not a shard (run with --shard I/N)".to_string(),
            )
        })?
        .count;
    let mut seen = vec![None; count as usize];
    for (d, m) in &parts {
        check_shard(d, m, first_dir, first, &mut seen)?;
    }
    check_none_missing(&seen, first_dir)?;
    Ok(parts)
}

/// Each folder's manifest, refusing a folder that is not a result folder.
fn read_manifests(dirs: &[PathBuf]) -> Result<Vec<(&Path, Manifest)>, RunError> {
    let mut parts = Vec::new();
    for d in dirs {
        if !d.is_dir() {
            return Err(folder_error(d, "no such folder".to_string()));
        }
        let m = folder::read_manifest(&d.join(MANIFEST))?.ok_or_else(|| {
            folder_error(
                d,
                format!("has no {MANIFEST}: not a cooplearn result folder"),
            )
        })?;
        parts.push((d.as_path(), m));
    }
    Ok(parts)
}

/// Checks one shard against the first: same build, same sweep, same split, not seen
/// before, finished. `seen` holds, per shard index, the folder that gave it.
fn check_shard(
    d: &Path,
    m: &Manifest,
    first_dir: &Path,
    first: &Manifest,
    seen: &mut [Option<String>],
) -> Result<(), RunError> {
    if m.version != first.version || m.git_commit != first.git_commit {
        return Err(folder_error(
            d,
            format!(
                "was written by another build than {} (cooplearn {} {} against {} {})",
                first_dir.display(),
                m.version,
                m.git_commit.as_deref().unwrap_or("unknown commit"),
                first.version,
                first.git_commit.as_deref().unwrap_or("unknown commit")
            ),
        ));
    }
    if m.fingerprint != first.fingerprint || m.plan != first.plan {
        return Err(folder_error(
            d,
            format!("is from a different sweep than {}", first_dir.display()),
        ));
    }
    let s = m
        .shard
        .ok_or_else(|| folder_error(d, "is not a shard".to_string()))?;
    let count = seen.len();
    if s.count as usize != count {
        return Err(folder_error(
            d,
            format!("is shard {s} but {} is of {count}", first_dir.display()),
        ));
    }
    if let Some(other) = seen[(s.index - 1) as usize].replace(d.display().to_string()) {
        return Err(folder_error(d, format!("is shard {s}, as is {other}")));
    }
    if !m.complete {
        // The manifest counts the trials at its last write; a killed run logged more
        // since, and its trials.csv says how many.
        let logged = trials::read(&d.join(TRIALS))
            .map(|r| r.len())
            .unwrap_or(m.trials_done);
        return Err(folder_error(
            d,
            format!(
                "shard {s} is unfinished ({logged} of {} trials); resume it first",
                m.trials_planned
            ),
        ));
    }
    Ok(())
}

/// Refuses a merge that lacks some shard, naming every one missing.
fn check_none_missing(seen: &[Option<String>], first_dir: &Path) -> Result<(), RunError> {
    let count = seen.len();
    let missing: Vec<String> = (0..count)
        .filter(|&i| seen[i].is_none())
        .map(|i| format!("{}/{count}", i + 1))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    let (shards, are) = if missing.len() == 1 {
        ("shard", "is")
    } else {
        ("shards", "are")
    };
    Err(RunError::MissingShards(format!(
        "{shards} {} of the sweep in {} {are} missing: give every shard's folder",
        missing.join(", "),
        first_dir.display()
    )))
}

/// Combines the folders of every shard of one sweep into `out`: the same `trials.csv`
/// and tables a single run would have written, with `test` in place of the plan's
/// t-test if given (as `--pooled` gives it a sweep).
pub fn merge(
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
    include_censored: bool,
    test: Option<TTest>,
) -> Result<Outcome, RunError> {
    let started = Instant::now();
    let parts = check_shards(dirs, out)?;
    let first = &parts[0].1;
    let mut plan = first.plan.clone();
    if let Some(test) = test {
        plan.set_test(test);
    }
    let order = Order::of(&plan);
    let mut records = Vec::new();
    for (d, _) in &parts {
        records.extend(trials::read(&d.join(TRIALS))?);
    }
    let records = order.sorted(records);
    let planned = units(&plan, None).len();
    if records.len() != planned {
        return Err(folder_error(
            out,
            format!(
                "the shards hold {} of the sweep's {planned} trials",
                records.len()
            ),
        ));
    }
    let opts = RunOptions {
        out: out.to_path_buf(),
        force,
        include_censored,
        ..RunOptions::default()
    };
    let _lock = FolderLock::take(out)?;
    folder::prepare(&plan, &order, None, &opts, false)?;
    if force {
        folder::clear(out)?;
    }
    folder::write_trials(out, &records)?;
    let tables = folder::write_tables(&plan, &records, out, include_censored)?;
    // The merged folder keeps the inputs as a single run's does, from the first shard.
    let testbeds = inputs::read_testbeds(parts[0].0, &plan)?;
    inputs::write(
        out,
        &Experiment {
            plan: plan.clone(),
            testbeds,
        },
    )?;
    let threads = parts.iter().map(|(_, p)| p.threads).max().unwrap_or(0);
    let mut m = Manifest::new(
        &plan,
        first.testbeds.clone(),
        None,
        planned,
        include_censored,
        threads,
    );
    // The shards' own wall times add up to the work done; merging itself is quick.
    m.update(&records, parts.iter().map(|(_, p)| p.wall_seconds).sum());
    m.merged_from = parts.iter().map(|(d, _)| d.display().to_string()).collect();
    m.write(out)?;
    Ok(Outcome {
        manifest: m,
        records,
        tables,
        ran: 0,
        seconds_now: started.elapsed().as_secs_f64(),
        notes: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::runner::run;
    use crate::experiments::runner::tests::{options, scratch, small};
    use crate::experiments::shard::Shard;

    /// Runs shard `index` of `count` of the small sweep with base seed `seed` into `dir`.
    fn shard(seed: u64, index: u32, count: u32, dir: &Path) -> Outcome {
        let opts = RunOptions {
            shard: Some(Shard { index, count }),
            ..options(dir)
        };
        run(&small(seed), &opts).unwrap()
    }

    #[test]
    fn merged_shards_are_the_union_in_plan_order_and_equal_one_run() {
        let dir = scratch("merge");
        let (a, b) = (dir.join("a"), dir.join("b"));
        let one = shard(7, 1, 2, &a);
        let two = shard(7, 2, 2, &b);
        assert_eq!((one.records.len(), two.records.len()), (6, 6));
        assert!(
            one.tables.is_empty(),
            "a shard waits for merge for its tables"
        );
        assert!(one.records.iter().all(|r| !two.records.contains(r)));

        // Given in either order, the shards merge to the same trials.
        let merged = merge(&[b.clone(), a.clone()], &dir.join("m"), false, false, None).unwrap();
        let order = Order::of(&merged.manifest.plan);
        let mut union: Vec<_> = one.records.iter().chain(&two.records).cloned().collect();
        union.sort_by_key(|r| order.position(r));
        assert_eq!(merged.records, union);
        assert!(merged.manifest.complete && merged.manifest.shard.is_none());

        let single = run(&small(7), &options(&dir.join("single"))).unwrap();
        assert_eq!(merged.records, single.records);
        assert_eq!(merged.tables, single.tables);
        for name in [TRIALS, folder::POINTS] {
            assert_eq!(
                std::fs::read(dir.join("m").join(name)).unwrap(),
                std::fs::read(dir.join("single").join(name)).unwrap(),
                "{name}"
            );
        }
    }

    /// A shard killed part-way: its manifest was last written as it started (no trials
    /// done), and its trials.csv holds what it logged since.
    #[test]
    fn an_unfinished_shard_is_reported_with_the_trials_it_logged() {
        let dir = scratch("merge-unfinished");
        let (a, b) = (dir.join("a"), dir.join("b"));
        shard(7, 1, 2, &a);
        let two = shard(7, 2, 2, &b);
        let mut started = two.manifest.clone();
        started.update(&[], 0.0);
        started.write(&b).unwrap();
        trials::write_atomically(&b.join(TRIALS), &two.records[..4]).unwrap();
        let e = merge(&[a, b.clone()], &dir.join("m"), false, false, None)
            .err()
            .unwrap()
            .to_string();
        assert_eq!(
            e,
            format!(
                "{}: shard 2/2 is unfinished (4 of 6 trials); resume it first",
                b.display()
            )
        );
        assert!(!dir.join("m").exists(), "nothing written");
    }

    #[test]
    fn merge_refuses_shards_of_different_plans_and_missing_shards() {
        let dir = scratch("merge-refuse");
        let (a, b) = (dir.join("a"), dir.join("b"));
        shard(7, 1, 2, &a);
        shard(8, 2, 2, &b);
        let e = merge(&[a.clone(), b.clone()], &dir.join("m"), false, false, None)
            .err()
            .unwrap()
            .to_string();
        assert_eq!(
            e,
            format!(
                "{}: is from a different sweep than {}",
                b.display(),
                a.display()
            )
        );
        let nowhere = dir.join("no-such-shard");
        let e = merge(
            &[a.clone(), nowhere.clone()],
            &dir.join("m"),
            false,
            false,
            None,
        )
        .err()
        .unwrap()
        .to_string();
        assert_eq!(e, format!("{}: no such folder", nowhere.display()));
        let e = merge(std::slice::from_ref(&a), &dir.join("m"), false, false, None)
            .err()
            .unwrap()
            .to_string();
        assert_eq!(
            e,
            format!(
                "shard 2/2 of the sweep in {} is missing: give every shard's folder",
                a.display()
            )
        );
        assert!(!dir.join("m").exists(), "nothing written");
    }
}
