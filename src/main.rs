//! The umbra command line: the conformance run (the default), explain, and the worker mode the
//! harness starts per stack.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::{Parser, Subcommand};
use umbra::harness::{report, run};
use umbra_backends::Stack;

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
    Run {
        /// Stacks to run, comma-separated (default: all).
        #[arg(long, value_delimiter = ',')]
        stacks: Vec<String>,
        /// Report directory.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Seconds a worker may take for one case.
        #[arg(long, default_value_t = 20)]
        timeout: u64,
        /// Generated cases per stack after the suite (after the stack's regression file).
        #[arg(long, default_value_t = umbra::harness::run::DEFAULT_FUZZ_CASES)]
        fuzz_cases: usize,
        /// Seed of the generated cases.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Trace every fragment that reaches a pixel of a scene, in words.
    Explain {
        file: PathBuf,
        /// The pixel, "x,y".
        #[arg(long)]
        pixel: String,
        /// spec, or a driver profile: llvmpipe, softpipe, zink, lavapipe.
        #[arg(long, default_value = "spec")]
        model: String,
    },
    /// Benchmark: cases per second per stack over generated scenes, harness overhead against
    /// the bare GL calls, first-use cost, and the oracle's time per case.
    Bench {
        /// Number of generated 64x64 scenes.
        #[arg(long, default_value_t = 1000)]
        cases: usize,
        /// Seed of the scene generator.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Stacks to measure, comma-separated (default: all; those that cannot open say why).
        #[arg(long, value_delimiter = ',')]
        stacks: Vec<String>,
        /// Warm rounds per measurement; the best is kept.
        #[arg(long, default_value_t = 3)]
        rounds: usize,
        /// Measure fuzz throughput (new-state and warm cases per second, time to minimize)
        /// per stack and fault backend instead, over --cases generated cases.
        #[arg(long)]
        fuzz: bool,
        /// Also write the figures as JSON to this file.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Internal: measure this stack in this process (the benchmark's child).
        #[arg(long, hide = true)]
        in_process: Option<String>,
        /// Internal: where the child writes its measurement.
        #[arg(long, hide = true)]
        child_out: Option<PathBuf>,
    },
    /// Emit a scene as a standalone program that reproduces it without umbra (exit status 2 and
    /// the reason when the scene uses something the emitter does not support).
    Repro {
        file: PathBuf,
        /// What to emit: c (EGL surfaceless + GL 3.3 core; link with -lEGL -lGL).
        #[arg(long, default_value = "c")]
        emit: String,
    },
    /// Fuzz a backend with generated scenes (its regression file first): every case is judged
    /// against the spec and bit for bit against the driver profile; every failure is shrunk
    /// (proptest, then the domain minimizer) and reported in <out> (index.html, junit.xml,
    /// a case directory with the minimized scene, images and explain trace).
    Fuzz {
        /// A stack name, or a test-only faulty oracle: fault:incr-wrap,
        /// fault:invert-ignores-mask, fault:swapped-faces, fault:constant-alpha-as-color,
        /// fault:linear-blit-as-nearest.
        #[arg(long)]
        backend: String,
        /// Number of generated scenes.
        #[arg(long, default_value_t = umbra::fuzz::DEFAULT_CASES)]
        cases: usize,
        /// Seed of the scene generator.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Report directory.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Persist findings: a line in cases/regressions/<backend>.txt (replayed first by
        /// every later fuzz run and by cargo test) and the minimized scene in cases/corpus/.
        #[arg(long)]
        persist: bool,
        /// Report failures as found, without shrinking them (a quick triage).
        #[arg(long)]
        no_minimize: bool,
    },
    /// Replay a scene: the oracle's prediction, or with --backend its verdict (exit 1 on failure).
    Replay {
        file: PathBuf,
        /// A stack name or fault:<name>.
        #[arg(long)]
        backend: Option<String>,
    },
    /// Minimize a scene that breaks a property on a backend (a conformance failure, or a profile
    /// mismatch not in its expectations) and print the minimized RON.
    Minimize {
        file: PathBuf,
        /// A stack name or fault:<name>.
        #[arg(long)]
        backend: String,
    },
    /// Compare a stack's profile findings on what `cargo test` runs there (the suite, its fuzz
    /// regressions, the property cases) with expectations/<stack>.ron; --write makes the known
    /// profile findings what was found (known failures are left to people).
    Expectations {
        /// Stacks, comma-separated (default: all).
        #[arg(long, value_delimiter = ',')]
        stacks: Vec<String>,
        /// Rewrite known_profile_findings.
        #[arg(long)]
        write: bool,
    },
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
    let command = cli.command.unwrap_or(Command::Run {
        stacks: vec![],
        out: None,
        timeout: 20,
        fuzz_cases: umbra::harness::run::DEFAULT_FUZZ_CASES,
        seed: 1,
    });
    match command {
        Command::Run {
            stacks,
            out,
            timeout,
            fuzz_cases,
            seed,
        } => conformance_run(stacks, out, timeout, fuzz_cases, seed),
        Command::Explain { file, pixel, model } => explain(&file, &pixel, &model),
        Command::Bench {
            cases,
            seed,
            stacks,
            fuzz: true,
            ..
        } => bench_fuzz(cases, seed, stacks),
        Command::Bench {
            cases,
            seed,
            stacks,
            rounds,
            json,
            in_process,
            child_out,
            fuzz: false,
        } => bench(cases, seed, stacks, rounds, json, in_process, child_out),
        Command::Repro { file, emit } => repro(&file, &emit),
        Command::Fuzz {
            backend,
            cases,
            seed,
            out,
            persist,
            no_minimize,
        } => umbra::fuzz::cli::fuzz_command(&backend, cases, seed, out, persist, !no_minimize),
        Command::Replay { file, backend } => umbra::fuzz::cli::replay(&file, backend.as_deref()),
        Command::Minimize { file, backend } => umbra::fuzz::cli::minimize_command(&file, &backend),
        Command::Expectations { stacks, write } => expectations_command(&stacks, write),
        Command::Worker { stack, test_hooks } => {
            let Some(stack) = Stack::from_name(&stack) else {
                eprintln!("umbra worker: unknown stack '{stack}'");
                return ExitCode::from(2);
            };
            ExitCode::from(umbra_backends::worker::serve(stack, test_hooks) as u8)
        }
    }
}

fn expectations_command(stacks: &[String], write: bool) -> ExitCode {
    let fail = |e: String| {
        eprintln!("umbra expectations: {e}");
        ExitCode::from(2)
    };
    let (stacks, exe) = match stacks_and_exe(stacks) {
        Ok(found) => found,
        Err(e) => return fail(e),
    };
    let mut clean = true;
    for stack in stacks {
        let r = match umbra::harness::refresh::refresh(&exe, stack) {
            Ok(r) => r,
            Err(e) => return fail(e),
        };
        println!(
            "{}: {} profile findings ({} new, {} gone), {} conformance results need a person",
            stack.name(),
            r.findings.len(),
            r.new.len(),
            r.gone.len(),
            r.unexpected.len()
        );
        for n in &r.new {
            println!("  new: {n}");
        }
        for g in &r.gone {
            println!("  gone: {g}");
        }
        for u in &r.unexpected {
            println!("  {u}");
        }
        clean &= r.new.is_empty() && r.gone.is_empty() && r.unexpected.is_empty();
        if write {
            if let Err(e) = umbra::harness::refresh::write(stack, r.findings) {
                return fail(e);
            }
        }
    }
    if clean {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn parse_stacks(names: &[String]) -> Result<Vec<Stack>, String> {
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

/// The stacks named (all when none) and this executable, which workers are started from.
fn stacks_and_exe(names: &[String]) -> Result<(Vec<Stack>, PathBuf), String> {
    let stacks = parse_stacks(names)?;
    let exe = std::env::current_exe()
        .map_err(|e| format!("cannot find its own executable to start workers: {e}"))?;
    Ok((stacks, exe))
}

fn conformance_run(
    stacks: Vec<String>,
    out: Option<PathBuf>,
    timeout: u64,
    fuzz_cases: usize,
    seed: u64,
) -> ExitCode {
    let (stacks, exe) = match stacks_and_exe(&stacks) {
        Ok(found) => found,
        Err(e) => {
            eprintln!("umbra: {e}");
            return ExitCode::from(2);
        }
    };
    let options = run::RunOptions {
        exe,
        stacks,
        out: out.unwrap_or_else(report::default_dir),
        timeout: Duration::from_secs(timeout),
        effect_size: umbra::harness::suite::PRESENTABLE_SIZE,
        fuzz_cases,
        seed,
    };
    let summary = match run::run(&options) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("umbra: {e}");
            return ExitCode::from(2);
        }
    };
    println!("{}", summary.matrix);
    for (stack, why) in &summary.missing {
        println!("stack {} not available: {why}", stack.name());
    }
    for lint in &summary.lints {
        println!("lint: {lint}");
    }
    let bad = summary.bad();
    for r in &bad {
        println!(
            "{} {} on {}: {}",
            r.status,
            r.scene,
            r.column,
            r.detail.lines().next().unwrap_or("")
        );
    }
    let findings = summary
        .reports
        .iter()
        .filter(|r| r.profile_finding.is_some())
        .count();
    if findings > 0 {
        println!("{findings} profile findings (bit-exact mismatches with the driver profile); see the report");
    }
    println!("report: {}", options.out.join("summary.txt").display());
    if bad.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn explain(file: &std::path::Path, pixel: &str, model: &str) -> ExitCode {
    let scene = match umbra_cases::load_file(file) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("umbra explain: {e}");
            return ExitCode::from(2);
        }
    };
    let Some((x, y)) = pixel
        .split_once(',')
        .and_then(|(x, y)| Some((x.trim().parse().ok()?, y.trim().parse().ok()?)))
    else {
        eprintln!("umbra explain: --pixel '{pixel}' is not 'x,y'");
        return ExitCode::from(2);
    };
    let model = match model {
        "spec" => umbra_oracle::Model::GL_SPEC,
        "llvmpipe" => umbra_oracle::Model::profile(umbra_oracle::Driver::Llvmpipe),
        "softpipe" => umbra_oracle::Model::profile(umbra_oracle::Driver::Softpipe),
        "zink" => umbra_oracle::Model::profile(umbra_oracle::Driver::Zink),
        "lavapipe" => umbra_oracle::Model::profile(umbra_oracle::Driver::Lavapipe),
        other => {
            eprintln!("umbra explain: --model '{other}' is not spec, llvmpipe, softpipe, zink or lavapipe");
            return ExitCode::from(2);
        }
    };
    let p = umbra_oracle::explain(&scene, model, x, y);
    for e in &p.trace {
        println!("command {}: {}", e.command, e.text);
    }
    for r in &p.readbacks {
        if x < r.plane.width && y < r.plane.height {
            let t = r.plane.texel(x, y);
            let values: Vec<String> = t
                .alternatives
                .iter()
                .map(|s| umbra_oracle::draw::show4(s.value))
                .collect();
            println!(
                "read-back at command {} ({:?}): {}",
                r.command,
                r.buffer,
                values.join(" or ")
            );
            for rule in t.rules.iter() {
                println!("  open because {}", rule.describe());
            }
        }
    }
    for l in &p.lints {
        println!("lint: {l}");
    }
    ExitCode::SUCCESS
}

fn bench(
    cases: usize,
    seed: u64,
    stacks: Vec<String>,
    rounds: usize,
    json: Option<PathBuf>,
    in_process: Option<String>,
    child_out: Option<PathBuf>,
) -> ExitCode {
    let fail = |e: String| {
        eprintln!("umbra bench: {e}");
        ExitCode::from(2)
    };
    let (stacks, exe) = match stacks_and_exe(&stacks) {
        Ok(found) => found,
        Err(e) => return fail(e),
    };
    let options = umbra::bench::BenchOptions {
        exe,
        stacks,
        cases,
        seed,
        rounds: rounds.max(1),
    };
    if let Some(name) = in_process {
        let Some(stack) = Stack::from_name(&name) else {
            return fail(format!("unknown stack '{name}'"));
        };
        let Some(out) = child_out else {
            return fail("--in-process needs --child-out".into());
        };
        return match umbra::bench::child(&options, stack, &out) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => fail(format!("{name}: {e}")),
        };
    }
    let report = match umbra::bench::run(&options) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    println!("{}", report.table());
    if let Some(path) = json {
        if let Err(e) = umbra::harness::report::write_atomic(&path, report.json().as_bytes()) {
            return fail(format!("{}: {e}", path.display()));
        }
    }
    ExitCode::SUCCESS
}

fn bench_fuzz(cases: usize, seed: u64, stacks: Vec<String>) -> ExitCode {
    let fail = |e: String| {
        eprintln!("umbra bench --fuzz: {e}");
        ExitCode::from(2)
    };
    let (stacks, exe) = match stacks_and_exe(&stacks) {
        Ok(found) => found,
        Err(e) => return fail(e),
    };
    match umbra::bench::fuzz::run(&exe, &stacks, cases, seed) {
        Ok(rows) => {
            println!("{}", umbra::bench::fuzz::table(&rows));
            ExitCode::SUCCESS
        }
        Err(e) => fail(e),
    }
}

fn repro(file: &std::path::Path, emit: &str) -> ExitCode {
    if umbra::repro::Emit::from_name(emit).is_none() {
        eprintln!("umbra repro: --emit '{emit}' is not supported (supported: c)");
        return ExitCode::from(2);
    }
    let scene = match umbra_cases::load_file(file) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("umbra repro: {e}");
            return ExitCode::from(2);
        }
    };
    match umbra::repro::emit(&scene) {
        Ok(c) => {
            print!("{c}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("umbra repro: {}: {e}", file.display());
            ExitCode::from(2)
        }
    }
}
