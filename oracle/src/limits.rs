//! Bounds on one prediction: the memory its scene may need (footprint.rs), checked before it
//! runs, and a time limit, checked cooperatively while it runs (between commands, and every
//! row or batch of fragments of the long loops), never by stopping a thread.

use std::cell::Cell;
use std::fmt;
use std::time::{Duration, Instant};

use crate::footprint::{self, Footprint};

/// What a prediction may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Most bytes the scene's [`footprint::worst_case`] may reach.
    pub max_memory: u64,
    /// Longest a prediction may run; `None`: no limit.
    pub timeout: Option<Duration>,
}

impl Limits {
    /// No bound at all (tests, benchmarks).
    pub const NONE: Limits = Limits {
        max_memory: u64::MAX,
        timeout: None,
    };
}

/// Why a prediction was not made.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Refusal {
    /// The scene's footprint is over the limit; nothing ran.
    TooBig { footprint: Footprint, limit: u64 },
    /// The time ran out at command `command`.
    TimedOut { limit: Duration, command: usize },
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Refusal::TooBig { footprint, limit } => write!(
                f,
                "the scene may need {footprint}, over the limit of {} (--max-scene-memory)",
                footprint::gib(*limit)
            ),
            Refusal::TimedOut { limit, command } => write!(
                f,
                "the oracle's prediction ran out of time ({limit:?}, --oracle-timeout) at command {command}"
            ),
        }
    }
}

/// Refuses a scene whose footprint is over `limits`.
pub fn check_memory(scene: &umbra_cases::ir::Scene, limits: Limits) -> Result<(), Refusal> {
    let footprint = footprint::of(scene);
    if footprint.total() > limits.max_memory {
        return Err(Refusal::TooBig {
            footprint,
            limit: limits.max_memory,
        });
    }
    Ok(())
}

thread_local! {
    /// The deadline of the prediction running on this thread.
    static DEADLINE: Cell<Option<Instant>> = const { Cell::new(None) };
}

/// The deadline of this thread's prediction while it lives; the previous one after.
pub(crate) struct DeadlineScope {
    previous: Option<Instant>,
}

impl DeadlineScope {
    pub(crate) fn enter(timeout: Option<Duration>) -> DeadlineScope {
        let deadline = timeout.and_then(|t| Instant::now().checked_add(t));
        DeadlineScope {
            previous: DEADLINE.with(|d| d.replace(deadline)),
        }
    }
}

impl Drop for DeadlineScope {
    fn drop(&mut self) {
        DEADLINE.with(|d| d.set(self.previous));
    }
}

/// True once this thread's prediction is past its deadline: the loop asking stops, and the
/// prediction is thrown away.
pub(crate) fn out_of_time() -> bool {
    DEADLINE.with(|d| d.get().is_some_and(|t| Instant::now() >= t))
}
