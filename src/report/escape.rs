//! One escaper for the report's markup (index.html and junit.xml): quick-xml's escaping of
//! `& < > " '` (and of a carriage return, as a character reference), after replacing the
//! control characters XML 1.0 forbids, which no escape can carry, by their `\u{..}` spelling.

use std::fmt::Write as _;

/// `s` escaped for element content and attribute values of HTML and XML.
pub fn markup(s: &str) -> String {
    let allowed = |c: char| {
        matches!(c, '\t' | '\n' | '\r') || (c >= ' ' && c != '\u{FFFE}' && c != '\u{FFFF}')
    };
    if s.chars().all(allowed) {
        return quick_xml::escape::escape(s).into_owned();
    }
    let mut clean = String::with_capacity(s.len());
    for c in s.chars() {
        if allowed(c) {
            clean.push(c);
        } else {
            let _ = write!(clean, "\\u{{{:x}}}", c as u32);
        }
    }
    quick_xml::escape::escape(&clean).into_owned()
}

#[cfg(test)]
mod tests {
    use super::markup;

    #[test]
    fn escapes_the_five_markup_characters() {
        assert_eq!(
            markup(r#"a<b>&"c"'d'"#),
            "a&lt;b&gt;&amp;&quot;c&quot;&apos;d&apos;"
        );
    }

    #[test]
    fn spells_forbidden_control_characters_and_keeps_whitespace() {
        // A carriage return stays one as a character reference (XML parsers would normalize a raw one).
        assert_eq!(
            markup("x\u{1}y\t\n\r\u{FFFF}"),
            "x\\u{1}y\t\n&#13;\\u{ffff}"
        );
    }

    #[test]
    fn leaves_plain_text_alone() {
        assert_eq!(markup("stencil INCR é"), "stencil INCR é");
    }
}
