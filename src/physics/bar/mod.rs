//! The split-Hopkinson (Kolsky) pressure bar (seed Sec 2.3; Kolsky 1949; Gray 2000): the
//! elastic bars either side of a specimen, the one-dimensional wave relations that turn the
//! strains of the incident, reflected and transmitted waves at the specimen's faces into its
//! stress, strain and strain rate ([`kolsky`]), and the first-mode Pochhammer-Chree phase
//! velocity that corrects a pulse for the bar's dispersion ([`dispersion`]).
//!
//! A bar is a long elastic rod in uniaxial stress: its waves travel at the bar speed
//! `c0 = sqrt(E / rho)` and carry stress `sigma = E eps` and particle velocity `v = c0 eps`
//! (a wave travelling towards the specimen; the reflected wave, travelling away, has
//! `v = -c0 eps`). Compression is positive.

pub mod dispersion;
pub mod kolsky;

/// One elastic bar: its material and cross-section.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Bar {
    /// Young's modulus (Pa).
    pub e_pa: f64,
    pub rho_kg_m3: f64,
    pub diameter_m: f64,
    /// Poisson's ratio (the dispersion correction and a full bridge need it).
    pub poisson: Option<f64>,
}

impl Bar {
    /// The bar wave speed `c0 = sqrt(E / rho)` (m/s).
    pub fn wave_speed(&self) -> f64 {
        (self.e_pa / self.rho_kg_m3).sqrt()
    }
    /// Cross-sectional area (m^2).
    pub fn area(&self) -> f64 {
        0.25 * std::f64::consts::PI * self.diameter_m * self.diameter_m
    }
    /// The force per unit strain of a wave, `E A` (N).
    pub fn stiffness(&self) -> f64 {
        self.e_pa * self.area()
    }
    /// The mechanical impedance `rho c0 A` (N s/m): force per unit particle velocity.
    pub fn impedance(&self) -> f64 {
        self.rho_kg_m3 * self.wave_speed() * self.area()
    }
    /// Every figure finite and positive, Poisson's ratio in (0, 0.5).
    pub fn check(&self) -> Result<(), super::Setting> {
        let positive = |what: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(super::Setting {
                    what,
                    expected: "finite and positive",
                    got: format!("{v}"),
                })
            }
        };
        positive("the bar's Young's modulus", self.e_pa)?;
        positive("the bar's density", self.rho_kg_m3)?;
        positive("the bar's diameter", self.diameter_m)?;
        if let Some(nu) = self.poisson {
            if !(nu > 0.0 && nu < 0.5) {
                return Err(super::Setting {
                    what: "the bar's Poisson ratio",
                    expected: "in (0, 0.5)",
                    got: format!("{nu}"),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An aluminium bar of 20 mm: c0 = 5092 m/s, Z = rho c0 A = 4.32 kN s/m.
    #[test]
    fn an_aluminium_bar() {
        let b = Bar {
            e_pa: 70e9,
            rho_kg_m3: 2700.0,
            diameter_m: 0.02,
            poisson: Some(0.33),
        };
        assert!((b.wave_speed() - 5091.75).abs() < 0.01);
        assert!((b.impedance() - 2700.0 * 5091.75 * 3.14159e-4).abs() < 0.1);
        assert!((b.stiffness() - b.impedance() * b.wave_speed()).abs() < 1e-3);
        assert!(b.check().is_ok());
        assert!(Bar {
            poisson: Some(0.5),
            ..b
        }
        .check()
        .is_err());
        assert!(Bar {
            e_pa: f64::NAN,
            ..b
        }
        .check()
        .is_err());
    }
}
