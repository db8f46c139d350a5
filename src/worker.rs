//! `umbra worker`: serves one driver stack's scenes over stdin/stdout (started by the harness).

use std::process::ExitCode;

use clap::Args;

use crate::cli::Outcome;
use crate::harness::stack_defs;

/// The worker's arguments.
#[derive(Debug, Args)]
pub struct WorkerArgs {
    /// Stack: a name, KIND:KEY=VALUE,..., or its RON definition (as the harness passes it).
    #[arg(long)]
    pub stack: String,
    /// Honour the test-only requests that abort or hang the worker.
    #[arg(long, hide = true)]
    pub test_hooks: bool,
}

/// Serves until stdin closes; the exit status is the worker's.
pub fn worker_command(args: WorkerArgs) -> Outcome {
    let stack = stack_defs::from_arg(&args.stack)?;
    Ok(ExitCode::from(
        umbra_backends::worker::serve(&stack, args.test_hooks) as u8,
    ))
}
