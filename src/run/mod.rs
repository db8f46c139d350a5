//! The main job: every case on the oracle's profiles and on every stack found.

pub mod cli;
pub mod console;
pub mod flake;
pub mod journal;
pub mod merge;
pub mod parallel;
pub mod progress;
pub mod select;

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use umbra_backends::worker::{CaseResult, Interrupt, Interrupted, Worker, WorkerOptions};
use umbra_backends::Outcome;
use umbra_backends::Stack;
use umbra_cases::ir::Scene;
use umbra_oracle::lint::Lint;
use umbra_oracle::{Driver, Model};

use crate::fuzz;
use crate::fuzz::backend::broken_on_stack;
use crate::fuzz::decide::{self, Judged};
use crate::harness::expectations::{self, Expectations};
use crate::harness::judge::{judge_profile, judge_worker, oracle_limits};
use crate::harness::prediction_cache;
use crate::harness::stacks::{self, Judging};
use crate::harness::suite;
use crate::report::case::{CaseReport, Status};
use crate::report::completion::Completion;
use crate::report::dir;
use crate::report::lock::ReportLock;
use crate::report::output::{self, Rewrites};
use crate::report::provenance::Provenance;
use crate::report::{interrupt, matrix};
use flake::FlakyHook;
use journal::{Entry, Journal, Line, Stage};
use select::Selection;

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
    /// Workers per stack and judging threads.
    pub jobs: usize,
    /// Which cases run (filters and shard).
    pub selection: Selection,
    /// Reruns of an unexpected result in a fresh worker.
    pub flake_retries: usize,
    /// Go on with the interrupted run whose report is in `out`.
    pub resume: bool,
    /// Test hook: the scenes (a glob) the stacks answer flakily.
    pub flaky_scenes: Option<String>,
}

impl RunOptions {
    /// What decides the cases of a run (a resumed run must be asked the same).
    fn fingerprint(&self) -> String {
        let stacks: Vec<&str> = self.stacks.iter().map(|s| s.name()).collect();
        format!(
            "stacks [{}] effect size {} generated cases {} seed {} {}",
            stacks.join(","),
            self.effect_size,
            self.fuzz_cases,
            self.seed,
            self.selection.describe()
        )
    }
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

/// The names of the cases a run with `options` executes: the suite's, then the generated
/// cases' of every stack (each name once).
pub fn list(options: &RunOptions) -> Result<Vec<String>, String> {
    let cases = suite::all(options.effect_size)?;
    let picked = options
        .selection
        .pick(cases.iter().map(|c| c.scene.name.as_str()));
    let mut names: Vec<String> = picked
        .into_iter()
        .map(|i| cases[i].scene.name.clone())
        .collect();
    let mut seen: HashSet<String> = names.iter().cloned().collect();
    for stack in &options.stacks {
        let ids = fuzz::backend_case_ids(stack.name(), options.fuzz_cases, options.seed)?;
        for i in options
            .selection
            .pick(ids.iter().map(|id| id.name.as_str()))
        {
            if seen.insert(ids[i].name.clone()) {
                names.push(ids[i].name.clone());
            }
        }
    }
    Ok(names)
}

/// Runs the suite. The report directory is locked first (a second run on it is refused at
/// once, an unwritable one before any work) and the case folders of an earlier run removed
/// (kept when resuming it). Every case is in the journal as it finishes; the report is
/// rewritten as cases finish, marked in progress, and at the end marked finished, stopped on
/// an error, or interrupted: on SIGINT or SIGTERM the process exits 130 or 143 once the report
/// with every finished case is written.
pub fn run(options: &RunOptions) -> Result<RunSummary, String> {
    let _lock = prepare(options)?;
    let flag = Interrupt::process();
    let fingerprint = options.fingerprint();
    let (journal, finished) = if options.resume {
        Journal::resume(&options.out, &fingerprint)?
    } else {
        (Journal::create(&options.out, &fingerprint)?, vec![])
    };
    let mut state = RunState {
        options,
        interrupt: flag.clone(),
        journal,
        finished: finished
            .into_iter()
            .map(|e| {
                let key = (e.record.column.clone(), e.stage, e.record.scene.clone());
                (key, e)
            })
            .collect(),
        rewrites: Rewrites::new(),
        summary: RunSummary {
            provenance: Provenance::start(options.seed, options.fuzz_cases),
            ..RunSummary::default()
        },
    };
    let result = state.run_all();
    let completion = match &result {
        Ok(c) => c.clone(),
        Err(e) => Completion::Failed(e.clone()),
    };
    let mut summary = state.summary;
    let written = write_report(&options.out, &mut summary, &completion);
    result?;
    written?;
    interrupt::exit_if_interrupted(&flag, &options.out);
    Ok(summary)
}

/// The report directory's lock and the signal handlers; a new run also removes the case
/// folders of an earlier one, a resumed run keeps them (they are its finished cases).
fn prepare(options: &RunOptions) -> Result<ReportLock, String> {
    if !options.resume {
        return output::prepare(&options.out);
    }
    let lock = ReportLock::acquire(&options.out)?;
    interrupt::install()?;
    Ok(lock)
}

/// One case that finished, and what the harness noticed while it ran.
struct Finished {
    report: CaseReport,
    notes: Vec<String>,
}

/// A run under way.
struct RunState<'a> {
    options: &'a RunOptions,
    interrupt: Interrupt,
    journal: Journal,
    /// What the interrupted run being resumed finished, by column, stage and scene.
    finished: HashMap<(String, Stage, String), Entry>,
    rewrites: Rewrites,
    summary: RunSummary,
}

impl RunState<'_> {
    /// The run's cases into the summary, until they are done (`Finished`) or the run is
    /// interrupted.
    fn run_all(&mut self) -> Result<Completion, String> {
        let options = self.options;
        let all = suite::all(options.effect_size)?;
        let picked = options
            .selection
            .pick(all.iter().map(|c| c.scene.name.as_str()));
        let cases: Vec<(usize, &Scene)> = picked.iter().map(|&i| (i, &all[i].scene)).collect();
        for &(index, scene) in &cases {
            // The GL spec prediction the GL stacks are judged against, made once (a refused
            // scene has no lints: its cases say why it was refused).
            let Ok(spec) = prediction_cache::prediction(scene, Model::GL_SPEC, oracle_limits())
            else {
                continue;
            };
            for lint in spec.lints.iter().cloned() {
                let text = format!("lint: {}: {lint}", scene.name);
                self.journal.append(Line::Lint { index, text })?;
                self.summary.lints.push((scene.name.clone(), lint));
            }
        }
        // The oracle's self-check: every driver profile must predict values the spec allows.
        for (driver, name) in PROFILES {
            if let Some(c) = self.profile_column(driver, name, &cases)? {
                return Ok(c);
            }
        }
        // A valid report from the start: an interrupted run leaves what it had measured.
        self.write(&Completion::InProgress)?;
        for stack in &options.stacks {
            if let Some(c) = self.stack_columns(stack, &cases)? {
                return Ok(c);
            }
        }
        Ok(Completion::Finished)
    }

    /// The column of one driver profile.
    fn profile_column(
        &mut self,
        driver: Driver,
        name: &str,
        cases: &[(usize, &Scene)],
    ) -> Result<Option<Completion>, String> {
        // A profile models its driver's known bugs too: they are expected failures here.
        let known = expectations::of_profile(driver)?;
        let bugs = expectations::modelled_bugs_of(&known);
        let interrupt = self.interrupt.clone();
        self.column(
            name,
            Stage::Suite,
            cases,
            |_| Some(()),
            |_, scene| {
                interrupt.signal().is_none().then(|| {
                    let mut r = judge_profile(scene, Model::profile(driver), name, &bugs);
                    if r.status == Status::Fail {
                        if let Some(k) = known.iter().find_map(|k| k.is_known(&r.scene)) {
                            r.status = Status::ExpectedFail;
                            r.detail = format!("known: {} ({})", k.rule, r.detail);
                        }
                    }
                    Ok(Finished {
                        report: r,
                        notes: vec![],
                    })
                })
            },
        )
        .map(|(_, c)| c)
    }

    /// A stack's columns: the suite on `--jobs` workers, then its generated cases.
    fn stack_columns(
        &mut self,
        stack: &Stack,
        cases: &[(usize, &Scene)],
    ) -> Result<Option<Completion>, String> {
        let options = self.options;
        let known = expectations::load(stack)?;
        let worker_options = WorkerOptions {
            timeout: options.timeout,
            interrupt: self.interrupt.clone(),
            ..WorkerOptions::default()
        };
        let worker = match Worker::spawn(&options.exe, stack.clone(), worker_options.clone()) {
            Ok(w) => w,
            Err(why) => {
                let why = format!("{why} (Debian packages: {})", stack.package());
                self.journal.append(Line::Missing {
                    stack: stack.name().to_string(),
                    why: why.clone(),
                })?;
                self.summary.missing.push((stack.clone(), why));
                return Ok(None);
            }
        };
        let judging = Judging::of(worker.info());
        self.summary
            .provenance
            .add_stack(worker.info(), judging.profile, &known);
        let first = Mutex::new(Some(worker));
        let spawn = |thread: usize| match thread {
            0 => first.lock().ok()?.take(),
            _ => Worker::spawn(&options.exe, stack.clone(), worker_options.clone()).ok(),
        };
        let hook = options.flaky_scenes.as_deref().map(FlakyHook::new);
        let case = CaseRun {
            out: &options.out,
            stack,
            judging: &judging,
            known: &known,
            retries: options.flake_retries,
            hook: hook.as_ref(),
        };
        let (workers, completion) =
            self.column(stack.name(), Stage::Suite, cases, spawn, |worker, scene| {
                case.run(worker, scene)
            })?;
        if completion.is_some() {
            return Ok(completion);
        }
        self.write(&Completion::InProgress)?;
        self.generated(&case, workers, &worker_options)
    }

    /// A stack's generated cases (its regressions first), as the suite's: on `--jobs` workers
    /// (the suite's `workers`, more started as needed), an unexpected result rerun, each case
    /// journaled and its folder written as it is decided, those the resumed run finished taken
    /// from its journal. They are decided in case order, findings minimized one at a time on a
    /// worker of their own ([`crate::fuzz::decide`]), so the report is the same for any
    /// `--jobs`.
    fn generated(
        &mut self,
        case: &CaseRun,
        workers: Vec<Worker>,
        worker_options: &WorkerOptions,
    ) -> Result<Option<Completion>, String> {
        let options = self.options;
        let stack = case.stack;
        let column = stack.name();
        let ids = fuzz::backend_case_ids(column, options.fuzz_cases, options.seed)?;
        let picked = options
            .selection
            .pick(ids.iter().map(|id| id.name.as_str()));
        let mut slots: Vec<Option<CaseReport>> = vec![None; picked.len()];
        let mut pending = Vec::new();
        let mut groups = Vec::new();
        for (k, &i) in picked.iter().enumerate() {
            let key = (column.to_string(), Stage::Generated, ids[i].name.clone());
            match self.finished.get(&key) {
                Some(e) => {
                    slots[k] = Some(e.report()?);
                    groups.extend(e.group.clone());
                }
                None => pending.push(k),
            }
        }
        let todo: Vec<fuzz::CaseId> = pending.iter().map(|&k| ids[picked[k]].clone()).collect();
        let spare = Mutex::new(workers);
        let spawn = || Worker::spawn(&options.exe, stack.clone(), worker_options.clone());
        let init = |_: usize| {
            let spare = spare.lock().ok()?.pop();
            spare.or_else(|| spawn().ok())
        };
        let mut minimizer = decide::Lazy::new(|| {
            let worker = spawn().map_err(|e| format!("{column}: {e}"))?;
            fuzz::Backend::from_worker(worker, &options.exe)
        });
        let fuzz_options = fuzz::FuzzOptions {
            progress: true,
            minimize: true,
        };
        let budget = fuzz::Budget::Process;
        let mut decider = decide::Decider::new(&todo, fuzz_options, &budget, groups);
        let spec = stacks::spec_model(stack);
        let RunState {
            journal,
            rewrites,
            summary,
            ..
        } = self;
        let mut emit = |d: decide::Decision| -> Result<(), String> {
            match d.finding {
                Some(f) => fuzz::write_finding(&options.out, f, spec)?,
                None => case.write(d.scene, d.report, d.output)?,
            }
            let k = pending[d.index];
            let mut entry = Entry::new(Stage::Generated, picked[k], d.report);
            entry.group = d.group.map(str::to_string);
            journal.append(Line::Case(Box::new(entry)))?;
            for text in d.notes {
                journal.append(Line::Note { text: text.clone() })?;
                summary.notes.push(text.clone());
            }
            slots[k] = Some(d.report.clone());
            if rewrites.due() {
                let base = summary.reports.len();
                summary.reports.extend(slots.iter().flatten().cloned());
                let written = write_report(&options.out, summary, &Completion::InProgress);
                summary.reports.truncate(base);
                written?;
            }
            Ok(())
        };
        if !todo.is_empty() {
            decide::judge_in_parallel(
                &mut decider,
                options.jobs,
                init,
                |worker, scene| case.judge(worker, scene),
                &mut minimizer,
                &mut emit,
            )?;
        }
        decider.finish(column, options.seed);
        let done = slots.iter().flatten().count();
        self.summary.reports.extend(slots.into_iter().flatten());
        if let Some(signal) = self.interrupt.signal() {
            let column = format!("{column} (generated cases)");
            return Ok(Some(interrupted(signal, &column, done, picked.len())));
        }
        self.write(&Completion::InProgress)?;
        Ok(None)
    }

    /// Runs one column's `cases` (index in the unfiltered list, scene): those the resumed run
    /// finished are taken from its journal, the others go to `task` on `--jobs` threads, each
    /// with its state from `init`. Each case is journaled as it finishes, the report rewritten
    /// every few seconds; the column's reports join the summary in case order. Returns the
    /// threads' states, and where the run was interrupted if it was.
    fn column<S: Send>(
        &mut self,
        column: &str,
        stage: Stage,
        cases: &[(usize, &Scene)],
        init: impl Fn(usize) -> Option<S> + Sync,
        task: impl Fn(&mut S, &Scene) -> Option<Result<Finished, String>> + Sync,
    ) -> Result<(Vec<S>, Option<Completion>), String> {
        self.summary.columns.push(column.to_string());
        self.journal.append(Line::Column {
            name: column.to_string(),
        })?;
        let mut slots: Vec<Option<CaseReport>> = vec![None; cases.len()];
        let mut pending = Vec::new();
        for (k, (_, scene)) in cases.iter().enumerate() {
            let key = (column.to_string(), stage, scene.name.clone());
            match self.finished.get(&key) {
                Some(e) => slots[k] = Some(e.report()?),
                None => pending.push(k),
            }
        }
        let bar = progress::cases(cases.len(), column);
        bar.set_position((cases.len() - pending.len()) as u64);
        bar.set_message(progress::findings(slots.iter().flatten()));
        let RunState {
            options,
            journal,
            rewrites,
            summary,
            ..
        } = self;
        let states = parallel::run_parallel(
            options.jobs,
            pending.len(),
            init,
            |state, p| {
                let started = Instant::now();
                let finished = task(state, cases[pending[p]].1)?;
                Some(finished.map(|mut f| {
                    let seconds = started.elapsed().as_secs_f64();
                    f.report.duration_s.get_or_insert(seconds);
                    f
                }))
            },
            |p, finished| {
                let f = finished?;
                let k = pending[p];
                let entry = Entry::new(stage, cases[k].0, &f.report);
                journal.append(Line::Case(Box::new(entry)))?;
                for text in f.notes {
                    journal.append(Line::Note { text: text.clone() })?;
                    summary.notes.push(text);
                }
                slots[k] = Some(f.report);
                bar.inc(1);
                bar.set_message(progress::findings(slots.iter().flatten()));
                if rewrites.due() {
                    let base = summary.reports.len();
                    summary.reports.extend(slots.iter().flatten().cloned());
                    let written = write_report(&options.out, summary, &Completion::InProgress);
                    summary.reports.truncate(base);
                    written?;
                }
                Ok(())
            },
        )?;
        bar.finish_and_clear();
        let done = slots.iter().flatten().count();
        self.summary.reports.extend(slots.into_iter().flatten());
        let completion = self
            .interrupt
            .signal()
            .map(|signal| interrupted(signal, column, done, cases.len()));
        Ok((states, completion))
    }

    fn write(&mut self, completion: &Completion) -> Result<(), String> {
        write_report(&self.options.out, &mut self.summary, completion)
    }
}

/// How one suite case runs on a stack: run, judge, rerun an unexpected result, write its files.
struct CaseRun<'a> {
    out: &'a Path,
    stack: &'a Stack,
    judging: &'a Judging,
    known: &'a Expectations,
    retries: usize,
    hook: Option<&'a FlakyHook>,
}

impl CaseRun<'_> {
    /// `scene` on `worker`; `None` when the run was interrupted before it finished.
    fn run(&self, worker: &mut Worker, scene: &Scene) -> Option<Result<Finished, String>> {
        let Judged {
            report,
            output,
            notes,
            ..
        } = self.judge(worker, scene)?;
        Some(
            self.write(scene, &report, output.as_ref())
                .map(|()| Finished { report, notes }),
        )
    }

    /// `scene` on `worker`, an unexpected result rerun in fresh workers: its report, what the
    /// stack produced the first time, the property it breaks and what the harness noticed;
    /// `None` when the run was interrupted before it finished.
    fn judge(&self, worker: &mut Worker, scene: &Scene) -> Option<Judged> {
        let started = Instant::now();
        let (first, actual) = self.attempt(worker, scene).ok()?;
        let mut notes = deaths(worker, scene);
        let report = flake::settle(first, self.retries, || {
            let again = match worker.restart() {
                Ok(()) => self.attempt(worker, scene).ok()?.0,
                Err(e) => {
                    let result = CaseResult::Crash {
                        status: format!("a fresh worker did not start: {e}"),
                        stderr: String::new(),
                    };
                    judge_worker(scene, self.judging, result, self.known)
                }
            };
            notes.extend(deaths(worker, scene));
            Some(again)
        })?;
        // The case's time: its runs and their judging, not the writing of its folder.
        let report = CaseReport {
            duration_s: Some(started.elapsed().as_secs_f64()),
            ..report
        };
        Some(Judged {
            broken: broken_on_stack(self.known, &report),
            report,
            output: actual,
            notes,
        })
    }

    /// One run of `scene` and its verdict, with what the stack produced.
    fn attempt(
        &self,
        worker: &mut Worker,
        scene: &Scene,
    ) -> Result<(CaseReport, Option<umbra_cases::ir::RunOutput>), Interrupted> {
        let mut result = worker.try_run(scene)?;
        if let Some(hook) = self.hook {
            result = hook.apply(&scene.name, result);
        }
        let actual = match &result {
            CaseResult::Outcome(Outcome::Ran(out)) => Some(out.clone()),
            _ => None,
        };
        Ok((
            judge_worker(scene, self.judging, result, self.known),
            actual,
        ))
    }

    /// The case's folder: effects are for people to look at, failures for people to debug.
    fn write(
        &self,
        scene: &Scene,
        r: &CaseReport,
        actual: Option<&umbra_cases::ir::RunOutput>,
    ) -> Result<(), String> {
        let io =
            |e: std::io::Error| format!("{}: cannot write the report: {e}", self.out.display());
        dir::write_case(self.out, scene, r).map_err(io)?;
        if scene.group.starts_with("effect-")
            || r.status.is_bad()
            || r.status == Status::Flake
            || r.profile_finding.is_some()
        {
            let spec = stacks::spec_model(self.stack);
            dir::write_case_images(self.out, scene, r, spec, actual).map_err(io)?;
        }
        Ok(())
    }
}

/// The workers that died while idle before `scene`, as notes.
fn deaths(worker: &mut Worker, scene: &Scene) -> Vec<String> {
    let stack = worker.stack().name().to_string();
    worker
        .take_deaths_between_cases()
        .into_iter()
        .map(|d| format!("{stack}: {d} (before {})", scene.name))
        .collect()
}

/// Writes the report's top files from `summary`, marked as `completion` says.
fn write_report(
    out: &Path,
    summary: &mut RunSummary,
    completion: &Completion,
) -> Result<(), String> {
    let mut notes: Vec<String> = summary
        .missing
        .iter()
        .map(|(s, why)| missing_note(s.name(), why))
        .collect();
    notes.extend(
        summary
            .lints
            .iter()
            .map(|(scene, l)| format!("lint: {scene}: {l}")),
    );
    notes.extend(summary.notes.iter().cloned());
    write_files(out, summary, &notes, completion)
}

/// The report's line for a stack that could not be started.
fn missing_note(stack: &str, why: &str) -> String {
    format!("stack {stack} not available: {why}")
}

/// Writes provenance.json and the top files of `summary` with `notes`.
fn write_files(
    out: &Path,
    summary: &mut RunSummary,
    notes: &[String],
    completion: &Completion,
) -> Result<(), String> {
    summary.matrix = matrix::render(&summary.reports, &summary.columns);
    summary.provenance.count(&summary.reports);
    summary
        .provenance
        .write(out)
        .map_err(|e| format!("{}: cannot write the report: {e}", out.display()))?;
    let contents = output::Contents {
        matrix: &summary.matrix,
        reports: &summary.reports,
        columns: &summary.columns,
        notes,
    };
    output::write_top_files(out, contents, completion)
}

/// Where an interrupt stopped the run: column `column` after `done` of its `total` cases.
fn interrupted(signal: i32, column: &str, done: usize, total: usize) -> Completion {
    Completion::Interrupted {
        signal,
        during: format!("during {column} after {done} of its {total} cases"),
    }
}
