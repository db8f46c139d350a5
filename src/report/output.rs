//! The report's top files (summary.txt, index.html, junit.xml, results.csv, results.json),
//! written together, each carrying the incomplete-run marker while the run has not finished
//! (results.csv has no place for it: results.json and junit.xml say it), and the repro.c of
//! every bad GL case.

use std::path::Path;
use std::time::{Duration, Instant};

use super::case::CaseReport;
use super::completion::Completion;
use super::lock::ReportLock;
use super::{baseline, dir, html, junit, matrix, repro_files, results};

/// What the top files show.
#[derive(Debug, Clone, Copy)]
pub struct Contents<'a> {
    pub matrix: &'a str,
    pub reports: &'a [CaseReport],
    pub columns: &'a [String],
    pub notes: &'a [String],
}

/// Writes summary.txt, index.html, junit.xml, results.csv and results.json in `out`, marked as
/// `completion` says; the notes end with the stale case folders. The process's `--baseline` (see
/// [`baseline::active`]) judges the cases first, the matrix redrawn from them.
pub fn write_top_files(out: &Path, c: Contents, completion: &Completion) -> Result<(), String> {
    let judged;
    let redrawn;
    let c = match baseline::active() {
        Some(b) => {
            let mut reports = c.reports.to_vec();
            b.apply_all(&mut reports);
            judged = reports;
            redrawn = matrix::render(&judged, c.columns);
            Contents {
                matrix: &redrawn,
                reports: &judged,
                ..c
            }
        }
        None => c,
    };
    let marker = completion.marker();
    let marker = marker.as_deref();
    let mut notes = c.notes.to_vec();
    notes.extend(stale_notes(out, c.reports));
    let io = |e: std::io::Error| format!("{}: cannot write the report: {e}", out.display());
    dir::write_summary_marked(out, marker, c.matrix, c.reports, &notes).map_err(io)?;
    html::write_index_marked(out, marker, c.reports, c.columns, &notes).map_err(io)?;
    junit::write_junit_marked(out, marker, c.reports, c.columns).map_err(io)?;
    results::write_results(out, marker, c.reports, c.columns).map_err(io)?;
    repro_files::write_repros(out, c.reports).map_err(io)
}

/// How often a run in progress rewrites its report (so that a run killed outright leaves its
/// finished cases, marked in progress).
pub const REWRITE_EVERY: Duration = Duration::from_secs(2);

/// Paces the in-progress rewrites.
#[derive(Debug)]
pub struct Rewrites {
    last: Instant,
}

impl Rewrites {
    pub fn new() -> Rewrites {
        Rewrites {
            last: Instant::now(),
        }
    }

    /// True at most once every [`REWRITE_EVERY`].
    pub fn due(&mut self) -> bool {
        if self.last.elapsed() < REWRITE_EVERY {
            return false;
        }
        self.last = Instant::now();
        true
    }
}

impl Default for Rewrites {
    fn default() -> Rewrites {
        Rewrites::new()
    }
}

/// What a run does to its report directory before any work: takes its lock (see
/// [`ReportLock::acquire`]), watches for SIGINT and SIGTERM, and removes the case folders of an
/// earlier run (those holding other files stay, and every report lists them as stale).
pub fn prepare(out: &Path) -> Result<ReportLock, String> {
    let lock = ReportLock::acquire(out)?;
    super::interrupt::install()?;
    dir::remove_stale_cases(out).map_err(|e| {
        format!(
            "{}: cannot remove the case folders of an earlier run: {e}",
            out.display()
        )
    })?;
    Ok(lock)
}

/// "stale: ..." notes for the case folders in `out` that no report of `reports` wrote.
pub fn stale_notes(out: &Path, reports: &[CaseReport]) -> Vec<String> {
    let written: std::collections::HashSet<std::path::PathBuf> =
        reports.iter().map(|r| dir::case_dir(out, r)).collect();
    dir::case_dirs(out)
        .into_iter()
        .filter(|d| !written.contains(d))
        .map(|d| {
            format!(
                "stale: {} is not from this run (an earlier run's, holding files umbra does not write)",
                d.display()
            )
        })
        .collect()
}
