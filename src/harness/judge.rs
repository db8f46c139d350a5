//! Verdicts for one case on one stack: conformance (spec mode) and the driver profile.

use std::cell::RefCell;
use std::sync::{Arc, RwLock};
use std::time::Duration;
use umbra_backends::worker::CaseResult as WorkerResult;
use umbra_backends::Outcome;
use umbra_cases::ir::{RunOutput, Scene};
use umbra_oracle::verdict::{judge, judge_in_worlds, PixelMismatch, Verdict};

use umbra_oracle::trace::{events_at, TraceEvent};
use umbra_oracle::{
    explain_pixels_within, explain_within, predict_within, DriverBug, Limits, Model, Prediction,
    Refusal,
};

use super::attribution;
use super::expectations::Expectations;
use super::prediction_cache;
use super::signature;
use super::stacks::Judging;
use crate::report::case::{CaseReport, Status};

/// Default `--max-scene-memory`, per prediction: a 24 GiB machine keeps 8 GiB for the system,
/// the worker processes and the software stacks' own copies of the images; the 16 GiB left
/// serve two jobs with two predictions in flight each (spec and profile, [`predict_both`]):
/// 16 GiB / (2 x 2) = 4 GiB. [`max_scene_memory_for_jobs`] gives the share for other counts.
pub const DEFAULT_MAX_SCENE_MEMORY: u64 = 4 << 30;

/// Default `--oracle-timeout`: the slowest scene of the suite predicts in well under a second.
pub const DEFAULT_ORACLE_TIMEOUT: Duration = Duration::from_secs(60);

/// The per-prediction share of 16 GiB (24 GiB less 8 for everything else) with `jobs` jobs of
/// two predictions in flight each.
pub fn max_scene_memory_for_jobs(jobs: usize) -> u64 {
    (16u64 << 30) / (2 * jobs.max(1) as u64)
}

/// The bounds every prediction of this process runs within, set once from the command line.
static LIMITS: RwLock<Limits> = RwLock::new(Limits {
    max_memory: DEFAULT_MAX_SCENE_MEMORY,
    timeout: Some(DEFAULT_ORACLE_TIMEOUT),
});

/// Sets the bounds of every later prediction (`--max-scene-memory`, `--oracle-timeout`).
pub fn set_oracle_limits(limits: Limits) {
    if let Ok(mut l) = LIMITS.write() {
        *l = limits;
    }
}

/// The bounds predictions run within.
pub fn oracle_limits() -> Limits {
    LIMITS.read().map(|l| *l).unwrap_or(Limits {
        max_memory: DEFAULT_MAX_SCENE_MEMORY,
        timeout: Some(DEFAULT_ORACLE_TIMEOUT),
    })
}

/// The oracle's bounds on the command line.
#[derive(Debug, Clone, clap::Args)]
pub struct OracleArgs {
    /// GiB one scene may need (the oracle's footprint estimate, the stack's storage included);
    /// a scene over it is refused before it runs.
    #[arg(long, default_value_t = (DEFAULT_MAX_SCENE_MEMORY >> 30) as f64)]
    pub max_scene_memory: f64,
    /// Seconds one oracle prediction may take; one that runs out is reported as a timeout.
    #[arg(long, default_value_t = DEFAULT_ORACLE_TIMEOUT.as_secs())]
    pub oracle_timeout: u64,
}

impl OracleArgs {
    /// Makes these the bounds of every later prediction.
    pub fn apply(&self) {
        set_oracle_limits(Limits {
            max_memory: (self.max_scene_memory.max(0.0) * (1u64 << 30) as f64) as u64,
            timeout: Some(Duration::from_secs(self.oracle_timeout)),
        });
    }
}

/// The prediction of `scene` under `model` within [`oracle_limits`].
pub fn predict_bounded(scene: &Scene, model: Model) -> Result<Prediction, Refusal> {
    predict_within(scene, model, oracle_limits())
}

/// The status of a case the oracle could not judge: a scene over the memory limit is too big
/// (never run), a prediction that ran out of time an oracle timeout (a bad result).
pub fn refusal_status(r: &Refusal) -> Status {
    match r {
        Refusal::TooBig { .. } => Status::TooBig,
        Refusal::TimedOut { .. } => Status::OracleTimeout,
    }
}

/// The report of a case the oracle refused.
pub fn refused(scene: &Scene, column: &str, r: &Refusal) -> CaseReport {
    CaseReport::new(
        scene.name.clone(),
        scene.group.clone(),
        column.into(),
        refusal_status(r),
        format!("oracle: {r}"),
    )
}

/// The report of `scene` when it is over the memory limit: to be asked before anything runs.
pub fn refused_before_running(scene: &Scene, column: &str) -> Option<CaseReport> {
    umbra_oracle::limits::check_memory(scene, oracle_limits())
        .err()
        .map(|r| refused(scene, column, &r))
}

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
    let events = explain_within(scene, model, m.x, m.y, oracle_limits()).map(|p| p.trace);
    trace_lines(events, m)
}

/// The explain lines of the events at `m`'s pixel, or why there are none.
fn trace_lines(events: Result<Vec<TraceEvent>, Refusal>, m: &PixelMismatch) -> Vec<String> {
    let events = match events {
        Ok(events) => events,
        Err(r) => return vec![format!("no trace: {r}")],
    };
    let mut lines: Vec<String> = events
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
/// most of a case's time (README, Benchmarks), and the worker process idles meanwhile. Each
/// comes from [`prediction_cache`] when it was made before in this process: the spec prediction
/// by another stack of the same API, the profile's by its self-check column.
fn predict_both(
    scene: &Scene,
    spec: Model,
    profile: Model,
) -> Result<(Arc<Prediction>, Arc<Prediction>), Refusal> {
    let p = predict_with(scene, spec, Some(profile), |_| ())?;
    Ok((
        p.spec,
        p.profile
            .unwrap_or_else(|| unreachable!("a profile was given")),
    ))
}

/// A scene's predictions for judging, and what ran on the profile's thread after it.
struct Predicted<T> {
    spec: Arc<Prediction>,
    profile: Option<Arc<Prediction>>,
    alongside: T,
}

/// [`predict_both`] where the stack may have no profile. `alongside` runs once the profile is
/// predicted (given it, when there is one). When both predictions must be made, the profile's
/// and then `alongside` run on a second thread while this one makes the spec prediction; when
/// either is cached, everything runs here: a thread's start and wake-up cost more than a cache
/// lookup and `alongside` save (`umbra run` finds most predictions cached).
fn predict_with<T: Send>(
    scene: &Scene,
    spec: Model,
    profile: Option<Model>,
    alongside: impl FnOnce(Option<&Prediction>) -> T + Send,
) -> Result<Predicted<T>, Refusal> {
    let limits = oracle_limits();
    umbra_oracle::limits::check_memory(scene, limits)?;
    // The scene's text keys every lookup: made once.
    let text = prediction_cache::SceneText::of(scene);
    let text = &text;
    let profile_then = move |profile: Option<Result<Arc<Prediction>, Refusal>>| {
        let done = alongside(profile.as_ref().and_then(|p| p.as_deref().ok()));
        (profile, done)
    };
    let cached_spec = prediction_cache::cached(text, spec, limits);
    let cached_profile = profile.and_then(|m| prediction_cache::cached(text, m, limits));
    let (spec, (profile, done)) = match (cached_spec, profile, cached_profile) {
        (None, Some(m), None) => std::thread::scope(|s| {
            let other = s.spawn(move || {
                profile_then(Some(prediction_cache::prediction_of(
                    scene, text, m, limits,
                )))
            });
            let spec = prediction_cache::prediction_of(scene, text, spec, limits);
            let other = other
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            (spec, other)
        }),
        (cached_spec, profile, cached_profile) => {
            let made = |cached: Option<Arc<Prediction>>, m| {
                cached.map_or_else(
                    || prediction_cache::prediction_of(scene, text, m, limits),
                    Ok,
                )
            };
            let spec = made(cached_spec, spec);
            (spec, profile_then(profile.map(|m| made(cached_profile, m))))
        }
    };
    Ok(Predicted {
        spec: spec?,
        profile: profile.transpose()?,
        alongside: done,
    })
}

/// Modelled bugs a failure is traced to, as reports name them: `a + b`.
fn bug_names(bugs: &[DriverBug]) -> String {
    let names: Vec<&str> = bugs.iter().map(|b| b.name()).collect();
    names.join(" + ")
}

/// What the detail says was fixed: the one bug, or every one.
fn fixed_words(bugs: &[DriverBug]) -> &'static str {
    if bugs.len() == 1 {
        "the bug"
    } else {
        "every one"
    }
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
    // The profile's verdict and the output's digest are made on the profile's thread.
    let alongside = |p: Option<&Prediction>| {
        let digest = crate::report::digest::digest(out);
        (p.map(|p| judge(p, out)), digest)
    };
    let Predicted {
        spec,
        profile,
        alongside: (verdict_of_profile, digest),
    } = match predict_with(scene, spec_model, judging.profile, alongside) {
        Ok(all) => all,
        Err(r) => return refused(scene, &judging.column, &r),
    };
    // Where the scene's framebuffer statuses are implementation-dependent, the world the
    // output is judged in: its signature, trace and attribution are that world's.
    let (world, conformance) = judge_in_worlds(&spec, out);
    let spec = spec.in_world(world);
    // The signature's first traced prediction also traces the pixel the explain lines show.
    let explain_at = conformance.mismatches.first();
    let explained: RefCell<Option<Result<Vec<TraceEvent>, Refusal>>> = RefCell::new(None);
    let signature = (!conformance.passed()).then(|| {
        let trace = |pixels: &[(u32, u32)]| {
            let at = explain_at
                .filter(|_| explained.borrow().is_none())
                .map(|m| (m.x, m.y));
            let mut asked = pixels.to_vec();
            asked.extend(at);
            let p = explain_pixels_within(scene, spec_model, &asked, oracle_limits())
                .map(|p| p.into_world(world));
            if let Some(at) = at {
                let events = p
                    .as_ref()
                    .map(|p| events_at(&p.trace, at).cloned().collect());
                *explained.borrow_mut() = Some(events.map_err(Clone::clone));
            }
            p.ok()
        };
        signature::compute(
            scene,
            spec,
            profile.as_deref(),
            out,
            &conformance.problems,
            &trace,
        )
    });
    let listed = known.is_known(&scene.name);
    let mut excused = signature
        .as_ref()
        .map(|s| known.excusing(&scene.name, s))
        .unwrap_or_default();
    // No signature explains it: a modelled bug may, seen through another command.
    let profile_predicts = signature
        .as_ref()
        .is_some_and(|s| !s.is_empty() && s.parts.iter().all(|o| o.profile_predicts));
    let bugs = match profile.as_deref() {
        Some(p) if excused.is_empty() && profile_predicts => {
            attribution::explaining_bugs(scene, spec, p, out, &known.modelled_bugs())
        }
        _ => vec![],
    };
    if excused.is_empty() {
        excused = known.modelled(&bugs);
    }
    let status = match (conformance.passed(), listed, excused.is_empty()) {
        (true, None, _) => Status::Pass,
        (true, Some(_), _) => Status::UnexpectedPass,
        (false, _, true) => Status::Fail,
        (false, _, false) => Status::ExpectedFail,
    };
    let shown = signature
        .as_ref()
        .map(|s| s.to_string())
        .unwrap_or_default();
    let detail = match (conformance.passed(), listed) {
        _ if !excused.is_empty() => {
            let names: Vec<&str> = excused.iter().map(|k| k.display_name()).collect();
            let rules: Vec<&str> = excused.iter().map(|k| k.rule.as_str()).collect();
            let traced = if bugs.is_empty() {
                String::new()
            } else {
                format!(
                    "modelled bug {}: the profile predicts every failing texel and, with {} \
                     predicted as fixed, conforms; ",
                    bug_names(&bugs),
                    fixed_words(&bugs)
                )
            };
            format!(
                "known: {}: {} ({}) [{traced}signature: {shown}]",
                names.join(", "),
                rules.join("; "),
                describe(&conformance)
            )
        }
        (false, Some(k)) => format!(
            "{} [signature: {shown}; the scene's known failure {} does not explain it all]",
            describe(&conformance),
            k.display_name()
        ),
        (false, None) => format!("{} [signature: {shown}]", describe(&conformance)),
        (true, Some(k)) => format!("listed as failing ({}) but passed", k.rule),
        (true, None) => String::new(),
    };
    // A known failure that shows only some of the time (after certain earlier cases in the
    // worker, or by the driver's timing): its scene passing, or failing as known, is a known
    // flake; any other failure there stays a FAIL.
    let (status, detail) =
        match listed.filter(|k| k.intermittent && status != Status::Fail) {
            Some(k) => (
                Status::KnownFlake,
                format!(
                "known flake {}: it fails only some of the time (earlier cases in the worker, the \
                 driver's timing); \
                 this run: {}",
                k.display_name(),
                if conformance.passed() { "passed" } else { &detail }
            ),
            ),
            None => (status, detail),
        };
    // A known flake that failed as its bug: the profile, which does not model a bug that comes
    // and goes with the earlier cases, differs with it; that difference is the bug, not a
    // profile finding.
    let profile =
        verdict_of_profile.filter(|_| status != Status::KnownFlake || conformance.passed());
    let explain = match (&profile, judging.profile) {
        _ if !conformance.passed() => match (explained.into_inner(), explain_at) {
            (Some(events), Some(m)) => trace_lines(events, m),
            _ => trace(scene, spec_model, &conformance),
        },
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
        signature,
        duration_s: None,
        digest: Some(digest),
    }
}

/// Turns a worker's answer into a report.
pub fn judge_worker(
    scene: &Scene,
    judging: &Judging,
    result: WorkerResult,
    known: &Expectations,
) -> CaseReport {
    let report = |status, detail: String| {
        CaseReport::new(
            scene.name.clone(),
            scene.group.clone(),
            judging.column.clone(),
            status,
            detail,
        )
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

/// The oracle's self-check: a driver profile's prediction must be one the spec allows, unless
/// it fails by one of `known_bugs`, the modelled bugs the driver's expectations name (with the
/// bug fixed, the prediction conforms: attribution.rs).
pub fn judge_profile(
    scene: &Scene,
    model: Model,
    name: &str,
    known_bugs: &[DriverBug],
) -> CaseReport {
    let spec_model = Model::spec(model.api);
    let (spec, profile) = match predict_both(scene, spec_model, model) {
        Ok(both) => both,
        Err(r) => return refused(scene, name, &r),
    };
    let unsupported = umbra_oracle::completeness::unsupported_by_driver(model, scene);
    let output = profile.as_run_output();
    // What the profile predicts is its column's output (compared across runs like a stack's).
    let digest = output
        .as_ref()
        .filter(|_| unsupported.is_empty())
        .map(crate::report::digest::digest);
    let (status, detail, explain, compared, open) = match output {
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
            let bugs = if v.passed() {
                vec![]
            } else {
                attribution::explaining_bugs(scene, &spec, &profile, &out, known_bugs)
            };
            let (status, detail) = match (v.passed(), bugs.is_empty()) {
                (true, _) => (Status::Pass, describe(&v)),
                (false, true) => (Status::Fail, describe(&v)),
                (false, false) => {
                    let detail = format!(
                        "modelled bug {}: with {} predicted as fixed the profile conforms ({})",
                        bug_names(&bugs),
                        fixed_words(&bugs),
                        describe(&v)
                    );
                    (Status::ExpectedFail, detail)
                }
            };
            (
                status,
                detail,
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
        signature: None,
        duration_s: None,
        digest,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_oracle::Driver;

    /// `umbra run` judges a stack after its profile's self-check column: both are given the one
    /// profile prediction (and the one spec prediction), not one each.
    #[test]
    fn a_stack_is_judged_against_the_predictions_its_self_check_made() {
        let scene = umbra_cases::strategy::generate(23, 1).remove(0);
        let profile = Model::profile(Driver::Llvmpipe);
        let (spec, first) =
            predict_both(&scene, Model::GL_SPEC, profile).unwrap_or_else(|r| panic!("{r}"));
        let again = predict_with(&scene, Model::GL_SPEC, Some(profile), |p| p.is_some())
            .unwrap_or_else(|r| panic!("{r}"));
        let profile_again = again.profile.expect("a profile was given");
        assert!(Arc::ptr_eq(&first, &profile_again) && Arc::ptr_eq(&spec, &again.spec));
        assert!(
            again.alongside,
            "the profile's thread was given the profile prediction"
        );
    }

    /// With one prediction cached the other is made, and `alongside` is given the profile's:
    /// the spec's cached (another stack of the API judged the scene first) or the profile's
    /// (its self-check column ran first).
    #[test]
    fn alongside_is_given_the_profile_whichever_prediction_was_cached() {
        let profile = Model::profile(Driver::Llvmpipe);
        for (seed, first) in [(24, Model::GL_SPEC), (25, profile)] {
            let scene = umbra_cases::strategy::generate(seed, 1).remove(0);
            let cached = prediction_cache::prediction(&scene, first, oracle_limits())
                .unwrap_or_else(|r| panic!("{r}"));
            let p = predict_with(&scene, Model::GL_SPEC, Some(profile), |p| {
                p.map(|p| p.model)
            })
            .unwrap_or_else(|r| panic!("{r}"));
            let made = p.profile.expect("a profile was given");
            let kept = if first == profile { &made } else { &p.spec };
            assert!(
                Arc::ptr_eq(&cached, kept),
                "the cached {first:?} prediction"
            );
            assert_eq!((p.spec.model, made.model), (Model::GL_SPEC, profile));
            assert_eq!(p.alongside, Some(profile));
        }
    }
}
