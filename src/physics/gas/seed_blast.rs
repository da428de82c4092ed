//! The blast of seed Sec 3.6, built the seed's way: 1.5 m of air between the back end and
//! the structural mass in `cells` equal cells, the initial discontinuity between the 5th and
//! the 6th of 100 (the first 1/20 of the column), 40 atm and 49 kg/m^3 at rest on the left,
//! 1 atm and 1.225 kg/m^3 on the right; "an extra source term ... added to the conservation
//! equation of energy in the first time step ... to the cells in the high pressure region
//! ... a constant equal to 69.6x10^6 J"; and Eq 3.36 (v = 0, rho = 1.225 kg/m^3, p = 0.1 atm)
//! at the virtual points of the left boundary "until a blast pressure wave formed".
//!
//! Two readings the seed leaves open, chosen here and stated:
//! - **The source's unit.** A constant added to the energy equation of a 1-D finite-volume
//!   scheme is an energy density: 69.6e6 J/m^3 added to each driver cell's total energy
//!   (equivalently to its internal energy, the gas being at rest), which raises its pressure
//!   by (gamma - 1) 69.6e6 = 27.8 MPa to 31.9 MPa (2267 K at 49 kg/m^3). The other readings
//!   give no blast like the one the seed targets: J/kg makes the driver 1.37 GPa; J per unit
//!   area over the 75 mm driver, 375 MPa; a rate (W/m^3) over the first step of about a
//!   microsecond adds 70 J/m^3, nothing. Adding it in the first step or before it is the same
//!   to the step's own error, so it is added to the initial state.
//! - **How long Eq 3.36 holds.** Until the blast has formed in the domain, read as: until
//!   the shock reaches the mass ([`HOLD_S`] = 1 ms, just after its 0.9-0.94 ms travel for
//!   100 to 1600 cells); a wall after that. Held longer (2 ms, or throughout) the L_cr below
//!   change by less than 1.5%. Released before the shock reaches the mass (0.5 ms), the wall
//!   that replaces the ghost stops the outflowing gas and sends a second blast after the
//!   first (uncoupled L_cr 0.50 m instead of 0.31 m for the 150 kg/m^3 foam), a reading the
//!   seed's "to achieve the required duration" rules out.
//!
//! The seed's ALE grid keeps its 100 cells evenly spaced between the fixed left boundary and
//! the moving mass; blastlab's tube is Lagrangian ([`super::lagrangian`]), so the ghost's
//! outflow moves the back face to the left rather than passing mass through a fixed one. The
//! gas between the blast and the mass is the same either way.
//!
//! What this blast gives on a rigid wall at the mass, against the seed's "10 MPa, falling to
//! 10/e MPa in 0.32 ms" (see `blastlab verify --only fsi`): with the seed's 100 cells a peak
//! of 10.9 MPa falling to 1/e of it in 0.27 ms; at 400, 800 and 1600 cells 12.7, 13.1 and
//! 12.2 MPa and 0.23, 0.22 and 0.24 ms (the peak of a reading behind a sharp front settles
//! slowly with the cells). Before the tube's time step counted the wave the wall sends back,
//! the 100-cell peak read 13.6 MPa: the reflected shock overran the last cell.
//! The seed's setup as written does not give its stated
//! blast; the seed's own uncoupled L_cr (0.331 and 0.0311 m by Eqs 3.11-3.14) are not those of
//! an exponential 10 MPa / 0.32 ms blast either (0.243 and 0.0340 m), but are both those of an
//! exponential of 8.0 MPa and 0.56 ms (4.5 kPa s): the seed's blast at the mass was longer
//! than it states.

use super::lagrangian::{Area, Column, LeftEnd, Tube, TubeScheme};
use crate::physics::exact::gas_riemann::Prim;

/// One standard atmosphere (Pa).
pub const ATM: f64 = 101_325.0;
/// The column from the back end to the mass (m).
pub const LENGTH_M: f64 = 1.5;
/// The seed's cells.
pub const SEED_CELLS: usize = 100;
/// The energy source per unit volume of the driver cells (J/m^3), the reading above.
pub const SOURCE_J_M3: f64 = 69.6e6;
/// How long Eq 3.36 holds at the back end (s).
pub const HOLD_S: f64 = 1e-3;
/// The ratio of specific heats of the air.
pub const GAMMA: f64 = 1.4;

/// The ambient air on the right: 1 atm, 1.225 kg/m^3, at rest.
pub fn ambient() -> Prim {
    Prim {
        rho: 1.225,
        u: 0.0,
        p: ATM,
        gamma: GAMMA,
    }
}

/// The driver after the source: 49 kg/m^3 at 40 atm plus (gamma - 1) times the source.
pub fn driver() -> Prim {
    Prim {
        rho: 49.0,
        u: 0.0,
        p: 40.0 * ATM + (GAMMA - 1.0) * SOURCE_J_M3,
        gamma: GAMMA,
    }
}

/// Eq 3.36: the virtual points at the left boundary.
pub fn ghost() -> Prim {
    Prim {
        rho: 1.225,
        u: 0.0,
        p: 0.1 * ATM,
        gamma: GAMMA,
    }
}

/// The tube of Sec 3.6 in `cells` cells (a multiple of 20, so that the discontinuity falls on
/// a face: 5 of 100), second-order WAF at CFL 0.9, the mass at the right end.
pub fn tube(cells: usize) -> Option<Tube> {
    if cells < 20 || cells % 20 != 0 {
        return None;
    }
    let n_driver = cells / 20;
    let dx = LENGTH_M / cells as f64;
    Some(Tube {
        column: Column::sections(&[
            (driver(), dx * n_driver as f64, n_driver),
            (ambient(), dx * (cells - n_driver) as f64, cells - n_driver),
        ]),
        area: Area::Uniform,
        scheme: TubeScheme::Waf,
        cfl: 0.9,
        left: LeftEnd::Ghost {
            state: ghost(),
            until_s: HOLD_S,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The driver's state from the reading (arithmetic), and the column's layout.
    #[test]
    fn the_driver_and_the_layout() {
        let d = driver();
        assert!((d.p - (4.053e6 + 27.84e6)).abs() < 2e3, "{}", d.p);
        // 2267 K at 49 kg/m^3 (R = 287.05 J/kg/K)
        assert!((d.p / (d.rho * 287.05) - 2267.0).abs() < 2.0);
        let t = tube(100).unwrap();
        assert_eq!(t.column.cells.len(), 100);
        assert_eq!(t.column.cells[4], d);
        assert_eq!(t.column.cells[5], ambient());
        let total: f64 = t.column.widths.iter().sum();
        assert!((total - 1.5).abs() < 1e-12);
        assert!((t.column.widths[0] - 0.015).abs() < 1e-15);
        assert!(tube(90).is_none() && tube(0).is_none());
    }
}
