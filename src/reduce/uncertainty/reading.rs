//! The budget as a person reads it: a figure's verdict against a limit with its
//! uncertainty, `U` to two significant digits, and the budget's text.

use super::*;

/// How sure a shot's verdicts are, given its figures' uncertainties (each figure's error
/// taken as normal with the standard uncertainty `U / k`): the probability that the pulse
/// is enhanced (its stress after the plateau more than [`crate::analysis::pulse::ENHANCEMENT`]
/// over the plateau; without a plateau, its peak over the applied one), that its peak is
/// above the applied one (the transmitted and applied peaks' errors independent: other
/// instruments), and that the regime it was given holds (the two verdicts taken as
/// independent).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Verdicts {
    pub enhanced: f64,
    pub above_applied: f64,
    pub regime: f64,
}

impl Verdicts {
    /// The verdicts in words, for the pulse given `regime`: "given the figures'
    /// uncertainties: enhanced with P = 0.998, above the applied peak with P = 0.000;
    /// enhanced holds with P = 0.998" (the reduction's text).
    pub fn text(&self, regime: crate::analysis::pulse::Regime) -> String {
        format!(
            "given the figures' uncertainties: enhanced with P = {:.3}, above the applied peak with P = {:.3}; {} holds with P = {:.3}",
            self.enhanced, self.above_applied, regime, self.regime
        )
    }
}

/// The probability that `x` (standard uncertainty `u`) is above `limit`: 1 or 0 when `u` is
/// zero.
pub fn above(x: f64, u: f64, limit: f64) -> f64 {
    if u > 0.0 {
        crate::numerics::normal::cdf((x - limit) / u)
    } else if x > limit {
        1.0
    } else {
        0.0
    }
}

/// [`Verdicts`] of a pulse from its figures and their expanded uncertainties; None without
/// them.
pub fn verdicts(
    t: &crate::reduce::Transmitted,
    applied_peak: (f64, Option<f64>),
) -> Option<Verdicts> {
    use crate::analysis::pulse::{Regime, ENHANCEMENT};
    let (ap, u_ap) = (applied_peak.0, applied_peak.1? / K);
    let u_tp = t.peak_uncertainty_pa? / K;
    let p_above = above(t.peak_pa - ap, u_tp.hypot(u_ap), 0.0);
    let p_enh = match (t.enhancement_ratio, t.enhancement_ratio_uncertainty) {
        (Some(r), Some(u)) => above(r, u / K, 1.0 + ENHANCEMENT),
        (Some(_), None) => return None,
        (None, _) => p_above,
    };
    let regime = match t.regime {
        Regime::AboveApplied => p_above,
        Regime::Enhanced => p_enh * (1.0 - p_above),
        Regime::Rectangular => (1.0 - p_enh) * (1.0 - p_above),
    };
    Some(Verdicts {
        enhanced: p_enh,
        above_applied: p_above,
        regime,
    })
}

/// An uncertainty `u` in the unit of which `unit` is one (1e6 for MPa) to two significant
/// digits (`0.044`, `55`, `0.000055`): a plateau known to 55 Pa reads `0.426 +- 0.000055`
/// MPa, not `+- 0.000`.
pub fn two_significant(u: f64, unit: f64) -> String {
    let x = u / unit;
    if !(x.is_finite() && x > 0.0) {
        return "0".into();
    }
    let decimals = (1 - x.log10().floor() as i32).max(0) as usize;
    format!("{x:.decimals$}")
}

/// The budget as text: each figure `value +- U (k = 2)`, then its sources with their shares,
/// and what is missing.
pub fn text(b: &Budget) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "  uncertainty  k = {}, {}", b.k, b.method);
    for f in &b.figures {
        let rel = if f.value != 0.0 {
            format!(" ({:.2}%)", 100.0 * f.expanded / f.value.abs())
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "    {:<32} {:.6e} +- {:.3e}{}",
            f.figure, f.value, f.expanded, rel
        );
        // the sources that matter, and a stated zero (a factor given by hand) said so
        let mut terms: Vec<&Term> = f
            .terms
            .iter()
            .filter(|t| t.share >= 0.005 || t.basis.starts_with("0:"))
            .collect();
        terms.sort_by(|a, b| b.share.total_cmp(&a.share));
        for t in terms {
            let _ = writeln!(
                s,
                "      {:>5.1}%  {:<22} {}",
                100.0 * t.share,
                t.source,
                t.basis
            );
        }
        for m in &f.missing {
            let _ = writeln!(s, "      missing {m}");
        }
    }
    s
}
