//! How far the run that wrote a report got. Every report file of a run that has not finished
//! (still running, interrupted, stopped on an error) starts with a marker line saying so.

use umbra_backends::worker::signal_name;

/// The first word of every marker.
pub const MARKER: &str = "INCOMPLETE";

/// The state of the run when a report was written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Completion {
    /// The run finished: the report is whole.
    Finished,
    /// Written while the run goes on; the finished run rewrites it. Left as is, the run was
    /// killed (SIGKILL, a power cut) before it could say more.
    InProgress,
    /// Stopped by a signal; `during` says where (the stack and how many of its cases finished).
    Interrupted { signal: i32, during: String },
    /// Stopped by a harness error.
    Failed(String),
}

impl Completion {
    /// The marker line, or `None` for a finished run.
    pub fn marker(&self) -> Option<String> {
        match self {
            Completion::Finished => None,
            Completion::InProgress => Some(format!(
                "{MARKER}: written while the run was in progress (pid {}); the finished run \
                 rewrites this report without this line, so if no run is going on it was \
                 killed before it finished",
                std::process::id()
            )),
            Completion::Interrupted { signal, during } => Some(format!(
                "{MARKER}: interrupted by {} {during}; every case that finished is listed, \
                 the cases after it did not run",
                signal_name(*signal)
            )),
            Completion::Failed(why) => Some(format!(
                "{MARKER}: the run stopped on an error: {}; every case that finished is listed",
                why.lines().next().unwrap_or("")
            )),
        }
    }
}
