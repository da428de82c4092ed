//! Constants of the lab that two layers share (ARCHITECTURE.md: they live at the bottom):
//! the instruments' own figures, used by the conditioning that undoes them and by the twin
//! that simulates them.

/// The 10 s AC-coupling time constant of the lab's amplifiers.
pub const AC_COUPLING_TAU_S: f64 = 10.0;
