//! The models' spread (issue 52): an ensemble over a material's stated scatter, checked
//! against closed forms that share no code with it (the RPPL's), and the finite volumes'
//! band drawn at coarse cells against itself at other cells (what its carrying rests on).

mod common;
use blastlab::physics::ensemble::{over_material, Settings};
use blastlab::physics::load::Load;

/// Eq 6.6 for a triangular blast (p_sigma >= 2), written out here from the seed:
/// L_cr = i0 / sqrt(rho eps_D sigma0) * sqrt(1 - 4 sigma0 / (3 P0)).
fn l_cr(p0: f64, i0: f64, rho: f64, eps_d: f64, sigma0: f64) -> f64 {
    i0 / (rho * eps_d * sigma0).sqrt() * (1.0 - 4.0 * sigma0 / (3.0 * p0)).sqrt()
}

#[test]
fn the_rppl_l_cr_spread_of_one_parameter_is_its_formulas_derivative_times_its_uncertainty() {
    // cement-480's sigma0 alone varied by 2% (the material given as a file: sigma0 stated)
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("one.toml");
    std::fs::write(
        &p,
        "rho_kg_m3 = 480.0\nsigma0_pa = 0.63e6\neps_d = 0.63\nuncertainty = { sigma0_pa = 0.02 }\n",
    )
    .unwrap();
    let m = blastlab::lab::materials::resolve(p.to_str().unwrap()).unwrap();
    // a triangular blast of 2.5 MPa and 1.5 ms (i0 = 1875 Pa s): p_sigma ~ 4
    let (p0, t0) = (2.5e6, 1.5e-3);
    let i0 = 0.5 * p0 * t0;
    let load = Load::Triangle { p0, t0 };
    let e = over_material(&m, Settings::default(), |d| {
        Ok::<_, ()>(vec![d.rppl.compaction(&load).ok().map(|c| c.l_cr_m)])
    })
    .unwrap()
    .unwrap();
    let b = e.bands()[0].clone().unwrap();
    let s0 = 0.63e6;
    let nominal = l_cr(p0, i0, 480.0, 0.63, s0);
    assert!(
        (b.nominal / nominal - 1.0).abs() < 1e-9,
        "{} vs {nominal}",
        b.nominal
    );
    // the derivative of the closed form, by hand: dL/dsigma0 = L (-1/(2 s0) - (2/(3 P0)) / (1 - 4 s0/(3 P0)))
    let d = nominal * (-0.5 / s0 - (2.0 / (3.0 * p0)) / (1.0 - 4.0 * s0 / (3.0 * p0)));
    let sd = (d * 0.02 * s0).abs();
    // the sd of N draws scatters by 1/sqrt(2N) (3 of them allowed), the curvature over 2%
    // adds well under 1%
    let tol = 3.0 / (2.0 * b.draws as f64).sqrt() + 0.01;
    assert!(
        (b.sd / sd - 1.0).abs() < tol,
        "sd {} vs {sd} (tol {tol}, {} draws)",
        b.sd,
        b.draws
    );
    // linear: the band is nominal -+ 1.96 sd, its ends to their order statistics' error
    for (got, want) in b
        .band
        .iter()
        .zip([nominal - 1.96 * sd, nominal + 1.96 * sd])
    {
        assert!(
            (got - want).abs() < 4.0 * 2.67 * sd / (b.draws as f64).sqrt(),
            "{b:?}"
        );
    }
    assert!(b.converged && b.draws >= 128, "{b:?}");
    assert_eq!(b.ranking.len(), 1);
    assert_eq!(b.ranking[0].parameter, "sigma0_pa");
    // a stronger foam compacts less: L_cr falls as sigma0 rises
    assert!(b.ranking[0].correlation < -0.99, "{b:?}");
}

#[test]
fn table_5_1s_scatter_ranks_the_density_and_the_strain_of_cement_384() {
    // cement-384 with Table 5.1's scatter: sigma0 = E eps_p0 spreads by
    // sqrt(u_E^2 + u_eps^2), and L_cr ~ 1 / sqrt(sigma0) at p_sigma >> 1
    let m = blastlab::lab::materials::resolve("cement-384").unwrap();
    assert_eq!(m.spread.parameters().len(), 5);
    let (p0, t0) = (20e6, 1.0e-3);
    let load = Load::Triangle { p0, t0 };
    let e = over_material(&m, Settings::default(), |d| {
        Ok::<_, ()>(vec![
            d.rppl.compaction(&load).ok().map(|c| c.l_cr_m),
            Some(d.rppl.sigma0),
        ])
    })
    .unwrap()
    .unwrap();
    let bands = e.bands();
    let (l, s) = (bands[0].clone().unwrap(), bands[1].clone().unwrap());
    let u_sigma = (0.052f64.powi(2) + 0.0693f64.powi(2)).sqrt();
    let tol = 3.0 / (2.0 * s.draws as f64).sqrt() + 0.01;
    assert!((s.sd / (0.384e6 * u_sigma) - 1.0).abs() < tol, "{s:?}");
    // the parameters that do not enter the RPPL explain nothing of its L_cr
    let rank = |name: &str| l.ranking.iter().find(|r| r.parameter == name).unwrap();
    assert!(
        !rank("a").significant && !rank("alpha").significant,
        "{l:?}"
    );
    // eps_p0 (u 6.9%) before E (5.2%), both lowering L_cr through sigma0
    assert!(rank("eps_p0").share > rank("e_pa").share, "{l:?}");
    assert!(
        rank("eps_p0").significant && rank("e_pa").significant,
        "{l:?}"
    );
    assert_eq!(l.ranking[0].parameter, "eps_p0");
    // the L_cr's spread: half sigma0's (L ~ sigma0^-1/2 at p_sigma 52), the density's part small
    assert!(
        (l.sd / l.nominal / (0.5 * u_sigma) - 1.0).abs() < tol + 0.05,
        "{l:?}"
    );
    assert!(l.converged, "{l:?}");
}

/// `blastlab campaign` of the bundled campaign's cement-384 shots under its high blast (and
/// the direct shots that calibrate the rod), its L_cr at 100 cells without the sweep, with
/// `extra` flags: (exit code, stdout, stderr).
fn f384_high(extra: &[&str]) -> (i32, String, String) {
    let mut args: Vec<String> = vec!["campaign".into()];
    for f in [
        "D01.csv",
        "D02.h5",
        "D03.mcap",
        "F384-L102.csv",
        "F384-L200.mcap",
        "F384-L300.h5",
    ] {
        args.push(
            common::fixture(&format!("twin/{f}"))
                .to_string_lossy()
                .into_owned(),
        );
    }
    args.extend(["--cells", "100", "--no-sweep"].map(String::from));
    args.extend(extra.iter().map(|e| e.to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    common::blastlab(&args)
}

/// `campaign --fv-spread=CELLS --json` of [`f384_high`]: its one group's models.
fn fv_spread_group(cells: usize) -> serde_json::Value {
    let (code, out, err) = f384_high(&[&format!("--fv-spread={cells}"), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let groups = v["groups"].as_array().unwrap();
    assert_eq!(groups.len(), 1, "{:?}", v["groups"]);
    groups[0]["model_l_cr_m"].clone()
}

/// The finite volumes' L_cr band (`campaign --fv-spread`): drawn at coarse cells and
/// carried to the L_cr as ratios (campaign::fv_spread), which holds where the
/// discretisation's error is the same fraction of every draw's L_cr. Checked by the band's
/// relative width and ranking at 50 and at 100 cells: the same draws (the ensemble is
/// seeded), the same band's relative width within 8% (a front captured at first order moves
/// the L_cr by a few per cent from 50 to 100 cells; what it does to the spread is that
/// change's difference between draws: 3.4% when written). The band holds the L_cr, and the parameter that
/// moves it most is one that enters the compaction front's momentum balance (the RPPL's
/// Eq 6.3: density, sigma0 = E eps_p0, eps_D; not the envelope's shape alone).
#[test]
fn the_finite_volumes_band_is_the_same_drawn_at_50_and_at_100_cells() {
    let (a, b) = (fv_spread_group(50), fv_spread_group(100));
    let width = |m: &serde_json::Value| {
        let s = &m["fv_spread"];
        let (lo, hi) = (
            s["band"][0].as_f64().unwrap(),
            s["band"][1].as_f64().unwrap(),
        );
        let l = m["fv"].as_f64().unwrap();
        assert!(lo < l && l < hi, "{s}");
        assert_eq!(s["nominal"].as_f64().unwrap(), l);
        (hi - lo) / l
    };
    let (wa, wb) = (width(&a), width(&b));
    assert!(
        (wa / wb - 1.0).abs() < 0.08,
        "50 cells {wa}, 100 cells {wb}"
    );
    assert_eq!(a["fv_spread_cells"], 50);
    assert_eq!(b["fv_spread_cells"], 100);
    let top = |m: &serde_json::Value| m["fv_spread"]["ranking"][0]["parameter"].clone();
    assert_eq!(top(&a), top(&b));
    let t = top(&b);
    let t = t.as_str().unwrap();
    assert!(
        ["rho_kg_m3", "e_pa", "eps_p0", "eps_d", "sigma0_pa"].contains(&t),
        "{t}"
    );
    // as wide as the RPPL's within a factor of two: both are the front's momentum balance
    let r = &b["rppl_spread"];
    let wr = (r["band"][1].as_f64().unwrap() - r["band"][0].as_f64().unwrap())
        / r["nominal"].as_f64().unwrap();
    assert!(wb / wr > 0.5 && wb / wr < 2.0, "FV {wb}, RPPL {wr}");
}

/// Work past `--max-work` is refused before the band's first run, naming the band.
#[test]
fn the_finite_volumes_band_is_refused_up_front_past_max_work() {
    let (code, out, err) = f384_high(&["--fv-spread", "--max-work", "2e7"]);
    assert_eq!(code, 2, "{out}\n{err}");
    assert!(err.contains("L_cr bands"), "{err}");
    assert!(err.contains("--fv-spread"), "{err}");
}

/// A shot's RPPL answers over its material's scatter (`models.rppl.spread` in `reduce
/// --json`): on a specimen longer than L_cr the model transmits sigma_0 = E eps_p0, so its
/// plateau's band is sigma_0 -+ 1.96 sqrt(u_E^2 + u_eps^2) sigma_0 (Table 5.1's scatter of
/// cement-384, the material's entry), and its peak's band is the plateau's carried in
/// ratio to the peak of the model's filtered history.
#[test]
fn a_shots_rppl_band_is_sigma0s_on_a_specimen_longer_than_l_cr() {
    let f = common::fixture("twin/F384-L300.h5");
    let v = common::blastlab_json(&[
        "reduce",
        f.to_str().unwrap(),
        "--factor",
        "6.13e5",
        "--models",
        "rppl",
        "--json",
    ]);
    let r = &v["models"]["rppl"];
    assert!(r["l_cr_m"].as_f64().unwrap() < 0.3, "{r}");
    let s = &r["spread"];
    let band = |b: &serde_json::Value| {
        [
            b["band"][0].as_f64().unwrap(),
            b["band"][1].as_f64().unwrap(),
        ]
    };
    let (p, n) = (&s["plateau_pa"], s["plateau_pa"]["draws"].as_f64().unwrap());
    let s0 = r["sigma0_pa"].as_f64().unwrap();
    assert_eq!(p["nominal"].as_f64().unwrap(), s0);
    let sd = s0 * (0.052f64.powi(2) + 0.0693f64.powi(2)).sqrt();
    for (got, want) in band(p).iter().zip([s0 - 1.96 * sd, s0 + 1.96 * sd]) {
        // the order statistics' error (4 of them), and the product's curvature (1%)
        assert!(
            (got - want).abs() < 4.0 * 2.67 * sd / n.sqrt() + 0.01 * s0,
            "{got} vs {want}: {p}"
        );
    }
    let k = r["figures"]["peak_pa"].as_f64().unwrap() / s0;
    for (a, b) in band(&s["peak_pa"]).iter().zip(band(p)) {
        assert!((a / (k * b) - 1.0).abs() < 1e-9, "{a} vs {k} x {b}");
    }
    // the L_cr's band holds the nominal, and eps_p0 moves it most (as the campaign's)
    let l = &s["l_cr_m"];
    let [lo, hi] = band(l);
    assert!(lo < r["l_cr_m"].as_f64().unwrap() && r["l_cr_m"].as_f64().unwrap() < hi);
    assert_eq!(l["ranking"][0]["parameter"], "eps_p0");
}
