//! A spec's text as JSON: a byte-order mark skipped, a value that is not an object named as such, and serde's faults at their line and column; and the error every spec fault is.

use serde::de::DeserializeOwned;

/// A spec that cannot be used, and where the fault is.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{origin}{}: {message}", place(.position, .key))]
pub struct SpecError {
    /// The spec file, or the built-in spec's name.
    pub origin: String,
    /// Line and column, for a fault in the JSON itself.
    pub position: Option<(usize, usize)>,
    /// The key at fault, such as `axes.k[2]`, for a fault in a value.
    pub key: Option<String>,
    pub message: String,
}

/// `:line:column` and `: key`, as far as they are known.
fn place(position: &Option<(usize, usize)>, key: &Option<String>) -> String {
    let mut s = String::new();
    if let Some((line, column)) = position {
        s.push_str(&format!(":{line}:{column}"));
    }
    if let Some(key) = key {
        s.push_str(&format!(": {key}"));
    }
    s
}

/// Reads a spec's JSON into its raw struct. `origin` names the spec in messages.
pub(crate) fn read<T: DeserializeOwned>(origin: &str, text: &str) -> Result<T, SpecError> {
    // A byte-order mark is how some editors begin a UTF-8 file; it is not JSON.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if let Some(e) = not_an_object(origin, text) {
        return Err(e);
    }
    serde_json::from_str(text).map_err(|e| SpecError {
        origin: origin.to_string(),
        position: (e.line() > 0).then(|| (e.line(), e.column().max(1))),
        key: None,
        message: serde_message(&e),
    })
}

/// serde_json's message without its " at line L column C", which every caller gives as
/// `:L:C` after the file's name instead.
pub(crate) fn serde_message(e: &serde_json::Error) -> String {
    let text = e.to_string();
    let text = text.split(" at line ").next().unwrap_or("");
    // serde names our raw structs where a list stands for an object ("invalid length 0,
    // expected struct RawFile with 5 elements"): say what the user wrote instead.
    if text.contains("expected struct Raw") {
        if let Some(rest) = text.strip_prefix("invalid length ") {
            let n = rest.split(',').next().unwrap_or("");
            return format!("expected an object with named keys here, not a list of {n}");
        }
        if text.starts_with("invalid type: sequence") {
            return "expected an object with named keys here, not a list".to_string();
        }
    }
    text.to_string()
}

/// A spec whose JSON value is not an object (`[...]`, a number, a string), named as
/// such rather than by serde's "invalid type".
fn not_an_object(origin: &str, text: &str) -> Option<SpecError> {
    let (position, what) = not_an_object_at(text)?;
    Some(SpecError {
        origin: origin.to_string(),
        position: Some(position),
        key: None,
        message: format!(
            "a spec must be a JSON object ({{\"name\": ..., \"axes\": ...}}), not {what}"
        ),
    })
}

/// Where a JSON text's value starts (line, column) and what it is, if it is not an
/// object: for a file that must hold one (a spec, a claims file) to say so, rather
/// than serde's "invalid type" or "invalid length 0, expected struct ...".
pub(crate) fn not_an_object_at(text: &str) -> Option<((usize, usize), &'static str)> {
    let (before, first) = text.char_indices().find(|(_, c)| !c.is_whitespace())?;
    let what = match first {
        '{' => return None,
        '[' => "an array",
        '"' => "a string",
        '-' | '0'..='9' => "a number",
        't' | 'f' => "true or false",
        'n' => "null",
        _ => return None,
    };
    let line = text[..before].matches('\n').count() + 1;
    let column = text[..before]
        .rsplit('\n')
        .next()
        .map_or(0, |l| l.chars().count())
        + 1;
    Some(((line, column), what))
}

#[cfg(test)]
mod tests {
    /// A list where the file wants an object is named as the user wrote it, not by the
    /// raw struct serde reads it into.
    #[test]
    fn a_list_where_an_object_belongs_is_named_as_such() {
        use crate::analysis::claims::ClaimSet;
        let e = ClaimSet::parse("t.json", r#"{"claims": [[]]}"#).unwrap_err();
        let text = e.to_string();
        assert!(
            text.ends_with(": expected an object with named keys here, not a list of 0"),
            "{text}"
        );
        assert!(!text.contains("Raw"), "{text}");
        let e = ClaimSet::parse("t.json", r#"{"claims": [[1, 2]]}"#).unwrap_err();
        assert!(!e.to_string().contains("Raw"), "{e}");
    }
}
