//! The differential conformance run from `cargo test`: every case of the suite on each driver
//! stack, judged against the spec (conformance) and the stack's driver profile (bit-exact).
//! With UMBRA_REQUIRE_BACKENDS=1 (CI) a stack that cannot be started fails its test.

use crate::common;

use umbra::harness::judge::{judge_profile, judge_worker};
use umbra::harness::{expectations, stacks, suite};
use umbra::report::case::Status;
use umbra_backends::Stack;
use umbra_oracle::{Driver, Model};

fn run_stack(stack: Stack) {
    let cases = suite::all(suite::TEST_SIZE).expect("the suite loads");
    let known = expectations::load(&stack).expect("the expectations file parses");
    let Some(mut worker) = common::spawn_or_skip(stack.clone(), "the conformance run") else {
        return;
    };
    let judging = stacks::Judging::of(worker.info());
    let mut failures = Vec::new();
    let mut unsupported = Vec::new();
    for case in &cases {
        let r = judge_worker(&case.scene, &judging, worker.run(&case.scene), &known);
        match r.status {
            // A known flake passed or failed as its known, intermittent bug; a different
            // failure in its scene is a Fail.
            Status::Pass | Status::ExpectedFail | Status::KnownFlake => {}
            Status::Unsupported => unsupported.push(format!("{}: {}", r.scene, r.detail)),
            _ => failures.push(format!(
                "{} {}: {}\n    {}",
                r.status,
                r.scene,
                r.detail,
                r.explain.join("\n    ")
            )),
        }
        match (&r.profile_finding, known.is_known_profile_finding(&r.scene)) {
            (Some(p), false) => failures.push(format!(
                "new profile finding {}: {p}\n    {}",
                r.scene,
                r.explain.join("\n    ")
            )),
            (None, true) if r.status != Status::Unsupported => failures.push(format!(
                "{}: the profile now matches; remove it from known_profile_findings in {}",
                r.scene,
                expectations::path(&stack).display()
            )),
            _ => {}
        }
    }
    for u in &unsupported {
        eprintln!("{} unsupported: {u}", stack.name());
    }
    assert!(
        failures.is_empty(),
        "{} on {} of {} cases:\n{}",
        stack.name(),
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

#[test]
fn gl_llvmpipe() {
    run_stack(Stack::gl_llvmpipe());
}

#[test]
fn gl_softpipe() {
    run_stack(Stack::gl_softpipe());
}

#[test]
fn gl_zink() {
    run_stack(Stack::gl_zink());
}

#[test]
fn wgpu_vulkan() {
    run_stack(Stack::wgpu_vulkan());
}

#[test]
fn wgpu_gl() {
    run_stack(Stack::wgpu_gl());
}

/// SwiftShader (chromium's Vulkan ICD): judged by the spec alone, it has no profile.
#[test]
fn wgpu_swiftshader() {
    run_stack(Stack::wgpu_swiftshader());
}

/// The oracle's own consistency: every driver profile predicts values the spec allows.
#[test]
fn every_profile_conforms_to_the_spec() {
    let cases = suite::all(suite::TEST_SIZE).expect("the suite loads");
    let mut failures = Vec::new();
    for driver in [
        Driver::Llvmpipe,
        Driver::Softpipe,
        Driver::Zink,
        Driver::Lavapipe,
    ] {
        // A profile models its driver, bugs included: a known failure of a stack judged by this
        // profile is a known non-conformance of the profile too, and so is a failure one of
        // the modelled bugs they name explains.
        let known = expectations::of_profile(driver).expect("the expectations files parse");
        let bugs = expectations::modelled_bugs_of(&known);
        for case in &cases {
            let name = format!("{driver:?}");
            let r = judge_profile(&case.scene, Model::profile(driver), &name, &bugs);
            let listed = known.iter().any(|k| k.is_known(&r.scene).is_some());
            let ok = matches!(
                r.status,
                Status::Pass | Status::Unsupported | Status::ExpectedFail
            );
            if !ok && !listed {
                failures.push(format!("{driver:?} {}: {}", r.scene, r.detail));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
