//! Regression files: the generated cases that failed, one line each in proptest's persistence
//! format (`cc <ChaCha key in hex> # comment`), replayed before any new case. A line's key
//! regenerates its plan ([`super::plan_tree`]); the comment names the case and its failure.

/// One persisted failure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Regression {
    pub key: [u8; 32],
    /// The case name (`gen-<seed>-<index>`), the first word of the comment.
    pub name: String,
}

/// The line persisting case `name` drawn with `key`; `why` becomes the rest of the comment.
pub fn line(key: &[u8; 32], name: &str, why: &str) -> String {
    let hex: String = key.iter().map(|b| format!("{b:02x}")).collect();
    let why = why.lines().next().unwrap_or("");
    format!("cc {hex} # {name}: {why}")
}

/// The regressions of a file's text. Blank lines and lines starting with `#` are comments; any
/// other line that is not `cc <64 hex digits>` is an error naming its line number.
pub fn parse(text: &str) -> Result<Vec<Regression>, String> {
    let mut out = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let (seed, comment) = l.split_once('#').unwrap_or((l, ""));
        let bad = || {
            format!(
                "line {}: expected `cc <64 hex digits> # name`, got `{raw}`",
                n + 1
            )
        };
        let hex = seed.trim().strip_prefix("cc ").ok_or_else(bad)?.trim();
        if hex.len() != 64 || !hex.is_ascii() {
            return Err(bad());
        }
        let mut key = [0u8; 32];
        for (i, b) in key.iter_mut().enumerate() {
            *b = u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).map_err(|_| bad())?;
        }
        let name = comment
            .split_whitespace()
            .next()
            .map(|w| w.trim_end_matches(':').to_string())
            .filter(|w| !w.is_empty())
            .unwrap_or_else(|| format!("regression-{}", &hex[..8]));
        out.push(Regression { key, name });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_parses_back_to_its_key_and_name() {
        let key = crate::strategy::case_key(3, 17);
        let l = line(&key, "gen-3-17", "FAIL: pixel (0,0)\nmore");
        assert!(l.starts_with("cc ") && l.ends_with("# gen-3-17: FAIL: pixel (0,0)"));
        let text = format!("# comment\n\n{l}\n");
        assert_eq!(
            parse(&text),
            Ok(vec![Regression {
                key,
                name: "gen-3-17".into()
            }])
        );
    }

    #[test]
    fn malformed_lines_are_refused_with_their_number() {
        let e = parse("# ok\ncc 12 # short\n").expect_err("refused");
        assert!(e.starts_with("line 2:"), "{e}");
        let e = parse("xx 00\n").expect_err("refused");
        assert!(e.starts_with("line 1:"), "{e}");
    }
}
