//! Sweeps as Slurm job arrays on a real one-node cluster that the test brings up
//! (tests/common/slurm.rs): built ignored, saying why, where Slurm or root is missing
//! (except under CI, where they run and fail).

use std::fs;
use std::process::Command;
use std::time::Duration;

mod common;
use common::slurm::{Cluster, PARTITION};
use common::{files, ok, run_small, same_files, scratch, small_spec, stdout};

/// The cluster itself: an array job and a job that waits on it both run to the end.
#[test]
#[cfg_attr(
    no_slurm,
    ignore = "needs a Slurm cluster: slurm-wlm, munge and root (tests/common/tools.rs)"
)]
fn a_private_cluster_runs_an_array_and_its_dependent_job() {
    let cluster = Cluster::start("a_private_cluster_runs_an_array_and_its_dependent_job");
    let out = cluster.dir.join("hello");
    let o = cluster.run(
        "sbatch",
        &[
            "--parsable",
            "--array=1-3",
            &format!("--output={}-%a.txt", out.display()),
            "--wrap",
            "echo task $SLURM_ARRAY_TASK_ID",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let array = String::from_utf8(o.stdout).unwrap().trim().to_string();
    let o = cluster.run(
        "sbatch",
        &[
            "--parsable",
            &format!("--dependency=afterok:{array}"),
            &format!("--output={}-after.txt", out.display()),
            "--wrap",
            "echo after",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let after = String::from_utf8(o.stdout).unwrap().trim().to_string();
    assert_eq!(
        cluster.wait_for(&after, Duration::from_secs(120)),
        "COMPLETED"
    );
    assert_eq!(
        cluster.job_states(&array),
        "COMPLETED\nCOMPLETED\nCOMPLETED"
    );
    for i in 1..=3 {
        let text = std::fs::read_to_string(format!("{}-{i}.txt", out.display())).unwrap();
        assert_eq!(text, format!("task {i}\n"));
    }
}

/// The job ids `cooplearn slurm --submit` printed.
fn job_ids(out: &str) -> (String, String) {
    let after = |word: &str| {
        out.split(word)
            .nth(1)
            .and_then(|s| s.split_whitespace().next())
            .unwrap_or_else(|| panic!("no '{word}' in {out}"))
            .to_string()
    };
    (after("array job "), after("merge job "))
}

/// A small sweep as a 4-task array on the real cluster, through `cooplearn slurm
/// --submit`: the merge job's folder is what one machine writes, and a resubmission
/// after a task was cut short resumes that shard instead of starting it over.
#[test]
#[cfg_attr(
    no_slurm,
    ignore = "needs a Slurm cluster: slurm-wlm, munge and root (tests/common/tools.rs)"
)]
fn a_sweep_as_a_slurm_array_merges_to_what_one_machine_writes() {
    let cluster = Cluster::start("a_sweep_as_a_slurm_array_merges_to_what_one_machine_writes");
    let dir = scratch("slurm-sweep");
    let whole = dir.join("whole");
    ok(&run_small(&whole, &[]));
    let out = dir.join("array");
    let spec = small_spec();
    let submit = || {
        let o = Command::new(env!("CARGO_BIN_EXE_cooplearn"))
            .args(["slurm", "sweep", "--spec", spec.as_str()])
            .args(["--tasks", "4", "--partition", PARTITION, "--time", "10"])
            .arg("--out")
            .arg(&out)
            .arg("--submit")
            .env("SLURM_CONF", cluster.conf())
            .output()
            .unwrap();
        ok(&o);
        job_ids(&stdout(&o))
    };
    let (array, merge) = submit();
    let limit = Duration::from_secs(300);
    assert_eq!(cluster.wait_for(&merge, limit), "COMPLETED");
    assert_eq!(cluster.job_states(&array), ["COMPLETED"; 4].join("\n"));
    same_files(&files(&out, &["slurm"]), &files(&whole, &[]));
    let m: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["complete"], true);
    assert_eq!(m["merged_from"].as_array().unwrap().len(), 4);
    let log = |i: u32| fs::read_to_string(out.join(format!("slurm/logs/shard-{i}.log"))).unwrap();
    assert!(log(3).contains("3 trials (3 run now)"), "{}", log(3));

    // Task 3 cut short after one trial, so the merge never ran: resubmitting runs only
    // the rest of shard 3, and merges to the same bytes.
    fs::remove_file(out.join("manifest.json")).unwrap();
    let trials = out.join("slurm/shard-3-of-4/trials.csv");
    let text = fs::read_to_string(&trials).unwrap();
    let kept: Vec<&str> = text.lines().take(2).collect();
    fs::write(&trials, kept.join("\n") + "\n").unwrap();
    let (array, merge) = submit();
    assert_eq!(cluster.wait_for(&merge, limit), "COMPLETED");
    assert_eq!(cluster.job_states(&array), ["COMPLETED"; 4].join("\n"));
    assert!(log(3).contains("3 trials (2 run now)"), "{}", log(3));
    assert!(log(1).contains("(0 run now)"), "{}", log(1));
    same_files(&files(&out, &["slurm"]), &files(&whole, &[]));
}

/// Without --submit (and without Slurm), `cooplearn slurm` writes the job for every
/// command it offers, naming this binary and absolute paths; what Slurm would decide
/// itself, and bad input, are refused before anything is written.
#[test]
fn the_job_is_written_with_absolute_paths_and_bad_input_is_refused() {
    let dir = scratch("slurm-write");
    let help = common::stdout(&common::cooplearn(&["slurm", "--help"]));
    for c in [
        "sweep",
        "reproduce",
        "dilemma",
        "sweep-k",
        "sweep-goals",
        "sweep-population",
    ] {
        assert!(help.contains(&format!("\n  {c} ")), "{c} in {help}");
    }
    let out = dir.join("k");
    let o = common::cooplearn(&[
        "slurm",
        "sweep",
        "--spec",
        "tests/fixtures/specs/small.json",
        "--trials",
        "3",
        "--tasks",
        "3",
        "--cpus-per-task",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    assert!(
        stdout(&o).contains("submit both with: bash"),
        "{}",
        stdout(&o)
    );
    let array = fs::read_to_string(out.join("slurm/array.sbatch")).unwrap();
    let spec = common::manifest_dir().join("tests/fixtures/specs/small.json");
    for want in [
        format!("'{}'", env!("CARGO_BIN_EXE_cooplearn")),
        format!("'{}'", spec.display()),
        "#SBATCH --array=1-3".to_string(),
        "#SBATCH --cpus-per-task=2".to_string(),
        "'--trials' \\\n    '3'".to_string(),
    ] {
        assert!(array.contains(&want), "{want} in\n{array}");
    }
    assert!(!out.join("manifest.json").exists(), "nothing run yet");
    let refused: [(&[&str], &str); 6] = [
        (
            &["sweep-k", "--series-every", "100"],
            "--series-every: a series is not sharded",
        ),
        (
            &["reproduce", "--readings", "results/readings"],
            "--readings: the merge job writes the report without it",
        ),
        (
            &["sweep-k", "--shard", "1/2"],
            "--shard: cooplearn slurm sets it",
        ),
        (
            &["sweep-k", "--threads", "2"],
            "--threads: cooplearn slurm sets it",
        ),
        (&["sweep-k", "--trials", "0"], "--trials"),
        (
            &["sweep", "--spec", "tests/fixtures/bad-specs/nope.json"],
            "nope.json",
        ),
    ];
    for (args, want) in refused {
        let bad = dir.join("bad");
        let mut all = vec!["slurm"];
        all.extend_from_slice(args);
        all.extend(["--tasks", "2", "--out", bad.to_str().unwrap()]);
        let o = common::cooplearn(&all);
        assert!(!o.status.success(), "{args:?}");
        assert!(
            common::stderr(&o).contains(want),
            "{args:?}: {}",
            common::stderr(&o)
        );
        assert!(!bad.exists(), "{args:?} wrote nothing");
    }
    let o = common::cooplearn(&["slurm", "sweep-k", "--out", out.to_str().unwrap()]);
    assert!(
        common::stderr(&o).contains("--tasks:"),
        "{}",
        common::stderr(&o)
    );
}

/// `reproduce` as a 2-task array: every stage sharded in the tasks, and the merge job
/// leaves the folder one `reproduce` leaves, REPORT.md and the merged stages included.
#[test]
#[cfg_attr(
    no_slurm,
    ignore = "needs a Slurm cluster: slurm-wlm, munge and root (tests/common/tools.rs)"
)]
fn reproduce_as_a_slurm_array_ends_with_its_report() {
    let cluster = Cluster::start("reproduce_as_a_slurm_array_ends_with_its_report");
    let dir = scratch("slurm-reproduce");
    let out = dir.join("r");
    let o = Command::new(env!("CARGO_BIN_EXE_cooplearn"))
        .args(["slurm", "reproduce"])
        .args(common::SMALL_REPRODUCE)
        .args(["--tasks", "2", "--submit", "--out"])
        .arg(&out)
        .env("SLURM_CONF", cluster.conf())
        .output()
        .unwrap();
    ok(&o);
    let (array, merge) = job_ids(&stdout(&o));
    assert_eq!(
        cluster.wait_for(&merge, Duration::from_secs(300)),
        "COMPLETED"
    );
    assert_eq!(cluster.job_states(&array), "COMPLETED\nCOMPLETED");
    let report = fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(
        report.starts_with("# Does cooplearn reproduce Kirke (1998)?"),
        "{report}"
    );
    assert!(!report.contains("**Left out of this report**"), "{report}");
    for sub in ["", "recheck/", "policies/", "sensitivity/", "large-teams/"] {
        let m: serde_json::Value =
            serde_json::from_slice(&fs::read(out.join(format!("{sub}manifest.json"))).unwrap())
                .unwrap();
        assert_eq!(m["complete"], true, "{sub}");
        assert_eq!(m["merged_from"].as_array().unwrap().len(), 2, "{sub}");
    }
}

/// More array tasks than trials is refused before anything is written (a task would find
/// no trial to run); more than Slurm's default largest array is written with a warning.
#[test]
fn tasks_are_capped_at_the_trials_and_warned_above_slurms_default_array() {
    let dir = scratch("slurm-tasks");
    let bad = dir.join("bad");
    let o = common::cooplearn(&[
        "slurm",
        "sweep-k",
        "--trials",
        "1",
        "--tasks",
        "11",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        common::stderr(&o),
        "error: --tasks: 11 tasks for 10 trials: at most one task per trial, so at most 10\n"
    );
    assert!(!bad.exists());
    let many = dir.join("many");
    let o = common::cooplearn(&[
        "slurm",
        "sweep-k",
        "--trials",
        "101",
        "--tasks",
        "1002",
        "--out",
        many.to_str().unwrap(),
    ]);
    ok(&o);
    assert!(
        common::stderr(&o).starts_with("warning: --tasks 1002 is above 1001,"),
        "{}",
        common::stderr(&o)
    );
}

/// An array task's script, run by bash as Slurm would run it (no cluster needed), makes
/// its shard's folder and resumes into it: `--resume` refuses a folder that does not
/// exist, so the first run of a task must not depend on one being there.
#[test]
fn an_array_task_starts_its_shard_in_a_folder_it_makes() {
    let dir = scratch("slurm-task");
    let out = dir.join("job");
    let o = Command::new(env!("CARGO_BIN_EXE_cooplearn"))
        .args(["slurm", "sweep", "--spec", small_spec().as_str()])
        .args(["--tasks", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    ok(&o);
    let task = || {
        Command::new("bash")
            .arg(out.join("slurm/array.sbatch"))
            .env("SLURM_ARRAY_TASK_ID", "1")
            .output()
            .unwrap()
    };
    let first = task();
    ok(&first);
    assert!(out.join("slurm/shard-1-of-2/trials.csv").is_file());
    ok(&task()); // resubmitted: continues the shard it made
}

/// Outside Slurm, `--resume` into a folder that does not exist is refused, naming it:
/// a mistyped path would otherwise start a fresh run unnoticed.
#[test]
fn resume_into_a_missing_folder_is_refused() {
    let dir = scratch("resume-missing");
    let out = dir.join("typo");
    let o = run_small(&out, &["--resume"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        common::stderr(&o),
        format!(
            "error: --resume: nothing to resume in {}: no such folder (check the path, or \
             leave out --resume to start a run there)\n",
            out.display()
        )
    );
    assert!(!out.exists());
}

/// `cooplearn slurm readings`: the search stage by stage, each stage's array tasks and
/// merge, then the finishing job, run by bash in the order submit.sh chains them (no
/// cluster needed), leaves the tables one `readings` on one machine leaves; the shards
/// and the tasks' thread counts change no byte. A folder already holding a stage is
/// refused without --force.
#[test]
fn the_readings_search_as_a_slurm_chain_ends_where_one_machine_does() {
    let dir = scratch("slurm-readings");
    let out = dir.join("job");
    let flags = common::SMALL_READINGS;
    let o = Command::new(env!("CARGO_BIN_EXE_cooplearn"))
        .args(["slurm", "readings", "--tasks", "2"])
        .args(flags)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    ok(&o);
    let submit = fs::read_to_string(out.join("slurm/submit.sh")).unwrap();
    let chain: Vec<&str> = submit
        .lines()
        .filter_map(|l| l.strip_prefix("submit '"))
        .map(|l| l.split('\'').next().unwrap())
        .collect();
    assert_eq!(chain.len(), 7, "{submit}");
    for script in chain {
        let tasks: &[&str] = if script.ends_with("array.sbatch") {
            &["1", "2"]
        } else {
            &[""]
        };
        for task in tasks {
            let o = Command::new("bash")
                .arg(script)
                .env("SLURM_ARRAY_TASK_ID", task)
                .env("SLURM_CPUS_PER_TASK", "2")
                .output()
                .unwrap();
            ok(&o);
        }
    }
    let one = dir.join("one");
    let o = Command::new(env!("CARGO_BIN_EXE_cooplearn"))
        .arg("readings")
        .args(flags)
        .args(["--threads", "1", "--out"])
        .arg(&one)
        .output()
        .unwrap();
    ok(&o);
    for f in [
        "READINGS.md",
        "readings.csv",
        "likelihood.csv",
        "effects.csv",
        "alone.csv",
        "alone/trials.csv",
        "screening/trials.csv",
        "confirmation/trials.csv",
    ] {
        assert_eq!(
            fs::read(out.join(f)).unwrap(),
            fs::read(one.join(f)).unwrap(),
            "{f}"
        );
    }
    let again = Command::new(env!("CARGO_BIN_EXE_cooplearn"))
        .args(["slurm", "readings", "--tasks", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!again.status.success());
    let err = common::stderr(&again);
    assert!(err.contains("already holds results; use --force"), "{err}");
}

/// `cooplearn slurm readings --submit` on the real cluster: seven jobs chained by
/// `afterok`, each stage's array and merge after the stage before, and the finishing job
/// leaves the READINGS.md and tables one machine writes.
#[test]
#[cfg_attr(
    no_slurm,
    ignore = "needs a Slurm cluster: slurm-wlm, munge and root (tests/common/tools.rs)"
)]
fn the_readings_search_runs_as_a_chain_on_the_cluster() {
    let cluster = Cluster::start("the_readings_search_runs_as_a_chain_on_the_cluster");
    let dir = scratch("slurm-readings-cluster");
    let flags = common::SMALL_READINGS;
    let out = dir.join("chain");
    let o = Command::new(env!("CARGO_BIN_EXE_cooplearn"))
        .args([
            "slurm",
            "readings",
            "--tasks",
            "2",
            "--partition",
            PARTITION,
        ])
        .args(flags)
        .arg("--out")
        .arg(&out)
        .arg("--submit")
        .env("SLURM_CONF", cluster.conf())
        .output()
        .unwrap();
    ok(&o);
    let text = stdout(&o);
    let ids: Vec<&str> = text
        .split("submitted jobs ")
        .nth(1)
        .and_then(|s| s.split(" (").next())
        .unwrap_or_else(|| panic!("no job ids in {text}"))
        .split(", ")
        .collect();
    assert_eq!(ids.len(), 7, "{text}");
    assert_eq!(
        cluster.wait_for(ids[6], Duration::from_secs(600)),
        "COMPLETED"
    );
    for array in [ids[0], ids[2], ids[4]] {
        assert_eq!(cluster.job_states(array), "COMPLETED\nCOMPLETED");
    }
    let one = dir.join("one");
    let o = Command::new(env!("CARGO_BIN_EXE_cooplearn"))
        .arg("readings")
        .args(flags)
        .arg("--out")
        .arg(&one)
        .output()
        .unwrap();
    ok(&o);
    for f in ["READINGS.md", "readings.csv", "confirmation/trials.csv"] {
        assert_eq!(
            fs::read(out.join(f)).unwrap(),
            fs::read(one.join(f)).unwrap(),
            "{f}"
        );
    }
}
