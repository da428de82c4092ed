//! The instrumented short stepped rod (seed Sec 5.2.2, Fig 5.3) as 1-D elastic waves with
//! the area change: the stress at the gauges' section for a pressure history on the loaded
//! face, and the rod's ring period; and a foam specimen glued to its face as the
//! finite-volume problem the models run ([`specimen_on_rod`]).
//!
//! The rod is 68.5 mm of aluminium (rho 2700 kg/m3, E 69 GPa, Sec 5.3.2), 44.5 mm in diameter
//! at the loaded face and 19.2 mm at the gauges, free to slide at the loaded end and fixed to
//! a heavy plate at the other. The seed does not say where the step is (Fig 5.3 is missing);
//! it gives the ring period instead: 64 us measured (Sec 5.3.3), 66.6 us from LS-DYNA, against
//! 54.2 us for a uniform fixed-free rod of the same length (4 L / c). In 1-D the wide head is
//! a mass on the narrow shank's spring and lengthens the period; [`Rod::seed`] takes the head
//! length that gives the measured 64 us (3.0 mm: 64.2 us;
//! 3.6 mm would give LS-DYNA's 66.6 us), a choice documented, not measured.
//!
//! Waves: a staggered grid, velocities at nodes and stresses at cell centres, each cell its
//! own area: `m_i dv_i/dt = sigma_(i-1) A_(i-1) - sigma_i A_i` (node masses from the half
//! cells on either side) and `d sigma_j / dt = E (v_j - v_(j+1)) / dx_j` (compression
//! positive, velocity toward the fixed end), the loaded node driven by `p(t) A_face`, the
//! fixed node held. Leapfrog in time (second order, stable for `c dt < dx`). Damping is
//! proportional to mass (`-2 zeta w_1 v`, semi-implicit): every mode decays at the rate of the
//! fundamental with damping ratio `zeta`, and a static load is carried without error. The
//! gauge reads the stress interpolated between the cell centres either side of it.

use crate::physics::fv::{Distal, Drive, Foam, Limiter, Problem, Scheme};
use crate::physics::load::Load;

/// One section of constant diameter.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Segment {
    pub length_m: f64,
    pub diameter_m: f64,
}

/// The stepped rod, loaded face first.
#[derive(Debug, Clone, PartialEq)]
pub struct Rod {
    pub segments: Vec<Segment>,
    pub e_pa: f64,
    pub rho_kg_m3: f64,
    /// Damping ratio of the fundamental.
    pub damping_ratio: f64,
    /// Distance of the gauges from the loaded face.
    pub gauge_x_m: f64,
}

/// Why a rod cannot be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    #[error("rod: {0}")]
    Geometry(String),
}

crate::error::always_bad_input!(GeometryError);

/// Cells per millimetre of rod (0.5 mm cells: the ring's 15.6 kHz has 500 cells per
/// wavelength, the grid's dispersion is far below the 1% the reduction resolves).
const CELLS_PER_MM: f64 = 2.0;

impl Rod {
    /// The seed's rod: 68.5 mm, 44.5 mm head of 3.0 mm, 19.2 mm shank, gauges at mid-length,
    /// 1.5% damping of the fundamental (the ring of Fig 5.11 dies over about ten periods).
    pub fn seed() -> Rod {
        Rod {
            segments: vec![
                Segment {
                    length_m: 3.0e-3,
                    diameter_m: 44.5e-3,
                },
                Segment {
                    length_m: 65.5e-3,
                    diameter_m: 19.2e-3,
                },
            ],
            e_pa: 69e9,
            rho_kg_m3: 2700.0,
            damping_ratio: 0.015,
            gauge_x_m: 68.5e-3 / 2.0,
        }
    }

    pub fn check(&self) -> Result<(), GeometryError> {
        let bad = |m: String| Err(GeometryError::Geometry(m));
        if self.segments.is_empty() {
            return bad("no segments".into());
        }
        for (k, s) in self.segments.iter().enumerate() {
            if !(s.length_m > 0.0 && s.diameter_m > 0.0 && s.length_m.is_finite()) {
                return bad(format!(
                    "segment {} needs a positive length and diameter",
                    k + 1
                ));
            }
        }
        if !(self.e_pa > 0.0 && self.rho_kg_m3 > 0.0 && self.e_pa.is_finite()) {
            return bad("E and rho must be positive".into());
        }
        if !(0.0..0.5).contains(&self.damping_ratio) {
            return bad(format!(
                "damping ratio {} is outside [0, 0.5)",
                self.damping_ratio
            ));
        }
        if !(self.gauge_x_m > 0.0 && self.gauge_x_m < self.length_m()) {
            return bad(format!(
                "the gauges at {} m are not inside the rod ({} m)",
                self.gauge_x_m,
                self.length_m()
            ));
        }
        Ok(())
    }

    pub fn length_m(&self) -> f64 {
        self.segments.iter().map(|s| s.length_m).sum()
    }

    /// The bar wave speed sqrt(E / rho).
    pub fn wave_speed(&self) -> f64 {
        (self.e_pa / self.rho_kg_m3).sqrt()
    }

    fn area(d: f64) -> f64 {
        0.25 * std::f64::consts::PI * d * d
    }

    pub fn face_area(&self) -> f64 {
        Self::area(self.segments[0].diameter_m)
    }

    /// Cross-section at a distance from the loaded face.
    pub fn area_at(&self, x: f64) -> f64 {
        let mut end = 0.0;
        for s in &self.segments {
            end += s.length_m;
            if x < end {
                return Self::area(s.diameter_m);
            }
        }
        Self::area(self.segments[self.segments.len() - 1].diameter_m)
    }

    /// Stress at the gauges per unit face pressure once the rod is in equilibrium:
    /// `A_face / A_gauge` (the force is the same through every section).
    pub fn static_gain(&self) -> f64 {
        self.face_area() / self.area_at(self.gauge_x_m)
    }

    /// The transit time of a wave from the loaded face to the gauges.
    pub fn gauge_delay_s(&self) -> f64 {
        self.gauge_x_m / self.wave_speed()
    }

    /// The fundamental period of the free-fixed rod: the lowest root of `u(L; k) = 0` for the
    /// transfer matrix of the sections (`u' = N / (E A)`, `N' = -E A k^2 u`, the loaded face
    /// free: `N(0) = 0`), found by a scan and bisection on the wavenumber.
    pub fn ring_period_s(&self) -> f64 {
        let end_u = |k: f64| {
            let (mut u, mut n) = (1.0f64, 0.0f64);
            for s in &self.segments {
                let ea = self.e_pa * Self::area(s.diameter_m);
                let (sn, cs) = (k * s.length_m).sin_cos();
                let u1 = u * cs + n * sn / (ea * k);
                let n1 = -ea * k * u * sn + n * cs;
                u = u1;
                n = n1;
            }
            u
        };
        let l = self.length_m();
        // the fundamental lies below the uniform rod's pi / (2 L) times the largest area
        // ratio's square root; scanning to 4 pi / L is more than enough
        let steps = 4000;
        let k_max = 4.0 * std::f64::consts::PI / l;
        let (mut a, mut fa) = (1e-9 * k_max, end_u(1e-9 * k_max));
        for i in 1..=steps {
            let b = k_max * i as f64 / steps as f64;
            let fb = end_u(b);
            if fa * fb <= 0.0 {
                let k = crate::numerics::optimize::bisect(end_u, a, b);
                return std::f64::consts::TAU / (k * self.wave_speed());
            }
            a = b;
            fa = fb;
        }
        // unreachable for a free-fixed rod (the first root is below pi / (2 L) * ratio)
        4.0 * l / self.wave_speed()
    }

    /// The stress at the gauges (Pa, compression positive) at each sample of `face_pa`, the
    /// pressure on the loaded face sampled every `dt` and held over each interval. The rod
    /// starts at rest.
    pub fn respond(&self, face_pa: &[f64], dt: f64) -> Result<Vec<f64>, GeometryError> {
        self.check()?;
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(GeometryError::Geometry(format!(
                "time step {dt} is not positive"
            )));
        }
        // cells: each segment its own spacing, boundaries on faces
        let mut dx = Vec::new();
        let mut area = Vec::new();
        for s in &self.segments {
            let n = ((s.length_m * 1e3 * CELLS_PER_MM).round() as usize).max(2);
            for _ in 0..n {
                dx.push(s.length_m / n as f64);
                area.push(Self::area(s.diameter_m));
            }
        }
        let nc = dx.len();
        let c = self.wave_speed();
        let dx_min = dx.iter().copied().fold(f64::INFINITY, f64::min);
        let sub = ((c * dt / (0.9 * dx_min)).ceil() as usize).max(1);
        let h = dt / sub as f64;
        // node masses (node 0 the loaded face, node nc the fixed end)
        let mut inv_m = vec![0.0; nc + 1];
        for (i, m) in inv_m.iter_mut().enumerate().take(nc) {
            let left = if i > 0 { area[i - 1] * dx[i - 1] } else { 0.0 };
            *m = 1.0 / (0.5 * self.rho_kg_m3 * (left + area[i] * dx[i]));
        }
        let e_over_dx: Vec<f64> = dx.iter().map(|d| self.e_pa / d).collect();
        let w1 = std::f64::consts::TAU / self.ring_period_s();
        let damp = self.damping_ratio * w1 * h; // half of 2 zeta w1 h
        let (da, db) = ((1.0 - damp) / (1.0 + damp), h / (1.0 + damp));
        // gauge interpolation between cell centres
        let mut centre = Vec::with_capacity(nc);
        let mut x = 0.0;
        for d in &dx {
            centre.push(x + 0.5 * d);
            x += d;
        }
        let j = centre
            .iter()
            .rposition(|&xc| xc <= self.gauge_x_m)
            .unwrap_or(0)
            .min(nc - 2);
        let f = ((self.gauge_x_m - centre[j]) / (centre[j + 1] - centre[j])).clamp(0.0, 1.0);
        let a_face = self.face_area();
        let mut v = vec![0.0f64; nc + 1];
        let mut s = vec![0.0f64; nc];
        let mut out = Vec::with_capacity(face_pa.len());
        for &p in face_pa {
            let force = p * a_face;
            for _ in 0..sub {
                // velocities (half step ahead of the stresses)
                v[0] = da * v[0] + db * inv_m[0] * (force - s[0] * area[0]);
                for i in 1..nc {
                    v[i] = da * v[i] + db * inv_m[i] * (s[i - 1] * area[i - 1] - s[i] * area[i]);
                }
                v[nc] = 0.0;
                for k in 0..nc {
                    s[k] += h * e_over_dx[k] * (v[k] - v[k + 1]);
                }
            }
            out.push(s[j] * (1.0 - f) + s[j + 1] * f);
        }
        Ok(out)
    }
}

/// The default cells of a specimen: one per millimetre, at least 60.
pub fn specimen_cells(length_m: f64) -> usize {
    ((length_m * 1e3).round() as usize).max(60)
}

/// A foam specimen of `length_m` glued to the rod's face (Sec 5.3) as the finite-volume bar
/// of Ch. 4: WAF with the Van Leer limiter at Courant 0.6, `cells` (default a cell per
/// millimetre, at least 60), under `load`, its distal end the rod's elastic impedance
/// (`rho c` of the aluminium: the foam's waves see the rod as an elastic half-space; the
/// rod's own ringing is [`Rod`]).
pub fn specimen_on_rod(
    foam: Foam,
    length_m: f64,
    cells: Option<usize>,
    load: Load,
    rod: &Rod,
    t_end: f64,
) -> Problem {
    Problem {
        foam,
        length_m,
        cells: cells.unwrap_or_else(|| specimen_cells(length_m)),
        cfl: 0.6,
        scheme: Scheme::Waf(Limiter::VanLeer),
        drive: Drive::Pressure(load),
        distal: Distal::Elastic {
            rho: rod.rho_kg_m3,
            c: rod.wave_speed(),
        },
        initial_stress: 0.0,
        t_end,
        profile_times: Vec::new(),
        xt_rows: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A uniform free-fixed rod rings at 4 L / c; the seed's 54.2 us for 68.5 mm at 5055 m/s.
    #[test]
    fn uniform_rod_rings_at_four_transits() {
        let rod = Rod {
            segments: vec![Segment {
                length_m: 68.5e-3,
                diameter_m: 19.2e-3,
            }],
            e_pa: 69e9,
            rho_kg_m3: 2700.0,
            damping_ratio: 0.0,
            gauge_x_m: 0.03,
        };
        let t = rod.ring_period_s();
        assert!((t / (4.0 * 68.5e-3 / rod.wave_speed()) - 1.0).abs() < 1e-9);
        assert!((t - 54.2e-6).abs() < 0.1e-6, "{t}");
    }

    /// The two-section rod against its closed frequency equation tan(k a) tan(k b) = A2/A1.
    #[test]
    fn stepped_rod_period_solves_the_frequency_equation() {
        let rod = Rod::seed();
        let t = rod.ring_period_s();
        let k = std::f64::consts::TAU / (t * rod.wave_speed());
        let (a, b) = (rod.segments[0].length_m, rod.segments[1].length_m);
        let ratio = (19.2f64 / 44.5).powi(2);
        assert!(((k * a).tan() * (k * b).tan() / ratio - 1.0).abs() < 1e-9);
        // the head chosen for the seed's measured 64 us
        assert!((t / 64e-6 - 1.0).abs() < 0.005, "{t}");
    }

    /// A slowly applied load is carried statically: the gauge stress is A_face / A_gauge
    /// times the face pressure (force through every section).
    #[test]
    fn static_equilibrium() {
        let rod = Rod::seed();
        let dt = 0.1e-6;
        let n = 40000;
        let ramp: Vec<f64> = (0..n)
            .map(|i| 1e6 * (i as f64 / 20000.0).min(1.0))
            .collect();
        let g = rod.respond(&ramp, dt).unwrap();
        let want = 1e6 * rod.static_gain();
        assert!(
            (g[n - 1] / want - 1.0).abs() < 2e-3,
            "{} vs {want}",
            g[n - 1]
        );
    }

    /// A step on the uniform rod without damping: the gauge at mid-length reads sigma after
    /// L/(2c), 2 sigma after the reflection from the fixed end, and the ring has period 4L/c.
    #[test]
    fn step_on_uniform_rod_doubles_after_the_fixed_end() {
        let rod = Rod {
            segments: vec![Segment {
                length_m: 0.1,
                diameter_m: 0.02,
            }],
            e_pa: 69e9,
            rho_kg_m3: 2700.0,
            damping_ratio: 0.0,
            gauge_x_m: 0.05,
        };
        let c = rod.wave_speed();
        let dt = 0.05e-6;
        let n = (2.0 * 0.1 / c / dt) as usize;
        let g = rod.respond(&vec![1e6; n], dt).unwrap();
        let at = |t: f64| g[(t / dt) as usize];
        let tr = 0.1 / c;
        assert!((at(0.25 * tr) / 1e6).abs() < 0.02);
        assert!((at(0.9 * tr) / 1e6 - 1.0).abs() < 0.03, "{}", at(0.9 * tr));
        assert!((at(1.9 * tr) / 2e6 - 1.0).abs() < 0.03, "{}", at(1.9 * tr));
    }
}
