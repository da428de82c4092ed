//! What a comparison is asked ([`ModelSettings`]: which models, their cells, scheme and
//! limits) and how it can fail ([`CompareError`]).

use super::RunCacheRef;
use crate::physics::fv::{FvError, Limiter, Scheme};
use crate::physics::rppl::RpplError;
use serde::Serialize;

/// The length factors of the finite-volume sweep around the nominal length.
pub const SWEEP: [f64; 4] = [0.8, 0.9, 1.1, 1.2];
/// The finite-volume bar's cells unless set: the seed's "100 cells and CFL = 0.6 were
/// typically used in all the numerical simulations" (Sec 5.5.1).
pub const SEED_CELLS: usize = 100;

/// How many cells the finite volumes take: a number, or `auto[:TOL]` (successive refinement
/// to a relative tolerance, default 1%), as `--cells` and the Python `cells=` give it.
/// The comparison's default is [`DEFAULT_CELLS`], `auto`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum FvCells {
    Fixed(usize),
    Auto(f64),
}

/// Why a `--cells` text is not one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cells {got:?}: expected {expected}")]
pub struct FvCellsError {
    pub got: String,
    pub expected: &'static str,
}

impl FvCells {
    /// `N` (10 to 20000), `auto` or `auto:TOL` (TOL a fraction in (0, 0.5), e.g. `0.5%`).
    pub fn parse(text: &str) -> Result<FvCells, FvCellsError> {
        let t = text.trim();
        let err = |expected| FvCellsError {
            got: text.to_string(),
            expected,
        };
        if let Some(rest) = t.strip_prefix("auto") {
            return match rest.strip_prefix(':') {
                None if rest.is_empty() => Ok(FvCells::Auto(DEFAULT_TOLERANCE)),
                Some(tol) => crate::units::parse_quantity(tol, crate::units::DIMENSIONLESS)
                    .ok()
                    .filter(|x| *x > 0.0 && *x < 0.5)
                    .map(FvCells::Auto)
                    .ok_or(err("auto:TOL with a tolerance in (0, 50%), e.g. auto:1%")),
                None => Err(err("a number of cells or auto[:TOL]")),
            };
        }
        t.parse::<usize>()
            .ok()
            .filter(|n| (10..=20000).contains(n))
            .map(FvCells::Fixed)
            .ok_or(err("10 to 20000 cells, or auto[:TOL] (e.g. auto:0.5%)"))
    }

    /// These cells in `m` (the comparison's runs).
    pub fn apply(self, m: &mut ModelSettings) {
        m.cells = self;
    }
}

/// The comparison's scheme: WAF with the van Leer limiter (Sec 4.3, Sec 5.5.1).
pub const SEED_SCHEME: Scheme = Scheme::Waf(Limiter::VanLeer);

/// The comparison's cells unless set: `auto` at 1% (issue 27). BENCHMARKS.md's
/// work-precision study of the bundled campaign: the seed's 100 cells hold the plateau to
/// 0.31% but miss 1% on an enhanced shot's peak (2.7% on F480-L115, 1.5% on F384-L230-mid)
/// and the arrival by 22 us; `--cells 100` is the seed's setup.
pub const DEFAULT_TOLERANCE: f64 = 0.01;
pub const DEFAULT_CELLS: FvCells = FvCells::Auto(DEFAULT_TOLERANCE);

/// Where `--cells auto` starts and how far it may double (BENCHMARKS.md's work-precision
/// study: 1600 cells hold the campaign's peaks to 0.12%).
pub const AUTO_START: usize = 25;
pub const AUTO_MAX: usize = 3200;

/// Why a comparison cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    #[error("the RPPL model: {0}")]
    Rppl(#[from] RpplError),
    #[error("the finite-volume model at L = {:.1} mm: {source}", length_m * 1e3)]
    Fv {
        length_m: f64,
        #[source]
        source: FvError,
    },
    #[error("material {material}: {source}")]
    Material {
        material: String,
        #[source]
        source: Box<crate::physics::material::FoamError>,
    },
    #[error("the applied pressure starts after the record's end")]
    NoLoad,
}

impl crate::error::Blame for CompareError {
    /// The finite volumes as their own error says (a stalled run is not bad input, a run
    /// refused for its size or a setting is); everything else is the shot or its foam.
    fn is_bad_input(&self) -> bool {
        match self {
            CompareError::Fv { source, .. } => source.is_bad_input(),
            CompareError::Rppl(_) | CompareError::Material { .. } | CompareError::NoLoad => true,
        }
    }
}

/// Which models, with what numerics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelSettings {
    pub rppl: bool,
    pub fv: bool,
    /// Cells of the finite-volume bar: a number at every length of the sweep, or chosen
    /// (`auto[:TOL]`, the default [`DEFAULT_CELLS`]): from [`AUTO_START`] cells, doubled
    /// until the nominal run's plateau, peak and arrival change by at most TOL (relative)
    /// over a doubling (at most [`AUTO_MAX`]); the sweep runs at the cells chosen, the
    /// campaign's L_cr bisection is refined from half of them.
    pub cells: FvCells,
    /// The scheme of every finite-volume run: WAF with the van Leer limiter, the seed's
    /// (Sec 4.3; set otherwise only by the work-precision study, examples/work_precision.rs).
    #[serde(skip)]
    pub scheme: Scheme,
    /// Length factors of the finite-volume sweep (empty: none).
    pub sweep: Vec<f64>,
    /// Rows of the nominal run's x-t field kept for the report (0: none, the default).
    pub xt_rows: usize,
    /// Where finite-volume runs are kept between invocations (none: every run is made).
    #[serde(skip)]
    pub cache: RunCacheRef,
    /// The most work and memory one shot's finite volumes may take, as a whole
    /// (`--max-work`, `--max-memory`; estimated and admitted before the first run).
    #[serde(skip)]
    pub limits: crate::physics::work::Limits,
    /// The work of every run made with these settings so far, when a total is kept (a
    /// campaign keeps one: its shots and searches together within `limits`); each run
    /// charges its estimate before it starts, a run from the cache nothing.
    #[serde(skip)]
    pub tally: crate::physics::work::Tally,
}

impl Default for ModelSettings {
    fn default() -> Self {
        ModelSettings {
            rppl: true,
            fv: true,
            cells: DEFAULT_CELLS,
            scheme: SEED_SCHEME,
            sweep: SWEEP.to_vec(),
            xt_rows: 0,
            cache: RunCacheRef::default(),
            limits: crate::physics::work::Limits::default(),
            tally: crate::physics::work::Tally::default(),
        }
    }
}

impl ModelSettings {
    pub fn none() -> Self {
        ModelSettings {
            rppl: false,
            fv: false,
            cells: DEFAULT_CELLS,
            scheme: SEED_SCHEME,
            sweep: Vec::new(),
            xt_rows: 0,
            cache: RunCacheRef::default(),
            limits: crate::physics::work::Limits::default(),
            tally: crate::physics::work::Tally::default(),
        }
    }
    pub fn any(&self) -> bool {
        self.rppl || self.fv
    }

    /// The models named (any of `rppl` and `fv`; `none` names neither), with the finite
    /// volumes' sweep of lengths ([`SWEEP`]) when `fv` is named and `sweep` asked for.
    pub fn named<'a>(
        names: impl IntoIterator<Item = &'a str>,
        sweep: bool,
    ) -> Result<Self, UnknownModel> {
        let mut m = ModelSettings::none();
        for name in names {
            match name {
                "none" => {}
                "rppl" => m.rppl = true,
                "fv" => m.fv = true,
                other => return Err(UnknownModel(other.to_string())),
            }
        }
        if m.fv && sweep {
            m.sweep = SWEEP.to_vec();
        }
        Ok(m)
    }
}

/// A model name [`ModelSettings::named`] does not know.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown model {0:?}")]
pub struct UnknownModel(pub String);

crate::error::always_bad_input!(FvCellsError, UnknownModel);
