//! What the fuzzer runs scenes on: a driver stack through its worker process, or a test-only
//! faulty oracle.

use std::path::{Path, PathBuf};

use umbra_backends::worker::{Worker, WorkerOptions};
use umbra_backends::Stack;
use umbra_cases::ir::Scene;

use super::fault::Fault;
use crate::harness::expectations::{self, Expectations};
use crate::harness::judge::{judge_worker, CaseReport, Status};

/// A backend scenes are run and judged on.
pub enum Backend {
    Stack {
        worker: Box<Worker>,
        known: Expectations,
        exe: PathBuf,
    },
    Fault(Fault),
}

impl Backend {
    /// Opens `name`: a stack name (its worker started from `exe`) or `fault:<fault>`.
    pub fn open(name: &str, exe: &Path) -> Result<Backend, String> {
        if let Some(f) = Fault::from_name(name) {
            return Ok(Backend::Fault(f));
        }
        let Some(stack) = Stack::from_name(name) else {
            let mut all: Vec<&str> = Stack::ALL.iter().map(|s| s.name()).collect();
            all.extend(Fault::ALL.iter().map(|f| f.name()));
            return Err(format!(
                "unknown backend '{name}' (backends: {})",
                all.join(", ")
            ));
        };
        let known = expectations::load(stack)?;
        let worker = Worker::spawn(exe, stack, WorkerOptions::default())
            .map_err(|e| format!("{name}: {e}"))?;
        Ok(Backend::Stack {
            worker: Box::new(worker),
            known,
            exe: exe.to_path_buf(),
        })
    }

    pub fn name(&self) -> &'static str {
        match self {
            Backend::Stack { worker, .. } => worker.stack().name(),
            Backend::Fault(f) => f.name(),
        }
    }

    /// `scene` fails with `status` again, on its own: a stack confirms a failure of its warm
    /// worker in a fresh one (so that no state left by an earlier scene decides; most candidates
    /// pass and cost no start-up), and on a faulty oracle the unfaulted profile must pass it (so
    /// that minimizing never drifts onto an oracle finding).
    pub fn still_fails(&mut self, scene: &Scene, status: Status) -> bool {
        match self {
            Backend::Fault(_) => {
                self.run(scene).status == status && super::fault::clean_passes(scene)
            }
            Backend::Stack { .. } => {
                self.run(scene).status == status && self.run_alone(scene).status == status
            }
        }
    }

    /// Runs and judges `scene` on its own: a stack in a fresh worker (a worker that does not
    /// start is reported as a crash).
    pub fn run_alone(&mut self, scene: &Scene) -> CaseReport {
        if let Backend::Stack { worker, exe, .. } = self {
            let stack = worker.stack();
            match Worker::spawn(exe, stack, WorkerOptions::default()) {
                Ok(fresh) => **worker = fresh,
                Err(e) => {
                    let result = umbra_backends::worker::CaseResult::Crash {
                        status: format!("a fresh worker did not start: {e}"),
                        stderr: String::new(),
                    };
                    return judge_worker(scene, stack, result, &Expectations::default());
                }
            }
        }
        self.run(scene)
    }

    /// Runs and judges one scene (conformance verdict).
    pub fn run(&mut self, scene: &Scene) -> CaseReport {
        match self {
            Backend::Stack { worker, known, .. } => {
                let stack = worker.stack();
                judge_worker(scene, stack, worker.run(scene), known)
            }
            Backend::Fault(f) => f.run(scene),
        }
    }
}
