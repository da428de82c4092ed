//! `verify`'s group `rod`: the short rod's ring period (Sec 5.3.2-5.3.3).

use super::case::{case, Case, Tolerance, PRINTED};

/// The short rod's ring period (Sec 5.3.2-5.3.3).
pub(super) fn rod() -> Vec<Case> {
    use crate::physics::rod::{Rod, Segment};
    let g = "rod";
    let uniform = Rod {
        segments: vec![Segment {
            length_m: 68.5e-3,
            diameter_m: 19.2e-3,
        }],
        e_pa: 69e9,
        rho_kg_m3: 2700.0,
        damping_ratio: 0.0,
        gauge_x_m: 0.03,
    };
    let mut out = vec![case(
        g,
        "uniform 68.5 mm rod, fixed-free: 4 L / c",
        "Sec 5.3.2",
        (54.2, uniform.ring_period_s() * 1e6),
        "us",
        Tolerance::Abs(0.05),
        PRINTED,
    )];
    if let Ok(r1) = crate::lab::rods::resolve("R1", None) {
        out.push(case(
            g,
            "stepped rod R1: its fundamental mode",
            "Sec 5.3.3 (64 us measured, 66.6 us by finite elements)",
            (65.3, r1.rod().ring_period_s() * 1e6),
            "us",
            Tolerance::Abs(1.3),
            "between the measured 64 us and the finite-element model's 66.6 us",
        ));
    }
    out
}
