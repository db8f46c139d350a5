//! A CI's baseline (`--baseline FILE`), in deqp-runner's shape: one `name,Status` line per case
//! known not to pass (a results.csv or failures.csv line, whose duration is ignored, does too),
//! `#` comments and blank lines allowed. Names are results.csv's `<column>@<scene>`.
//!
//! Beside the expectations files (which match a known bug by what it does), a baseline matches
//! by name only, as deqp-runner does: a listed case that fails, crashes or times out is an
//! expected failure; a listed case that passes is an unexpected pass; a case listed as Flake
//! or KnownFlake is expected to fail sometimes and passes quietly; Pass and Skip lines (a
//! whole results.csv given as baseline) expect nothing.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::{Arc, RwLock};

use super::case::{CaseReport, Status};
use super::results::{case_name, CiStatus};

/// The cases a baseline lists, by name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Baseline {
    entries: BTreeMap<String, CiStatus>,
}

impl Baseline {
    /// Parses a baseline; `origin` (the file) names errors, with the line.
    pub fn parse(text: &str, origin: &str) -> Result<Baseline, String> {
        let mut entries = BTreeMap::new();
        let mut lines: BTreeMap<String, usize> = BTreeMap::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let at = |why: String| format!("{origin}:{}: {why}: {raw:?}", i + 1);
            let mut fields = line.split(',').map(str::trim);
            let name = fields.next().unwrap_or_default();
            let status = fields
                .next()
                .ok_or_else(|| at("no status (a line is name,Status)".into()))?;
            let status = CiStatus::parse(status).ok_or_else(|| {
                at(format!(
                    "unknown status {status:?} (one of {})",
                    CiStatus::ALL.map(CiStatus::name).join(", ")
                ))
            })?;
            if name.is_empty() {
                return Err(at("no case name".into()));
            }
            if let Some(first) = lines.insert(name.to_string(), i + 1) {
                return Err(at(format!("{name} is listed already on line {first}")));
            }
            entries.insert(name.to_string(), status);
        }
        Ok(Baseline { entries })
    }

    /// Reads `path`; an error names the file.
    pub fn load(path: &Path) -> Result<Baseline, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read the baseline: {e}", path.display()))?;
        Baseline::parse(&text, &path.display().to_string())
    }

    /// How the baseline lists the case named `name`.
    pub fn get(&self, name: &str) -> Option<CiStatus> {
        self.entries.get(name).copied()
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The case as the baseline judges it. Applying it twice changes nothing more.
    pub fn apply(&self, r: &mut CaseReport) {
        let Some(listed) = self.get(&case_name(r)) else {
            return;
        };
        // A results.csv as baseline lists passes and skips too: they expect nothing.
        if matches!(listed, CiStatus::Pass | CiStatus::Skip) {
            return;
        }
        let flaky = matches!(listed, CiStatus::Flake | CiStatus::KnownFlake);
        if r.status.is_bad() {
            let was = CiStatus::of(r.status);
            r.status = Status::ExpectedFail;
            r.detail = format!("baseline: listed as {listed}, got {was} ({})", r.detail);
        } else if r.status == Status::Pass && !flaky {
            r.status = Status::UnexpectedPass;
            r.detail = format!("baseline: listed as {listed}, passed");
        }
    }

    /// Applies the baseline to every case.
    pub fn apply_all(&self, reports: &mut [CaseReport]) {
        for r in reports {
            self.apply(r);
        }
    }
}

/// The baseline of this process's run, set once from the command line.
static ACTIVE: RwLock<Option<Arc<Baseline>>> = RwLock::new(None);

/// Makes `baseline` the one every later report of this process is judged by.
pub fn set_active(baseline: Option<Baseline>) {
    if let Ok(mut a) = ACTIVE.write() {
        *a = baseline.map(Arc::new);
    }
}

/// The baseline set by [`set_active`], if any.
pub fn active() -> Option<Arc<Baseline>> {
    ACTIVE.read().ok().and_then(|a| a.clone())
}

/// Loads `--baseline FILE` (when given) and makes it the process's baseline.
pub fn activate_from(path: Option<&Path>) -> Result<(), String> {
    let baseline = path.map(Baseline::load).transpose()?;
    set_active(baseline);
    Ok(())
}
