//! docs/ODD.md, the model described by the ODD protocol (Grimm et al. 2020), holds to
//! what it points at: every heading the protocol asks for is there, every link into
//! another document (docs/MODEL.md above all) names a heading that exists, with its
//! text as the heading has it, and every file it cites exists.

use std::collections::{BTreeSet, HashMap};
use std::fs;
use std::path::{Path, PathBuf};

mod common;

/// The ODD protocol's headings (second update, 2020), as docs/ODD.md writes them: the
/// three overview elements (the second split into entities and scales, as issue 21
/// lists them), the eleven design concepts by name, and the three details.
const ODD_HEADINGS: &[&str] = &[
    "1. Purpose and patterns",
    "2. Entities, state variables, and scales",
    "2.1 Entities and state variables",
    "2.2 Scales",
    "3. Process overview and scheduling",
    "4. Design concepts",
    "4.1 Basic principles",
    "4.2 Emergence",
    "4.3 Adaptation",
    "4.4 Objectives",
    "4.5 Learning",
    "4.6 Prediction",
    "4.7 Sensing",
    "4.8 Interaction",
    "4.9 Stochasticity",
    "4.10 Collectives",
    "4.11 Observation",
    "5. Initialization",
    "6. Input data",
    "7. Submodels",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// The lines of a Markdown text outside its fenced code blocks (and not their fences).
fn unfenced(text: &str) -> impl Iterator<Item = &str> {
    let mut fenced = false;
    text.lines().filter(move |line| {
        let trimmed = line.trim_start();
        if trimmed.starts_with("```") || trimmed.starts_with("~~~") {
            fenced = !fenced;
            return false;
        }
        !fenced
    })
}

/// The ATX headings of a Markdown text (`#` to `######`, outside fenced code), as
/// (level, text).
fn headings(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for line in unfenced(text) {
        if line.starts_with("    ") {
            continue;
        }
        let trimmed = line.trim_start();
        let level = trimmed.chars().take_while(|&c| c == '#').count();
        if (1..=6).contains(&level) {
            let rest = &trimmed[level..];
            if rest.is_empty() || rest.starts_with(' ') {
                out.push((level, rest.trim().trim_end_matches('#').trim().to_string()));
            }
        }
    }
    out
}

/// GitHub's anchor of a heading: lower case, every character but letters, digits,
/// spaces, '-' and '_' removed, each space a '-'.
fn slug(heading: &str) -> String {
    heading
        .to_lowercase()
        .chars()
        .filter(|&c| c.is_alphanumeric() || c == ' ' || c == '-' || c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// Every heading's anchor in a document, the way GitHub numbers repeats (`x`, `x-1`,
/// `x-2`, ...), with the heading's text.
fn anchors(text: &str) -> HashMap<String, String> {
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut out = HashMap::new();
    for (_, heading) in headings(text) {
        let base = slug(&heading);
        let n = seen.entry(base.clone()).or_insert(0);
        let anchor = if *n == 0 {
            base.clone()
        } else {
            format!("{base}-{n}")
        };
        *n += 1;
        out.insert(anchor, heading);
    }
    out
}

/// A Markdown text without its fenced code blocks, its lines joined by spaces: a link
/// or a code span may run over a line break.
fn prose(text: &str) -> String {
    let mut out = String::new();
    for line in unfenced(text) {
        out.push_str(line.trim());
        out.push(' ');
    }
    out
}

/// The inline links `[text](target)` of a Markdown text, outside code spans and
/// fenced code.
fn links(text: &str) -> Vec<(String, String)> {
    let chars: Vec<char> = prose(text).chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let mut in_code = false;
    while i < chars.len() {
        match chars[i] {
            '`' => in_code = !in_code,
            '[' if !in_code => {
                if let Some((text, target, end)) = link_at(&chars, i) {
                    out.push((text, target));
                    i = end;
                    continue;
                }
            }
            _ => {}
        }
        i += 1;
    }
    out
}

/// The link that starts with the '[' at `start`, if one does: its text, its target and
/// the index after it.
fn link_at(chars: &[char], start: usize) -> Option<(String, String, usize)> {
    let mut depth = 0;
    let mut close = None;
    for (j, &c) in chars.iter().enumerate().skip(start) {
        match c {
            '[' => depth += 1,
            ']' => {
                depth -= 1;
                if depth == 0 {
                    close = Some(j);
                    break;
                }
            }
            _ => {}
        }
    }
    let close = close?;
    if chars.get(close + 1) != Some(&'(') {
        return None;
    }
    let end = (close + 2..chars.len()).find(|&j| chars[j] == ')')?;
    let text: String = chars[start + 1..close].iter().collect();
    let target: String = chars[close + 2..end].iter().collect();
    Some((text, target, end + 1))
}

/// The code spans of a Markdown text (outside fenced code).
fn code_spans(text: &str) -> Vec<String> {
    prose(text)
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

fn odd() -> String {
    read(&root().join("docs/ODD.md"))
}

#[test]
fn odd_has_every_heading_of_the_protocol_in_order() {
    let found: Vec<String> = headings(&odd()).into_iter().map(|(_, h)| h).collect();
    let mut at = 0;
    for want in ODD_HEADINGS {
        match found[at..].iter().position(|h| h == want) {
            Some(i) => at += i + 1,
            None if found.iter().any(|h| h == want) => {
                panic!("docs/ODD.md has the heading '{want}', but out of the protocol's order")
            }
            None => panic!("docs/ODD.md lacks the ODD heading '{want}'"),
        }
    }
}

#[test]
fn odd_links_name_headings_that_exist() {
    let docs = root().join("docs");
    let text = odd();
    let mut cache: HashMap<PathBuf, HashMap<String, String>> = HashMap::new();
    let mut model_links = 0;
    let mut problems = Vec::new();
    for (label, target) in links(&text) {
        if target.contains("://") || target.starts_with("mailto:") {
            continue;
        }
        let (file, anchor) = match target.split_once('#') {
            Some((f, a)) => (f, Some(a)),
            None => (target.as_str(), None),
        };
        let path = if file.is_empty() {
            docs.join("ODD.md")
        } else {
            docs.join(file)
        };
        if !path.exists() {
            problems.push(format!("[{label}]({target}): no file {}", path.display()));
            continue;
        }
        if file == "MODEL.md" {
            model_links += 1;
        }
        let Some(anchor) = anchor else { continue };
        let known = cache
            .entry(path.clone())
            .or_insert_with(|| anchors(&read(&path)));
        match known.get(anchor) {
            None => problems.push(format!(
                "[{label}]({target}): {file} has no heading with the anchor '#{anchor}'"
            )),
            // A link written "MODEL.md: Heading" names the heading as it stands.
            Some(heading) => {
                let name = path.file_name().unwrap().to_string_lossy();
                if let Some(named) = label.strip_prefix(&format!("{name}: ")) {
                    if named != heading {
                        problems.push(format!(
                            "[{label}]({target}): the heading at '#{anchor}' reads '{heading}'"
                        ));
                    }
                }
            }
        }
    }
    assert!(
        problems.is_empty(),
        "docs/ODD.md's links:\n{}",
        problems.join("\n")
    );
    assert!(
        model_links >= 20,
        "docs/ODD.md points into docs/MODEL.md only {model_links} times"
    );
}

#[test]
fn odd_cites_files_that_exist() {
    let roots = [
        "src/",
        "tests/",
        "testbeds/",
        "experiments/",
        "docs/",
        "benches/",
    ];
    let mut cited = BTreeSet::new();
    for span in code_spans(&odd()) {
        // A path, maybe followed by an item ("src/model/robot.rs: Pose::after" is written
        // as two spans, but a path alone may end in ':' or ',').
        let path = span.trim_end_matches([':', ',', '.']);
        if roots.iter().any(|r| path.starts_with(r)) && !path.contains(char::is_whitespace) {
            cited.insert(path.to_string());
        }
    }
    assert!(
        cited.iter().any(|p| p.starts_with("src/")),
        "docs/ODD.md cites no source file"
    );
    let missing: Vec<&String> = cited
        .iter()
        .filter(|p| !root().join(p.trim_end_matches('/')).exists())
        .collect();
    assert!(
        missing.is_empty(),
        "docs/ODD.md cites files that do not exist: {missing:?}"
    );
}

/// Every `docs/MODEL.md, "Heading"` a source file cites (a comment or a message, across
/// line breaks) names a heading MODEL.md has, word for word.
#[test]
fn the_code_cites_headings_of_model_md_that_exist() {
    let model: Vec<String> = headings(&read(&root().join("docs/MODEL.md")))
        .into_iter()
        .map(|(_, h)| h)
        .collect();
    let mut missing = Vec::new();
    let mut cited = 0;
    for path in common::rust_files(&root().join("src")) {
        let text = read(&path);
        // Comment lines and string continuations joined, escaped quotes plain.
        let mut joined = String::new();
        for line in text.lines() {
            let t = line.trim_start();
            let t = t
                .strip_prefix("//!")
                .or_else(|| t.strip_prefix("///"))
                .or_else(|| t.strip_prefix("//"))
                .unwrap_or(t);
            joined.push_str(t.trim_end().trim_end_matches('\\').trim());
            joined.push(' ');
        }
        let joined = joined.replace("\\\"", "\"");
        let mut rest = joined.as_str();
        while let Some(at) = rest.find("docs/MODEL.md") {
            rest = &rest[at + "docs/MODEL.md".len()..];
            let after = rest.trim_start_matches([',', ' ']);
            let Some(quoted) = after.strip_prefix('"') else {
                continue;
            };
            let Some(end) = quoted.find('"') else {
                continue;
            };
            let heading = &quoted[..end];
            cited += 1;
            if !model.iter().any(|h| h == heading) {
                missing.push(format!("{}: \"{heading}\"", path.display()));
            }
        }
    }
    assert!(
        cited > 10,
        "found only {cited} citations: is the pattern still right?"
    );
    assert!(
        missing.is_empty(),
        "no such heading in MODEL.md:\n{}",
        missing.join("\n")
    );
}

#[test]
fn anchors_are_githubs() {
    let text = "# The model\n## k = ∞ and negative k\n## Figure 1.2's \"percentage effects\"\n\
                ```\n# not a heading\n```\n## Order within a step, and message delivery\n\
                ## The model\n";
    let a = anchors(text);
    for want in [
        "the-model",
        "k---and-negative-k",
        "figure-12s-percentage-effects",
        "order-within-a-step-and-message-delivery",
        "the-model-1",
    ] {
        assert!(a.contains_key(want), "{want} not among {a:?}");
    }
    assert_eq!(a.len(), 5);
    assert_eq!(
        links("see [MODEL.md: Memory](MODEL.md#memory) and `[x](y)`"),
        vec![(
            "MODEL.md: Memory".to_string(),
            "MODEL.md#memory".to_string()
        )]
    );
}
