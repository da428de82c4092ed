//! The instruments' own figures that two layers share (docs/ARCHITECTURE.md: they live at
//! the bottom): the transducers' resonance and the amplifiers' AC coupling, used by the
//! conditioning that undoes them and by the twin that simulates them.

#![warn(missing_docs)]

/// The 10 s AC-coupling time constant of the lab's amplifiers.
pub const AC_COUPLING_TAU_S: f64 = 10.0;

/// The pressure transducers' resonance (Kulite, Sec 5.2.3: a ring near 240 kHz after each
/// shock) and its damping ratio: the twin rings its transducers so, and the reduction's
/// applied peak takes the ring out.
pub const TRANSDUCER_RESONANCE_HZ: f64 = 240e3;
/// The transducers' damping ratio (of critical) at that resonance.
pub const TRANSDUCER_DAMPING: f64 = 0.05;
