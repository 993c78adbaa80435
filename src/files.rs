//! Writing files whole or not at all: through a temporary file beside each and a rename.

use std::io;
use std::path::{Path, PathBuf};

/// The temporary name a file is written under before it is renamed into place.
pub fn temporary(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Writes `bytes` to `path` through a temporary file and a rename, so a reader (or a
/// run killed half-way) never sees a half-written file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_all_atomically(&[(path.to_path_buf(), bytes.to_vec())]).map_err(|(_, e)| e)
}

/// Writes every file or none: each goes to its temporary file first, and only when all
/// are written are they renamed into place. On failure, the path that failed and why.
pub fn write_all_atomically(files: &[(PathBuf, Vec<u8>)]) -> Result<(), (PathBuf, io::Error)> {
    // A folder in a file's place would fail its rename after others had succeeded.
    if let Some((path, _)) = files.iter().find(|(p, _)| p.is_dir()) {
        return Err((path.clone(), io::Error::other("is a folder")));
    }
    let mut written: Vec<PathBuf> = Vec::new();
    let cleanup = |written: &[PathBuf]| {
        for t in written {
            let _ = std::fs::remove_file(t);
        }
    };
    for (path, bytes) in files {
        let tmp = temporary(path);
        if let Err(e) = std::fs::write(&tmp, bytes) {
            cleanup(&written);
            return Err((path.clone(), e));
        }
        written.push(tmp);
    }
    for (path, _) in files {
        if let Err(e) = std::fs::rename(temporary(path), path) {
            cleanup(&written);
            return Err((path.clone(), e));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("cooplearn-files-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn writes_and_leaves_no_temporary() {
        let dir = scratch("write");
        let path = dir.join("a.csv");
        write_atomically(&path, b"x,y\n").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"x,y\n");
        assert!(!temporary(&path).exists());
    }

    #[test]
    fn a_folder_in_the_way_writes_nothing() {
        let dir = scratch("folder");
        let file = dir.join("a.csv");
        let folder = dir.join("b.csv");
        std::fs::create_dir(&folder).unwrap();
        let err = write_all_atomically(&[
            (file.clone(), b"1".to_vec()),
            (folder.clone(), b"2".to_vec()),
        ])
        .unwrap_err();
        assert_eq!(err.0, folder);
        assert!(!file.exists() && !temporary(&file).exists());
    }
}
