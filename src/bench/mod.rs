//! `umbra bench`: per stack, cases per second over a fixed set of generated 64x64 scenes through
//! the harness (worker process, judged), the backend in process against the bare replay of the
//! same GL calls, the first-use cost of new state (cold pass against warm), and the oracle's
//! time per case against llvmpipe's. Timings are best-of-rounds totals; the figures to read are
//! the ratios, each measured within one run.

pub mod blend;
pub mod cli;
pub mod fuzz;
pub mod harness;
pub mod inprocess;
mod progress;
pub mod report;

use std::path::{Path, PathBuf};
use std::process::Command;

use umbra_backends::Stack;
use umbra_cases::ir::Scene;

pub use inprocess::InProcess;
pub use report::{Report, StackReport};

/// What to measure.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// The umbra executable (workers and in-process children).
    pub exe: PathBuf,
    pub stacks: Vec<Stack>,
    pub cases: usize,
    pub seed: u64,
    /// Warm rounds; the best is kept.
    pub rounds: usize,
}

/// The benchmark's scenes: `generate(seed, cases)`.
pub fn scenes(seed: u64, cases: usize) -> Vec<Scene> {
    umbra_cases::strategy::generate(seed, cases)
}

/// A fresh (emptied) Mesa shader cache directory for one measurement, so that its cold pass is
/// cold on disk too.
fn fresh_cache(name: &str) -> Result<PathBuf, String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join("bench-shader-cache")
        .join(name);
    if dir.exists() {
        std::fs::remove_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    Ok(dir)
}

/// Runs the in-process measurement of `stack` in a child process with the stack's environment.
fn in_child(options: &BenchOptions, stack: &Stack) -> Result<InProcess, String> {
    let cache = fresh_cache(&format!("{}-inprocess", stack.name()))?;
    let out = cache.with_extension("ron");
    let status = Command::new(&options.exe)
        .args(["bench", "--in-process", &stack.to_ron()])
        .args(["--cases", &options.cases.to_string()])
        .args(["--seed", &options.seed.to_string()])
        .args(["--rounds", &options.rounds.to_string()])
        .arg("--child-out")
        .arg(&out)
        .envs(&stack.env)
        .env("MESA_SHADER_CACHE_DIR", &cache)
        .status()
        .map_err(|e| format!("cannot start {}: {e}", options.exe.display()))?;
    if !status.success() {
        return Err(format!("the in-process child failed ({status})"));
    }
    let text = std::fs::read_to_string(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    ron::from_str(&text).map_err(|e| format!("{}: {e}", out.display()))
}

/// llvmpipe's rasterizer threads, unless the user chose: none (0), which makes timings stable on
/// a small shared machine (threads on 2 vCPUs mostly measure scheduling).
pub const LP_NUM_THREADS: &str = "0";

/// Measures every stack of `options`; a stack that cannot be opened gets a row saying why.
/// Workers and children inherit `LP_NUM_THREADS` (set to [`LP_NUM_THREADS`] unless set).
pub fn run(options: &BenchOptions) -> Result<Report, String> {
    let scenes = scenes(options.seed, options.cases);
    let lp_threads = std::env::var("LP_NUM_THREADS").unwrap_or_else(|_| {
        // Set before any worker or child starts; this process runs no other thread yet.
        std::env::set_var("LP_NUM_THREADS", LP_NUM_THREADS);
        LP_NUM_THREADS.to_string()
    });
    let mut report = Report {
        lp_threads,
        cases: options.cases,
        seed: options.seed,
        rounds: options.rounds,
        stacks: vec![],
    };
    for stack in &options.stacks {
        eprintln!("umbra bench: {}", stack.name());
        let mut row = StackReport {
            stack: stack.clone(),
            ..StackReport::default()
        };
        match in_child(options, stack) {
            Ok(p) => row.in_process = Some(p),
            Err(e) => row.missing.push(format!("in process: {e}")),
        }
        // The oracle's time is taken before judging, whose cached predictions (about 2 GiB,
        // freed after) would leave it a heap to fill again.
        if row.in_process.is_some() {
            row.oracle_s = Some(harness::oracle(stack, &scenes, options.rounds));
        }
        let cache = fresh_cache(&format!("{}-worker", stack.name()))?;
        match harness::worker(&options.exe, stack.clone(), &scenes, options.rounds, &cache) {
            Ok(h) => row.harness = Some(h),
            Err(e) => row.missing.push(format!("worker: {e}")),
        }
        if row.oracle_s.is_none() && row.harness.is_some() {
            row.oracle_s = Some(harness::oracle(stack, &scenes, options.rounds));
        }
        report.stacks.push(row);
    }
    Ok(report)
}

/// The child side of [`in_child`]: `umbra bench --in-process STACK --child-out FILE`.
pub fn child(options: &BenchOptions, stack: &Stack, out: &Path) -> Result<(), String> {
    let scenes = scenes(options.seed, options.cases);
    inprocess::child(stack, &scenes, options.rounds, out)
}
