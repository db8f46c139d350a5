//! `umbra repro FILE --emit c`: prints the standalone program, or why it cannot be emitted.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::{emit, Emit};
use crate::cli::Outcome;
use crate::harness::judge::OracleArgs;

/// The repro command's arguments.
#[derive(Debug, Args)]
pub struct ReproArgs {
    pub file: PathBuf,
    /// What to emit: c (EGL surfaceless + GL 3.3 core; link with -lEGL -lGL).
    #[arg(long, default_value = "c")]
    pub emit: String,
    #[command(flatten)]
    pub oracle: OracleArgs,
}

/// Prints the program for the scene in `file`.
pub fn repro_command(args: ReproArgs) -> Outcome {
    args.oracle.apply();
    if Emit::from_name(&args.emit).is_none() {
        return Err(format!(
            "--emit '{}' is not supported (supported: c)",
            args.emit
        ));
    }
    let scene = umbra_cases::load_file(&args.file).map_err(|e| e.to_string())?;
    let program = emit(&scene).map_err(|e| format!("{}: {e}", args.file.display()))?;
    print!("{program}");
    Ok(ExitCode::SUCCESS)
}
