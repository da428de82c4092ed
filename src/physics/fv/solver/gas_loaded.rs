//! The finite-volume foam as the moving boundary of a gas ([`GasLoadedBar`]): the coupled
//! runs of `physics::fsi` step it against the gas next to its face.

use super::{build, check, Bar, Energy, Left};
use crate::physics::exact::gas_riemann::Prim;
use crate::physics::fv::{FvError, Problem};
use crate::physics::work::Limits;
use crate::physics::Setting;

/// The finite-volume foam as the moving boundary of a gas (the air-foam interface of seed
/// Sec 3.5.2 with the foam of Ch. 4): each step the face solves the gas-solid Riemann
/// problem against the gas state next to it (its stress is the gas pressure over ambient).
pub struct GasLoadedBar {
    bar: Bar,
}

/// One coupled step: its length, the face's stress (over ambient) and velocity, and the
/// stress on the distal face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledStep {
    pub dt: f64,
    pub face_sigma: f64,
    pub face_v: f64,
    pub distal_sigma: f64,
}

impl GasLoadedBar {
    /// The bar of `p` (its drive is ignored) under a gas at ambient pressure p_ambient.
    pub fn new(p: &Problem, p_ambient: f64) -> Result<GasLoadedBar, FvError> {
        Self::new_within(p, p_ambient, &Limits::default())
    }

    /// [`GasLoadedBar::new`] within `limits` (the bar's own cell updates).
    pub fn new_within(
        p: &Problem,
        p_ambient: f64,
        limits: &Limits,
    ) -> Result<GasLoadedBar, FvError> {
        check(p, limits)?;
        if !(p_ambient > 0.0 && p_ambient.is_finite()) {
            return Err(FvError::from(Setting {
                what: "the ambient pressure",
                expected: "positive",
                got: format!("{p_ambient} Pa"),
            }));
        }
        let mut bar = build(p, limits);
        bar.left = Left::Gas {
            gas: Prim {
                rho: 1.0,
                u: 0.0,
                p: p_ambient,
                gamma: 1.4,
            },
            p_ambient,
        };
        Ok(GasLoadedBar { bar })
    }

    /// A step of at most dt_max against the gas state next to the face.
    pub fn step(&mut self, gas: Prim, dt_max: f64) -> Result<CoupledStep, FvError> {
        if let Left::Gas { gas: g, .. } = &mut self.bar.left {
            *g = gas;
        }
        self.bar.within_budget()?;
        let st = self.bar.step(dt_max)?;
        Ok(CoupledStep {
            dt: st.dt,
            face_sigma: st.face_sigma,
            face_v: st.face_v,
            distal_sigma: st.distal_sigma,
        })
    }

    pub fn energy(&self) -> Energy {
        self.bar.energy()
    }
    pub fn permanent_strain(&self) -> Vec<f64> {
        self.bar.permanent_strain()
    }
    /// Cell centres in the undeformed coordinate.
    pub fn x_m(&self) -> Vec<f64> {
        (0..self.bar.n)
            .map(|i| (i as f64 + 0.5) * self.bar.dx)
            .collect()
    }
    /// Velocities of the cells now.
    pub fn velocities(&self) -> &[f64] {
        &self.bar.v
    }
}
