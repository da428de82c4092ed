//! The budget's tests: a verdict against a limit from a figure and its `U`, `U` to two
//! significant digits, the methods parsed and refused.

use super::*;
use crate::analysis::pulse::Regime;

/// The verdicts' probabilities against the normal distribution's tabulated values: an
/// enhancement ratio one standard uncertainty over the 1.1 line (0.8413), a transmitted
/// peak two combined standard uncertainties under the applied one (0.02275).
#[test]
fn verdicts_from_the_figures_and_their_uncertainties() {
    let (u_r, u_tp, u_ap) = (0.05, 3.0e3, 4.0e3);
    let t = super::super::Transmitted {
        arrival_s: 0.0,
        plateau_pa: Some(4e5),
        plateau_start_s: None,
        plateau_duration_s: None,
        no_plateau: None,
        peak_pa: 1e6 - 2.0 * 5.0e3,
        peak_time_s: 0.0,
        impulse_pa_s: 0.0,
        enhanced: true,
        enhancement_ratio: Some(1.1 + u_r),
        regime: Regime::Enhanced,
        uncertainty_rel: None,
        plateau_uncertainty_pa: None,
        peak_uncertainty_pa: Some(K * u_tp),
        impulse_uncertainty_pa_s: None,
        enhancement_ratio_uncertainty: Some(K * u_r),
        verdicts: None,
    };
    let v = verdicts(&t, (1e6, Some(K * u_ap))).unwrap();
    assert!((v.enhanced - 0.841_344_7).abs() < 1e-6, "{v:?}");
    assert!((v.above_applied - 0.022_750_1).abs() < 1e-6, "{v:?}");
    assert!((v.regime - 0.841_344_7 * (1.0 - 0.022_750_1)).abs() < 1e-6);
    // a figure without its uncertainty gives no verdicts; a zero one, certain verdicts
    assert!(verdicts(&t, (1e6, None)).is_none());
    assert_eq!(above(1.0, 0.0, 0.5), 1.0);
    assert_eq!(above(0.4, 0.0, 0.5), 0.0);
}

#[test]
fn uncertainties_print_to_two_significant_digits() {
    assert_eq!(two_significant(5.487e1, 1e6), "0.000055");
    assert_eq!(two_significant(4.436e4, 1e6), "0.044");
    assert_eq!(two_significant(563.7e-3, 1.0), "0.56");
    assert_eq!(two_significant(1234.0, 1.0), "1234");
    assert_eq!(two_significant(0.0, 1.0), "0");
}

#[test]
fn methods_parse_and_refuse() {
    assert_eq!(Method::parse("linear"), Ok(Method::Linear));
    assert_eq!(
        Method::parse("mc:2000"),
        Ok(Method::MonteCarlo {
            draws: 2000,
            seed: 52
        })
    );
    for bad in ["mc:5", "mc:x", "gum", "mc:1000000"] {
        assert!(Method::parse(bad).is_err(), "{bad}");
    }
}
