//! Stack definitions from the command line (`--stack NAME=KIND,KEY=VALUE,...`, or a bare
//! `KIND:KEY=VALUE,...` in `--stacks`) and from stack files (a RON list of stacks, one entry per
//! stack). Every refusal names the definition it refuses.

use std::path::Path;

use umbra_backends::{Kind, Stack};

/// The keys a definition takes besides environment variables.
const KEYS: [&str; 5] = ["adapter", "device", "driver", "expectations", "package"];

/// A `--stacks` item: a stack of `user`, a built-in, a bare kind, or `KIND:KEY=VALUE,...`.
pub fn named(spec: &str, user: &[Stack]) -> Result<Stack, String> {
    if let Some(s) = user.iter().find(|s| s.name == spec) {
        return Ok(s.clone());
    }
    if let Some(s) = Stack::from_name(spec) {
        return Ok(s);
    }
    match spec.split_once(':') {
        Some((kind, options)) => {
            let mut stack = Stack::new(&report_name(spec), kind_named(kind, spec)?);
            apply_all(&mut stack, options, spec)?;
            checked(stack, spec)
        }
        None => {
            let mut names = Stack::known_names();
            names.extend(user.iter().map(|s| s.name.clone()));
            Err(format!(
                "unknown stack '{spec}' (stacks: {}; or KIND:KEY=VALUE,... with a kind of {})",
                names.join(", "),
                kind_names()
            ))
        }
    }
}

/// A stack as one argument names it: its RON definition (as workers and benchmark children get
/// it) or a `--stacks` item.
pub fn from_arg(text: &str) -> Result<Stack, String> {
    if text.starts_with('(') {
        Stack::from_ron(text).and_then(|s| {
            let what = format!("stack '{}'", s.name);
            checked(s, &what)
        })
    } else {
        named(text, &[])
    }
}

/// A `--stack NAME=KIND,KEY=VALUE,...` definition.
pub fn parse_definition(text: &str) -> Result<Stack, String> {
    let refuse = |why: String| format!("stack definition '{text}': {why}");
    let (name, rest) = text
        .split_once('=')
        .ok_or_else(|| refuse("expected NAME=KIND,KEY=VALUE,...".into()))?;
    let (kind, options) = rest.split_once(',').unwrap_or((rest, ""));
    let kind = Kind::from_name(kind)
        .ok_or_else(|| refuse(format!("unknown kind '{kind}' (kinds: {})", kind_names())))?;
    let mut stack = Stack::new(name, kind);
    apply_all(&mut stack, options, text)?;
    checked(stack, text)
}

/// The stacks of a stack file: a RON list of stack entries.
pub fn load_file(path: &Path) -> Result<Vec<Stack>, String> {
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("stack file {}: {e}", path.display()))?;
    let stacks: Vec<Stack> = ron::from_str(&text).map_err(|e| {
        format!(
            "stack file {}:{}:{}: {} (each entry: (name: \"...\", kind: gl | vulkan | wgpu-gl, \
             env: {{\"VAR\": \"value\"}}, device: Some(\"...\"), adapter: Some(\"...\"), ...))",
            path.display(),
            e.span.start.line,
            e.span.start.col,
            e.code
        )
    })?;
    stacks
        .into_iter()
        .map(|s| {
            let what = format!("stack file {}: stack '{}'", path.display(), s.name);
            checked(s, &what)
        })
        .collect()
}

/// `--stacks` values as clap split them at commas, rejoined where a piece is a `KEY=VALUE`
/// option of the `KIND:KEY=VALUE` before it.
pub fn rejoin(pieces: &[String]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for p in pieces {
        match out.last_mut() {
            Some(last) if p.contains('=') && !p.contains(':') && last.contains(':') => {
                last.push(',');
                last.push_str(p);
            }
            _ => out.push(p.clone()),
        }
    }
    out
}

/// The stacks a command runs: `names` (built-ins, bare kinds, `KIND:...`, or stacks of the
/// files), then the `definitions`; with neither, every stack of the files, or the built-ins.
pub fn select(
    names: &[String],
    definitions: &[String],
    files: &[impl AsRef<Path>],
) -> Result<Vec<Stack>, String> {
    let mut user = Vec::new();
    for f in files {
        user.extend(load_file(f.as_ref())?);
    }
    let mut stacks: Vec<Stack> = if names.is_empty() && definitions.is_empty() {
        if user.is_empty() {
            Stack::builtins()
        } else {
            user.clone()
        }
    } else {
        rejoin(names)
            .iter()
            .map(|n| named(n, &user))
            .collect::<Result<_, _>>()?
    };
    for d in definitions {
        stacks.push(parse_definition(d)?);
    }
    for (i, s) in stacks.iter().enumerate() {
        if stacks[..i].iter().any(|t| t.name == s.name) {
            return Err(format!("stack '{}' is named twice", s.name));
        }
    }
    Ok(stacks)
}

fn kind_names() -> String {
    let names: Vec<&str> = Kind::ALL.iter().map(|k| k.name()).collect();
    names.join(", ")
}

fn kind_named(kind: &str, what: &str) -> Result<Kind, String> {
    Kind::from_name(kind).ok_or_else(|| {
        format!(
            "stack '{what}': unknown kind '{kind}' (kinds: {})",
            kind_names()
        )
    })
}

fn apply_all(stack: &mut Stack, options: &str, what: &str) -> Result<(), String> {
    for option in options.split(',').filter(|o| !o.is_empty()) {
        let (key, value) = option.split_once('=').ok_or_else(|| {
            format!("stack definition '{what}': option '{option}' is not KEY=VALUE")
        })?;
        apply(stack, key, value)
            .map_err(|why| format!("stack definition '{what}': option '{option}': {why}"))?;
    }
    Ok(())
}

fn apply(stack: &mut Stack, key: &str, value: &str) -> Result<(), String> {
    let value = value.to_string();
    match key {
        "adapter" => stack.adapter = Some(value),
        "device" => stack.device = Some(value),
        "driver" => stack.driver = Some(value),
        "expectations" => stack.expectations = Some(value),
        "package" => stack.package = Some(value),
        k if is_env_name(k) => {
            if stack.env.insert(k.to_string(), value).is_some() {
                return Err(format!("{k} is set twice"));
            }
        }
        k => {
            return Err(format!(
                "unknown key '{k}' (keys: {}, or an environment variable in capitals)",
                KEYS.join(", ")
            ))
        }
    }
    Ok(())
}

/// Whether a stack name may hold `c`: names become report directories.
fn is_name_char(c: char) -> bool {
    !(c.is_whitespace() || c.is_control() || matches!(c, '/' | '\\'))
}

/// The name of a stack defined inline in `--stacks`: the definition, with what a directory name
/// cannot hold replaced by '_'.
fn report_name(spec: &str) -> String {
    spec.chars()
        .map(|c| if is_name_char(c) { c } else { '_' })
        .collect()
}

/// An environment variable's name as drivers read them: capitals, digits and underscores.
fn is_env_name(k: &str) -> bool {
    k.starts_with(|c: char| c.is_ascii_uppercase() || c == '_')
        && k.chars()
            .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
}

/// The stack, or why its definition is refused.
fn checked(stack: Stack, what: &str) -> Result<Stack, String> {
    let refuse = |why: String| Err(format!("{what}: {why}"));
    if stack.name.is_empty() {
        return refuse("the stack has no name".into());
    }
    if let Some(c) = stack.name.chars().find(|&c| !is_name_char(c)) {
        return refuse(format!(
            "the name '{}' contains {c:?} (names become report directories)",
            stack.name
        ));
    }
    if stack.device.is_some() && stack.kind != Kind::Gl {
        return refuse(format!(
            "device selects an EGL device for kind gl; this is kind {} (use adapter)",
            stack.kind.name()
        ));
    }
    if stack.adapter.is_some() && stack.kind == Kind::Gl {
        return refuse("adapter selects a wgpu adapter; kind gl takes device".into());
    }
    if let Some(k) = stack.env.keys().find(|k| !is_env_name(k)) {
        return refuse(format!("'{k}' is not an environment variable name"));
    }
    for (field, value) in [
        ("adapter", &stack.adapter),
        ("device", &stack.device),
        ("driver", &stack.driver),
        ("expectations", &stack.expectations),
    ] {
        if value.as_deref() == Some("") {
            return refuse(format!("{field} is empty"));
        }
    }
    if let Some(d) = &stack.driver {
        let known = ["llvmpipe", "softpipe", "zink", "lavapipe", "swiftshader"];
        if !known.contains(&d.as_str()) {
            return refuse(format!(
                "driver '{d}' is not one umbra recognizes ({})",
                known.join(", ")
            ));
        }
    }
    Ok(stack)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_definition_sets_kind_keys_and_variables() {
        let s = parse_definition("new=gl,LD_LIBRARY_PATH=/opt/mesa/lib,GALLIUM_DRIVER=softpipe")
            .expect("valid");
        assert_eq!(s.name, "new");
        assert_eq!(s.kind, Kind::Gl);
        assert_eq!(s.env["LD_LIBRARY_PATH"], "/opt/mesa/lib");
        assert_eq!(s.env["GALLIUM_DRIVER"], "softpipe");
        let v = named("vulkan:adapter=SwiftShader", &[]).expect("valid");
        assert_eq!(
            (v.kind, v.adapter.as_deref()),
            (Kind::Vulkan, Some("SwiftShader"))
        );
    }

    #[test]
    fn every_malformed_definition_is_refused_naming_it() {
        for bad in [
            "nokind",
            "x=",
            "x=metal",
            "x=gl,adapter=llvmpipe",
            "x=vulkan,device=renderD128",
            "x=gl,colour=red",
            "x=gl,GALLIUM_DRIVER",
            "x=gl,GALLIUM_DRIVER=a,GALLIUM_DRIVER=b",
            "x=gl,driver=radeonsi",
            "x=gl,device=",
            "=gl",
            "a/b=gl",
        ] {
            let e = parse_definition(bad).expect_err(bad);
            assert!(e.contains(bad), "{bad}: {e}");
        }
        for bad in ["metal:adapter=x", "vulkan:colour=red", "gl-radeonsi"] {
            let e = named(bad, &[]).expect_err(bad);
            assert!(e.contains(bad), "{bad}: {e}");
        }
    }

    #[test]
    fn stacks_items_keep_their_options() {
        let pieces: Vec<String> = ["gl", "vulkan:adapter=x", "VK_LOADER_DEBUG=all", "wgpu-gl"]
            .map(String::from)
            .into();
        assert_eq!(
            rejoin(&pieces),
            ["gl", "vulkan:adapter=x,VK_LOADER_DEBUG=all", "wgpu-gl"]
        );
    }

    #[test]
    fn a_stack_file_is_read_and_its_errors_positioned() {
        let dir = std::env::temp_dir().join(format!("umbra-stack-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let good = dir.join("good.ron");
        std::fs::write(
            &good,
            r#"[(name: "mine", kind: gl, env: {"GALLIUM_DRIVER": "softpipe"})]"#,
        )
        .expect("written");
        let stacks = load_file(&good).expect("valid file");
        assert_eq!(stacks[0].env["GALLIUM_DRIVER"], "softpipe");
        let chosen = select(&["mine".into()], &[], &[&good]).expect("named from the file");
        assert_eq!(chosen, stacks);
        let bad = dir.join("bad.ron");
        std::fs::write(&bad, r#"[(name: "mine", kind: gl, colour: "red")]"#).expect("written");
        let e = load_file(&bad).expect_err("unknown field");
        assert!(e.contains("bad.ron:1:") && e.contains("colour"), "{e}");
        let bad_kind = dir.join("kind.ron");
        std::fs::write(&bad_kind, r#"[(name: "mine", kind: metal)]"#).expect("written");
        assert!(load_file(&bad_kind).expect_err("kind").contains("kind.ron"));
        let twice = select(&["gl".into(), "gl".into()], &[], &[] as &[&Path]);
        assert!(twice.expect_err("twice").contains("'gl'"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
