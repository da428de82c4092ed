//! `blastlab tube` answers as specified: ideal theory, gauge histories whose plateaus are the
//! incident and reflected pressures, peak, positive phase and impulse; bad requests exit 2.

mod common;
use common::*;

/// The value a history settles at just after it first crosses `level`.
fn after_rise(pa: &[f64], level: f64, skip: usize, take: usize) -> f64 {
    let k = pa.iter().position(|&p| p > level).unwrap();
    let w = &pa[k + skip..k + skip + take];
    w.iter().sum::<f64>() / w.len() as f64
}

#[test]
fn helium_into_air_plan() {
    let (code, out, err) = blastlab(&[
        "tube",
        "--driver",
        "helium:10bar:2m",
        "--driven",
        "air:1bar:1.5m",
        "--t-end",
        "3ms",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let id = &v["ideal"];
    let (p2, p5) = (id["p2_pa"].as_f64().unwrap(), id["p5_pa"].as_f64().unwrap());
    assert!((id["shock_mach"].as_f64().unwrap() - 2.019).abs() < 0.002);
    // P2, 45 mm upstream: the incident shock's p2 first; P1 at the end: p5
    let g2 = floats(&v["gauges"]["P2"]["pa"]);
    let g1 = floats(&v["gauges"]["P1"]["pa"]);
    let t = floats(&v["gauges"]["P1"]["t_s"]);
    assert_eq!(g1.len(), t.len());
    let s2 = after_rise(&g2, 0.5 * (1e5 + p2), 5, 10);
    assert!((s2 / p2 - 1.0).abs() < 0.01, "{s2} vs {p2}");
    let s1 = after_rise(&g1, 0.5 * (1e5 + p5), 5, 20);
    assert!((s1 / p5 - 1.0).abs() < 0.01, "{s1} vs {p5}");
    let peak = v["peak_reflected_pa"].as_f64().unwrap();
    assert!(peak >= s1 && peak < 1.2 * p5, "{peak}");
    // the impulse is the overpressure integrated over the positive phase so far
    let mut imp = 0.0;
    for k in 1..t.len() {
        let over = g1[k] - 1e5;
        if over > 0.0 {
            imp += over * (t[k] - t[k - 1]);
        }
    }
    let reported = v["impulse_pa_s"].as_f64().unwrap();
    assert!((reported / imp - 1.0).abs() < 0.02, "{reported} vs {imp}");
    assert!(v["positive_duration_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn bad_plans_exit_2() {
    for (args, word) in [
        (
            vec!["--driver", "neon:10bar:2m", "--driven", "air:1bar:1m"],
            "unknown gas",
        ),
        (
            vec!["--driver", "air:1bar:2m", "--driven", "air:2bar:1m"],
            "must exceed",
        ),
        (
            vec!["--driver", "air:10bar", "--driven", "air:1bar:1m"],
            "GAS:P:LENGTH",
        ),
        (
            vec![
                "--driver",
                "air:10bar:2m",
                "--driven",
                "air:1bar:1m",
                "--nozzle",
                "89mm:45mm",
            ],
            "D1:D2:LEN",
        ),
        (
            vec![
                "--driver",
                "air:10bar:2m",
                "--driven",
                "air:1bar:1m",
                "--scheme",
                "muscl",
            ],
            "waf or godunov",
        ),
        (
            vec![
                "--driver",
                "air:10bar:2m",
                "--driven",
                "air:1bar:1m",
                "--gauge",
                "P9:2m",
            ],
            "driven section",
        ),
    ] {
        let mut a = vec!["tube"];
        a.extend(args);
        assert_refused(&a, word);
    }
}

/// The reflected plateau p5 at the end lasts until the rarefaction reflected from the
/// driver's back wall arrives: ideal theory (its head through the fan, region 3, the contact,
/// region 2 and the reflected shock) against the numerical tube.
#[test]
fn reflected_rarefaction_ends_the_plateau_when_ideal_theory_says() {
    let (code, out, err) = blastlab(&[
        "tube",
        "--driver",
        "helium:10bar:1m",
        "--driven",
        "air:1bar:2.5m",
        "--cells",
        "4000",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let id = &v["ideal"];
    let p5 = id["p5_pa"].as_f64().unwrap();
    let t_shock = id["shock_arrival_s"].as_f64().unwrap();
    let t_rare = id["rarefaction_arrival_s"].as_f64().unwrap();
    let plateau = t_rare - t_shock;
    assert!(plateau > 5e-4, "{t_shock} {t_rare}");
    let g1 = floats(&v["gauges"]["P1"]["pa"]);
    let t = floats(&v["gauges"]["P1"]["t_s"]);
    let k0 = g1.iter().position(|&p| p > 0.5 * (1e5 + p5)).unwrap();
    assert!(
        (t[k0] - t_shock).abs() < 0.02 * plateau,
        "shock at {} vs {t_shock}",
        t[k0]
    );
    // the first sample, 20 us after the shock, 2% of the overpressure below p5
    let k1 = (k0..g1.len())
        .find(|&k| t[k] > t[k0] + 2e-5 && g1[k] < p5 - 0.02 * (p5 - 1e5))
        .unwrap();
    assert!(
        (t[k1] - t_rare).abs() < 0.05 * plateau,
        "plateau ends at {} vs ideal {t_rare} (plateau {plateau})",
        t[k1]
    );
}

/// The seed's nozzle (8.9 cm to 4.5 cm over 20 cm) strengthens the shock in the driven
/// section over a tube of constant section with the same gases and pressures, and the
/// quasi-1-D tube still brings P1 to the reflected pressure of its own incident shock.
#[test]
fn nozzle_strengthens_the_shock() {
    let run = |extra: &[&str]| {
        let mut a = vec![
            "tube",
            "--driver",
            "helium:10bar:1.3m",
            "--driven",
            "air:1bar:2m",
            "--t-end",
            "4ms",
            "--json",
        ];
        a.extend_from_slice(extra);
        let (code, out, err) = blastlab(&a);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    let flat = run(&[]);
    let noz = run(&["--nozzle", "8.9cm:4.5cm:20cm"]);
    let p2 = flat["ideal"]["p2_pa"].as_f64().unwrap();
    let plateau = |v: &serde_json::Value, g: &str, level: f64| {
        after_rise(&floats(&v["gauges"][g]["pa"]), level, 5, 10)
    };
    let flat2 = plateau(&flat, "P2", 0.5 * (1e5 + p2));
    let noz2 = plateau(&noz, "P2", 0.5 * (1e5 + p2));
    assert!((flat2 / p2 - 1.0).abs() < 0.01, "{flat2} vs {p2}");
    assert!(
        noz2 > 1.05 * flat2,
        "nozzle {noz2} vs constant section {flat2}"
    );
    // P1: the reflection of the nozzle's own incident shock (normal-shock relations, air)
    let y = noz2 / 1e5;
    let k = 6.0;
    let p5 = noz2 * (k + 2.0 - 1.0 / y) / (1.0 + k / y);
    let noz1 = plateau(&noz, "P1", 0.5 * (1e5 + p5));
    assert!((noz1 / p5 - 1.0).abs() < 0.02, "{noz1} vs {p5}");
}
