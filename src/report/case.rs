//! What a report holds of one case on one column: its status and the reasons.

use std::fmt;

/// The conformance status of a case on a stack.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Status {
    Pass,
    Fail,
    ExpectedFail,
    UnexpectedPass,
    Unsupported,
    Crash,
    Timeout,
    /// The oracle's prediction ran past `--oracle-timeout`: the case is not judged.
    OracleTimeout,
    /// The scene may need more memory than `--max-scene-memory` allows: refused before it ran.
    TooBig,
    /// An unexpected result that reruns in fresh workers did not repeat: never a pass, listed
    /// with every outcome, and (as in deqp-runner) not a failure of the run.
    Flake,
    /// A scene whose known failure depends on the cases run before it in the same worker (its
    /// entry is `intermittent`): it passed, or failed only as known. Never a pass, not a
    /// failure of the run (deqp-runner's KnownFlake); any other failure there is a FAIL.
    KnownFlake,
}

impl Status {
    pub const ALL: [Status; 11] = [
        Status::Pass,
        Status::Fail,
        Status::ExpectedFail,
        Status::UnexpectedPass,
        Status::Unsupported,
        Status::Crash,
        Status::Timeout,
        Status::OracleTimeout,
        Status::TooBig,
        Status::Flake,
        Status::KnownFlake,
    ];

    /// Fails the run: an unexpected failure, a crash, a timeout of the stack or the oracle.
    /// (A scene too big to predict is the input's limit, not a failure: it is listed apart.)
    pub fn is_bad(self) -> bool {
        matches!(
            self,
            Status::Fail | Status::Crash | Status::Timeout | Status::OracleTimeout
        )
    }

    pub fn short(self) -> &'static str {
        match self {
            Status::Pass => "pass",
            Status::Fail => "FAIL",
            Status::ExpectedFail => "xfail",
            Status::UnexpectedPass => "XPASS",
            Status::Unsupported => "unsup",
            Status::Crash => "CRASH",
            Status::Timeout => "TIMEOUT",
            Status::OracleTimeout => "OTIMEOUT",
            Status::TooBig => "too-big",
            Status::Flake => "FLAKE",
            Status::KnownFlake => "known-flake",
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.short())
    }
}

/// Everything known about one case on one stack.
#[derive(Debug, Clone)]
pub struct CaseReport {
    pub scene: String,
    pub group: String,
    /// The stack, or the driver profile name for the oracle's self-check.
    pub column: String,
    pub status: Status,
    /// Why, in words (the first mismatch, the unsupported reason, the crash).
    pub detail: String,
    /// The bit-exact comparison with the driver profile failed: a profile or driver finding.
    pub profile_finding: Option<String>,
    /// Trace of the first differing pixel.
    pub explain: Vec<String>,
    /// Texels compared, and how many the spec left open.
    pub compared: usize,
    pub open: usize,
    /// What the conformance failure is, independent of the scene (a failing or expected-fail
    /// case; `None` otherwise): findings are grouped and known bugs matched by it.
    pub signature: Option<crate::harness::signature::Signature>,
    /// Wall time of the case in seconds (the worker's run and the judging, reruns included),
    /// `None` when not measured.
    pub duration_s: Option<f64>,
    /// The digest of what the stack produced (`report::digest`), `None` when nothing ran:
    /// `umbra compare` tells passing outputs apart by it.
    pub digest: Option<String>,
}

impl CaseReport {
    /// A case with its status and reason only: nothing compared, traced, timed or digested yet.
    pub fn new(
        scene: String,
        group: String,
        column: String,
        status: Status,
        detail: String,
    ) -> CaseReport {
        CaseReport {
            scene,
            group,
            column,
            status,
            detail,
            profile_finding: None,
            explain: vec![],
            compared: 0,
            open: 0,
            signature: None,
            duration_s: None,
            digest: None,
        }
    }
}
