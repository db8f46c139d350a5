//! Known flakes (issue #14 item 3's zink case): a known failure whose scene shows it only some
//! of the time (`intermittent`) makes that scene a known flake when it passes or fails as
//! known, never a pass or an unexpected pass; a different failure there is still a FAIL, and an
//! intermittent entry changes nothing in other scenes.

use umbra::harness::expectations::{Expectations, KnownFailure};
use umbra::harness::judge::judge_output;
use umbra::harness::stacks::Judging;
use umbra::report::case::{CaseReport, Status};
use umbra::report::results::CiStatus;
use umbra_backends::worker::CaseResult;
use umbra_backends::{Outcome, Stack};
use umbra_cases::ir::{RunOutput, Texels};

use crate::common;

/// What gl-llvmpipe produced for the red scene, and how it is judged; `None` (a skip
/// reported) when it cannot run here.
fn red_on_llvmpipe() -> Option<(RunOutput, Judging)> {
    let mut worker = common::spawn_or_skip(Stack::gl_llvmpipe(), "known flakes")?;
    let judging = Judging::of(worker.info());
    match worker.run(&common::red_scene()) {
        CaseResult::Outcome(Outcome::Ran(out)) => Some((out, judging)),
        other => panic!("the red scene did not run: {other:?}"),
    }
}

/// `out` with the green channel of its first texel set: a failure of the clear.
fn green_in_first_texel(out: &RunOutput) -> RunOutput {
    let mut bad = out.clone();
    match &mut bad.readbacks[0].image.texels {
        Texels::Unorm(v) => v[1] = 255,
        other => panic!("RGBA8 reads back UNORM, not {other:?}"),
    }
    bad
}

/// Expectations with one entry for the red scene: `signature`, intermittent or not.
fn listing(signature: &str, intermittent: bool) -> Expectations {
    Expectations {
        known_failures: vec![KnownFailure {
            name: "test-state-bug".into(),
            scene: common::red_scene().name,
            signature: vec![signature.into()],
            rule: "a test bug".into(),
            intermittent,
            ..KnownFailure::default()
        }],
        ..Expectations::default()
    }
}

fn judge(out: &RunOutput, judging: &Judging, known: &Expectations) -> CaseReport {
    judge_output(&common::red_scene(), judging, out, known)
}

#[test]
fn an_intermittent_known_failure_is_a_known_flake_either_way_and_never_a_pass() {
    let Some((good, judging)) = red_on_llvmpipe() else {
        return;
    };
    let bad = green_in_first_texel(&good);
    let unexcused = judge(&bad, &judging, &Expectations::default());
    assert_eq!(unexcused.status, Status::Fail, "{}", unexcused.detail);
    let signature = unexcused
        .signature
        .expect("a failure has a signature")
        .to_string();

    // Not intermittent: the scene passing is an unexpected pass, failing as known an xfail.
    let plain = listing(&signature, false);
    assert_eq!(
        judge(&good, &judging, &plain).status,
        Status::UnexpectedPass
    );
    let expected = judge(&bad, &judging, &plain);
    assert_eq!(expected.status, Status::ExpectedFail);
    assert!(
        expected.profile_finding.is_some(),
        "an unmodelled known bug is a profile finding too"
    );

    // Intermittent: both are a known flake, which CI reads as KnownFlake, not a pass.
    let flaky = listing(&signature, true);
    for (out, shown) in [
        (&good, "this run: passed"),
        (&bad, "this run: known: test-state-bug"),
    ] {
        let r = judge(out, &judging, &flaky);
        assert_eq!(r.status, Status::KnownFlake, "{}", r.detail);
        assert!(!r.status.is_bad());
        assert_eq!(CiStatus::of(r.status), CiStatus::KnownFlake);
        assert!(
            r.detail.starts_with("known flake test-state-bug: ") && r.detail.contains(shown),
            "{}",
            r.detail
        );
        // Failing as the intermittent bug, the profile differs with the bug: not a finding
        // that would come and go with the earlier cases.
        assert!(r.profile_finding.is_none(), "{:?}", r.profile_finding);
    }

    // A failure the entry does not explain stays a FAIL.
    let other = listing("Draw/blend/§17.3.6 Color Rgba8 [g]", true);
    let r = judge(&bad, &judging, &other);
    assert_eq!(r.status, Status::Fail, "{}", r.detail);

    // In another scene the entry excuses its bug as an expected failure, as any entry does.
    let mut elsewhere = common::red_scene();
    elsewhere.name = "red-elsewhere".into();
    let r = judge_output(&elsewhere, &judging, &bad, &flaky);
    assert_eq!(r.status, Status::ExpectedFail, "{}", r.detail);
}

#[test]
fn a_scene_only_entry_excuses_its_signature_in_its_own_scene_only() {
    let Some((good, judging)) = red_on_llvmpipe() else {
        return;
    };
    let bad = green_in_first_texel(&good);
    let signature = judge(&bad, &judging, &Expectations::default())
        .signature
        .expect("a failure has a signature")
        .to_string();
    let mut own = listing(&signature, false);
    own.known_failures[0].scene_only = true;
    assert_eq!(judge(&bad, &judging, &own).status, Status::ExpectedFail);
    let mut elsewhere = common::red_scene();
    elsewhere.name = "red-elsewhere".into();
    let r = judge_output(&elsewhere, &judging, &bad, &own);
    assert_eq!(r.status, Status::Fail, "{}", r.detail);
    // Without scene_only the same entry excuses the signature anywhere.
    let anywhere = listing(&signature, false);
    let r = judge_output(&elsewhere, &judging, &bad, &anywhere);
    assert_eq!(r.status, Status::ExpectedFail, "{}", r.detail);
}
