//! A store for finite-volume runs, the costly part of a comparison: a run's result kept under
//! the content key of everything it was computed from (the load's numbers, the foam, the
//! length, the cells, the rod, the samples it runs on, the blastlab version), so a rerun
//! with the same inputs takes it back instead of running again, and a run whose inputs
//! changed in any bit is made anew. What a stored run holds is only the solver's output; every
//! figure derived from it is computed again by the same code as on a fresh run, so a cached
//! comparison cannot differ from a computed one.
//!
//! The store itself (files under `.blastlab-cache/`) is the pipeline's (its `store`
//! module, a layer above); here are the trait, the keys and the byte encoding, which
//! does no I/O. A stored value that does not decode (truncated, another version's layout)
//! is treated as absent and recomputed, never trusted.

use super::FvField;
use crate::physics::fv::solver::Separation;
use crate::physics::fv::Foam;
use crate::physics::load::Load;
use crate::physics::rod::Rod;
use crate::provenance::ContentKey;

/// Where finite-volume runs are kept between invocations.
pub trait RunCache: Send + Sync + std::fmt::Debug {
    /// The bytes stored under `key`, if any.
    fn get(&self, key: &str) -> Option<Vec<u8>>;
    /// Keep `bytes` under `key` (a failure to keep is not an error: the run was made).
    fn put(&self, key: &str, bytes: &[u8]);
}

/// An optional shared [`RunCache`] in settings (a [`crate::hook::Hook`]: it never changes a
/// result, only whether a run is made again).
pub type RunCacheRef = crate::hook::Hook<dyn RunCache>;

impl RunCacheRef {
    /// The value under `key` decoded by `decode`, or computed by `make` (and kept).
    pub fn get_or<T, E>(
        &self,
        key: impl FnOnce() -> String,
        decode: impl FnOnce(&[u8]) -> Option<T>,
        encode: impl FnOnce(&T) -> Vec<u8>,
        make: impl FnOnce() -> Result<T, E>,
    ) -> Result<T, E> {
        let Some(store) = &self.0 else {
            return make();
        };
        let key = key();
        if let Some(v) = store.get(&key).as_deref().and_then(decode) {
            return Ok(v);
        }
        let v = make()?;
        store.put(&key, &encode(&v));
        Ok(v)
    }
}

/// The key parts of a load.
pub fn key_load(k: &mut ContentKey, load: &Load) {
    match load {
        Load::Step { p } => k.text("step").f64(*p),
        Load::Steps { t, p } => k.text("steps").f64s(t).f64s(p),
        Load::Triangle { p0, t0 } => k.text("triangle").f64(*p0).f64(*t0),
        Load::Exponential { p0, t0 } => k.text("exponential").f64(*p0).f64(*t0),
        Load::Friedlander { p, td, b } => k.text("friedlander").f64(*p).f64(*td).f64(*b),
        // cum is derived from t and p
        Load::Sampled { t, p, .. } => k.text("sampled").f64s(t).f64s(p),
    };
}

/// The key parts of a foam and a rod.
/// The scheme, in a key only when it is not the comparison's own (so the keys kept before
/// the scheme could change stay what they were).
pub fn key_scheme(k: &mut ContentKey, scheme: crate::physics::fv::Scheme) {
    if scheme != super::SEED_SCHEME {
        k.text("scheme").text(&format!("{scheme:?}"));
    }
}

pub fn key_foam_rod(k: &mut ContentKey, foam: &Foam, rod: &Rod) {
    let e = foam.env;
    k.f64(e.e_pa)
        .f64(e.a)
        .f64(e.alpha)
        .f64(e.eps_p0)
        .f64(foam.rho0);
    // what the foam holds in tension (issue 29): a part of the key only where it can break,
    // so the keys of the seed's model, kept before, stay what they were
    let t = foam.tension;
    if t.limited() {
        k.text("tension")
            .f64(t.strength_pa)
            .f64(t.crushed_strain)
            .u64(t.bond_pa.is_some() as u64)
            .f64(t.bond_pa.unwrap_or(0.0));
    }
    k.u64(rod.segments.len() as u64);
    for s in &rod.segments {
        k.text(&format!("{s:?}"));
    }
    k.f64(rod.e_pa)
        .f64(rod.rho_kg_m3)
        .f64(rod.damping_ratio)
        .f64(rod.gauge_x_m);
}

/// Bytes of a run: little-endian u64 counts and f64 values, in a fixed order.
#[derive(Default)]
pub struct Writer(pub Vec<u8>);

impl Writer {
    pub fn u64(&mut self, x: u64) -> &mut Self {
        self.0.extend_from_slice(&x.to_le_bytes());
        self
    }
    pub fn f64(&mut self, x: f64) -> &mut Self {
        self.u64(x.to_bits())
    }
    pub fn f64s(&mut self, x: &[f64]) -> &mut Self {
        self.u64(x.len() as u64);
        self.0.reserve(8 * x.len());
        for v in x {
            self.0.extend_from_slice(&v.to_le_bytes());
        }
        self
    }
    pub fn f32s(&mut self, x: &[f32]) -> &mut Self {
        self.u64(x.len() as u64);
        self.0.reserve(4 * x.len());
        for v in x {
            self.0.extend_from_slice(&v.to_le_bytes());
        }
        self
    }
    /// A count and the bytes.
    pub fn bytes(&mut self, x: &[u8]) -> &mut Self {
        self.u64(x.len() as u64);
        self.0.extend_from_slice(x);
        self
    }
    pub fn text(&mut self, x: &str) -> &mut Self {
        self.bytes(x.as_bytes())
    }
}

/// Reading what [`Writer`] wrote; None past the end or on a count beyond the bytes left.
pub struct Reader<'a>(pub &'a [u8]);

impl Reader<'_> {
    pub fn u64(&mut self) -> Option<u64> {
        let (head, rest) = self.0.split_first_chunk::<8>()?;
        self.0 = rest;
        Some(u64::from_le_bytes(*head))
    }
    pub fn f64(&mut self) -> Option<f64> {
        self.u64().map(f64::from_bits)
    }
    /// `n` items of `size` bytes, after their count.
    fn items(&mut self, size: usize) -> Option<&[u8]> {
        let n = usize::try_from(self.u64()?).ok()?;
        let bytes = n.checked_mul(size)?;
        if bytes > self.0.len() {
            return None;
        }
        let (head, rest) = self.0.split_at(bytes);
        self.0 = rest;
        Some(head)
    }
    pub fn f64s(&mut self) -> Option<Vec<f64>> {
        Some(
            self.items(8)?
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
                .collect(),
        )
    }
    pub fn f32s(&mut self) -> Option<Vec<f32>> {
        Some(
            self.items(4)?
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes(c.try_into().unwrap_or([0; 4])))
                .collect(),
        )
    }
    pub fn bytes(&mut self) -> Option<&[u8]> {
        self.items(1)
    }
    pub fn text(&mut self) -> Option<String> {
        String::from_utf8(self.bytes()?.to_vec()).ok()
    }
    /// Everything was read.
    pub fn done(&self) -> bool {
        self.0.is_empty()
    }
}

/// A finite-volume history on a record's samples with its cells and fields.
pub type History = (Vec<f64>, usize, Option<FvField>);

pub fn encode_history((x, cells, field): &History) -> Vec<u8> {
    let mut w = Writer::default();
    w.u64(*cells as u64).f64s(x);
    write_field(&mut w, field.as_ref());
    w.0
}

/// A finite-volume run's fields, after a flag (0: none).
pub fn write_field(w: &mut Writer, field: Option<&FvField>) {
    match field {
        None => {
            w.u64(0);
        }
        Some(f) => {
            w.u64(1)
                .f64s(&f.t_s)
                .f64s(&f.x_m)
                .u64(f.sigma_pa.len() as u64);
            for r in &f.sigma_pa {
                w.f64s(r);
            }
            w.u64(f.eps.len() as u64);
            for r in &f.eps {
                w.f64s(r);
            }
            w.f64s(&f.cell_x_m).f64s(&f.permanent_strain);
            // each opening as five numbers: place, distal (1) or not (0), opened, closed
            // (NaN: still open), widest gap
            let flat: Vec<f64> = f
                .openings
                .iter()
                .flat_map(|s| {
                    [
                        s.x_m,
                        if s.distal { 1.0 } else { 0.0 },
                        s.opened_s,
                        s.closed_s.unwrap_or(f64::NAN),
                        s.max_gap_m,
                    ]
                })
                .collect();
            w.f64s(&flat);
        }
    }
}

pub fn decode_history(b: &[u8]) -> Option<History> {
    let mut r = Reader(b);
    let cells = usize::try_from(r.u64()?).ok()?;
    let x = r.f64s()?;
    let field = read_field(&mut r)?;
    r.done().then_some((x, cells, field))
}

/// What [`write_field`] wrote (None: not a field).
pub fn read_field(r: &mut Reader) -> Option<Option<FvField>> {
    match r.u64()? {
        0 => Some(None),
        1 => {
            let t_s = r.f64s()?;
            let x_m = r.f64s()?;
            let rows = |r: &mut Reader| -> Option<Vec<Vec<f64>>> {
                let n = usize::try_from(r.u64()?).ok()?;
                (0..n.min(1 << 20)).map(|_| r.f64s()).collect()
            };
            let sigma_pa = rows(r)?;
            let eps = rows(r)?;
            let cell_x_m = r.f64s()?;
            let permanent_strain = r.f64s()?;
            let flat = r.f64s()?;
            if flat.len() % 5 != 0 {
                return None;
            }
            let openings = flat
                .chunks_exact(5)
                .map(|o| Separation {
                    x_m: o[0],
                    distal: o[1] == 1.0,
                    opened_s: o[2],
                    closed_s: (!o[3].is_nan()).then_some(o[3]),
                    max_gap_m: o[4],
                })
                .collect();
            Some(Some(FvField {
                t_s,
                x_m,
                sigma_pa,
                eps,
                cell_x_m,
                permanent_strain,
                openings,
            }))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;
    use std::sync::{Arc, Mutex};

    #[derive(Debug, Default)]
    struct Mem(Mutex<HashMap<String, Vec<u8>>>);
    impl RunCache for Mem {
        fn get(&self, key: &str) -> Option<Vec<u8>> {
            self.0.lock().ok()?.get(key).cloned()
        }
        fn put(&self, key: &str, bytes: &[u8]) {
            if let Ok(mut m) = self.0.lock() {
                m.insert(key.to_string(), bytes.to_vec());
            }
        }
    }

    /// A foam that can break is another run than the same foam that cannot; the seed's
    /// foam keeps its key.
    #[test]
    fn the_key_tells_a_foam_that_cannot_pull() {
        let (_, foam) = crate::lab::materials::fv_foam("cement-384").unwrap();
        let rod = crate::physics::rod::Rod::seed();
        let key = |f: &Foam| {
            let mut k = ContentKey::new("t");
            key_foam_rod(&mut k, f, &rod);
            k.finish()
        };
        let t = crate::physics::material::Tension {
            strength_pa: 80e3,
            crushed_strain: 0.05,
            bond_pa: None,
        };
        let plain = key(&foam.with_tension(crate::physics::material::Tension::UNLIMITED));
        // the library's cement foam breaks (at 0.15 sigma_p0): not the seed's run
        assert!(key(&foam) != plain);
        let a = key(&foam.with_tension(t));
        let b = key(&foam.with_tension(crate::physics::material::Tension {
            bond_pa: Some(50e3),
            ..t
        }));
        assert!(plain != a && a != b && plain != b);
    }

    fn history() -> History {
        let field = FvField {
            t_s: vec![0.0, 1e-5],
            x_m: vec![0.0, 0.01, 0.02],
            sigma_pa: vec![vec![1.0, f64::NAN, -0.0], vec![3.0, 4.0, 5.0]],
            eps: vec![vec![0.1, 0.2, 0.3], vec![0.4, 0.5, 0.6]],
            cell_x_m: vec![0.005, 0.015],
            permanent_strain: vec![0.01, 0.0],
            openings: vec![
                Separation {
                    x_m: 0.02,
                    distal: true,
                    opened_s: 1.5e-3,
                    closed_s: Some(2.5e-3),
                    max_gap_m: 1e-4,
                },
                Separation {
                    x_m: 0.01,
                    distal: false,
                    opened_s: 1.7e-3,
                    closed_s: None,
                    max_gap_m: 3e-6,
                },
            ],
        };
        (vec![0.0, 1.5e5, f64::MIN_POSITIVE, 2.0], 100, Some(field))
    }

    /// Every bit comes back (NaN and -0 included); a truncated or padded value is refused.
    #[test]
    fn histories_round_trip_bit_for_bit_and_damage_is_refused() {
        let h = history();
        let b = encode_history(&h);
        let back = decode_history(&b).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back.0), bits(&h.0));
        let (f, g) = (back.2.unwrap(), h.2.clone().unwrap());
        assert_eq!(bits(&f.sigma_pa[0]), bits(&g.sigma_pa[0]));
        assert_eq!(f.permanent_strain, g.permanent_strain);
        assert_eq!(f.openings, g.openings);
        for cut in [1, 7, 8, b.len() - 1] {
            assert!(decode_history(&b[..b.len() - cut]).is_none(), "cut {cut}");
        }
        let mut padded = b.clone();
        padded.push(0);
        assert!(decode_history(&padded).is_none());
        assert!(decode_history(&encode_history(&(vec![], 3, None))).is_some());
    }

    /// A stored value is taken back without running; one that does not decode is run again
    /// and replaced; without a store every call runs.
    #[test]
    fn the_cache_serves_stored_runs_and_replaces_damaged_ones() {
        let store = Arc::new(Mem::default());
        let cache = RunCacheRef::new(store.clone());
        let runs = std::cell::Cell::new(0);
        let make = || -> Result<History, ()> {
            runs.set(runs.get() + 1);
            Ok(history())
        };
        let get = |c: &RunCacheRef| {
            c.get_or(|| "k".to_string(), decode_history, encode_history, make)
                .unwrap()
        };
        get(&cache);
        get(&cache);
        assert_eq!(runs.get(), 1);
        store.put("k", b"garbage");
        let h = get(&cache);
        assert_eq!((runs.get(), h.1), (2, 100));
        get(&cache);
        assert_eq!(runs.get(), 2, "the damaged entry was replaced");
        get(&RunCacheRef::none());
        assert_eq!(runs.get(), 3);
    }
}
