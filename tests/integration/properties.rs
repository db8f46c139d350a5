//! The fuzzing properties on every driver stack, from `cargo test`: on generated scenes (the
//! stack's regression file `cases/regressions/<stack>.txt` first, then `CASES` cases of seed
//! `SEED`) the oracle's spec mode accepts the stack's result, and the stack's driver profile
//! matches it bit for bit — known driver bugs and known profile findings of
//! `expectations/<stack>.ron` excepted. A case that breaks a property is shrunk (proptest, then
//! the domain minimizer), persisted (its line in the regression file; a conformance failure's
//! minimized scene in `cases/corpus/`, replayed by tests/conformance.rs on every stack), and
//! reported under `target/umbra-properties/<stack>/` (index.html, images, explain traces).
//! With UMBRA_REQUIRE_BACKENDS=1 (CI) a stack that cannot be started fails its test.

use crate::common;

use std::path::{Path, PathBuf};

use umbra::fuzz::{self, Backend};
use umbra::harness::{expectations, stacks, suite};
use umbra::report::case::Status;
use umbra_backends::Stack;

/// Generated cases per stack (`UMBRA_PROPERTY_CASES` overrides) and their seed.
const CASES: usize = fuzz::PROPERTY_CASES;
const SEED: u64 = fuzz::PROPERTY_SEED;

fn cases() -> usize {
    std::env::var("UMBRA_PROPERTY_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(CASES)
}

fn report_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join("umbra-properties")
}

fn property(stack: Stack) {
    let exe = common::exe();
    let Some(worker) = common::spawn_or_skip(stack.clone(), "the fuzzing properties") else {
        return;
    };
    let known = expectations::load(&stack).expect("the expectations file parses");
    let mut backend = Backend::from_worker(worker, exe).expect("expectations load");
    let file = fuzz::regression_file(stack.name());
    let ids = fuzz::backend_case_ids(stack.name(), cases(), SEED).unwrap_or_else(|e| panic!("{e}"));
    let summary = fuzz::fuzz_ids(
        &mut backend,
        &ids,
        SEED,
        fuzz::FuzzOptions {
            progress: false,
            minimize: true,
        },
    );

    // Listed failures that no longer fail are stale expectations.
    let mut stale = Vec::new();
    for r in &summary.reports {
        if r.status == Status::UnexpectedPass {
            stale.push(format!("{}: {}", r.scene, r.detail));
        }
        if known.is_known_profile_finding(&r.scene)
            && r.profile_finding.is_none()
            && r.status != Status::Unsupported
        {
            stale.push(format!(
                "{}: the profile now matches; remove it from known_profile_findings in {}",
                r.scene,
                expectations::path(&stack).display()
            ));
        }
    }
    let mut text = String::new();
    if !summary.findings.is_empty() {
        let out = report_dir().join(stack.name());
        fuzz::write_findings(&out, &summary, stacks::spec_model(&stack)).expect("report written");
        fuzz::write_report(&out, &summary).expect("report written");
        let written = fuzz::persist(&summary.findings, stack.name(), &file, &suite::corpus_dir())
            .expect("findings persisted");
        text.push_str(&summary.text());
        text.push_str(&format!(
            "report: {}\npersisted: {}\nif these are what the model cannot do yet (not driver \
             bugs), list them in {}:\n",
            out.display(),
            written
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
            expectations::path(&stack).display()
        ));
        for f in &summary.findings {
            if let Some(p) = &f.report.profile_finding {
                text.push_str(&format!(
                    "        (\n            scene: {:?},\n            evidence: {:?},\n        ),\n",
                    f.original.name, p
                ));
            }
        }
    }
    assert!(
        summary.findings.is_empty() && stale.is_empty(),
        "{} on {} generated cases:\n{}{}",
        stack.name(),
        summary.cases,
        text,
        stale.join("\n")
    );
}

#[test]
fn gl_llvmpipe() {
    property(Stack::gl_llvmpipe());
}

#[test]
fn gl_softpipe() {
    property(Stack::gl_softpipe());
}

#[test]
fn gl_zink() {
    property(Stack::gl_zink());
}

#[test]
fn wgpu_vulkan() {
    property(Stack::wgpu_vulkan());
}

#[test]
fn wgpu_gl() {
    property(Stack::wgpu_gl());
}

#[test]
fn wgpu_swiftshader() {
    property(Stack::wgpu_swiftshader());
}
