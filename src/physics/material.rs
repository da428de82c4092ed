//! The foam's load envelope and its idealisations (seed Eq 4.1, Sec 4.2; Eqs 3.37, 5.2,
//! 5.4-5.7).
//!
//! Envelope (Eq 4.1, 1-D strain, compression positive):
//! `sigma = E eps` up to the initial critical strain eps_p0 (sigma_p0 = E eps_p0), then
//! `sigma = sigma_p0 - A E (1 - eps_p0)^-alpha + A E (1 - eps)^-alpha` (the seed's Eq 5.1
//! drops the first minus sign of the exponent; Eq 4.1 has it, and only it is continuous at
//! eps_p0). The current critical point (eps_p, sigma_p) is the furthest point reached on the
//! envelope; unloading and reloading below it run parallel to the elastic line,
//! `sigma = sigma_p + E (eps - eps_p)`, back onto the envelope at the critical point.
//! [`Foam`] is this law as the finite volumes evaluate it ([`Foam::constitute`]: a cell's
//! stress and critical point from its strain), with the constants of the wave relations.
//!
//! Beyond the seed, near densification: once the envelope at the critical point is stiffer
//! than the elastic line (tangent > E; for the foams of the library only past eps ~ 0.7),
//! unloading follows that tangent instead, [`Envelope::unloading_modulus`]. A densified foam
//! unloads at least as stiffly as it was last loaded (its cell walls are in contact), and the
//! seed's line of slope E from stresses hundreds of times sigma_p0 would give back strains of
//! order one, or more, for a small fraction of the stress. Below that point, which covers
//! every case of the seed, the rule is the seed's exactly.
//!
//! RPPL idealisation: sigma_0 = sigma_p0 unless given; eps_D given, or from the Ashby-Gibson
//! estimate eps_D = 1 - 1.4 rho_f / rho_s (Eq 3.37), with the solid density of a cement
//! paste from its water-cement ratio (Eq 5.2) when the solid is cement paste.

use super::rppl::Rppl;

/// The load envelope of Eq 4.1.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Envelope {
    /// Elastic modulus in 1-D strain (Pa).
    pub e_pa: f64,
    pub a: f64,
    pub alpha: f64,
    pub eps_p0: f64,
}

/// The envelope of the seed's Fig 4.1 (aluminium foam, 351 kg/m^3): the material of the
/// Sec 4.5 test cases (the library's `al-foam-351`).
pub const FIG_4_1: Envelope = Envelope {
    e_pa: 9e7,
    a: 0.0294,
    alpha: 1.5,
    eps_p0: 0.024,
};

/// A current critical point (eps_p, sigma_p).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CriticalPoint {
    pub eps: f64,
    pub sigma: f64,
}

impl Envelope {
    pub fn sigma_p0(&self) -> f64 {
        self.e_pa * self.eps_p0
    }
    fn offset(&self) -> f64 {
        self.sigma_p0() - self.a * self.e_pa * (1.0 - self.eps_p0).powf(-self.alpha)
    }
    /// Stress on the envelope at strain eps (< 1).
    pub fn stress(&self, eps: f64) -> f64 {
        if eps <= self.eps_p0 {
            self.e_pa * eps
        } else {
            self.offset() + self.a * self.e_pa * (1.0 - eps).powf(-self.alpha)
        }
    }
    /// Slope of the envelope at eps (Eq 5.5 at eps_p0).
    pub fn tangent(&self, eps: f64) -> f64 {
        if eps <= self.eps_p0 {
            self.e_pa
        } else {
            self.a * self.e_pa * self.alpha * (1.0 - eps).powf(-self.alpha - 1.0)
        }
    }
    /// Strain on the envelope at stress sigma (the inverse; sigma >= 0 gives eps in [0, 1)).
    pub fn strain(&self, sigma: f64) -> f64 {
        if sigma <= self.sigma_p0() {
            sigma / self.e_pa
        } else {
            let x = (sigma - self.offset()) / (self.a * self.e_pa);
            1.0 - x.powf(-1.0 / self.alpha)
        }
    }
    /// The initial critical point.
    pub fn initial_point(&self) -> CriticalPoint {
        CriticalPoint {
            eps: self.eps_p0,
            sigma: self.sigma_p0(),
        }
    }
    /// Stress at eps given the current critical point: on the unloading-reloading line below
    /// it, on the envelope beyond it.
    pub fn stress_with(&self, cp: CriticalPoint, eps: f64) -> f64 {
        if eps > cp.eps {
            self.stress(eps)
        } else {
            cp.sigma + self.unloading_modulus(cp) * (eps - cp.eps)
        }
    }
    /// Slope of the unloading-reloading line from the critical point: E (Eq 4.1), or the
    /// envelope's tangent there when that is stiffer (see the module notes).
    pub fn unloading_modulus(&self, cp: CriticalPoint) -> f64 {
        if cp.eps <= self.eps_p0 {
            self.e_pa
        } else {
            self.e_pa.max(self.tangent(cp.eps))
        }
    }
    /// The critical point after reaching eps.
    pub fn advance(&self, cp: CriticalPoint, eps: f64) -> CriticalPoint {
        if eps > cp.eps {
            CriticalPoint {
                eps,
                sigma: self.stress(eps),
            }
        } else {
            cp
        }
    }
}

/// A least-squares fit of the envelope to a quasi-static curve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct EnvelopeFit {
    pub envelope: Envelope,
    /// Root-mean-square residual (Pa).
    pub rms_pa: f64,
    /// ||residual|| / ||stress||.
    pub residual_rel: f64,
}

/// Fit E, A, alpha and eps_p0 of Eq 4.1 to (strain, stress) points, compression positive,
/// strains in [0, 1). For fixed (eps_p0, alpha) the envelope is linear in E and A E
/// (sigma = E min(eps, eps_p0) + A E [(1 - eps)^-alpha - (1 - eps_p0)^-alpha]^+), solved in
/// closed form; (eps_p0, alpha) come from a grid then Nelder-Mead. This is how Table 5.1
/// was made. None with fewer than 6 points or no point beyond the elastic part.
pub fn fit_envelope(strain: &[f64], stress: &[f64]) -> Option<EnvelopeFit> {
    let n = strain.len();
    if n < 6 || stress.len() != n || strain.iter().any(|&e| !(0.0..1.0).contains(&e)) {
        return None;
    }
    let emax = strain.iter().copied().fold(0.0, f64::max);
    let linear = |eps_p0: f64, alpha: f64| -> (f64, f64, f64) {
        // normal equations for (E, B = A E)
        let (mut s11, mut s12, mut s22, mut r1, mut r2, mut ss) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let base = (1.0 - eps_p0).powf(-alpha);
        for (&e, &y) in strain.iter().zip(stress) {
            let g1 = e.min(eps_p0);
            let g2 = if e > eps_p0 {
                (1.0 - e).powf(-alpha) - base
            } else {
                0.0
            };
            s11 += g1 * g1;
            s12 += g1 * g2;
            s22 += g2 * g2;
            r1 += g1 * y;
            r2 += g2 * y;
            ss += y * y;
        }
        let det = s11 * s22 - s12 * s12;
        if det.abs() <= 1e-300 * s11.max(1.0) * s22.max(1.0) {
            return (0.0, 0.0, f64::INFINITY);
        }
        let e = (r1 * s22 - r2 * s12) / det;
        let b = (s11 * r2 - s12 * r1) / det;
        let sse = ss - e * r1 - b * r2;
        (e, b, sse.max(0.0))
    };
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for i in 1..=30 {
        let eps_p0 = emax * 0.4 * (i as f64 / 30.0).powi(2);
        for j in 0..=20 {
            let alpha = 0.2 * (30.0f64).powf(j as f64 / 20.0); // 0.2 .. 6
            let (e, b, sse) = linear(eps_p0, alpha);
            if e > 0.0 && b > 0.0 && sse < best.0 {
                best = (sse, eps_p0, alpha);
            }
        }
    }
    if !best.0.is_finite() {
        return None;
    }
    let objective = |v: [f64; 2]| {
        let (eps_p0, alpha) = (v[0], v[1].exp());
        if !(eps_p0 > 0.0 && eps_p0 < emax) {
            return f64::INFINITY;
        }
        let (e, b, sse) = linear(eps_p0, alpha);
        if e > 0.0 && b > 0.0 {
            sse
        } else {
            f64::INFINITY
        }
    };
    let (v, sse) = crate::numerics::optimize::nelder_mead_2d(
        objective,
        [best.1, best.2.ln()],
        [0.1 * best.1, 0.05],
        1e-14,
        2000,
    );
    let (eps_p0, alpha) = (v[0], v[1].exp());
    let (e, b, _) = linear(eps_p0, alpha);
    let ss: f64 = stress.iter().map(|y| y * y).sum();
    Some(EnvelopeFit {
        envelope: Envelope {
            e_pa: e,
            a: b / e,
            alpha,
            eps_p0,
        },
        rms_pa: (sse / n as f64).sqrt(),
        residual_rel: (sse / ss).sqrt(),
    })
}

/// How the densification strain is known.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum DensificationSource {
    Given,
    AshbyGibson { solid_density_kg_m3: f64 },
}

/// The Ashby-Gibson estimate of the densification strain (Eq 3.37).
pub fn ashby_gibson_eps_d(rho_f: f64, rho_s: f64) -> f64 {
    1.0 - 1.4 * rho_f / rho_s
}

/// The density of a cement paste from its water-cement ratio and the cement's specific
/// gravity (Eq 5.2), in kg/m^3.
pub fn cement_paste_density(w_c: f64, cement_specific_gravity: f64) -> f64 {
    1000.0 * (1.0 + w_c) / (1.0 / cement_specific_gravity + w_c)
}

// The constitutive law of the foam as the finite volumes use it (Eq 4.1 with unloading and
// reloading along the unloading line, Sec 4.2); its Riemann problem is in
// `physics::fv::riemann`.

/// The foam as the finite volumes need it: the envelope of Eq 4.1 and the density, with
/// the constants of the wave relations computed once; its stress-strain law with unloading
/// ([`Foam::constitute`]). The wave relations of its Riemann problem are in
/// [`crate::physics::fv::riemann`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foam {
    pub env: Envelope,
    pub rho0: f64,
    /// E in 1-D strain.
    pub e: f64,
    /// Elastic impedance rho0 a_E.
    pub z: f64,
    /// Linear wave speed a_E (Eq 4.5).
    pub a_e: f64,
    offset: f64,
    ae: f64,
    inv_alpha: f64,
    /// The elastic line's [`Unloading`] (every critical point's below the envelope's knee,
    /// and wherever the envelope is no stiffer than E).
    elastic: Unloading,
    /// What the foam and its bond to the substrate hold in tension ([`Tension`]); none set,
    /// any (the seed's model).
    pub tension: Tension,
}

/// The unloading line of a critical point (Eq 4.1's unloading branch): its modulus E_u,
/// impedance Z_u = sqrt(E_u rho0), their reciprocals and its wave speed Z_u / rho0. The
/// finite volumes' Riemann problems divide by these at every interface of every step; a
/// cell's line changes only when its critical point moves, so they are computed then, once
/// (issue 51: the reciprocals move the runs' figures by round-off, ~1e-16 relative).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unloading {
    /// E_u (Pa).
    pub e: f64,
    /// Z_u = sqrt(E_u rho0) (Pa s/m).
    pub z: f64,
    /// 1 / E_u.
    pub inv_e: f64,
    /// 1 / Z_u.
    pub inv_z: f64,
    /// The linear wave's speed Z_u / rho0 (m/s).
    pub c: f64,
}

impl Unloading {
    /// The line of modulus `e` and impedance `z` in a foam of density `rho0`.
    #[inline]
    pub fn new(e: f64, z: f64, rho0: f64) -> Unloading {
        Unloading {
            e,
            z,
            inv_e: 1.0 / e,
            inv_z: 1.0 / z,
            c: z / rho0,
        }
    }
}

/// What a foam bar can pull with before it breaks (issue 29; beyond the seed, whose Eq 4.1
/// says nothing of tension and whose finite volumes carry any).
///
/// A brittle cut-off, as a crushed, glued cementitious specimen behaves: an interface
/// between two cells (or the bar's glued distal end) whose stress would go below minus its
/// strength breaks; from then on it carries no tension, only compression on contact, and a
/// gap opens while its two sides move apart. No cohesive softening is modelled: the strain
/// energy released at the break leaves as release waves (it stays in the budget's kinetic
/// and elastic terms), none is spent on fracture.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Tension {
    /// The intact foam's tensile strength (Pa, > 0); infinite: it never breaks.
    pub strength_pa: f64,
    /// A cell whose permanent strain (eps_p - sigma_p / E_u) is past this holds no tension:
    /// its cell walls are crushed to a powder held together by nothing.
    pub crushed_strain: f64,
    /// The bond of the distal end to the substrate (the glue, Pa); `None`: as strong as the
    /// foam. The joint breaks at the weaker of the two.
    pub bond_pa: Option<f64>,
}

impl Tension {
    /// Any tension, never a break: the seed's model, and the finite volumes' default.
    pub const UNLIMITED: Tension = Tension {
        strength_pa: f64::INFINITY,
        crushed_strain: f64::INFINITY,
        bond_pa: None,
    };

    /// Whether anything can break (else the solver takes the seed's path, unchanged).
    pub fn limited(&self) -> bool {
        self.strength_pa.is_finite() || self.bond_pa.is_some_and(f64::is_finite)
    }

    /// What a cell of permanent strain `eps_perm` holds in tension (Pa, >= 0).
    #[inline]
    pub fn cell_strength(&self, eps_perm: f64) -> f64 {
        if eps_perm > self.crushed_strain {
            0.0
        } else {
            self.strength_pa
        }
    }

    /// The distal joint's strength next to a cell that holds `cell` (Pa, >= 0).
    #[inline]
    pub fn bond_strength(&self, cell: f64) -> f64 {
        self.bond_pa.map_or(cell, |b| b.min(cell))
    }

    /// This tension with what a run asks to change ([`TensionOverride`]), checked.
    pub fn with(self, o: &TensionOverride) -> Result<Tension, crate::physics::Setting> {
        let t = Tension {
            strength_pa: o.strength_pa.unwrap_or(self.strength_pa),
            crushed_strain: o.crushed_strain.unwrap_or(self.crushed_strain),
            bond_pa: o.bond_pa.or(self.bond_pa),
        };
        t.check()?;
        Ok(t)
    }

    /// Refuse strengths that are not positive numbers (infinite is allowed: no limit) and a
    /// crushed strain outside (0, 1] (infinite: never crushed).
    pub fn check(&self) -> Result<(), crate::physics::Setting> {
        let bad = |what, got: f64| crate::physics::Setting {
            what,
            expected: "a positive stress in Pa (or none)",
            got: got.to_string(),
        };
        if self.strength_pa.is_nan() || self.strength_pa <= 0.0 {
            return Err(bad("the tensile strength", self.strength_pa));
        }
        if let Some(b) = self.bond_pa {
            if b.is_nan() || b <= 0.0 {
                return Err(bad("the bond strength", b));
            }
        }
        let c = self.crushed_strain;
        if !(c > 0.0 && (c <= 1.0 || c == f64::INFINITY)) {
            return Err(crate::physics::Setting {
                what: "the crushed strain",
                expected: "a strain in (0, 1]",
                got: self.crushed_strain.to_string(),
            });
        }
        Ok(())
    }
}

/// What a run asks to change in a material's [`Tension`] (the command line's
/// `--tensile-strength`, `--crushed-strain`, `--bond` and the Python keywords); `None`: the
/// material's own. A strength of infinity asks for the seed's model (any tension).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TensionOverride {
    pub strength_pa: Option<f64>,
    pub crushed_strain: Option<f64>,
    pub bond_pa: Option<f64>,
}

/// Why a foam cannot be modelled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FoamError {
    #[error("the envelope needs E > 0, A > 0, alpha > 0 and 0 < eps_p0 < 1 (got E = {e} Pa, A = {a}, alpha = {alpha}, eps_p0 = {eps_p0})")]
    Envelope {
        e: f64,
        a: f64,
        alpha: f64,
        eps_p0: f64,
    },
    #[error("the density must be positive (got {0} kg/m^3)")]
    Density(f64),
    #[error("no load envelope (Eq 4.1: e_pa, a, alpha, eps_p0); the finite-volume model needs one (`blastlab material fit` makes it from a quasi-static curve)")]
    NoEnvelope,
}

crate::error::always_bad_input!(FoamError);

impl Foam {
    pub fn new(env: Envelope, rho0: f64) -> Result<Foam, FoamError> {
        let ok = env.e_pa.is_finite()
            && env.e_pa > 0.0
            && env.a.is_finite()
            && env.a > 0.0
            && env.alpha.is_finite()
            && env.alpha > 0.0
            && env.eps_p0 > 0.0
            && env.eps_p0 < 1.0;
        if !ok {
            return Err(FoamError::Envelope {
                e: env.e_pa,
                a: env.a,
                alpha: env.alpha,
                eps_p0: env.eps_p0,
            });
        }
        if !(rho0.is_finite() && rho0 > 0.0) {
            return Err(FoamError::Density(rho0));
        }
        let ae = env.a * env.e_pa;
        let z = (env.e_pa * rho0).sqrt();
        Ok(Foam {
            env,
            rho0,
            e: env.e_pa,
            z,
            elastic: Unloading::new(env.e_pa, z, rho0),
            a_e: (env.e_pa / rho0).sqrt(),
            offset: env.sigma_p0() - ae * (1.0 - env.eps_p0).powf(-env.alpha),
            ae,
            inv_alpha: 1.0 / env.alpha,
            tension: Tension::UNLIMITED,
        })
    }

    /// The same foam breaking in tension as `tension` says.
    pub fn with_tension(self, tension: Tension) -> Foam {
        Foam { tension, ..self }
    }

    pub fn sigma_p0(&self) -> f64 {
        self.env.sigma_p0()
    }

    /// Strain on the concave branch of the envelope at stress sigma > sigma_p0 (the inverse
    /// of Eq 4.1); always below 1.
    #[inline]
    pub fn envelope_strain(&self, sigma: f64) -> f64 {
        let x = (sigma - self.offset) / self.ae;
        let e = 1.0 - x.powf(-self.inv_alpha);
        // round-off may give exactly 1 for absurd stresses; stay inside the model
        e.min(1.0 - f64::EPSILON)
    }

    /// Tangent of the envelope at (eps, sigma) on the concave branch: alpha (sigma -
    /// offset) / (1 - eps), with no power evaluated.
    #[inline]
    pub(crate) fn envelope_tangent(&self, eps: f64, sigma: f64) -> f64 {
        self.env.alpha * (sigma - self.offset) / (1.0 - eps)
    }

    /// Stress on the envelope at eps beyond eps_p0.
    #[inline]
    pub(crate) fn envelope_stress(&self, eps: f64) -> f64 {
        self.offset + self.ae * (1.0 - eps).powf(-self.env.alpha)
    }

    /// The unloading modulus at a critical point and its impedance: E, or the envelope's
    /// tangent when stiffer ([`Envelope::unloading_modulus`], computed here from the stress
    /// without a power).
    #[inline]
    pub fn unloading(&self, cp: CriticalPoint) -> (f64, f64) {
        let u = self.unloading_line(cp);
        (u.e, u.z)
    }

    /// The whole [`Unloading`] line of a critical point ([`Foam::unloading`] with its
    /// reciprocals and wave speed): the elastic line's, computed once with the foam, unless
    /// the envelope is stiffer there.
    #[inline]
    pub fn unloading_line(&self, cp: CriticalPoint) -> Unloading {
        if cp.eps <= self.env.eps_p0 {
            return self.elastic;
        }
        let t = self.envelope_tangent(cp.eps, cp.sigma);
        if t > self.e {
            Unloading::new(t, (t * self.rho0).sqrt(), self.rho0)
        } else {
            self.elastic
        }
    }

    /// The stress and critical point of a cell after its strain becomes eps (Eq 4.1 with
    /// unloading and reloading along the unloading line), given the unloading modulus `e_u`
    /// of the current critical point.
    #[inline]
    pub fn constitute(&self, cp: CriticalPoint, e_u: f64, eps: f64) -> (f64, CriticalPoint) {
        if eps > cp.eps {
            let s = self.envelope_stress(eps);
            (s, CriticalPoint { eps, sigma: s })
        } else {
            (cp.sigma + e_u * (eps - cp.eps), cp)
        }
    }
}

/// The relative standard uncertainties of a material's parameters (issue 52): what the lab
/// knows of its specimens' scatter, each as a fraction of the nominal value (`0.05` is 5%).
/// A parameter not stated does not vary. Each draw of [`Material::drawn`] takes a stated
/// parameter as `nominal (1 + u_rel z)` with `z` standard normal (a draw that leaves the
/// parameter's range is redrawn: [`crate::physics::ensemble::deviates`]), the parameters
/// independent (no covariance is stated by the seed's Table 5.1).
///
/// The parameters derived from others follow their draws: `sigma0` from a drawn envelope
/// (sigma_p0 = E eps_p0) and `eps_d` from a drawn density (Ashby-Gibson, Eq 3.37), unless
/// they carry their own uncertainty.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spread {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rho_kg_m3: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma0_pa: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eps_d: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub e_pa: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub a: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eps_p0: Option<f64>,
}

impl Spread {
    /// The stated parameters (a zero uncertainty is not one), in a fixed order: the order of
    /// the deviates [`Material::drawn`] takes.
    pub fn parameters(&self) -> Vec<(&'static str, f64)> {
        [
            ("rho_kg_m3", self.rho_kg_m3),
            ("sigma0_pa", self.sigma0_pa),
            ("eps_d", self.eps_d),
            ("e_pa", self.e_pa),
            ("a", self.a),
            ("alpha", self.alpha),
            ("eps_p0", self.eps_p0),
        ]
        .into_iter()
        .filter_map(|(k, u)| u.filter(|u| *u != 0.0).map(|u| (k, u)))
        .collect()
    }

    pub fn is_empty(&self) -> bool {
        self.parameters().is_empty()
    }

    /// Why the spread cannot be used, if it cannot: each uncertainty finite, in [0, 0.5)
    /// (past half the nominal value a normal draw is no model of a scatter), and
    /// the envelope's only with an envelope.
    pub fn check(&self, has_envelope: bool) -> Result<(), String> {
        for (k, u) in self.parameters() {
            if !(u.is_finite() && (0.0..0.5).contains(&u)) {
                return Err(format!(
                    "uncertainty.{k} = {u}: expected a relative standard uncertainty in [0, 0.5)"
                ));
            }
            if !has_envelope && matches!(k, "e_pa" | "a" | "alpha" | "eps_p0") {
                return Err(format!("uncertainty.{k}: the material has no envelope"));
            }
        }
        Ok(())
    }
}

/// A foam: density, envelope (when measured), RPPL idealisation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Material {
    pub name: String,
    pub rho_kg_m3: f64,
    pub envelope: Option<Envelope>,
    pub rppl: Rppl,
    pub eps_d_source: DensificationSource,
    /// What it holds in tension in the finite volumes ([`Tension`]; the library's values and
    /// where they come from are in `pipelines/materials.toml`); [`Tension::UNLIMITED`] when
    /// the material does not say (the seed's model).
    pub tension: Tension,
    /// Its parameters' scatter ([`Spread`]); empty when the material does not state one.
    #[serde(skip_serializing_if = "Spread::is_empty")]
    pub spread: Spread,
    /// Whether the RPPL's sigma0 is the envelope's sigma_p0 (it follows a drawn envelope)
    /// rather than given.
    #[serde(skip)]
    pub sigma0_from_envelope: bool,
}

impl Material {
    /// The material drawn at the deviates `z` (one per [`Spread::parameters`], in order):
    /// each stated parameter at `nominal (1 + u_rel z)`, the derived ones following; None
    /// where the draw leaves a parameter's range (a density or modulus not positive, a
    /// strain not between 0 and 1), for the ensemble to draw again.
    pub fn drawn(&self, z: &[f64]) -> Option<Material> {
        let mut m = self.clone();
        let mut env = self.envelope;
        let mut sigma0 = None;
        let mut eps_d = None;
        for ((k, u), z) in self.spread.parameters().into_iter().zip(z) {
            let f = 1.0 + u * z;
            match (k, env.as_mut()) {
                ("rho_kg_m3", _) => m.rho_kg_m3 *= f,
                ("sigma0_pa", _) => sigma0 = Some(self.rppl.sigma0 * f),
                ("eps_d", _) => eps_d = Some(self.rppl.eps_d * f),
                ("e_pa", Some(e)) => e.e_pa *= f,
                ("a", Some(e)) => e.a *= f,
                ("alpha", Some(e)) => e.alpha *= f,
                ("eps_p0", Some(e)) => e.eps_p0 *= f,
                _ => {}
            }
        }
        if let Some(e) = env {
            let ok = e.e_pa > 0.0 && e.a > 0.0 && e.alpha > 0.0 && e.eps_p0 > 0.0 && e.eps_p0 < 1.0;
            if !ok {
                return None;
            }
        }
        m.envelope = env;
        m.rppl.rho = m.rho_kg_m3;
        m.rppl.sigma0 = match (sigma0, env) {
            (Some(s), _) => s,
            (None, Some(e)) if self.sigma0_from_envelope => e.sigma_p0(),
            _ => self.rppl.sigma0,
        };
        m.rppl.eps_d = match (eps_d, self.eps_d_source) {
            (Some(d), _) => d,
            (
                None,
                DensificationSource::AshbyGibson {
                    solid_density_kg_m3,
                },
            ) => ashby_gibson_eps_d(m.rho_kg_m3, solid_density_kg_m3),
            (None, DensificationSource::Given) => self.rppl.eps_d,
        };
        m.rppl.check().ok()?;
        Some(m)
    }

    /// The foam the finite volumes run: its envelope and density, breaking in tension as the
    /// material says.
    pub fn fv_foam(&self) -> Result<Foam, FoamError> {
        let env = self.envelope.ok_or(FoamError::NoEnvelope)?;
        Ok(Foam::new(env, self.rho_kg_m3)?.with_tension(self.tension))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fig41() -> Envelope {
        FIG_4_1
    }

    #[test]
    fn envelope_is_continuous_and_invertible() {
        let env = fig41();
        assert!((env.sigma_p0() - 2.16e6).abs() < 1e-6);
        assert!((env.stress(env.eps_p0 + 1e-12) - env.sigma_p0()).abs() < 1e-3);
        for &e in &[0.001, 0.024, 0.1, 0.5, 0.9, 0.999] {
            let s = env.stress(e);
            assert!((env.strain(s) - e).abs() < 1e-12 * (1.0 + e), "{e}");
            let h = 1e-7 * (1.0 - e);
            let num = (env.stress(e + h) - env.stress(e - h)) / (2.0 * h);
            if e != env.eps_p0 {
                assert!((num / env.tangent(e) - 1.0).abs() < 1e-5, "{e}");
            }
        }
    }

    #[test]
    fn unloading_and_reloading_parallel_to_the_elastic_line() {
        let env = fig41();
        let cp = env.advance(env.initial_point(), 0.3);
        assert_eq!(cp.sigma, env.stress(0.3));
        // unload by 0.01 of strain: stress drops by E * 0.01
        assert!((env.stress_with(cp, 0.29) - (cp.sigma - 9e7 * 0.01)).abs() < 1e-6);
        // reloading past the critical point rejoins the envelope
        assert_eq!(env.stress_with(cp, 0.31), env.stress(0.31));
        assert_eq!(env.advance(cp, 0.2), cp);
    }

    #[test]
    fn fit_recovers_a_known_envelope() {
        use crate::numerics::rng::SplitMix64;
        let truth = Envelope {
            e_pa: 24e6,
            a: 1.0 / 350.0,
            alpha: 2.9,
            eps_p0: 0.016,
        };
        // a quasi-static test sampled to 75% strain, 0.5% noise on the stress
        let mut rng = SplitMix64::new(4);
        let strain: Vec<f64> = (0..400).map(|k| 0.75 * k as f64 / 399.0).collect();
        let stress: Vec<f64> = strain
            .iter()
            .map(|&e| truth.stress(e) * (1.0 + 0.005 * rng.normal()))
            .collect();
        let f = fit_envelope(&strain, &stress).unwrap();
        let env = f.envelope;
        assert!((env.e_pa / truth.e_pa - 1.0).abs() < 0.03, "{env:?}");
        assert!((env.eps_p0 / truth.eps_p0 - 1.0).abs() < 0.03, "{env:?}");
        assert!((env.alpha / truth.alpha - 1.0).abs() < 0.03, "{env:?}");
        assert!((env.a / truth.a - 1.0).abs() < 0.10, "{env:?}");
        assert!(f.residual_rel < 0.01, "{}", f.residual_rel);
        // noise-free data are fitted to round-off
        let exact: Vec<f64> = strain.iter().map(|&e| truth.stress(e)).collect();
        let g = fit_envelope(&strain, &exact).unwrap();
        assert!(g.residual_rel < 1e-6, "{}", g.residual_rel);
        assert!(fit_envelope(&strain[..4], &exact[..4]).is_none());
    }

    #[test]
    fn densification_estimates() {
        // Sec 5.5: rho_s = 1800 kg/m3 for w/c = 0.55 and cement 3.2; eps_D 0.70 and 0.63
        let rs = cement_paste_density(0.55, 3.2);
        assert!((rs - 1800.0).abs() < 5.0, "{rs}");
        assert!((ashby_gibson_eps_d(384.0, rs) - 0.70).abs() < 0.005);
        assert!((ashby_gibson_eps_d(480.0, rs) - 0.63).abs() < 0.005);
        // Sec 3.6 aluminium foams on rho_s = 2700: 0.922 and 0.819
        assert!((ashby_gibson_eps_d(150.0, 2700.0) - 0.922).abs() < 0.0005);
        assert!((ashby_gibson_eps_d(350.0, 2700.0) - 0.819).abs() < 0.0005);
    }
}
