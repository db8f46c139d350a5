//! `umbra worker`: serves one driver stack's scenes over stdin/stdout (started by the harness).

use std::process::ExitCode;

use clap::Args;
use umbra_backends::Stack;

use crate::cli::Outcome;

/// The worker's arguments.
#[derive(Debug, Args)]
pub struct WorkerArgs {
    /// Stack name (gl-llvmpipe, gl-softpipe, gl-zink, wgpu-vulkan, wgpu-gl).
    #[arg(long)]
    pub stack: String,
    /// Honour the test-only requests that abort or hang the worker.
    #[arg(long, hide = true)]
    pub test_hooks: bool,
}

/// Serves until stdin closes; the exit status is the worker's.
pub fn worker_command(args: WorkerArgs) -> Outcome {
    let stack =
        Stack::from_name(&args.stack).ok_or_else(|| format!("unknown stack '{}'", args.stack))?;
    Ok(ExitCode::from(
        umbra_backends::worker::serve(stack, args.test_hooks) as u8,
    ))
}
