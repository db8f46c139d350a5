//! The command line as a user meets it: `explain` traces a pixel, refuses one outside the
//! framebuffer and an unknown model, each refusal naming what was wrong, with exit status 2.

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
