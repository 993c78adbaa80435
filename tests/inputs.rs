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
    assert!(start.elapsed() < Duration::from_secs(20), "{args:?} took too long");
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
