//! The main job: every case on the oracle's profiles and on every stack found.

pub mod cli;
pub mod console;

use std::path::PathBuf;
use std::time::Duration;

use umbra_backends::worker::{CaseResult, Interrupt, Worker, WorkerOptions};
use umbra_backends::Outcome;
use umbra_backends::Stack;
use umbra_oracle::lint::Lint;
use umbra_oracle::{predict, Driver, Model};

use crate::harness::judge::{judge_profile, judge_worker};
use crate::harness::{expectations, stacks, suite};
use crate::report::case::{CaseReport, Status};
use crate::report::completion::Completion;
use crate::report::dir;
use crate::report::output::{self, Rewrites};
use crate::report::provenance::Provenance;
use crate::report::{interrupt, matrix};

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
    /// Lints of the suite's scenes, with the scene's name.
    pub lints: Vec<(String, Lint)>,
    pub matrix: String,
    /// What the harness noticed on the way (workers that died between cases).
    pub notes: Vec<String>,
    /// What ran and how (written as provenance.json, at the top of every report file).
    pub provenance: Provenance,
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

/// Runs the suite. The report directory is locked first (a second run on it is refused at
/// once, an unwritable one before any work) and the case folders of an earlier run removed.
/// The report is rewritten as cases finish, marked in progress, and at the end marked finished,
/// stopped on an error, or interrupted: on SIGINT or SIGTERM the process exits 130 or 143 once
/// the report with every finished case is written.
pub fn run(options: &RunOptions) -> Result<RunSummary, String> {
    let _lock = output::prepare(&options.out)?;
    let flag = Interrupt::process();
    let mut summary = RunSummary {
        provenance: Provenance::start(options.seed, options.fuzz_cases),
        ..RunSummary::default()
    };
    let result = run_into(options, &flag, &mut summary);
    let completion = match &result {
        Ok(c) => c.clone(),
        Err(e) => Completion::Failed(e.clone()),
    };
    let written = write_report(options, &mut summary, &completion);
    result?;
    written?;
    interrupt::exit_if_interrupted(&flag, &options.out);
    Ok(summary)
}

/// The run's cases into `summary`, until they are done (`Finished`) or the run is interrupted.
fn run_into(
    options: &RunOptions,
    interrupt: &Interrupt,
    summary: &mut RunSummary,
) -> Result<Completion, String> {
    let cases = suite::all(options.effect_size)?;
    for case in &cases {
        for lint in predict(&case.scene, Model::GL_SPEC).lints {
            summary.lints.push((case.scene.name.clone(), lint));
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
        for (done, case) in cases.iter().enumerate() {
            if let Some(signal) = interrupt.signal() {
                return Ok(interrupted(signal, name, done, cases.len()));
            }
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
    let write = |summary: &mut RunSummary| write_report(options, summary, &Completion::InProgress);
    // A valid report from the start: an interrupted run leaves what it had measured.
    write(summary)?;
    let mut rewrites = Rewrites::new();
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
        summary
            .provenance
            .add_stack(worker.info(), judging.profile, &known);
        summary.columns.push(stack.name().to_string());
        for (done, case) in cases.iter().enumerate() {
            let result = match worker.try_run(&case.scene) {
                Ok(result) => result,
                Err(i) => return Ok(interrupted(i.signal, stack.name(), done, cases.len())),
            };
            summary.notes.extend(
                worker
                    .take_deaths_between_cases()
                    .into_iter()
                    .map(|d| format!("{}: {d} (before {})", stack.name(), case.scene.name)),
            );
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
            if let Some(signal) = interrupt.signal() {
                return Ok(interrupted(signal, stack.name(), done + 1, cases.len()));
            }
            if rewrites.due() {
                write(summary)?;
            }
        }
        write(summary)?;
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
        let fuzz_done = fuzzed.reports.len();
        summary.reports.extend(fuzzed.reports);
        if let Some(signal) = interrupt.signal() {
            let column = format!("{} (generated cases)", stack.name());
            return Ok(interrupted(signal, &column, fuzz_done, ids.len()));
        }
        write(summary)?;
    }
    Ok(Completion::Finished)
}

/// Writes the report's top files from `summary`, marked as `completion` says.
fn write_report(
    options: &RunOptions,
    summary: &mut RunSummary,
    completion: &Completion,
) -> Result<(), String> {
    summary.matrix = matrix::render(&summary.reports, &summary.columns);
    summary.provenance.count(&summary.reports);
    summary
        .provenance
        .write(&options.out)
        .map_err(|e| format!("{}: cannot write the report: {e}", options.out.display()))?;
    let mut notes: Vec<String> = summary
        .missing
        .iter()
        .map(|(s, why)| format!("stack {} not available: {why}", s.name()))
        .collect();
    notes.extend(
        summary
            .lints
            .iter()
            .map(|(scene, l)| format!("lint: {scene}: {l}")),
    );
    notes.extend(summary.notes.iter().cloned());
    let contents = output::Contents {
        matrix: &summary.matrix,
        reports: &summary.reports,
        columns: &summary.columns,
        notes: &notes,
    };
    output::write_top_files(&options.out, contents, completion)
}

/// Where an interrupt stopped the run: column `column` after `done` of its `total` cases.
fn interrupted(signal: i32, column: &str, done: usize, total: usize) -> Completion {
    Completion::Interrupted {
        signal,
        during: format!("during {column} after {done} of its {total} cases"),
    }
}
