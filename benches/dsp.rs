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

    // the passes the instrument checks add to a conditioning (dsp::health, quiet, spikes),
    // each run alone over a whole channel (the conditioning runs them in one sweep of each
    // channel with its clipping survey, so this overstates them; their cost inside a
    // reduction is measured commit against commit: benches/compare_commits.sh): every
    // channel's survey (the dead test), spike screen, probe and quiet level, and the gauges
    // compared over the loading window
    use blastlab::dsp::{arrival, health, quiet, spikes};
    use blastlab::record::stats;
    let fs = rec.sample_rate_hz();
    let mut g = c.benchmark_group("health_6ch_1.25M");
    g.sample_size(20);
    g.bench_function("checks", |b| {
        b.iter(|| {
            let mut dead = 0;
            let mut found = 0;
            let mut views = Vec::new();
            for ch in &rec.channels {
                dead += usize::from(stats::survey(&ch.samples).stats.at_most_two_values());
                let (_, noise) = quiet::probe_of(&ch.samples, fs);
                found += spikes::find(&ch.samples, noise).len();
                let head: Vec<f64> = ch.samples[..(60e-3 * fs) as usize]
                    .iter()
                    .map(|&v| v as f64)
                    .collect();
                let l = quiet::level(&head, 1200, ch.samples.len());
                views.push((ch.name.clone(), head, l));
            }
            let gv: Vec<health::GaugeView> = views
                .iter()
                .filter(|v| v.0.starts_with("SG"))
                .map(|(n, x, l)| health::GaugeView {
                    name: n,
                    x,
                    noise: l.noise,
                    front: arrival::first_front(
                        x,
                        0,
                        l.baseline,
                        l.noise,
                        arrival::FrontScale::at(fs),
                    )
                    .map(|f| f.index),
                    dead: false,
                    status: None,
                })
                .collect();
            let a = health::assess(&gv, &[], fs, "P1", "P2");
            (dead, found, a.findings.len())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
