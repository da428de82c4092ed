//! `blastlab verify` end to end: every case within its tolerance (exit 0), each group
//! present, the report written, a wrong group refused.

mod common;
use common::*;

#[test]
fn verify_passes_and_writes_its_report() {
    let v = blastlab_json(&["verify", "--json"]);
    assert_eq!(v["failed"], 0, "{v}");
    let cases = v["cases"].as_array().unwrap();
    for g in [
        "riemann",
        "foam-exact",
        "foam-fv",
        "plateau",
        "rod",
        "design",
    ] {
        assert!(cases.iter().any(|c| c["group"] == g), "{g}");
    }
    // each case names its source and why its tolerance is what it is
    assert!(cases.iter().all(
        |c| !c["source"].as_str().unwrap().is_empty() && !c["why"].as_str().unwrap().is_empty()
    ));
    // Eq 5.7's 2.46 MPa, computed here by the library the commands use
    let eq57 = cases
        .iter()
        .find(|c| c["source"] == "Sec 5.6.2, Eq 5.7")
        .unwrap();
    assert!((eq57["value"].as_f64().unwrap() - 2.46).abs() < 0.005);
    assert!(v["slips"].as_array().unwrap().len() >= 3);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("v");
    let (code, text, err) = blastlab(&["verify", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("outside their tolerance") && text.contains("Toro"),
        "{text}"
    );
    let md = std::fs::read_to_string(out.join("verify.md")).unwrap();
    assert!(md.contains("| test 1: p* |") && md.contains("The seed's slips"));
    assert!(std::fs::read_to_string(out.join("verify.html"))
        .unwrap()
        .contains("<table>"));
    let only = blastlab_json(&["verify", "--only", "riemann", "--json"]);
    assert_eq!(only["cases"].as_array().unwrap().len(), 20);
    assert_refused(&["verify", "--only", "everything"], "expected one of");
}
