//! The experiment runner through the binary: golden fixed-seed tables, byte-identical
//! results for any thread count, shard split or interruption, and bad input.

use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{check_golden, cooplearn, manifest_dir, ok, run_small, scratch, small_spec, stderr};

/// The files of a folder that `keep` keeps, by name, byte for byte.
fn files(dir: &Path, keep: impl Fn(&Path) -> bool) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && keep(p))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().to_string(),
                fs::read(&p).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

/// The CSV files of a result folder, by name, byte for byte.
fn tables(dir: &Path) -> Vec<(String, Vec<u8>)> {
    files(dir, |p| p.extension().is_some_and(|x| x == "csv"))
}

/// Every file of a folder, by name, byte for byte.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    files(dir, |_| true)
}

/// `dir` holds the tables `{prefix}1.csv` to `{prefix}{count}.csv`.
fn has_figure_tables(dir: &Path, prefix: &str, count: usize) {
    let names: Vec<String> = tables(dir).into_iter().map(|(n, _)| n).collect();
    for i in 1..=count {
        let name = format!("{prefix}{i}.csv");
        assert!(names.contains(&name), "{name} in {names:?}");
    }
}

/// The regression guard on fixed seeds: the small sweep's tables, byte for byte.
/// After a deliberate model change, refresh with COOPLEARN_BLESS=1 and say why.
#[test]
fn golden_small_sweep() {
    let out = scratch("golden");
    ok(&run_small(&out, &["--threads", "2"]));
    let got = tables(&out);
    assert_eq!(
        got.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(),
        ["figA.csv", "figB.csv", "points.csv", "trials.csv"]
    );
    for (name, bytes) in &got {
        check_golden(&format!("small-sweep/{name}"), bytes);
    }
    // The manifest describes the run.
    let m: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["complete"], true);
    assert_eq!(m["trials_done"], 12);
    assert_eq!(m["threads"], 2);
    assert_eq!(m["plan"]["seed"], 7);
    assert_eq!(m["testbeds"][0]["name"], "kirke1998");
    assert!(m["wall_seconds"].as_f64().unwrap() > 0.0);
}

#[test]
fn one_thread_equals_two() {
    let a = scratch("threads1");
    let b = scratch("threads2");
    ok(&run_small(&a, &["--threads", "1"]));
    ok(&run_small(&b, &["--threads", "2"]));
    assert_eq!(tables(&a), tables(&b));
}

#[test]
fn shards_merged_equal_a_single_run() {
    let whole = scratch("whole");
    ok(&run_small(&whole, &[]));
    let mut dirs = Vec::new();
    let mut shards = Vec::new();
    for i in 1..=4 {
        let d = scratch(&format!("shard{i}"));
        ok(&run_small(&d, &["--shard", &format!("{i}/4")]));
        // A shard holds only its own trials and no tables.
        assert_eq!(tables(&d).len(), 1, "only trials.csv");
        dirs.push(d.display().to_string());
        shards.push(d);
    }
    let merged = scratch("merged");
    let m = merged.display().to_string();
    // Shards in any order.
    let mut args = vec![
        "merge",
        "--out",
        m.as_str(),
        dirs[2].as_str(),
        dirs[0].as_str(),
    ];
    args.extend([dirs[3].as_str(), dirs[1].as_str()]);
    ok(&cooplearn(&args));
    assert_eq!(tables(&whole), tables(&merged));
    // --pooled and --quiet as a sweep takes them: the tables a pooled run writes, and
    // nothing on standard output.
    let pooled_run = scratch("pooled-run");
    ok(&run_small(&pooled_run, &["--pooled"]));
    let pooled = scratch("merged-pooled");
    let p = pooled.display().to_string();
    let mut args = vec!["merge", "--quiet", "--pooled", "--out", p.as_str()];
    args.extend(dirs.iter().map(String::as_str));
    let o = cooplearn(&args);
    ok(&o);
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert_eq!(tables(&pooled), tables(&pooled_run));
    assert_ne!(
        tables(&pooled),
        tables(&whole),
        "the t-test shows in the tables"
    );
    // plot --pooled recomputes a finished run's tables with the pooled test.
    ok(&cooplearn(&[
        "plot",
        "--pooled",
        &whole.display().to_string(),
    ]));
    assert_eq!(tables(&whole), tables(&pooled_run));
    let m: serde_json::Value =
        serde_json::from_slice(&fs::read(whole.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["plan"]["test"], "pooled");
    let o = cooplearn(&["plot", "--pooled", &dirs[0]]);
    assert!(!o.status.success(), "a shard has no tables to recompute");
    assert!(String::from_utf8_lossy(&o.stderr).contains("use merge --pooled"));
    // A missing shard is refused, and nothing is written.
    let incomplete = scratch("incomplete");
    let i = incomplete.display().to_string();
    let o = cooplearn(&[
        "merge",
        "--out",
        i.as_str(),
        dirs[0].as_str(),
        dirs[1].as_str(),
    ]);
    assert!(!o.status.success());
    // The missing shards are named, against the shards given, not the --out folder.
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!(
            "error: shards 3/4, 4/4 of the sweep in {} are missing: give every shard's folder\n",
            dirs[0]
        )
    );
    assert!(fs::read_dir(&incomplete).unwrap().next().is_none());
}

/// Leaves the small sweep's folder `dir` as a run killed after `rows` trials leaves it:
/// the header and `rows` rows of trials.csv, then half of the next row, and no tables.
fn cut_after(dir: &Path, rows: usize) {
    let text = fs::read_to_string(dir.join("trials.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut cut = lines[..=rows].join("\n");
    cut.push('\n');
    cut.push_str(&lines[rows + 1][..lines[rows + 1].len() / 2]);
    fs::write(dir.join("trials.csv"), cut).unwrap();
    for f in ["figA.csv", "figB.csv", "points.csv"] {
        fs::remove_file(dir.join(f)).unwrap();
    }
}

/// A crash leaves trials.csv with some rows and perhaps half a row; --resume runs only
/// the missing trials and ends with the same files as an uninterrupted run.
#[test]
fn resume_after_a_simulated_crash_matches_an_uninterrupted_run() {
    let whole = scratch("uninterrupted");
    ok(&run_small(&whole, &[]));
    let crashed = scratch("crashed");
    ok(&run_small(&crashed, &[]));
    cut_after(&crashed, 5);
    let o = run_small(&crashed, &["--resume"]);
    ok(&o);
    assert_eq!(tables(&whole), tables(&crashed));
    let m: serde_json::Value =
        serde_json::from_slice(&fs::read(crashed.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["trials_done"], 12);
}

/// A real kill: start a longer sweep, kill it once some trials are logged, resume it.
#[test]
fn resume_after_a_kill_matches_an_uninterrupted_run() {
    let spec = small_spec();
    let killed = scratch("killed");
    let k = killed.display().to_string();
    // 240 trials on one thread: long enough (about a second) to be killed part-way.
    let args = [
        "sweep",
        "--spec",
        spec.as_str(),
        "--out",
        k.as_str(),
        "--quiet",
        "--threads",
        "1",
        "--trials",
        "40",
    ];
    let mut child = Command::new(env!("CARGO_BIN_EXE_cooplearn"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        let rows = fs::read_to_string(killed.join("trials.csv"))
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if rows >= 4 || Instant::now() > deadline || child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(
        child.try_wait().unwrap().is_none(),
        "the sweep was still running"
    );
    // While it runs, a second run into the folder is refused at once, naming the
    // process that holds it, and takes nothing from it.
    let mut second = args.to_vec();
    second.push("--resume");
    let o = cooplearn(&second);
    assert!(!o.status.success());
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!(
            "error: {k} is in use by process {}; wait for that run to end, or choose another \
             folder\n",
            child.id()
        )
    );
    // SIGKILL, as kill -9: the OS lets go of the lock with the process.
    child.kill().unwrap();
    child.wait().unwrap();
    let logged = fs::read_to_string(killed.join("trials.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert!(logged < 240, "killed part-way, after {logged} trials");
    let mut resumed = args.to_vec();
    resumed.push("--resume");
    ok(&cooplearn(&resumed));
    let whole = scratch("unkilled");
    ok(&run_small(&whole, &["--trials", "40"]));
    assert_eq!(tables(&whole), tables(&killed));
}

#[test]
fn an_existing_folder_is_never_silently_overwritten() {
    let out = scratch("existing");
    ok(&run_small(&out, &[]));
    let before = tables(&out);
    // The same run again: refused without --resume or --force.
    let o = run_small(&out, &[]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("already holds results of this run"));
    // A different configuration: refused, even with --resume.
    for extra in [&["--seed", "8"][..], &["--seed", "8", "--resume"]] {
        let o = run_small(&out, extra);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("holds results of a different configuration"),
            "{err}"
        );
    }
    assert_eq!(tables(&out), before, "untouched");
    // --resume of a complete run does nothing new; --force replaces.
    ok(&run_small(&out, &["--resume"]));
    assert_eq!(tables(&out), before);
    ok(&run_small(&out, &["--seed", "8", "--force"]));
    assert_ne!(tables(&out), before);
}

/// A deleted manifest.json beside a valid trials.csv: --resume rebuilds it from the spec
/// and keeps the trials, checked against it; nothing is lost.
#[test]
fn resume_rebuilds_a_deleted_manifest_and_keeps_the_trials() {
    let whole = scratch("manifest-whole");
    ok(&run_small(&whole, &[]));
    let out = scratch("manifest-deleted");
    ok(&run_small(&out, &[]));
    cut_after(&out, 7);
    fs::remove_file(out.join("manifest.json")).unwrap();
    let o = run_small(&out, &[]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("use --resume to keep its trials"));
    assert!(!out.join("manifest.json").exists(), "left as it was");

    let o = run_small(&out, &["--resume"]);
    ok(&o);
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!(
            "{}: no manifest.json beside trials.csv; rebuilt it from the spec, keeping the 7 \
             trials there (each a trial this run plans, with its seed; the first recomputed \
             the same)\n",
            out.display()
        )
    );
    assert_eq!(tables(&whole), tables(&out));
    let m: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("manifest.json")).unwrap()).unwrap();
    let w: serde_json::Value =
        serde_json::from_slice(&fs::read(whole.join("manifest.json")).unwrap()).unwrap();
    for key in ["fingerprint", "plan", "testbeds", "trials_done", "complete"] {
        assert_eq!(m[key], w[key], "{key}");
    }
}

/// A trials.csv changed by hand: a column renamed, two swapped, one dropped, a mission
/// time emptied in a trial that is not censored. --resume refuses each, naming the
/// column or line, and leaves the folder as it was; restored, it resumes to the same.
#[test]
fn resume_refuses_a_tampered_trials_file_and_leaves_the_folder_as_it_was() {
    let out = scratch("tampered");
    ok(&run_small(&out, &[]));
    let path = out.join("trials.csv");
    let text = fs::read_to_string(&path).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let time = header.iter().position(|c| *c == "mission_time").unwrap();
    let col = time + 1;
    // Applies `f` to the cells of every line from `from` on.
    let cells = |from: usize, f: &dyn Fn(&mut Vec<&str>)| -> String {
        let mut lines = Vec::new();
        for (n, line) in text.lines().enumerate() {
            let mut c: Vec<&str> = line.split(',').collect();
            if n >= from {
                f(&mut c);
            }
            lines.push(c.join(","));
        }
        lines.join("\n") + "\n"
    };
    let cases = [
        (
            text.replacen(",mission_time,", ",mission_tim,", 1),
            format!(
                ":1: unknown column 'mission_tim' (column {col}, where 'mission_time' belongs)"
            ),
        ),
        (
            cells(0, &|c| c.swap(time, time + 1)),
            format!(
                ":1: column {col} is 'steps_run', where 'mission_time' belongs: the columns \
                 are out of order"
            ),
        ),
        (
            cells(0, &|c| {
                c.remove(time);
            }),
            format!(":1: no 'mission_time' column (column {col} should be it)"),
        ),
        (
            cells(4, &|c| c[time] = ""),
            ":5: mission_time is empty, but the trial is not censored".to_string(),
        ),
    ];
    for (tampered, want) in cases {
        fs::write(&path, &tampered).unwrap();
        let before = snapshot(&out);
        let o = run_small(&out, &["--resume"]);
        assert!(!o.status.success(), "{want}");
        assert_eq!(
            String::from_utf8_lossy(&o.stderr),
            format!("error: {}{want}\n", path.display())
        );
        assert_eq!(snapshot(&out), before, "{want}: left as it was");
    }
    fs::write(&path, &text).unwrap();
    let before = tables(&out);
    ok(&run_small(&out, &["--resume"]));
    assert_eq!(tables(&out), before, "nothing lost");
}

/// More trials on resume extend the sweep: the first trials are the same ones, and a
/// note says the folder is extended (a mistyped --trials would otherwise pass unseen).
#[test]
fn resume_with_more_trials_extends_the_sweep() {
    let out = scratch("extend");
    ok(&run_small(&out, &["--trials", "1"]));
    let o = run_small(&out, &["--trials", "2", "--resume"]);
    ok(&o);
    let note = format!(
        "note: {} held 1 trials per point; --resume extends it to 2 (its trials kept, the \
         new ones run)\n",
        out.display()
    );
    assert!(stderr(&o).contains(&note), "{}", stderr(&o));
    let again = run_small(&out, &["--trials", "2", "--resume"]);
    assert!(!stderr(&again).contains("extends"), "no note once extended");
    let whole = scratch("extend-whole");
    ok(&run_small(&whole, &["--trials", "2"]));
    assert_eq!(tables(&out), tables(&whole));
}

/// Each malformed spec fixture has a `.expect` file with its error; the run must print
/// exactly that after the file name, exit non-zero and write nothing.
#[test]
fn malformed_specs_give_one_clear_error_and_no_output() {
    let dir = manifest_dir().join("tests/fixtures/bad-specs");
    let mut n = 0;
    for entry in fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|x| x != "json") {
            continue;
        }
        n += 1;
        let expect = fs::read_to_string(path.with_extension("expect"))
            .unwrap()
            .trim_end()
            .replace("{dir}", &dir.display().to_string());
        let shown = path.display().to_string();
        let want = if expect.starts_with(':') {
            format!("error: {shown}{expect}\n")
        } else {
            format!("error: {shown}: {expect}\n")
        };
        let tmp = scratch("badspec");
        let out = tmp.join("out");
        let o = cooplearn(&[
            "sweep",
            "--spec",
            &shown,
            "--out",
            &out.display().to_string(),
        ]);
        assert_eq!(o.status.code(), Some(1), "{shown}");
        assert_eq!(String::from_utf8_lossy(&o.stderr), want, "{shown}");
        assert!(!out.exists(), "{shown}: no output folder");
    }
    assert!(n >= 6);
}

#[test]
fn bad_flags_are_clear_errors_and_write_nothing() {
    let dir = scratch("badflags");
    let out = dir.join("out");
    let o = out.display().to_string();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = format!(
        "error: --threads: 100000 is more than {}, the most this machine allows (4 × its \
         {cores} cores); more threads than cores only wait",
        4 * cores
    );
    let cases: &[(&[&str], &str)] = &[
        (&["--trials", "0"], "invalid value '0' for '--trials <N>'"),
        (&["--threads", "0"], "invalid value '0' for '--threads <N>'"),
        (&["--threads", "100000"], &threads),
        (&["--shard", "5/4"], "'5/4' is not a shard"),
        (&["--shard", "x"], "'x' is not a shard"),
        (
            &["--max-steps", "0"],
            "invalid value '0' for '--max-steps <N>'",
        ),
        (&["--resume", "--force"], "cannot be used with"),
        (
            &["--testbed", "no/such.txt"],
            "cannot read testbed no/such.txt",
        ),
    ];
    for (extra, want) in cases {
        let mut args = vec!["sweep-k", "--out", o.as_str()];
        args.extend_from_slice(extra);
        let r = cooplearn(&args);
        assert!(!r.status.success(), "{extra:?}");
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.contains(want), "{extra:?}: {err}");
        assert!(!out.exists(), "{extra:?}: no output folder");
    }
    // An output folder that cannot be created.
    let notadir = scratch("notadir");
    let file = notadir.join("file");
    fs::write(&file, "x").unwrap();
    let under = file.join("out");
    let r = cooplearn(&[
        "sweep",
        "--spec",
        &small_spec(),
        "--out",
        &under.display().to_string(),
    ]);
    assert!(!r.status.success());
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.starts_with(&format!("error: {}", under.display())),
        "{err}"
    );
    assert!(fs::read_to_string(&file).unwrap() == "x");
    // A spec that does not exist.
    let r = cooplearn(&["sweep", "--spec", "no/such/spec.json"]);
    assert!(String::from_utf8_lossy(&r.stderr).contains("error: no/such/spec.json: "));
}

/// The summary goes to standard output and names each figure.
#[test]
fn summary_is_printed() {
    let out = scratch("summary");
    let spec = small_spec();
    let o = out.display().to_string();
    let r = cooplearn(&["sweep", "--spec", spec.as_str(), "--out", o.as_str()]);
    ok(&r);
    let text = String::from_utf8_lossy(&r.stdout);
    assert!(
        text.contains("Figure A: Increase in mission time over k = inf"),
        "{text}"
    );
    assert!(text.contains("Figure B: Map contribution"), "{text}");
    assert!(text.contains("12 trials (12 run now)"), "{text}");
}

/// `reproduce` writes all twelve figure tables, trials.csv, the manifest, the recheck,
/// policy and sensitivity subfolders and REPORT.md (one or two trials per point here; the
/// full design is a command, not a test).
#[test]
fn reproduce_writes_every_figure_and_the_report() {
    let out = scratch("reproduce");
    let o = out.display().to_string();
    let args = [
        "reproduce",
        "--trials",
        "2",
        "--recheck-trials",
        "3",
        "--policy-trials",
        "1",
        "--sensitivity-trials",
        "1",
        "--large-team-trials",
        "1",
        "--global-goals-trials",
        "1",
        "--global-population-trials",
        "1",
        "--subgoal-trials",
        "1",
        "--directed-trials",
        "1",
        "--malfunction-trials",
        "1",
        "--changing-trials",
        "1",
        "--rtc-trials",
        "1",
        "--out",
        o.as_str(),
    ];
    let r = cooplearn(&args);
    ok(&r);
    has_figure_tables(&out, "fig1_", 12);
    // Standard error is not a terminal here: each stage writes a plain progress line,
    // naming itself.
    let err = String::from_utf8_lossy(&r.stderr);
    for line in [
        "stage 1 of 12: thesis design: 0/114 trials\n",
        "stage 2 of 12: recheck: 0/57 trials\n",
        "stage 5 of 12: large-teams: 0/",
        "stage 8 of 12: subgoals: 0/",
        "stage 9 of 12: directed: 0/20 trials\n",
        "stage 10 of 12: malfunction: 0/180 trials\n",
        "stage 11 of 12: changing: 0/16 trials\n",
        "stage 12 of 12: rtc: 0/27 trials\n",
    ] {
        assert!(err.contains(line), "{line}\n{err}");
    }
    // A means figure over k keeps k = inf (plain sharing), last.
    let p3 = fs::read_to_string(out.join("policies/figP3.csv")).unwrap();
    assert!(p3.lines().any(|l| l.starts_with("P3,k,inf,")), "{p3}");
    let trials = fs::read_to_string(out.join("trials.csv")).unwrap();
    assert_eq!(
        trials.lines().count(),
        1 + 2 * 57,
        "57 distinct configurations, run once each"
    );
    let m: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["plan"]["parts"].as_array().unwrap().len(), 4);
    let fig = fs::read_to_string(out.join("fig1_4.csv")).unwrap();
    assert_eq!(fig.lines().count(), 1 + 9, "k = 0, 0.5, ..., 4");
    assert!(fig
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("1.4,k,0,increase over k=inf,mission_time,"));
    let text = String::from_utf8_lossy(&r.stdout);
    assert!(text.contains("Figure 1.12:"), "{text}");
    // The recheck holds the main run's trials as its first: per point, trials 0 and 1
    // of the recheck are the main run's trials 0 and 1.
    let recheck = fs::read_to_string(out.join("recheck/trials.csv")).unwrap();
    assert_eq!(recheck.lines().count(), 1 + 3 * 57);
    let main: Vec<&str> = trials.lines().skip(1).collect();
    let again: Vec<&str> = recheck
        .lines()
        .skip(1)
        .enumerate()
        .filter(|(i, _)| i % 3 != 2)
        .map(|(_, l)| l)
        .collect();
    assert_eq!(
        main, again,
        "the first trials of each point are the same trials"
    );
    for sub in [
        "policies",
        "sensitivity",
        "large-teams",
        "global-goals",
        "global-population",
        "subgoals",
        "directed",
        "malfunction",
        "changing",
        "rtc",
    ] {
        assert!(out.join(sub).join("manifest.json").exists(), "{sub}");
    }
    let report = fs::read_to_string(out.join("REPORT.md")).unwrap();
    for part in [
        "# Does cooplearn reproduce Kirke (1998)?",
        "## Verdicts",
        "### Claim 14 (§4.2.4):",
        "## How the claims were chosen",
        "## The thesis's explanations, measured",
        "## Co-operation policies",
        "## Sensitivity to the chunk limit and the goal order",
        "## Larger teams on a larger testbed",
        "## The local approximation on Experiment 3",
        "## The local approximation on Experiment 4",
        "## The subgoal ratio",
        "Would the subgoal share explain the asymmetry?",
        "| newest | ",
        "## Directed search",
        "| directed | 2 | ",
        "### Claim 40 (§5.2): ",
        "| search=directed | ",
        "## Task co-operation",
        "| hierarchy | 2 | robot 0 broken-motor @10000 | 1 | 1 | ",
        "### Claim 38 (§5.2): ",
        "| k=2, faults=none, rtc=hierarchy | 1 | ",
        "### Claim 39 (§5.2): ",
        "## §5.2's alarm: detecting a broken robot",
        "### Claim 36 (§5.2): ",
        "### Claim 37 (§5.2): ",
        "malfunction/figM1.png",
        "## A world that changes under the robots",
        "| changing (@10000+47,4,1x28) | 0:damaged-memory:0.8@10000 | 2 | 1 | ",
        "changing/figW1.png",
        "| 16 | 2 | ",
        "| newest | 2 | ",
        "![Figure 1.1: ",
        "(fig1_1.png)",
        "(testbed.png)",
        "policies/figP1.png",
    ] {
        assert!(report.contains(part), "{part} in REPORT.md");
    }
    // Every picture the report links to exists.
    for link in report.split("](").skip(1) {
        let target = &link[..link.find(')').unwrap()];
        assert!(out.join(target).exists(), "{target}");
    }
    // The report's numbers are those of the tables: claim 3's check at k = 0 shows
    // Figure 1.3's mean and interval for k = 0.
    let mut rows = csv::Reader::from_path(out.join("fig1_3.csv")).unwrap();
    let h = rows.headers().unwrap().clone();
    let col = |r: &csv::StringRecord, name: &str| -> f64 {
        r[h.iter().position(|x| x == name).unwrap()]
            .parse()
            .unwrap()
    };
    let row = rows.records().next().unwrap().unwrap();
    let sign = |x: f64| {
        if x < 0.0 {
            format!("−{:.2}", -x)
        } else {
            format!("+{x:.2}")
        }
    };
    let cell = format!(
        "| k=0 | mean_map_contribution | rise | {} [{}, {}] |",
        sign(col(&row, "mean")),
        sign(col(&row, "ci_low")),
        sign(col(&row, "ci_high"))
    );
    assert!(report.contains(&cell), "{cell} in REPORT.md");
    // `report` rewrites it identically from the folder.
    ok(&cooplearn(&["report", o.as_str()]));
    assert_eq!(fs::read_to_string(out.join("REPORT.md")).unwrap(), report);
    // The same command again over the complete folder: it says so, runs nothing, and
    // rewrites the report.
    let before = tables(&out);
    fs::remove_file(out.join("REPORT.md")).unwrap();
    let again = cooplearn(&args);
    ok(&again);
    let text = String::from_utf8_lossy(&again.stdout);
    assert!(
        text.contains(&format!(
            "{o} already holds all 114 trials of this run: nothing to run"
        )),
        "{text}"
    );
    for (sub, n) in [
        ("recheck", 171),
        ("policies", 55),
        ("sensitivity", 18),
        ("large-teams", 12),
    ] {
        let line = format!("{sub}: complete, all {n} trials already there (run in ");
        assert!(text.contains(&line), "{line} in {text}");
    }
    assert_eq!(tables(&out), before);
    assert!(out.join("REPORT.md").exists());
}

/// The policy comparison of experiments/policies.json runs, and every trial row carries
/// the measures of the thesis's explanations.
#[test]
fn policies_spec_runs_and_records_the_measures() {
    let out = scratch("policies");
    let o = out.display().to_string();
    let spec = manifest_dir()
        .join("experiments/policies.json")
        .display()
        .to_string();
    let r = cooplearn(&[
        "sweep",
        "--spec",
        spec.as_str(),
        "--trials",
        "1",
        "--out",
        o.as_str(),
        "--quiet",
    ]);
    ok(&r);
    has_figure_tables(&out, "figP", 10);
    let text = fs::read_to_string(out.join("trials.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for col in [
        "policy",
        "credit",
        "tau",
        "goal_order",
        "refusals_at_zero",
        "refusals_above_zero",
        "refusals_when_finished",
        "mean_first_refusal",
        "rgc_auto_rooted",
        "rgc_subgoal",
        "abstentions",
        "count_messages",
    ] {
        assert!(header.contains(&col), "{col} in {header:?}");
    }
    assert_eq!(text.lines().count(), 1 + 55);
    // Count broadcasts appear only under the global rules.
    let mut rows = csv::Reader::from_path(out.join("trials.csv")).unwrap();
    let idx = |h: &csv::StringRecord, name: &str| h.iter().position(|x| x == name).unwrap();
    let h = rows.headers().unwrap().clone();
    for row in rows.records() {
        let row = row.unwrap();
        let policy = &row[idx(&h, "policy")];
        let counts: u64 = row[idx(&h, "count_messages")].parse().unwrap();
        assert_eq!(
            counts > 0,
            policy.starts_with("global"),
            "{policy}: {counts}"
        );
    }
}

/// The readings of the exchange are axes and baselines of a spec, columns of
/// `trials.csv` and entries of the manifest's plan; at their defaults a point keeps the
/// seeds it has in a spec that never names them.
#[test]
fn exchange_readings_are_axes_columns_and_manifest_entries() {
    let dir = scratch("readings");
    let spec = |name: &str, extra: &str| {
        let text = format!(
            r#"{{"name":"{name}","trials":2,"base":{{"robots":3,"goals":4,"k":0.5}}{extra}}}"#
        );
        let path = dir.join(format!("{name}.json"));
        fs::write(&path, text).unwrap();
        path.display().to_string()
    };
    let run = |spec: String, out: &str| {
        let out = dir.join(out);
        let o = out.display().to_string();
        ok(&cooplearn(&[
            "sweep", "--spec", &spec, "--out", &o, "--quiet",
        ]));
        let mut rows = csv::Reader::from_path(out.join("trials.csv")).unwrap();
        let h = rows.headers().unwrap().clone();
        let col = |name: &str| h.iter().position(|x| x == name).unwrap();
        let (goal, offer, seed) = (col("rgc_goal"), col("known_offer"), col("seed"));
        let table: Vec<(String, String, String)> = rows
            .records()
            .map(|r| {
                let r = r.unwrap();
                (
                    r[goal].to_string(),
                    r[offer].to_string(),
                    r[seed].to_string(),
                )
            })
            .collect();
        (
            table,
            fs::read_to_string(out.join("manifest.json")).unwrap(),
        )
    };
    let axes = r#","axes":{"rgc_goal":["first","newest"],"known_offer":["drop","remember"]},
        "baseline":{"rgc_goal":"first","known_offer":"drop"}"#;
    let (table, manifest) = run(spec("axes", axes), "axes");
    assert_eq!(table.len(), 4 * 2);
    let (plain, _) = run(spec("plain", ""), "plain");
    let seeds = |g: &str, o: &str| -> Vec<String> {
        let at = table.iter().filter(|r| r.0 == g && r.1 == o);
        at.map(|r| r.2.clone()).collect()
    };
    let plain_seeds: Vec<String> = plain.iter().map(|r| r.2.clone()).collect();
    assert_eq!(plain[0].0, "first");
    assert_eq!(
        seeds("first", "drop"),
        plain_seeds,
        "defaults keep their seeds"
    );
    for (g, o) in [
        ("newest", "drop"),
        ("first", "remember"),
        ("newest", "remember"),
    ] {
        assert_eq!(seeds(g, o).len(), 2);
        assert!(
            seeds(g, o).iter().all(|s| !plain_seeds.contains(s)),
            "{g} {o}"
        );
    }
    assert!(manifest.contains(r#""rgc_goal": "newest""#), "{manifest}");
    assert!(manifest.contains(r#""known_offer": "remember""#));
    // A reading's value is checked like any other: where it is, and what it may be.
    let bad = spec("bad", r#","axes":{"rgc_when":["sometimes"]}"#);
    let o = cooplearn(&[
        "sweep",
        "--spec",
        &bad,
        "--out",
        &dir.join("bad").display().to_string(),
    ]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains("bad.json:1:") && err.contains("expected `every` or `new-cue`"),
        "{err}"
    );
    assert!(!dir.join("bad").exists());
}

/// Resuming checks what it resumes: rows whose seeds are not this run's, and folders
/// written by another build, are refused.
#[test]
fn resume_checks_seeds_and_builds() {
    let out = scratch("resume-checks");
    ok(&run_small(&out, &[]));
    let trials = out.join("trials.csv");
    let text = fs::read_to_string(&trials).unwrap();
    // Change one row's seed (the tenth column).
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut cells: Vec<String> = lines[1].split(',').map(str::to_string).collect();
    let seed = manifest_seed_column(&lines[0]);
    cells[seed] = "12345".to_string();
    lines[1] = cells.join(",");
    fs::write(&trials, lines.join("\n") + "\n").unwrap();
    let o = run_small(&out, &["--resume"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("with seed 12345, but its seed is"));
    fs::write(&trials, &text).unwrap();
    // Another build's manifest.
    let manifest = out.join("manifest.json");
    let m = fs::read_to_string(&manifest).unwrap();
    fs::write(
        &manifest,
        m.replace("\"version\": \"", "\"version\": \"0.0.0-other-"),
    )
    .unwrap();
    let o = run_small(&out, &["--resume"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("resuming would mix the trials of two programs"),
        "{err}"
    );
}

fn manifest_seed_column(header: &str) -> usize {
    header.split(',').position(|c| c == "seed").unwrap()
}

/// The report of `reproduce` leaves out subfolders of another run.
#[test]
fn reproduce_reports_only_its_own_subfolders() {
    let out = scratch("reproduce-own");
    let o = out.display().to_string();
    let mut first = vec!["reproduce", "--out", o.as_str()];
    first.extend_from_slice(&common::SMALL_REPRODUCE);
    ok(&cooplearn(&first));
    // The thesis's design again with another seed: the old subfolders are not its own.
    ok(&cooplearn(&[
        "reproduce",
        "--thesis-only",
        "--force",
        "--seed",
        "5",
        "--trials",
        "1",
        "--quiet",
        "--out",
        o.as_str(),
    ]));
    let report = fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(report.contains("**Left out of this report**"), "{report}");
    assert!(
        report.contains("`recheck/` has base seed 1998, this run 5"),
        "{report}"
    );
    assert!(!report.contains("## Co-operation policies"));
    assert!(
        !report.contains("## §5.2's alarm"),
        "--thesis-only runs no malfunction stage"
    );
    assert!(
        report.contains("`malfunction/` has base seed 1998, this run 5"),
        "{report}"
    );
    assert!(
        !report.contains("as in the thesis"),
        "1 trial per point is not the thesis's design"
    );
}

/// `report` on a folder without a finished run says so, and writes nothing.
#[test]
fn report_needs_a_finished_run() {
    let out = scratch("report-empty");
    let o = out.display().to_string();
    let r = cooplearn(&["report", o.as_str()]);
    assert!(!r.status.success());
    assert_eq!(
        String::from_utf8_lossy(&r.stderr),
        format!(
            "error: {o}: holds no finished run to report on (run `cooplearn reproduce`, or a sweep, \
             first)\n"
        )
    );
    // A shard is part of a sweep, not a run to report on.
    ok(&run_small(&out, &["--shard", "1/2"]));
    let r = cooplearn(&["report", o.as_str()]);
    assert!(!r.status.success());
    assert!(!out.join("REPORT.md").exists());
}

/// A shard's summary counts the shard's own trials as its share of the plan, not as a
/// product that is not one ("6 points x 2 trials = 6 trials").
#[test]
fn a_shards_summary_says_its_trials_are_the_shards() {
    let out = scratch("shard-summary");
    let spec = small_spec();
    let shown = out.display().to_string();
    let o = cooplearn(&["sweep", "--spec", &spec, "--out", &shown, "--shard", "1/2"]);
    ok(&o);
    let text = common::stdout(&o);
    assert!(
        text.contains("6 points × 2 trials, this shard's 6 trials\n"),
        "{text}"
    );
}
