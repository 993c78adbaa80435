//! Output paths that are not regular files (issue 21 item 1): a FIFO or a character
//! device is written to as a stream and stays what it was; a symbolic link is refused and
//! left as it was, with the file it names.

mod common;

use std::fs;
use std::io::Read;
use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::Command;

use common::{cooplearn, ok, scratch, stderr};

/// Every single-file output flag, as the arguments that write `path` through it.
fn writers(path: &str) -> Vec<Vec<&str>> {
    vec![
        vec!["run", "--goals", "1", "--trace", path],
        vec!["run", "--goals", "1", "--series", path],
        vec!["watch", "--goals", "1", "--out", path],
        vec!["testbed", "show", "--svg", path],
        vec!["testbed", "show", "--png", path],
    ]
}

/// Makes a FIFO with the system's `mkfifo` (no new dependency for one test).
fn mkfifo(path: &Path) {
    let made = Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("mkfifo runs");
    assert!(made.success(), "mkfifo {}", path.display());
}

/// A FIFO at an output path receives the output as a stream (a reader thread drains
/// it) and is still a FIFO afterwards: not replaced by a regular file.
#[test]
fn a_fifo_is_written_as_a_stream_and_stays_a_fifo() {
    let dir = scratch("fifo");
    let fifo = dir.join("pipe");
    mkfifo(&fifo);
    let shown = fifo.display().to_string();
    for args in writers(&shown) {
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || {
                let mut bytes = Vec::new();
                fs::File::open(&fifo)
                    .unwrap()
                    .read_to_end(&mut bytes)
                    .unwrap();
                bytes
            })
        };
        let o = cooplearn(&args);
        ok(&o);
        let read = reader.join().unwrap();
        assert!(!read.is_empty(), "{args:?}: the reader got the output");
        let kind = fs::symlink_metadata(&fifo).unwrap().file_type();
        assert!(kind.is_fifo(), "{args:?}: still a FIFO");
        assert!(
            !dir.join("pipe.tmp").exists(),
            "{args:?}: no temporary file"
        );
    }
}

/// A symbolic link at an output path is refused, naming the path, before the mission
/// runs; the link and the file it names are left exactly as they were.
#[test]
fn a_symbolic_link_is_refused_and_left_as_it_was() {
    let dir = scratch("symlink");
    let target = dir.join("target.txt");
    fs::write(&target, b"kept").unwrap();
    let link = dir.join("link");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let shown = link.display().to_string();
    for args in writers(&shown) {
        let o = cooplearn(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}\n{}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains(&shown) && err.contains("is a symbolic link"),
            "{args:?}: {err}"
        );
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(fs::read_link(&link).unwrap(), target);
        assert_eq!(fs::read(&target).unwrap(), b"kept", "{args:?}");
        assert!(!dir.join("link.tmp").exists());
    }
}

/// A character device (a null device made in a scratch folder with `mknod`, which needs
/// root) is written to and is still that device afterwards. Where `mknod` is not
/// permitted the test says so and checks the machine's own /dev/null instead.
#[test]
fn a_character_device_is_written_to_and_stays_a_device() {
    let dir = scratch("device");
    let made = dir.join("null");
    let device = match Command::new("mknod")
        .arg(&made)
        .args(["c", "1", "3"])
        .status()
    {
        Ok(s) if s.success() => made,
        _ => {
            eprintln!("mknod not permitted here: checking /dev/null itself");
            Path::new("/dev/null").to_path_buf()
        }
    };
    let rdev = |p: &Path| {
        use std::os::unix::fs::MetadataExt;
        let m = fs::symlink_metadata(p).unwrap();
        assert!(
            m.file_type().is_char_device(),
            "{} is a device",
            p.display()
        );
        m.rdev()
    };
    let before = rdev(&device);
    let shown = device.display().to_string();
    for args in writers(&shown) {
        ok(&cooplearn(&args));
        assert_eq!(rdev(&device), before, "{args:?}: still the same device");
    }
    assert!(!dir.join("null.tmp").exists());
}

/// A device that refuses the bytes (/dev/full) fails the command, naming the path, and
/// stays the device it was.
#[test]
fn a_full_device_fails_naming_it() {
    let full = Path::new("/dev/full");
    if !full.exists() {
        eprintln!("no /dev/full here: skipped");
        return;
    }
    let o = cooplearn(&["run", "--goals", "1", "--trace", "/dev/full"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("/dev/full"), "{}", stderr(&o));
    assert!(fs::symlink_metadata(full)
        .unwrap()
        .file_type()
        .is_char_device());
}
