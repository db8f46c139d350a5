//! One side's results as a file (`results-<side>.json` in a comparison's report directory):
//! what ran (provenance) and per case its status and a digest of what it produced, so that two
//! runs can be compared later without running them again.

use std::path::Path;

use serde::{Deserialize, Serialize};
use umbra_cases::ir::{RunOutput, Texels};

use crate::report::case::{CaseReport, Status};
use crate::report::provenance::Provenance;

/// One case on one side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    pub scene: String,
    pub group: String,
    /// The status's short name (pass, FAIL, xfail, XPASS, unsup, CRASH, TIMEOUT).
    pub status: String,
    pub detail: String,
    /// FNV-1a over the read-backs and diagnostics; none when nothing ran.
    pub digest: Option<String>,
}

impl CaseRecord {
    pub fn new(r: &CaseReport, output: Option<&RunOutput>) -> CaseRecord {
        CaseRecord {
            scene: r.scene.clone(),
            group: r.group.clone(),
            status: r.status.short().to_string(),
            detail: r.detail.lines().next().unwrap_or("").to_string(),
            digest: output.map(digest),
        }
    }

    /// The status, if the file names one umbra knows.
    pub fn status(&self) -> Option<Status> {
        Status::ALL.into_iter().find(|s| s.short() == self.status)
    }
}

/// One side of a comparison.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SideResults {
    /// "old" or "new" (or the file's own label).
    pub side: String,
    /// The backend's name: a stack or a fault backend.
    pub backend: String,
    pub provenance: Provenance,
    pub cases: Vec<CaseRecord>,
}

impl SideResults {
    pub fn write(&self, path: &Path) -> Result<(), String> {
        let json = serde_json::to_string_pretty(self).map_err(|e| e.to_string())?;
        crate::report::dir::write_atomic(path, json.as_bytes())
            .map_err(|e| format!("{}: {e}", path.display()))
    }

    /// A results file, or the `results-<side>.json` of a report directory.
    pub fn read(path: &Path, side: &str) -> Result<SideResults, String> {
        let file = if path.is_dir() {
            path.join(format!("results-{side}.json"))
        } else {
            path.to_path_buf()
        };
        let text =
            std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
        serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a results file: {e}", file.display()))
    }
}

/// A stable digest of what a backend produced (64-bit FNV-1a, hex).
pub fn digest(out: &RunOutput) -> String {
    let mut h = Fnv::default();
    for r in &out.readbacks {
        h.bytes(
            format!(
                "{}:{:?}:{:?}:{:?}",
                r.command, r.buffer, r.format, r.observed
            )
            .as_bytes(),
        );
        h.bytes(&r.image.width.to_le_bytes());
        h.bytes(&r.image.height.to_le_bytes());
        h.bytes(&[r.image.channels]);
        match &r.image.texels {
            Texels::Unorm(v) => v.iter().for_each(|t| h.bytes(&t.to_le_bytes())),
            Texels::Snorm(v) => v.iter().for_each(|t| h.bytes(&t.to_le_bytes())),
            Texels::Float(v) => v.iter().for_each(|t| h.bytes(&t.to_bits().to_le_bytes())),
            Texels::Stencil(v) => h.bytes(v),
        }
    }
    for (command, d) in &out.diagnostics {
        h.bytes(format!("{command}:{d:?}").as_bytes());
    }
    format!("{:016x}", h.0)
}

struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    fn bytes(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}
