//! `umbra repro --emit c`: the emitted programs build with gcc, run on llvmpipe, and exit as
//! umbra judges the scene there (0 for a pass, 1 for a failure listed in
//! expectations/gl-llvmpipe.ron). Skipped without gcc or the EGL/GL development files, unless
//! UMBRA_REQUIRE_BACKENDS=1.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use umbra::harness::{expectations, suite};
use umbra_backends::Stack;
use umbra_cases::ir::Scene;

use crate::common;

/// gcc and the headers and libraries the program includes and links, or why not.
fn toolchain() -> Result<(), String> {
    let gcc = Command::new("gcc").arg("--version").output();
    if !gcc.is_ok_and(|o| o.status.success()) {
        return Err("gcc is missing".into());
    }
    for h in ["/usr/include/EGL/egl.h", "/usr/include/GL/glext.h"] {
        if !Path::new(h).exists() {
            return Err(format!(
                "{h} is missing (Debian packages libegl-dev, libgl-dev)"
            ));
        }
    }
    Ok(())
}

fn repro(file: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(["repro", "--emit", "c"])
        .arg(file)
        .output()
        .expect("umbra runs")
}

/// Writes `scene` as RON, emits it as C, builds it; the executable's path.
fn build(dir: &Path, scene: &Scene) -> PathBuf {
    let ron = dir.join(format!("{}.ron", scene.name));
    std::fs::write(&ron, umbra_cases::to_ron(scene)).expect("scene written");
    let out = repro(&ron);
    assert!(
        out.status.success(),
        "umbra repro failed for {}: {}",
        scene.name,
        String::from_utf8_lossy(&out.stderr)
    );
    let c = dir.join(format!("{}.c", scene.name));
    std::fs::write(&c, &out.stdout).expect("C written");
    let exe = dir.join(&scene.name);
    let cc = Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Werror", "-O1", "-o"])
        .arg(&exe)
        .arg(&c)
        .args(["-lEGL", "-lGL", "-lm"])
        .output()
        .expect("gcc runs");
    assert!(
        cc.status.success(),
        "gcc failed on {}:\n{}",
        c.display(),
        String::from_utf8_lossy(&cc.stderr)
    );
    exe
}

/// Runs a built program on a GL stack: its exit status and output; `None` when no driver
/// opened.
fn run_on(exe: &Path, stack: &Stack) -> Option<(i32, String)> {
    let out = Command::new(exe)
        .envs(&stack.env)
        .env("LP_NUM_THREADS", "0")
        .output()
        .expect("the program runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let code = out.status.code().unwrap_or(-1);
    if code == 3 {
        common::skip(&format!("no EGL/GL driver for {}: {text}", stack.name()));
        return None;
    }
    let driver = stack.name().trim_start_matches("gl-");
    assert!(text.contains(driver), "not running on {driver}:\n{text}");
    Some((code, text))
}

fn run_llvmpipe(exe: &Path) -> Option<(i32, String)> {
    run_on(exe, &Stack::gl_llvmpipe())
}

fn scene(name: &str) -> Scene {
    suite::all(suite::TEST_SIZE)
        .expect("the suite loads")
        .into_iter()
        .find(|c| c.scene.name == name)
        .unwrap_or_else(|| panic!("no scene {name} in the suite"))
        .scene
}

/// What umbra says about a scene on a stack: listed in its expectations file = fails (1).
/// `None` for a failure listed as intermittent: a standalone program need not show it.
fn umbra_exit_on(name: &str, stack: &Stack) -> Option<i32> {
    let known = expectations::load(stack).expect("expectations load");
    match known.is_known(name) {
        Some(k) if k.intermittent => None,
        k => Some(i32::from(k.is_some())),
    }
}

fn umbra_exit(name: &str) -> Option<i32> {
    umbra_exit_on(name, &Stack::gl_llvmpipe())
}

#[test]
fn emitted_c_exits_as_umbra_judges_on_llvmpipe() {
    if let Err(why) = toolchain() {
        common::skip(&why);
        return;
    }
    let dir = common::temp_dir("repro-run");
    // The lecture's stencil receiver passes on llvmpipe, and so does a negative SNORM colour
    // (read back raw: the program turns CLAMP_READ_COLOR off as the backend does); the SNORM
    // conversion corpus case is a known llvmpipe failure (-2 stores -128, not -127).
    for (name, want) in [
        ("effect-stencil-receiver", 0),
        ("corpus-snorm8-negative-fragment-colour", 0),
        ("corpus-measured-snorm-conversion", 1),
    ] {
        assert_eq!(
            umbra_exit(name),
            Some(want),
            "{name}: umbra's verdict changed"
        );
        let exe = build(&dir, &scene(name));
        let Some((code, text)) = run_llvmpipe(&exe) else {
            return;
        };
        assert_eq!(code, want, "{name}: exit status, output:\n{text}");
        if want == 0 {
            assert!(text.contains("PASS"), "{name}:\n{text}");
        } else {
            // The second draw's texel fails first: its green channel, -2, stored as -128.
            assert!(
                text.contains("FAIL: commands[7] (ReadBack(Color)): texel (1,0)"),
                "{name}:\n{text}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn snorm_allowed_sets_follow_the_spec() {
    // Constant (-0.5, -1.0, 0.5, 1.0) into RGBA8_SNORM, blending off: GL 4.6 §2.3.5.2 stores
    // 127 f rounded either way, so -63.5 -> [-64, -63], -127 exactly, 63.5 -> [63, 64], 127
    // exactly: one alternative, lo and hi per channel, for the only texel.
    let s = scene("corpus-snorm8-negative-fragment-colour");
    let c = umbra::repro::emit(&s).expect("the scene is supported");
    let table = c
        .split("static const struct alternative alts_2[] = {")
        .nth(1)
        .and_then(|t| t.split("};").next())
        .expect("the allowed table of command 2");
    assert_eq!(
        table.trim(),
        "{{-64.0, -127.0, 63.0, 127.0}, {-63.0, -127.0, 64.0, 127.0}},"
    );
    assert!(c.contains("static const unsigned short texel_set_2[] = {\n    0};"));
}

#[test]
fn unsupported_programs_exit_2_naming_the_command() {
    let dir = common::temp_dir("repro-unsupported");
    let s = suite::all(suite::TEST_SIZE)
        .expect("the suite loads")
        .into_iter()
        .map(|c| c.scene)
        .find(|s| {
            s.commands.iter().any(|c| {
                matches!(c, umbra_cases::ir::Command::Draw(d)
                    if matches!(d.program, umbra_cases::ir::Program::DepthOfField(_)))
            })
        })
        .expect("a depth-of-field scene in the suite");
    let ron = dir.join("dof.ron");
    std::fs::write(&ron, umbra_cases::to_ron(&s)).expect("scene written");
    let out = repro(&ron);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        out.stdout.is_empty(),
        "no C on stdout for an unsupported scene"
    );
    assert!(
        err.contains("commands[") && err.contains("not supported"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every scene of the suite that the emitter supports, on every GL stack: the program's exit
/// status is umbra's verdict there (slow: one gcc per scene; `cargo test -- --ignored`).
#[test]
#[ignore]
fn every_supported_scene_agrees_with_umbra_on_gl_stacks() {
    if let Err(why) = toolchain() {
        common::skip(&why);
        return;
    }
    let dir = common::temp_dir("repro-all");
    let stacks = [Stack::gl_llvmpipe(), Stack::gl_softpipe(), Stack::gl_zink()];
    let (mut agree, mut unsupported, mut intermittent) = (0, 0, 0);
    let mut disagree = Vec::new();
    for case in suite::all(suite::TEST_SIZE).expect("the suite loads") {
        let s = case.scene;
        if umbra::repro::emit(&s).is_err() {
            unsupported += 1;
            continue;
        }
        let exe = build(&dir, &s);
        for stack in &stacks {
            let Some((code, text)) = run_on(&exe, stack) else {
                return;
            };
            let want = umbra_exit_on(&s.name, stack);
            if want.is_none() {
                intermittent += 1;
            } else if Some(code) == want {
                agree += 1;
            } else {
                let first = text.lines().find(|l| l.starts_with("FAIL")).unwrap_or("");
                disagree.push(format!(
                    "{} on {}: exit {code}: {first}",
                    s.name,
                    stack.name()
                ));
            }
        }
    }
    eprintln!(
        "{agree} agree, {unsupported} scenes unsupported, {intermittent} intermittent, {} disagree",
        disagree.len()
    );
    assert!(disagree.is_empty(), "{}", disagree.join("\n"));
    let _ = std::fs::remove_dir_all(&dir);
}
