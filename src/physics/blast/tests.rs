//! The fits against what shares no code with them: a second published fit of the same
//! curves (Kingery and Bulmash's own polynomials for the surface burst, written here in
//! their form), a tabulation of Swisdak's fits, the Rankine-Hugoniot relations of ideal air,
//! and the 1.8-times-the-charge rule between a surface and a free-air burst.

use super::*;

/// Kingery-Bulmash 1984's own surface-burst polynomials (`kingery_bulmash::SURFACE_*`),
/// evaluated here term by term, apart from `fit`: `U = k0 + k1 log10 Z`,
/// `log10 Y = sum c_i U^i`.
fn kb_surface(quantity: &str, z: f64) -> f64 {
    use super::fit::Form;
    use super::kingery_bulmash as kb;
    let curve = match quantity {
        "ps" => kb::SURFACE_INCIDENT_PRESSURE,
        "pr" => kb::SURFACE_REFLECTED_PRESSURE,
        "is" => kb::SURFACE_INCIDENT_IMPULSE,
        "ir" => kb::SURFACE_REFLECTED_IMPULSE,
        "ta" => kb::SURFACE_ARRIVAL,
        "td" => kb::SURFACE_DURATION,
        "u" => kb::SURFACE_SHOCK_SPEED,
        _ => unreachable!(),
    };
    let s = curve
        .segments
        .iter()
        .find(|s| z <= s.z_hi)
        .expect("z within 40");
    let Form::U { k0, k1, c } = s.form else {
        panic!("not a Kingery-Bulmash form")
    };
    let u = k0 + k1 * z.log10();
    let mut y = 0.0;
    for (i, ci) in c.iter().enumerate() {
        y += ci * u.powi(i as i32);
    }
    10f64.powf(y)
}

fn tnt(mass_kg: f64, standoff_m: f64, burst: Burst) -> Threat {
    Threat {
        mass_kg,
        explosive: &EXPLOSIVES[0],
        standoff_m,
        burst,
    }
}

/// Scaled distances spread over the surface fits' range.
fn zs(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
}

#[test]
fn surface_burst_agrees_with_kingery_bulmash_own_polynomials() {
    // Swisdak fitted simpler forms to the same curves "within about 1%"; measured here at
    // 300 points: at most 2.04% (incident impulse at the Z = 2.38 join), 1.6% (duration),
    // 1.3% (incident pressure at its Z = 23.8 join), under 1% for the rest
    let w = 1.0; // 1 kg: the parameters are the scaled ones
    for z in zs(0.2, 40.0, 300) {
        let b = tnt(w, z, Burst::Surface).parameters().unwrap();
        let pairs = [
            ("ps", b.incident_overpressure_pa / 1e3, 0.015),
            ("pr", b.reflected_overpressure_pa / 1e3, 0.012),
            ("is", b.incident_impulse_pa_s, 0.025),
            ("ir", b.reflected_impulse_pa_s, 0.005),
            ("ta", b.arrival_s * 1e3, 0.005),
            ("td", b.positive_duration_s * 1e3, 0.02),
            ("u", b.shock_speed_m_s / 1e3, 0.011),
        ];
        for (q, ours, tol) in pairs {
            let theirs = kb_surface(q, z);
            assert!(
                (ours / theirs - 1.0).abs() < tol,
                "{q} at Z = {z}: {ours} against Kingery-Bulmash {theirs}"
            );
        }
    }
}

#[test]
fn scaling_with_the_cube_root_of_the_charge() {
    // Hopkinson-Cranz: at the same Z the pressures are the same, times and impulses scale
    // with W^(1/3)
    let a = tnt(1.0, 3.0, Burst::Surface).parameters().unwrap();
    let b = tnt(1000.0, 30.0, Burst::Surface).parameters().unwrap();
    assert!((a.incident_overpressure_pa / b.incident_overpressure_pa - 1.0).abs() < 1e-12);
    assert!((b.reflected_impulse_pa_s / a.reflected_impulse_pa_s - 10.0).abs() < 1e-9);
    assert!((b.arrival_s / a.arrival_s - 10.0).abs() < 1e-9);
    assert!((b.positive_duration_s / a.positive_duration_s - 10.0).abs() < 1e-9);
}

#[test]
fn swisdak_transcribed_as_tabulated() {
    // (Z, ta ms, ps kPa, pr kPa, td ms, is kPa ms, ir kPa ms, U km/s) for 1 kg TNT, a
    // tabulation of Swisdak's metric fits by an independent implementation (the test table
    // of the `kingery-bulmash` Python package, 3-4 figures): checks the coefficients as
    // typed, to the table's rounding
    let rows: [[f64; 8]; 8] = [
        [0.3, 0.066, 10180.0, 97546.0, 0.222, 215.7, 5285.0, 3.098],
        [0.5, 0.143, 4888.0, 39422.0, 0.281, 166.2, 2371.0, 2.178],
        [1.0, 0.467, 1354.0, 8152.0, 1.72, 236.3, 884.7, 1.196],
        [2.0, 1.693, 283.7, 1058.0, 2.053, 134.6, 363.8, 0.623],
        [5.0, 8.242, 43.23, 100.9, 3.793, 59.31, 125.6, 0.398],
        [10.0, 21.66, 14.89, 31.54, 4.779, 31.04, 59.33, 0.361],
        [20.0, 49.93, 6.102, 12.44, 5.94, 15.89, 28.67, 0.349],
        [40.0, 107.8, 2.375, 4.775, 7.162, 7.885, 13.85, 0.344],
    ];
    for r in rows {
        let b = tnt(1.0, r[0], Burst::Surface).parameters().unwrap();
        let ours = [
            b.arrival_s * 1e3,
            b.incident_overpressure_pa / 1e3,
            b.reflected_overpressure_pa / 1e3,
            b.positive_duration_s * 1e3,
            b.incident_impulse_pa_s,
            b.reflected_impulse_pa_s,
            b.shock_speed_m_s / 1e3,
        ];
        for (k, v) in ours.iter().enumerate() {
            // the table's 3 figures: 0.7% (ta at Z = 0.3 is 0.066 for 0.0656)
            assert!(
                (v / r[k + 1] - 1.0).abs() < 7e-3,
                "Z = {}: column {} is {v}, tabulated {}",
                r[0],
                k + 1,
                r[k + 1]
            );
        }
    }
}

#[test]
fn rankine_hugoniot_holds_for_the_fits() {
    // the surface fit's shock speed against the normal-shock relation of its own incident
    // overpressure: within 4.2% everywhere (the fit and the measured pressures are
    // independent curves; the largest gap is in the near field, Z = 0.2)
    for z in zs(0.2, 40.0, 200) {
        let b = tnt(1.0, z, Burst::Surface).parameters().unwrap();
        let rh = rankine_hugoniot_speed(b.incident_overpressure_pa);
        assert!(
            (b.shock_speed_m_s / rh - 1.0).abs() < 0.045,
            "Z = {z}: U {} against {rh}",
            b.shock_speed_m_s
        );
    }
    // weak shocks reflect as ideal air does: pr = 2 ps (7 p0 + 4 ps) / (7 p0 + ps) within
    // 1.5% for Z >= 5 in both bursts (1.4% just past the surface fit's Z = 23.8 join, where
    // its incident pressure steps by 1.3%; in the near field real air reflects harder)
    for burst in [Burst::Surface, Burst::FreeAir] {
        for z in zs(5.0, 40.0, 50) {
            let b = tnt(1.0, z, burst).parameters().unwrap();
            let ideal = ideal_reflected(b.incident_overpressure_pa);
            assert!(
                (b.reflected_overpressure_pa / ideal - 1.0).abs() < 0.015,
                "{burst:?} Z = {z}: pr {} against ideal {ideal}",
                b.reflected_overpressure_pa
            );
        }
    }
    // a free-air shock speed comes from the relation itself
    let f = tnt(1.0, 2.0, Burst::FreeAir).parameters().unwrap();
    assert_eq!(f.shock_speed_from, "rankine-hugoniot");
    assert!((f.shock_speed_m_s - rankine_hugoniot_speed(f.incident_overpressure_pa)).abs() < 1e-9);
}

#[test]
fn a_surface_burst_is_a_free_air_burst_of_1_8_times_the_charge() {
    // the ground reflects the hemispherical charge's energy: a surface burst of W acts as a
    // free-air burst of about 1.8 W (UFC 3-340-02 Sec 2-13; Kingery and Bulmash). For the
    // impulses this holds within 2.2% over the shared range, the duration within 4.3%; the
    // peak pressures differ by up to 19% near the charge, so they are not asserted
    let w: f64 = 100.0;
    for z in zs(0.2, 30.0, 120) {
        let r = z * w.cbrt();
        let free = tnt(1.8 * w, r, Burst::FreeAir).parameters().unwrap();
        let surf = tnt(w, r, Burst::Surface).parameters().unwrap();
        for (what, a, b, tol) in [
            (
                "is",
                free.incident_impulse_pa_s,
                surf.incident_impulse_pa_s,
                0.025,
            ),
            (
                "ir",
                free.reflected_impulse_pa_s,
                surf.reflected_impulse_pa_s,
                0.01,
            ),
            (
                "td",
                free.positive_duration_s,
                surf.positive_duration_s,
                0.045,
            ),
        ] {
            assert!(
                (a / b - 1.0).abs() < tol,
                "{what} at R = {r} m: free air of 1.8 W {a}, surface of W {b}"
            );
        }
    }
}

#[test]
fn the_reflected_pulse_carries_the_reflected_impulse() {
    use crate::numerics::quadrature::integrate;
    for (w, r, burst) in [
        (100.0, 20.0, Burst::Surface),
        (5.0, 3.0, Burst::Surface),
        (1000.0, 150.0, Burst::FreeAir),
        (1.0, 0.5, Burst::FreeAir),
    ] {
        let t = tnt(w, r, burst);
        let b = t.parameters().unwrap();
        let p = t.reflected_pulse().unwrap();
        assert_eq!(p.peak_pa, b.reflected_overpressure_pa);
        // the pulse's impulse by quadrature of its pressure, not the closed form it was
        // solved with
        let load = p.load();
        let i = integrate(|s| load.at(s), 0.0, p.duration_s, 4000);
        assert!(
            (i / b.reflected_impulse_pa_s - 1.0).abs() < 1e-3,
            "{w} kg at {r} m: {i} against {}",
            b.reflected_impulse_pa_s
        );
        assert!(p.b > 0.0 && p.b < 50.0, "b = {}", p.b);
        assert_eq!(p.fitted_duration_s, None);
    }
    // a pulse fuller than a triangle becomes the triangle of its peak and impulse
    let p = pulse_of(1e5, 1e-3, 0.6 * 1e5 * 1e-3);
    assert_eq!((p.b, p.fitted_duration_s), (0.0, Some(1e-3)));
    assert!((p.duration_s - 1.2e-3).abs() < 1e-15);
    assert!((p.impulse_pa_s / 60.0 - 1.0).abs() < 1e-12);
}

#[test]
fn tnt_equivalence_uses_each_factor_for_its_own_quantities() {
    let c4 = Threat::parse("5kg-C4@3m", Burst::Surface).unwrap();
    let b = c4.parameters().unwrap();
    let p = tnt(5.0 * 1.37, 3.0, Burst::Surface).parameters().unwrap();
    let i = tnt(5.0 * 1.19, 3.0, Burst::Surface).parameters().unwrap();
    assert_eq!(b.reflected_overpressure_pa, p.reflected_overpressure_pa);
    assert_eq!(b.arrival_s, p.arrival_s);
    assert_eq!(b.reflected_impulse_pa_s, i.reflected_impulse_pa_s);
    assert_eq!(b.positive_duration_s, i.positive_duration_s);
    assert_eq!(c4.describe(), "5 kg C-4 at 3 m, surface burst");
}

#[test]
fn threats_parse_and_refuse() {
    let t = Threat::parse("100kg@20m", Burst::Surface).unwrap();
    assert_eq!(
        (t.mass_kg, t.standoff_m, t.explosive.name),
        (100.0, 20.0, "TNT")
    );
    let t = Threat::parse("220lb-TNT@50ft", Burst::FreeAir).unwrap();
    assert!((t.mass_kg - 99.79024).abs() < 1e-4 && (t.standoff_m - 15.24).abs() < 1e-12);
    let t = Threat::parse("1e-3kg-PETN@0.5m", Burst::Surface).unwrap();
    assert_eq!((t.mass_kg, t.explosive.name), (1e-3, "PETN"));
    for (spec, says) in [
        ("100kg", "no '@'"),
        ("0kg@20m", "the charge must be 1 g to 1000 t"),
        ("-5kg@20m", "the charge must be 1 g to 1000 t"),
        (
            "1e300kg@1e100m",
            "the charge must be 1 g to 1000 t (got 1e300 kg)",
        ),
        ("100kg@0m", "the standoff must be 1 mm to 10 km"),
        ("100kg@-3m", "the standoff must be 1 mm to 10 km"),
        ("NaNkg@20m", "not a mass"),
        ("100m@20m", "not a mass"),
        ("100kg-semtex@20m", "known: TNT, C-4"),
        (
            "100kg@0.5m",
            "outside the Kingery-Bulmash fits' range 0.2 to 40",
        ),
        ("1kg@100m", "below the fits' weakest"),
    ] {
        let e = Threat::parse(spec, Burst::Surface).unwrap_err().to_string();
        assert!(e.contains(says), "{spec}: {e}");
    }
    // every spec a threat prints reads back to the same threat
    for (spec, burst) in [
        ("5kg-C4@3m", Burst::Surface),
        ("0.1lb-Composition B@7ft", Burst::FreeAir),
        ("1e-3kg-PETN@0.5m", Burst::Surface),
        ("3.3333333333kg-H6@1.2345678901m", Burst::FreeAir),
    ] {
        let t = Threat::parse(spec, burst).unwrap();
        assert_eq!(
            Threat::parse_spec(&t.spec()).unwrap(),
            t,
            "{spec}: {}",
            t.spec()
        );
    }
    // the free-air fits start closer in
    assert!(Threat::parse("1kg@0.16m", Burst::FreeAir).is_ok());
    assert!(Threat::parse("1kg@0.16m", Burst::Surface).is_err());
    assert_eq!(Burst::Surface.range(), (0.2, 40.0));
    assert_eq!(Burst::FreeAir.range(), (0.147, 40.0));
}
