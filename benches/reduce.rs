//! The lab's daily job (`cargo bench --bench reduce`): one shot reduced without models on a
//! 2 s, 6-channel record (1.25 M samples a channel), with both models (and the length sweep)
//! on a 40 ms record, and a 20-shot campaign of the twin with the finite volumes' L_cr by
//! bisection.

use blastlab::calibration::choose::CalibrationChoice;
use blastlab::campaign::{self, CampaignCalibration, CampaignInput, CampaignSettings};
use blastlab::compare::ModelSettings;
use blastlab::record::Record;
use blastlab::reduce::{self, ReduceSettings, Window};
use blastlab::twin::synthetic::{shot, ShotSpec};
use criterion::{criterion_group, criterion_main, Criterion};
use std::fmt::Write as _;

/// A foam shot of `n` samples: a 1.2 MPa, 8 ms Friedlander blast; the rod sees a 0.42 MPa
/// rectangular plateau 0.8 ms later for 3 ms, then the blast's decay.
fn foam_record(n: usize) -> Record {
    let mut spec = ShotSpec::direct("BENCH-F", 1.2e6, 7);
    spec.kind = "foam".into();
    spec.n_samples = n;
    spec.duration_s = 8e-3;
    let fs = spec.fs;
    let m = n - spec.trigger_sample;
    let tr: Vec<f64> = (0..m)
        .map(|i| {
            let t = i as f64 / fs - spec.t_face_s - 0.8e-3;
            if t < 0.0 {
                0.0
            } else if t < 3e-3 {
                4.2e5
            } else {
                (4.2e5 * (1.0 - (t - 3e-3) / 6e-3)).max(0.0)
            }
        })
        .collect();
    spec.transmitted_pa = Some(tr);
    let (mut rec, _) = shot(&spec);
    rec.meta.set("specimen.material", "cement-384");
    rec.meta.set("specimen.length_mm", 200.0);
    rec
}

/// A twin scenario of `n` shots: two direct, the rest cement foams at four lengths under
/// three blast levels.
fn scenario(n: usize) -> String {
    let mut s = String::new();
    for (name, p) in [("a", 20), ("b", 17), ("c", 14)] {
        let _ = writeln!(
            s,
            "[blasts.{name}]\ntube = {{ driver = \"helium:{p}bar:0.1m\", driven = \"air:1bar:3.3m\", nozzle = \"8.9cm:4.5cm:20cm\", cells = 800 }}"
        );
    }
    for k in 0..n {
        let blast = ["a", "b", "c"][k % 3];
        if k < 2 {
            let _ = writeln!(
                s,
                "[[shot]]\nid = \"D{k}\"\nkind = \"direct\"\nblast = \"{blast}\"\nseed = {}\nlayout = \"h5\"",
                100 + k
            );
        } else {
            let (m, l) = if k % 2 == 0 {
                ("cement-384", [100, 160, 220, 300][k % 4])
            } else {
                ("cement-480", [70, 110, 150, 190][k % 4])
            };
            let _ = writeln!(
                s,
                "[[shot]]\nid = \"F{k}\"\nkind = \"foam\"\nblast = \"{blast}\"\nmaterial = \"{m}\"\nlength = \"{l}mm\"\nseed = {}\nlayout = \"h5\"",
                100 + k
            );
        }
    }
    s
}

fn bench(c: &mut Criterion) {
    let none = ReduceSettings {
        calibration: CalibrationChoice::Factor(2.4e6),
        window: Window::Calibration,
        models: ModelSettings::none(),
        ..ReduceSettings::default()
    };
    let big = foam_record(1_250_000);
    let mut g = c.benchmark_group("reduce");
    g.sample_size(20);
    g.bench_function("2s_6ch_models_none", |b| {
        b.iter(|| reduce::shot(&big, &none).expect("reduce"))
    });
    let short = foam_record(25_000);
    let both = ReduceSettings {
        models: ModelSettings::default(),
        ..none.clone()
    };
    let no_sweep = ReduceSettings {
        models: ModelSettings {
            sweep: Vec::new(),
            ..ModelSettings::default()
        },
        ..none.clone()
    };
    g.bench_function("40ms_both_models_and_sweep", |b| {
        b.iter(|| reduce::shot(&short, &both).expect("reduce"))
    });
    g.bench_function("40ms_both_models_no_sweep", |b| {
        b.iter(|| reduce::shot(&short, &no_sweep).expect("reduce"))
    });
    g.finish();

    // the campaign is made only when its bench is asked for
    let made = std::cell::OnceCell::new();
    let mut g = c.benchmark_group("campaign");
    g.sample_size(10);
    g.bench_function("20_shots_fv_bisection", |b| {
        let (_dir, input, settings) = made.get_or_init(|| {
            let dir = tempfile::tempdir().expect("tempdir");
            let sc = dir.path().join("bench.toml");
            std::fs::write(&sc, scenario(20)).expect("write scenario");
            let recs = dir.path().join("shots");
            blastlab::twin::run(&sc, &recs).expect("twin");
            let input = CampaignInput::discover(&recs).expect("discover");
            let settings = CampaignSettings {
                calibration: CampaignCalibration::Auto {
                    store: dir.path().join("none"),
                },
                ..CampaignSettings::default()
            };
            (dir, input, settings)
        });
        b.iter(|| campaign::run(input, settings).expect("campaign"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
