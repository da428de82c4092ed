//! The time base of a record read from a layout that spells times out (a `t_s` column, a
//! foreign export's time column, MCAP messages' `t0_s`/`dt_s`): checking that the times step
//! by one sample interval, and deriving the sample rate and trigger sample from them.

use super::model::MetaValue;

/// Relative tolerance on one step of a time column. Exports print times with 7 or more
/// significant digits, so 1% of an interval is far above rounding and far below a missing
/// or repeated sample.
pub const STEP_TOLERANCE: f64 = 0.01;

/// A time column being read row by row.
#[derive(Debug, Clone)]
pub struct TimeColumn {
    first: f64,
    prev: f64,
    step: Option<f64>,
    n: usize,
}

/// A row whose time does not follow the previous one by one interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BadStep {
    pub expected_s: f64,
    pub found_s: f64,
}

impl TimeColumn {
    /// `step`: the interval the metadata promise (1 / sample_rate_hz), if known; otherwise the
    /// first step sets it.
    pub fn new(step: Option<f64>) -> Self {
        TimeColumn {
            first: f64::NAN,
            prev: f64::NAN,
            step,
            n: 0,
        }
    }

    /// Take the next row's time.
    pub fn push(&mut self, t: f64) -> Result<(), BadStep> {
        if self.n == 0 {
            self.first = t;
        } else {
            let dt = t - self.prev;
            let r = *self.step.get_or_insert(dt);
            let ok = dt > 0.0 && ((dt - r) / r).abs() <= STEP_TOLERANCE;
            if !ok {
                return Err(BadStep {
                    expected_s: r,
                    found_s: dt,
                });
            }
        }
        self.prev = t;
        self.n += 1;
        Ok(())
    }

    pub fn first(&self) -> f64 {
        self.first
    }

    /// The sample rate over the whole column, (n - 1) / (t_last - t_first).
    pub fn rate_hz(&self) -> Option<f64> {
        (self.n >= 2).then(|| (self.n - 1) as f64 / (self.prev - self.first))
    }
}

/// A derived rate as metadata: an integer when it is one to `rel` (times printed with finite
/// digits never give exactly 625000).
pub fn rate_value(fs: f64, rel: f64) -> MetaValue {
    let r = fs.round();
    if ((fs - r) / fs).abs() < rel {
        MetaValue::Int(r as i64)
    } else {
        MetaValue::Float(fs)
    }
}

/// The trigger sample implied by the time of the first sample: t_0 = -trigger / fs.
pub fn trigger_from_first_time(t_first: f64, fs: f64) -> f64 {
    -t_first * fs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_column() {
        let mut c = TimeColumn::new(None);
        for i in 0..100 {
            c.push(-1e-4 + i as f64 * 1.6e-6).unwrap();
        }
        assert!((c.rate_hz().unwrap() - 625_000.0).abs() < 1e-3);
        assert_eq!(
            rate_value(c.rate_hz().unwrap(), 1e-6),
            MetaValue::Int(625_000)
        );
        assert!((trigger_from_first_time(c.first(), 625e3) - 62.5).abs() < 1e-9);
    }

    #[test]
    fn gaps_and_reversals_are_refused() {
        let mut c = TimeColumn::new(Some(1.0));
        c.push(0.0).unwrap();
        c.push(1.0).unwrap();
        assert_eq!(
            c.push(3.0),
            Err(BadStep {
                expected_s: 1.0,
                found_s: 2.0
            })
        );
        let mut c = TimeColumn::new(None);
        c.push(1.0).unwrap();
        assert!(c.push(1.0).is_err());
    }
}
