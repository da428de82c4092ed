//! Issue 49, cause 4: the estimate is of the whole command, and the limit holds for it: the
//! refinement ladder of `--cells auto` to its last rung, the answer's profiles as JSON, and
//! every run of `tube --match`'s search.

mod common;
use common::*;

/// The cell updates a refusal states ("needs about 5.7e8 cell updates").
fn stated_updates(err: &str) -> f64 {
    let at = err.find("needs about ").expect(err) + "needs about ".len();
    err[at..].split(' ').next().unwrap().parse().expect(err)
}

fn fv_args<'a>(cells: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "model",
        "fv",
        "--material",
        "cement-384",
        "--length",
        "100mm",
        "--cells",
        cells,
        "--load",
        "step:1MPa",
        "--t-end",
        "1ms",
    ];
    a.extend_from_slice(extra);
    a
}

/// `--cells auto:1e-9` (a tolerance no doubling meets: every rung runs) is estimated as the
/// whole ladder, within a factor of 3 of the cell updates its runs make (each rung run here
/// with fixed cells); below that it is refused before any run, above it runs.
#[test]
fn cells_auto_is_estimated_to_its_last_rung() {
    let (code, _, err) = blastlab(&fv_args("auto:1e-9", &["--max-work", "1e3"]));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("from 25 to at most 3200 cells"), "{err}");
    let estimate = stated_updates(&err);
    let auto = blastlab_json(&fv_args("auto:1e-9", &["--json"]));
    let mut done = 0.0;
    for r in auto["refinement"]["runs"].as_array().unwrap() {
        let n = r["cells"].as_u64().unwrap().to_string();
        let v = blastlab_json(&fv_args(&n, &["--json"]));
        done += v["stats"]["cell_updates"].as_f64().unwrap();
    }
    assert!(
        estimate / done < 3.0 && done / estimate < 3.0,
        "estimate {estimate:e} against {done:e} done"
    );
    // a limit below the ladder's work refuses it up front, whatever the first rung costs
    let (code, out, err) = blastlab(&fv_args(
        "auto:1e-9",
        &["--max-work", &format!("{}", 0.5 * estimate)],
    ));
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("every rung"), "{err}");
}

/// The answer's profiles count: 9999 profiles of 3000 cells as JSON are refused up front
/// (the run alone needs a few hundred MB; its dict or JSON text ~18 GB).
#[test]
fn profiles_count_in_the_memory_estimate() {
    let times: Vec<String> = (1..10000).map(|k| format!("{k}e-7s")).collect();
    let times = times.join(",");
    let mut a = fv_args("3000", &["--profiles", &times, "--json"]);
    let (code, out, err) = blastlab(&a);
    assert_eq!(code, 2, "{}{err}", &out[..out.len().min(200)]);
    assert!(
        err.contains("9999 profiles") && err.contains("fewer profiles"),
        "{err}"
    );
    // a handful of profiles runs
    a[7] = "100";
    let p = a.iter().position(|x| x.starts_with("1e-7s,")).unwrap();
    a[p] = "0.1ms,0.5ms";
    let v = blastlab_json(&a);
    assert_eq!(v["profiles"].as_array().unwrap().len(), 2);
}

/// `tube --match` is admitted for its whole search before the first run: a limit below it
/// refuses at once, naming the search; the stated work bounds the work the search does, and
/// within a factor of 3 (issue 49: it was 10 runs' worth, 3.7 times a 6-run search's).
#[test]
fn the_tube_search_is_admitted_as_a_whole() {
    let args = |extra: &[&'static str]| {
        let mut a = vec![
            "tube",
            "--match",
            "1.3MPa:2.7kPa.s",
            "--driver",
            "helium:40bar:2m",
            "--driven",
            "air:1bar:3.3m",
            "--cells",
            "300",
        ];
        a.extend_from_slice(extra);
        a
    };
    let (code, out, err) = blastlab(&args(&["--max-work", "1e3"]));
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("a search of about 6 shock-tube runs"), "{err}");
    let estimate = stated_updates(&err);
    let m = blastlab_json(&args(&["--json"]));
    let done = m["match"]["updates"].as_f64().unwrap();
    assert!(
        estimate >= done,
        "estimate {estimate:e} below the {done:e} done"
    );
    // six runs estimated, each ~2x high: a search of 6 runs within 3x, one of 10 still below
    assert!(
        estimate / done < 3.0,
        "estimate {estimate:e} against {done:e}"
    );
}

/// A reduction's finite volumes are admitted as a whole (the nominal run, the sweep, and
/// with `--cells auto` every rung of the ladder), not run by run: `--cells 5000` under
/// `--max-work 1e9` was five runs of ~3e8 each, each admitted alone (about 75 s in all); now
/// it is refused up front with the whole estimate. At fixed cells a foam run's work goes as
/// its steps, as 1 / L (the cell, and with it the step, grows with the length), the rod's
/// part not at all, so the sweep at 0.8, 0.9, 1.1 and 1.2 times the length adds between 4
/// and 1/0.8 + 1/0.9 + 1/1.1 + 1/1.2 = 4.10 nominal runs to the estimate.
#[test]
fn a_reduction_s_finite_volumes_are_admitted_as_a_whole() {
    let shot = fixture("twin/F384-L102.csv");
    let s = shot.to_str().unwrap();
    let refused = |extra: &[&str]| {
        let mut a = vec!["reduce", s, "--factor", "6.1e5", "--max-work", "1e3"];
        a.extend_from_slice(extra);
        let (code, _, err) = blastlab(&a);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("the finite volumes of one shot"), "{err}");
        stated_updates(&err)
    };
    let one = refused(&["--cells", "400", "--no-sweep"]);
    let five = refused(&["--cells", "400"]);
    let sweep: f64 = [0.8, 0.9, 1.1, 1.2].iter().map(|k: &f64| 1.0 / k).sum();
    // the estimates are printed to two digits: each within 5% of itself
    let r = five / one;
    assert!(
        (5.0 / 1.05 / 1.05..(1.0 + sweep) * 1.05 * 1.05).contains(&r),
        "{five:e} / {one:e} = {r}, against 5 to {}",
        1.0 + sweep
    );
    // --cells auto: every rung from 25 to 3200, and the sweep at 3200
    let auto = refused(&["--cells", "auto:1e-9"]);
    assert!(auto > five * 20.0, "{auto:e} against {five:e} at 400 cells");
    let (code, _, err) = blastlab(&[
        "reduce",
        s,
        "--factor",
        "6.1e5",
        "--cells",
        "5000",
        "--max-work",
        "1e9",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("past the limit of 1.0e9"), "{err}");
}

/// Issue 49: a campaign's shots and searches each pass the limit alone and together ran for
/// minutes. Every run the campaign makes is charged to one total before it starts: at fixed
/// 100 cells the bundled campaign's ten foam shots (five runs each) fit in 2e7 cell updates
/// without the L_cr searches, and with them they do not (each search's runs fit alone); the
/// refusal names the total and writes nothing. Runs taken from the cache are not made and
/// charge nothing: with the runs kept, the same limit passes.
#[test]
fn a_campaign_s_models_are_held_to_the_limit_together() {
    let dir = tempfile::tempdir().unwrap();
    let twin = fixture("twin");
    let run = |out: &str, extra: &[&str]| {
        let out = dir.path().join(out);
        let mut a = vec![
            "campaign",
            twin.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--cells",
            "100",
            "--max-work",
            "2e7",
        ];
        a.extend_from_slice(extra);
        let (code, _, err) = blastlab(&a);
        (code, err, out.exists())
    };
    let (code, err, wrote) = run("shots", &["--no-bisection"]);
    assert_eq!(code, 0, "{err}");
    assert!(wrote);
    let (code, err, wrote) = run("whole", &[]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("runs admitted before it in this command") && err.contains("as a whole"),
        "{err}"
    );
    assert!(err.contains("past the limit of 2.0e7"), "{err}");
    assert!(!wrote, "a refused campaign writes nothing");
    // each refused run's total is the runs before it and its own: within the limit before
    let before: f64 = {
        let at = err.find("in this command (").expect(&err) + "in this command (".len();
        err[at..].split(' ').next().unwrap().parse().expect(&err)
    };
    assert!(before <= 2e7 && before > 1e7, "{before:e}: {err}");

    // the library with a cache of runs: filled under a wide limit, then the same campaign
    // within 2e7 makes no run, and passes
    use blastlab::campaign::{self, CampaignInput, CampaignSettings};
    use blastlab::compare::{FvCells, ModelSettings, RunCacheRef};
    let input = CampaignInput::discover(&twin).unwrap();
    let mut models = ModelSettings::default();
    FvCells::Fixed(100).apply(&mut models);
    models.cache = RunCacheRef::new(std::sync::Arc::new(
        blastlab::pipeline::store::DirCache::new(dir.path()),
    ));
    let settings = |max: f64| CampaignSettings {
        models: ModelSettings {
            limits: blastlab::physics::work::Limits {
                max_cell_updates: max,
                ..Default::default()
            },
            ..models.clone()
        },
        ..CampaignSettings::default()
    };
    let tight = campaign::run(&input, &settings(2e7));
    assert!(
        tight
            .as_ref()
            .is_err_and(|e| e.to_string().contains("as a whole")),
        "{:?}",
        tight.map(|_| ())
    );
    let wide = campaign::run(&input, &settings(1e9)).unwrap();
    let cached = campaign::run(&input, &settings(2e7)).unwrap();
    let l_cr = |r: &campaign::CampaignReport| -> Vec<Option<f64>> {
        r.groups.iter().map(|g| g.model_l_cr_m.fv).collect()
    };
    assert_eq!(l_cr(&wide), l_cr(&cached));
    assert!(l_cr(&wide).iter().any(Option::is_some));
}
