//! Budgets: the limits on one solve, and the [`Meter`] every long stage reads them through.
//!
//! A [`Budget`] states the limits (wall time, memory, expansions, a [`CancelToken`]).
//! Grounding, quantifier expansion and Graph2NL's path enumeration charge their work to a
//! [`Meter`] made from it; the search checks the same limits on every expansion. A stage
//! that runs out stops with a [`Stop`], which solvers report as
//! [`Outcome::BudgetExhausted`](crate::search::Outcome::BudgetExhausted) or
//! [`Outcome::Cancelled`](crate::search::Outcome::Cancelled): an answer, not an error.
//!
//! Memory is an estimate of the data a stage builds (not the allocator's count). Without
//! a memory limit the estimate is still capped, at half of the machine's memory
//! ([`default_memory_limit`]), so an input that would need more ends as
//! `memory-limit` instead of aborting the process when an allocation fails.
//!
//! ```
//! use std::time::Duration;
//! use roblm::budget::{Budget, Limit, Meter, Stop};
//!
//! let budget = Budget::unlimited().with_memory_bytes(1000);
//! let meter = Meter::new(&budget);
//! assert!(meter.charge(600).is_ok());
//! assert_eq!(meter.charge(600), Err(Stop::Limit(Limit::Memory)));
//! assert!(meter.is_stopped());
//! assert_eq!(meter.result(), Err(Stop::Limit(Limit::Memory)));
//!
//! let zero = Meter::new(&Budget::unlimited().with_time(Duration::ZERO));
//! assert_eq!(zero.check(), Err(Stop::Limit(Limit::Time)));
//! ```

use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

/// Which budget ran out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Limit {
    /// Wall-clock time.
    Time,
    /// Memory.
    Memory,
    /// Node expansions.
    Expansions,
}

/// A flag another thread sets to stop a search cooperatively.
#[derive(Debug, Clone, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    /// A fresh, unset token.
    pub fn new() -> Self {
        Self::default()
    }
    /// Asks every search holding a clone of this token to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed)
    }
    /// True once [`cancel`](Self::cancel) was called.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Limits on one solve. The default is unlimited (but see [`default_memory_limit`]).
#[derive(Debug, Clone, Default)]
pub struct Budget {
    /// Wall-clock limit.
    pub time: Option<Duration>,
    /// Memory limit in bytes (for the data grounding and search build).
    pub memory_bytes: Option<u64>,
    /// Maximum number of expansions.
    pub expansions: Option<u64>,
    /// Cooperative cancellation.
    pub cancel: Option<CancelToken>,
}

impl Budget {
    /// No limits.
    pub fn unlimited() -> Self {
        Self::default()
    }
    /// With a wall-clock limit.
    pub fn with_time(mut self, limit: Duration) -> Self {
        self.time = Some(limit);
        self
    }
    /// With a memory limit in bytes.
    pub fn with_memory_bytes(mut self, bytes: u64) -> Self {
        self.memory_bytes = Some(bytes);
        self
    }
    /// With an expansion limit.
    pub fn with_expansions(mut self, n: u64) -> Self {
        self.expansions = Some(n);
        self
    }
    /// With a cancellation token.
    pub fn with_cancel(mut self, token: CancelToken) -> Self {
        self.cancel = Some(token);
        self
    }
    /// The memory the estimate may reach: the stated limit, else
    /// [`default_memory_limit`].
    pub fn memory_limit(&self) -> u64 {
        self.memory_bytes.unwrap_or_else(default_memory_limit)
    }
    /// What is left of this budget after `meter`'s stage: the time it took and the
    /// memory it charged are taken off (the cancellation token and the expansions are
    /// kept).
    pub fn after(&self, meter: &Meter) -> Budget {
        let mut rest = self.clone();
        rest.time = self.time.map(|t| t.saturating_sub(meter.elapsed()));
        rest.memory_bytes = self
            .memory_bytes
            .map(|m| m.saturating_sub(meter.used_bytes()));
        rest
    }
}

/// Why a metered stage stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Stop {
    /// A budget ran out.
    Limit(Limit),
    /// The caller cancelled.
    Cancelled,
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stop::Limit(Limit::Time) => "time limit reached",
            Stop::Limit(Limit::Memory) => "memory limit reached",
            Stop::Limit(Limit::Expansions) => "expansion limit reached",
            Stop::Cancelled => "cancelled",
        })
    }
}

impl std::error::Error for Stop {}

/// How many cheap [`Meter::tick`]s pass between two looks at the clock and the token.
const CHECK_EVERY: u32 = 1024;

/// A running account of one stage's work against a [`Budget`].
///
/// [`charge`](Self::charge) counts the bytes of data the stage builds,
/// [`tick`](Self::tick) a unit of work; every 1,024 calls the clock and the cancellation
/// token are read. The first limit reached latches: later calls fail at once, so deep
/// recursions can test [`is_stopped`](Self::is_stopped) and unwind, and the caller reads
/// [`result`](Self::result) at the end. Single-threaded (it uses `Cell`s).
#[derive(Debug)]
pub struct Meter {
    start: Instant,
    deadline: Option<Instant>,
    memory: u64,
    cancel: Option<CancelToken>,
    bytes: Cell<u64>,
    ticks: Cell<u32>,
    stopped: Cell<Option<Stop>>,
}

impl Meter {
    /// A meter for `budget`, starting now.
    pub fn new(budget: &Budget) -> Meter {
        let start = Instant::now();
        Meter {
            start,
            // A limit too far away to represent is no limit.
            deadline: budget.time.and_then(|t| start.checked_add(t)),
            memory: budget.memory_limit(),
            cancel: budget.cancel.clone(),
            bytes: Cell::new(0),
            ticks: Cell::new(0),
            stopped: Cell::new(None),
        }
    }

    /// A meter without limits but the default memory cap.
    pub fn unlimited() -> Meter {
        Meter::new(&Budget::unlimited())
    }

    /// Counts `bytes` of new data and one unit of work.
    #[inline]
    pub fn charge(&self, bytes: usize) -> Result<(), Stop> {
        let total = self.bytes.get().saturating_add(bytes as u64);
        self.bytes.set(total);
        if total > self.memory {
            return self.stop(Stop::Limit(Limit::Memory));
        }
        self.tick()
    }

    /// Counts one unit of work; reads the clock and the token every 1,024 calls.
    #[inline]
    pub fn tick(&self) -> Result<(), Stop> {
        if let Some(s) = self.stopped.get() {
            return Err(s);
        }
        let t = self.ticks.get().wrapping_add(1);
        self.ticks.set(t);
        if t % CHECK_EVERY == 0 {
            self.check()
        } else {
            Ok(())
        }
    }

    /// Reads the clock and the token now.
    pub fn check(&self) -> Result<(), Stop> {
        if let Some(s) = self.stopped.get() {
            return Err(s);
        }
        if self.cancel.as_ref().is_some_and(CancelToken::is_cancelled) {
            return self.stop(Stop::Cancelled);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return self.stop(Stop::Limit(Limit::Time));
        }
        Ok(())
    }

    fn stop(&self, why: Stop) -> Result<(), Stop> {
        self.stopped.set(Some(why));
        Err(why)
    }

    /// True once a limit was reached.
    #[inline]
    pub fn is_stopped(&self) -> bool {
        self.stopped.get().is_some()
    }

    /// `Err` with the first limit reached, if any.
    pub fn result(&self) -> Result<(), Stop> {
        match self.stopped.get() {
            Some(s) => Err(s),
            None => Ok(()),
        }
    }

    /// The bytes charged so far.
    pub fn used_bytes(&self) -> u64 {
        self.bytes.get()
    }

    /// The time since the meter was made.
    pub fn elapsed(&self) -> Duration {
        self.start.elapsed()
    }
}

/// The memory estimate's cap when a budget states none: half of the memory the machine
/// had available when first asked (the smallest of its physical memory, its cgroup's
/// limit and `MemAvailable`), or 4 GiB when none can be read.
pub fn default_memory_limit() -> u64 {
    static LIMIT: OnceLock<u64> = OnceLock::new();
    *LIMIT.get_or_init(|| machine_memory().map_or(4 << 30, |m| m / 2))
}

fn machine_memory() -> Option<u64> {
    let cgroup = std::fs::read_to_string("/sys/fs/cgroup/memory.max")
        .ok()
        .and_then(|s| s.trim().parse::<u64>().ok());
    let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
    let field = |name: &str| {
        meminfo
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
            .map(|kb| kb.saturating_mul(1024))
    };
    // Physical memory, the cgroup's limit, and what is available now.
    [field("MemTotal:"), cgroup, field("MemAvailable:")]
        .into_iter()
        .flatten()
        .min()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stop_latches() {
        let meter = Meter::new(&Budget::unlimited().with_memory_bytes(10));
        assert!(meter.charge(10).is_ok());
        assert_eq!(meter.charge(1), Err(Stop::Limit(Limit::Memory)));
        assert_eq!(meter.tick(), Err(Stop::Limit(Limit::Memory)));
        assert_eq!(meter.check(), Err(Stop::Limit(Limit::Memory)));
    }

    #[test]
    fn cancellation_is_seen_within_a_thousand_ticks() {
        let token = CancelToken::new();
        let meter = Meter::new(&Budget::unlimited().with_cancel(token.clone()));
        token.cancel();
        let stopped = (0..CHECK_EVERY).find(|_| meter.tick().is_err());
        assert!(stopped.is_some());
        assert_eq!(meter.result(), Err(Stop::Cancelled));
    }

    #[test]
    fn a_huge_time_limit_is_no_limit() {
        let meter = Meter::new(&Budget::unlimited().with_time(Duration::MAX));
        assert_eq!(meter.check(), Ok(()));
    }

    #[test]
    fn what_is_left_after_a_stage() {
        let budget = Budget::unlimited()
            .with_time(Duration::from_secs(10))
            .with_memory_bytes(100);
        let meter = Meter::new(&budget);
        meter.charge(40).unwrap();
        let rest = budget.after(&meter);
        assert_eq!(rest.memory_bytes, Some(60));
        assert!(rest.time.unwrap() <= Duration::from_secs(10));
        assert!(default_memory_limit() > 0);
    }
}
