//! `blastlab verify` end to end: every case within its tolerance (exit 0), each group
//! present, the report written, a wrong group refused.

mod common;
use common::*;

#[test]
fn verify_passes_and_writes_its_report() {
    let v = blastlab_json(&["verify", "--json"]);
    assert_eq!(v["failed"], 0, "{v}");
    // the Sec 3.6 numbers that differ from the seed's by more than 5% carry their evidence
    assert_eq!(v["explained"], 10, "{v}");
    let cases = v["cases"].as_array().unwrap();
    for g in [
        "riemann",
        "shock-tube",
        "foam-exact",
        "foam-fv",
        "plateau",
        "rod",
        "fsi",
        "design",
        "sdof",
        "blast",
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
        text.contains("within their tolerance") && text.contains("Toro"),
        "{text}"
    );
    let md = std::fs::read_to_string(out.join("verify.md")).unwrap();
    assert!(md.contains("| test 1: p* |") && md.contains("The seed's slips"));
    // the explained cases carry their evidence under the table
    assert!(md.contains("explained [1]") && md.contains("[1] the seed's setup as written"));
    // the report the README links is this version's
    let committed = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/verify.md"),
    )
    .unwrap();
    assert!(
        committed == md,
        "docs/verify.md is not the current report: regenerate it with `blastlab verify --out DIR` and copy DIR/verify.md"
    );
    let html = std::fs::read_to_string(out.join("verify.html")).unwrap();
    assert!(html.contains("<table>"));
    // the work-precision figure (issue 27): error against time, a line a scheme, under
    // foam-fv's cases
    let fig = &html[html
        .find("<h3>Run time against error</h3>")
        .expect("the figure")..];
    assert!(
        fig.starts_with("<h3>Run time against error</h3><figure class=\"work-precision\"><svg")
            && fig.contains("WAF (van Leer)")
            && fig.contains("Godunov")
            && fig.find("</figure>").expect("closed") < fig.find("<h2>").expect("a next group"),
        "{}",
        &fig[..fig.len().min(400)]
    );
    assert!(md.contains("| WAF (van Leer) | 800 |") && md.contains("| Godunov | 25 |"));
    let group = blastlab_json(&["verify", "--group", "riemann", "--json"]);
    assert_eq!(group["cases"].as_array().unwrap().len(), 20);
    // the old name of the flag is taken too (issue 32: --only names a pipeline's outputs)
    let only = blastlab_json(&["verify", "--only", "riemann", "--json"]);
    assert_eq!(only, group);
    assert_refused(
        &["verify", "--group", "everything"],
        "--group \"everything\": expected one of",
    );
}
