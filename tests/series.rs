//! `sweep --series-every N` (issue 22 item 5): series.csv written as trials finish and the same bytes after a kill and a resume, the alarm's ROC replayed from it agreeing with the missions' own alarms, and a folder never resumed under another series.

use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{cooplearn, manifest_dir, ok, scratch, stderr};

fn spec() -> String {
    manifest_dir()
        .join("tests/fixtures/specs/faulty.json")
        .display()
        .to_string()
}

fn sweep(out: &Path, extra: &[&str]) -> std::process::Output {
    let spec = spec();
    let out = out.display().to_string();
    let mut args = vec!["sweep", "--spec", &spec, "--out", &out, "--quiet"];
    args.extend_from_slice(extra);
    cooplearn(&args)
}

/// The CSV files of a folder, by name, byte for byte.
fn tables(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            (name, fs::read(&p).unwrap())
        })
        .collect();
    files.sort();
    files
}

fn rows(path: &Path) -> Vec<csv::StringRecord> {
    csv::Reader::from_path(path)
        .unwrap()
        .records()
        .map(Result::unwrap)
        .collect()
}

fn column(path: &Path, name: &str) -> usize {
    let mut r = csv::Reader::from_path(path).unwrap();
    r.headers().unwrap().iter().position(|h| h == name).unwrap()
}

/// A sweep with a series writes series.csv (every robot at step 0, every N steps and
/// the last), roc.csv and its two figures; at the sweep's own θ, 0.5, the curve holds
/// the alarms the missions raised; a sweep without the flag writes none of it.
#[test]
fn the_series_and_its_curve_agree_with_the_trials() {
    let dir = scratch("series");
    ok(&sweep(&dir, &["--series-every", "100"]));
    for f in [
        "series.csv",
        "roc.csv",
        "figROC1.csv",
        "figROC2.csv",
        "figROC1.png",
        "figROC2.svg",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let trials = rows(&dir.join("trials.csv"));
    let series = rows(&dir.join("series.csv"));
    let steps_run = column(&dir.join("trials.csv"), "steps_run");
    let expected: usize = trials
        .iter()
        .map(|t| {
            let steps: u64 = t[steps_run].parse().unwrap();
            6 * (steps.div_ceil(100) as usize + 1)
        })
        .sum();
    assert_eq!(series.len(), expected);
    let faulty = column(&dir.join("series.csv"), "faulty");
    assert!(series.iter().any(|r| &r[faulty] == "true"));
    // roc.csv at θ = 0.5 against trials.csv, point by point (three trials each).
    let false_alarms = column(&dir.join("trials.csv"), "false_alarms");
    let delay = column(&dir.join("trials.csv"), "detection_delay");
    let roc = rows(&dir.join("roc.csv"));
    let path = dir.join("roc.csv");
    let (theta, point) = (column(&path, "theta"), column(&path, "point"));
    let (fa, detected) = (column(&path, "false_alarms"), column(&path, "detected"));
    let at_half: Vec<&csv::StringRecord> = roc.iter().filter(|r| &r[theta] == "0.5").collect();
    assert_eq!(at_half.len(), 4);
    for r in at_half {
        let p: usize = r[point].parse().unwrap();
        let of_point = &trials[3 * p..3 * p + 3];
        let sum: usize = of_point
            .iter()
            .map(|t| t[false_alarms].parse::<usize>().unwrap())
            .sum();
        let found = of_point.iter().filter(|t| !t[delay].is_empty()).count();
        assert_eq!(r[fa].parse::<usize>().unwrap(), sum, "point {p}");
        assert_eq!(r[detected].parse::<usize>().unwrap(), found, "point {p}");
    }
    utility_agrees_with_the_series(&dir);
    let plain = scratch("series-none");
    ok(&sweep(&plain, &[]));
    for f in ["series.csv", "roc.csv", "figROC1.csv", "figU1.csv"] {
        assert!(!plain.join(f).exists(), "{f}");
    }
    let m = fs::read_to_string(plain.join("manifest.json")).unwrap();
    assert!(!m.contains("series_every"), "{m}");
    // The trials are the same with or without a series.
    assert_eq!(
        fs::read(plain.join("trials.csv")).unwrap(),
        fs::read(dir.join("trials.csv")).unwrap()
    );
}

/// Figure U1 (relative utility over time): at each step of its grid, each fault's row
/// is the mean over every trial of that fault of the struck robot's relative utility in
/// series.csv (robot 0 in the healthy team too), and the drawing marks the fault's step.
fn utility_agrees_with_the_series(dir: &Path) {
    let series = dir.join("series.csv");
    let (point, step, robot, relative) = (
        column(&series, "point"),
        column(&series, "step"),
        column(&series, "robot"),
        column(&series, "relative_utility"),
    );
    // points.csv has a row per point and measure, the point's parameters before
    // `metric`: each run of equal parameters is one point, in plan order.
    let (faults_at, metric_at) = (
        column(&dir.join("points.csv"), "faults"),
        column(&dir.join("points.csv"), "metric"),
    );
    let mut points: Vec<Vec<String>> = Vec::new();
    for r in rows(&dir.join("points.csv")) {
        let params: Vec<String> = r.iter().take(metric_at).map(str::to_string).collect();
        if points.last() != Some(&params) {
            points.push(params);
        }
    }
    let fault_of = |p: &str| points[p.parse::<usize>().unwrap()][faults_at].clone();
    let figure = dir.join("figU1.csv");
    let (x, s, mean, n) = (
        column(&figure, "x"),
        column(&figure, "series"),
        column(&figure, "mean"),
        column(&figure, "n"),
    );
    let table = rows(&figure);
    assert!(table.len() > 4, "{}", table.len());
    for r in &table {
        let values: Vec<f64> = rows(&series)
            .iter()
            .filter(|q| q[step] == r[x] && &q[robot] == "0" && fault_of(&q[point]) == r[s])
            .filter_map(|q| q[relative].parse().ok())
            .collect();
        assert_eq!(r[n].parse::<usize>().unwrap(), values.len(), "{r:?}");
        let want = values.iter().sum::<f64>() / values.len() as f64;
        let got: f64 = r[mean].parse().unwrap();
        assert!(
            (got - want).abs() < 1e-9 * want.abs().max(1.0),
            "{r:?}: {want}"
        );
    }
    assert!(table.iter().any(|r| &r[s] == "none") && table.iter().any(|r| &r[s] != "none"));
    let svg = fs::read_to_string(dir.join("figU1.svg")).unwrap();
    assert!(svg.contains("dashed red lines: the step each fault strikes"));
}

/// A crash leaves trials.csv cut mid-row and series.csv with the rows of trials that
/// trials.csv does not hold, the last cut short; --resume ends with the same bytes.
#[test]
fn a_crashed_series_resumes_to_the_same_bytes() {
    let whole = scratch("series-whole");
    ok(&sweep(&whole, &["--series-every", "500"]));
    let crashed = scratch("series-crashed");
    ok(&sweep(&crashed, &["--series-every", "500"]));
    let text = fs::read_to_string(crashed.join("trials.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut cut = lines[..=4].join("\n");
    cut.push('\n');
    cut.push_str(&lines[5][..lines[5].len() / 2]);
    fs::write(crashed.join("trials.csv"), cut).unwrap();
    let series = fs::read_to_string(crashed.join("series.csv")).unwrap();
    fs::write(crashed.join("series.csv"), &series[..series.len() * 2 / 3]).unwrap();
    for f in ["roc.csv", "figROC1.csv", "points.csv"] {
        fs::remove_file(crashed.join(f)).unwrap();
    }
    ok(&sweep(&crashed, &["--series-every", "500", "--resume"]));
    assert_eq!(tables(&whole), tables(&crashed));
}

/// A real kill part-way, then --resume: the same bytes as an uninterrupted run.
#[test]
fn a_killed_series_resumes_to_the_same_bytes() {
    let killed = scratch("series-killed");
    let (spec, k) = (spec(), killed.display().to_string());
    let args = [
        "sweep",
        "--spec",
        &spec,
        "--out",
        &k,
        "--quiet",
        "--threads",
        "1",
        "--trials",
        "30",
        "--series-every",
        "100",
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
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(
        child.try_wait().unwrap().is_none(),
        "the sweep was still running"
    );
    child.kill().unwrap();
    child.wait().unwrap();
    let mut resumed = args.to_vec();
    resumed.push("--resume");
    ok(&cooplearn(&resumed));
    let whole = scratch("series-unkilled");
    ok(&sweep(&whole, &["--trials", "30", "--series-every", "100"]));
    assert_eq!(tables(&whole), tables(&killed));
}

/// A folder is resumed only under the series it ran with; a series cannot be sharded;
/// each refusal names --series-every and leaves the folder as it was.
#[test]
fn a_series_is_resumed_only_as_it_was_run() {
    let dir = scratch("series-mismatch");
    ok(&sweep(&dir, &["--series-every", "100"]));
    let before = tables(&dir);
    for (flags, says) in [
        (
            &["--resume"][..],
            "its trials ran with --series-every 100, this run asks for no --series-every",
        ),
        (
            &["--resume", "--series-every", "200"][..],
            "this run asks for --series-every 200",
        ),
    ] {
        let o = sweep(&dir, flags);
        assert_eq!(o.status.code(), Some(1), "{flags:?}");
        let err = stderr(&o);
        assert!(err.contains(says), "{flags:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert_eq!(tables(&dir), before);
    }
    let plain = scratch("series-late");
    ok(&sweep(&plain, &[]));
    let o = sweep(&plain, &["--resume", "--series-every", "100"]);
    assert!(
        stderr(&o).contains("its trials ran with no --series-every"),
        "{}",
        stderr(&o)
    );
    assert!(!plain.join("series.csv").exists());
    for (flags, says) in [
        (
            &["--series-every", "100", "--shard", "1/2"][..],
            "--series-every",
        ),
        (&["--series-every", "0"][..], "--series-every"),
    ] {
        let out = scratch("series-bad");
        let o = sweep(&out, flags);
        assert_eq!(o.status.code(), Some(2), "{flags:?}");
        assert!(stderr(&o).contains(says), "{}", stderr(&o));
        assert!(fs::read_dir(&out).map_or(true, |mut d| d.next().is_none()));
    }
}

/// `--resume` with more trials per point keeps each trial's series where plan order puts
/// it: the same bytes as a sweep run with that many trials at once.
#[test]
fn more_trials_extend_the_series_in_plan_order() {
    let grown = scratch("series-grown");
    ok(&sweep(&grown, &["--trials", "2", "--series-every", "500"]));
    ok(&sweep(
        &grown,
        &["--trials", "3", "--series-every", "500", "--resume"],
    ));
    let whole = scratch("series-three");
    ok(&sweep(&whole, &["--trials", "3", "--series-every", "500"]));
    assert_eq!(tables(&whole), tables(&grown));
}
