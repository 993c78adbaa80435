//! The outside tools some tests need (headless Chromium, a Slurm cluster), looked for one way by the build script, which builds those tests ignored where a tool is missing, and by the tests themselves, which fail if they run without it.
//!
//! src/build.rs includes this file (`#[path]`), so the two can never disagree on what
//! "missing" means. Under CI (`CI` set) the build script ignores nothing: CI installs
//! the tools, and a test that finds one missing fails.

use std::path::{Path, PathBuf};

/// Debian's headless Chromium, which the browser tests of the watch page drive.
pub const CHROMIUM: &str = "/usr/bin/chromium";

/// Set (to anything), the build script and the tests take Chromium to be missing: a way
/// to see the ignore (and, under CI, the failure) on a machine that has it.
pub const ASSUME_NO_CHROMIUM: &str = "COOPLEARN_ASSUME_NO_CHROMIUM";

/// The same for Slurm.
pub const ASSUME_NO_SLURM: &str = "COOPLEARN_ASSUME_NO_SLURM";

/// How to get Chromium, for the messages.
pub const CHROMIUM_HOW: &str =
    "install Debian's chromium (apt-get install -y chromium), as .ci/run does";

/// How to get the Slurm tests to run, for the messages.
pub const SLURM_HOW: &str =
    "install Debian's slurm-wlm and munge (apt-get install slurm-wlm munge) \
                             and run `cargo test --test slurm` as root, as .ci/run does";

/// The programs the private Slurm cluster of tests/common/slurm.rs starts and talks to.
pub const SLURM_PROGRAMS: [&str; 4] = ["sbatch", "munged", "slurmctld", "slurmd"];

/// Whether this is CI, where a test must run or fail, never be skipped.
pub fn under_ci() -> bool {
    std::env::var_os("CI").is_some()
}

/// The folders a program is looked for in: the PATH, then the sbin folders a non-login
/// root shell may leave off it (where Debian puts Slurm's daemons).
pub fn search_path() -> Vec<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain(["/usr/sbin", "/usr/local/sbin", "/sbin"].map(PathBuf::from))
        .collect()
}

/// The path of `program` in [`search_path`].
pub fn find(program: &str) -> Option<PathBuf> {
    search_path()
        .into_iter()
        .map(|d| d.join(program))
        .find(|p| p.is_file())
}

pub fn is_root() -> bool {
    std::fs::read_to_string("/proc/self/status").is_ok_and(|s| {
        s.lines()
            .find(|l| l.starts_with("Uid:"))
            .and_then(|l| l.split_whitespace().nth(1).map(|uid| uid == "0"))
            .unwrap_or(false)
    })
}

/// Why the browser tests cannot run here, or `None` if they can.
pub fn chromium_missing() -> Option<String> {
    if std::env::var_os(ASSUME_NO_CHROMIUM).is_some() {
        return Some(format!("{ASSUME_NO_CHROMIUM} is set"));
    }
    (!Path::new(CHROMIUM).is_file()).then(|| format!("{CHROMIUM} is not installed"))
}

/// Why the Slurm tests cannot run here, or `None` if they can.
pub fn slurm_missing() -> Option<String> {
    if std::env::var_os(ASSUME_NO_SLURM).is_some() {
        return Some(format!("{ASSUME_NO_SLURM} is set"));
    }
    if !is_root() {
        return Some("it starts Slurm's daemons, which needs root".to_string());
    }
    SLURM_PROGRAMS
        .iter()
        .find(|p| find(p).is_none())
        .map(|p| format!("{p} is not installed"))
}
