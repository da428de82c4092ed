//! The Monte Carlo over the record's own reduction (the module doc of `uncertainty`): every
//! stated source drawn at once, the figures read again from the perturbed histories as the
//! reduction reads them, `U` from the draws' deviation from the reported value.

use super::*;

/// The Monte Carlo's draws of each figure.
pub(super) struct Draws {
    pub(super) by_key: Vec<(&'static str, Vec<f64>)>,
}

impl Draws {
    /// The draws' root-mean-square deviation from the reported value `nominal`: their
    /// spread and, where the sources push the figure one way (the first crossing under
    /// noise), their bias.
    pub(super) fn rms(&self, key: &str, nominal: f64) -> Option<f64> {
        let v = &self.by_key.iter().find(|(k, _)| *k == key)?.1;
        if v.len() < 2 {
            return None;
        }
        let n = v.len() as f64;
        Some((v.iter().map(|x| (x - nominal).powi(2)).sum::<f64>() / n).sqrt())
    }
}

/// Every source drawn at once, `draws` times (module doc); a draw whose figures cannot be
/// read (a pulse lost to the drawn noise) is left out of the figures it lacks.
pub(super) fn monte_carlo(setup: &Setup, src: &Sources, draws: usize, seed: u64) -> Draws {
    let q_end = setup.quiet_end.min(setup.p1.len());
    let p1q = &setup.p1[..q_end];
    let gq = &setup.gauges_v[..q_end.min(setup.gauges_v.len())];
    let dt = 1.0 / setup.fs;
    let g_base_v = src.g_base_pa / setup.factor.abs().max(f64::MIN_POSITIVE);
    let g_quant_v = src.g_quant_pa / setup.factor.abs().max(f64::MIN_POSITIVE);
    let p_at_start = setup.p1.get(setup.start).copied().unwrap_or(0.0);
    let one = |d: usize| -> Option<Vec<(&'static str, f64)>> {
        let mut rng = SplitMix64::new(seed ^ (d as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let s1 = 1.0 + src.p1_sens.unwrap_or(0.0) * rng.normal();
        let b1 = src.p1_base * rng.normal();
        let n1 = noise::bootstrap(p1q, setup.p1.len(), &mut rng);
        let p1: Vec<f64> = setup
            .p1
            .iter()
            .zip(&n1)
            .map(|(v, n)| s1 * v + b1 + n + src.p1_quant * rng.normal())
            .collect();
        let sg = 1.0 + src.gauges.unwrap_or(0.0) * rng.normal() + src.dropped * rng.normal();
        let f = setup.factor * (1.0 + src.factor * rng.normal());
        let bg = g_base_v * rng.normal();
        let window = (setup.window + src.window * rng.normal()).max(1.0);
        let shift = rng.next_f64() - 0.5;
        let reading = src.reading * (2.0 * rng.next_f64() - 1.0);
        let (peak, imp, dur) = setup.applied(&p1)?;
        let peak = peak + reading;
        let imp = imp + shift * dt * p_at_start * s1;
        let dur = dur - shift * dt;
        let mut out = vec![
            (keys::APPLIED_PEAK, peak),
            (keys::APPLIED_IMPULSE, imp),
            (keys::APPLIED_DURATION, dur),
        ];
        if !setup.gauges_v.is_empty() {
            let ng = noise::bootstrap(gq, setup.gauges_v.len(), &mut rng);
            let g: Vec<f64> = setup
                .gauges_v
                .iter()
                .zip(&ng)
                .map(|(v, n)| sg * v + bg + n + g_quant_v * rng.normal())
                .collect();
            if let Some(t) = setup.transmitted(&g, window, f, peak) {
                let [hp, hk, he] = src.filter;
                if let Some(p) = t.plateau {
                    out.push((keys::PLATEAU, p + hp * rng.normal()));
                }
                out.push((
                    keys::TRANSMITTED_PEAK,
                    t.peak + hk * (2.0 * rng.next_f64() - 1.0),
                ));
                out.push((keys::TRANSMITTED_IMPULSE, t.impulse));
                if let (Some(e), Some(p)) = (t.enhancement, t.plateau) {
                    let edge = t.exit_step / p * (2.0 * rng.next_f64() - 1.0);
                    let filter = he * (2.0 * rng.next_f64() - 1.0);
                    out.push((keys::ENHANCEMENT, e + filter + edge));
                }
                out.push((keys::IMPULSE_RATIO, t.impulse / imp));
            }
        }
        Some(out)
    };
    let all: Vec<Vec<(&'static str, f64)>> = (0..draws).into_par_iter().filter_map(one).collect();
    let mut by_key: Vec<(&'static str, Vec<f64>)> = Vec::new();
    for d in all {
        for (k, v) in d {
            match by_key.iter_mut().find(|(kk, _)| *kk == k) {
                Some((_, vs)) => vs.push(v),
                None => by_key.push((k, vec![v])),
            }
        }
    }
    Draws { by_key }
}
