//! Per-stack expectations: known driver bugs that turn a failure into ExpectedFail. Each entry
//! carries the minimized scene, the evidence and the spec rule it breaks
//! (expectations/<stack>.ron).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use umbra_backends::{BackendInfo, Stack};

/// A known failure of one stack.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KnownFailure {
    /// Scene name it applies to.
    pub scene: String,
    /// The spec rule the driver breaks.
    pub rule: String,
    /// What was observed (pixel, expected, got).
    pub evidence: String,
    /// The minimized scene, relative to the workspace.
    pub minimized: String,
}

/// A scene where the stack's driver profile is known not to match the driver bit for bit yet:
/// an open profile finding, listed so that a new one (or one that went away) fails the tests.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KnownProfileFinding {
    pub scene: String,
    /// The first differing texel, as the run reported it.
    pub evidence: String,
}

/// The driver an expectations file was made on, as its backend reported it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MadeOn {
    /// GL_RENDERER / adapter name.
    pub renderer: String,
    /// GL_VERSION / the adapter's driver info.
    pub version: String,
}

/// The expectations of one stack.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Expectations {
    /// The driver the file was made on; a run on another one says so.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub made_on: Option<MadeOn>,
    #[serde(default)]
    pub known_failures: Vec<KnownFailure>,
    #[serde(default)]
    pub known_profile_findings: Vec<KnownProfileFinding>,
}

impl Expectations {
    pub fn is_known(&self, scene: &str) -> Option<&KnownFailure> {
        self.known_failures.iter().find(|k| k.scene == scene)
    }

    pub fn is_known_profile_finding(&self, scene: &str) -> bool {
        self.known_profile_findings.iter().any(|k| k.scene == scene)
    }

    /// A note when the file was made on another driver than the one `info` reports.
    pub fn other_driver(&self, stack: &Stack, info: &BackendInfo) -> Option<String> {
        let made = self.made_on.as_ref()?;
        (made.renderer != info.renderer || made.version != info.version).then(|| {
            format!(
                "{}: expectations {} were made on {} ({}), this run is on {} ({})",
                stack.name(),
                path(stack).display(),
                made.renderer,
                made.version,
                info.renderer,
                info.version
            )
        })
    }
}

/// The stack's expectations file: its own, or `expectations/<stack>.ron`.
pub fn path(stack: &Stack) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    match &stack.expectations {
        Some(p) => root.join(p),
        None => root
            .join("expectations")
            .join(format!("{}.ron", stack.name())),
    }
}

/// Loads the stack's expectations; a missing file means no known failures, unless the stack
/// names its file.
pub fn load(stack: &Stack) -> Result<Expectations, String> {
    let p = path(stack);
    match std::fs::read_to_string(&p) {
        Err(e) if stack.expectations.is_some() => Err(format!(
            "{}: its expectations file {}: {e}",
            stack.name(),
            p.display()
        )),
        Err(_) => Ok(Expectations::default()),
        Ok(text) => ron::from_str(&text).map_err(|e| {
            format!(
                "{}:{}:{}: {}",
                p.display(),
                e.span.start.line,
                e.span.start.col,
                e.code
            )
        }),
    }
}
