//! What the subcommands' handlers share: their outcome, how a refusal reaches the user, and
//! the stacks and executable a command works with.

use std::path::PathBuf;
use std::process::ExitCode;

use umbra_backends::Stack;

/// A handler's result: its exit status, or why it could not do its work.
pub type Outcome = Result<ExitCode, String>;

/// The exit status of `outcome`; a refusal is printed as `umbra COMMAND: why` and exits 2.
pub fn exit(command: &str, outcome: Outcome) -> ExitCode {
    outcome.unwrap_or_else(|why| {
        eprintln!("umbra {command}: {why}");
        ExitCode::from(2)
    })
}

/// Exit status 0 when the work found nothing wrong, 1 otherwise.
pub fn verdict(clean: bool) -> ExitCode {
    if clean {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// This executable, which workers and benchmark children are started from.
pub fn own_exe() -> Result<PathBuf, String> {
    std::env::current_exe()
        .map_err(|e| format!("cannot find its own executable to start workers: {e}"))
}

/// The stacks named on the command line (all when none), or which name is unknown.
pub fn stacks(names: &[String]) -> Result<Vec<Stack>, String> {
    if names.is_empty() {
        return Ok(Stack::ALL.to_vec());
    }
    names
        .iter()
        .map(|n| {
            Stack::from_name(n).ok_or_else(|| {
                let all: Vec<_> = Stack::ALL.iter().map(|s| s.name()).collect();
                format!("unknown stack '{n}' (stacks: {})", all.join(", "))
            })
        })
        .collect()
}
