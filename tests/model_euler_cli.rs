//! `blastlab model euler` answers as specified: Toro's star state, profiles, L1 errors that
//! fall with cells; bad requests exit 2.

mod common;
use common::*;

#[test]
fn sod_as_json() {
    let run = |cells: &str| {
        blastlab_json(&[
            "model",
            "euler",
            "--left",
            "1,0,1",
            "--right",
            "0.125,0,0.1",
            "--t-end",
            "0.25",
            "--cells",
            cells,
            "--json",
        ])
    };
    let (a, b) = (run("100"), run("400"));
    let ex = &a["exact"];
    assert!((ex["p_star"].as_f64().unwrap() - 0.30313).abs() < 1e-5);
    assert!((ex["u_star"].as_f64().unwrap() - 0.92745).abs() < 1e-5);
    assert!((ex["rho_star_l"].as_f64().unwrap() - 0.42632).abs() < 1e-5);
    assert!((ex["rho_star_r"].as_f64().unwrap() - 0.26557).abs() < 1e-5);
    assert_eq!(b["x_m"].as_array().unwrap().len(), 400);
    assert_eq!(b["rho"].as_array().unwrap().len(), 400);
    for q in ["rho", "u", "p"] {
        let (e1, e2) = (
            a["l1_error"][q].as_f64().unwrap(),
            b["l1_error"][q].as_f64().unwrap(),
        );
        assert!(e2 < 0.6 * e1 && e2 < 0.01, "{q}: {e1} {e2}");
    }
}

#[test]
fn bad_requests_exit_2() {
    for (args, word) in [
        (vec!["--left", "1,0", "--right", "1,0,1"], "RHO,U,P"),
        (vec!["--left", "1,-20,0.4", "--right", "1,20,0.4"], "vacuum"),
        (
            vec!["--left", "1,0,1", "--right", "1,0,1", "--scheme", "hll"],
            "expected waf",
        ),
        (vec!["--left", "1,0,-1", "--right", "1,0,1"], "positive"),
    ] {
        let mut a = vec!["model", "euler", "--t-end", "0.1", "--cells", "50"];
        a.extend(args);
        let (code, _, err) = blastlab(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(word), "{a:?}: {err}");
    }
}
