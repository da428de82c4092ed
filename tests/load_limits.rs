//! Issue 49, cause 3: the Friedlander form holds over its whole range, and a load past the
//! range a model can follow is refused with the range in the message.

mod common;
use common::*;

/// A Friedlander of tiny b is its triangle (the form's b -> 0 limit): the RPPL critical
/// length and the finite volumes' steps and applied impulse are the triangle's (the closed
/// form cancelled: L_cr 1.06 mm for 509, 2.3 M steps for 9 229, 6138 Pa s of 6000).
#[test]
fn a_friedlander_of_small_decay_is_its_triangle() {
    let tri = rppl_l_cr("triangle:2MPa:6ms");
    assert!((tri - 0.509).abs() < 0.001, "{tri}");
    for b in ["1e-7", "1e-10", "1e-12", "0"] {
        let f = rppl_l_cr(&format!("friedlander:2MPa:6ms:{b}"));
        // b = 1e-7 moves L_cr by ~b/3 relative: far below 1e-6
        assert!((f / tri - 1.0).abs() < 1e-6, "b {b}: {f} vs {tri}");
    }
    let fv = |load: &str| {
        blastlab_json(&[
            "model",
            "fv",
            "--material",
            "cement-384",
            "--length",
            "600mm",
            "--cells",
            "200",
            "--load",
            load,
            "--t-end",
            "10ms",
            "--json",
        ])
    };
    let (a, b) = (fv("triangle:2MPa:6ms"), fv("friedlander:2MPa:6ms:1e-7"));
    assert_eq!(a["stats"]["steps"], b["stats"]["steps"], "{}", b["stats"]);
    let applied = b["impulse_pa_s"]["applied"].as_f64().unwrap();
    assert!((applied / 6000.0 - 1.0).abs() < 1e-6, "{applied}");
}

/// Loads beyond what a model can follow are refused, exit 2, with the range named: a Td of
/// 1e14 s ran past a minute and one of 1e16 s applied nothing under 8 MPa.
#[test]
fn loads_past_the_range_are_refused_with_it() {
    for (load, says) in [
        ("friedlander:8MPa:1e14s:1", "a time must lie within 10 s"),
        ("friedlander:8MPa:1e16s:1", "a time must lie within 10 s"),
        ("triangle:6MPa:1e-12s", "T0 must be 10 ns to 10 s"),
        ("step:1e300Pa", "a pressure must lie within +-10 GPa"),
        ("steps:1MPa@0,2MPa@1e9s", "a time must lie within 10 s"),
        ("threat:1e300kg@1e100m", "the charge must be 1 g to 1000 t"),
    ] {
        let (code, out, err) =
            blastlab(&["model", "rppl", "--material", "cement-384", "--load", load]);
        assert_eq!(code, 2, "{load}: {out}{err}");
        assert!(err.contains(says), "{load}: {err}");
        assert!(out.is_empty(), "{load}: {out}");
    }
}
