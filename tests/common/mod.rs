//! Helpers the integration tests share: running the binary, scratch folders, the small
//! fixed-seed sweep.
#![allow(dead_code)] // each test file uses its own subset

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `cooplearn` binary with `args`.
pub fn cooplearn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cooplearn"))
        .args(args)
        .output()
        .expect("the binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

/// Asserts the run succeeded, showing its output if not.
pub fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

pub fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh, empty scratch folder for one test, removed with everything in it when the
/// test drops it; it reads as the folder's path.
#[derive(Debug)]
pub struct Scratch(tempfile::TempDir);

impl std::ops::Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}

/// A [`Scratch`] folder whose name starts with `cooplearn-test-{name}-`.
pub fn scratch(name: &str) -> Scratch {
    let dir = tempfile::Builder::new()
        .prefix(&format!("cooplearn-test-{name}-"))
        .tempdir()
        .expect("a scratch folder in the temporary folder");
    Scratch(dir)
}

/// Compares `actual` with the golden file `tests/golden/{name}`, or writes it there when
/// COOPLEARN_BLESS is set: a deliberate model change updates the golden files in the same
/// commit, saying why.
pub fn check_golden(name: &str, actual: &[u8]) {
    let path = manifest_dir().join("tests/golden").join(name);
    if std::env::var_os("COOPLEARN_BLESS").is_some() {
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(&path, actual).unwrap();
        return;
    }
    let expected = fs::read(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (run with COOPLEARN_BLESS=1 to create it)",
            path.display()
        )
    });
    assert!(
        expected == actual,
        "output differs from {}; if the model changed on purpose, rerun with COOPLEARN_BLESS=1 \
         and say why in the commit\n--- expected\n{}\n--- actual\n{}",
        path.display(),
        String::from_utf8_lossy(&expected),
        String::from_utf8_lossy(actual)
    );
}

/// Every Rust file under `dir`, in a stable order.
pub fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            out.extend(rust_files(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out
}

/// The small fixed-seed sweep of `tests/fixtures/specs/small.json`.
pub fn small_spec() -> String {
    manifest_dir()
        .join("tests/fixtures/specs/small.json")
        .display()
        .to_string()
}

/// Runs the small sweep into `out`, quietly, with `extra` flags.
pub fn run_small(out: &Path, extra: &[&str]) -> Output {
    let spec = small_spec();
    let out = out.display().to_string();
    let mut args = vec![
        "sweep",
        "--spec",
        spec.as_str(),
        "--out",
        out.as_str(),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    cooplearn(&args)
}

/// `readings` at 2 trials per point, missions cut at 20,000 steps and one screened
/// reading confirmed: the whole search in seconds (nearly every trial censored, so this
/// pins the pipeline, not the science).
pub const SMALL_READINGS: [&str; 7] = [
    "--trials",
    "2",
    "--max-steps",
    "20000",
    "--confirm",
    "1",
    "--quiet",
];

/// The options that keep `reproduce` small enough for a test: one trial per point, and
/// the stages beyond the thesis at one or two.
pub const SMALL_REPRODUCE: [&str; 13] = [
    "--trials",
    "1",
    "--recheck-trials",
    "2",
    "--policy-trials",
    "1",
    "--sensitivity-trials",
    "1",
    "--large-team-trials",
    "1",
    "--malfunction-trials",
    "1",
    "--quiet",
];

/// Every file under `dir` but its manifests (whose wall times and thread counts are
/// the run's own) and the folders `skip` names, by path, byte for byte.
pub fn files(dir: &Path, skip: &[&str]) -> Vec<(PathBuf, Vec<u8>)> {
    fn walk(root: &Path, dir: &Path, skip: &[&str], all: &mut Vec<(PathBuf, Vec<u8>)>) {
        for e in fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(root).unwrap().to_path_buf();
            if skip.iter().any(|s| rel == Path::new(s)) {
                continue;
            }
            if p.is_dir() {
                walk(root, &p, skip, all);
            } else if p.file_name().unwrap() != "manifest.json" {
                all.push((rel, fs::read(&p).unwrap()));
            }
        }
    }
    let mut all = Vec::new();
    walk(dir, dir, skip, &mut all);
    all.sort();
    all
}

pub fn names(files: &[(PathBuf, Vec<u8>)]) -> Vec<String> {
    files.iter().map(|(p, _)| p.display().to_string()).collect()
}

/// Asserts two folders hold the same files with the same bytes, naming any that differ.
pub fn same_files(a: &[(PathBuf, Vec<u8>)], b: &[(PathBuf, Vec<u8>)]) {
    assert_eq!(names(a), names(b));
    for ((p, x), (_, y)) in a.iter().zip(b) {
        assert!(x == y, "{} differs", p.display());
    }
}

pub mod slurm;
pub mod tools;
