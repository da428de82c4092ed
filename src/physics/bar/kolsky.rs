//! The Kolsky relations (Kolsky 1949; Gray 2000, ASM Handbook vol 8): the specimen's stress,
//! strain and strain rate from the strains of the three waves at its two faces, and the
//! balance of the forces on those faces.
//!
//! With `eps_i`, `eps_r`, `eps_t` the incident, reflected and transmitted strains at the
//! faces (compression positive, on one time grid), the faces move at
//! `v1 = c_i (eps_i - eps_r)` and `v2 = c_t eps_t`, and carry the forces
//! `F1 = (E A)_i (eps_i + eps_r)` and `F2 = (E A)_t eps_t`. For a specimen of initial length
//! `L0` and area `A_s`:
//!
//! - **three-wave** (the mean of both faces): `sigma = (F1 + F2) / (2 A_s)`,
//!   `rate = (v1 - v2) / L0`;
//! - **two-wave** (the front face: incident and reflected): `sigma = F1 / A_s`,
//!   `rate = (v1 - v2) / L0`;
//! - **one-wave** (the back face, the classic Kolsky analysis for soft specimens):
//!   `sigma = F2 / A_s`, and the rate from the reflected and transmitted waves with the faces'
//!   forces taken equal (`eps_i = (E A)_t / (E A)_i eps_t - eps_r`), which for identical bars
//!   is the familiar `rate = -2 c0 eps_r / L0`.
//!
//! The strain is the rate's integral (trapezoidal, from zero at the window's start). True
//! strain is `-ln(1 - eps)` (compression positive); true stress is `sigma (1 - eps)`, the
//! volume-preserving relation of a metal in plastic flow (for a crushable foam, whose plastic
//! Poisson ratio is near zero, the section does not grow and the engineering stress is the
//! true one: use the engineering curve for foams).

use super::Bar;

/// Which faces the specimen's stress is taken from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    OneWave,
    TwoWave,
    ThreeWave,
}

impl Method {
    pub fn parse(s: &str) -> Option<Method> {
        match s {
            "one-wave" | "1-wave" | "one" | "1" => Some(Method::OneWave),
            "two-wave" | "2-wave" | "two" | "2" => Some(Method::TwoWave),
            "three-wave" | "3-wave" | "three" | "3" => Some(Method::ThreeWave),
            _ => None,
        }
    }
    pub fn as_str(self) -> &'static str {
        match self {
            Method::OneWave => "one-wave",
            Method::TwoWave => "two-wave",
            Method::ThreeWave => "three-wave",
        }
    }
}

/// The specimen's initial size.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Specimen {
    pub length_m: f64,
    pub diameter_m: f64,
}

impl Specimen {
    pub fn area(&self) -> f64 {
        0.25 * std::f64::consts::PI * self.diameter_m * self.diameter_m
    }
}

/// The three waves at the specimen's faces, on one grid of step `dt` (s).
#[derive(Debug, Clone, Copy)]
pub struct FaceWaves<'a> {
    pub incident: &'a [f64],
    pub reflected: &'a [f64],
    pub transmitted: &'a [f64],
    pub dt: f64,
}

/// The specimen's curve by one method, with both faces' forces.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Curve {
    pub method: Method,
    /// Engineering strain rate (1/s).
    pub strain_rate: Vec<f64>,
    /// Engineering strain.
    pub strain: Vec<f64>,
    /// Engineering stress (Pa).
    pub stress: Vec<f64>,
    pub true_strain: Vec<f64>,
    pub true_stress: Vec<f64>,
    /// Force on the front (incident) face (N).
    pub front_force: Vec<f64>,
    /// Force on the back (transmitted) face (N).
    pub back_force: Vec<f64>,
}

/// The specimen's curve from its face waves (module notes).
pub fn curve(
    waves: FaceWaves,
    incident_bar: &Bar,
    transmitted_bar: &Bar,
    specimen: Specimen,
    method: Method,
) -> Curve {
    let n = waves
        .incident
        .len()
        .min(waves.reflected.len())
        .min(waves.transmitted.len());
    let (ci, ct) = (incident_bar.wave_speed(), transmitted_bar.wave_speed());
    let (ki, kt) = (incident_bar.stiffness(), transmitted_bar.stiffness());
    let a_s = specimen.area();
    let l0 = specimen.length_m;
    let mut out = Curve {
        method,
        strain_rate: Vec::with_capacity(n),
        strain: Vec::with_capacity(n),
        stress: Vec::with_capacity(n),
        true_strain: Vec::with_capacity(n),
        true_stress: Vec::with_capacity(n),
        front_force: Vec::with_capacity(n),
        back_force: Vec::with_capacity(n),
    };
    let mut strain = 0.0;
    let mut last_rate = 0.0;
    for j in 0..n {
        let (ei, er, et) = (waves.incident[j], waves.reflected[j], waves.transmitted[j]);
        let f1 = ki * (ei + er);
        let f2 = kt * et;
        let v2 = ct * et;
        let (stress, rate) = match method {
            Method::ThreeWave => (0.5 * (f1 + f2) / a_s, (ci * (ei - er) - v2) / l0),
            Method::TwoWave => (f1 / a_s, (ci * (ei - er) - v2) / l0),
            Method::OneWave => (f2 / a_s, (ci * (kt / ki * et - 2.0 * er) - v2) / l0),
        };
        if j > 0 {
            strain += 0.5 * (rate + last_rate) * waves.dt;
        }
        last_rate = rate;
        out.strain_rate.push(rate);
        out.strain.push(strain);
        out.stress.push(stress);
        out.true_strain.push(true_strain(strain));
        out.true_stress.push(stress * (1.0 - strain));
        out.front_force.push(f1);
        out.back_force.push(f2);
    }
    out
}

/// True strain `-ln(1 - eps)` of an engineering strain (compression positive; a strain at or
/// past 1 has none: NaN).
pub fn true_strain(eps: f64) -> f64 {
    if eps < 1.0 {
        -(-eps).ln_1p()
    } else {
        f64::NAN
    }
}

/// The standard tolerance of force balance: `|R| <= 5%`.
pub const BALANCE_TOLERANCE: f64 = 0.05;

/// Forces below this share of their largest sum are not judged for balance (at the pulse's
/// foot and tail, the ratio of two small numbers says nothing).
pub const BALANCE_FLOOR: f64 = 0.1;

/// The faces' balance over time, `R = 2 (F1 - F2) / (F1 + F2)` (NaN where the forces are
/// below [`BALANCE_FLOOR`] of their largest sum), and the longest stretch within `tolerance`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Balance {
    pub ratio: Vec<f64>,
    pub tolerance: f64,
    /// The longest run of samples with `|R| <= tolerance`: first and last index.
    pub window: Option<(usize, usize)>,
    /// Share of the loaded samples (those judged) that are within tolerance.
    pub share_within: f64,
}

/// The balance of [`Curve::front_force`] and [`Curve::back_force`].
pub fn balance(front: &[f64], back: &[f64], tolerance: f64) -> Balance {
    let n = front.len().min(back.len());
    let largest = (0..n)
        .map(|j| (front[j] + back[j]).abs())
        .fold(0.0, f64::max);
    let floor = BALANCE_FLOOR * largest;
    let mut ratio = Vec::with_capacity(n);
    let (mut judged, mut within) = (0usize, 0usize);
    let mut best: Option<(usize, usize)> = None;
    let mut run: Option<usize> = None;
    for j in 0..n {
        let sum = front[j] + back[j];
        let r = if sum.abs() > floor && largest > 0.0 {
            2.0 * (front[j] - back[j]) / sum
        } else {
            f64::NAN
        };
        ratio.push(r);
        if r.is_finite() {
            judged += 1;
        }
        if r.is_finite() && r.abs() <= tolerance {
            within += 1;
            let start = *run.get_or_insert(j);
            if best.is_none_or(|(a, b)| j - start > b - a) {
                best = Some((start, j));
            }
        } else {
            run = None;
        }
    }
    Balance {
        ratio,
        tolerance,
        window: best,
        share_within: if judged > 0 {
            within as f64 / judged as f64
        } else {
            0.0
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel() -> Bar {
        Bar {
            e_pa: 200e9,
            rho_kg_m3: 7850.0,
            diameter_m: 0.02,
            poisson: Some(0.29),
        }
    }

    /// A massless specimen in equilibrium between identical bars (`eps_i + eps_r = eps_t`):
    /// the three methods agree, and the one-wave rate is `-2 c0 eps_r / L0`.
    #[test]
    fn the_methods_agree_in_equilibrium() {
        let bar = steel();
        let n = 200;
        let ei: Vec<f64> = (0..n).map(|j| 1e-3 * (j as f64 / 50.0).min(1.0)).collect();
        let et: Vec<f64> = ei.iter().map(|e| 0.1 * e).collect();
        let er: Vec<f64> = ei.iter().zip(&et).map(|(i, t)| t - i).collect();
        let w = FaceWaves {
            incident: &ei,
            reflected: &er,
            transmitted: &et,
            dt: 1e-6,
        };
        let sp = Specimen {
            length_m: 0.01,
            diameter_m: 0.015,
        };
        let c = [Method::OneWave, Method::TwoWave, Method::ThreeWave]
            .map(|m| curve(w, &bar, &bar, sp, m));
        let c0 = bar.wave_speed();
        for j in 0..n {
            let stress = bar.stiffness() * et[j] / sp.area();
            let rate = -2.0 * c0 * er[j] / 0.01;
            for k in &c {
                assert!((k.stress[j] - stress).abs() <= 1e-9 * stress.abs().max(1.0));
                assert!((k.strain_rate[j] - rate).abs() <= 1e-9 * rate.abs().max(1.0));
            }
        }
        // the strain is the rate's integral: a ramp then a constant rate
        let exact = |t: f64| {
            let r = 2.0 * c0 * 0.9e-3 / 0.01;
            let t1 = 50e-6;
            if t < t1 {
                0.5 * r * t * t / t1
            } else {
                0.5 * r * t1 + r * (t - t1)
            }
        };
        let last = c[2].strain[n - 1];
        assert!((last - exact(199e-6)).abs() < 1e-9, "{last}");
        assert!((c[2].true_strain[n - 1] + (1.0 - last).ln()).abs() < 1e-12);
        let b = balance(&c[2].front_force, &c[2].back_force, BALANCE_TOLERANCE);
        let (a, z) = b.window.unwrap();
        assert!((5..=6).contains(&a) && z == n - 1, "{a} {z}");
        assert!((b.share_within - 1.0).abs() < 1e-12);
    }

    /// Unbalanced faces: `R = 2 (F1 - F2) / (F1 + F2)` exactly.
    #[test]
    fn the_balance_ratio() {
        let f1 = [0.0, 10.0, 10.0, 10.0, 10.0];
        let f2 = [0.0, 5.0, 9.8, 10.0, 9.0];
        let b = balance(&f1, &f2, 0.05);
        assert!(b.ratio[0].is_nan());
        assert!((b.ratio[1] - 2.0 * 5.0 / 15.0).abs() < 1e-12);
        assert!((b.ratio[4] - 2.0 / 19.0).abs() < 1e-12);
        assert_eq!(b.window, Some((2, 3)));
        assert!((b.share_within - 0.5).abs() < 1e-12);
    }
}
