//! Pure numerics of the models: no file I/O, no CLI types.

pub mod bar;
pub mod blast;
pub mod design;
pub mod ensemble;
pub mod exact;
pub mod fsi;
pub mod fsi_study;
pub mod fv;
pub mod gas;
pub mod load;
pub mod material;
pub mod rod;
pub mod rppl;
pub mod work;

/// A setting of a physics problem out of its range: which, what it must be, what it was
/// (the finite volumes', the Euler runs', the coupled run's errors carry it).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what} must be {expected} (got {got})")]
pub struct Setting {
    pub what: &'static str,
    pub expected: &'static str,
    pub got: String,
}

// a setting outside its range is the request's
crate::error::always_bad_input!(Setting);

/// A run that cannot go on at `t_s`, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the run cannot go on at t = {t_s:e} s: {why}")]
pub struct Stalled {
    pub t_s: f64,
    pub why: String,
}

impl crate::error::Blame for Stalled {
    /// A run that stalls on settings it accepted is the solver's failure.
    fn is_bad_input(&self) -> bool {
        false
    }
}
