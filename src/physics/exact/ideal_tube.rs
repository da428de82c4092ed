//! Ideal shock-tube theory, the fast first answer of a shot plan (seed Sec 5.2: the lab's
//! blast predictor; the classical relations, e.g. Anderson, Modern Compressible Flow, Ch. 7):
//! a driver gas 4 at p4, T4 released into a driven gas 1 at p1, T1, both at rest, in a tube
//! of constant section. The incident shock's pressure ratio p2/p1 solves the shock-tube
//! equation
//!
//! p4/p1 = p2/p1 [1 - (g4 - 1)(a1/a4)(p2/p1 - 1) / sqrt(2 g1 (2 g1 + (g1 + 1)(p2/p1 - 1)))]^(-2 g4/(g4 - 1)),
//!
//! then Ms, u2, T2 from the normal-shock relations, and the pressure p5 behind the shock
//! reflected at the closed target end.

/// An ideal gas: ratio of specific heats and specific gas constant (J/kg/K).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Gas {
    pub name: &'static str,
    pub gamma: f64,
    pub r: f64,
}

/// The gases of the tube.
pub const GASES: [Gas; 4] = [
    Gas {
        name: "air",
        gamma: 1.4,
        r: 287.05,
    },
    Gas {
        name: "helium",
        gamma: 5.0 / 3.0,
        r: 2077.1,
    },
    Gas {
        name: "nitrogen",
        gamma: 1.4,
        r: 296.8,
    },
    Gas {
        name: "argon",
        gamma: 5.0 / 3.0,
        r: 208.13,
    },
];

impl Gas {
    /// The gas at rest at pressure p and temperature t.
    pub fn at_rest(&self, p: f64, t: f64) -> super::gas_riemann::Prim {
        super::gas_riemann::Prim {
            rho: p / (self.r * t),
            u: 0.0,
            p,
            gamma: self.gamma,
        }
    }
}

/// A gas by name.
pub fn gas(name: &str) -> Option<Gas> {
    GASES.iter().copied().find(|g| g.name == name)
}

/// The ideal answer.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct IdealTube {
    pub shock_mach: f64,
    pub p2_pa: f64,
    pub u2_m_s: f64,
    pub t2_k: f64,
    pub p5_pa: f64,
}

/// The incident and reflected shock of an ideal tube; `None` when p4 <= p1 (no shock).
pub fn ideal(driver: Gas, p4: f64, t4: f64, driven: Gas, p1: f64, t1: f64) -> Option<IdealTube> {
    if !(p4 > p1 && p1 > 0.0 && t1 > 0.0 && t4 > 0.0) {
        return None;
    }
    let (g1, g4) = (driven.gamma, driver.gamma);
    let a1 = (g1 * driven.r * t1).sqrt();
    let a4 = (g4 * driver.r * t4).sqrt();
    // p4/p1 as a function of y = p2/p1 increases from 1; bisect on y in (1, p4/p1)
    let rhs = |y: f64| {
        let base = 1.0
            - (g4 - 1.0) * (a1 / a4) * (y - 1.0)
                / (2.0 * g1 * (2.0 * g1 + (g1 + 1.0) * (y - 1.0))).sqrt();
        if base <= 0.0 {
            f64::INFINITY
        } else {
            y * base.powf(-2.0 * g4 / (g4 - 1.0))
        }
    };
    let target = p4 / p1;
    let y = crate::numerics::optimize::bisect(|y| target - rhs(y), 1.0, target);
    Some(incident_shock(driven, p1, t1, y))
}

/// The incident shock of pressure ratio `y = p2 / p1` into gas at `p1`, `t1` and its
/// normal reflection at a closed end (Rankine-Hugoniot; the reflected shock brings gas 2 to
/// rest).
pub fn incident_shock(driven: Gas, p1: f64, t1: f64, y: f64) -> IdealTube {
    let g1 = driven.gamma;
    let a1 = (g1 * driven.r * t1).sqrt();
    let ms = (1.0 + (g1 + 1.0) / (2.0 * g1) * (y - 1.0)).sqrt();
    let density_ratio = (1.0 + (g1 + 1.0) / (g1 - 1.0) * y) / ((g1 + 1.0) / (g1 - 1.0) + y);
    let t2 = t1 * y / density_ratio;
    let u2 = a1 / g1 * (y - 1.0) * ((2.0 * g1 / (g1 + 1.0)) / (y + (g1 - 1.0) / (g1 + 1.0))).sqrt();
    let k = (g1 + 1.0) / (g1 - 1.0);
    let p5_over_p2 = (k + 2.0 - 1.0 / y) / (1.0 + k / y);
    IdealTube {
        shock_mach: ms,
        p2_pa: y * p1,
        u2_m_s: u2,
        t2_k: t2,
        p5_pa: p5_over_p2 * y * p1,
    }
}

impl IdealTube {
    /// The reflected shock's speed in the tube (away from the end): mass through it,
    /// `rho2 (u2 + W) = rho5 W`, with `rho5 / rho2` from its own pressure ratio.
    pub fn reflected_speed_m_s(&self, driven: Gas) -> f64 {
        let g = driven.gamma;
        let k = (g + 1.0) / (g - 1.0);
        let r = self.p5_pa / self.p2_pa;
        let rho_ratio = (1.0 + k * r) / (k + r);
        self.u2_m_s / (rho_ratio - 1.0)
    }
}

/// The incident shock whose normal reflection has overpressure `p_reflected_over` over `p1`
/// (bisection on p2 / p1; the reflected overpressure grows monotonically with it).
pub fn shock_for_reflected(
    driven: Gas,
    p1: f64,
    t1: f64,
    p_reflected_over: f64,
) -> Option<IdealTube> {
    if !(p_reflected_over > 0.0 && p1 > 0.0 && p_reflected_over.is_finite()) {
        return None;
    }
    let f = |y: f64| p1 + p_reflected_over - incident_shock(driven, p1, t1, y).p5_pa;
    // the reflected ratio exceeds the incident one: y lies below 1 + p_r / p1
    let y = crate::numerics::optimize::bisect(f, 1.0, 1.0 + p_reflected_over / p1);
    Some(incident_shock(driven, p1, t1, y))
}

/// When the rarefaction reflected from the driver's back wall reaches the target end (s
/// after the diaphragm opens), the end of the reflected plateau p5 there, by following its
/// head: from the back wall (reached at L4 / a4) through the incident fan (the C+
/// characteristic of a centred simple wave, closed form), across region 3 at u3 + a3, the
/// contact, region 2 at u2 + a2, through the reflected shock, and region 5 (at rest) at a5.
/// Ideal theory in the same sense as [`ideal`]: waves cross the contact and each other
/// without reflections. Returns the incident shock's arrival at the end when the head
/// overtakes the incident shock first (the blast is already decaying when it arrives), and
/// `None` when the reflected shock reaches the contact before the head does (the head then
/// runs through the shock-processed driver gas, outside this theory).
#[allow(clippy::too_many_arguments)]
pub fn rarefaction_arrival(
    driver: Gas,
    p4: f64,
    t4: f64,
    l4: f64,
    driven: Gas,
    p1: f64,
    t1: f64,
    l1: f64,
) -> Option<f64> {
    let id = ideal(driver, p4, t4, driven, p1, t1)?;
    let (g4, g1) = (driver.gamma, driven.gamma);
    let a4 = (g4 * driver.r * t4).sqrt();
    let a1 = (g1 * driven.r * t1).sqrt();
    let u2 = id.u2_m_s;
    let a3 = a4 * (id.p2_pa / p4).powf((g4 - 1.0) / (2.0 * g4));
    let a2 = (g1 * driven.r * id.t2_k).sqrt();
    let w = id.shock_mach * a1;
    let t_arrive = l1 / w;
    // head at the back wall, then through the fan: xi = (x - l4) / t obeys
    // 4 a4 - 2 (g4 - 1) xi = K t^(-2 (g4 - 1) / (g4 + 1))
    let t_wall = l4 / a4;
    let e = 2.0 * (g4 - 1.0) / (g4 + 1.0);
    let k = 2.0 * a4 * (g4 + 1.0) * t_wall.powf(e);
    let xi_tail = u2 - a3;
    let t_fan = (k / (4.0 * a4 - 2.0 * (g4 - 1.0) * xi_tail)).powf(1.0 / e);
    let x_fan = l4 + xi_tail * t_fan;
    // region 3 to the contact (x = l4 + u2 t)
    let t_c = (l4 - x_fan + (u2 + a3) * t_fan) / a3;
    let x_c = l4 + u2 * t_c;
    // region 2: does the head catch the incident shock before it reaches the end?
    let t_catch = (x_c - l4 - (u2 + a2) * t_c) / (w - u2 - a2);
    if u2 + a2 > w && t_catch <= t_arrive {
        return Some(t_arrive);
    }
    // the reflected shock: speed -rho2 u2 / (rho5 - rho2) from the end at t_arrive
    let kk = (g1 + 1.0) / (g1 - 1.0);
    let y5 = id.p5_pa / id.p2_pa;
    let rho_ratio = (1.0 + kk * y5) / (kk + y5);
    let s_r = -u2 / (rho_ratio - 1.0);
    let x_end = l4 + l1;
    // when the reflected shock meets the contact
    let t_rc = (x_end - l4 - s_r * t_arrive) / (u2 - s_r);
    // the head meets the reflected shock at t_m
    let t_m = (x_end - s_r * t_arrive - x_c + (u2 + a2) * t_c) / (u2 + a2 - s_r);
    if t_c >= t_rc || t_m < t_c {
        return None;
    }
    let x_m = x_c + (u2 + a2) * (t_m - t_c);
    let a5 = a2 * (y5 / rho_ratio).sqrt();
    Some(t_m + (x_end - x_m) / a5)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Normal reflection of a Mach 2 shock in air (gamma 1.4): p2/p1 = 4.5, p5/p1 = 15, and
    /// the reflected shock (Mach sqrt(3) into gas 2, from the independent relation
    /// M_R/(M_R^2-1) = M_s/(M_s^2-1) sqrt(1 + 2(g-1)/(g+1)^2 (M_s^2-1)(g + 1/M_s^2))) moves
    /// back at exactly a1; the inverse from the reflected overpressure finds the shock again.
    #[test]
    fn mach_two_reflection() {
        let air = gas("air").unwrap();
        let (p1, t1) = (1e5, 293.15);
        let a1 = (air.gamma * air.r * t1).sqrt();
        let s = incident_shock(air, p1, t1, 4.5);
        assert!((s.shock_mach - 2.0).abs() < 1e-12);
        assert!((s.p5_pa / p1 - 15.0).abs() < 1e-9);
        assert!((s.reflected_speed_m_s(air) / a1 - 1.0).abs() < 1e-9);
        let back = shock_for_reflected(air, p1, t1, 14.0 * p1).unwrap();
        assert!((back.shock_mach - 2.0).abs() < 1e-9, "{}", back.shock_mach);
        assert!(shock_for_reflected(air, p1, t1, -1.0).is_none());
    }
    use super::super::gas_riemann::{star, Prim};

    /// The diaphragm's Riemann problem, solved exactly with a gamma per side, gives p2 and
    /// u2 independently; the reflection at the end wall is the Riemann problem of gas 2
    /// against its mirror image, whose star pressure is p5.
    #[test]
    fn ideal_theory_agrees_with_the_exact_riemann_solutions() {
        let air = gas("air").unwrap();
        let he = gas("helium").unwrap();
        for (driver, p4) in [
            (air, 10e5),
            (air, 50e5),
            (he, 10e5),
            (he, 100e5),
            (gas("argon").unwrap(), 20e5),
        ] {
            let (p1, t) = (1e5, 293.15);
            let id = ideal(driver, p4, t, air, p1, t).unwrap();
            let st = star(&driver.at_rest(p4, t), &air.at_rest(p1, t)).unwrap();
            assert!((id.p2_pa / st.p - 1.0).abs() < 1e-9, "{id:?} {st:?}");
            assert!((id.u2_m_s / st.u - 1.0).abs() < 1e-9, "{id:?} {st:?}");
            // T2 from the shocked density of the exact solution
            assert!((id.t2_k / (st.p / (st.rho_r * air.r)) - 1.0).abs() < 1e-9);
            let g2 = Prim {
                rho: st.rho_r,
                u: st.u,
                p: st.p,
                gamma: air.gamma,
            };
            let mirror = Prim { u: -st.u, ..g2 };
            let refl = star(&g2, &mirror).unwrap();
            assert!((id.p5_pa / refl.p - 1.0).abs() < 1e-9, "{id:?} {refl:?}");
            assert!(refl.u.abs() < 1e-9 * st.u);
        }
        // air into air at p4/p1 = 10: p2/p1 = 2.85 and, by the normal-shock relation
        // p2/p1 = 1 + 2 g / (g + 1) (Ms^2 - 1), Ms = 1.61
        let id = ideal(air, 10e5, 300.0, air, 1e5, 300.0).unwrap();
        assert!((id.p2_pa / 1e5 - 2.85).abs() < 0.005, "{id:?}");
        assert!((id.shock_mach - 1.6075).abs() < 5e-4, "{id:?}");
        // helium drives a stronger shock at the same pressure ratio
        let he_id = ideal(he, 10e5, 300.0, air, 1e5, 300.0).unwrap();
        assert!(he_id.shock_mach > id.shock_mach);
        assert!(ideal(air, 1e5, 300.0, air, 1e5, 300.0).is_none());
    }
}
