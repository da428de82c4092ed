//! The closed shock tube on a Lagrangian grid (the ALE grid of seed Eqs 3.18-3.21 with every
//! face moving with the gas): each cell keeps its mass and its gas, so a helium driver and an
//! air driven section stay apart with a sharp contact. Godunov's flux through a face moving
//! at the Riemann solution's u* is (0, p*, p* u*), from the exact solver with each side's own
//! gamma; the end walls are mirror ghosts (Eq 3.26) at rest. Positions, widths and velocities
//! are in metres and m/s.

use super::riemann::{star, GasError, Prim};

/// The gas column between the two closed ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Cell states (gamma per cell).
    pub cells: Vec<Prim>,
    /// Cell widths.
    pub widths: Vec<f64>,
}

impl Column {
    /// Sections of uniform gas, left to right: (state, length, cells).
    pub fn sections(parts: &[(Prim, f64, usize)]) -> Column {
        let mut cells = Vec::new();
        let mut widths = Vec::new();
        for &(w, len, n) in parts {
            for _ in 0..n {
                cells.push(w);
                widths.push(len / n as f64);
            }
        }
        Column { cells, widths }
    }
}

/// The run: the pressure at the last cell (the target end) over time, and the end state.
#[derive(Debug, Clone, PartialEq)]
pub struct TubeRun {
    pub t_s: Vec<f64>,
    pub end_pa: Vec<f64>,
    pub column: Column,
    /// Face positions at the end (n + 1).
    pub faces_m: Vec<f64>,
    pub steps: u64,
    /// Pressure at each gauge position (fixed in space) after each step.
    pub gauge_pa: Vec<Vec<f64>>,
}

/// March the column to t_end.
pub fn run(col: Column, t_end: f64, cfl: f64) -> Result<TubeRun, GasError> {
    run_with_gauges(col, t_end, cfl, &[])
}

/// March the column to t_end, recording the pressure of the cell over each gauge position
/// (metres from the left end of the tube, fixed in space).
pub fn run_with_gauges(
    mut col: Column,
    t_end: f64,
    cfl: f64,
    gauges: &[f64],
) -> Result<TubeRun, GasError> {
    let n = col.cells.len();
    let mut faces = vec![0.0; n + 1];
    for i in 0..n {
        faces[i + 1] = faces[i] + col.widths[i];
    }
    let mass: Vec<f64> = (0..n).map(|i| col.cells[i].rho * col.widths[i]).collect();
    let mut mom: Vec<f64> = (0..n).map(|i| mass[i] * col.cells[i].u).collect();
    let mut energy: Vec<f64> = (0..n)
        .map(|i| {
            let w = &col.cells[i];
            col.widths[i] * (w.p / (w.gamma - 1.0) + 0.5 * w.rho * w.u * w.u)
        })
        .collect();
    let (mut ps, mut us) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    let (mut t, mut steps) = (0.0, 0u64);
    let mut t_s = Vec::new();
    let mut end_pa = Vec::new();
    let mut gauge_pa = vec![Vec::new(); gauges.len()];
    while t < t_end {
        let mut dt = t_end - t;
        for i in 0..n {
            dt = dt.min(cfl * col.widths[i] / col.cells[i].c());
        }
        for j in 0..=n {
            let (l, r) = match j {
                0 => (
                    Prim {
                        u: -col.cells[0].u,
                        ..col.cells[0]
                    },
                    col.cells[0],
                ),
                j if j == n => (
                    col.cells[n - 1],
                    Prim {
                        u: -col.cells[n - 1].u,
                        ..col.cells[n - 1]
                    },
                ),
                j => (col.cells[j - 1], col.cells[j]),
            };
            let st = star(&l, &r)?;
            ps[j] = st.p;
            us[j] = if j == 0 || j == n { 0.0 } else { st.u };
        }
        for i in 0..n {
            mom[i] -= dt * (ps[i + 1] - ps[i]);
            energy[i] -= dt * (ps[i + 1] * us[i + 1] - ps[i] * us[i]);
        }
        for j in 0..=n {
            faces[j] += dt * us[j];
        }
        for i in 0..n {
            let width = faces[i + 1] - faces[i];
            let rho = mass[i] / width;
            let u = mom[i] / mass[i];
            let g = col.cells[i].gamma;
            let p = (g - 1.0) * (energy[i] / width - 0.5 * rho * u * u);
            if !(rho > 0.0 && p > 0.0 && width > 0.0) {
                return Err(GasError::State(Prim {
                    rho,
                    u,
                    p,
                    gamma: g,
                }));
            }
            col.widths[i] = width;
            col.cells[i] = Prim {
                rho,
                u,
                p,
                gamma: g,
            };
        }
        t = if t_end - t <= dt { t_end } else { t + dt };
        steps += 1;
        t_s.push(t);
        end_pa.push(col.cells[n - 1].p);
        for (g, &x) in gauges.iter().enumerate() {
            let k = faces.partition_point(|&f| f <= x).clamp(1, n) - 1;
            gauge_pa[g].push(col.cells[k].p);
        }
    }
    Ok(TubeRun {
        t_s,
        end_pa,
        column: col,
        faces_m: faces,
        steps,
        gauge_pa,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::gas::ideal_tube::{gas, ideal};

    /// Helium at 10 bar driving air at 1 bar (2 m of driver, 1.5 m driven): the numerical
    /// tube's shocked air and the reflected pressure at the closed end against ideal
    /// shock-tube theory.
    #[test]
    fn helium_driving_air_against_ideal_theory() {
        let (he, air) = (gas("helium").unwrap(), gas("air").unwrap());
        let t = 293.15;
        let (p4, p1) = (10e5, 1e5);
        let id = ideal(he, p4, t, air, p1, t).unwrap();
        let col = Column::sections(&[
            (he.at_rest(p4, t), 2.0, 400),
            (air.at_rest(p1, t), 1.5, 600),
        ]);
        let mass =
            |c: &Column| -> f64 { c.cells.iter().zip(&c.widths).map(|(s, w)| s.rho * w).sum() };
        let mass0 = mass(&col);
        let a1 = (air.gamma * air.r * t).sqrt();
        let arrival = 1.5 / (id.shock_mach * a1);
        // before the shock arrives: the shocked air between the contact and the shock
        let before = run(col.clone(), 0.9 * arrival, 0.9).unwrap();
        assert!((mass(&before.column) / mass0 - 1.0).abs() < 1e-14);
        let contact = before.faces_m[400];
        let shock = 2.0 + 0.9 * arrival * id.shock_mach * a1;
        let mid = before
            .faces_m
            .iter()
            .position(|&x| x > 0.5 * (contact + shock))
            .unwrap();
        let c = before.column.cells[mid];
        assert!(
            (c.p / id.p2_pa - 1.0).abs() < 0.005,
            "{} vs p2 {}",
            c.p,
            id.p2_pa
        );
        assert!(
            (c.u / id.u2_m_s - 1.0).abs() < 0.005,
            "{} vs u2 {}",
            c.u,
            id.u2_m_s
        );
        let t2 = c.p / (c.rho * air.r);
        assert!((t2 / id.t2_k - 1.0).abs() < 0.01, "{t2} vs T2 {}", id.t2_k);
        // the contact moves with u2 and stays a face: helium on one side, air on the other
        assert!(
            (contact - 2.0 - id.u2_m_s * 0.9 * arrival).abs() < 0.01,
            "{contact}"
        );
        assert_eq!(before.column.cells[399].gamma, he.gamma);
        assert_eq!(before.column.cells[400].gamma, air.gamma);
        // after the reflection at the closed end: p5
        let after = run(col, 1.1 * arrival, 0.9).unwrap();
        let p_end = *after.end_pa.last().unwrap();
        assert!(
            (p_end / id.p5_pa - 1.0).abs() < 0.005,
            "{p_end} vs p5 {}",
            id.p5_pa
        );
    }
}
