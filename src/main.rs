//! The umbra command line: parses the arguments and hands each subcommand to its module.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use umbra::bench::cli::BenchArgs;
use umbra::cli::exit;
use umbra::compare::cli::CompareArgs;
use umbra::explain::ExplainArgs;
use umbra::fuzz::cli::{FuzzArgs, MinimizeArgs, ReplayArgs};
use umbra::refresh::cli::ExpectationsArgs;
use umbra::repro::cli::ReproArgs;
use umbra::run::cli::RunArgs;
use umbra::worker::WorkerArgs;

#[derive(Parser)]
#[command(
    name = "umbra",
    version,
    about = "Differential conformance for per-fragment operations"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// The conformance run on every stack found (the suite, then each stack's fuzz regressions
    /// and generated cases): matrix printed, report written (the default).
    Run(RunArgs),
    /// Trace every fragment that reaches a pixel of a scene, in words.
    Explain(ExplainArgs),
    /// Benchmark: cases per second per stack over generated scenes, harness overhead against
    /// the bare GL calls, first-use cost, and the oracle's time per case.
    Bench(BenchArgs),
    /// Emit a scene as a standalone program that reproduces it without umbra (exit status 2 and
    /// the reason when the scene uses something the emitter does not support).
    Repro(ReproArgs),
    /// Fuzz a backend with generated scenes (its regression file first): every case is judged
    /// against the spec and bit for bit against the driver profile; every failure is shrunk
    /// (proptest, then the domain minimizer) and reported in <out> (index.html, junit.xml,
    /// a case directory with the minimized scene, images and explain trace).
    Fuzz(FuzzArgs),
    /// Replay a scene: the oracle's prediction, or with --backend its verdict (exit 1 on failure).
    Replay(ReplayArgs),
    /// Minimize a scene that breaks a property on a backend (a conformance failure, or a profile
    /// mismatch not in its expectations) and print the minimized RON.
    Minimize(MinimizeArgs),
    /// Compare a stack's profile findings on what `cargo test` runs there (the suite, its fuzz
    /// regressions, the property cases) with expectations/<stack>.ron; --write makes the known
    /// profile findings what was found (known failures are left to people).
    Expectations(ExpectationsArgs),
    /// Run the same cases on two stacks (or compare two earlier results): regressions, fixes
    /// and changed outputs per case, each regression minimized with both sides' images; exit 1
    /// on a regression.
    Compare(CompareArgs),
    /// Join the reports of shard runs (`run --shard I/N`) into one report, in case order.
    Merge(umbra::run::merge::MergeArgs),
    /// Serve scenes for one driver stack over stdin/stdout (started by the harness).
    Worker(WorkerArgs),
}

fn main() -> ExitCode {
    let command = Cli::parse()
        .command
        .unwrap_or_else(|| Command::Run(RunArgs::defaults()));
    match command {
        Command::Run(a) => exit("run", umbra::run::cli::run_command(a)),
        Command::Explain(a) => exit("explain", umbra::explain::explain_command(a)),
        Command::Bench(a) => exit("bench", umbra::bench::cli::bench_command(a)),
        Command::Repro(a) => exit("repro", umbra::repro::cli::repro_command(a)),
        Command::Fuzz(a) => exit("fuzz", umbra::fuzz::cli::fuzz_command(a)),
        Command::Replay(a) => exit("replay", umbra::fuzz::cli::replay_command(a)),
        Command::Minimize(a) => exit("minimize", umbra::fuzz::cli::minimize_command(a)),
        Command::Expectations(a) => {
            exit("expectations", umbra::refresh::cli::expectations_command(a))
        }
        Command::Compare(a) => exit("compare", umbra::compare::cli::compare_command(a)),
        Command::Merge(a) => exit("merge", umbra::run::merge::merge_command(a)),
        Command::Worker(a) => exit("worker", umbra::worker::worker_command(a)),
    }
}
