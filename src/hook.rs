//! An optional shared hook in settings (a cache of runs, a listener for progress): it can
//! change how long a job takes, never what it gives, so two settings that differ only in
//! their hooks are equal and a hook prints as whether it is set.

#![warn(missing_docs)]

use std::sync::Arc;

/// A hook that may be set: the shared object, or none.
pub struct Hook<T: ?Sized>(pub Option<Arc<T>>);

impl<T: ?Sized> Hook<T> {
    /// A hook set to `h`.
    pub fn new(h: Arc<T>) -> Self {
        Hook(Some(h))
    }
    /// No hook.
    pub fn none() -> Self {
        Hook(None)
    }
}

impl<T: ?Sized> Clone for Hook<T> {
    fn clone(&self) -> Self {
        Hook(self.0.clone())
    }
}

impl<T: ?Sized> Default for Hook<T> {
    fn default() -> Self {
        Hook(None)
    }
}

impl<T: ?Sized> std::fmt::Debug for Hook<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.0.is_some() {
            "Hook(set)"
        } else {
            "Hook(none)"
        })
    }
}

impl<T: ?Sized> PartialEq for Hook<T> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}
