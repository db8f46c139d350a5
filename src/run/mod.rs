//! The main job: every case on the oracle's profiles and on every stack found.

pub mod cli;

use std::path::PathBuf;
use std::time::Duration;

use umbra_backends::worker::{CaseResult, Worker, WorkerOptions};
use umbra_backends::Outcome;
use umbra_backends::Stack;
use umbra_oracle::{predict, Driver, Model};

use crate::harness::judge::{judge_profile, judge_worker};
use crate::harness::{expectations, stacks, suite};
use crate::report::case::{CaseReport, Status};
use crate::report::dir;
use crate::report::{html, junit, matrix};

/// Generated cases per stack in a run by default (seed 1: the first of the cases the property
/// tests run, so that both share the stacks' expectations).
pub const DEFAULT_FUZZ_CASES: usize = 100;

/// What to run and where to report.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The umbra executable that serves as worker.
    pub exe: PathBuf,
    pub stacks: Vec<Stack>,
    pub out: PathBuf,
    pub timeout: Duration,
    /// Framebuffer size of the effect scenes.
    pub effect_size: u32,
    /// Generated cases per stack after the suite (the stack's regression file first), and
    /// their seed.
    pub fuzz_cases: usize,
    pub seed: u64,
}

/// What a run found.
#[derive(Debug, Clone, Default)]
pub struct RunSummary {
    pub reports: Vec<CaseReport>,
    pub columns: Vec<String>,
    /// Stacks that could not be started, and why (with the package that provides them).
    pub missing: Vec<(Stack, String)>,
    /// Lints of the suite's scenes, "scene: lint".
    pub lints: Vec<String>,
    pub matrix: String,
}

impl RunSummary {
    /// Unexpected failures, crashes and timeouts.
    pub fn bad(&self) -> Vec<&CaseReport> {
        self.reports.iter().filter(|r| r.status.is_bad()).collect()
    }
}

const PROFILES: [(Driver, &str); 4] = [
    (Driver::Llvmpipe, "oracle:llvmpipe"),
    (Driver::Softpipe, "oracle:softpipe"),
    (Driver::Zink, "oracle:zink"),
    (Driver::Lavapipe, "oracle:lavapipe"),
];

/// Runs the suite. Reports are written as each stack finishes.
pub fn run(options: &RunOptions) -> Result<RunSummary, String> {
    let cases = suite::all(options.effect_size)?;
    let mut summary = RunSummary::default();
    for case in &cases {
        for lint in predict(&case.scene, Model::GL_SPEC).lints {
            summary.lints.push(format!("{}: {lint}", case.scene.name));
        }
    }
    // The oracle's self-check: every driver profile must predict values the spec allows.
    for (driver, name) in PROFILES {
        summary.columns.push(name.to_string());
        // A profile models its driver's known bugs too: they are expected failures here.
        let known = Stack::builtins()
            .into_iter()
            .filter(|s| stacks::profile_model(s).and_then(|m| m.driver()) == Some(driver))
            .map(|s| expectations::load(&s))
            .collect::<Result<Vec<_>, _>>()?;
        for case in &cases {
            let mut r = judge_profile(&case.scene, Model::profile(driver), name);
            if r.status == Status::Fail {
                if let Some(k) = known.iter().find_map(|k| k.is_known(&r.scene)) {
                    r.status = Status::ExpectedFail;
                    r.detail = format!("known: {} ({})", k.rule, r.detail);
                }
            }
            summary.reports.push(r);
        }
    }
    let write = |summary: &mut RunSummary| -> Result<(), String> {
        summary.matrix = matrix::render(&summary.reports, &summary.columns);
        let mut notes: Vec<String> = summary
            .missing
            .iter()
            .map(|(s, why)| format!("stack {} not available: {why}", s.name()))
            .collect();
        notes.extend(summary.lints.iter().map(|l| format!("lint: {l}")));
        let io =
            |e: std::io::Error| format!("{}: cannot write the report: {e}", options.out.display());
        dir::write_summary(&options.out, &summary.matrix, &summary.reports, &notes).map_err(io)?;
        html::write_index(&options.out, &summary.reports, &summary.columns, &notes).map_err(io)?;
        junit::write_junit(&options.out, &summary.reports, &summary.columns).map_err(io)
    };
    // A valid report from the start: an interrupted run leaves what it had measured.
    write(&mut summary)?;
    for stack in &options.stacks {
        let known = expectations::load(stack)?;
        let worker_options = WorkerOptions {
            timeout: options.timeout,
            ..WorkerOptions::default()
        };
        let mut worker = match Worker::spawn(&options.exe, stack.clone(), worker_options) {
            Ok(w) => w,
            Err(why) => {
                summary.missing.push((
                    stack.clone(),
                    format!("{why} (Debian packages: {})", stack.package()),
                ));
                continue;
            }
        };
        let judging = stacks::Judging::of(worker.info());
        summary.columns.push(stack.name().to_string());
        for case in &cases {
            let result = worker.run(&case.scene);
            let actual = match &result {
                CaseResult::Outcome(Outcome::Ran(out)) => Some(out.clone()),
                _ => None,
            };
            let r = judge_worker(&case.scene, &judging, result, &known);
            let io = |e: std::io::Error| {
                format!("{}: cannot write the report: {e}", options.out.display())
            };
            dir::write_case(&options.out, &case.scene, &r).map_err(io)?;
            // Effects are for people to look at; failures for people to debug.
            if case.scene.group.starts_with("effect-")
                || r.status.is_bad()
                || r.profile_finding.is_some()
            {
                dir::write_case_images(
                    &options.out,
                    &case.scene,
                    &r,
                    stacks::spec_model(stack),
                    actual.as_ref(),
                )
                .map_err(io)?;
            }
            summary.reports.push(r);
        }
        write(&mut summary)?;
        let mut backend = crate::fuzz::Backend::from_worker(worker, &options.exe)?;
        let ids = crate::fuzz::backend_case_ids(stack.name(), options.fuzz_cases, options.seed)?;
        let fuzzed = crate::fuzz::fuzz_ids(
            &mut backend,
            &ids,
            options.seed,
            crate::fuzz::FuzzOptions {
                progress: true,
                minimize: true,
            },
        );
        crate::fuzz::write_findings(&options.out, &fuzzed, stacks::spec_model(stack))?;
        summary.reports.extend(fuzzed.reports);
        write(&mut summary)?;
    }
    write(&mut summary)?;
    Ok(summary)
}
