//! Failures traced to the driver bugs the profiles model (src/harness/attribution.rs): a known
//! bug is itself in whatever command it shows, because its profile, predicted with the bug
//! fixed, conforms. Judged on the profile's own output (the driver as its profile predicts it,
//! no driver needed), and on the drivers with the known bugs that generated cases met through
//! other commands (cases/seen-again/, from seed 2).

use crate::common;
use umbra::harness::expectations::{self, Expectations, KnownFailure};
use umbra::harness::judge::{judge_output, judge_profile, judge_worker};
use umbra::harness::stacks::{self, Judging};
use umbra::report::case::Status;
use umbra_backends::Stack;
use umbra_cases::ir::{RunOutput, Scene, Texels};
use umbra_oracle::range::Range;
use umbra_oracle::store::Texel;
use umbra_oracle::verdict::judge;
use umbra_oracle::{predict, Driver, DriverBug, Model};

/// The stacks whose expectations name modelled bugs, with their judging models.
fn stacks() -> Vec<(Stack, Judging)> {
    [
        Stack::gl_llvmpipe(),
        Stack::gl_softpipe(),
        Stack::gl_zink(),
        Stack::wgpu_vulkan(),
        Stack::wgpu_gl(),
    ]
    .into_iter()
    .map(|s| {
        let judging = Judging {
            column: s.name().to_string(),
            spec: stacks::spec_model(&s),
            profile: stacks::profile_model(&s),
        };
        (s, judging)
    })
    .collect()
}

/// The stack's entries for `bug`, as if found in other scenes and with no signature: only the
/// modelled bug itself can excuse a failure with them.
fn only_by_model(known: &Expectations, bug: DriverBug) -> Expectations {
    let known_failures = known
        .known_failures
        .iter()
        .filter(|k| k.model == Some(bug))
        .map(|k| KnownFailure {
            scene: "listed-elsewhere".into(),
            signature: vec![],
            ..k.clone()
        })
        .collect();
    Expectations {
        known_failures,
        ..Expectations::default()
    }
}

fn load(path: &str) -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let mut scene =
        umbra_cases::load_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    scene.name = "not-listed-anywhere".into();
    scene
}

/// The profile's prediction as the driver's output (a texel it leaves open, storage never
/// written, read as 0), and whether the spec rejects it.
fn profile_output(scene: &Scene, judging: &Judging) -> Option<(RunOutput, bool)> {
    let mut profile = predict(scene, judging.profile?);
    for r in &mut profile.readbacks {
        for t in &mut r.plane.texels {
            if !t.is_exact() {
                *t = Texel::exact([Range::exact(0.0); 4]);
            }
        }
    }
    let out = profile.as_run_output()?;
    let fails = !judge(&predict(scene, judging.spec), &out).passed();
    Some((out, fails))
}

/// Every modelled bug an expectations entry names: its minimized scene, judged on its profile's
/// output under another name and with no signature listed, is that bug. Fails when a bug's
/// fixed path is missing (the prediction does not change) or does not conform.
#[test]
fn every_listed_modelled_bug_is_itself_in_its_minimized_scene() {
    let mut checked = Vec::new();
    for (stack, judging) in stacks() {
        let known = expectations::load(&stack).expect("the expectations file parses");
        for bug in known.modelled_bugs() {
            let entry = known
                .known_failures
                .iter()
                .find(|k| k.model == Some(bug))
                .expect("modelled_bugs lists only named bugs");
            let scene = load(&entry.minimized);
            let Some((out, true)) = profile_output(&scene, &judging) else {
                panic!(
                    "{}: {bug}: the profile's prediction of {} is exact and fails the spec",
                    stack.name(),
                    entry.minimized
                );
            };
            let r = judge_output(&scene, &judging, &out, &only_by_model(&known, bug));
            assert_eq!(
                r.status,
                Status::ExpectedFail,
                "{}: {bug} in {}: {}",
                stack.name(),
                entry.minimized,
                r.detail
            );
            assert!(
                r.detail.contains(&format!("modelled bug {bug}")),
                "{}",
                r.detail
            );
            checked.push(bug);
        }
    }
    for bug in DriverBug::ALL {
        assert!(checked.contains(&bug), "{bug}: no expectation names it");
    }
}

/// The failure is the bug's only while the driver gives what its profile predicts, and only
/// for the bug that does it: another texel value, or only other bugs listed, is a failure.
#[test]
fn a_failure_is_the_modelled_bug_only_where_the_profile_predicts_it() {
    let (stack, judging) = stacks().remove(0);
    let known = expectations::load(&stack).expect("the expectations file parses");
    let scene = load("cases/seen-again/draw-shortcut-through-depth.ron");
    let (out, fails) = profile_output(&scene, &judging).expect("an exact profile");
    assert!(fails, "the profile's output fails the spec");
    let bug = DriverBug::GallivmDrawShortcut;
    let r = judge_output(&scene, &judging, &out, &only_by_model(&known, bug));
    assert_eq!(r.status, Status::ExpectedFail, "{}", r.detail);
    // Listed under another modelled bug only: not explained.
    let other = only_by_model(&known, DriverBug::GallivmSnormBlend);
    let r = judge_output(&scene, &judging, &out, &other);
    assert_eq!(r.status, Status::Fail, "{}", r.detail);
    // A failing texel that is not what the profile predicts (exactly): not the modelled bug.
    let spec = predict(&scene, judging.spec);
    let verdict = judge(&spec, &out);
    let m = verdict.mismatches.first().expect("a mismatch");
    let profile = predict(&scene, Model::profile(Driver::Llvmpipe));
    let predicted = profile.readbacks.iter().find(|r| r.command == m.command);
    let exact = predicted.is_some_and(|r| r.plane.texel(m.x, m.y).is_exact());
    assert!(exact, "the profile predicts the failing texel exactly");
    let mut changed = out.clone();
    let r = changed
        .readbacks
        .iter_mut()
        .find(|r| r.command == m.command)
        .expect("the failing read-back");
    let at = (m.y * r.image.width + m.x) as usize * r.image.channels as usize;
    match &mut r.image.texels {
        Texels::Stencil(t) => t[at] = t[at].wrapping_add(1),
        Texels::Unorm(t) => t[at] ^= 1,
        Texels::Snorm(t) => t[at] ^= 1,
        Texels::Float(t) => t[at] += 1.0,
    }
    let r = judge_output(&scene, &judging, &changed, &only_by_model(&known, bug));
    assert_eq!(r.status, Status::Fail, "{}", r.detail);
}

/// By stack, the modelled bugs a scene is traced to there.
type Traced = &'static [(&'static str, &'static [&'static str])];

/// The seed-2 scenes where a known bug showed through another command (cases/seen-again/), and
/// the modelled bugs each is traced to on each stack that shows it.
const SEEN_AGAIN: &[(&str, Traced)] = &[
    (
        "blit-read-clip-under-depth-draw",
        &[
            ("gl-llvmpipe", &["mesa-blit-read-clip"]),
            ("gl-zink", &["mesa-blit-read-clip"]),
        ],
    ),
    (
        "draw-shortcut-through-depth",
        &[
            ("gl-llvmpipe", &["gallivm-draw-shortcut"]),
            ("gl-zink", &["gallivm-draw-shortcut"]),
        ],
    ),
    (
        "draw-shortcut-through-stencil-clear",
        &[("gl-llvmpipe", &["gallivm-draw-shortcut"])],
    ),
    (
        "draw-shortcut-through-stencil",
        &[
            ("gl-llvmpipe", &["gallivm-draw-shortcut"]),
            ("gl-zink", &["gallivm-draw-shortcut"]),
            ("wgpu-vulkan", &["gallivm-draw-shortcut"]),
            ("wgpu-gl", &["gallivm-draw-shortcut"]),
        ],
    ),
    (
        "snorm-blend-through-linear-blit",
        &[
            ("gl-llvmpipe", &["gallivm-snorm8-blend"]),
            ("gl-zink", &["gallivm-snorm8-blend"]),
            (
                "gl-softpipe",
                &["softpipe-tile-cache", "softpipe-snorm-blend"],
            ),
        ],
    ),
    (
        "snorm-constant-through-linear-blit",
        &[
            ("gl-llvmpipe", &["gallivm-snorm8-blend"]),
            ("gl-zink", &["gallivm-snorm8-blend"]),
            ("gl-softpipe", &["softpipe-snorm-blend"]),
        ],
    ),
    (
        "snorm-constant-through-texture",
        &[("gl-llvmpipe", &["gallivm-snorm8-blend"])],
    ),
    (
        "softpipe-snorm-through-nearest-blit",
        &[("gl-softpipe", &["softpipe-snorm-blend"])],
    ),
];

/// On the drivers: each seen-again scene passes or fails as a known bug on every stack, and
/// where it shows a modelled bug it is traced to that bug (no expectation names the scene).
fn seen_again_on(stack: Stack) {
    let known = expectations::load(&stack).expect("the expectations file parses");
    let Some(mut worker) = common::spawn_or_skip(stack.clone(), "known bugs seen again") else {
        return;
    };
    let judging = Judging::of(worker.info());
    let mut wrong = Vec::new();
    for (file, traced) in SEEN_AGAIN {
        let scene = load(&format!("cases/seen-again/{file}.ron"));
        let r = judge_worker(&scene, &judging, worker.run(&scene), &known);
        let bugs = traced
            .iter()
            .find(|(s, _)| *s == stack.name())
            .map(|(_, bugs)| bugs.join(" + "));
        let ok = match &bugs {
            Some(bugs) => {
                r.status == Status::ExpectedFail
                    && r.detail.contains(&format!("modelled bug {bugs}:"))
            }
            None => matches!(
                r.status,
                Status::Pass | Status::ExpectedFail | Status::Unsupported
            ),
        };
        if !ok {
            wrong.push(format!("{file}: {} {} ({bugs:?})", r.status, r.detail));
        }
    }
    assert!(wrong.is_empty(), "{}:\n{}", stack.name(), wrong.join("\n"));
}

#[test]
fn known_bugs_seen_again_on_gl_llvmpipe() {
    seen_again_on(Stack::gl_llvmpipe());
}

#[test]
fn known_bugs_seen_again_on_gl_softpipe() {
    seen_again_on(Stack::gl_softpipe());
}

#[test]
fn known_bugs_seen_again_on_gl_zink() {
    seen_again_on(Stack::gl_zink());
}

#[test]
fn known_bugs_seen_again_on_wgpu_vulkan() {
    seen_again_on(Stack::wgpu_vulkan());
}

#[test]
fn known_bugs_seen_again_on_wgpu_gl() {
    seen_again_on(Stack::wgpu_gl());
}

#[test]
fn known_bugs_seen_again_on_wgpu_swiftshader() {
    seen_again_on(Stack::wgpu_swiftshader());
}

/// The profile's self-check (`umbra run`'s oracle columns): a profile that fails the spec by a
/// modelled bug its driver's expectations name is an expected failure, traced to that bug; with
/// no bug named, a failure.
#[test]
fn a_profiles_self_check_failure_is_its_modelled_bug() {
    let scene = load("cases/seen-again/snorm-constant-through-linear-blit.ron");
    let llvmpipe = Model::profile(Driver::Llvmpipe);
    let bug = DriverBug::GallivmSnormBlend;
    let r = judge_profile(&scene, llvmpipe, "llvmpipe", &[bug]);
    assert_eq!(r.status, Status::ExpectedFail, "{}", r.detail);
    assert!(
        r.detail.starts_with("modelled bug gallivm-snorm8-blend:"),
        "{}",
        r.detail
    );
    let r = judge_profile(
        &scene,
        llvmpipe,
        "llvmpipe",
        &[DriverBug::GallivmDrawShortcut],
    );
    assert_eq!(r.status, Status::Fail, "{}", r.detail);
}
