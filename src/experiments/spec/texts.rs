//! A spec's free texts checked before its values: the name, which names the output folder, and every text a picture may draw, which XML must be able to carry.

/// A character as a message shows it: itself if printable, else its code point.
fn shown(c: char) -> String {
    if c.is_control() {
        format!("the control character U+{:04X}", c as u32)
    } else {
        format!("'{c}'")
    }
}

/// Why `name` cannot name an output folder, saying which character is wrong.
pub(super) fn bad_name(name: &str) -> Option<String> {
    let name = name.trim();
    if name.is_empty() {
        return Some("must not be empty (it names the output folder)".to_string());
    }
    if name == "." || name == ".." {
        return Some(format!(
            "must be a plain name, not '{name}' (it names the output folder)"
        ));
    }
    let c = name
        .chars()
        .find(|&c| c == '/' || c == '\\' || c.is_control())?;
    Some(format!(
        "must be a plain name (it names the output folder), without {}",
        shown(c)
    ))
}

/// Why `text` cannot be drawn: a control character other than a tab or a line break,
/// which XML 1.0 cannot hold even escaped, so an SVG holding it opens in no viewer.
pub(super) fn bad_text(text: &str) -> Option<String> {
    let c = text
        .chars()
        .find(|&c| c.is_control() && !matches!(c, '\t' | '\n' | '\r'))?;
    Some(format!(
        "holds {}, which a picture's SVG cannot carry; remove it",
        shown(c)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_say_which_character_is_wrong() {
        assert_eq!(bad_name("ok-name"), None);
        assert!(bad_name(" ").unwrap().starts_with("must not be empty"));
        assert!(bad_name("..").unwrap().contains("not '..'"));
        assert!(bad_name("a/b").unwrap().ends_with("without '/'"));
        assert!(bad_name("a\\b").unwrap().ends_with("without '\\'"));
        assert!(bad_name("a\u{0}b").unwrap().ends_with("U+0000"));
    }

    #[test]
    fn a_control_character_in_a_text_is_named() {
        assert_eq!(bad_text("Fig 1.3\twith a tab"), None);
        assert_eq!(
            bad_text("a\u{0}b").unwrap(),
            "holds the control character U+0000, which a picture's SVG cannot carry; remove it"
        );
    }
}
