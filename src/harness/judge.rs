//! Verdicts for one case on one stack: conformance (spec mode) and the driver profile.

use umbra_backends::worker::CaseResult as WorkerResult;
use umbra_backends::Outcome;
use umbra_cases::ir::{RunOutput, Scene};
use umbra_oracle::verdict::{judge, PixelMismatch, Verdict};
use umbra_oracle::{explain, predict, Model, Prediction};

use super::expectations::Expectations;
use super::stacks::Judging;
use crate::report::case::{CaseReport, Status};

fn describe(v: &Verdict) -> String {
    let mut parts: Vec<String> = v.problems.clone();
    for m in &v.mismatches {
        parts.push(describe_mismatch(m));
    }
    parts.join("; ")
}

fn describe_mismatch(m: &PixelMismatch) -> String {
    format!(
        "command {}: pixel ({},{}) expected {}, got {:?} ({} texels differ)",
        m.command, m.x, m.y, m.expected, m.actual, m.count
    )
}

/// The explain trace at the first mismatching pixel of `v`.
pub fn trace(scene: &Scene, model: Model, v: &Verdict) -> Vec<String> {
    let Some(m) = v.mismatches.first() else {
        return vec![];
    };
    let p = explain(scene, model, m.x, m.y);
    let mut lines: Vec<String> = p
        .trace
        .iter()
        .map(|e| format!("command {}: {}", e.command, e.text))
        .collect();
    lines.push(format!(
        "pixel ({},{}), command {}: expected {}, got {:?}",
        m.x, m.y, m.command, m.expected, m.actual
    ));
    lines
}

/// The spec and profile predictions of a scene, the profile's on a second thread: judging is
/// most of a case's time (README, Benchmarks), and the worker process idles meanwhile.
fn predict_both(scene: &Scene, spec: Model, profile: Model) -> (Prediction, Prediction) {
    let (spec, profile) = predict_with(scene, spec, Some(profile));
    (
        spec,
        profile.unwrap_or_else(|| unreachable!("a profile was given")),
    )
}

/// [`predict_both`] where the stack may have no profile.
fn predict_with(
    scene: &Scene,
    spec: Model,
    profile: Option<Model>,
) -> (Prediction, Option<Prediction>) {
    std::thread::scope(|s| {
        let other = s.spawn(|| profile.map(|m| predict(scene, m)));
        let spec = predict(scene, spec);
        let profile = other
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (spec, profile)
    })
}

/// Judges what a stack produced for a scene: by the spec, and bit for bit by its driver's
/// profile when it has one.
pub fn judge_output(
    scene: &Scene,
    judging: &Judging,
    out: &RunOutput,
    known: &Expectations,
) -> CaseReport {
    let spec_model = judging.spec;
    let (spec, profile) = predict_with(scene, spec_model, judging.profile);
    let conformance = judge(&spec, out);
    let profile = profile.map(|p| judge(&p, out));
    let known = known.is_known(&scene.name);
    let status = match (conformance.passed(), known) {
        (true, None) => Status::Pass,
        (true, Some(_)) => Status::UnexpectedPass,
        (false, None) => Status::Fail,
        (false, Some(_)) => Status::ExpectedFail,
    };
    let detail = match (conformance.passed(), known) {
        (false, Some(k)) => format!("known: {} ({})", k.rule, describe(&conformance)),
        (false, None) => describe(&conformance),
        (true, Some(k)) => format!("listed as failing ({}) but passed", k.rule),
        (true, None) => String::new(),
    };
    let explain = match (&profile, judging.profile) {
        _ if !conformance.passed() => trace(scene, spec_model, &conformance),
        (Some(p), Some(model)) => trace(scene, model, p),
        _ => vec![],
    };
    CaseReport {
        scene: scene.name.clone(),
        group: scene.group.clone(),
        column: judging.column.clone(),
        status,
        detail,
        profile_finding: profile.filter(|p| !p.passed()).map(|p| describe(&p)),
        explain,
        compared: conformance.compared,
        open: conformance.open,
    }
}

/// Turns a worker's answer into a report.
pub fn judge_worker(
    scene: &Scene,
    judging: &Judging,
    result: WorkerResult,
    known: &Expectations,
) -> CaseReport {
    let report = |status, detail: String| CaseReport {
        scene: scene.name.clone(),
        group: scene.group.clone(),
        column: judging.column.clone(),
        status,
        detail,
        profile_finding: None,
        explain: vec![],
        compared: 0,
        open: 0,
    };
    match result {
        WorkerResult::Outcome(Outcome::Ran(out)) => judge_output(scene, judging, &out, known),
        WorkerResult::Outcome(Outcome::Unsupported(why)) => report(Status::Unsupported, why),
        WorkerResult::Refused(why) => {
            report(Status::Crash, format!("the worker refused the case: {why}"))
        }
        WorkerResult::Crash { status, stderr } => {
            report(Status::Crash, format!("{status}\n{stderr}"))
        }
        WorkerResult::Timeout { after, stderr } => report(
            Status::Timeout,
            format!("no answer after {after:?}\n{stderr}"),
        ),
    }
}

/// The oracle's self-check: a driver profile's prediction must be one the spec allows.
pub fn judge_profile(scene: &Scene, model: Model, name: &str) -> CaseReport {
    let spec_model = Model {
        mode: umbra_oracle::Mode::Spec,
        api: model.api,
    };
    let (spec, profile) = predict_both(scene, spec_model, model);
    let unsupported = umbra_oracle::completeness::unsupported_by_driver(model, scene);
    let (status, detail, explain, compared, open) = match profile.as_run_output() {
        _ if !unsupported.is_empty() => (
            Status::Unsupported,
            format!("the driver does not support framebuffer objects {unsupported:?}"),
            vec![],
            0,
            0,
        ),
        None => (
            Status::Fail,
            "the profile left a value open (a profile must be exact)".to_string(),
            vec![],
            0,
            0,
        ),
        Some(out) => {
            let v = judge(&spec, &out);
            let status = if v.passed() {
                Status::Pass
            } else {
                Status::Fail
            };
            (
                status,
                describe(&v),
                trace(scene, spec_model, &v),
                v.compared,
                v.open,
            )
        }
    };
    CaseReport {
        scene: scene.name.clone(),
        group: scene.group.clone(),
        column: name.into(),
        status,
        detail,
        profile_finding: None,
        explain,
        compared,
        open,
    }
}
