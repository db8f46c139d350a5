//! The command line as a user meets it: `explain` traces a pixel, with a modelled driver bug
//! fixed if asked, refuses one outside the framebuffer, an unknown model and a bug the model
//! does not have, each refusal naming what was wrong, with exit status 2;
//! `run --list` into a pipe closed early ends without a panic; `bench --blend` refuses a format
//! it cannot target and a blend colour without four values.

use std::path::Path;
use std::process::{Command, Output};

fn umbra(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(args)
        .output()
        .expect("umbra runs")
}

fn corpus_scene() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases/corpus/snorm8-negative-fragment-colour.ron")
        .to_string_lossy()
        .into_owned()
}

#[test]
fn explain_traces_a_pixel_inside_the_framebuffer() {
    let out = umbra(&["explain", &corpus_scene(), "--pixel", "0,0"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert!(text.contains("read-back at command"), "{text}");
}

/// The dropped draw of llvmpipe's shortcut leaves the cleared depth; with the bug fixed the
/// profile gives the draw's.
#[test]
fn explain_predicts_a_profile_with_a_modelled_bug_fixed() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases/seen-again/draw-shortcut-through-depth.ron")
        .to_string_lossy()
        .into_owned();
    let depth = |fix: &[&str]| {
        let mut args = vec!["explain", &scene, "--pixel", "0,0", "--model", "llvmpipe"];
        args.extend(fix);
        let out = umbra(&args);
        assert_eq!(out.status.code(), Some(0), "{out:?}");
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        let line = text
            .lines()
            .find(|l| l.starts_with("read-back at command 3"));
        line.map(str::to_string).unwrap_or_else(|| panic!("{text}"))
    };
    assert!(
        depth(&[]).ends_with("(2600330, 0, 0, 1)"),
        "the cleared depth"
    );
    let fixed = depth(&["--fix", "gallivm-draw-shortcut"]);
    assert!(fixed.ends_with("(2097152, 0, 0, 1)"), "{fixed}");
    for (model, bug, says) in [
        (
            "softpipe",
            "gallivm-draw-shortcut",
            "not a bug the softpipe profile models",
        ),
        (
            "spec",
            "gallivm-draw-shortcut",
            "spec mode models no driver bug",
        ),
        (
            "llvmpipe",
            "no-such-bug",
            "\"no-such-bug\" is no modelled driver bug",
        ),
    ] {
        let out = umbra(&[
            "explain", &scene, "--pixel", "0,0", "--model", model, "--fix", bug,
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{out:?}");
        assert!(err.contains(says), "{err}");
    }
}

#[test]
fn explain_refuses_a_pixel_outside_the_framebuffer() {
    let out = umbra(&["explain", &corpus_scene(), "--pixel", "4000,0"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(
        err.contains("pixel 4000,0 is outside") && err.contains("snorm8-negative"),
        "{err}"
    );
}

#[test]
fn explain_refuses_an_unknown_model_listing_the_known_ones() {
    let out = umbra(&[
        "explain",
        &corpus_scene(),
        "--pixel",
        "0,0",
        "--model",
        "radeonsi",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(
        err.contains("'radeonsi'") && err.contains("llvmpipe, softpipe"),
        "{err}"
    );
}

#[test]
fn listing_into_a_closed_pipe_ends_quietly() {
    use std::io::Read;
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(["run", "--list", "--fuzz-cases", "100"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("umbra starts");
    // Read one line's worth, then close the pipe as `head -1` does.
    let mut first = [0u8; 8];
    let mut stdout = child.stdout.take().expect("stdout");
    stdout.read_exact(&mut first).expect("a listed case");
    drop(stdout);
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .expect("stderr")
        .read_to_string(&mut stderr)
        .expect("stderr readable");
    let status = child.wait().expect("umbra ends");
    assert!(status.success(), "{status:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn bench_blend_refuses_a_format_or_colour_it_cannot_use() {
    let out = umbra(&["bench", "--blend", "--blend-format", "d24s8"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(
        err.contains("--blend-format d24s8") && err.contains("rgba8-snorm"),
        "{err}"
    );
    let out = umbra(&["bench", "--blend", "--blend-color", "0.5,-1"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(err.contains("--blend-color takes four values"), "{err}");
}
