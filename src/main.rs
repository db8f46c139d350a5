//! The umbra command line: conformance runs, and the worker mode the harness starts per stack.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "umbra", version, about = "Differential conformance for per-fragment operations")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Serve scenes for one driver stack over stdin/stdout (started by the harness).
    Worker {
        /// Stack name (gl-llvmpipe, gl-softpipe, gl-zink, wgpu-vulkan, wgpu-gl).
        #[arg(long)]
        stack: String,
        /// Honour the test-only requests that abort or hang the worker.
        #[arg(long, hide = true)]
        test_hooks: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Worker { stack, test_hooks }) => {
            let Some(stack) = umbra_backends::Stack::from_name(&stack) else {
                eprintln!("umbra worker: unknown stack '{stack}'");
                return ExitCode::from(2);
            };
            let _ = test_hooks;
            eprintln!("umbra worker: {} not built yet", stack.name());
            ExitCode::from(2)
        }
        None => ExitCode::SUCCESS,
    }
}
