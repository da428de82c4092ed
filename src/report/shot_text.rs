//! A reduced shot as text: what `blastlab reduce` prints (the CLI prints this and nothing of
//! its own), the same values as the JSON and the shot's report page.

#![warn(missing_docs)]

use super::page::pct;
use crate::reduce::ShotReduction;

/// Megapascals to four digits with the unit, or "-".
fn mpa(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{:.4} MPa", x / 1e6))
}

/// The reduction as a person reads it: what `blastlab reduce` prints for each shot (the
/// JSON of `--json` and the report's shot page give the same values).
pub fn text(r: &ShotReduction) -> String {
    let mut out = String::new();
    setup(&mut out, r);
    applied(&mut out, r);
    transmitted(&mut out, r);
    if let Some(b) = &r.uncertainty {
        out.push_str(&crate::reduce::uncertainty::text(b));
    }
    models(&mut out, r);
    direct(&mut out, r);
    instruments(&mut out, r);
    out
}

/// The shot, its calibration, filter window and specimen.
fn setup(out: &mut String, r: &ShotReduction) {
    say!(out, "{} ({})", r.shot_id, r.kind);
    say!(
        out,
        "  calibration  {:.5e} Pa/V{} ({})",
        r.calibration.factor_pa_per_v,
        r.calibration
            .uncertainty_rel
            .map_or(String::new(), |u| format!(" +- {:.2}%", 100.0 * u)),
        r.calibration.source
    );
    say!(
        out,
        "  window       {:.2} us ({}); ring {}",
        r.filter_window_s * 1e6,
        r.window_source,
        r.ring_period_s
            .map_or("-".into(), |p| format!("{:.2} us", p * 1e6))
    );
    if let Some(s) = &r.specimen {
        say!(
            out,
            "  specimen     {} ({:.0} kg/m3), L = {:.1} mm",
            s.material,
            s.density_kg_m3,
            s.length_m * 1e3
        );
    }
}

/// The applied pressure and its Friedlander fit.
fn applied(out: &mut String, r: &ShotReduction) {
    if let Some(a) = &r.applied {
        say!(out,
            "  applied      arrival {:.3} ms, peak {} (raw max {}), impulse {:.1} Pa.s over {:.3} ms",
            a.arrival_s * 1e3,
            mpa(Some(a.peak_pa)),
            mpa(Some(a.raw_max_pa)),
            a.impulse_pa_s,
            a.positive_duration_s * 1e3
        );
        if let Some(f) = &a.friedlander {
            say!(
                out,
                "  Friedlander  peak {}, Td {:.3} ms, b {:.3}, impulse {:.1} Pa.s, residual {:.1}%",
                mpa(Some(f.peak_pa)),
                f.duration_s * 1e3,
                f.decay,
                f.impulse_pa_s,
                100.0 * f.residual_rel
            );
        }
    }
}

/// The transmitted stress, the impulse ratio and the threat it is set against.
fn transmitted(out: &mut String, r: &ShotReduction) {
    if let Some(t) = &r.transmitted {
        let u = t.uncertainty_rel.map_or(String::new(), |u| {
            format!(" (+- {:.2}% from the calibration)", 100.0 * u)
        });
        say!(
            out,
            "  transmitted  arrival {:.3} ms, plateau {}{} from {} for {}{}",
            t.arrival_s * 1e3,
            mpa(t.plateau_pa),
            u,
            t.plateau_start_s
                .map_or("-".into(), |s| format!("{:.3} ms", s * 1e3)),
            t.plateau_duration_s
                .map_or("-".into(), |s| format!("{:.3} ms", s * 1e3)),
            t.no_plateau
                .as_deref()
                .map_or(String::new(), |w| format!(" (no plateau: {w})"))
        );
        say!(out,
            "               peak {} at {:.3} ms, impulse {:.1} Pa.s, peak after plateau / plateau {}, {} -> {}",
            mpa(Some(t.peak_pa)),
            t.peak_time_s * 1e3,
            t.impulse_pa_s,
            t.enhancement_ratio.map_or("-".into(), |r| format!("{r:.2}")),
            if t.enhanced { "enhanced" } else { "not enhanced" },
            t.regime
        );
        if let Some(v) = &t.verdicts {
            say!(out, "               {}", v.text(t.regime));
        }
    }
    if let Some(i) = r.impulse_ratio {
        say!(out, "  impulse ratio {i:.3} (transmitted / applied)");
    }
    if let Some(t) = &r.threat {
        let ratio = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:.3}"));
        say!(out,
            "  threat       {}: reflected peak {}, impulse {:.1} Pa.s, Td {:.3} ms; measured / threat: peak {}, impulse {}",
            t.description,
            mpa(Some(t.peak_pa)),
            t.impulse_pa_s,
            t.duration_s * 1e3,
            ratio(t.peak_ratio),
            ratio(t.impulse_ratio)
        );
    }
}

/// The RPPL and finite-volume comparisons.
fn models(out: &mut String, r: &ShotReduction) {
    if let Some(m) = &r.models.rppl {
        say!(out,
            "  RPPL         sigma0 {}, eps_D {:.2}: T_c {:.3} ms, L_cr {:.1} mm; plateau error {}, duration error {}, nrmse {:.3}",
            mpa(Some(m.sigma0_pa)),
            m.eps_d,
            m.t_c_s * 1e3,
            m.l_cr_m * 1e3,
            pct(m.errors.plateau_rel),
            pct(m.errors.plateau_duration_rel),
            m.errors.nrmse
        );
        if let Some(s) = &m.spread {
            say!(
                out,
                "  RPPL band    {}",
                crate::report::campaign::rppl_spread_text(s)
            );
        }
        if let Some(i) = &m.implied {
            say!(
                out,
                "  implied RPPL sigma0 {}{}, eps_D {} ({})",
                mpa(Some(i.sigma0_pa)),
                i.sigma0_from_duration_pa.map_or(String::new(), |s| format!(
                    " (from the duration: {})",
                    mpa(Some(s))
                )),
                match (i.eps_d, i.eps_d_min) {
                    (Some(e), _) => format!("{e:.3}"),
                    (None, Some(e)) => format!("> {e:.3}"),
                    _ => "-".into(),
                },
                i.basis
            );
        }
    }
    if let Some(f) = &r.models.fv {
        let n = &f.nominal;
        say!(out,
            "  FV ({} cells) plateau {}, peak {}, {}; errors: plateau {}, peak {}, arrival {}, nrmse {:.3}",
            n.cells,
            mpa(n.figures.plateau_pa),
            mpa(n.figures.peak_pa),
            n.figures.regime.map_or("-", |r| r.as_str()),
            pct(n.errors.plateau_rel),
            pct(n.errors.peak_rel),
            n.errors.arrival_s.map_or("-".into(), |a| format!("{:+.3} ms", a * 1e3)),
            n.errors.nrmse
        );
        if let Some(r) = &f.refinement {
            say!(out, "    {}", r.describe("plateau, peak and arrival"));
        }
        for s in &f.sweep {
            say!(
                out,
                "    x{:.1} L = {:.0} mm: plateau {}, peak {}, {}, nrmse {:.3}",
                s.length_factor,
                s.length_m * 1e3,
                mpa(s.figures.plateau_pa),
                mpa(s.figures.peak_pa),
                s.figures.regime.map_or("-", |r| r.as_str()),
                s.errors.nrmse
            );
        }
    }
}

/// A direct shot's rod peak and the factors it implies.
fn direct(out: &mut String, r: &ShotReduction) {
    if let Some(d) = &r.direct {
        say!(out, "  rod peak     {}", mpa(Some(d.rod_peak_pa)));
        for i in [&d.against_reference, &d.against_p1].into_iter().flatten() {
            say!(
                out,
                "  against {:<4} {:.5e} Pa/V ({:+.2}% from the calibration used), residual {:.1}%",
                i.reference,
                i.factor_pa_per_v,
                100.0 * i.drift_rel,
                100.0 * i.residual_rel
            );
        }
    }
}

/// The channels' verdicts and the warnings.
fn instruments(out: &mut String, r: &ShotReduction) {
    let faults: Vec<&crate::dsp::health::Finding> = r
        .instruments
        .iter()
        .filter(|f| f.is_fault() || f.action != crate::dsp::health::Action::None)
        .collect();
    if faults.is_empty() {
        say!(
            out,
            "  instruments  all {} channels ok",
            r.instruments.len()
        );
    } else {
        say!(
            out,
            "  instruments  {} of {} channel verdicts not ok (each also a warning below):",
            faults.len(),
            r.instruments.len()
        );
        for f in faults {
            say!(out, "               {}", f.line());
        }
    }
    for w in &r.warnings {
        say!(out, "  warning: {w}");
    }
}
