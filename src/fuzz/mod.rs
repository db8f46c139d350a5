//! Fuzzing: generated scenes run on one backend (a driver stack through its worker, or a
//! test-only faulty oracle), every failure minimized on the same backend and written to the
//! report directory with its verdict and explain trace.

pub mod backend;
pub mod cli;
pub mod fault;
pub mod minimize;

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use umbra_cases::ir::{Command, Scene};

use crate::harness::judge::{CaseReport, Status};
use crate::harness::report;
pub use backend::Backend;

/// Generated scenes per run by default: enough for each injected fault to be found (measured
/// with seed 1; see tests/fuzz.rs).
pub const DEFAULT_CASES: usize = 200;

/// A failure found by the fuzzer.
#[derive(Debug, Clone)]
pub struct Finding {
    pub original: Scene,
    pub minimized: Scene,
    /// The verdict of the minimized scene.
    pub report: CaseReport,
}

/// What one fuzz run found.
#[derive(Debug, Clone)]
pub struct FuzzSummary {
    pub backend: String,
    pub seed: u64,
    pub cases: usize,
    /// Cases per status, in `Status::ALL` order.
    pub counts: Vec<(Status, usize)>,
    pub findings: Vec<Finding>,
}

impl FuzzSummary {
    /// A few lines: counts, then one line per finding.
    pub fn text(&self) -> String {
        let counts: Vec<String> = self
            .counts
            .iter()
            .filter(|(_, n)| *n > 0)
            .map(|(s, n)| format!("{n} {s}"))
            .collect();
        let mut t = format!(
            "fuzz {} seed {}: {} cases: {}\n",
            self.backend,
            self.seed,
            self.cases,
            counts.join(", ")
        );
        for f in &self.findings {
            t.push_str(&format!(
                "{}: {} commands -> {} ({} without read-backs): {}\n",
                f.original.name,
                f.original.commands.len(),
                f.minimized.commands.len(),
                commands_without_readbacks(&f.minimized),
                f.report.detail.lines().next().unwrap_or("")
            ));
        }
        t
    }
}

/// The number of commands of `scene` that are not `ReadBack`s.
pub fn commands_without_readbacks(scene: &Scene) -> usize {
    scene
        .commands
        .iter()
        .filter(|c| !matches!(c, Command::ReadBack(_)))
        .count()
}

/// Runs `cases` scenes generated from `seed` on `backend`, minimizes each failure and writes it
/// under `out/fuzz/<backend>/` (emptied first).
pub fn fuzz(
    backend: &mut Backend,
    cases: usize,
    seed: u64,
    out: &Path,
    progress: bool,
) -> Result<FuzzSummary, String> {
    let scenes = umbra_cases::strategy::generate(seed, cases);
    let bar = if progress {
        ProgressBar::new(cases as u64)
    } else {
        ProgressBar::hidden()
    };
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}") {
        bar.set_style(style);
    }
    let mut counts: Vec<(Status, usize)> = Status::ALL.iter().map(|s| (*s, 0)).collect();
    let mut findings = Vec::new();
    let dir = finding_dir(out, backend.name());
    // The directory holds this run's findings only.
    if dir.exists() {
        std::fs::remove_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    for scene in &scenes {
        let r = backend.run(scene);
        if let Some(c) = counts.iter_mut().find(|(s, _)| *s == r.status) {
            c.1 += 1;
        }
        if r.status.is_bad() {
            bar.set_message(format!("minimizing {}", scene.name));
            let finding = minimize_on(backend, scene, r);
            write_finding(&dir, &finding).map_err(|e| format!("{}: {e}", dir.display()))?;
            findings.push(finding);
            bar.set_message(format!("{} failures", findings.len()));
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(FuzzSummary {
        backend: backend.name().into(),
        seed,
        cases,
        counts,
        findings,
    })
}

/// Minimizes a failing `scene` (its report `first`) on `backend`: a candidate is kept while it
/// still fails with the same status when run on its own ([`Backend::still_fails`]). A scene that
/// does not fail on its own (state left by an earlier case, or on a faulty oracle a failure of
/// the unfaulted profile too) is kept whole, and its detail says so.
pub fn minimize_on(backend: &mut Backend, scene: &Scene, first: CaseReport) -> Finding {
    let status = first.status;
    if !backend.still_fails(scene, status) {
        let mut report = first;
        report.detail = format!(
            "not minimized: it does not fail this way on its own\n{}",
            report.detail
        );
        return Finding {
            original: scene.clone(),
            minimized: scene.clone(),
            report,
        };
    }
    let minimized = minimize::minimize(scene, &mut |s| backend.still_fails(s, status));
    let report = backend.run_alone(&minimized);
    Finding {
        original: scene.clone(),
        minimized,
        report,
    }
}

/// `out/fuzz/<backend name, made a file name>`.
pub fn finding_dir(out: &Path, backend: &str) -> PathBuf {
    let name: String = backend
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '-'
            }
        })
        .collect();
    out.join("fuzz").join(name)
}

/// The verdict text of a report: status, detail and explain trace.
pub fn verdict_text(r: &CaseReport) -> String {
    let mut t = format!("{} on {}: {}\n{}\n", r.scene, r.column, r.status, r.detail);
    for line in &r.explain {
        t.push_str(line);
        t.push('\n');
    }
    t
}

fn write_finding(dir: &Path, f: &Finding) -> std::io::Result<()> {
    let name = &f.original.name;
    report::write_atomic(
        &dir.join(format!("{name}.ron")),
        umbra_cases::to_ron(&f.minimized).as_bytes(),
    )?;
    report::write_atomic(
        &dir.join(format!("{name}.txt")),
        verdict_text(&f.report).as_bytes(),
    )?;
    report::write_atomic(
        &dir.join(format!("{name}.original.ron")),
        umbra_cases::to_ron(&f.original).as_bytes(),
    )
}
