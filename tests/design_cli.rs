//! `blastlab design`, `design pi` and `model rppl` answer as specified (keys, SI values),
//! reproduce the seed's worked example, and refuse bad input with exit 2.

mod common;
use common::*;

#[test]
fn design_reproduces_the_worked_example() {
    let v = blastlab_json(&[
        "design",
        "--foam",
        "sigma0=3.27MPa,eps_d=0.5,rho=60kg/m3",
        "--structure",
        "k=5.38e8,m=193.53kg/m2,yc=10mm,sigma_as=3.27MPa",
        "--blast",
        "6MPa:3.3kPa.s",
        "--blast",
        "7.7MPa:3kPa.s",
        "--blast",
        "5MPa:2.8kPa.s",
        "--blast",
        "10MPa:2.5kPa.s",
        "--blast",
        "9MPa:2kPa.s",
        "--json",
    ]);
    let b = v["blasts"].as_array().unwrap();
    assert_eq!(b.len(), 5);
    for key in [
        "p_sigma",
        "i_l_m",
        "l_cr_m",
        "p",
        "i",
        "p_iso",
        "stress_ok",
        "deflection_ok",
    ] {
        assert!(b[0].get(key).is_some(), "missing {key}");
    }
    assert!((b[0]["p_sigma"].as_f64().unwrap() - 1.835).abs() < 5e-4);
    assert!((b[0]["i"].as_f64().unwrap() - 1.0227).abs() < 5e-5);
    assert!(b
        .iter()
        .all(|x| x["deflection_ok"] == true && x["stress_ok"] == true));
    let req = v["required_length_m"].as_f64().unwrap();
    assert!((req - 0.2).abs() < 0.005, "{req}");
    // a weaker structure fails the deflection check; a stronger foam fails the stress check
    let v = blastlab_json(&[
        "design",
        "--foam",
        "sigma0=3.27MPa,eps_d=0.5,rho=60",
        "--structure",
        "k=5.38e7,m=193.53,yc=10mm",
        "--blast",
        "6MPa:3.3kPa.s",
        "--json",
    ]);
    assert_eq!(v["blasts"][0]["deflection_ok"], false);
    let v = blastlab_json(&[
        "design",
        "--foam",
        "sigma0=5MPa,eps_d=0.5,rho=60",
        "--structure",
        "k=5.38e8,m=193.53,yc=10mm,sigma_as=3.27MPa",
        "--blast",
        "6MPa:3.3kPa.s",
        "--json",
    ]);
    assert_eq!(v["blasts"][0]["stress_ok"], false);
}

#[test]
fn design_pi_points() {
    let v = blastlab_json(&[
        "design",
        "pi",
        "--pulse",
        "rectangular",
        "--tau",
        "0.5,1,3.2,100",
        "--json",
    ]);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 4);
    let p = |k: usize| pts[k]["p"].as_f64().unwrap();
    assert!((p(0) - 1.0 / (2.0 * (0.25f64).sin())).abs() < 1e-12);
    assert_eq!(p(2), 0.5);
    assert!((pts[3]["i"].as_f64().unwrap() - 50.0).abs() < 1e-9);
    for shape in ["triangular", "exponential", "friedlander"] {
        let v = blastlab_json(&[
            "design",
            "pi",
            "--pulse",
            shape,
            "--tau",
            "0.01,1,100",
            "--json",
        ]);
        let pts = v["points"].as_array().unwrap();
        assert!(
            (pts[0]["i"].as_f64().unwrap() - 1.0).abs() < 1e-3,
            "{shape}"
        );
    }
    let (code, _, err) = blastlab(&["design", "pi", "--pulse", "sawtooth", "--tau", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("sawtooth"), "{err}");
}

#[test]
fn model_rppl_answers_as_specified() {
    let v = blastlab_json(&[
        "model",
        "rppl",
        "--rho",
        "60kg/m3",
        "--sigma0",
        "3.27MPa",
        "--eps-d",
        "0.5",
        "--length",
        "250mm",
        "--load",
        "triangle:7.7MPa:0.779ms",
        "--json",
    ]);
    for key in [
        "t_c_s",
        "u_fc_m",
        "l_cr_m",
        "v0_m_s",
        "applies",
        "transmitted",
        "energy_j_m2",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["applies"], true);
    // Eq 6.5 for sigma0/P0 = 0.4247 <= 1/2: T_c = T0 P0 / (2 sigma0)
    let tc = 0.779e-3 * 7.7 / (2.0 * 3.27);
    assert!((v["t_c_s"].as_f64().unwrap() / tc - 1.0).abs() < 1e-9);
    let e = &v["energy_j_m2"];
    let (w, k, d) = (
        e["work"].as_f64().unwrap(),
        e["kinetic"].as_f64().unwrap(),
        e["dissipated_chord"].as_f64().unwrap(),
    );
    assert!(((k + d) / w - 1.0).abs() < 1e-6);
    assert!(e["dissipated_quasistatic"].as_f64().unwrap() < d);
    let ts = v["transmitted"]["t_s"].as_array().unwrap();
    let pa = v["transmitted"]["pa"].as_array().unwrap();
    assert_eq!(ts.len(), pa.len());
    assert_eq!(pa[1].as_f64().unwrap(), 3.27e6);
    let short = blastlab_json(&[
        "model",
        "rppl",
        "--rho",
        "60",
        "--sigma0",
        "3.27MPa",
        "--eps-d",
        "0.5",
        "--length",
        "100mm",
        "--load",
        "triangle:7.7MPa:0.779ms",
        "--json",
    ]);
    assert_eq!(short["applies"], false);
    assert!(short["substrate_velocity_m_s"].as_f64().unwrap() > 0.0);
    let (code, _, err) = blastlab(&[
        "model",
        "rppl",
        "--rho",
        "60",
        "--sigma0",
        "3.27MPa",
        "--eps-d",
        "1.5",
        "--load",
        "step:1MPa",
    ]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = blastlab(&[
        "model",
        "rppl",
        "--rho",
        "60",
        "--sigma0",
        "3.27MPa",
        "--eps-d",
        "0.5",
        "--load",
        "triangle:7.7MPa",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("triangle takes 2"), "{err}");
    // a sampled history from a CSV file gives the analytic answer
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("p.csv");
    let mut text = String::from("t_s,p_pa\n");
    for k in 0..=1000 {
        let t = 0.779e-3 * k as f64 / 1000.0;
        text += &format!("{t},{}\n", 7.7e6 * (1.0 - t / 0.779e-3));
    }
    std::fs::write(&csv, text).unwrap();
    let spec = format!("csv:{}", csv.display());
    let s = blastlab_json(&[
        "model", "rppl", "--rho", "60", "--sigma0", "3.27MPa", "--eps-d", "0.5", "--load", &spec,
        "--json",
    ]);
    assert!((s["l_cr_m"].as_f64().unwrap() / v["l_cr_m"].as_f64().unwrap() - 1.0).abs() < 1e-6);
}

#[test]
fn design_writes_the_three_charts() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("charts");
    let v = blastlab_json(&[
        "design",
        "--foam",
        "sigma0=3.27MPa,eps_d=0.5,rho=60",
        "--structure",
        "k=5.38e8,m=193.53,yc=10mm",
        "--blast",
        "6MPa:3.3kPa.s",
        "--blast",
        "7.7MPa:3kPa.s",
        "--svg",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["svg"].as_array().unwrap().len(), 3);
    for (file, words) in [
        (
            "p_sigma_i_l.svg",
            ["Fig 6.7", "p_sigma = P0 / sigma0", "threats", "(required)"],
        ),
        (
            "p_i_transmitted.svg",
            [
                "Fig 6.8",
                "p = sigma / (y_c k)",
                "transmitted pulses",
                "iso-damage",
            ],
        ),
        (
            "p_i_combined.svg",
            [
                "Fig 6.9",
                "impulse (kPa.s)",
                "peak pressure (MPa)",
                "allowable stress",
            ],
        ),
    ] {
        let text = std::fs::read_to_string(out.join(file)).unwrap();
        assert!(
            text.starts_with("<svg") && text.contains("</svg>"),
            "{file}"
        );
        for w in words {
            assert!(text.contains(w), "{file} lacks {w:?}");
        }
        assert!(
            text.matches("class=\"series\"").count() >= 2,
            "{file} has no curves"
        );
    }
    assert_eq!(listing(&out).len(), 3, "no partial files left");
}

#[test]
fn model_rppl_with_library_materials() {
    // cement-384: sigma0 = sigma_p0 = 0.384 MPa, eps_D = 0.70 from Eqs 3.37 and 5.2
    let long = blastlab_json(&[
        "model",
        "rppl",
        "--material",
        "cement-384",
        "--length",
        "500mm",
        "--load",
        "friedlander:1.2MPa:10ms:1.0",
        "--json",
    ]);
    assert_eq!(long["applies"], true);
    assert_eq!(long["material"], "cement-384");
    let manual = blastlab_json(&[
        "model",
        "rppl",
        "--rho",
        "384",
        "--sigma0",
        "0.384MPa",
        "--eps-d",
        "0.7008516129032258",
        "--load",
        "friedlander:1.2MPa:10ms:1.0",
        "--json",
    ]);
    assert!(
        (long["l_cr_m"].as_f64().unwrap() / manual["l_cr_m"].as_f64().unwrap() - 1.0).abs() < 1e-9
    );
    // shorter than L_cr: the compacted foam strikes the substrate; the reflected stress
    // (Eq 5.7 on the envelope) exceeds sigma0 and grows as the specimen shortens
    let mut last = 0.0;
    for l in ["250mm", "150mm", "80mm"] {
        let v = blastlab_json(&[
            "model",
            "rppl",
            "--material",
            "cement-384",
            "--length",
            l,
            "--load",
            "friedlander:1.2MPa:10ms:1.0",
            "--json",
        ]);
        assert_eq!(v["applies"], false);
        let r = v["reflected_stress_pa"].as_f64().unwrap();
        assert!(r > 0.384e6 && r > last, "{l}: {r}");
        last = r;
    }
    // no envelope: no reflected stress, said plainly
    let v = blastlab_json(&[
        "model",
        "rppl",
        "--material",
        "al-foam-150",
        "--length",
        "10mm",
        "--load",
        "exponential:10MPa:0.32ms",
        "--json",
    ]);
    assert!(v["reflected_stress_pa"].is_null());
    assert!(v["note"].as_str().unwrap().contains("envelope"));
    let (code, _, err) = blastlab(&[
        "model",
        "rppl",
        "--material",
        "unobtainium",
        "--load",
        "step:1MPa",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("cement-384"), "{err}");
}

#[test]
fn material_fit_recovers_table_5_1_parameters() {
    use blastlab::physics::material::Envelope;
    // cement-480 of Table 5.1 sampled as a quasi-static test would be
    let truth = Envelope {
        e_pa: 35e6,
        a: 1.0 / 250.0,
        alpha: 2.8,
        eps_p0: 0.018,
    };
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("curve.csv");
    let mut text = String::from("strain,stress_pa\n");
    for k in 0..300 {
        let e = 0.7 * k as f64 / 299.0;
        text += &format!("{e},{}\n", truth.stress(e));
    }
    std::fs::write(&p, text).unwrap();
    let v = blastlab_json(&["material", "fit", p.to_str().unwrap(), "--json"]);
    for (key, want) in [
        ("e_pa", 35e6),
        ("a", 0.004),
        ("alpha", 2.8),
        ("eps_p0", 0.018),
        ("sigma_p0_pa", 0.63e6),
    ] {
        let got = v[key].as_f64().unwrap();
        assert!((got / want - 1.0).abs() < 1e-3, "{key}: {got} vs {want}");
    }
    assert!(v["residual_rel"].as_f64().unwrap() < 1e-6);
    assert_eq!(v["curve"]["strain"].as_array().unwrap().len(), 300);
    std::fs::write(&p, "strain,stress\n0.1,1\n0.5,2\n1.2,3\n").unwrap();
    let (code, _, err) = blastlab(&["material", "fit", p.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("strain 1.2"), "{err}");
}
