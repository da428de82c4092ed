//! Figures of a shot's histories: the applied pulse's positive phase (peak, impulse), the
//! transmitted plateau and the regime of the transmitted pulse (seed Sec 5.4).

pub mod pulse;
