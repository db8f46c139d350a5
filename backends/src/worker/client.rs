//! The harness side: starts a worker for a stack, sends it scenes, and turns a worker that dies
//! or stops answering into a `Crash` or `Timeout` result; the next case gets a fresh worker.

use std::collections::VecDeque;
use std::io::{BufReader, Read};
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use umbra_cases::ir::Scene;

use super::protocol::{read_frame, write_frame, Request, Response};
use crate::{BackendInfo, Outcome, Stack};

/// How workers are started and watched.
#[derive(Debug, Clone)]
pub struct WorkerOptions {
    /// Longest wait for one answer (a case, or the start-up handshake).
    pub timeout: Duration,
    /// Pass --test-hooks (the Abort and Hang requests).
    pub test_hooks: bool,
    /// MESA_SHADER_CACHE_DIR of the worker.
    pub shader_cache_dir: PathBuf,
    /// Bytes of the worker's stderr kept for crash reports.
    pub stderr_tail_bytes: usize,
}

impl Default for WorkerOptions {
    fn default() -> Self {
        WorkerOptions {
            timeout: Duration::from_secs(20),
            test_hooks: false,
            shader_cache_dir: default_shader_cache_dir(),
            stderr_tail_bytes: 8192,
        }
    }
}

/// `<workspace>/target/mesa-shader-cache`.
pub fn default_shader_cache_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap_or(Path::new("."))
        .join("target")
        .join("mesa-shader-cache")
}

/// What one request to a worker came to.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseResult {
    /// The worker answered.
    Outcome(Outcome),
    /// The worker refused the request (an invalid scene, a test hook it does not honour).
    Refused(String),
    /// The worker died: how (signal or exit status, or a broken protocol) and its last stderr.
    Crash { status: String, stderr: String },
    /// No answer within the timeout; the worker was killed.
    Timeout { after: Duration, stderr: String },
}

/// A worker process for one stack; restarted after a crash or timeout.
pub struct Worker {
    exe: PathBuf,
    stack: Stack,
    options: WorkerOptions,
    process: Option<Process>,
    info: BackendInfo,
}

struct Process {
    child: Child,
    stdin: ChildStdin,
    responses: Receiver<std::io::Result<Response>>,
    stderr: Arc<Mutex<VecDeque<u8>>>,
    stderr_thread: Option<JoinHandle<()>>,
}

impl Worker {
    /// Starts `exe worker --stack NAME` with the stack's environment and asks for its info.
    /// Fails when the process cannot start or its backend cannot be opened (the message
    /// names the stack's package).
    pub fn spawn(exe: &Path, stack: Stack, options: WorkerOptions) -> Result<Worker, String> {
        let (process, info) = start(exe, &stack, &options)?;
        Ok(Worker {
            exe: exe.to_path_buf(),
            stack,
            options,
            process: Some(process),
            info,
        })
    }

    pub fn info(&self) -> &BackendInfo {
        &self.info
    }

    pub fn stack(&self) -> &Stack {
        &self.stack
    }

    /// Runs one scene.
    pub fn run(&mut self, scene: &Scene) -> CaseResult {
        self.request(&Request::Run(Box::new(scene.clone())))
    }

    /// Sends any request (the test hooks included) and waits for its answer.
    pub fn request(&mut self, request: &Request) -> CaseResult {
        let process = match self.process.take() {
            Some(p) => p,
            None => match start(&self.exe, &self.stack, &self.options) {
                Ok((p, _)) => p,
                Err(e) => {
                    return CaseResult::Crash {
                        status: format!("a fresh worker did not start: {e}"),
                        stderr: String::new(),
                    }
                }
            },
        };
        let mut process = process;
        if let Err(e) = write_frame(&mut process.stdin, request) {
            return process.crashed(format!("the request could not be sent: {e}"));
        }
        match process.responses.recv_timeout(self.options.timeout) {
            Ok(Ok(response)) => {
                self.process = Some(process);
                match response {
                    Response::Outcome(o) => CaseResult::Outcome(*o),
                    Response::Refused(why) | Response::OpenFailed(why) => CaseResult::Refused(why),
                    Response::Info(_) => {
                        CaseResult::Refused("the worker answered Info to another request".into())
                    }
                }
            }
            Ok(Err(e)) => process.crashed(format!("no answer: {e}")),
            Err(RecvTimeoutError::Disconnected) => process.crashed("no answer".into()),
            Err(RecvTimeoutError::Timeout) => {
                let stderr = process.kill();
                CaseResult::Timeout {
                    after: self.options.timeout,
                    stderr,
                }
            }
        }
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        if let Some(p) = self.process.take() {
            p.close();
        }
    }
}

fn start(
    exe: &Path,
    stack: &Stack,
    options: &WorkerOptions,
) -> Result<(Process, BackendInfo), String> {
    let _ = std::fs::create_dir_all(&options.shader_cache_dir);
    let mut command = Command::new(exe);
    command.args(["worker", "--stack", &stack.to_ron()]);
    if options.test_hooks {
        command.arg("--test-hooks");
    }
    command
        .envs(&stack.env)
        .env("MESA_SHADER_CACHE_DIR", &options.shader_cache_dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = command.spawn().map_err(|e| {
        format!(
            "{}: cannot start worker {}: {e}",
            stack.name(),
            exe.display()
        )
    })?;
    let (Some(stdin), Some(stdout), Some(stderr_pipe)) =
        (child.stdin.take(), child.stdout.take(), child.stderr.take())
    else {
        let _ = child.kill();
        let _ = child.wait();
        return Err(format!(
            "{}: the worker's pipes were not set up",
            stack.name()
        ));
    };
    let (tx, responses) = mpsc::channel();
    std::thread::spawn(move || {
        let mut r = BufReader::new(stdout);
        loop {
            let frame = match read_frame::<Response>(&mut r) {
                Ok(Some(f)) => Ok(f),
                Ok(None) => Err(std::io::Error::new(
                    std::io::ErrorKind::UnexpectedEof,
                    "the worker closed stdout",
                )),
                Err(e) => Err(e),
            };
            let end = frame.is_err();
            if tx.send(frame).is_err() || end {
                return;
            }
        }
    });
    let stderr = Arc::new(Mutex::new(VecDeque::new()));
    let tail = Arc::clone(&stderr);
    let limit = options.stderr_tail_bytes;
    let stderr_thread = std::thread::spawn(move || {
        let mut pipe = stderr_pipe;
        let mut buf = [0u8; 4096];
        while let Ok(n @ 1..) = pipe.read(&mut buf) {
            let Ok(mut t) = tail.lock() else { return };
            t.extend(&buf[..n]);
            let excess = t.len().saturating_sub(limit);
            t.drain(..excess);
        }
    });
    let mut process = Process {
        child,
        stdin,
        responses,
        stderr,
        stderr_thread: Some(stderr_thread),
    };
    if let Err(e) = write_frame(&mut process.stdin, &Request::Info) {
        return Err(startup_failure(
            stack,
            process,
            format!("cannot send Info: {e}"),
        ));
    }
    match process.responses.recv_timeout(options.timeout) {
        Ok(Ok(Response::Info(info))) => Ok((process, info)),
        Ok(Ok(Response::OpenFailed(e))) => {
            process.close();
            Err(e)
        }
        Ok(Ok(other)) => Err(startup_failure(
            stack,
            process,
            format!("answered Info with {other:?}"),
        )),
        Ok(Err(e)) => Err(startup_failure(
            stack,
            process,
            format!("no answer to Info: {e}"),
        )),
        Err(e) => Err(startup_failure(
            stack,
            process,
            format!("no answer to Info within {:?}: {e}", options.timeout),
        )),
    }
}

fn startup_failure(stack: &Stack, process: Process, what: String) -> String {
    let stderr = process.kill();
    format!(
        "{}: the worker failed at start-up: {what}; stderr: {stderr}",
        stack.name()
    )
}

impl Process {
    /// The worker stopped answering: waits briefly for it to exit (killing it otherwise) and
    /// reports how it ended with its stderr.
    fn crashed(mut self, what: String) -> CaseResult {
        let deadline = Instant::now() + Duration::from_secs(2);
        let status = loop {
            match self.child.try_wait() {
                Ok(Some(s)) => break Some(s),
                Ok(None) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(10))
                }
                _ => break None,
            }
        };
        let status = match status {
            Some(s) => describe(s),
            None => {
                let _ = self.child.kill();
                let s = self
                    .child
                    .wait()
                    .map(describe)
                    .unwrap_or_else(|e| format!("wait failed: {e}"));
                format!("{what}; still running, killed ({s})")
            }
        };
        CaseResult::Crash {
            status: format!("{what}: {status}"),
            stderr: self.stderr_tail(),
        }
    }

    /// Kills the worker and returns its stderr tail.
    fn kill(mut self) -> String {
        let _ = self.child.kill();
        let _ = self.child.wait();
        self.stderr_tail()
    }

    /// Closes stdin so that the worker exits; kills it if it has not within a second.
    fn close(self) {
        let Process {
            mut child, stdin, ..
        } = self;
        drop(stdin);
        let deadline = Instant::now() + Duration::from_secs(1);
        while Instant::now() < deadline {
            if let Ok(Some(_)) = child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        let _ = child.kill();
        let _ = child.wait();
    }

    /// Everything the worker wrote to stderr (its last `stderr_tail_bytes`), after it exited.
    fn stderr_tail(&mut self) -> String {
        if let Some(t) = self.stderr_thread.take() {
            let _ = t.join();
        }
        let tail = self
            .stderr
            .lock()
            .map(|t| t.iter().copied().collect::<Vec<u8>>())
            .unwrap_or_default();
        String::from_utf8_lossy(&tail).into_owned()
    }
}

fn describe(s: ExitStatus) -> String {
    match (s.code(), s.signal()) {
        (Some(c), _) => format!("exited with status {c}"),
        (None, Some(sig)) => format!("killed by signal {sig}{}", signal_name(sig)),
        _ => format!("{s}"),
    }
}

fn signal_name(sig: i32) -> &'static str {
    match sig {
        libc::SIGABRT => " (SIGABRT)",
        libc::SIGSEGV => " (SIGSEGV)",
        libc::SIGKILL => " (SIGKILL)",
        libc::SIGBUS => " (SIGBUS)",
        libc::SIGILL => " (SIGILL)",
        libc::SIGFPE => " (SIGFPE)",
        _ => "",
    }
}
