//! The Friedlander form of a blast pressure history after its arrival,
//! `p(tau) = P (1 - tau/Td) exp(-b tau/Td)`, `0 <= tau <= Td` (the form of seed Eq 3.12
//! without the atmospheric term), and its least-squares fit to a measured history.
//!
//! The fit: for given (Td, b) the best P is linear (closed form), so the search is over two
//! parameters, by a coarse grid then Nelder-Mead (`numerics::optimize`) in (ln Td, ln b). Fitting the whole
//! positive phase makes the estimate insensitive to the transducer's 240 kHz ringing, which
//! averages out over the phase, where reading the peak off the trace would take the
//! ringing's first overshoot.

/// Friedlander parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Friedlander {
    /// Peak pressure P (Pa).
    pub peak_pa: f64,
    /// Positive duration Td (s).
    pub duration_s: f64,
    /// Decay coefficient b (dimensionless).
    pub decay: f64,
}

impl Friedlander {
    /// The fit's quality: ||form - data|| / ||data|| over the samples (`tau`, `data`), NaN
    /// when the data are all zero.
    pub fn residual_rel(&self, tau: &[f64], data: &[f64]) -> f64 {
        let (mut ss, mut sp) = (0.0, 0.0);
        for (t, y) in tau.iter().zip(data) {
            ss += (self.at(*t) - y).powi(2);
            sp += y * y;
        }
        if sp > 0.0 {
            (ss / sp).sqrt()
        } else {
            f64::NAN
        }
    }

    /// Pressure at `tau` seconds after arrival (zero before it).
    pub fn at(&self, tau: f64) -> f64 {
        if tau < 0.0 {
            return 0.0;
        }
        let x = tau / self.duration_s;
        self.peak_pa * (1.0 - x) * (-self.decay * x).exp()
    }

    /// Impulse of the positive phase, P Td (1/b - (1 - e^-b)/b^2); P Td / 2 as b -> 0.
    pub fn impulse_pa_s(&self) -> f64 {
        let b = self.decay;
        let shape = if b.abs() < 1e-6 {
            0.5 - b / 6.0
        } else {
            1.0 / b - (1.0 - (-b).exp()) / (b * b)
        };
        self.peak_pa * self.duration_s * shape
    }
}

/// The sample times of a fit: uniformly spaced ones (what a DAQ gives) let the
/// exponential run by recurrence, `e^(-b x_(i+1)) = e^(-b x_i) e^(-b h / Td)`, restarted
/// exactly every [`RESTART`] samples (so the rounding cannot grow beyond ~1e-13).
#[derive(Clone, Copy)]
enum Times<'a> {
    Uniform { t0: f64, h: f64, n: usize },
    Given(&'a [f64]),
}

const RESTART: usize = 512;

impl<'a> Times<'a> {
    fn of(tau: &'a [f64]) -> Times<'a> {
        let n = tau.len();
        if n >= 2 {
            let h = (tau[n - 1] - tau[0]) / (n - 1) as f64;
            let uniform = h > 0.0
                && tau
                    .iter()
                    .enumerate()
                    .all(|(i, &t)| (t - (tau[0] + i as f64 * h)).abs() <= 1e-9 * h);
            if uniform {
                return Times::Uniform { t0: tau[0], h, n };
            }
        }
        Times::Given(tau)
    }
}

/// Sum of squared residuals and the best P for (Td, b) over samples (tau, p).
fn sse(tau: Times, p: &[f64], td: f64, b: f64) -> (f64, f64) {
    let (mut sgg, mut sgp, mut spp) = (0.0, 0.0, 0.0);
    let mut add = |x: f64, e: f64, y: f64| {
        let g = (1.0 - x) * e;
        sgg += g * g;
        sgp += g * y;
        spp += y * y;
    };
    match tau {
        Times::Given(tau) => {
            for (&t, &y) in tau.iter().zip(p) {
                let x = t / td;
                add(x, (-b * x).exp(), y);
            }
        }
        Times::Uniform { t0, h, n } => {
            let q = (-b * h / td).exp();
            let mut e = 1.0;
            for (i, &y) in p.iter().enumerate().take(n) {
                let x = (t0 + i as f64 * h) / td;
                if i % RESTART == 0 {
                    e = (-b * x).exp();
                }
                add(x, e, y);
                e *= q;
            }
        }
    }
    if sgg <= 0.0 {
        return (f64::INFINITY, 0.0);
    }
    let pk = sgp / sgg;
    (spp - pk * sgp, pk)
}

/// Fit to samples `p` at times `tau` after arrival (s). `td_range` bounds the duration
/// searched. None with fewer than 8 samples.
pub fn fit(tau: &[f64], p: &[f64], td_range: (f64, f64)) -> Option<Friedlander> {
    if tau.len() < 8 || tau.len() != p.len() {
        return None;
    }
    let (tlo, thi) = (td_range.0.max(1e-9), td_range.1.max(td_range.0 * 1.01));
    // coarse grid in (ln Td, ln b), on at most ~512 of the samples (it only has to land
    // in the right basin; the refinement uses them all)
    let stride = (tau.len() / 512).max(1);
    let tau_c: Vec<f64> = tau.iter().step_by(stride).copied().collect();
    let p_c: Vec<f64> = p.iter().step_by(stride).copied().collect();
    let (times_c, times) = (Times::of(&tau_c), Times::of(tau));
    let mut best = (f64::INFINITY, tlo, 1.0);
    for i in 0..=24 {
        let td = tlo * (thi / tlo).powf(i as f64 / 24.0);
        for j in 0..=20 {
            let b = 0.02 * (400.0f64).powf(j as f64 / 20.0); // 0.02 .. 8
            let (s, _) = sse(times_c, &p_c, td, b);
            if s < best.0 {
                best = (s, td, b);
            }
        }
    }
    // refinement on (ln Td, ln b)
    // refinement on (ln Td, ln b), Td held inside the given range and b inside the grid's
    // (outside them the simplex is sent back: a free Td lets a pulse that is not
    // Friedlander-shaped run off to durations of thousands of seconds)
    let clamp = |v: [f64; 2]| (v[0].exp().clamp(tlo, thi), v[1].exp().clamp(0.02, 8.0));
    // on at most ~2048 of the samples: the form is smooth, its optimum does not move with
    // the stride beyond the noise; the peak is then taken over every sample
    let stride_r = (tau.len() / 2048).max(1);
    let tau_r: Vec<f64> = tau.iter().step_by(stride_r).copied().collect();
    let p_r: Vec<f64> = p.iter().step_by(stride_r).copied().collect();
    let times_r = Times::of(&tau_r);
    let (v, _) = crate::numerics::optimize::nelder_mead_2d(
        |v| {
            let (td, b) = clamp(v);
            let out = (v[0].exp() - td).abs() / td + (v[1].exp() - b).abs() / b;
            sse(times_r, &p_r, td, b).0 * (1.0 + out)
        },
        [best.1.ln(), best.2.ln()],
        [0.05, 0.1],
        1e-12,
        400,
    );
    let (td, b) = clamp(v);
    let (_, pk) = sse(times, p, td, b);
    Some(Friedlander {
        peak_pa: pk,
        duration_s: td,
        decay: b,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::rng::SplitMix64;

    #[test]
    fn impulse_closed_form_against_quadrature() {
        for &b in &[1e-8, 0.3, 1.0, 2.5, 6.0] {
            let f = Friedlander {
                peak_pa: 1.2e6,
                duration_s: 4e-3,
                decay: b,
            };
            let n = 200_000;
            let h = f.duration_s / n as f64;
            let q: f64 = (0..n).map(|i| f.at((i as f64 + 0.5) * h)).sum::<f64>() * h;
            assert!((f.impulse_pa_s() / q - 1.0).abs() < 1e-8, "b {b}");
        }
    }

    /// The recurrence of uniformly spaced times gives the sums of the direct exponentials.
    #[test]
    fn uniform_times_match_the_direct_sums() {
        let tau: Vec<f64> = (0..5000).map(|i| 3e-6 + i as f64 / 625e3).collect();
        let p: Vec<f64> = tau.iter().map(|t| 1e6 * (-t / 3e-3).exp()).collect();
        assert!(matches!(Times::of(&tau), Times::Uniform { .. }));
        for (td, b) in [(8e-3, 0.02), (8e-3, 1.0), (2e-3, 7.9)] {
            let (a, pa) = sse(Times::of(&tau), &p, td, b);
            let (c, pc) = sse(Times::Given(&tau), &p, td, b);
            assert!((a - c).abs() <= 1e-10 * c.abs().max(1.0), "{a} {c}");
            assert!((pa / pc - 1.0).abs() < 1e-12);
        }
        let mut uneven = tau.clone();
        uneven[10] += 1e-7;
        assert!(matches!(Times::of(&uneven), Times::Given(_)));
    }

    #[test]
    fn recovers_parameters_through_ringing_and_noise() {
        let truth = Friedlander {
            peak_pa: 1.1e6,
            duration_s: 3.5e-3,
            decay: 1.3,
        };
        let fs = 625e3;
        let mut rng = SplitMix64::new(2);
        let n = (truth.duration_s * fs) as usize;
        let tau: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
        let p: Vec<f64> = tau
            .iter()
            .map(|&t| {
                truth.at(t)
                    + 0.25
                        * truth.peak_pa
                        * (-t / 10e-6).exp()
                        * (std::f64::consts::TAU * 240e3 * t).sin()
                    + 0.01 * truth.peak_pa * rng.normal()
            })
            .collect();
        let f = fit(&tau, &p, (0.5e-3, 20e-3)).unwrap();
        assert!((f.peak_pa / truth.peak_pa - 1.0).abs() < 0.01, "{f:?}");
        assert!(
            (f.duration_s / truth.duration_s - 1.0).abs() < 0.02,
            "{f:?}"
        );
        assert!((f.impulse_pa_s() / truth.impulse_pa_s() - 1.0).abs() < 0.01);
    }
}
