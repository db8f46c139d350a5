//! `umbra compare` on real stacks that differ (llvmpipe as old, softpipe as new) and with a
//! fault backend as the new side: the bit-level differences both pass with, and the regression
//! the fault introduces, minimized, with both sides' case directories.

use umbra::compare::run::{run, CompareOptions, Side};
use umbra::compare::{diff, ChangeKind, SideResults};
use umbra::fuzz::fault::Fault;
use umbra_backends::worker::{Worker, WorkerOptions};
use umbra_backends::Stack;

use crate::common;

fn options(old: Side, new: Side, out: std::path::PathBuf, filter: &str) -> CompareOptions {
    CompareOptions {
        exe: common::exe().to_path_buf(),
        old,
        new,
        out,
        fuzz_cases: 0,
        seed: 1,
        minimize: true,
        filter: Some(filter.to_string()),
    }
}

/// Whether `stack` starts here (a skip, or a failure under UMBRA_REQUIRE_BACKENDS=1, if not).
fn available(stack: &Stack) -> bool {
    common::spawn_or_skip(stack.clone(), "the comparison").is_some()
}

#[test]
fn llvmpipe_and_softpipe_differ_where_both_pass() {
    let (old, new) = (Stack::gl_llvmpipe(), Stack::gl_softpipe());
    if !available(&old) || !available(&new) {
        return;
    }
    let out = common::temp_dir("compare-real");
    let c = run(&options(
        Side::Stack(old),
        Side::Stack(new),
        out.clone(),
        "blend-equations",
    ))
    .expect("the comparison runs");
    assert!(!c.new.cases.is_empty());
    let changed: Vec<_> = c
        .changes
        .iter()
        .filter(|c| c.kind == ChangeKind::Changed)
        .collect();
    assert!(!changed.is_empty(), "no changed output:\n{}", c.text());
    for ch in &changed {
        assert!(ch.detail.contains("pixel ("), "{ch:?}");
    }
    // The results files compare to the same changes later.
    let again = diff(
        &SideResults::read(&out, "old")
            .expect("results-old.json")
            .cases,
        &SideResults::read(&out, "new")
            .expect("results-new.json")
            .cases,
    );
    assert_eq!(
        again.iter().map(|c| (&c.scene, c.kind)).collect::<Vec<_>>(),
        c.changes
            .iter()
            .map(|c| (&c.scene, c.kind))
            .collect::<Vec<_>>()
    );
    let old = SideResults::read(&out, "old").expect("results-old.json");
    assert_eq!(old.provenance.stacks[0].profile, "llvmpipe");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_fault_backend_as_new_is_a_minimized_regression() {
    let old = Stack::gl_llvmpipe();
    if Worker::spawn(common::exe(), old.clone(), WorkerOptions::default()).is_err() {
        common::skip("the comparison: gl-llvmpipe does not start");
        return;
    }
    let out = common::temp_dir("compare-fault");
    let fault = Fault::from_name("fault:incr-wrap").expect("a fault");
    let c = run(&options(
        Side::Stack(old),
        Side::Fault(fault),
        out.clone(),
        "stencil-incr-decr-saturate-and-wrap-repeated",
    ))
    .expect("the comparison runs");
    let regression = c
        .changes
        .iter()
        .find(|c| c.kind == ChangeKind::Regression)
        .unwrap_or_else(|| panic!("the fault is no regression:\n{}", c.text()));
    assert!(regression.detail.contains("minimized"), "{regression:?}");
    for side in ["gl-llvmpipe", "fault_incr-wrap"] {
        let dir = out.join("cases").join(side).join(&regression.scene);
        let files: Vec<String> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
            .collect();
        assert!(
            files.iter().any(|f| f.ends_with("-actual.png")),
            "{side}: {files:?}"
        );
    }
    let here = out.join("regressions").join(&regression.scene);
    let scene = umbra_cases::load_file(&here.join("scene.ron")).expect("the minimized scene");
    assert!(
        scene.commands.len() <= 6,
        "{} commands",
        scene.commands.len()
    );
    let old_text = std::fs::read_to_string(here.join("old.txt")).expect("old.txt");
    let new_text = std::fs::read_to_string(here.join("new.txt")).expect("new.txt");
    assert!(old_text.contains(": pass"), "{old_text}");
    assert!(
        new_text.contains(": FAIL") && new_text.contains("pixel ("),
        "{new_text}"
    );
    let _ = std::fs::remove_dir_all(&out);
}
