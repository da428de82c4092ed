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

/// The peak overpressure and the impulse over `window` from the first sample above 1% of
/// `level` (the end gauge of `blastlab tube --json`, each sample standing for the interval
/// that ended at it): written here apart from the matcher.
fn pulse_at_end(v: &serde_json::Value, p1: f64, level: f64, window: f64) -> (f64, f64) {
    let g = &v["gauges"]["P1"];
    let t: Vec<f64> = g["t_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let p: Vec<f64> = g["pa"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let dt = t[1] - t[0];
    let k0 = p.iter().position(|&x| x - p1 > 0.01 * level).unwrap();
    let t0 = t[k0] - dt;
    let (mut peak, mut imp) = (0.0f64, 0.0);
    for k in k0..p.len() {
        if t[k] > t0 + window + 0.5 * dt {
            break;
        }
        peak = peak.max(p[k] - p1);
        imp += (p[k] - p1) * dt;
    }
    (peak, imp)
}

#[test]
fn the_shot_that_stands_for_a_threat() {
    let threat = blastlab_json(&["threat", "100kg@20m", "--json"]);
    let (pr, ir, td) = (
        threat["parameters"]["reflected_overpressure_pa"]
            .as_f64()
            .unwrap(),
        threat["parameters"]["reflected_impulse_pa_s"]
            .as_f64()
            .unwrap(),
        threat["parameters"]["positive_duration_s"]
            .as_f64()
            .unwrap(),
    );
    let m = blastlab_json(&[
        "tube",
        "--match",
        "threat:100kg@20m",
        "--driver",
        "helium:50bar:3m",
        "--driven",
        "air:1bar:3m",
        "--cells",
        "300",
        "--json",
    ]);
    let best = &m["match"]["best"];
    assert_eq!(m["match"]["reached"], true, "{m}");
    let (p4, l4) = (
        best["setting"]["driver_pa"].as_f64().unwrap(),
        best["setting"]["driver_m"].as_f64().unwrap(),
    );
    // within the lab's tube
    assert!(p4 <= 50e5 && l4 <= 3.0 && l4 > 0.0, "{best}");
    // the setting, run by `blastlab tube` and measured here, gives the threat's reflected
    // peak and impulse within 5% (the figure)
    let driver = format!("helium:{p4}Pa:{l4}m");
    let t_end = format!("{}s", 0.02 + td);
    let v = blastlab_json(&[
        "tube",
        "--driver",
        &driver,
        "--driven",
        "air:1bar:3m",
        "--cells",
        "300",
        "--t-end",
        &t_end,
        "--json",
    ]);
    let (peak, imp) = pulse_at_end(&v, 1e5, pr, td);
    assert!((peak / pr - 1.0).abs() < 0.05, "peak {peak} against {pr}");
    assert!((imp / ir - 1.0).abs() < 0.05, "impulse {imp} against {ir}");
    // ideal theory alone misses the impulse (the rarefaction's tail, which it does not
    // follow, adds to it): the numerical tube is what confirms the shot
    let ideal = &m["match"]["trials"][0];
    assert!(
        ideal["impulse_error"].as_f64().unwrap().abs() > 0.1,
        "{ideal}"
    );
    assert!(
        ideal["peak_error"].as_f64().unwrap().abs() < 0.05,
        "{ideal}"
    );
    // the text names the shot
    let (code, text, err) = blastlab(&[
        "tube",
        "--match",
        "1.3bar:500Pa.s:8ms",
        "--driver",
        "helium:50bar:3m",
        "--driven",
        "air:1bar:3m",
        "--cells",
        "300",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("the shot: --driver helium:") && text.contains("--driven air:1bar:3m"),
        "{text}"
    );
}

#[test]
fn a_target_out_of_reach_says_why_and_the_nearest() {
    // 2 bar of helium cannot reflect 1.3 MPa
    let (code, out, err) = blastlab(&[
        "tube",
        "--match",
        "1.3MPa:2.7kPa.s",
        "--driver",
        "helium:2bar:1m",
        "--driven",
        "air:1bar:3m",
        "--cells",
        "300",
    ]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains("out of reach") && err.contains("largest driver pressure"),
        "{err}"
    );
    assert!(
        err.contains("the nearest setting, --driver helium:2.00000bar"),
        "{err}"
    );
    for (target, says) in [
        (
            "threat:100kg@0.5m",
            "outside the Kingery-Bulmash fits' range",
        ),
        ("1.3MPa", "expected threat:CHARGE@STANDOFF or P:I[:W]"),
        ("-1MPa:2kPa.s", "positive"),
        ("1MPa:2kPa.s:1ms", "cannot come from a peak"),
        // 100 MPa with 1 Pa s lasts 20 ns, under a sample at 625 kHz: out of reach was said
        // after 11 s with a "nearest setting" of 0 MPa whose --t-end ended before the shock
        ("100MPa:1Pa.s", "shorter than two samples"),
    ] {
        let (code, out, err) = blastlab(&[
            "tube",
            "--match",
            target,
            "--driver",
            "helium:50bar:1m",
            "--driven",
            "air:1bar:3m",
        ]);
        assert_eq!(code, 2, "{target}: {out}{err}");
        assert!(err.contains(says), "{target}: {err}");
    }
}

/// The shot `tube --match` prints, fired as printed (split on spaces, as a shell would),
/// gives the figures the match reports: the peak overpressure and the impulse over the
/// target's window (issue 49: with `--nozzle` the shot was printed without it and gave 0.72
/// MPa for 1.3). Within 0.5%: the fired run starts its phase at 1% of ideal theory's p5 - p1
/// and the match at 1% of the target's peak, a sample apart at most on a shock's rise; the
/// settings are the same to the printed 1 Pa and 0.01 mm.
#[test]
fn the_printed_shot_fires_as_printed() {
    for nozzle in [Some("8.9cm:4.5cm:20cm"), None] {
        let mut args = vec![
            "tube",
            "--match",
            "1.3MPa:2.7kPa.s",
            "--driver",
            "helium:40bar:2m",
            "--driven",
            "air:1bar:3.3m",
            "--cells",
            "400",
            "--json",
        ];
        if let Some(n) = nozzle {
            args.extend(["--nozzle", n]);
        }
        let m = blastlab_json(&args);
        assert_eq!(m["match"]["reached"], true, "{m}");
        let shot = m["setting"].as_str().unwrap().to_string();
        if let Some(n) = nozzle {
            assert!(shot.contains(&format!("--nozzle {n}")), "{shot}");
        }
        assert!(shot.contains("--cells 400"), "{shot}");
        let best = &m["match"]["best"];
        let mut fired: Vec<&str> = vec!["tube"];
        fired.extend(shot.split(' '));
        fired.push("--json");
        let v = blastlab_json(&fired);
        let peak = v["peak_reflected_overpressure_pa"].as_f64().unwrap();
        let imp = v["impulse_pa_s"].as_f64().unwrap();
        let (mp, mi) = (
            best["peak_pa"].as_f64().unwrap(),
            best["impulse_pa_s"].as_f64().unwrap(),
        );
        assert!(
            (peak / mp - 1.0).abs() < 0.005,
            "{nozzle:?}: {peak} vs {mp} ({shot})"
        );
        assert!(
            (imp / mi - 1.0).abs() < 0.005,
            "{nozzle:?}: {imp} vs {mi} ({shot})"
        );
        // and the target within the match's 5%
        assert!((peak / 1.3e6 - 1.0).abs() < 0.05, "{peak}");
    }
}

/// The nearest setting of a target out of reach, fired as printed, gives the peak the
/// message states (the nozzle kept).
#[test]
fn the_nearest_setting_fires_as_printed() {
    let (code, out, err) = blastlab(&[
        "tube",
        "--match",
        "1.3MPa:2.7kPa.s",
        "--driver",
        "helium:2bar:1m",
        "--driven",
        "air:1bar:3m",
        "--nozzle",
        "8.9cm:4.5cm:20cm",
        "--cells",
        "300",
    ]);
    assert_eq!(code, 2, "{out}{err}");
    let from = err.find("the nearest setting, ").unwrap() + "the nearest setting, ".len();
    let rest = &err[from..];
    let shot = &rest[..rest.find(", gives a peak of ").unwrap()];
    assert!(shot.contains("--nozzle 8.9cm:4.5cm:20cm"), "{err}");
    let said: f64 = rest[rest.find("gives a peak of ").unwrap() + 16..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let mut fired: Vec<&str> = vec!["tube"];
    fired.extend(shot.split(' '));
    fired.push("--json");
    let v = blastlab_json(&fired);
    let peak = v["peak_reflected_overpressure_pa"].as_f64().unwrap() / 1e6;
    assert!((peak / said - 1.0).abs() < 0.005, "{peak} vs {said}: {err}");
}
