//! Whose fault an error is: one trait every layer's error implements.
//!
//! A lab engineer reads the exit code before the message: 2 says "fix what you gave"
//! (a file, a flag, a setting, a run refused up front for its size), 1 says "the run or the
//! machine failed" (a write the disk refused, a solver that stalled, a run stopped from
//! outside). Each error type answers for itself, by its variant and, for a wrapper, by the
//! error it wraps, so the answer travels with the error up to the command line
//! (`cli::exit_code`) and the Python package (`blastlab.BadInput` or `blastlab.Error`).

/// Whether an error is in what the user gave (exit code 2) or a failure of the run or the
/// machine (exit code 1).
pub trait Blame: std::error::Error {
    /// True when the user's input is at fault: a file that is not a record, a flag out of
    /// range, a setting a model cannot take, work refused up front for its size.
    fn is_bad_input(&self) -> bool;
}

/// The lower error an error was caused by, kept whole as its `#[source]` (an `io::Error`,
/// a parser's, a solver's), or the words of the layer that raised it when there is none
/// (`"text".into()`).
pub type Cause = Box<dyn std::error::Error + Send + Sync>;

/// Implement [`Blame`] for error types that are always the user's input.
macro_rules! always_bad_input {
    ($($t:ty),* $(,)?) => {
        $(impl $crate::error::Blame for $t {
            fn is_bad_input(&self) -> bool {
                true
            }
        })*
    };
}
pub(crate) use always_bad_input;
