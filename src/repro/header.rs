//! The header of a repro written for a failure: which stack failed (its environment and
//! driver), how, and the rule it broke, as a C comment above the emitted program.

/// What the report knows of a failure.
#[derive(Debug, Clone, Default)]
pub struct Failure {
    pub scene: String,
    pub stack: String,
    /// The variables (and EGL device) that select the stack's driver, as `KEY=VALUE ...`.
    pub selection: String,
    /// `KEY=VALUE ` prefixes for the command line, when the stack is selected by variables only.
    pub run_prefix: Option<String>,
    /// The renderer and version the stack reported, when known.
    pub driver: Option<String>,
    /// The status word (FAIL, CRASH, TIMEOUT).
    pub status: String,
    /// The rule(s) broken: the signature's parts, or the first mismatch.
    pub rule: String,
    /// The first mismatch, in words.
    pub detail: String,
}

/// The comment block that starts the repro of `f`.
pub fn header(f: &Failure) -> String {
    let mut lines = vec![
        format!("umbra repro of a {} on stack '{}'", f.status, f.stack),
        format!("Scene: {}", f.scene),
        format!("Stack environment: {}", f.selection),
    ];
    if let Some(d) = &f.driver {
        lines.push(format!("Driver: {d}"));
    }
    lines.push(format!("Broken rule: {}", f.rule));
    lines.push(format!("First mismatch: {}", f.detail));
    if let Some(prefix) = &f.run_prefix {
        lines.push(format!("Run on that stack: {prefix}./repro"));
    }
    let mut c = String::from("/*\n");
    for l in lines {
        c.push_str(" * ");
        c.push_str(&comment(&l));
        c.push('\n');
    }
    c.push_str(" */\n");
    c
}

/// `s` as comment text: `*/` broken up, `§` spelled `sec. `, other non-ASCII characters `?`.
fn comment(s: &str) -> String {
    s.replace("*/", "* /")
        .replace('§', "sec. ")
        .chars()
        .map(|c| {
            if c.is_ascii_graphic() || c == ' ' {
                c
            } else {
                '?'
            }
        })
        .collect()
}

/// The program of `scene` under the header of `f`, or why the emitter refuses it.
pub fn emit_failure(
    scene: &umbra_cases::ir::Scene,
    f: &Failure,
) -> Result<String, super::Unsupported> {
    Ok(header(f) + &super::emit(scene)?)
}
