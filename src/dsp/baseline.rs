//! Levels: removing the pre-trigger baseline, and undoing the droop of AC coupling.
//!
//! The amplifiers (EG&G 5113, seed Sec 5.2.3) are AC-coupled with a 10 s time constant: a
//! first-order high-pass, `dv_m/dt = dv/dt - v_m / tau`. Its exact inverse is
//! `v(t) = v_m(t) + (1/tau) * integral_0^t v_m`, applied here with the trapezoidal rule after
//! the baseline is removed. Over a 10 ms record the droop is 0.1% of the signal: small, and
//! optional, but systematic for long records and long pulses.

/// Samples of pre-trigger record needed for a baseline.
pub const MIN_PRETRIGGER: usize = 16;

pub use crate::instruments::AC_COUPLING_TAU_S;

/// Mean of the samples before the trigger (in f64), if there are at least
/// [`MIN_PRETRIGGER`].
pub fn pretrigger_mean<T: Copy + Into<f64>>(x: &[T], trigger: i64) -> Option<f64> {
    let end = usize::try_from(trigger).ok()?.min(x.len());
    (end >= MIN_PRETRIGGER).then(|| x[..end].iter().map(|&v| v.into()).sum::<f64>() / end as f64)
}

/// Undo a first-order AC coupling of time constant `tau_s` in place (`x` already has its
/// baseline removed).
pub fn undo_ac_coupling(x: &mut [f64], fs: f64, tau_s: f64) {
    let k = 1.0 / (tau_s * fs);
    let mut integral = 0.0;
    let mut prev = x.first().copied().unwrap_or(0.0);
    for v in x.iter_mut() {
        let m = *v;
        integral += 0.5 * (prev + m);
        prev = m;
        *v = m + k * integral;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverts_an_exact_high_pass() {
        // a rectangular pulse of 1 through v_m' = v' - v_m / tau: v_m = exp(-t/tau) on the
        // plateau, and -(1 - exp(-T/tau)) exp(-(t-T)/tau) after it
        let (fs, tau) = (625e3, 2e-3);
        let n = 5000;
        let t_off = 2000;
        let vm: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                if i < t_off {
                    (-t / tau).exp()
                } else {
                    let big_t = t_off as f64 / fs;
                    -(1.0 - (-big_t / tau).exp()) * (-(t - big_t) / tau).exp()
                }
            })
            .collect();
        let mut v = vm.clone();
        undo_ac_coupling(&mut v, fs, tau);
        for (i, x) in v.iter().enumerate() {
            let want = if i < t_off { 1.0 } else { 0.0 };
            // trapezoid error (dt/tau)^2 / 12 per unit, plus the jump's half-sample step
            let tol = if (i as i64 - t_off as i64).abs() <= 1 {
                0.6
            } else {
                2e-3
            };
            assert!((x - want).abs() < tol, "i {i}: {x}");
        }
    }

    #[test]
    fn baseline_needs_enough_pretrigger() {
        let x: Vec<f64> = (0..100).map(|i| if i < 40 { 0.5 } else { 3.0 }).collect();
        assert_eq!(pretrigger_mean(&x, 40), Some(0.5));
        assert_eq!(pretrigger_mean(&x, 10), None);
        assert_eq!(pretrigger_mean(&x, -5), None);
        let y: Vec<f32> = vec![0.25; 20];
        assert_eq!(pretrigger_mean(&y, 20), Some(0.25));
    }
}
