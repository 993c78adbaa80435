//! `run --fault`, `--alarm` and `--downgrade` from the command line (issue 22, §5.2): bad input is one clear error, a run without them prints what it always did.

mod common;

use common::{cooplearn, ok, stderr, stdout};

/// Each bad fault, alarm or downgrade names the input, exits non-zero and never panics.
#[test]
fn bad_faults_are_clear_errors() {
    let cases: [(&[&str], &str, i32); 8] = [
        (
            &["--fault", "99:slow-motor"],
            "robot 99 is not in a team of 15",
            1,
        ),
        (
            &["--robots", "3", "--fault", "3:broken-motor"],
            "not in a team of 3",
            1,
        ),
        (&["--fault", "1:slow"], "'slow' is not a fault kind", 2),
        (
            &["--fault", "1:slow-motor:1.5"],
            "severity 1.5 is not between 0 and 1",
            2,
        ),
        (&["--fault", "1:slow-motor:-1"], "not between 0 and 1", 2),
        (
            &["--fault", "one:slow-motor"],
            "'one' is not a robot number",
            2,
        ),
        (
            &["--fault", "1:slow-motor@later"],
            "'later' is not a step",
            2,
        ),
        (&["--alarm", "-0.5"], "'-0.5' is not a relative utility", 2),
    ];
    for (flags, says, code) in cases {
        let mut args = vec!["run", "--goals", "4", "--max-steps", "10"];
        args.extend_from_slice(flags);
        let o = cooplearn(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        let given = flags.last().unwrap();
        assert!(
            err.contains(given.trim_start_matches('-')),
            "{args:?} names its input: {err}"
        );
    }
    let o = cooplearn(&["run", "--alarm", "0.5", "--alarm-window", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--alarm-window"), "{}", stderr(&o));
}

/// A run with a fault reports it, its alarms and its detection; the same seed gives the
/// same output twice; a run without one has none of those keys.
#[test]
fn run_json_reports_faults_and_alarms() {
    let args = [
        "run",
        "--json",
        "--goals",
        "16",
        "--seed",
        "7",
        "--k",
        "0.5",
        "--max-steps",
        "30000",
        "--fault",
        "3:broken-motor@5000",
        "--alarm",
        "0.3",
        "--downgrade",
        "1",
    ];
    let a = cooplearn(&args);
    ok(&a);
    assert_eq!(stdout(&a), stdout(&cooplearn(&args)), "deterministic");
    let v: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    assert_eq!(v["faulty_robots"], 1);
    assert_eq!(v["config"]["faults"], "3:broken-motor:1@5000");
    assert_eq!(v["config"]["downgrade"], 1);
    let alarms = v["alarm_log"].as_array().unwrap();
    assert_eq!(v["alarms"].as_u64().unwrap() as usize, alarms.len());
    let detected = v["detection_step"]
        .as_u64()
        .expect("the broken robot is alarmed");
    assert_eq!(v["detection_delay"].as_u64(), Some(detected - 5000));
    let plain = cooplearn(&[
        "run",
        "--json",
        "--goals",
        "16",
        "--seed",
        "7",
        "--max-steps",
        "300",
    ]);
    ok(&plain);
    let v: serde_json::Value = serde_json::from_slice(&plain.stdout).unwrap();
    for key in ["faulty_robots", "alarms", "alarm_log", "detection_step"] {
        assert!(v.get(key).is_none(), "{key}");
    }
    assert!(v["config"].get("faults").is_none());
}

/// A sweep whose spec names faults has their columns in `trials.csv`, one row per
/// trial with the fault as written; a fault on a robot the team lacks is refused by the
/// spec's key.
#[test]
fn a_sweep_with_faults_has_their_columns() {
    let dir = common::scratch("fault-sweep");
    let spec = dir.join("faulty.json");
    std::fs::write(
        &spec,
        r#"{"name": "faulty", "trials": 2,
            "base": {"robots": 3, "goals": 4, "k": 0.5, "max_steps": 20000, "alarm": 0.5,
                     "alarm_warmup": 1000},
            "axes": {"faults": [[], [{"robot": 1, "kind": "broken-motor", "from": 2000}]]}}"#,
    )
    .unwrap();
    let out = dir.join("out");
    let o = cooplearn(&[
        "sweep",
        "--spec",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    ok(&o);
    let mut rows = csv::Reader::from_path(out.join("trials.csv")).unwrap();
    let header = rows.headers().unwrap().clone();
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = rows.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4);
    let faults: Vec<&str> = rows.iter().map(|r| &r[at("faults")]).collect();
    assert_eq!(
        faults,
        [
            "none",
            "none",
            "1:broken-motor:1@2000",
            "1:broken-motor:1@2000"
        ]
    );
    for r in &rows[2..] {
        assert_eq!(&r[at("faulty_robots")], "1");
        assert_eq!(&r[at("censored")], "true", "a broken robot never finishes");
    }
    for r in &rows[..2] {
        assert_eq!(&r[at("faulty_robots")], "0");
        assert_eq!(&r[at("detection_step")], "");
    }
    // The same seeds with and without the fault: faults draw no seed of their own.
    assert_eq!(&rows[0][at("seed")], &rows[2][at("seed")]);
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        r#"{"name": "bad", "base": {"robots": 3, "faults": [{"robot": 3, "kind": "slow-motor"}]}}"#,
    )
    .unwrap();
    let o = cooplearn(&[
        "sweep",
        "--spec",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("base.faults[0]") && err.contains("robot 3 is not in a team of 3"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}
