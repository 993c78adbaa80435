//! Writing files whole or not at all: through a temporary file beside each and a rename, except onto what is not a regular file.
//!
//! A rename replaces whatever sits at the path, so only a regular file (or nothing) is
//! replaced that way. A character device, a FIFO or a socket at an output path (such as
//! `/dev/null`, or a pipe another program reads) is written to directly, as a stream, and
//! stays what it was. A symbolic link is refused: writing through it would replace the
//! file it names, or the link itself, and neither is what a user giving the link's path
//! can be assumed to mean (docs: README's "Outputs").

use std::io;
use std::path::{Path, PathBuf};

/// How an output path is written, from what sits there now.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Target {
    /// Nothing, or a regular file: a temporary file beside it and a rename.
    Replace,
    /// A device, a FIFO or a socket: opened and written as it is, never replaced.
    Stream,
}

/// What sits at `path` decides how it is written; a folder or a symbolic link there is
/// refused before anything is written.
fn target(path: &Path) -> io::Result<Target> {
    let meta = match std::fs::symlink_metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Target::Replace),
        Err(e) => return Err(e),
    };
    let kind = meta.file_type();
    if kind.is_symlink() {
        Err(io::Error::other(
            "is a symbolic link, which cooplearn does not write through (it would \
             replace the link or the file it names); give the path of the file itself",
        ))
    } else if kind.is_dir() {
        Err(io::Error::other("is a folder"))
    } else if kind.is_file() {
        Ok(Target::Replace)
    } else {
        Ok(Target::Stream)
    }
}

/// Refuses an output path that cannot be written (a folder or a symbolic link there),
/// for a command to check before the work whose output it is.
pub fn check_output(path: &Path) -> io::Result<()> {
    target(path).map(|_| ())
}

/// Opens a device or FIFO for writing as it is: no creating, no truncating, no rename.
fn open_stream(path: &Path) -> io::Result<std::fs::File> {
    std::fs::OpenOptions::new().write(true).open(path)
}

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
    if target(path)? == Target::Stream {
        let mut w = io::BufWriter::new(open_stream(path)?);
        write(&mut w)?;
        return io::Write::flush(&mut w);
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
///
/// A device or FIFO among them is written directly once the temporary files are, and
/// before any rename, so a failed stream (a full `/dev/full`) replaces no file.
pub fn write_all_atomically(files: &[(PathBuf, Vec<u8>)]) -> Result<(), (PathBuf, io::Error)> {
    // A folder or a link in a file's place is refused before anything is written.
    let mut targets = Vec::with_capacity(files.len());
    for (path, _) in files {
        targets.push(target(path).map_err(|e| (path.clone(), e))?);
    }
    let mut written: Vec<PathBuf> = Vec::new();
    let cleanup = |written: &[PathBuf]| {
        for t in written {
            let _ = std::fs::remove_file(t);
        }
    };
    let replaced = || {
        files
            .iter()
            .zip(&targets)
            .filter(|(_, t)| **t == Target::Replace)
    };
    for ((path, bytes), _) in replaced() {
        let tmp = temporary(path);
        if let Err(e) = std::fs::write(&tmp, bytes) {
            cleanup(&written);
            return Err((path.clone(), e));
        }
        written.push(tmp);
    }
    for ((path, bytes), _) in files
        .iter()
        .zip(&targets)
        .filter(|(_, t)| **t == Target::Stream)
    {
        if let Err(e) = open_stream(path).and_then(|mut f| io::Write::write_all(&mut f, bytes)) {
            cleanup(&written);
            return Err((path.clone(), e));
        }
    }
    for ((path, _), _) in replaced() {
        if let Err(e) = std::fs::rename(temporary(path), path) {
            cleanup(&written);
            return Err((path.clone(), e));
        }
    }
    Ok(())
}

/// The largest spec file read, 1 MiB: the thesis's specs are 1 to 3 kB, and a plan
/// of every point (a folder's `spec.json`) stays far below it (docs/spec-format.md).
pub const MAX_SPEC_BYTES: u64 = 1 << 20;
/// The largest claims file read, 1 MiB: the thesis's claims are 34 kB (docs/claims-format.md).
pub const MAX_CLAIMS_BYTES: u64 = 1 << 20;
/// The longest row of `trials.csv` read, 64 KiB: a row is under 1 kB.
pub const MAX_TRIALS_ROW_BYTES: usize = 1 << 16;

/// A size in the units a limit is stated in: whole MiB or KiB, else bytes.
fn size(bytes: u64) -> String {
    match bytes {
        b if b >= 1 << 20 && b % (1 << 20) == 0 => format!("{} MiB", b >> 20),
        b if b >= 1 << 10 && b % (1 << 10) == 0 => format!("{} KiB", b >> 10),
        b => format!("{b} bytes"),
    }
}

/// Reads a text file within bounds, as a testbed is read: at most `max_file` bytes in
/// all and `max_line` in any one line, refused as soon as either is passed (a regular
/// file's size at once, before reading), so `/dev/zero` or a huge file fails in
/// milliseconds with the limit named. `what` names the kind of file in the message
/// ("spec file"). The text must be UTF-8.
pub fn read_bounded(path: &Path, max_file: u64, max_line: usize, what: &str) -> io::Result<String> {
    use io::{BufRead, Read};
    let too_large = || {
        io::Error::other(format!(
            "larger than {}, the most a {what} may be",
            size(max_file)
        ))
    };
    let file = std::fs::File::open(path)?;
    if file
        .metadata()
        .is_ok_and(|m| m.is_file() && m.len() > max_file)
    {
        return Err(too_large());
    }
    let mut reader = io::BufReader::new(file).take(max_file + 1);
    let mut bytes = Vec::new();
    for line in 1.. {
        let start = bytes.len();
        let n = (&mut reader)
            .take(max_line as u64 + 1)
            .read_until(b'\n', &mut bytes)?;
        if n == 0 {
            break;
        }
        if bytes.len() as u64 > max_file {
            return Err(too_large());
        }
        let ended = bytes.last() == Some(&b'\n');
        if bytes.len() - start - usize::from(ended) > max_line {
            return Err(io::Error::other(format!(
                "line {line} is longer than {}, the most a line of a {what} may be",
                size(max_line as u64)
            )));
        }
    }
    String::from_utf8(bytes).map_err(|_| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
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
    fn a_bounded_read_stops_at_either_limit() {
        let dir = scratch("bounded");
        let path = dir.join("f.txt");
        std::fs::write(&path, "ab\ncd\n").unwrap();
        assert_eq!(read_bounded(&path, 6, 2, "test").unwrap(), "ab\ncd\n");
        let err = read_bounded(&path, 5, 2, "test").unwrap_err();
        assert_eq!(
            err.to_string(),
            "larger than 5 bytes, the most a test may be"
        );
        let err = read_bounded(&path, 100, 1, "test").unwrap_err();
        assert_eq!(
            err.to_string(),
            "line 1 is longer than 1 bytes, the most a line of a test may be"
        );
        // A device has no size to check first: the bound stops the read.
        let err = read_bounded(Path::new("/dev/zero"), 1 << 20, 1 << 20, "spec").unwrap_err();
        assert_eq!(err.to_string(), "larger than 1 MiB, the most a spec may be");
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
