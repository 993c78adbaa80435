//! Result folders that carry what made them: a folder reruns from itself byte for byte,
//! its rows replay to themselves (and an edited row does not), `verify` audits a
//! sample, and `reproduce --shard` plus `merge` gives what one `reproduce` gives.

use std::fs;
use std::path::{Path, PathBuf};

mod common;
use common::{
    cooplearn, files, manifest_dir, ok, run_small, same_files, scratch, stderr, stdout,
    SMALL_REPRODUCE,
};

fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&fs::read(dir.join("manifest.json")).unwrap()).unwrap()
}

/// A testbed of the user's own: the thesis's with a comment of its own, so its hash
/// is not a built-in's.
fn custom_testbed(dir: &Path) -> PathBuf {
    let text = fs::read_to_string(manifest_dir().join("testbeds/kirke1998.txt")).unwrap();
    let path = dir.join("mine.txt");
    fs::write(&path, format!("; a testbed of my own\n{text}")).unwrap();
    path
}

#[test]
fn a_folder_made_on_a_custom_testbed_reruns_from_itself() {
    let dir = scratch("rerun");
    let testbed = custom_testbed(&dir);
    let first = dir.join("first");
    ok(&run_small(
        &first,
        &["--testbed", testbed.to_str().unwrap()],
    ));
    // The folder keeps the spec and the testbed's text beside its hash.
    let m = manifest(&first);
    let hash = m["testbeds"][0]["hash"].as_str().unwrap().to_string();
    let kept = first.join(format!("testbeds/{hash}.txt"));
    assert_eq!(fs::read(&kept).unwrap(), fs::read(&testbed).unwrap());
    let spec: serde_json::Value =
        serde_json::from_slice(&fs::read(first.join("spec.json")).unwrap()).unwrap();
    assert_eq!(spec, m["plan"]);
    // With the testbed file gone, the folder alone reruns to the same bytes.
    fs::remove_file(&testbed).unwrap();
    let again = dir.join("again");
    ok(&cooplearn(&[
        "sweep",
        "--rerun",
        first.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
        "--quiet",
    ]));
    same_files(&files(&first, &[]), &files(&again, &[]));
    assert_eq!(manifest(&again)["fingerprint"], m["fingerprint"]);
    // A testbed edited after the run is refused, naming the file.
    fs::write(&kept, "; edited\n").unwrap();
    let o = cooplearn(&[
        "sweep",
        "--rerun",
        first.to_str().unwrap(),
        "--out",
        dir.join("third").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains(&format!("testbeds/{hash}.txt")),
        "{}",
        stderr(&o)
    );
    assert!(!dir.join("third").exists(), "nothing written");
}

/// An edited spec.json is refused by --rerun, naming the file and what each plan is: it
/// would rerun as the folder's what the folder never ran.
#[test]
fn a_rerun_refuses_an_edited_spec() {
    let dir = scratch("rerun-edited");
    let first = dir.join("first");
    ok(&run_small(&first, &[]));
    let spec_path = first.join("spec.json");
    let mut spec: serde_json::Value =
        serde_json::from_slice(&fs::read(&spec_path).unwrap()).unwrap();
    let trials = spec["trials"].as_u64().unwrap();
    spec["trials"] = serde_json::json!(trials + 1);
    fs::write(&spec_path, serde_json::to_string_pretty(&spec).unwrap()).unwrap();
    let again = dir.join("again");
    let o = cooplearn(&[
        "sweep",
        "--rerun",
        first.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.starts_with(&format!(
            "error: {}: not the plan this folder's trials ran: it has ",
            spec_path.display()
        )) && err.contains(&format!(" x {} trials, seed ", trials + 1))
            && err.contains(&format!(" x {trials} trials, seed ")),
        "{err}"
    );
    assert!(!again.exists(), "nothing written");
}

/// Row `n` (1-based) of a trials.csv with `field` replaced by `value`.
fn edit_row(path: &Path, n: usize, field: &str, value: &str) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let col = lines[0].split(',').position(|c| c == field).unwrap();
    let mut cells: Vec<String> = lines[n].split(',').map(str::to_string).collect();
    cells[col] = value.to_string();
    lines[n] = cells.join(",");
    fs::write(path, lines.join("\n") + "\n").unwrap();
}

#[test]
fn replay_reruns_a_row_and_names_what_differs() {
    let dir = scratch("replay");
    ok(&run_small(&dir, &[]));
    let d = dir.to_str().unwrap();
    let o = cooplearn(&["replay", d, "--row", "3", "--json"]);
    ok(&o);
    let got: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    // What `run` prints for the same configuration and seed.
    let c = &got["config"];
    let args = vec![
        "run".to_string(),
        "--json".to_string(),
        "--robots".to_string(),
        c["robots"].to_string(),
        "--goals".to_string(),
        c["goals"].to_string(),
        "--k".to_string(),
        c["k"].as_str().map_or(c["k"].to_string(), str::to_string),
        "--max-steps".to_string(),
        c["max_steps"].to_string(),
        "--seed".to_string(),
        got["seed"].to_string(),
    ];
    // The small sweep shares at every point; `k` is a number or "inf".
    assert_eq!(c["sharing"], true);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = cooplearn(&args);
    ok(&run);
    assert_eq!(stdout(&run), stdout(&o));
    // Text, as `run` prints it.
    let text = cooplearn(&["replay", d, "--row", "3"]);
    ok(&text);
    assert!(stdout(&text).contains("mission time:"), "{}", stdout(&text));
    assert!(
        stdout(&text).ends_with("\nrow 3 agrees: every measure the same\n"),
        "{}",
        stdout(&text)
    );
    // An edited measure fails the replay, naming the field and both values.
    let trials = dir.join("trials.csv");
    edit_row(&trials, 3, "robot_steps", "12345");
    let o = cooplearn(&["replay", d, "--row", "3"]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains("row 3") && err.contains("robot_steps: 12345 in the row"),
        "{err}"
    );
    // Rows that are not there.
    for bad in ["0", "13"] {
        let o = cooplearn(&["replay", d, "--row", bad]);
        assert!(!o.status.success());
        assert!(
            stderr(&o).contains("--row: trials.csv has 12 rows"),
            "{}",
            stderr(&o)
        );
    }
}

#[test]
fn verify_audits_a_sample_and_fails_on_an_edited_row() {
    let dir = scratch("verify");
    ok(&run_small(&dir, &[]));
    let d = dir.to_str().unwrap();
    let o = cooplearn(&["verify", d, "--sample", "4"]);
    ok(&o);
    assert!(
        stdout(&o).contains("4 of 4 sampled rows agree"),
        "{}",
        stdout(&o)
    );
    edit_row(&dir.join("trials.csv"), 5, "rgc", "999999");
    let o = cooplearn(&["verify", d, "--sample", "12"]);
    assert!(!o.status.success());
    assert!(
        stdout(&o).contains("11 of 12 sampled rows agree"),
        "{}",
        stdout(&o)
    );
    assert!(stderr(&o).contains("row 5: rgc"), "{}", stderr(&o));
    // Without --sample a folder this small is checked whole, the edited row with it.
    let rows = fs::read_to_string(dir.join("trials.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    let o = cooplearn(&["verify", d]);
    assert!(!o.status.success());
    assert!(
        stdout(&o).contains(&format!(
            "{} of {rows} sampled rows agree with their replay (every row)",
            rows - 1
        )),
        "{}",
        stdout(&o)
    );
    // A sample of no rows would check nothing and say all is well.
    let o = cooplearn(&["verify", d, "--sample", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("invalid value '0' for '--sample <K>'"),
        "{}",
        stderr(&o)
    );
}

/// REPORT.md without its run line, whose wall time and thread count are the run's own.
fn report(dir: &Path) -> String {
    fs::read_to_string(dir.join("REPORT.md"))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("**Run:**"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn reproduce_shards_merge_into_what_one_reproduce_writes() {
    let dir = scratch("reproduce-shards");
    let whole = dir.join("whole");
    let mut args = vec!["reproduce", "--out", whole.to_str().unwrap()];
    args.extend(SMALL_REPRODUCE);
    ok(&cooplearn(&args));
    let shards: Vec<PathBuf> = (1..=2).map(|i| dir.join(format!("shard{i}"))).collect();
    for (i, s) in shards.iter().enumerate() {
        let shard = format!("{}/2", i + 1);
        let mut args = vec!["reproduce", "--shard", &shard, "--out", s.to_str().unwrap()];
        args.extend(SMALL_REPRODUCE);
        ok(&cooplearn(&args));
        assert!(!s.join("REPORT.md").exists(), "a shard has no report");
    }
    let merged = dir.join("merged");
    ok(&cooplearn(&[
        "merge",
        "--out",
        merged.to_str().unwrap(),
        shards[1].to_str().unwrap(),
        shards[0].to_str().unwrap(),
    ]));
    same_files(
        &files(&whole, &["REPORT.md"]),
        &files(&merged, &["REPORT.md"]),
    );
    assert_eq!(report(&whole), report(&merged));
    for sub in ["recheck", "policies", "sensitivity", "large-teams"] {
        assert_eq!(
            manifest(&whole.join(sub))["fingerprint"],
            manifest(&merged.join(sub))["fingerprint"]
        );
    }
}
