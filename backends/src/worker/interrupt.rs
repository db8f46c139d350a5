//! The harness's interrupt flag: set to the signal's number when the run was asked to stop
//! (SIGINT, SIGTERM). Workers share the harness's process group, so they get the same signal;
//! the client then reports the running case as interrupted instead of crashed.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

/// A shared "stop" flag holding the signal that set it (0: not set).
#[derive(Debug, Clone)]
pub struct Interrupt(Arc<AtomicUsize>);

impl Interrupt {
    /// A flag of its own, set only through [`Interrupt::raise`] (tests).
    pub fn new() -> Interrupt {
        Interrupt(Arc::new(AtomicUsize::new(0)))
    }

    /// The process's flag: the one signal handlers set and workers watch by default.
    pub fn process() -> Interrupt {
        static FLAG: OnceLock<Interrupt> = OnceLock::new();
        FLAG.get_or_init(Interrupt::new).clone()
    }

    /// The atomic a signal handler stores the signal number into.
    pub fn atomic(&self) -> &Arc<AtomicUsize> {
        &self.0
    }

    /// Sets the flag to `signal`.
    pub fn raise(&self, signal: i32) {
        self.0.store(signal.max(1) as usize, Ordering::SeqCst);
    }

    /// The signal that set the flag, if any.
    pub fn signal(&self) -> Option<i32> {
        match self.0.load(Ordering::SeqCst) {
            0 => None,
            s => Some(s as i32),
        }
    }

    /// Waits up to `grace` for the flag (a worker killed by SIGINT is usually the harness's
    /// own interrupt, whose handler may run a moment later).
    pub fn wait(&self, grace: Duration) -> Option<i32> {
        let deadline = Instant::now() + grace;
        loop {
            if let Some(s) = self.signal() {
                return Some(s);
            }
            if Instant::now() >= deadline {
                return None;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }
}

impl Default for Interrupt {
    /// The process's flag.
    fn default() -> Interrupt {
        Interrupt::process()
    }
}

/// The case that was running has no result: the harness was interrupted by `signal`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Interrupted {
    pub signal: i32,
}

impl Interrupted {
    /// "SIGINT", "SIGTERM" or "signal N".
    pub fn name(&self) -> String {
        signal_name(self.signal)
    }
}

/// The usual name of an interrupting signal.
pub fn signal_name(signal: i32) -> String {
    match signal {
        libc::SIGINT => "SIGINT".into(),
        libc::SIGTERM => "SIGTERM".into(),
        libc::SIGHUP => "SIGHUP".into(),
        s => format!("signal {s}"),
    }
}

/// Signals that mean "stop the run" when they end a worker.
pub fn is_stop_signal(signal: i32) -> bool {
    matches!(signal, libc::SIGINT | libc::SIGTERM | libc::SIGHUP)
}
