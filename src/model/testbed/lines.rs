//! A testbed file's lines, read within bounds: any line ending, a byte-order mark skipped, each line checked to be UTF-8, and the text kept as read with every line ending as `\n`.
//!
//! The file is never read whole: a line longer than [`MAX_LINE_BYTES`] or a file longer
//! than [`MAX_FILE_BYTES`] stops the reading where it is found, so `/dev/zero` or a
//! 600 MB one-line map is refused after a few kilobytes.

use std::io::{self, BufRead};

use super::MAX_SIDE;

/// The longest line accepted, in bytes: a row of [`MAX_SIDE`] cells written in
/// four-byte characters, with as much again of trailing blanks.
pub const MAX_LINE_BYTES: usize = 8 * MAX_SIDE;
/// The largest testbed file accepted, 64 MiB: a map and its colour layer, each
/// [`MAX_SIDE`] × [`MAX_SIDE`] cells, fit twice over.
pub const MAX_FILE_BYTES: u64 = 4 * (MAX_SIDE as u64) * (MAX_SIDE as u64);

/// Why a line could not be had: the reader failed, or a bound or the encoding broke.
#[derive(Debug)]
pub(super) enum LineError {
    Io(io::Error),
    /// A line (1-based) longer than [`MAX_LINE_BYTES`].
    TooLong {
        line: usize,
    },
    /// The file passed [`MAX_FILE_BYTES`] in this line.
    TooLarge {
        line: usize,
    },
    /// A line that is not UTF-8, and the column (characters) of its first bad byte.
    NotUtf8 {
        line: usize,
        column: usize,
    },
}

/// The lines of a testbed text, numbered from 1, each without its ending.
///
/// A line ends at `\n`, `\r\n` or a lone `\r` (old Mac files), so every editor's file
/// reads alike. The text read is kept with each line ending written as `\n` and
/// without a byte-order mark (what the testbed's hash is of), so line endings and a BOM
/// do not change which testbed a file is.
pub(super) struct Lines<R> {
    reader: R,
    line: usize,
    bytes: u64,
    /// The last line ended with `\r`: a `\n` right after it belongs to that ending.
    after_cr: bool,
    text: String,
    done: bool,
    /// [`MAX_LINE_BYTES`] and [`MAX_FILE_BYTES`], smaller in tests.
    max_line: usize,
    max_file: u64,
}

impl<R: BufRead> Lines<R> {
    pub(super) fn new(reader: R) -> Lines<R> {
        Lines::bounded(reader, MAX_LINE_BYTES, MAX_FILE_BYTES)
    }

    fn bounded(reader: R, max_line: usize, max_file: u64) -> Lines<R> {
        Lines {
            reader,
            line: 0,
            bytes: 0,
            after_cr: false,
            text: String::new(),
            done: false,
            max_line,
            max_file,
        }
    }

    /// Everything read (see [`Lines`]).
    pub(super) fn into_text(self) -> String {
        self.text
    }

    /// The next line, or `None` at the end of the text.
    pub(super) fn next_line(&mut self) -> Result<Option<(usize, String)>, LineError> {
        if self.done {
            return Ok(None);
        }
        let mut raw = Vec::new();
        let ended = self.read_raw(&mut raw)?;
        if !ended && raw.is_empty() {
            self.done = true;
            return Ok(None);
        }
        self.line += 1;
        if self.line == 1 && raw.starts_with(b"\xEF\xBB\xBF") {
            raw.drain(..3);
        }
        if !ended {
            self.done = true;
        }
        match String::from_utf8(raw) {
            Ok(text) => {
                self.text.push_str(&text);
                if ended {
                    self.text.push('\n');
                }
                Ok(Some((self.line, text)))
            }
            Err(e) => {
                let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
                let column = String::from_utf8_lossy(good).chars().count() + 1;
                Err(LineError::NotUtf8 {
                    line: self.line,
                    column,
                })
            }
        }
    }

    /// Reads one line's bytes into `raw`, stopping at its ending (consumed, not kept) or
    /// at the end of the text; says whether an ending was found.
    fn read_raw(&mut self, raw: &mut Vec<u8>) -> Result<bool, LineError> {
        loop {
            let buf = self.reader.fill_buf().map_err(LineError::Io)?;
            if buf.is_empty() {
                return Ok(false);
            }
            if std::mem::take(&mut self.after_cr) && buf[0] == b'\n' {
                self.reader.consume(1);
                continue;
            }
            let end = buf.iter().position(|&b| b == b'\n' || b == b'\r');
            let take = end.unwrap_or(buf.len());
            let line = self.line + 1;
            if raw.len() + take > self.max_line {
                return Err(LineError::TooLong { line });
            }
            self.bytes += take as u64 + u64::from(end.is_some());
            if self.bytes > self.max_file {
                return Err(LineError::TooLarge { line });
            }
            raw.extend_from_slice(&buf[..take]);
            match end {
                Some(i) => {
                    self.after_cr = buf[i] == b'\r';
                    self.reader.consume(i + 1);
                    return Ok(true);
                }
                None => self.reader.consume(take),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(text: &[u8]) -> (Vec<String>, String) {
        let mut lines = Lines::new(text);
        let mut out = Vec::new();
        while let Some((n, l)) = lines.next_line().unwrap() {
            assert_eq!(n, out.len() + 1);
            out.push(l);
        }
        (out, lines.into_text())
    }

    #[test]
    fn every_line_ending_reads_alike_and_keeps_alike() {
        let (lf, h) = all(b"a\nbb\n\nc\n");
        assert_eq!(lf, ["a", "bb", "", "c"]);
        assert_eq!(h, "a\nbb\n\nc\n");
        for other in [
            &b"a\r\nbb\r\n\r\nc\r\n"[..],
            b"a\rbb\r\rc\r",
            b"\xEF\xBB\xBFa\nbb\r\n\rc\n",
        ] {
            assert_eq!(all(other), (lf.clone(), h.clone()), "{other:?}");
        }
        let (last, h2) = all(b"a\nb");
        assert_eq!(last, ["a", "b"]);
        assert_eq!(h2, "a\nb", "no ending is added");
        assert_eq!(all(b"").0, Vec::<String>::new());
    }

    /// A `\r` at the end of one buffer and its `\n` at the start of the next are one
    /// line ending.
    #[test]
    fn a_crlf_split_across_reads_is_one_ending() {
        let r = io::BufReader::with_capacity(2, &b"a\r\nb\r\n"[..]);
        let mut lines = Lines::new(r);
        let mut out = Vec::new();
        while let Some((_, l)) = lines.next_line().unwrap() {
            out.push(l);
        }
        assert_eq!(out, ["a", "b"]);
    }

    #[test]
    fn bounds_and_encoding_stop_at_their_line() {
        let mut long = b"ok\n".to_vec();
        long.extend(std::iter::repeat_n(b'.', MAX_LINE_BYTES + 1));
        let mut lines = Lines::new(&long[..]);
        lines.next_line().unwrap();
        assert!(matches!(
            lines.next_line(),
            Err(LineError::TooLong { line: 2 })
        ));
        let mut lines = Lines::bounded(&b"ab\ncd\n"[..], 2, 100);
        assert!(lines.next_line().unwrap().is_some());
        let mut lines = Lines::bounded(&b"ab\ncde\n"[..], 2, 100);
        lines.next_line().unwrap();
        assert!(matches!(
            lines.next_line(),
            Err(LineError::TooLong { line: 2 })
        ));
        let mut lines = Lines::new(&b"ok\nab\xFFc\n"[..]);
        lines.next_line().unwrap();
        assert!(matches!(
            lines.next_line(),
            Err(LineError::NotUtf8 { line: 2, column: 3 })
        ));
        // Many short lines stop at the file bound, never holding more than a line.
        let many = io::repeat(b'\n');
        let mut lines = Lines::bounded(io::BufReader::new(many), 10, 1000);
        let e = loop {
            match lines.next_line() {
                Ok(Some(_)) => continue,
                Ok(None) => panic!("an endless text has no end"),
                Err(e) => break e,
            }
        };
        assert!(matches!(e, LineError::TooLarge { .. }), "{e:?}");
    }
}
