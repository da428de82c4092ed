//! Pipelines (issue 16): a warm rerun of the demo campaign (every output up to date), a rerun
//! after one shot changed, `--only impulses` cold, and cold runs of 5 and 10 foam shots on one and two threads (`cargo bench
//! --bench pipeline`).

use blastlab::pipeline::{self, Output, Pipeline};
use blastlab::progress::ProgressRef;
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The shipped campaign pipeline on `inputs`, writing into `out`.
fn campaign(inputs: Vec<PathBuf>, out: &Path) -> Pipeline {
    let path = root().join("pipelines/campaign.toml");
    let text = std::fs::read_to_string(&path).expect("pipeline");
    let mut p = pipeline::load_text(&path, &text, &[]).expect("load");
    p.inputs = inputs;
    p.out_dir = out.to_path_buf();
    p
}

/// The direct shots and the first `foam` foam shots of the bundled campaign.
fn shots(foam: usize) -> Vec<PathBuf> {
    let dir = root().join("fixtures/twin");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("fixtures")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| !n.ends_with(".json") && !n.ends_with(".toml"))
        .collect();
    names.sort();
    let direct = names.iter().filter(|n| n.starts_with('D'));
    let foams = names.iter().filter(|n| n.starts_with('F')).take(foam);
    direct.chain(foams).map(|n| dir.join(n)).collect()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("pipeline");
    g.sample_size(10);
    // warm: the demo campaign once, then reruns with everything up to date
    let warm = tempfile::tempdir().expect("tmp");
    let out = warm.path().join("out");
    let cache = warm.path().join("cache");
    let p = campaign(vec![root().join("fixtures/twin")], &out);
    pipeline::run(&p, &[], &cache, ProgressRef::default()).expect("cold");
    g.bench_function("demo_warm_rerun", |b| {
        b.iter(|| {
            let s = pipeline::run(&p, &[], &cache, ProgressRef::default()).expect("warm");
            assert!(!s.plan.runs());
        })
    });
    // one shot changed: the demo campaign cold once, then each rerun after F384-L102's length
    // was changed to a value not seen before (so its reduction and runs are new)
    let one = tempfile::tempdir().expect("tmp");
    let shots_dir = one.path().join("shots");
    std::fs::create_dir_all(&shots_dir).expect("dir");
    for e in std::fs::read_dir(root().join("fixtures/twin")).expect("fixtures") {
        let e = e.expect("entry");
        std::fs::copy(e.path(), shots_dir.join(e.file_name())).expect("copy");
    }
    let changed = shots_dir.join("F384-L102.csv");
    let text = std::fs::read_to_string(&changed).expect("csv");
    let (out, cache) = (one.path().join("out"), one.path().join("cache"));
    let p1 = campaign(vec![shots_dir.clone()], &out);
    pipeline::run(&p1, &[], &cache, ProgressRef::default()).expect("cold");
    let n = std::cell::Cell::new(0u32);
    g.bench_function("demo_one_shot_changed", |b| {
        b.iter_batched(
            || {
                n.set(n.get() + 1);
                let length = format!("specimen.length_mm: {}", 102.0 + 0.01 * n.get() as f64);
                std::fs::write(&changed, text.replace("specimen.length_mm: 102", &length))
                    .expect("write");
            },
            |()| {
                let s = pipeline::run(&p1, &[], &cache, ProgressRef::default()).expect("run");
                assert_eq!((s.shots_reduced, s.shots_from_cache), (1, 12));
            },
            BatchSize::PerIteration,
        )
    });
    // --only impulses, cold (a new output folder and cache each time)
    g.bench_function("demo_only_impulses_cold", |b| {
        b.iter_batched(
            || tempfile::tempdir().expect("tmp"),
            |d| {
                let p = campaign(vec![root().join("fixtures/twin")], &d.path().join("out"));
                pipeline::run(
                    &p,
                    &[Output::Impulses],
                    &d.path().join("c"),
                    ProgressRef::default(),
                )
                .expect("run");
                d
            },
            BatchSize::PerIteration,
        )
    });
    // cold runs: 5 and 10 foam shots, one and two threads
    for foam in [5usize, 10] {
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            g.bench_function(format!("cold_{foam}_foam_shots_{threads}_threads"), |b| {
                b.iter_batched(
                    || tempfile::tempdir().expect("tmp"),
                    |d| {
                        let p = campaign(shots(foam), &d.path().join("out"));
                        pool.install(|| {
                            pipeline::run(&p, &[], &d.path().join("c"), ProgressRef::default())
                                .expect("run")
                        });
                        d
                    },
                    BatchSize::PerIteration,
                )
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
