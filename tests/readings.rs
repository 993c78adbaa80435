//! `cooplearn readings` end to end, on missions cut short so that it runs in seconds: every stage's folder and table, the number of readings tried, and resuming a finished search changes no byte.

mod common;

use std::fs;
use std::path::Path;

use common::{cooplearn, ok, scratch, stdout};

/// The search at 2 trials per point, missions cut at 20,000 steps (so nearly every trial
/// is censored and most claims have no data: this pins the pipeline, not the science).
fn search(dir: &Path, extra: &[&str]) -> std::process::Output {
    let d = dir.to_str().unwrap();
    let base = ["readings", "--out", d];
    cooplearn(&[&base[..], &common::SMALL_READINGS[..], extra].concat())
}

#[test]
fn a_search_writes_every_stage_and_resumes_to_the_same_bytes() {
    let dir = scratch("readings-search");
    ok(&search(&dir, &["--threads", "2"]));
    for stage in ["alone", "screening", "confirmation"] {
        assert!(dir.join(stage).join("manifest.json").is_file(), "{stage}");
    }
    let readings = fs::read_to_string(dir.join("readings.csv")).unwrap();
    let mut lines = readings.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("stage,reading,testbed,chunk_limit,mismatch,"),
        "{header}"
    );
    assert!(header.ends_with(
        ",claim,set,checks,statistic,ci_low,ci_high,verdict,family_verdict,thesis_verdict,\
         p_thesis,p_thesis_low,p_thesis_high,ceiling_at_thesis,ceiling_here"
    ));
    let likelihood = fs::read_to_string(dir.join("likelihood.csv")).unwrap();
    // One row per reading and set: 32 screened on calibration, 2 confirmed on both.
    assert_eq!(likelihood.lines().count(), 1 + 32 + 2 * 2, "{likelihood}");
    let rows: Vec<&str> = lines.collect();
    let screening = rows.iter().filter(|r| r.starts_with("screening,")).count();
    let confirmation = rows
        .iter()
        .filter(|r| r.starts_with("confirmation,"))
        .count();
    // 32 screened readings on the 13 calibration claims; 2 confirmed readings on all 35.
    assert_eq!(screening, 32 * 13);
    assert_eq!(confirmation, 2 * 35);
    assert!(rows
        .iter()
        .any(|r| r.starts_with("confirmation,literal,kirke1998,150,babble,")));
    assert!(!rows
        .iter()
        .any(|r| r.starts_with("screening,") && r.contains(",validation,")));
    let section = fs::read_to_string(dir.join("READINGS.md")).unwrap();
    assert!(
        section.starts_with("## Which reading reproduces the thesis?"),
        "{section}"
    );
    assert!(section.contains("**Readings tried: 32**"), "{section}");
    let alone = fs::read_to_string(dir.join("alone.csv")).unwrap();
    // The literal reading and 19 other values, each at k = 0.5, 2 and inf, two metrics.
    assert_eq!(alone.lines().count(), 1 + 20 * 3 * 2, "{alone}");

    let before = snapshot(&dir);
    let again = search(&dir, &["--threads", "1"]);
    ok(&again);
    assert_eq!(
        snapshot(&dir),
        before,
        "a second search over a finished one changed a table"
    );
    // Forced, every stage runs again, on one thread: the same bytes as on two.
    let modified = |d: &Path| {
        fs::metadata(d.join("alone/trials.csv"))
            .unwrap()
            .modified()
            .unwrap()
    };
    let first = modified(&dir);
    ok(&search(&dir, &["--threads", "1", "--force"]));
    assert_ne!(modified(&dir), first, "--force reran the stages");
    assert_eq!(
        snapshot(&dir),
        before,
        "one thread gave other bytes than two"
    );

    // Sharded: each shard runs its part of the first stage and stops; the stage's
    // shards merged are the unsharded stage, byte for byte.
    let sharded = scratch("readings-sharded");
    for shard in ["1/2", "2/2"] {
        let o = search(&sharded, &["--shard", shard]);
        ok(&o);
        assert!(stdout(&o).contains("of stage 'alone'"), "{}", stdout(&o));
    }
    assert!(
        !sharded.join("screening").exists(),
        "no shard goes past a stage unmerged"
    );
    let parts: Vec<String> = ["alone.shard-1-of-2", "alone.shard-2-of-2"]
        .iter()
        .map(|p| sharded.join(p).display().to_string())
        .collect();
    let merged = sharded.join("alone").display().to_string();
    ok(&cooplearn(&[
        "merge", &parts[0], &parts[1], "--out", &merged, "--quiet",
    ]));
    assert_eq!(
        fs::read(sharded.join("alone/trials.csv")).unwrap(),
        fs::read(dir.join("alone/trials.csv")).unwrap()
    );
}

#[test]
fn the_search_takes_no_flag_for_what_it_varies_itself() {
    let dir = scratch("readings-refused");
    for flag in ["--testbed", "--pooled", "--include-censored"] {
        let o = cooplearn(&["readings", flag, "--out", dir.to_str().unwrap()]);
        assert!(!o.status.success(), "{flag}");
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(
            err.contains(&format!("unexpected argument '{flag}'")),
            "{err}"
        );
    }
    assert!(
        fs::read_dir(&dir).unwrap().next().is_none(),
        "nothing written"
    );
    let help = stdout(&cooplearn(&["readings", "--help"]));
    for line in [
        "--confirm <N>",
        "[default: 30]",
        "[default: results/readings]",
        "[default: 1998]",
    ] {
        assert!(help.contains(line), "{line}: {help}");
    }
}

/// The tables a search writes, by name (manifests left out: they hold wall times).
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> =
        ["readings.csv", "effects.csv", "alone.csv", "READINGS.md"]
            .iter()
            .filter(|n| dir.join(n).exists())
            .map(|n| (n.to_string(), fs::read(dir.join(n)).unwrap()))
            .collect();
    for stage in ["alone", "screening", "confirmation"] {
        let f = dir.join(stage).join("trials.csv");
        files.push((format!("{stage}/trials.csv"), fs::read(f).unwrap()));
    }
    files
}

/// The race at a small budget, missions cut at 1,000 steps (every trial censored, so
/// every reading ties: this pins the pipeline, the seeds and the bytes; the racing
/// itself is unit-tested in `search::race`).
fn race(dir: &Path, extra: &[&str]) -> std::process::Output {
    let d = dir.to_str().unwrap();
    let base = [
        "race",
        "--budget",
        "30000",
        "--max-steps",
        "1000",
        "--quiet",
        "--out",
        d,
    ];
    cooplearn(&[&base[..], extra].concat())
}

#[test]
fn a_race_writes_race_csv_on_common_seeds_and_reruns_to_the_same_bytes() {
    let dir = scratch("race");
    ok(&race(&dir, &["--threads", "2"]));
    let table = fs::read_to_string(dir.join("race.csv")).unwrap();
    let mut lines = table.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("reading,iteration,parent,testbed,chunk_limit,mismatch,"),
        "{header}"
    );
    assert!(header.ends_with(
        ",blocks,trials_per_point,censored,mean_reproduced,log_likelihood,dropped_iteration,\
         dropped_after_block,elite"
    ));
    let rows: Vec<&str> = lines.collect();
    // 30,000 trials: 5,000 for the first iteration, 7 readings at 3 blocks of 230.
    assert!(rows.len() >= 7, "{table}");
    assert!(
        rows[0].starts_with("r000,1,,kirke1998,150,babble,retry,"),
        "the literal reading first: {}",
        rows[0]
    );
    // Common random numbers: in a block, trial t of a point has one seed under every
    // reading that ran it.
    let block = fs::read_to_string(dir.join("race/i1-b0/trials.csv")).unwrap();
    let mut head = block.lines();
    let cols: Vec<&str> = head.next().unwrap().split(',').collect();
    let col = |n: &str| cols.iter().position(|c| *c == n).unwrap();
    let (goals, k, sharing, trial, seed, testbed) = (
        col("goals"),
        col("k"),
        col("sharing"),
        col("trial"),
        col("seed"),
        col("testbed"),
    );
    let mut seeds = std::collections::HashMap::new();
    let mut readings_at = std::collections::HashMap::new();
    for row in head {
        let f: Vec<&str> = row.split(',').collect();
        let at = (f[goals], f[k], f[sharing], f[trial]);
        let s = seeds.entry(at).or_insert(f[seed]);
        assert_eq!(*s, f[seed], "{row}");
        readings_at
            .entry(at)
            .or_insert_with(Vec::new)
            .push(f[testbed]);
    }
    assert!(
        readings_at.values().any(|v| v.len() > 1),
        "some point ran under more than one reading"
    );
    // Again over the finished folder: every block is read back, nothing changes; on
    // one thread into a new folder: the same bytes.
    let before = fs::read(dir.join("race.csv")).unwrap();
    ok(&race(&dir, &[]));
    assert_eq!(fs::read(dir.join("race.csv")).unwrap(), before);
    let one = scratch("race-1");
    ok(&race(&one, &["--threads", "1"]));
    assert_eq!(fs::read(one.join("race.csv")).unwrap(), before);
    assert_eq!(
        fs::read(one.join("race/i1-b0/trials.csv")).unwrap(),
        block.into_bytes()
    );
}

/// `--interactions` runs a fourth stage of 64 readings and writes every main effect and
/// two-factor interaction of its seven options on each calibration claim with a
/// statistic, and READINGS.md's section on them; without the flag there is no such
/// stage (the test above).
#[test]
fn the_follow_up_runs_a_fourth_stage_of_sixty_four_readings() {
    let dir = scratch("readings-interactions");
    // Missions long enough to finish on the thesis's testbed, so that claims have
    // statistics (the dotted testbed's are censored, as in the search above).
    let d = dir.to_str().unwrap();
    ok(&cooplearn(&[
        "readings",
        "--out",
        d,
        "--trials",
        "2",
        "--max-steps",
        "250000",
        "--confirm",
        "1",
        "--quiet",
        "--threads",
        "2",
        "--interactions",
    ]));
    let m: serde_json::Value =
        serde_json::from_slice(&fs::read(dir.join("interactions/manifest.json")).unwrap()).unwrap();
    // 64 readings, each on Experiments 1 and 2.
    assert_eq!(m["plan"]["parts"].as_array().unwrap().len(), 128);
    let table = fs::read_to_string(dir.join("interactions.csv")).unwrap();
    let mut lines = table.lines();
    assert_eq!(
        lines.next().unwrap(),
        "option,low,high,claim,effect,ci_low,ci_high,runs"
    );
    let rows: Vec<&str> = lines.collect();
    // Each claim with a statistic has 7 main effects and 21 interactions, over the 64
    // runs unless a run has none.
    assert!(!rows.is_empty() && rows.len().is_multiple_of(28), "{table}");
    assert!(
        rows.iter()
            .any(|r| r.starts_with("credit×counter_prior,unlike,alike,") && r.ends_with(",64")),
        "{table}"
    );
    let section = fs::read_to_string(dir.join("READINGS.md")).unwrap();
    assert!(
        section.contains("## The follow-up: two-factor interactions"),
        "{section}"
    );
    assert!(section.contains("Drawn: `figI1`"), "{section}");
    assert!(dir.join("figI1.svg").is_file() && dir.join("figI1.csv").is_file());
}
