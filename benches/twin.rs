//! The digital twin: the bundled campaign end to end (target: under 10 s), one shot's
//! instrument chain, and the rod alone.

use blastlab::twin::instruments::{acquire, Histories, Instruments};
use criterion::{criterion_group, criterion_main, Criterion};
use std::process::Command;

fn campaign(c: &mut Criterion) {
    let root = env!("CARGO_MANIFEST_DIR");
    let scenario = format!("{root}/fixtures/twin/campaign.toml");
    let mut g = c.benchmark_group("twin");
    g.sample_size(10);
    g.bench_function("campaign_15_records", |b| {
        b.iter(|| {
            let dir = tempfile::tempdir().unwrap();
            let st = Command::new(env!("CARGO_BIN_EXE_blastlab"))
                .args(["twin", &scenario])
                .arg(dir.path())
                .output()
                .unwrap();
            assert!(st.status.success());
        })
    });
    // one 16 ms shot at 625 kHz: 160 000 analog samples at 10 MHz
    let inst = Instruments::seed();
    let n = 10_000 * inst.oversample;
    let h = inst.h();
    let face: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * h - 2e-3;
            if t > 0.0 {
                1.2e6 * (-t / 3e-3).exp()
            } else {
                0.0
            }
        })
        .collect();
    g.bench_function("rod_16ms", |b| {
        b.iter(|| inst.rod.respond(&face, h).unwrap())
    });
    let hist = Histories {
        p1_pa: face.clone(),
        p2_pa: face.clone(),
        face_pa: face.clone(),
    };
    g.bench_function("acquire_16ms_6_channels", |b| {
        b.iter(|| acquire(&inst, &hist, 1).unwrap())
    });
    g.finish();
}

criterion_group!(benches, campaign);
criterion_main!(benches);
