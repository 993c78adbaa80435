//! The result folder's lock: one run at a time writes a folder, and the OS lets go of it however the run ends.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::experiments::run_error::RunError;

/// The lock file in a result folder. It stays (empty) after a run; only the OS lock on
/// it, and the process id written while it is held, say that a run is using the folder.
pub const LOCK: &str = ".cooplearn.lock";

/// An OS lock (`flock` on Unix) on a result folder's lock file, held until dropped. A
/// killed run's lock goes with its process, so no stale lock is ever left to clear.
#[derive(Debug)]
pub struct FolderLock {
    file: File,
    dir: PathBuf,
}

impl FolderLock {
    /// Takes the lock of `dir`, making the folder if it does not exist; refuses at once
    /// if another run (of this or any process) holds it.
    pub fn take(dir: &Path) -> Result<FolderLock, RunError> {
        if dir.exists() && !dir.is_dir() {
            return Err(RunError::Folder {
                path: dir.to_path_buf(),
                message: "exists and is not a folder".to_string(),
            });
        }
        let io = |source| RunError::Io {
            path: dir.join(LOCK),
            source,
        };
        std::fs::create_dir_all(dir).map_err(|source| RunError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        // Not truncated on opening: while another run holds the lock, the file holds
        // that run's process id.
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(dir.join(LOCK))
            .map_err(io)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(RunError::Busy {
                    dir: dir.to_path_buf(),
                    pid: holder(&mut file),
                })
            }
            Err(TryLockError::Error(e)) => return Err(io(e)),
        }
        file.set_len(0).map_err(io)?;
        writeln!(file, "{}", std::process::id()).map_err(io)?;
        file.flush().map_err(io)?;
        Ok(FolderLock {
            file,
            dir: dir.to_path_buf(),
        })
    }

    /// The folder this lock holds.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

impl Drop for FolderLock {
    /// Empties the lock file before the lock goes (closing the file lets it go), so a
    /// process id in it always belongs to a run that holds it.
    fn drop(&mut self) {
        let _ = self.file.set_len(0);
    }
}

/// The process id the holder of a lock wrote into it; `None` if it has not yet.
fn holder(file: &mut File) -> Option<u32> {
    let mut text = String::new();
    file.seek(SeekFrom::Start(0)).ok()?;
    file.read_to_string(&mut text).ok()?;
    text.trim().parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::runner::tests::scratch;

    #[test]
    fn a_second_lock_on_a_folder_is_refused_with_the_holders_pid_until_the_first_goes() {
        let tmp = scratch("lock");
        let dir = tmp.join("out");
        let first = FolderLock::take(&dir).unwrap();
        assert_eq!(first.dir(), dir);
        let text = std::fs::read_to_string(dir.join(LOCK)).unwrap();
        assert_eq!(text, format!("{}\n", std::process::id()));
        let e = FolderLock::take(&dir).unwrap_err();
        assert!(matches!(e, RunError::Busy { .. }), "{e:?}");
        assert_eq!(
            e.to_string(),
            format!(
                "{} is in use by process {}; wait for that run to end, or choose another folder",
                dir.display(),
                std::process::id()
            )
        );
        drop(first);
        assert_eq!(std::fs::read_to_string(dir.join(LOCK)).unwrap(), "");
        let again = FolderLock::take(&dir).unwrap();
        drop(again);
    }

    #[test]
    fn a_file_in_the_folders_place_is_named() {
        let dir = scratch("lock-file");
        let file = dir.join("out");
        std::fs::write(&file, "x").unwrap();
        let e = FolderLock::take(&file).unwrap_err().to_string();
        assert_eq!(e, format!("{}: exists and is not a folder", file.display()));
    }
}
