//! The fuzz, replay and minimize subcommands (called by the `umbra` binary).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use umbra_cases::ir::Scene;
use umbra_oracle::{predict, Model};

use super::{minimize_on, verdict_text, Backend};
use crate::harness::{report, stacks, suite};

fn fail(cmd: &str, e: impl std::fmt::Display) -> ExitCode {
    eprintln!("umbra {cmd}: {e}");
    ExitCode::from(2)
}

fn open(cmd: &str, name: &str) -> Result<Backend, ExitCode> {
    let exe = std::env::current_exe().map_err(|e| {
        fail(
            cmd,
            format!("cannot find its own executable to start workers: {e}"),
        )
    })?;
    Backend::open(name, &exe).map_err(|e| fail(cmd, e))
}

fn load(cmd: &str, file: &Path) -> Result<Scene, ExitCode> {
    umbra_cases::load_file(file).map_err(|e| fail(cmd, e))
}

/// `umbra fuzz`: the backend's regressions, then `cases` generated cases; prints the summary
/// and writes the report (matrix, index.html, JUnit, a case directory per finding) to `out`.
/// With `persist`, findings go to the regression file and the corpus; without `minimize` they
/// are reported as found. Exit status 1 when a
/// property broke.
pub fn fuzz_command(
    backend: &str,
    cases: usize,
    seed: u64,
    out: Option<PathBuf>,
    persist: bool,
    minimize: bool,
) -> ExitCode {
    let mut b = match open("fuzz", backend) {
        Ok(b) => b,
        Err(code) => return code,
    };
    let out = out.unwrap_or_else(report::default_dir);
    let regressions = super::regression_file(b.name());
    let ids = match super::backend_case_ids(b.name(), cases, seed) {
        Ok(ids) => ids,
        Err(e) => return fail("fuzz", e),
    };
    let options = super::FuzzOptions {
        progress: true,
        minimize,
    };
    let summary = super::fuzz_ids(&mut b, &ids, seed, options);
    print!("{}", summary.text());
    let spec = match b.stack() {
        Some(stack) => stacks::spec_model(stack),
        None => Model::GL_SPEC,
    };
    let written = super::write_findings(&out, &summary, spec)
        .and_then(|()| super::write_report(&out, &summary));
    if let Err(e) = written {
        return fail("fuzz", e);
    }
    println!("report: {}", out.join("index.html").display());
    if persist {
        match super::persist(
            &summary.findings,
            b.name(),
            &regressions,
            &suite::corpus_dir(),
        ) {
            Ok(files) => {
                for f in files {
                    println!("persisted: {}", f.display());
                }
            }
            Err(e) => return fail("fuzz", e),
        }
    }
    if summary.findings.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// `umbra replay`: without a backend the oracle's prediction summary and lints; with one the
/// verdict and explain trace (exit status 1 on failure).
pub fn replay(file: &Path, backend: Option<&str>) -> ExitCode {
    let scene = match load("replay", file) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let Some(name) = backend else {
        print!("{}", prediction_summary(&scene, Model::GL_SPEC));
        return ExitCode::SUCCESS;
    };
    let mut b = match open("replay", name) {
        Ok(b) => b,
        Err(code) => return code,
    };
    let r = b.run(&scene);
    print!("{}", verdict_text(&r));
    if r.status.is_bad() {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

/// What the oracle predicts for `scene`: per read-back its size and how many texels are exact,
/// the expected diagnostics, and the lints.
pub fn prediction_summary(scene: &Scene, model: Model) -> String {
    let p = predict(scene, model);
    let mut t = format!("{}: {} commands\n", scene.name, scene.commands.len());
    for r in &p.readbacks {
        let exact = r.plane.texels.iter().filter(|x| x.is_exact()).count();
        t.push_str(&format!(
            "read-back at command {} ({:?}, {:?}, {}x{}): {} of {} texels exact{}\n",
            r.command,
            r.buffer,
            r.format,
            r.plane.width,
            r.plane.height,
            exact,
            r.plane.texels.len(),
            if r.optional { ", may fail" } else { "" }
        ));
    }
    for d in &p.diagnostics {
        t.push_str(&format!(
            "command {}: diagnostics {:?}\n",
            d.command, d.alternatives
        ));
    }
    for l in &p.lints {
        t.push_str(&format!("lint: {l}\n"));
    }
    t
}

/// `umbra minimize`: prints the minimized RON of a scene that breaks a property on `backend`
/// (an unexpected conformance failure, or a profile mismatch not in its expectations).
pub fn minimize_command(file: &Path, backend: &str) -> ExitCode {
    let scene = match load("minimize", file) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let mut b = match open("minimize", backend) {
        Ok(b) => b,
        Err(code) => return code,
    };
    let first = b.run(&scene);
    if b.broken(&first).is_none() {
        return fail(
            "minimize",
            format!(
                "{}: the scene breaks no property on {backend} ({}, profile {}), nothing to minimize",
                file.display(),
                first.status,
                if first.profile_finding.is_some() {
                    "mismatch listed in the expectations"
                } else {
                    "matches"
                }
            ),
        );
    }
    let f = minimize_on(&mut b, &scene, first);
    println!("{}", umbra_cases::to_ron(&f.minimized));
    eprint!("{}", verdict_text(&f.report));
    ExitCode::SUCCESS
}
