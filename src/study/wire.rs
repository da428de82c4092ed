//! A study and a run as bytes that travel: what a cluster's worker needs to make one run
//! (the study's threats, lengths, substrate, model and the foam to draw), whole in itself, so
//! a worker needs neither the study file nor the material files it names. The encoding is
//! the run cache's ([`crate::compare::store::Writer`]): every number to the bit.

use super::spec::{Case, Model, Study};
use crate::compare::store::{Reader, Writer};
use crate::physics::design::Structure;
use crate::physics::load::Load;
use crate::physics::material::{DensificationSource, Envelope, Material, Spread, Tension};
use std::path::PathBuf;

const MAGIC: &str = "blastlab-study-1";

fn opt(w: &mut Writer, v: Option<f64>) {
    w.u64(u64::from(v.is_some())).f64(v.unwrap_or(0.0));
}

fn read_opt(r: &mut Reader) -> Option<Option<f64>> {
    let some = r.u64()?;
    let v = r.f64()?;
    Some((some == 1).then_some(v))
}

fn load(w: &mut Writer, l: &Load) {
    match l {
        Load::Triangle { p0, t0 } => w.u64(0).f64(*p0).f64(*t0),
        Load::Friedlander { p, td, b } => w.u64(1).f64(*p).f64(*td).f64(*b),
        // a study's threats are reflected pulses or triangles ([`super::spec`])
        _ => w.u64(9),
    };
}

fn read_load(r: &mut Reader) -> Option<Load> {
    match r.u64()? {
        0 => Some(Load::Triangle {
            p0: r.f64()?,
            t0: r.f64()?,
        }),
        1 => Some(Load::Friedlander {
            p: r.f64()?,
            td: r.f64()?,
            b: r.f64()?,
        }),
        _ => None,
    }
}

fn material(w: &mut Writer, m: &Material) {
    w.text(&m.name).f64(m.rho_kg_m3);
    match m.envelope {
        Some(e) => w.u64(1).f64(e.e_pa).f64(e.a).f64(e.alpha).f64(e.eps_p0),
        None => w.u64(0),
    };
    w.f64(m.rppl.rho).f64(m.rppl.sigma0).f64(m.rppl.eps_d);
    match m.eps_d_source {
        DensificationSource::Given => w.u64(0),
        DensificationSource::AshbyGibson {
            solid_density_kg_m3,
        } => w.u64(1).f64(solid_density_kg_m3),
    };
    w.f64(m.tension.strength_pa).f64(m.tension.crushed_strain);
    opt(w, m.tension.bond_pa);
    let s = m.spread;
    for v in [
        s.rho_kg_m3,
        s.sigma0_pa,
        s.eps_d,
        s.e_pa,
        s.a,
        s.alpha,
        s.eps_p0,
    ] {
        opt(w, v);
    }
    w.u64(u64::from(m.sigma0_from_envelope));
}

fn read_material(r: &mut Reader) -> Option<Material> {
    let name = r.text()?;
    let rho_kg_m3 = r.f64()?;
    let envelope = match r.u64()? {
        1 => Some(Envelope {
            e_pa: r.f64()?,
            a: r.f64()?,
            alpha: r.f64()?,
            eps_p0: r.f64()?,
        }),
        _ => None,
    };
    let rppl = crate::physics::rppl::Rppl {
        rho: r.f64()?,
        sigma0: r.f64()?,
        eps_d: r.f64()?,
    };
    let eps_d_source = match r.u64()? {
        1 => DensificationSource::AshbyGibson {
            solid_density_kg_m3: r.f64()?,
        },
        _ => DensificationSource::Given,
    };
    let tension = Tension {
        strength_pa: r.f64()?,
        crushed_strain: r.f64()?,
        bond_pa: read_opt(r)?,
    };
    let spread = Spread {
        rho_kg_m3: read_opt(r)?,
        sigma0_pa: read_opt(r)?,
        eps_d: read_opt(r)?,
        e_pa: read_opt(r)?,
        a: read_opt(r)?,
        alpha: read_opt(r)?,
        eps_p0: read_opt(r)?,
    };
    let sigma0_from_envelope = r.u64()? == 1;
    Some(Material {
        name,
        rho_kg_m3,
        envelope,
        rppl,
        eps_d_source,
        tension,
        spread,
        sigma0_from_envelope,
    })
}

/// The study as bytes.
pub fn encode_study(s: &Study) -> Vec<u8> {
    let mut w = Writer::default();
    w.text(MAGIC)
        .text(&s.file.to_string_lossy())
        .u64(match s.model {
            Model::Rppl => 0,
            Model::Fv => 1,
        })
        .f64s(&s.lengths_m)
        .f64(s.k_sigma)
        .u64(s.cells as u64)
        .u64(s.seed)
        .u64(s.max_draws as u64)
        .f64(s.max_cell_updates)
        .u64(s.threats.len() as u64);
    for c in &s.threats {
        w.text(&c.name).f64(c.peak_pa).f64(c.impulse_pa_s);
        load(&mut w, &c.load);
    }
    w.u64(s.foams.len() as u64);
    for m in &s.foams {
        material(&mut w, m);
    }
    match &s.substrate {
        Some(st) => {
            w.u64(1).f64(st.k).f64(st.m).f64(st.yc);
            opt(&mut w, st.sigma_as);
        }
        None => {
            w.u64(0);
        }
    }
    w.0
}

/// The study back from [`encode_study`]'s bytes (None when they are not a whole study).
pub fn decode_study(b: &[u8]) -> Option<Study> {
    let mut r = Reader(b);
    if r.text()? != MAGIC {
        return None;
    }
    let file = PathBuf::from(r.text()?);
    let model = match r.u64()? {
        0 => Model::Rppl,
        1 => Model::Fv,
        _ => return None,
    };
    let lengths_m = r.f64s()?;
    let k_sigma = r.f64()?;
    let cells = r.u64()? as usize;
    let seed = r.u64()?;
    let max_draws = r.u64()? as usize;
    let max_cell_updates = r.f64()?;
    let n = r.u64()? as usize;
    let mut threats = Vec::with_capacity(n.min(super::spec::MAX_THREATS));
    for _ in 0..n {
        threats.push(Case {
            name: r.text()?,
            peak_pa: r.f64()?,
            impulse_pa_s: r.f64()?,
            load: read_load(&mut r)?,
        });
    }
    let n = r.u64()? as usize;
    let mut foams = Vec::with_capacity(n.min(super::spec::MAX_FOAMS));
    for _ in 0..n {
        foams.push(read_material(&mut r)?);
    }
    let substrate = match r.u64()? {
        1 => Some(Structure {
            k: r.f64()?,
            m: r.f64()?,
            yc: r.f64()?,
            sigma_as: read_opt(&mut r)?,
        }),
        _ => None,
    };
    r.done().then_some(Study {
        file,
        model,
        lengths_m,
        k_sigma,
        cells,
        seed,
        max_draws,
        max_cell_updates,
        threats,
        foams,
        substrate,
    })
}
