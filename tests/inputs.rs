//! Every input read within bounds (issue 21 item 3): a spec, a claims file and the rows
//! of `trials.csv` are refused as soon as a limit is passed, naming the file and the
//! limit, so `/dev/zero` fails in milliseconds rather than filling memory.

mod common;

use std::time::{Duration, Instant};

use common::{cooplearn, scratch, stderr};

/// Runs `args`, which must fail within a few seconds with exactly `message`.
fn fails_fast(args: &[&str], message: &str) {
    let start = Instant::now();
    let o = cooplearn(args);
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{args:?} took too long"
    );
    assert_eq!(o.status.code(), Some(1), "{args:?}");
    assert_eq!(stderr(&o), message, "{args:?}");
}

#[test]
fn a_spec_without_end_is_refused_naming_the_limit() {
    fails_fast(
        &["sweep", "--spec", "/dev/zero"],
        "error: /dev/zero: larger than 1 MiB, the most a spec file may be\n",
    );
}

#[test]
fn a_claims_file_without_end_is_refused_naming_the_limit() {
    let dir = scratch("claims-zero");
    let dir = dir.display().to_string();
    fails_fast(
        &["report", &dir, "--claims", "/dev/zero"],
        "error: /dev/zero: larger than 1 MiB, the most a claims file may be\n",
    );
}

#[test]
fn a_large_regular_spec_is_refused_before_it_is_read() {
    let dir = scratch("big-spec");
    let path = dir.join("big.json");
    let file = std::fs::File::create(&path).unwrap();
    file.set_len(2 << 20).unwrap();
    let shown = path.display().to_string();
    fails_fast(
        &["sweep", "--spec", &shown],
        &format!("error: {shown}: larger than 1 MiB, the most a spec file may be\n"),
    );
}

/// A claims file that is not a JSON object is named as such, not by serde's "invalid
/// length 0, expected struct RawFile with 5 elements".
#[test]
fn a_claims_file_that_is_not_an_object_says_so() {
    let dir = scratch("claims-array");
    let path = dir.join("claims.json");
    std::fs::write(&path, "\n  []\n").unwrap();
    let shown = path.display().to_string();
    fails_fast(
        &["report", &dir.display().to_string(), "--claims", &shown],
        &format!(
            "error: {shown}:2:3: a claims file must be a JSON object ({{\"claims\": [...], \
             ...}}), not an array\n"
        ),
    );
}

/// A bad `--testbed` is the flag's fault: reported under `--testbed`, not under a
/// built-in spec's path and key the user never wrote.
#[test]
fn a_bad_testbed_flag_is_reported_as_the_flags() {
    let dir = scratch("testbed-flag");
    let out = dir.join("out").display().to_string();
    fails_fast(
        &["sweep-k", "--testbed", "/dev/zero", "--out", &out],
        "error: --testbed: /dev/zero:1: line longer than 32768 bytes: no testbed line is (a \
         map row has at most 4096 cells)\n",
    );
}
