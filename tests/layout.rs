//! The house's sizes held: no file of src/ over 700 lines before its tests, no function over 80 lines, each module opening with its one-line purpose.

use std::fs;

mod common;

const MAX_FILE_LINES: usize = 700;
const MAX_FN_LINES: usize = 80;

/// The lines of a file before its unit tests (the first `#[cfg(test)]` at the margin).
fn before_tests(text: &str) -> Vec<&str> {
    text.lines()
        .take_while(|l| !l.starts_with("#[cfg(test)]"))
        .collect()
}

/// A line with its string and character literals and its comment blanked, so that only
/// code's braces are counted.
fn code_of(line: &str) -> String {
    let mut out = String::new();
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' => {
                while let Some(d) = chars.next() {
                    match d {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        _ => {}
                    }
                }
            }
            '\'' => {
                // A char literal ('{', '\n') or a lifetime ('a): skip only a literal.
                let rest: String = chars.clone().take(3).collect();
                if let Some(escaped) = rest.strip_prefix('\\') {
                    let end = escaped.find('\'').map_or(2, |i| i + 2);
                    for _ in 0..end {
                        chars.next();
                    }
                } else if rest.chars().nth(1) == Some('\'') {
                    chars.next();
                    chars.next();
                }
            }
            '/' if chars.peek() == Some(&'/') => break,
            _ => out.push(c),
        }
    }
    out
}

/// Each function of `lines` longer than `max` lines, as (first line, name, length).
fn long_functions(lines: &[&str], max: usize) -> Vec<(usize, String, usize)> {
    let mut long = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let code = code_of(line);
        let t = code.trim_start();
        let Some(at) = t.find("fn ") else { continue };
        let head = &t[..at];
        let is_fn = head
            .split_whitespace()
            .all(|w| w.starts_with("pub") || ["const", "async", "unsafe"].contains(&w));
        if !is_fn {
            continue;
        }
        let name: String = t[at + 3..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let mut depth = 0i32;
        let mut opened = false;
        for (j, l) in lines.iter().enumerate().skip(i) {
            let code = code_of(l);
            if !opened && code.contains(';') && !code.contains('{') {
                break; // A declaration without a body.
            }
            for c in code.chars() {
                match c {
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' => depth -= 1,
                    _ => {}
                }
            }
            if opened && depth == 0 {
                let length = j - i + 1;
                if length > max {
                    long.push((i + 1, name.clone(), length));
                }
                break;
            }
        }
    }
    long
}

#[test]
fn no_file_or_function_of_src_is_too_long() {
    let src = common::manifest_dir().join("src");
    let mut problems = Vec::new();
    for path in common::rust_files(&src) {
        let text = fs::read_to_string(&path).unwrap();
        let lines = before_tests(&text);
        let shown = path.strip_prefix(common::manifest_dir()).unwrap().display();
        if lines.len() > MAX_FILE_LINES {
            problems.push(format!(
                "{shown}: {} lines before its tests (at most {MAX_FILE_LINES})",
                lines.len()
            ));
        }
        for (at, name, length) in long_functions(&lines, MAX_FN_LINES) {
            problems.push(format!(
                "{shown}:{at}: fn {name} is {length} lines (at most {MAX_FN_LINES})"
            ));
        }
        if !text.starts_with("//! ") {
            problems.push(format!(
                "{shown}: does not open with a one-line `//!` purpose"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The measure itself: a long function is found, a short one, a declaration and braces in
/// strings and char literals are not counted.
#[test]
fn the_measure_finds_a_long_function_and_only_it() {
    let mut text = vec!["pub(crate) fn long() {"];
    text.extend(std::iter::repeat_n("    let x = \"}\"; let c = '{';", 85));
    text.push("}");
    text.extend([
        "fn short() -> u8 {",
        "    1",
        "}",
        "    fn declared(&self);",
    ]);
    let found = long_functions(&text, MAX_FN_LINES);
    assert_eq!(found, [(1, "long".to_string(), 87)]);
}
