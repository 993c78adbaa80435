//! What a result folder keeps of its inputs, so that it reruns and its trials replay anywhere: the validated spec it ran (`spec.json`) and the text of every testbed its points use, by hash.
//!
//! `spec.json` is the [`Plan`] the spec and the command line made (every point, the
//! trials, the base seed and the figures): what ran, with nothing left to resolve. The
//! testbeds are `testbeds/<hash>.txt`, each the very text whose FNV-1a hash the points
//! name, so a folder made on a custom testbed needs nothing outside itself.

use std::collections::{BTreeMap, HashMap};
use std::io;
use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::experiments::{Experiment, Plan};
use crate::model::testbed::{Testbed, TestbedError};

/// The spec a folder ran.
pub const SPEC: &str = "spec.json";
/// The folder of the testbeds' texts.
pub const TESTBEDS: &str = "testbeds";

/// Why a folder's inputs could not be written or read back.
#[derive(Debug, Error)]
pub enum InputsError {
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: io::Error },
    #[error("{}: not a spec written by cooplearn ({message})", path.display())]
    Spec { path: PathBuf, message: String },
    #[error(transparent)]
    Testbed(#[from] TestbedError),
    #[error(
        "{}: the testbed's text hashes to {got}, but the folder's trials ran on {want}; \
         the file was changed",
        path.display()
    )]
    Changed {
        path: PathBuf,
        want: String,
        got: String,
    },
    /// `spec.json` no longer holds the plan the folder's manifest records.
    #[error(
        "{}: not the plan this folder's trials ran: it has {got}, its manifest.json {want}; \
         the file was edited, and a rerun runs only what the folder ran",
        path.display()
    )]
    Edited {
        path: PathBuf,
        want: String,
        got: String,
    },
    #[error(
        "{}: no text of testbed {name} ({hash}), which the folder's trials ran on, and it \
         is not built in",
        path.display()
    )]
    Missing {
        path: PathBuf,
        name: String,
        hash: String,
    },
}

/// Where the text of the testbed with `hash` is kept in a folder.
pub fn testbed_path(dir: &Path, hash: &str) -> PathBuf {
    dir.join(TESTBEDS).join(format!("{hash}.txt"))
}

/// The files that record `exp`'s inputs in `dir`, with their bytes.
pub fn files(dir: &Path, exp: &Experiment) -> Vec<(PathBuf, Vec<u8>)> {
    let mut spec = serde_json::to_string_pretty(&exp.plan).expect("plans serialise");
    spec.push('\n');
    let mut files = vec![(dir.join(SPEC), spec.into_bytes())];
    // Sorted by hash, so the files are written in the same order every run.
    let testbeds: BTreeMap<&String, &Testbed> = exp.testbeds.iter().collect();
    for (hash, t) in testbeds {
        files.push((testbed_path(dir, hash), t.text().as_bytes().to_vec()));
    }
    files
}

/// Writes `spec.json` and the testbeds' texts of `exp` into `dir`, all or none.
pub fn write(dir: &Path, exp: &Experiment) -> Result<(), InputsError> {
    let testbeds = dir.join(TESTBEDS);
    std::fs::create_dir_all(&testbeds).map_err(|source| InputsError::Io {
        path: testbeds,
        source,
    })?;
    crate::files::write_all_atomically(&files(dir, exp))
        .map_err(|(path, source)| InputsError::Io { path, source })
}

/// Every testbed hash the points of `plan` (and of its parts) name, with the name.
fn testbeds_of(plan: &Plan) -> BTreeMap<String, String> {
    let mut all = BTreeMap::new();
    for p in plan
        .points
        .iter()
        .chain(plan.parts.iter().flat_map(|q| &q.points))
    {
        all.insert(p.testbed_hash.clone(), p.testbed.clone());
    }
    all
}

/// Reads the testbeds that `plan`'s points name from `dir`: each kept text, checked
/// against its hash, or the built-in testbed of that name and hash for a folder that
/// kept none.
pub fn read_testbeds(dir: &Path, plan: &Plan) -> Result<HashMap<String, Testbed>, InputsError> {
    let mut testbeds = HashMap::new();
    for (hash, name) in testbeds_of(plan) {
        let path = testbed_path(dir, &hash);
        let testbed = match std::fs::read_to_string(&path) {
            Ok(text) => Testbed::parse(&path.display().to_string(), &text)?,
            Err(e) if e.kind() == io::ErrorKind::NotFound => Testbed::built_in(&name)
                .filter(|t| t.content_hash_hex() == hash)
                .ok_or_else(|| InputsError::Missing {
                    path: path.clone(),
                    name: name.clone(),
                    hash: hash.clone(),
                })?,
            Err(source) => return Err(InputsError::Io { path, source }),
        };
        let got = testbed.content_hash_hex();
        if got != hash {
            return Err(InputsError::Changed {
                path,
                want: hash,
                got,
            });
        }
        testbeds.insert(hash, testbed);
    }
    Ok(testbeds)
}

/// Refuses the experiment read from `dir`'s `spec.json` if its plan is not `ran`, the
/// plan the folder's manifest records.
pub fn check_ran(dir: &Path, exp: &Experiment, ran: &Plan) -> Result<(), InputsError> {
    if exp.plan == *ran {
        return Ok(());
    }
    let describe = |p: &Plan| {
        format!(
            "{} points x {} trials, seed {}, fingerprint {}",
            p.points.len(),
            p.trials,
            p.seed,
            p.fingerprint()
        )
    };
    let (got, want) = (describe(&exp.plan), describe(ran));
    let (got, want) = if got == want {
        (format!("{got} with other figures or names"), want)
    } else {
        (got, want)
    };
    Err(InputsError::Edited {
        path: dir.join(SPEC),
        want,
        got,
    })
}

/// The experiment a folder ran, from its `spec.json` and testbeds.
pub fn read(dir: &Path) -> Result<Experiment, InputsError> {
    let path = dir.join(SPEC);
    let max = crate::files::MAX_SPEC_BYTES;
    let text =
        crate::files::read_bounded(&path, max, max as usize, "spec file").map_err(|source| {
            InputsError::Io {
                path: path.clone(),
                source,
            }
        })?;
    let plan: Plan = serde_json::from_str(&text).map_err(|e| InputsError::Spec {
        path: path.clone(),
        message: e.to_string(),
    })?;
    let testbeds = read_testbeds(dir, &plan)?;
    Ok(Experiment { plan, testbeds })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::Overrides;
    use crate::files::scratch;

    #[test]
    fn a_folder_reads_back_the_experiment_it_ran() {
        let dir = scratch("roundtrip");
        let exp = Experiment::built_in("dilemma", &Overrides::default()).unwrap();
        write(&dir, &exp).unwrap();
        let back = read(&dir).unwrap();
        assert_eq!(back.plan, exp.plan);
        let hashes = |e: &Experiment| {
            let mut h: Vec<String> = e.testbeds.keys().cloned().collect();
            h.sort();
            h
        };
        assert_eq!(hashes(&back), hashes(&exp));
        // The kept text is the testbed's own: it hashes to the name it is kept under.
        for (hash, t) in &exp.testbeds {
            let text = std::fs::read_to_string(testbed_path(&dir, hash)).unwrap();
            assert_eq!(text, t.text());
        }
    }

    #[test]
    fn a_changed_or_missing_testbed_is_named() {
        let dir = scratch("changed");
        let exp = Experiment::built_in("dilemma", &Overrides::default()).unwrap();
        write(&dir, &exp).unwrap();
        let hash = exp.testbeds.keys().next().unwrap().clone();
        let path = testbed_path(&dir, &hash);
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, format!("; edited\n{text}")).unwrap();
        let e = read(&dir).unwrap_err().to_string();
        assert!(e.contains("the file was changed"), "{e}");
        // Without its text, a built-in testbed is still found by name and hash...
        std::fs::remove_file(&path).unwrap();
        assert!(read(&dir).is_ok());
        // ...but not one that is not built in.
        let mut plan = exp.plan.clone();
        plan.points[0].testbed = "mine.txt".to_string();
        plan.points[0].testbed_hash = "0123456789abcdef".to_string();
        let e = read_testbeds(&dir, &plan).unwrap_err().to_string();
        assert!(
            e.contains("no text of testbed mine.txt (0123456789abcdef)"),
            "{e}"
        );
    }
}
