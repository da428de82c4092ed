//! Progress of long work, reported to whoever listens (the CLI draws bars or prints lines;
//! the library only says what it is doing). A [`ProgressRef`] in settings is a
//! [`crate::hook::Hook`]: it never changes a result.

#![warn(missing_docs)]

/// A listener for the phases of a long job (`what`: "reduce", "fv bisection", ...).
pub trait Progress: Send + Sync {
    /// A phase of `total` steps begins (0: a count not known).
    fn begin(&self, what: &str, total: u64);
    /// One step of the phase is done.
    fn advance(&self, what: &str);
    /// The phase is over.
    fn end(&self, what: &str);
}

/// An optional shared [`Progress`].
pub type ProgressRef = crate::hook::Hook<dyn Progress>;

impl ProgressRef {
    /// [`Progress::begin`] on the hook, when it is set.
    pub fn begin(&self, what: &str, total: u64) {
        if let Some(p) = &self.0 {
            p.begin(what, total);
        }
    }
    /// [`Progress::advance`] on the hook, when it is set.
    pub fn advance(&self, what: &str) {
        if let Some(p) = &self.0 {
            p.advance(what);
        }
    }
    /// [`Progress::end`] on the hook, when it is set.
    pub fn end(&self, what: &str) {
        if let Some(p) = &self.0 {
            p.end(what);
        }
    }
    /// `f` between `begin(what, 0)` and `end(what)` (a phase without steps).
    pub fn phase<T>(&self, what: &str, f: impl FnOnce() -> T) -> T {
        self.begin(what, 0);
        let out = f();
        self.end(what);
        out
    }
}
