//! A foam's figures from its bar curve: the energy it absorbed per volume, its densification
//! strain and plateau stress by the energy-efficiency method (Tan, Reid & Harrigan 2005, the
//! seed's reference for the stepped rod; Li, Mines & Birch 2006), and the seed's Eq 4.1 law
//! fitted to the loading part of the curve ([`crate::physics::material::fit_envelope`]).
//!
//! - energy per volume `W(eps) = integral_0^eps sigma d eps` (trapezoidal), to the largest
//!   strain;
//! - efficiency `eta(eps) = W(eps) / sigma(eps)`: the densification strain `eps_D` is where
//!   it peaks, when that is before the curve's end (else not reached, and said so);
//! - the initial crush strain `eps_cr`: where the loading modulus (the slope over 1% of strain)
//!   first falls below a fifth of its largest value in the elastic part (the knee of Eq 4.1
//!   at `eps_p0`);
//! - plateau stress `sigma_pl = (W(eps_end) - W(eps_cr)) / (eps_end - eps_cr)`, the mean
//!   stress from the knee to `eps_D` (or to the curve's end when densification is not reached).

use crate::physics::material::{fit_envelope, EnvelopeFit};

/// The figures of a foam's curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FoamFigures {
    /// Energy absorbed per volume to the largest strain (J/m^3).
    pub energy_per_volume_j_m3: f64,
    pub crush_strain: Option<f64>,
    /// The densification strain, when the efficiency peaks before the curve's end.
    pub densification_strain: Option<f64>,
    pub plateau_stress_pa: Option<f64>,
    /// Eq 4.1 fitted to the loading part.
    pub fit: Option<EnvelopeFit>,
    /// The loading part's mean strain rate (1/s): the rate the law was measured at.
    pub strain_rate_per_s: f64,
}

/// Where a curve's strain is largest (0 for an empty one).
pub fn largest_strain_at(strain: &[f64]) -> usize {
    strain
        .iter()
        .enumerate()
        .fold(
            (0, f64::NEG_INFINITY),
            |b, (j, &v)| if v > b.1 { (j, v) } else { b },
        )
        .0
}

/// The loading part of a curve: strains that only increase, up to the largest.
pub fn loading_part(strain: &[f64], stress: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut e = Vec::new();
    let mut s = Vec::new();
    let mut last = f64::NEG_INFINITY;
    let top = largest_strain_at(strain);
    for j in 0..=top.min(strain.len().saturating_sub(1)) {
        if strain[j] > last && strain[j] >= 0.0 && strain[j] < 1.0 && stress[j].is_finite() {
            e.push(strain[j]);
            s.push(stress[j]);
            last = strain[j];
        }
    }
    (e, s)
}

/// The figures of `(strain, stress)` (the loading part is taken here), with the loading
/// part's mean strain rate from `rate` (its positive values up to the largest strain).
pub fn figures(strain: &[f64], stress: &[f64], rate: &[f64]) -> Option<FoamFigures> {
    let top = largest_strain_at(strain).min(rate.len().saturating_sub(1));
    let loading: Vec<f64> = rate
        .get(..=top)
        .unwrap_or(&[])
        .iter()
        .copied()
        .filter(|r| *r > 0.0)
        .collect();
    let mean_rate = if loading.is_empty() {
        0.0
    } else {
        loading.iter().sum::<f64>() / loading.len() as f64
    };
    let (e, s) = loading_part(strain, stress);
    if e.len() < 6 {
        return None;
    }
    let mut w = vec![0.0; e.len()];
    for j in 1..e.len() {
        w[j] = w[j - 1] + 0.5 * (s[j] + s[j - 1]) * (e[j] - e[j - 1]);
    }
    let last = e.len() - 1;
    // the densification strain: the efficiency's peak, if it is not the curve's end
    let mut best = (0usize, f64::NEG_INFINITY);
    for j in 1..e.len() {
        if s[j] > 0.0 {
            let eta = w[j] / s[j];
            if eta > best.1 {
                best = (j, eta);
            }
        }
    }
    let densified = (best.0 > 0 && e[best.0] < 0.98 * e[last]).then_some(best.0);
    // the knee: the slope over 1% of strain below a fifth of the elastic slope
    let slope_at = |j: usize| -> Option<f64> {
        let k = (j..e.len()).find(|&k| e[k] >= e[j] + 0.01)?;
        Some((s[k] - s[j]) / (e[k] - e[j]))
    };
    let mut elastic = 0.0f64;
    let mut crush = None;
    for j in 0..e.len() {
        let Some(m) = slope_at(j) else { break };
        elastic = elastic.max(m);
        if elastic > 0.0 && m < 0.2 * elastic {
            crush = Some(j);
            break;
        }
    }
    let end = densified.unwrap_or(last);
    let plateau = crush
        .filter(|&c| end > c && e[end] > e[c])
        .map(|c| (w[end] - w[c]) / (e[end] - e[c]));
    // the fit on at most 400 points spread over the strain
    let fit = {
        let step = (e.len() / 400).max(1);
        let (fe, fs): (Vec<f64>, Vec<f64>) = e
            .iter()
            .zip(&s)
            .step_by(step)
            .map(|(a, b)| (*a, *b))
            .unzip();
        fit_envelope(&fe, &fs)
    };
    Some(FoamFigures {
        energy_per_volume_j_m3: w[last],
        crush_strain: crush.map(|c| e[c]),
        densification_strain: densified.map(|d| e[d]),
        plateau_stress_pa: plateau,
        fit,
        strain_rate_per_s: mean_rate,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::FIG_4_1;

    /// On the envelope of Fig 4.1 itself: the fit gives back its constants, the energy is the
    /// envelope's integral, the knee is at eps_p0, and the efficiency peaks where
    /// `d/d eps (W / sigma) = 0`, i.e. `sigma^2 = W sigma'`.
    #[test]
    fn the_figures_of_an_envelope() {
        let e: Vec<f64> = (0..=800).map(|j| 0.9 * j as f64 / 800.0).collect();
        let s: Vec<f64> = e.iter().map(|&x| FIG_4_1.stress(x)).collect();
        let f = figures(&e, &s, &vec![1000.0; e.len()]).unwrap();
        assert_eq!(f.strain_rate_per_s, 1000.0);
        let fit = f.fit.unwrap();
        assert!(
            (fit.envelope.e_pa / FIG_4_1.e_pa - 1.0).abs() < 0.01,
            "{fit:?}"
        );
        assert!((fit.envelope.alpha / FIG_4_1.alpha - 1.0).abs() < 0.01);
        let exact = crate::numerics::quadrature::integrate(|x| FIG_4_1.stress(x), 0.0, 0.9, 200);
        assert!((f.energy_per_volume_j_m3 / exact - 1.0).abs() < 1e-4);
        let knee = f.crush_strain.unwrap();
        assert!((knee - FIG_4_1.eps_p0).abs() < 0.004, "{knee}");
        let d = f.densification_strain.unwrap();
        let w = crate::numerics::quadrature::integrate(|x| FIG_4_1.stress(x), 0.0, d, 200);
        let balance = FIG_4_1.stress(d).powi(2) / (w * FIG_4_1.tangent(d));
        assert!((balance - 1.0).abs() < 0.02, "{d} {balance}");
        let pl = f.plateau_stress_pa.unwrap();
        let mean =
            (w - crate::numerics::quadrature::integrate(|x| FIG_4_1.stress(x), 0.0, knee, 50))
                / (d - knee);
        assert!((pl / mean - 1.0).abs() < 2e-3, "{pl} {mean}");
    }
}
