//! `report` through the binary: on a folder that `reproduce` did not write, and with a claims file of the user's.

use std::fs;

mod common;
use common::{cooplearn, ok, scratch, stderr};

/// A sweep-k folder with 2 trials per point.
fn sweep_k(name: &str) -> common::Scratch {
    let out = scratch(name);
    let o = out.display().to_string();
    ok(&cooplearn(&[
        "sweep-k", "--trials", "2", "--quiet", "--out", &o,
    ]));
    out
}

#[test]
fn a_sweep_folder_is_reported_for_what_it_holds() {
    let out = sweep_k("report-sweep-k");
    let o = out.display().to_string();
    ok(&cooplearn(&["report", &o]));
    let report = fs::read_to_string(out.join("REPORT.md")).unwrap();
    for part in [
        "`cooplearn report` wrote it from a folder of the run `sweep-k` (Experiment 2: the \
         effects of altering k (§4.2.1)), and every number in it comes from the `trials.csv` \
         file of this folder.\n",
        "**Run:** 20 trials (10 configurations × 2 trials per point), base seed 1998,",
        "Of the 35 claims of `experiments/claims.json`, 10 have the trials they need in this \
         folder.",
        "Not scored, as this folder lacks trials they need: claims 1, 2, 8 (1 of its 8 \
         checks), 9 (2 of its 14 checks),",
        "This folder holds the run `sweep-k`, seed 1998, 2 trials per point",
    ] {
        assert!(report.contains(part), "{part}\nnot in\n{report}");
    }
    for absent in [
        "`cooplearn reproduce` wrote it",
        "runs beyond the thesis",
        "subfolders",
        "cargo run --release -- reproduce",
        "## Co-operation policies",
    ] {
        assert!(!report.contains(absent), "{absent} in\n{report}");
    }
    // Only the claims of Experiment 2 are scored: every claim section is one of them.
    let scored: Vec<&str> = report
        .lines()
        .filter_map(|l| l.strip_prefix("### Claim "))
        .map(|l| l.split(' ').next().unwrap())
        .collect();
    assert_eq!(
        scored,
        ["3", "4", "5", "6", "7", "18", "19", "20", "21", "22"]
    );
}

#[test]
fn a_claims_file_of_ones_own_is_scored_and_a_bad_one_named() {
    let out = sweep_k("report-claims");
    let o = out.display().to_string();
    let mine = out.join("mine.json");
    fs::write(
        &mine,
        r#"{"base": {"robots": 15, "goals": 56, "k": "inf"}, "claims": [
        {"id": 7, "experiment": 2, "section": "mine", "summary": "k = 0 raises mission time.",
         "quote": "k = 0 raises mission time", "confidence": 0.9,
         "tests": [{"metric": "mission_time", "expect": "rise", "at": {"k": [0]}}]}]}"#,
    )
    .unwrap();
    let m = mine.display().to_string();
    ok(&cooplearn(&["report", &o, "--claims", &m]));
    let report = fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(
        report.contains(&format!(
            "Of the 1 claim of `{m}`, 1 has the trials it needs in this folder."
        )),
        "{report}"
    );
    assert!(report.contains("### Claim 7 (§mine): k = 0 raises mission time."));
    assert!(!report.contains("## How the claims were chosen"));

    // A bad file: one line naming the key, a failure, and the report left as it was.
    fs::write(
        &mine,
        fs::read_to_string(&mine)
            .unwrap()
            .replace("\"rise\"", "\"rises\""),
    )
    .unwrap();
    let r = cooplearn(&["report", &o, "--claims", &m]);
    assert_eq!(r.status.code(), Some(1));
    assert_eq!(
        stderr(&r),
        format!(
            "error: {m}: claims[0].tests[0].expect: unknown expectation 'rises'; expected one \
             of: rise, fall, no change, no rise, rise of at least, grows, rise only at\n"
        )
    );
    assert_eq!(fs::read_to_string(out.join("REPORT.md")).unwrap(), report);
    let missing = out.join("nothing.json").display().to_string();
    let r = cooplearn(&["report", &o, "--claims", &missing]);
    assert_eq!(r.status.code(), Some(1));
    assert!(
        stderr(&r).starts_with(&format!("error: {missing}: ")),
        "{}",
        stderr(&r)
    );
}

/// `--readings DIR` ends the report with that search's section, naming the folder; a
/// folder without one is refused before anything is written, and no folder is looked
/// for unasked.
#[test]
fn a_readings_section_is_included_only_from_the_folder_named() {
    let root = sweep_k("report-readings");
    let out = root.join("reproduce");
    fs::create_dir_all(&out).unwrap();
    for f in ["manifest.json", "trials.csv"] {
        fs::rename(root.join(f), out.join(f)).unwrap();
    }
    let o = out.display().to_string();
    let search = root.join("search");
    fs::create_dir_all(&search).unwrap();
    let s = search.display().to_string();
    let refused = cooplearn(&["report", &o, "--readings", &s]);
    assert!(!refused.status.success());
    assert_eq!(
        stderr(&refused),
        format!(
            "error: --readings {s}: holds no READINGS.md (run `cooplearn readings --out {s}` \
             to the end first)\n"
        )
    );
    assert!(!out.join("REPORT.md").exists(), "nothing written");
    fs::write(
        search.join("READINGS.md"),
        "## Which reading reproduces the thesis?\n\nThe search's words.\n",
    )
    .unwrap();
    // A search beside the folder is not taken unasked.
    let beside = root.join("readings");
    fs::create_dir_all(&beside).unwrap();
    fs::write(beside.join("READINGS.md"), "## Not this one\n").unwrap();
    ok(&cooplearn(&["report", &o]));
    let report = fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(!report.contains("Which reading") && !report.contains("Not this one"));
    ok(&cooplearn(&["report", &o, "--readings", &s]));
    let report = fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(
        report.ends_with(&format!(
            "\n## Which reading reproduces the thesis?\n\nFrom the readings search in `{s}` \
             (its READINGS.md).\n\nThe search's words.\n"
        )),
        "{report}"
    );
}

/// A folder run under another reading (overheard credit, counter prior 1) is scored
/// under it: a claim's unnamed parameters take the folder's values, so the claims of
/// Experiment 2 have their trials, where under the literal reading they would have none.
#[test]
fn a_folder_of_another_reading_is_scored_under_it() {
    let dir = scratch("report-overheard");
    let spec = fs::read_to_string(common::manifest_dir().join("experiments/sweep-k.json"))
        .unwrap()
        .replace(
            r#""max_steps": 2000000 }"#,
            r#""max_steps": 2000000, "credit": "overheard", "counter_prior": 1 }"#,
        );
    assert!(spec.contains("overheard"));
    let spec_path = dir.join("overheard.json");
    fs::write(&spec_path, spec).unwrap();
    let out = dir.join("run");
    ok(&cooplearn(&[
        "sweep",
        "--spec",
        spec_path.to_str().unwrap(),
        "--trials",
        "2",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]));
    ok(&cooplearn(&["report", out.to_str().unwrap()]));
    let report = fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(
        report.contains("Of the 35 claims of `experiments/claims.json`, 10 have the trials they need in this folder."),
        "{report}"
    );
    let scored: Vec<&str> = report
        .lines()
        .filter_map(|l| l.strip_prefix("### Claim "))
        .map(|l| l.split(' ').next().unwrap())
        .collect();
    assert_eq!(
        scored,
        ["3", "4", "5", "6", "7", "18", "19", "20", "21", "22"]
    );
}

/// After a kill and `--resume`, REPORT.md's run line gives the wall time summed over
/// every invocation, as the manifest does, not only the resumed one's (issue 21 item 7).
#[test]
fn the_run_line_sums_the_wall_time_of_every_invocation() {
    let out = sweep_k("report-resumed");
    let o = out.display().to_string();
    // A kill after 19 of the 20 trials, the first invocation having taken 1000 s.
    let trials = out.join("trials.csv");
    let text = fs::read_to_string(&trials).unwrap();
    let kept: Vec<&str> = text.lines().take(20).collect();
    fs::write(&trials, kept.join("\n") + "\n").unwrap();
    let path = out.join("manifest.json");
    let mut m: serde_json::Value = serde_json::from_slice(&fs::read(&path).unwrap()).unwrap();
    m["wall_seconds"] = serde_json::json!(1000.0);
    m["complete"] = serde_json::json!(false);
    m["trials_done"] = serde_json::json!(19);
    fs::write(&path, serde_json::to_vec_pretty(&m).unwrap()).unwrap();
    let resumed = cooplearn(&[
        "sweep-k", "--trials", "2", "--quiet", "--resume", "--out", &o,
    ]);
    ok(&resumed);
    let m: serde_json::Value = serde_json::from_slice(&fs::read(&path).unwrap()).unwrap();
    let total = m["wall_seconds"].as_f64().unwrap();
    assert!(total >= 1000.0, "the manifest sums: {total}");
    ok(&cooplearn(&["report", &o]));
    let report = fs::read_to_string(out.join("REPORT.md")).unwrap();
    let line = report.lines().find(|l| l.starts_with("**Run:**")).unwrap();
    assert!(
        line.contains(&format!(" threads, {total:.1} s")),
        "{total:.1} s in {line}"
    );
}
