//! umbra's own limits as a user meets them: a scene whose worst case is over
//! `--max-scene-memory` is refused before anything runs, with the estimate; a prediction past
//! `--oracle-timeout` is its own status (OTIMEOUT), never a hang, and is not minimized; a large
//! scene that stays within the limits is predicted without holding a texel per pixel.

use std::process::{Command, Output};

use crate::common;

fn umbra(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(args)
        .output()
        .expect("umbra runs")
}

fn write_scene(tag: &str, ron: &str) -> String {
    let dir = common::temp_dir(tag);
    let file = dir.join("scene.ron");
    std::fs::write(&file, ron).expect("scene written");
    file.to_string_lossy().into_owned()
}

/// 64 unused RGBA32F renderbuffers of 4096x4096: about 16 GiB of storage on a stack.
fn many_renderbuffers() -> String {
    let one = "(format: Rgba32f, width: 4096, height: 4096), ";
    format!(
        "(name: \"many\", default_framebuffer: (width: 4, height: 4), renderbuffers: [{}], commands: [ReadBack(Color)])",
        one.repeat(64)
    )
}

#[test]
fn a_scene_over_the_memory_limit_is_refused_with_its_estimate() {
    let file = write_scene("limits-memory", &many_renderbuffers());
    for args in [
        vec!["replay", &file],
        vec!["explain", &file, "--pixel", "0,0"],
        vec!["repro", &file],
    ] {
        let out = umbra(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
        assert!(
            err.contains("may need 16.00 GiB") && err.contains("--max-scene-memory"),
            "{args:?}: {err}"
        );
    }
    // A larger budget admits it.
    let out = umbra(&["replay", &file, "--max-scene-memory", "64"]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
}

#[test]
fn a_large_framebuffer_with_nothing_drawn_holds_no_texel_per_pixel() {
    let text = "(name: \"big\", default_framebuffer: (width: 4096, height: 4096), commands: [])";
    let file = write_scene("limits-big", text);
    let out = umbra(&["replay", &file]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    // New storage is one texel until written (it was 4.3 GB, a texel per pixel, before).
    let scene = umbra_cases::parse(text, "big.ron").expect("a valid scene");
    let p = umbra_oracle::predict(&scene, umbra_oracle::Model::GL_SPEC);
    assert!(p.peak_texels <= 16, "{} texels held", p.peak_texels);
}

#[test]
fn an_oracle_timeout_is_its_own_status_and_is_not_minimized() {
    let out_dir = common::temp_dir("limits-timeout");
    let out = umbra(&[
        "fuzz",
        "--backend",
        "fault:incr-wrap",
        "--cases",
        "3",
        "--oracle-timeout",
        "0",
        "--out",
        &out_dir.to_string_lossy(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    assert!(text.contains("OTIMEOUT"), "{text}");
    let junit = std::fs::read_to_string(out_dir.join("junit.xml")).unwrap_or_default();
    assert!(junit.contains("type=\"OTIMEOUT\""), "{junit}");
}
