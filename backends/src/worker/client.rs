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

use super::interrupt::{is_stop_signal, Interrupt, Interrupted};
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
    /// The harness's interrupt flag (the process's by default): set, it ends the wait for an
    /// answer and the case is `Interrupted`.
    pub interrupt: Interrupt,
}

impl Default for WorkerOptions {
    fn default() -> Self {
        WorkerOptions {
            timeout: Duration::from_secs(20),
            test_hooks: false,
            shader_cache_dir: default_shader_cache_dir(),
            stderr_tail_bytes: 8192,
            interrupt: Interrupt::default(),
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
    /// Deaths while idle not yet taken by the caller.
    between_cases: Vec<String>,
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
            between_cases: Vec::new(),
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

    /// Runs one scene, or says that the harness was interrupted before it finished.
    pub fn try_run(&mut self, scene: &Scene) -> Result<CaseResult, Interrupted> {
        self.try_request(&Request::Run(Box::new(scene.clone())))
    }

    /// Sends any request (the test hooks included) and waits for its answer; an interrupt is
    /// reported as a crash naming the signal (callers that stop on interrupts use
    /// [`Worker::try_request`]).
    pub fn request(&mut self, request: &Request) -> CaseResult {
        self.try_request(request)
            .unwrap_or_else(|i| CaseResult::Crash {
                status: format!("interrupted by {} before the case finished", i.name()),
                stderr: String::new(),
            })
    }

    /// Sends any request and waits for its answer. A worker that died while idle (before it
    /// received the request) costs the request nothing: it is noted (see
    /// [`Worker::take_deaths_between_cases`]) and a fresh worker gets the request. A worker
    /// ended by SIGINT or SIGTERM while the harness was interrupted, or an interrupt while
    /// waiting, is `Err(Interrupted)`, not a crash.
    pub fn try_request(&mut self, request: &Request) -> Result<CaseResult, Interrupted> {
        for attempt in 0..2 {
            if let Some(signal) = self.options.interrupt.signal() {
                return Err(Interrupted { signal });
            }
            let process = match self.live_process() {
                Ok(p) => p,
                Err(e) => {
                    return Ok(CaseResult::Crash {
                        status: format!("a fresh worker did not start: {e}"),
                        stderr: String::new(),
                    })
                }
            };
            match self.exchange(process, request) {
                Exchange::Answered(p, result) => {
                    self.process = Some(p);
                    return Ok(result);
                }
                Exchange::Ended(result) => return result,
                Exchange::NotReceived(p, what) if attempt == 0 => {
                    let end = p.ended(what);
                    self.between_cases
                        .push(format!("worker died between cases: {}", end.summary()));
                }
                Exchange::NotReceived(p, what) => {
                    return self.charge(p.ended(format!("{what} (a fresh worker, twice in a row)")))
                }
            }
        }
        unreachable!("the loop returns on its second attempt")
    }

    /// Workers that died while idle since the last call, each as "worker died between cases:
    /// how; stderr" (the case after each ran in a fresh worker).
    pub fn take_deaths_between_cases(&mut self) -> Vec<String> {
        std::mem::take(&mut self.between_cases)
    }

    /// Replaces the worker process with a fresh one, so that nothing an earlier case left in
    /// the driver decides the next (a rerun of an unexpected result). On an error no process
    /// is left, and the next request tries to start one again.
    pub fn restart(&mut self) -> Result<(), String> {
        if let Some(p) = self.process.take() {
            p.close();
        }
        let (process, _) = start(&self.exe, &self.stack, &self.options)?;
        self.process = Some(process);
        Ok(())
    }

    /// The process id of the running worker, if one is running.
    pub fn pid(&self) -> Option<u32> {
        self.process.as_ref().map(|p| p.child.id())
    }

    /// The running worker, or a fresh one when there is none or it died while idle.
    fn live_process(&mut self) -> Result<Process, String> {
        if let Some(mut p) = self.process.take() {
            match p.child.try_wait() {
                Ok(None) => return Ok(p),
                _ => {
                    let end = p.ended("it exited while idle".into());
                    self.between_cases
                        .push(format!("worker died between cases: {}", end.summary()));
                }
            }
        }
        start(&self.exe, &self.stack, &self.options).map(|(p, _)| p)
    }

    /// Sends `request` and waits for the receipt, then the answer, within the timeout.
    fn exchange(&self, mut process: Process, request: &Request) -> Exchange {
        let deadline = Instant::now() + self.options.timeout;
        if let Err(e) = write_frame(&mut process.stdin, request) {
            return Exchange::NotReceived(process, format!("the request could not be sent: {e}"));
        }
        let mut received = false;
        loop {
            match self.wait_frame(&process, deadline) {
                Wait::Frame(response) if !received && matches!(*response, Response::Received) => {
                    received = true
                }
                Wait::Frame(response) if received => {
                    return Exchange::Answered(process, answer(*response))
                }
                Wait::Frame(other) => {
                    let what = format!("protocol error: {other:?} out of turn");
                    return Exchange::Ended(self.charge(process.ended(what)));
                }
                Wait::Closed(what) if !received => return Exchange::NotReceived(process, what),
                Wait::Closed(what) => return Exchange::Ended(self.charge(process.ended(what))),
                Wait::TimedOut => {
                    let stderr = process.kill();
                    return Exchange::Ended(Ok(CaseResult::Timeout {
                        after: self.options.timeout,
                        stderr,
                    }));
                }
                Wait::Interrupted(signal) => {
                    process.kill();
                    return Exchange::Ended(Err(Interrupted { signal }));
                }
            }
        }
    }

    /// The next frame before `deadline`, watching the interrupt flag.
    fn wait_frame(&self, process: &Process, deadline: Instant) -> Wait {
        loop {
            if let Some(signal) = self.options.interrupt.signal() {
                return Wait::Interrupted(signal);
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Wait::TimedOut;
            }
            match process.responses.recv_timeout(left.min(INTERRUPT_POLL)) {
                Ok(Ok(response)) => return Wait::Frame(Box::new(response)),
                Ok(Err(e)) => return Wait::Closed(format!("no answer: {e}")),
                Err(RecvTimeoutError::Disconnected) => return Wait::Closed("no answer".into()),
                Err(RecvTimeoutError::Timeout) => {}
            }
        }
    }

    /// A worker that ended after receiving the request: a crash of the case, unless a stop
    /// signal ended it while the harness was interrupted.
    fn charge(&self, end: Ended) -> Result<CaseResult, Interrupted> {
        if end.signal.is_some_and(is_stop_signal) {
            if let Some(signal) = self.options.interrupt.wait(STOP_SIGNAL_GRACE) {
                return Err(Interrupted { signal });
            }
        }
        Ok(CaseResult::Crash {
            status: end.status,
            stderr: end.stderr,
        })
    }
}

/// How often a wait looks at the interrupt flag.
const INTERRUPT_POLL: Duration = Duration::from_millis(50);

/// How long a worker ended by SIGINT or SIGTERM waits for the harness's own flag.
const STOP_SIGNAL_GRACE: Duration = Duration::from_millis(500);

/// What became of one request.
enum Exchange {
    Answered(Process, CaseResult),
    /// The worker ended (or was killed) after receiving the request.
    Ended(Result<CaseResult, Interrupted>),
    /// The worker ended before receiving the request: the request did not run.
    NotReceived(Process, String),
}

/// What a wait for a frame came to.
enum Wait {
    Frame(Box<Response>),
    Closed(String),
    TimedOut,
    Interrupted(i32),
}

/// A worker's answer to a request it received.
fn answer(response: Response) -> CaseResult {
    match response {
        Response::Outcome(o) => CaseResult::Outcome(*o),
        Response::Refused(why) | Response::OpenFailed(why) => CaseResult::Refused(why),
        Response::Info(_) => {
            CaseResult::Refused("the worker answered Info to another request".into())
        }
        Response::Received => {
            CaseResult::Refused("the worker acknowledged the request twice".into())
        }
    }
}

/// How a worker process ended.
struct Ended {
    /// What happened, and the exit status or signal.
    status: String,
    /// The signal that ended it, if one did.
    signal: Option<i32>,
    stderr: String,
}

impl Ended {
    /// One line: the status, then the last stderr line.
    fn summary(&self) -> String {
        match self.stderr.trim_end().lines().last() {
            Some(line) => format!("{}; stderr: {line}", self.status),
            None => self.status.clone(),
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
    let deadline = Instant::now() + options.timeout;
    let mut answer = process.responses.recv_timeout(options.timeout);
    if let Ok(Ok(Response::Received)) = answer {
        answer = process
            .responses
            .recv_timeout(deadline.saturating_duration_since(Instant::now()));
    }
    match answer {
        Ok(Ok(Response::Info(info))) => Ok((process, *info)),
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
    /// says how it ended, with its stderr.
    fn ended(mut self, what: String) -> Ended {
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
        let signal = status.and_then(|s| s.signal());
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
        Ended {
            status: format!("{what}: {status}"),
            signal,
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
