//! Signal-conditioning speed (`cargo bench --bench dsp`): the moving average in samples per
//! second (against the naive O(nL) windowed sum), and the whole conditioning of a 6-channel,
//! 1.25 M-sample shot.

use blastlab::dsp::condition::{condition, ConditionOptions};
use blastlab::dsp::moving_average::{moving_average_into, moving_average_naive};
use blastlab::twin::synthetic::{shot, ShotSpec};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn bench(c: &mut Criterion) {
    let n = 1_250_000;
    let x32: Vec<f32> = (0..n).map(|i| ((i as f32) * 0.001).sin()).collect();
    let x64: Vec<f64> = x32.iter().map(|&v| v as f64).collect();
    let mut out = vec![0.0f64; n];
    let mut g = c.benchmark_group("moving_average_1.25M");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("f32_in_window_40.19", |b| {
        b.iter(|| moving_average_into(&x32, 40.19, &mut out))
    });
    g.bench_function("f64_in_window_40", |b| {
        b.iter(|| moving_average_into(&x64, 40.0, &mut out))
    });
    g.sample_size(10);
    g.bench_function("naive_window_40", |b| {
        b.iter(|| moving_average_naive(&x64, 40.0))
    });
    g.finish();

    let mut spec = ShotSpec::direct("BENCH", 1.0e6, 1);
    spec.n_samples = n;
    let (rec, _) = shot(&spec);
    let mut g = c.benchmark_group("conditioning_6ch_1.25M");
    g.sample_size(20);
    g.bench_function("condition", |b| {
        b.iter(|| condition(&rec, &ConditionOptions::default()).expect("condition"))
    });
    let opts = ConditionOptions {
        factor_pa_per_v: Some(2.4e6),
        ..ConditionOptions::default()
    };
    g.bench_function("condition_calibrated", |b| {
        b.iter(|| condition(&rec, &opts).expect("condition"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
