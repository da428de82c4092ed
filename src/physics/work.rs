//! What a run will cost, said before it starts: every solver estimates its cell updates (or
//! integration steps) and the memory it will hold, and refuses past a limit with the
//! estimate in the message. A limit is a default a user may raise (`--max-work`,
//! `--max-memory`), never a silent cap.
//!
//! The defaults: 2e9 cell updates, about a minute and a half of one core at the foam
//! solver's 22 M updates/s (BENCHMARKS.md), and 2 GiB of held output. Estimates are made
//! from the initial state and the load's peak with the fastest wave either can carry, so
//! they err high; a run that would take hours or exhaust the machine is refused in
//! microseconds instead of being killed by the user.

use std::sync::atomic::{AtomicUsize, Ordering};

/// The most work and memory a run may take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    pub max_cell_updates: f64,
    pub max_bytes: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_cell_updates: 2e9,
            max_bytes: 2.0 * 1024.0 * 1024.0 * 1024.0,
        }
    }
}

/// How many requests to stop are in force ([`interrupt`]).
static INTERRUPTS: AtomicUsize = AtomicUsize::new(0);

/// While the guard lives, every run in the process that checks ([`check_interrupt`]) stops
/// between two steps with [`Interrupted`]: Ctrl-C in the Python package, which the process
/// as a whole receives (as a terminal's Ctrl-C stops the command line's every run). It
/// changes when a run ends, never what a finished run gives.
pub fn interrupt() -> InterruptGuard {
    INTERRUPTS.fetch_add(1, Ordering::SeqCst);
    InterruptGuard(())
}

/// The request of [`interrupt`]; dropping it withdraws the request.
#[must_use]
pub struct InterruptGuard(());

impl Drop for InterruptGuard {
    fn drop(&mut self) {
        INTERRUPTS.fetch_sub(1, Ordering::SeqCst);
    }
}

/// [`Interrupted`] at `t_s` while a request to stop is in force.
pub fn check_interrupt(t_s: f64) -> Result<(), Interrupted> {
    if INTERRUPTS.load(Ordering::Relaxed) > 0 {
        Err(Interrupted { t_s })
    } else {
        Ok(())
    }
}

/// A run stopped from outside ([`interrupt`]) at `t_s`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the run was interrupted at t = {t_s:e} s")]
pub struct Interrupted {
    pub t_s: f64,
}

impl crate::error::Blame for Interrupted {
    /// Stopped from outside (Ctrl-C): not the input's fault.
    fn is_bad_input(&self) -> bool {
        false
    }
}

/// Cell updates per second the estimate's time is quoted at (the foam solver at 2000 cells).
pub const UPDATES_PER_S: f64 = 2.2e7;

/// A run refused up front.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what} needs about {updates:.1e} cell updates (~{} at {:.0e}/s) and {mib:.0} MiB: past the limit of {max_updates:.1e} updates and {max_mib:.0} MiB; {hint}, or raise the limit with --max-work / --max-memory", human(updates / UPDATES_PER_S), UPDATES_PER_S)]
pub struct TooMuchWork {
    pub what: String,
    pub updates: f64,
    pub mib: f64,
    pub max_updates: f64,
    pub max_mib: f64,
    pub hint: String,
}

// work refused up front for its size: the request asks too much
crate::error::always_bad_input!(TooMuchWork);

fn human(s: f64) -> String {
    if !s.is_finite() {
        "forever".into()
    } else if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 86400.0 * 365.0 {
        format!("{:.0} h", s / 3600.0)
    } else {
        format!("{:.1e} years", s / (86400.0 * 365.25))
    }
}

/// Admit a run of `updates` cell updates holding `bytes`, or refuse it.
pub fn admit(
    what: &str,
    updates: f64,
    bytes: f64,
    limits: &Limits,
    hint: &str,
) -> Result<(), TooMuchWork> {
    // NaN estimates (from NaN inputs the checks did not catch) are refused too
    if updates <= limits.max_cell_updates && bytes <= limits.max_bytes {
        return Ok(());
    }
    Err(TooMuchWork {
        what: what.to_string(),
        updates,
        mib: bytes / (1024.0 * 1024.0),
        max_updates: limits.max_cell_updates,
        max_mib: limits.max_bytes / (1024.0 * 1024.0),
        hint: hint.to_string(),
    })
}

/// The work admitted so far to the runs of one command, shared by them all: a campaign's
/// shots and searches each pass the limit alone, and together run for minutes (issue 49:
/// `campaign --cells auto:1e-9`, 93 s). Each run made charges its estimate before it starts
/// ([`Tally::charge`]); a run that would carry the total past the limit is refused with the
/// total in the message. Runs taken from a cache are not made and charge nothing. Clones
/// share one total; [`Tally::new`] starts one (a campaign, each round of `--watch`), and
/// [`Tally::default`] keeps none (each run admitted alone: settings reused over many calls,
/// a benchmark's loop, do not add up).
#[derive(Clone, Default)]
pub struct Tally(Option<std::sync::Arc<std::sync::Mutex<Spent>>>);

impl std::fmt::Debug for Tally {
    /// Always the same words: settings are printed into content keys (a kept reduction's,
    /// `reduce::store`), and a running total is not a setting.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Tally")
    }
}

/// What a [`Tally`] holds: the cell updates admitted and how many runs they were.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Spent {
    pub updates: f64,
    pub runs: usize,
}

impl PartialEq for Tally {
    /// A tally is a running total, not a setting: settings that differ only in it are equal.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Tally {
    /// A total from nothing, shared by the clones.
    pub fn new() -> Self {
        Tally(Some(Default::default()))
    }

    /// What has been admitted so far (nothing when no total is kept).
    pub fn spent(&self) -> Spent {
        self.0
            .as_ref()
            .and_then(|m| m.lock().ok().map(|s| *s))
            .unwrap_or_default()
    }

    /// Admit a run of `updates` holding `bytes` against `limits` for the command as a whole:
    /// the memory for the run alone (runs do not hold each other's), the updates summed with
    /// every run admitted before it. Refused, the total is not changed.
    pub fn charge(
        &self,
        what: &str,
        updates: f64,
        bytes: f64,
        limits: &Limits,
        hint: &str,
    ) -> Result<(), TooMuchWork> {
        let Some(m) = &self.0 else {
            return admit(what, updates, bytes, limits, hint);
        };
        let mut s = match m.lock() {
            Ok(s) => s,
            Err(poisoned) => poisoned.into_inner(),
        };
        let total = s.updates + updates;
        if s.runs > 0 && total > limits.max_cell_updates && updates <= limits.max_cell_updates {
            return Err(TooMuchWork {
                what: format!(
                    "{what}, with the {} runs admitted before it in this command ({:.1e} updates): as a whole, it",
                    s.runs, s.updates
                ),
                updates: total,
                mib: bytes / (1024.0 * 1024.0),
                max_updates: limits.max_cell_updates,
                max_mib: limits.max_bytes / (1024.0 * 1024.0),
                hint: hint.to_string(),
            });
        }
        admit(what, updates, bytes, limits, hint)?;
        s.updates = total;
        s.runs += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_past_either_limit_and_nan() {
        let l = Limits::default();
        assert!(admit("a run", 1e9, 1e8, &l, "h").is_ok());
        let e = admit("a run", 1e12, 1e8, &l, "use fewer cells").unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("1.0e12 cell updates") && m.contains("13 h"),
            "{m}"
        );
        assert!(
            m.contains("use fewer cells") && m.contains("--max-work"),
            "{m}"
        );
        assert!(admit("a run", 1e3, 1e12, &l, "h").is_err());
        assert!(admit("a run", f64::NAN, 0.0, &l, "h").is_err());
        assert!(admit("a run", f64::INFINITY, 0.0, &l, "h")
            .unwrap_err()
            .to_string()
            .contains("forever"));
    }

    #[test]
    fn a_tally_sums_the_runs_of_a_command_and_refuses_past_the_limit() {
        let l = Limits {
            max_cell_updates: 1e9,
            ..Limits::default()
        };
        let t = Tally::new();
        let shared = t.clone();
        assert!(t.charge("run a", 4e8, 1e6, &l, "h").is_ok());
        assert!(shared.charge("run b", 4e8, 1e6, &l, "h").is_ok());
        // the third passes alone, not with the two before it
        let e = t.charge("run c", 4e8, 1e6, &l, "fewer cells").unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("the 2 runs admitted before it") && m.contains("8.0e8"),
            "{m}"
        );
        assert!(
            m.contains("1.2e9 cell updates") && m.contains("fewer cells"),
            "{m}"
        );
        // refused, it was not counted; a smaller one still fits
        assert_eq!(
            t.spent(),
            Spent {
                updates: 8e8,
                runs: 2
            }
        );
        assert!(t.charge("run d", 2e8, 1e6, &l, "h").is_ok());
        assert_eq!(shared.spent().runs, 3);
        // a new tally starts from nothing; memory is the run's own
        assert!(Tally::new().charge("run e", 9e8, 1e6, &l, "h").is_ok());
        assert!(Tally::new().charge("run f", 1.0, 3e9, &l, "h").is_err());
        assert!(Tally::new()
            .charge("run g", f64::NAN, 0.0, &l, "h")
            .is_err());
        // none kept: each run alone, nothing summed
        let none = Tally::default();
        for _ in 0..5 {
            assert!(none.charge("run h", 9e8, 1e6, &l, "h").is_ok());
        }
        assert_eq!(none.spent(), Spent::default());
        // what it has spent is not in its print (settings are keyed by their print)
        assert_eq!(format!("{t:?}"), format!("{none:?}"));
    }
}
