//! Build script: records the git commit the program is built from, for result manifests, and marks the tests whose outside tool this machine lacks, so cargo reports them ignored.

use std::path::PathBuf;
use std::process::Command;

// The tests' own notion of a missing tool (tests/common/tools.rs), so the build and the
// test never disagree on it.
#[allow(dead_code)]
#[path = "../tests/common/tools.rs"]
mod tools;

fn main() {
    tested_tools();
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    if let Some(commit) = git(&["rev-parse", "HEAD"]) {
        let dirty =
            git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
        let suffix = if dirty { "-dirty" } else { "" };
        println!("cargo:rustc-env=COOPLEARN_GIT_COMMIT={commit}{suffix}");
    }
    // Rebuild when the checked-out commit moves.
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        println!("cargo:rerun-if-changed={dir}/HEAD");
        // The branch's ref where git keeps it: in a worktree that is the main checkout's
        // git folder, and a packed ref lives in packed-refs. A watched file that does
        // not exist would rerun this script, and rebuild the crate, on every build.
        if let Some(head) = git(&["symbolic-ref", "-q", "HEAD"]) {
            for path in [head.as_str(), "packed-refs"] {
                if let Some(file) = git(&["rev-parse", "--git-path", path]) {
                    if PathBuf::from(&file).exists() {
                        println!("cargo:rerun-if-changed={file}");
                    }
                }
            }
        }
        println!("cargo:rerun-if-changed={dir}/index");
    }
    // And when the sources do, so that a build from edited files says "-dirty".
    for dir in ["src", "experiments", "testbeds", "Cargo.toml"] {
        println!("cargo:rerun-if-changed={dir}");
    }
}

/// `cfg(no_chromium)` and `cfg(no_slurm)` where the browser tests (tests/watch.rs) or the
/// Slurm tests (tests/slurm.rs) cannot run: they are built `#[ignore]`d with the reason,
/// so cargo's summary counts them as ignored, never as passed. Under CI neither is set:
/// there the tests run, and one whose tool is missing fails.
fn tested_tools() {
    println!("cargo::rustc-check-cfg=cfg(no_chromium, no_slurm)");
    for var in [
        "CI",
        "PATH",
        tools::ASSUME_NO_CHROMIUM,
        tools::ASSUME_NO_SLURM,
    ] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    let ci = tools::under_ci();
    if tools::chromium_missing().is_some() && !ci {
        println!("cargo:rustc-cfg=no_chromium");
    }
    if tools::slurm_missing().is_some() && !ci {
        println!("cargo:rustc-cfg=no_slurm");
    }
    // Run again when a tool comes or goes: a tool that is there by its file, one that is
    // not by the folders it would be installed into (a missing file would rerun this
    // script, and rebuild the crate, on every build).
    let mut watch = vec![PathBuf::from(tools::CHROMIUM)];
    watch.extend(tools::SLURM_PROGRAMS.iter().filter_map(|p| tools::find(p)));
    if !PathBuf::from(tools::CHROMIUM).is_file() {
        watch[0] = PathBuf::from("/usr/bin");
    }
    if tools::SLURM_PROGRAMS
        .iter()
        .any(|p| tools::find(p).is_none())
    {
        watch.extend(tools::search_path());
    }
    for path in watch.iter().filter(|p| p.exists()) {
        println!("cargo:rerun-if-changed={}", path.display());
    }
}
