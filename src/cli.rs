//! What the subcommands' handlers share: their outcome, how a refusal reaches the user, and
//! the stacks and executable a command works with.

use std::path::PathBuf;
use std::process::ExitCode;

use umbra_backends::Stack;

use crate::harness::stack_defs;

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

/// The stacks named on the command line (the built-ins when none), or which name is unknown.
pub fn stacks(names: &[String]) -> Result<Vec<Stack>, String> {
    stack_defs::select(names, &[], &[] as &[PathBuf])
}

/// The stacks a command selects with `--stacks`, `--stack` and `--stack-file`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct StackArgs {
    /// Stacks to run, comma-separated: built-in names, the kinds gl, vulkan and wgpu-gl, or
    /// KIND:KEY=VALUE,... (default: the built-ins, or every stack of --stack-file)
    #[arg(long, value_delimiter = ',')]
    pub stacks: Vec<String>,
    /// A stack defined here: NAME=KIND,KEY=VALUE,... (keys adapter, device, driver,
    /// expectations, package, or environment variables such as LD_LIBRARY_PATH); repeatable
    #[arg(long = "stack")]
    pub definitions: Vec<String>,
    /// A RON file of stack definitions, one entry per stack; repeatable
    #[arg(long = "stack-file")]
    pub files: Vec<PathBuf>,
}

impl StackArgs {
    /// The stacks these arguments select.
    pub fn resolve(&self) -> Result<Vec<Stack>, String> {
        stack_defs::select(&self.stacks, &self.definitions, &self.files)
    }
}
