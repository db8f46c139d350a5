//! `--minimize-budget SECONDS`: the time minimizing findings may take in all (every stack of a
//! run, every case of a fuzz run). Once spent, a finding is reported as found, and a
//! minimization under way keeps the smallest scene it has confirmed so far.

use std::sync::Mutex;
use std::time::{Duration, Instant};

/// A budget's size (`None`: unbounded) and what was spent of it.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ledger {
    pub total: Option<Duration>,
    pub spent: Duration,
}

impl Ledger {
    /// The time left (`None`: unbounded).
    pub fn left(&self) -> Option<Duration> {
        self.total.map(|t| t.saturating_sub(self.spent))
    }
}

/// The process's budget, set from the command line.
static PROCESS: Mutex<Ledger> = Mutex::new(Ledger {
    total: None,
    spent: Duration::ZERO,
});

/// Makes `total` the process's budget (`None`: unbounded), nothing spent yet.
pub fn set(total: Option<Duration>) {
    if let Ok(mut l) = PROCESS.lock() {
        *l = Ledger {
            total,
            spent: Duration::ZERO,
        };
    }
}

/// Where minimizations charge their time.
#[derive(Debug, Default)]
pub enum Budget {
    /// The process's (`--minimize-budget`).
    #[default]
    Process,
    /// One of its own (a test's).
    Own(Mutex<Ledger>),
}

impl Budget {
    /// A budget of its own of `total`.
    pub fn of(total: Duration) -> Budget {
        Budget::Own(Mutex::new(Ledger {
            total: Some(total),
            spent: Duration::ZERO,
        }))
    }

    fn with<T>(&self, f: impl FnOnce(&mut Ledger) -> T) -> Option<T> {
        let lock = match self {
            Budget::Process => PROCESS.lock(),
            Budget::Own(l) => l.lock(),
        };
        lock.ok().map(|mut l| f(&mut l))
    }

    /// Its state now.
    pub fn ledger(&self) -> Ledger {
        self.with(|l| *l).unwrap_or_default()
    }

    /// The budget is bounded and spent.
    pub fn spent(&self) -> bool {
        self.ledger().left().is_some_and(|l| l.is_zero())
    }
}

/// One minimization's share: when it must stop (none when unbounded), its time charged to the
/// budget when dropped.
pub struct Charge<'a> {
    budget: &'a Budget,
    started: Instant,
    deadline: Option<Instant>,
}

impl<'a> Charge<'a> {
    pub fn start(budget: &'a Budget) -> Charge<'a> {
        let started = Instant::now();
        Charge {
            budget,
            started,
            deadline: budget.ledger().left().map(|l| started + l),
        }
    }

    /// The deadline has passed.
    pub fn over(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

impl Drop for Charge<'_> {
    fn drop(&mut self) {
        let took = self.started.elapsed();
        self.budget.with(|l| l.spent += took);
    }
}

/// The `--minimize-budget` flag.
#[derive(Debug, Clone, clap::Args)]
pub struct BudgetArgs {
    /// Seconds the whole run may spend minimizing findings (default: no bound); a finding met
    /// after it is spent is reported as found.
    #[arg(long, value_name = "SECONDS")]
    pub minimize_budget: Option<f64>,
}

impl BudgetArgs {
    /// Makes it the budget of every later minimization of this process.
    pub fn apply(&self) {
        set(self
            .minimize_budget
            .map(|s| Duration::try_from_secs_f64(s.max(0.0)).unwrap_or(Duration::MAX)));
    }
}
