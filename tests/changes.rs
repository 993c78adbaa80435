//! `run --changes FILE` and `testbed check --changes FILE` from the command line (issue 22 item 4, §2 and §5.1's changing world): bad input is one clear error naming the change, a changing world changes the mission, and a run without changes prints what it always did.

mod common;

use common::{cooplearn, ok, stderr, stdout};

const FIXTURES: &str = "tests/fixtures/changes";

fn fixture(name: &str) -> String {
    format!("{FIXTURES}/{name}")
}

/// Each bad changes file names the file or the change and key at fault, exits non-zero
/// and never panics.
#[test]
fn bad_changes_are_clear_errors() {
    let cases: [(&str, &str, i32); 5] = [
        (
            "off-grid.json",
            "error: --changes: changes[1].obstacle[0]: rectangle 90..99 runs past the \
             testbed's width 93",
            1,
        ),
        (
            "bury-cue.json",
            "error: --changes: changes[0].obstacle[0]: rectangle 0,6,2x1 covers cue \
             [B,blue] at (0, 6): a change cannot bury or remove a cue",
            1,
        ),
        (
            "step-zero.json",
            "error: --changes: changes[0].step: a change is at step 1 or later; the world \
             at step 0 is the testbed file",
            1,
        ),
        (
            "malformed.json",
            "malformed.json is not a list of changes {step, obstacle, free}: EOF while \
             parsing",
            2,
        ),
        (
            "missing.json",
            "cannot read tests/fixtures/changes/missing.json",
            2,
        ),
    ];
    for (file, says, code) in cases {
        let path = fixture(file);
        let o = cooplearn(&[
            "run",
            "--goals",
            "4",
            "--max-steps",
            "1000",
            "--changes",
            &path,
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{file}: {err}");
        assert!(err.contains(says), "{file}: {err}");
        assert!(!err.contains("panicked"), "{file}: {err}");
    }
    // A change past the step limit is refused by the limit's value.
    let o = cooplearn(&[
        "run",
        "--max-steps",
        "500",
        "--changes",
        &fixture("wall.json"),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("changes[0].step: step 10000 is past the mission's max_steps 500"),
        "{}",
        stderr(&o)
    );
    // `testbed check` checks every stage with the same messages.
    let o = cooplearn(&[
        "testbed",
        "check",
        "kirke1998",
        "--changes",
        &fixture("off-grid.json"),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("changes[1].obstacle[0]: rectangle 90..99"),
        "{}",
        stderr(&o)
    );
}

/// A change that cuts a cue off from every start cell is a warning, by `run` and by
/// `testbed check`, which also says what each stage holds.
#[test]
fn a_cue_cut_off_is_a_warning() {
    let cut = fixture("cut-off-cue.json");
    let o = cooplearn(&["testbed", "check", "kirke1998", "--changes", &cut]);
    ok(&o);
    let warning = "warning: --changes: changes[0] (step 100) leaves cue [B,blue] at (0, 6) \
                   with no free path from a start cell to a cell beside it";
    assert!(stderr(&o).contains(warning), "{}", stderr(&o));
    assert!(stdout(&o).ends_with("changes[0] at step 100: 2377 free cells, 632 obstacle cells\n"));
    let wall = cooplearn(&[
        "testbed",
        "check",
        "kirke1998",
        "--changes",
        &fixture("wall.json"),
    ]);
    ok(&wall);
    assert!(stderr(&wall).is_empty(), "{}", stderr(&wall));
    let o = cooplearn(&[
        "run",
        "--goals",
        "4",
        "--max-steps",
        "200",
        "--changes",
        &cut,
    ]);
    ok(&o);
    assert!(stderr(&o).contains(warning), "{}", stderr(&o));
}

/// A run in a changing world says so and is deterministic; the wall changes the mission;
/// a run without changes has no `changes` key.
#[test]
fn run_json_reports_its_changes() {
    let base = [
        "run", "--json", "--goals", "16", "--seed", "3", "--k", "0.5",
    ];
    let mut args = base.to_vec();
    let wall = fixture("wall.json");
    args.extend(["--max-steps", "200000", "--changes", &wall]);
    let a = cooplearn(&args);
    ok(&a);
    assert_eq!(stdout(&a), stdout(&cooplearn(&args)), "deterministic");
    let v: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    assert_eq!(v["config"]["changes"], "@10000+47,4,1x28");
    let mut plain = base.to_vec();
    plain.extend(["--max-steps", "200000"]);
    let p = cooplearn(&plain);
    ok(&p);
    let w: serde_json::Value = serde_json::from_slice(&p.stdout).unwrap();
    assert!(w["config"].get("changes").is_none());
    assert_eq!(w["seed"], v["seed"]);
    assert!(
        w["mission_time"].as_u64().unwrap() > 10_000,
        "the mission outlasts the change"
    );
    // On the thesis's testbed no route mismatches; through the wall, routes learnt
    // before it do.
    assert_eq!(w["mismatches"], 0);
    assert!(v["mismatches"].as_u64().unwrap() > 0, "{}", v["mismatches"]);
    assert_ne!(
        v["mission_time"], w["mission_time"],
        "the wall changes the mission"
    );
    // The text printout names the changes.
    let o = cooplearn(&["run", "--goals", "4", "--changes", &wall]);
    ok(&o);
    assert!(
        stdout(&o).contains(", the world changing @10000+47,4,1x28"),
        "{}",
        stdout(&o)
    );
}

/// A changing world is told in the trace, at the step before the one it holds from, and
/// the watch page is written (tests/watch.rs replays it in a browser).
#[test]
fn a_changing_world_is_told_in_the_trace_and_drawn_on_the_page() {
    let dir = common::scratch("changes-watch");
    let page = dir.join("page.html");
    let wall = fixture("wall.json");
    let o = cooplearn(&["watch", "--changes", &wall, "--out", page.to_str().unwrap()]);
    ok(&o);
    assert!(page.exists());
    let trace = dir.join("trace.jsonl");
    let o = cooplearn(&[
        "run",
        "--changes",
        &wall,
        "--trace",
        trace.to_str().unwrap(),
    ]);
    ok(&o);
    let changes: Vec<serde_json::Value> = std::fs::read_to_string(&trace)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
        .filter(|e| e["kind"] == "change")
        .collect();
    assert_eq!(changes.len(), 1, "one change");
    assert_eq!(
        changes[0]["step"], 9_999,
        "told before step 10,000's actions"
    );
    assert_eq!(changes[0]["stage"], 1);
}
