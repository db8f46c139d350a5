//! `umbra expectations`: runs on one stack what `cargo test` runs there (the suite with the
//! effect scenes at the test size, then the stack's fuzz regressions and the property cases, in
//! separate workers as the tests do) and compares the profile findings with
//! `expectations/<stack>.ron`. With `write`, its `known_profile_findings` become what was found,
//! with fresh evidence, and its `made_on` the driver that was measured; the known failures are
//! left to people: an unexpected conformance failure is either a driver bug to minimize and
//! document, or an oracle bug to fix.

pub mod cli;

use std::path::Path;
use std::time::Duration;

use umbra_backends::worker::{Worker, WorkerOptions};
use umbra_backends::Stack;

use crate::fuzz::{self, Backend, FuzzOptions};
use crate::harness::expectations::{self, Expectations, KnownProfileFinding, MadeOn};
use crate::harness::judge::judge_worker;
use crate::harness::stacks::Judging;
use crate::harness::suite;
use crate::report::case::{CaseReport, Status};

/// What a refresh found.
#[derive(Debug, Clone, Default)]
pub struct Refresh {
    /// The driver that was measured, as its worker reported it.
    pub made_on: Option<MadeOn>,
    /// Every profile finding, in run order.
    pub findings: Vec<KnownProfileFinding>,
    /// Findings not listed yet, and listed scenes that now match.
    pub new: Vec<String>,
    pub gone: Vec<String>,
    /// Conformance results that need a person: unexpected failures, crashes, timeouts and
    /// listed failures that passed.
    pub unexpected: Vec<String>,
}

fn spawn(exe: &Path, stack: &Stack) -> Result<Worker, String> {
    let options = WorkerOptions {
        timeout: Duration::from_secs(60),
        ..WorkerOptions::default()
    };
    Worker::spawn(exe, stack.clone(), options).map_err(|e| format!("{}: {e}", stack.name()))
}

/// Runs the suite and the property cases of `stack` and compares them with its expectations.
pub fn refresh(exe: &Path, stack: &Stack) -> Result<Refresh, String> {
    let known = expectations::load(stack)?;
    let mut reports: Vec<CaseReport> = Vec::new();
    let mut worker = spawn(exe, stack)?;
    let judging = Judging::of(worker.info());
    let made_on = MadeOn::of(worker.info());
    for case in suite::all(suite::TEST_SIZE)? {
        reports.push(judge_worker(
            &case.scene,
            &judging,
            worker.run(&case.scene),
            &known,
        ));
    }
    let mut backend = Backend::from_worker(spawn(exe, stack)?, exe)?;
    let ids = fuzz::backend_case_ids(stack.name(), fuzz::PROPERTY_CASES, fuzz::PROPERTY_SEED)?;
    let quick = FuzzOptions {
        progress: true,
        minimize: false,
    };
    reports.extend(fuzz::fuzz_ids(&mut backend, &ids, fuzz::PROPERTY_SEED, quick).reports);
    let mut out = Refresh {
        made_on: Some(made_on),
        ..Refresh::default()
    };
    for r in &reports {
        match r.status {
            Status::Fail
            | Status::Crash
            | Status::Timeout
            | Status::OracleTimeout
            | Status::UnexpectedPass => out
                .unexpected
                .push(format!("{} {}: {}", r.status, r.scene, r.detail)),
            _ => {}
        }
        let listed = known.is_known_profile_finding(&r.scene);
        match &r.profile_finding {
            Some(p) => {
                if !listed {
                    out.new.push(format!("{}: {p}", r.scene));
                }
                out.findings.push(KnownProfileFinding {
                    scene: r.scene.clone(),
                    evidence: p.clone(),
                });
            }
            None if listed && r.status != Status::Unsupported => out.gone.push(r.scene.clone()),
            None => {}
        }
    }
    Ok(out)
}

/// Rewrites the stack's expectations file with what `refresh` found: its profile findings as
/// the known ones and the driver it measured as `made_on` (one that measured none keeps the
/// file's); its known failures and the comment lines that open the file stay.
pub fn write(stack: &Stack, refresh: Refresh) -> Result<(), String> {
    let path = expectations::path(stack);
    let old = std::fs::read_to_string(&path).unwrap_or_default();
    let known = expectations::load(stack)?;
    let updated = Expectations {
        made_on: refresh.made_on.or(known.made_on),
        known_failures: known.known_failures,
        known_profile_findings: refresh.findings,
    };
    let text = render(&old, &updated).map_err(|e| format!("{}: {e}", path.display()))?;
    crate::report::dir::write_atomic(&path, text.as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// `expectations` as RON, after the comment lines that open `old`.
pub fn render(old: &str, expectations: &Expectations) -> Result<String, String> {
    let header: String = old
        .lines()
        .take_while(|l| l.starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect();
    let config = ron::ser::PrettyConfig::new().struct_names(false);
    let body = ron::ser::to_string_pretty(expectations, config).map_err(|e| e.to_string())?;
    Ok(format!("{header}{body}\n"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::expectations::KnownFailure;

    #[test]
    fn render_keeps_the_header_and_reads_back() {
        let e = Expectations {
            made_on: Some(MadeOn {
                renderer: "llvmpipe (LLVM 15.0.6, 256 bits)".into(),
                version: "4.5 (Core Profile) Mesa 22.3.6".into(),
                api_version: "4.5".into(),
            }),
            known_failures: vec![KnownFailure {
                scene: "a".into(),
                model: Some(umbra_oracle::DriverBug::GallivmDrawShortcut),
                rule: "GL 4.6 §17.3.6: it's clamped".into(),
                evidence: "x".into(),
                minimized: "cases/corpus/a.ron".into(),
                ..KnownFailure::default()
            }],
            known_profile_findings: vec![KnownProfileFinding {
                scene: "gen-1-2".into(),
                evidence: "command 1: pixel (0,0)".into(),
            }],
        };
        let text = render("// one\n// two\n(\n  known_failures: [],\n)\n", &e).expect("renders");
        assert!(text.starts_with("// one\n// two\n("), "{text}");
        assert!(text.contains("model: \"gallivm-draw-shortcut\""), "{text}");
        let back: Expectations = ron::from_str(&text).expect("parses");
        assert_eq!(back, e);
    }

    #[test]
    fn write_records_the_driver_measured_and_keeps_the_known_failures() {
        let dir = std::env::temp_dir().join(format!("umbra-refresh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a temporary directory");
        let file = dir.join("e.ron");
        let failure = KnownFailure {
            scene: "a".into(),
            ..KnownFailure::default()
        };
        let old = Expectations {
            made_on: Some(MadeOn {
                renderer: "old".into(),
                version: "1".into(),
                api_version: String::new(),
            }),
            known_failures: vec![failure.clone()],
            known_profile_findings: vec![],
        };
        std::fs::write(&file, render("// head\n", &old).expect("renders")).expect("written");
        let mut stack = Stack::gl_llvmpipe();
        stack.expectations = Some(file.display().to_string());
        let measured = MadeOn {
            renderer: "llvmpipe (LLVM 15.0.6, 256 bits)".into(),
            version: "4.5 (Core Profile) Mesa 22.3.6".into(),
            api_version: "4.5".into(),
        };
        let found = Refresh {
            made_on: Some(measured.clone()),
            ..Refresh::default()
        };
        write(&stack, found).expect("rewritten");
        let back = expectations::load(&stack).expect("reads back");
        assert_eq!(back.made_on, Some(measured));
        assert_eq!(back.known_failures, vec![failure]);
        // A refresh that measured no driver keeps the file's.
        write(&stack, Refresh::default()).expect("rewritten");
        assert_eq!(
            expectations::load(&stack).expect("reads").made_on,
            back.made_on
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
