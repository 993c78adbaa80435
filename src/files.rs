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

/// Writes `path` as `write` streams it, through a temporary file and a rename as
/// [`write_atomically`] does, for a file too long to hold in memory first (a sweep's
/// trials). A failed write leaves no temporary file behind.
pub fn stream_atomically(
    path: &Path,
    write: impl FnOnce(&mut io::BufWriter<std::fs::File>) -> io::Result<()>,
) -> io::Result<()> {
    if path.is_dir() {
        return Err(io::Error::other("is a folder"));
    }
    let tmp = temporary(path);
    let written = std::fs::File::create(&tmp).and_then(|f| {
        let mut w = io::BufWriter::new(f);
        write(&mut w)?;
        io::Write::flush(&mut w)
    });
    match written.and_then(|()| std::fs::rename(&tmp, path)) {
        Ok(()) => Ok(()),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

/// Whether two paths name one file: the same absolute path, or, where both exist, the
/// same file once links and `..` are resolved.
pub fn same_path(a: &Path, b: &Path) -> bool {
    if let (Ok(a), Ok(b)) = (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        return a == b;
    }
    match (std::path::absolute(a), std::path::absolute(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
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

/// A fresh, empty folder for one unit test, removed with everything in it when the test
/// drops it.
#[cfg(test)]
#[derive(Debug)]
pub(crate) struct Scratch(tempfile::TempDir);

#[cfg(test)]
impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}

#[cfg(test)]
impl std::ops::Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        self.0.path()
    }
}

/// A [`Scratch`] folder whose name starts with `cooplearn-{name}-`.
#[cfg(test)]
pub(crate) fn scratch(name: &str) -> Scratch {
    let dir = tempfile::Builder::new()
        .prefix(&format!("cooplearn-{name}-"))
        .tempdir()
        .expect("a scratch folder in the temporary folder");
    Scratch(dir)
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn a_stream_that_fails_leaves_the_old_file_and_no_temporary() {
        let dir = scratch("stream");
        let path = dir.join("t.csv");
        std::fs::write(&path, b"old").unwrap();
        let err = stream_atomically(&path, |w| {
            io::Write::write_all(w, b"half")?;
            Err(io::Error::other("stopped"))
        })
        .unwrap_err();
        assert_eq!(err.to_string(), "stopped");
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        assert!(!temporary(&path).exists());
        stream_atomically(&path, |w| io::Write::write_all(w, b"new")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
    }
}
