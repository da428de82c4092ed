//! Signal conditioning (seed Sec 5.2-5.3): volts to pascals, baselines, the gauge mean and
//! its bending indicator, the moving average over the ring period, the ring period from the
//! spectrum, arrival times, the Friedlander fit of the applied pressure, AC-coupling droop.
//! Pure functions over sample slices: no I/O.

pub mod arrival;
pub mod baseline;
pub mod clipping;
pub mod condition;
pub mod friedlander;
pub mod gauges;
pub mod health;
pub mod moving_average;
pub mod noise;
pub mod quiet;
pub mod ring_period;
pub mod spikes;
pub mod window;
