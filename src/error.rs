//! Whose fault an error is: one trait every layer's error implements.
//!
//! A lab engineer reads the exit code before the message: 2 says "fix what you gave"
//! (a file, a flag, a setting, a run refused up front for its size), 1 says "the run or the
//! machine failed" (a write the disk refused, a solver that stalled, a run stopped from
//! outside). Each error type answers for itself, by its variant and, for a wrapper, by the
//! error it wraps. The answer is taken when a typed error leaves the library for a front end
//! ([`Failure`]: `From` every [`Blame`] error), so the command line's exit code and the
//! Python package's exception (`blastlab.BadInput` or `blastlab.Error`) are asked of the
//! error itself, never of a list of types.

#![warn(missing_docs)]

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

/// An error in what the user asked for (exit code 2), raised by a front end itself (a flag's
/// or a keyword's value the library has no type for).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

crate::error::always_bad_input!(BadInput);

/// An error on its way to a person: its words with their causes, and whose fault it is
/// ([`Blame`]), settled by the error itself as it leaves its layer (`From` any [`Blame`]
/// error; an error of no blastlab type, such as an `io::Error` of a front end's own write,
/// is a failure). What the command line prints after `error: ` and exits with, and what the
/// Python package raises; the causes kept as a chain (`anyhow`) so a front end can add
/// where it was (`context`).
pub struct Failure {
    bad_input: bool,
    error: anyhow::Error,
}

/// A front end's result: [`Failure`] as its error.
pub type Result<T, E = Failure> = std::result::Result<T, E>;

impl<E: Blame + Send + Sync + 'static> From<E> for Failure {
    fn from(e: E) -> Self {
        Failure {
            bad_input: e.is_bad_input(),
            error: anyhow::Error::new(e),
        }
    }
}

/// Errors of no blastlab type a front end meets in its own work (its writes, the JSON and
/// TOML it makes of results): failures of the run or the machine, exit code 1.
macro_rules! failure_from {
    ($($t:ty),* $(,)?) => {
        $(impl From<$t> for Failure {
            fn from(e: $t) -> Self {
                Failure {
                    bad_input: false,
                    error: anyhow::Error::new(e),
                }
            }
        })*
    };
}
failure_from!(
    std::io::Error,
    serde_json::Error,
    toml::ser::Error,
    toml::de::Error
);

impl Failure {
    /// A failure of the run or the machine (exit code 1) in words.
    pub fn failed(words: impl std::fmt::Display + std::fmt::Debug + Send + Sync + 'static) -> Self {
        Failure {
            bad_input: false,
            error: anyhow::Error::msg(words),
        }
    }

    /// Bad input in words (exit code 2): [`BadInput`].
    pub fn bad_input(words: impl Into<String>) -> Self {
        BadInput(words.into()).into()
    }

    /// The same error with where it happened in front of its words (its blame unchanged).
    pub fn context(self, c: impl std::fmt::Display + Send + Sync + 'static) -> Self {
        Failure {
            bad_input: self.bad_input,
            error: self.error.context(c),
        }
    }

    /// Whether what the user gave is at fault ([`Blame::is_bad_input`] of the error that left
    /// the library).
    pub fn is_bad_input(&self) -> bool {
        self.bad_input
    }

    /// The command line's exit code: 2 for bad input (the user's files or arguments), 1
    /// otherwise.
    pub fn exit_code(&self) -> u8 {
        if self.bad_input {
            2
        } else {
            1
        }
    }

    /// The error and its causes, outermost first.
    pub fn chain(&self) -> anyhow::Chain<'_> {
        self.error.chain()
    }

    /// The error with its causes, each once: a cause whose text the message already ends
    /// with (an error that names its source in its own text) is not repeated. What
    /// `blastlab` prints after `error: ` (and the Python package's exceptions carry).
    pub fn message(&self) -> String {
        let mut m = String::new();
        for cause in self.error.chain() {
            let c = cause.to_string();
            if m.is_empty() {
                m = c;
            } else if !m.ends_with(&c) {
                m = format!("{m}: {c}");
            }
        }
        m
    }
}

impl std::fmt::Debug for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} (exit {})", self.message(), self.exit_code())
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn io_errors_are_failures_and_bad_input_is_the_users() {
        let io = std::io::Error::new(std::io::ErrorKind::StorageFull, "no space");
        assert_eq!(Failure::from(io).exit_code(), 1);
        assert_eq!(
            Failure::failed("a disk that will not take a file").exit_code(),
            1
        );
        assert_eq!(Failure::bad_input("--x: no").exit_code(), 2);
        assert_eq!(
            Failure::bad_input("--x: no").context("reduce").exit_code(),
            2
        );
    }

    #[test]
    fn the_message_names_each_cause_once() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "gone");
        let f = Failure::from(io).context("S001.h5: cannot read: gone");
        assert_eq!(f.message(), "S001.h5: cannot read: gone");
        let f = Failure::bad_input("no row").context("shot.csv");
        assert_eq!(f.message(), "shot.csv: no row");
    }
}
