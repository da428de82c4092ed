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
                "89mm:45mm:200mm",
            ],
            "not modelled",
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
        let (code, out, err) = blastlab(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(out.is_empty());
        assert!(err.contains(word), "{a:?}: {err}");
    }
}
