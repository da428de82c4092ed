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

/// A straight line `t_k = t0 + k dt` fitted to a time column by least squares, and how far
/// the column strays from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformFit {
    pub t0: f64,
    pub dt: f64,
    /// The largest |t_k - (t0 + k dt)|.
    pub max_residual: f64,
    /// The row where it is.
    pub worst: usize,
    /// The smallest positive step between rows: the print resolution of a column whose times
    /// repeat.
    pub quantum: f64,
    /// The standard error of `dt` from the residuals' spread.
    pub dt_std: f64,
}

impl UniformFit {
    /// The residual of row `k` of `t`.
    pub fn residual_at(&self, t: &[f64], k: usize) -> f64 {
        t[k] - (self.t0 + k as f64 * self.dt)
    }
}

/// The least-squares [`UniformFit`] of `t` (at least two rows), centred on the middle row so
/// that a million rows lose no digits to the sums.
pub fn fit_uniform(t: &[f64]) -> UniformFit {
    let n = t.len();
    let kc = (n as f64 - 1.0) / 2.0;
    let tc = t.iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (k, &tk) in t.iter().enumerate() {
        let x = k as f64 - kc;
        sxy += x * (tk - tc);
        sxx += x * x;
    }
    let dt = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let t0 = tc - dt * kc;
    let (mut max_residual, mut worst) = (0.0f64, 0usize);
    let mut quantum = f64::INFINITY;
    let mut ss = 0.0;
    for (k, &tk) in t.iter().enumerate() {
        let r = (tk - (t0 + k as f64 * dt)).abs();
        ss += r * r;
        if r > max_residual {
            max_residual = r;
            worst = k;
        }
        if k > 0 {
            let s = tk - t[k - 1];
            if s > 0.0 && s < quantum {
                quantum = s;
            }
        }
    }
    UniformFit {
        t0,
        dt,
        max_residual,
        worst,
        quantum: if quantum.is_finite() { quantum } else { 0.0 },
        dt_std: if n > 2 && sxx > 0.0 {
            (ss / (n - 2) as f64 / sxx).sqrt()
        } else {
            0.0
        },
    }
}

/// The number with the fewest significant digits within `half_width` of `x` (a DAQ's rate is
/// a round number: a rate fitted to 624 964 +- 350 Hz is 625 000 Hz); `x` itself when none
/// of up to 15 digits is.
pub fn roundest_within(x: f64, half_width: f64) -> f64 {
    if !(x.is_finite() && x != 0.0) {
        return x;
    }
    let e = x.abs().log10().floor() as i32;
    for s in 1..=15 {
        let unit = 10f64.powi(e - s + 1);
        let r = (x / unit).round() * unit;
        if (r - x).abs() <= half_width {
            return r;
        }
    }
    x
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

    #[test]
    fn the_roundest_rate_within_the_fit() {
        assert_eq!(roundest_within(624_964.0, 350.0), 625_000.0);
        assert_eq!(roundest_within(1_250_003.1, 10.0), 1_250_000.0);
        assert_eq!(roundest_within(99_999.99, 0.25), 100_000.0);
        assert_eq!(roundest_within(624_964.0, 1.0), 624_964.0);
    }

    #[test]
    fn a_coarse_or_jittered_column_fits_its_clock() {
        // 625 kHz from 1 ms on, printed to 3 significant digits: times repeat (a step of
        // 1.6 us under a print resolution of 10 us)
        let t: Vec<f64> = (0..2000)
            .map(|k| {
                let x = 1e-3 + k as f64 / 625e3;
                let m = 10f64.powi(x.log10().floor() as i32 - 2);
                (x / m).round() * m
            })
            .collect();
        assert!(t.windows(2).any(|w| w[0] == w[1]));
        let f = fit_uniform(&t);
        assert!((1.0 / f.dt - 625e3).abs() / 625e3 < 1e-3, "{}", 1.0 / f.dt);
        assert!(f.max_residual <= 0.5 * f.quantum * 1.05);
        // a simulation's jittered steps about 10 us
        let mut r = 0x2545F4914F6CDD1Du64;
        let t: Vec<f64> = (0..5000)
            .map(|k| {
                r ^= r << 13;
                r ^= r >> 7;
                r ^= r << 17;
                k as f64 * 1e-5 + ((r >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.26e-6
            })
            .collect();
        let f = fit_uniform(&t);
        assert!((f.dt - 1e-5).abs() < 1e-9);
        assert!(f.max_residual < 0.14e-6);
    }
}
